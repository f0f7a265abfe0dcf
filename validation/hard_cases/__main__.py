"""Numerical stability on hard cases: a table of what each engine does, and figures.

    python -m validation.hard_cases --out results/hard_cases                 # ~2-3 min of CPU
    python -m validation.hard_cases --out results/hard_cases --cases dt_bounds,stiff --engines ours

Writes hard_cases.csv and hard_cases.md (one row per case x variant x engine: outcome,
message, numbers), quiescent_energy.png/.pdf (energy of a settled pile left alone),
overdamped_wall.png/.pdf (overlap of the paper's wall contact against dt), and builds two
settled smoke piles on ours into OUT/piles/ (reused on the next call).  A row that is not
acceptable (a run that went wrong without a message) is a finding, printed in the table; with
--strict it also makes the exit status 1.  Exit 2 on bad input.
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from validation.hard_cases import cases as C
from validation.hard_cases.figures import overdamped_figure, quiescent_figure

CASES = ("dt_bounds", "liggghts_pile", "dense_packing", "overdamped_wall", "fast_particle",
         "size_ratio", "stiff", "quiescent", "tall_pile", "dense_packing_rolling",
         "implicit_dashpot")
# the dense-packing stability limit with and without rolling friction, on a finer dt grid
ROLLING_DENSE_FRACTIONS = (0.6, 0.66, 0.69, 0.7, 0.72, 0.75, 0.8, 0.9)


def markdown(table):
    cols = ["case", "variant", "engine", "dt_s", "dt_over_bound", "outcome", "acceptable",
            "message"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in table.iterrows():
        cells = []
        for c in cols:
            v = r[c]
            if isinstance(v, float):
                v = "" if not np.isfinite(v) else f"{v:.4g}"
            cells.append(str(v).replace("|", "/").replace("\n", " "))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def run_case(case, engines, piles, out):
    """The rows of one case (and its figure, where it has one)."""
    rows = []
    if case == "dt_bounds":
        rows += C.case_dt_bounds(engines)
    elif case == "liggghts_pile" and "liggghts" in engines:
        rows += C.liggghts_pile_above_bound()
    elif case == "dense_packing":
        rows += C.case_dense_packing(engines)
        if piles:
            rows += C.pile_collective_bounds(piles)
    elif case == "dense_packing_rolling":
        for mu_r in (0.0, 0.3):
            rows += C.case_dense_packing(engines, fractions=ROLLING_DENSE_FRACTIONS,
                                         rolling_friction=mu_r)
    elif case == "overdamped_wall":
        r, series = C.case_overdamped_wall(engines)
        rows += r
        overdamped_figure(series, str(out / "overdamped_wall"))
    elif case == "fast_particle":
        rows += C.case_fast_particle(engines, piles)
    elif case == "size_ratio":
        rows += C.case_size_ratio(engines)
    elif case == "stiff":
        rows += C.case_stiff(engines)
    elif case == "quiescent":
        r, series = C.case_quiescent(engines, piles)
        rows += r
        quiescent_figure(series, str(out / "quiescent_energy"))
    elif case == "tall_pile":
        rows += C.case_tall_pile(engines)
    elif case == "implicit_dashpot" and "ours" in engines:
        rows += C.case_implicit_dashpot()
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--engines", default="ours,liggghts")
    ap.add_argument("--update", action="store_true",
                    help="keep the rows of the other cases already in OUT/hard_cases.csv")
    ap.add_argument("--strict", action="store_true",
                    help="exit 1 if a row is not acceptable (a run went wrong silently)")
    args = ap.parse_args(argv)
    chosen = args.cases.split(",")
    bad = [c for c in chosen if c not in CASES]
    if bad:
        print(f"error: unknown cases {bad} (known: {', '.join(CASES)})", file=sys.stderr)
        return 2
    engines = C.engines_available(args.engines.split(","))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    piles = {}
    if {"fast_particle", "quiescent", "dense_packing"} & set(chosen):
        piles = {"paper law": C.settled_pile(out / "piles" / "smoke_seed1"),
                 "springs x0.01, dt 0.6 bound": C.settled_pile(out / "piles" / "fast_seed1",
                                                               C.FAST_KNOBS)}
    t0 = time.perf_counter()
    for case in chosen:
        t_case = time.perf_counter()
        try:
            rows += run_case(case, engines, piles, out)
        except Exception as exc:             # one broken case must not hide the others' rows
            rows.append(C.row(case, "(the case itself)", "-", outcome="error", acceptable=False,
                              message=f"{type(exc).__name__}: {exc}"))
        print(f"{case}: {time.perf_counter() - t_case:.1f} s", flush=True)
    table = pd.DataFrame(rows, columns=C.ROW_FIELDS)
    if args.update and (out / "hard_cases.csv").is_file():
        old = pd.read_csv(out / "hard_cases.csv")
        names = set(table["case"])
        # a case's rows keep their place: old rows of the rerun cases are replaced in order
        kept = old[~old["case"].isin(names)]
        table = pd.concat([kept, table], ignore_index=True)
        order = {c: k for k, c in enumerate(dict.fromkeys(old["case"].tolist() +
                                                         table["case"].tolist()))}
        table = table.sort_values("case", key=lambda c: c.map(order), kind="stable")
    table.to_csv(out / "hard_cases.csv", index=False)
    (out / "hard_cases.md").write_text(markdown(table))
    print(markdown(table))
    print(f"total {time.perf_counter() - t0:.0f} s")
    if args.strict and not table["acceptable"].astype(bool).all():
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
