"""The dip index (postprocess.dip) and its calibration (postprocess.dip_power): exact answers on
hand-made profiles, the false-dip rate and the power on synthetic ensembles."""
import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from postprocess.dip import (bootstrap_ratio_ci, check_dip_table, clopper_pearson, dip_index, fieller_ratio_ci,
                             scaled_profile, single_run_dip, tidy_table, verdict, window_means)
from postprocess.dip_power import (analytic_power, bin_centres,
                                   dip_rejections, measure_scatter, model_window_sd, se_D,
                                   seeds_needed, shape, synthetic_ensemble, true_D)
from postprocess.synthetic import synthetic_pile_run

# bin noise of the order measured on the 1000-particle piles (README: the dip's power)
NOISE = {"sigma_bin": 0.5, "lag1_corr": 0.1, "sigma_seed": 0.05}


def table_of(profiles):
    """Tidy table of {seed: force per bin} on the index's bins."""
    x = bin_centres()
    return pd.DataFrame([{"seed": s, "x_over_L": xi, "force_N": fi}
                         for s, f in profiles.items() for xi, fi in zip(x, f)])


def test_flat_top_has_no_dip_and_a_notch_has_its_depth_exactly():
    x = bin_centres()
    flat = np.ones_like(x)
    notch = np.where(np.abs(x) < 0.1, 0.9, 1.0)      # the apex window 10 % low
    # two seeds that differ only by a factor: the ratio of means is that of each
    res = dip_index(table_of({1: flat, 2: 2 * flat}))
    assert res["D"] == pytest.approx(0.0, abs=1e-15)
    res = dip_index(table_of({1: notch, 2: 1.1 * notch, 3: 1.2 * notch}))
    assert res["D"] == pytest.approx(0.1, rel=1e-12)
    # seeds proportional to each other: a_i / f_i is the same for every seed, no width
    assert res["ci_low"] == pytest.approx(0.1, rel=1e-9)
    assert res["ci_high"] == pytest.approx(0.1, rel=1e-9)


def test_windows_are_four_apex_and_eight_flank_bins():
    x = bin_centres()
    f = np.zeros_like(x)
    f[np.abs(x) < 0.1] = 1.0                         # 4 bins: +-0.025, +-0.075
    f[(np.abs(x) > 0.2) & (np.abs(x) < 0.4)] = 2.0   # 8 bins: +-0.225 .. +-0.375
    assert (np.abs(x) < 0.1).sum() == 4 and ((np.abs(x) > 0.2) & (np.abs(x) < 0.4)).sum() == 8
    w = window_means(table_of({1: f, 2: f}))
    assert w["apex_N"].tolist() == [1.0, 1.0] and w["flank_N"].tolist() == [2.0, 2.0]
    assert dip_index(table_of({1: f, 2: f}))["D"] == 0.5


def test_fieller_interval_by_hand():
    # a = (1, 2, 3), f = (2, 2, 2): ratio 1, s_aa = 1, s_ff = s_af = 0; the interval is
    # mean(a) / 2 +- t(0.975, 2) sqrt(1 / 3) / 2
    r, lo, hi = fieller_ratio_ci(np.array([1.0, 2.0, 3.0]), np.array([2.0, 2.0, 2.0]))
    half = stats.t.ppf(0.975, 2) * math.sqrt(1 / 3) / 2
    assert r == 1.0 and lo == pytest.approx(1 - half, rel=1e-12)
    assert hi == pytest.approx(1 + half, rel=1e-12)
    # a denominator not distinguishable from 0: unbounded
    _, lo, hi = fieller_ratio_ci(np.array([1.0, 1.0, 1.0]), np.array([-1.0, 0.0, 1.5]))
    assert lo == -np.inf and hi == np.inf


def test_bootstrap_is_repeatable_and_brackets_the_estimate():
    rng = np.random.default_rng(0)
    a, f = 1 + 0.2 * rng.standard_normal(15), 1 + 0.2 * rng.standard_normal(15)
    r1 = bootstrap_ratio_ci(a, f, rng_seed=3)
    assert r1 == bootstrap_ratio_ci(a, f, rng_seed=3)
    assert r1[1] < r1[0] < r1[2]


def test_synthetic_shapes_have_their_exact_index():
    x = bin_centres()
    assert true_D(shape("flat", x), x) == pytest.approx(0.0, abs=1e-15)
    assert true_D(shape("hump", x), x) == pytest.approx(1 - 0.95 / 0.70, rel=1e-12)
    for depth in (0.03, 0.05, 0.10):
        assert true_D(shape("dip", x, depth), x) == pytest.approx(depth, rel=1e-12)
    # the dip leaves the flank window alone
    flank = (np.abs(x) > 0.2) & (np.abs(x) < 0.4)
    assert (shape("dip", x, 0.1)[flank] == 1.0).all()


def test_false_dip_rate_is_at_most_5_percent():
    """Flat top (D = 0) and hump (D < 0): the CI lies above 0 in at most 5 % of the ensembles.
    With 4000 ensembles the rate's Monte Carlo sd is 0.25 % at the expected 2.5 % (one tail of
    a 95 % interval), so the bound has a wide margin and the check still fails an interval
    that is too narrow by a third."""
    rng = np.random.default_rng(2012)
    for n in (10, 20):
        rate = dip_rejections("flat", n, NOISE, 4000, rng).mean()
        assert rate <= 0.05, (n, rate)
        assert rate >= 0.01, (n, rate)       # not a test that can never fire
        assert dip_rejections("hump", n, NOISE, 4000, rng).mean() == 0.0


def test_bootstrap_false_dip_rate_is_at_most_5_percent():
    rng = np.random.default_rng(7)
    rate = dip_rejections("flat", 20, NOISE, 400, rng, method="bootstrap", n_boot=400).mean()
    assert rate <= 0.05


def test_power_rises_with_depth_and_seeds_and_matches_the_analytic_one():
    """Monte Carlo power of 'CI above 0' against the normal approximation with the exact
    covariance of the window means: equal within 4 Monte Carlo sd where the power is large
    enough for the approximation (>= 0.3)."""
    rng = np.random.default_rng(5)
    quiet = {"sigma_bin": 0.15, "lag1_corr": 0.1, "sigma_seed": 0.05}
    for depth, n in ((0.05, 20), (0.10, 10), (0.10, 20)):
        mc = dip_rejections("dip", n, quiet, 3000, rng, depth).mean()
        an = analytic_power(depth, quiet, n)
        assert an >= 0.3
        assert abs(mc - an) < 4 * math.sqrt(an * (1 - an) / 3000) + 0.02, (depth, n, mc, an)
    assert analytic_power(0.05, NOISE, 40) > analytic_power(0.05, NOISE, 20) > \
        analytic_power(0.03, NOISE, 20)


def test_seeds_needed_reach_the_target_power():
    n = seeds_needed(0.05, NOISE)
    assert analytic_power(0.05, NOISE, n) >= 0.8 > analytic_power(0.05, NOISE, n - 1)
    # the standard error falls as 1 / sqrt(seeds)
    assert se_D("dip", NOISE, 80, 0.05) == pytest.approx(se_D("dip", NOISE, 20, 0.05) / 2)


def test_measured_scatter_recovers_the_noise_model():
    rng = np.random.default_rng(11)
    model = {"sigma_bin": 0.4, "lag1_corr": 0.25, "sigma_seed": 0.08}
    m = measure_scatter(synthetic_ensemble("flat", 600, model, rng))
    assert m["sigma_bin"] == pytest.approx(0.4, rel=0.05)
    assert m["lag1_corr"] == pytest.approx(0.25, abs=0.05)
    assert m["sigma_seed"] == pytest.approx(0.08, rel=0.25)
    apex_sd, flank_sd = model_window_sd(model)
    assert m["apex_window_rel_sd"] == pytest.approx(apex_sd, rel=0.1)
    assert m["flank_window_rel_sd"] == pytest.approx(flank_sd, rel=0.1)


def test_old_ratio_is_biased_below_one_on_a_flat_profile():
    """The apex / flank-maximum ratio reads a dip where there is none (module docstring)."""
    rng = np.random.default_rng(1)
    res = dip_index(synthetic_ensemble("flat", 40, NOISE, rng))
    assert res["ratio_apex_flank_max"] + res["ratio_apex_flank_max_ci95"] < 0.9
    assert res["ci_low"] < 0 < res["ci_high"]


def test_single_run_criterion_and_its_exact_interval():
    w = pd.DataFrame({"apex_N": [0.9, 0.9, 1.0, 0.96],
                      "flank_left_N": [1.0, 1.0, 1.0, 1.0],
                      "flank_right_N": [1.0, 0.94, 1.0, 1.0]})
    assert single_run_dip(w).tolist() == [True, False, False, False]
    lo, hi = clopper_pearson(0, 20)
    assert lo == 0.0 and hi == pytest.approx(1 - 0.025 ** (1 / 20), rel=1e-9)


def test_verdicts():
    assert verdict({"ci_low": 0.01, "ci_high": 0.2}) == "dip"
    assert verdict({"ci_low": -0.1, "ci_high": 0.04}) == "no dip"
    assert verdict({"ci_low": -0.1, "ci_high": 0.2}) == "not resolved at this power"


def test_tidy_table_of_synthetic_runs_is_apex_aligned_and_scaled(tmp_path):
    """Lattice piles (postprocess.synthetic): the flank lines cross over the apex, L is half
    the base width of the flank lines, and a Gaussian dip of the base forces reads as D > 0."""
    runs = []
    for seed, dip in ((1, 0.0), (2, 0.0)):
        path, _ = synthetic_pile_run(tmp_path / f"s{seed}", n_rows=14, angle_deg=20.0,
                                     dip=dip, seed=seed, apex_x_m=0.003)
        runs.append(path)
    table, piles = tidy_table(runs)
    assert list(piles["seed"]) == [1, 2]
    assert (piles["centre_from"] == "flank_fits").all()
    assert piles["x_ref_m"].to_numpy() == pytest.approx(0.003, abs=0.7e-3)
    # 14 rows of 1.4 mm discs at 20 deg: a base of about 2 * 14 * 1.212 mm / tan 20 deg
    assert piles["L_m"].to_numpy() == pytest.approx(14 * 1.4e-3 * math.sqrt(3) / 2
                                                    / math.tan(math.radians(20)), rel=0.15)
    prof, frame = scaled_profile(runs[0])
    assert prof["x_over_L"].diff().dropna().to_numpy() == pytest.approx(0.05)
    assert prof["force_N"].sum() == pytest.approx(
        pd.read_csv(runs[0] / "base_contacts.csv")["fn_N"].sum(), rel=1e-12)
    # the lattice pile passes its weight down and spreads it (each disc halves its load to the
    # two below): a hump, D < 0 (between the hydrostatic -0.36 and flat 0); a 40 % Gaussian
    # dip of 4 d of the base forces under the apex raises D by far more than the noise of 3 runs
    hump = dip_index(tidy_table(runs)[0])["D"]
    assert 1 - 0.95 / 0.70 < hump < -0.1
    dipped = [synthetic_pile_run(tmp_path / f"d{s}", n_rows=14, angle_deg=20.0, dip=0.4,
                                 seed=s)[0] for s in (1, 2, 3)]
    assert dip_index(tidy_table(dipped)[0])["D"] > hump + 0.3
    with pytest.raises(ValueError, match="repeat a seed"):
        tidy_table([runs[0], runs[0]])


def test_bad_tables_are_refused_by_name():
    with pytest.raises(ValueError, match="lacks column"):
        dip_index(pd.DataFrame({"seed": [1], "x_over_L": [0.0]}))
    with pytest.raises(ValueError, match="no bin in the apex window"):
        dip_index(pd.DataFrame({"seed": [1, 1], "x_over_L": [0.3, -0.3], "force_N": [1.0, 1.0]}))
    with pytest.raises(ValueError, match="at least 2 seeds"):
        dip_index(table_of({1: np.ones(40)}))


def test_failure_columns_give_the_clog_rate_over_every_seed_tried(tmp_path):
    import json
    from postprocess.dip import failure_columns
    from postprocess.synthetic import synthetic_pile_run
    used = [synthetic_pile_run(tmp_path / f"ok{s}", n_rows=6, seed=s)[0] for s in range(1, 18)]
    records = []
    for i, reason in enumerate(["clogged", "clogged", "blow-up"]):
        d = tmp_path / f"seed{20 + i}"
        d.mkdir()
        (d / "run.json").write_text(json.dumps({"status": "failed", "reason": reason,
                                                "seed": 20 + i}))
        records.append(d)
    cols = failure_columns(used, records)
    assert cols["n_seeds_tried"] == 20 and cols["n_failed"] == 3
    assert cols["failed_reasons"] == "blow-up: 1; clogged: 2"
    assert cols["clog_rate"] == 0.1
    # exact binomial 95 % interval of 2 / 20 (beta quantiles, hand-checked: 0.0123, 0.3170)
    assert round(cols["clog_rate_ci_low"], 4) == 0.0123
    assert round(cols["clog_rate_ci_high"], 4) == 0.3170
    none = failure_columns(used[:3], [])
    assert none["n_failed"] == 0 and none["clog_rate"] == 0 and none["failed_reasons"] == ""
    # a listed failed record that settled (status ok) is no failure: it rejoins the ensemble
    rejoined = synthetic_pile_run(tmp_path / "seed30", n_rows=6, seed=30)[0]
    cols = failure_columns(used[:3], [records[0], rejoined])
    assert cols["n_seeds_tried"] == 5 and cols["n_failed"] == 1
    assert cols["clog_rate"] == 0.2 and cols["listed_failed_settled"] == "30"


def test_a_dip_table_is_read_as_its_one_row_with_the_columns_its_reader_needs():
    """Every reader of a dip table (the answer, the shape study) checks it in one place: one
    row, the columns it names; anything else is one line naming the table and what it lacks."""
    row = check_dip_table(pd.DataFrame([{"D": 0.1, "n_seeds_tried": 5}]), ("D", "n_seeds_tried"), "t")
    assert row["D"] == 0.1 and row["n_seeds_tried"] == 5
    with pytest.raises(ValueError, match=r"^t: dip table lacks n_seeds_tried, n_failed \(postprocess.dip"):
        check_dip_table(pd.DataFrame([{"D": 0.1}]), ("D", "n_seeds_tried", "n_failed"), "t")
    with pytest.raises(ValueError, match="^t: dip table has 2 rows, one expected"):
        check_dip_table(pd.DataFrame([{"D": 0.1}, {"D": 0.2}]), ("D",), "t")
