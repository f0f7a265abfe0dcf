"""Run one pile: scene file -> engine -> run directory.

    python -m rundir.launch --engine ours --scene config/scenes/smoke_mono.yaml --seed 3 \
        --out runs/smoke/ours/seed3 [--set particles.count=200 ...]

The scene is loaded, validated and resolved once (scene.resolved.ResolvedScene: defaults filled,
derived numbers computed) and that object is handed to the checks and the engine; a bad scene
stops here with the field named and nothing written (exit 2).  An engine failure leaves a run directory whose run.json says status "failed"
and why (exit 1).  Engines are adapters with run(scene, out_dir, quiet), which writes the contract of
rundir.contract or raises EngineFailure, and check(scene), which raises SceneError for a scene the
engine cannot run (called before any work) and engine_version().

Before any work the command line also refuses (exit 2, one line): an --out that already holds a
run, finished or failed, unless --force (a directory that is not a run is never replaced); a
funnel outlet that certainly clogs (--allow-clogging lifts it) and a run above the memory or
wall-time limit, with its estimate (--allow-large lifts it): rundir/preflight.py.  A failed run
is recorded in <out>.failed (out stays as it was: empty, or the finished run --force was to
replace), and the error names that path in one line.  Ctrl-C, SIGTERM and SIGHUP stop the
engine's whole process group (rundir/process.py) and leave no half-written run.
An --out whose file system is not writable (permission denied, read-only) or has less free room
than the run's estimated output is refused before any work too (--allow-low-disk lifts the room
check); if writing still finds no room, the error line names where the pile's final state was
kept (rundir/salvage.py).  Every other failure is one line as well (rundir/cli.py).
"""
import gc
import os
import sys


def import_numpy_with_one_blas_thread():
    """Import numpy with its OpenBLAS at one thread: the threads it starts otherwise, which no
    pile uses (nothing on a pile's path calls BLAS), cost 30-40 ms of CPU at import (measured on
    2 cores).  The variable is taken back at once: a deck engine's processes get the caller's
    environment.  Nothing changes where numpy is loaded already or the variable is set."""
    if "numpy" in sys.modules or "OPENBLAS_NUM_THREADS" in os.environ:
        return
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    try:
        import numpy  # noqa: F401
    finally:
        del os.environ["OPENBLAS_NUM_THREADS"]


# the command line's start-up: no garbage collection until start_up_done, numpy's BLAS at one
# thread
COLLECTOR_OFF_FOR_START_UP = __name__ == "__main__"
if COLLECTOR_OFF_FOR_START_UP:
    gc.disable()
    import_numpy_with_one_blas_thread()
import argparse
import importlib
import tempfile
from pathlib import Path

from geometry.pile import check_fits
from rundir.cli import FAULT, run_main
from rundir.contract import (EngineFailure, NoRoomError, failed_record_dir, one_line,
                             write_failed_run)
from rundir.engines import ENGINES
from rundir.preflight import preflight
from rundir.process import interrupt_on_termination
from scene.load import load_resolved
from scene.resolved import plain
from scene.schema import SceneError


def adapter(engine):
    if engine not in ENGINES:
        raise SceneError(f"unknown engine '{engine}' (known: {', '.join(ENGINES)})")
    return importlib.import_module(ENGINES[engine].adapter)


def check_deck(engine, deck):
    """SceneError (before any work) for a --deck the engine cannot run: an engine without a
    deck (its adapter has no check_deck), or the adapter's refusal of the file."""
    if deck is None:
        return
    mod = adapter(engine)
    if not hasattr(mod, "check_deck"):
        raise SceneError(f"--deck {deck}: engine {engine} runs no deck")
    mod.check_deck(deck)


def launch(engine, scene, out_dir, quiet=False, failed_dir=None, deck=None):
    """Run a resolved scene on an engine; returns the run directory or raises EngineFailure
    after recording the failure in failed_dir (default out_dir; never over a finished run:
    rundir.contract.write_failed_run).  The exception's record_dir says where.  deck: a deck
    engine's own deck or script file instead of its stock one (check_deck)."""
    mod = adapter(engine)
    try:
        if deck is not None:
            return mod.run(scene, out_dir, quiet=quiet, deck=deck)
        return mod.run(scene, out_dir, quiet=quiet)
    except EngineFailure as exc:
        info = dict(engine={"name": engine, "version": getattr(mod, "engine_version", lambda: None)()},
                    seed=scene["seed"], dt_s=scene["numerics"]["dt_s"])
        info.update(exc.run_info)
        exc.record_dir = write_failed_run(failed_dir or out_dir, info, plain(scene), exc.reason,
                                          exc.diagnostics)
        raise


def check_out_dir(out, force):
    """SceneError (before any work) for an --out that must not be replaced."""
    out = Path(out)
    if not out.exists():
        return
    if not out.is_dir():
        raise SceneError(f"--out {out} exists and is not a directory")
    if not (out / "run.json").is_file():
        if any(out.iterdir()):
            raise SceneError(f"--out {out} is a non-empty directory that holds no run; "
                             f"choose another --out (it is never replaced)")
        return
    if not force:
        raise SceneError(f"--out {out} already holds a run (see {out}/run.json); pass --force "
                         f"to replace it, or choose another --out")


def existing_ancestor(path):
    """path, or its nearest ancestor that exists (where a run directory would be created)."""
    path = Path(path).absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def check_writable(out):
    """SceneError (before any work) when nothing can be created where --out would go: a probe
    file is made and removed there (os.access says yes to root even on a read-only mount)."""
    where = existing_ancestor(Path(out).absolute().parent)
    try:
        fd, probe = tempfile.mkstemp(dir=where, prefix=".stressdip-probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise SceneError(f"--out {out}: nothing can be written in {where} "
                         f"({exc.strerror}); choose another --out") from None


def start_up_done():
    """Freeze the objects made so far and turn garbage collection back on, where the command
    line turned it off.  The start-up (imports, the engine's adapter, compiled kernels) makes
    some 10^5 objects that live to the end; every full collection walks each of them again,
    and the interpreter's collections at exit did too: 0.2-0.3 s of CPU of a fresh smoke pile
    (python -m bench.startup --breakdown).  Frozen, they are never walked again."""
    global COLLECTOR_OFF_FOR_START_UP
    if COLLECTOR_OFF_FOR_START_UP:
        COLLECTOR_OFF_FOR_START_UP = False
        gc.freeze()
        gc.enable()


def main(argv=None):
    """The command line; every failure is one line on stderr (rundir/cli.py)."""
    return run_main(launch_main, argv)


def launch_main(argv=None):
    ap = argparse.ArgumentParser(description="Run one pile scene on one engine.")
    ap.add_argument("--engine", required=True, choices=sorted(ENGINES))
    ap.add_argument("--scene", required=True)
    ap.add_argument("--seed", type=int)
    ap.add_argument("--out", required=True)
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="override a scene field, e.g. particles.count=300")
    ap.add_argument("--deck", default=None,
                    help="a deck engine's own deck (LIGGGHTS) or script (YADE) instead of its "
                         "stock one: a copy edited by hand (docs/edited_decks.md)")
    ap.add_argument("--quiet", action="store_true", help="no progress output")
    ap.add_argument("--force", action="store_true",
                    help="replace a run already in --out (only by a finished run: a failure "
                         "is recorded in <out>.failed)")
    ap.add_argument("--allow-large", action="store_true",
                    help="run even above the memory or wall-time limit (rundir/preflight.py)")
    ap.add_argument("--allow-clogging", action="store_true",
                    help="run even a funnel outlet that certainly clogs (rundir/preflight.py)")
    ap.add_argument("--allow-low-disk", action="store_true",
                    help="run even when the file system of --out has less free room than the "
                         "run's estimated output (rundir/preflight.py)")
    args = ap.parse_args(argv)
    try:
        check_out_dir(args.out, args.force)
        check_writable(args.out)
        scene = load_resolved(args.scene, set_args=args.set, seed=args.seed)
        # the size first: a huge funnel's capacity check alone takes a minute and gigabytes
        preflight(args.engine, scene, allow_large=args.allow_large,
                  allow_clogging=args.allow_clogging, out_dir=args.out,
                  allow_low_disk=args.allow_low_disk)
        check_fits(scene)
        adapter(args.engine).check(scene)
        check_deck(args.engine, args.deck)
    except SceneError as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr)
        return 2
    interrupt_on_termination()
    start_up_done()
    try:
        launch(args.engine, scene, args.out, quiet=args.quiet,
               failed_dir=failed_record_dir(args.out), deck=args.deck)
    except EngineFailure as exc:
        # one line; the record (reason, diagnostics, log tail) stays in <out>.failed, out of
        # reach of Snakemake, which deletes the outputs of a failed job
        print(f"error: {args.engine} run failed: {one_line(exc.reason)} (diagnostics: "
              f"{exc.record_dir}/run.json)", file=sys.stderr)
        return 1
    except NoRoomError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return FAULT
    except KeyboardInterrupt as exc:
        print(f"error: interrupted ({str(exc) or 'SIGINT'}): the {args.engine} run was stopped, "
              f"nothing written to {args.out}", file=sys.stderr)
        return 130
    print(f"run written to {args.out}")
    return 0


def exit_without_teardown(status):
    """End the command line's process with status once its run is written: the output streams
    flushed and the exit handlers run (atexit, weakref finalizers: the engine's threads), but
    not the interpreter's teardown of every module and object the start-up made, 25-40 ms of
    CPU of a fresh smoke pile (python -m bench.startup --breakdown) for nothing: every file
    of the run is closed and renamed into place before main returns."""
    import atexit
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):         # a closed pipe: what was lost stays lost
            pass
    atexit._run_exitfuncs()
    os._exit(status)


if __name__ == "__main__":
    exit_without_teardown(main())
