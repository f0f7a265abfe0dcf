"""Speed against error on the smoke pile: runs, table, Pareto figure, fast presets.

    python -m validation.speed_error study --out results/speed_error      # run what is missing,
                                                                           # then analyse
    python -m validation.speed_error study --out results/speed_error --no-run
    python -m validation.speed_error study ... --settings dt_0.90,end_1e-8 --engines ours --jobs 2
    python -m validation.speed_error run --setting dt_0.90 --engine ours --seed 11 --out DIR
    python -m validation.speed_error analyse --runs runs/speed_error --out results/speed_error
    python -m validation.speed_error preset --setting joint_k0.01_dt0.9 \
        --base config/scenes/paper_mono.yaml --name fast_mono \
        --table results/speed_error/speed_error.csv --out config/scenes/fast_mono.yaml

The study is validation/speed_error/study.yaml (--study to use another).  Output of analyse:
speed_error.csv (one row per setting x engine x quantity), speed_error.md (the same, one line per
setting), pareto.png / pareto.pdf, runs.csv (one row per run).  Exit 2 on bad input.
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from scene.load import SceneError, load_scene
from validation.speed_error.compare import LABELS, QUANTITIES
from validation.speed_error.figures import pareto_figure
from validation.speed_error.settings import full_knobs, setting_overrides
from validation.speed_error.study import (DEFAULT_RUNS, ENGINES, STUDY_FILE, ROOT, analyse,
                                          cheapest_below_noise, first_seeds, knobs_of,
                                          load_study, run_dir,
                                          run_one, runs_of, scene_path)


def cmd_run(args):
    study = load_study(args.study)
    res = run_one(study, args.setting, args.engine, args.seed, args.out)
    print(f"{args.setting} {args.engine} seed {args.seed}: {res['status']}"
          f"{' (' + res['reason'] + ')' if res['reason'] else ''}, wall {res['wall_time_s']:.1f} s,"
          f" cpu {res['cpu_time_s']:.1f} s")
    # the last line carries the run's costs to the study command that started this process
    print(COST_PREFIX + json.dumps(res), flush=True)
    return 0


COST_PREFIX = "cost: "


def costs_in_output(text):
    """The cost records a `run` process printed (its lines starting with COST_PREFIX)."""
    return [json.loads(line[len(COST_PREFIX):]) for line in text.splitlines()
            if line.startswith(COST_PREFIX)]


def missing_runs(study, runs_root, settings, engines):
    todo = []
    for name in settings:
        for engine, seed in runs_of(study, name, engines):
            d = run_dir(runs_root, name, engine, seed)
            if not (d / "run.json").is_file():
                todo.append((name, engine, seed, d))
    return todo


def log_cost(runs_root, res):
    """Append one run's costs to RUNS/costs.csv (the study's CPU budget)."""
    path = Path(runs_root) / "costs.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame([res]).to_csv(path, mode="a", header=not path.is_file(), index=False)


def run_missing(study_path, todo, runs_root, jobs):
    """Run each missing pile: in this process one after the other (imports and JIT loading
    once), or with jobs = 2 in two worker processes."""
    if jobs == 1:
        study = load_study(study_path)
        for name, engine, seed, d in todo:
            res = run_one(study, name, engine, seed, d)
            log_cost(runs_root, res)
            print(f"{name} {engine} seed {seed}: {res['status']} "
                  f"{res['reason'] or ''} wall {res['wall_time_s']:.1f} s, "
                  f"cpu {res['cpu_time_s']:.1f} s", flush=True)
        return
    running = []

    def finish(p, item):
        out, _ = p.communicate()
        for res in costs_in_output(out):
            log_cost(runs_root, res)
        sys.stdout.write("".join(line + "\n" for line in out.splitlines()
                                 if not line.startswith(COST_PREFIX)))
        if p.returncode != 0:
            print(f"error: run {item[:3]} exited {p.returncode}", file=sys.stderr)

    for item in todo:
        name, engine, seed, d = item
        cmd = [sys.executable, "-m", "validation.speed_error", "run", "--study", str(study_path),
               "--setting", name, "--engine", engine, "--seed", str(seed), "--out", str(d)]
        running.append((subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, text=True),
                        item))
        while len(running) >= jobs:
            p, it = running.pop(0)
            finish(p, it)
    for p, it in running:
        finish(p, it)


def fmt_pct(x):
    return "n/a" if not np.isfinite(x) else f"{100 * x:.2g}"


def markdown(table, cheapest):
    lines = ["| setting | engine | ok/runs | dt [s] | wall [s] | speed-up (wall) | speed-up "
             "(particle-steps) | max overlap [% d] | "
             + " | ".join(LABELS[q] + " err % (noise %)" for q in QUANTITIES) + " |",
             "|" + "---|" * (8 + len(QUANTITIES))]
    for (name, engine), g in table.groupby(["setting", "engine"], sort=False):
        r0 = g.iloc[0]
        cells = []
        for q in QUANTITIES:
            r = g[g["quantity"] == q].iloc[0]
            flag = "" if r["below_noise"] in (True, None) or r["below_noise"] != r["below_noise"] \
                else " **above**"
            cells.append(f"{fmt_pct(r['error'])} ({fmt_pct(r['noise_floor'])}){flag}")
        fail = f" ({r0['failures']})" if r0["n_failed"] else ""
        lines.append(f"| {name} | {engine} | {r0['n_ok']}/{r0['n_runs']}{fail} | {r0['dt_s']:.3g} | "
                     f"{r0['wall_time_s_mean']:.3g} | {r0['speedup_vs_reference']:.3g} | "
                     f"{r0['step_ratio_vs_reference']:.3g} | "
                     f"{100 * r0['max_overlap_fraction_d']:.2g} | " + " | ".join(cells) + " |")
    lines += ["", "Errors relative to the reference ensemble; noise floor = 95 % CI half width of "
              "the difference of the two ensemble means; **above**: error above its noise floor.",
              "", "Cheapest settings of ours with every error below noise (the clog rate among them), no failure but clogs, and "
              "overlaps below 1 % of d: " + (", ".join(cheapest) or "none")]
    return "\n".join(lines) + "\n"


def write_analysis(study, runs_root, out, engines):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table, recs = analyse(study, runs_root, engines)
    table.to_csv(out / "speed_error.csv", index=False)
    recs.to_csv(out / "runs.csv", index=False)
    cheapest = cheapest_below_noise(table)
    (out / "speed_error.md").write_text(markdown(table, cheapest))
    ref = table[(table["setting"] == study["reference"]) & (table["engine"] == "ours")].iloc[0]
    n_ref = int(ref["n_ok"])
    pareto_figure(table, float(ref["wall_time_s_mean"]), str(out / "pareto"),
                  f"{Path(study['scene']).stem}: error against the reference ({n_ref} seeds, "
                  f"dt {ref['dt_s']:.3g} s, {ref['wall_time_s_mean']:.3g} s per pile on ours) "
                  f"vs wall time")
    print((out / "speed_error.md").read_text())
    return table


def cmd_study(args):
    study = first_seeds(load_study(args.study), args.first_seeds)
    settings = args.settings.split(",") if args.settings else list(study["settings"])
    unknown = [s for s in settings if s not in study["settings"]]
    if unknown:
        print(f"error: unknown settings {unknown}", file=sys.stderr)
        return 2
    engines = args.engines.split(",")
    if not args.no_run:
        todo = missing_runs(study, args.runs, settings, engines)
        print(f"{len(todo)} runs to do")
        run_missing(args.study, todo, args.runs, max(1, min(args.jobs, 2)))
    write_analysis(study, args.runs, args.out, ENGINES)
    return 0


def cmd_analyse(args):
    write_analysis(first_seeds(load_study(args.study), args.first_seeds), args.runs, args.out,
                   ENGINES)
    return 0


def preset_scene(study, setting, base_path, name):
    """The base scene under the setting's knobs: dt at the same fraction of the base's own
    bound, the same stiffness scale and damping model, the end threshold scaled by the same
    factor as in the study scene."""
    knobs = full_knobs(knobs_of(study, setting))
    base = load_scene(base_path)
    if knobs["ke_threshold_J"] is not None:
        study_scene = load_scene(scene_path(study))
        factor = knobs["ke_threshold_J"] / study_scene["end"]["kinetic_energy_per_particle_J"]
        knobs["ke_threshold_J"] = float(
            f"{base['end']['kinetic_energy_per_particle_J'] * factor:.3g}")
    over = setting_overrides(base, knobs)
    over.pop("numerics.snapshots")              # the preset keeps the base's output
    over["name"] = name
    scene = load_scene(base_path, over)
    return scene, knobs, over


def preset_comment(study, setting, base_path, knobs, table, notes):
    t = table[(table["setting"] == setting) & (table["engine"] == "ours")]
    r0 = t.iloc[0]
    ref = table[(table["setting"] == study["reference"]) & (table["engine"] == "ours")].iloc[0]
    lines = [f"Fast preset: {Path(base_path).name} with the knobs of the speed-against-error",
             f"setting '{setting}' (validation/speed_error/study.yaml):",
             "  " + ", ".join(f"{k} = {v}" for k, v in knobs.items() if v is not None),
             f"Measured on {Path(study['scene']).name} (python -m validation.speed_error study "
             f"--out results/speed_error),",
             f"  {int(r0['n_ok'])} seeds against a reference of {int(ref['n_ok'])} seeds "
             f"(dt {ref['dt_s']:.4g} s, {ref['wall_time_s_mean']:.3g} s per pile on ours):",
             f"  {r0['step_ratio_vs_reference']:.3g}x fewer particle-steps per settled pile "
             f"(wall time {r0['wall_time_s_mean']:.3g} s, {r0['speedup_vs_reference']:.3g}x, on a",
             f"  shared machine); deepest overlap {100 * r0['max_overlap_fraction_d']:.2g} % of d"]
    for q in QUANTITIES:
        r = t[t["quantity"] == q].iloc[0]
        verdict = "below noise" if r["below_noise"] else "ABOVE noise"
        lines.append(f"  {LABELS[q]}: error {fmt_pct(r['error'])} % "
                     f"(noise floor {fmt_pct(r['noise_floor'])} %, {verdict})")
    lines += list(notes or [])
    return "".join(f"# {ln}\n" for ln in lines)


def cmd_preset(args):
    study = load_study(args.study)
    table = pd.read_csv(args.table)
    if args.setting not in set(table["setting"]):
        print(f"error: setting {args.setting} is not in {args.table}", file=sys.stderr)
        return 2
    scene, knobs, _ = preset_scene(study, args.setting, args.base, args.name)
    scene["description"] = f"{scene.get('description', '')} -- fast preset ({args.setting})"
    text = preset_comment(study, args.setting, args.base, knobs, table, args.note)
    text += yaml.safe_dump(scene, sort_keys=False, default_flow_style=None, width=100)
    Path(args.out).write_text(text)
    load_scene(args.out)                        # the preset must load as written
    print(text)
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", default=str(STUDY_FILE), help=argparse.SUPPRESS)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="one pile of the study")
    r.add_argument("--setting", required=True)
    r.add_argument("--engine", required=True, choices=ENGINES)
    r.add_argument("--seed", required=True, type=int)
    r.add_argument("--out", required=True)
    s = sub.add_parser("study", help="run what is missing, then analyse")
    s.add_argument("--out", required=True)
    s.add_argument("--runs", default=str(DEFAULT_RUNS))
    s.add_argument("--settings", default=None, help="comma-separated subset")
    s.add_argument("--engines", default="ours,liggghts")
    s.add_argument("--jobs", type=int, default=1, help="runs at once (at most 2)")
    s.add_argument("--no-run", action="store_true", help="analyse the runs that exist")
    a = sub.add_parser("analyse", help="table and figure from existing runs")
    a.add_argument("--runs", default=str(DEFAULT_RUNS))
    a.add_argument("--out", required=True)
    p = sub.add_parser("preset", help="write a fast preset scene from a measured setting")
    p.add_argument("--setting", required=True)
    p.add_argument("--base", required=True)
    p.add_argument("--name", required=True)
    p.add_argument("--table", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--note", action="append", default=[], help="extra comment line")
    for sp in (r, s, a, p):
        sp.add_argument("--study", default=str(STUDY_FILE))
    for sp in (s, a):
        sp.add_argument("--first-seeds", type=int, default=None, metavar="K",
                        help="each seed list's first K seeds only (a study run in phases)")
    args = ap.parse_args(argv)
    try:
        return {"run": cmd_run, "study": cmd_study, "analyse": cmd_analyse,
                "preset": cmd_preset}[args.cmd](args)
    except (SceneError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
