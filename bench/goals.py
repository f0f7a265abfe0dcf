"""The engine's speed goals, measured: whole piles to rest as whole processes, ours at the fast
setting against LIGGGHTS at its reference setting, alternating seed by seed in one sequence.

    .venv/bin/python -m bench.goals                                  # every goal row
    .venv/bin/python -m bench.goals --only smoke paper --seeds 101 102 103 --ranks 1 2
    .venv/bin/python -m bench.goals --only large5000                 # ours alone: CPU of one pile
    .venv/bin/python -m bench.goals --only large1e5 --liggghts-window-s 0.01

Goals (rows of results/bench/goals.csv, --out):
  smoke      the smoke pile: `rundir.launch` of config/scenes/fast_smoke.yaml (ours) against
             config/scenes/smoke_mono.yaml (LIGGGHTS, serial), each a fresh process
  paper      paper_mono with sphere inertia: ours at the fast setting (onset scheme, 0.4 of its
             bound, 3 sweeps) against LIGGGHTS at dt 1e-6 s, at each --ranks; LIGGGHTS' best is
             the rank count of the smaller median
  large5000  the dip map's N = 5000 funnel pile (multi, mu_r = 0.3, config/dip_map.yaml
             large_funnel_multi_mur0p3) at the fast setting: the CPU of one whole process (ours)
  large1e5   a rain of 10^5 grains onto a 2 m base run to rest by ours; LIGGGHTS (2 ranks) on the
             same scene for its first --liggghts-window-s of simulated time only (a pile to rest
             costs it about 10^4 s of CPU per 10^4 grains-seconds): its time to rest is that
             window's cost per simulated second times ours' simulated time, stated as a
             projection
Every process is timed by its rusage (user + system of it and its children: mpirun's ranks) and
its wall time; the engine's own stepping time comes from run.json.  A seed whose pile did not
settle (a clog) is left out of its engine's median and counted.  Seeds: the goal rows' own
(default 101-103 for the paper pile, 101-105 for the smoke pile), never used by a study.  A
measurement, not a test: read the load average it prints (shared cores stretch wall times; CPU
times less so).  --summary-of CSV...: one row per goal (results/bench/goals_summary.csv): the
medians of both engines, the ratios of wall and of CPU medians, and whether the goal is met,
judged by the CPU ratio (wall times on a shared machine carry the neighbours' load); the 10^5
pile's LIGGGHTS time is its window's scaled by simulated time, an underestimate (the window's
grains are still falling, with fewer contacts than the settling pile).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import write_table                                # noqa: E402
from rundir.contract import failed_record_dir                # noqa: E402

FAST = ["numerics.dashpot=implicit_onset", "numerics.dashpot_sweeps=3"]
COLUMNS = ["goal", "engine", "seed", "ranks", "threads", "status", "reason", "cpu_s", "wall_s",
           "stepping_s", "simulated_time_s", "n_particles", "load_1min", "note"]


def fast_dt_s(scene_path, sets, fraction=0.4):
    """dt of the fast setting: fraction of the scene's bound under the onset scheme."""
    from scene.derived import dt_at_bound_fraction_s
    from scene.load import load_scene
    over = dict(s.split("=", 1) for s in sets + FAST)
    over = {k: yaml_value(v) for k, v in over.items()}
    scene = load_scene(scene_path, {**over, "numerics.dt_s": 1e-9})
    return dt_at_bound_fraction_s(scene, fraction)


def yaml_value(text):
    import yaml
    return yaml.safe_load(text)


def run_process(engine, scene, seed, out_dir, sets, ranks=1):
    """One fresh `python -m rundir.launch` process: (cpu_s, wall_s, run.json)."""
    cmd = [sys.executable, "-m", "rundir.launch", "--engine", engine, "--scene", str(scene),
           "--seed", str(seed), "--out", str(out_dir), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ)
    if engine == "liggghts":
        env["STRESSDIP_MPI_RANKS"] = str(ranks)
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    err = proc.stderr.read().decode().strip()
    info_path = Path(out_dir) / "run.json"
    if not info_path.is_file():
        # a run that failed (a clog) is recorded beside its would-be directory
        info_path = failed_record_dir(Path(out_dir)) / "run.json"
    if not info_path.is_file():
        sys.exit(f"error: {engine} seed {seed} left no run.json (exit "
                 f"{os.waitstatus_to_exitcode(status)}): {err.splitlines()[-1] if err else ''}")
    return usage.ru_utime + usage.ru_stime, wall, json.loads(info_path.read_text())


def row(goal, engine, seed, ranks, threads, cpu, wall, info, note=""):
    return {"goal": goal, "engine": engine, "seed": seed, "ranks": ranks, "threads": threads,
            "status": info.get("status"), "reason": info.get("reason"), "cpu_s": round(cpu, 3),
            "wall_s": round(wall, 3), "stepping_s": info.get("wall_time_s"),
            "simulated_time_s": info.get("simulated_time_s"),
            "n_particles": info.get("n_particles"),
            "load_1min": round(os.getloadavg()[0], 2), "note": note}


def paired_goal(goal, ours_scene, ours_sets, lg_scene, lg_sets, seeds, ranks, threads, work):
    """Ours and LIGGGHTS (at each rank count) alternating seed by seed."""
    rows = []
    ours_sets = ours_sets + [f"numerics.threads={threads}"]
    for seed in seeds:
        cpu, wall, info = run_process("ours", ours_scene, seed, work / f"{goal}-ours-{seed}",
                                      ours_sets)
        rows.append(row(goal, "ours", seed, None, threads, cpu, wall, info))
        print_row(rows[-1])
        for r in ranks:
            cpu, wall, info = run_process("liggghts", lg_scene, seed,
                                          work / f"{goal}-lg{r}-{seed}", lg_sets, r)
            rows.append(row(goal, "liggghts", seed, r, 1, cpu, wall, info))
            print_row(rows[-1])
    return rows


def summary(goal, rows, what="wall_s"):
    """Median per engine (and rank count) of the settled piles; LIGGGHTS' best over ranks, the
    ratio of the medians."""
    def med(sel):
        v = [r[what] for r in sel if r["status"] == "ok"]
        return (statistics.median(v) if v else float("nan")), len(v), len(sel)
    ours = [r for r in rows if r["goal"] == goal and r["engine"] == "ours"]
    m_ours, n_ok, n = med(ours)
    out = [f"{goal}: ours {m_ours:.2f} s median {what} ({n_ok} of {n} settled)"]
    best = None
    for rk in sorted({r["ranks"] for r in rows if r["goal"] == goal and r["engine"] == "liggghts"}):
        lg = [r for r in rows if r["goal"] == goal and r["engine"] == "liggghts"
              and r["ranks"] == rk]
        m, k_ok, k = med(lg)
        out.append(f"  LIGGGHTS {rk} rank(s): {m:.2f} s ({k_ok} of {k} settled), "
                   f"ratio {m / m_ours:.1f}x")
        if best is None or m < best[1]:
            best = (rk, m)
    if best:
        out.append(f"  at LIGGGHTS' best ({best[0]} rank(s)): {best[1] / m_ours:.1f}x")
    return out


GOALS = {"smoke": ("fresh process, ratio of the medians", 20.0),
         "paper": ("whole pile, ratio of the medians", 30.0),
         "large5000": ("CPU of one pile, s", 120.0),
         "large1e5": ("to rest; LIGGGHTS projected from its window", None)}


def summary_rows(rows):
    """One row per goal: ours' and LIGGGHTS' medians (wall and CPU, settled piles), the ratios
    at LIGGGHTS' best rank count, the goal and whether it is met."""
    st = statistics
    out = []
    for goal, (what, target) in GOALS.items():
        g = [r for r in rows if r["goal"] == goal]
        if not g:
            continue
        ours = [r for r in g if r["engine"] == "ours" and r["status"] == "ok"]
        lg_all = [r for r in g if r["engine"] == "liggghts"]
        row = {"goal": goal, "measure": what, "ours_settled": f"{len(ours)} of "
               f"{sum(r['engine'] == 'ours' for r in g)}",
               "ours_wall_s": st.median(float(r["wall_s"]) for r in ours) if ours else None,
               "ours_cpu_s": st.median(float(r["cpu_s"]) for r in ours) if ours else None}
        if goal == "large1e5" and ours and lg_all and lg_all[0].get("simulated_time_s"):
            lg = lg_all[0]
            sim_l = float(lg["simulated_time_s"]) or float("nan")
            scale = float(ours[0]["simulated_time_s"]) / sim_l
            row.update(liggghts_ranks=lg["ranks"], liggghts_settled="window",
                       liggghts_wall_s=float(lg["wall_s"]) * scale,
                       liggghts_cpu_s=float(lg["cpu_s"]) * scale)
        elif goal == "large1e5" and lg_all:
            row.update(liggghts_ranks=lg_all[0]["ranks"],
                       liggghts_settled=f"failed: {lg_all[0]['reason']}"[:160])
        elif lg_all:
            best = None
            for rk in sorted({r["ranks"] for r in lg_all}):
                ok = [r for r in lg_all if r["ranks"] == rk and r["status"] == "ok"]
                if ok:
                    m = st.median(float(r["wall_s"]) for r in ok)
                    if best is None or m < best[1]:
                        best = (rk, m, ok)
            if best:
                rk, m, ok = best
                row.update(liggghts_ranks=rk, liggghts_settled=f"{len(ok)} of "
                           f"{sum(r['ranks'] == rk for r in lg_all)}", liggghts_wall_s=m,
                           liggghts_cpu_s=st.median(float(r["cpu_s"]) for r in ok))
        if row.get("liggghts_wall_s") and row["ours_wall_s"]:
            row["ratio_wall"] = row["liggghts_wall_s"] / row["ours_wall_s"]
            row["ratio_cpu"] = row["liggghts_cpu_s"] / row["ours_cpu_s"]
        row["goal_value"] = target
        if target is not None and row["ours_cpu_s"] is not None:
            # on a shared machine wall times carry the neighbours' load: the CPU ratio decides
            value = row["ours_cpu_s"] if goal == "large5000" else row.get("ratio_cpu")
            row["met"] = None if value is None else (value <= target if goal == "large5000"
                                                     else value >= target)
        out.append(row)
    return out


SUMMARY_COLUMNS = ["goal", "measure", "ours_settled", "ours_wall_s", "ours_cpu_s",
                   "liggghts_ranks", "liggghts_settled", "liggghts_wall_s", "liggghts_cpu_s",
                   "ratio_wall", "ratio_cpu", "goal_value", "met"]


def print_row(r):
    print(f"{r['goal']:10s} {r['engine']:9s} seed {r['seed']:>4} ranks {str(r['ranks']):>4} "
          f"{r['status']:7s} cpu {r['cpu_s']:9.2f} s wall {r['wall_s']:9.2f} s "
          f"sim {r['simulated_time_s']} s load {r['load_1min']}", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="+", choices=["smoke", "paper", "large5000", "large1e5"],
                    default=["smoke", "paper", "large5000", "large1e5"])
    ap.add_argument("--seeds", type=int, nargs="+", default=None,
                    help="seeds of the paired goals (default: smoke 101-105, paper 101-103)")
    ap.add_argument("--ranks", type=int, nargs="+", default=[2],
                    help="LIGGGHTS' MPI rank counts on the paper pile (its best is reported)")
    ap.add_argument("--threads", type=int, default=1, help="ours' numerics.threads")
    ap.add_argument("--liggghts-window-s", type=float, default=0.01,
                    help="simulated seconds LIGGGHTS runs of the 10^5-grain pile")
    ap.add_argument("--liggghts-only", action="store_true",
                    help="large1e5: only LIGGGHTS' window (ours' pile from an earlier --out)")
    ap.add_argument("--out", default=str(ROOT / "results/bench/goals.csv"))
    ap.add_argument("--summary-of", nargs="+", metavar="CSV",
                    help="only summarize these goal tables (this command's --out files) into "
                         "--summary-out")
    ap.add_argument("--summary-out", default=str(ROOT / "results/bench/goals_summary.csv"))
    args = ap.parse_args(argv)
    if args.summary_of:
        import csv
        rows = []
        for path in args.summary_of:
            with open(path, newline="") as f:
                rows += list(csv.DictReader(f))
        for r in rows:
            r["ranks"] = int(r["ranks"]) if r.get("ranks") else None
        out = summary_rows(rows)
        for r in out:
            print(r)
        print(f"written {write_table(args.summary_out, SUMMARY_COLUMNS, out)}")
        return 0
    rows, lines = [], []
    with tempfile.TemporaryDirectory(prefix="stressdip-goals-") as tmp:
        work = Path(tmp)
        if "smoke" in args.only:
            seeds = args.seeds or [101, 102, 103, 104, 105]
            off = ["numerics.snapshots=false"]
            rows += paired_goal("smoke", "config/scenes/fast_smoke.yaml", off,
                                "config/scenes/smoke_mono.yaml", off, seeds, [1], args.threads,
                                work)
            lines += summary("smoke", rows) + summary("smoke", rows, "cpu_s")
        if "paper" in args.only:
            seeds = args.seeds or [101, 102, 103]
            common = ["particles.inertia=sphere", "numerics.snapshots=false"]
            dt = fast_dt_s("config/scenes/paper_mono.yaml", common)
            ours = common + FAST + [f"numerics.dt_s={dt:.6g}"]
            rows += paired_goal("paper", "config/scenes/paper_mono.yaml", ours,
                                "config/scenes/paper_mono.yaml",
                                common + ["numerics.dt_s=1e-6"], seeds, args.ranks,
                                args.threads, work)
            lines += summary("paper", rows) + summary("paper", rows, "cpu_s")
        if "large5000" in args.only:
            sets = ["numerics.snapshots=false", "particles.count=5000",
                    "geometry.funnel_outlet_width_m=0.030", "geometry.funnel_height_m=0.15",
                    "geometry.base_length_m=0.6", "end.max_time_s=16.0",
                    "contact.particle_particle.rolling_friction=0.3",
                    "contact.particle_wall.rolling_friction=0.3"]
            dt = fast_dt_s("config/scenes/paper_multi.yaml", sets)
            sets += FAST + [f"numerics.dt_s={dt:.6g}", f"numerics.threads={args.threads}"]
            for seed in args.seeds or [101]:
                cpu, wall, info = run_process("ours", "config/scenes/paper_multi.yaml", seed,
                                              work / f"large5000-{seed}", sets)
                rows.append(row("large5000", "ours", seed, None, args.threads, cpu, wall, info))
                print_row(rows[-1])
            v = [r["cpu_s"] for r in rows if r["goal"] == "large5000" and r["status"] == "ok"]
            lines.append(f"large5000: ours {statistics.median(v) if v else float('nan'):.1f} s "
                         f"median CPU per pile ({len(v)} settled), goal <= 120 s")
        if "large1e5" in args.only:
            sets = ["numerics.snapshots=false", "particles.inertia=sphere", "construction.method=rain",
                    "particles.count=100000", "construction.rain_width_m=1.0",
                    "construction.rain_height_m=0.01", "construction.rain_spacing_diameters=1.2",
                    "geometry.base_length_m=2.0", "end.max_time_s=20.0"]
            dt = fast_dt_s("config/scenes/smoke_mono.yaml", sets)
            seed = (args.seeds or [101])[0]
            ours = sets + FAST + [f"numerics.dt_s={dt:.6g}", f"numerics.threads={args.threads}"]
            if not args.liggghts_only:
                cpu, wall, info = run_process("ours", "config/scenes/smoke_mono.yaml", seed,
                                              work / "large1e5-ours", ours)
                rows.append(row("large1e5", "ours", seed, None, args.threads, cpu, wall, info))
                print_row(rows[-1])
                write_table(args.out, COLUMNS, rows)          # kept if LIGGGHTS' part fails
            w = args.liggghts_window_s
            window = sets + ["numerics.dt_s=1e-6", f"end.max_time_s={w}",
                             f"end.min_time_s={w / 2}", f"end.check_interval_s={w / 5}"]
            cpu_l, wall_l, info_l = run_process("liggghts", "config/scenes/smoke_mono.yaml", seed,
                                                work / "large1e5-liggghts", window, 2)
            rows.append(row("large1e5", "liggghts", seed, 2, 1, cpu_l, wall_l, info_l,
                            note=f"first {args.liggghts_window_s} s simulated only"))
            print_row(rows[-1])
            sim_l = info_l.get("simulated_time_s") or args.liggghts_window_s
            lines.append(f"large1e5: LIGGGHTS 2 ranks {wall_l:.0f} s wall ({cpu_l:.0f} s CPU) "
                         f"for {sim_l:.3g} s simulated (the summary scales it to ours' pile)")
    print()
    print("\n".join(lines))
    print(f"\nwritten {write_table(args.out, COLUMNS, rows)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
