"""Pile metrics on synthetic lattice piles whose height, slope and footprint are known exactly."""
import math

import numpy as np
import pandas as pd
import pytest

from postprocess import metrics
from postprocess.metrics import dip_measures, pile_metrics, running_mean
from postprocess.pile import pile_mask
from postprocess.synthetic import (lattice_loads, synthetic_pile_run, synthetic_scene,
                                   triangular_pile, write_synthetic_run)
from rundir.contract import read_run

D = 1.4e-3
R = 0.5 * D
DZ = D * math.sqrt(3) / 2


@pytest.mark.parametrize("angle_deg", [20.0, 30.0])
def test_height_apex_and_angle_of_a_triangular_pile(tmp_path, angle_deg):
    path, _ = synthetic_pile_run(tmp_path / "run", n_rows=16, angle_deg=angle_deg, diameter_m=D,
                                 apex_x_m=3 * D)
    m = pile_metrics(path)
    assert m["height_m"] == pytest.approx(R + 15 * DZ + R, rel=1e-12)
    assert m["apex_x_m"] == pytest.approx(3 * D, abs=1e-12)
    assert abs(m["angle_left_deg"] - angle_deg) < 1.0
    assert abs(m["angle_right_deg"] - angle_deg) < 1.0
    assert abs(m["angle_of_repose_deg"] - angle_deg) < 1.0
    assert m["apex_fit_x_m"] == pytest.approx(3 * D, abs=D)
    # static lattice: the base carries exactly the weight
    assert m["weight_balance"] == pytest.approx(1.0, rel=1e-12)


def test_footprint_of_a_three_row_pile(tmp_path):
    # 30 deg, 3 rows: bottom row half width 2 DZ / tan 30 = 3 D -> 7 discs at 0, +-D, +-2D, +-3D
    path, p = synthetic_pile_run(tmp_path / "run", n_rows=3, angle_deg=30.0, diameter_m=D)
    assert len(p) == 7 + 4 + 1
    m = pile_metrics(path)
    assert m["footprint_width_m"] == pytest.approx(7 * D, rel=1e-12)
    assert m["n_pile"] == 12
    assert m["height_m"] == pytest.approx(2 * R + 2 * DZ, rel=1e-12)


def test_funnel_particles_loners_and_floaters_are_not_pile(tmp_path):
    scene = synthetic_scene(1, D)
    pile = triangular_pile(8, 25.0, D, scene["particles"]["density_kg_m3"])
    n = len(pile)
    m0 = float(pile["mass_kg"].iloc[0])
    extra = pd.DataFrame({
        "id": n + np.arange(1, 5),
        # two touching discs above the outlet (20 mm), a loner on the base, a floating disc
        "x_m": [0.0, D, 0.1, 0.05], "z_m": [0.03, 0.03, R, 0.005],
        "radius_m": R, "mass_kg": m0, "vx_m_s": 0.0, "vz_m_s": 0.0, "omega_y_rad_s": 0.0,
        "row": -1})
    particles = pd.concat([pile, extra], ignore_index=True)
    scene = synthetic_scene(len(particles), D)
    _, base = lattice_loads(pile, scene["gravity_m_s2"])
    loner = pd.DataFrame({"particle_id": [n + 3], "x_m": [0.1], "fn_N": [m0 * 9.8], "ft_N": [0.0],
                          "radius_m": [R]})
    base = pd.concat([base, loner], ignore_index=True)
    run = read_run(write_synthetic_run(tmp_path / "run", particles, base, scene, 0.06))
    mask = pile_mask(run)
    assert mask.sum() == n and mask[:n].all()
    m = pile_metrics(run)
    assert m["height_m"] == pytest.approx(2 * R + 7 * DZ, rel=1e-12)   # not the funnel's 30 mm
    assert m["footprint_width_m"] < 0.05                                # not out to the loner
    # weight counts every particle in the domain (4 extra), the base carries the pile + loner
    assert m["weight_balance"] == pytest.approx((n + 1) / (n + 4), rel=1e-12)


def test_running_mean_and_dip_measures_on_a_hand_profile():
    prof = pd.DataFrame({"bin": np.arange(-3, 4),
                         "force_N": [0.0, 2.0, 1.5, 1.0, 3.0, 4.0, 0.0]})
    assert running_mean(prof["force_N"], 1) == pytest.approx(
        [1.0, 3.5 / 3, 1.5, 5.5 / 3, 8 / 3, 7 / 3, 2.0])
    d = dip_measures(prof, smooth_half_width_m=1.0e-3, bin_width_m=1.0e-3)
    assert d["apex_force_N"] == 1.0
    assert d["flank_max_left_N"] == 2.0 and d["flank_max_right_N"] == 4.0
    assert d["dip_ratio_mean"] == pytest.approx(1 / 3)
    assert d["dip_ratio_max"] == pytest.approx(1 / 4)
    assert d["apex_force_smoothed_N"] == pytest.approx(5.5 / 3)
    assert d["dip_ratio_mean_smoothed"] == pytest.approx(0.88)
    assert d["dip_ratio_max_smoothed"] == pytest.approx(5.5 / 8)


def test_dip_of_a_synthetic_pile_is_below_one_only_with_a_dip(tmp_path):
    flat, _ = synthetic_pile_run(tmp_path / "a", n_rows=15, angle_deg=20.0)
    dipped, _ = synthetic_pile_run(tmp_path / "b", n_rows=15, angle_deg=20.0, dip=0.5)
    assert pile_metrics(flat)["dip_ratio_mean_smoothed"] > 1.0
    assert pile_metrics(dipped)["dip_ratio_mean_smoothed"] < 1.0


def test_metrics_cli_one_row_per_run(tmp_path):
    a, _ = synthetic_pile_run(tmp_path / "a", n_rows=6, seed=1)
    b, _ = synthetic_pile_run(tmp_path / "b", n_rows=7, seed=2)
    out = tmp_path / "m.csv"
    assert metrics.main([str(a), str(b), "--out", str(out)]) == 0
    table = pd.read_csv(out)
    assert list(table["seed"]) == [1, 2]
    assert table["height_m"].to_numpy() == pytest.approx([2 * R + 5 * DZ, 2 * R + 6 * DZ])
    assert {"apex_force_N", "dip_ratio_mean", "angle_of_repose_deg", "weight_balance",
            "n_lost"} <= set(table.columns)
