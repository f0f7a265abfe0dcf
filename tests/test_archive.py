"""Finished runs kept as archives (rundir/archive.py): packed and unpacked byte for byte, never
over another run, refused when altered, and taken as done by Snakemake once unpacked."""
import io
import json
import re
import subprocess
import sys
import tarfile
from pathlib import Path

import pytest

from postprocess.synthetic import synthetic_pile_run
from rundir import archive as A
from rundir.contract import RunDirError, RunFileError, read_run, verify_run


def tree_bytes(folder):
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}


@pytest.fixture
def kept(tmp_path):
    """A finished run under tmp/runs, packed into tmp/archive: (run, its archive)."""
    run, _ = synthetic_pile_run(tmp_path / "runs/ours/v/seed3", n_rows=5, seed=3, n_snapshots=2)
    out, what = A.pack(run, tmp_path / "runs", tmp_path / "archive")
    assert what == "kept"
    return run, out


def test_a_run_packs_to_its_path_below_the_archive_and_unpacks_byte_for_byte(kept, tmp_path):
    run, out = kept
    assert out == tmp_path / "archive/ours/v/seed3.tar.xz"
    target, what = A.unpack(out, tmp_path / "again", tmp_path / "archive")
    assert (target, what) == (tmp_path / "again/ours/v/seed3", "unpacked")
    assert tree_bytes(target) == tree_bytes(run)          # the snapshots too
    assert verify_run(target)["recorded"]
    assert read_run(target)["base_contacts"].equals(read_run(run)["base_contacts"])
    assert not [p for p in target.parent.iterdir() if p.name.startswith(".")]   # no staging


def test_the_same_run_packs_to_the_same_bytes(kept, tmp_path):
    run, out = kept
    again = A.pack_bytes(run, A.recorded_files(run))
    assert again == out.read_bytes()


def test_nothing_is_replaced(kept, tmp_path):
    run, out = kept
    assert A.pack(run, tmp_path / "runs", tmp_path / "archive")[1] == "already kept"
    other, _ = synthetic_pile_run(tmp_path / "other/ours/v/seed3", n_rows=6, seed=4)
    with pytest.raises(A.ArchiveError, match="holds another run"):
        A.pack(other, tmp_path / "other", tmp_path / "archive")
    before = out.read_bytes()
    assert A.unpack(out, tmp_path / "runs", tmp_path / "archive")[1] == "already in place"
    with pytest.raises(A.ArchiveError, match="already holds another run"):
        A.unpack(out, tmp_path / "other", tmp_path / "archive")
    assert out.read_bytes() == before and (other / "run.json").exists()


def rewritten(archive, change):
    """The archive's members as {name: bytes}, changed by change(members), packed again."""
    with tarfile.open(archive, "r:xz") as tar:
        members = {m.name: tar.extractfile(m).read() for m in tar.getmembers()}
    change(members)
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:xz") as tar:
        for name, data in members.items():
            info = tarfile.TarInfo(name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    archive.write_bytes(buf.getvalue())


def test_an_altered_archive_is_refused_and_leaves_nothing(kept, tmp_path):
    _, out = kept

    def alter(members):
        data = bytearray(members["base_contacts.csv"])
        data[-3] = ord("7") if data[-3] != ord("7") else ord("8")
        members["base_contacts.csv"] = bytes(data)
    rewritten(out, alter)
    with pytest.raises(RunDirError, match="base_contacts.csv"):
        A.unpack(out, tmp_path / "again", tmp_path / "archive")
    assert list((tmp_path / "again/ours/v").iterdir()) == []


def test_a_member_outside_the_run_is_refused(kept, tmp_path):
    _, out = kept
    rewritten(out, lambda m: m.update({"../escape.txt": b"x"}))
    with pytest.raises(A.ArchiveError, match="not a plain file of the run"):
        A.unpack(out, tmp_path / "again", tmp_path / "archive")
    assert not (tmp_path / "again/ours/v/escape.txt").exists()
    assert not (tmp_path / "again/ours/escape.txt").exists()


def test_a_run_without_the_record_of_its_files_is_not_kept(kept, tmp_path):
    run, _ = kept
    # a run.json of an older contract: no list of files and no record digest
    info = json.loads((run / "run.json").read_text())
    info.pop("files")
    info.pop("record_sha256")
    (run / "run.json").write_text(json.dumps(info))
    with pytest.raises(A.ArchiveError, match="no record of its files"):
        A.pack(run, tmp_path / "runs", tmp_path / "elsewhere")


def test_a_run_whose_record_was_altered_is_not_kept(kept, tmp_path):
    run, _ = kept
    info = json.loads((run / "run.json").read_text())
    info["seed"] = info["seed"] + 1
    (run / "run.json").write_text(json.dumps(info))
    with pytest.raises(RunFileError, match="altered: its fields do not match its record_sha256"):
        A.pack(run, tmp_path / "runs", tmp_path / "elsewhere")
    assert not (tmp_path / "elsewhere").exists()


def test_a_run_outside_the_runs_folder_is_an_error(kept, tmp_path):
    run, _ = kept
    with pytest.raises(A.ArchiveError, match="not below the runs folder"):
        A.pack(run, tmp_path / "archive", tmp_path / "archive")


def test_snakemake_takes_an_unpacked_run_as_done(kept, project_copy, tmp_path):
    """Unpacked into a fresh clone's runs/, a seed's pile is not run again; the others are."""
    _, out = kept
    root = project_copy
    target = root / "runs/ours/mono_h27/seed1"
    (tmp_path / "archive/ours/mono_h27").mkdir(parents=True)
    moved = tmp_path / "archive/ours/mono_h27/seed1.tar.xz"
    moved.write_bytes(out.read_bytes())
    assert A.main(["unpack", str(moved), "--runs", str(root / "runs"),
                   "--archive", str(tmp_path / "archive")]) == 0
    assert (target / "run.json").exists()
    exe = Path(sys.executable).with_name("snakemake")
    r = subprocess.run([str(exe), "-n", "--cores", "1", "--configfile", "config/config.yaml", "--",
                        "results/tables/ours/mono_h27/profile.csv"], cwd=root,
                       capture_output=True, text=True,
                       env={"PATH": f"{exe.parent}:/usr/bin:/bin"})
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    made = set(re.findall(r"Missing output files: (runs/ours/mono_h27/seed\d+)", r.stdout + r.stderr))
    assert "runs/ours/mono_h27/seed2" in made
    assert "runs/ours/mono_h27/seed1" not in made


def test_list_says_what_each_archive_holds(kept, capsys):
    _, out = kept
    assert A.main(["list", str(out)]) == 0
    line = capsys.readouterr().out.strip()
    assert line.startswith(f"{out}: ok, seed 3, ") and line.endswith(" MB")
