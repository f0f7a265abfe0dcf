"""postprocess.compare_paper on hand-made ensemble summaries: rows, numbers and verdicts."""
import pandas as pd

from postprocess.compare_paper import comparison_rows, dip_verdict


def write_summary(root, variant, height_m, dip, dip_ci, angle=20.0, n_pile=1000):
    d = root / variant
    d.mkdir(parents=True)
    pd.DataFrame([{"height_m_mean": height_m, "height_m_ci95": 0.001, "n_pile_mean": n_pile,
                   "angle_of_repose_deg_mean": angle, "angle_of_repose_deg_ci95": 1.0,
                   "dip_ratio_mean_smoothed_mean": dip,
                   "dip_ratio_mean_smoothed_ci95": dip_ci}]).to_csv(d / "summary.csv", index=False)


def test_dip_verdict_needs_the_whole_ci_on_one_side_of_one():
    assert dip_verdict(0.90, 0.05) == "ratio < 1 beyond the CI"
    assert dip_verdict(1.10, 0.05) == "ratio > 1 beyond the CI"
    assert dip_verdict(0.97, 0.05) == "ratio = 1 within the CI"


def test_rows_compare_heights_dips_and_the_rain_control(tmp_path):
    write_summary(tmp_path, "mono_h27", 0.0243, 0.97, 0.05, angle=19.0)
    write_summary(tmp_path, "multi_h29", 0.0261, 0.90, 0.04)
    write_summary(tmp_path, "multi_h29_rain", 0.0250, 1.03, 0.03)
    rows = comparison_rows(tmp_path).set_index("statement")
    h = rows.loc["mono pile height [mm] (1000 in pile)"]
    assert (h["paper"], h["ours"], h["verdict"]) == ("27", "24.3 +- 1.0", "-10 %")
    assert rows.loc["mono angle of repose [deg]", "verdict"] == "-1.0 deg"
    assert rows.loc["apex / flank-peak force ratio, multi, rising funnel",
                    "verdict"] == "ratio < 1 beyond the CI"
    # mono - multi = 0.07 +- hypot(0.05, 0.04) = 0.064: multi deeper
    deeper = rows.loc["dip deeper for multi-sized (ratio mono - multi)"]
    assert (deeper["ours"], deeper["verdict"]) == ("0.070 +- 0.064", "multi deeper (beyond the CI)")
    # funnel - rain = -0.13 +- hypot(0.04, 0.03) = 0.05
    contrast = rows.loc["apex / flank ratio, multi: rising funnel - homogeneous rain"]
    assert (contrast["ours"], contrast["verdict"]) == ("-0.130 +- 0.050",
                                                       "funnel below rain: a dip (beyond the CI)")


def test_no_rain_control_no_contrast_row(tmp_path):
    write_summary(tmp_path, "multi_h29", 0.0261, 0.90, 0.04)
    rows = comparison_rows(tmp_path)
    assert not rows["statement"].str.contains("homogeneous rain").any()
