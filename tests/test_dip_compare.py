"""The dip index side by side (postprocess.dip_compare) and the force-chain picture's choice of
pile (postprocess.dip_figures): hand-computed answers."""
import numpy as np
import pandas as pd
import pytest

from postprocess.dip_compare import compare_dips, main as compare_main
from postprocess.dip_figures import main as figures_main, representative_seed, seed_dips
from postprocess.dip_power import bin_centres
from postprocess.dip import tidy_table
from postprocess.synthetic import synthetic_pile_run


def table_of(profiles):
    x = bin_centres()
    return pd.DataFrame([{"seed": s, "x_over_L": xi, "force_N": fi}
                         for s, f in profiles.items() for xi, fi in zip(x, f)])


def notched(depth, scale=1.0):
    """A flat profile whose apex window (|x| < 0.1 L) is `depth` low: D = depth exactly."""
    x = bin_centres()
    return scale * np.where(np.abs(x) < 0.1, 1.0 - depth, 1.0)


def test_each_seed_has_its_own_index_and_the_representative_is_closest_to_the_ensemble():
    t = table_of({1: notched(0.1), 2: notched(0.0), 3: notched(0.2), 4: notched(0.05, 2.0)})
    d = seed_dips(t)
    assert d.to_dict() == pytest.approx({1: 0.1, 2: 0.0, 3: 0.2, 4: 0.05}, abs=1e-12)
    # ensemble: A = (0.9 + 1 + 0.8 + 1.9) / 4 = 1.15, F = (1 + 1 + 1 + 2) / 4 = 1.25
    seed, d_seed, d_ens = representative_seed(t)
    assert d_ens == pytest.approx(1 - 1.15 / 1.25, abs=1e-12)     # 0.08
    assert (seed, d_seed) == (1, pytest.approx(0.1))              # |0.1 - 0.08| < |0.05 - 0.08|


def noisy(rng, depth, seeds=range(1, 11)):
    """An ensemble of 10 seeds: the notched profile with 5 % independent noise per bin."""
    return table_of({s: notched(depth) * (1 + 0.05 * rng.standard_normal(len(bin_centres())))
                     for s in seeds})


def test_independent_ensembles_of_one_pile_agree_at_the_rate_of_their_interval():
    """Pairs of independent 10-seed ensembles drawn from one distribution (D = 0.1): the 95 %
    bootstrap interval of their difference holds 0 in about 95 % of pairs (measured: 0.925 of
    these 200 pairs, 0.916 of 1000: the percentile bootstrap is slightly narrow at 10 seeds).  An interval too narrow, too wide, or a comparison of an ensemble with
    itself (always agreeing) leaves the band."""
    rng = np.random.default_rng(11)
    n = 200
    agree = [bool(compare_dips({"a": noisy(rng, 0.1), "b": noisy(rng, 0.1)}).iloc[2]["agree"])
             for _ in range(n)]
    rate = sum(agree) / n
    # 0.916 +- 3.5 binomial standard deviations of 200 draws (0.0196)
    assert 0.85 <= rate <= 0.98, rate


def test_a_dip_against_none_differs():
    rng = np.random.default_rng(3)
    flat, dipped = noisy(rng, 0.0), noisy(rng, 0.3)
    df = compare_dips({"flat": flat, "dipped": dipped})
    assert list(df["kind"]) == ["ensemble", "ensemble", "difference"]
    assert df.iloc[2]["label"] == "dipped - flat"
    diff = df.iloc[2]
    assert diff["D"] == pytest.approx(df.iloc[1]["D"] - df.iloc[0]["D"])
    assert diff["D"] > 0.25 and not diff["agree"] and diff["ci_low"] > 0.2
    assert df.iloc[1]["verdict"] == "dip"
    with pytest.raises(ValueError, match="at least 2"):
        compare_dips({"flat": flat})


def test_compare_command_writes_csv_and_markdown_and_refuses_bad_input(tmp_path, capsys):
    t = table_of({1: notched(0.1), 2: notched(0.1, 1.5), 3: notched(0.12)})
    t.to_csv(tmp_path / "a.csv", index=False)
    out, md = tmp_path / "d.csv", tmp_path / "d.md"
    assert compare_main(["--profile", f"ours={tmp_path / 'a.csv'}", "--profile",
                         f"liggghts={tmp_path / 'a.csv'}", "--out", str(out),
                         "--out-md", str(md)]) == 0
    assert pd.read_csv(out)["kind"].tolist() == ["ensemble", "ensemble", "difference"]
    assert "liggghts - ours" in md.read_text()
    assert compare_main(["--profile", f"a={tmp_path / 'a.csv'}", "--profile", f"b={tmp_path / 'a.csv'}",
                         "--out", str(out), "--out-md", str(md), "--title", "same twice"]) == 0
    assert md.read_text().startswith("**same twice**")
    assert compare_main(["--profile", f"mu = 1={tmp_path / 'a.csv'}", "--profile", f"mu = 0.5={tmp_path / 'a.csv'}",
                         "--out", str(out)]) == 0
    assert pd.read_csv(out)["label"].tolist() == ["mu = 1", "mu = 0.5", "mu = 0.5 - mu = 1"]
    assert compare_main(["--profile", f"ours={tmp_path / 'a.csv'}", "--profile",
                         f"ours={tmp_path / 'a.csv'}", "--out", str(tmp_path / "x.csv")]) == 2
    assert "labels repeat" in capsys.readouterr().err
    assert not (tmp_path / "x.csv").exists()


def test_force_chain_figure_of_two_ensembles(tmp_path):
    """Lattice piles with and without a dip: one panel each, the representative seed drawn."""
    points = []
    for name, dip in (("flat", 0.0), ("dipped", 0.4)):
        runs = tmp_path / name
        for s in (1, 2, 3):
            synthetic_pile_run(runs / f"seed{s}", n_rows=10, dip=dip, seed=s, noise=0.05)
        table, _ = tidy_table([runs / f"seed{s}" for s in (1, 2, 3)])
        table.to_csv(tmp_path / f"{name}.csv", index=False)
        points += ["--point", f"{name}, mu_r = 0|{tmp_path / (name + '.csv')}|{runs}"]
    stem = tmp_path / "chains"
    assert figures_main(["chains", *points, "--out-stem", str(stem)]) == 0
    assert (tmp_path / "chains.png").stat().st_size > 10_000
    assert (tmp_path / "chains.pdf").stat().st_size > 0


def test_contrasts_give_each_pairs_difference_and_whether_it_is_resolved(tmp_path):
    rng = np.random.default_rng(5)
    # two different ensembles of one shape (every seed's apex 5 % below its flanks, at other
    # scales): D = 0.05 on both, a difference of exactly 0
    funnel0 = table_of({s: notched(0.05, 1 + 0.1 * s) for s in range(1, 11)})
    rain0 = table_of({s: notched(0.05, 3 - 0.2 * s) for s in range(1, 8)})
    funnel3, rain3 = noisy(rng, 0.3), noisy(rng, 0.0)
    paths = {}
    for name, t in (("f0", funnel0), ("r0", rain0), ("f3", funnel3), ("r3", rain3)):
        paths[name] = tmp_path / f"{name}.csv"
        t.to_csv(paths[name], index=False)
    out, md = tmp_path / "c.csv", tmp_path / "c.md"
    assert compare_main(["--pair", f"funnel - rain|0|{paths['f0']}|{paths['r0']}",
                         "--pair", f"funnel - rain|0.3|{paths['f3']}|{paths['r3']}",
                         "--out", str(out), "--out-md", str(md)]) == 0
    df = pd.read_csv(out)
    assert df["mu_r"].tolist() == [0.0, 0.3]
    assert df["D_difference"].to_numpy() == pytest.approx((df["D_a"] - df["D_b"]).to_numpy(), abs=1e-12)
    assert df["D_difference"].iloc[0] == pytest.approx(0.0, abs=1e-12)
    assert df["differ"].tolist() == [False, True]
    assert df["D_difference"].iloc[1] > 0.25
    assert "no difference resolved" in md.read_text() and "| differ |" in md.read_text()
    # the table as read: the difference with its interval in one cell
    shown = tmp_path / "shown.csv"
    assert compare_main(["--pair", f"funnel - rain|0|{paths['f0']}|{paths['r0']}",
                         "--out", str(out), "--out-table", str(shown)]) == 0
    row = pd.read_csv(shown, dtype=str).iloc[0]
    assert row[["contrast", "mu_r", "D(a)", "D(b)", "verdict"]].tolist() == [
        "funnel - rain", "0", "+0.050", "+0.050", "no difference resolved"]
    assert row["D(a) - D(b) [95 % CI]"].startswith(("+0.000 [", "-0.000 ["))
    assert compare_main(["--pair", "a|0|x.csv", "--out", str(out)]) == 2
    assert compare_main(["--out", str(out)]) == 2


def test_each_ensemble_against_the_first_as_read(tmp_path):
    """--profile's --out-table: one row per ensemble against the first, both D with their
    intervals, the seeds of each, the difference and agree / differ."""
    paths = []
    for name, t in (("a", table_of({s: notched(0.0) for s in range(1, 6)})),
                    ("b", table_of({s: notched(0.2, 1 + 0.1 * s) for s in range(1, 4)}))):
        paths.append(tmp_path / f"{name}.csv")
        t.to_csv(paths[-1], index=False)
    shown = tmp_path / "shown.csv"
    assert compare_main(["--profile", f"flat=map{paths[0]}".replace("map", ""),
                         "--profile", f"notched, mu = 0.5={paths[1]}",
                         "--out", str(tmp_path / "c.csv"), "--out-table", str(shown)]) == 0
    t = pd.read_csv(shown, dtype=str)
    assert len(t) == 1
    assert t.iloc[0].tolist() == ["flat", "notched, mu = 0.5", "+0.000 [+0.000, +0.000]",
                                  "+0.200 [+0.200, +0.200]", "5 / 3",
                                  "+0.200 [+0.200, +0.200]", "differ"]
