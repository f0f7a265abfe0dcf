"""One protocol schedule (scene.protocol.step_schedule) for every engine: hand-computed step
numbers, and the same numbers in what the LIGGGHTS deck and the YADE script are given."""
import pytest

from conftest import ROOT
from decks.liggghts.render import scene_variables
from decks.yade.adapter import run_input
from scene.load import load_scene
from scene.protocol import step_schedule

SMOKE = ROOT / "config/scenes/smoke_mono.yaml"
# times that are not whole numbers of steps, so that rounding and ceiling would disagree (dt
# 0.665 of the smoke law's per-contact bound, below scene.load's dense-packing limit of 0.70):
# 0.05 / 0.96e-6 = 52083.33, 0.3 / 0.96e-6 = 312500 (exact), 0.0103 / 0.96e-6 = 10729.17,
# 0.5 / 0.96e-6 = 520833.33, 0.0199 / 0.96e-6 = 20729.17
ODD = {"numerics.dt_s": 0.96e-6, "construction.settle_time_s": 0.05, "end.min_time_s": 0.3,
       "end.check_interval_s": 0.0103, "end.max_time_s": 0.5, "numerics.output_interval_s": 0.0199}


@pytest.fixture
def scene():
    return load_scene(SMOKE, ODD)


def test_every_step_number_is_the_nearest_step_of_its_time(scene):
    s = step_schedule(scene)
    assert s.gate_open_step == 52083            # round(52083.33), not ceil
    assert s.first_check_step == 312500
    assert s.check_every_steps == 10729         # round(10729.17)
    assert s.max_steps == 520833
    assert s.output_every_steps == 20729        # round(20729.17)
    checks = s.check_steps()
    assert checks[:3] == [312500, 323229, 333958]
    assert len(checks) == 21 and checks[-2] == 312500 + 19 * 10729 and checks[-1] == 520833
    outputs = s.output_steps()
    assert outputs[:3] == [0, 20729, 41458] and outputs[-1] == 25 * 20729


def test_liggghts_is_given_the_schedule_steps(scene):
    s, v = step_schedule(scene), scene_variables(scene, 1)
    assert (int(v["settle_steps"]), int(v["min_steps"]), int(v["check_steps"]),
            int(v["max_steps"]), int(v["output_steps"]), int(v["rest_checks"])) == \
        (s.gate_open_step, s.first_check_step, s.check_every_steps, s.max_steps,
         s.output_every_steps, s.rest_checks)
    assert float(v["schedule_dt_s"]) == scene["numerics"]["dt_s"]
    assert int(v["clog_window_steps"]) == s.clog_window_steps


def test_yade_is_given_the_same_checks_and_outputs():
    # the clipped cross-check law: YADE cannot take the paper's wall dashpot
    scene = load_scene(ROOT / "config/scenes/crosscheck_mono.yaml", ODD)
    s, inp = step_schedule(scene), run_input(scene)
    assert s.check_every_steps == 10729 and s.gate_open_step == 52083
    assert inp["schedule"]["check_steps"] == s.check_steps()
    assert inp["schedule"]["output_steps"] == s.output_steps()
    assert inp["schedule"]["gate_open_step"] == s.gate_open_step
    assert inp["protocol"]["gate_open_time_s"] == s.gate_open_step * s.dt_s
