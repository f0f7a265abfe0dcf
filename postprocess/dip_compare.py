"""The dip index of one pile built on several engines (or in several ways), side by side.

    python -m postprocess.dip_compare --profile ours=A/dip_profile.csv \
        --profile liggghts=B/dip_profile.csv --out dip_engines.csv [--out-md dip_engines.md] \
        [--title TEXT] [--paired] [--seeds ours=A/seeds.csv --seeds liggghts=B/seeds.csv]
    python -m postprocess.dip_compare --pair 'LABEL|MU_R|A/dip_profile.csv|B/dip_profile.csv' \
        [...] --out contrasts.csv [--out-md contrasts.md] [--title TEXT]
    either form: [--out-table T.csv], the table as read (intervals written out)

--pair (the dip map's contrasts, e.g. funnel - rain at each mu_r): one row per pair, D(A) - D(B)
with its bootstrap CI and whether they differ.

Reads the tidy tables that `postprocess.dip` writes (seed, x_over_L, force_N) and gives one row
per ensemble (D with its Fieller 95 % CI and verdict, postprocess.dip.dip_index) and one row per
difference against the first ensemble (D_other - D_first with the percentile bootstrap CI of
postprocess.dip.dip_difference, seeds of each ensemble resampled apart).  Two ensembles "agree"
when the CI of their difference holds 0.  --paired (the same pile on several engines) keeps only
the seeds every ensemble holds, i.e. the seeds that settled on every engine; --seeds adds each
ensemble's clog rate over every seed it tried (its seed table, workflow/scripts/seed_table.py).
"""
import argparse
import sys

import pandas as pd

from postprocess.deck_flag import DECK_COLUMN, NOTE, any_edited
from postprocess.dip import (check_tidy, difference_verdict, dip_difference, dip_index,
                            markdown_of, verdict)
from postprocess.seeds import CLOG_RATE_COLUMNS, clog_columns
from rundir.cli import one_line, read_table

def paired_tables(tables):
    """The tables restricted to the seeds all of them hold (seeds settled on every engine)."""
    common = set.intersection(*(set(t["seed"]) for t in tables.values()))
    if len(common) < 2:
        raise ValueError(f"the ensembles share {len(common)} seed(s); a paired comparison "
                         f"needs at least 2")
    return {lab: t[t["seed"].isin(common)].reset_index(drop=True) for lab, t in tables.items()}


def compare_dips(tables, paired=False, fates=None):
    """tables: {label: tidy table}, the first one the reference.  -> DataFrame, one row per
    ensemble (kind 'ensemble') then one per difference against the reference (kind
    'difference', label 'other - reference', agree = the CI holds 0).  paired: only the seeds
    every table holds; fates {label: seed table}: each ensemble's clog rate over its seeds."""
    if len(tables) < 2:
        raise ValueError(f"dip comparison needs at least 2 ensembles, got {len(tables)}")
    for table in tables.values():
        check_tidy(table)
    if paired:
        tables = paired_tables(tables)
    rows = []
    for label, table in tables.items():
        res = dip_index(table)
        rows.append({"kind": "ensemble", "label": label, "D": res["D"],
                     "ci_low": res["ci_low"], "ci_high": res["ci_high"],
                     "n_seeds": res["n_seeds"], "verdict": verdict(res),
                     DECK_COLUMN: any_edited(table)})
        if fates and label in fates:
            clog = clog_columns(fates[label])
            rows[-1].update({k: clog[k] for k in CLOG_RATE_COLUMNS})
    (ref_label, ref), *others = tables.items()
    for label, table in others:
        diff = dip_difference(table, ref)
        rows.append({"kind": "difference", "label": f"{label} - {ref_label}",
                     "D": diff["D_difference"], "ci_low": diff["ci_low"],
                     "ci_high": diff["ci_high"],
                     "agree": bool(diff["ci_low"] <= 0.0 <= diff["ci_high"]),
                     DECK_COLUMN: any_edited([table, ref])})
    return pd.DataFrame(rows)


def contrast_table(pairs):
    """pairs: [(label, mu_r, table A, table B)] -> one row each: D of both, D(A) - D(B) with its
    bootstrap 95 % CI (postprocess.dip.dip_difference), differ = the CI excludes 0."""
    rows = []
    for label, mu, a, b in pairs:
        check_tidy(a)
        check_tidy(b)
        d = dip_difference(a, b)
        rows.append({"contrast": label, "mu_r": float(mu), "D_a": dip_index(a)["D"],
                     "D_b": dip_index(b)["D"], "D_difference": d["D_difference"],
                     "ci_low": d["ci_low"], "ci_high": d["ci_high"],
                     "differ": difference_verdict(d) == "differ",
                     DECK_COLUMN: any_edited([a, b])})
    return pd.DataFrame(rows)


def contrast_display(df):
    """The contrasts as they are read: D(a) - D(b) with its interval written out."""
    return pd.DataFrame([{
        "contrast": r.contrast, "mu_r": f"{r.mu_r:g}", "D(a)": f"{r.D_a:+.3f}",
        "D(b)": f"{r.D_b:+.3f}",
        "D(a) - D(b) [95 % CI]": f"{r.D_difference:+.3f} [{r.ci_low:+.3f}, {r.ci_high:+.3f}]",
        "verdict": "differ" if r.differ else "no difference resolved"} for r in df.itertuples()])


def contrast_markdown(df, title=None):
    return markdown_of(contrast_display(df), title) + "".join(
        line + "\n" for line in deck_note_lines(df))


def markdown(df, title=None):
    lines = [f"**{title}**", ""] if title else []
    clog = "clog_rate" in df
    lines += ["| | D | 95 % CI | seeds | verdict / agree |" +
              (" seeds tried | clog rate [95 % CI] |" if clog else ""),
              "|---|---|---|---|---|" + ("---|---|" if clog else "")]
    for r in df.itertuples():
        tail = r.verdict if r.kind == "ensemble" else ("agree" if r.agree else "differ")
        seeds = int(r.n_seeds) if r.kind == "ensemble" else ""
        line = f"| {r.label} | {r.D:+.3f} | [{r.ci_low:+.3f}, {r.ci_high:+.3f}] | {seeds} | {tail} |"
        if clog:
            line += (f" {int(r.n_seeds_tried)} | {r.clog_rate:.2f} [{r.clog_rate_ci_low:.2f}, "
                     f"{r.clog_rate_ci_high:.2f}] |" if r.kind == "ensemble"
                     and pd.notna(r.clog_rate) else " | |")
        lines.append(line)
    return "\n".join(lines + deck_note_lines(df)) + "\n"


def difference_display(df):
    """Each ensemble against the first as it is read (one row per difference): both D with
    their intervals, the seeds of each, D(b) - D(a) with its interval, agree or differ."""
    ens = {r.label: r for r in df.itertuples() if r.kind == "ensemble"}
    ref = next(iter(ens.values()))
    rows = []
    for r in df.itertuples():
        if r.kind != "difference":
            continue
        b = ens[r.label[:-len(f" - {ref.label}")]]
        rows.append({"a": ref.label, "b": b.label,
                     "D(a) [95 % CI]": interval_cell(ref), "D(b) [95 % CI]": interval_cell(b),
                     "seeds (a / b)": f"{int(ref.n_seeds)} / {int(b.n_seeds)}",
                     "D(b) - D(a) [95 % CI]": interval_cell(r),
                     "verdict": "agree" if r.agree else "differ"})
    return pd.DataFrame(rows)


def interval_cell(r):
    return f"{r.D:+.3f} [{r.ci_low:+.3f}, {r.ci_high:+.3f}]"


def deck_note_lines(df):
    """The note under a table some of whose rows come from edited decks (postprocess.deck_flag)."""
    if not any_edited(df):
        return []
    rows = ", ".join(str(x) for x in df.loc[df[DECK_COLUMN].astype(bool)].iloc[:, :2].astype(str)
                     .agg(" ".join, axis=1))
    return ["", f"*{NOTE}: {rows}*"]


def parse_profile(item):
    """'LABEL=PATH' -> (LABEL, PATH), split at the last '=' (dip_compare's and dip_figures'
    --profile; workflow/scripts/figure_table.py, run as a plain script, splits its own)."""
    label, sep, path = item.rpartition("=")      # labels may hold "mu = 0.5"; paths do not
    if not sep or not label or not path:
        raise ValueError(f"--profile wants LABEL=PATH, got '{item}'")
    return label, path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", action="append", default=[], metavar="LABEL=CSV",
                    help="a tidy dip table (postprocess.dip --profile-out); the first is the reference")
    ap.add_argument("--pair", action="append", default=[], metavar="LABEL|MU_R|CSV_A|CSV_B",
                    help="a contrast D(A) - D(B) (instead of --profile)")
    ap.add_argument("--out", required=True, help="CSV: one row per ensemble and per difference")
    ap.add_argument("--out-md", default=None, help="the same as a Markdown table")
    ap.add_argument("--out-table", default=None,
                    help="the table as read, as CSV: one row per contrast, or per ensemble "
                         "against the first (the docs' tables)")
    ap.add_argument("--title", default=None, help="a heading above the Markdown table")
    ap.add_argument("--paired", action="store_true",
                    help="only the seeds every --profile holds (seeds settled on every engine)")
    ap.add_argument("--seeds", action="append", default=[], metavar="LABEL=CSV",
                    help="a seed table (seed_table.py): that ensemble's clog rate over its seeds")
    args = ap.parse_args(argv)
    try:
        if bool(args.profile) == bool(args.pair):
            raise ValueError("give either --profile (at least 2) or --pair, not both or neither")
        if args.pair:
            pairs = []
            for item in args.pair:
                parts = item.split("|")
                if len(parts) != 4:
                    raise ValueError(f"--pair wants LABEL|MU_R|CSV_A|CSV_B, got '{item}'")
                label, mu, a, b = parts
                pairs.append((label, float(mu), read_table(a), read_table(b)))
            df = contrast_table(pairs)
            md = contrast_markdown(df, args.title)
            shown = contrast_display(df)
        else:
            pairs = [parse_profile(p) for p in args.profile]
            labels = [lab for lab, _ in pairs]
            if len(set(labels)) != len(labels):
                raise ValueError(f"--profile labels repeat: {labels}")
            fates = {lab: read_table(path) for lab, path in map(parse_profile, args.seeds)}
            unknown = sorted(set(fates) - set(labels))
            if unknown:
                raise ValueError(f"--seeds label '{unknown[0]}' is no --profile label")
            df = compare_dips({lab: read_table(path) for lab, path in pairs}, args.paired,
                              fates)
            md = markdown(df, args.title)
            shown = difference_display(df)
    except (OSError, ValueError) as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr)
        return 2
    df.to_csv(args.out, index=False)
    if args.out_table:
        shown.to_csv(args.out_table, index=False)
    if args.out_md:
        with open(args.out_md, "w") as fh:
            fh.write(md)
    print(md, end="")
    return 0


if __name__ == "__main__":
    from rundir.cli import run_main
    sys.exit(run_main(main))
