"""The dip answer's table and figure (postprocess.dip_answer): hand-computed ensembles."""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postprocess import dip
from postprocess.dip_answer import answer_table, main, parse_point
from rundir import archive as A
from tests.test_dip_compare import notched, table_of


def ensemble(depths):
    # seeds of different loads (scale) and dips: D = 1 - mean(A) / mean(F)
    return table_of({k + 1: notched(d, 1.0 + 0.1 * k) for k, d in enumerate(depths)})


def test_each_point_gets_both_indices_their_difference_and_verdicts():
    funnel = ensemble([0.2, 0.3, 0.25, 0.35])
    rain = ensemble([0.0, 0.02, -0.02, 0.01])
    df = answer_table([(5000, 0.3, funnel, rain), (1000, 0.3, rain, rain)])
    assert list(df["N"]) == [1000, 5000]                     # sorted by N within mu_r
    big = df.iloc[1]
    # A = sum(s (1 - d)) / 4 over scales 1.0, 1.1, 1.2, 1.3; F = mean scale = 1.15
    a = np.mean([1.0 * 0.8, 1.1 * 0.7, 1.2 * 0.75, 1.3 * 0.65])
    assert big["D_funnel"] == pytest.approx(1 - a / 1.15, abs=1e-12)
    assert big["funnel_verdict"] == "dip" and big["funnel_seeds"] == 4
    assert big["funnel_minus_rain"] == pytest.approx(big["D_funnel"] - big["D_rain"], abs=1e-12)
    assert big["funnel_minus_rain_verdict"] == "differ"
    same = df.iloc[0]
    assert same["funnel_minus_rain"] == pytest.approx(0.0, abs=1e-12)
    assert same["funnel_minus_rain_verdict"] == "no difference resolved"


def test_the_command_writes_table_markdown_and_figure_and_refuses_a_bad_point(tmp_path, capsys):
    f, r = tmp_path / "f.csv", tmp_path / "r.csv"
    ensemble([0.2, 0.3, 0.25, 0.35]).to_csv(f, index=False)
    ensemble([0.0, 0.02, -0.02, 0.01]).to_csv(r, index=False)
    new = tmp_path / "dip_answer"                            # its folders made as it writes
    out = new / "v.csv"
    assert main(["--point", f"1000|0.3|{f}|{r}", "--point", f"5000|0.3|{f}|{r}",
                 "--point", f"1000|0|{r}|{r}", "--out", str(out),
                 "--out-md", str(new / "md" / "v.md"), "--out-table", str(new / "t" / "v.csv"),
                 "--figure-stem", str(new / "d_vs_n")]) == 0
    assert len(pd.read_csv(out)) == 3 and len(pd.read_csv(new / "t" / "v.csv")) == 3
    assert (new / "d_vs_n.png").stat().st_size > 0
    assert "| 5000 | 0.3 |" in (new / "md" / "v.md").read_text()
    assert main(["--point", f"many|0.3|{f}|{r}", "--out", str(tmp_path / "w.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "N must be an integer" in err
    assert not (tmp_path / "w.csv").exists()
    with pytest.raises(ValueError, match="N\\|MU_R"):
        parse_point("1000|0.3|f.csv")


def dip_record(tried, failed, reasons, rate, lo, hi):
    return pd.DataFrame([{"label": "v", "D": 0.1, "n_seeds_tried": tried, "n_failed": failed,
                          "failed_reasons": reasons, "clog_rate": rate,
                          "clog_rate_ci_low": lo, "clog_rate_ci_high": hi}])


def test_each_pile_carries_its_seed_record_and_a_table_without_one_is_refused(tmp_path, capsys):
    """The dip tables beside the profiles give each pile's seeds tried, failed and clog rate;
    the markdown says 'settled of tried, clog rate [CI]'.  A dip table without the seed-record
    columns is a one-line error, nothing written."""
    f, r = tmp_path / "f.csv", tmp_path / "r.csv"
    ensemble([0.2, 0.3, 0.25, 0.35]).to_csv(f, index=False)
    ensemble([0.0, 0.02, -0.02, 0.01]).to_csv(r, index=False)
    fd, rd = tmp_path / "f_dip.csv", tmp_path / "r_dip.csv"
    # 4 settled of 5 tried: one clogged; exact (Clopper-Pearson) 95 % interval of 1 of 5
    dip_record(5, 1, "clogged: 1", 0.2, 0.00505, 0.71642).to_csv(fd, index=False)
    dip_record(4, 0, "", 0.0, 0.0, 0.60236).to_csv(rd, index=False)
    out, md = tmp_path / "v.csv", tmp_path / "v.md"
    shown = tmp_path / "v_table.csv"
    assert main(["--point", f"5000|0.3|{f}|{r}|{fd}|{rd}", "--out", str(out),
                 "--out-md", str(md), "--out-table", str(shown)]) == 0
    cells = pd.read_csv(shown).iloc[0]
    assert cells["funnel seeds"] == "4 of 5 settled, clog rate 0.20 [0.01, 0.72]"
    assert cells["funnel - rain verdict"] == "differ"
    row = pd.read_csv(out).iloc[0]
    assert row["funnel_n_seeds_tried"] == 5 and row["funnel_n_failed"] == 1
    assert row["funnel_clog_rate"] == 0.2 and row["rain_clog_rate_ci_high"] == 0.60236
    text = md.read_text()
    assert "4 of 5 settled, clog rate 0.20 [0.01, 0.72]" in text
    assert "4 of 4 settled, clog rate 0.00 [0.00, 0.60]" in text
    bad = tmp_path / "bad_dip.csv"
    pd.DataFrame([{"label": "v", "D": 0.1}]).to_csv(bad, index=False)
    assert main(["--point", f"5000|0.3|{f}|{r}|{bad}|{rd}", "--out",
                 str(tmp_path / "w.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "funnel seed record" in err and "dip table lacks n_seeds_tried" in err
    assert not (tmp_path / "w.csv").exists()
    with pytest.raises(ValueError, match="FUNNEL_DIP"):
        parse_point(f"1000|0.3|{f}|{r}|{fd}")


def test_a_recorded_table_reads_back_to_its_own_cells_and_joins_computed_points(tmp_path):
    """--recorded: a verdict table as read gives back rows whose cells are that table's, to
    the last digit; its points join the computed ones, a computed one takes a recorded one's
    place, and a point recorded twice is an error."""
    from postprocess.dip_answer import display_table, recorded_points, with_recorded
    from conftest import ROOT
    text = (ROOT / "docs/results/data/dip_answer.csv").read_text()
    shown = pd.read_csv(ROOT / "docs/results/data/dip_answer.csv")
    assert display_table(recorded_points(shown)).to_csv(index=False) == text
    shown = shown[shown["N"] < 10000].reset_index(drop=True)     # the points before N = 10^4
    f, r = tmp_path / "f.csv", tmp_path / "r.csv"
    ensemble([0.2, 0.3, 0.25, 0.35]).to_csv(f, index=False)
    ensemble([0.0, 0.02, -0.02, 0.01]).to_csv(r, index=False)
    rec = tmp_path / "before.csv"
    shown.to_csv(rec, index=False)
    out, table = tmp_path / "v.csv", tmp_path / "v_table.csv"
    assert main(["--recorded", str(rec), "--point", f"10000|0.3|{f}|{r}", "--out", str(out),
                 "--out-table", str(table), "--figure-stem", str(tmp_path / "d")]) == 0
    both = pd.read_csv(table)
    assert list(zip(both["N"], both["mu_r"])) == [(1000, 0), (5000, 0), (1000, 0.3),
                                                  (5000, 0.3), (10000, 0.3)]
    assert both.iloc[:4].to_csv(index=False) == shown.to_csv(index=False)
    assert both.iloc[4]["funnel - rain verdict"] == "differ"
    # run again over its own table: the computed point takes its recorded row's place
    assert main(["--recorded", str(table), "--point", f"10000|0.3|{f}|{r}", "--out", str(out),
                 "--out-table", str(tmp_path / "again.csv")]) == 0
    assert (tmp_path / "again.csv").read_text() == table.read_text()
    df, replaced = with_recorded(
        answer_table([(5000, 0.3, ensemble([0.1, 0.2, 0.3]), ensemble([0.0, 0.1, 0.05]))]),
        [recorded_points(shown)])
    assert replaced == [(5000, 0.3)] and len(df) == 4
    assert df.set_index(["N", "mu_r"]).loc[(5000, 0.3), "funnel_seeds"] == 3
    with pytest.raises(ValueError, match="N = 1000, mu_r = 0 is recorded twice"):
        with_recorded(None, [recorded_points(shown), recorded_points(shown)])
    broken = shown.copy()
    broken.loc[1, "rain D [95 % CI]"] = "-0.127 (-0.172, -0.082)"
    with pytest.raises(ValueError, match=r"row 2: '-0.127 \(-0.172, -0.082\)' is not"):
        recorded_points(broken, "t.csv")


def test_the_answer_at_ten_thousand_grains_is_remade_from_its_kept_piles(tmp_path):
    """The N = 10^4 row of the docs' verdict table, made again from the 24 piles in archive/
    (unpacked, their dip tables, the answer over the recorded rows): the same table, byte for
    byte.  A change to the postprocessing that moves the answer fails here until the pages are
    refreshed."""
    root = Path(__file__).resolve().parent.parent
    runs, tables = tmp_path / "runs", tmp_path / "tables"
    tables.mkdir()
    dips = {}
    for kind in ("funnel", "rain"):
        variant = f"xl_{kind}_multi_mur0p3"
        kept = sorted((root / "archive" / "ours" / variant).glob("seed*.tar.xz"))
        assert len(kept) == 12, f"{variant}: {len(kept)} piles kept, 12 declared"
        dirs = [A.unpack(k, runs, root / "archive")[0] for k in kept]
        dips[kind] = (tables / f"{kind}_dip.csv", tables / f"{kind}_profile.csv")
        assert dip.main([str(d) for d in dirs] + ["--label", variant, "--profile-out",
                        str(dips[kind][1]), "--out", str(dips[kind][0])]) == 0
    table = root / "docs" / "results" / "data" / "dip_answer.csv"
    (fd, fp), (rd, rp) = dips["funnel"], dips["rain"]
    out = tmp_path / "answer"
    assert main(["--recorded", str(table), "--point", f"10000|0.3|{fp}|{rp}|{fd}|{rd}",
                 "--out", str(out / "v.csv"), "--out-table", str(out / "t.csv")]) == 0
    assert (out / "t.csv").read_bytes() == table.read_bytes()
