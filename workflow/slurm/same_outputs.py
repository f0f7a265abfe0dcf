"""Are two project trees' study outputs the same?  For the SLURM check: the tiny study submitted
through the SLURM profile against the same study run locally.

    python workflow/slurm/same_outputs.py LOCAL_TREE SLURM_TREE

Compares every file under runs/ and results/tables/ of both trees: byte for byte, except run.json
(equal but for the wall-clock fields: wall_time_s, ns_per_particle_step, created_utc) and the
per-run tables (runs.csv, summary.csv: equal but for wall-time columns).  Prints one line per
difference and a summary; exit 1 when anything differs or either tree lacks a file.
"""
import json
import sys
from pathlib import Path

import pandas as pd

CLOCK_FIELDS = {"wall_time_s", "ns_per_particle_step", "created_utc", "engine_loop_wall_time_s"}


def outputs(tree):
    return {str(p.relative_to(tree)): p for top in ("runs", "results/tables")
            for p in sorted((tree / top).rglob("*")) if p.is_file()
            and ".fingerprints" not in p.parts}


def same_file(a, b):
    if a.name == "run.json":
        ja, jb = json.loads(a.read_text()), json.loads(b.read_text())
        return {k: v for k, v in ja.items() if k not in CLOCK_FIELDS} == \
            {k: v for k, v in jb.items() if k not in CLOCK_FIELDS}
    if a.name in ("runs.csv", "summary.csv"):
        da, db = pd.read_csv(a), pd.read_csv(b)
        keep = [c for c in da.columns if "wall_time" not in c and "ns_per" not in c]
        return list(da.columns) == list(db.columns) and da[keep].equals(db[keep])
    return a.read_bytes() == b.read_bytes()


def main(argv=None):
    a_root, b_root = (Path(x) for x in (argv or sys.argv[1:]))
    a, b = outputs(a_root), outputs(b_root)
    bad = [f"only in {a_root}: {k}" for k in sorted(set(a) - set(b))]
    bad += [f"only in {b_root}: {k}" for k in sorted(set(b) - set(a))]
    bad += [f"differs: {k}" for k in sorted(set(a) & set(b)) if not same_file(a[k], b[k])]
    for line in bad:
        print(line)
    print(f"{len(set(a) & set(b))} files compared, {len(bad)} differences")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
