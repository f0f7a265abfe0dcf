"""How many quantities above their noise floors is too many?  A permutation null of the count.

    python -m validation.speed_error.count_null --settings implicit_dt0.1,onset_dt0.4_sweeps3 \\
        --pile "funnel, mu_r 0=validation/speed_error/dip/funnel_multi_mur0.yaml=runs/speed_error_dip/funnel_multi_mur0" \\
        --pile ... --draws 400 --out results/speed_error_dip/count_null.csv
    python -m validation.speed_error.count_null --calibrate --out results/speed_error_dip/count_null_calibration.csv

The verdict (verdict.py) counts, over every pile of a setting, the quantities whose error is
above its noise floor, and sets the count beside 0.05 x the number of tests.  That chance
count assumes independent tests; the quantities of one pile are not (a taller pile is also
steeper and carries a larger apex force).  This null keeps their correlation: under "the
setting changes nothing" the runs of the reference and of the setting are exchangeable, so
each draw pools the two sets of runs tried (settled and clogged) of every pile, deals them out
again at the same sizes, and recounts the quantities above their floors over all piles with
the study's own error code (compare.errors, compare.clog_rate_error).  The count's p value is
(1 + draws counting at least as many) / (1 + draws): valid at any size, exact up to the draws.
"""
import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from validation.speed_error.compare import Ensemble, clog_rate_error, errors
from validation.speed_error.study import load_study, run_records, tried_runs
from validation.speed_error.verdict import LEVEL, above_floor, mean_difference_half_width, write_table


def count_above(errs):
    """Quantities whose error is above its noise floor (both finite), as the verdict counts."""
    return sum(1 for err, noise, _ in errs.values() if above_floor(float(err), float(noise)))


def permutation_p(observed, null_counts):
    """P(a null count >= the observed one), with the observed labelling among the draws."""
    null_counts = np.asarray(null_counts)
    return float((1 + np.sum(null_counts >= observed)) / (1 + len(null_counts)))


class PooledPile:
    """The runs tried of the reference and one setting of one pile, pooled: every settled run
    read once, so a relabelling only regroups them."""

    def __init__(self, study_path, runs_root, setting):
        study = load_study(study_path)
        recs = run_records(study, runs_root, engines=("ours",))
        ref = study["reference"]
        recs = tried_runs(recs[recs["setting"].isin([ref, setting])])
        if not (recs["setting"] == setting).any():
            raise ValueError(f"{runs_root}: no run of setting '{setting}'")
        self.reasons = [None if pd.isna(r) else r for r in recs["reason"]]
        self.is_ref = (recs["setting"] == ref).to_numpy()
        self.ok = (recs["status"] == "ok").to_numpy()
        ok_dirs = list(recs.loc[self.ok, "dir"])
        if self.ok[self.is_ref].sum() < 2 or self.ok[~self.is_ref].sum() < 2:
            raise ValueError(f"{runs_root}: the reference and '{setting}' need 2 settled runs each")
        self.pool = Ensemble(ok_dirs, float(study["bin_width_m"]))
        # index of each tried run among the settled ones (-1: it failed)
        self.ok_index = np.cumsum(self.ok) - 1
        self.ok_index[~self.ok] = -1

    def count(self, is_ref):
        """Quantities above their floors with the runs labelled by is_ref (True: reference)."""
        ref = self.pool.subset(self.ok_index[is_ref & self.ok])
        ens = self.pool.subset(self.ok_index[~is_ref & self.ok])
        errs = errors(ens, ref)
        errs["clog_rate"] = clog_rate_error([r for r, f in zip(self.reasons, is_ref) if not f],
                                            [r for r, f in zip(self.reasons, is_ref) if f])
        return count_above(errs)

    def null_counts(self, rng, draws):
        """The count under draws relabellings that keep the two sizes."""
        out = np.empty(draws, int)
        for k in range(draws):
            out[k] = self.count(rng.permutation(self.is_ref))
        return out


def count_null(piles, draws=400, seed=11):
    """{pile: (observed, null counts)} and the total over the piles (independent relabellings
    per pile: the piles are independent runs)."""
    rng = np.random.default_rng(seed)
    out = {name: (p.count(p.is_ref), p.null_counts(rng, draws)) for name, p in piles.items()}
    total = (sum(o for o, _ in out.values()), sum(c for _, c in out.values()))
    return out, total


def summary_rows(setting, per_pile, total):
    rows = []
    for name, (obs, null) in list(per_pile.items()) + [("every pile", total)]:
        rows.append({"pile": name, "setting": setting, "above_noise": int(obs),
                     "null_mean": float(np.mean(null)),
                     "null_95th": float(np.percentile(null, 95)),
                     "p_value": permutation_p(obs, null), "draws": len(null),
                     "verdict": "more than chance" if permutation_p(obs, null) < LEVEL
                     else "within chance"})
    return rows


# ------------------------------------------------------------------ calibration on synthetic runs

def correlated_runs(rng, n, quantities, rho, shift):
    """n runs of unit-variance quantities with correlation rho between every pair, shifted by
    shift (one value per quantity)."""
    common = rng.normal(size=(n, 1))
    own = rng.normal(size=(n, quantities))
    return np.sqrt(rho) * common + np.sqrt(1 - rho) * own + shift


def synthetic_count(x, is_ref):
    """Quantities whose |difference of means| is above its Welch 95 % half width."""
    err, hw = mean_difference_half_width(x[is_ref].T, x[~is_ref].T)
    return int(np.sum(err > hw))


# (piles shifted, quantities shifted in each, shift in sd): nothing, then changes of the size
# the dip piles' checks can see
CALIBRATION_CASES = ((0, 0, 0.0), (1, 2, 1.0), (1, 2, 2.0), (3, 2, 1.0))


def calibration(n=20, quantities=9, piles=4, rho=0.6, datasets=200, draws=200, seed=3,
                cases=CALIBRATION_CASES):
    """The count test on synthetic studies of known answer: piles x quantities correlated at
    rho, n runs per setting.  Per case its rejection rate at 5 % (the false-positive rate when
    nothing is shifted, else its power), beside the naive rule 'count above twice the chance
    count 0.05 m' (what reading the count against 0.05 m suggests)."""
    rng = np.random.default_rng(seed)
    m = piles * quantities
    naive_bar = 2 * LEVEL * m
    is_ref = np.r_[np.ones(n, bool), np.zeros(n, bool)]
    rows = []
    for n_piles, per_pile, shift_sd in cases:
        hits = naive = 0
        for _ in range(datasets):
            studies = []
            for p in range(piles):
                shift = np.zeros(quantities)
                if p < n_piles:
                    shift[:per_pile] = shift_sd
                studies.append(np.vstack([correlated_runs(rng, n, quantities, rho, 0.0),
                                          correlated_runs(rng, n, quantities, rho, shift)]))
            obs = sum(synthetic_count(x, is_ref) for x in studies)
            null = np.zeros(draws, int)
            for x in studies:
                null += [synthetic_count(x, rng.permutation(is_ref)) for _ in range(draws)]
            hits += permutation_p(obs, null) < LEVEL
            naive += obs > naive_bar
        case = ("null: the setting changes nothing" if n_piles == 0 else
                f"power: {per_pile} quantities of {n_piles} pile(s) shift {shift_sd:g} sd")
        rows.append({"case": case, "rate": hits / datasets, "naive_rate": naive / datasets,
                     "expected": LEVEL if n_piles == 0 else np.nan, "tests": m, "rho": rho,
                     "n_per_setting": n, "datasets": datasets, "draws": draws})
    return pd.DataFrame(rows)


def parse_pile(text):
    name, sep, rest = text.partition("=")
    study, sep2, runs = rest.partition("=")
    if not (sep and sep2 and name and study and runs):
        raise ValueError(f"--pile wants NAME=STUDY_YAML=RUNS_DIR, got '{text}'")
    if not Path(study).is_file() or not Path(runs).is_dir():
        raise ValueError(f"--pile '{text}': {study} is no file or {runs} no directory")
    return name, study, runs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calibrate", action="store_true", help="only the synthetic calibration")
    ap.add_argument("--settings", help="comma-separated candidates (each one's runs against the "
                    "reference, relabelled with the same draws)")
    ap.add_argument("--pile", action="append", default=[], metavar="NAME=STUDY_YAML=RUNS_DIR")
    ap.add_argument("--draws", type=int, default=400)
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    try:
        if args.calibrate:
            table = calibration()
        else:
            if not args.settings or not args.pile:
                raise ValueError("--settings and at least one --pile are needed (or --calibrate)")
            if args.draws < 19:
                raise ValueError(f"--draws {args.draws}: at least 19 to reach p < 0.05")
            specs = [parse_pile(p) for p in args.pile]
            rows = []
            for setting in args.settings.split(","):
                piles = {name: PooledPile(study, runs, setting) for name, study, runs in specs}
                per_pile, total = count_null(piles, args.draws)
                rows += summary_rows(setting, per_pile, total)
            table = pd.DataFrame(rows)
    except (ValueError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    write_table(table, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
