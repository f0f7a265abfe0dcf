"""postprocess.compare_paper on hand-made ensemble summaries and dip tables: rows, numbers and
verdicts."""
import numpy as np
import pandas as pd

from postprocess.compare_paper import comparison_rows
from postprocess.dip import dip_index, verdict
from postprocess.dip_power import bin_centres


def write_summary(root, variant, height_m, angle=20.0, n_pile=1000):
    d = root / variant
    d.mkdir(parents=True, exist_ok=True)
    pd.DataFrame([{"height_m_mean": height_m, "height_m_ci95": 0.001, "n_pile_mean": n_pile,
                   "angle_of_repose_deg_mean": angle, "angle_of_repose_deg_ci95": 1.0}]
                 ).to_csv(d / "summary.csv", index=False)


def write_dip(root, variant, apex_factor, scales=(1.0, 1.1, 1.2)):
    """Seeds proportional to one profile whose apex window is apex_factor of its flanks: D is
    1 - apex_factor exactly, with a CI of zero width."""
    x = bin_centres()
    f = np.where(np.abs(x) < 0.1, apex_factor, 1.0)
    table = pd.DataFrame([{"seed": i + 1, "x_over_L": xi, "force_N": s * fi}
                          for i, s in enumerate(scales) for xi, fi in zip(x, f)])
    res = dip_index(table)
    d = root / variant
    d.mkdir(parents=True, exist_ok=True)
    pd.DataFrame([{"label": variant, **res, "verdict": verdict(res)}]).to_csv(d / "dip.csv",
                                                                             index=False)
    table.to_csv(d / "dip_profile.csv", index=False)


def test_rows_compare_heights_dips_and_the_rain_control(tmp_path):
    write_summary(tmp_path, "mono_h27", 0.0243, angle=19.0)
    write_summary(tmp_path, "multi_h29", 0.0261)
    write_dip(tmp_path, "mono_h27", 0.97)
    write_dip(tmp_path, "multi_h29", 0.90)
    write_dip(tmp_path, "multi_h29_rain", 1.0)
    rows = comparison_rows(tmp_path).set_index("statement")
    h = rows.loc["mono pile height [mm] (1000 in pile)"]
    assert (h["paper"], h["ours"], h["verdict"]) == ("27", "24.3 +- 1.0", "-10 %")
    assert rows.loc["mono angle of repose [deg]", "verdict"] == "-1.0 deg"
    funnel = rows.loc["dip index D, multi, rising funnel (3 seeds)"]
    assert (funnel["ours"], funnel["verdict"]) == ("+0.100 [+0.100, +0.100]", "dip")
    assert rows.loc["dip index D, multi, rain control (3 seeds)", "verdict"] == "no dip"
    # a 3 % dip known exactly is a dip
    assert rows.loc["dip index D, mono, rising funnel (3 seeds)", "verdict"] == "dip"
    deeper = rows.loc["dip deeper for multi-sized (D multi - D mono)"]
    assert deeper["verdict"] == "multi deeper (beyond the CI)"
    assert deeper["ours"].startswith("+0.070 [")
    contrast = rows.loc["D, multi: rising funnel - rain control"]
    assert contrast["verdict"] == "funnel deeper: a dip (beyond the CI)"
    single = rows.loc["single runs with the paper's M shape (apex 5 % below both shoulders), "
                      "multi, rising funnel"]
    assert single["ours"] == "3 of 3"
    assert rows.loc["single runs with the paper's M shape (apex 5 % below both shoulders), "
                    "multi, rain control", "ours"] == "0 of 3"


def test_no_rain_control_no_contrast_row(tmp_path):
    write_summary(tmp_path, "multi_h29", 0.0261)
    write_dip(tmp_path, "multi_h29", 0.9)
    rows = comparison_rows(tmp_path)
    assert not rows["statement"].str.contains("rain").any()
