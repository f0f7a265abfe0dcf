"""Finished run directories kept as files in the repository, so a study's piles outlive the
machine they ran on: a study too long for one sitting resumes on a fresh clone.

    python -m rundir.archive pack runs/ours/V/seed1 ...      # -> archive/ours/V/seed1.tar.xz
    python -m rundir.archive unpack archive/ours/V/*.tar.xz  # -> runs/ours/V/seed1 ...
    python -m rundir.archive unpack --tree archive           # every archive under archive/
    python -m rundir.archive list --tree archive             # what each holds, one line each

A run's archive holds every file its run.json records (checked against that record before it is
packed and again when it is unpacked), as a deterministic tar.xz: the same run packs to the
same bytes.  The archive's path is the run's path below the runs folder (--runs, default runs),
so a failed seed's record (runs/failed/...) keeps its place too.  Unpacking writes into a
sibling folder, checks every file, gives the files the time of unpacking (so Snakemake takes
the run as newer than its code and does not run the pile again) and renames the folder into
place.  Nothing is overwritten: a run or an archive already in place with the same record
(run.json's record_sha256) is left as it is, one with another record is an error.

A run written with snapshots packs them too; the study piles that are kept this way run
without (numerics.snapshots false: a funnel pile of 10^4 grains keeps about 1 GB of them).
"""
import argparse
import io
import json
import os
import shutil
import sys
import tarfile
import tempfile
import time
from pathlib import Path

from rundir.cli import run_main
from rundir.contract import RunDirError, load_run_json, verify_run

SUFFIX = ".tar.xz"


class ArchiveError(RunDirError):
    """An archive that cannot be packed or unpacked as asked (one line)."""


def archive_path(run_dir, runs_root, archive_root):
    """archive/<the run's path below the runs folder>.tar.xz."""
    run_dir, runs_root = Path(run_dir).resolve(), Path(runs_root).resolve()
    try:
        rel = run_dir.relative_to(runs_root)
    except ValueError:
        raise ArchiveError(f"{run_dir}: not below the runs folder {runs_root} (--runs)") from None
    return Path(archive_root) / (str(rel) + SUFFIX)


def run_path(archive, archive_root, runs_root):
    """The run folder an archive unpacks to (archive_path's inverse)."""
    archive, archive_root = Path(archive).resolve(), Path(archive_root).resolve()
    if not archive.name.endswith(SUFFIX):
        raise ArchiveError(f"{archive}: not a run archive (*{SUFFIX})")
    try:
        rel = archive.relative_to(archive_root)
    except ValueError:
        raise ArchiveError(f"{archive}: not below the archive folder {archive_root} "
                           f"(--archive)") from None
    return Path(runs_root) / str(rel)[:-len(SUFFIX)]


def record_of(run_dir):
    """run.json's record_sha256 of a run folder (None when it has none), its record checked."""
    return load_run_json(run_dir).get("record_sha256")


def recorded_files(run_dir):
    """run.json and every file its record names, checked against it (sizes and sha256)."""
    info = load_run_json(run_dir)
    if info.get("files") is None or not info.get("record_sha256"):
        raise ArchiveError(f"{run_dir}: run.json has no record of its files; only a recorded "
                           f"run can be kept (its archive is checked against the record)")
    verify_run(run_dir, require_ok=False)
    return ["run.json"] + sorted(info["files"])


def pack_bytes(run_dir, names):
    """The run's files as a deterministic tar.xz: sorted members, no times, no owners."""
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:xz", preset=9) as tar:
        for name in names:
            data = (Path(run_dir) / name).read_bytes()
            member = tarfile.TarInfo(name)
            member.size, member.mtime, member.mode = len(data), 0, 0o644
            tar.addfile(member, io.BytesIO(data))
    return buf.getvalue()


def write_new_file(path, data):
    """Write data to path through a sibling temporary file renamed into place."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def archive_info(archive):
    """run.json inside an archive."""
    with tarfile.open(archive, "r:xz") as tar:
        return json.load(tar.extractfile("run.json"))


def archive_record(archive):
    """run.json's record_sha256 inside an archive."""
    return archive_info(archive).get("record_sha256")


def pack(run_dir, runs_root="runs", archive_root="archive"):
    """Pack one finished run into its archive -> (path, what happened)."""
    run_dir = Path(run_dir)
    if not (run_dir / "run.json").is_file():
        raise ArchiveError(f"{run_dir}: no run.json (not a run directory)")
    out = archive_path(run_dir, runs_root, archive_root)
    if out.exists():
        if archive_record(out) == record_of(run_dir):
            return out, "already kept"
        raise ArchiveError(f"{out}: holds another run than {run_dir} (its record differs); "
                           f"an archive is never replaced")
    write_new_file(out, pack_bytes(run_dir, recorded_files(run_dir)))
    return out, "kept"


def safe_members(tar, archive):
    """The archive's members, each a plain file directly in the run folder (no paths out)."""
    members = tar.getmembers()
    for m in members:
        if not m.isfile() or m.name.startswith("/") or ".." in Path(m.name).parts:
            raise ArchiveError(f"{archive}: member {m.name!r} is not a plain file of the run")
    if "run.json" not in {m.name for m in members}:
        raise ArchiveError(f"{archive}: holds no run.json")
    return members


def unpack(archive, runs_root="runs", archive_root="archive"):
    """Unpack one archive into its run folder -> (path, what happened)."""
    archive = Path(archive)
    target = run_path(archive, archive_root, runs_root)
    if target.exists():
        if (target / "run.json").is_file() and record_of(target) == archive_record(archive):
            return target, "already in place"
        raise ArchiveError(f"{target}: already holds another run than {archive}; a run is "
                           f"never replaced")
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.unpack-", dir=target.parent))
    try:
        with tarfile.open(archive, "r:xz") as tar:
            for m in safe_members(tar, archive):
                dest = tmp / m.name
                dest.parent.mkdir(parents=True, exist_ok=True)
                with tar.extractfile(m) as src, open(dest, "wb") as dst:
                    shutil.copyfileobj(src, dst)
        verify_run(tmp, require_ok=False)
        now = time.time()
        for p in sorted(tmp.rglob("*"), reverse=True) + [tmp]:
            os.utime(p, (now, now))
        os.rename(tmp, target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return target, "unpacked"


def describe_archive(archive):
    """One line: the archive, its run's status, seed, grains kept, simulated and wall time."""
    info = archive_info(archive)
    status = info.get("status")
    if status != "ok":
        status = f"failed ({info.get('reason')})"
    return (f"{archive}: {status}, seed {info.get('seed')}, {info.get('n_particles')} grains, "
            f"{info.get('simulated_time_s', 0):.3g} s simulated in "
            f"{info.get('wall_time_s', 0):.0f} s, made at {str(info.get('git_revision'))[:7]}, "
            f"{Path(archive).stat().st_size / 1e6:.3g} MB")


def archives_under(tree):
    return sorted(Path(tree).rglob("*" + SUFFIX))


def main(argv=None):
    ap = argparse.ArgumentParser(description="Keep finished run directories as archives in "
                                             "the repository, and unpack them again.")
    ap.add_argument("action", choices=("pack", "unpack", "list"))
    ap.add_argument("paths", nargs="*", help="pack: run directories; unpack, list: archives")
    ap.add_argument("--tree", action="append", default=[],
                    help="every run (pack) or archive (unpack) under this folder")
    ap.add_argument("--runs", default="runs", help="the runs folder (default runs)")
    ap.add_argument("--archive", default="archive", help="the archive folder (default archive)")
    args = ap.parse_args(argv)
    if args.action == "pack":
        from rundir.verify import run_dirs_under
        items = [Path(p) for p in args.paths] + [d for t in args.tree for d in run_dirs_under(t)]
    else:
        items = [Path(p) for p in args.paths] + [a for t in args.tree for a in archives_under(t)]
    if not items:
        ap.error(f"nothing to {args.action} (PATH ... or --tree FOLDER)")
    for item in items:
        if args.action == "list":
            print(describe_archive(item), flush=True)
        elif args.action == "pack":
            path, what = pack(item, args.runs, args.archive)
            print(f"{what}: {item} -> {path} ({path.stat().st_size / 1e6:.3g} MB)", flush=True)
        else:
            path, what = unpack(item, args.runs, args.archive)
            print(f"{what}: {item} -> {path}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main))
