"""The Pareto figure: wall time of a settled pile against error, one panel per quantity."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

from validation.speed_error.compare import LABELS, QUANTITIES  # noqa: E402

GROUP_COLORS = {"dt": "tab:blue", "stiffness": "tab:orange", "damping": "tab:red",
                "skin": "tab:purple", "end": "tab:green", "joint": "black",
                "implicit": "tab:cyan", "implicit_onset": "tab:brown"}
ENGINE_MARKERS = {"ours": "o", "liggghts": "s"}
# an error shown on a log axis never goes below this [%]
FLOOR_PCT = 1e-2


def pareto_front(x, y):
    """Indices of the points no other point beats in both x and y, by increasing x."""
    order = np.argsort(x)
    front, best = [], np.inf
    for k in order:
        if y[k] < best:
            front.append(k)
            best = y[k]
    return front


def panel(ax, table, quantity, ref_wall_s):
    t = table[(table["quantity"] == quantity) & (table["group"] != "reference")]
    # a log time axis: only positive wall times (a synthetic run records 0 s)
    t = t[np.isfinite(t["error"]) & (t["wall_time_s_mean"] > 0)]
    for _, r in t.iterrows():
        color = GROUP_COLORS.get(r["group"], "grey")
        below = bool(r["below_noise"])
        err = max(100 * r["error"], FLOOR_PCT)
        ax.plot(r["wall_time_s_mean"], err, ENGINE_MARKERS.get(r["engine"], "^"), ms=7,
                mec=color, mfc="white" if below else color, mew=1.5, zorder=3)
        ax.plot(r["wall_time_s_mean"], max(100 * r["noise_floor"], FLOOR_PCT), "_", ms=12,
                color="grey", mew=1.5, zorder=2)
        tag = r["setting"] + (" (L)" if r["engine"] == "liggghts" else "")
        ax.annotate(tag, (r["wall_time_s_mean"], err), fontsize=5.5, xytext=(4, 2),
                    textcoords="offset points")
    ours = t[t["engine"] == "ours"]
    if len(ours):
        x, y = ours["wall_time_s_mean"].to_numpy(), 100 * ours["error"].to_numpy()
        f = pareto_front(x, y)
        ax.step(x[f], np.maximum(y[f], FLOOR_PCT), where="post", color="0.6", lw=0.8, zorder=1)
    if ref_wall_s > 0:
        ax.axvline(ref_wall_s, color="0.4", ls=":", lw=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("wall time per settled pile [s]")
    ax.set_ylabel("error against reference [%]")
    ax.set_title(LABELS[quantity], fontsize=9)
    ax.grid(True, which="both", alpha=0.2)


def legend_panel(ax):
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], ls="", marker="o", mec=c, mfc=c, label=g)
               for g, c in GROUP_COLORS.items()]
    handles += [Line2D([], [], ls="", marker="o", mec="k", mfc="k", label="above noise (filled)"),
                Line2D([], [], ls="", marker="o", mec="k", mfc="white",
                       label="below noise (hollow)"),
                Line2D([], [], ls="", marker="_", color="grey", ms=12, mew=1.5,
                       label="noise floor (95 % CI of the difference)"),
                Line2D([], [], ls="", marker="o", color="k", label="ours"),
                Line2D([], [], ls="", marker="s", color="k", label="LIGGGHTS (L)"),
                Line2D([], [], ls=":", color="0.4", label="reference (ours)"),
                Line2D([], [], ls="-", color="0.6", label="Pareto front (ours)")]
    ax.legend(handles=handles, loc="center", fontsize=7, frameon=False)
    ax.axis("off")


def pareto_figure(table, ref_wall_s, out_stem, title):
    fig, axes = plt.subplots(3, 4, figsize=(17, 12))
    for ax, q in zip(axes.flat, QUANTITIES):
        panel(ax, table, q, ref_wall_s)
    legend_panel(axes.flat[len(QUANTITIES)])
    for ax in list(axes.flat)[len(QUANTITIES) + 1:]:
        ax.axis("off")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    paths = [f"{out_stem}.png", f"{out_stem}.pdf"]
    for p in paths:
        fig.savefig(p, dpi=150)
    plt.close(fig)
    return paths
