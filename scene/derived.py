"""Quantities derived from a scene: masses, contact times, damping ratios, timestep bounds.

Mass is always the sphere mass m = rho pi d^3 / 6 (the paper's stiffness and damping are 3D
units, N/m and kg/s).  The moment of inertia is I = kappa m r^2 with kappa = 2/5 (sphere) or
1/2 (disc).

Timestep bound.  Every engine here integrates with the velocity evaluated half a step behind the
force (LIGGGHTS' and YADE's leapfrog, and ours).  For x'' = -w^2 x - 2 zeta w x' that scheme is
stable when  w^2 dt^2 + 4 zeta w dt < 4,  i.e.

    dt < (2 / w) (sqrt(1 + zeta^2) - zeta),

which is 2/w for an undamped spring and tends to 2 m_eff / c for a strong dashpot.

With the normal dashpot implicit (numerics.dashpot: implicit, engine.kernels' implicit
damping sub-model: backward Euler on the kicked velocity, v' = (v - dt w^2 x) / (1 + 2 zeta w
dt)) the same analysis gives  w^2 dt^2 - 4 zeta w dt < 4,  i.e.

    dt < (2 / w) (sqrt(1 + zeta^2) + zeta),

2/w undamped and growing with the damping (the two bounds multiply to (2/w)^2).  The
tangential dashpot stays explicit.
"""
import math

INERTIA_FACTOR = {"sphere": 0.4, "disc": 0.5}
# Verlet skin when numerics.neighbor_skin_m is left out, in largest diameters (our engine's flat
# optimum is 0.1-0.3, engine/README.md); the same for ours and LIGGGHTS, so their speeds compare.
DEFAULT_SKIN_DIAMETERS = 0.2


def sphere_mass_kg(diameter_m, density_kg_m3):
    return density_kg_m3 * math.pi * diameter_m ** 3 / 6.0


def diameter_range_m(scene):
    d = scene["particles"]["diameter"]
    if d["distribution"] == "mono":
        return d["value_m"], d["value_m"]
    return d["min_m"], d["max_m"]


def neighbor_skin_of(skin_m, d_max_m):
    """The Verlet skin: numerics.neighbor_skin_m (skin_m) when set, else
    DEFAULT_SKIN_DIAMETERS largest diameters."""
    return skin_m if skin_m is not None else DEFAULT_SKIN_DIAMETERS * d_max_m


def neighbor_skin_m(scene):
    """The Verlet skin of a scene dict (a resolved scene has it: ResolvedScene.neighbor_skin_m)."""
    return neighbor_skin_of(scene["numerics"].get("neighbor_skin_m"), diameter_range_m(scene)[1])


def mean_diameter_m(scene):
    lo, hi = diameter_range_m(scene)
    return 0.5 * (lo + hi)


def damping_ratio(c_kg_s, k_N_m, m_eff_kg):
    return c_kg_s / (2.0 * math.sqrt(k_N_m * m_eff_kg))


def contact_time_s(k_N_m, m_eff_kg):
    """Undamped linear-spring contact duration pi sqrt(m_eff / k)."""
    return math.pi * math.sqrt(m_eff_kg / k_N_m)


def damped_contact_time_s(k_N_m, c_kg_s, m_eff_kg):
    """Duration of a linear spring-dashpot contact (unclipped), infinite when overdamped."""
    w0 = math.sqrt(k_N_m / m_eff_kg)
    zeta = damping_ratio(c_kg_s, k_N_m, m_eff_kg)
    if zeta >= 1.0:
        return math.inf
    return math.pi / (w0 * math.sqrt(1.0 - zeta ** 2))


def restitution_coefficient(k_N_m, c_kg_s, m_eff_kg):
    """Normal restitution of the unclipped linear spring-dashpot: exp(-zeta pi / sqrt(1-zeta^2))."""
    zeta = damping_ratio(c_kg_s, k_N_m, m_eff_kg)
    if zeta >= 1.0:
        return 0.0
    return math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta ** 2))


def damping_for_restitution_kg_s(e, k_N_m, m_eff_kg):
    """Dashpot coefficient giving restitution e for effective mass m_eff (inverse of the above)."""
    if not 0.0 < e <= 1.0:
        raise ValueError(f"restitution must be in (0, 1], got {e}")
    ln_e = math.log(e)
    zeta = -ln_e / math.sqrt(math.pi ** 2 + ln_e ** 2)
    return 2.0 * zeta * math.sqrt(k_N_m * m_eff_kg)


def leapfrog_dt_bound_s(k_N_m, c_kg_s, m_eff_kg):
    """Largest stable dt of a spring-dashpot under half-step-lagged velocity (module docstring)."""
    w = math.sqrt(k_N_m / m_eff_kg)
    zeta = damping_ratio(c_kg_s, k_N_m, m_eff_kg)
    return 2.0 / w * (math.sqrt(1.0 + zeta ** 2) - zeta)


def implicit_dashpot_dt_bound_s(k_N_m, c_kg_s, m_eff_kg):
    """Largest stable dt of a spring (explicit) with a backward-Euler dashpot (module
    docstring)."""
    w = math.sqrt(k_N_m / m_eff_kg)
    zeta = damping_ratio(c_kg_s, k_N_m, m_eff_kg)
    return 2.0 / w * (math.sqrt(1.0 + zeta ** 2) + zeta)


# normal dashpot schemes (scene numerics.dashpot): explicit (LIGGGHTS', force with the
# half-step velocity), or ours only: implicit (backward-Euler damping impulses over the step)
# and implicit_onset (the same over the part of the step's drift in which the surfaces
# overlap, contacts about to touch included; engine/README.md)
DASHPOTS = ("explicit", "implicit", "implicit_onset")
IMPLICIT_DASHPOTS = ("implicit", "implicit_onset")


def normal_dt_bound_s(k_N_m, c_kg_s, m_eff_kg, dashpot="explicit"):
    """dt bound of a normal spring-dashpot under the given dashpot scheme (the onset scheme
    is the implicit one on every contact that overlaps all step: the same bound)."""
    if dashpot in IMPLICIT_DASHPOTS:
        return implicit_dashpot_dt_bound_s(k_N_m, c_kg_s, m_eff_kg)
    return leapfrog_dt_bound_s(k_N_m, c_kg_s, m_eff_kg)


def dashpot_scheme(scene):
    """numerics.dashpot of a scene (its default: scene.schema)."""
    from scene.schema import setting
    return setting(scene, "numerics.dashpot")


def rolling_friction(law):
    """mu_r of a contact law dict (scene contact.particle_particle or .particle_wall): the
    field, or the schema's default (0, no rolling resistance)."""
    from scene.schema import CONTACT
    return float(law.get("rolling_friction", CONTACT["properties"]["rolling_friction"]["default"]))


def wall_tangential_rolling_mode(kt_N_m, ct_kg_s, m_kg, kappa):
    """(stiffness, damping, mass) of the stiffest mode of a particle on a wall held by the
    tangential spring kt on its contact point and the rolling spring kt r^2 on its rotation.

    In coordinates (x, y = r theta): M = m diag(1, kappa), K = kt [[1, 1], [1, 2]], the
    tangential dashpot C = ct [[1, 1], [1, 1]] (it acts on x + y).  The largest eigenvalue of
    M^-1 K is lambda = kt ((2 + kappa) + sqrt((2 + kappa)^2 - 4 kappa)) / (2 kappa m), with mode
    phi = (kt, lambda m - kt); the modal mass, stiffness and damping (phi^T M phi, lambda times
    it, phi^T C phi) give its bound (damping projected on the mode: exact without damping)."""
    lam = kt_N_m * ((2.0 + kappa) + math.sqrt((2.0 + kappa) ** 2 - 4.0 * kappa)) / (
        2.0 * kappa * m_kg)
    p1, p2 = kt_N_m, lam * m_kg - kt_N_m
    m_mode = m_kg * (p1 * p1 + kappa * p2 * p2)
    return lam * m_mode, ct_kg_s * (p1 + p2) ** 2, m_mode


def contact_mode_bounds_s(m_kg, kappa, pp=None, pw=None, dashpot="explicit",
                          contact_mass_kg=None, normal_mass_kg=None):
    """Timestep bound of every contact mode of a particle of mass m (I = kappa m r^2), for the
    laws present: pp (particle-particle) and pw (particle-wall) law dicts, None when absent.

    The one place where bounds are computed (scenes, engine.api, the verification suite).
    Returns {mode: bound_s}.  Normal modes use m_eff = m/2 (pair of such particles) and m (wall),
    under the normal dashpot scheme (normal_dt_bound_s).
    Tangential modes include the rotational compliance: a contact point of a particle moves as
    a mass m kappa / (1 + kappa) (halved for a pair).  With rolling friction (mu_r > 0) the
    rolling spring kt r_eff^2 adds: for a pair of equal particles, the relative rotation
    (w_i - w_j, decoupled from the tangential mode, which turns both the same way) with
    r_eff = r/2 and inertia I/2: k/m_eff = kt / (2 kappa m), undamped; on a wall it couples with
    the tangential spring (wall_tangential_rolling_mode), which replaces the tangential mode.

    A clump (scene.shapes.ClumpShape): contact_mass_kg, the smallest effective mass of the
    grain at a point of its surface in any direction (1 / (1/m + rho^2 / I), rho its farthest
    surface point), is the mass of the tangential modes, and normal_mass_kg (ClumpShape.
    normal_mass_kg: the arm of a normal is at most the farthest member centre, and p members
    on one wall press as p springs) that of the normal modes; kappa then makes kappa m r^2
    the clump's inertia with r its largest member's radius (the rolling spring's modes).
    """
    m_t = m_kg * kappa / (1.0 + kappa)
    m_n = m_kg
    if contact_mass_kg is not None:
        m_t, m_n = contact_mass_kg, normal_mass_kg
    bounds = {}
    if pp is not None:
        bounds["particle-particle normal"] = normal_dt_bound_s(pp["kn_N_m"], pp["cn_kg_s"],
                                                               m_n / 2.0, dashpot)
        if pp["kt_N_m"] > 0:
            bounds["particle-particle tangential"] = leapfrog_dt_bound_s(
                pp["kt_N_m"], pp["ct_kg_s"], m_t / 2.0)
            if rolling_friction(pp) > 0:
                bounds["particle-particle rolling"] = leapfrog_dt_bound_s(
                    pp["kt_N_m"], 0.0, 2.0 * kappa * m_kg)
    if pw is not None:
        bounds["particle-wall normal"] = normal_dt_bound_s(pw["kn_N_m"], pw["cn_kg_s"], m_n,
                                                           dashpot)
        if pw["kt_N_m"] > 0 and rolling_friction(pw) > 0:
            m_w = m_kg if contact_mass_kg is None else contact_mass_kg * (1.0 + kappa) / kappa
            bounds["particle-wall tangential and rolling"] = leapfrog_dt_bound_s(
                *wall_tangential_rolling_mode(pw["kt_N_m"], pw["ct_kg_s"], m_w, kappa))
        elif pw["kt_N_m"] > 0:
            bounds["particle-wall tangential"] = leapfrog_dt_bound_s(pw["kt_N_m"],
                                                                     pw["ct_kg_s"], m_t)
    return bounds


def lightest_particle_bounds_s(d_min_m, density_kg_m3, inertia, pp, pw, dashpot, clump=None):
    """Timestep bound of every contact mode for the lightest particle (the tightest case):
    contact_mode_bounds_s of the sphere mass of the smallest diameter d_min_m, moment of
    inertia `inertia` (sphere or disc); clump (a scene.shapes.ClumpShape): the union's mass
    and inertia of a grain of size d_min_m and its contact mass.  Returns {mode: bound_s}."""
    if clump is not None:
        return contact_mode_bounds_s(float(clump.mass_kg(d_min_m, density_kg_m3)),
                                     clump.rolling_kappa(), pp, pw, dashpot,
                                     float(clump.contact_mass_kg(d_min_m, density_kg_m3)),
                                     float(clump.normal_mass_kg(d_min_m, density_kg_m3)))
    return contact_mode_bounds_s(sphere_mass_kg(d_min_m, density_kg_m3), INERTIA_FACTOR[inertia],
                                 pp, pw, dashpot)


def stability_bounds_s(scene):
    """lightest_particle_bounds_s of a scene dict: for trial scenes that are not (yet) valid,
    e.g. the tools that pick dt from the bound (a resolved scene has ResolvedScene.
    stability_bounds_s)."""
    from scene.shapes import clump_shape
    p = scene["particles"]
    return lightest_particle_bounds_s(diameter_range_m(scene)[0], p["density_kg_m3"],
                                      p["inertia"], scene["contact"]["particle_particle"],
                                      scene["contact"]["particle_wall"], dashpot_scheme(scene),
                                      clump_shape(p.get("shape", {"kind": "disc"})))


# a dt given as a fraction of the bound is printed (run.json, decks) with this many significant
# digits; scene.resolved tolerates the rounding at its limits (DT_ROUNDING)
DT_SIGNIFICANT_DIGITS = 6


def dt_at_bound_fraction_s(scene, fraction):
    """dt = fraction x the scene's tightest stability bound (stability_bounds_s, under its own
    dashpot scheme), rounded to DT_SIGNIFICANT_DIGITS: the one definition of "dt at a fraction
    of the bound" (the speed-error study's settings, the workflow's engine_numerics)."""
    bound = min(stability_bounds_s(scene).values())
    return float(f"{fraction * bound:.{DT_SIGNIFICANT_DIGITS - 1}e}")
