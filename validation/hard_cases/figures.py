"""Figures of the hard cases."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def save(fig, out_stem):
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(f"{out_stem}.{ext}", dpi=150)
    plt.close(fig)


def quiescent_figure(series, out_stem):
    """Kinetic energy and total energy change of settled piles left alone."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    for s in series:
        lab = f"{s['label']} ({s['engine']})"
        a.semilogy(s["t_s"][1:], np.maximum(s["kinetic_J"][1:], 1e-30), label=lab)
        b.plot(s["t_s"], s["total_J"] - s["total_J"][0], label=lab)
    a.set_xlabel("time since restart [s]")
    a.set_ylabel("kinetic energy [J]")
    a.set_title("kinetic energy (must fall, not creep up)", fontsize=9)
    b.set_xlabel("time since restart [s]")
    b.set_ylabel("E(t) - E(0) [J]  (kinetic + m g z + normal springs)")
    b.set_title("total energy change (must not rise)", fontsize=9)
    for ax in (a, b):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    save(fig, out_stem)


def overdamped_figure(series, out_stem):
    """Overlap of a particle driven into the base under the paper's wall law, per dt."""
    fig, ax = plt.subplots(figsize=(6, 4))
    for s in series:
        style = "-" if s["engine"] == "ours" else "--"
        ax.plot(1e3 * s["t_s"], 1e9 * s["overlap_m"], style,
                label=f"{s['engine']}, dt = {s['dt_over_bound']:g} bound")
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("overlap [nm]")
    ax.set_title("particle let go on the base: paper wall law (zeta = 34, unclipped)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6)
    save(fig, out_stem)
