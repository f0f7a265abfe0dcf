"""Base normal-force profile: binning conventions, units and edges on hand-made contacts."""
import math

import numpy as np
import pandas as pd
import pytest

from postprocess import profile
from postprocess.profile import base_profile, bin_base_forces
from postprocess.synthetic import synthetic_scene, write_synthetic_run
from rundir.contract import RunDirError, read_run, write_failed_run

D = 1.0e-3           # particle diameter [m]
R = 0.5 * D
SLAB = 2.0e-3        # slab thickness [m]


def four_disc_run(tmp_path, contacts):
    """Three touching discs on the base at x = -1, 0, 1 mm and one on top of the right two (its
    centre at x = 0.5 mm: the apex); base contacts as given [(particle_id, x_m, fn_N)]."""
    scene = synthetic_scene(4, D)
    scene["geometry"]["slab_thickness_m"] = SLAB
    h = R + D * math.sqrt(3) / 2
    particles = pd.DataFrame({"id": [1, 2, 3, 4], "x_m": [-D, 0.0, D, 0.5 * D],
                              "z_m": [R, R, R, h], "radius_m": [R] * 4, "mass_kg": [1e-6] * 4,
                              "vx_m_s": 0.0, "vz_m_s": 0.0, "omega_y_rad_s": 0.0})
    base = pd.DataFrame({"particle_id": [c[0] for c in contacts], "x_m": [c[1] for c in contacts],
                         "fn_N": [c[2] for c in contacts], "ft_N": 0.0, "radius_m": R})
    return read_run(write_synthetic_run(tmp_path / "run", particles, base, scene, 1.0))


def test_apex_aligned_bins_put_edge_contacts_on_the_right(tmp_path):
    # apex x = 0.5 mm, w = 1 mm: bin edges at 0, +-1 mm ... every contact sits on an edge
    run = four_disc_run(tmp_path, [(1, -D, 1e-5), (2, 0.0, 2e-5), (3, D, 4e-5)])
    p = base_profile(run, bin_width_m=D, align="apex").set_index("bin")
    assert p.loc[-1, "force_N"] == pytest.approx(1e-5)      # [-1, 0) mm
    assert p.loc[0, "force_N"] == pytest.approx(2e-5)       # [0, 1) mm holds x = 0
    assert p.loc[1, "force_N"] == pytest.approx(4e-5)       # [1, 2) mm holds x = 1 mm
    assert p.loc[0, "x_m"] == pytest.approx(0.5 * D)
    assert p.loc[0, "x_rel_apex_m"] == pytest.approx(0.0)
    assert p.loc[0, "line_load_N_m"] == pytest.approx(2e-5 / 1e-3)          # 0.02 N/m
    assert p.loc[0, "stress_Pa"] == pytest.approx(2e-5 / (1e-3 * 2e-3))     # 10 Pa
    assert p["force_N"].sum() == pytest.approx(7e-5)
    assert p["n_contacts"].sum() == 3
    # base [-0.15, 0.15] m, bins centred on 0.5 mm: 300 whole bins, none cut
    assert len(p) == 300 and p["bin_length_m"].to_numpy() == pytest.approx(np.full(300, D))
    assert p.index.min() == -150 and p.index.max() == 149


def test_base_aligned_bins_and_cut_end_bins(tmp_path):
    run = four_disc_run(tmp_path, [(1, -D, 1e-5), (2, 0.0, 2e-5), (3, D, 4e-5)])
    p = base_profile(run, bin_width_m=D, align="base").set_index("bin")
    assert p.loc[0, "force_N"] == pytest.approx(2e-5)       # [-0.5, 0.5) mm
    assert p.loc[1, "force_N"] == pytest.approx(4e-5)
    assert p.loc[-1, "force_N"] == pytest.approx(1e-5)
    assert p.loc[0, "x_rel_apex_m"] == pytest.approx(-0.5 * D)
    # bins centred on 0 reach +-150.5 mm: the end bins are cut to half a bin by the base ends
    assert p.index.min() == -150 and p.index.max() == 150 and len(p) == 301
    assert p.loc[-150, "bin_length_m"] == pytest.approx(0.5 * D)
    assert p.loc[-150, "x_lo_m"] == pytest.approx(-0.15)
    assert p.loc[150, "x_hi_m"] == pytest.approx(0.15)
    assert p.loc[149, "bin_length_m"] == pytest.approx(D)


def test_contact_at_the_base_end_counts_in_the_last_bin(tmp_path):
    run = four_disc_run(tmp_path, [(1, -D, 1e-5), (3, 0.15, 3e-5)])
    p = base_profile(run, bin_width_m=D, align="base").set_index("bin")
    last = p.loc[150]
    assert last["force_N"] == pytest.approx(3e-5)
    # cut bin: the line load divides by the half bin on the base
    assert last["line_load_N_m"] == pytest.approx(3e-5 / 0.5e-3)
    assert last["stress_Pa"] == pytest.approx(3e-5 / (0.5e-3 * SLAB))


def test_contact_beyond_the_base_is_refused(tmp_path):
    run = four_disc_run(tmp_path, [(1, -D, 1e-5), (3, 0.15 + 2 * R, 3e-5)])
    with pytest.raises(RunDirError, match="beyond the base ends"):
        base_profile(run, bin_width_m=D)


def test_default_bin_width_is_one_mean_diameter(tmp_path):
    run = four_disc_run(tmp_path, [(2, 0.0, 2e-5)])
    p = base_profile(run)
    assert p["x_m"].diff().dropna().to_numpy() == pytest.approx(np.full(len(p) - 1, D))


def test_bin_base_forces_with_decimal_edges():
    # w = 1.4 mm centred on 0: +-0.7 mm are edges (floating point notwithstanding); base +-3 mm
    p = bin_base_forces(np.array([0.7e-3, -0.7e-3, 0.69e-3]), np.array([1.0, 2.0, 4.0]), 0.0,
                        1.4e-3, 3.0e-3, 1.0).set_index("bin")
    assert p.loc[1, "force_N"] == 1.0
    assert p.loc[0, "force_N"] == 6.0
    assert p.loc[-1, "force_N"] == 0.0
    assert list(p.index) == [-2, -1, 0, 1, 2]
    # end bins [-3.5, -2.1) and [2.1, 3.5) mm cut to 0.9 mm by the base ends
    assert p.loc[-2, "bin_length_m"] == pytest.approx(0.9e-3)
    assert p.loc[2, "bin_length_m"] == pytest.approx(0.9e-3)


def test_bad_bin_width_and_align(tmp_path):
    run = four_disc_run(tmp_path, [(2, 0.0, 2e-5)])
    with pytest.raises(ValueError, match="bin_width_m must be positive"):
        base_profile(run, bin_width_m=0.0)
    with pytest.raises(ValueError, match="align must be one of"):
        base_profile(run, align="middle")


def test_cli_writes_csv_and_refuses_failed_run(tmp_path, capsys):
    run = four_disc_run(tmp_path, [(1, -D, 1e-5), (2, 0.0, 2e-5)])
    out = tmp_path / "p.csv"
    assert profile.main([str(run["dir"]), "--bin-width-m", "1e-3", "--out", str(out)]) == 0
    assert pd.read_csv(out)["force_N"].sum() == pytest.approx(3e-5)
    failed = write_failed_run(tmp_path / "bad", {"engine": {"name": "x"}}, run["scene"],
                              "blew up at step 7")
    assert profile.main([str(failed), "--out", str(tmp_path / "q.csv")]) == 2
    assert "blew up at step 7" in capsys.readouterr().err
