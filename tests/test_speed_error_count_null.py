"""The permutation null of the verdict's count of quantities above their noise floors: exact
hand values, the pooled ensemble against the ensembles it regroups, the count of the real
labelling against the study's own analysis, and the test's rate on synthetic studies."""
import numpy as np
import pytest

from tests.test_speed_error import synthetic_tree
from validation.speed_error.compare import Ensemble, errors
from validation.speed_error.count_null import (PooledPile, calibration, count_above, count_null,
                                               main, permutation_p)
from validation.speed_error.study import analyse, load_study


def test_count_and_p_value_by_hand():
    errs = {"a": (0.3, 0.2, 0.3), "b": (0.1, 0.2, -0.1), "c": (0.0, 0.0, 0.0),
            "d": (np.nan, 0.1, np.nan), "e": (0.5, np.nan, 0.5)}
    assert count_above(errs) == 1
    # observed 3 among draws [0, 1, 3, 5]: (1 + 2) / (1 + 4)
    assert permutation_p(3, [0, 1, 3, 5]) == pytest.approx(0.6)
    assert permutation_p(9, [0] * 19) == pytest.approx(0.05)


def test_a_subset_of_the_pooled_runs_is_the_ensemble_of_those_runs(tmp_path):
    path, runs = synthetic_tree(tmp_path)
    ref_dirs = [runs / "reference" / "ours" / f"seed{s}" for s in range(1, 7)]
    same_dirs = [runs / "same" / "ours" / f"seed{s}" for s in range(11, 16)]
    pool = Ensemble(ref_dirs + same_dirs, 1.4e-3)
    by_subset = errors(pool.subset(range(6, 11)), pool.subset(range(6)))
    direct = errors(Ensemble(same_dirs, 1.4e-3), Ensemble(ref_dirs, 1.4e-3))
    assert by_subset.keys() == direct.keys()
    for q in direct:
        np.testing.assert_allclose(by_subset[q], direct[q], equal_nan=True)


def test_the_real_labelling_counts_as_the_analysis_and_a_real_change_is_past_chance(tmp_path):
    path, runs = synthetic_tree(tmp_path)
    table, _ = analyse(load_study(path), runs)
    for setting in ("same", "dip"):
        rows = table[table["setting"] == setting]
        expected = int(((rows["error"] > rows["noise_floor"]) & rows["error"].notna()
                        & rows["noise_floor"].notna()).sum())
        pile = PooledPile(path, runs, setting)
        assert pile.count(pile.is_ref) == expected
    assert expected >= 4          # the deep dip moves the profile, D and the apex forces
    per_pile, (obs, null) = count_null({"dip": PooledPile(path, runs, "dip")}, draws=99)
    assert obs == expected and len(null) == 99
    # most relabellings mix the 5 dipped runs into both groups and count nothing; those that
    # keep them (nearly) apart count as many as the real one: no draw counts more
    assert np.median(null) == 0 and null.max() <= obs
    assert permutation_p(obs, null) < 0.1


def test_the_count_test_holds_its_level_on_synthetic_studies_and_sees_a_change():
    """Correlated quantities (rho 0.6): the naive reading of the count (above twice the
    chance count) fires more often than 5 % when nothing changes; the permutation test holds
    its level.  A count saturates: two quantities moved by 3 sd count 2, which chance reaches
    often enough that the test sees them in about half the studies."""
    null = calibration(n=10, quantities=6, piles=2, rho=0.6, datasets=80, draws=60, seed=4,
                       cases=((0, 0, 0.0),)).iloc[0]
    assert null["rate"] <= 0.1 and null["naive_rate"] > 0.1
    power = calibration(n=10, quantities=6, piles=2, rho=0.0, datasets=80, draws=60, seed=4,
                        cases=((1, 2, 3.0),)).iloc[0]
    assert power["case"] == "power: 2 quantities of 1 pile(s) shift 3 sd"
    assert power["rate"] >= 0.3


def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "c.csv"
    assert main(["--settings", "x", "--pile", "only-a-name", "--out", str(out)]) == 2
    assert main(["--settings", "x", "--pile", f"p={tmp_path}/no.yaml={tmp_path}", "--out",
                 str(out)]) == 2
    path, runs = synthetic_tree(tmp_path)
    assert main(["--settings", "same", "--pile", f"p={path}={runs}", "--draws", "5",
                 "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and all(e.startswith("error: ") for e in err)
    assert "--draws 5" in err[2]
    assert not out.exists()
