"""Our 2D engine (engine/), called in-process through engine.api.run_particles."""
import subprocess
import time
from pathlib import Path

NAME = "ours"
ROOT = Path(__file__).resolve().parents[2]


def unavailable():
    try:
        import engine.api  # noqa: F401
    except ImportError as exc:
        return f"engine.api cannot be imported: {exc}"
    return None


def version():
    try:
        rev = subprocess.run(["git", "log", "-1", "--format=%h", "--", "engine"], cwd=ROOT,
                             capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        rev = ""
    return f"stressdip engine {rev or '(uncommitted)'}"


def unsupported(scenario):
    return None            # sphere and disc inertia, clipped and unclipped law, clumps


def run_particles(particles, walls, contact, inertia, gravity_m_s2, dt_s, t_end_s,
                  record_interval_s, clip_attractive_normal=True, dashpot="explicit"):
    from engine.api import run_particles as engine_run
    t0 = time.perf_counter()
    out = engine_run(particles, walls, contact, inertia, gravity_m_s2, dt_s, t_end_s,
                     record_interval_s, clip_attractive_normal=clip_attractive_normal,
                     dashpot=dashpot)
    out = dict(out)
    out["engine_loop_s"] = float(out.pop("wall_time_s"))
    out["wall_time_s"] = time.perf_counter() - t0
    return out


def warm_up(scenario):
    """One run of a scenario so that numba compiles (or loads its cache) before timing."""
    t0 = time.perf_counter()
    if scenario.kind == "clump":
        run_clumps(scenario)
    else:
        run_particles(**scenario.run_kwargs(), dashpot=scenario.dashpot)
    return time.perf_counter() - t0


def run_clumps(scenario):
    """A case-9 scenario (validation.clumps) on engine.api.run_clumps."""
    from engine.api import run_clumps as engine_run
    from validation.clumps import run_kwargs
    t0 = time.perf_counter()
    out = dict(engine_run(**run_kwargs(scenario)))
    out["engine_loop_s"] = float(out.pop("wall_time_s"))
    out["wall_time_s"] = time.perf_counter() - t0
    return out


def run_batch(scenarios):
    results = []
    for s in scenarios:
        try:
            if s.kind == "clump":
                results.append(run_clumps(s))
                continue
            results.append(run_particles(**s.run_kwargs(), dashpot=s.dashpot))
        except Exception as exc:           # a failed run is a row of the table, not a crash
            results.append({"error": f"{type(exc).__name__}: {exc}"})
    return results
