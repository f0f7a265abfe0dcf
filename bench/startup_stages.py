"""The parts of a pile's start-up, timed in one fresh process (bench.startup --breakdown runs it).

    PYTHONPATH=. python bench/startup_stages.py SCENE OUT_DIR

does what `python -m rundir.launch --engine ours --scene SCENE --out OUT_DIR --quiet` does (the
garbage collector off until the pile starts, numpy's BLAS at one thread, the exit without the
interpreter's teardown, as there), in this order: import numpy, import numba, import the
kernels' modules (engine.kernels and engine.team: numba's dispatchers are made), import the
rest of the launch path (rundir.launch, engine.adapter and what they import), then launch_main
with its parts timed apart (stage_times): the scene's load and checks, numba's cache load (the
kernels' first calls: engine.adapter.warm_up), the pile and the run-directory write.  It
prints one JSON line {"parts": {part: CPU ms}, "cache loads": {jitted function: CPU ms of
loading its machine code}}.  CPU: this process's and its reaped children's (the run's git
calls).  Nothing but os and resource is imported before the first mark; the interpreter's own
start and exit are what the caller's rusage has beyond the parts' sum.
"""
import gc
import os
import resource
import time


def cpu_s():
    """CPU seconds of this process and of its reaped children (the run's git calls)."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


CPU0 = cpu_s()
gc.disable()


def timed(times, part, fn):
    """fn, adding the CPU time [ms] of each call to times[part]."""
    def wrapper(*args, **kwargs):
        t0 = cpu_s()
        try:
            return fn(*args, **kwargs)
        finally:
            times[part] = times.get(part, 0.0) + 1000.0 * (cpu_s() - t0)
    return wrapper


def stage_times(scene, out_dir):
    """{part: CPU ms} of rundir.launch.launch_main(--engine ours ...) in this process: "scene
    load and checks", "cache load (first kernel calls)", "run-directory write" and "pile" (the
    rest: the steps, the checks of rest, the tables).  The functions timed are wrapped where
    launch_main and the adapter look them up, once per process."""
    import engine.adapter as A
    import rundir.launch as L
    times = {}
    if not hasattr(L, "_stage_times"):
        for mod, name, part in ((L, "load_resolved", "scene load and checks"),
                                (L, "preflight", "scene load and checks"),
                                (L, "check_fits", "scene load and checks"),
                                (A, "check", "scene load and checks"),
                                (A, "warm_up", "cache load (first kernel calls)"),
                                (A, "write_run", "run-directory write")):
            setattr(mod, name, timed(L.__dict__.setdefault("_stage_times", {}), part,
                                     getattr(mod, name)))
    L._stage_times.clear()
    t0 = cpu_s()
    code = L.launch_main(["--engine", "ours", "--scene", str(scene), "--out", str(out_dir),
                          "--quiet"])
    total = 1000.0 * (cpu_s() - t0)
    if code != 0:
        raise SystemExit(f"error: the run failed (exit {code})")
    times.update(L._stage_times)
    times["pile"] = total - sum(times.values())
    return times


def time_cache_loads(loads):
    """Time each load of numba's cache (the cache load engine.numba_cache installed) into
    loads: {function name: CPU ms}, the name as numba's cache files have it."""
    from numba.core import caching
    load = caching.Cache.load_overload

    def timed_load(self, sig, target_context):
        t0 = cpu_s()
        try:
            return load(self, sig, target_context)
        finally:
            name = self._py_func.__qualname__.replace(".<locals>", "")
            loads[name] = loads.get(name, 0.0) + 1000.0 * (cpu_s() - t0)
    caching.Cache.load_overload = timed_load


def main():
    import sys
    scene, out_dir = sys.argv[1:3]
    marks = {}
    last = [CPU0]

    def mark(part):
        now = cpu_s()
        marks[part] = 1000.0 * (now - last[0])
        last[0] = now

    blas = "OPENBLAS_NUM_THREADS" not in os.environ    # as rundir.launch imports numpy
    if blas:
        os.environ["OPENBLAS_NUM_THREADS"] = "1"
    import numpy  # noqa: F401
    if blas:
        del os.environ["OPENBLAS_NUM_THREADS"]
    mark("import numpy")
    import numba  # noqa: F401
    mark("import numba")
    import engine.kernels  # noqa: F401
    import engine.team  # noqa: F401
    mark("import engine.kernels and engine.team")
    import engine.adapter  # noqa: F401
    import rundir.launch
    mark("import the rest of the launch path")
    rundir.launch.COLLECTOR_OFF_FOR_START_UP = True       # as under python -m rundir.launch
    loads = {}
    time_cache_loads(loads)
    marks.update(stage_times(scene, out_dir))
    import json
    print(json.dumps({"parts": marks, "cache loads": loads}))
    rundir.launch.exit_without_teardown(0)                 # as python -m rundir.launch ends


if __name__ == "__main__":
    main()
