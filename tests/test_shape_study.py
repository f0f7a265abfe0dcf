"""Grain shape against the pile (postprocess.shape_study): hand-computed ensembles."""
import math

import pandas as pd
import pytest
from scipy import stats

from postprocess.shape_study import (construction_contrasts, main, parse_ensemble, shape_table,
                                     welch_difference)
from tests.test_dip_compare import notched, table_of


def ensemble(depths):
    return table_of({k + 1: notched(d, 1.0 + 0.1 * k) for k, d in enumerate(depths)})


def dip_row(d, lo, hi, n, angle, angle_ci, verdict="dip"):
    return pd.DataFrame([{"D": d, "ci_low": lo, "ci_high": hi, "n_seeds": n, "verdict": verdict,
                          "angle_of_repose_deg_mean": angle, "angle_of_repose_deg_ci95": angle_ci,
                          "height_m_mean": 0.03, "height_m_ci95": 0.001, "single_run_dips": 1,
                          "n_seeds_tried": n + 1, "n_failed": 1}])


def test_each_shape_gets_its_difference_from_its_constructions_first_shape():
    flat, dipped = ensemble([0.0, 0.0, 0.0, 0.0]), ensemble([0.2, 0.2, 0.2, 0.2])
    df = shape_table([
        ("rising funnel", "round", dip_row(0.0, -0.01, 0.01, 4, 22.0, 1.0, "no dip"), flat),
        ("rising funnel", "pentagons", dip_row(0.2, 0.19, 0.21, 4, 30.0, 1.0), dipped),
        ("rain control", "round", dip_row(0.2, 0.19, 0.21, 4, 21.0, 1.0), dipped),
        ("rain control", "pentagons", dip_row(0.2, 0.19, 0.21, 4, 21.0, 1.0), dipped)])
    assert list(df["D_minus_ref_verdict"]) == ["reference", "differ", "reference",
                                               "no difference resolved"]
    # every seed of the pentagons is 0.2 low at the apex, of the round grains flat: D - D = 0.2
    # on every bootstrap draw
    pent = df.iloc[1]
    assert pent["D_minus_ref"] == pytest.approx(0.2, abs=1e-12)
    assert pent["D_minus_ref_ci_low"] == pytest.approx(0.2, abs=1e-12)
    assert pent["angle_minus_ref_deg"] == pytest.approx(8.0)
    assert df.iloc[3]["D_minus_ref"] == pytest.approx(0.0, abs=1e-12)
    assert df.iloc[3]["reference"] == "round"
    assert pent["D [95 % CI]"] == "+0.200 [+0.190, +0.210]"
    assert pent["height [mm]"] == "30.0 +- 1.0"
    assert pent["seeds failed of tried"] == "1 of 5"
    assert (pent["D - D(round) [95 % CI]"], pent["against round"]) == ("+0.200 [+0.200, +0.200]", "differ")


def test_welch_interval_of_two_equal_ensembles_is_the_pooled_t_interval():
    t3 = stats.t.ppf(0.975, 3)
    # each: n = 4, standard error 1 (half width t3); Welch dof = (1 + 1)^2 / (1/3 + 1/3) = 6
    d, half = welch_difference(5.0, t3, 4, 2.0, t3, 4)
    assert d == 3.0
    assert half == pytest.approx(stats.t.ppf(0.975, 6) * math.sqrt(2.0), rel=1e-12)
    assert math.isnan(welch_difference(5.0, t3, 1, 2.0, t3, 4)[1])


def test_the_command_writes_table_markdown_and_figure_and_refuses_a_bad_ensemble(tmp_path, capsys):
    paths = {}
    for name, depths, row in (("disc", [0.0, 0.02, -0.02, 0.01], dip_row(0.0, -0.02, 0.02, 4, 22, 1, "no dip")),
                              ("pent", [0.2, 0.3, 0.25, 0.35], dip_row(0.27, 0.2, 0.33, 4, 28, 1))):
        paths[name] = (tmp_path / f"{name}_dip.csv", tmp_path / f"{name}_profile.csv")
        row.to_csv(paths[name][0], index=False)
        ensemble(depths).to_csv(paths[name][1], index=False)
    args = []
    for c in ("rising funnel", "rain control"):
        for s, key in (("round grains", "disc"), ("pentagons", "pent")):
            args += ["--ensemble", f"{c}|{s}|{paths[key][0]}|{paths[key][1]}"]
    out = tmp_path / "s.csv"
    assert main(args + ["--out", str(out), "--out-md", str(tmp_path / "s.md"),
                        "--contrasts-out", str(tmp_path / "c.csv"),
                        "--figure-stem", str(tmp_path / "s")]) == 0
    assert list(pd.read_csv(tmp_path / "c.csv")["shape"]) == ["round grains", "pentagons"]
    assert len(pd.read_csv(out)) == 4
    assert (tmp_path / "s.png").stat().st_size > 0
    assert "| rain control | pentagons | 4 |" in (tmp_path / "s.md").read_text()
    bad = tmp_path / "bad.csv"
    pd.DataFrame([{"D": 0.1}]).to_csv(bad, index=False)
    assert main(["--ensemble", f"rising funnel|round|{bad}|{paths['disc'][1]}",
                 "--out", str(tmp_path / "w.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "dip table lacks" in err
    assert not (tmp_path / "w.csv").exists()
    with pytest.raises(ValueError, match="CONSTRUCTION"):
        parse_ensemble("rising funnel|round|d.csv")


def test_a_construction_of_one_shape_is_set_against_nothing():
    flat = ensemble([0.0, 0.0, 0.0, 0.0])
    df = shape_table([
        ("rising funnel", "round", dip_row(0.0, -0.01, 0.01, 4, 22.0, 1.0, "no dip"), flat),
        ("rising funnel", "pentagons", dip_row(0.0, -0.01, 0.01, 4, 26.0, 1.0, "no dip"), flat),
        ("rising funnel, N 5000", "pentagons", dip_row(0.1, -0.2, 0.3, 2, 27.0, 3.0,
                                                       "not resolved at this power"), flat)])
    big = df.iloc[2]
    assert big["D - D(round) [95 % CI]"] == "no round grains at this construction"
    assert math.isnan(big["D_minus_ref"]) and math.isnan(big["angle_minus_ref_deg"])
    assert df.iloc[0]["D - D(round) [95 % CI]"] == "reference"


def test_each_shape_built_both_ways_gets_first_construction_minus_the_other():
    flat, dipped = ensemble([0.0, 0.0, 0.0, 0.0]), ensemble([0.2, 0.2, 0.2, 0.2])
    row = dip_row(0.0, -0.01, 0.01, 4, 22.0, 1.0)
    c = construction_contrasts([("rising funnel", "round", row, flat),
                                ("rising funnel", "pentagons", row, dipped),
                                ("rain control", "pentagons", row, flat)])
    assert len(c) == 1                                   # round grains are not rained here
    r = c.iloc[0]
    assert (r["contrast"], r["shape"], r["verdict"]) == ("rising funnel - rain control",
                                                         "pentagons", "differ")
    assert r["D_difference"] == pytest.approx(0.2, abs=1e-12)
    assert r["D(a) - D(b) [95 % CI]"] == "+0.200 [+0.200, +0.200]"
