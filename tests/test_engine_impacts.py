"""Normal impacts of our engine against closed forms: restitution and contact duration.

The unclipped spring-dashpot is held against the textbook formulas (scene.derived); the clipped
law (force max(0, kn delta + cn approach speed)) ends the contact when the force reaches zero,
which has its own closed form (checked here against an independent ODE solve).

Any explicit scheme sees the contact start somewhere inside a step; with a dashpot that gives a
first-order error whose sign depends on that phase (about +-1.5 % at dt = t_c/50).  The
restitution of the scheme is therefore measured as the mean over 8 evenly spaced onset phases,
which is what a pile's many contacts see; each single phase must still lie within 2 %.
LIGGGHTS' velocity Verlet feeds the dashpot the half-step velocity (a lag of dt/2), which
stiffens and damps the contact by a relative c dt / (2 m_eff): a first-order error of the scheme
itself, -0.4 % in e and -0.7 % in duration at e = 0.5, dt = t_c/50 (measured; see README).
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from engine.api import run_particles
from geometry.pile import Segment
from scene.derived import (contact_time_s, damped_contact_time_s, damping_ratio,
                           damping_for_restitution_kg_s, restitution_coefficient)

MASS_KG = 3.5914e-6          # 1.4 mm sphere of 2500 kg/m^3
RADIUS_M = 0.7e-3
KN_N_M = 1471.47
PHASES = [(k + 0.5) / 8 for k in range(8)]


def law(kn=KN_N_M, cn=0.0, kt=0.0, ct=0.0, mu=0.0):
    return dict(kn_N_m=kn, kt_N_m=kt, cn_kg_s=cn, ct_kg_s=ct, friction=mu)


def clipped_contact(k_N_m, c_kg_s, m_eff_kg):
    """Closed form of the clipped linear spring-dashpot (underdamped) impact: (e, duration).

    delta(t) = A exp(-a t) sin(wd t); the force k delta + c delta' = -m delta'' vanishes where
    delta'' = 0, i.e. tan(wd t) = 2 a wd / (a^2 - wd^2); e = |delta'(t*)| / delta'(0).
    """
    w0 = math.sqrt(k_N_m / m_eff_kg)
    zeta = damping_ratio(c_kg_s, k_N_m, m_eff_kg)
    a, wd = zeta * w0, w0 * math.sqrt(1 - zeta ** 2)
    t_end = (math.pi - math.atan2(2 * a * wd, wd * wd - a * a)) / wd
    e = math.exp(-a * t_end) * abs(math.cos(wd * t_end) - a / wd * math.sin(wd * t_end))
    return e, t_end


def clipped_contact_ode(k_N_m, c_kg_s, m_eff_kg, v0=1.0):
    """The same impact by scipy's ODE solver, stopping where the force reaches zero."""
    def rhs(t, y):
        return [y[1], -(k_N_m * y[0] + c_kg_s * y[1]) / m_eff_kg]

    def force_zero(t, y):
        return k_N_m * y[0] + c_kg_s * y[1]
    force_zero.terminal, force_zero.direction = True, -1
    t_max = 2 * math.pi * math.sqrt(m_eff_kg / k_N_m)
    sol = solve_ivp(rhs, (1e-12 * t_max, t_max), [1e-12 * t_max * v0, v0], events=force_zero,
                    rtol=1e-11, atol=1e-16 * v0 * t_max, method="DOP853")
    t_end = sol.t_events[0][0]
    return abs(sol.y_events[0][0][1]) / v0, t_end


def crossing(t, f, start=0):
    """First time after index start at which f changes sign, by linear interpolation."""
    s = np.sign(f[start:])
    k = start + int(np.flatnonzero(s[1:] != s[:-1])[0])
    return t[k] + (t[k + 1] - t[k]) * f[k] / (f[k] - f[k + 1])


def impact(target, cn, clip, phase, n_sub=50, v0=0.1):
    """Head-on impact of a particle on a twin (target 'pair', both moving at v0) or on a base
    (target 'wall'); returns (restitution, contact duration) measured from the records."""
    m_eff = MASS_KG / 2 if target == "pair" else MASS_KG
    tc = damped_contact_time_s(KN_N_M, cn, m_eff)
    dt = tc / n_sub
    lead = (10 + phase) * dt              # contact starts this long after t = 0
    if target == "pair":
        gap = v0 * lead                   # each particle travels this far
        p = dict(x_m=[-RADIUS_M - gap, RADIUS_M + gap], z_m=[0.0, 0.0], vx_m_s=[v0, -v0],
                 vz_m_s=[0.0, 0.0], omega_y_rad_s=[0.0, 0.0], radius_m=[RADIUS_M] * 2,
                 mass_kg=[MASS_KG] * 2)
        walls = []
    else:
        p = dict(x_m=[0.0], z_m=[RADIUS_M + v0 * lead], vx_m_s=[0.0], vz_m_s=[-v0],
                 omega_y_rad_s=[0.0], radius_m=[RADIUS_M], mass_kg=[MASS_KG])
        walls = [Segment("base", -0.01, 0.0, 0.01, 0.0, (0.0, 1.0), False)]
    contact = {"particle_particle": law(cn=cn), "particle_wall": law(cn=cn)}
    out = run_particles(p, walls, contact, "sphere", 0.0, dt, lead + 2 * tc, dt,
                        clip_attractive_normal=clip)
    t = out["t_s"]
    if target == "pair":
        overlap = 2 * RADIUS_M - (out["x_m"][:, 1] - out["x_m"][:, 0])
        approach = -(out["vx_m_s"][:, 1] - out["vx_m_s"][:, 0])
        v_in, v_out = 2 * v0, out["vx_m_s"][-1, 1] - out["vx_m_s"][-1, 0]
    else:
        overlap = RADIUS_M - out["z_m"][:, 0]
        approach = -out["vz_m_s"][:, 0]
        v_in, v_out = v0, out["vz_m_s"][-1, 0]
    t_start = crossing(t, overlap)
    k0 = int(np.searchsorted(t, t_start))
    if clip:
        force = KN_N_M * overlap + cn * approach
        t_end = crossing(t, force, start=k0 + 1)
    else:
        t_end = crossing(t, overlap, start=k0)
    return v_out / v_in, t_end - t_start


def test_clipped_closed_form_matches_ode():
    for e in (0.3, 0.5, 0.9):
        cn = damping_for_restitution_kg_s(e, KN_N_M, MASS_KG)
        e_cf, t_cf = clipped_contact(KN_N_M, cn, MASS_KG)
        e_ode, t_ode = clipped_contact_ode(KN_N_M, cn, MASS_KG)
        assert e_cf == pytest.approx(e_ode, rel=1e-7)
        assert t_cf == pytest.approx(t_ode, rel=1e-7)
        # clipping ends the push earlier and loses less: e above the unclipped value
        assert e_cf > e
        assert t_cf < damped_contact_time_s(KN_N_M, cn, MASS_KG)


def reference(target, e, clip):
    m_eff = MASS_KG / 2 if target == "pair" else MASS_KG
    cn = damping_for_restitution_kg_s(e, KN_N_M, m_eff)
    if clip:
        e_ref, t_ref = clipped_contact(KN_N_M, cn, m_eff)
    else:
        e_ref = restitution_coefficient(KN_N_M, cn, m_eff)
        t_ref = damped_contact_time_s(KN_N_M, cn, m_eff)
    return cn, e_ref, t_ref


@pytest.mark.parametrize("target", ["pair", "wall"])
@pytest.mark.parametrize("clip", [False, True])
@pytest.mark.parametrize("e", [0.5, 0.9])
def test_restitution_at_tc_over_50(target, clip, e):
    cn, e_ref, t_ref = reference(target, e, clip)
    runs = np.array([impact(target, cn, clip, ph) for ph in PHASES])
    assert runs[:, 0].mean() == pytest.approx(e_ref, rel=5e-3)
    assert np.all(np.abs(runs[:, 0] / e_ref - 1) < 0.02)
    assert np.all(np.abs(runs[:, 1] / t_ref - 1) < 0.01)


@pytest.mark.parametrize("target", ["pair", "wall"])
@pytest.mark.parametrize("clip", [False, True])
def test_contact_duration(target, clip):
    """Duration within 0.5 %: at t_c/50 for e = 0.9; for e = 0.5 the half-step dashpot
    shortens the contact by 0.7-0.8 % at t_c/50 (first order, as in LIGGGHTS), so that case
    is held at t_c/100."""
    cn, _, t_ref = reference(target, 0.9, clip)
    tc = np.array([impact(target, cn, clip, ph)[1] for ph in PHASES])
    assert tc.mean() == pytest.approx(t_ref, rel=5e-3)
    cn, _, t_ref = reference(target, 0.5, clip)
    tc = np.array([impact(target, cn, clip, ph, n_sub=100)[1] for ph in PHASES])
    assert tc.mean() == pytest.approx(t_ref, rel=5e-3)


def test_restitution_error_is_first_order():
    """LIGGGHTS' velocity Verlet evaluates the dashpot with the half-step velocity: a
    first-order scheme for damped contacts.  Halving dt halves the error of one impact."""
    cn = damping_for_restitution_kg_s(0.5, KN_N_M, MASS_KG / 2)
    e_ref = restitution_coefficient(KN_N_M, cn, MASS_KG / 2)
    t_ref = damped_contact_time_s(KN_N_M, cn, MASS_KG / 2)
    runs = [impact("pair", cn, False, 0.3, n_sub=n) for n in (100, 200, 400)]
    for err in ([abs(e / e_ref - 1) for e, _ in runs], [abs(t / t_ref - 1) for _, t in runs]):
        for coarse, fine in zip(err, err[1:]):
            assert 1.6 < coarse / fine < 2.5


def test_undamped_duration_is_textbook():
    e, tc = impact("pair", 0.0, False, 0.5)
    assert e == pytest.approx(1.0, abs=1e-3)
    assert tc == pytest.approx(contact_time_s(KN_N_M, MASS_KG / 2), rel=5e-3)
