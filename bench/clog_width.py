"""How narrow a funnel outlet certainly clogs: our engine on a scene with the outlet width set to
factors of the largest particle diameter, several seeds each.

    python -m bench.clog_width --scene config/scenes/smoke_mono.yaml --factors 1 1.5 2 2.5 3 \
        --seeds 1 2 3 4 5 --out results/bench/clog_width.csv

Prints and writes one row per (factor, seed): the run's status and reason, simulated time and
particles left in the funnel.  scene.load.CLOGGING_OUTLET_DIAMETERS is chosen from this table.
"""
import argparse
import sys
import tempfile
from pathlib import Path

import pandas as pd

from rundir.contract import EngineFailure
from scene.derived import diameter_range_m
from scene.load import load_scene


def clog_trial(scene_path, factor, seed):
    """One pile with the outlet at factor x the largest diameter: a table row."""
    import engine.adapter as ours
    base = load_scene(scene_path)
    width = factor * diameter_range_m(base)[1]
    scene = load_scene(scene_path, {"geometry.funnel_outlet_width_m": width, "seed": seed})
    with tempfile.TemporaryDirectory() as tmp:
        try:
            ours.run(scene, Path(tmp) / "run", quiet=True)
            import json
            info = json.loads((Path(tmp) / "run" / "run.json").read_text())
            status, reason = "ok", ""
        except EngineFailure as exc:
            info, status, reason = exc.run_info, "failed", exc.reason
    return {"outlet_diameters": factor, "outlet_width_m": width, "seed": seed, "status": status,
            "reason": reason, "simulated_time_s": info.get("simulated_time_s"),
            "wall_time_s": info.get("wall_time_s")}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="config/scenes/smoke_mono.yaml")
    ap.add_argument("--factors", type=float, nargs="+", default=[1.0, 1.5, 2.0, 2.5, 3.0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--out", default="results/bench/clog_width.csv")
    args = ap.parse_args(argv)
    rows = []
    for factor in args.factors:
        for seed in args.seeds:
            row = clog_trial(args.scene, factor, seed)
            print(" ".join(f"{k}={v}" for k, v in row.items()), flush=True)
            rows.append(row)
    table = pd.DataFrame(rows)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out, index=False)
    summary = table.groupby("outlet_diameters")["reason"].apply(
        lambda r: f"{(r == 'clogged').sum()}/{len(r)} clogged")
    print(summary.to_string())
    return 0


if __name__ == "__main__":
    sys.exit(main())
