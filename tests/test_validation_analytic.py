"""validation.analytic and validation.reference_ode against independent calculations:
hand-computed values, the literature's formula, and scipy solve_ivp of the contact ODE."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from scene.derived import (damped_contact_time_s, restitution_coefficient, sphere_mass_kg)
from validation import analytic as A
from validation import reference_ode as ode

KN = 1471.47
M = sphere_mass_kg(1.4e-3, 2500.0)
R = 0.7e-3


def damping(zeta, m_eff):
    return 2.0 * zeta * math.sqrt(KN * m_eff)


def solve_normal_impact(k, c, m, v0, clip):
    """Independent solve_ivp of m d'' = -(k d + c d') from touch until the force (clipped) or
    the overlap (unclipped) returns to zero: (restitution, duration)."""
    def rhs(t, y):
        return [y[1], -(k * y[0] + c * y[1]) / m]

    def end(t, y):
        return (k * y[0] + c * y[1]) if clip else y[0]
    end.terminal, end.direction = True, -1
    w0 = math.sqrt(k / m)
    sol = solve_ivp(rhs, (0, 100 / w0), [0.0, v0], method="DOP853", rtol=1e-12,
                    atol=[1e-20, 1e-17], events=end)
    t_end = sol.t_events[0][0]
    return -sol.y_events[0][0][1] / v0, t_end


# ---------------------------------------------------------------- hand-computed values

def test_critical_damping_clipped_values_by_hand():
    # zeta = 1: d = v0 t exp(-w t), F = 0 at w t = 2, e = exp(-2)
    m = M / 2
    c = damping(1.0, m)
    w0 = math.sqrt(KN / m)
    assert A.clipped_contact_time_s(KN, c, m) == pytest.approx(2.0 / w0, rel=1e-12)
    assert A.clipped_restitution_coefficient(KN, c, m) == pytest.approx(math.exp(-2), rel=1e-12)
    # either side of the series band joins continuously
    for z in (1 - 1e-6, 1 + 1e-6):
        assert A.clipped_restitution_of_damping_ratio(z) == pytest.approx(math.exp(-2), rel=1e-5)


def test_undamped_limits_by_hand():
    assert A.clipped_contact_time_s(KN, 0.0, M) == pytest.approx(math.pi * math.sqrt(M / KN))
    assert A.clipped_restitution_coefficient(KN, 0.0, M) == 1.0
    assert A.clipped_separation_time_s(KN, 0.0, M) == A.clipped_contact_time_s(KN, 0.0, M)


def test_stiffness_ratio_and_rolling_fractions_by_hand():
    assert A.matched_tangential_stiffness_N_m(7.0, 0.4) == pytest.approx(2.0)
    assert A.matched_tangential_stiffness_N_m(3.0, 0.5) == pytest.approx(1.0)
    assert A.rolling_speed_m_s(7.0, 0.0, 1.0, 0.4) == pytest.approx(5.0)
    assert A.rolling_speed_m_s(3.0, 0.0, 1.0, 0.5) == pytest.approx(2.0)
    # backspin omega0 = -v0 / R on a sphere: (v0 - 0.4 v0) / 1.4
    assert A.rolling_speed_m_s(1.4, -1.4, 1.0, 0.4) == pytest.approx(0.6)
    assert A.time_to_rolling_s(1.4, 0.0, 1.0, 0.4, 0.5, 10.0) == pytest.approx(0.08)
    assert A.sticking_limit_slip_ratio(0.3, 0.4) == pytest.approx(1.05)
    assert A.gross_sliding_limit_slip_ratio(0.3, 2.0, 1.0, 0.4) == pytest.approx(0.3 * 5.0)
    assert A.gross_sliding_limit_slip_ratio(0.3, 7.0, 1.0, 0.4) == pytest.approx(0.3 * 7.0)


def test_oblique_closed_forms_by_hand():
    # sticking, sphere: u0 = 1 reverses; dvt = -2 * 0.4/1.4; omega from I domega = -R m dvt
    st = A.wall_impact_sticking(1.0, 1.0, 0.0, 2.0, 0.4)
    assert st["vt_m_s"] == pytest.approx(1.0 - 0.8 / 1.4)
    assert st["omega_y_rad_s"] == pytest.approx((0.8 / 1.4) / (0.4 * 2.0))
    assert st["vt_m_s"] - 2.0 * st["omega_y_rad_s"] == pytest.approx(-1.0)
    # gross sliding, e = 0.5, mu = 0.2, vn0 = 1: dvt = -0.3
    gs = A.wall_impact_gross_sliding(1.0, 2.0, 0.0, 1.0, 0.4, 0.2, 0.5)
    assert gs["vt_m_s"] == pytest.approx(1.7)
    assert gs["omega_y_rad_s"] == pytest.approx(0.3 / 0.4)
    assert gs["vn_m_s"] == pytest.approx(0.5)
    assert A.rebound_angle_deg(1.0, 1.0) == pytest.approx(45.0)
    assert A.tangential_restitution(2.0, -1.0) == pytest.approx(0.5)


def test_lagged_dashpot_mass_by_hand():
    assert A.lagged_dashpot_mass_kg(1.0, 0.2, 0.1) == pytest.approx(0.99)


# ---------------------------------------------------------------- normal impact vs ODE

@pytest.mark.parametrize("zeta", [0.02, 0.2, 0.5, 0.7, 0.95, 1.0, 1.3, 3.0, 9.69, 34.2])
def test_clipped_law_matches_solve_ivp(zeta):
    m = M / 2
    c = damping(zeta, m)
    e, t = solve_normal_impact(KN, c, m, 0.02, clip=True)
    assert A.clipped_restitution_coefficient(KN, c, m) == pytest.approx(e, rel=1e-7)
    assert A.clipped_contact_time_s(KN, c, m) == pytest.approx(t, rel=1e-7)


@pytest.mark.parametrize("zeta", [0.02, 0.2, 0.5, 0.7, 0.9])
def test_textbook_unclipped_law_matches_solve_ivp(zeta):
    c = damping(zeta, M)
    e, t = solve_normal_impact(KN, c, M, 0.02, clip=False)
    assert restitution_coefficient(KN, c, M) == pytest.approx(e, rel=1e-7)
    assert damped_contact_time_s(KN, c, M) == pytest.approx(t, rel=1e-7)
    assert A.normal_restitution(KN, c, M, clip=False) == restitution_coefficient(KN, c, M)


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.6, 0.7])
def test_clipped_law_matches_schwager_poeschel(zeta):
    """Schwager & Poeschel (2007): e = exp(-b/w [pi - arctan(2 b w / (w^2 - b^2))]) for
    b < w0 / sqrt(2), with b = zeta w0 and w = sqrt(w0^2 - b^2)."""
    w0 = 1.0
    b = zeta * w0
    w = math.sqrt(w0 ** 2 - b ** 2)
    e_sp = math.exp(-b / w * (math.pi - math.atan(2 * b * w / (w ** 2 - b ** 2))))
    assert A.clipped_restitution_of_damping_ratio(zeta) == pytest.approx(e_sp, rel=1e-12)


def test_clipped_geometric_separation_matches_solve_ivp():
    """After F = 0 the particles fly apart at e v0; the overlap left, (c/k) e v0, closes after c/k."""
    m = M
    c = damping(0.4, m)
    e, t = solve_normal_impact(KN, c, m, 0.02, clip=True)
    assert A.clipped_separation_time_s(KN, c, m) == pytest.approx(t + c / KN, rel=1e-12)


@pytest.mark.parametrize("e", [0.05, 0.1, 0.135, 0.3, 0.9, 0.999])
def test_damping_for_restitution_inverts_both_laws(e):
    for clip in (True, False):
        c = A.damping_for_restitution_kg_s(e, KN, M, clip)
        assert A.normal_restitution(KN, c, M, clip) == pytest.approx(e, rel=1e-10)


@pytest.mark.parametrize("zeta", [1.5, 9.69, 34.2])
def test_unclipped_overdamped_overlap_matches_solve_ivp(zeta):
    m = M
    c = damping(zeta, m)
    w0 = math.sqrt(KN / m)
    ts = np.array([0.1, 1.0, 5.0, 20.0]) / w0
    sol = solve_ivp(lambda t, y: [y[1], -(KN * y[0] + c * y[1]) / m], (0, ts[-1]), [0.0, 0.02],
                    method="Radau", rtol=1e-11, atol=[1e-20, 1e-16], t_eval=ts)
    for t, d in zip(ts, sol.y[0]):
        assert d > 0
        assert A.overdamped_unclipped_overlap_m(KN, c, m, 0.02, t) == pytest.approx(d, rel=1e-7)


def test_reference_ode_normal_impact_matches_closed_form():
    for zeta in (0.1, 0.8, 2.0):
        c = damping(zeta, M)
        e, t = ode.normal_impact(KN, c, M, 0.02, clip=True)
        assert e == pytest.approx(A.clipped_restitution_coefficient(KN, c, M), rel=1e-9)
        assert t == pytest.approx(A.clipped_contact_time_s(KN, c, M), rel=1e-9)


# ---------------------------------------------------------------- oblique impact vs ODE

def oblique(angle_deg, kt, mu=0.3, kappa=0.4, lever="rigid", cn=0.0):
    v = 0.02
    vn, vt = v * math.cos(math.radians(angle_deg)), v * math.sin(math.radians(angle_deg))
    r = ode.wall_impact(KN, kt, cn, 0.0, mu, M, kappa * M * R * R, R, vn, vt, 0.0, lever=lever)
    return vn, vt, r


@pytest.mark.parametrize("angle", [2.0, 20.0, 40.0, 46.0])
def test_sticking_closed_form_matches_ode(angle):
    kt = A.matched_tangential_stiffness_N_m(KN, 0.4)
    vn, vt, r = oblique(angle, kt)
    assert vt / vn <= A.sticking_limit_slip_ratio(0.3, 0.4)
    # sticks throughout (round-off may flag a slide in the last instant, where F_n -> 0)
    assert r["phases"][0][0] == "stick"
    assert all(t0 > (1 - 1e-6) * r["contact_time_s"] for _, t0 in r["phases"][1:])
    st = A.wall_impact_sticking(vn, vt, 0.0, R, 0.4)
    assert r["vt_m_s"] == pytest.approx(st["vt_m_s"], rel=1e-8)
    assert r["omega_y_rad_s"] == pytest.approx(st["omega_y_rad_s"], rel=1e-8)
    assert r["vn_m_s"] == pytest.approx(vn, rel=1e-9)


@pytest.mark.parametrize("kt_ratio,angle", [(2 / 7, 50.0), (2 / 7, 85.0), (0.5, 57.0),
                                            (0.5, 80.0), (0.2, 75.0)])
def test_gross_sliding_closed_form_matches_ode(kt_ratio, angle):
    kt = kt_ratio * KN
    vn, vt, r = oblique(angle, kt)
    assert vt / vn >= A.gross_sliding_limit_slip_ratio(0.3, KN, kt, 0.4)
    gs = A.wall_impact_gross_sliding(vn, vt, 0.0, R, 0.4, 0.3, 1.0)
    assert r["vt_m_s"] == pytest.approx(gs["vt_m_s"], rel=1e-8)
    assert r["omega_y_rad_s"] == pytest.approx(gs["omega_y_rad_s"], rel=1e-8)


def test_partial_slip_below_the_gross_sliding_limit_differs_from_it():
    """Between the limits the ODE sticks part of the time: less tangential impulse than gross
    sliding, which is why the cases use the ODE there."""
    kt = 0.5 * KN
    vn, vt, r = oblique(45.0, kt)
    assert "stick" in [p[0] for p in r["phases"]]
    gs = A.wall_impact_gross_sliding(vn, vt, 0.0, R, 0.4, 0.3, 1.0)
    assert abs(r["vt_m_s"] - gs["vt_m_s"]) > 1e-2 * vt


def test_ode_conserves_energy_when_sticking_elastically():
    kt = A.matched_tangential_stiffness_N_m(KN, 0.4)
    vn, vt, r = oblique(30.0, kt)
    I = 0.4 * M * R * R
    ke0 = A.kinetic_energy_J(M, I, vt, vn, 0.0)
    ke1 = A.kinetic_energy_J(M, I, r["vt_m_s"], r["vn_m_s"], r["omega_y_rad_s"])
    assert ke1 == pytest.approx(ke0, rel=1e-9)


def test_ode_contact_radius_lever_differs_by_order_overlap_over_radius():
    kt = A.matched_tangential_stiffness_N_m(KN, 0.4)
    _, _, rigid = oblique(30.0, kt)
    _, _, soft = oblique(30.0, kt, lever="contact radius")
    d_max = 0.02 * math.cos(math.radians(30.0)) / math.sqrt(KN / M)
    rel = abs(soft["omega_y_rad_s"] / rigid["omega_y_rad_s"] - 1)
    assert 0 < rel < d_max / R


def test_ode_frictionless_impact_keeps_tangential_motion():
    r = ode.wall_impact(KN, 0.5 * KN, damping(0.3, M), 0.0, 0.0, M, 0.4 * M * R * R, R, 0.02,
                        0.01, 0.0)
    assert r["vt_m_s"] == pytest.approx(0.01, rel=1e-12)
    assert r["omega_y_rad_s"] == pytest.approx(0.0, abs=1e-9)
    assert r["vn_m_s"] / 0.02 == pytest.approx(A.clipped_restitution_coefficient(
        KN, damping(0.3, M), M), rel=1e-8)


def test_spin_enters_through_the_contact_point_slip():
    """A backspinning particle falling straight down is the oblique impact with the same slip."""
    kt = 0.5 * KN
    vn = 0.02
    a = ode.wall_impact(KN, kt, 0.0, 0.0, 0.3, M, 0.4 * M * R * R, R, vn, 0.0, -0.01 / R,
                        lever="rigid")
    b = ode.wall_impact(KN, kt, 0.0, 0.0, 0.3, M, 0.4 * M * R * R, R, vn, 0.01, 0.0,
                        lever="rigid")
    u_a = a["vt_m_s"] - R * a["omega_y_rad_s"]
    u_b = b["vt_m_s"] - R * b["omega_y_rad_s"]
    assert u_a == pytest.approx(u_b, rel=1e-6)


# ---------------------------------------------------------------- sliding to rolling vs ODE

@pytest.mark.parametrize("kappa", [0.4, 0.5])
def test_rolling_speed_matches_solve_ivp_of_coulomb_sliding(kappa):
    """Rigid particle sliding on a plane: m v' = -mu m g, I w' = R mu m g until v = R w."""
    mu, g, v0 = 0.3, 9.8, 0.05

    def rhs(t, y):
        return [-mu * g, mu * g / (kappa * R)]

    def rolls(t, y):
        return y[0] - R * y[1]
    rolls.terminal = True
    sol = solve_ivp(rhs, (0, 1.0), [v0, 0.0], events=rolls, rtol=1e-12, atol=1e-15)
    assert A.rolling_speed_m_s(v0, 0.0, R, kappa) == pytest.approx(sol.y_events[0][0][0],
                                                                     rel=1e-10)
    assert A.time_to_rolling_s(v0, 0.0, R, kappa, mu, g) == pytest.approx(sol.t_events[0][0],
                                                                          rel=1e-10)
