"""What bounds the step's cost at large N: this core's memory bandwidth against the bytes of the
state a step reads and writes.

    .venv/bin/python -m bench.memory_floor                      # N = 10^6 settling block
    .venv/bin/python -m bench.memory_floor --n 100000 --steps 200

Measures (medians of --repeat):
  stream      bandwidth of one core streaming arrays much larger than the caches (numpy copy of
              --mb MiB: read + write), GB/s
  step        CPU ns per particle-step of the explicit step on the N-grain block of
              bench.speed settled for 0.05 s (its warm-up on the same arrays), and the state the step touches per
              particle: P (8 doubles), the force buffer (4), REF (2), the pair list's share
              (i, j as uint32, the history row) and the touching list (index, 1/distance)
  implied     bytes the step would stream per particle-step if it ran at the stream bandwidth
              (ns x GB/s), and how many times the state that is: about the passes over memory
              a step makes (kick-drift, the touching scan, the force loop), each a read and a
              write of its arrays
A step at or near "implied / state = passes x 2" is bound by memory traffic, not arithmetic:
only fewer bytes or fewer passes make it cheaper.  Prints a table and writes
results/bench/memory_floor.csv (--out).  A measurement, not a test.
"""
import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import write_table                                # noqa: E402


def stream_gb_s(mb, repeat):
    """Copy bandwidth (bytes read + written per second) of arrays of mb MiB, median."""
    n = mb * 2 ** 20 // 8
    a = np.ones(n)
    b = np.empty(n)
    np.copyto(b, a)                                          # touch the pages first
    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        np.copyto(b, a)
        times.append(time.process_time() - t0)
    return 2 * n * 8 / statistics.median(times) / 1e9


def state_bytes_per_particle(n_pairs, n_touch, n, h_size, n_team=1):
    """Bytes of the state a step touches, per particle."""
    per_particle = 8 * 8 + n_team * 4 * 8 + 2 * 8         # P, the force buffer(s), REF
    per_pair = 4 + 4 + h_size * 8                          # pair_i, pair_j, the history row
    per_touch = 4 + 8                                      # touch_k, touch_inv
    return per_particle + (per_pair * n_pairs + per_touch * n_touch) / n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000000)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--warmup-steps", type=int, default=200)
    ap.add_argument("--mb", type=int, default=512)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", default=str(ROOT / "results/bench/memory_floor.csv"))
    args = ap.parse_args(argv)

    from bench.speed import SCENES, load_scene, settled_block
    from engine import adapter, kernels as K
    from engine.api import contact_laws
    from engine.system import System, WallSchedule
    adapter.warm_up()
    gb_s = stream_gb_s(args.mb, args.repeat)
    scene = load_scene(SCENES["smoke_mono"])
    p, walls = settled_block(args.n, scene)                 # contacts closed (bench.speed)
    pp, pw = contact_laws(scene["contact"])
    s = System(p["x_m"], p["z_m"], p["vx_m_s"], p["vz_m_s"], p["omega_y_rad_s"], p["radius_m"],
               p["mass_kg"], np.arange(1, args.n + 1), 0.5, walls,
               WallSchedule.static(len(walls)), pp, pw, True, (0.0, -9.81),
               scene["numerics"]["dt_s"])
    s.advance(args.warmup_steps)                           # the lists built, pages touched
    t0 = time.process_time()
    s.advance(args.steps)
    ns = (time.process_time() - t0) * 1e9 / (args.steps * args.n)
    n_touch = len(s.pair_contacts()[0])
    state = state_bytes_per_particle(s.n_pairs, n_touch, args.n, K.H_SIZE)
    implied = ns * gb_s                                    # ns x GB/s = bytes
    row = {"n_particles": args.n, "stream_gb_s": round(gb_s, 2),
           "cpu_ns_per_particle_step": round(ns, 2), "pairs_per_particle":
           round(s.n_pairs / args.n, 3), "touching_per_particle": round(n_touch / args.n, 3),
           "state_bytes_per_particle": round(state, 1),
           "implied_bytes_per_particle_step": round(implied, 1),
           "implied_over_state": round(implied / state, 2)}
    for k, v in row.items():
        print(f"{k:34s} {v}")
    print(f"\nwritten {write_table(args.out, list(row), [row])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
