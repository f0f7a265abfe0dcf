"""Rolling resistance (LIGGGHTS rolling_friction epsd2) in our engine: the sub-model on hand-
computed numbers, the scene field and its default, the dt bound of the rolling spring, and the
API's refusal of contact fields it does not know."""
import math

import numpy as np
import pytest

from engine import kernels as K
from engine.api import InputError, run_particles
from engine.system import ContactLaw
from geometry.pile import Segment
from scene.derived import contact_mode_bounds_s, leapfrog_dt_bound_s, rolling_friction
from scene.load import SceneError, load_scene

LAW = {"kn_N_m": 1000.0, "kt_N_m": 400.0, "cn_kg_s": 0.0, "ct_kg_s": 0.0, "friction": 0.5}
BASE = [Segment("base", -1.0, 0.0, 1.0, 0.0, (0.0, 1.0), False)]


def packed(**kw):
    return ContactLaw.from_scene(dict(LAW, **kw)).packed(True)


def test_epsd2_torque_is_the_spring_increment_below_the_cap():
    law = packed(rolling_friction=0.1)
    # kr = kt r_eff^2 = 400 * 1e-6; increment kr w dt = 4e-4 * 2 * 1e-5 = 8e-9 N m
    m = K.rolling_epsd2_Nm(1e-9, 2.0, 1.0, 1e-3, law, 1e-5)
    assert m == pytest.approx(1e-9 + 8e-9, rel=1e-14)


def test_epsd2_torque_is_capped_at_mu_r_r_eff_fn_with_its_sign():
    law = packed(rolling_friction=0.1)
    # cap mu_r r_eff |Fn| = 0.1 * 1e-3 * 0.02 = 2e-6 N m
    assert K.rolling_epsd2_Nm(5e-6, 1.0, 0.02, 1e-3, law, 1e-5) == pytest.approx(2e-6, rel=1e-14)
    assert K.rolling_epsd2_Nm(-5e-6, -1.0, -0.02, 1e-3, law, 1e-5) == pytest.approx(-2e-6,
                                                                                   rel=1e-14)


def test_rolling_friction_defaults_to_zero_and_packs_in_its_column():
    assert rolling_friction(LAW) == 0.0
    assert ContactLaw.from_scene(LAW).packed(False)[K.LAW_MU_R] == 0.0
    assert packed(rolling_friction=0.25)[K.LAW_MU_R] == 0.25
    assert not K.rolling_on(ContactLaw.from_scene(LAW).packed(False))


def test_scene_takes_rolling_friction_and_refuses_a_negative_one():
    s = load_scene("config/scenes/smoke_mono.yaml",
                   {"contact.particle_wall.rolling_friction": 0.2})
    assert s["contact"]["particle_wall"]["rolling_friction"] == 0.2
    with pytest.raises(SceneError, match="rolling_friction"):
        load_scene("config/scenes/smoke_mono.yaml",
                   {"contact.particle_particle.rolling_friction": -0.1})


def one_particle(r=1e-3, m=1e-5, vx=0.0, w=0.0):
    return {"x_m": [0.0], "z_m": [r - 1e-7], "vx_m_s": [vx], "vz_m_s": [0.0],
            "omega_y_rad_s": [w], "radius_m": [r], "mass_kg": [m]}


def test_run_particles_refuses_a_contact_field_it_does_not_know():
    contact = {"particle_particle": dict(LAW), "particle_wall": dict(LAW, rolling_fricton=0.1)}
    with pytest.raises(InputError, match="rolling_fricton is not a contact field"):
        run_particles(one_particle(), BASE, contact, "disc", 9.81, 1e-6, 1e-5, 1e-5)
    contact = {"particle_particle": LAW, "particle_wall": LAW, "cohesion": {}}
    with pytest.raises(InputError, match="contact.cohesion is not a contact field"):
        run_particles(one_particle(), BASE, contact, "disc", 9.81, 1e-6, 1e-5, 1e-5)


def test_wall_tangential_and_rolling_bound_is_the_stiffest_coupled_mode():
    m, kappa, kt = 1e-5, 0.4, 400.0
    pw = dict(LAW, rolling_friction=0.1)
    b = contact_mode_bounds_s(m, kappa, pw=pw)
    assert "particle-wall tangential" not in b
    # undamped: 2 / sqrt(largest eigenvalue of M^-1 K), M = m diag(1, kappa),
    # K = kt [[1, 1], [1, 2]] in (x, r theta)
    lam = max(np.linalg.eigvals(np.linalg.solve(np.diag([m, kappa * m]),
                                                kt * np.array([[1.0, 1.0], [1.0, 2.0]]))))
    assert b["particle-wall tangential and rolling"] == pytest.approx(2 / math.sqrt(lam),
                                                                      rel=1e-12)
    # stiffer than the tangential mode alone (kt / m_t, m_t = m kappa / (1 + kappa))
    assert b["particle-wall tangential and rolling"] < leapfrog_dt_bound_s(
        kt, 0.0, m * kappa / (1 + kappa))


def test_wall_mode_with_rolling_off_is_the_tangential_bound_unchanged():
    m, kappa = 1e-5, 0.4
    pw = dict(LAW, ct_kg_s=0.05)
    assert contact_mode_bounds_s(m, kappa, pw=pw)["particle-wall tangential"] == \
        leapfrog_dt_bound_s(400.0, 0.05, m * kappa / 1.4)


def test_pair_rolling_bound_is_the_relative_rotation_of_two_equal_particles():
    m, kappa, kt = 1e-5, 0.5, 400.0
    b = contact_mode_bounds_s(m, kappa, pp=dict(LAW, rolling_friction=0.1))
    # kr = kt (r/2)^2 on the relative rotation, inertia I/2 = kappa m r^2 / 2
    assert b["particle-particle rolling"] == pytest.approx(2 / math.sqrt(kt / (2 * kappa * m)),
                                                           rel=1e-12)
    assert "particle-particle rolling" not in contact_mode_bounds_s(m, kappa, pp=LAW)


def test_run_particles_refuses_dt_above_the_rolling_bound():
    stiff_roll = dict(LAW, kn_N_m=1.0, kt_N_m=400.0, rolling_friction=0.1)
    contact = {"particle_particle": stiff_roll, "particle_wall": stiff_roll}
    bound = min(contact_mode_bounds_s(1e-5, 0.5, pw=stiff_roll).values())
    with pytest.raises(InputError, match="particle-wall tangential and rolling"):
        run_particles(one_particle(), BASE, contact, "disc", 9.81, 1.01 * bound, 1e-3, 1e-3)
