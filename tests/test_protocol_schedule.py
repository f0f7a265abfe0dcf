"""One protocol schedule (scene.protocol.step_schedule) for every engine: hand-computed step
numbers, and the same numbers in what the LIGGGHTS deck and the YADE script are given."""
import pytest

from conftest import ROOT
from decks.liggghts.render import scene_variables
from decks.yade.adapter import run_input
from scene.load import load_scene
from scene.protocol import step_schedule

SMOKE = ROOT / "config/scenes/smoke_mono.yaml"
# times that are not whole numbers of steps, so that rounding and ceiling would disagree:
# 0.05 / 1.2e-6 = 41666.67, 0.3 / 1.2e-6 = 250000 (exact), 0.0101 / 1.2e-6 = 8416.67,
# 0.5 / 1.2e-6 = 416666.67, 0.0199 / 1.2e-6 = 16583.33
ODD = {"numerics.dt_s": 1.2e-6, "construction.settle_time_s": 0.05, "end.min_time_s": 0.3,
       "end.check_interval_s": 0.0101, "end.max_time_s": 0.5, "numerics.output_interval_s": 0.0199}


@pytest.fixture
def scene():
    return load_scene(SMOKE, ODD)


def test_every_step_number_is_the_nearest_step_of_its_time(scene):
    s = step_schedule(scene)
    assert s.gate_open_step == 41667            # round(41666.67), not ceil
    assert s.first_check_step == 250000
    assert s.check_every_steps == 8417          # round(8416.67)
    assert s.max_steps == 416667
    assert s.output_every_steps == 16583        # round(16583.33)
    checks = s.check_steps()
    assert checks[:3] == [250000, 258417, 266834]
    assert len(checks) == 21 and checks[-2] == 250000 + 19 * 8417 and checks[-1] == 416667
    outputs = s.output_steps()
    assert outputs[:3] == [0, 16583, 33166] and outputs[-1] == 25 * 16583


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
    assert s.check_every_steps == 8417 and s.gate_open_step == 41667
    assert inp["schedule"]["check_steps"] == s.check_steps()
    assert inp["schedule"]["output_steps"] == s.output_steps()
    assert inp["schedule"]["gate_open_step"] == s.gate_open_step
    assert inp["protocol"]["gate_open_time_s"] == s.gate_open_step * s.dt_s
