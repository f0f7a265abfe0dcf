"""The study: settings x engines x seeds -> run directories -> one table of cost and error.

Run directories: RUNS/<setting>/<engine>/seed<N> (rundir contract).  A run that fails (a pile
that does not settle, a blow-up) is a result too: its run directory records why, the table
counts it, and its errors are left out.
"""
import copy
import os
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from postprocess.seeds import NO_RECORD
from rundir.contract import EngineFailure, read_run_info, write_failed_run
from rundir.launch import adapter, launch
from scene.load import SceneError, apply_overrides, load_scene
from validation.speed_error.compare import QUANTITIES, Ensemble, clog_rate_error, errors
from validation.speed_error.settings import full_knobs, setting_overrides

ROOT = Path(__file__).resolve().parents[2]
STUDY_FILE = Path(__file__).with_name("study.yaml")
DEFAULT_RUNS = ROOT / "runs" / "speed_error"
ENGINES = ("ours", "liggghts")


def load_study(path=STUDY_FILE):
    study = yaml.safe_load(Path(path).read_text())
    ref = study["reference"]
    if ref not in study["settings"]:
        raise ValueError(f"study {path}: reference setting '{ref}' is not among the settings")
    for name, s in study["settings"].items():
        full_knobs(knobs_of(study, name))          # refuses unknown knobs early
        if "group" not in s:
            raise ValueError(f"study {path}: setting '{name}' has no group")
    if not isinstance(study.get("set") or {}, dict):
        raise ValueError(f"study {path}: set must be a mapping of dotted scene overrides")
    try:
        base_scene(study)
    except SceneError as exc:
        raise ValueError(f"study {path}: its scene with its set does not load: {exc}") from None
    return study


def first_seeds(study, k):
    """The study with every seed list (the study's and each setting's own) cut to its first k
    seeds: a study run in phases of k seeds, declared before any is run (never chosen after
    seeing the values)."""
    if k is None:
        return study
    if not (isinstance(k, int) and k >= 2):
        raise ValueError(f"--first-seeds must be an integer >= 2, got {k!r}")
    out = copy.deepcopy(study)
    out["seeds"] = {key: list(v)[:k] for key, v in study["seeds"].items()}
    for s in out["settings"].values():
        for key in ("seeds", "liggghts_seeds"):
            if s.get(key):
                s[key] = list(s[key])[:k]
    return out


def knobs_of(study, name):
    """The reference's knobs with the setting's own on top."""
    ref = study["settings"][study["reference"]]["knobs"]
    return dict(ref, **study["settings"][name].get("knobs", {}))


def runs_of(study, name, engines=ENGINES):
    """[(engine, seed)] the study asks for, for one setting."""
    s = study["settings"][name]
    seeds = study["seeds"]
    out = []
    if "ours" in engines:
        own = s.get("seeds") or (seeds["reference"] if name == study["reference"]
                                 else seeds["variant"])
        out += [("ours", k) for k in own]
    if "liggghts" in engines and s.get("liggghts"):
        out += [("liggghts", k) for k in s.get("liggghts_seeds") or seeds["liggghts"]]
    return out


def run_dir(runs_root, name, engine, seed):
    return Path(runs_root) / name / engine / f"seed{seed}"


def scene_path(study):
    p = Path(study["scene"])
    return p if p.is_absolute() else ROOT / p


def study_overrides(study):
    """The study's own dotted scene overrides (`set`: e.g. a dip-map point's outlet, rolling
    resistance, construction), under every setting's knobs."""
    return dict(study.get("set") or {})


def base_scene(study):
    """The study's scene: its scene file with the study's `set`."""
    return load_scene(scene_path(study), study_overrides(study))


def resolved_scene(study, name, seed):
    base = base_scene(study)
    over = {**study_overrides(study), **setting_overrides(base, knobs_of(study, name))}
    over["seed"] = seed
    return load_scene(scene_path(study), over)


def cpu_seconds():
    """User + system CPU time of this process and its finished children."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def record_refusal(study, name, engine, seed, out_dir, exc):
    """A setting scene.load refuses (e.g. dt above the dense-packing limit) is a result: a failed
    run directory whose reason is the refusal, written before any step."""
    base = base_scene(study)
    over = setting_overrides(base, knobs_of(study, name))
    scene = apply_overrides(base, dict(over, seed=seed))
    reason = f"refused: {exc}"
    write_failed_run(out_dir, {"engine": {"name": engine, "version": None}, "seed": seed,
                               "dt_s": scene["numerics"]["dt_s"], "steps": 0,
                               "simulated_time_s": 0.0, "wall_time_s": 0.0}, scene, reason)
    return {"setting": name, "engine": engine, "seed": seed, "status": "failed",
            "reason": reason, "wall_time_s": 0.0, "process_s": 0.0, "cpu_time_s": 0.0}


def run_one(study, name, engine, seed, out_dir, quiet=True):
    """Run one pile of the study; returns {status, reason, wall_time_s, cpu_time_s}.  An engine
    failure is recorded in out_dir (rundir.launch) and returned, not raised; so is a scene the
    setting makes that scene.load or the engine's adapter refuses (record_refusal)."""
    try:
        scene = resolved_scene(study, name, seed)
        adapter(engine).check(scene)
    except SceneError as exc:
        return record_refusal(study, name, engine, seed, out_dir, exc)
    cpu0, t0 = cpu_seconds(), time.perf_counter()
    try:
        launch(engine, scene, out_dir, quiet=quiet)
        status, reason = "ok", None
    except EngineFailure as exc:
        status, reason = "failed", exc.reason
    info = read_run_info(out_dir)
    return {"setting": name, "engine": engine, "seed": seed, "status": status, "reason": reason,
            "wall_time_s": info.get("wall_time_s"), "process_s": time.perf_counter() - t0,
            "cpu_time_s": cpu_seconds() - cpu0}


# ------------------------------------------------------------------ analysis

def run_records(study, runs_root, engines=ENGINES, only_tried=True):
    """One row per run the study asks for: setting, engine, seed, status and costs.  A run of a
    setting that has run directories but left no run.json counts as failed, reason "no
    record" (a seed tried is never left out of n_runs or of the clog rate); a setting with no
    run directory at all is not run yet and has no rows (only_tried)."""
    rows = []
    for name in study["settings"]:
        for engine, seed in runs_of(study, name, engines):
            d = run_dir(runs_root, name, engine, seed)
            if not (d / "run.json").is_file():
                if only_tried and not any((d.parent).glob("seed*/run.json")):
                    continue
                rows.append({"setting": name, "engine": engine, "seed": seed, "dir": str(d),
                             "status": "failed", "reason": NO_RECORD, "dt_s": np.nan})
                continue
            info = read_run_info(d)
            rows.append({"setting": name, "engine": engine, "seed": seed, "dir": str(d),
                         "status": info["status"], "reason": info.get("reason"),
                         "dt_s": info["dt_s"], "steps": info.get("steps"),
                         "simulated_time_s": info.get("simulated_time_s"),
                         "wall_time_s": info.get("wall_time_s"),
                         "ns_per_particle_step": info.get("ns_per_particle_step"),
                         "n_lost": info.get("n_lost")})
    recs = pd.DataFrame(rows)
    costs = Path(runs_root) / "costs.csv"
    if len(recs) and costs.is_file():
        # CPU seconds of the whole run (launch, warm-up, output), logged by the study command
        c = pd.read_csv(costs).drop_duplicates(["setting", "engine", "seed"], keep="last")
        recs = recs.merge(c[["setting", "engine", "seed", "cpu_time_s"]], how="left",
                          on=["setting", "engine", "seed"])
    return recs


def resolved_particle_count(study, name):
    return base_scene(study)["particles"]["count"]


def setting_row(study, name, engine, recs):
    knobs = full_knobs(knobs_of(study, name))
    ok = recs[recs["status"] == "ok"]
    failed = recs[recs["status"] != "ok"]
    row = {"setting": name, "group": study["settings"][name]["group"], "engine": engine,
           **{f"knob_{k}": v for k, v in knobs.items()},
           "dt_s": float(recs["dt_s"].dropna().iloc[0]) if recs["dt_s"].notna().any()
           else np.nan,
           "n_particles": int(resolved_particle_count(study, name)),
           "n_runs": len(recs), "n_ok": len(ok), "n_failed": len(failed),
           "failures": "; ".join(sorted({str(r) for r in failed["reason"]})) or None,
           # cost of a settled pile: ok runs only (a failed run stops at max_time_s)
           "wall_time_s_mean": ok["wall_time_s"].mean() if len(ok) else np.nan,
           "wall_time_s_sd": ok["wall_time_s"].std(ddof=1) if len(ok) > 1 else np.nan,
           "steps_mean": ok["steps"].mean() if len(ok) else np.nan,
           "simulated_time_s_mean": ok["simulated_time_s"].mean() if len(ok) else np.nan,
           "ns_per_particle_step_mean": ok["ns_per_particle_step"].mean() if len(ok) else np.nan,
           "cpu_time_s_mean": ok["cpu_time_s"].mean() if len(ok) and "cpu_time_s" in ok
           else np.nan,
           "n_lost_mean": ok["n_lost"].mean() if len(ok) else np.nan}
    return row, list(ok["dir"])


def tried_runs(recs):
    """The run records of runs tried: a refused run never started."""
    return recs[~recs["reason"].astype(str).str.startswith("refused")]


def analyse(study, runs_root, engines=ENGINES):
    """(table, reference ensemble): one row per setting x engine x quantity."""
    recs = run_records(study, runs_root, engines)
    if recs.empty:
        raise ValueError(f"no run directories of the study under {runs_root}")
    w = float(study["bin_width_m"])
    ref_name = study["reference"]
    ref_recs = recs[(recs["setting"] == ref_name) & (recs["engine"] == "ours")
                    & (recs["status"] == "ok")]
    if len(ref_recs) < 2:
        raise ValueError(f"the reference needs at least 2 settled runs of ours, found "
                         f"{len(ref_recs)} under {runs_root}/{ref_name}/ours")
    ref = Ensemble(list(ref_recs["dir"]), w)
    ref_reasons = list(tried_runs(recs[(recs["setting"] == ref_name)
                                       & (recs["engine"] == "ours")])["reason"])
    ref_wall = float(ref_recs["wall_time_s"].mean())
    ref_steps = float(ref_recs["steps"].mean()) * ref.runs[0]["scene"]["particles"]["count"]
    rows = []
    for (name, engine), grp in recs.groupby(["setting", "engine"], sort=False):
        base, dirs = setting_row(study, name, engine, grp)
        # a wall time of 0 (a synthetic run's) or none (no settled run): no speed-up to state
        base["speedup_vs_reference"] = (ref_wall / base["wall_time_s_mean"]
                                        if ref_wall > 0 and base["wall_time_s_mean"] > 0
                                        else np.nan)
        # the same in particle-steps: free of the machine's load and of the engine's speed
        base["step_ratio_vs_reference"] = ref_steps / (base["steps_mean"] *
                                                       base["n_particles"])
        if len(dirs) >= 1:
            ens = ref if (name == ref_name and engine == "ours") else Ensemble(dirs, w)
            base["max_overlap_fraction_d"] = float(ens.metrics["max_overlap_fraction_d"].max())
            errs = errors(ens, ref)
            means = ens.metrics
        else:
            base["max_overlap_fraction_d"] = np.nan
            errs = {q: (np.nan, np.nan, np.nan) for q in QUANTITIES}
            means = None
        # over every run tried (refused runs excluded: they never started)
        tried = tried_runs(grp)
        errs["clog_rate"] = clog_rate_error(list(tried["reason"]), ref_reasons)
        for q in QUANTITIES:
            err, noise, signed = errs[q]
            row = dict(base, quantity=q, error=err, noise_floor=noise, signed_difference=signed,
                       below_noise=bool(err <= noise) if np.isfinite(err) and np.isfinite(noise)
                       else None)
            if means is not None and q in means:
                row["mean"] = float(means[q].mean())
                row["sd"] = float(means[q].std(ddof=1)) if len(means) > 1 else np.nan
            rows.append(row)
    return pd.DataFrame(rows), recs


def cheapest_below_noise(table, engine="ours", max_overlap_fraction_d=0.01):
    """Settings of an engine whose every quantity is below noise (the clog rate among them), no
    run failed but by clogging, and overlaps stay below the limit, cheapest first.  Cheapest:
    fewest particle-steps per settled pile (wall times on a shared machine move with its load;
    particle-steps do not)."""
    t = table[(table["engine"] == engine)]
    good = []
    for name, grp in t.groupby("setting", sort=False):
        fails = grp["failures"].iloc[0]
        other = [] if pd.isna(fails) else [f for f in str(fails).split("; ") if f != "clogged"]
        if not other and grp["below_noise"].fillna(False).astype(bool).all() \
                and grp["max_overlap_fraction_d"].iloc[0] < max_overlap_fraction_d:
            good.append((-float(grp["step_ratio_vs_reference"].iloc[0]), name))
    return [name for _, name in sorted(good)]
