"""YADE runs a small funnel pile through the adapter and writes a correct run directory.

The scene is smoke_mono with 40 particles and strongly damped contacts. The tangential dashpots
are non-zero, so every series-combined parameter is exercised. Piles of this contact law do not
come to rest on the flat base: it has no rolling resistance, so groups of spheres roll away as
gears (see decks/yade/README.md). The test therefore stops the run at t = 0.5 s, with a kinetic
energy threshold (1e-7 J per particle) above the rollers' energy. In this deterministic run
(seed 1, one thread) nothing is colliding at that instant, so the weight balance holds.
Whatever the instant, the base forces must add up to the particles' net contact force.
"""
import hashlib
import json

import numpy as np
import pytest

from conftest import CLOGGING_FUNNEL, ROOT, clog_step, failed_run_info, require_binary
from decks.yade import adapter
from rundir.contract import (BASE_CONTACT_COLUMNS, PAIR_CONTACT_COLUMNS, PARTICLE_COLUMNS,
                             RUN_JSON_FIELDS, EngineFailure, read_run, read_run_info,
                             read_snapshots)
from rundir.launch import launch
from scene.load import load_scene
from scene.protocol import in_funnel_mask

SMOKE = ROOT / "config/scenes/crosscheck_mono.yaml"
SMALL_PILE = {"particles.count": 40,
              "contact.particle_particle.cn_kg_s": 0.4, "contact.particle_wall.cn_kg_s": 0.7,
              "contact.particle_particle.ct_kg_s": 0.1, "contact.particle_wall.ct_kg_s": 0.15,
              "end.kinetic_energy_per_particle_J": 1e-7, "end.min_time_s": 0.5,
              "end.max_time_s": 1.0, "end.rest_checks": 1}
# One instant of a 40-particle pile "at rest" by the end test (heap kinetic energy, not elastic
# ringing): a rattling top pair with |vz| ~ 1e-3 m/s on these stiff contacts (w = sqrt(kn/m_eff)
# ~ 2.9e4 /s) carries a force amplitude m_eff w |vz| ~ 3 % of the pile's weight (measured here
# 1.6 %, seed 1, after the gate moved to the nearest step).  The exact balance (base load = the
# particles' net contact force) is test_base_forces_add_up_to_the_particles_net_contact_force.
WEIGHT_BALANCE_TOLERANCE = 0.03


@pytest.fixture(scope="module")
def small_pile(tmp_path_factory):
    require_binary("yade")
    scene = load_scene(SMOKE, SMALL_PILE)
    out = tmp_path_factory.mktemp("yade") / "run"
    launch("yade", scene, out, quiet=True)
    return scene, read_run(out)


def test_run_json_records_the_yade_run(small_pile):
    scene, run = small_pile
    info = run["info"]
    assert set(RUN_JSON_FIELDS) <= set(info)
    assert info["status"] == "ok" and info["reason"] is None
    assert info["engine"] == {"name": "yade", "version": adapter.engine_version()}
    assert info["engine"]["version"].startswith("20")
    assert info["seed"] == scene["seed"] and info["dt_s"] == scene["numerics"]["dt_s"]
    assert info["steps"] == round(info["simulated_time_s"] / info["dt_s"])
    assert info["simulated_time_s"] == pytest.approx(0.5, abs=2 * info["dt_s"])
    assert info["wall_time_s"] > info["engine_loop_wall_time_s"] > 0
    assert info["n_particles"] == 40 and info["n_lost"] == 0
    deck = (ROOT / "decks/yade/pile.py").read_bytes() + (run["dir"] / "yade_input.json").read_bytes()
    assert info["deck_sha256"] == hashlib.sha256(deck).hexdigest()
    assert "ended: settled" in (run["dir"] / "yade.log").read_text()


def test_contract_tables(small_pile):
    scene, run = small_pile
    assert list(run["particles"].columns) == list(PARTICLE_COLUMNS)
    assert list(run["base_contacts"].columns) == list(BASE_CONTACT_COLUMNS)
    assert list(run["pair_contacts"].columns) == list(PAIR_CONTACT_COLUMNS)
    p = run["particles"]
    assert sorted(p["id"]) == list(range(1, 41))
    assert np.allclose(p["radius_m"], 0.7e-3, rtol=1e-15)
    assert np.allclose(p["mass_kg"], 2500.0 * np.pi / 6 * 1.4e-3 ** 3, rtol=1e-14)
    b = run["base_contacts"]
    assert (b["fn_N"] > 0).all()
    assert set(b["particle_id"]) <= set(p["id"])
    assert (abs(b["x_m"]) <= scene["geometry"]["base_length_m"] / 2).all()
    # a particle touching the base has its centre one radius above it
    touching = p.set_index("id").loc[b["particle_id"]]
    assert np.allclose(touching["z_m"], touching["radius_m"], rtol=1e-3)
    # the forces are one step older than the positions: rollers move v dt (~1e-7 m) meanwhile
    assert np.allclose(touching["x_m"], b["x_m"].to_numpy(), rtol=0, atol=1e-6)


def test_weight_balance(small_pile):
    scene, run = small_pile
    weight = (run["particles"]["mass_kg"] * scene["gravity_m_s2"]).sum()
    base_load = run["base_contacts"]["fn_N"].sum()
    assert abs(base_load / weight - 1) < WEIGHT_BALANCE_TOLERANCE


def test_base_forces_add_up_to_the_particles_net_contact_force(small_pile):
    # pair forces cancel in the sum over particles; with no funnel contact left, what remains
    # is the base's push on the particles: sum of fn_N, whatever the motion
    scene, run = small_pile
    res = json.loads((run["dir"] / "yade_result.json").read_text())
    assert res["n_contacts_with_other_walls"] == 0
    fz = res["particle_contact_force_sum_N"][1]
    assert run["base_contacts"]["fn_N"].sum() == pytest.approx(fz, rel=1e-12)


def test_yade_built_the_scene_pair_values(small_pile):
    scene, run = small_pile
    found = json.loads((run["dir"] / "yade_result.json").read_text())["pair_values"]
    for kind in ("particle_particle", "particle_wall"):
        for name, want in scene["contact"][kind].items():
            lo, hi = found[kind][name]
            assert lo == pytest.approx(want, rel=1e-12, abs=1e-300), (kind, name)
            assert hi == pytest.approx(want, rel=1e-12, abs=1e-300), (kind, name)


def test_time_series_follows_the_protocol(small_pile):
    scene, run = small_pile
    ts = run["timeseries"]
    assert ts["n_in_funnel"].iloc[0] == 40 and ts["n_in_funnel"].iloc[-1] == 0
    assert (ts["n_lost"] == 0).all()
    assert ts["kinetic_energy_J"].iloc[0] == 0.0
    snaps = read_snapshots(run["dir"])
    assert len(snaps) == round(0.5 / scene["numerics"]["output_interval_s"]) + 1
    for t, df in snaps:
        row = ts[np.isclose(ts["t_s"], t, rtol=0, atol=1e-12)]
        assert int(row["n_in_funnel"].iloc[0]) == in_funnel_mask(scene, t, df["z_m"]).sum()
    # the funnel was still closed until the gate opened: nobody below the outlet
    t_open = scene["construction"]["settle_time_s"]
    before = [df for t, df in snaps if t < t_open]
    assert before and all(in_funnel_mask(scene, t_open, df["z_m"]).all() for df in before)


def test_run_ends_when_the_heap_is_at_rest_with_free_rollers_on_the_base(tmp_path):
    # the end rule (scene/protocol.py) leaves free particles rolling on the base out of the
    # energy: here they hold the mean over all particles above the 1e-9 J limit (a mean over
    # all would not end the run), while the heap is below it (both asserted below)
    require_binary("yade")
    # (and it must find the heap at rest at 3 checks in a row: the run ends 2 intervals later)
    scene = load_scene(SMOKE, dict(SMALL_PILE, **{"end.kinetic_energy_per_particle_J": 1e-9,
                                                  "end.min_time_s": 0.45, "end.rest_checks": 3,
                                                  "end.max_time_s": 0.6}))
    out = tmp_path / "run"
    launch("yade", scene, out, quiet=True)
    run = read_run(out)
    assert run["info"]["status"] == "ok"
    assert run["info"]["simulated_time_s"] == pytest.approx(
        0.45 + 2 * scene["end"]["check_interval_s"], abs=2 * scene["numerics"]["dt_s"])
    res = json.loads((run["dir"] / "yade_result.json").read_text())
    limit = scene["end"]["kinetic_energy_per_particle_J"]
    assert res["n_airborne"] == 0 and 0 < res["n_heap"] < res["n_remaining"]
    assert res["kinetic_energy_per_particle_J"] < limit
    ke_all = run["timeseries"]["kinetic_energy_J"].iloc[-1] / res["n_remaining"]
    assert ke_all > limit
    # the settled state has no airborne particle: each one is in a pair contact or on the base
    p = run["particles"].set_index("id")
    pairs = run["pair_contacts"]
    in_pair = set(pairs["id_i"]) | set(pairs["id_j"])
    assert in_pair | set(run["base_contacts"]["particle_id"]) == set(p.index)
    free = sorted(set(p.index) - in_pair)
    assert free and (p.loc[free, "z_m"] < p.loc[free, "radius_m"]).all()


def test_unsettled_run_is_recorded_as_failed(tmp_path):
    require_binary("yade")
    scene = load_scene(SMOKE, dict(SMALL_PILE, **{"end.kinetic_energy_per_particle_J": 1e-12,
                                                  "end.min_time_s": 0.08,
                                                  "end.max_time_s": 0.1}))
    out = tmp_path / "run"
    with pytest.raises(EngineFailure, match="did not settle"):
        launch("yade", scene, out, quiet=True)
    info = read_run_info(out)
    assert info["status"] == "failed" and "did not settle" in info["reason"]
    assert info["engine"]["name"] == "yade" and info["steps"] == round(0.1 / 2.2e-6)
    assert len(info["diagnostics"]["fastest_particles"]) == 5


def test_a_funnel_that_keeps_its_particles_while_rising_has_clogged(tmp_path):
    require_binary("yade")
    scene = load_scene(SMOKE, CLOGGING_FUNNEL)
    info = failed_run_info("yade", scene, tmp_path / "run", "clogged: 30 particles in the funnel")
    # YADE checks at the steps of scene.protocol.step_schedule, as ours and LIGGGHTS do
    assert info["status"] == "failed" and info["steps"] == clog_step(scene)
    assert len(info["diagnostics"]["particle_ids"]) == 30


def test_particles_left_in_the_funnel_fail_the_run_as_clogged(tmp_path):
    require_binary("yade")
    # an outlet narrower than a particle and a funnel that does not rise hold the particles in
    # the funnel; a threshold no motion exceeds ends the run at the first check with nothing
    # airborne (scene.protocol.heap_at_rest)
    scene = load_scene(SMOKE, dict(SMALL_PILE, **{"end.kinetic_energy_per_particle_J": 1.0,
                                                  "end.min_time_s": 0.06,
                                                  "construction.funnel_rise_speed_m_s": 0.0,
                                                  "geometry.funnel_outlet_width_m": 1.0e-3}))
    out = tmp_path / "run"
    with pytest.raises(EngineFailure, match="clogged"):
        launch("yade", scene, out, quiet=True)
    info = read_run_info(out)
    assert info["status"] == "failed" and info["simulated_time_s"] == pytest.approx(0.06, abs=1e-5)
    assert len(info["diagnostics"]["particle_ids"]) == 40
