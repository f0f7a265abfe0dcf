"""Start-up of a pile: a fresh `python -m rundir.launch` process against the same pile run in a
warm process (interpreter, imports and compiled kernels already loaded: what a pile costs
through rundir.worker).

    .venv/bin/python -m bench.startup [--scene config/scenes/fast_smoke.yaml] [--repeat 5]
    .venv/bin/python -m bench.startup --importtime      # also the slowest imports of a fresh one
    .venv/bin/python -m bench.startup --compare ../other-checkout   # its fresh runs alternate too
    .venv/bin/python -m bench.startup --breakdown       # and what the start-up consists of

Alternates fresh and warm runs (--repeat of each) and prints the medians of CPU time (user +
system: on a shared machine wall time also counts the waits for a core) and of wall time, and
the start-up = fresh - warm.  --compare TREE: fresh runs of another checkout of the project
(its own compiled kernels) alternate with these, "fresh TREE" rows.  --breakdown: a third
process alternates with them, bench.startup_stages (the same pile, its parts timed: the imports
of numpy, numba, the kernels' modules and the rest of the launch path; the scene's load and
checks, numba's cache load, the pile, the run-directory write; the interpreter's start and
exit), and the warm runs time the same parts; it prints their medians [CPU ms] and writes them
to startup_parts.csv beside --out, and what loading each jitted function's machine code from
numba's cache cost (startup_loads.csv).  Writes results/bench/startup.csv (--out: each run's
CPU and wall time).  Python's bytecode: where PYTHONDONTWRITEBYTECODE is set (the header line says so)
a fresh process compiles every module without a current .pyc anew; --bytecode runs the fresh
processes without it, as Python runs by default (.pyc files written to __pycache__ and read).
A measurement, not a test.
"""
import argparse
import csv
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
INTERPRETER = "interpreter start and exit"


def child(cmd, tree, env=None):
    """(cpu_s, wall_s, stdout) of a fresh process (its rusage, its reaped children included)."""
    t0 = time.perf_counter()
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(cmd, cwd=tree, stdout=subprocess.PIPE, stderr=err, env=env)
        out = proc.stdout.read()
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        proc.stdout.close()
        if proc.returncode != 0:
            err.seek(0)
            sys.exit(f"error: the fresh run {' '.join(cmd[1:3])} failed: "
                     f"{err.read().decode().strip()}")
    return usage.ru_utime + usage.ru_stime, wall, out.decode()


def fresh_run(scene, out_dir, engine="ours", tree=ROOT, env=None):
    """(cpu_s, wall_s) of a fresh launch process in the checkout tree."""
    cpu, wall, _ = child([sys.executable, "-m", "rundir.launch", "--engine", engine, "--scene",
                          str(Path(scene).resolve()), "--out", str(out_dir), "--quiet"],
                         tree, env)
    return cpu, wall


def stage_run(scene, out_dir, env=None):
    """(cpu_s, wall_s, {part: CPU ms}, {jitted function: CPU ms of its cache load}) of a fresh
    bench.startup_stages process; its interpreter's start and exit: the rusage beyond the
    parts' sum."""
    env = dict(os.environ if env is None else env, PYTHONPATH=str(ROOT))
    cpu, wall, out = child([sys.executable, str(ROOT / "bench" / "startup_stages.py"),
                            str(Path(scene).resolve()), str(out_dir)], ROOT, env)
    record = json.loads(out.strip().splitlines()[-1])
    parts = record["parts"]
    parts[INTERPRETER] = 1000.0 * cpu - sum(parts.values())
    return cpu, wall, parts, record["cache loads"]


def cpu_self_and_children():
    """CPU seconds of this process and of its reaped children (a fresh run's rusage counts its
    children too: the run's git calls)."""
    return sum(r.ru_utime + r.ru_stime for r in (resource.getrusage(resource.RUSAGE_SELF),
                                                 resource.getrusage(resource.RUSAGE_CHILDREN)))


def warm_run(run):
    """(cpu_s, wall_s, run()'s value) of run() in this process (already warm)."""
    c0 = cpu_self_and_children()
    t0 = time.perf_counter()
    value = run()
    wall = time.perf_counter() - t0
    return cpu_self_and_children() - c0, wall, value


def launch_warm(main, scene, out_dir, engine="ours"):
    """A function running rundir.launch's main on the pile in this process."""
    def run():
        code = main(["--engine", engine, "--scene", str(scene), "--out", str(out_dir),
                     "--quiet"])
        if code != 0:
            sys.exit(f"error: the warm run failed (exit {code})")
    return run


def slowest_imports(scene, out_dir, top=15, env=None):
    """The top cumulative import times [ms] of a fresh launch (python -X importtime)."""
    proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "rundir.launch",
                           "--engine", "ours", "--scene", str(scene), "--out", str(out_dir),
                           "--quiet"], cwd=ROOT, capture_output=True, text=True, check=True,
                          env=env)
    rows = []
    for line in proc.stderr.splitlines():
        if line.startswith("import time:") and "|" in line:
            _, cum, name = line.split("|")
            try:
                rows.append((int(cum) / 1000.0, name.rstrip()))
            except ValueError:
                pass
    return sorted(rows, reverse=True)[:top]


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def parts_table(fresh_parts, warm_parts):
    """[(part, fresh ms, warm ms, fresh - warm ms)], medians over the runs, in the fresh
    process's order, and a total row."""
    rows = []
    for part in fresh_parts[0]:
        fresh = statistics.median(p[part] for p in fresh_parts)
        warm = statistics.median(p.get(part, 0.0) for p in warm_parts)
        rows.append((part, fresh, warm, fresh - warm))
    rows.append(("total", sum(r[1] for r in rows), sum(r[2] for r in rows),
                 sum(r[3] for r in rows)))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="config/scenes/fast_smoke.yaml")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--importtime", action="store_true")
    ap.add_argument("--breakdown", action="store_true",
                    help="also time the start-up's parts (bench.startup_stages)")
    ap.add_argument("--bytecode", action="store_true",
                    help="fresh processes without PYTHONDONTWRITEBYTECODE (Python's default)")
    ap.add_argument("--compare", metavar="TREE", help="another checkout whose fresh runs alternate")
    ap.add_argument("--out", default="results/bench/startup.csv")
    args = ap.parse_args(argv)
    os.chdir(ROOT)
    sys.path.insert(0, str(ROOT))
    env = None
    if args.bytecode:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    bytecode = "PYTHONDONTWRITEBYTECODE" not in (os.environ if env is None else env)
    from rundir.launch import main as launch_main
    from bench.startup_stages import stage_times
    rows, fresh_parts, warm_parts, fresh_loads = [], [], [], []
    with tempfile.TemporaryDirectory(prefix="stressdip-startup-") as tmp:
        tmp = Path(tmp)
        warm_run(launch_warm(launch_main, args.scene, tmp / "w0"))      # warm this process up
        if args.bytecode:
            fresh_run(args.scene, tmp / "b0", env=env)                  # writes the .pyc files
        for k in range(args.repeat):
            if args.compare:
                rows.append((f"fresh {args.compare}",
                             *fresh_run(args.scene, tmp / f"c{k}", tree=Path(args.compare),
                                        env=env)))
            rows.append(("fresh", *fresh_run(args.scene, tmp / f"f{k}", env=env)))
            if args.breakdown:
                cpu, wall, parts, loads = stage_run(args.scene, tmp / f"s{k}", env)
                rows.append(("fresh, parts timed", cpu, wall))
                fresh_parts.append(parts)
                fresh_loads.append(loads)
                cpu, wall, parts = warm_run(lambda: stage_times(args.scene, tmp / f"w{k + 1}"))
                warm_parts.append(parts)
            else:
                cpu, wall, _ = warm_run(launch_warm(launch_main, args.scene, tmp / f"w{k + 1}"))
            rows.append(("warm", cpu, wall))
        imports = slowest_imports(args.scene, tmp / "imp", env=env) if args.importtime else []
    med = {kind: (statistics.median(r[1] for r in rows if r[0] == kind),
                  statistics.median(r[2] for r in rows if r[0] == kind))
           for kind in dict.fromkeys(r[0] for r in rows)}
    how = ("written and read (.pyc)" if bytecode else
           "not written (PYTHONDONTWRITEBYTECODE): a module without a current .pyc is compiled")
    print(f"{args.scene}: medians of {args.repeat} alternating runs; python bytecode {how}")
    print(f"{'':30s} {'cpu_s':>8s} {'wall_s':>8s}")
    for kind, (cpu, wall) in med.items():
        print(f"{kind:30s} {cpu:8.3f} {wall:8.3f}")
    for kind in med:
        if kind.startswith("fresh"):
            print(f"{'start-up (' + kind + ' - warm)':30s} {med[kind][0] - med['warm'][0]:8.3f} "
                  f"{med[kind][1] - med['warm'][1]:8.3f}")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if fresh_parts:
        table = parts_table(fresh_parts, warm_parts)
        print(f"\nthe parts [CPU ms, medians]   {'fresh':>8s} {'warm':>8s} {'start-up':>9s}")
        for part, fresh, warm, diff in table:
            print(f"  {part:36s} {fresh:8.1f} {warm:8.1f} {diff:9.1f}")
        parts_out = out.with_name(out.stem + "_parts.csv")
        write_csv(parts_out, ["part", "fresh process [ms of CPU]", "warm pile [ms of CPU]",
                              "start-up [ms of CPU]"],
                  [(part, *(f"{ms:.1f}" for ms in row)) for part, *row in table])
        print(f"wrote {parts_out}")
        loads = [(name, statistics.median(run.get(name, 0.0) for run in fresh_loads))
                 for name in fresh_loads[0]]
        print("\nnumba's cache loads, in the order of the first calls [CPU ms, medians; the "
              "first holds the runtime's set-up]")
        for name, ms in loads + [("all", sum(ms for _, ms in loads))]:
            print(f"  {name:36s} {ms:8.1f}")
        loads_out = out.with_name(out.stem + "_loads.csv")
        write_csv(loads_out, ["jitted function", "cache load in a fresh process [ms of CPU]"],
                  [(name, f"{ms:.1f}") for name, ms in loads])
        print(f"wrote {loads_out}")
    for ms, name in imports:
        print(f"  import {name.strip():40s} {ms:7.1f} ms (cumulative)")
    with open(out, "w") as f:
        f.write("kind,cpu_s,wall_s\n")
        for kind, cpu, wall in rows:
            f.write(f"{kind},{cpu:.4f},{wall:.4f}\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
