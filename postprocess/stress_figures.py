"""Ensemble-averaged stress fields of piles and what they say about arching (postprocess.cg).

    python -m postprocess.stress_figures --group 'LABEL|RUN_DIR,RUN_DIR,...' [...] \
        [--width-d 3] [--step-L 0.01] [--axes-per-row N] --out-stem S --table-out T.csv \
        [--contrast 'LABEL_A|LABEL_B' ... --contrasts-out C.csv] [--seeds-out P.csv]

Each run's field is computed on a grid in apex-aligned, L-scaled coordinates (x - x_apex) / L,
z / L (x_apex and L, the half base width, from postprocess.dip.pile_frame: the flank lines'
crossing and their feet), with a Lucy kernel of width width_d mean diameters (the same in
metres for every run of a group); the ensemble field is the mean over the runs of each
component (N/m, per unit depth: postprocess.cg), its principal stresses and axes taken from
the mean tensor.  Writes S_fields.{png,pdf} (sigma_zz, the major principal axis as sticks,
the principal stress ratio sigma_2 / sigma_1), S_axes.{png,pdf} (the angle of the major axis
against x at three heights, with the fixed-principal-axes prediction) and the table T:

  tilt_core_deg       outward lean of the major axis from the vertical (positive: its upper end
                      toward the pile's axis, the arch's lean), mean over 0.05 <= |x|/L <= 0.2
                      at z = TILT_HEIGHT_L L; per-seed mean and 95 % t interval
  tilt_flank_deg      the same over 0.2 <= |x|/L <= 0.5
  fpa_tilt_deg        the fixed-principal-axes prediction of that lean, 45 - phi/2 (phi: the
                      group's mean angle of repose)
  apex_load_ratio     base load under the apex window |x| < 0.1 L over the weight of the
                      coarse-grained column above it (1: no arching; < 1: the load is carried
                      around the apex), per seed, mean and 95 % t interval
  flank_load_ratio    the same over 0.2 <= |x|/L <= 0.4
  column_weight_ratio the weight of the column per unit length, apex window over flank window
                      (a dip, D > 0, needs apex_load_ratio / flank_load_ratio below its inverse)
  stress_ratio        sigma_2 / sigma_1 of the mean tensor, mean over |x| < 0.4 L at
                      z = TILT_HEIGHT_L L
  D, D_ci_low/high    the dip index of the same runs (postprocess.dip)

A contrast A - B gives, for each per-seed number, the difference of the group means with its
95 % Welch interval (the seeds of the two groups are independent piles).
"""
import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from postprocess import cg
from postprocess.dip import dip_index, mean_ci, pile_frame, tidy_table, welch_half_width
from rundir.contract import RunDirError, read_run

HEIGHTS_L = (0.05, 0.15, 0.25)
TILT_HEIGHT_L = 0.1
TILT_WINDOWS_L = {"tilt_core_deg": (0.05, 0.2), "tilt_flank_deg": (0.2, 0.5)}
APEX_WINDOW_L = 0.1
FLANK_WINDOW_L = (0.2, 0.4)
EXTENT_L = 1.2
TOP_L = 0.7
CONFIDENCE = 0.95


def parse_group(text):
    label, _, dirs = text.partition("|")
    if not label or not dirs:
        raise ValueError(f"--group wants 'LABEL|RUN_DIR,RUN_DIR,...', got '{text}'")
    return label, [d for d in dirs.split(",") if d]


def scaled_field(run, width_m, step_L):
    """One run's field on the grid u = (x - x_apex) / L, v = z / L (step step_L), and its
    base traction on the same u; with the pile frame."""
    frame = pile_frame(run)
    u = np.arange(-round(EXTENT_L / step_L), round(EXTENT_L / step_L) + 1) * step_L
    v = np.arange(0, round(TOP_L / step_L) + 1) * step_L
    x_m = frame["x_ref_m"] + u * frame["L_m"]
    f = cg.stress_field(run, width_m, kernel="lucy", x_m=x_m, z_m=v * frame["L_m"])
    f["base_tz_N_m"], _ = cg.base_traction(run, x_m, width_m, "lucy")
    f.update(u=u, v=v, frame=frame)
    return f


def major_axis_deg(sxx, sxz, szz):
    """Angle of the major principal axis against x in [0, 180) (90: vertical)."""
    return np.mod(0.5 * np.degrees(np.arctan2(2 * sxz, sxx - szz)), 180.0)


def outward_tilt_deg(angle_deg, u):
    """Lean of the axis from the vertical, positive when its upper end points to the pile's
    axis (u = 0): on the right flank (u > 0) an angle above 90 deg."""
    return np.sign(u) * (angle_deg - 90.0)


def symmetric_tensor(f):
    return f["sigma_xx_N_m"], 0.5 * (f["sigma_xz_N_m"] + f["sigma_zx_N_m"]), f["sigma_zz_N_m"]


def per_seed_numbers(f):
    """tilt, load ratios of one run's scaled field (module docstring)."""
    u, v, L = f["u"], f["v"], f["frame"]["L_m"]
    sxx, sxz, szz = symmetric_tensor(f)
    k = int(np.argmin(np.abs(v - TILT_HEIGHT_L)))
    tilt = outward_tilt_deg(major_axis_deg(sxx[k], sxz[k], szz[k]), u)
    out = {name: float(tilt[(np.abs(u) >= lo - 1e-9) & (np.abs(u) <= hi + 1e-9)].mean())
           for name, (lo, hi) in TILT_WINDOWS_L.items()}
    column = np.trapezoid(f["density_kg_m2"], v * L, axis=0) * f["g_m_s2"]    # N/m under each x

    def ratio(mask):
        return np.trapezoid(f["base_tz_N_m"][mask], u[mask]) / np.trapezoid(column[mask], u[mask])

    def mean_column(mask):
        return np.trapezoid(column[mask], u[mask]) / np.ptp(u[mask])

    apex = np.abs(u) <= APEX_WINDOW_L + 1e-9
    left = (u >= -FLANK_WINDOW_L[1] - 1e-9) & (u <= -FLANK_WINDOW_L[0] + 1e-9)
    right = (u >= FLANK_WINDOW_L[0] - 1e-9) & (u <= FLANK_WINDOW_L[1] + 1e-9)
    return dict(out, apex_load_ratio=ratio(apex),
                flank_load_ratio=0.5 * (ratio(left) + ratio(right)),
                column_weight_ratio=mean_column(apex) / (0.5 * (mean_column(left)
                                                                + mean_column(right))))


def mean_interval(values, confidence=CONFIDENCE):
    """(mean, low, high) of the per-seed values with their t interval (postprocess.dip.mean_ci)."""
    m, h = mean_ci(values, confidence)
    return m, m - h, m + h


def group_ensemble(label, run_dirs, width_d, step_L):
    """Mean fields and per-seed numbers of one group of runs."""
    runs = [read_run(d) for d in run_dirs]
    d_mean = np.mean([2 * r["particles"]["radius_m"].mean() for r in runs])
    fields = [scaled_field(r, width_d * d_mean, step_L) for r in runs]
    names = cg.FIELD_NAMES + ("base_tz_N_m",)
    mean = {n: np.mean([f[n] for f in fields], axis=0) for n in names}
    mean.update(u=fields[0]["u"], v=fields[0]["v"])
    seeds = pd.DataFrame([per_seed_numbers(f) for f in fields])
    frames = pd.DataFrame([f["frame"] for f in fields])
    table, _ = tidy_table(run_dirs)
    dip = dip_index(table)
    return {"label": label, "mean": mean, "fields": fields, "seeds": seeds, "frames": frames,
            "dirs": [str(d) for d in run_dirs],
            "dip": dip, "n": len(runs), "width_m": width_d * d_mean}


PER_SEED = (*TILT_WINDOWS_L, "apex_load_ratio", "flank_load_ratio", "column_weight_ratio")


def welch_ci(a, b, confidence=CONFIDENCE):
    """(mean(a) - mean(b), low, high): Welch's t interval."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = a.mean() - b.mean()
    h = welch_half_width(a.std(ddof=1), len(a), b.std(ddof=1), len(b), confidence)
    return d, d - h, d + h


def contrast_rows(groups, contrasts):
    by_label = {g["label"]: g for g in groups}
    rows = []
    for text in contrasts:
        a, _, b = text.partition("|")
        if a not in by_label or b not in by_label:
            raise ValueError(f"--contrast '{text}': groups are {sorted(by_label)}")
        for name in PER_SEED:
            d, lo, hi = welch_ci(by_label[a]["seeds"][name], by_label[b]["seeds"][name])
            rows.append({"contrast": f"{a} - {b}", "quantity": name, "difference": d,
                         "ci_low": lo, "ci_high": hi,
                         "resolved": bool(lo > 0 or hi < 0)})
    return pd.DataFrame(rows, columns=["contrast", "quantity", "difference", "ci_low", "ci_high",
                                       "resolved"])


def summary_row(g):
    phi = float(g["frames"]["angle_of_repose_deg"].mean())
    m = g["mean"]
    sxx, sxz, szz = symmetric_tensor(m)
    k = int(np.argmin(np.abs(m["v"] - TILT_HEIGHT_L)))
    s1, s2, _ = cg.principal_stresses({"sigma_xx_N_m": sxx[k], "sigma_xz_N_m": sxz[k],
                                       "sigma_zx_N_m": sxz[k], "sigma_zz_N_m": szz[k]})
    core = np.abs(m["u"]) <= 0.4
    row = {"group": g["label"], "n_seeds": g["n"], "kernel_width_m": g["width_m"],
           "L_mean_m": float(g["frames"]["L_m"].mean()), "angle_of_repose_deg": phi,
           "fpa_tilt_deg": 45.0 - phi / 2, "stress_ratio": float(np.mean(s2[core] / s1[core]))}
    for name in PER_SEED:
        row[name], row[f"{name}_ci_low"], row[f"{name}_ci_high"] = mean_interval(g["seeds"][name])
    row.update(D=g["dip"]["D"], D_ci_low=g["dip"]["ci_low"], D_ci_high=g["dip"]["ci_high"])
    return row


def pile_mask(m):
    """Inside the pile: the mean density above a third of its maximum."""
    return m["density_kg_m2"] > m["density_kg_m2"].max() / 3


def fields_figure(groups, out_stem):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(groups)
    fig, axes = plt.subplots(3, n, figsize=(3.6 * n, 4.4), sharex=True, sharey=True,
                             squeeze=False, constrained_layout=True)
    vmax = max(np.nanmax(g["mean"]["sigma_zz_N_m"]) for g in groups)
    for c, g in enumerate(groups):
        m = g["mean"]
        inside = pile_mask(m)
        uu, vv = np.meshgrid(m["u"], m["v"])
        sxx, sxz, szz = symmetric_tensor(m)
        s1, s2, ang = cg.principal_stresses({"sigma_xx_N_m": sxx, "sigma_xz_N_m": sxz,
                                             "sigma_zx_N_m": sxz, "sigma_zz_N_m": szz})
        im0 = axes[0, c].pcolormesh(uu, vv, np.where(inside, szz, np.nan), vmin=0, vmax=vmax,
                                    cmap="viridis", shading="auto")
        axes[0, c].set_title(f"{g['label']} ({g['n']} seeds)\n$\\sigma_{{zz}}$ [N/m]",
                             fontsize=9)
        # sticks of the major axis, length by the deviator, on every 6th point
        axes[1, c].pcolormesh(uu, vv, np.where(inside, s1, np.nan), cmap="Greys", vmin=0,
                              vmax=2 * vmax, shading="auto")
        sub = (slice(4, None, 8), slice(4, None, 8))
        ok = inside[sub]
        a = np.radians(ang[sub])[ok]
        axes[1, c].quiver(uu[sub][ok], vv[sub][ok], np.cos(a), np.sin(a), headwidth=0,
                          headlength=0, headaxislength=0, pivot="middle", scale=22, width=0.005,
                          color="tab:red")
        axes[1, c].set_title("major principal axis", fontsize=9)
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(inside & (s1 > 0), s2 / s1, np.nan)
        im2 = axes[2, c].pcolormesh(uu, vv, ratio, vmin=0, vmax=1, cmap="magma",
                                    shading="auto")
        axes[2, c].set_title("principal stress ratio $\\sigma_2/\\sigma_1$", fontsize=9)
        for r in range(3):
            axes[r, c].set_aspect("equal")
            axes[r, c].set_ylim(0, 0.6)
            axes[r, c].set_xlim(-1.1, 1.1)
        axes[2, c].set_xlabel("$(x - x_{apex}) / L$")
    for r in range(3):
        axes[r, 0].set_ylabel("$z / L$")
    fig.colorbar(im0, ax=axes[0, :], shrink=0.8, label="$\\sigma_{zz}$ [N/m]")
    fig.colorbar(im2, ax=axes[2, :], shrink=0.8, label="$\\sigma_2/\\sigma_1$")
    fig.suptitle("Coarse-grained stress in the pile (Lucy kernel, ensemble mean)", fontsize=11)
    for ext in ("png", "pdf"):
        fig.savefig(f"{out_stem}_fields.{ext}", dpi=130)
    plt.close(fig)


def axis_band(g, k, n_boot=400, rng_seed=0):
    """The major-axis angle of the ensemble mean along row k and a 95 % percentile bootstrap
    band over the seeds."""
    rng = np.random.default_rng(rng_seed)
    comps = [np.array([symmetric_tensor(f)[i][k] for f in g["fields"]]) for i in range(3)]
    mean = major_axis_deg(*(c.mean(axis=0) for c in comps))
    boots = []
    for _ in range(n_boot):
        pick = rng.integers(0, len(g["fields"]), len(g["fields"]))
        b = major_axis_deg(*(c[pick].mean(axis=0) for c in comps))
        boots.append(mean + ((b - mean + 90) % 180 - 90))      # unwrap around the mean
    lo, hi = np.percentile(boots, [2.5, 97.5], axis=0)
    return mean, lo, hi


def axes_figure(groups, out_stem, per_row=None):
    """One row of panels (the heights) per per_row consecutive groups (default: all in one)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    per_row = per_row or len(groups)
    rows = [groups[k:k + per_row] for k in range(0, len(groups), per_row)]
    fig, axes = plt.subplots(len(rows), len(HEIGHTS_L),
                             figsize=(4.3 * len(HEIGHTS_L), 0.6 + 3.2 * len(rows)),
                             sharex=True, sharey=True, squeeze=False, constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for (r, row), (col, h) in ((a, b) for a in enumerate(rows) for b in enumerate(HEIGHTS_L)):
        ax = axes[r, col]
        for c, g in enumerate(row):
            m = g["mean"]
            k = int(np.argmin(np.abs(m["v"] - h)))
            inside = pile_mask(m)[k]
            mean, lo, hi = axis_band(g, k)
            u = m["u"]
            ax.plot(u[inside], mean[inside], color=colors[c], label=g["label"])
            ax.fill_between(u[inside], lo[inside], hi[inside], color=colors[c], alpha=0.2)
            phi = g["frames"]["angle_of_repose_deg"].mean()
            fpa = np.where(u < 0, 45 + phi / 2, 135 - phi / 2)
            ax.plot(u[inside & (u != 0)], fpa[inside & (u != 0)], color=colors[c], ls=":",
                    lw=1)
        ax.axhline(90, color="k", lw=0.6)
        ax.set_title(f"z = {h:g} L", fontsize=10)
        ax.set_xlim(-1, 1)
        ax.set_ylim(0, 180)
        if r == len(rows) - 1:
            ax.set_xlabel("$(x - x_{apex}) / L$")
        if col == 0:
            ax.set_ylabel("major axis against x [deg]\n(90: vertical)")
            ax.legend(fontsize=7, loc="lower right")
    fig.suptitle("Major principal stress direction (95 % bootstrap band over seeds); dotted: "
                 "fixed principal axes, 45 + phi/2 from the horizontal, leaning outward",
                 fontsize=9)
    for ext in ("png", "pdf"):
        fig.savefig(f"{out_stem}_axes.{ext}", dpi=130)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Ensemble stress fields and their arching numbers.")
    ap.add_argument("--group", action="append", required=True, help="'LABEL|RUN_DIR,RUN_DIR,...'")
    ap.add_argument("--width-d", type=float, default=3.0,
                    help="Lucy kernel width in mean particle diameters")
    ap.add_argument("--step-L", type=float, default=0.01, help="grid step in units of L")
    ap.add_argument("--axes-per-row", type=int, default=None,
                    help="groups per row of the axis-angle figure (default: all in one row)")
    ap.add_argument("--out-stem", required=True)
    ap.add_argument("--table-out", required=True)
    ap.add_argument("--contrast", action="append", default=[], help="'LABEL_A|LABEL_B'")
    ap.add_argument("--contrasts-out", help="CSV of the contrasts (with --contrast)")
    ap.add_argument("--seeds-out", help="CSV of the per-seed numbers")
    args = ap.parse_args(argv)
    try:
        specs = [parse_group(g) for g in args.group]
        if not (args.width_d > 0 and args.step_L > 0):
            raise ValueError("--width-d and --step-L must be positive")
        if args.contrast and not args.contrasts_out:
            raise ValueError("--contrast needs --contrasts-out")
        groups = [group_ensemble(label, dirs, args.width_d, args.step_L) for label, dirs in specs]
        contrasts = contrast_rows(groups, args.contrast)
    except (RunDirError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    Path(args.out_stem).parent.mkdir(parents=True, exist_ok=True)
    table = pd.DataFrame([summary_row(g) for g in groups])
    table.to_csv(args.table_out, index=False)
    if args.contrasts_out:
        contrasts.to_csv(args.contrasts_out, index=False)
    if args.seeds_out:
        pd.concat([g["seeds"].assign(group=g["label"], run_dir=g["dirs"]) for g in groups]
                  ).to_csv(args.seeds_out, index=False)
    fields_figure(groups, args.out_stem)
    axes_figure(groups, args.out_stem, args.axes_per_row)
    with pd.option_context("display.width", 200, "display.max_columns", 30):
        print(table.round(3).to_string(index=False))
        if args.contrast:
            print(contrasts.round(3).to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
