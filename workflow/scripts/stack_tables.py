"""Tables of one kind, one under another, each row named by the table it came from (the dip
conditions' comparisons in one table for the docs).

    python workflow/scripts/stack_tables.py --table NAME=T.csv [...] --column condition --out ALL.csv
"""
import argparse
import sys
from pathlib import Path

import pandas as pd


def stack_tables(named, column):
    """named: [(name, DataFrame)] -> one DataFrame, `column` first, the rows in order."""
    if not named:
        raise ValueError("no table to stack (--table NAME=CSV)")
    names = [n for n, _ in named]
    if len(set(names)) != len(names):
        raise ValueError(f"--table names repeat: {names}")
    cols = list(named[0][1].columns)
    for name, df in named:
        if list(df.columns) != cols:
            raise ValueError(f"table '{name}' has columns {list(df.columns)}, not those of "
                             f"'{names[0]}' ({cols})")
        if column in df.columns:
            raise ValueError(f"table '{name}' already has a column '{column}'")
    return pd.concat([df.assign(**{column: name})[[column, *cols]] for name, df in named],
                     ignore_index=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--table", action="append", default=[], metavar="NAME=CSV")
    ap.add_argument("--column", required=True, help="the name of the column that names each row")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    try:
        named = []
        for item in args.table:
            name, sep, path = item.partition("=")
            if not sep or not name or not path:
                raise ValueError(f"--table wants NAME=CSV, got '{item}'")
            named.append((name, pd.read_csv(path, dtype=str, keep_default_na=False)))
        df = stack_tables(named, args.column)
    except (OSError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(f"{args.out}.tmp")
    df.to_csv(tmp, index=False)
    tmp.replace(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
