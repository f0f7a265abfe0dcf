"""What each case measures: its reference answers, the engines' readings, and the error.

reference(s)      {quantity: (value, source)} from validation.analytic (closed forms) or, where
                  the linear tangential spring has no closed form, validation.reference_ode
measured(s, traj) {quantity: value} read off a runner's trajectory (validation.measure)
error(...)        the error of a reading and how it is scaled (QUANTITIES)

Errors are relative to the reference where the quantity is bounded away from zero; the rebound
of oblique impacts (which crosses zero along the sweep) is scaled by the impact speed V (or V/R
for spin), the tangential restitution and the energy ratio are dimensionless and taken absolute,
the rebound angle in degrees.
"""
import math

from validation import analytic as A
from validation import clumps as CL
from validation import measure as M
from validation import reference_ode as ode
from validation.cases import COLUMN_AVERAGE_FRACTION, ROLLING_WINDOW_FRACTION

# quantity: (unit, error kind)
QUANTITIES = {
    "restitution": ("-", "relative"),
    "overlap_at_end_m": ("m", "relative"),
    "contact_time_s": ("s", "relative"),
    "vt_out_m_s": ("m/s", "abs / V"),
    "omega_out_rad_s": ("rad/s", "abs / (V/R)"),
    "tangential_restitution": ("-", "abs"),
    "rebound_angle_deg": ("deg", "abs [deg]"),
    "energy_ratio": ("-", "abs"),
    "rolling_speed_m_s": ("m/s", "relative"),
    "sliding_deceleration_m_s2": ("m/s^2", "relative"),
    "base_force_N": ("N", "relative"),
    "rolling_deceleration_m_s2": ("m/s^2", "relative"),
    "stopping_distance_m": ("m", "relative"),
    "incline_acceleration_m_s2": ("m/s^2", "relative"),
    "incline_displacement_m": ("m", "abs / R"),
    "rolling_period_s": ("s", "relative"),
    **CL.QUANTITIES,
}

OBLIQUE_QUANTITIES = ("vt_out_m_s", "omega_out_rad_s", "tangential_restitution",
                      "rebound_angle_deg")


# ---------------------------------------------------------------- references

def never_separates(s):
    """Unclipped overdamped: the contact never opens (validation.analytic)."""
    return not s.clip and s.params["damping_ratio"] > 1.0


def normal_reference(s):
    p = s.params
    if never_separates(s):
        t = s.n_steps * s.dt_s - p["touch_s"]
        return {"overlap_at_end_m": (A.overdamped_unclipped_overlap_m(
            p["kn_N_m"], p["cn_kg_s"], p["m_eff_kg"], p["impact_speed_m_s"], t),
            "closed form, unclipped overdamped: never separates")}
    src = ("closed form, clipped law (to F = 0)" if s.clip
           else "closed form, textbook (to d = 0)")
    return {"restitution": (A.normal_restitution(p["kn_N_m"], p["cn_kg_s"], p["m_eff_kg"],
                                                  s.clip), src),
            "contact_time_s": (A.normal_contact_time_s(p["kn_N_m"], p["cn_kg_s"], p["m_eff_kg"],
                                                       s.clip), src)}


def oblique_regime(s):
    """Which closed form applies to an oblique scenario, or None (ODE reference)."""
    p, law = s.params, s.params["law"]
    u0 = A.contact_point_slip_m_s(p["vt0_m_s"], p["omega0_rad_s"], p["radius_m"])
    ratio = abs(u0) / p["vn0_m_s"]
    elastic = law["cn_kg_s"] == 0.0 and law["ct_kg_s"] == 0.0
    if not elastic:
        return None
    matched = math.isclose(law["kt_N_m"],
                           A.matched_tangential_stiffness_N_m(law["kn_N_m"], p["kappa"]),
                           rel_tol=1e-12)
    if matched and ratio <= A.sticking_limit_slip_ratio(law["friction"], p["kappa"]):
        return "sticking"
    if ratio >= A.gross_sliding_limit_slip_ratio(law["friction"], law["kn_N_m"], law["kt_N_m"],
                                                 p["kappa"]):
        return "gross sliding"
    return None


def oblique_reference(s):
    p, law = s.params, s.params["law"]
    regime = oblique_regime(s)
    if regime == "sticking":
        out = A.wall_impact_sticking(p["vn0_m_s"], p["vt0_m_s"], p["omega0_rad_s"],
                                     p["radius_m"], p["kappa"])
        src = "closed form, sticking"
    elif regime == "gross sliding":
        out = A.wall_impact_gross_sliding(p["vn0_m_s"], p["vt0_m_s"], p["omega0_rad_s"],
                                          p["radius_m"], p["kappa"], law["friction"], 1.0)
        src = "closed form, gross sliding"
    else:
        out = ode.wall_impact(law["kn_N_m"], law["kt_N_m"], law["cn_kg_s"], law["ct_kg_s"],
                              law["friction"], p["mass_kg"], p["inertia_kg_m2"], p["radius_m"],
                              p["vn0_m_s"], p["vt0_m_s"], p["omega0_rad_s"], clip=s.clip)
        src = ("scipy ODE (partial slip: no closed form)" if law["cn_kg_s"] == 0.0
               else "scipy ODE (damped normal: no closed form)")
    vt, vn, w = out["vt_m_s"], out["vn_m_s"], out["omega_y_rad_s"]
    u0 = A.contact_point_slip_m_s(p["vt0_m_s"], p["omega0_rad_s"], p["radius_m"])
    u1 = A.contact_point_slip_m_s(vt, w, p["radius_m"])
    ref = {"vt_out_m_s": (vt, src), "omega_out_rad_s": (w, src),
           "tangential_restitution": (A.tangential_restitution(u0, u1), src),
           "rebound_angle_deg": (A.rebound_angle_deg(vn, vt), src)}
    if s.case == "6":
        ke = lambda a, b, c: A.kinetic_energy_J(p["mass_kg"], p["inertia_kg_m2"], a, b, c)
        ratio = ke(vt, vn, w) / ke(p["vt0_m_s"], p["vn0_m_s"], p["omega0_rad_s"])
        ref = {"energy_ratio": (ratio, src + "; passivity: <= 1"),
               "tangential_restitution": ref["tangential_restitution"]}
    return ref


def rolling_reference(s):
    p = s.params
    frac = {"sphere": "5/7", "disc": "2/3"}[s.inertia]
    return {"rolling_speed_m_s": (A.rolling_speed_m_s(p["v0_m_s"], 0.0, p["radius_m"],
                                                      p["kappa"]),
                                  f"closed form, {frac} v0"),
            "sliding_deceleration_m_s2": (A.sliding_deceleration_m_s2(
                p["law"]["friction"], p["gravity_m_s2"]), "closed form, mu g")}


def column_reference(s):
    p = s.params
    return {"base_force_N": (A.column_base_force_N(p["n"], p["mass_kg"], p["gravity_m_s2"]),
                             "closed form, n m g")}


def rolling_resistance_reference(s):
    p = s.params
    mu_r, g, kappa = p["rolling_friction"], p["gravity_m_s2"], p["kappa"]
    if p["test"] == "decel":
        return {"rolling_deceleration_m_s2": (A.rolling_resistance_deceleration_m_s2(
                    mu_r, g, kappa), "closed form, mu_r g / (1 + kappa)"),
                "stopping_distance_m": (A.rolling_stopping_distance_m(p["v0_m_s"], mu_r, g, kappa),
                                        "closed form, v0^2 (1 + kappa) / (2 mu_r g)")}
    if p["test"] == "incline":
        if math.tan(p["angle_rad"]) < mu_r:
            return {"incline_displacement_m": (0.0, "closed form, tan(theta) < mu_r: stays")}
        return {"incline_acceleration_m_s2": (A.incline_rolling_acceleration_m_s2(
            p["angle_rad"], mu_r, g, kappa), "closed form, g (sin - mu_r cos) / (1 + kappa)")}
    return {"rolling_period_s": (A.rolling_spring_period_s(p["law"]["kt_N_m"], p["mass_kg"],
                                                           kappa),
                                 "closed form, slow mode of kt and kt r^2")}


def reference(s):
    if s.kind in ("pair_normal", "wall_normal"):
        return normal_reference(s)
    if s.kind == "wall_oblique":
        return oblique_reference(s)
    if s.kind == "rolling":
        return rolling_reference(s)
    if s.kind == "column":
        return column_reference(s)
    if s.kind == "rolling_resistance":
        return rolling_resistance_reference(s)
    if s.kind == "clump":
        return CL.reference(s)
    raise ValueError(f"unknown scenario kind {s.kind!r}")


# ---------------------------------------------------------------- readings

def measured(s, traj):
    if s.kind == "clump":
        return CL.measured(s, traj, M)
    r = s.particles["radius_m"]
    if s.kind in ("pair_normal", "wall_normal"):
        if s.kind == "pair_normal":
            line = lambda k: M.pair_normal_overlap_and_speed(traj, r, k)
        else:
            line = lambda k: M.wall_normal_overlap_and_speed(traj, r, k, s.walls[0])
        if never_separates(s):
            return {"overlap_at_end_m": M.overlap_after_touch(traj, line)[1]}
        e, t = M.impact_restitution_and_duration(traj, line, s.params["kn_N_m"],
                                                 s.params["cn_kg_s"], s.clip)
        return {"restitution": e, "contact_time_s": t}
    if s.kind == "wall_oblique":
        p = s.params
        reb = M.wall_rebound(traj, p["radius_m"], p["inertia_kg_m2"], p["mass_kg"])
        keys = ("energy_ratio", "tangential_restitution") if s.case == "6" else OBLIQUE_QUANTITIES
        return {k: reb[k] for k in keys}
    if s.kind == "rolling":
        p = s.params
        m_t = A.tangential_mass_kg(p["mass_kg"], p["kappa"])
        period = 2.0 * math.pi / A.natural_frequency_rad_s(p["kt_N_m"], m_t)
        t_from = p["t_roll_s"] + (1.0 - ROLLING_WINDOW_FRACTION) * (s.t_end_s - p["t_roll_s"])
        return {"rolling_speed_m_s": M.rolling_speed_m_s(traj, t_from, period),
                "sliding_deceleration_m_s2": M.sliding_deceleration_m_s2(traj, p["t_roll_s"])}
    if s.kind == "column":
        return {"base_force_N": M.base_force_N(traj, COLUMN_AVERAGE_FRACTION)}
    if s.kind == "rolling_resistance":
        p, wall = s.params, s.walls[0]
        if p["test"] == "decel":
            return {"rolling_deceleration_m_s2": M.rolling_deceleration_m_s2(traj, wall,
                                                                             p["t_stop_s"]),
                    "stopping_distance_m": M.stopping_distance_m(traj, wall)}
        if p["test"] == "incline":
            if math.tan(p["angle_rad"]) < p["rolling_friction"]:
                return {"incline_displacement_m": M.largest_displacement_m(traj, wall)}
            return {"incline_acceleration_m_s2": M.incline_acceleration_m_s2(traj, wall,
                                                                             p["t_from_s"])}
        return {"rolling_period_s": M.oscillation_period_s(traj)}
    raise ValueError(f"unknown scenario kind {s.kind!r}")


# ---------------------------------------------------------------- errors

def impact_speed_m_s(s):
    """Speed V of the particle's centre before an oblique impact."""
    p = s.params
    return math.hypot(p["vn0_m_s"], p["vt0_m_s"])


def error(s, quantity, ref, meas):
    """(error, kind) of a reading against its reference (QUANTITIES)."""
    kind = QUANTITIES[quantity][1]
    if kind == "engines compared":          # no reference: agreement.csv compares engines
        return math.nan, kind
    if not (math.isfinite(meas) and math.isfinite(ref)):
        return math.inf, kind
    diff = abs(meas - ref)
    if kind == "relative":
        return diff / abs(ref), kind
    if kind == "abs / V":
        return diff / impact_speed_m_s(s), kind
    if kind == "abs / (V/R)":
        return diff * s.params["radius_m"] / impact_speed_m_s(s), kind
    if kind == "abs / R":
        return diff / s.params["radius_m"], kind
    return diff, kind
