"""The verdict over several speed-error studies (validation/speed_error/verdict.py): exact small
cases, and the noise-floor rule calibrated on a null (two ensembles drawn from one
distribution) with its false-positive rate and its power."""
import math

import numpy as np
import pandas as pd
import pytest

from validation.speed_error.verdict import (holm_adjusted, main, null_draws,
                                            p_value, setting_rows)


def test_an_error_at_its_noise_floor_has_p_0_05():
    assert p_value(0.2, 0.2) == pytest.approx(0.05, abs=1e-12)
    assert p_value(0.2, 0.2, dof=9) == pytest.approx(0.05, abs=1e-12)
    # twice the floor: t = 2 x 2.262 = 4.52 at 9 dof, p = 0.00145 (normal: z = 3.92, 8.9e-5)
    assert p_value(0.4, 0.2, dof=9) == pytest.approx(0.00145, rel=0.02)
    assert p_value(0.0, 0.2) == 1.0
    assert math.isnan(p_value(float("nan"), 0.2))


def test_holm_adjusts_step_down_and_keeps_the_order():
    # sorted 0.01, 0.03, 0.04: 3 x 0.01 = 0.03; 2 x 0.03 = 0.06; 1 x 0.04 = 0.04 -> max 0.06
    assert holm_adjusted([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    out = holm_adjusted([float("nan"), 0.5])
    assert math.isnan(out[0]) and out[1] == 0.5


null_exceedances = null_draws


def test_the_noise_floor_rule_is_right_5_percent_of_the_time_on_a_null_and_has_power():
    """Ensembles of 10 against 10 (a phase of the dip-pile studies): on a null the rule says
    "above noise" about 5 % of the time; against a shift of one standard deviation about 56 %
    of the time (the power of a two-sample t test with 10 + 10 at 5 %)."""
    rng = np.random.default_rng(3)
    err, hw = null_exceedances(rng, 10, 10)
    fpr = float(np.mean(err > hw))
    assert 0.04 <= fpr <= 0.062, fpr
    err, hw = null_exceedances(rng, 10, 10, shift_sd=1.0)
    power = float(np.mean(err > hw))
    assert 0.48 <= power <= 0.64, power


def test_holm_over_many_null_tests_keeps_the_family_wise_rate_near_5_percent():
    """36 null tests (9 quantities x 4 piles): the raw rule flags at least one in most
    families; Holm's step-down over them flags one in about 5 %."""
    rng = np.random.default_rng(5)
    families, raw, holm = 600, 0, 0
    for _ in range(families):
        err, hw = null_exceedances(rng, 10, 10, draws=36)
        ps = [p_value(e, h, dof=9) for e, h in zip(err, hw)]
        raw += any(e > h for e, h in zip(err, hw))
        holm += any(p < 0.05 for p in holm_adjusted(ps))
    assert raw / families > 0.7
    assert holm / families <= 0.09, holm / families


def table(errors):
    rows = []
    for q, (err, noise) in errors.items():
        rows.append({"setting": "fast", "engine": "ours", "quantity": q, "error": err,
                     "noise_floor": noise, "n_ok": 10, "n_runs": 10, "failures": None,
                     "step_ratio_vs_reference": 20.0})
    return pd.DataFrame(rows)


def test_a_quantity_far_above_noise_makes_the_setting_differ_and_one_at_the_floor_does_not():
    tables = {"funnel": table({"height_m": (0.30, 0.05), "dip_index_D": (0.01, 0.1)}),
              "rain": table({"height_m": (0.051, 0.05), "dip_index_D": (0.0, 0.1)})}
    rows, overall = setting_rows(tables, ["fast"])
    by = {r["pile"]: r for r in rows}
    assert by["funnel"]["verdict"] == "differs: pile height"
    assert by["rain"]["verdict"] == "within noise"          # p 0.047 x 3 after Holm
    assert by["rain"]["above_noise"] == "pile height 5.1 (5)"
    assert overall[0]["verdict"] == "differs: funnel: pile height"
    assert overall[0]["above_noise"].startswith("2 of 4 above noise")
    with pytest.raises(ValueError, match="no setting 'slow'"):
        setting_rows(tables, ["slow"])


def test_the_calibration_command_writes_its_table(tmp_path):
    out = tmp_path / "cal.csv"
    assert main(["--calibrate", "--out", str(out)]) == 0
    cal = pd.read_csv(out)
    assert len(cal) == 5
    holm = cal[cal["case"].str.contains("Holm")]["rate"].iloc[0]
    assert holm <= 0.09
    assert main(["--out", str(tmp_path / "x.csv")]) == 2
