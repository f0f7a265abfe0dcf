"""The suite command end to end on our engine (cases 1, 5 and 7 of the quick sweep)."""
import json

import pandas as pd
import pytest

from validation import run_suite
from tests.conftest import require_runner


def test_suite_writes_tables_figure_and_orders(tmp_path):
    require_runner("ours")
    rc = run_suite.main(["--out", str(tmp_path), "--quick", "--engines", "ours",
                         "--cases", "1,5,7"])
    assert rc == 0
    for f in ("verification.csv", "summary.csv", "convergence.csv", "agreement.csv",
              "verification.md", "verification.png", "verification.pdf", "suite.json",
              "trajectories.npz"):
        assert (tmp_path / f).is_file(), f
    df = pd.read_csv(tmp_path / "verification.csv", dtype={"case": str})
    assert list(df.columns) == run_suite.ROW_COLUMNS
    assert set(df.case) == {"1", "5", "7"}
    ok = df[df.status == "ok"]
    assert len(ok) and ok.error.notna().all() and (ok.wall_time_s > 0).all()
    conv = pd.read_csv(tmp_path / "convergence.csv")
    orders = conv.groupby(["kind", "quantity"]).observed_order.first()
    # damped normal impact: first order (the dashpot's half-step lag)
    assert orders[("wall_normal", "restitution")] == pytest.approx(1.0, abs=0.15)
    assert orders[("wall_normal", "contact_time_s")] == pytest.approx(1.0, abs=0.15)
    md = (tmp_path / "verification.md").read_text()
    assert "## Summary" in md and "## Case 7" in md
    info = json.loads((tmp_path / "suite.json").read_text())
    assert info["engines"]["ours"]["n_runs"] == len(ok.drop_duplicates("scenario"))


def test_refusals_are_rows_with_their_reason():
    """A scenario an engine cannot match is a 'not run' row naming the reason."""
    from validation import cases as C
    from validation import observables as O
    s = C.normal_impact("wall", C.base_material(), True, cn_kg_s=C.base_material().paper_cn_pw_kg_s)
    rows = run_suite.scenario_rows(s, "ours", "v", O.reference(s), status="not run",
                                   note=run_suite.stability_refusal(s))
    assert {r["status"] for r in rows} == {"not run"}
    assert all("stability bound" in r["note"] for r in rows)
