"""LIGGGHTS cost per particle-step against N, serial and under MPI (1 and 2 ranks).

    .venv/bin/python -m bench.scale_liggghts                        # N = 1e3, 1e4 (1e5 if cheap)
    .venv/bin/python -m bench.scale_liggghts --sizes 1000 10000 100000 --steps 300 --ranks 1 2
    .venv/bin/python -m bench.scale_liggghts --out results/bench/scale_liggghts.csv

A measurement, not a test: it prints a table and writes the CSV; run it on an otherwise idle
machine (MPI ranks share the cores with everything else).  The case is bench/scale_box.liggghts:
a quasi-2D square block of N particles on a base between two side walls (the pile deck's pair
style and contact law, dt 1e-6 s), every particle starting with its contacts loaded (about 3.9
per particle).  ns per particle-step = LIGGGHTS' own "Loop time" of the timed run (after
--warmup steps) x 1e9 / (steps x N): setup and process start are excluded (listed apart as
process_s).  Modes: serial (liggghts), mpi with R ranks (mpirun -np R liggghts; as root with
--allow-run-as-root).  Parallel efficiency of R ranks = t(mpi, 1 rank) / (R t(mpi, R ranks)).
N = 1e5 runs only if the 1e4 serial timing predicts under --max-seconds for it.
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench import write_table

ROOT = Path(__file__).resolve().parent.parent
DECK = ROOT / "bench" / "scale_box.liggghts"
LOOP = re.compile(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
CONTACTS = re.compile(r"^\s*\d+\s+\d+\s+\S+\s+(\S+)\s*$")
COLUMNS = ["n_particles", "mode", "ranks", "steps", "loop_time_s", "ns_per_particle_step",
           "speedup_vs_1_rank", "parallel_efficiency", "contacts_per_particle", "process_s"]


def block_shape(n):
    """(columns, rows) of a block of about n particles, twice as wide as tall, columns odd."""
    rows = max(1, round(math.sqrt(n / 2)))
    cols = max(1, round(n / rows))
    if cols % 2 == 0:
        cols += 1
    return cols, rows


def command(cols, rows, steps, warmup, ranks):
    cmd = ["liggghts", "-in", str(DECK), "-log", "none", "-var", "n_cols", str(cols),
           "-var", "n_rows", str(rows), "-var", "steps", str(steps), "-var", "warmup",
           str(warmup)]
    if ranks is None:
        return cmd
    mpi = ["mpirun", "-np", str(ranks)]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        mpi.append("--allow-run-as-root")
    return mpi + cmd


def run_case(cols, rows, steps, warmup, ranks):
    """One LIGGGHTS run: {loop_time_s, steps, n_particles, contacts_per_particle, process_s}."""
    work = tempfile.mkdtemp(prefix="stressdip-scale-")
    try:
        t0 = time.perf_counter()
        proc = subprocess.run(command(cols, rows, steps, warmup, ranks), cwd=work,
                              capture_output=True, text=True)
        wall = time.perf_counter() - t0
    finally:
        shutil.rmtree(work, ignore_errors=True)
    loops = LOOP.findall(proc.stdout)
    if proc.returncode != 0 or len(loops) < 2:
        tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-6:])
        raise RuntimeError(f"liggghts failed ({proc.returncode}): {tail}")
    loop_s, _, n_steps, n_atoms = loops[-1]          # the timed run
    contacts = [m.group(1) for m in map(CONTACTS.match, proc.stdout.splitlines()) if m]
    return {"loop_time_s": float(loop_s), "steps": int(n_steps), "n_particles": int(n_atoms),
            "contacts_per_particle": float(contacts[-1]) if contacts else math.nan,
            "process_s": wall}


def measure(sizes, steps, warmup, ranks, max_seconds):
    rows_out = []
    serial_ns = {}
    for n in sizes:
        cols, nrows = block_shape(n)
        n_steps = steps
        if serial_ns:
            # predicted serial loop time from the largest size done so far
            ns = serial_ns[max(serial_ns)]
            predicted = ns * 1e-9 * cols * nrows * n_steps
            if predicted > max_seconds:
                print(f"N = {cols * nrows}: skipped (predicted {predicted:.0f} s serial > "
                      f"{max_seconds:g} s)")
                continue
        modes = [("serial", None)] + [("mpi", r) for r in ranks]
        results = {}
        for mode, r in modes:
            res = run_case(cols, nrows, n_steps, warmup, r)
            res.update(mode=mode, ranks=r or 1)
            res["ns_per_particle_step"] = res["loop_time_s"] * 1e9 / (res["steps"] *
                                                                      res["n_particles"])
            results[(mode, r)] = res
            if mode == "serial":
                serial_ns[n] = res["ns_per_particle_step"]
        one = results.get(("mpi", 1))
        for (mode, r), res in results.items():
            if one and mode == "mpi":
                res["speedup_vs_1_rank"] = one["loop_time_s"] / res["loop_time_s"]
                res["parallel_efficiency"] = res["speedup_vs_1_rank"] / r
            else:
                res["speedup_vs_1_rank"] = math.nan
                res["parallel_efficiency"] = math.nan
            rows_out.append(res)
            print(f"N = {res['n_particles']:>7d}  {mode:>6s} x{res['ranks']}  {res['steps']} steps  "
                  f"loop {res['loop_time_s']:8.3f} s  {res['ns_per_particle_step']:7.1f} ns/particle-step"
                  f"  efficiency {res['parallel_efficiency']:.2f}  contacts/particle "
                  f"{res['contacts_per_particle']:.2f}", flush=True)
    return rows_out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--warmup", type=int, default=30)
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--max-seconds", type=float, default=120.0,
                    help="skip a size whose serial run is predicted to take longer [s]")
    ap.add_argument("--out", default=str(ROOT / "results" / "bench" / "scale_liggghts.csv"))
    args = ap.parse_args(argv)
    if shutil.which("liggghts") is None:
        print("error: liggghts is not installed", file=sys.stderr)
        return 2
    if any(r > 1 for r in args.ranks) and shutil.which("mpirun") is None:
        print("error: mpirun is not installed", file=sys.stderr)
        return 2
    rows = measure(sorted(args.sizes), args.steps, args.warmup, args.ranks, args.max_seconds)
    print(f"written {write_table(args.out, COLUMNS, rows)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
