"""A pile's final state kept when its run directory could not be written (no room on disk).

rundir.contract.write_run, on ENOSPC (or a quota, or a file too large), removes what it had
staged and hands everything it was to write (run_info, scene, tables, snapshots, and the bytes
of the engine's extra and VTK files) to keep_state, which pickles it into the first folder with
room: $STRESSDIP_SALVAGE_DIR, the system's temporary folder, then the home folder.  Once there
is room again (or onto another disk):

    python -m rundir.salvage STATE.pickle --out RUN_DIR    # the run, as it would have been

writes the same run directory the engine would have written (its wall-clock fields as recorded
at the end of the pile; created_utc the time of this write), and removes STATE.pickle.
The state file is a Python pickle: load only one this project wrote.
"""
import argparse
import pickle
import sys
import tempfile
from pathlib import Path

from rundir.kept_state import SUFFIX


def write_state(state_path, out_dir):
    """Write the run directory of a kept state to out_dir; returns it."""
    from rundir.contract import write_run
    state = pickle.loads(Path(state_path).read_bytes())
    with tempfile.TemporaryDirectory(prefix="stressdip-salvage-") as work:
        sources = {}
        for key in ("extra_files", "snapshot_files"):
            folder = Path(work) / key
            folder.mkdir()
            sources[key] = {}
            for name, data in (state.get(key) or {}).items():
                (folder / name).write_bytes(data)
                sources[key][name] = folder / name
        return write_run(out_dir, state["run_info"], state["scene"], state["particles"],
                         state["base_contacts"], timeseries=state["timeseries"],
                         snapshots=state["snapshots"], pair_contacts=state["pair_contacts"],
                         extra_files=sources["extra_files"] or None,
                         snapshot_files=sources["snapshot_files"] or None,
                         clump_members=state.get("clump_members"))


def main(argv=None):
    ap = argparse.ArgumentParser(description="Write the run directory of a pile's kept state.")
    ap.add_argument("state", help=f"the kept state (*{SUFFIX}), named in the no-room error")
    ap.add_argument("--out", required=True, help="the run directory to write")
    args = ap.parse_args(argv)
    from rundir.cli import fail
    from rundir.launch import check_out_dir
    from scene.schema import SceneError
    if not Path(args.state).is_file():
        return fail(f"{args.state}: no such state file")
    try:
        check_out_dir(args.out, force=False)
    except SceneError as exc:
        return fail(exc)
    write_state(args.state, args.out)
    Path(args.state).unlink()
    print(f"run written to {args.out} (from {args.state}, now removed)")
    return 0


if __name__ == "__main__":
    from rundir.cli import run_main
    sys.exit(run_main(main))
