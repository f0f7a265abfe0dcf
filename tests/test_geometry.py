"""Funnel, gate and base: dimensions, normals, STL, initial particles."""
import math

import numpy as np
import pytest

from conftest import ROOT
from geometry.pile import check_fits, funnel_capacity, initial_particles, wall_segments
from geometry.stl import write_stl_meshes
from scene.load import SceneError, load_scene


@pytest.fixture
def scene():
    return load_scene(ROOT / "config/scenes/paper_mono.yaml")


def by_name(scene):
    return {s.name: s for s in wall_segments(scene)}


def test_base_outlet_and_gap(scene):
    w = by_name(scene)
    assert w["base"].length_m == pytest.approx(0.300)
    assert (w["base"].z0_m, w["base"].z1_m) == (0.0, 0.0)
    # 10 mm outlet, 20 mm above the base, closed by the gate
    assert w["funnel_right"].x0_m - w["funnel_left"].x0_m == pytest.approx(0.010)
    assert w["funnel_left"].z0_m == pytest.approx(0.020)
    assert (w["gate"].x0_m, w["gate"].x1_m, w["gate"].z0_m) == pytest.approx((-0.005, 0.005, 0.020))


def test_plates_are_inclined_at_the_wall_angle(scene):
    w = by_name(scene)["funnel_right"]
    angle = math.degrees(math.atan2(w.x1_m - w.x0_m, w.z1_m - w.z0_m))
    assert angle == pytest.approx(scene["geometry"]["funnel_wall_angle_deg"])
    assert w.z1_m - w.z0_m == pytest.approx(scene["geometry"]["funnel_height_m"])


def test_normals_are_unit_and_face_the_particles(scene):
    for s in wall_segments(scene):
        n = np.array(s.normal)
        assert np.linalg.norm(n) == pytest.approx(1.0)
        tangent = np.array([s.x1_m - s.x0_m, s.z1_m - s.z0_m])
        assert abs(n @ tangent) < 1e-12
    w = by_name(scene)
    # the funnel interior (x = 0, above the outlet) is on the normal side of both plates
    for name in ("funnel_left", "funnel_right"):
        s = w[name]
        assert np.dot(np.array([0.0, 0.04]) - [s.x0_m, s.z0_m], s.normal) > 0


def test_stl_facets_match_segments(scene, tmp_path):
    paths = write_stl_meshes(scene, tmp_path)
    assert set(paths) == {"base", "funnel_left", "funnel_right", "gate"}
    text = paths["base"].read_text()
    assert text.count("facet normal") == 2
    normals = [tuple(float(v) for v in line.split()[2:]) for line in text.splitlines()
               if "facet normal" in line]
    for n in normals:
        assert n == pytest.approx((0.0, 0.0, 1.0))
    verts = np.array([[float(v) for v in line.split()[1:]] for line in text.splitlines()
                      if "vertex" in line])
    assert verts[:, 0].min() == pytest.approx(-0.150) and verts[:, 0].max() == pytest.approx(0.150)
    assert verts[:, 1].max() >= scene["geometry"]["slab_thickness_m"]


def test_initial_particles_fit_the_funnel_without_overlap(scene):
    p = initial_particles(scene, seed=3)
    n = scene["particles"]["count"]
    assert len(p["x_m"]) == n
    xy = np.column_stack([p["x_m"], p["z_m"]])
    r = p["diameter_m"] / 2
    d = np.linalg.norm(xy[:, None] - xy[None], axis=-1) + np.eye(n)
    assert (d - (r[:, None] + r[None])).min() > 0
    for s in wall_segments(scene):
        if s.name == "base":
            continue
        rel = xy - [s.x0_m, s.z0_m]
        assert (rel @ np.array(s.normal) - r).min() > 0


def test_same_seed_same_particles(scene):
    a, b = initial_particles(scene, 7), initial_particles(scene, 7)
    c = initial_particles(scene, 8)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert not np.array_equal(a["x_m"], c["x_m"])


def test_multi_sized_diameters_in_range():
    s = load_scene(ROOT / "config/scenes/paper_multi.yaml")
    d = initial_particles(s, 1)["diameter_m"]
    assert d.min() >= 1.35e-3 and d.max() <= 1.65e-3
    assert d.std() > 0.05e-3


def test_a_funnel_too_small_for_its_particles_is_refused_before_any_work(scene):
    cap = funnel_capacity(scene)
    scene["particles"]["count"] = cap
    check_fits(scene)                       # exactly full: accepted
    scene["particles"]["count"] = cap + 1
    with pytest.raises(SceneError, match=f"the funnel holds at most {cap} particles"):
        check_fits(scene)


def test_the_launcher_refuses_an_overfull_funnel_with_exit_2(tmp_path, capsys):
    from rundir.launch import main
    rc = main(["--engine", "ours", "--scene", str(ROOT / "config/scenes/smoke_mono.yaml"),
               "--out", str(tmp_path / "run"), "--set", "particles.count=5000"])
    assert rc == 2
    assert "the funnel holds at most" in capsys.readouterr().err
    assert not (tmp_path / "run").exists()
