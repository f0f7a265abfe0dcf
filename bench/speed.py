"""Speed of our 2D engine: ns per particle-step on the preset piles and against N.

    .venv/bin/python -m bench.speed                      # ours: smoke_mono, paper_mono, N-scaling
    .venv/bin/python -m bench.speed --liggghts           # also LIGGGHTS (serial), with the ratio
    .venv/bin/python -m bench.speed --only scaling --sizes 1000 10000
    .venv/bin/python -m bench.speed --smoke-time 0.31 --paper-time 0.3
    .venv/bin/python -m bench.speed --liggghts --repeat 3 --only piles   # medians of 3, alternating
    .venv/bin/python -m bench.speed --only scaling --dashpot both --repeat 3  # implicit dashpot's cost
    .venv/bin/python -m bench.speed --only scaling --dashpot both --threads 1 2 --repeat 3

Prints a table and writes results/bench/speed.csv (--out).  A measurement, not a test: run it on
an otherwise idle machine; nothing here asserts a speed.

Piles: the scene runs as `python -m rundir.launch` (a process of its own, for either engine)
for the first --*-time seconds of simulated time (end.max_time_s set to that; the run then "did
not settle", which is expected here), snapshots off, at the same Verlet skin for both engines
(--skin-diameters, x the largest diameter; several values measure the skin's effect).  Each
run is timed two ways, the same for both engines, and both are reported:
  stepping    the time-stepping loop: run.json wall_time_s for ours (JIT excluded), the sum of
              LIGGGHTS' "Loop time" lines (its run commands) for LIGGGHTS
  process     the whole launch process, start to exit: Python start-up and imports, the JIT
              cache load, deck rendering or system set-up, the LIGGGHTS process, output
ns/particle-step = time / (steps x particles of the scene).  A run that fails for any other
reason than the expected end of its window (a blow-up, a clog, a refusal) stops the bench:
it is never timed.  With --liggghts both engines run the scene with sphere inertia (the
LIGGGHTS deck has no disc inertia), alternating, so the ratios compare like with like on the
same machine.  The smoke pile, run to its end (--smoke-time 0), takes ~15 s of ours.

N-scaling: a wide block of N particles (1.4 mm, the smoke scene's contact law) settling under
gravity between a base and two side walls, through engine.api.run_particles; the first
--warmup-steps are not timed, then --steps (fewer at large N) are.  --dashpot both: per size,
from the block settled for 0.05 s (contacts closed): explicit and implicit at the scene's dt
(the implicit dashpot's cost per step on the same state) and implicit at --implicit-dt,
alternating, medians of --repeat; ns from wall time (compare cpu_time_s on a loaded machine).
--threads 1 2: each of those rows at each thread count (engine.team), alternating; the
note gives the speed against the first count.  Threads need idle cores: on a loaded machine a
thread that waits for the CPU stalls every step's synchronisation (wall time, not CPU time,
is what to read; run it at normal priority with the load below 1).  The piles run at the
first --threads count (numerics.threads; LIGGGHTS ignores it and runs serially).
--order random: the same block with its particles shuffled in memory (no re-sort within the
timed steps): what the engine's cell order (engine.system.remove_and_sort) is worth.
"""
import argparse
import math
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import write_table                               # noqa: E402
from engine import adapter                                  # noqa: E402
from engine.api import SORT_EVERY_STEPS, run_particles      # noqa: E402
from geometry.pile import Segment                           # noqa: E402
from rundir.contract import failed_record_dir, read_run_info  # noqa: E402
from scene.derived import diameter_range_m, sphere_mass_kg  # noqa: E402
from scene.load import load_scene                           # noqa: E402

SCENES = {"smoke_mono": ROOT / "config/scenes/smoke_mono.yaml",
          "paper_mono": ROOT / "config/scenes/paper_mono.yaml"}
COLUMNS = ["case", "scheme", "threads", "order", "engine", "n_particles", "skin_m", "simulated_time_s", "steps",
           "wall_time_s", "process_time_s", "cpu_time_s", "ns_per_particle_step",
           "process_ns_per_particle_step", "ratio_liggghts_over_ours",
           "process_ratio_liggghts_over_ours", "cpu_ns_per_particle_step", "note"]
DEFAULT_SKIN_DIAMETERS = 0.2          # ours' default skin (engine.system); LIGGGHTS' is 0.25
WINDOW_END = "did not settle"         # the expected end of a run cut to a window


def pile_overrides(sim_time_s, sphere, skin_m, threads=1):
    over = {"numerics.snapshots": False, "numerics.neighbor_skin_m": skin_m,
            "numerics.threads": threads}
    if sim_time_s > 0:
        over.update({"end.max_time_s": sim_time_s, "end.min_time_s": 0.999 * sim_time_s})
    if sphere:
        over["particles.inertia"] = "sphere"
    return over


LOOP_TIME = re.compile(r"^Loop time of ([0-9.eE+-]+) on ")


def liggghts_loop_time_s(log_text):
    """Sum of LIGGGHTS' 'Loop time of T on N procs ...' lines: the time of its run commands."""
    return sum(float(m.group(1)) for m in map(LOOP_TIME.match, log_text.splitlines()) if m)


def stepping_time_s(engine, info, run_dir):
    if engine == "ours":
        return info["wall_time_s"]
    log = Path(run_dir) / "log.liggghts"
    if not log.is_file():     # a failed run keeps its log in the work directory
        log = Path((info.get("diagnostics") or {}).get("liggghts_work_dir", "")) / "log.liggghts"
    if not log.is_file():
        raise RuntimeError(f"liggghts run in {run_dir}: no log.liggghts to read the loop time")
    return liggghts_loop_time_s(log.read_text(errors="replace"))


def check_timeable(engine, scene, info):
    """A run is timed only if it ran its whole window: ok, or 'did not settle' at max_time."""
    planned = round(scene["end"]["max_time_s"] / scene["numerics"]["dt_s"])
    if info["status"] == "ok":
        return "settled"
    if info.get("reason") == WINDOW_END and abs(info.get("steps", 0) - planned) <= 1:
        return WINDOW_END
    raise RuntimeError(f"{engine} run of {scene['name']} failed ({info.get('reason')}) at step "
                       f"{info.get('steps')} of {planned}: a failed run is not timed")


def time_pile(engine, scene, work):
    """Run a scene with one engine as its own process; (run.json, stepping s, process s, note).
    Raises RuntimeError for a run that failed other than by the end of its window."""
    work = Path(work)
    work.parent.mkdir(parents=True, exist_ok=True)
    scene_file = work.parent / f"{work.name}.scene.yaml"
    scene_file.write_text(yaml.safe_dump(scene, sort_keys=False))
    # a bench times the scene it is given: a clogging funnel shows as a failed run, not a refusal
    cmd = [sys.executable, "-m", "rundir.launch", "--engine", engine, "--scene", str(scene_file),
           "--out", str(work), "--quiet", "--allow-clogging"]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    process_s = time.perf_counter() - t0
    # the launcher records a failed run (the window's end: "did not settle") in <out>.failed
    record = work if (work / "run.json").is_file() else failed_record_dir(work)
    if not (record / "run.json").is_file():
        raise RuntimeError(f"{engine} run of {scene['name']} wrote no run.json "
                           f"(exit {proc.returncode}): {proc.stderr[-500:]}")
    info = read_run_info(record)
    note = check_timeable(engine, scene, info)
    return info, stepping_time_s(engine, info, work), process_s, note


def pile_rows(name, sim_time_s, with_liggghts, work_dir, repeat=1,
              skin_diameters=DEFAULT_SKIN_DIAMETERS, threads=1):
    """One row per engine: the median over `repeat` runs (engines alternate, so a drift of the
    machine's speed hits both); with LIGGGHTS the ratios are the medians of the per-round
    ratios (stepping and whole process)."""
    base = load_scene(SCENES[name])
    skin_m = skin_diameters * max(diameter_range_m(base))
    scene = load_scene(SCENES[name], pile_overrides(sim_time_s, with_liggghts, skin_m,
                                                            threads))
    n = scene["particles"]["count"]
    engines = ["ours", "liggghts"] if with_liggghts else ["ours"]
    runs = {e: [] for e in engines}
    for r in range(repeat):
        for engine in engines:
            runs[engine].append(time_pile(engine, scene,
                                          Path(work_dir) / f"{name}-{skin_diameters}-{engine}-{r}"))
    rows = []
    for engine in engines:
        ns = [step_s * 1e9 / (info["steps"] * n) for info, step_s, _, _ in runs[engine]]
        k = int(np.argsort(ns)[len(ns) // 2])          # the median run (upper median if even)
        info, step_s, process_s, note = runs[engine][k]
        proc_ns = [p_s * 1e9 / (i["steps"] * n) for i, _, p_s, _ in runs[engine]]
        if repeat > 1:
            note += (f"; median of {repeat} runs (stepping {min(ns):.1f}..{max(ns):.1f} ns, "
                     f"process {min(proc_ns):.1f}..{max(proc_ns):.1f} ns)")
        rows.append({"case": name, "engine": engine, "n_particles": n, "skin_m": skin_m,
                     "simulated_time_s": info["simulated_time_s"], "steps": info["steps"],
                     "wall_time_s": step_s, "process_time_s": float(np.median(
                         [p for _, _, p, _ in runs[engine]])),
                     "cpu_time_s": None, "ns_per_particle_step": ns[k],
                     "process_ns_per_particle_step": float(np.median(proc_ns)),
                     "ratio_liggghts_over_ours": None, "process_ratio_liggghts_over_ours": None,
                     "note": note})
    if with_liggghts:
        pairs = list(zip(runs["ours"], runs["liggghts"]))
        rows[1]["ratio_liggghts_over_ours"] = float(np.median([lg[1] / ours[1]
                                                               for ours, lg in pairs]))
        rows[1]["process_ratio_liggghts_over_ours"] = float(np.median([lg[2] / ours[2]
                                                                       for ours, lg in pairs]))
    return rows


def settling_block(n, radius_m=0.7e-3, density_kg_m3=2500.0, seed=7):
    """n particles on a square lattice of nearly touching neighbours (4 contacts each once
    gravity closes the gaps, like the coordination of a 2D pile), 4 times wider than high, on
    the base of a box; a small jitter in x breaks the lattice's symmetry."""
    cols = int(math.ceil(math.sqrt(4 * n)))
    rows = int(math.ceil(n / cols))
    s = 2.0004 * radius_m           # gaps of 0.0004 r: closed by gravity within ~300 steps
    k = np.arange(n)
    rng = np.random.default_rng(seed)
    x = (k % cols - (cols - 1) / 2) * s + rng.uniform(-1e-4, 1e-4, n) * radius_m
    z = radius_m + (k // cols) * s
    half = (cols / 2 + 1) * s
    walls = [Segment("base", -half, 0.0, half, 0.0, (0.0, 1.0), False),
             Segment("left", -half, 0.0, -half, (rows + 2) * s, (1.0, 0.0), False),
             Segment("right", half, 0.0, half, (rows + 2) * s, (-1.0, 0.0), False)]
    m = sphere_mass_kg(2 * radius_m, density_kg_m3)
    p = {"x_m": x, "z_m": z, "vx_m_s": np.zeros(n), "vz_m_s": np.zeros(n),
         "omega_y_rad_s": np.zeros(n), "radius_m": np.full(n, radius_m),
         "mass_kg": np.full(n, m)}
    return p, walls


def settled_block(n, scene, settle_s=0.05, dt_s=2.11e-5):
    """The settling block after settle_s under the implicit dashpot: its contacts closed (the
    state the per-step costs of the schemes are compared on)."""
    p, walls = settling_block(n)
    out = run_particles(p, walls, scene["contact"], scene["particles"]["inertia"],
                        scene["gravity_m_s2"], dt_s, settle_s, settle_s,
                        clip_attractive_normal=scene["contact"]["clip_attractive_normal"],
                        dashpot="implicit")
    p = dict(p)
    for k in ("x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s"):
        p[k] = out[k][-1]
    return p, walls


def shuffled(particles, seed=11):
    """The particles in a random order (memory order unrelated to position: what the cell order
    of engine.system.remove_and_sort saves)."""
    order = np.random.default_rng(seed).permutation(len(particles["x_m"]))
    return {k: np.asarray(v)[order] for k, v in particles.items()}


def scaling_row(n, warmup_steps, steps, scene, dashpot="explicit", dt_s=None, start=None,
                threads=1, order="cell"):
    """ns/particle-step of the settling block (time-stepping only, after warmup steps);
    start: (particles, walls) to start from instead of the fresh block; threads: the step's
    (engine.team; 1 the serial kernels)."""
    p, walls = settling_block(n) if start is None else (dict(start[0]), start[1])
    if order == "random":
        p = shuffled(p)
    dt = scene["numerics"]["dt_s"] if dt_s is None else dt_s
    args = (walls, scene["contact"], scene["particles"]["inertia"], scene["gravity_m_s2"], dt)
    clip = scene["contact"]["clip_attractive_normal"]
    # the warm-up steps run on the same arrays as the timed ones (their pages touched, the
    # lists built): only the timed steps' cost is per particle-step
    total = (warmup_steps + steps) * dt
    out = run_particles(p, *args, total, total, clip_attractive_normal=clip, dashpot=dashpot,
                        threads=threads, untimed_s=warmup_steps * dt)
    cpu = out["cpu_time_s"]
    out["steps"] -= warmup_steps
    tag = "" if dashpot == "explicit" else f" implicit dt {dt:.3g}"
    tag += f" threads {threads}" if threads != 1 else ""
    tag += " random order" if order == "random" else ""
    scheme = "explicit" if dashpot == "explicit" else f"{dashpot}, dt {dt:.3g} s"
    return {"case": f"block N={n}{tag}", "scheme": scheme, "threads": threads,
            "order": order, "engine": "ours", "n_particles": n, "skin_m": None,
            "simulated_time_s": steps * dt, "steps": out["steps"],
            "wall_time_s": out["wall_time_s"], "process_time_s": None, "cpu_time_s": cpu,
            "ns_per_particle_step": out["wall_time_s"] * 1e9 / (out["steps"] * n),
            "process_ns_per_particle_step": None, "ratio_liggghts_over_ours": None,
            "process_ratio_liggghts_over_ours": None,
            "cpu_ns_per_particle_step": cpu * 1e9 / (out["steps"] * n),
            "note": f"after {warmup_steps} untimed steps"}


def scaling_rows(args):
    """The N-scaling rows: per size, every dashpot variant (--dashpot) at every thread count
    (--threads), alternating over --repeat rounds (the same load for each), medians."""
    scene = load_scene(SCENES["smoke_mono"])
    variants = {"explicit": [("explicit", None)],
                "implicit": [("implicit", args.implicit_dt)],
                "both": [("explicit", None), ("implicit", None), ("implicit", args.implicit_dt)]
                }[args.dashpot]
    rows = []
    for k, n in enumerate(args.sizes):
        steps = args.steps[min(k, len(args.steps) - 1)]
        # both: the schemes compared on the block settled for 0.05 s (contacts closed)
        start = settled_block(n, scene, dt_s=args.implicit_dt) if args.dashpot == "both" \
            else None
        runs = {(v, th): [] for v in range(len(variants)) for th in args.threads}
        for _ in range(args.repeat):
            for v, (dp, dt) in enumerate(variants):
                for th in args.threads:
                    runs[v, th].append(scaling_row(n, args.warmup_steps, steps, scene, dp, dt,
                                                   start, th, args.order))
        size_rows = {}
        for key, rs in runs.items():
            rs.sort(key=lambda r: r["ns_per_particle_step"])
            note = rs[0]["note"]
            if args.repeat > 1:
                note += f"; median of {len(rs)}, alternating"
            size_rows[key] = dict(rs[len(rs) // 2], note=note)
        for v in range(len(variants)):
            for th in args.threads:
                r = size_rows[v, th]
                if v > 0 and args.dashpot == "both":
                    base = size_rows[0, th]["ns_per_particle_step"]
                    r["note"] += f"; {r['ns_per_particle_step'] / base:.2f}x explicit per step"
                if th != args.threads[0]:
                    one = size_rows[v, args.threads[0]]["ns_per_particle_step"]
                    r["note"] += (f"; {one / r['ns_per_particle_step']:.2f}x the speed of "
                                  f"{args.threads[0]} thread(s)")
                rows.append(r)
        print_table(rows[-len(runs):])
    return rows


def print_table(rows):
    w = max([16] + [len(r["case"]) + 2 for r in rows])
    head = f"{'case':<{w}}{'engine':<10}{'N':>8}{'sim t [s]':>11}{'steps':>10}{'step [s]':>10}" \
           f"{'ns/p-step':>11}{'ratio':>7}{'proc [s]':>10}{'ns/p-step':>11}{'ratio':>7}" \
           f"{'cpu ns/p':>10}  note"
    print(head)
    print("-" * len(head))
    f = lambda v, fmt: format(v, fmt) if v is not None else ""   # noqa: E731
    for r in rows:
        print(f"{r['case']:<{w}}{r['engine']:<10}{r['n_particles']:>8}"
              f"{r['simulated_time_s']:>11.4g}{r['steps']:>10}{r['wall_time_s']:>10.2f}"
              f"{r['ns_per_particle_step']:>11.1f}{f(r['ratio_liggghts_over_ours'], '.1f'):>7}"
              f"{f(r['process_time_s'], '.2f'):>10}"
              f"{f(r['process_ns_per_particle_step'], '.1f'):>11}"
              f"{f(r['process_ratio_liggghts_over_ours'], '.1f'):>7}"
              f"{f(r.get('cpu_ns_per_particle_step'), '.1f'):>10}  {r['note']}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", choices=["piles", "scaling"], help="run one part only")
    ap.add_argument("--liggghts", action="store_true",
                    help="also run LIGGGHTS serially on the same piles and print the ratio")
    ap.add_argument("--smoke-time", type=float, default=0.31,
                    help="simulated seconds of smoke_mono (0: to its end)")
    ap.add_argument("--paper-time", type=float, default=0.3,
                    help="simulated seconds of paper_mono")
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    ap.add_argument("--steps", type=int, nargs="+", default=[20000, 4000, 2000],
                    help="timed steps per size (last value repeats)")
    ap.add_argument("--warmup-steps", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs per engine and pile, alternating; the median is reported")
    ap.add_argument("--dashpot", choices=["explicit", "implicit", "both"], default="explicit",
                    help="N-scaling under this normal dashpot scheme (both: see above)")
    ap.add_argument("--threads", type=int, nargs="+", default=[1],
                    help="N-scaling at each of these thread counts (numerics.threads; "
                         "alternating within each round)")
    ap.add_argument("--order", choices=["cell", "random"], default="cell",
                    help="N-scaling: the block's particles in cell order (as the engine keeps "
                         "them, re-sorted every engine.api.SORT_EVERY_STEPS) or shuffled (the "
                         "timed steps must end before the first re-sort)")
    ap.add_argument("--implicit-dt", type=float, default=2.11e-5,
                    help="dt of the implicit dashpot's fast rows [s]")
    ap.add_argument("--skin-diameters", type=float, nargs="+", default=[DEFAULT_SKIN_DIAMETERS],
                    help="Verlet skin(s) of both engines, x the largest diameter")
    ap.add_argument("--out", default=str(ROOT / "results/bench/speed.csv"))
    args = ap.parse_args(argv)
    if args.order == "random" and args.warmup_steps + max(args.steps) > SORT_EVERY_STEPS:
        ap.error(f"--order random: warm-up and timed steps must stay below the re-sort every "
                 f"{SORT_EVERY_STEPS} steps")

    adapter.warm_up()             # load the compiled kernels before anything is timed
    rows = []
    with tempfile.TemporaryDirectory(prefix="stressdip-bench-") as work:
        if args.only in (None, "piles"):
            for name, t in (("smoke_mono", args.smoke_time), ("paper_mono", args.paper_time)):
                for skin in args.skin_diameters:
                    rows += pile_rows(name, t, args.liggghts, work, args.repeat, skin,
                                      args.threads[0])
                    print_table(rows[-2:] if args.liggghts else rows[-1:])
        if args.only in (None, "scaling"):
            rows += scaling_rows(args)
    print()
    print_table(rows)
    print(f"\nwritten {write_table(args.out, COLUMNS, rows)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
