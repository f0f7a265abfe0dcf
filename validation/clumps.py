"""Case 9 of the verification suite: rigid clumps (scene particles.shape, engine/clumps.py).

Grains of the suite's material (validation.cases.base_material: d = 1.4 mm, rho = 2500 kg/m^3,
the smoke preset's springs) made of member discs; the mass and inertia are the union's
(scene.shapes), checked here against closed forms:

  mass     a dimer at rest on the base presses with m g, m = rho V(union): V = 2 V_sphere -
           lens (closed form, analytic.collinear_union_moments for any members on one line)
  inertia  a dimer lying on the base, frictionless, rocks at T = 2 pi sqrt(I / (2 kn a^2))
           (two normal springs at +-a from its centre of mass; I the union's closed form)
  free     a spinning, translating dimer in free fall: energy m g z + kinetic and the
           angular momentum about its centre of mass I omega stay what they were (exact for
           the scheme: reported as the largest relative change); two trimers colliding with an
           elastic, frictionless law: kinetic energy and total angular momentum after the
           collision equal those before (energy to O(dt^2), momentum to round-off)
  incline  a dimer lying on an incline: at rest below the friction angle (tan theta = mu / 2),
           sliding at g (sin theta - mu cos theta) above it (tan theta = 2 mu), mu = 0.3 (below
           0.5 the normal forces of the two members stay positive while it slides: no tipping)
  tipping  a tall clump (two columns of four discs) standing on an incline with mu = 1 (no
           sliding) stays upright below tan theta = b / h (b the half-width between its
           contact points, h its centre of mass above them) and tips over above it: read at
           0.8 and 1.2 of that threshold
  drop     a tilted dimer dropped onto the base comes to rest lying flat (orientation 0 mod
           pi) on its weight; its velocity and spin in the free flight after the first impact
           have no closed form: engines compared (agreement.csv).  It starts with the speed
           of a fall from DROP_HEIGHT_DIAMETERS, APPROACH_STEPS steps of flight above the
           base (as cases 1-2 do): YADE takes an initial velocity as the half step's, and a
           long fall under gravity would start the engines' first impacts at other phases of
           a step (a clipped dashpot's restitution depends on it)

Scenario.kind is "clump"; params hold the layout (members x, z, diameter about the centre of
mass [m]), orientations, inertias and the test; runners that run clumps (validation.runners:
ours' engine.api.run_clumps) read them, the others refuse the kind in one line.
"""
import math

import numpy as np

from scene.derived import contact_mode_bounds_s, contact_time_s
from scene.shapes import contact_masses
from validation import analytic as A

CASE = "9"
TITLE = "rigid clumps"
LAYOUT_DIMER = ((-0.25, 0.0, 1.0), (0.25, 0.0, 1.0))
LAYOUT_TRIMER = tuple((0.5 / math.sqrt(3.0) * math.cos(math.radians(90 + 120 * k)),
                       0.5 / math.sqrt(3.0) * math.sin(math.radians(90 + 120 * k)), 1.0)
                      for k in range(3))
# two columns of four discs: half-width b = 0.25 d between the bottom contacts, centre of mass
# 0.75 d above the bottom centres, 1.25 d above the contact points: tan theta_c = 0.2
LAYOUT_TOWER = tuple((x, z - 0.75, 1.0) for z in (0.0, 0.5, 1.0, 1.5) for x in (-0.25, 0.25))
INCLINE_FRICTION = 0.3
INCLINE_TAN_OVER_MU = (0.5, 2.0)          # stays, slides
TIPPING_FRICTION = 1.0
TIPPING_TAN_OVER_CRITICAL = (0.8, 1.2)    # stays, tips
TIPPED_ROTATION_RAD = 0.5                 # "tipped": turned by more than this
# dt as a fraction of the clumps' own stability bound (scene.derived.contact_mode_bounds_s)
DT_BOUND_FRACTION = 0.2
FREE_SPIN_RAD_S = 40.0
COLLISION_SPEED_M_S = 0.02
REST_TIME_S = 0.03
ROCKING_PERIODS = 6
# rocking amplitude at the members: this fraction of the weight overlap (the contacts stay
# closed, the springs linear)
ROCKING_AMPLITUDE_OF_OVERLAP = 0.2
# the collision's dt, of the clumps' bound (its energy error is second order in dt)
COLLISION_DT_BOUND_FRACTION = 0.015
INCLINE_TIME_S = 0.02
INCLINE_FIT_FROM_S = 0.004
TIPPING_TIME_S = 0.1
DROP_HEIGHT_DIAMETERS = 1.0
DROP_TILT_RAD = 0.4
DROP_TIME_S = 0.6
DROP_READ_AFTER_S = 1.0e-3            # after the first touch: in free flight again
AVERAGE_FRACTION = 0.1

# readings whose reference is zero to round-off (a conserved quantity's drift, the rest angle):
# two engines' round-off compared relatively says nothing; agreement.csv leaves them out
NOT_COMPARED = ("clump_energy_change", "clump_angular_momentum_change", "clump_rest_angle_rad")

QUANTITIES = {
    "clump_energy_change": ("-", "abs"),
    "clump_angular_momentum_change": ("-", "abs"),
    "rocking_period_s": ("s", "relative"),
    "clump_tipped": ("-", "abs"),
    "clump_rest_angle_rad": ("rad", "abs"),
    "clump_rebound_vx_m_s": ("m/s", "engines compared"),
    "clump_rebound_omega_rad_s": ("rad/s", "engines compared"),
}


def clump_geometry(layout_d, mat):
    """(layout [m] about the union's centre of mass, mass, inertia, circumscribed radius) of
    grains of the material's size d and density: the closed form of collinear members
    (analytic.collinear_union_moments) when they lie on one line through the origin, else
    scene.shapes' quadrature."""
    d, rho = mat.diameter_m, mat.density_kg_m3
    lay = np.asarray(layout_d, float)
    if np.all(lay[:, 1] == 0.0):
        v, cx, i_y = A.collinear_union_moments(lay[:, 0], 0.5 * lay[:, 2])
        lay = lay - [cx, 0.0, 0.0]
    else:
        from scene.shapes import ClumpShape
        c = ClumpShape(lay)
        v, i_y, lay = c.volume_d3, c.inertia_d5, c.members
    layout = lay * d
    reach = float(np.max(np.hypot(layout[:, 0], layout[:, 1]) + 0.5 * layout[:, 2]))
    return layout, rho * v * d ** 3, rho * i_y * d ** 5, reach


def clump_dt_s(layout, m, i_y, law):
    """DT_BOUND_FRACTION of the clumps' stability bound (engine.api.run_clumps' check), of
    every contact mode of the law (free flight too: one dt for every case)."""
    normal, tangential = contact_masses(layout, m, i_y)
    r_big = 0.5 * float(layout[:, 2].max())
    b = contact_mode_bounds_s(m, i_y / (m * r_big ** 2), law, law, "explicit",
                              float(tangential), float(normal))
    return DT_BOUND_FRACTION * min(b.values())


def grains(states, m, i_y, reach):
    """states: (x, z, theta, vx, vz, omega) per grain -> (particles dict, thetas, inertias)."""
    keys = ("x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s")
    cols = [0, 1, 3, 4, 5]
    parts = {k: [float(s[c]) for s in states] for k, c in zip(keys, cols)}
    parts["radius_m"] = [reach] * len(states)
    parts["mass_kg"] = [m] * len(states)
    return parts, [float(s[2]) for s in states], [i_y] * len(states)


def resting_height_m(layout, m, g_normal, kn, n_on_wall):
    """Height of the centre of mass above the wall of a grain lying with n_on_wall of its
    lowest members on it (layout turned so the wall is below): the members' weight overlap."""
    bottom = float(np.min(layout[:, 1] - 0.5 * layout[:, 2]))
    return -bottom - A.weight_overlap_m(m * g_normal / n_on_wall, kn)


def scenario(cases, name, test, layout, m, i_y, reach, states, walls, law, mat, t_end,
             gravity=None, dt_fraction=DT_BOUND_FRACTION, **params):
    """One case-9 Scenario (validation.cases.Scenario, kind clump)."""
    parts, thetas, inertias = grains(states, m, i_y, reach)
    dt = clump_dt_s(layout, m, i_y, law) * dt_fraction / DT_BOUND_FRACTION
    tc = contact_time_s(law["kn_N_m"], m)
    n = int(round(t_end / dt))
    rec = cases.record_steps_for(n)
    t_end = -(-n // rec) * rec * dt
    params.update(test=test, layout_m=[list(map(float, r)) for r in layout], theta_rad=thetas,
                  inertia_kg_m2=inertias, mass_kg=m, radius_m=0.5 * mat.diameter_m,
                  gravity_m_s2=mat.gravity_m_s2, law=law)
    g = mat.gravity_m_s2 if gravity is None else gravity
    return cases.Scenario(CASE, f"{CASE}:{name}", "clump", test, params.pop("sweep_name", test),
                          float(params.pop("sweep_value", 0.0)), parts, tuple(walls),
                          cases.single_law(law), "sphere", g, True, tc, dt, t_end, rec, params)


def incline_start(wall, layout, m, g, law, angle, x_along=0.0):
    """(x, z) of the centre of mass of a grain (layout lying on its bottom members) at rest on
    the incline wall (validation.cases.incline_wall), at its midpoint."""
    bottom = np.isclose(layout[:, 1] - 0.5 * layout[:, 2],
                        np.min(layout[:, 1] - 0.5 * layout[:, 2]))
    h = resting_height_m(layout, m, g * math.cos(angle), law["kn_N_m"],
                         int(np.count_nonzero(bottom)))
    return h * math.sin(angle) + x_along * math.cos(angle), h * math.cos(angle) - \
        x_along * math.sin(angle)


def clump_cases(cases):
    """Every case-9 scenario (cases: the validation.cases module, whose Scenario, walls and
    material they use)."""
    mat = cases.base_material()
    g = mat.gravity_m_s2
    law = dict(mat.pw)                      # the moderate law (clipped, e = 0.5 dashpot)
    dimer = clump_geometry(LAYOUT_DIMER, mat)
    lay, m, i_y, reach = dimer
    out = []
    base = cases.base_wall()
    # mass: at rest on the base
    z0 = resting_height_m(lay, m, g, law["kn_N_m"], 2)
    out.append(scenario(cases, "dimer at rest on the base", "rest", lay, m, i_y, reach,
                        [(0.0, z0, 0.0, 0.0, 0.0, 0.0)], [base], law, mat, REST_TIME_S,
                        n=1))
    # inertia: frictionless rocking on two normal springs at +-a
    smooth = dict(law, kt_N_m=0.0, ct_kg_s=0.0, friction=0.0, cn_kg_s=0.0)
    a = float(abs(lay[0, 0]))
    period = 2.0 * math.pi * math.sqrt(i_y / (2.0 * smooth["kn_N_m"] * a * a))
    overlap = A.weight_overlap_m(0.5 * m * g, smooth["kn_N_m"])
    w0 = ROCKING_AMPLITUDE_OF_OVERLAP * overlap / a * 2.0 * math.pi / period
    out.append(scenario(cases, "dimer rocking on the base, frictionless", "rocking", lay, m,
                        i_y, reach, [(0.0, resting_height_m(lay, m, g, smooth["kn_N_m"], 2),
                                      0.0, 0.0, 0.0, w0)],
                        [base], smooth, mat, ROCKING_PERIODS * period, period_s=period,
                        a_m=a))
    # free flight, spinning and translating
    out.append(scenario(cases, "dimer spinning in free fall", "free", lay, m, i_y, reach,
                        [(0.0, 0.0, 0.3, 0.01, 0.02, FREE_SPIN_RAD_S)], [], law, mat, 0.01))
    # two trimers colliding, elastic and frictionless
    tri = clump_geometry(LAYOUT_TRIMER, mat)
    elastic = dict(smooth)
    v = COLLISION_SPEED_M_S
    gap = 2.0 * tri[3] + 0.2 * mat.diameter_m
    out.append(scenario(cases, "two trimers colliding, elastic", "collision", *tri,
                        [(-0.5 * gap, 0.0, 0.2, v, 0.0, 25.0),
                         (0.5 * gap, 0.3 * mat.diameter_m, 1.3, -v, 0.0, -10.0)],
                        [], elastic, mat, 3.0 * gap / v, gravity=0.0,
                        dt_fraction=COLLISION_DT_BOUND_FRACTION))
    # incline: stays, slides
    slide_law = dict(law, friction=INCLINE_FRICTION)
    for q in INCLINE_TAN_OVER_MU:
        angle = math.atan(q * INCLINE_FRICTION)
        wall = cases.incline_wall(angle)
        x, z = incline_start(wall, lay, m, g, slide_law, angle)
        out.append(scenario(cases, f"dimer on an incline tan={q:g} mu", "incline", lay, m,
                            i_y, reach, [(x, z, angle, 0.0, 0.0, 0.0)], [wall], slide_law,
                            mat, INCLINE_TIME_S, angle_rad=angle, friction=INCLINE_FRICTION,
                            t_from_s=INCLINE_FIT_FROM_S, sweep_name="tan_over_mu",
                            sweep_value=q))
    # tipping
    tower = clump_geometry(LAYOUT_TOWER, mat)
    tlay = tower[0]
    b = 0.25 * mat.diameter_m
    h = -float(np.min(tlay[:, 1] - 0.5 * tlay[:, 2]))
    tan_c = b / h
    tip_law = dict(law, friction=TIPPING_FRICTION)
    for q in TIPPING_TAN_OVER_CRITICAL:
        angle = math.atan(q * tan_c)
        wall = cases.incline_wall(angle)
        x, z = incline_start(wall, tlay, tower[1], g, tip_law, angle)
        out.append(scenario(cases, f"tall clump on an incline tan={q:g} b/h", "tipping",
                            *tower, [(x, z, angle, 0.0, 0.0, 0.0)], [wall], tip_law, mat,
                            TIPPING_TIME_S, angle_rad=angle, tan_critical=tan_c,
                            sweep_name="tan_over_b_h", sweep_value=q))
    # a tilted dimer dropped onto the base
    # the lowest member point above the centre of mass, turned by the tilt
    low = -float(np.min(math.cos(DROP_TILT_RAD) * lay[:, 1] -
                        math.sin(DROP_TILT_RAD) * lay[:, 0] - 0.5 * lay[:, 2]))
    v_in = math.sqrt(2.0 * g * DROP_HEIGHT_DIAMETERS * mat.diameter_m)
    dt = clump_dt_s(lay, m, i_y, law)
    t_touch = cases.APPROACH_STEPS * dt
    # flight of t_touch under gravity from speed v_in down to the base
    z_drop = low + v_in * t_touch + 0.5 * g * t_touch ** 2
    out.append(scenario(cases, "tilted dimer dropped onto the base", "drop", lay, m, i_y,
                        reach, [(0.0, z_drop, DROP_TILT_RAD, 0.0, -v_in, 0.0)], [base],
                        dict(law, friction=1.0), mat, DROP_TIME_S, n=1,
                        t_read_s=t_touch + DROP_READ_AFTER_S))
    return out


# ---------------------------------------------------------------- references and readings

def energy_and_momentum(s, traj):
    """(energy, angular momentum) per record of a trajectory: kinetic + m g z (free flight,
    gravity along -z) and the angular momentum about the origin, y (the collision) or about
    each centre of mass (free flight).  Free flight reads the velocities off the positions
    (between records, at the midpoints: exact for the leapfrog's constant acceleration,
    whatever the record spacing, and independent of the half step at which an engine reports
    velocities)."""
    p = s.params
    m = p["mass_kg"]
    inertia = np.asarray(p["inertia_kg_m2"])
    x, z = np.asarray(traj["x_m"]), np.asarray(traj["z_m"])
    vx, vz, w = (np.asarray(traj[k]) for k in ("vx_m_s", "vz_m_s", "omega_y_rad_s"))
    if p["test"] == "free":
        dt = np.diff(np.asarray(traj["t_s"]))[:, None]
        vx, vz = np.diff(x, axis=0) / dt, np.diff(z, axis=0) / dt
        # the midpoint of a parabola's chord lies g dt_rec^2 / 8 below it
        z = 0.5 * (z[1:] + z[:-1]) + s.gravity_m_s2 * dt ** 2 / 8.0
        w = w[1:]
        ke = (0.5 * m * (vx ** 2 + vz ** 2) + 0.5 * inertia * w ** 2).sum(axis=1)
        return ke + (m * s.gravity_m_s2 * z).sum(axis=1), (inertia * w).sum(axis=1)
    ke = (0.5 * m * (vx ** 2 + vz ** 2) + 0.5 * inertia * w ** 2).sum(axis=1)
    return ke, (m * (z * vx - x * vz) + inertia * w).sum(axis=1)


def rotation_rad(traj):
    """Rotation of grain 0 since the start: theta_rad when the engine reports it, else the
    integral of omega over the records (trapezoids)."""
    if "theta_rad" in traj:
        th = np.unwrap(np.asarray(traj["theta_rad"])[:, 0])
        return th - th[0]
    t = np.asarray(traj["t_s"])
    w = np.asarray(traj["omega_y_rad_s"])[:, 0]
    return np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])


def reference(s):
    p = s.params
    g = p["gravity_m_s2"]
    test = p["test"]
    if test == "rest":
        return {"base_force_N": (p["n"] * p["mass_kg"] * g,
                                 "closed form, m g, m = rho V(union of two spheres)")}
    if test == "rocking":
        return {"rocking_period_s": (p["period_s"], "closed form, 2 pi sqrt(I / (2 kn a^2)), "
                                                    "I of the union")}
    if test == "free":
        return {"clump_energy_change": (0.0, "closed form, conserved: kinetic + m g z"),
                "clump_angular_momentum_change": (0.0, "closed form, conserved: I omega")}
    if test == "collision":
        return {"clump_energy_change": (0.0, "closed form, elastic collision: kinetic energy "
                                             "conserved"),
                "clump_angular_momentum_change": (0.0, "closed form, conserved: total angular "
                                                       "momentum")}
    if test == "incline":
        if math.tan(p["angle_rad"]) < p["friction"]:
            return {"incline_displacement_m": (0.0, "closed form, tan(theta) < mu: stays")}
        return {"incline_acceleration_m_s2": (
            g * (math.sin(p["angle_rad"]) - p["friction"] * math.cos(p["angle_rad"])),
            "closed form, g (sin - mu cos)")}
    if test == "tipping":
        tips = math.tan(p["angle_rad"]) > p["tan_critical"]
        return {"clump_tipped": (1.0 if tips else 0.0,
                                 "closed form, tips when tan(theta) > b / h")}
    if test == "drop":
        return {"base_force_N": (p["n"] * p["mass_kg"] * g, "closed form, m g at rest"),
                "clump_rest_angle_rad": (0.0, "closed form, at rest lying flat: "
                                              "|sin(theta)| = 0"),
                "clump_rebound_vx_m_s": (math.nan, "no closed form: engines compared"),
                "clump_rebound_omega_rad_s": (math.nan, "no closed form: engines compared")}
    raise ValueError(f"unknown clump test {test!r}")


def measured(s, traj, M):
    """Readings of a case-9 trajectory (M: validation.measure)."""
    p = s.params
    test = p["test"]
    if test in ("rest", "drop"):
        out = {"base_force_N": M.base_force_N(traj, AVERAGE_FRACTION)}
        if test == "drop":
            th = p["theta_rad"][0] + rotation_rad(traj)[-1]
            t = np.asarray(traj["t_s"])
            out["clump_rest_angle_rad"] = abs(math.sin(th))
            # in free flight after the first impact: vx and omega constant
            for key, name in (("vx_m_s", "clump_rebound_vx_m_s"),
                              ("omega_y_rad_s", "clump_rebound_omega_rad_s")):
                out[name] = float(np.interp(p["t_read_s"], t, np.asarray(traj[key])[:, 0]))
        return out
    if test == "rocking":
        t = np.asarray(traj["t_s"])
        w = np.asarray(traj["omega_y_rad_s"])[:, 0]
        k = np.flatnonzero((w[:-1] > 0) & (w[1:] <= 0))
        if len(k) < 2:
            raise ValueError("fewer than two downward zero crossings of omega")
        tc = t[k] - w[k] * (t[k + 1] - t[k]) / (w[k + 1] - w[k])
        return {"rocking_period_s": (tc[-1] - tc[0]) / (len(tc) - 1)}
    if test in ("free", "collision"):
        e, L = energy_and_momentum(s, traj)
        if test == "free":
            return {"clump_energy_change": float(np.max(np.abs(e / e[0] - 1.0))),
                    "clump_angular_momentum_change": float(np.max(np.abs(L / L[0] - 1.0)))}
        return {"clump_energy_change": float(abs(e[-1] / e[0] - 1.0)),
                "clump_angular_momentum_change": float(abs(L[-1] / L[0] - 1.0))}
    if test == "incline":
        wall = s.walls[0]
        if math.tan(p["angle_rad"]) < p["friction"]:
            return {"incline_displacement_m": M.largest_displacement_m(traj, wall)}
        return {"incline_acceleration_m_s2": M.incline_acceleration_m_s2(traj, wall,
                                                                         p["t_from_s"])}
    if test == "tipping":
        turned = float(np.max(np.abs(rotation_rad(traj))))
        return {"clump_tipped": 1.0 if turned > TIPPED_ROTATION_RAD else 0.0}
    raise ValueError(f"unknown clump test {test!r}")


def run_kwargs(s):
    """engine.api.run_clumps' arguments of a case-9 scenario."""
    p = s.params
    parts = s.particles
    grains_in = {"x_m": parts["x_m"], "z_m": parts["z_m"], "theta_rad": p["theta_rad"],
                 "vx_m_s": parts["vx_m_s"], "vz_m_s": parts["vz_m_s"],
                 "omega_y_rad_s": parts["omega_y_rad_s"], "mass_kg": parts["mass_kg"],
                 "inertia_kg_m2": p["inertia_kg_m2"]}
    return dict(grains=grains_in, layout_m=p["layout_m"], walls=list(s.walls),
                contact=s.contact, gravity_m_s2=s.gravity_m_s2, dt_s=s.dt_s,
                t_end_s=s.t_end_s, record_interval_s=s.record_interval_s,
                clip_attractive_normal=s.clip, dashpot=s.dashpot)
