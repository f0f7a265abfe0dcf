"""The dip map (config/dip_map.yaml, workflow/rules/dip.smk, postprocess.dip_figures): what the
workflow would run, and the figure and verdict table from hand-made dip tables."""
import re

import numpy as np
import pandas as pd
import yaml

from conftest import ROOT
from postprocess.dip_figures import main as figures_main
from test_workflow import snakemake


def test_dip_map_runs_every_point_or_names_why_not(project_copy):
    """Each of the 20 points (4 series x 5 mu_r) is either a pile job of the dry run or a
    --left-out entry naming the scene field it needs (rolling resistance before its merge)."""
    spec = yaml.safe_load((ROOT / "config/dip_map.yaml").read_text())["dip_map"]
    # a dry run in a copy of the project (tests write nothing into the user's tree)
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile", "config/dip_map.yaml",
                  "--", "results/figures/ours/dip_map.png")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    assert len(spec["series"]) == 4 and spec["mu_r"] == [0.0, 0.05, 0.1, 0.2, 0.3]
    for label, names in spec["series"].items():
        for mu, name in zip(spec["mu_r"], names):
            runs = f"runs/ours/{name}/seed20" in out or f"results/tables/ours/{name}/dip.csv" in out
            left = re.search(rf"--left-out '{re.escape(label)}\|{mu}\|[^']*rolling_friction", out)
            assert runs != bool(left), (label, mu, name)
            if mu == 0:
                assert runs, name


def test_map_figure_and_verdicts_from_dip_tables(tmp_path):
    rows = {"a": (0.10, 0.04, 0.16, "dip"), "b": (0.00, -0.03, 0.03, "no dip"),
            "c": (0.02, -0.20, 0.25, "not resolved at this power")}
    points = []
    for name, (d, lo, hi, v) in rows.items():
        path = tmp_path / f"{name}.csv"
        pd.DataFrame([{"label": name, "D": d, "ci_low": lo, "ci_high": hi, "n_seeds": 20,
                       "verdict": v, "single_run_dips": 3, "single_run_dip_ci_low": 0.03,
                       "single_run_dip_ci_high": 0.38, "height_m_mean": 0.026,
                       "height_m_ci95": 0.001, "angle_of_repose_deg_mean": 19.0,
                       "angle_of_repose_deg_ci95": 0.5, "n_pile_mean": 1020}]).to_csv(path,
                                                                                 index=False)
        points += ["--point", f"funnel|{0.1 * len(points) / 2:g}|{path}"]
    stem = tmp_path / "map"
    md = tmp_path / "v.md"
    assert figures_main(["map", *points, "--left-out", "rain|0.3|needs rolling_friction",
                         "--out-stem", str(stem), "--verdicts-out", str(md)]) == 0
    assert (tmp_path / "map.png").stat().st_size > 10000
    text = md.read_text()
    assert "| funnel | 0 | 20 | +0.100 [+0.040, +0.160] | dip | 3 of 20 (3-38 %) |" in text
    assert "| rain | 0.3 | 0 | not run | needs rolling_friction |" in text
    assert len(pd.read_csv(tmp_path / "map.csv")) == 3
