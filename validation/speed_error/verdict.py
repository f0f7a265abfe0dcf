"""One setting for several piles: the verdict of candidate settings over several speed-error
studies (each a pile of its own, e.g. the dip map's points, validation/speed_error/dip/).

    python -m validation.speed_error.verdict \\
        --table "funnel, mu_r 0.3=results/speed_error_dip/funnel_multi_mur0p3/speed_error.csv" \\
        --table "rain, mu_r 0.3=results/speed_error_dip/rain_multi_mur0p3/speed_error.csv" \\
        --out results/speed_error_dip/verdict.csv
    python -m validation.speed_error.verdict --calibrate --out results/speed_error_dip/calibration.csv

Per pile and setting (each speed_error.csv from `python -m validation.speed_error study`): the
settled piles, the particle-steps saved against the reference, and every quantity (compare.py:
the mean profile, D, apex force, height, angle, lost grains, the clog rate, ...) whose error is
above its noise floor.  The noise floor is the 95 % Welch CI half width of the difference of two
independent ensembles, so each quantity alone is "above" with probability 0.05 when the setting
changes nothing (tests/test_speed_error_verdict.py draws that null).  Over m quantities and k
piles a setting would then show about 0.05 m k exceedances by chance alone, so the verdict is
family-wise: each test's p value (Student's t at the smaller ensemble's size - 1 degrees of
freedom, p_value) goes through Holm's step-down over all the setting's tests at 5 %; "within noise" =
no test rejected.  Rows: pile, setting, ok/runs, particle-step ratio, exceedances (error %
(noise %)), the smallest Holm-adjusted p, the verdict; and one row per setting over every pile.
The count of exceedances over every pile is set beside 0.05 x the tests, which assumes
independent quantities; count_null.py gives it a permutation null that keeps their correlation.
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from postprocess.dip import welch_half_width
from validation.speed_error.compare import LABELS

LEVEL = 0.05
Z95 = 1.959963984540054


def above_floor(error, noise):
    """An error above its noise floor, both finite (what the verdict counts)."""
    return math.isfinite(error) and math.isfinite(noise) and error > noise


def p_value(error, noise, dof=math.inf):
    """Two-sided p of a difference whose 95 % half width is noise: t = error / noise x the
    95 % quantile of Student's t with dof degrees of freedom (Welch's dof is not in the table:
    the smaller ensemble's size - 1, its lower bound, keeps p from being too small in the tails
    where Holm's thresholds are)."""
    if not (math.isfinite(error) and math.isfinite(noise)) or noise <= 0:
        return math.nan
    if not math.isfinite(dof):
        return math.erfc(Z95 * error / noise / math.sqrt(2.0))
    from scipy import stats
    t = error / noise * stats.t.ppf(0.975, dof)
    return float(2.0 * stats.t.sf(t, dof))


def holm_adjusted(ps):
    """Holm's step-down adjusted p values (same order as ps; NaN stays NaN)."""
    idx = [i for i, p in enumerate(ps) if math.isfinite(p)]
    order = sorted(idx, key=lambda i: ps[i])
    m = len(order)
    out = [math.nan] * len(ps)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * ps[i]))
        out[i] = running
    return out


def mean_difference_half_width(a, b):
    """|difference of means| and its Welch 95 % half width of each row of a (k, n_a) against the
    same row of b (k, n_b)."""
    err = np.abs(a.mean(1) - b.mean(1))
    hw = np.array([welch_half_width(x.std(ddof=1), a.shape[1], y.std(ddof=1), b.shape[1])
                   for x, y in zip(a, b)])
    return err, hw


def null_draws(rng, n_a, n_b, shift_sd=0.0, draws=4000):
    """|difference of means| and its Welch 95 % half width for draws pairs of ensembles of
    n_a and n_b values from unit normals, the second shifted by shift_sd."""
    a = rng.normal(0.0, 1.0, (draws, n_a))
    b = rng.normal(shift_sd, 1.0, (draws, n_b))
    return mean_difference_half_width(a, b)


def calibration(n=10, tests=36, families=600, seed=5):
    """The rule on synthetic ensembles of n against n with a known answer: its false-positive
    rate per test and per family of `tests` null tests (raw, and Holm at the smaller
    ensemble's size - 1 degrees of freedom), and its power per test against shifts of one and
    two standard deviations."""
    rng = np.random.default_rng(seed)
    rows = []
    err, hw = null_draws(rng, n, n)
    rows.append({"case": f"null, one test ({n} against {n} seeds)",
                 "rate": float(np.mean(err > hw)), "expected": LEVEL})
    raw = holm = 0
    for _ in range(families):
        err, hw = null_draws(rng, n, n, draws=tests)
        raw += bool(np.any(err > hw))
        holm += any(p < LEVEL for p in holm_adjusted([p_value(e, h, n - 1)
                                                      for e, h in zip(err, hw)]))
    rows.append({"case": f"null, {tests} tests: any above noise", "rate": raw / families,
                 "expected": 1 - (1 - LEVEL) ** tests})
    rows.append({"case": f"null, {tests} tests: any rejected by Holm", "rate": holm / families,
                 "expected": LEVEL})
    for shift in (1.0, 2.0):
        err, hw = null_draws(rng, n, n, shift_sd=shift)
        rows.append({"case": f"power, one test, shift {shift:g} sd", "rate": float(np.mean(err > hw)),
                     "expected": float("nan")})
    return pd.DataFrame(rows)


def setting_rows(tables, settings, engine="ours"):
    """(rows, overall): one row per (pile, setting) and one per setting."""
    rows, overall = [], []
    for setting in settings:
        tests = []                       # (pile, quantity, error, noise, p)
        per_pile = []
        for pile, t in tables.items():
            g = t[(t["setting"] == setting) & (t["engine"] == engine)]
            if g.empty:
                raise ValueError(f"{pile}: no setting {setting!r} of {engine} in its table")
            r0 = g.iloc[0]
            ref = t[(t["setting"] == "reference") & (t["engine"] == engine)]
            n_ref = int(ref["n_ok"].iloc[0]) if len(ref) else int(r0["n_ok"])
            dof = max(1, min(int(r0["n_ok"]), n_ref) - 1)
            for _, r in g.iterrows():
                tests.append((pile, r["quantity"], float(r["error"]), float(r["noise_floor"]),
                              p_value(float(r["error"]), float(r["noise_floor"]), dof)))
            per_pile.append((pile, r0))
        adj = holm_adjusted([t[4] for t in tests])
        for pile, r0 in per_pile:
            mine = [(t, a) for t, a in zip(tests, adj) if t[0] == pile]
            above = [f"{LABELS.get(t[1], t[1])} {100 * t[2]:.2g} ({100 * t[3]:.2g})"
                     for t, _ in mine if above_floor(t[2], t[3])]
            rejected = [LABELS.get(t[1], t[1]) for t, a in mine if math.isfinite(a) and a < LEVEL]
            p_min = min((a for _, a in mine if math.isfinite(a)), default=math.nan)
            fails = "" if pd.isna(r0["failures"]) else f" ({r0['failures']})"
            rows.append({"pile": pile, "setting": setting,
                         "settled": f"{int(r0['n_ok'])} of {int(r0['n_runs'])}{fails}",
                         "fewer_particle_steps": float(r0["step_ratio_vs_reference"]),
                         "above_noise": "; ".join(above) or "none",
                         "holm_p_min": p_min,
                         "verdict": ("differs: " + ", ".join(rejected)) if rejected
                         else "within noise"})
        rejected_all = [f"{t[0]}: {LABELS.get(t[1], t[1])}" for t, a in zip(tests, adj)
                        if math.isfinite(a) and a < LEVEL]
        n_above = sum(1 for t in tests if above_floor(t[2], t[3]))
        n_tests = sum(1 for t in tests if math.isfinite(t[4]))
        overall.append({"pile": "every pile", "setting": setting,
                        "settled": f"{n_tests} tests",
                        "fewer_particle_steps": float("nan"),
                        "above_noise": f"{n_above} of {n_tests} above noise "
                                       f"(by chance alone about {LEVEL * n_tests:.1f})",
                        "holm_p_min": min((a for a in adj if math.isfinite(a)),
                                          default=math.nan),
                        "verdict": ("differs: " + "; ".join(rejected_all)) if rejected_all
                        else "within noise (family-wise 5 %)"})
    return rows, overall


def write_table(table, out):
    """The table as CSV at out (its folder made) and printed."""
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(out, index=False)
    print(table.to_string(index=False))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calibrate", action="store_true",
                    help="only the rule's null calibration (false-positive rates, power)")
    ap.add_argument("--table", action="append", metavar="PILE=CSV",
                    help="a pile's speed_error.csv (repeat)")
    ap.add_argument("--settings", default=None,
                    help="comma-separated candidates (default: every setting but the reference)")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    if args.calibrate:
        write_table(calibration(), args.out)
        return 0
    if not args.table:
        print("error: --table PILE=CSV is needed (or --calibrate)", file=sys.stderr)
        return 2
    tables = {}
    for spec in args.table:
        pile, sep, path = spec.partition("=")
        if not sep or not Path(path).is_file():
            print(f"error: --table {spec!r}: want PILE=CSV with an existing file", file=sys.stderr)
            return 2
        tables[pile] = pd.read_csv(path)
    first = next(iter(tables.values()))
    settings = args.settings.split(",") if args.settings else \
        [s for s in dict.fromkeys(first["setting"]) if s != "reference"]
    try:
        rows, overall = setting_rows(tables, settings)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    write_table(pd.DataFrame(rows + overall), args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
