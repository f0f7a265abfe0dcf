"""The LIGGGHTS path: rendering, the deck, the adapter, the run-directory contract.

Unit tests (no LIGGGHTS needed) check the translation scene -> variables / data file and the
dump -> contract conversions on hand-computed cases.  Integration tests run the real liggghts
binary on tiny scenes (seconds each); under CI=1 a missing binary fails them.
"""
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from decks.liggghts import adapter, render
from geometry.pile import initial_particles
from rundir.contract import (BASE_CONTACT_COLUMNS, PAIR_CONTACT_COLUMNS, PARTICLE_COLUMNS,
                             RUN_JSON_FIELDS, TIMESERIES_COLUMNS, EngineFailure, read_run,
                             read_run_info)
from rundir.launch import launch
from scene.load import SceneError, load_scene
from scene.protocol import LOST_BELOW_Z_M, heap_cluster, rest_checks
from tests.conftest import CLOGGING_FUNNEL, ROOT, clog_step, failed_run_info, require_binary

SMOKE = ROOT / "config" / "scenes" / "crosscheck_mono.yaml"
PROBES = ROOT / "decks" / "liggghts" / "probes"

# A pile of 40 that reaches the end criterion in 0.7 s of simulated time.  Mono spheres that
# leave the heap roll on the flat frictional base at constant speed (this contact law has no
# rolling resistance), carrying about 1e-8 J per particle, so the threshold sits above that and
# the base is long enough that none rolls off before the end.  A rolling sphere still presses on
# the base with exactly its weight, so the weight balance holds.
TINY_PILE = {"particles.count": 40, "geometry.base_length_m": 1.0, "end.min_time_s": 0.7,
             "end.max_time_s": 0.9, "end.kinetic_energy_per_particle_J": 3.0e-8}
# The end rule (scene/protocol.py) ignores debris rolling on the base: here the mean KE over all
# particles stays near 1e-8 J (rollers), above the 3e-9 J threshold, so a mean over all would not
# end the run; the heap (the contact cluster under the outlet) holds less.
HEAP_RULE = dict(TINY_PILE, **{"end.min_time_s": 0.6, "end.kinetic_energy_per_particle_J": 3.0e-9})
# A run cut short: the gate opens at 0.05 s, the funnel is still emptying at 0.1 s.
SHORT_RUN = {"particles.count": 40, "end.min_time_s": 0.06, "end.max_time_s": 0.1}


def read_vars(path):
    """{name: value text} of a rendered vars.liggghts."""
    out = {}
    for line in Path(path).read_text().splitlines():
        m = re.match(r'variable\s+(\S+)\s+index\s+("[^"]*"|\S+)\s*$', line)
        if m:
            out[m.group(1)] = m.group(2).strip('"')
    return out


def read_atoms(path):
    lines = Path(path).read_text().splitlines()
    start = lines.index("Atoms") + 2
    return np.array([[float(v) for v in line.split()] for line in lines[start:] if line.strip()])


# ------------------------------------------------------------------ unit tests

def test_rendered_vars_are_exactly_the_scene_numbers(tmp_path):
    scene = load_scene(SMOKE)
    render.render(scene, 1, tmp_path)
    v = read_vars(tmp_path / "vars.liggghts")
    pp, pw = scene["contact"]["particle_particle"], scene["contact"]["particle_wall"]
    expected = {
        "dt_s": scene["numerics"]["dt_s"], "gravity_m_s2": scene["gravity_m_s2"],
        "kn_pp_N_m": pp["kn_N_m"], "kt_pp_N_m": pp["kt_N_m"], "cn_pp_kg_s": pp["cn_kg_s"],
        "ct_pp_kg_s": pp["ct_kg_s"], "friction_pp": pp["friction"],
        "kn_pw_N_m": pw["kn_N_m"], "kt_pw_N_m": pw["kt_N_m"], "cn_pw_kg_s": pw["cn_kg_s"],
        "ct_pw_kg_s": pw["ct_kg_s"], "friction_pw": pw["friction"],
        "outlet_gap_m": scene["geometry"]["outlet_gap_m"],
        "base_length_m": scene["geometry"]["base_length_m"],
        "funnel_height_m": scene["geometry"]["funnel_height_m"],
        "funnel_rise_speed_m_s": scene["construction"]["funnel_rise_speed_m_s"],
        "ke_per_particle_limit_J": scene["end"]["kinetic_energy_per_particle_J"],
        # the protocol's step numbers (scene.protocol.step_schedule): nearest steps of its times
        "schedule_dt_s": scene["numerics"]["dt_s"],
        "settle_steps": round(scene["construction"]["settle_time_s"] / scene["numerics"]["dt_s"]),
        "min_steps": round(scene["end"]["min_time_s"] / scene["numerics"]["dt_s"]),
        "max_steps": round(scene["end"]["max_time_s"] / scene["numerics"]["dt_s"]),
        "check_steps": round(scene["end"]["check_interval_s"] / scene["numerics"]["dt_s"]),
        "output_steps": round(scene["numerics"]["output_interval_s"] / scene["numerics"]["dt_s"]),
        "lost_below_z_m": LOST_BELOW_Z_M, "n_particles": scene["particles"]["count"],
        "d_max_m": 1.4e-3, "mesh_half_depth_m": 2 * 1.4e-3,
        # 5 diameters of funnel rise (scene.protocol.CLOG_RISE_DIAMETERS) in steps
        "clog_window_steps": round(5 * 1.4e-3 / 0.01 / 2.2e-6),
    }
    for name, value in expected.items():
        assert float(v[name]) == value, name
    flag = "on" if scene["contact"]["clip_attractive_normal"] else "off"
    assert v["contact_options"].endswith(f"limitForce {flag}")
    # no rolling friction in the scene: the law without a rolling model (as before it existed)
    assert v["contact_model"] == "model hooke/stiffness tangential history"
    assert float(v["rolling_friction_pp"]) == 0.0 == float(v["rolling_friction_pw"])
    assert (tmp_path / "contact_law.liggghts").exists()
    assert v["snapshots"] == "1"
    rolling = load_scene(SMOKE, {"contact.particle_wall.rolling_friction": 0.2})
    render.render(rolling, 1, tmp_path / "rolling")
    v3 = read_vars(tmp_path / "rolling" / "vars.liggghts")
    assert v3["contact_model"].endswith("rolling_friction epsd2")
    assert float(v3["rolling_friction_pw"]) == 0.2 and float(v3["rolling_friction_pp"]) == 0.0
    for clip, flag in ((False, "off"), (True, "on")):
        other = load_scene(SMOKE, {"contact.clip_attractive_normal": clip,
                                   "numerics.snapshots": False})
        render.render(other, 1, tmp_path / flag)
        v2 = read_vars(tmp_path / flag / "vars.liggghts")
        assert (v2["contact_options"].split()[-1], v2["snapshots"]) == (flag, "0")


def test_particles_data_holds_the_initial_particles(tmp_path):
    scene = load_scene(SMOKE)
    render.render(scene, 7, tmp_path)
    atoms = read_atoms(tmp_path / "particles.data")
    ref = initial_particles(scene, 7)
    assert atoms.shape == (150, 7)
    np.testing.assert_array_equal(atoms[:, 0], ref["id"])
    assert set(atoms[:, 1]) == {render.PARTICLE_TYPE}
    np.testing.assert_array_equal(atoms[:, 2], ref["diameter_m"])
    assert set(atoms[:, 3]) == {scene["particles"]["density_kg_m3"]}
    np.testing.assert_array_equal(atoms[:, 4], ref["x_m"])
    assert set(atoms[:, 5]) == {0.0}                     # centres in the x-z plane
    np.testing.assert_array_equal(atoms[:, 6], ref["z_m"])
    assert sorted(p.name for p in (tmp_path / "meshes").iterdir()) == [
        "base.stl", "funnel_left.stl", "funnel_right.stl", "gate.stl"]


def test_a_rain_wider_than_its_base_lies_inside_the_box(tmp_path):
    """LIGGGHTS drops atoms outside the data file's box ("Did not assign all atoms correctly"),
    so the box spans the outermost release site, and the deck's change_box does too."""
    scene = load_scene(ROOT / "config/scenes/smoke_mono.yaml", {
        "construction.method": "rain", "geometry.base_length_m": 0.03,
        "construction.rain_width_m": 0.05, "particles.count": 250})
    render.render(scene, 1, tmp_path)
    atoms = read_atoms(tmp_path / "particles.data")
    lines = (tmp_path / "particles.data").read_text().splitlines()
    xlo, xhi = (float(v) for v in next(ln for ln in lines if ln.endswith("xlo xhi")).split()[:2])
    zlo, zhi = (float(v) for v in next(ln for ln in lines if ln.endswith("zlo zhi")).split()[:2])
    assert np.abs(atoms[:, 4]).max() > 0.015 + 4 * 1.4e-3          # beyond the base's margin
    assert xlo < atoms[:, 4].min() and atoms[:, 4].max() < xhi
    assert zlo < atoms[:, 6].min() and atoms[:, 6].max() < zhi
    v = read_vars(tmp_path / "vars.liggghts")
    assert float(v["release_half_width_m"]) == pytest.approx(np.abs(atoms[:, 4]).max(), rel=1e-12)


def test_deck_reads_only_variables_it_is_given(tmp_path):
    """Every ${name} and v_name in the deck is defined by the rendered vars or by the deck."""
    render.render(load_scene(SMOKE), 1, tmp_path)
    given = set(read_vars(tmp_path / "vars.liggghts")) | {"vars"}
    deck = render.DECK_PATH.read_text()
    code = "\n".join(line.split("#")[0] if not line.lstrip().startswith(("dump_modify", "write_dump"))
                     else line for line in deck.splitlines())
    defined = set(re.findall(r"^\s*variable\s+(\S+)", code, re.M)) | given
    used = set(re.findall(r"\$\{(\w+)\}", code)) | set(re.findall(r"\bv_(\w+)", code))
    assert used - defined == set()


def test_check_refuses_what_the_deck_cannot_run():
    with pytest.raises(SceneError, match="particles.inertia"):
        adapter.check(load_scene(SMOKE, {"particles.inertia": "disc"}))
    with pytest.raises(SceneError, match="end.check_interval_s"):
        adapter.check(load_scene(SMOKE, {"end.check_interval_s": 1.0e-6}))
    adapter.check(load_scene(SMOKE))


def test_deck_sha256_covers_deck_and_vars(tmp_path):
    scene = load_scene(SMOKE)
    render.render(scene, 1, tmp_path / "a")
    render.render(load_scene(SMOKE, {"numerics.dt_s": 2.0e-6}), 1, tmp_path / "b")
    sha_a = render.deck_sha256(tmp_path / "a")
    assert re.fullmatch(r"[0-9a-f]{64}", sha_a)
    assert sha_a != render.deck_sha256(tmp_path / "b")
    render.render(scene, 1, tmp_path / "c")
    assert render.deck_sha256(tmp_path / "c") == sha_a


def test_log_parsing():
    log = ("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd)\n"
           "stressdip-end status=failed reason=clogged step=1200 time_s=0.0026400 n_kept=38 "
           "n_in_funnel=2 ke_per_particle_J=1.5e-13\n")
    assert adapter.version_from_log(log) == "LIGGGHTS-PUBLIC 3.8.0"
    assert adapter.end_record(log) == {
        "status": "failed", "reason": "clogged", "steps": 1200, "simulated_time_s": 0.00264,
        "n_kept": 38, "n_in_funnel": 2, "ke_per_particle_J": 1.5e-13}
    assert adapter.liggghts_error(log) is None
    assert adapter.liggghts_error("x\nERROR on proc 0: assertion failed (a.h:1)\n") == \
        "ERROR on proc 0: assertion failed (a.h:1)"


def test_base_contacts_keep_mesh_zero_and_flip_the_force():
    """Force on the particle (fx, fz) -> force on the base (ft = -fx, fn = +fz); a particle on
    both base triangles is one row; contacts with mesh 1 (a funnel plate) are not base contacts."""
    wall = pd.DataFrame(
        [[0.001, 0, 0, 0.001, 0, 7e-4, 0, 0, 3, 1e-6, 0, 2e-5],
         [0.001, 0, 0, 0.001, 0, 7e-4, 0, 1, 3, 2e-6, 0, 1e-5],
         [-0.01, 0, 0, -0.01, 0, 7e-4, 0, 1, 5, -4e-6, 0, 3.5e-5],
         [0.004, 0, 0.021, 0.0047, 0, 0.021, 1, 0, 7, 9e-6, 0, 9e-6]],
        columns=adapter.WALL_LOCAL)
    particles = pd.DataFrame({"id": [3, 5, 7], "radius_m": [7e-4, 6e-4, 7e-4]})
    base = adapter.base_contacts_table(wall, particles)
    assert list(base.columns) == list(BASE_CONTACT_COLUMNS)
    assert base["particle_id"].tolist() == [3, 5]
    np.testing.assert_allclose(base["fn_N"], [3e-5, 3.5e-5], rtol=0, atol=1e-20)
    np.testing.assert_allclose(base["ft_N"], [-3e-6, 4e-6], rtol=0, atol=1e-20)
    np.testing.assert_allclose(base["x_m"], [0.001, -0.01])
    np.testing.assert_allclose(base["radius_m"], [7e-4, 6e-4])


def test_pair_contacts_compression_positive():
    """j straight above i, pressing it down with 2 N and pulling it sideways with 0.3 N."""
    pair = pd.DataFrame([[0, 0, 0, 0, 0, 1e-3, 1, 2, 0, 0.3, 0.0, -2.0, 0, 0, 5e-4]],
                        columns=adapter.PAIR_LOCAL)
    t = adapter.pair_contacts_table(pair)
    assert list(t.columns) == list(PAIR_CONTACT_COLUMNS)
    assert (t["id_i"][0], t["id_j"][0]) == (1, 2)
    assert t["fn_N"][0] == pytest.approx(2.0, abs=1e-15)
    assert t["ft_N"][0] == pytest.approx(0.3, abs=1e-15)
    assert (t["x_m"][0], t["z_m"][0]) == (0.0, 5e-4)


def test_bad_mpi_rank_count_is_refused(monkeypatch):
    monkeypatch.setenv(adapter.MPI_RANKS_ENV, "two")
    with pytest.raises(EngineFailure, match="STRESSDIP_MPI_RANKS"):
        adapter.mpi_ranks_from_env()
    monkeypatch.setenv(adapter.MPI_RANKS_ENV, "2")
    assert adapter.mpi_ranks_from_env() == 2


# ------------------------------------------------------------------ integration tests

def run_by_hand(work, *var_args, mpi_ranks=1, timeout=120):
    """cd work && liggghts -in pile.liggghts -var vars vars.liggghts [-var NAME VALUE ...]"""
    cmd = ["liggghts", "-in", str(render.DECK_PATH), "-var", "vars", "vars.liggghts"]
    for name, value in var_args:
        cmd += ["-var", name, str(value)]
    if mpi_ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(mpi_ranks)] + cmd
    # LIGGGHTS' MPI abort can cut a multibyte character: decode leniently
    proc = subprocess.run(["stdbuf", "-oL"] + cmd, cwd=work, capture_output=True, text=True,
                          errors="replace", timeout=timeout)
    return proc.returncode, proc.stdout + proc.stderr


def first_rest_step(scene):
    """Step of the end when the heap is at rest from the first check on: rest_checks checks in
    a row (the deck's rounding: round(min_time/dt) + k round(check_interval/dt))."""
    end, dt = scene["end"], scene["numerics"]["dt_s"]
    return round(end["min_time_s"] / dt) + (rest_checks(scene) - 1) * round(
        end["check_interval_s"] / dt)


def test_tiny_pile_writes_the_contract(tmp_path):
    require_binary("liggghts")
    scene = load_scene(SMOKE, TINY_PILE)
    out = tmp_path / "liggghts"
    launch("liggghts", scene, out, quiet=True)
    run = read_run(out)
    info = run["info"]
    assert set(RUN_JSON_FIELDS) <= set(info)
    assert info["status"] == "ok" and info["reason"] is None
    assert info["engine"] == {"name": "liggghts", "version": "LIGGGHTS-PUBLIC 3.8.0"}
    assert info["seed"] == scene["seed"] and info["dt_s"] == scene["numerics"]["dt_s"]
    assert info["steps"] == first_rest_step(scene)
    assert info["simulated_time_s"] == pytest.approx(info["steps"] * 2.2e-6, rel=1e-9)
    assert info["wall_time_s"] > 0
    assert re.fullmatch(r"[0-9a-f]{64}", info["deck_sha256"])
    assert info["n_lost"] == 0
    for f in ("log.liggghts", "vars.liggghts", "pile.liggghts"):
        assert (out / f).is_file()
    assert not adapter.work_dir_for(out).exists()

    particles, base = run["particles"], run["base_contacts"]
    assert list(particles.columns) == list(PARTICLE_COLUMNS)
    assert sorted(particles["id"]) == list(range(1, 41))
    assert list(run["timeseries"].columns) == list(TIMESERIES_COLUMNS)
    assert run["timeseries"]["n_lost"].max() == 0
    assert run["timeseries"]["n_in_funnel"].iloc[-1] == 0
    assert list(run["pair_contacts"].columns) == list(PAIR_CONTACT_COLUMNS)
    assert (run["pair_contacts"]["fn_N"] > 0).all()
    # all particles rest on the base or on each other: the base carries the whole weight, up to
    # the creep of a heap this small (no rolling resistance; at the end test's 3e-8 J per heap
    # particle its base force is 1.9 % under the weight)
    weight = (particles["mass_kg"] * scene["gravity_m_s2"]).sum()
    assert base["fn_N"].sum() == pytest.approx(weight, rel=0.03)
    assert (base["fn_N"] > 0).all()
    np.testing.assert_allclose(particles["mass_kg"], 2500.0 * np.pi / 6 * 1.4e-3 ** 3, rtol=1e-12)


def test_run_ends_when_the_heap_is_at_rest_with_free_rollers_on_the_base(tmp_path):
    require_binary("liggghts")
    scene = load_scene(SMOKE, HEAP_RULE)
    out = tmp_path / "liggghts"
    launch("liggghts", scene, out, quiet=True)
    run = read_run(out)
    info = run["info"]
    assert info["status"] == "ok" and info["steps"] == first_rest_step(scene)
    end = (out / "log.liggghts").read_text().split("stressdip-end")[-1]
    fields = dict(f.split("=", 1) for f in end.split())
    limit = scene["end"]["kinetic_energy_per_particle_J"]
    assert float(fields["ke_per_particle_J"]) < limit < float(fields["ke_per_particle_all_J"])
    assert 1 < int(fields["n_heap"]) < 40 and int(fields["n_airborne"]) == 0
    # the deck's heap (cluster/atom) is scene.protocol.heap_cluster of its own final contacts,
    # member for member (mono sizes: linked centres closer than d = touching)
    ours, deck = heap_members(run)
    assert ours == deck and len(deck) == int(fields["n_heap"])
    # the settled state has no airborne particle: each one is in a pair contact or on the base
    p = run["particles"].set_index("id")
    pairs = run["pair_contacts"]
    in_pair = set(pairs["id_i"]) | set(pairs["id_j"])
    on_base = set(run["base_contacts"]["particle_id"])
    assert in_pair | on_base == set(p.index)
    free = sorted(set(p.index) - in_pair)
    assert free and (p.loc[free, "z_m"] < p.loc[free, "radius_m"]).all()


def heap_members(run):
    """(ids of scene.protocol.heap_cluster on the run's final contacts, ids of the deck's own
    end-test heap from heap_final.txt)."""
    p0 = run["particles"].reset_index(drop=True)
    index = {pid: k for k, pid in enumerate(p0["id"])}
    pc = run["pair_contacts"]
    heap = heap_cluster(pc["id_i"].map(index), pc["id_j"].map(index), p0["x_m"], p0["z_m"])
    dump = adapter.read_dump(run["dir"] / "heap_final.txt")
    return (set(p0["id"][heap].astype(int)),
            set(dump["id"][dump["v_in_heap"] > 0.5].astype(int)))


def test_multi_sized_pile_runs_and_its_heap_contains_the_contact_cluster(tmp_path):
    """Sizes 1.35-1.65 mm: the deck runs (cluster/atom's cutoff is the largest drawn diameter;
    with the scene's 1.65 mm LIGGGHTS refused every uniform-size scene: 'cutoff is longer than
    pairwise cutoff').  cluster/atom links centres closer than that diameter, so two smaller
    neighbours a little apart are linked too: the deck's heap holds heap_cluster's and may be
    larger (measured here: 10 against 3 at the end)."""
    require_binary("liggghts")
    scene = load_scene(SMOKE, dict(HEAP_RULE, **{
        "particles.diameter": {"distribution": "uniform", "min_m": 1.35e-3, "max_m": 1.65e-3},
        "geometry.slab_thickness_m": 1.65e-3}))
    out = tmp_path / "liggghts"
    launch("liggghts", scene, out, quiet=True)
    run = read_run(out)
    assert run["info"]["status"] == "ok"
    ours, deck = heap_members(run)
    assert ours and ours <= deck


def test_deck_runs_by_hand_with_var_overrides_and_stays_planar(tmp_path):
    require_binary("liggghts")
    render.render(load_scene(SMOKE, SHORT_RUN), 1, tmp_path)
    rc, log = run_by_hand(tmp_path, ("max_steps", "40000"))
    assert rc == 0, log[-2000:]
    end = adapter.end_record(log)
    # the override wins over the rendered round(0.1 s / 2.2e-6 s) = 45455 steps
    assert end["steps"] == 40000
    assert end["simulated_time_s"] == pytest.approx(40000 * 2.2e-6, rel=1e-12)
    assert (end["status"], end["reason"]) == ("failed", "did_not_settle")
    final = adapter.read_dump(tmp_path / "post" / "particles_final.txt")
    assert len(final) == 40
    # quasi-2D: centres stay at y = 0, spin only about y
    assert (final["y"] == 0).all() and (final["vy"] == 0).all()
    spin_y = final["omegay"].abs().max()
    assert spin_y > 1.0
    assert final[["omegax", "omegaz"]].abs().to_numpy().max() < 1e-9 * spin_y
    snaps = adapter.snapshot_list(tmp_path / "post", 2.2e-6)
    # every output_steps = round(0.02 s / 2.2e-6 s) = 9091 steps (scene.protocol.step_schedule)
    assert [t for t, _ in snaps][:5] == pytest.approx([k * 9091 * 2.2e-6 for k in range(5)],
                                                      rel=1e-12, abs=1e-15)


def test_a_dt_override_by_hand_is_refused_not_run_on_stale_step_numbers(tmp_path):
    require_binary("liggghts")
    render.render(load_scene(SMOKE, SHORT_RUN), 1, tmp_path)
    rc, log = run_by_hand(tmp_path, ("dt_s", "2.0e-6"))
    assert rc != 0
    assert "re-render" in log


def test_run_that_does_not_settle_is_recorded_as_failed(tmp_path):
    require_binary("liggghts")
    scene = load_scene(SMOKE, SHORT_RUN)
    out = tmp_path / "liggghts"
    with pytest.raises(EngineFailure, match="did not settle"):
        launch("liggghts", scene, out, quiet=True)
    info = read_run_info(out)
    assert (info["status"], info["reason"]) == ("failed", "did not settle")
    assert info["steps"] == round(0.1 / 2.2e-6)
    assert any("stressdip-end" in line for line in info["diagnostics"]["log_tail"])
    # the work directory stays for a rerun by hand
    assert (adapter.work_dir_for(out) / "vars.liggghts").is_file()


def test_a_funnel_that_keeps_its_particles_while_rising_has_clogged(tmp_path):
    require_binary("liggghts")
    scene = load_scene(SMOKE, CLOGGING_FUNNEL)
    info = failed_run_info("liggghts", scene, tmp_path / "liggghts", "clogged")
    assert (info["status"], info["reason"]) == ("failed", "clogged")
    assert info["steps"] == clog_step(scene)


def test_liggghts_error_is_reported(tmp_path):
    require_binary("liggghts")
    render.render(load_scene(SMOKE, SHORT_RUN), 1, tmp_path)
    rc, log = run_by_hand(tmp_path, ("data_file", "missing.data"))
    assert rc != 0
    assert "missing.data" in adapter.liggghts_error(log)
    assert adapter.end_record(log) is None


def test_mpi_two_ranks_run_the_same_deck(tmp_path):
    require_binary("liggghts")
    require_binary("mpirun")
    render.render(load_scene(SMOKE, SHORT_RUN), 1, tmp_path)
    rc, log = run_by_hand(tmp_path, ("max_steps", str(round(0.07 / 2.2e-6))), mpi_ranks=2)
    assert rc == 0, log[-2000:]
    assert "1 by 1 by 2 MPI processor grid" in log or "2 by 1 by 1 MPI processor grid" in log
    end = adapter.end_record(log)
    assert end["steps"] == round(0.07 / 2.2e-6) and end["n_kept"] == 40
    assert len(adapter.read_dump(tmp_path / "post" / "particles_final.txt")) == 40


def test_dimension2_granular_runs_but_not_with_mesh_walls(tmp_path):
    """Why the deck is 3D with a y-slab: LIGGGHTS 3.8 runs 2D granular particles against a plane
    wall, but stops at setup as soon as a mesh wall (the funnel needs them) is present."""
    require_binary("liggghts")
    for f in PROBES.iterdir():
        shutil.copy(f, tmp_path)
    ok = subprocess.run(["stdbuf", "-oL", "liggghts", "-in", "dimension2.liggghts", "-var",
                         "use_mesh", "0", "-log", "none"], cwd=tmp_path, capture_output=True,
                        text=True, errors="replace", timeout=60)
    assert ok.returncode == 0 and "probe-end dimension=2 use_mesh=0 completed" in ok.stdout
    mesh = subprocess.run(["stdbuf", "-oL", "liggghts", "-in", "dimension2.liggghts", "-var",
                           "use_mesh", "1", "-log", "none"], cwd=tmp_path, capture_output=True,
                          text=True, errors="replace", timeout=60)
    # (its crash message may end in bytes of garbage memory: decoded with replacement)
    assert mesh.returncode != 0
    assert "assertion failed" in adapter.liggghts_error(mesh.stdout + mesh.stderr)


# A rain control like tests/test_rain_control.py's (250 mono 1.4 mm spheres released over 50 mm
# onto a 30 mm base, the paper's overdamped law of the smoke scene): ~12 s of LIGGGHTS.  The
# outermost release sites lie beyond the base ends by more than the box's 4 d margin.
RAIN = {"construction.method": "rain", "geometry.base_length_m": 0.03,
        "construction.rain_width_m": 0.05, "particles.count": 250,
        "end.kinetic_energy_per_particle_J": 1e-11, "numerics.snapshots": False}


def test_rain_pile_runs_on_liggghts_as_on_ours(tmp_path):
    """The deck's rain (funnel = 0): base mesh only, no gate, no lift, the particles falling from
    their release rows from t = 0.  Until the rows reach the base and the grains start to collide
    chaotically, LIGGGHTS' kinetic energy and lost count follow ours to 1 % (the same release,
    gravity, walls and removal); the pile then comes to rest under the rain with what is left on
    the base."""
    require_binary("liggghts")
    scene = load_scene(ROOT / "config/scenes/smoke_mono.yaml", RAIN)
    text = (render.render(adapter.check(scene), 1, tmp_path / "work") / "vars.liggghts").read_text()
    assert re.search(r"^variable funnel +index 0$", text, re.M)
    assert sorted(p.name for p in (tmp_path / "work" / "meshes").iterdir()) == ["base.stl"]
    runs = {}
    for engine in ("liggghts", "ours"):
        launch(engine, scene, tmp_path / engine, quiet=True)
        runs[engine] = read_run(tmp_path / engine)
    lig, ours = runs["liggghts"], runs["ours"]
    assert lig["info"]["status"] == "ok" and ours["info"]["status"] == "ok"
    ts = {e: r["timeseries"].assign(t=lambda d: d["t_s"].round(6)).set_index("t") for e, r in runs.items()}
    for t in (0.04, 0.06, 0.08, 0.1):
        assert ts["liggghts"].loc[t, "kinetic_energy_J"] == pytest.approx(
            ts["ours"].loc[t, "kinetic_energy_J"], rel=0.01)
        assert ts["liggghts"].loc[t, "n_lost"] == ts["ours"].loc[t, "n_lost"]
    assert (lig["timeseries"]["n_in_funnel"] == 0).all()
    sites = initial_particles(scene, 1)["x_m"]
    bx = lig["base_contacts"]["x_m"]
    assert bx.min() > sites.min() and bx.max() < sites.max()
    p = lig["particles"]
    assert lig["info"]["n_lost"] > 0 and len(p) + lig["info"]["n_lost"] == 250
    assert (np.abs(p["x_m"]) <= 0.015 + p["radius_m"]).all()
    weight = (p["mass_kg"] * scene["gravity_m_s2"]).sum()
    assert lig["base_contacts"]["fn_N"].sum() == pytest.approx(weight, rel=0.03)


def test_a_multi_sized_rain_that_loses_its_largest_grain_runs_to_the_end(tmp_path):
    """cluster/atom refuses a cutoff above twice the largest radius present; a rain loses most
    of its grains, the largest among them, and the deck then relinks the heap to twice the
    largest radius kept (before the next run) instead of stopping with that error."""
    require_binary("liggghts")
    scene = load_scene(ROOT / "config/scenes/paper_multi.yaml", {
        "particles.inertia": "sphere", "construction.method": "rain", "particles.count": 300,
        "geometry.base_length_m": 0.02, "construction.rain_width_m": 0.06,
        "numerics.snapshots": False, "end.max_time_s": 2.0, "seed": 2})
    launch("liggghts", scene, tmp_path / "run", quiet=True)
    run = read_run(tmp_path / "run")
    assert run["info"]["status"] == "ok"
    drawn = initial_particles(scene, 2)["diameter_m"]
    kept = 2 * run["particles"]["radius_m"]
    assert kept.max() < max(drawn) and run["info"]["n_lost"] > 250
