"""rundir.fingerprint: the content hashes the workflow reruns piles by (instead of file times)."""
import hashlib
import os

import pytest

from rundir.fingerprint import content_fingerprint, sources_digest


def write(path, text, mtime):
    path.write_text(text)
    os.utime(path, (mtime, mtime))
    return str(path)


@pytest.fixture
def sources(tmp_path):
    return [write(tmp_path / "a.py", "x = 1\n", 1_000_000.0),
            write(tmp_path / "b.yaml", "k: 2\n", 2_000_000.0)]


def test_digest_is_sha256_of_sorted_names_and_contents(sources):
    a, b = sources
    h = hashlib.sha256()
    for name, text in ((a, "x = 1\n"), (b, "k: 2\n")):
        h.update(name.encode() + b"\0" + text.encode() + b"\0")
    assert sources_digest([b, a]) == h.hexdigest()


def test_a_new_fingerprint_takes_the_newest_time_of_its_sources(tmp_path, sources):
    out = content_fingerprint(tmp_path / "fp" / "pile.sha256", sources)
    assert open(out).read() == sources_digest(sources) + "\n"
    assert os.stat(out).st_mtime == 2_000_000.0


def test_new_times_with_the_same_bytes_leave_the_fingerprint_alone(tmp_path, sources):
    out = content_fingerprint(tmp_path / "pile.sha256", sources)
    for s in sources:                          # a checkout: same bytes, new times
        os.utime(s, (3_000_000.0, 3_000_000.0))
    assert content_fingerprint(tmp_path / "pile.sha256", sources) == out
    assert os.stat(out).st_mtime == 2_000_000.0


def test_changed_bytes_rewrite_it_now(tmp_path, sources):
    out = content_fingerprint(tmp_path / "pile.sha256", sources)
    old = open(out).read()
    write(tmp_path / "a.py", "x = 2\n", 1_000_000.0)      # new contents, old time
    content_fingerprint(tmp_path / "pile.sha256", sources)
    assert open(out).read() != old
    assert os.stat(out).st_mtime > 2_000_000.0
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]


def test_a_renamed_file_changes_the_digest(tmp_path, sources):
    moved = write(tmp_path / "c.py", "x = 1\n", 1_000_000.0)
    assert sources_digest([moved, sources[1]]) != sources_digest(sources)


def test_a_missing_source_is_named_and_nothing_is_written(tmp_path, sources):
    out = tmp_path / "pile.sha256"
    with pytest.raises(FileNotFoundError, match="nope.py"):
        content_fingerprint(out, sources + [str(tmp_path / "nope.py")])
    with pytest.raises(ValueError, match="no source files"):
        content_fingerprint(out, [])
    assert not out.exists()
