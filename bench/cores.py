"""How a study of many piles uses the cores best: piles side by side, one thread each, or one
pile at a time on every core (numerics.threads).

    .venv/bin/python -m bench.cores                                   # 4 fast_mono piles
    .venv/bin/python -m bench.cores --scene config/scenes/fast_smoke.yaml --seeds 1 2 3 4 --rounds 2
    .venv/bin/python -m bench.cores --max-time 0.3       # each pile's first 0.3 s only

Each layout runs the same piles, each pile as its own `python -m rundir.launch --engine ours`
process (snapshots off, output in a temporary directory), and is timed from the first start to
the last exit (what a study's wall time is made of):
  side by side   --cores piles at a time (a new one starts when one ends), numerics.threads=1
  threaded       one pile at a time, numerics.threads=--cores
Layouts alternate over --rounds (the same machine load for each).  Per layout: wall time of
the whole set, its CPU time (user + sys of the piles), and per pile the engine's stepping time
(run.json wall_time_s).  A measurement, not a test: run it at normal priority on an otherwise
idle machine (`uptime`); threads that wait for a busy core stall every step.  Prints a table
and writes results/bench/cores.csv (--out).
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import write_table                               # noqa: E402

COLUMNS = ["layout", "round", "piles", "threads_per_pile", "piles_at_once", "wall_s", "cpu_s",
           "stepping_s_per_pile", "statuses", "load_1min", "note"]


def launch_cmd(scene, seed, out, threads, max_time_s=None):
    cmd = [sys.executable, "-m", "rundir.launch", "--engine", "ours", "--scene", str(scene),
           "--seed", str(seed), "--out", str(out), "--quiet", "--allow-clogging",
           "--set", "numerics.snapshots=false", "--set", f"numerics.threads={threads}"]
    if max_time_s:
        cmd += ["--set", f"end.max_time_s={max_time_s}",
                "--set", f"end.min_time_s={0.99 * max_time_s}"]
    return cmd


def run_layout(scene, seeds, work, threads, at_once, max_time_s=None):
    """Run the piles `at_once` at a time with `threads` each; (wall s, CPU s of the children,
    stepping s per pile, statuses)."""
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    queue = list(seeds)
    running = []
    outs = []
    while queue or running:
        while queue and len(running) < at_once:
            seed = queue.pop(0)
            out = Path(work) / f"t{threads}-seed{seed}"
            outs.append(out)
            running.append(subprocess.Popen(launch_cmd(scene, seed, out, threads, max_time_s),
                                            cwd=ROOT,
                                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE))
        time.sleep(0.05)
        for p in [p for p in running if p.poll() is not None]:
            running.remove(p)
    wall = time.perf_counter() - t0
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
    stepping, statuses = [], []
    for out in outs:
        record = out if (out / "run.json").is_file() else Path(f"{out}.failed")
        info = json.loads((record / "run.json").read_text())
        stepping.append(info.get("wall_time_s") or float("nan"))
        statuses.append(info["status"] if info["status"] == "ok" else info.get("reason", "failed"))
    return wall, cpu, stepping, statuses


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=str(ROOT / "config/scenes/fast_mono.yaml"))
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--cores", type=int, default=len(os.sched_getaffinity(0)),
                    help="cores to fill (default: those this process may use)")
    ap.add_argument("--rounds", type=int, default=1, help="alternating rounds of both layouts")
    ap.add_argument("--max-time", type=float, default=None,
                    help="run each pile only to this simulated time [s] (a window; the run "
                         "then ends 'did not settle', timed all the same)")
    ap.add_argument("--out", default=str(ROOT / "results/bench/cores.csv"))
    args = ap.parse_args(argv)
    layouts = [("side by side", 1, args.cores), ("threaded", args.cores, 1)]
    rows = []
    with tempfile.TemporaryDirectory(prefix="stressdip-cores-") as work:
        for r in range(args.rounds):
            for name, threads, at_once in layouts:
                load = os.getloadavg()[0]
                wall, cpu, stepping, statuses = run_layout(
                    args.scene, args.seeds, Path(work) / f"r{r}-{name.replace(' ', '_')}",
                    threads, at_once, args.max_time)
                rows.append({"layout": name, "round": r, "piles": len(args.seeds),
                             "threads_per_pile": threads, "piles_at_once": at_once,
                             "wall_s": wall, "cpu_s": cpu,
                             "stepping_s_per_pile": float(np.mean(stepping)),
                             "statuses": " ".join(statuses), "load_1min": load,
                             "note": f"{Path(args.scene).name}, seeds "
                                     f"{' '.join(map(str, args.seeds))}" +
                                     (f", window {args.max_time} s" if args.max_time else "")})
                print(f"{name:<14} round {r}: wall {wall:7.1f} s  cpu {cpu:7.1f} s  "
                      f"stepping/pile {np.mean(stepping):6.1f} s  load {load:.2f}  "
                      f"{' '.join(statuses)}", flush=True)
    for name, _, _ in layouts:
        walls = [row["wall_s"] for row in rows if row["layout"] == name]
        print(f"{name:<14} median wall {np.median(walls):7.1f} s over {len(walls)} round(s)")
    print(f"\nwritten {write_table(args.out, COLUMNS, rows)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
