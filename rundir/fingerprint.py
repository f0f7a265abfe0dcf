"""Content fingerprints of source files, for the workflow's rerun decisions.

Snakemake reruns a job when an input is newer than its output.  A pile's inputs are its code
(engine, deck, scene/geometry/rundir modules) and its scene file, so a clone, a `git checkout`,
or an edit that leaves the bytes as they were would rerun every pile by file time alone (the
whole study: ~23 minutes of two cores).  Rules therefore take one fingerprint file per set of
sources as input instead of the files themselves: it holds the sha256 of the files' names and
contents and is rewritten, with a new time, only when that hash changes.  So a pile reruns when
its code or scene changes, and not otherwise.  A fingerprint written for the first time takes
the newest time of its files: the answer the plain file-time rule would have given.
"""
import hashlib
import os
from pathlib import Path


def sources_digest(paths):
    """sha256 (hex) over the sorted paths and the bytes of each file."""
    h = hashlib.sha256()
    for p in sorted(str(p) for p in paths):
        path = Path(p)
        if not path.is_file():
            raise FileNotFoundError(f"fingerprint source {p} is not a file")
        h.update(p.encode() + b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def content_fingerprint(out_path, paths):
    """Keep out_path holding the digest of these sources; return its path as a string.

    Unchanged digest: the file is left alone (its time too).  Changed: written anew (atomic
    rename), so its time is now.  Absent: written and given the newest time of the sources."""
    paths = list(paths)
    if not paths:
        raise ValueError(f"fingerprint {out_path}: no source files")
    digest = sources_digest(paths) + "\n"
    out = Path(out_path)
    existed = out.is_file()
    if existed and out.read_text() == digest:
        return str(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    tmp.write_text(digest)
    os.replace(tmp, out)
    if not existed:
        newest = max(os.stat(p).st_mtime for p in paths)
        os.utime(out, (newest, newest))
    return str(out)
