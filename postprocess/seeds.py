"""What became of every seed a point tried: its ensemble, its failures and its clog rate.

A study's variant lists the seeds it tries (`seeds`) and the ones that failed on an engine
(`failed_seeds`: a list for every engine, or {engine: [seeds]}), docs/seeds.md.  Every seed
tried is a run directory: one of the ensemble's (it must settle) or a listed seed's record
(rerun by a rule that tolerates a failure: its run.json says how it failed).  Here each one's
fate is read from its run.json, never from the list it came in:

- a settled run (status ok) is in the ensemble, a listed seed that settled too: it rejoins;
- a failed run counts as failed with its reason;
- a directory with no run.json counts as failed, reason "no record" (a run that left nothing
  behind is a seed tried, not one to leave out of the denominator).

The clog rate is over every seed tried, with its exact (Clopper-Pearson) 95 % interval.
"""
import re
from pathlib import Path

import pandas as pd
from scipy import stats

from rundir.contract import read_run_info

NO_RECORD = "no record"
FATE_COLUMNS = ["seed", "status", "reason", "in_ensemble", "listed_failed", "simulated_time_s",
                "steps", "wall_time_s", "run_dir"]


def is_clog(reason):
    """A failure reason that says the funnel clogged ("clogged", or "clogged: ..." with a
    count, as YADE's adapter writes it)."""
    return isinstance(reason, str) and reason.split(":")[0].strip() == "clogged"


def seed_of_dir(run_dir):
    """The seed of a run directory that holds no run.json, from its name (seed<N>)."""
    m = re.fullmatch(r"seed(\d+)", Path(run_dir).name)
    if not m:
        raise ValueError(f"{run_dir}: no run.json and no seed<N> name to count it by")
    return int(m.group(1))


def seed_fate(run_dir, listed_failed=False):
    """One seed's row (FATE_COLUMNS) read from its run directory."""
    p = Path(run_dir) / "run.json"
    if not p.is_file():
        return {"seed": seed_of_dir(run_dir), "status": "failed", "reason": NO_RECORD,
                "in_ensemble": False, "listed_failed": listed_failed, "simulated_time_s": None,
                "steps": None, "wall_time_s": None, "run_dir": str(run_dir)}
    info = read_run_info(run_dir)
    ok = info.get("status") == "ok"
    return {"seed": int(info["seed"]), "status": "ok" if ok else "failed",
            "reason": None if ok else (info.get("reason") or "unknown"),
            "in_ensemble": ok, "listed_failed": listed_failed,
            "simulated_time_s": info.get("simulated_time_s"), "steps": info.get("steps"),
            "wall_time_s": info.get("wall_time_s"), "run_dir": str(run_dir)}


def seed_fates(used=(), listed_failed=()):
    """Every seed tried, sorted by seed: the ensemble's run directories and the records of the
    seeds listed as failed.  A seed given twice is refused (one seed, one fate)."""
    rows = [seed_fate(d, False) for d in used] + [seed_fate(d, True) for d in listed_failed]
    df = pd.DataFrame(rows, columns=FATE_COLUMNS)
    twice = sorted({int(s) for s in df["seed"][df["seed"].duplicated()]})
    if twice:
        raise ValueError(f"seed {twice[0]} is given twice (once in the ensemble, once as failed: "
                         f"a seed has one fate)")
    return df.sort_values("seed", kind="stable").reset_index(drop=True)


def ensemble_dirs(fates):
    """The run directories of the seeds that settled, in seed order."""
    return list(fates.loc[fates["in_ensemble"].astype(bool), "run_dir"])


def clopper_pearson(k, n, confidence=0.95):
    """Exact binomial interval of a fraction k / n."""
    tail = (1 - confidence) / 2
    lo = 0.0 if k == 0 else float(stats.beta.ppf(tail, k, n - k + 1))
    hi = 1.0 if k == n else float(stats.beta.ppf(1 - tail, k + 1, n - k))
    return lo, hi


# an ensemble's seed record as a dip table carries it (clog_columns' keys but the listed seeds
# that settled); the clog rate alone is the same without the reasons
SEED_RECORD_COLUMNS = ("n_seeds_tried", "n_failed", "failed_reasons", "clog_rate", "clog_rate_ci_low",
                       "clog_rate_ci_high")
CLOG_RATE_COLUMNS = tuple(c for c in SEED_RECORD_COLUMNS if c != "failed_reasons")


def clog_columns(fates):
    """Over every seed tried: how many, how many failed and why, the clog rate and its exact
    95 % interval, and the listed failed seeds that settled (rejoined the ensemble)."""
    failed = fates[~fates["in_ensemble"].astype(bool)]
    reasons = [str(r) for r in failed["reason"]]
    n_tried, n_clog = len(fates), sum(is_clog(r) for r in reasons)
    if n_tried == 0:
        raise ValueError("no seed tried")
    lo, hi = clopper_pearson(n_clog, n_tried)
    rejoined = fates[fates["listed_failed"].astype(bool) & fates["in_ensemble"].astype(bool)]
    return {"n_seeds_tried": n_tried, "n_failed": len(reasons),
            "failed_reasons": "; ".join(f"{r}: {reasons.count(r)}" for r in sorted(set(reasons))),
            "clog_rate": n_clog / n_tried, "clog_rate_ci_low": lo, "clog_rate_ci_high": hi,
            "listed_failed_settled": " ".join(str(int(s)) for s in rejoined["seed"])}


def settled_on_all(fate_tables):
    """The seeds that settled in every one of these tables (an engine comparison pairs them)."""
    sets = [set(int(s) for s in t.loc[t["in_ensemble"].astype(bool), "seed"])
            for t in fate_tables]
    return sorted(set.intersection(*sets)) if sets else []
