"""Our engine through its adapter: a tiny funnel pile writes the run-directory contract."""

import numpy as np
import pytest

from engine import adapter
from rundir.contract import (EngineFailure, read_run, read_run_info, read_snapshots,
                             RUN_JSON_FIELDS)
from rundir.launch import launch
from scene.derived import sphere_mass_kg
from scene.load import SceneError, load_scene
from scene.protocol import heap_cluster, rest_checks
from conftest import CLOGGING_FUNNEL, clog_step, failed_run_info

SMOKE = "config/scenes/smoke_mono.yaml"
CROSSCHECK = "config/scenes/crosscheck_mono.yaml"
# 60 particles; a short base so that spheres rolling off the heap (no rolling resistance)
# leave it soon; end at 1e-11 J per heap particle
TINY = {"particles.count": 60, "geometry.base_length_m": 0.08,
        "end.kinetic_energy_per_particle_J": 1e-11}


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    scene = load_scene(SMOKE, TINY)
    out = tmp_path_factory.mktemp("ours") / "tiny"
    adapter.run(scene, out, quiet=True)
    return scene, out


def test_tiny_pile_satisfies_the_contract(tiny_run):
    scene, out = tiny_run
    run = read_run(out)
    info = run["info"]
    assert set(RUN_JSON_FIELDS) <= set(info)
    assert info["status"] == "ok" and info["reason"] is None
    assert info["engine"]["name"] == "ours" and info["engine"]["version"]
    assert info["seed"] == scene["seed"] and info["dt_s"] == scene["numerics"]["dt_s"]
    assert info["simulated_time_s"] == pytest.approx(info["steps"] * info["dt_s"])
    assert info["simulated_time_s"] >= scene["end"]["min_time_s"]
    assert 0 < info["wall_time_s"]
    p = run["particles"]
    assert len(p) + info["n_lost"] == 60
    assert p["id"].is_unique and p["id"].between(1, 60).all()
    assert (p["z_m"] >= -0.01).all()
    # the final state is settled: the heap at rest (scene.protocol.heap_at_rest; the rotational
    # energy is left out here, so this bounds the translational part)
    ke = 0.5 * p["mass_kg"] * (p["vx_m_s"] ** 2 + p["vz_m_s"] ** 2)
    pc = run["pair_contacts"]
    n_pp = (pc["id_i"].value_counts().reindex(p["id"], fill_value=0).to_numpy() +
            pc["id_j"].value_counts().reindex(p["id"], fill_value=0).to_numpy())
    on_base = p["id"].isin(run["base_contacts"]["particle_id"]).to_numpy()
    assert ((n_pp > 0) | on_base).all()
    index = {pid: k for k, pid in enumerate(p["id"])}
    in_heap = heap_cluster(pc["id_i"].map(index), pc["id_j"].map(index), p["x_m"], p["z_m"])
    free = ~in_heap
    heap_energy = ke[in_heap].sum() + (0.5 * p["mass_kg"] * p["vz_m_s"] ** 2)[free].sum()
    assert heap_energy / in_heap.sum() < scene["end"]["kinetic_energy_per_particle_J"]
    ts = run["timeseries"]
    dt_out = scene["numerics"]["output_interval_s"]
    assert ts["t_s"].iloc[0] == 0.0
    assert np.allclose(np.diff(ts["t_s"].iloc[:-1]), dt_out)
    assert ts["n_in_funnel"].iloc[0] == 60 and ts["n_in_funnel"].iloc[-1] == 0
    assert ts["n_lost"].iloc[-1] == info["n_lost"]
    snaps = read_snapshots(out)
    assert len(snaps) == len(ts)
    assert snaps[0][1]["id"].tolist() == list(range(1, 61))
    pc = run["pair_contacts"]
    assert len(pc) > 0 and (pc["id_i"] < pc["id_j"]).all()
    assert pc["id_i"].isin(p["id"]).all() and pc["id_j"].isin(p["id"]).all()


def test_tiny_pile_base_carries_its_weight(tiny_run):
    scene, out = tiny_run
    run = read_run(out)
    p, base = run["particles"], run["base_contacts"]
    mass = sphere_mass_kg(scene["particles"]["diameter"]["value_m"],
                          scene["particles"]["density_kg_m3"])
    assert p["mass_kg"].to_numpy() == pytest.approx(mass)
    weight = len(p) * mass * scene["gravity_m_s2"]
    # Exact: with no other wall touched, the base load is the particles' net contact force of
    # the last step (pair forces cancel), whatever the motion: to rounding of ~60 terms.
    info = run["info"]
    assert info["n_contacts_with_other_walls"] == 0
    assert base["fn_N"].sum() == pytest.approx(info["particle_contact_force_sum_N"][1], rel=1e-12)
    # The weight balance of one instant: base load - weight = the momentum rate, which a heap of
    # this law never brings to zero (no rolling resistance; the overdamped wall dashpot turns a
    # vertical creep of 1e-5 m/s of one base particle into c v = 5e-5 N, more than its weight
    # of 3.5e-5 N).  Measured at the end of this pile: -1.0 %, -2.9 %, +1.6 % of the weight on
    # seeds 1-3 (this test runs seed 1); tolerance 3 %, the largest of those.
    assert base["fn_N"].sum() == pytest.approx(weight, rel=0.03)
    assert base["particle_id"].isin(p["id"]).all()
    # the heap spreads to both sides of the outlet
    assert base["x_m"].min() < 0 < base["x_m"].max()
    # Coulomb: with no tangential dashpot (ct = 0) the cap holds exactly.  (The x forces do not
    # sum to zero: the undamped tangential springs keep ringing at ~1e-14 J.)
    mu = scene["contact"]["particle_wall"]["friction"]
    assert scene["contact"]["particle_wall"]["ct_kg_s"] == 0.0
    assert (base["ft_N"].abs() <= mu * base["fn_N"].abs() * (1 + 1e-12)).all()


def test_same_scene_and_seed_is_bit_identical(tmp_path):
    scene = load_scene(SMOKE, {"particles.count": 30, "geometry.base_length_m": 0.06,
                               "numerics.snapshots": False})
    a = adapter.run(scene, tmp_path / "a", quiet=True)
    b = adapter.run(scene, tmp_path / "b", quiet=True)
    for name in ("particles.csv", "base_contacts.csv", "pair_contacts.csv", "timeseries.csv"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    ia, ib = read_run_info(a), read_run_info(b)
    assert ia["steps"] == ib["steps"]

def test_snapshots_are_output_only(tmp_path):
    """A pile with snapshots ends byte for byte as the same pile without them (the largest
    piles of the dip answer run without: config/dip_answer.yaml)."""
    over = {"particles.count": 30, "geometry.base_length_m": 0.06}
    a = adapter.run(load_scene(SMOKE, {**over, "numerics.snapshots": True}), tmp_path / "a",
                    quiet=True)
    b = adapter.run(load_scene(SMOKE, {**over, "numerics.snapshots": False}), tmp_path / "b",
                    quiet=True)
    assert (a / "snapshots" / "index.csv").exists() and not (b / "snapshots").exists()
    for name in ("particles.csv", "base_contacts.csv", "pair_contacts.csv", "timeseries.csv"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name



def test_failed_run_is_recorded(tmp_path):
    """No time to settle: the launcher records status failed, reason 'did not settle'."""
    scene = load_scene(SMOKE, {"particles.count": 20, "end.min_time_s": 0.06,
                               "end.max_time_s": 0.07})
    with pytest.raises(EngineFailure):
        launch("ours", scene, tmp_path / "f", quiet=True)
    info = read_run_info(tmp_path / "f")
    assert info["status"] == "failed" and info["reason"] == "did not settle"
    assert info["steps"] == round(0.07 / scene["numerics"]["dt_s"])
    assert info["diagnostics"]["kind"] == "protocol"


def test_check_refuses_what_it_cannot_run():
    scene = load_scene(SMOKE, {"numerics.neighbor_skin_m": 0.01})
    with pytest.raises(SceneError, match="neighbor_skin_m"):
        adapter.check(scene)
    adapter.check(load_scene(SMOKE))


def test_a_funnel_that_keeps_its_particles_while_rising_has_clogged(tmp_path):
    """The arch rides up with the funnel (never at rest): the run fails 'clogged' once the
    count in the funnel has not changed for 5 diameters of rise, not at max_time."""
    scene = load_scene(CROSSCHECK, CLOGGING_FUNNEL)
    info = failed_run_info("ours", scene, tmp_path / "c", "clogged")
    assert (info["status"], info["reason"]) == ("failed", "clogged")
    assert info["steps"] == clog_step(scene)
    d = info["diagnostics"]
    assert d["n_in_funnel"] == 30 and d["heap_at_rest"] is False
    assert d["funnel_count_unchanged_since_s"] == pytest.approx(0.1, abs=1e-5)


def test_clogged_funnel_is_a_failed_run(tmp_path):
    """An outlet narrower than a particle and a funnel that does not rise: the particles come
    to rest in the funnel, the run fails 'clogged' at the first check that ends rest_checks
    checks in a row at rest."""
    scene = load_scene(SMOKE, {"particles.count": 30, "construction.funnel_rise_speed_m_s": 0.0,
                               "geometry.funnel_outlet_width_m": 1.0e-3,
                               "end.min_time_s": 0.1, "end.max_time_s": 1.0})
    with pytest.raises(EngineFailure):
        launch("ours", scene, tmp_path / "c", quiet=True)
    info = read_run_info(tmp_path / "c")
    assert info["status"] == "failed" and info["reason"] == "clogged"
    assert info["diagnostics"]["n_in_funnel"] == 30
    end = scene["end"]
    assert info["steps"] == round((0.1 + (rest_checks(scene) - 1) * end["check_interval_s"]) /
                                  scene["numerics"]["dt_s"])
