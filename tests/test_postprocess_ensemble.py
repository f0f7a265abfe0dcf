"""Ensembles: t-based confidence intervals, apex-aligned averaging of shifted piles."""
import math

import numpy as np
import pandas as pd
import pytest

from postprocess import ensemble
from postprocess.ensemble import aggregate, ci95_half_width, mean_sd_ci, write_aggregate
from postprocess.synthetic import (lattice_loads, synthetic_pile_run, synthetic_scene,
                                   triangular_pile, write_synthetic_run)
from rundir.contract import RunDirError, write_failed_run

D = 1.4e-3
T_975_DOF2 = 4.302652729749464    # Student t, 97.5 % quantile, 2 dof (tables: 4.303)
T_975_DOF4 = 2.7764451051977987   # 4 dof (tables: 2.776)


def test_ci_of_a_known_sample():
    # 1..5: mean 3, sd sqrt(2.5), half width t(0.975, 4) sqrt(2.5) / sqrt(5)
    assert ci95_half_width([1, 2, 3, 4, 5]) == pytest.approx(T_975_DOF4 * math.sqrt(0.5))
    mean, sd, ci = mean_sd_ci([1, 2, 3, 4, 5, np.nan])      # NaN dropped
    assert (mean, sd) == (3.0, pytest.approx(math.sqrt(2.5)))
    assert ci == pytest.approx(2.7764451051977987 * math.sqrt(2.5) / math.sqrt(5))
    assert math.isnan(ci95_half_width([4.0]))


def scaled_pile_run(path, apex_x_m, scale, seed):
    """A 10-row lattice pile with its apex at apex_x_m and base forces multiplied by scale."""
    scene = synthetic_scene(1, D)
    p = triangular_pile(10, 20.0, D, scene["particles"]["density_kg_m3"], apex_x_m)
    scene = synthetic_scene(len(p), D)
    scene["seed"] = seed
    _, base = lattice_loads(p, scene["gravity_m_s2"])
    base["fn_N"] *= scale
    return write_synthetic_run(path, p, base, scene, 0.5), base


def test_apex_aligned_mean_of_shifted_piles(tmp_path):
    # the same pile at three offsets (whole bins), forces x1, x2, x3: aligned mean = 2 x one
    # pile's profile, sd = 1 x, CI = t(0.975, 2) x / sqrt(3)
    dirs, bases = [], []
    for k, (shift, scale) in enumerate([(0.0, 1.0), (7 * D, 2.0), (-4 * D, 3.0)]):
        d, b = scaled_pile_run(tmp_path / f"s{k}", shift, scale, k)
        dirs.append(d)
        bases.append(b)
    prof, summary = aggregate(dirs, bin_width_m=D, label="three")
    one = bases[0].assign(bin=np.floor(np.round(bases[0]["x_m"] / D + 0.5, 9)).astype(int))
    one = one.groupby("bin")["fn_N"].sum()
    got = prof.set_index("bin")
    assert len(one) > 10
    for k, f in one.items():
        assert got.loc[k, "n_runs"] == 3
        assert got.loc[k, "force_N_mean"] == pytest.approx(2 * f, rel=1e-12)
        assert got.loc[k, "force_N_sd"] == pytest.approx(f, rel=1e-9)
        assert got.loc[k, "force_N_ci95"] == pytest.approx(T_975_DOF2 * f / math.sqrt(3), rel=1e-9)
        assert got.loc[k, "x_rel_apex_m"] == pytest.approx(k * D)
    # bins away from the piles are zero in every run
    assert got.loc[40, "force_N_mean"] == 0.0
    assert got.loc[0, "stress_Pa_mean"] == pytest.approx(2 * one[0] / (D * D), rel=1e-12)
    # metric summary: the apex force is the bin-0 force of each run
    assert summary["n_runs"].iloc[0] == 3 and summary["label"].iloc[0] == "three"
    assert summary["apex_force_N_mean"].iloc[0] == pytest.approx(2 * one[0], rel=1e-12)
    assert summary["apex_force_N_ci95"].iloc[0] == pytest.approx(
        T_975_DOF2 * one[0] / math.sqrt(3), rel=1e-9)
    assert summary["height_m_ci95"].iloc[0] == pytest.approx(0.0, abs=1e-15)


def test_base_aligned_mean_does_not_line_shifted_piles_up(tmp_path):
    dirs = [scaled_pile_run(tmp_path / f"s{k}", s, 1.0, k)[0] for k, s in enumerate([0.0, 10 * D])]
    apex_mean, _ = aggregate(dirs, bin_width_m=D, align="apex")
    base_mean, _ = aggregate(dirs, bin_width_m=D, align="base")
    assert "x_m" in base_mean and "x_rel_apex_m" in apex_mean
    peak = apex_mean["force_N_mean"].max()
    assert base_mean["force_N_mean"].max() < peak
    assert apex_mean["force_N_sd"].max() == pytest.approx(0.0, abs=1e-15)


def test_runs_of_different_sizes_need_an_explicit_bin_width(tmp_path):
    a, _ = synthetic_pile_run(tmp_path / "a", n_rows=5, diameter_m=1.4e-3)
    b, _ = synthetic_pile_run(tmp_path / "b", n_rows=5, diameter_m=1.5e-3)
    with pytest.raises(ValueError, match="give bin_width_m"):
        aggregate([a, b])
    prof, _ = aggregate([a, b], bin_width_m=1.45e-3)
    assert prof["n_runs"].max() == 2


def test_a_failed_run_is_refused_with_its_reason(tmp_path):
    a, _ = synthetic_pile_run(tmp_path / "a", n_rows=5)
    bad = write_failed_run(tmp_path / "bad", {"engine": {"name": "x"}}, synthetic_scene(10, D),
                           "did not settle")
    with pytest.raises(RunDirError, match="did not settle"):
        aggregate([a, bad])


def test_cli_writes_profile_summary_and_runs(tmp_path):
    dirs = [str(synthetic_pile_run(tmp_path / f"s{k}", n_rows=6, seed=k, noise=0.1)[0])
            for k in range(3)]
    out = {k: tmp_path / f"{k}.csv" for k in ("p", "s", "r")}
    assert ensemble.main(dirs + ["--label", "g", "--profile-out", str(out["p"]), "--summary-out",
                                 str(out["s"]), "--runs-out", str(out["r"])]) == 0
    prof, summ, runs = (pd.read_csv(out[k]) for k in ("p", "s", "r"))
    assert set(prof["label"]) == {"g"} and prof["n_runs"].max() == 3
    assert len(summ) == 1 and summ["n_runs"].iloc[0] == 3
    assert len(runs) == 3
    assert summ["apex_force_N_mean"].iloc[0] == pytest.approx(runs["apex_force_N"].mean())
    p2, s2, _ = write_aggregate(dirs, tmp_path / "p2.csv", tmp_path / "s2.csv")
    assert s2["dip_ratio_mean_ci95"].iloc[0] == pytest.approx(
        ci95_half_width(runs["dip_ratio_mean"]))
