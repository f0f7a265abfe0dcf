"""Rolling resistance (verification case 8) on every engine that can run it: closed forms within
1 % (stopping distance 2 %), ours and LIGGGHTS' epsd2 agree to 1e-9, YADE refuses with what
differs.  dt = t_c/50 (the oscillation also at t_c/100)."""
import math

import pytest

from tests.conftest import require_binary
from validation import cases as C
from validation import observables as O
from validation.runners import runner

TOLERANCE = {"stopping_distance_m": 0.02}


def scenarios():
    mat = C.base_material()
    out = {}
    for inertia in ("sphere", "disc"):
        f = 1 / 50
        out[f"{inertia} decel"] = C.rolling_resistance(mat, inertia, "decel", f)
        out[f"{inertia} incline stays"] = C.rolling_resistance(mat, inertia, "incline", f, 0.5)
        out[f"{inertia} incline rolls"] = C.rolling_resistance(mat, inertia, "incline", f, 2.0)
        out[f"{inertia} oscillation"] = C.rolling_resistance(mat, inertia, "oscillation", f)
    out["sphere oscillation t_c/100"] = C.rolling_resistance(mat, "sphere", "oscillation",
                                                             1 / 100)
    return out


@pytest.fixture(scope="module")
def readings():
    """{engine: {label: measured dict or refusal reason}} for ours and LIGGGHTS."""
    require_binary("liggghts")
    out = {}
    for name in ("ours", "liggghts"):
        mod = runner(name)
        sc = scenarios()
        todo = {k: s for k, s in sc.items() if mod.unsupported(s) is None}
        res = dict(zip(todo, mod.run_batch(list(todo.values()))))
        out[name] = {}
        for k, s in sc.items():
            if k not in todo:
                out[name][k] = mod.unsupported(s)
                continue
            assert "error" not in res[k], res[k].get("error")
            out[name][k] = O.measured(s, res[k])
    return out


@pytest.mark.parametrize("engine", ["ours", "liggghts"])
def test_rolling_resistance_closed_forms(readings, engine):
    checked = 0
    for k, s in scenarios().items():
        meas = readings[engine][k]
        if isinstance(meas, str):
            assert engine == "liggghts" and s.inertia == "disc" and "sphere inertia" in meas
            continue
        for q, (ref, _) in O.reference(s).items():
            err, _ = O.error(s, q, ref, meas[q])
            assert err < TOLERANCE.get(q, 0.01), (engine, k, q, meas[q], ref)
            checked += 1
    assert checked >= (9 if engine == "ours" else 5)


def test_ours_and_liggghts_epsd2_agree_to_1e_9(readings):
    for k, lg in readings["liggghts"].items():
        if isinstance(lg, str):
            continue
        for q, v in lg.items():
            ours = readings["ours"][k][q]
            assert abs(ours - v) <= 1e-9 * max(abs(ours), abs(v)) or (
                q == "incline_displacement_m" and abs(ours - v) < 1e-12 * C.base_material().radius_m), \
                (k, q, ours, v)


def test_yade_refuses_rolling_friction_naming_what_differs():
    mod = runner("yade")
    reason = mod.unsupported(scenarios()["sphere decel"])
    assert reason and "rolling_friction" in reason and "viscous" in reason and "epsd2" in reason


def test_the_stay_and_roll_inclines_straddle_tan_theta_equal_mu_r():
    sc = scenarios()
    stays, rolls = sc["sphere incline stays"], sc["sphere incline rolls"]
    mu_r = C.ROLLING_FRICTION
    assert math.tan(stays.params["angle_rad"]) < mu_r < math.tan(rolls.params["angle_rad"])
    assert stays.contact["particle_wall"]["rolling_friction"] == mu_r
