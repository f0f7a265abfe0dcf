"""Grain shape against the pile: the angle of repose and the dip index D of each shape, per
construction, and each shape's D against the round grains' of the same construction.

    python -m postprocess.shape_study \\
        --ensemble 'rising funnel|round grains|DISC/dip.csv|DISC/dip_profile.csv' \\
        --ensemble 'rising funnel|pentagons|PENT/dip.csv|PENT/dip_profile.csv' [...] \\
        --out shapes.csv [--out-md shapes.md] [--contrasts-out contrasts.csv] [--figure-stem shapes]

Each ensemble: its construction, its shape's name, and the two tables `postprocess.dip` writes
for the variant (the one-row dip.csv with D, its Fieller 95 % CI, the heights and angles; the
tidy dip_profile.csv of seed, x_over_L, force_N).  The first shape named for a construction is
its reference (the round grains): every other shape of that construction gets D(shape) - D(ref)
with its percentile bootstrap CI (postprocess.dip.dip_difference, seeds resampled apart;
"differ" when it excludes 0), and its angle of repose minus the reference's with Welch's 95 %
interval; a construction with one shape (e.g. a larger pile of one shape only) has none.
--contrasts-out: per shape built both ways, D(first construction) - D(other) with its bootstrap
CI (funnel minus rain: a dip the control lacks).  The figure: angle of repose and D against shape, one line per construction, with
their 95 % intervals.  One-line error on a bad ensemble, before any output is written.
"""
import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats  # noqa: E402

from postprocess.dip import (check_dip_table, check_tidy, difference_verdict,  # noqa: E402
                            dip_difference, welch_half_width)
from postprocess.figures import save_figure  # noqa: E402
from rundir.cli import one_line, read_table  # noqa: E402

DIP_COLUMNS = ("D", "ci_low", "ci_high", "n_seeds", "verdict", "angle_of_repose_deg_mean",
               "angle_of_repose_deg_ci95", "height_m_mean", "height_m_ci95",
               "single_run_dips", "n_seeds_tried", "n_failed")
CONFIDENCE = 0.95


def parse_ensemble(text):
    """'CONSTRUCTION|SHAPE|DIP_CSV|PROFILE_CSV' -> the four fields."""
    parts = text.split("|")
    if len(parts) != 4 or not all(p.strip() for p in parts):
        raise ValueError(f"--ensemble wants CONSTRUCTION|SHAPE|DIP_CSV|PROFILE_CSV, got '{text}'")
    return tuple(p.strip() for p in parts)


def welch_difference(mean_a, ci_a, n_a, mean_b, ci_b, n_b, confidence=CONFIDENCE):
    """(a - b, half width of its Welch interval) from two means with their t half widths over
    n_a and n_b values (the standard errors recovered from the half widths)."""
    if n_a < 2 or n_b < 2:
        return mean_a - mean_b, math.nan
    sd = [ci / stats.t.ppf(0.5 + confidence / 2, n - 1) * math.sqrt(n) for ci, n in ((ci_a, n_a), (ci_b, n_b))]
    return mean_a - mean_b, welch_half_width(sd[0], n_a, sd[1], n_b, confidence)


def interval(value, low, high, digits=3):
    return f"{value:+.{digits}f} [{low:+.{digits}f}, {high:+.{digits}f}]"


def shape_table(ensembles):
    """ensembles: [(construction, shape, dip row DataFrame, tidy table)] -> one row per
    ensemble, in the order given, with the display columns the results page shows."""
    refs, rows = {}, []
    for construction, shape, dip, profile in ensembles:
        where = f"{construction}, {shape}"
        d = check_dip_table(dip, DIP_COLUMNS, where)
        check_tidy(profile)
        row = {"construction": construction, "shape": shape, "seeds": int(d["n_seeds"]),
               "D": float(d["D"]), "D_ci_low": float(d["ci_low"]), "D_ci_high": float(d["ci_high"]),
               "verdict": d["verdict"],
               "angle_deg": float(d["angle_of_repose_deg_mean"]),
               "angle_ci95_deg": float(d["angle_of_repose_deg_ci95"]),
               "height_mm": 1e3 * float(d["height_m_mean"]),
               "height_ci95_mm": 1e3 * float(d["height_m_ci95"]),
               "single_run_dips": int(d["single_run_dips"]),
               "seeds_tried": int(d["n_seeds_tried"]), "seeds_failed": int(d["n_failed"])}
        if construction not in refs:
            refs[construction] = (shape, row, profile)
            row.update({"reference": shape, "D_minus_ref": 0.0, "D_minus_ref_ci_low": 0.0,
                        "D_minus_ref_ci_high": 0.0, "D_minus_ref_verdict": "reference",
                        "angle_minus_ref_deg": 0.0, "angle_minus_ref_ci95_deg": 0.0})
        else:
            ref_shape, ref, ref_profile = refs[construction]
            diff = dip_difference(profile, ref_profile)
            da, da_ci = welch_difference(row["angle_deg"], row["angle_ci95_deg"], row["seeds"],
                                         ref["angle_deg"], ref["angle_ci95_deg"], ref["seeds"])
            row.update({"reference": ref_shape, "D_minus_ref": diff["D_difference"],
                        "D_minus_ref_ci_low": diff["ci_low"], "D_minus_ref_ci_high": diff["ci_high"],
                        "D_minus_ref_verdict": difference_verdict(diff),
                        "angle_minus_ref_deg": da, "angle_minus_ref_ci95_deg": da_ci})
        rows.append(row)
    df = pd.DataFrame(rows)
    # a construction with one shape has no round grains beside it: nothing to set it against
    alone = df["construction"].map(df["construction"].value_counts()) == 1
    df.loc[alone, "D_minus_ref_verdict"] = "no round grains at this construction"
    for c in ("D_minus_ref", "D_minus_ref_ci_low", "D_minus_ref_ci_high", "angle_minus_ref_deg",
              "angle_minus_ref_ci95_deg"):
        df.loc[alone, c] = math.nan
    df["angle of repose [deg]"] = [f"{a:.1f} +- {c:.1f}" for a, c in zip(df["angle_deg"], df["angle_ci95_deg"])]
    df["height [mm]"] = [f"{h:.1f} +- {c:.1f}" for h, c in zip(df["height_mm"], df["height_ci95_mm"])]
    df["D [95 % CI]"] = [interval(*v) for v in zip(df["D"], df["D_ci_low"], df["D_ci_high"])]
    df["seeds failed of tried"] = [f"{k} of {n}" for k, n in zip(df["seeds_failed"], df["seeds_tried"])]
    df["single runs with a paper-like dip"] = [f"{k} of {n}" for k, n in zip(df["single_run_dips"], df["seeds"])]
    df["angle - round [deg]"] = [v if not np.isfinite(a) or v == "reference" else f"{a:+.1f} +- {c:.1f}"
                                 for v, a, c in zip(df["D_minus_ref_verdict"], df["angle_minus_ref_deg"],
                                                    df["angle_minus_ref_ci95_deg"])]
    df["D - D(round) [95 % CI]"] = [
        v if not np.isfinite(d) or v == "reference" else interval(d, lo, hi)
        for v, d, lo, hi in zip(df["D_minus_ref_verdict"], df["D_minus_ref"],
                                df["D_minus_ref_ci_low"], df["D_minus_ref_ci_high"])]
    df["against round"] = df["D_minus_ref_verdict"]
    return df


def construction_contrasts(ensembles):
    """Per shape built both ways: D(first construction) - D(other) with its percentile bootstrap
    CI (e.g. funnel minus rain: a dip the control lacks, Vanel's test) -> DataFrame."""
    first = ensembles[0][0]
    tables = {(c, s): p for c, s, _, p in ensembles}
    rows = []
    for (c, shape), profile in tables.items():
        if c == first or (first, shape) not in tables:
            continue
        d = dip_difference(tables[(first, shape)], profile)
        rows.append({"contrast": f"{first} - {c}", "shape": shape,
                     "D_difference": d["D_difference"], "ci_low": d["ci_low"], "ci_high": d["ci_high"],
                     "verdict": difference_verdict(d)})
    df = pd.DataFrame(rows, columns=["contrast", "shape", "D_difference", "ci_low", "ci_high", "verdict"])
    df["D(a) - D(b) [95 % CI]"] = [interval(*v) for v in zip(df["D_difference"], df["ci_low"], df["ci_high"])]
    return df


MARKDOWN_COLUMNS = ("construction", "shape", "seeds", "angle of repose [deg]", "angle - round [deg]",
                    "height [mm]", "D [95 % CI]", "verdict", "D - D(round) [95 % CI]",
                    "against round", "single runs with a paper-like dip", "seeds failed of tried")


def shape_markdown(df):
    lines = ["| " + " | ".join(MARKDOWN_COLUMNS) + " |", "|" + "---|" * len(MARKDOWN_COLUMNS)]
    lines += ["| " + " | ".join(str(r[c]) for c in MARKDOWN_COLUMNS) + " |" for _, r in df.iterrows()]
    return "\n".join(lines) + "\n"


def shape_figure(df, out_stem):
    """Angle of repose and D against shape (shapes in the order given), one line per
    construction, 95 % intervals."""
    shapes = list(dict.fromkeys(df["shape"]))
    x_of = {s: k for k, s in enumerate(shapes)}
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.2))
    for k, (construction, g) in enumerate(df.groupby("construction", sort=False)):
        x = np.array([x_of[s] for s in g["shape"]]) + 0.08 * k   # intervals side by side
        # shapes are categories: points, no line between them
        axes[0].errorbar(x, g["angle_deg"], yerr=g["angle_ci95_deg"], marker="osD^"[k % 4],
                         ls="none", color=f"C{k}", capsize=3, label=construction)
        axes[1].errorbar(x, g["D"], yerr=[g["D"] - g["D_ci_low"], g["D_ci_high"] - g["D"]],
                         marker="osD^"[k % 4], ls="none", color=f"C{k}", capsize=3, label=construction)
    axes[1].axhline(0.0, color="0.5", lw=0.8)
    for ax in axes:
        ax.set_xticks(range(len(shapes)), shapes)
        ax.set_xlabel("grain shape")
        ax.legend(fontsize=8)
    axes[0].set_ylabel("angle of repose (deg)")
    axes[0].set_title("Angle of repose against grain shape\n(mean over seeds, 95 % CI)", fontsize=10)
    axes[1].set_ylabel("dip index D (dimensionless; > 0: a dip under the apex)")
    axes[1].set_title("Stress dip against grain shape\n(D with Fieller's 95 % CI)", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out_stem)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ensemble", action="append", required=True,
                    help="CONSTRUCTION|SHAPE|DIP_CSV|PROFILE_CSV (repeat; a construction's first "
                         "shape is its reference)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--out-md")
    ap.add_argument("--contrasts-out", help="CSV: per shape built both ways, D(first "
                                             "construction) - D(other) with its CI")
    ap.add_argument("--figure-stem")
    args = ap.parse_args(argv)
    try:
        specs = [parse_ensemble(e) for e in args.ensemble]
        ensembles = [(c, s, read_table(d), read_table(p)) for c, s, d, p in specs]
        df = shape_table(ensembles)
        contrasts = construction_contrasts(ensembles)
    except (ValueError, OSError) as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr)
        return 2
    df.to_csv(args.out, index=False)
    if args.contrasts_out:
        contrasts.to_csv(args.contrasts_out, index=False)
    if args.out_md:
        with open(args.out_md, "w") as fh:
            fh.write(shape_markdown(df))
    if args.figure_stem:
        shape_figure(df, args.figure_stem)
    print(shape_markdown(df))
    if len(contrasts):
        print(contrasts[["contrast", "shape", "D(a) - D(b) [95 % CI]", "verdict"]].to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
