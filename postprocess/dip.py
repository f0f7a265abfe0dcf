"""The dip index of an ensemble of piles: is the base force under the apex lower than beside it?

    python -m postprocess.dip RUN_DIR [RUN_DIR ...] --label NAME --profile-out dip_profile.csv \
        --out dip.csv [--method fieller|bootstrap] [--failed RECORD_DIR ...]

The index (windows fixed before any pile was looked at)
  D = 1 - A / F,  A = mean base force per bin over |x| < 0.1 L,  F = the same over
  0.2 L < |x| < 0.4 L,  x measured from the apex, L the pile's half base width.
  A and F are means over the seeds of each seed's window means (a ratio of ensemble means, not
  a mean of per-seed ratios, whose noise would bias it).  D > 0: the apex carries less than the
  inner flanks, a dip.  A flat-topped profile gives D = 0 exactly; the hydrostatic triangle
  (line load proportional to the local height) gives D = 1 - 0.95 / 0.70 = -0.357.
Why these windows: the paper's dip (Fig. 5-7) is a minimum a few grains wide right under the
vertex, between two maxima on the inner flanks; 0.1 L is ~5 grains of a 1000-particle pile
(L ~ 80 mm, 1.5 mm grains), wide enough to hold ~6 base contacts and narrow enough to sit
inside the dip; 0.2-0.4 L is where the "M" profile's shoulders lie, clear of the dip and of the
toe (|x| > 0.5 L), where the force falls with the height whatever the construction.  Both
flanks enter each window (|x|), so the index does not fold a profile but averages the two sides.
Confidence interval (95 % by default): Fieller's interval for the ratio of two means of paired
per-seed values (exact for bivariate-normal window means; t quantile with n - 1 degrees of
freedom), D = 1 - ratio.  A percentile bootstrap over seeds is the alternative
(method="bootstrap"); at 10-20 seeds it is slightly too narrow (tests/test_dip.py measures both).
Secondary column, the old statistic: ratio_apex_flank_max = A_seed / mean(max over the bins of
each flank, 0.1 L < |x| < L), averaged over seeds (t CI).  It is biased below 1 for any noisy
profile: the maximum of n noisy bins exceeds their mean by about sigma sqrt(2 ln n), so a flat
profile with the measured scatter reads 0.8-0.9 (tests/test_dip.py); it cannot test a dip alone.

Alignment and scaling (``scaled_profile``): x = 0 is where the two flank lines of the free
surface cross (postprocess.metrics.flank_fits), not the top grain: on a flat cap the top grain
jumps by several diameters between seeds, the flank lines use every surface point.  L is half of
the distance between the points where the flank lines reach the base (base_width_fit_m), which
rolled-out grains on the base do not move.  Either falls back to the top grain (apex) and half
the footprint when a flank has too few surface points.  Bins are BIN_WIDTH_L wide in x / L with
edges on multiples of it (so each window is a whole number of bins: 4 apex and 8 flank bins);
bins that do not lie entirely on the base are left out.

A single run "shows a dip like the paper's" (``single_run_dip``, fixed before looking) when its
apex window mean is at least PAPER_DIP_MARGIN (5 %) below each flank's window mean, left and
right: the paper's "local minimum under the vertex" between two shoulders.
"""
import argparse
import math
import sys

import numpy as np
import pandas as pd
from scipy import stats

from postprocess.cg import box_sums
from postprocess.deck_flag import DECK_COLUMN, any_edited, deck_edited
from postprocess.metrics import footprint_width_m
from postprocess.pile import apex, flank_fits, pile_mask
from postprocess.seeds import clog_columns, clopper_pearson, ensemble_dirs, seed_fates
from rundir.cli import one_line
from rundir.contract import RunDirError, read_run
from scene.resolved import resolve_unchecked

APEX_WINDOW_L = (0.0, 0.1)       # |x| / L
FLANK_WINDOW_L = (0.2, 0.4)
BIN_WIDTH_L = 0.05
PROFILE_EXTENT_L = 1.5           # bins out to |x| = 1.5 L (where the base allows)
PAPER_DIP_MARGIN = 0.05
CONFIDENCE = 0.95
TIDY_COLUMNS = ("seed", "x_over_L", "force_N")


# ---------------------------------------------------------------- run directories -> tidy table

def pile_frame(run):
    """Apex x, half base width L and what they came from, for one run (module docstring)."""
    mask = pile_mask(run)
    fits = flank_fits(run, mask=mask)
    top_x, height = apex(run, mask)
    x_ref, centre_from = fits["apex_fit_x_m"], "flank_fits"
    if not np.isfinite(x_ref):
        x_ref, centre_from = top_x, "top_grain"
    half = 0.5 * fits["base_width_fit_m"]
    width_from = "flank_fits"
    if not (np.isfinite(half) and half > 0):
        half, width_from = 0.5 * footprint_width_m(run, mask), "footprint"
    return {"x_ref_m": float(x_ref), "L_m": float(half), "height_m": float(height),
            "angle_of_repose_deg": fits["angle_of_repose_deg"], "n_pile": int(mask.sum()),
            "centre_from": centre_from, "L_from": width_from}


def scaled_profile(run, bin_width_L=BIN_WIDTH_L, extent_L=PROFILE_EXTENT_L):
    """(profile DataFrame with x_over_L, force_N, n_contacts; pile frame dict) of one run."""
    if not isinstance(run, dict):
        run = read_run(run)
    frame = pile_frame(run)
    x_ref, L = frame["x_ref_m"], frame["L_m"]
    half_base = resolve_unchecked(run["scene"]).half_base_length_m
    bc = run["base_contacts"]
    u = (bc["x_m"].to_numpy(float) - x_ref) / L
    k_max = int(round(extent_L / bin_width_L))
    edges = np.arange(-k_max, k_max + 1) * bin_width_L
    # a bin is kept when it lies entirely on the base (1e-9 guards round-off at the ends)
    lo_u, hi_u = (-half_base - x_ref) / L, (half_base - x_ref) / L
    # the box kernel of postprocess.cg on bins [k, k + 1) of u / bin_width_L
    force, count = box_sums(u / bin_width_L, bc["fn_N"].to_numpy(float), -k_max, k_max - 1)
    on_base = (edges[:-1] >= lo_u - 1e-9) & (edges[1:] <= hi_u + 1e-9)
    prof = pd.DataFrame({"x_over_L": 0.5 * (edges[:-1] + edges[1:]), "force_N": force,
                         "n_contacts": count})[on_base].reset_index(drop=True)
    return prof, frame


def tidy_table(run_dirs, bin_width_L=BIN_WIDTH_L):
    """(tidy table: seed, x_over_L, force_N, n_contacts, L_m, deck_edited; per-seed pile table)
    of runs."""
    if not run_dirs:
        raise ValueError("no run directories given")
    profiles, piles = [], []
    for d in run_dirs:
        run = read_run(d)
        prof, frame = scaled_profile(run, bin_width_L)
        seed = run["info"].get("seed")
        profiles.append(prof.assign(seed=seed, L_m=frame["L_m"],
                                    **{DECK_COLUMN: deck_edited(run["info"])}))
        piles.append({"seed": seed, "run_dir": str(d), **frame})
    seeds = [p["seed"] for p in piles]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"runs repeat a seed ({sorted(seeds)}): one run per seed")
    table = pd.concat(profiles, ignore_index=True)
    return (table[["seed", "x_over_L", "force_N", "n_contacts", "L_m", DECK_COLUMN]],
            pd.DataFrame(piles))


# ---------------------------------------------------------------- the index

def check_tidy(table):
    missing = [c for c in TIDY_COLUMNS if c not in table.columns]
    if missing:
        raise ValueError(f"dip table lacks column(s) {missing} (needs {list(TIDY_COLUMNS)})")
    if not np.isfinite(table["force_N"].to_numpy(float)).all():
        raise ValueError("dip table: force_N has non-finite values")


def check_dip_table(dip, columns, where):
    """The one row of a dip table (dip_row's, read back), refused unless it holds these columns."""
    missing = [c for c in columns if c not in dip.columns]
    if missing:
        raise ValueError(f"{where}: dip table lacks {', '.join(missing)} (postprocess.dip writes it)")
    if len(dip) != 1:
        raise ValueError(f"{where}: dip table has {len(dip)} rows, one expected")
    return dip.iloc[0]


def window_means(table):
    """Per seed: apex window mean A_i, flank window mean F_i (both sides), and the left / right
    flank means and the largest bin of each flank beyond the apex window.  A seed whose profile
    has no bin in a window is refused (its pile is smaller than the windows)."""
    check_tidy(table)
    rows = []
    for seed, g in table.groupby("seed", sort=True):
        x, f = g["x_over_L"].to_numpy(float), g["force_N"].to_numpy(float)
        apex_b = np.abs(x) < APEX_WINDOW_L[1]
        flank_b = (np.abs(x) > FLANK_WINDOW_L[0]) & (np.abs(x) < FLANK_WINDOW_L[1])
        left, right = flank_b & (x < 0), flank_b & (x > 0)
        if not (apex_b.any() and left.any() and right.any()):
            raise ValueError(f"dip table: seed {seed} has no bin in the apex window or in a "
                             f"flank window (|x| / L < {APEX_WINDOW_L[1]}, "
                             f"{FLANK_WINDOW_L[0]}-{FLANK_WINDOW_L[1]})")
        outer_l = (x < -APEX_WINDOW_L[1]) & (x > -1.0)
        outer_r = (x > APEX_WINDOW_L[1]) & (x < 1.0)
        rows.append({"seed": seed, "apex_N": f[apex_b].mean(), "flank_N": f[flank_b].mean(),
                     "flank_left_N": f[left].mean(), "flank_right_N": f[right].mean(),
                     "flank_max_left_N": f[outer_l].max() if outer_l.any() else np.nan,
                     "flank_max_right_N": f[outer_r].max() if outer_r.any() else np.nan})
    return pd.DataFrame(rows)


def fieller_ratio_ci(a, f, confidence=CONFIDENCE):
    """Fieller's interval for mean(a) / mean(f) of paired samples along the last axis.

    Returns (ratio, lo, hi) arrays; lo = -inf, hi = +inf where mean(f) is not significantly
    non-zero (the interval is then unbounded)."""
    a, f = np.asarray(a, float), np.asarray(f, float)
    n = a.shape[-1]
    if n < 2:
        raise ValueError(f"a confidence interval needs at least 2 seeds, got {n}")
    ma, mf = a.mean(-1), f.mean(-1)
    da, df = a - ma[..., None], f - mf[..., None]
    saa = (da * da).sum(-1) / (n - 1)
    sff = (df * df).sum(-1) / (n - 1)
    saf = (da * df).sum(-1) / (n - 1)
    q = stats.t.ppf(0.5 + confidence / 2, n - 1) ** 2 / n
    qa = mf * mf - q * sff
    qb = ma * mf - q * saf
    qc = ma * ma - q * saa
    disc = np.maximum(qb * qb - qa * qc, 0.0)
    bounded = qa > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        lo = np.where(bounded, (qb - np.sqrt(disc)) / qa, -np.inf)
        hi = np.where(bounded, (qb + np.sqrt(disc)) / qa, np.inf)
    return ma / mf, lo, hi


def bootstrap_ratio_ci(a, f, confidence=CONFIDENCE, n_boot=4000, rng_seed=0):
    """Percentile bootstrap over seeds of mean(a) / mean(f) (last axis); seeded, so repeatable."""
    a, f = np.asarray(a, float), np.asarray(f, float)
    n = a.shape[-1]
    if n < 2:
        raise ValueError(f"a confidence interval needs at least 2 seeds, got {n}")
    rng = np.random.default_rng(rng_seed)
    idx = rng.integers(0, n, size=(n_boot, n))
    r = np.take(a, idx, axis=-1).mean(-1) / np.take(f, idx, axis=-1).mean(-1)
    tail = 50.0 * (1.0 - confidence)
    lo, hi = np.percentile(r, [tail, 100.0 - tail], axis=-1)
    return a.mean(-1) / f.mean(-1), lo, hi


def mean_ci(values, confidence=CONFIDENCE):
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if len(v) < 2:
        return (float(v.mean()) if len(v) else np.nan), np.nan
    return float(v.mean()), float(stats.t.ppf(0.5 + confidence / 2, len(v) - 1)
                                  * v.std(ddof=1) / math.sqrt(len(v)))


def welch_half_width(sd1, n1, sd2, n2, level=CONFIDENCE):
    """Half width of the CI of the difference of two means with unequal variances (Welch)."""
    v1, v2 = sd1 ** 2 / n1, sd2 ** 2 / n2
    se2 = v1 + v2
    if not (n1 >= 2 and n2 >= 2) or not np.isfinite(se2):
        return np.nan
    if se2 == 0:
        return 0.0
    nu = se2 ** 2 / (v1 ** 2 / (n1 - 1) + v2 ** 2 / (n2 - 1))
    return float(stats.t.ppf(0.5 + level / 2, nu) * np.sqrt(se2))


def single_run_dip(windows, margin=PAPER_DIP_MARGIN):
    """Per seed: True when the apex window is at least `margin` below both flank windows."""
    return ((windows["apex_N"] <= (1 - margin) * windows["flank_left_N"])
            & (windows["apex_N"] <= (1 - margin) * windows["flank_right_N"])).to_numpy()


def dip_index(table, confidence=CONFIDENCE, method="fieller", n_boot=4000, rng_seed=0):
    """The dip index of a tidy table (columns seed, x_over_L, force_N): a dict with D, ci_low,
    ci_high (the CI of D at `confidence`, by `method`), n_seeds, the window means, the old
    apex / flank-maximum ratio with its CI, and the single-run dip count and fraction."""
    w = window_means(table)
    a, f = w["apex_N"].to_numpy(), w["flank_N"].to_numpy()
    if method == "fieller":
        r, lo, hi = fieller_ratio_ci(a, f, confidence)
    elif method == "bootstrap":
        r, lo, hi = bootstrap_ratio_ci(a, f, confidence, n_boot, rng_seed)
    else:
        raise ValueError(f"method must be 'fieller' or 'bootstrap', got '{method}'")
    old = a / (0.5 * (w["flank_max_left_N"].to_numpy() + w["flank_max_right_N"].to_numpy()))
    old_mean, old_ci = mean_ci(old, confidence)
    single = single_run_dip(w)
    k, n = int(single.sum()), len(single)
    s_lo, s_hi = clopper_pearson(k, n, confidence)
    return {"D": float(1 - r), "ci_low": float(1 - hi), "ci_high": float(1 - lo),
            "method": method, "confidence": confidence, "n_seeds": n,
            "apex_window_mean_N": float(a.mean()), "flank_window_mean_N": float(f.mean()),
            "ratio_apex_flank_max": old_mean, "ratio_apex_flank_max_ci95": old_ci,
            "single_run_dips": k, "single_run_dip_fraction": k / n,
            "single_run_dip_ci_low": s_lo, "single_run_dip_ci_high": s_hi}


def dip_difference(table_a, table_b, confidence=CONFIDENCE, n_boot=4000, rng_seed=0):
    """D(a) - D(b) of two independent ensembles with a percentile bootstrap CI (seeds of each
    resampled apart): e.g. funnel minus rain."""
    rng = np.random.default_rng(rng_seed)
    out = []
    for t in (table_a, table_b):
        w = window_means(t)
        a, f = w["apex_N"].to_numpy(), w["flank_N"].to_numpy()
        idx = rng.integers(0, len(a), size=(n_boot, len(a)))
        out.append((1 - a.mean() / f.mean(), 1 - a[idx].mean(1) / f[idx].mean(1)))
    diff = out[0][1] - out[1][1]
    tail = 50.0 * (1.0 - confidence)
    lo, hi = np.percentile(diff, [tail, 100 - tail])
    return {"D_difference": float(out[0][0] - out[1][0]), "ci_low": float(lo),
            "ci_high": float(hi)}


def difference_verdict(result):
    """'differ' when the CI of a difference (dip_difference: ci_low, ci_high) excludes 0."""
    return "differ" if result["ci_low"] > 0 or result["ci_high"] < 0 else "no difference resolved"


def verdict(result, resolvable_dip=0.05):
    """dip (CI above 0), no dip (CI below a dip of `resolvable_dip`), or not resolved."""
    if result["ci_low"] > 0:
        return "dip"
    if result["ci_high"] < resolvable_dip:
        return "no dip"
    return "not resolved at this power"


# ---------------------------------------------------------------- command line

def markdown_of(shown, title=None):
    """A table as it is read (every cell already text) as Markdown, under an optional title."""
    lines = [f"**{title}**", ""] if title else []
    lines += ["| " + " | ".join(shown.columns) + " |", "|" + "---|" * len(shown.columns)]
    lines += ["| " + " | ".join("" if pd.isna(c) else str(c) for c in row) + " |"
              for row in shown.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def failure_columns(run_dirs, failed_dirs):
    """Every seed a point tried, its ensemble's run directories and the records of the seeds
    listed as failed (`failed_seeds`), each one's fate read from its run.json
    (postprocess.seeds): how many were tried, how many failed and why, and the clog rate over
    all of them with its exact 95 % interval.  A listed seed that settled is no failure: it
    rejoins the ensemble (named in listed_failed_settled).  A clogged pile never finishes, so it
    has no base profile: D is over the settled seeds only."""
    return clog_columns(seed_fates(run_dirs, failed_dirs))


def dip_row(run_dirs, label=None, method="fieller", failed_dirs=()):
    """(one-row DataFrame of the index, the piles' heights and angles and the point's failed
    seeds; tidy table)."""
    fates = seed_fates(run_dirs, failed_dirs)
    table, piles = tidy_table(ensemble_dirs(fates))
    res = dip_index(table, method=method)
    row = {"label": label, **res, "verdict": verdict(res)}
    for q in ("height_m", "angle_of_repose_deg", "L_m", "n_pile"):
        row[f"{q}_mean"], row[f"{q}_ci95"] = mean_ci(piles[q])
    row["seeds"] = " ".join(str(s) for s in piles["seed"])
    row["centre_from_top_grain"] = int((piles["centre_from"] == "top_grain").sum())
    row.update(clog_columns(fates))
    row[DECK_COLUMN] = any_edited(table)
    return pd.DataFrame([row]), table


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dirs", nargs="+")
    ap.add_argument("--label", default=None)
    ap.add_argument("--method", choices=("fieller", "bootstrap"), default="fieller")
    ap.add_argument("--failed", nargs="*", default=[], metavar="RECORD_DIR",
                    help="failed run records of the seeds tried and replaced (clog rate)")
    ap.add_argument("--profile-out", required=True, help="tidy table CSV (seed, x_over_L, force_N)")
    ap.add_argument("--out", required=True, help="one-row CSV: D, CI, single-run fraction, ...")
    args = ap.parse_args(argv)
    try:
        row, table = dip_row(args.run_dirs, args.label, args.method, args.failed)
    except (RunDirError, ValueError) as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr)
        return 2
    table.insert(0, "label", args.label)
    table.to_csv(args.profile_out, index=False)
    row.to_csv(args.out, index=False)
    print(row.T.to_string(header=False))
    return 0


if __name__ == "__main__":
    from rundir.cli import run_main
    sys.exit(run_main(main))
