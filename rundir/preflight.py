"""Checks of a pile before any work (rundir.launch): what certainly fails or is too big to start.

- A funnel outlet narrower than CLOGGING_OUTLET_DIAMETERS largest particle diameters clogs:
  `python -m bench.clog_width --factors 1 1.5 2 2.5 3 4 --seeds 1 2 3 4` and `--factors 3 3.5
  --seeds 5 6 7 8` (smoke_mono, our engine, 2026-12-15): every pile at 1, 1.5, 2, 2.5 and 3
  diameters ended "clogged" (4 seeds each, 8 at 3 diameters: 24 of 24), 4 of 4 at 3.5 diameters,
  2 of 4 at 4 diameters.  The limit is the widest outlet with 8 of 8 clogged.  (The paper's
  outlet is 7.1 diameters, and clogs a mono pile now and then: README.)
- A run whose memory or wall-time estimate exceeds MEMORY_LIMIT_BYTES or WALL_TIME_LIMIT_S
  (run to end.max_time_s at the engine's measured cost per particle-step) is refused with the
  estimate; rundir.launch --allow-large lifts it.
"""
from scene.resolved import resolve
from scene.schema import SceneError

CLOGGING_OUTLET_DIAMETERS = 3.0
MEMORY_LIMIT_BYTES = 8e9
WALL_TIME_LIMIT_S = 24 * 3600.0

# Measured costs (README "Measured results"): wall time per particle-step, serial, on the
# 2-core development machine (ours 25-48 ns, LIGGGHTS 225-350 ns, YADE 923 ns: the largest
# taken), and the peak memory per particle of our engine (0.50 kB at 1e5 particles, 1.2 kB at
# 1e4, over a 0.25-0.36 GB process; peak RSS, build_system + 20 steps + the contract's tables).
NS_PER_PARTICLE_STEP = {"ours": 50.0, "liggghts": 350.0, "yade": 1000.0}
BYTES_PER_PARTICLE = 1.2e3
BASE_PROCESS_BYTES = 0.4e9


def check_outlet_passes(scene):
    """SceneError for a funnel outlet too narrow for the particles to flow."""
    scene = resolve(scene)
    if not scene.funnel:
        return
    width = scene["geometry"]["funnel_outlet_width_m"]
    d_max = scene.diameter_max_m
    if width < CLOGGING_OUTLET_DIAMETERS * d_max:
        raise SceneError(
            f"scene field geometry.funnel_outlet_width_m = {width:g} m is below "
            f"{CLOGGING_OUTLET_DIAMETERS:g} largest particle diameters ({d_max:g} m): such a "
            f"funnel clogs (every measured pile did, rundir/preflight.py); widen it")


def cost_estimate(engine, scene):
    """{memory_bytes, wall_time_s, steps}: a run to end.max_time_s on this engine."""
    n = scene["particles"]["count"]
    steps = scene["end"]["max_time_s"] / scene["numerics"]["dt_s"]
    return {"memory_bytes": BASE_PROCESS_BYTES + BYTES_PER_PARTICLE * n,
            "wall_time_s": NS_PER_PARTICLE_STEP[engine] * 1e-9 * n * steps, "steps": steps}


def check_size(engine, scene):
    """SceneError, with the estimate, for a run above the memory or wall-time limit."""
    est = cost_estimate(engine, scene)
    n = scene["particles"]["count"]
    if est["memory_bytes"] > MEMORY_LIMIT_BYTES or est["wall_time_s"] > WALL_TIME_LIMIT_S:
        raise SceneError(
            f"the run is large: {n} particles x {est['steps']:.3g} steps (end.max_time_s / "
            f"numerics.dt_s) on {engine} is estimated at {est['memory_bytes'] / 1e9:.3g} GB and "
            f"up to {est['wall_time_s'] / 3600:.3g} h (limits {MEMORY_LIMIT_BYTES / 1e9:g} GB, "
            f"{WALL_TIME_LIMIT_S / 3600:g} h); pass --allow-large to run it anyway")


def preflight(engine, scene, allow_large=False, allow_clogging=False):
    """Every check of this module, before any work."""
    if not allow_clogging:
        check_outlet_passes(scene)
    if not allow_large:
        check_size(engine, scene)
