"""The verification figure: every case's readings on its reference, and the convergence panel.

suite_figure(df, conv, trajectories, scenarios, stem) writes stem.png and stem.pdf.  Lines are
references (closed form solid, scipy ODE dashed), markers the engines' readings: large open
circles ours, medium crosses LIGGGHTS, small dots YADE, so that agreeing engines stay visible.
"""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from validation import analytic as A  # noqa: E402
from validation import cases as C  # noqa: E402
from validation import reference_ode as ode  # noqa: E402
from validation.observables import oblique_regime  # noqa: E402

STYLE = {
    "ours": dict(marker="o", ms=8, mfc="none", mec="C0", color="C0", mew=1.3, ls="none"),
    "liggghts": dict(marker="x", ms=6, color="C1", mew=1.3, ls="none"),
    "yade": dict(marker=".", ms=5, color="C2", ls="none"),
}
LABEL = {"ours": "ours", "liggghts": "LIGGGHTS", "yade": "YADE"}


def _rows(df, **sel):
    g = df[df.status == "ok"]
    for k, v in sel.items():
        g = g[g[k] == v]
    return g


def _engines(df):
    return [e for e in STYLE if e in set(df.engine)]


def panel_restitution(ax, df, by_name):
    z = np.logspace(-2.5, 1.7, 300)
    ax.semilogx(z, [A.clipped_restitution_of_damping_ratio(x) for x in z], "k-", lw=1,
                label="clipped law (to F = 0)")
    zu = z[z < 1]
    ax.semilogx(zu, np.exp(-zu * np.pi / np.sqrt(1 - zu ** 2)), "k:", lw=1,
                label="unclipped (textbook)")
    for e in _engines(df):
        g = _rows(df, engine=e, quantity="restitution")
        g = g[g.case.isin(["1", "2"])]
        zeta = [by_name[s].params["damping_ratio"] for s in g.scenario]
        ax.semilogx(zeta, g.measured, label=LABEL[e], **STYLE[e])
    ax.set_xlabel("damping ratio zeta = cn / (2 sqrt(kn m_eff)) [-]")
    ax.set_ylabel("normal restitution e [-]")
    ax.set_title("(a) cases 1-2: normal restitution")
    ax.legend(fontsize=7)


def panel_duration(ax, df, by_name):
    z = np.logspace(-2.5, 1.7, 300)
    ax.semilogx(z, [2 * A._acos_ratio(x) / math.pi for x in z], "k-", lw=1,
                label="clipped law (to F = 0)")
    zu = z[z < 0.99]
    ax.semilogx(zu, 1 / np.sqrt(1 - zu ** 2), "k:", lw=1, label="unclipped (textbook)")
    for e in _engines(df):
        g = _rows(df, engine=e, quantity="contact_time_s")
        g = g[g.case.isin(["1", "2"])]
        zeta = [by_name[s].params["damping_ratio"] for s in g.scenario]
        tc = [by_name[s].tc_s for s in g.scenario]
        ax.semilogx(zeta, np.asarray(g.measured) / np.asarray(tc), label=LABEL[e], **STYLE[e])
    ax.set_ylim(0, 2)
    ax.set_xlabel("damping ratio zeta [-]")
    ax.set_ylabel("contact time / undamped t_c [-]")
    ax.set_title("(b) cases 1-2: contact duration")


def oblique_reference_curve(mat, variant, angles_deg):
    out = {"beta": [], "spin": [], "src": []}
    for a in angles_deg:
        s = C.oblique_impact(mat, variant, float(a))
        p, law = s.params, s.params["law"]
        regime = oblique_regime(s)
        if regime == "sticking":
            r = A.wall_impact_sticking(p["vn0_m_s"], p["vt0_m_s"], 0.0, p["radius_m"], p["kappa"])
        elif regime == "gross sliding":
            r = A.wall_impact_gross_sliding(p["vn0_m_s"], p["vt0_m_s"], 0.0, p["radius_m"],
                                            p["kappa"], law["friction"], 1.0)
        else:
            r = ode.wall_impact(law["kn_N_m"], law["kt_N_m"], law["cn_kg_s"], law["ct_kg_s"],
                                law["friction"], p["mass_kg"], p["inertia_kg_m2"],
                                p["radius_m"], p["vn0_m_s"], p["vt0_m_s"], 0.0)
        u0 = p["vt0_m_s"]
        u1 = r["vt_m_s"] - p["radius_m"] * r["omega_y_rad_s"]
        out["beta"].append(-u1 / u0)
        out["spin"].append(r["omega_y_rad_s"] * p["radius_m"] / C.IMPACT_SPEED_M_S)
        out["src"].append(regime or "ode")
    return {k: np.asarray(v) for k, v in out.items()}


def _plot_piecewise(ax, x, y, src, color, label):
    """Closed-form stretches solid, ODE stretches dashed."""
    first = True
    for kind, ls in (("sticking", "-"), ("gross sliding", "-"), ("ode", "--")):
        yy = np.where(src == kind, y, np.nan)
        if np.isfinite(yy).any():
            ax.plot(x, yy, ls, color=color, lw=1, label=label if first else None)
            first = False


def panel_oblique(ax, df, mat, quantity, title, ylabel):
    angles = np.linspace(1, 89, 89)
    for variant, color in (("matched", "k"), ("pile ratio", "0.5")):
        ref = oblique_reference_curve(mat, variant, angles)
        y = ref["beta"] if quantity == "tangential_restitution" else ref["spin"]
        _plot_piecewise(ax, angles, y, ref["src"], color, f"{variant} kt")
    for e in _engines(df):
        g = _rows(df, engine=e, quantity=quantity, case="3")
        y = g.measured if quantity == "tangential_restitution" else \
            g.measured * mat.radius_m / C.IMPACT_SPEED_M_S
        ax.plot(g.sweep_value, y, label=LABEL[e], **STYLE[e])
    ax.set_xlabel("incidence angle from the normal [deg]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=7)


def panel_spin(ax, df, mat):
    ratios = np.linspace(0.05, 9, 120)
    spin, vt = [], []
    for r in ratios:
        s = C.spinning_impact(mat, float(r))
        p = s.params
        regime = oblique_regime(s)
        f = A.wall_impact_sticking(p["vn0_m_s"], 0.0, p["omega0_rad_s"], p["radius_m"],
                                   p["kappa"]) if regime == "sticking" else \
            A.wall_impact_gross_sliding(p["vn0_m_s"], 0.0, p["omega0_rad_s"], p["radius_m"],
                                        p["kappa"], p["law"]["friction"], 1.0)
        spin.append(f["omega_y_rad_s"] * p["radius_m"] / p["vn0_m_s"])
        vt.append(f["vt_m_s"] / p["vn0_m_s"])
    ax.plot(ratios, spin, "k-", lw=1, label="R omega_out / v_n0 (closed form)")
    ax.plot(ratios, vt, "k--", lw=1, label="v_t,out / v_n0 (closed form)")
    for e in _engines(df):
        g = _rows(df, engine=e, case="4")
        w = g[g.quantity == "omega_out_rad_s"]
        v = g[g.quantity == "vt_out_m_s"]
        ax.plot(w.sweep_value, w.measured * mat.radius_m / C.IMPACT_SPEED_M_S, label=LABEL[e],
                **STYLE[e])
        ax.plot(v.sweep_value, v.measured / C.IMPACT_SPEED_M_S, **STYLE[e])
    ax.set_xlabel("initial backspin R |omega_0| / v_n0 [-]")
    ax.set_ylabel("rebound, scaled by v_n0 [-]")
    ax.set_title("(e) case 4: spinning particle onto the base")
    ax.legend(fontsize=7)


def panel_rolling(ax, trajectories, by_name):
    for name, s in by_name.items():
        if s.kind != "rolling":
            continue
        p = s.params
        t = np.linspace(0, s.t_end_s, 400)
        v_roll = A.rolling_speed_m_s(p["v0_m_s"], 0.0, p["radius_m"], p["kappa"])
        v = np.maximum(p["v0_m_s"] - A.sliding_deceleration_m_s2(p["law"]["friction"],
                                                                 p["gravity_m_s2"]) * t, v_roll)
        ax.plot(t / p["t_roll_s"], v / p["v0_m_s"], "k-", lw=1)
        ax.annotate(f"{s.inertia}: {v_roll / p['v0_m_s']:.4f}", (2.0, v_roll / p["v0_m_s"]),
                    textcoords="offset points", xytext=(0, 4), fontsize=7)
        for e in STYLE:
            tr = trajectories.get(e, {}).get(name)
            if tr is None:
                continue
            k = max(1, len(tr["t_s"]) // 40)
            first = s.inertia == "sphere" and "moderate" in s.variant
            ax.plot(tr["t_s"][::k] / p["t_roll_s"], tr["vx_m_s"][::k, 0] / p["v0_m_s"],
                    label=LABEL[e] if first else None, **STYLE[e])
    ax.set_xlabel("time / analytic time to rolling [-]")
    ax.set_ylabel("v_x / v_0 [-]")
    ax.set_title("(f) case 5: sliding to rolling (both laws)")
    ax.legend(fontsize=7)


def panel_energy(ax, df, mat):
    angles = np.linspace(55, 89.8, 60)
    ratios = []
    for a in angles:
        s = C.grazing_impact(mat, float(a))
        p, law = s.params, s.params["law"]
        r = ode.wall_impact(law["kn_N_m"], law["kt_N_m"], law["cn_kg_s"], law["ct_kg_s"],
                            law["friction"], p["mass_kg"], p["inertia_kg_m2"], p["radius_m"],
                            p["vn0_m_s"], p["vt0_m_s"], 0.0)
        ke1 = A.kinetic_energy_J(p["mass_kg"], p["inertia_kg_m2"], r["vt_m_s"], r["vn_m_s"],
                                 r["omega_y_rad_s"])
        ke0 = A.kinetic_energy_J(p["mass_kg"], p["inertia_kg_m2"], p["vt0_m_s"], p["vn0_m_s"], 0)
        ratios.append(ke1 / ke0)
    ax.plot(angles, ratios, "k--", lw=1, label="scipy ODE")
    ax.axhline(1.0, color="r", lw=0.8, label="no energy gain")
    texts = []
    for e in _engines(df):
        g = _rows(df, engine=e, quantity="energy_ratio")
        ax.plot(g.sweep_value, g.measured, label=LABEL[e], **STYLE[e])
        col = _rows(df, engine=e, quantity="base_force_N", case="6")
        if len(col):
            texts.append(f"{LABEL[e]}: " + ", ".join(
                f"{r.measured / r.reference:.7f} ({r.variant.split(', ')[-1]})"
                for r in col.itertuples()))
    ax.text(0.03, 0.04, "settled column: base force / weight\n" + "\n".join(texts),
            transform=ax.transAxes, fontsize=7, va="bottom")
    ax.set_xlabel("incidence angle from the normal [deg]")
    ax.set_ylabel("kinetic energy after / before [-]")
    ax.set_title("(g) case 6: grazing impacts (moderate law, e = 0.5)")
    ax.legend(fontsize=7, loc="upper left")


def panel_convergence(ax, conv):
    shown = [("wall_normal", "restitution", "-"), ("wall_normal", "contact_time_s", "--"),
             ("wall_oblique", "tangential_restitution", ":")]
    for kind, q, ls in shown:
        for e in STYLE:
            g = conv[(conv.engine == e) & (conv.kind == kind) & (conv.quantity == q)]
            if not len(g):
                continue
            g = g.sort_values("dt_over_tc")
            st = dict(STYLE[e])
            st.pop("ls")
            ax.loglog(g.dt_over_tc, g.error, ls=ls, lw=0.8,
                      label=f"{LABEL[e]} {q} (order {g.observed_order.iloc[0]:.2f})", **st)
    x = np.array([1 / 400, 1 / 10])
    ax.loglog(x, 0.5 * x, "k-", lw=0.6)
    ax.text(x[1], 0.5 * x[1], " slope 1", fontsize=7, va="center")
    ax.set_xlabel("dt / t_c [-]")
    ax.set_ylabel("error [-] (relative; tangential restitution absolute)")
    ax.set_title("(h) case 7: convergence in dt")
    ax.legend(fontsize=5.5, loc="lower right")


def panel_times(ax, df):
    t = df.drop_duplicates(["scenario", "engine"]).groupby(["case", "engine"]).wall_time_s.sum()
    cases = sorted(set(df.case))
    engines = _engines(df)
    width = 0.8 / max(1, len(engines))
    for k, e in enumerate(engines):
        vals = [t.get((c, e), np.nan) for c in cases]
        ax.bar(np.arange(len(cases)) + k * width, vals, width, label=LABEL[e],
               color=STYLE[e]["color"])
    ax.set_yscale("log")
    ax.set_xticks(np.arange(len(cases)) + 0.4 - width / 2)
    ax.set_xticklabels([f"case {c}" for c in cases], fontsize=7)
    ax.set_ylabel("wall time, all runs of the case [s]")
    ax.set_title("(i) wall time (LIGGGHTS: process start included)")
    ax.legend(fontsize=7)


def suite_figure(df, conv, trajectories, scenarios, stem):
    by_name = {s.name: s for s in scenarios}
    mat = C.base_material()
    fig, axes = plt.subplots(3, 3, figsize=(16, 14))
    ax = axes.ravel()
    cases = set(df.case)
    if cases & {"1", "2"}:
        panel_restitution(ax[0], df, by_name)
        panel_duration(ax[1], df, by_name)
    if "3" in cases:
        panel_oblique(ax[2], df, mat, "tangential_restitution",
                      "(c) case 3: tangential restitution", "-u_out / u_in of the contact point [-]")
        panel_oblique(ax[3], df, mat, "omega_out_rad_s", "(d) case 3: rebound spin",
                      "R omega_out / V [-]")
    if "4" in cases:
        panel_spin(ax[4], df, mat)
    if "5" in cases:
        panel_rolling(ax[5], trajectories, by_name)
    if "6" in cases:
        panel_energy(ax[6], df, mat)
    if len(conv):
        panel_convergence(ax[7], conv)
    panel_times(ax[8], df)
    for a in ax:
        if not a.has_data():
            a.set_axis_off()
    fig.suptitle("stressdip verification: engines against closed forms (lines: solid closed "
                 "form, dashed scipy ODE; markers: engines)", fontsize=11)
    fig.tight_layout()
    fig.savefig(f"{stem}.png", dpi=130)
    fig.savefig(f"{stem}.pdf")
    plt.close(fig)
