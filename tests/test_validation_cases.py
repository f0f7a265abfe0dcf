"""The verification cases (validation.cases) and the readings (validation.measure) on
trajectories whose answers are known exactly."""
import math

import numpy as np
import pytest

from decks.yade.adapter import yade_materials
from geometry.pile import Segment
from scene.derived import contact_time_s
from scene.load import load_scene
from validation import analytic as A
from validation import cases as C
from validation import measure as M
from validation import observables as O
from validation.run_suite import stability_refusal


@pytest.fixture(scope="module")
def full_suite():
    return C.suite(quick=False)


def test_suite_names_are_unique_and_cover_every_case(full_suite):
    names = [s.name for s in full_suite]
    assert len(names) == len(set(names))
    assert {s.case for s in full_suite} == set(C.CASE_TITLES)
    quick = C.suite(quick=True)
    assert len(quick) < len(full_suite)


def test_values_come_from_the_pile_preset(full_suite):
    base = load_scene(C.BASE_SCENE)
    mat = C.base_material()
    assert mat.diameter_m == base["particles"]["diameter"]["value_m"]
    assert mat.pile_pw == base["contact"]["particle_wall"]
    assert mat.pile_clip == base["contact"]["clip_attractive_normal"]
    kn = {base["contact"][k]["kn_N_m"] for k in ("particle_particle", "particle_wall")}
    for s in full_suite:
        if s.kind == "clump":
            # members of the preset's diameter (the mass is their union's: tests/test_clumps.py)
            assert {dm for _, _, dm in s.params["layout_m"]} == {mat.diameter_m}
        else:
            assert s.particles["mass_kg"][0] == pytest.approx(mat.mass_kg)
        for law in s.contact.values():
            assert law["kn_N_m"] in kn
    # the moderate law differs from the preset only in its dashpots
    for k in ("kn_N_m", "kt_N_m", "friction"):
        assert mat.pw[k] == mat.pile_pw[k]
    assert A.clipped_restitution_coefficient(mat.pw["kn_N_m"], mat.pw["cn_kg_s"], mat.mass_kg) \
        == pytest.approx(C.MODERATE_RESTITUTION)


def test_dt_is_the_stated_fraction_of_the_contact_time(full_suite):
    mat = C.base_material()
    s = C.normal_impact("pair", mat, True, restitution=0.5)
    assert s.tc_s == pytest.approx(contact_time_s(mat.pp["kn_N_m"], mat.mass_kg / 2))
    assert s.dt_s == pytest.approx(s.tc_s / 50)
    w = C.normal_impact("wall", mat, True, restitution=0.5)
    assert w.tc_s == pytest.approx(contact_time_s(mat.pw["kn_N_m"], mat.mass_kg))
    paper = [s for s in full_suite if s.variant.startswith("paper overdamped")
             and s.dt_fraction < 0.01]
    assert len(paper) == 4 and {s.dt_s for s in paper} == {mat.paper_dt_s}
    pile = [s for s in full_suite if "pile law" in s.variant]
    assert len(pile) == 3 and {s.dt_s for s in pile} == {mat.pile_dt_s}
    assert all(s.clip == mat.pile_clip for s in pile)


def test_first_touch_falls_mid_step(full_suite):
    for s in full_suite:
        if s.kind in ("pair_normal", "wall_normal", "wall_oblique"):
            p = s.particles
            if s.kind == "pair_normal":
                gap = p["x_m"][1] - p["x_m"][0] - 2 * p["radius_m"][0]
                v = p["vx_m_s"][0] - p["vx_m_s"][1]
            else:
                gap = p["z_m"][0] - p["radius_m"][0]
                v = -p["vz_m_s"][0]
            assert gap / (v * s.dt_s) == pytest.approx(C.APPROACH_STEPS, rel=1e-9)


def test_damping_gives_the_target_restitution(full_suite):
    for s in full_suite:
        if s.kind.endswith("normal") and s.params["restitution_target"] is not None:
            p = s.params
            assert A.normal_restitution(p["kn_N_m"], p["cn_kg_s"], p["m_eff_kg"], s.clip) == \
                pytest.approx(p["restitution_target"], rel=1e-9)


def test_runs_outlast_the_contact(full_suite):
    for s in full_suite:
        if s.kind in ("pair_normal", "wall_normal") and not O.never_separates(s):
            p = s.params
            sep = A.separation_time_s(p["kn_N_m"], p["cn_kg_s"], p["m_eff_kg"], s.clip)
            assert s.t_end_s > C.APPROACH_STEPS * s.dt_s + sep


def test_every_clipped_contact_is_reachable_by_yades_series_rule(full_suite):
    """YADE runs every clipped case (it refuses the unclipped ones for the clip alone)."""
    for s in full_suite:
        if s.clip:
            yade_materials({"contact": s.contact, "particles": {"density_kg_m3": 2500.0}})


def test_only_the_unstable_paper_wall_case_is_refused_for_its_dt(full_suite):
    refused = [s.name for s in full_suite if stability_refusal(s)]
    assert refused == ["2:wall_normal/paper overdamped clipped/zeta=34.2/dt=tc/50"]


def test_oblique_regimes_follow_the_limits():
    mat = C.base_material()
    assert O.oblique_regime(C.oblique_impact(mat, "matched", 45.0)) == "sticking"
    assert O.oblique_regime(C.oblique_impact(mat, "matched", 50.0)) == "gross sliding"
    assert O.oblique_regime(C.oblique_impact(mat, "pile ratio", 50.0)) is None
    assert O.oblique_regime(C.oblique_impact(mat, "pile ratio", 60.0)) == "gross sliding"
    assert O.oblique_regime(C.grazing_impact(mat, 89.5)) is None     # damped: ODE


# ---------------------------------------------------------------- readings

def free_flight_trajectory(t, touch_s, end_s, v_in, v_out, radius, gap_end):
    """Particle 0 on the base z = 0: in at v_in until touch, out at v_out from end_s, where the
    overlap is gap_end (positive: still overlapping when the force ends)."""
    z = np.where(t <= touch_s, radius + v_in * (touch_s - t),
                 radius - gap_end + v_out * (t - end_s))
    vz = np.where(t <= touch_s, -v_in, v_out)
    zeros = np.zeros((len(t), 1))
    return {"t_s": t, "x_m": zeros, "z_m": z[:, None], "vx_m_s": zeros, "vz_m_s": vz[:, None],
            "omega_y_rad_s": zeros, "wall_fn_N": zeros}


def test_unclipped_overdamped_overlap_is_read_after_touch():
    mat = C.base_material()
    s = C.normal_impact("wall", mat, False, cn_kg_s=mat.paper_cn_pw_kg_s, dt_s=mat.paper_dt_s)
    assert O.never_separates(s) and set(O.reference(s)) == {"overlap_at_end_m"}
    r = s.particles["radius_m"][0]
    t = np.array([0.0, 1e-5, 2e-5])
    z = np.array([r + 1e-7, r - 3e-9, r - 2e-9])           # touch at 1e-7 / v0
    traj = {"t_s": t, "x_m": np.zeros((3, 1)), "z_m": z[:, None], "vx_m_s": np.zeros((3, 1)),
            "vz_m_s": np.array([[-0.02], [-1e-4], [1e-5]])}
    assert O.measured(s, traj)["overlap_at_end_m"] == pytest.approx(2e-9)
    line = lambda k: M.wall_normal_overlap_and_speed(traj, [r], k, s.walls[0])
    assert M.overlap_after_touch(traj, line)[0] == pytest.approx(2e-5 - 1e-7 / 0.02)


def test_restitution_and_duration_read_exactly_off_the_free_flight_lines():
    base = Segment("base", -1, 0, 1, 0, (0.0, 1.0), False)
    kn, cn, r = 1000.0, 0.5, 1e-3
    t = np.array([0.0, 1e-4, 5e-4, 6e-4])          # records only in free flight
    v_in, v_out, touch, end = 0.02, 0.01, 2e-4, 4.5e-4
    gap_end = cn / kn * v_out                     # the clipped law's force-zero overlap
    traj = free_flight_trajectory(t, touch, end, v_in, v_out, r, gap_end)
    e, dur = M.impact_restitution_and_duration(
        traj, lambda k: M.wall_normal_overlap_and_speed(traj, [r], k, base), kn, cn, clip=True)
    assert e == pytest.approx(0.5, rel=1e-12)
    assert dur == pytest.approx(end - touch, rel=1e-9)
    # unclipped: the contact ends when the overlap is zero, gap_end / v_out later
    e, dur = M.impact_restitution_and_duration(
        traj, lambda k: M.wall_normal_overlap_and_speed(traj, [r], k, base), kn, cn, clip=False)
    assert dur == pytest.approx(end - touch + gap_end / v_out, rel=1e-9)


def test_pair_overlap_and_approach_speed_by_hand():
    traj = {"x_m": np.array([[-1.1, 1.1]]), "z_m": np.array([[0.0, 0.0]]),
            "vx_m_s": np.array([[0.5, -0.5]]), "vz_m_s": np.array([[0.0, 0.0]])}
    d, v = M.pair_normal_overlap_and_speed(traj, [1.0, 1.0], 0)
    assert d == pytest.approx(-0.2) and v == pytest.approx(1.0)


def test_wall_rebound_by_hand():
    traj = {"vx_m_s": np.array([[1.0], [0.2]]), "vz_m_s": np.array([[-1.0], [0.2]]),
            "omega_y_rad_s": np.array([[0.0], [4.0]])}
    reb = M.wall_rebound(traj, 0.1, 0.5, 2.0)
    assert reb["tangential_restitution"] == pytest.approx(-(0.2 - 0.4) / 1.0)
    assert reb["rebound_angle_deg"] == pytest.approx(45.0)
    ke0, ke1 = 0.5 * 2 * 2.0, 0.5 * 2 * 0.08 + 0.5 * 0.5 * 16
    assert reb["energy_ratio"] == pytest.approx(ke1 / ke0)


def test_rolling_speed_averages_whole_periods_of_the_ringing_spring():
    period = 1e-3
    t = np.linspace(0, 0.0105, 21001)
    v = 0.7 + 0.01 * np.sin(2 * np.pi * t / period + 0.3)
    traj = {"t_s": t, "vx_m_s": v[:, None]}
    assert M.rolling_speed_m_s(traj, 0.002, period) == pytest.approx(0.7, rel=1e-7)


def test_sliding_deceleration_fits_the_sliding_line():
    t = np.linspace(0, 0.01, 101)
    v = np.maximum(0.05 - 9.8 * t, 0.03)
    traj = {"t_s": t, "vx_m_s": v[:, None]}
    t_roll = 0.02 / 9.8
    assert M.sliding_deceleration_m_s2(traj, t_roll) == pytest.approx(9.8, rel=1e-10)


def test_base_force_averages_the_end_of_the_run():
    t = np.linspace(0, 1, 11)
    fn = np.column_stack([np.where(t > 0.85, 2.0, 7.0), np.ones(11)])
    assert M.base_force_N({"t_s": t, "wall_fn_N": fn}, 0.1) == pytest.approx(3.0)


def test_errors_are_scaled_as_documented():
    mat = C.base_material()
    s = C.oblique_impact(mat, "matched", 30.0)
    assert O.error(s, "vt_out_m_s", 1.0, 1.0 + 0.1 * C.IMPACT_SPEED_M_S)[0] == \
        pytest.approx(0.1)
    assert O.error(s, "omega_out_rad_s", 0.0, 0.2 * C.IMPACT_SPEED_M_S / mat.radius_m)[0] == \
        pytest.approx(0.2)
    assert O.error(s, "restitution", 0.5, 0.49)[0] == pytest.approx(0.02)
    assert O.error(s, "rebound_angle_deg", 10.0, 10.5)[0] == pytest.approx(0.5)
    assert math.isinf(O.error(s, "restitution", 0.5, math.nan)[0])
