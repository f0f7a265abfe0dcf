"""Fig. 8 fits: through the origin, free line, power law, and the choice of the best."""
import math

import numpy as np
import pandas as pd
import pytest

from postprocess import fits
from postprocess.fits import compare_fits, fit_linear, fit_power, fit_proportional, predict


def test_proportional_fit_with_known_slope():
    # y = 2 x + e with sum(x e) = 0: the least-squares slope is exactly 2
    x = np.array([1.0, 2.0, 3.0, 4.0])
    e = 0.1 * np.array([1.0, -1.0, -1.0, 1.0])
    f = fit_proportional(x, 2 * x + e)
    assert f["a"] == pytest.approx(2.0, rel=1e-14)
    assert f["rss"] == pytest.approx(0.04)
    assert f["a_se"] == pytest.approx(math.sqrt(0.04 / 3 / 30.0))


def test_linear_fit_with_known_line():
    x = np.array([0.01, 0.02, 0.03, 0.04])
    f = fit_linear(x, 5e-5 + 0.02 * x)
    assert f["a"] == pytest.approx(5e-5, rel=1e-9)
    assert f["b"] == pytest.approx(0.02, rel=1e-12)


def test_power_fit_recovers_exponent():
    x = np.linspace(0.01, 0.03, 6)
    f = fit_power(x, 3e-3 * x ** 0.6)
    assert f["b"] == pytest.approx(0.6, rel=1e-6)
    assert f["a"] == pytest.approx(3e-3, rel=1e-5)


def test_best_fit_is_the_generating_model():
    x = np.linspace(0.005, 0.05, 10)
    wiggle = 1.0 + 1e-3 * np.array([1, -1] * 5)
    curved = compare_fits(x, 0.01 * x ** 0.5 * wiggle)
    assert curved.loc[curved["best"], "model"].item() == "power"
    assert curved.loc[curved["model"] == "power", "b"].item() == pytest.approx(0.5, abs=0.01)
    assert set(curved["criterion"]) == {"aicc"}
    straight = compare_fits(x, 0.02 * x * wiggle)
    assert straight.loc[straight["best"], "model"].item() == "proportional"
    row = straight[straight["model"] == "proportional"].iloc[0]
    assert predict(row, np.array([0.1])) == pytest.approx([0.002], rel=1e-3)
    assert row["r2"] > 0.999


def test_four_points_fall_back_to_aic():
    x = np.array([0.013, 0.017, 0.020, 0.027])
    f = compare_fits(x, 0.02 * x * np.array([1.01, 0.99, 1.0, 1.005]))
    assert set(f["criterion"]) == {"aic"} and f["best"].sum() == 1


def test_fits_need_points_and_positive_values():
    with pytest.raises(ValueError, match="at least 2"):
        compare_fits([0.01], [1.0])
    with pytest.raises(ValueError, match="positive"):
        fit_power(np.array([0.01, 0.02]), np.array([1.0, -1.0]))


def test_cli_fits_per_group(tmp_path):
    x = np.linspace(0.01, 0.03, 6)
    t = pd.DataFrame({"label": ["a"] * 6 + ["b"] * 6, "height_m": np.concatenate([x, x]),
                      "apex_force_N": np.concatenate([0.02 * x, 3e-3 * x ** 0.6])})
    t.to_csv(tmp_path / "t.csv", index=False)
    assert fits.main([str(tmp_path / "t.csv"), "--group", "label", "--out",
                      str(tmp_path / "f.csv")]) == 0
    out = pd.read_csv(tmp_path / "f.csv")
    assert len(out) == 6
    b = out[(out["group"] == "b") & (out["model"] == "power")]["b"].item()
    assert b == pytest.approx(0.6, rel=1e-6)
    assert fits.main([str(tmp_path / "t.csv"), "--y", "nope",
                      "--out", str(tmp_path / "g.csv")]) == 2
