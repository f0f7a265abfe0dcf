"""workflow/scripts/stack_tables.py: tables of one kind one under another, each row named."""
import subprocess
import sys
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "workflow" / "scripts" / "stack_tables.py"


def stack(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True)


def test_rows_keep_their_order_and_cells_and_are_named_by_their_table(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    a.write_text('x,y\n"1, 2",+0.050\n3,\n')
    b.write_text('x,y\n4,-0.000\n')
    out = tmp_path / "out" / "all.csv"
    r = stack("--table", f"first={a}", "--table", f"second={b}", "--column", "name", "--out", str(out))
    assert r.returncode == 0, r.stderr
    t = pd.read_csv(out, dtype=str, keep_default_na=False)
    assert t.values.tolist() == [["first", "1, 2", "+0.050"], ["first", "3", ""],
                                 ["second", "4", "-0.000"]]


def test_bad_input_is_one_line_and_writes_nothing(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    a.write_text("x,y\n1,2\n")
    b.write_text("x,z\n1,2\n")
    out = tmp_path / "all.csv"
    for args, words in ((["--table", f"a={a}", "--table", f"b={b}"], "has columns"),
                        (["--table", f"a={a}", "--table", f"a={a}"], "names repeat"),
                        (["--table", str(a)], "NAME=CSV"),
                        ([], "no table"),
                        (["--table", f"a={tmp_path / 'missing.csv'}"], "missing.csv")):
        r = stack(*args, "--column", "name", "--out", str(out))
        assert r.returncode == 2 and words in r.stderr and len(r.stderr.strip().splitlines()) == 1
        assert not out.exists()
    r = stack("--table", f"a={a}", "--column", "x", "--out", str(out))
    assert r.returncode == 2 and "already has a column 'x'" in r.stderr and not out.exists()
