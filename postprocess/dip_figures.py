"""Figures and the verdict table of the dip map, from the tables of postprocess.dip.

    python -m postprocess.dip_figures map --point 'LABEL|MU_R|dip.csv' [...] \
        [--left-out 'LABEL|MU_R|REASON' ...] --out-stem S --verdicts-out V.md \
        [--verdicts-table V.csv]
    python -m postprocess.dip_figures profiles --profile 'LABEL=dip_profile.csv' [...] --out-stem S
    python -m postprocess.dip_figures chains --point 'LABEL|dip_profile.csv|RUNS_DIR' [...] --out-stem S
    python -m postprocess.dip_figures map-table TABLE.csv --out-stem S

map-table: the map figure from a verdict table of the map (one row per point: series, mu_r,
seeds, D, ci_low, ci_high; docs/results/data/dip_map.csv), for a figure of a map whose run
directories are not at hand.

map: D against the rolling-resistance coefficient mu_r, one line per series (construction x
sizes), 95 % CI bars, the zero line (no dip) and the resolvable dip (0.05); S.csv holds the
points; V.md the verdict table (dip / no dip / not resolved at this power), with the points
left out and why.
profiles: each ensemble's mean profile over seeds, force per bin divided by the ensemble's
flank-window mean F (so every pile reads 1 on its shoulders), with the 95 % CI band of the
mean, against x / L; the index's windows shaded.
chains: the force chains of one pile per ensemble, side by side on one force scale; the pile is
the ensemble's representative seed (representative_seed: its own D = 1 - A_i / F_i closest to
the ensemble's D), chosen by rule so that the picture is not the most dramatic seed; RUNS_DIR
holds the ensemble's seed<N> run directories.
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy import stats  # noqa: E402

from postprocess.deck_flag import any_edited, deck_edited  # noqa: E402
from postprocess.dip import APEX_WINDOW_L, FLANK_WINDOW_L, markdown_of, window_means  # noqa: E402
from postprocess.dip_compare import parse_profile  # noqa: E402
from postprocess.figures import draw_force_chains, largest_contact_force_N, save_figure  # noqa: E402
from rundir.cli import one_line, read_table  # noqa: E402
from rundir.contract import read_run  # noqa: E402

RESOLVABLE_DIP = 0.05


def parse_point(text):
    label, mu, path = text.split("|", 2)
    return label, float(mu), path


def map_table(points):
    """One row per map point: series, mu_r and the dip.csv row."""
    rows = []
    for label, mu, path in points:
        row = read_table(path).iloc[0].to_dict()
        rows.append({"series": label, "mu_r": mu, **row})
    return pd.DataFrame(rows)


def points_of_verdict_table(table):
    """The map's points (series, mu_r, D, ci_low, ci_high, n_seeds) from a verdict table."""
    missing = [c for c in ("series", "mu_r", "seeds", "D", "ci_low", "ci_high") if c not in table]
    if missing:
        raise ValueError(f"the map table has no column {', '.join(missing)}")
    return table.rename(columns={"seeds": "n_seeds"})[
        ["series", "mu_r", "D", "ci_low", "ci_high", "n_seeds"]]


def dip_map_figure(table, out_stem, left_out=()):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    series = list(dict.fromkeys(table["series"]))
    span = max(float(table["mu_r"].max()), 0.3) if len(table) else 0.3
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, s in enumerate(series):
        t = table[table["series"] == s].sort_values("mu_r")
        dx = (i - (len(series) - 1) / 2) * 0.006 * span / 0.3   # side by side, not on top
        yerr = np.vstack([t["D"] - t["ci_low"], t["ci_high"] - t["D"]])
        n = "/".join(str(int(v)) for v in sorted(set(t["n_seeds"])))
        ax.errorbar(t["mu_r"] + dx, t["D"], yerr=yerr, fmt="-o", ms=4, capsize=3,
                    color=colors[i % len(colors)], label=f"{s} ({n} seeds)")
    ax.axhline(0.0, color="k", lw=0.9)
    ax.axhline(RESOLVABLE_DIP, color="0.5", lw=0.8, ls="--", label="a 5 % dip")
    ax.set_xlim(-0.02 * span / 0.3, span * 1.07)
    ax.set_xlabel("rolling-resistance coefficient mu_r [-]")
    ax.set_ylabel("dip index D = 1 - A / F [-]  (95 % CI)")
    title = "Stress dip under the apex against rolling resistance"
    if left_out:
        title += f"\n({len(left_out)} of {len(left_out) + len(table)} points not run: see the verdict table)"
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, out_stem, any_edited(table))


def fmt(v, digits=3):
    return f"{v:+.{digits}f}"


def verdict_display(table, left_out=()):
    """The map's verdict table as it is read: one row per point, intervals and seed records
    written out, the points left out and why; D, ci_low and ci_high kept as numbers (the
    map-table figure reads them)."""
    rows = []
    for r in table.sort_values(["series", "mu_r"]).itertuples():
        # dip.csv written before the clog-rate columns: every seed tried finished
        failed = (f"{int(r.n_failed)} of {int(r.n_seeds_tried)}"
                  + (f" ({r.failed_reasons})" if int(r.n_failed) else "")
                  if pd.notna(getattr(r, "n_failed", np.nan)) else "n/a")
        rows.append({
            "series": r.series, "mu_r": f"{r.mu_r:g}", "seeds": int(r.n_seeds),
            "D [95 % CI]": f"{fmt(r.D)} [{fmt(r.ci_low)}, {fmt(r.ci_high)}]",
            "verdict": r.verdict,
            "single runs with a paper-like dip":
                f"{int(r.single_run_dips)} of {int(r.n_seeds)} ({100 * r.single_run_dip_ci_low:.0f}"
                f"-{100 * r.single_run_dip_ci_high:.0f} %)",
            "height [mm]": f"{1e3 * r.height_m_mean:.1f} +- {1e3 * r.height_m_ci95:.1f}",
            "angle [deg]": f"{r.angle_of_repose_deg_mean:.1f} +- {r.angle_of_repose_deg_ci95:.1f}",
            "in pile": f"{r.n_pile_mean:.0f}", "seeds failed of tried": failed,
            "D": r.D, "ci_low": r.ci_low, "ci_high": r.ci_high})
    for label, mu, reason in left_out:
        rows.append({"series": label, "mu_r": f"{mu:g}", "seeds": 0, "D [95 % CI]": "not run",
                     "verdict": reason})
    return pd.DataFrame(rows, columns=VERDICT_COLUMNS + ["D", "ci_low", "ci_high"])


# the verdict table's columns as read (verdict_display; the raw D and its CI follow them)
VERDICT_COLUMNS = ["series", "mu_r", "seeds", "D [95 % CI]", "verdict",
                   "single runs with a paper-like dip", "height [mm]", "angle [deg]", "in pile",
                   "seeds failed of tried"]


def verdict_markdown(table, left_out=()):
    return markdown_of(verdict_display(table, left_out)[VERDICT_COLUMNS])


def mean_scaled_profile(table, confidence=0.95):
    """x_over_L, mean of force / F over seeds and its CI half width (F: the ensemble's flank
    window mean), over the bins every seed has."""
    w = window_means(table)
    F = w["flank_N"].mean()
    wide = table.pivot_table(index="seed", columns="x_over_L", values="force_N",
                             aggfunc="sum").dropna(axis=1) / F
    n = len(wide)
    half = stats.t.ppf(0.5 + confidence / 2, n - 1) * wide.std(axis=0, ddof=1) / np.sqrt(n)
    return np.asarray(wide.columns, float), wide.mean(axis=0).to_numpy(), half.to_numpy(), n


def dip_profiles_figure(groups, out_stem):
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for lo, hi in ((-APEX_WINDOW_L[1], APEX_WINDOW_L[1]), (-FLANK_WINDOW_L[1], -FLANK_WINDOW_L[0]),
                   (FLANK_WINDOW_L[0], FLANK_WINDOW_L[1])):
        ax.axvspan(lo, hi, color="0.92", lw=0, zorder=0)
    top = 0.0
    for i, (label, table) in enumerate(groups.items()):
        x, m, half, n = mean_scaled_profile(table)
        c = colors[i % len(colors)]
        ax.plot(x, m, "-o", ms=2.5, lw=1.2, color=c, label=f"{label} ({n} seeds)")
        ax.fill_between(x, m - half, m + half, color=c, alpha=0.2, lw=0)
        top = max(top, float(np.max(m + half)))
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
    ax.set_xlabel("distance from the apex x / L  (L: the pile's half base width)")
    ax.set_ylabel("base normal force per 0.05 L bin / F [-]")
    ax.set_title("Mean base normal-force profiles with 95 % bands (grey: the index's windows)",
                 fontsize=10)
    ax.set_ylim(0, top * (1 + 0.07 * len(groups)))
    ax.set_xlim(-1.05, 1.05)
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, out_stem, any_edited(list(groups.values())))


def seed_dips(table, windows=None):
    """Per seed: D_i = 1 - A_i / F_i (its own apex and flank window means), as a Series by seed
    (windows: window_means(table), when already at hand)."""
    w = window_means(table) if windows is None else windows
    return pd.Series((1.0 - w["apex_N"] / w["flank_N"]).to_numpy(), index=w["seed"].to_numpy())


def representative_seed(table):
    """(seed, its D_i, the ensemble's D): the seed whose own D_i is closest to the ensemble's
    D = 1 - mean A / mean F (ties: the smaller seed)."""
    w = window_means(table)
    d_ens = float(1.0 - w["apex_N"].mean() / w["flank_N"].mean())
    d = seed_dips(table, w)
    seed = min(d.index, key=lambda s: (abs(d[s] - d_ens), s))
    return int(seed), float(d[seed]), d_ens


def dip_chains_figure(points, out_stem):
    """points: [(label, tidy table, runs dir)] -> one force-chain panel per point, stacked."""
    chosen = []
    for label, table, runs in points:
        seed, d_seed, d_ens = representative_seed(table)
        chosen.append((label, read_run(f"{runs}/seed{seed}"), seed, d_seed, d_ens))
    fmax = max(largest_contact_force_N(run) for _, run, *_ in chosen)
    fig, axes = plt.subplots(len(chosen), 1, figsize=(9, 0.6 + 2.5 * len(chosen)), squeeze=False)
    for ax, (label, run, seed, d_seed, d_ens) in zip(axes[:, 0], chosen):
        draw_force_chains(ax, run, fmax)
        ax.set_title(f"{label}: seed {seed}, its D = {d_seed:+.2f} (ensemble D = {d_ens:+.3f})",
                     fontsize=10)
    # one length scale: every panel spans the widest and tallest pile
    x0 = min(ax.get_xlim()[0] for ax in axes[:, 0])
    x1 = max(ax.get_xlim()[1] for ax in axes[:, 0])
    z0 = min(ax.get_ylim()[0] for ax in axes[:, 0])
    z1 = max(ax.get_ylim()[1] for ax in axes[:, 0])
    for ax in axes[:, 0]:
        ax.set_xlim(x0, x1)
        ax.set_ylim(z0, z1)
    fig.suptitle(f"Force chains of the final piles: line width proportional to the contact "
                 f"normal force (widest {fmax * 1e3:.3g} mN, one scale)", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out_stem, any(deck_edited(run['info']) for _, run, *_ in chosen))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    sm = sub.add_parser("map")
    sm.add_argument("--point", action="append", default=[], metavar="LABEL|MU_R|CSV")
    sm.add_argument("--left-out", action="append", default=[], metavar="LABEL|MU_R|REASON")
    sm.add_argument("--out-stem", required=True)
    sm.add_argument("--verdicts-out", required=True)
    sm.add_argument("--verdicts-table", help="the verdict table as read, as CSV (the docs' table)")
    sp = sub.add_parser("profiles")
    sp.add_argument("--profile", action="append", required=True, metavar="LABEL=CSV")
    sp.add_argument("--out-stem", required=True)
    st = sub.add_parser("map-table")
    st.add_argument("table")
    st.add_argument("--out-stem", required=True)
    sc = sub.add_parser("chains")
    sc.add_argument("--point", action="append", required=True, metavar="LABEL|CSV|RUNS_DIR")
    sc.add_argument("--out-stem", required=True)
    a = ap.parse_args(argv)
    try:
        if a.cmd == "map":
            if not a.point:
                raise ValueError("the dip map has no point to draw (every variant left out?)")
            table = map_table([parse_point(p) for p in a.point])
            left = [parse_point(p) for p in a.left_out]
            dip_map_figure(table, a.out_stem, left)
            table.to_csv(f"{a.out_stem}.csv", index=False)
            shown = verdict_display(table, left)
            md = markdown_of(shown[VERDICT_COLUMNS])
            with open(a.verdicts_out, "w") as fh:
                fh.write(md)
            if a.verdicts_table:
                shown.to_csv(a.verdicts_table, index=False)
            print(md)
        elif a.cmd == "map-table":
            dip_map_figure(points_of_verdict_table(pd.read_csv(a.table)), a.out_stem)
        elif a.cmd == "chains":
            points = []
            for item in a.point:
                label, path, runs = item.rsplit("|", 2)
                points.append((label, read_table(path), runs))
            dip_chains_figure(points, a.out_stem)
        else:
            groups = {}
            for item in a.profile:
                label, path = parse_profile(item)       # labels may hold "mu_r = 0"
                groups[label] = read_table(path)
            dip_profiles_figure(groups, a.out_stem)
    except (OSError, ValueError, KeyError) as exc:
        print(f"error: {one_line(exc)}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    from rundir.cli import run_main
    sys.exit(run_main(main))
