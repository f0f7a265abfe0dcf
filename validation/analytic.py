"""Closed-form answers of the verification cases for the linear spring-dashpot contact law.

The contact law every engine here implements (see engine/kernels.py, decks/liggghts/pile.liggghts,
decks/yade/pile.py): normal force F = kn d + cn d' on the overlap d, clipped at zero when
``clip`` (no pull while separating); tangential force -kt xi on the integrated tangential
displacement xi of the contact points, capped at mu |F| (the capped spring is rescaled onto the
cap), plus -ct u while sticking.

Normal impact.  With m the effective mass (m1 m2 / (m1 + m2); a wall: the particle's mass),
w0 = sqrt(kn / m), zeta = cn / (2 sqrt(kn m)) and first touch at d = 0, d' = v0:

* unclipped: the contact ends when d returns to 0; the textbook restitution
  exp(-zeta pi / sqrt(1 - zeta^2)) and duration pi / (w0 sqrt(1 - zeta^2)) (scene.derived).
* clipped: the force kn d + cn d' of the damped oscillator reaches zero before the overlap does.
  Solving F(t) = 0 on d(t) = v0 / wd exp(-zeta w0 t) sin(wd t) gives wd t* = pi - 2 asin(zeta)
  = 2 acos(zeta), and at that instant d' = -v0 exp(-zeta w0 t*) exactly, hence
      t* = 2 acos(zeta) / (w0 sqrt(1 - zeta^2)),      e = exp(-zeta w0 t*),
  continued analytically through zeta = 1 (t* = 2 / w0) to the overdamped
      t* = 2 acosh(zeta) / (w0 sqrt(zeta^2 - 1))
  (Schwager & Poeschel, Granular Matter 9 (2007) 465, in other words).  After t* the particles
  fly apart freely; the overlap left at t*, (cn / kn) e v0, closes after a further cn / kn.

Wall impact with friction (no gravity), particle of mass m, radius R, moment of inertia
kappa m R^2 (kappa 2/5 sphere, 1/2 disc).  The contact-point slip u = v_t - R omega_y
(omega_y right-handed about y, wall normal +z, tangent +x) obeys m_t u' = F_t with the
tangential mass m_t = m kappa / (1 + kappa).  With an elastic normal spring (cn = 0) and
v_n0 the approach speed:

* sticking: if kt = kn kappa / (1 + kappa) the tangential spring and the normal spring have the
  same period, kt |xi| / F_n = (kt / kn) |u0| / v_n0 stays constant during the contact, so for
  |u0| / v_n0 <= mu (1 + kappa) / kappa the contact sticks throughout and u reverses exactly:
  u_out = -u0.
* gross sliding: if |u0| / v_n0 >= mu max(kn / kt, 2 (1 + kappa) / kappa - kn / kt) the spring
  reaches the cap at once and stays on it to the end (the slip rate s u - mu F_n' / kt stays
  positive), so the tangential impulse is -sign(u0) mu (1 + e) m v_n0 as for rigid Coulomb
  friction.
Between the two (partial slip) there is no closed form: validation.reference_ode solves the
same contact ODE instead.

Sliding to rolling on a plane under gravity: friction mu m g at the contact point until u = 0;
m v_x + (I / R) omega_y is conserved about the contact line, so the rolling speed is
(v0 + kappa R omega0) / (1 + kappa): 5/7 v0 for a sphere, 2/3 v0 for a disc.
"""
import math

import numpy as np
from scipy.optimize import brentq

from scene.derived import damped_contact_time_s, damping_ratio, restitution_coefficient

# |zeta - 1| below which the clipped-law formulas use their series about critical damping
# (acos and acosh lose digits there).
CRITICAL_SERIES_BAND = 1e-7


# ---------------------------------------------------------------- masses and frequencies

def effective_mass_kg(m1_kg, m2_kg=math.inf):
    """Reduced mass of a pair; a wall (m2 = inf) gives the particle's own mass."""
    if math.isinf(m2_kg):
        return m1_kg
    return m1_kg * m2_kg / (m1_kg + m2_kg)


def natural_frequency_rad_s(k_N_m, m_eff_kg):
    return math.sqrt(k_N_m / m_eff_kg)


def tangential_mass_kg(m_kg, kappa):
    """Mass with which the contact point of a particle on a wall moves tangentially."""
    return m_kg * kappa / (1.0 + kappa)


def matched_tangential_stiffness_N_m(kn_N_m, kappa):
    """kt giving the tangential spring of a wall contact the normal spring's period."""
    return kn_N_m * kappa / (1.0 + kappa)


# ---------------------------------------------------------------- normal impact, clipped law

def _acos_ratio(zeta):
    """acos(zeta) / sqrt(1 - zeta^2), continued as acosh(zeta) / sqrt(zeta^2 - 1) for zeta > 1."""
    x = zeta - 1.0
    if abs(x) < CRITICAL_SERIES_BAND:
        return 1.0 - x / 3.0
    if zeta < 1.0:
        return math.acos(zeta) / math.sqrt(1.0 - zeta * zeta)
    return math.acosh(zeta) / math.sqrt(zeta * zeta - 1.0)


def clipped_contact_time_s(k_N_m, c_kg_s, m_eff_kg):
    """Duration of the clipped law's force, first touch to F = 0 (module docstring)."""
    w0 = natural_frequency_rad_s(k_N_m, m_eff_kg)
    zeta = damping_ratio(c_kg_s, k_N_m, m_eff_kg)
    return 2.0 * _acos_ratio(zeta) / w0


def clipped_restitution_coefficient(k_N_m, c_kg_s, m_eff_kg):
    """Normal restitution of the clipped law: exp(-zeta w0 t*)."""
    zeta = damping_ratio(c_kg_s, k_N_m, m_eff_kg)
    return math.exp(-2.0 * zeta * _acos_ratio(zeta))


def clipped_restitution_of_damping_ratio(zeta):
    return math.exp(-2.0 * zeta * _acos_ratio(zeta))


def damping_for_clipped_restitution_kg_s(e, k_N_m, m_eff_kg):
    """Dashpot cn giving the clipped law the restitution e (e < exp(-2) needs zeta > 1)."""
    if not 0.0 < e <= 1.0:
        raise ValueError(f"restitution must be in (0, 1], got {e}")
    if e == 1.0:
        return 0.0
    zeta = brentq(lambda z: clipped_restitution_of_damping_ratio(z) - e, 0.0, 1e8,
                  xtol=1e-15, rtol=1e-15, maxiter=500)
    return 2.0 * zeta * math.sqrt(k_N_m * m_eff_kg)


def clipped_separation_time_s(k_N_m, c_kg_s, m_eff_kg):
    """First touch to the end of geometric overlap under the clipped law: t* + cn / kn."""
    return clipped_contact_time_s(k_N_m, c_kg_s, m_eff_kg) + c_kg_s / k_N_m


# ---------------------------------------------------------------- normal impact, either law

def normal_restitution(k_N_m, c_kg_s, m_eff_kg, clip):
    if clip:
        return clipped_restitution_coefficient(k_N_m, c_kg_s, m_eff_kg)
    return restitution_coefficient(k_N_m, c_kg_s, m_eff_kg)


def normal_contact_time_s(k_N_m, c_kg_s, m_eff_kg, clip):
    """Duration of the contact force (clipped: to F = 0; unclipped: to d = 0)."""
    if clip:
        return clipped_contact_time_s(k_N_m, c_kg_s, m_eff_kg)
    return damped_contact_time_s(k_N_m, c_kg_s, m_eff_kg)


def separation_time_s(k_N_m, c_kg_s, m_eff_kg, clip):
    """First touch to the end of geometric overlap."""
    if clip:
        return clipped_separation_time_s(k_N_m, c_kg_s, m_eff_kg)
    return damped_contact_time_s(k_N_m, c_kg_s, m_eff_kg)


def overdamped_unclipped_overlap_m(k_N_m, c_kg_s, m_eff_kg, v0_m_s, t_s):
    """Overlap t after first touch under the unclipped law with zeta > 1: it never returns to
    zero, d = v0 (exp(s1 t) - exp(s2 t)) / (s1 - s2), s = -zeta w0 +- w0 sqrt(zeta^2 - 1)
    (the dashpot holds the contact shut: the attraction the pile presets' law relies on)."""
    w0 = natural_frequency_rad_s(k_N_m, m_eff_kg)
    zeta = damping_ratio(c_kg_s, k_N_m, m_eff_kg)
    if zeta <= 1.0:
        raise ValueError(f"overdamped only (zeta > 1), got zeta = {zeta}")
    root = w0 * math.sqrt(zeta * zeta - 1.0)
    s1, s2 = -zeta * w0 + root, -zeta * w0 - root
    return v0_m_s * (math.exp(s1 * t_s) - math.exp(s2 * t_s)) / (s1 - s2)


def damping_for_restitution_kg_s(e, k_N_m, m_eff_kg, clip):
    """Dashpot giving restitution e under the clipped or the unclipped law."""
    if clip:
        return damping_for_clipped_restitution_kg_s(e, k_N_m, m_eff_kg)
    from scene.derived import damping_for_restitution_kg_s as textbook
    return textbook(e, k_N_m, m_eff_kg)


def lagged_dashpot_mass_kg(m_eff_kg, c_kg_s, dt_s):
    """Leading-order model of the engines' scheme for a dashpot: the force uses the velocity
    half a step behind (velocity Verlet / leapfrog), c v(t - dt/2) = c v - (c dt/2) a + O(dt^2),
    which is the exact law with the effective mass m - c dt / 2.  The engines' first-order
    error on damped impacts is this shift (tests/test_validation_engines.py checks it)."""
    return m_eff_kg - 0.5 * c_kg_s * dt_s


# ---------------------------------------------------------------- oblique wall impact

def contact_point_slip_m_s(vt_m_s, omega_y_rad_s, radius_m):
    """Tangential (x) speed of the contact point of a particle resting on a +z wall."""
    return vt_m_s - radius_m * omega_y_rad_s


def sticking_limit_slip_ratio(friction, kappa):
    """Largest |u0| / v_n0 that sticks throughout (elastic normal, matched kt)."""
    return friction * (1.0 + kappa) / kappa


def gross_sliding_limit_slip_ratio(friction, kn_N_m, kt_N_m, kappa):
    """Smallest |u0| / v_n0 that slides throughout (elastic normal spring)."""
    ratio = kn_N_m / kt_N_m
    return friction * max(ratio, 2.0 * (1.0 + kappa) / kappa - ratio)


def wall_impact_sticking(vn0_m_s, vt0_m_s, omega0_rad_s, radius_m, kappa):
    """Rebound of an elastic (e = 1) wall impact that sticks throughout with matched kt:
    the contact-point slip reverses.  Returns {vn, vt, omega_y} after the impact."""
    u0 = contact_point_slip_m_s(vt0_m_s, omega0_rad_s, radius_m)
    dvt = -2.0 * u0 * kappa / (1.0 + kappa)
    return {"vn_m_s": vn0_m_s, "vt_m_s": vt0_m_s + dvt,
            "omega_y_rad_s": omega0_rad_s - dvt / (kappa * radius_m)}


def wall_impact_gross_sliding(vn0_m_s, vt0_m_s, omega0_rad_s, radius_m, kappa, friction,
                              restitution):
    """Rebound of a wall impact sliding throughout: tangential impulse mu (1 + e) m v_n0
    against the slip.  Returns {vn, vt, omega_y} after the impact."""
    u0 = contact_point_slip_m_s(vt0_m_s, omega0_rad_s, radius_m)
    dvt = -math.copysign(friction * (1.0 + restitution) * vn0_m_s, u0)
    return {"vn_m_s": restitution * vn0_m_s, "vt_m_s": vt0_m_s + dvt,
            "omega_y_rad_s": omega0_rad_s - dvt / (kappa * radius_m)}


def tangential_restitution(u0_m_s, u_out_m_s):
    """-u_out / u0 of the contact-point slip (1: full reversal, 0: rolling off)."""
    return -u_out_m_s / u0_m_s


def rebound_angle_deg(vn_out_m_s, vt_out_m_s):
    """Angle of the rebound velocity from the wall normal, positive along +t."""
    return math.degrees(math.atan2(vt_out_m_s, vn_out_m_s))


# ---------------------------------------------------------------- sliding to rolling

def rolling_speed_m_s(v0_m_s, omega0_rad_s, radius_m, kappa):
    """Speed once the contact point sticks: (v0 + kappa R omega0) / (1 + kappa)."""
    return (v0_m_s + kappa * radius_m * omega0_rad_s) / (1.0 + kappa)


def sliding_deceleration_m_s2(friction, gravity_m_s2):
    return friction * gravity_m_s2


def time_to_rolling_s(v0_m_s, omega0_rad_s, radius_m, kappa, friction, gravity_m_s2):
    """Sliding time: the slip v0 - R omega0 decays at mu g (1 + kappa) / kappa."""
    u0 = contact_point_slip_m_s(v0_m_s, omega0_rad_s, radius_m)
    return abs(u0) * kappa / ((1.0 + kappa) * friction * gravity_m_s2)


# ---------------------------------------------------------------- statics and energy

def column_base_force_N(n_particles, mass_kg, gravity_m_s2):
    """A settled column on the base pushes with its weight."""
    return n_particles * mass_kg * gravity_m_s2


def weight_overlap_m(load_N, k_N_m):
    return load_N / k_N_m


def kinetic_energy_J(mass_kg, inertia_kg_m2, vx_m_s, vz_m_s, omega_y_rad_s):
    return 0.5 * mass_kg * (vx_m_s ** 2 + vz_m_s ** 2) + 0.5 * inertia_kg_m2 * omega_y_rad_s ** 2


# ---------------------------------------------------------------- rolling resistance (case 8)
# The epsd2 rolling spring (kr = kt r^2 on a wall, torque capped at mu_r r |Fn|) on a particle
# rolling without slip on a flat wall: while it rolls the torque sits at the cap and opposes
# the rotation; at rest it is an elastic spring on the rotation.

def rolling_resistance_deceleration_m_s2(rolling_friction, gravity_m_s2, kappa):
    """m a (1 + kappa) = -M / r with M = mu_r r m g:  a = mu_r g / (1 + kappa)."""
    return rolling_friction * gravity_m_s2 / (1.0 + kappa)


def rolling_stopping_distance_m(v0_m_s, rolling_friction, gravity_m_s2, kappa):
    """v0^2 / (2 a) = v0^2 (1 + kappa) / (2 mu_r g)."""
    return v0_m_s ** 2 / (2.0 * rolling_resistance_deceleration_m_s2(rolling_friction,
                                                                      gravity_m_s2, kappa))


def incline_rolling_acceleration_m_s2(angle_rad, rolling_friction, gravity_m_s2, kappa):
    """Down an incline, Fn = m g cos(theta): a = g (sin - mu_r cos) / (1 + kappa) when
    tan(theta) > mu_r; 0 (it stays) below."""
    a = gravity_m_s2 * (math.sin(angle_rad) - rolling_friction * math.cos(angle_rad)) / (
        1.0 + kappa)
    return max(a, 0.0)


def rolling_spring_mode(kt_N_m, mass_kg, kappa):
    """The slow mode of a particle on a wall held by the tangential spring kt on its contact
    point and the rolling spring kt r^2 on its rotation (no cap reached, no dashpot).

    In (x, y = -r theta): M = m diag(1, kappa), K = kt [[1, 1], [1, 2]]; the small eigenvalue
    lambda = kt ((2 + kappa) - sqrt((2 + kappa)^2 - 4 kappa)) / (2 kappa m), mode
    (1, lambda m / kt - 1).  Returns (angular frequency [rad/s], r omega / v_x of the mode)."""
    lam = kt_N_m * ((2.0 + kappa) - math.sqrt((2.0 + kappa) ** 2 - 4.0 * kappa)) / (
        2.0 * kappa * mass_kg)
    return math.sqrt(lam), 1.0 - lam * mass_kg / kt_N_m


def rolling_spring_period_s(kt_N_m, mass_kg, kappa):
    return 2.0 * math.pi / rolling_spring_mode(kt_N_m, mass_kg, kappa)[0]


# ---------------------------------------------------------------- case 9: clumps

def collinear_union_moments(x_m, r_m):
    """(volume, centroid x, I_y about the centroid per unit density) of the union of spheres
    with centres on the x axis (x_m) and radii r_m: a solid of revolution about x of section
    radius a(x), a^2 = max_k (r_k^2 - (x - x_k)^2), so V = int pi a^2, I_y = int (x - x_c)^2
    pi a^2 + pi a^4 / 4 (the section's own second moment about a diameter).  Between the
    breakpoints (ends x_k +- r_k and crossings of two profiles) a^2 is one quadratic: Gauss-
    Legendre with 3 points integrates its polynomials of degree <= 4 exactly (round-off)."""
    x = np.asarray(x_m, float)
    r = np.asarray(r_m, float)
    cuts = list(x - r) + list(x + r)
    for i in range(len(x)):
        for j in range(i + 1, len(x)):
            if x[i] != x[j]:
                cuts.append((r[i] ** 2 - r[j] ** 2 + x[j] ** 2 - x[i] ** 2) / (2 * (x[j] - x[i])))
    lo, hi = float((x - r).min()), float((x + r).max())
    cuts = np.unique(np.clip(cuts, lo, hi))
    nodes, weights = np.polynomial.legendre.leggauss(3)

    def integral(f):
        total = 0.0
        for a, b in zip(cuts[:-1], cuts[1:]):
            mid = 0.5 * (a + b)
            k = int(np.argmax(r ** 2 - (mid - x) ** 2))
            xs = mid + 0.5 * (b - a) * nodes
            a2 = np.maximum(r[k] ** 2 - (xs - x[k]) ** 2, 0.0)
            total += 0.5 * (b - a) * float(np.sum(weights * f(xs, a2)))
        return total

    v = integral(lambda xs, a2: math.pi * a2)
    xc = integral(lambda xs, a2: math.pi * a2 * xs) / v
    i_y = integral(lambda xs, a2: math.pi * a2 * (xs - xc) ** 2 + math.pi * a2 ** 2 / 4.0)
    return v, xc, i_y
