"""YADE adapter without YADE: combination rule, per-material values, facets, checks, run input."""
import math

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT
from decks.yade.adapter import (check, pair_values_from_materials, per_material_values,
                                run_input, strip_facet_vertices, wall_facets,
                                yade_materials, yade_series_combination)
from geometry.pile import initial_particles, wall_segments
from rundir.contract import RunDirError, read_run, write_run
from scene.load import SceneError, load_scene

SMOKE = ROOT / "config/scenes/crosscheck_mono.yaml"
PAPER = ROOT / "config/scenes/paper_mono.yaml"


def test_series_combination_hand_values():
    assert yade_series_combination(2.0, 2.0) == 1.0
    assert yade_series_combination(3.0, 6.0) == 2.0
    assert yade_series_combination(0.0, 5.0) == 5.0     # a zero drops out
    assert yade_series_combination(5.0, 0.0) == 5.0
    assert yade_series_combination(0.0, 0.0) == 0.0


def test_per_material_values_hand_values():
    assert per_material_values(1.0, 1.0, "kn_N_m") == (2.0, 2.0)
    assert per_material_values(1.0, 0.5, "kn_N_m") == (2.0, 2.0 * 0.5 / 1.5)
    assert per_material_values(1.0, 2.0, "kn_N_m") == (2.0, 0.0)
    assert per_material_values(0.0, 0.3, "ct_kg_s") == (0.0, 0.3)
    assert per_material_values(0.0, 0.0, "ct_kg_s") == (0.0, 0.0)


@pytest.mark.parametrize("pp, pw", [(1.0, 2.5), (1.0, 0.0)])
def test_unreachable_pair_value_names_the_field(pp, pw):
    with pytest.raises(SceneError, match=r"contact\.particle_wall\.cn_kg_s"):
        per_material_values(pp, pw, "cn_kg_s")


def test_materials_combine_to_the_scene_pair_values():
    scene = load_scene(SMOKE)
    materials, angles = yade_materials(scene)
    found = pair_values_from_materials(materials, angles)
    for kind in ("particle_particle", "particle_wall"):
        want = scene["contact"][kind]
        for name, value in want.items():
            assert found[kind][name] == pytest.approx(value, rel=1e-12, abs=0.0), (kind, name)
    # the smoke scene's hand-computed wall dashpot: c_w = 2 c_pp c_pw / (2 c_pp - c_pw)
    c_pp, c_pw = 0.0221517, 0.0313272
    assert materials["wall"]["cn_kg_s"] == pytest.approx(2 * c_pp * c_pw / (2 * c_pp - c_pw),
                                                         rel=1e-14)


def test_check_refuses_the_unclipped_paper_law():
    with pytest.raises(SceneError, match=r"contact\.clip_attractive_normal"):
        check(load_scene(PAPER))


def test_check_refuses_the_printed_paper_damping():
    # the paper's wall dashpot is 5x the pair dashpot: beyond YADE's series rule (2x at most)
    # (clipped here, so that the dashpot, not the clip, is what YADE refuses)
    scene = load_scene(PAPER, {"contact.clip_attractive_normal": True})
    with pytest.raises(SceneError, match=r"contact\.particle_wall\.cn_kg_s"):
        check(scene)


def test_check_refuses_unclipped_normal_force():
    scene = load_scene(SMOKE, {"contact.clip_attractive_normal": False})
    with pytest.raises(SceneError, match="clip_attractive_normal"):
        check(scene)


def test_check_accepts_smoke_and_disc_inertia():
    check(load_scene(SMOKE))
    check(load_scene(SMOKE, {"particles.inertia": "disc"}))


def _crossing_at_y0(p, q):
    """Point where the edge p-q crosses y = 0, as (x, z)."""
    f = (0.0 - p[1]) / (q[1] - p[1])
    return (p[0] + f * (q[0] - p[0]), p[2] + f * (q[2] - p[2]))


def test_each_wall_facet_cuts_the_particle_plane_in_its_segment():
    scene = load_scene(SMOKE)
    half_depth = 2.8e-3
    for seg in wall_segments(scene):
        v1, v2, apex = strip_facet_vertices(seg, half_depth)
        assert v1[1] == v2[1] == -half_depth and apex[1] > 0
        a, b = _crossing_at_y0(v1, apex), _crossing_at_y0(v2, apex)
        assert a == pytest.approx((seg.x0_m, seg.z0_m), abs=1e-15)
        assert b == pytest.approx((seg.x1_m, seg.z1_m), abs=1e-15)
        # the facet's plane is the segment extruded in y: its normal is the segment normal
        n = np.cross(np.subtract(v2, v1), np.subtract(apex, v1))
        n /= np.linalg.norm(n)
        assert abs(abs(n[0] * seg.normal[0] + n[2] * seg.normal[1]) - 1) < 1e-6


def test_run_input_carries_the_scene_particles_and_walls():
    scene = load_scene(SMOKE, {"particles.inertia": "disc"})
    inp = run_input(scene)
    p = initial_particles(scene, scene["seed"])
    assert inp["particles"]["id"] == list(p["id"])
    assert inp["particles"]["x_m"] == list(p["x_m"])
    r, m = inp["particles"]["radius_m"][0], inp["particles"]["mass_kg"][0]
    assert m == pytest.approx(2500.0 * math.pi / 6 * 1.4e-3 ** 3, rel=1e-15)
    assert inp["particles"]["inertia_kg_m2"][0] == pytest.approx(0.5 * m * r ** 2, rel=1e-15)
    assert [w["name"] for w in inp["walls"]] == ["base", "funnel_left", "funnel_right", "gate"]
    assert inp["dt_s"] == scene["numerics"]["dt_s"]
    # the gate goes at the nearest step of settle_time_s (scene.protocol.step_schedule)
    dt = scene["numerics"]["dt_s"]
    assert inp["protocol"]["gate_open_time_s"] == round(scene["construction"]["settle_time_s"] / dt) * dt
    assert inp["protocol"]["lost_below_z_m"] == -0.01
    assert [w["name"] for w in wall_facets(load_scene(SMOKE, {"construction.method": "rain"}))] \
        == ["base"]


def test_write_run_keeps_extra_files(tmp_path):
    scene = load_scene(SMOKE)
    particles = pd.DataFrame({"id": [1], "x_m": [0.0], "z_m": [7e-4], "radius_m": [7e-4],
                              "mass_kg": [1e-6], "vx_m_s": [0.0], "vz_m_s": [0.0],
                              "omega_y_rad_s": [0.0]})
    base = pd.DataFrame({"particle_id": [1], "x_m": [0.0], "fn_N": [9.8e-6], "ft_N": [0.0],
                         "radius_m": [7e-4]})
    log = tmp_path / "engine.log"
    log.write_text("engine says hello\n")
    info = {"engine": {"name": "t", "version": "0"}, "status": "ok", "seed": 1, "dt_s": 1e-6,
            "steps": 1, "simulated_time_s": 1e-6, "wall_time_s": 0.1}
    out = write_run(tmp_path / "run", info, scene, particles, base,
                    extra_files={"yade.log": log})
    assert (out / "yade.log").read_text() == "engine says hello\n"
    read_run(out)
    for bad in ("run.json", "particles.csv", "../x.log"):
        with pytest.raises(RunDirError, match="extra file name"):
            write_run(tmp_path / "run2", info, scene, particles, base, extra_files={bad: log})
