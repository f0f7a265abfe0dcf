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
    ({"numerics.dashpot": "implicit"}, "explicit dashpot only"),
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
