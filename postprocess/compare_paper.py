"""The paper's statements next to ours: one table (CSV and markdown) from a study's ensembles.

    python -m postprocess.compare_paper --tables results/tables/ours --fits FIG8_fits.csv \
        --out-csv results/paper_comparison.csv --out-md results/paper_comparison.md

Reads the ensemble summaries (postprocess.ensemble) of the study's variants by name:
mono_h13..mono_h27, multi_h15..multi_h29, multi_h29_rain; and the Fig. 8 fits table.
Each row: statement, the paper's value, ours (mean +- 95 % CI over seeds), verdict.
"""
import argparse
import sys
from pathlib import Path

import pandas as pd

MONO = {"mono_h13": 13.0, "mono_h17": 17.0, "mono_h20": 20.0, "mono_h27": 27.0}
MULTI = {"multi_h15": 15.0, "multi_h19": 19.0, "multi_h23": 23.0, "multi_h29": 29.0}


def summary(tables_dir, variant):
    path = Path(tables_dir) / variant / "summary.csv"
    if not path.is_file():
        return None
    return pd.read_csv(path).iloc[0]


def mean_ci(row, quantity, scale=1.0):
    return row[f"{quantity}_mean"] * scale, row[f"{quantity}_ci95"] * scale


def fmt(mean, ci, digits=2):
    return f"{mean:.{digits}f} +- {ci:.{digits}f}"


def dip_verdict(mean, ci):
    """Where the apex/flank ratio's CI lies against 1.  Not a dip verdict on its own: flank
    maxima of noisy profiles bias the ratio below 1 with or without a dip (a pile built without
    a localized source, the rain control, is the measured zero: the funnel - rain row)."""
    if mean + ci < 1.0:
        return "ratio < 1 beyond the CI"
    if mean - ci > 1.0:
        return "ratio > 1 beyond the CI"
    return "ratio = 1 within the CI"


def comparison_rows(tables_dir, fits=None):
    rows = []
    for variants, label in ((MONO, "mono"), (MULTI, "multi")):
        for variant, paper_h in variants.items():
            s = summary(tables_dir, variant)
            if s is None:
                continue
            m, c = mean_ci(s, "height_m", 1e3)
            rows.append({"statement": f"{label} pile height [mm] ({int(s['n_pile_mean'])} in pile)",
                         "paper": f"{paper_h:g}", "ours": fmt(m, c, 1),
                         "verdict": f"{100 * (m - paper_h) / paper_h:+.0f} %"})
    for variant, label in (("mono_h27", "mono"), ("multi_h29", "multi")):
        s = summary(tables_dir, variant)
        if s is None:
            continue
        m, c = mean_ci(s, "angle_of_repose_deg")
        rows.append({"statement": f"{label} angle of repose [deg]", "paper": "about 20",
                     "ours": fmt(m, c, 1), "verdict": f"{m - 20:+.1f} deg"})
    dips = {}
    for variant, label, paper in (("mono_h27", "mono, rising funnel", "dip"),
                                  ("multi_h29", "multi, rising funnel", "dip, deeper than mono"),
                                  ("multi_h29_rain", "multi, homogeneous rain", "no dip (Vanel 1999)")):
        s = summary(tables_dir, variant)
        if s is None:
            continue
        m, c = mean_ci(s, "dip_ratio_mean_smoothed")
        dips[variant] = (m, c)
        rows.append({"statement": f"apex / flank-peak force ratio, {label}", "paper": paper,
                     "ours": fmt(m, c, 3), "verdict": dip_verdict(m, c)})
    if "mono_h27" in dips and "multi_h29" in dips:
        (a, ca), (b, cb) = dips["mono_h27"], dips["multi_h29"]
        diff, ci = a - b, (ca ** 2 + cb ** 2) ** 0.5
        verdict = ("multi deeper (beyond the CI)" if diff - ci > 0 else
                   "mono deeper (beyond the CI)" if diff + ci < 0 else "no significant difference")
        rows.append({"statement": "dip deeper for multi-sized (ratio mono - multi)",
                     "paper": "yes", "ours": fmt(diff, ci, 3), "verdict": verdict})
    if "multi_h29" in dips and "multi_h29_rain" in dips:
        # the ratio's own bias (flank maxima of noisy profiles) is the same with and without
        # a dip; a pile built without a localized source is its measured zero
        (a, ca), (b, cb) = dips["multi_h29"], dips["multi_h29_rain"]
        diff, ci = a - b, (ca ** 2 + cb ** 2) ** 0.5
        verdict = ("funnel below rain: a dip (beyond the CI)" if diff + ci < 0 else
                   "funnel above rain (beyond the CI)" if diff - ci > 0 else
                   "no significant difference")
        rows.append({"statement": "apex / flank ratio, multi: rising funnel - homogeneous rain",
                     "paper": "dip for the funnel only (Vanel 1999)", "ours": fmt(diff, ci, 3),
                     "verdict": verdict})
    if fits is not None:
        for group, f in fits.groupby("group" if "group" in fits.columns else "model"):
            best = f[f["best"]].iloc[0] if f["best"].any() else None
            power = f[f["model"] == "power"]
            if best is None or power.empty:
                continue
            p = power.iloc[0]
            rows.append({"statement": f"apex force vs height, {group}: best model (exponent of power law)",
                         "paper": "proportional" + (", rate falls with height" if "multi" in str(group) else ""),
                         "ours": f"{best['model']} (b = {p['b']:.2f}, 95 % CI {p['b_ci95_lo']:.2f}..{p['b_ci95_hi']:.2f})",
                         "verdict": "proportional not rejected" if p["b_ci95_lo"] <= 1 <= p["b_ci95_hi"]
                         else ("rate falls (b < 1)" if p["b_ci95_hi"] < 1 else "rate rises (b > 1)")})
    return pd.DataFrame(rows, columns=["statement", "paper", "ours", "verdict"])


def to_markdown(df):
    lines = ["| " + " | ".join(df.columns) + " |", "|" + "---|" * len(df.columns)]
    lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tables", required=True, help="results/tables/<engine>")
    ap.add_argument("--fits", help="Fig. 8 fits CSV (figures apex-height --fits-out)")
    ap.add_argument("--out-csv", required=True)
    ap.add_argument("--out-md", required=True)
    args = ap.parse_args(argv)
    fits = pd.read_csv(args.fits) if args.fits else None
    df = comparison_rows(args.tables, fits)
    if df.empty:
        print(f"error: no ensemble summaries under {args.tables}", file=sys.stderr)
        return 2
    df.to_csv(args.out_csv, index=False)
    Path(args.out_md).write_text(to_markdown(df))
    print(to_markdown(df))
    return 0


if __name__ == "__main__":
    sys.exit(main())
