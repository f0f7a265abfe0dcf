"""Benchmarks: commands that print numbers and write them to a table (results/bench/)."""
import csv
from pathlib import Path


def write_table(path, columns, rows):
    """Write rows (dicts) as a CSV table with these columns (keys outside them are left out);
    the folder is created.  Returns the path."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    return out
