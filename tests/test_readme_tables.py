"""workflow/scripts/readme_tables.py: README blocks regenerated from their tables, the rest
of the text untouched."""
import importlib.util

import pandas as pd
import pytest

from conftest import ROOT

spec = importlib.util.spec_from_file_location("readme_tables",
                                              ROOT / "workflow/scripts/readme_tables.py")
RT = importlib.util.module_from_spec(spec)
spec.loader.exec_module(RT)

AGREEMENT = pd.DataFrame({
    "case": [1, 1, 5], "engines": ["ours - liggghts", "ours - yade", "ours - liggghts"],
    "n": [4, 4, 2], "max_rel_difference": [4.1e-13, 1.6e-12, 2.7e-6],
    "median_rel_difference": [3.6e-14, 3.7e-14, 2.2e-13], "worst": ["a", "b", "5:rolling"]})
TEXT = ("intro\n<!-- generated: engine-agreement from x by y -->\nold line\n"
        "<!-- end generated: engine-agreement -->\nafter\n"
        "<!-- generated: machine from z by y -->\nkept\n<!-- end generated: machine -->\n")


def test_a_block_is_rewritten_from_its_table_and_nothing_else_changes():
    out = RT.rewrite(TEXT, {"engine-agreement": AGREEMENT})
    assert "old line" not in out and out.startswith("intro\n<!-- generated: engine-agreement")
    assert "| 1 | 4.1e-13 (4e-14) | 1.6e-12 (4e-14) | not run |" in out
    assert "| 5 | 2.7e-06 (2e-13) | not run | not run |" in out
    assert "Largest of all: 2.7e-06 (ours - LIGGGHTS, 5:rolling)" in out
    assert "\nafter\n" in out and "\nkept\n" in out            # a block without its table
    assert RT.rewrite(out, {"engine-agreement": AGREEMENT}) == out     # idempotent


def test_an_unclosed_block_is_an_error():
    with pytest.raises(SystemExit, match="no closing line"):
        RT.rewrite("<!-- generated: machine from a by b -->\nx\n", {})
