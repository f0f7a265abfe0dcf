"""Scene files: presets are valid and match Table 1; every bad-scene case is refused by name."""
import math
import subprocess
import sys

import pytest
import yaml

from conftest import ROOT
from scene.derived import (damping_for_restitution_kg_s, leapfrog_dt_bound_s,
                           restitution_coefficient, sphere_mass_kg, stability_bounds_s)
from scene.load import DENSE_PACKING_DT_FRACTION, SceneError, load_scene, scene_hash, validate
from scene.protocol import clog_window_steps, funnel_clogged

SMOKE = ROOT / "config/scenes/smoke_mono.yaml"


def smoke():
    return yaml.safe_load(SMOKE.read_text())


def test_presets_validate():
    for name in ("smoke_mono", "paper_mono", "paper_multi"):
        load_scene(ROOT / f"config/scenes/{name}.yaml")


def test_paper_preset_is_table1_in_si():
    # Table 1 x units: rho0 = 2500 kg/m3, g = 9.8 m/s2, d0 = 1 mm
    rho0, g, d0 = 2500.0, 9.8, 1e-3
    s = load_scene(ROOT / "config/scenes/paper_mono.yaml")
    pp, pw = s["contact"]["particle_particle"], s["contact"]["particle_wall"]
    assert pp["kn_N_m"] == pytest.approx(6.006e4 * rho0 * g * d0 ** 2, rel=1e-5)
    assert pp["kt_N_m"] == pytest.approx(3.006e4 * rho0 * g * d0 ** 2, rel=1e-5)
    assert pp["cn_kg_s"] == pytest.approx(4.024e3 * rho0 * g ** 0.5 * d0 ** 2.5, rel=1e-5)
    assert pw["cn_kg_s"] == pytest.approx(2.01e4 * rho0 * g ** 0.5 * d0 ** 2.5, rel=1e-5)
    assert s["numerics"]["dt_s"] == pytest.approx(5.2711e-5 * math.sqrt(d0 / g), rel=1e-5)


def test_hand_values_of_derived_quantities():
    m = sphere_mass_kg(2e-3, 3000.0)
    assert m == pytest.approx(3000.0 * math.pi * 8e-9 / 6)
    # undamped spring: 2/omega; strong dashpot: tends to 2 m / c
    assert leapfrog_dt_bound_s(100.0, 0.0, 1e-3) == pytest.approx(2 / math.sqrt(1e5))
    assert leapfrog_dt_bound_s(100.0, 100.0, 1e-3) == pytest.approx(2e-5, rel=1e-3)
    c = damping_for_restitution_kg_s(0.3, 1000.0, 1e-4)
    assert restitution_coefficient(1000.0, c, 1e-4) == pytest.approx(0.3, rel=1e-12)


def test_paper_dt_is_set_by_the_wall_dashpot():
    s = load_scene(ROOT / "config/scenes/paper_mono.yaml")
    b = stability_bounds_s(s)
    assert min(b, key=b.get) == "particle-wall normal"
    m = sphere_mass_kg(1.4e-3, 2500.0)
    assert b["particle-wall normal"] == pytest.approx(2 * m / 4.97450, rel=0.01)


def test_hash_changes_with_any_field():
    a = load_scene(SMOKE)
    b = load_scene(SMOKE, {"contact.particle_particle.friction": 0.5})
    assert scene_hash(a) != scene_hash(b)
    assert scene_hash(a) == scene_hash(load_scene(SMOKE))


@pytest.mark.parametrize("mutate, message", [
    (lambda s: s["contact"]["particle_particle"].pop("kn_N_m"),
     "contact.particle_particle.kn_N_m is missing"),
    (lambda s: s["particles"].__setitem__("count", "many"), "particles.count"),
    (lambda s: s["contact"]["particle_wall"].__setitem__("kn_N_m", -5.0),
     "contact.particle_wall.kn_N_m"),
    (lambda s: s["numerics"].__setitem__("dt_s", 1e-4), "above the stability bound"),
    (lambda s: s.pop("seed"), "seed is missing"),
    (lambda s: s["particles"].__setitem__("inertia", "cube"), "particles.inertia"),
    (lambda s: s["particles"].__setitem__("diameter", {"distribution": "uniform", "min_m": 2e-3,
                                                       "max_m": 1e-3}), "exceeds max_m"),
    (lambda s: s["end"].__setitem__("min_time_s", 0.01), "after the gate opens"),
    (lambda s: s["geometry"].__setitem__("slab_thickness_m", 1e-4), "slab_thickness_m"),
])
def test_bad_scene_is_refused_with_the_field_named(mutate, message):
    s = smoke()
    mutate(s)
    with pytest.raises(SceneError, match=message):
        validate(s)


def test_dt_refusal_quotes_the_bound():
    s = smoke()
    bound = min(stability_bounds_s(s).values())
    s["numerics"]["dt_s"] = bound * 1.001
    with pytest.raises(SceneError, match=f"{bound:.4g}"):
        validate(s)
    s["numerics"]["dt_s"] = bound * 0.999
    with pytest.raises(SceneError, match="dense-packing limit"):
        validate(s)


def test_dt_above_the_dense_packing_limit_is_refused_with_limit_and_bound():
    """Below the per-contact bound but above 0.70 of it (a packed heap's collective bound,
    validation/hard_cases): refused, the message giving the limit and the per-contact bound."""
    s = smoke()
    bound = min(stability_bounds_s(s).values())
    limit = DENSE_PACKING_DT_FRACTION * bound
    s["numerics"]["dt_s"] = 0.9 * bound             # the speed-error study's dt_0.90
    with pytest.raises(SceneError, match=f"dense-packing limit {limit:.4g} s .*"
                                         f"per-contact stability bound {bound:.4g} s"):
        validate(s)
    s["numerics"]["dt_s"] = limit * 1.0001
    with pytest.raises(SceneError, match="numerics.dt_s"):
        validate(s)
    s["numerics"]["dt_s"] = limit
    validate(s)


def test_launcher_refuses_bad_scene_before_any_work(tmp_path):
    bad = tmp_path / "bad.yaml"
    s = smoke()
    s["contact"]["particle_particle"]["kn_N_m"] = -1.0
    bad.write_text(yaml.safe_dump(s))
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "rundir.launch", "--engine", "ours", "--scene",
                        str(bad), "--out", str(out)], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 2
    assert "contact.particle_particle.kn_N_m" in r.stderr
    assert not out.exists()
    assert list(tmp_path.iterdir()) == [bad]


def test_override_parsing_reads_numbers_without_a_dot():
    from scene.load import parse_override
    assert parse_override("end.kinetic_energy_per_particle_J=5e-10") == (
        "end.kinetic_energy_per_particle_J", 5e-10)
    assert parse_override("particles.count=300") == ("particles.count", 300)
    assert parse_override("contact.clip_attractive_normal=false") == (
        "contact.clip_attractive_normal", False)
    assert parse_override("construction.method=rain") == ("construction.method", "rain")


def test_heap_cluster_is_the_contact_cluster_under_the_outlet():
    from scene.protocol import heap_cluster
    # 0-1-2 touch in a chain around x = 0; 3-4 are a pair rolling together far away; 5 alone
    x = [-1.0, 0.1, 1.0, 50.0, 51.0, -30.0]
    z = [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    heap = heap_cluster([0, 1, 3], [1, 2, 4], x, z)
    assert list(heap) == [True, True, True, False, False, False]
    # the cluster under the outlet wins even when another one is larger
    heap = heap_cluster([0, 1, 2, 5], [1, 2, 3, 4], [9.0, 10.0, 11.0, 12.0, 0.3, 0.5], [0.5] * 6)
    assert list(heap) == [False, False, False, False, True, True]
    # a rattler without contacts right under the apex is no seed: the heap around it is
    heap = heap_cluster([1, 2], [2, 3], [0.0, -1.5, 1.5, 2.0], [0.5, 1.5, 1.5, 0.5])
    assert list(heap) == [False, True, True, True]
    # nobody touches anybody: the nearest particle alone
    assert list(heap_cluster([], [], [3.0, 0.2], [0.5, 0.5])) == [False, True]


def test_contact_components_labels_each_cluster_by_its_smallest_index():
    import numpy as np
    from scene.protocol import contact_components
    # 4-2-0 a chain, 1-3 a pair, 5 alone: labels are the smallest index of each cluster
    lab = contact_components(6, np.array([4, 1, 2]), np.array([2, 3, 0]))
    assert lab.tolist() == [0, 1, 0, 1, 0, 5]
    assert contact_components(3, np.array([], dtype=np.int64), np.array([], dtype=np.int64)).tolist() == [0, 1, 2]
    # random graphs and shuffled paths (the slowest case of label propagation) against a
    # plain union-find
    rng = np.random.default_rng(3)
    for trial in range(60):
        n = int(rng.integers(1, 300))
        if trial % 2:
            p = rng.permutation(n)
            i, j = p[:-1], p[1:]
        else:
            i, j = rng.integers(0, n, n), rng.integers(0, n, n)
        parent = list(range(n))

        def root(a):
            while parent[a] != a:
                a = parent[a]
            return a
        for a, b in zip(i.tolist(), j.tolist()):
            ra, rb = root(a), root(b)
            parent[max(ra, rb)] = min(ra, rb)
        want = [root(a) for a in range(n)]
        assert contact_components(n, i.astype(np.int64), j.astype(np.int64)).tolist() == want


def test_heap_at_rest_leaves_debris_out_and_waits_for_airborne_particles():
    from scene.protocol import heap_at_rest
    ke = [1e-13, 1e-13, 5e-9, 0.0]
    vke = [0.0, 0.0, 0.0, 0.0]
    heap = [True, True, False, False]
    n_pp = [1, 1, 0, 0]
    on_base = [True, False, True, False]
    # the roller (index 2) is ignored; index 3 is airborne: not at rest
    assert heap_at_rest(ke, vke, heap, n_pp, on_base, 1e-12) == (False, 1e-13, 1)
    on_base[3] = True
    assert heap_at_rest(ke, vke, heap, n_pp, on_base, 1e-12) == (True, 1e-13, 0)
    # a free particle bouncing on the base counts with its vertical energy
    vke[2] = 3.8e-12
    assert heap_at_rest(ke, vke, heap, n_pp, on_base, 1e-12) == (False, pytest.approx(2e-12), 0)
    # a heap moving faster than the threshold is not at rest
    assert heap_at_rest([2e-12, 4e-12], [0, 0], [True, True], [1, 1], [True, True], 1e-12) == (
        False, 3e-12, 0)
    # no heap (the particle under the outlet touches nothing): the mean over all decides
    assert heap_at_rest([1e-13, 3e-13], [0, 0], [True, False], [0, 0], [True, True], 1e-12) == (
        True, 2e-13, 0)


def test_heap_at_rest_leaves_a_cart_rolling_on_the_base_out():
    from scene.protocol import heap_at_rest
    # three heap particles at rest, and a cart of three (two on the base, one on top: that one
    # touches no wall) rolling together at 1e-9 J each
    ke = [1e-13, 1e-13, 1e-13, 1e-9, 1e-9, 1e-9]
    heap = [True, True, True, False, False, False]
    n_pp = [2, 1, 1, 1, 1, 2]
    on_base = [True, False, True, True, True, False]
    assert heap_at_rest(ke, [0.0] * 6, heap, n_pp, on_base, 1e-12) == (
        True, pytest.approx(1e-13), 0)
    # ... but only with their horizontal motion: a cart bouncing on the base counts
    vke = [0.0, 0.0, 0.0, 3e-12, 0.0, 0.0]
    assert heap_at_rest(ke, vke, heap, n_pp, on_base, 1e-12) == (False, pytest.approx(1.1e-12), 0)


def test_clog_window_is_five_diameters_of_funnel_rise():
    # smoke_mono: 1.4 mm, 0.01 m/s, dt 1e-6 s: 5 * 1.4e-3 / 0.01 = 0.7 s = 700000 steps
    assert clog_window_steps(load_scene(SMOKE)) == 700000
    multi = load_scene(ROOT / "config/scenes/paper_multi.yaml")      # the largest diameter
    assert clog_window_steps(multi) == round(5 * 1.65e-3 / 0.01 / multi["numerics"]["dt_s"])
    rain = load_scene(ROOT / "config/scenes/smoke_mono.yaml", {"construction.method": "rain"})
    still = load_scene(ROOT / "config/scenes/smoke_mono.yaml",
                       {"construction.funnel_rise_speed_m_s": 0.0})
    assert clog_window_steps(rain) is None and clog_window_steps(still) is None


def test_funnel_clogged_needs_an_unchanged_nonempty_count_for_the_window():
    since = None
    seen = []
    for n, step in ((50, 100), (40, 110), (40, 120), (40, 139), (40, 140), (0, 200), (0, 900)):
        clogged, since = funnel_clogged(n, step, since, 30)
        seen.append((clogged, since))
    assert seen == [(False, (50, 100)), (False, (40, 110)), (False, (40, 110)),
                    (False, (40, 110)), (True, (40, 110)), (False, (0, 200)), (False, (0, 200))]
    assert funnel_clogged(40, 10 ** 9, (40, 0), None) == (False, (40, 0))   # no rising funnel


def test_every_scene_field_has_a_meaning_and_explain_shows_it():
    from scene.load import explain_rows
    rows = explain_rows(smoke())
    assert rows and all(meaning for _, _, _, meaning in rows)
    by_field = {f: (v, u) for f, v, u, _ in rows}
    assert by_field["contact.particle_particle.kn_N_m"] == (1471.47, "N/m")
    assert by_field["numerics.max_overlap_fraction"] == ("(default) 0.3", "")
    assert by_field["numerics.neighbor_skin_m"][0] == "-"


def test_optional_fields_read_their_default_from_the_schema():
    from scene.derived import DEFAULT_SKIN_DIAMETERS, neighbor_skin_m
    from scene.schema import setting
    s = smoke()
    s["end"].pop("rest_checks")
    assert setting(s, "end.rest_checks") == 1
    assert setting(s, "numerics.max_overlap_fraction") == 0.3
    assert neighbor_skin_m(s) == DEFAULT_SKIN_DIAMETERS * 1.4e-3
    s["numerics"]["neighbor_skin_m"] = 5e-4
    assert neighbor_skin_m(s) == 5e-4
    with pytest.raises(KeyError, match="no default"):
        setting({"numerics": {}}, "numerics.dt_s")


def test_ours_and_liggghts_use_the_same_default_skin():
    from decks.liggghts.render import scene_variables
    from scene.derived import neighbor_skin_m
    s = smoke()
    assert float(scene_variables(s, 1)["neighbor_skin_m"]) == neighbor_skin_m(s) == 0.2 * 1.4e-3
