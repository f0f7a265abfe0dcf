"""The dip map (config/dip_map.yaml, workflow/rules/dip.smk, postprocess.dip_figures): what the
workflow would run, and the figure and verdict table from hand-made dip tables."""
import re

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
    # the same table as CSV for the docs: the cells as read, D and its CI as numbers after them
    shown = tmp_path / "v.csv"
    assert figures_main(["map", *points, "--left-out", "rain|0.3|needs rolling_friction",
                         "--out-stem", str(stem), "--verdicts-out", str(md),
                         "--verdicts-table", str(shown)]) == 0
    t = pd.read_csv(shown, dtype=str, keep_default_na=False)
    assert list(t.columns[-3:]) == ["D", "ci_low", "ci_high"]
    assert t.iloc[0][["series", "mu_r", "D [95 % CI]", "verdict", "D"]].tolist() == [
        "funnel", "0", "+0.100 [+0.040, +0.160]", "dip", "0.1"]
    assert t.iloc[-1][["series", "D [95 % CI]", "verdict", "D"]].tolist() == [
        "rain", "not run", "needs rolling_friction", ""]
    # the markdown is that table's cells
    assert text.splitlines()[0] == "| " + " | ".join(t.columns[:-3]) + " |"


def test_key_points_run_both_engines_with_sphere_inertia_and_compare_their_dips(project_copy):
    """config/dip_key_points.yaml: the map's mu_r = 0.3 multi funnel pile and its rain control on
    ours and on LIGGGHTS (funnel 12 seeds tried on each, each engine's clogged seed a failure
    record of that engine only; rain 10; sphere inertia on both, ours at the fast setting), with
    a D comparison of each over the paired seeds and ours' funnel - rain."""
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile",
                  "config/dip_key_points.yaml")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    for engine, clogged, other in (("ours", 2, 9), ("liggghts", 9, 2)):
        assert f"runs/{engine}/key_funnel_multi_mur0p3/seed12" in out
        assert f"runs/{engine}/key_funnel_multi_mur0p3/seed{clogged} " not in out
        assert f"runs/failed/{engine}/key_funnel_multi_mur0p3/seed{clogged} " in out
        assert f"runs/{engine}/key_funnel_multi_mur0p3/seed{other} " in out
        assert f"runs/{engine}/key_rain_multi_mur0p3/seed10" in out
    for v in ("key_funnel_multi_mur0p3", "key_rain_multi_mur0p3"):
        assert f"results/engines/{v}/dip_engines.csv" in out
    assert "results/ours/dip_conditions/key_sphere.csv" in out
    piles = [ln for ln in out.splitlines() if "python -m rundir.submit" in ln]
    assert len(piles) == 44
    assert all("particles.inertia=sphere" in ln for ln in piles)
    assert all("rolling_friction=0.3" in ln for ln in piles)
    ours = [ln for ln in piles if "--engine ours" in ln]
    assert len(ours) == 22 and all("numerics.dashpot=implicit" in ln for ln in ours)
    assert not any("numerics.dashpot=implicit" in ln for ln in piles if "--engine liggghts" in ln)


def test_dip_map_draws_force_chains_at_the_funnel_series_extremes(project_copy):
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile", "config/dip_map.yaml",
                  "--", "results/figures/ours/dip_chains.png")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    line = next(ln for ln in out.splitlines() if "postprocess.dip_figures chains" in ln)
    assert "'funnel, multi, mu_r = 0|results/tables/ours/map_funnel_multi_mur0/dip_profile.csv|runs/ours/map_funnel_multi_mur0'" in line
    assert "'funnel, multi, mu_r = 0.3|results/tables/ours/map_funnel_multi_mur0p3/dip_profile.csv|runs/ours/map_funnel_multi_mur0p3'" in line


def test_dip_conditions_compare_the_map_point_with_one_condition_changed(project_copy):
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile", "config/dip_map.yaml",
                  "--", "results/ours/dip_conditions/grain_friction.csv")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    assert "contact.particle_particle.friction=0.5" in out
    line = next(ln for ln in out.splitlines() if "postprocess.dip_compare" in ln)
    assert ("--profile 'funnel, grain friction 1.0 (the map)=results/tables/ours/map_funnel_multi_mur0p3/dip_profile.csv' "
            "--profile 'funnel, grain friction 0.5=results/tables/ours/cond_funnel_multi_mur0p3_mu0p5/dip_profile.csv'") in line
    assert "--out-table results/ours/dip_conditions/grain_friction.table.csv" in line


def test_every_condition_in_one_table_for_the_docs(project_copy):
    """results/ours/dip_conditions.csv stacks each condition's table as read, one row per
    condition named by it; the frictionless base, which holds no pile, is no condition."""
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile", "config/dip_map.yaml",
                  "--", "results/ours/dip_conditions.csv")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    line = next(ln for ln in out.splitlines() if "stack_tables.py" in ln)
    names = re.findall(r"--table '?(\w+)=results/ours/dip_conditions/(\w+)\.table\.csv", line)
    assert [a for a, b in names] == ["sphere_funnel_rain", "inertia_funnel", "inertia_rain",
                                     "grain_friction"]
    assert all(a == b for a, b in names) and "--column condition" in line
    assert "wallmu0" not in line


def test_the_map_contrasts_funnel_and_rain_at_each_mu_r_both_ran(project_copy):
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile", "config/dip_map.yaml",
                  "config/dip_map_quick.yaml", "--", "results/ours/dip_map_contrasts.csv")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    line = next(ln for ln in out.splitlines() if "postprocess.dip_compare --pair" in ln)
    # the quick overlay runs multi at mu_r 0 and 0.3: two multi contrasts, no mono one
    assert line.count("--pair") == 2 and "mono" not in line
    assert ("'funnel - rain, multi|0.3|results/tables/ours/map_funnel_multi_mur0p3/dip_profile.csv|"
            "results/tables/ours/map_rain_multi_mur0p3/dip_profile.csv'") in line


def test_run_only_points_name_the_points_that_run(project_copy):
    (project_copy / "config/points.yaml").write_text(
        'dip_map:\n  run_only:\n    points: [["funnel, multi", 0.1], ["rain, mono", 0.3]]\n')
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile", "config/dip_map.yaml",
                  "config/points.yaml", "--", "results/figures/ours/dip_map.png")
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    line = next(ln for ln in out.splitlines() if "postprocess.dip_figures map" in ln)
    assert re.findall(r"--point '([^|]*\|[^|]*)\|", line) == ["funnel, multi|0.1", "rain, mono|0.3"]
    assert line.count("--left-out") == 18


def test_map_figure_from_a_verdict_table(tmp_path):
    """map-table draws the map from the docs' verdict table (series, mu_r, seeds, D and its CI);
    a table without the CI columns is refused in one line."""
    table = tmp_path / "map.csv"
    pd.DataFrame({"series": ["funnel, multi", "funnel, multi", "rain, multi"],
                  "mu_r": [0.0, 0.3, 0.0], "seeds": [20, 20, 20], "D": [-0.07, 0.05, -0.06],
                  "ci_low": [-0.16, -0.05, -0.14], "ci_high": [0.02, 0.15, 0.01]}).to_csv(table, index=False)
    assert figures_main(["map-table", str(table), "--out-stem", str(tmp_path / "m")]) == 0
    assert (tmp_path / "m.png").stat().st_size > 10000 and (tmp_path / "m.pdf").is_file()
    pd.DataFrame({"series": ["a"], "mu_r": [0.0], "seeds": [5], "D": [0.1]}).to_csv(table, index=False)
    assert figures_main(["map-table", str(table), "--out-stem", str(tmp_path / "n")]) == 2
    assert not (tmp_path / "n.png").exists()
