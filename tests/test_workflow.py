"""The Snakemake workflow end to end on a tiny study (config/tiny_study.yaml), our engine.

Every workflow test runs in a copy of the project in a temporary directory (project_copy), so
that the user's runs/, results/, logs/ and .snakemake/ stay as they were."""
import os
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd


def snakemake(cwd, *args):
    exe = Path(sys.executable).with_name("snakemake")
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True,
                          env={"PATH": f"{exe.parent}:/usr/bin:/bin"})


def test_config_is_validated_before_any_job(project_copy):
    r = snakemake(project_copy, "-n", "--cores", "1", "--configfile", "config/tiny_study.yaml",
                  "--config", "engine=abaqus")
    assert r.returncode != 0
    assert "abaqus" in r.stdout + r.stderr


def test_tiny_study_runs_end_to_end(project_copy):
    root = project_copy
    gif = "results/animations/ours/tiny_n40_seed1.gif"
    r = snakemake(root, "all", gif, "--cores", "2", "--configfile", "config/tiny_study.yaml")
    assert r.returncode == 0, r.stderr[-3000:]
    # each pile's log has the engine's progress and the launcher's last word
    log = (root / "logs/run/ours/tiny_n80/seed1.log").read_text()
    assert "run written to runs/ours/tiny_n80/seed1" in log
    # every pile went through the pile worker (workflow/rules/run.smk, rundir/worker.py)
    assert "[worker] the pile's process:" in log
    from PIL import Image
    with Image.open(root / gif) as film:
        assert film.n_frames >= 10
    figs = root / "results/figures/ours"
    for name in ("tiny_profiles", "tiny_apex_vs_height"):
        assert (figs / f"{name}.png").stat().st_size > 0 and (figs / f"{name}.pdf").is_file()
    summary = pd.read_csv(root / "results/tables/ours/tiny_n80/summary.csv")
    assert summary["n_runs"].iloc[0] == 2
    # the bigger pile is taller, and every pile carries its weight on the base
    h40 = pd.read_csv(root / "results/tables/ours/tiny_n40/summary.csv")["height_m_mean"].iloc[0]
    assert summary["height_m_mean"].iloc[0] > h40
    runs = pd.read_csv(root / "results/tables/ours/tiny_n80/runs.csv")
    # one instant of a creeping 40-80 particle heap (overdamped dashpots, no rolling
    # resistance): measured 0.960-1.000 of the weight on these piles (tiny_n40 seed 2 the
    # farthest); the exact balance (base load = net contact force) is test_engine_adapter's
    assert ((runs["weight_balance"] - 1).abs() < 0.05).all()
    fits = pd.read_csv(figs / "tiny_apex_vs_height_fits.csv")
    assert set(fits["model"]) >= {"proportional", "linear", "power"}
    # the HTML report holds every figure with the caption the config gives it
    report = root / "results/tiny_report.html"
    r = snakemake(root, "--configfile", "config/tiny_study.yaml", "--report", str(report))
    assert r.returncode == 0, r.stderr[-3000:]
    html = report.read_text()
    for caption in ("Tiny study: base normal-force profiles of 40 and 80 particle piles",
                    "Tiny study: force under the apex against pile height"):
        assert caption in html
    for name in ("tiny_profiles.png", "tiny_apex_vs_height.png"):
        assert name in html
    # a clone or a checkout gives the code and scenes new times, not new contents: the study
    # stays up to date (the rules depend on content fingerprints, rundir/fingerprint.py)
    sources = [p for d in ("engine", "scene", "geometry", "rundir", "postprocess", "config/scenes")
               for p in (root / d).iterdir() if p.suffix in (".py", ".yaml")]
    now = time.time()
    for p in sources:
        os.utime(p, (now, now))
    r = snakemake(root, "-n", "--cores", "1", "--configfile", "config/tiny_study.yaml")
    assert r.returncode == 0, r.stderr[-3000:]
    assert "Nothing to be done" in r.stdout + r.stderr, (r.stdout + r.stderr)[-3000:]
    # nor does an edit of the archive of finished runs (it computes nothing of a pile)
    with open(root / "rundir/archive.py", "a") as f:
        f.write("# an edit\n")
    r = snakemake(root, "-n", "--cores", "1", "--configfile", "config/tiny_study.yaml")
    assert "Nothing to be done" in r.stdout + r.stderr, (r.stdout + r.stderr)[-3000:]


def test_a_config_override_alone_keeps_the_default_study(project_copy):
    """`snakemake --config engine=liggghts` is the default study on LIGGGHTS (README, "Running a study"), not an
    empty config."""
    r = snakemake(project_copy, "-n", "--cores", "1", "--config", "engine=liggghts")
    assert r.returncode == 0, r.stderr[-3000:]
    assert "runs/liggghts/mono_h27/seed1" in r.stdout + r.stderr
    assert "runs/ours/" not in r.stdout + r.stderr


def test_engine_numerics_sets_the_scheme_its_sweeps_and_dt_of_every_pile(project_copy, tmp_path):
    """engine_numerics (dashpot, dashpot_sweeps, dt_bound_fraction) reaches each pile's command:
    the onset scheme, 3 sweeps, and 0.4 of the smoke scene's onset bound (5.27916e-05 s, the
    pair tangential spring's 2/omega: 2.11166e-05 s)."""
    overlay = tmp_path / "fast.yaml"
    overlay.write_text("engine_numerics:\n  ours: {dashpot: implicit_onset, dashpot_sweeps: 3, "
                       "dt_bound_fraction: 0.4}\n")
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile",
                  "config/tiny_study.yaml", str(overlay))
    assert r.returncode == 0, r.stderr[-3000:]
    cmds = [line for line in (r.stdout + r.stderr).splitlines() if "rundir.submit" in line]
    assert cmds, (r.stdout + r.stderr)[-3000:]
    for c in cmds:
        assert "--set numerics.dashpot=implicit_onset --set numerics.dashpot_sweeps=3 " \
               "--set numerics.dt_s=2.11166e-05" in c, c
    bad = tmp_path / "bad.yaml"
    bad.write_text("engine_numerics:\n  ours: {dashpot_sweeps: 0}\n")
    r = snakemake(project_copy, "-n", "--cores", "1", "--configfile", "config/tiny_study.yaml",
                  str(bad))
    assert r.returncode != 0 and "dashpot_sweeps" in r.stdout + r.stderr


def test_the_answer_config_plans_its_verdict_table_from_every_point(project_copy, tmp_path):
    """config/dip_answer.yaml over config/dip_map.yaml: one dip_answer job whose command reads
    the funnel and rain profile of each of its five points, the piles at the implicit scheme; a
    point naming an unknown variant is refused before any job."""
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile",
                  "config/dip_map.yaml", "config/dip_answer.yaml", "--",
                  "results/ours/dip_answer/verdicts.csv")
    assert r.returncode == 0, r.stderr[-3000:]
    out = r.stdout + r.stderr
    cmd = [line for line in out.splitlines() if "postprocess.dip_answer" in line]
    assert len(cmd) == 1 and cmd[0].count("--point") == 5, cmd
    assert "10000|0.3|results/tables/ours/xl_funnel_multi_mur0p3/dip_profile.csv|" \
           "results/tables/ours/xl_rain_multi_mur0p3/dip_profile.csv|" \
           "results/tables/ours/xl_funnel_multi_mur0p3/dip.csv|" \
           "results/tables/ours/xl_rain_multi_mur0p3/dip.csv" in cmd[0]
    piles = [line for line in out.splitlines() if "rundir.submit" in line]
    # 0.1 of the multi-sized grains' implicit bound (the pair tangential spring's 5.4e-5 s)
    assert piles and all("--set numerics.dashpot=implicit " in p and
                         "--set numerics.dt_s=5.39942e-06 " in p for p in piles)
    bad = tmp_path / "bad.yaml"
    bad.write_text("dip_answer:\n  points:\n    - [1000, 0.3, no_such_variant, map_rain_multi_mur0p3]\n")
    r = snakemake(project_copy, "-n", "--cores", "1", "--configfile", "config/dip_map.yaml",
                  "config/dip_answer.yaml", str(bad), "--", "results/ours/dip_answer/verdicts.csv")
    assert r.returncode != 0 and "no_such_variant" in r.stdout + r.stderr


def test_the_shape_config_plans_its_shape_table_from_every_ensemble(project_copy, tmp_path):
    """config/clump_piles.yaml: one shape_study job reading the dip and profile tables of each
    of its six ensembles, the clump piles on the implicit scheme at their own bound; an
    ensemble naming an unknown variant is refused before any job."""
    r = snakemake(project_copy, "-n", "-p", "--cores", "1", "--configfile",
                  "config/clump_piles.yaml", "--", "results/ours/shape_study/shapes.csv")
    assert r.returncode == 0, r.stderr[-3000:]
    out = r.stdout + r.stderr
    cmd = [line for line in out.splitlines() if "postprocess.shape_study" in line]
    assert len(cmd) == 1 and cmd[0].count("--ensemble") == 6, cmd
    assert "rain control|pentagons|results/tables/ours/shape_rain_pentagon/dip.csv|" \
           "results/tables/ours/shape_rain_pentagon/dip_profile.csv" in cmd[0]
    piles = [line for line in out.splitlines() if "rundir.submit" in line and "pentagon" in line]
    assert piles and all("--set numerics.dashpot=implicit " in p for p in piles)
    bad = tmp_path / "bad.yaml"
    bad.write_text("shape_study:\n  ensembles:\n    - [rising funnel, round, shape_funnel_disc]\n"
                   "    - [rising funnel, squares, no_such_variant]\n")
    r = snakemake(project_copy, "-n", "--cores", "1", "--configfile", "config/clump_piles.yaml",
                  str(bad), "--", "results/ours/shape_study/shapes.csv")
    assert r.returncode != 0 and "no_such_variant" in r.stdout + r.stderr
