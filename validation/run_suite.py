"""Run the verification suite on every engine and write the table and the figure.

    python -m validation.run_suite --out results/validation [--quick] [--engines ours,liggghts]
                                   [--cases 1,2,5]

Writes into --out:
    verification.csv     one row per scenario x engine x quantity: reference (and its source),
                         reading, error (and how it is scaled), dt / t_c, wall time, status
                         and, for a row an engine cannot run, the reason
    summary.csv          per case, variant, dt, engine and quantity: the largest error and the
                         wall time
    agreement.csv        per case and pair of engines: largest difference of their readings
    convergence.csv      case 7: error against dt per engine and quantity, observed order
    verification.md      the tables above in markdown
    verification.png/pdf the figure (validation.figures)
    trajectories.npz     the runs' t_s, x_m, z_m, vx_m_s, vz_m_s, omega_y_rad_s (for the figure)
    suite.json           engines, versions, command, timings
"""
import argparse
import json
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from scene.derived import DASHPOTS, contact_mode_bounds_s, INERTIA_FACTOR
from validation import clumps as CL
from validation import cases as C
from validation import observables as O
from validation.runners import ENGINES, runner

ROW_COLUMNS = ["case", "case_title", "scenario", "kind", "variant", "sweep_name", "sweep_value",
               "engine", "engine_version", "dt_s", "dt_over_tc", "quantity", "unit",
               "reference", "reference_source", "measured", "error", "error_kind", "status",
               "note", "wall_time_s", "engine_loop_s", "steps"]


def stability_refusal(s):
    """Why a scenario's dt cannot be run (above the leapfrog bound), or None.  Clumps: their
    dt is a fraction of their own bound (validation.clumps.clump_dt_s)."""
    if s.kind == "clump":
        return None
    bounds = contact_mode_bounds_s(min(s.particles["mass_kg"]), INERTIA_FACTOR[s.inertia],
                                   s.contact["particle_particle"]
                                   if len(s.particles["mass_kg"]) > 1 else None,
                                   s.contact["particle_wall"] if s.walls else None, s.dashpot)
    mode = min(bounds, key=bounds.get)
    if s.dt_s >= bounds[mode]:
        return (f"not run: dt = {s.dt_s:.3g} s is above the leapfrog stability bound "
                f"{bounds[mode]:.3g} s of the {mode} contact (scene.derived)")
    return None


def scenario_rows(s, engine, version, ref, result=None, status="ok", note=""):
    base = {"case": s.case, "case_title": C.CASE_TITLES[s.case], "scenario": s.name,
            "kind": s.kind, "variant": s.variant, "sweep_name": s.sweep_name,
            "sweep_value": s.sweep_value, "engine": engine, "engine_version": version,
            "dt_s": s.dt_s, "dt_over_tc": s.dt_fraction, "status": status, "note": note,
            "wall_time_s": math.nan, "engine_loop_s": math.nan, "steps": math.nan}
    meas = {}
    if result is not None:
        base.update(wall_time_s=result.get("wall_time_s", math.nan),
                    engine_loop_s=result.get("engine_loop_s", math.nan),
                    steps=result.get("steps", math.nan))
        meas = O.measured(s, result)
    rows = []
    for q, (value, source) in ref.items():
        unit, kind = O.QUANTITIES[q]
        row = dict(base, quantity=q, unit=unit, reference=value, reference_source=source,
                   error_kind=kind, measured=math.nan, error=math.nan)
        if q in meas:
            err, _ = O.error(s, q, value, meas[q])
            row.update(measured=meas[q], error=err)
            if q == "contact_time_s" and meas[q] <= 0:
                row["note"] = ("reading inconsistent: the rebound speed and the force-zero "
                               "overlap disagree (dt far too coarse for this dashpot)")
            if q == "energy_ratio" and meas[q] > 1.0:
                row["note"] = "GAINS ENERGY"
        rows.append(row)
    return rows


def run_engine(name, scenarios, refs, log):
    """All rows of one engine."""
    mod = runner(name)
    missing = mod.unavailable()
    version = None if missing else mod.version()
    rows, todo = [], []
    for s in scenarios:
        reason = missing and f"not run: {missing}"
        reason = reason or stability_refusal(s)
        lacks = None if reason else mod.unsupported(s)
        if lacks:
            reason = f"cannot match: {lacks}"
        if reason:
            rows += scenario_rows(s, name, version, refs[s.name], status="not run", note=reason)
        else:
            todo.append(s)
    info = {"version": version, "unavailable": missing, "n_runs": len(todo)}
    if todo:
        if name == "ours":
            info["numba_warm_up_s"] = mod.warm_up(todo[0])
        t0 = time.perf_counter()
        results = mod.run_batch(todo)
        info["batch_wall_s"] = time.perf_counter() - t0
        if name == "yade":
            info["process_overhead_s"] = mod.last_batch_overhead_s()
        for s, r in zip(todo, results):
            if "error" in r:
                rows += scenario_rows(s, name, version, refs[s.name], status="failed",
                                      note=r["error"][-500:])
                continue
            note = ""
            if name == "yade":
                bad = mod.pair_value_mismatch(s, r.get("pair_values"))
                note = f"YADE built other contact values: {bad}" if bad else ""
            try:
                rows += scenario_rows(s, name, version, refs[s.name], result=r, note=note)
            except (ValueError, KeyError) as exc:
                rows += scenario_rows(s, name, version, refs[s.name], status="failed",
                                      note=f"reading failed: {exc}")
            log.setdefault(name, {})[s.name] = {k: np.asarray(r[k]) for k in
                                               ("t_s", "x_m", "z_m", "vx_m_s", "vz_m_s",
                                                "omega_y_rad_s")}
    order = {s.name: k for k, s in enumerate(scenarios)}
    rows.sort(key=lambda r: order[r["scenario"]])      # stable: quantities keep their order
    return rows, info


# ---------------------------------------------------------------- tables

# the observed order is the slope of log error against log dt over the finest dt (asymptotic)
ORDER_FIT_POINTS = 4


def convergence_table(df):
    """Case 7: per engine and quantity, the error at each dt and the order fitted over the
    ORDER_FIT_POINTS finest dt."""
    conv = df[(df.case == "7") & (df.status == "ok")].copy()
    rows = []
    for (engine, kind, q), g in conv.groupby(["engine", "kind", "quantity"]):
        g = g.sort_values("dt_over_tc")
        ok = g[(g.error > 0) & np.isfinite(g.error)].head(ORDER_FIT_POINTS)
        order = math.nan
        if len(ok) >= 3:
            order = float(np.polyfit(np.log(ok.dt_over_tc), np.log(ok.error), 1)[0])
        for r in g.itertuples():
            rows.append({"engine": engine, "kind": kind, "quantity": q,
                         "dt_over_tc": r.dt_over_tc, "error": r.error, "error_kind": r.error_kind,
                         "observed_order": order, "reference_source": r.reference_source})
    return pd.DataFrame(rows)


def dt_label(row_case, dt_over_tc):
    return "sweep" if row_case == "7" else f"t_c/{1.0 / dt_over_tc:.4g}"


def summary_table(df):
    """Largest error per case, variant, dt, engine and quantity (case 7: over its dt sweep),
    and the wall time of those runs."""
    df = df.assign(dt_label=[dt_label(c, f) for c, f in zip(df.case, df.dt_over_tc)])
    keys = ["case", "variant", "dt_label", "engine", "quantity"]
    rows = []
    for key, g in df.groupby(keys, sort=False):
        ok = g[g.status == "ok"]
        err = ok.error.max() if len(ok) else math.nan
        worst = ok.loc[ok.error.idxmax()] if len(ok) and np.isfinite(err) else None
        runs = g.drop_duplicates("scenario")
        rows.append(dict(zip(keys, key), case_title=C.CASE_TITLES[key[0]],
                         error_kind=g.error_kind.iloc[0], max_error=err,
                         worst_scenario=None if worst is None else worst.scenario,
                         n_ok=len(ok), n_not_run=int((g.status != "ok").sum()),
                         sources="; ".join(sorted(set(g.reference_source))),
                         wall_time_s=runs.wall_time_s.sum(min_count=1),
                         engine_loop_s=runs.engine_loop_s.sum(min_count=1)))
    return pd.DataFrame(rows)


def agreement_table(df):
    """Largest relative difference of the readings between two engines, per case (not of
    the clumps' round-off readings, validation.clumps.NOT_COMPARED)."""
    ok = df[(df.status == "ok") & ~df.quantity.isin(CL.NOT_COMPARED)]
    wide = ok.pivot_table(index=["case", "scenario", "quantity"], columns="engine",
                          values="measured")
    rows = []
    engines = [e for e in ENGINES if e in wide.columns]
    for i, a in enumerate(engines):
        for b in engines[i + 1:]:
            both = wide[[a, b]].dropna()
            scale = both.abs().max(axis=1).replace(0.0, np.nan)
            rel = ((both[a] - both[b]).abs() / scale).fillna(0.0)
            for case, r in rel.groupby(level="case"):
                rows.append({"case": case, "engines": f"{a} - {b}", "n": len(r),
                             "max_rel_difference": float(r.max()),
                             "median_rel_difference": float(r.median()),
                             "worst": " ".join(r.idxmax()[1:])})
    return pd.DataFrame(rows)


def fmt(x, digits=2):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if isinstance(x, float):
        return f"{x:.{digits}e}"
    return str(x)


def markdown(df, summary, conv, agree, info, args):
    engines = [e for e in ENGINES if e in set(df.engine)]
    lines = ["# Verification of the engines against closed forms",
             "",
             f"Command: `python -m validation.run_suite {' '.join(args)}`  ",
             f"Generated {time.strftime('%Y-%m-%d %H:%M:%S %Z')} on {platform.node()} "
             f"({platform.processor() or platform.machine()}), single-threaded engines.",
             ""]
    for e in engines:
        i = info["engines"][e]
        extra = ""
        if i.get("numba_warm_up_s") is not None:
            extra = f"; numba compile/cache load before timing {i['numba_warm_up_s']:.2f} s"
        if i.get("process_overhead_s") is not None:
            extra = f"; one YADE process for the batch, its start and output {i['process_overhead_s']:.2f} s (not in the per-run times)"
        lines.append(f"- **{e}**: {i['version'] or i['unavailable']}, {i['n_runs']} runs{extra}")
    lines += ["", "Wall time: LIGGGHTS runs one process per scenario and its time includes the "
              "process start (about 0.35 s); YADE and ours are timed in process.  "
              "`error` is relative unless the column says otherwise (abs / V: absolute, "
              "divided by the impact speed; abs / (V/R) for spin; abs [deg] for angles).", ""]
    lines += ["## Summary: largest error per case, variant and dt (case 7: over its dt sweep)",
              "", "| case | variant | dt | quantity | error | reference | "
              + " | ".join(engines) + " |", "|" + "---|" * (6 + len(engines))]
    for (case, variant, dtl, q), g in summary.groupby(["case", "variant", "dt_label",
                                                       "quantity"], sort=False):
        cells = []
        for e in engines:
            r = g[g.engine == e]
            if not len(r) or r.n_ok.iloc[0] == 0:
                cells.append("not run")
            else:
                cells.append(fmt(r.max_error.iloc[0]) +
                             (f" ({int(r.n_not_run.iloc[0])} not run)" if r.n_not_run.iloc[0]
                              else ""))
        lines.append(f"| {case} | {variant} | {dtl} | {q} | {g.error_kind.iloc[0]} | "
                     f"{g.sources.iloc[0]} | " + " | ".join(cells) + " |")
    lines += ["", "## Wall time per case [s] (engine's own stepping time in brackets)", "",
              "| case | " + " | ".join(engines) + " |", "|" + "---|" * (1 + len(engines))]
    runs = df.drop_duplicates(["scenario", "engine"])
    for case, g in runs.groupby("case"):
        cells = []
        for e in engines:
            r = g[g.engine == e]
            cells.append("-" if not r.wall_time_s.notna().any() else
                         f"{r.wall_time_s.sum():.2f} ({r.engine_loop_s.sum():.2f})")
        lines.append(f"| {case} {C.CASE_TITLES[case]} | " + " | ".join(cells) + " |")
    if len(agree):
        lines += ["", "## Agreement between engines (same scenario, same dt)", "",
                  "| case | engines | readings | max rel. difference | median | worst |",
                  "|---|---|---|---|---|---|"]
        for r in agree.itertuples():
            lines.append(f"| {r.case} | {r.engines} | {r.n} | {r.max_rel_difference:.1e} | "
                         f"{r.median_rel_difference:.1e} | {r.worst} |")
    if len(conv):
        lines += ["", "## Case 7: convergence in dt (observed order of the error: slope of log "
                  f"error against log dt over the {ORDER_FIT_POINTS} finest dt)", "",
                  "| impact | quantity | engine | order | error at each dt/t_c |", "|---|---|---|---|---|"]
        for (kind, q, e), g in conv.groupby(["kind", "quantity", "engine"]):
            pts = ", ".join(f"1/{1 / r.dt_over_tc:.0f}: {r.error:.2e}" for r in
                            g.sort_values("dt_over_tc", ascending=False).itertuples())
            lines.append(f"| {kind} | {q} | {e} | {g.observed_order.iloc[0]:.2f} | {pts} |")
    nr = df[df.status != "ok"].drop_duplicates(["scenario", "engine"])
    if len(nr):
        lines += ["", "## Rows an engine did not run, and why", "",
                  "| scenario | engine | status | reason |", "|---|---|---|---|"]
        for r in nr.itertuples():
            lines.append(f"| {r.scenario} | {r.engine} | {r.status} | {r.note} |")
    lines += ["", "## All readings", ""]
    for case, g in df.groupby("case"):
        lines += [f"### Case {case}: {C.CASE_TITLES[case]}", "",
                  "| scenario | quantity | reference | source | "
                  + " | ".join(f"{e} reading | {e} error" for e in engines) + " |",
                  "|" + "---|" * (4 + 2 * len(engines))]
        for (scn, q), h in g.groupby(["scenario", "quantity"], sort=False):
            cells = []
            for e in engines:
                r = h[h.engine == e]
                if not len(r) or r.status.iloc[0] != "ok":
                    cells += ["-", "-"]
                else:
                    cells += [f"{r.measured.iloc[0]:.6g}", fmt(r.error.iloc[0])]
            lines.append(f"| {scn} | {q} | {h.reference.iloc[0]:.6g} | "
                         f"{h.reference_source.iloc[0]} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- main

def select(scenarios, cases):
    return [s for s in scenarios if not cases or s.case in cases]


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(description="Verification suite: every engine against closed "
                                             "forms; writes tables and a figure.")
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--quick", action="store_true", help="reduced sweeps")
    ap.add_argument("--engines", default=",".join(ENGINES),
                    help=f"comma-separated subset of {','.join(ENGINES)}")
    ap.add_argument("--cases", default="", help="comma-separated case numbers (default all)")
    ap.add_argument("--no-figure", action="store_true")
    ap.add_argument("--dashpot", default="explicit", choices=DASHPOTS,
                    help="ours' normal dashpot scheme (the other engines refuse implicit)")
    ap.add_argument("--dt-s", type=float, default=None,
                    help="run every scenario at this dt instead of its own (e.g. the largest "
                         "dt proposed for the implicit dashpot)")
    args = ap.parse_args(argv)
    engines = [e.strip() for e in args.engines.split(",") if e.strip()]
    for e in engines:
        if e not in ENGINES:
            ap.error(f"unknown engine {e!r}")
    cases = {c.strip() for c in args.cases.split(",") if c.strip()}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    t_start = time.perf_counter()
    scenarios = select(C.suite(quick=args.quick), cases)
    if args.dashpot != "explicit" or args.dt_s is not None:
        scenarios = [s.with_dashpot(args.dashpot, args.dt_s) for s in scenarios]
    t0 = time.perf_counter()
    refs = {s.name: O.reference(s) for s in scenarios}
    info = {"command": ["python", "-m", "validation.run_suite"] + argv,
            "references_s": time.perf_counter() - t0, "engines": {}}
    rows, trajectories = [], {}
    for e in engines:
        print(f"[validation] {e}: {len(scenarios)} scenarios", flush=True)
        r, i = run_engine(e, scenarios, refs, trajectories)
        rows += r
        info["engines"][e] = i
    df = pd.DataFrame(rows, columns=ROW_COLUMNS)
    df.to_csv(out / "verification.csv", index=False)
    summary = summary_table(df)
    summary.to_csv(out / "summary.csv", index=False)
    conv = convergence_table(df)
    conv.to_csv(out / "convergence.csv", index=False)
    agree = agreement_table(df)
    agree.to_csv(out / "agreement.csv", index=False)
    (out / "verification.md").write_text(markdown(df, summary, conv, agree, info, argv))
    flat = {f"{e}|{s}|{k}": v for e, runs in trajectories.items() for s, d in runs.items()
            for k, v in d.items()}
    np.savez_compressed(out / "trajectories.npz", **flat)
    if not args.no_figure:
        from validation.figures import suite_figure
        suite_figure(df, conv, trajectories, scenarios, out / "verification")
    info["total_s"] = time.perf_counter() - t_start
    (out / "suite.json").write_text(json.dumps(info, indent=2, default=str) + "\n")
    failed = df[df.status == "failed"].drop_duplicates(["scenario", "engine"])
    print(f"[validation] wrote {out}/verification.md ({len(df)} rows, "
          f"{len(failed)} failed runs) in {info['total_s']:.1f} s", flush=True)
    return 1 if len(failed) else 0


if __name__ == "__main__":
    sys.exit(main())
