"""Run one pile: scene file -> engine -> run directory.

    python -m rundir.launch --engine ours --scene config/scenes/smoke_mono.yaml --seed 3 \
        --out runs/smoke/ours/seed3 [--set particles.count=200 ...]

The scene is loaded and validated first; a bad scene stops here with the field named and nothing
written (exit 2).  An engine failure leaves a run directory whose run.json says status "failed"
and why (exit 1).  Engines are adapters with run(scene, out_dir, quiet), which writes the contract of
rundir.contract or raises EngineFailure, and check(scene), which raises SceneError for a scene the
engine cannot run (called before any work) and engine_version().
"""
import argparse
import importlib
import sys
from pathlib import Path

from geometry.pile import check_fits
from rundir.contract import EngineFailure, write_failed_run
from rundir.engines import ENGINES
from scene.load import SceneError, load_scene_with_cli_overrides


def adapter(engine):
    if engine not in ENGINES:
        raise SceneError(f"unknown engine '{engine}' (known: {', '.join(ENGINES)})")
    return importlib.import_module(ENGINES[engine].adapter)


def launch(engine, scene, out_dir, quiet=False):
    """Run a validated scene on an engine; returns the run directory or raises EngineFailure
    after recording the failure in out_dir."""
    mod = adapter(engine)
    try:
        return mod.run(scene, out_dir, quiet=quiet)
    except EngineFailure as exc:
        info = dict(engine={"name": engine, "version": getattr(mod, "engine_version", lambda: None)()},
                    seed=scene["seed"], dt_s=scene["numerics"]["dt_s"])
        info.update(exc.run_info)
        write_failed_run(out_dir, info, scene, exc.reason, exc.diagnostics)
        raise


def main(argv=None):
    ap = argparse.ArgumentParser(description="Run one pile scene on one engine.")
    ap.add_argument("--engine", required=True, choices=sorted(ENGINES))
    ap.add_argument("--scene", required=True)
    ap.add_argument("--seed", type=int)
    ap.add_argument("--out", required=True)
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="override a scene field, e.g. particles.count=300")
    ap.add_argument("--quiet", action="store_true", help="no progress display")
    args = ap.parse_args(argv)
    try:
        scene = load_scene_with_cli_overrides(args.scene, args.set, args.seed)
        check_fits(scene)
        adapter(args.engine).check(scene)
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        launch(args.engine, scene, args.out, quiet=args.quiet)
    except EngineFailure as exc:
        print(f"error: {args.engine} run failed: {exc.reason} (recorded in {args.out}/run.json)",
              file=sys.stderr)
        # the record also goes to the log: Snakemake deletes the outputs of a failed job
        print((Path(args.out) / "run.json").read_text(), file=sys.stderr)
        return 1
    print(f"run written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
