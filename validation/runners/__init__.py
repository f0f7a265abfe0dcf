"""Per-engine runners of the verification scenarios, all with one interface.

Each runner module has
    NAME                       engine name in the tables
    unavailable()              None, or why the engine cannot run here (not installed)
    version()                  the engine's version string
    unsupported(scenario)      None, or the convention of the scenario the engine lacks
    run_batch(scenarios)       one result per scenario, in order: the trajectory dict of
                               engine.api.run_particles (t_s; x_m, z_m, vx_m_s, vz_m_s,
                               omega_y_rad_s, wall_fn_N as (n_rec, N)) plus wall_time_s (what
                               the run cost, process start included for external engines),
                               engine_loop_s (the engine's own time-stepping time); or
                               {"error": message} for a run that failed
and a runner's single-scenario run_particles(...) takes engine.api.run_particles' arguments.
"""
import importlib
import shutil

from rundir.engines import ENGINES as _REGISTRY

# the registry's engines that have a verification runner, in its order
ENGINES = tuple(name for name, e in _REGISTRY.items() if e.verification_runner)


def runner(name):
    if name not in ENGINES:
        raise ValueError(f"unknown engine {name!r} (known: {', '.join(ENGINES)})")
    return importlib.import_module(f"validation.runners.{name}")


def binary_missing(binary):
    """unavailable() of an engine run as an external program: None, or why it cannot run."""
    return None if shutil.which(binary) else f"{binary} is not installed"
