"""The dip index of one pile built on several engines (or in several ways), side by side.

    python -m postprocess.dip_compare --profile ours=A/dip_profile.csv \
        --profile liggghts=B/dip_profile.csv --out dip_engines.csv [--out-md dip_engines.md] \
        [--title TEXT]

Reads the tidy tables that `postprocess.dip` writes (seed, x_over_L, force_N) and gives one row
per ensemble (D with its Fieller 95 % CI and verdict, postprocess.dip.dip_index) and one row per
difference against the first ensemble (D_other - D_first with the percentile bootstrap CI of
postprocess.dip.dip_difference, seeds of each ensemble resampled apart).  Two ensembles "agree"
when the CI of their difference holds 0.
"""
import argparse
import sys

import pandas as pd

from postprocess.dip import check_tidy, dip_difference, dip_index, verdict


def compare_dips(tables):
    """tables: {label: tidy table}, the first one the reference.  -> DataFrame, one row per
    ensemble (kind 'ensemble') then one per difference against the reference (kind
    'difference', label 'other - reference', agree = the CI holds 0)."""
    if len(tables) < 2:
        raise ValueError(f"dip comparison needs at least 2 ensembles, got {len(tables)}")
    rows = []
    for label, table in tables.items():
        check_tidy(table)
        res = dip_index(table)
        rows.append({"kind": "ensemble", "label": label, "D": res["D"],
                     "ci_low": res["ci_low"], "ci_high": res["ci_high"],
                     "n_seeds": res["n_seeds"], "verdict": verdict(res)})
    (ref_label, ref), *others = tables.items()
    for label, table in others:
        diff = dip_difference(table, ref)
        rows.append({"kind": "difference", "label": f"{label} - {ref_label}",
                     "D": diff["D_difference"], "ci_low": diff["ci_low"],
                     "ci_high": diff["ci_high"],
                     "agree": bool(diff["ci_low"] <= 0.0 <= diff["ci_high"])})
    return pd.DataFrame(rows)


def markdown(df, title=None):
    lines = [f"**{title}**", ""] if title else []
    lines += ["| | D | 95 % CI | seeds | verdict / agree |", "|---|---|---|---|---|"]
    for r in df.itertuples():
        tail = r.verdict if r.kind == "ensemble" else ("agree" if r.agree else "differ")
        seeds = int(r.n_seeds) if r.kind == "ensemble" else ""
        lines.append(f"| {r.label} | {r.D:+.3f} | [{r.ci_low:+.3f}, {r.ci_high:+.3f}] | {seeds} | {tail} |")
    return "\n".join(lines) + "\n"


def parse_profile(item):
    label, sep, path = item.rpartition("=")      # labels may hold "mu = 0.5"; paths do not
    if not sep or not label or not path:
        raise ValueError(f"--profile wants LABEL=PATH, got '{item}'")
    return label, path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", action="append", required=True, metavar="LABEL=CSV",
                    help="a tidy dip table (postprocess.dip --profile-out); the first is the reference")
    ap.add_argument("--out", required=True, help="CSV: one row per ensemble and per difference")
    ap.add_argument("--out-md", default=None, help="the same as a Markdown table")
    ap.add_argument("--title", default=None, help="a heading above the Markdown table")
    args = ap.parse_args(argv)
    try:
        pairs = [parse_profile(p) for p in args.profile]
        labels = [lab for lab, _ in pairs]
        if len(set(labels)) != len(labels):
            raise ValueError(f"--profile labels repeat: {labels}")
        df = compare_dips({lab: pd.read_csv(path) for lab, path in pairs})
    except (OSError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    df.to_csv(args.out, index=False)
    if args.out_md:
        with open(args.out_md, "w") as fh:
            fh.write(markdown(df, args.title))
    print(markdown(df, args.title), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
