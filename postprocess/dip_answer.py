"""The dip answer in one table and one figure: D of the funnel and of the rain control at each
pile size N and rolling resistance mu_r, funnel minus rain, and D against N.

    python -m postprocess.dip_answer \\
        --point '1000|0.3|FUNNEL/dip_profile.csv|RAIN/dip_profile.csv|FUNNEL/dip.csv|RAIN/dip.csv' \\
        --point '5000|0.3|...|...' [...] --out verdicts.csv --out-md verdicts.md \\
        --out-table verdicts_table.csv \\
        --figure-stem d_vs_n

Each point: the nominal grains N, mu_r, and the tidy tables (seed, x_over_L, force_N) that
`postprocess.dip` writes for the funnel pile and its rain control; optionally the dip tables
(dip.csv) beside them, whose seed records give the seeds tried, the failed ones and the clog
rate with its exact 95 % interval of each pile.  Per point: D of each with
Fieller's 95 % CI and its verdict (postprocess.dip.verdict: dip, no dip, not resolved at this
power), the seeds behind each, and D(funnel) - D(rain) with its percentile bootstrap CI
(postprocess.dip.dip_difference; "differ" when it excludes 0: Vanel's test, a dip the rain
lacks).  The figure: D against N (log axis) for each mu_r, funnel and rain with their intervals,
and funnel - rain below.  One-line error on a bad point, before any output is written.

    --recorded VERDICTS_TABLE.csv    (repeatable)

adds the points of a verdict table written before (--out-table: the cells as read) whose piles
are not at hand: their D, intervals, verdicts and seed records as that table gives them (to its
three decimals; the failed seeds' reasons are not in it), beside the points computed here, in
the table and in the figure.  A computed point takes the place of its recorded row (the command
runs again over its own table); a point recorded twice is an error.
"""
import argparse
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from postprocess.dip import (check_dip_table, check_tidy, difference_verdict,  # noqa: E402
                            dip_difference, dip_index, markdown_of, verdict)
from postprocess.figures import save_figure  # noqa: E402
from postprocess.seeds import SEED_RECORD_COLUMNS  # noqa: E402
from rundir.cli import one_line, read_table  # noqa: E402


def parse_point(text):
    """'N|MU_R|FUNNEL|RAIN[|FUNNEL_RECORD|RAIN_RECORD]' -> (N, mu_r, funnel path, rain path,
    funnel record path or None, rain record path or None)."""
    parts = text.split("|")
    if len(parts) not in (4, 6):
        raise ValueError("--point wants N|MU_R|FUNNEL_PROFILE|RAIN_PROFILE"
                         f"[|FUNNEL_DIP|RAIN_DIP], got '{text}'")
    try:
        n, mu = int(parts[0]), float(parts[1])
    except ValueError:
        raise ValueError(f"--point '{text}': N must be an integer and MU_R a number") from None
    if n <= 0 or mu < 0:
        raise ValueError(f"--point '{text}': N must be positive and MU_R >= 0")
    records = (parts[4], parts[5]) if len(parts) == 6 else (None, None)
    return (n, mu, parts[2], parts[3]) + records


def seed_record(dip_row, kind):
    """The seed record of one pile's dip table row (seeds tried, failed and why, the clog rate
    with its exact interval), its columns prefixed by kind; NaN where no record was given."""
    if dip_row is None:
        return {f"{kind}_{c}": float("nan") for c in SEED_RECORD_COLUMNS}
    return {f"{kind}_{c}": dip_row[c] for c in SEED_RECORD_COLUMNS}


def answer_table(points):
    """points: [(N, mu_r, funnel table, rain table[, funnel dip row, rain dip row])] -> one row
    per point, sorted by mu_r, N."""
    rows = []
    for point in points:
        n, mu, funnel, rain = point[:4]
        records = tuple(point[4:6]) if len(point) >= 6 else (None, None)
        check_tidy(funnel)
        check_tidy(rain)
        f, r = dip_index(funnel), dip_index(rain)
        d = dip_difference(funnel, rain)
        rows.append({"N": n, "mu_r": mu,
                     "D_funnel": f["D"], "funnel_ci_low": f["ci_low"],
                     "funnel_ci_high": f["ci_high"], "funnel_seeds": f["n_seeds"],
                     "funnel_verdict": verdict(f),
                     "D_rain": r["D"], "rain_ci_low": r["ci_low"], "rain_ci_high": r["ci_high"],
                     "rain_seeds": r["n_seeds"], "rain_verdict": verdict(r),
                     "funnel_minus_rain": d["D_difference"], "diff_ci_low": d["ci_low"],
                     "diff_ci_high": d["ci_high"],
                     "funnel_minus_rain_verdict": difference_verdict(d),
                     **seed_record(records[0], "funnel"), **seed_record(records[1], "rain")})
    return pd.DataFrame(rows).sort_values(["mu_r", "N"]).reset_index(drop=True)


def seeds_cell(r, kind):
    """'settled of tried, clog rate [exact 95 % CI]' of one pile, or the settled seeds alone."""
    settled = getattr(r, f"{kind}_seeds")
    tried = getattr(r, f"{kind}_n_seeds_tried")
    if tried != tried:                                   # no seed record given
        return f"{settled} seeds"
    rate, lo, hi = (getattr(r, f"{kind}_clog_rate{c}") for c in ("", "_ci_low", "_ci_high"))
    return f"{settled} of {int(tried)} settled, clog rate {rate:.2f} [{lo:.2f}, {hi:.2f}]"


DISPLAY_COLUMNS = ("N", "mu_r", "funnel D [95 % CI]", "funnel verdict", "funnel seeds",
                   "rain D [95 % CI]", "rain verdict", "rain seeds", "funnel - rain [95 % CI]",
                   "funnel - rain verdict")


def display_table(df):
    """The verdict table as it is read: one row per point, intervals and seed records written
    out (the markdown's cells, and the CSV the docs' pages are built from)."""
    rows = []
    for r in df.itertuples():
        rows.append({
            "N": r.N, "mu_r": f"{r.mu_r:g}",
            "funnel D [95 % CI]": f"{r.D_funnel:+.3f} [{r.funnel_ci_low:+.3f}, {r.funnel_ci_high:+.3f}]",
            "funnel verdict": r.funnel_verdict, "funnel seeds": seeds_cell(r, "funnel"),
            "rain D [95 % CI]": f"{r.D_rain:+.3f} [{r.rain_ci_low:+.3f}, {r.rain_ci_high:+.3f}]",
            "rain verdict": r.rain_verdict, "rain seeds": seeds_cell(r, "rain"),
            "funnel - rain [95 % CI]": f"{r.funnel_minus_rain:+.3f} [{r.diff_ci_low:+.3f}, "
                                       f"{r.diff_ci_high:+.3f}]",
            "funnel - rain verdict": r.funnel_minus_rain_verdict})
    return pd.DataFrame(rows)


NUMBER = r"([+-]?\d+(?:\.\d+)?)"
INTERVAL_CELL = re.compile(rf"^{NUMBER} \[{NUMBER}, {NUMBER}\]$")
SEEDS_ALONE = re.compile(r"^(\d+) seeds$")
SEEDS_CELL = re.compile(rf"^(\d+) of (\d+) settled, clog rate {NUMBER} \[{NUMBER}, {NUMBER}\]$")


def interval_of(cell, where):
    """'+0.089 [+0.021, +0.154]' -> (0.089, 0.021, 0.154)."""
    m = INTERVAL_CELL.match(str(cell).strip())
    if not m:
        raise ValueError(f"{where}: '{cell}' is not 'VALUE [LOW, HIGH]'")
    return tuple(float(g) for g in m.groups())


def seed_record_of(cell, where):
    """'20 of 20 settled, clog rate 0.00 [0.00, 0.17]' -> (settled, tried, rate, low, high);
    '20 seeds' (no seed record) -> (20, NaN, NaN, NaN, NaN)."""
    alone = SEEDS_ALONE.match(str(cell).strip())
    if alone:
        return (int(alone.group(1)),) + (float("nan"),) * 4
    m = SEEDS_CELL.match(str(cell).strip())
    if not m:
        raise ValueError(f"{where}: '{cell}' is not 'S of T settled, clog rate R [LOW, HIGH]'")
    settled, tried, rate, lo, hi = m.groups()
    return int(settled), int(tried), float(rate), float(lo), float(hi)


def recorded_points(shown, source="recorded table"):
    """A verdict table as read (display_table's cells) -> the answer table's rows, as recorded."""
    missing = [c for c in DISPLAY_COLUMNS if c not in shown.columns]
    if missing:
        raise ValueError(f"{source}: not a verdict table (no column {missing[0]!r})")
    rows = []
    for i, r in shown.iterrows():
        where = f"{source} row {i + 1}"
        row = {"N": int(r["N"]), "mu_r": float(r["mu_r"])}
        for kind in ("funnel", "rain"):
            d, lo, hi = interval_of(r[f"{kind} D [95 % CI]"], where)
            settled, tried, rate, rlo, rhi = seed_record_of(r[f"{kind} seeds"], where)
            row.update({f"D_{kind}": d, f"{kind}_ci_low": lo, f"{kind}_ci_high": hi,
                        f"{kind}_seeds": settled, f"{kind}_verdict": r[f"{kind} verdict"],
                        f"{kind}_n_seeds_tried": tried, f"{kind}_n_failed": tried - settled,
                        f"{kind}_failed_reasons": float("nan"), f"{kind}_clog_rate": rate,
                        f"{kind}_clog_rate_ci_low": rlo, f"{kind}_clog_rate_ci_high": rhi})
        diff, lo, hi = interval_of(r["funnel - rain [95 % CI]"], where)
        row.update({"funnel_minus_rain": diff, "diff_ci_low": lo, "diff_ci_high": hi,
                    "funnel_minus_rain_verdict": r["funnel - rain verdict"]})
        rows.append(row)
    return pd.DataFrame(rows)


def with_recorded(computed, recorded):
    """The computed points and the recorded ones in one table (sorted by mu_r, N): a computed
    point takes the place of its recorded row (so the command runs again over its own output),
    and a point recorded twice is an error.  -> (table, the points replaced)."""
    rec = [t for t in recorded if t is not None and len(t)]
    rec = pd.concat(rec, ignore_index=True) if rec else pd.DataFrame(columns=["N", "mu_r"])
    twice = rec[rec.duplicated(["N", "mu_r"], keep=False)]
    if len(twice):
        n, mu = twice.iloc[0][["N", "mu_r"]]
        raise ValueError(f"the point N = {int(n)}, mu_r = {mu:g} is recorded twice")
    replaced = []
    if computed is not None and len(computed):
        keys = set(zip(computed["N"], computed["mu_r"]))
        hit = [k in keys for k in zip(rec["N"], rec["mu_r"])]
        replaced = sorted(zip(rec["N"][hit], rec["mu_r"][hit]))
        rec = rec[[not h for h in hit]]
    parts = [t for t in (computed, rec) if t is not None and len(t)]
    df = pd.concat(parts, ignore_index=True)
    return df.sort_values(["mu_r", "N"]).reset_index(drop=True), replaced


def answer_markdown(df):
    return markdown_of(display_table(df))


def series_offset(i):
    """The factor that moves series i right on the log N axis (3 % a series)."""
    return 1.0 + 0.03 * i


def d_vs_n_figure(df, out_stem):
    """D against N per mu_r (funnel, rain) and funnel - rain, with 95 % intervals."""
    mus = sorted(df["mu_r"].unique())
    fig, axes = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True,
                             gridspec_kw={"height_ratios": [2, 1]})
    style = {"funnel": ("o", "-"), "rain": ("s", "--")}
    for k, mu in enumerate(mus):
        g = df[df["mu_r"] == mu]
        color = f"C{k}"
        for kind in ("funnel", "rain"):
            d = g[f"D_{kind}"]
            err = [d - g[f"{kind}_ci_low"], g[f"{kind}_ci_high"] - d]
            marker, line = style[kind]
            # each series a little to the right of the one before: no interval on top of another
            x = g["N"] * series_offset(2 * k + (kind == "rain"))
            axes[0].errorbar(x, d, yerr=err, marker=marker, ls=line, color=color,
                             capsize=3, label=f"{'rising funnel' if kind == 'funnel' else 'rain control'}, mu_r = {mu:g}")
        diff = g["funnel_minus_rain"]
        axes[1].errorbar(g["N"] * series_offset(2 * k), diff, yerr=[diff - g["diff_ci_low"], g["diff_ci_high"] - diff],
                         marker="o", color=color, capsize=3, label=f"mu_r = {mu:g}")
    sizes = sorted(df["N"].unique())
    for ax in axes:
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_xscale("log")
        # ticks at the pile sizes run, written out
        ax.set_xticks(sizes)
        ax.set_xticklabels([f"{n:,}".replace(",", " ") for n in sizes])
        ax.minorticks_off()
        ax.set_xlim(min(sizes) / 1.3, max(sizes) * 1.3)
    axes[0].set_ylabel("dip index D (dimensionless)")
    axes[1].set_ylabel("D(funnel) - D(rain)")
    axes[1].set_xlabel("pile size N (grains of the funnel pile; its rain control is as wide)")
    axes[0].set_title("Stress dip against pile size: dip index D with 95 % CI (Fieller),\n"
                      "funnel minus rain with its bootstrap 95 % CI", fontsize=10)
    axes[0].legend(fontsize=7, loc="upper center")  # the whiskers sit at the two ends
    axes[1].legend(fontsize=7, loc="upper center")
    fig.tight_layout()
    return save_figure(fig, out_stem)


def dip_row(path, kind):
    """The one row of a variant's dip table (postprocess.dip --out) with its seed record, or
    None for no path."""
    if path is None:
        return None
    return check_dip_table(read_table(path), SEED_RECORD_COLUMNS, f"{path} ({kind} seed record)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--point", action="append", default=[],
                    help="N|MU_R|FUNNEL_PROFILE|RAIN_PROFILE[|FUNNEL_DIP|RAIN_DIP] (repeat)")
    ap.add_argument("--recorded", action="append", default=[],
                    help="a verdict table written before (--out-table) whose points join these "
                         "as recorded (repeat)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--out-md")
    ap.add_argument("--out-table", help="the table as read (the markdown's cells), as CSV")
    ap.add_argument("--figure-stem")
    args = ap.parse_args(argv)
    if not args.point and not args.recorded:
        ap.error("no points: give --point (or --recorded)")
    try:
        specs = [parse_point(p) for p in args.point]
        points = [(n, mu, read_table(f), read_table(r), dip_row(fd, "funnel"), dip_row(rd, "rain"))
                  for n, mu, f, r, fd, rd in specs]
        recorded = [recorded_points(read_table(t), t) for t in args.recorded]
        df, replaced = with_recorded(answer_table(points) if points else None, recorded)
    except (ValueError, OSError) as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr)
        return 2
    for n, mu in replaced:
        print(f"note: the point N = {n}, mu_r = {mu:g} computed here takes the place of its "
              f"recorded row", file=sys.stderr)
    for out in (args.out, args.out_md, args.out_table):
        if out:
            Path(out).parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(args.out, index=False)
    if args.out_md:
        with open(args.out_md, "w") as fh:
            fh.write(answer_markdown(df))
    if args.out_table:
        display_table(df).to_csv(args.out_table, index=False)
    if args.figure_stem:
        d_vs_n_figure(df, args.figure_stem)
    print(answer_markdown(df))
    return 0


if __name__ == "__main__":
    sys.exit(main())
