"""bench/speed.py times both engines the same way and never times a failed run."""
import pytest

from bench import speed as B
from scene.load import load_scene

SMOKE = "config/scenes/smoke_mono.yaml"


def window_scene(t_s=0.06):
    return load_scene(SMOKE, B.pile_overrides(t_s, True, 0.2 * 1.4e-3))


def test_only_a_run_that_ran_its_whole_window_is_timed():
    scene = window_scene()
    planned = round(0.06 / scene["numerics"]["dt_s"])
    assert B.check_timeable("ours", scene, {"status": "ok", "steps": 10}) == "settled"
    assert B.check_timeable("ours", scene, {"status": "failed", "reason": "did not settle",
                                            "steps": planned}) == "did not settle"
    for info in ({"status": "failed", "reason": "blow-up: kinetic energy ...", "steps": 50},
                 {"status": "failed", "reason": "clogged: 30 particles in the funnel",
                  "steps": planned},
                 {"status": "failed", "reason": "did not settle", "steps": planned // 2}):
        with pytest.raises(RuntimeError, match="a failed run is not timed"):
            B.check_timeable("ours", scene, info)


def test_liggghts_stepping_time_is_the_sum_of_its_loop_times():
    log = ("Step Time\nLoop time of 0.5 on 1 procs for 100 steps with 40 atoms, finish\n"
           "something\nLoop time of 1.25e-1 on 1 procs for 10 steps with 40 atoms\n")
    assert B.liggghts_loop_time_s(log) == pytest.approx(0.625)


def test_a_pile_window_of_ours_is_timed_stepping_and_whole_process(tmp_path):
    scene = window_scene()
    info, stepping_s, process_s, note = B.time_pile("ours", scene, tmp_path / "ours")
    assert note == "did not settle" and info["steps"] == round(0.06 / scene["numerics"]["dt_s"])
    assert 0 < stepping_s < process_s          # the process holds start-up and output too
    assert scene["numerics"]["neighbor_skin_m"] == pytest.approx(0.28e-3)


def test_a_failed_run_stops_the_bench(tmp_path):
    # a funnel that clogs (tests/conftest.py CLOGGING_FUNNEL on the smoke law): never timed
    scene = load_scene(SMOKE, {"particles.count": 30, "geometry.funnel_outlet_width_m": 1.0e-3,
                               "construction.funnel_rise_speed_m_s": 0.05,
                               "end.min_time_s": 0.1, "end.max_time_s": 1.0,
                               "numerics.snapshots": False})
    with pytest.raises(RuntimeError, match="clogged.*a failed run is not timed"):
        B.time_pile("ours", scene, tmp_path / "ours")
