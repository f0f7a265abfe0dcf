"""Clumps (scene particles.shape, scene/shapes.py): the shape field and its refusals, the
union's mass and inertia against closed forms, and the resolved scene's derived numbers."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from scene.load import load_resolved, load_scene  # noqa: E402
from scene.schema import SceneError  # noqa: E402
from scene.shapes import (PRESETS, ClumpShape, ShapeError, check_members,  # noqa: E402
                          members_of, union_moments)

SMOKE = ROOT / "config/scenes/smoke_mono.yaml"
# the quadrature's stated error bound (scene/shapes.py)
QUAD_TOL = 1e-5


def test_one_sphere_volume_and_inertia_match_the_closed_forms():
    v, cx, cz, i_y = union_moments([[0.3, -0.2, 2.0]])
    assert v == pytest.approx(4.0 / 3.0 * math.pi, rel=QUAD_TOL)
    assert (cx, cz) == pytest.approx((0.3, -0.2), abs=1e-9)
    assert i_y == pytest.approx(0.4 * v * 1.0, rel=QUAD_TOL)
    assert i_y == pytest.approx(0.4 * 4.0 / 3.0 * math.pi, rel=QUAD_TOL)


def test_two_disjoint_spheres_add_with_the_parallel_axis_term():
    # radii 0.5 and 0.25 at x = 0 and x = 2 (apart): V = sum, I = sum + m_a a^2 + m_b b^2
    v, cx, cz, i_y = union_moments([[0.0, 0.0, 1.0], [2.0, 0.0, 0.5]])
    va, vb = 4 / 3 * math.pi * 0.5 ** 3, 4 / 3 * math.pi * 0.25 ** 3
    x_c = 2.0 * vb / (va + vb)
    i_want = 0.4 * va * 0.25 + 0.4 * vb * 0.0625 + va * x_c ** 2 + vb * (2.0 - x_c) ** 2
    assert v == pytest.approx(va + vb, rel=QUAD_TOL)
    assert cx == pytest.approx(x_c, rel=QUAD_TOL)
    assert i_y == pytest.approx(i_want, rel=QUAD_TOL)


def test_overlapping_spheres_count_their_lens_once():
    # two unit-diameter spheres with centres 0.5 apart: V = 2 V_sphere - lens, the lens of two
    # spheres of radius R at distance s: pi (4R + s)(2R - s)^2 / 12
    R, s = 0.5, 0.5
    lens = math.pi * (4 * R + s) * (2 * R - s) ** 2 / 12
    v, *_ = union_moments(PRESETS["dimer"])
    assert v == pytest.approx(2 * 4 / 3 * math.pi * R ** 3 - lens, rel=QUAD_TOL)
    assert ClumpShape(PRESETS["dimer"]).volume_d3 == v


def test_clump_layout_is_recentred_on_the_union_centre_of_mass():
    c = ClumpShape([[0.0, 0.0, 1.0], [0.5, 0.0, 0.5]])
    v, cx, _, _ = union_moments([[0.0, 0.0, 1.0], [0.5, 0.0, 0.5]])
    assert c.members[:, 0] == pytest.approx([-cx, 0.5 - cx])
    assert 0 < cx < 0.25
    # and a single member is a sphere of diameter d: 2/5 m r^2
    one = ClumpShape([[0.0, 0.0, 1.0]])
    assert one.inertia_d5 == pytest.approx(0.4 * one.volume_d3 * 0.25, rel=QUAD_TOL)
    assert one.flat_contacts() == 1
    assert ClumpShape(PRESETS["dimer"]).flat_contacts() == 2


@pytest.mark.parametrize("members, words", [
    ([], "is empty"),
    ([[0, 0, 1], [0.4, 0, -1]], "diameter -1"),
    ([[0, 0, 1], [0.4, 0]], "three finite numbers"),
    ([[0, 0, 1], [0.4, 0, 1], [3.0, 0, 1]], "[2] does not overlap"),
    ([[0, 0, 1], [1.0, 0, 1]], "[1] does not overlap"),
    ([[0, 0, 1], [0, 0, 0.5]], "same centre"),
])
def test_bad_members_are_refused_in_one_line(members, words):
    with pytest.raises(ShapeError) as e:
        check_members(members)
    assert words in str(e.value) and "\n" not in str(e.value)


@pytest.mark.parametrize("shape, words", [
    ({"kind": "clump"}, "either members or a preset"),
    ({"kind": "clump", "preset": "hexagon"}, "preset must be one of"),
    ({"kind": "disc", "preset": "dimer"}, "a disc has no members"),
    ({"kind": "clump", "members": []}, "is empty"),
])
def test_bad_shapes_are_refused_by_the_scene(shape, words):
    with pytest.raises(SceneError) as e:
        load_scene(SMOKE, {"particles.shape": shape})
    assert words in str(e.value) and "\n" not in str(e.value)


@pytest.mark.parametrize("override, words", [
    ({"particles.inertia": "disc"}, "particles.inertia must be sphere"),
    ({"numerics.threads": 2}, "one thread"),
])
def test_what_clumps_do_not_support_is_refused(override, words):
    with pytest.raises(SceneError) as e:
        load_scene(SMOKE, {"particles.shape": {"kind": "clump", "preset": "dimer"},
                           "numerics.dt_s": 2e-7, **override})
    assert words in str(e.value)


def test_disc_scene_resolves_as_without_the_field():
    a = load_resolved(SMOKE)
    b = load_resolved(SMOKE, {"particles.shape": {"kind": "disc"}})
    assert a.clump is None and b.clump is None
    assert a.grain_extent_max_m == a.diameter_max_m
    assert dict(a.stability_bounds_s) == dict(b.stability_bounds_s)
    assert a.mass_min_kg == math.pi / 6 * a["particles"]["density_kg_m3"] * a.diameter_min_m ** 3
    assert members_of({"kind": "disc"}) is None


def test_clump_scene_derives_the_union_mass_and_its_bounds():
    rs = load_resolved(SMOKE, {"particles.shape": {"kind": "clump", "preset": "dimer"},
                               "numerics.dt_s": 2e-7})
    rho, d = rs["particles"]["density_kg_m3"], rs.diameter_min_m
    c = rs.clump
    assert rs.mass_min_kg == pytest.approx(rho * c.volume_d3 * d ** 3)
    assert rs.grain_extent_max_m == pytest.approx(1.5 * rs.diameter_max_m, rel=1e-6)
    # the normal modes: two members on the base press as two springs, m / 2
    pw = rs["contact"]["particle_wall"]
    from scene.derived import leapfrog_dt_bound_s
    assert rs.stability_bounds_s["particle-wall normal"] == pytest.approx(
        leapfrog_dt_bound_s(pw["kn_N_m"], pw["cn_kg_s"], rs.mass_min_kg / 2))
    with pytest.raises(SceneError, match="stability bound"):
        load_scene(SMOKE, {"particles.shape": {"kind": "clump", "preset": "dimer"}})


# -- the engine: rigid bodies -------------------------------------------------------------------

from engine.api import InputError, run_clumps  # noqa: E402
from validation import cases as C  # noqa: E402
from validation import clumps as CL  # noqa: E402
from validation import measure as M  # noqa: E402
from validation.analytic import collinear_union_moments  # noqa: E402
from validation.runners import ours  # noqa: E402


def test_collinear_closed_form_matches_the_quadrature():
    v, xc, i_y = collinear_union_moments([0.0, 0.5], [0.5, 0.25])
    vq, xq, zq, iq = union_moments([[0.0, 0.0, 1.0], [0.5, 0.0, 0.5]])
    assert vq == pytest.approx(v, rel=QUAD_TOL)
    assert xq == pytest.approx(xc, rel=QUAD_TOL)
    assert iq == pytest.approx(i_y, rel=QUAD_TOL)
    # one sphere: exactly 4/3 pi r^3 and 2/5 m r^2
    v1, _, i1 = collinear_union_moments([0.0], [1.0])
    assert v1 == pytest.approx(4 / 3 * math.pi, rel=1e-14)
    assert i1 == pytest.approx(0.4 * v1, rel=1e-14)


@pytest.fixture(scope="module")
def case9():
    """The suite's case-9 scenarios."""
    return [s for s in C.suite(quick=True) if s.case == CL.CASE]


def run_case(s):
    traj = ours.run_clumps(s)
    return traj, CL.measured(s, traj, M)


def test_case9_has_every_test(case9):
    assert sorted({s.params["test"] for s in case9}) == sorted(
        ["rest", "rocking", "free", "collision", "incline", "tipping", "drop"])


def by_test(case9, test):
    return [s for s in case9 if s.params["test"] == test]


def test_a_dimer_at_rest_presses_with_the_union_weight(case9):
    s, = by_test(case9, "rest")
    # the dimer's mass: two spheres minus their lens (closed form, not the quadrature)
    R, sep = 0.5 * s.params["radius_m"] * 2, 0.5 * 2 * s.params["radius_m"]
    lens = math.pi * (4 * R + sep) * (2 * R - sep) ** 2 / 12
    m = 2500.0 * (2 * 4 / 3 * math.pi * R ** 3 - lens)
    assert s.params["mass_kg"] == pytest.approx(m, rel=1e-12)
    _, got = run_case(s)
    assert got["base_force_N"] == pytest.approx(m * s.params["gravity_m_s2"], rel=1e-9)


def test_rocking_period_gives_the_union_inertia(case9):
    s, = by_test(case9, "rocking")
    _, got = run_case(s)
    # the leapfrog's own phase error (w dt)^2 / 24 at this dt is 1.1e-3
    w_dt = 2 * math.pi / s.params["period_s"] * s.dt_s
    assert got["rocking_period_s"] == pytest.approx(s.params["period_s"] * (1 - w_dt ** 2 / 24),
                                                    rel=2e-4)


def test_free_clump_and_elastic_collision_conserve_energy_and_momentum(case9):
    s, = by_test(case9, "free")
    _, got = run_case(s)
    # velocities from position differences: round-off ~ eps x, / dx per record
    assert got["clump_energy_change"] < 1e-10
    assert got["clump_angular_momentum_change"] < 1e-14
    s, = by_test(case9, "collision")
    traj, got = run_case(s)
    # they did collide: each grain's velocity changed by a good part of the impact speed
    dv = np.abs(traj["vx_m_s"][-1] - traj["vx_m_s"][0])
    assert np.all(dv > 0.1 * CL.COLLISION_SPEED_M_S)
    assert got["clump_energy_change"] < 1e-4
    assert got["clump_angular_momentum_change"] < 1e-8


def test_dimer_stays_below_the_friction_angle_and_slides_above(case9):
    stays, slides = sorted(by_test(case9, "incline"), key=lambda s: s.sweep_value)
    _, got = run_case(stays)
    assert got["incline_displacement_m"] < 1e-3 * stays.params["radius_m"]
    _, got = run_case(slides)
    p = slides.params
    want = p["gravity_m_s2"] * (math.sin(p["angle_rad"]) - p["friction"] * math.cos(p["angle_rad"]))
    assert got["incline_acceleration_m_s2"] == pytest.approx(want, rel=1e-9)


def test_tall_clump_tips_only_above_width_over_height(case9):
    below, above = sorted(by_test(case9, "tipping"), key=lambda s: s.sweep_value)
    tb, got = run_case(below)
    assert got["clump_tipped"] == 0.0
    assert np.max(np.abs(CL.rotation_rad(tb))) < 1e-3
    ta, got = run_case(above)
    assert got["clump_tipped"] == 1.0
    assert abs(above.params["tan_critical"] - 0.2) < 1e-12


def test_dropped_dimer_comes_to_rest_lying_flat(case9):
    s, = by_test(case9, "drop")
    _, got = run_case(s)
    assert got["clump_rest_angle_rad"] < 1e-6
    assert got["base_force_N"] == pytest.approx(s.params["mass_kg"] * s.params["gravity_m_s2"],
                                                rel=1e-6)


def test_run_clumps_refuses_a_dt_above_the_clump_bound(case9):
    s, = by_test(case9, "rest")
    kw = CL.run_kwargs(s)
    kw["dt_s"] = 20 * s.dt_s
    with pytest.raises(InputError, match="stability bound"):
        run_clumps(**kw)


# -- piles of clumps and the other engines ----------------------------------------------------------

TINY_DIMERS = {"particles.count": 8, "geometry.base_length_m": 0.08,
               "end.kinetic_energy_per_particle_J": 1e-11, "numerics.snapshots": True,
               "particles.shape": {"kind": "clump", "preset": "dimer"}, "numerics.dt_s": 8e-7}


@pytest.fixture(scope="module")
def dimer_pile(tmp_path_factory):
    from engine import adapter
    scene = load_scene(SMOKE, TINY_DIMERS)
    return scene, adapter.run(scene, tmp_path_factory.mktemp("dimers") / "run", quiet=True)


def test_a_tiny_dimer_pile_runs_to_rest_and_writes_a_valid_run(dimer_pile):
    from rundir.contract import read_run, verify_run
    scene, out = dimer_pile
    run = read_run(out)
    assert run["info"]["status"] == "ok"
    verify_run(out)
    p, base, members = run["particles"], run["base_contacts"], run["clump_members"]
    rs = load_resolved(SMOKE, TINY_DIMERS)
    assert len(p) + run["info"]["n_lost"] == 8
    assert "theta_rad" in p.columns
    assert p.mass_kg.to_numpy() == pytest.approx(rs.mean_mass_kg, rel=1e-12)
    assert p.radius_m.to_numpy() == pytest.approx(0.75 * 1.4e-3, rel=1e-6)
    # every grain's two members, placed from its centre of mass and orientation
    assert len(members) == 2 * len(p)
    g = members.merge(p, left_on="particle_id", right_on="id", suffixes=("", "_g"))
    off = np.hypot(g.x_m - g.x_m_g, g.z_m - g.z_m_g)
    assert off.to_numpy() == pytest.approx(0.25 * 1.4e-3, rel=1e-6)
    # at rest: the base carries the grains' weight
    assert base.fn_N.sum() == pytest.approx(p.mass_kg.sum() * 9.8, rel=1e-3)
    # no contact inside a grain
    pc = run["pair_contacts"]
    assert (pc.id_i != pc.id_j).all() and len(pc) > 0


def test_a_clump_pile_is_bit_identical_on_rerun(dimer_pile, tmp_path):
    from engine import adapter
    scene, out = dimer_pile
    again = adapter.run(scene, tmp_path / "again", quiet=True)
    for name in ("particles.csv", "base_contacts.csv", "pair_contacts.csv", "clump_members.csv"):
        assert (again / name).read_bytes() == (out / name).read_bytes()


def test_liggghts_and_yade_adapters_refuse_clumps_in_one_line():
    from decks.liggghts.render import check as liggghts_check
    from decks.yade.adapter import check as yade_check
    scene = load_scene(SMOKE, {"particles.shape": {"kind": "clump", "preset": "dimer"},
                               "numerics.dt_s": 2e-7, "contact.clip_attractive_normal": True})
    for check in (liggghts_check, yade_check):
        with pytest.raises(SceneError) as e:
            check(scene)
        assert "particles.shape" in str(e.value) and "\n" not in str(e.value)


def test_yade_clumps_match_ours_and_the_closed_forms(case9):
    """Every case-9 scenario in YADE (decks/yade/verify/contact.py's clumps): the closed forms
    as ours meets them, and the drop's rebound (no closed form) equal to ours to round-off."""
    from conftest import require_runner
    yade = require_runner("yade")
    results = yade.run_batch(case9)
    for s, traj in zip(case9, results):
        assert "error" not in traj, traj.get("error")
        got, want = CL.measured(s, traj, M), CL.measured(s, ours.run_clumps(s), M)
        ref = CL.reference(s)
        for q, (value, _) in ref.items():
            if q == "rocking_period_s":
                assert got[q] == pytest.approx(want[q], rel=1e-5), s.name
            elif q.startswith("clump_rebound"):
                assert got[q] == pytest.approx(want[q], rel=1e-10), s.name
            elif q == "clump_energy_change":
                assert got[q] < 1e-4, s.name
            elif q == "clump_angular_momentum_change":
                assert got[q] < 1e-8, s.name
            elif q in ("base_force_N", "incline_acceleration_m_s2"):
                assert got[q] == pytest.approx(value, rel=1e-9), s.name
            elif q == "incline_displacement_m":
                assert got[q] < 1e-3 * s.params["radius_m"], s.name
            else:
                assert got[q] == pytest.approx(value, abs=1e-9), (s.name, q)


# -- the implicit dashpot on rigid bodies ---------------------------------------------------------

def two_dimers_in_contact():
    """Two dimers whose members 1 (of grain 0) and 2 (of grain 1) overlap, off both centres of
    mass, moving and turning: (P, B, body_of, pair arrays, touch lists)."""
    from engine import kernels as K
    from engine.clumps import B_INV_I, B_INV_M, B_VX, B_VZ, B_W, B_X, B_Z, member_layout
    layout = np.array([[-0.25, 0.0, 1.0], [0.25, 0.0, 1.0]])
    x, z, th = np.array([0.0, 0.62]), np.array([0.0, 0.31]), np.array([0.3, 1.9])
    body_of, off, mx, mz, r = member_layout(x, z, th, np.ones(2), layout)
    P = np.zeros((4, 8))
    P[:, K.X], P[:, K.Z], P[:, K.R] = mx, mz, r
    B = np.zeros((2, 8))
    B[:, B_X], B[:, B_Z] = x, z
    B[:, B_VX], B[:, B_VZ], B[:, B_W] = [0.3, -0.2], [-0.1, 0.05], [2.0, -1.5]
    B[:, B_INV_M], B[:, B_INV_I] = [1.0 / 0.9, 1.0 / 1.3], [1.0 / 0.17, 1.0 / 0.21]
    i, j = 1, 2
    dist = math.hypot(mx[i] - mx[j], mz[i] - mz[j])
    assert dist < r[i] + r[j]                        # they overlap
    return P, B, body_of, i, j, 1.0 / dist


def test_implicit_sweep_of_one_contact_is_its_backward_euler_with_the_rigid_effective_mass():
    """One contact from lam = 0: the sweep removes the fraction a / (1 + a) of its relative
    normal velocity, a = cn dt / m_eff with 1/m_eff = sum 1/m + (r x e)^2 / I; linear and
    angular momentum (about the origin) unchanged."""
    from engine.clumps import B_INV_I, B_INV_M, B_VX, B_VZ, B_W, B_X, B_Z, clump_damping_pairs
    from engine.system import ContactLaw
    P, B, body_of, i, j, inv = two_dimers_in_contact()
    law = ContactLaw(1e3, 0.0, 7.0, 0.0, 0.0).packed(False, "implicit")
    dt = 1e-3
    ex, ez = (P[i, 0] - P[j, 0]) * inv, (P[i, 1] - P[j, 1]) * inv

    def normal_speed():
        out = 0.0
        for k, sign in ((i, 1.0), (j, -1.0)):
            b = body_of[k]
            rx, rz = P[k, 0] - B[b, B_X], P[k, 1] - B[b, B_Z]
            out += sign * ((B[b, B_VX] + B[b, B_W] * rz) * ex + (B[b, B_VZ] - B[b, B_W] * rx) * ez)
        return out

    def momenta():
        m = 1.0 / B[:, B_INV_M]
        return ((m * B[:, B_VX]).sum(), (m * B[:, B_VZ]).sum(),
                (m * (B[:, B_Z] * B[:, B_VX] - B[:, B_X] * B[:, B_VZ]) + B[:, B_W] / B[:, B_INV_I]).sum())

    inv_m_eff = 0.0
    for k in (i, j):
        b = body_of[k]
        arm = (P[k, 1] - B[b, B_Z]) * ex - (P[k, 0] - B[b, B_X]) * ez
        inv_m_eff += B[b, B_INV_M] + arm * arm * B[b, B_INV_I]
    a = 7.0 * dt * inv_m_eff
    vn0, mom0 = normal_speed(), momenta()
    lam = np.zeros(1)
    clump_damping_pairs(1, np.array([0], np.uint32), np.array([inv]), np.array([i], np.uint32),
                        np.array([j], np.uint32), P, B, body_of, law, dt, dt, lam, True, False)
    assert normal_speed() == pytest.approx(vn0 / (1.0 + a), rel=1e-12)
    assert lam[0] == pytest.approx(-7.0 * dt * vn0 / (1.0 + a), rel=1e-12)
    assert momenta() == pytest.approx(mom0, rel=1e-13, abs=1e-15)


def test_one_member_clump_with_the_implicit_dashpot_is_a_round_grain():
    """A one-member clump (a sphere) dropped on the base: the implicit schemes on the body give
    the round grain's trajectory (engine.api.run_particles) to round-off."""
    from engine.api import run_particles
    law = {"kn_N_m": 1471.47, "kt_N_m": 736.47, "cn_kg_s": 4.9745, "ct_kg_s": 0.0,
           "friction": 1.0}
    contact = {"particle_particle": law, "particle_wall": law}
    d, rho = 1.4e-3, 2500.0
    m = rho * math.pi / 6 * d ** 3
    walls = [C.base_wall()]
    for dashpot in ("implicit", "implicit_onset"):
        kw = dict(walls=walls, contact=contact, gravity_m_s2=9.8, dt_s=4e-6, t_end_s=0.02,
                  record_interval_s=4e-4, clip_attractive_normal=False, dashpot=dashpot)
        disc = run_particles({"x_m": [0.0], "z_m": [0.8e-3], "vx_m_s": [0.01], "vz_m_s": [-0.05],
                              "omega_y_rad_s": [3.0], "radius_m": [d / 2], "mass_kg": [m]},
                             inertia="sphere", **kw)
        clump = run_clumps({"x_m": [0.0], "z_m": [0.8e-3], "theta_rad": [0.0], "vx_m_s": [0.01],
                            "vz_m_s": [-0.05], "omega_y_rad_s": [3.0], "mass_kg": [m],
                            "inertia_kg_m2": [0.4 * m * (d / 2) ** 2]}, [[0.0, 0.0, d]], **kw)
        assert np.min(disc["wall_fn_N"]) == 0 and np.max(disc["wall_fn_N"]) > 0
        for key in ("z_m", "vz_m_s", "vx_m_s", "omega_y_rad_s"):
            assert clump[key] == pytest.approx(disc[key], rel=1e-9, abs=1e-12), (dashpot, key)


@pytest.mark.parametrize("dashpot", ["implicit", "implicit_onset"])
def test_damped_clump_collision_conserves_momentum_and_loses_energy(case9, dashpot):
    s, = by_test(case9, "collision")
    law = dict(s.params["law"], cn_kg_s=0.02, kt_N_m=736.47, friction=0.5)
    kw = CL.run_kwargs(s)
    kw.update(contact=C.single_law(law), dashpot=dashpot)
    tr = run_clumps(**kw)
    m = s.params["mass_kg"]
    p = (m * tr["vx_m_s"]).sum(axis=1), (m * tr["vz_m_s"]).sum(axis=1)
    assert np.abs(p[0] - p[0][0]).max() < 1e-12 * m * 0.02
    assert np.abs(p[1] - p[1][0]).max() < 1e-12 * m * 0.02
    L = tr["angular_momentum_kg_m2_s"]
    assert np.abs(L / L[0] - 1).max() < 1e-8
    ke = tr["kinetic_energy_J"]
    assert ke[-1] < 0.9 * ke[0]


def test_a_tiny_dimer_pile_settles_with_the_implicit_dashpot(tmp_path):
    from engine import adapter
    from rundir.contract import read_run
    from scene.derived import dt_at_bound_fraction_s
    over = {**TINY_DIMERS, "numerics.dashpot": "implicit", "numerics.snapshots": False,
            "numerics.dt_s": 1e-9}
    over["numerics.dt_s"] = dt_at_bound_fraction_s(load_scene(SMOKE, over), 0.1)
    assert over["numerics.dt_s"] > 5 * TINY_DIMERS["numerics.dt_s"]
    run = read_run(adapter.run(load_scene(SMOKE, over), tmp_path / "run", quiet=True))
    p = run["particles"]
    assert run["info"]["status"] == "ok"
    assert run["base_contacts"].fn_N.sum() == pytest.approx(p.mass_kg.sum() * 9.8, rel=1e-3)


def test_the_dip_table_of_a_clump_pile_bins_every_member_contact(dimer_pile):
    """postprocess.dip on a clump pile: each member disc's base force in its bin (the grains'
    profile sums to the base's load over the bins), the pile measured from the grains' centres
    of mass."""
    from postprocess.dip import PROFILE_EXTENT_L, scaled_profile
    from rundir.contract import read_run
    scene, out = dimer_pile
    run = read_run(out)
    prof, frame = scaled_profile(run)
    base = run["base_contacts"]
    u = (base.x_m - frame["x_ref_m"]) / frame["L_m"]
    lo, hi = prof.x_over_L.min(), prof.x_over_L.max()
    half = 0.5 * (prof.x_over_L.iloc[1] - prof.x_over_L.iloc[0])
    inside = (u >= lo - half) & (u < hi + half)
    assert prof.force_N.sum() == pytest.approx(base.fn_N[inside].sum(), rel=1e-12)
    assert prof.n_contacts.sum() == inside.sum() > 0
    assert hi + half <= PROFILE_EXTENT_L + 1e-12
    # every grain whose member touches the base is in the pile
    assert base.particle_id.nunique() <= frame["n_pile"] <= len(run["particles"])
