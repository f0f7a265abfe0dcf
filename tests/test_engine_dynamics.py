"""Our engine's integrator and contact law on cases with exact answers (engine.api)."""
import math

import numpy as np
import pytest

from engine.api import InputError, SimulationFailure, run_particles, stability_bounds_s
from engine.system import ContactLaw
from geometry.pile import Segment
from scene.derived import (INERTIA_FACTOR, contact_time_s, damping_for_restitution_kg_s,
                           leapfrog_dt_bound_s)

MASS_KG = 3.5914e-6
RADIUS_M = 0.7e-3
KN_N_M = 1471.47
G = 9.8
BASE = Segment("base", -0.05, 0.0, 0.05, 0.0, (0.0, 1.0), False)


def law(kn=KN_N_M, cn=0.0, kt=0.0, ct=0.0, mu=0.0):
    return dict(kn_N_m=kn, kt_N_m=kt, cn_kg_s=cn, ct_kg_s=ct, friction=mu)


def one(x=0.0, z=0.0, vx=0.0, vz=0.0, w=0.0, r=RADIUS_M, m=MASS_KG):
    return dict(x_m=[x], z_m=[z], vx_m_s=[vx], vz_m_s=[vz], omega_y_rad_s=[w], radius_m=[r],
                mass_kg=[m])


@pytest.mark.parametrize("inertia, ratio", [("sphere", 5 / 7), ("disc", 2 / 3)])
def test_sliding_particle_ends_rolling(inertia, ratio):
    """A particle launched sliding without spin on a frictional base rolls at v0/(1 + kappa)
    (angular momentum about the contact line is conserved)."""
    v0 = 0.2
    kt = 2 / 7 * KN_N_M
    kappa = INERTIA_FACTOR[inertia]
    m_t = MASS_KG * kappa / (1 + kappa)
    pw = law(cn=damping_for_restitution_kg_s(0.3, KN_N_M, MASS_KG), kt=kt,
             ct=damping_for_restitution_kg_s(0.3, kt, m_t), mu=0.4)
    contact = {"particle_particle": law(), "particle_wall": pw}
    rest = RADIUS_M - MASS_KG * G / KN_N_M          # start at the resting overlap
    dt = contact_time_s(KN_N_M, MASS_KG) / 50
    out = run_particles(one(z=rest, vx=v0), [BASE], contact, inertia, G, dt, 0.12, 0.01)
    vx, w = out["vx_m_s"][:, 0], out["omega_y_rad_s"][:, 0]
    # sliding lasts v0 kappa / ((1 + kappa) mu g) ~ 15 ms; the last records roll
    assert vx[-1] == pytest.approx(ratio * v0, rel=1e-3)
    assert vx[-2] == pytest.approx(ratio * v0, rel=1e-3)
    assert w[-1] * RADIUS_M == pytest.approx(vx[-1], rel=1e-3)


def test_frictionless_elastic_collisions_conserve_energy_to_second_order():
    """Undamped frictionless pair impacts: the energy after contact differs from before by at
    most O(dt^2) (velocity Verlet; observed O(dt^3) for a linear spring)."""
    v0 = 0.1
    contact = {"particle_particle": law(), "particle_wall": law()}
    tc = contact_time_s(KN_N_M, MASS_KG / 2)
    errors = []
    for n_sub in (25, 50, 100):
        dt = tc / n_sub
        worst = 0.0
        for phase in (0.125, 0.375, 0.625, 0.875):
            gap = v0 * (10 + phase) * dt
            p = dict(x_m=[-RADIUS_M - gap, RADIUS_M + gap], z_m=[0.0, 0.0001],
                     vx_m_s=[v0, -v0], vz_m_s=[0.0, 0.0], omega_y_rad_s=[0.0, 0.0],
                     radius_m=[RADIUS_M] * 2, mass_kg=[MASS_KG] * 2)
            out = run_particles(p, [], contact, "sphere", 0.0, dt, 2 * tc, tc)
            ke = 0.5 * MASS_KG * (out["vx_m_s"] ** 2 + out["vz_m_s"] ** 2).sum(axis=1)
            worst = max(worst, abs(ke[-1] / ke[0] - 1))
        errors.append(worst)
    assert errors[1] < 1e-4
    for coarse, fine in zip(errors, errors[1:]):
        assert coarse / fine > 4.0 * 0.9


def resting_oscillation(dt, cn, t_end):
    """A particle pressed into the base, released: z(t) while it never leaves the base."""
    contact = {"particle_particle": law(), "particle_wall": law(cn=cn)}
    z_eq = RADIUS_M - MASS_KG * G / KN_N_M
    amplitude = 0.5 * MASS_KG * G / KN_N_M
    out = run_particles(one(z=z_eq - amplitude), [BASE], contact, "disc", G, dt, t_end, t_end)
    return out["z_m"][-1, 0], out["t_s"][-1], z_eq, amplitude


def test_integrator_is_second_order_undamped():
    w0 = math.sqrt(KN_N_M / MASS_KG)
    period = 2 * math.pi / w0
    t_end = 3.3 * period
    errs = []
    for n in (20, 40, 80, 160):
        z, t, z_eq, a = resting_oscillation(period / n, 0.0, t_end)
        errs.append(abs(z - (z_eq - a * math.cos(w0 * t))) / a)
    orders = [math.log2(c / f) for c, f in zip(errs, errs[1:])]
    assert all(abs(p - 2.0) < 0.1 for p in orders), orders


def test_integrator_is_first_order_with_dashpot():
    """The dashpot sees the half-step velocity (LIGGGHTS' scheme): first order."""
    w0 = math.sqrt(KN_N_M / MASS_KG)
    zeta = 0.1
    cn = 2 * zeta * math.sqrt(KN_N_M * MASS_KG)
    wd = w0 * math.sqrt(1 - zeta ** 2)
    t_end = 2.3 * 2 * math.pi / wd
    errs = []
    for n in (80, 160, 320, 640):
        z, t, z_eq, a = resting_oscillation(2 * math.pi / w0 / n, cn, t_end)
        # released from rest at -a: exact damped solution
        exact = z_eq - a * math.exp(-zeta * w0 * t) * (
            math.cos(wd * t) + zeta * w0 / wd * math.sin(wd * t))
        errs.append(abs(z - exact) / a)
    orders = [math.log2(c / f) for c, f in zip(errs, errs[1:])]
    assert all(abs(p - 1.0) < 0.15 for p in orders), orders


def block(nx, nz, spacing, z0, jitter_seed=4):
    rng = np.random.default_rng(jitter_seed)
    xs, zs = np.meshgrid((np.arange(nx) - (nx - 1) / 2) * spacing, z0 + np.arange(nz) * spacing)
    n = xs.size
    return dict(x_m=xs.ravel() + rng.uniform(-1e-5, 1e-5, n), z_m=zs.ravel(),
                vx_m_s=np.zeros(n), vz_m_s=np.zeros(n), omega_y_rad_s=np.zeros(n),
                radius_m=np.full(n, RADIUS_M), mass_kg=np.full(n, MASS_KG))


def settling_contact(mu_pw=0.5):
    cn_pp = damping_for_restitution_kg_s(0.2, KN_N_M, MASS_KG / 2)
    cn_pw = damping_for_restitution_kg_s(0.2, KN_N_M, MASS_KG)
    return {"particle_particle": law(cn=cn_pp, kt=KN_N_M / 2, mu=0.5),
            "particle_wall": law(cn=cn_pw, kt=KN_N_M / 2, mu=mu_pw)}


def box_walls(half_width_m, height_m):
    return [BASE,
            Segment("left", -half_width_m, 0.0, -half_width_m, height_m, (1.0, 0.0), False),
            Segment("right", half_width_m, 0.0, half_width_m, height_m, (-1.0, 0.0), False)]


# A box at rest: the walls' vertical forces add up to the weight to rounding.  The momentum
# rate of the settling decays with the slowest damped mode (restitution 0.2: zeta = 0.46); by
# 0.4 s it is below 1e-15 of the weight (measured at every 0.1 s record: 1e-1, 1e-7, 5e-14, then
# 2e-16 from 0.4 s on), so at 0.6 s what is left is the rounding of a sum of ~60 wall forces
# (~60 eps = 1.3e-14).  Tolerance 1e-12.
BOX_BALANCE_TOLERANCE = 1e-12


@pytest.mark.parametrize("mu_pw", [0.0, 0.5])
def test_settled_box_carries_its_weight(mu_pw):
    """30 particles dropped into a box settle; frictionless walls: the base carries the whole
    weight; frictional walls: base plus side-wall friction carry it, each wall's friction within
    Coulomb's cap (|fz| <= mu |fx|) and their share positive (measured 2.7 % here)."""
    p = block(6, 5, 1.5e-3, 1.0e-3)
    dt = contact_time_s(KN_N_M, MASS_KG / 2) / 50
    walls = box_walls(4.6e-3, 0.02)
    out = run_particles(p, walls, settling_contact(mu_pw), "sphere", G, dt, 0.6, 0.1)
    ke = 0.5 * MASS_KG * (out["vx_m_s"][-1] ** 2 + out["vz_m_s"][-1] ** 2)
    assert ke.mean() < 1e-20                 # measured 1e-32 (frictionless), 2e-22 (friction)
    weight = MASS_KG * G * len(p["x_m"])
    fx, fz = out["wall_force_N"][-1, :, 0], out["wall_force_N"][-1, :, 1]   # on each wall
    assert -fz.sum() == pytest.approx(weight, rel=BOX_BALANCE_TOLERANCE)
    if mu_pw == 0.0:
        assert -fz[0] == pytest.approx(weight, rel=BOX_BALANCE_TOLERANCE)
        assert np.abs(fz[1:]).max() < BOX_BALANCE_TOLERANCE * weight  # no friction, no grip
        assert out["wall_fn_N"][-1].sum() > weight      # side walls push sideways too
    else:
        assert (np.abs(fz[1:]) <= mu_pw * np.abs(fx[1:]) * (1 + 1e-12)).all()
        side_share = -fz[1:].sum() / weight
        assert 1e-3 < side_share <= mu_pw * np.abs(fx[1:]).sum() / weight


def test_runs_are_bit_identical():
    p = block(8, 6, 1.5e-3, 1.0e-3)
    dt = contact_time_s(KN_N_M, MASS_KG / 2) / 50
    a = run_particles(p, [BASE], settling_contact(), "disc", G, dt, 0.05, 0.01)
    b = run_particles(p, [BASE], settling_contact(), "disc", G, dt, 0.05, 0.01)
    for key in ("x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s", "wall_fn_N"):
        assert np.array_equal(a[key], b[key]), key
        assert a[key].shape == (6, 48)


def test_records_keep_input_order_and_cadence():
    p = block(4, 3, 1.5e-3, 1.0e-3)
    dt = contact_time_s(KN_N_M, MASS_KG / 2) / 50
    out = run_particles(p, [BASE], settling_contact(), "sphere", G, dt, 0.02, 0.005)
    assert out["t_s"] == pytest.approx([0.0, 0.005, 0.01, 0.015, 0.02], abs=dt)
    assert np.array_equal(out["x_m"][0], p["x_m"])
    # free fall before any contact: z = z0 - g t^2 / 2 exactly for velocity Verlet
    k = 1
    t = out["t_s"][k]
    assert out["z_m"][k][-1] == pytest.approx(p["z_m"][-1] - 0.5 * G * t * t, rel=1e-12)


def test_dt_above_stability_bound_is_refused():
    contact = settling_contact()
    pp = ContactLaw.from_scene(contact["particle_particle"])
    pw = ContactLaw.from_scene(contact["particle_wall"])
    bounds = stability_bounds_s(np.array([MASS_KG]), "sphere", contact, True, True)
    bound = min(bounds.values())
    m_t = MASS_KG * 0.4 / 1.4
    assert bound == pytest.approx(min(
        leapfrog_dt_bound_s(pp.kn_N_m, pp.cn_kg_s, MASS_KG / 2),
        leapfrog_dt_bound_s(pp.kt_N_m, pp.ct_kg_s, m_t / 2),
        leapfrog_dt_bound_s(pw.kn_N_m, pw.cn_kg_s, MASS_KG),
        leapfrog_dt_bound_s(pw.kt_N_m, pw.ct_kg_s, m_t)), rel=1e-12)
    p = block(2, 1, 1.5e-3, 1.0e-3)
    with pytest.raises(InputError, match=f"{bound:.4g}"):
        run_particles(p, [BASE], contact, "sphere", G, 1.01 * bound, 0.01, 0.01)
    # just below the bound it runs
    run_particles(p, [BASE], contact, "sphere", G, 0.99 * bound, 1e-4, 1e-4)


def test_blow_up_stops_the_run_with_diagnostics():
    """A particle fired into the base at 30 m/s overlaps by more than 0.3 radius."""
    contact = {"particle_particle": law(), "particle_wall": law()}
    dt = contact_time_s(KN_N_M, MASS_KG) / 50
    p = one(z=RADIUS_M * 1.01, vz=-30.0)
    p["id"] = [7]
    with pytest.raises(SimulationFailure) as info:
        run_particles(p, [BASE], contact, "sphere", 0.0, dt, 0.01, 0.01)
    d = info.value.diagnostics
    assert d["kind"] == "overlap" and d["particle_ids"] == [7]
    assert d["step"] > 0 and d["t_s"] == pytest.approx(d["step"] * dt)


def test_energy_from_nowhere_stops_the_run_with_diagnostics():
    """The energy detector (engine.system: kinetic energy above ENERGY_GROWTH_FACTOR times the
    energy put in) on a case with a known energy budget: a particle released at rest 10 mm above
    the base falls freely for 200 steps (velocity Verlet's free fall is exact: kinetic energy =
    gravity's work, the energy put in, checked to 1e-9); its speed is then scaled, as an instability would, so that its
    kinetic energy is 1.9x (runs on) or 2.1x (stopped at the next check) the energy put in."""
    from engine.api import gravity_vector
    from engine.system import ENERGY_GROWTH_FACTOR, System, WallSchedule
    from engine import kernels as K
    pp = pw = ContactLaw.from_scene(law())
    dt = 1e-5

    def falling(boost):
        s = System([0.0], [0.01], [0.0], [0.0], [0.0], [RADIUS_M], [MASS_KG], [5], 0.4,
                   [BASE], WallSchedule.static(1), pp, pw, True, gravity_vector(G), dt)
        s.advance(200)
        energy_in = s.gravity_work()
        assert s.kinetic_energy() == pytest.approx(energy_in, rel=1e-9)
        s.P[:, K.VZ] *= math.sqrt(boost)
        s.advance(1)
        return s

    assert ENERGY_GROWTH_FACTOR == 2.0
    falling(1.9)
    with pytest.raises(SimulationFailure, match="kinetic energy .* exceeds the energy put in") as info:
        falling(2.1)
    d = info.value.diagnostics
    assert d["kind"] == "energy" and d["particle_ids"] == [5] and d["step"] == 201
    assert d["kinetic_energy_J"] > ENERGY_GROWTH_FACTOR * d["energy_in_J"] > 0


def test_bad_input_is_refused():
    contact = settling_contact()
    with pytest.raises(InputError, match="mass_kg"):
        p = one()
        del p["mass_kg"]
        run_particles(p, [BASE], contact, "sphere", G, 1e-6, 1e-5, 1e-5)
    with pytest.raises(InputError, match="inertia"):
        run_particles(one(z=0.01), [BASE], contact, "cube", G, 1e-6, 1e-5, 1e-5)
    with pytest.raises(InputError, match="particle_wall.friction"):
        bad = {"particle_particle": law(), "particle_wall": dict(law(), friction=-1.0)}
        run_particles(one(z=0.01), [BASE], bad, "sphere", G, 1e-6, 1e-5, 1e-5)


def test_coincident_particles_are_refused_at_setup():
    contact = {"particle_particle": law(), "particle_wall": law()}
    p = dict(x_m=[0.0, 0.0], z_m=[0.01, 0.01], vx_m_s=[0.0, 0.0], vz_m_s=[0.0, 0.0],
             omega_y_rad_s=[0.0, 0.0], radius_m=[RADIUS_M] * 2, mass_kg=[MASS_KG] * 2)
    with pytest.raises(SimulationFailure) as info:
        run_particles(p, [BASE], contact, "sphere", G, 1e-6, 1e-4, 1e-4)
    d = info.value.diagnostics
    assert d["kind"] == "overlap" and d["step"] == 0 and sorted(d["particle_ids"]) == [1, 2]


def test_non_finite_state_stops_the_run():
    contact = {"particle_particle": law(), "particle_wall": law()}
    p = one(z=0.01, vx=1e200)
    with pytest.raises(SimulationFailure) as info:
        run_particles(p, [BASE], contact, "sphere", G, 1e-6, 1e-4, 1e-4)
    d = info.value.diagnostics
    assert d["kind"] == "nan" and d["particle_ids"] == [1]
