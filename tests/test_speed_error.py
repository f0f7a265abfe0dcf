"""Speed against error: knobs -> scenes, errors and noise floors, the analysis on synthetic runs,
one real pile of a tiny study, the fast presets."""
import math
from pathlib import Path

import pandas as pd
import pytest
import yaml
from scipy import stats

from postprocess.synthetic import synthetic_pile_run
from scene.derived import (IMPLICIT_DASHPOTS, damping_ratio, mean_diameter_m, restitution_coefficient,
                           sphere_mass_kg, stability_bounds_s)
from scene.load import DENSE_PACKING_DT_FRACTION, SceneError, load_resolved, load_scene
from scene.resolved import IMPLICIT_DENSE_PACKING_DT_FRACTION, dense_packing_fraction
from validation.speed_error import compare, settings
from validation.speed_error.__main__ import main as se_main, preset_scene, run_missing
from validation.speed_error.study import (analyse, cheapest_below_noise, knobs_of, load_study,
                                          resolved_scene, run_one, run_records, runs_of)

SMOKE = "config/scenes/smoke_mono.yaml"


def smoke():
    return load_scene(SMOKE)


def apply(knobs):
    base = smoke()
    return load_scene(SMOKE, settings.setting_overrides(base, knobs))


def test_stiffness_scale_keeps_ratio_and_damping_ratio():
    base, soft = smoke(), apply({"dt_fraction": 0.3, "stiffness_scale": 0.01})
    m = sphere_mass_kg(mean_diameter_m(base), base["particles"]["density_kg_m3"])
    for kind, m_eff in (("particle_particle", m / 2), ("particle_wall", m)):
        b, s = base["contact"][kind], soft["contact"][kind]
        assert s["kn_N_m"] == pytest.approx(0.01 * b["kn_N_m"])
        assert s["kt_N_m"] / s["kn_N_m"] == pytest.approx(b["kt_N_m"] / b["kn_N_m"])
        assert damping_ratio(s["cn_kg_s"], s["kn_N_m"], m_eff) == pytest.approx(
            damping_ratio(b["cn_kg_s"], b["kn_N_m"], m_eff))


def test_printed_coefficient_keeps_cn_and_gains_no_dt():
    base = smoke()
    soft = apply({"dt_fraction": 0.3, "stiffness_scale": 0.01, "damping": "printed_coefficient"})
    assert soft["contact"]["particle_wall"]["cn_kg_s"] == base["contact"]["particle_wall"]["cn_kg_s"]
    # zeta >> 1: the bound is about 2 m / cn whatever the spring
    assert min(stability_bounds_s(soft).values()) == pytest.approx(
        min(stability_bounds_s(base).values()), rel=0.01)


def test_dt_is_the_fraction_of_the_bound_of_the_modified_scene():
    for knobs in ({"dt_fraction": 0.5}, {"dt_fraction": 0.6, "stiffness_scale": 0.1},
                  {"dt_fraction": 0.3, "damping": "restitution", "restitution": 0.5}):
        s = apply(knobs)
        bound = min(stability_bounds_s(s).values())
        assert s["numerics"]["dt_s"] == pytest.approx(knobs["dt_fraction"] * bound, rel=1e-5)


def test_restitution_knob_gives_that_restitution():
    s = apply({"dt_fraction": 0.3, "damping": "restitution", "restitution": 0.5})
    m = sphere_mass_kg(mean_diameter_m(s), s["particles"]["density_kg_m3"])
    pw = s["contact"]["particle_wall"]
    assert restitution_coefficient(pw["kn_N_m"], pw["cn_kg_s"], m) == pytest.approx(0.5)


def test_skin_and_end_knobs():
    s = apply({"dt_fraction": 0.3, "neighbor_skin_diameters": 0.5, "ke_threshold_J": 1e-8})
    assert s["numerics"]["neighbor_skin_m"] == pytest.approx(0.7e-3)
    assert s["end"]["kinetic_energy_per_particle_J"] == 1e-8
    assert s["numerics"]["snapshots"] is False


@pytest.mark.parametrize("knobs", [{"dt_fraction": 1.2}, {"dt_fraction": 0.5, "spin": 1},
                                   {"dt_fraction": 0.5, "damping": "restitution"},
                                   {"dt_fraction": 0.5, "stiffness_scale": 0}])
def test_bad_knobs_are_refused(knobs):
    with pytest.raises(settings.SettingError):
        settings.full_knobs(knobs)


def test_every_setting_of_the_study_loads():
    study = load_study()
    for name in study["settings"]:
        assert runs_of(study, name)
        if settings.full_knobs(knobs_of(study, name))["dt_fraction"] > DENSE_PACKING_DT_FRACTION:
            # recorded as refused runs (the test below)
            with pytest.raises(SceneError, match="dense-packing limit"):
                resolved_scene(study, name, 11)
            continue
        scene = resolved_scene(study, name, 11)
        assert scene["numerics"]["dt_s"] < min(stability_bounds_s(scene).values())
    ref = runs_of(study, study["reference"])
    others = {s for n in study["settings"] if n != study["reference"]
              for _, s in runs_of(study, n)}
    assert not {s for _, s in ref} & others       # independent ensembles


def test_welch_half_width_matches_the_pooled_t_interval_for_equal_samples():
    h = compare.welch_half_width(1.0, 5, 1.0, 5)
    assert h == pytest.approx(stats.t.ppf(0.975, 8) * math.sqrt(2 / 5))
    assert math.isnan(compare.welch_half_width(1.0, 1, 1.0, 5))


def test_clog_rate_error_by_hand():
    # 5 of 20 clogged against 0 of 20: 0.25, Wald half width 1.96 sqrt(0.25 0.75 / 20)
    err, noise, signed = compare.clog_rate_error([None] * 20, [None] * 15 + ["clogged"] * 5)
    assert (err, signed) == (0.25, -0.25)
    assert noise == pytest.approx(1.959964 * math.sqrt(0.25 * 0.75 / 20))
    assert err > noise                                  # the setting arches less: not equal
    # other failures are not clogs; neither side clogging is exactly equal, no noise
    assert compare.clog_rate_error(["did_not_settle", None], [None, None]) == (0.0, 0.0, 0.0)


def test_max_overlap_fraction_of_a_known_state():
    run = {"particles": pd.DataFrame({"x_m": [0.0, 1.9e-3, 0.01], "z_m": [1.0e-3, 1.0e-3, 0.99e-3],
                                      "radius_m": [1e-3, 1e-3, 1e-3]}),
           "scene": {"geometry": {"base_length_m": 0.3}}}
    # pair overlap 0.1 mm and base overlap 0.01 mm, mean diameter 2 mm
    assert compare.max_overlap_fraction(run) == pytest.approx(0.1e-3 / 2e-3)


def write_study(tmp_path, settings_block, seeds):
    study = {"scene": SMOKE, "reference": "reference", "bin_width_m": 1.4e-3,
             "seeds": seeds, "settings": settings_block}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study))
    return path


def synthetic_tree(tmp_path):
    """Synthetic piles in the study layout: reference and 'same' from one generator (seeded
    noise), 'dip' with a deep dip under the apex."""
    runs = tmp_path / "runs"
    # each setting with a cost of its own, so the Pareto figure has its points
    for name, dip, seeds, wall_s in (("reference", 0.0, range(1, 7), 8.0),
                                     ("same", 0.0, range(11, 16), 4.0),
                                     ("dip", 0.8, range(11, 16), 2.0)):
        for s in seeds:
            synthetic_pile_run(runs / name / "ours" / f"seed{s}", n_rows=10, dip=dip, seed=s,
                               noise=0.05, wall_time_s=wall_s)
    path = write_study(tmp_path, {
        "reference": {"group": "reference", "knobs": {"dt_fraction": 0.369}},
        "same": {"group": "dt", "knobs": {"dt_fraction": 0.5}},
        "dip": {"group": "dt", "knobs": {"dt_fraction": 0.6}}},
        {"reference": list(range(1, 7)), "variant": list(range(11, 16)), "liggghts": [11]})
    return path, runs


# no warning: a synthetic run's zero wall time is no speed-up and no point on a log axis
@pytest.mark.filterwarnings("error")
def test_analysis_tells_a_real_difference_from_noise(tmp_path):
    path, runs = synthetic_tree(tmp_path)
    table, recs = analyse(load_study(path), runs)
    assert len(recs) == 16
    prof = table[table["quantity"] == "profile_rms"].set_index("setting")
    apex = table[table["quantity"] == "apex_force_smoothed_N"].set_index("setting")
    # the same generator: below noise; a dip of 80 % at the apex: far above it
    assert prof.loc["same", "below_noise"] and apex.loc["same", "below_noise"]
    assert not prof.loc["dip", "below_noise"] and not apex.loc["dip", "below_noise"]
    assert apex.loc["dip", "signed_difference"] < -0.3
    # the dip index sees the same: D rises by the dip, an absolute difference far above noise
    dip = table[table["quantity"] == "dip_index_D"].set_index("setting")
    assert dip.loc["same", "below_noise"] and not dip.loc["dip", "below_noise"]
    assert dip.loc["dip", "signed_difference"] > 0.3
    # independent draws of one generator differ, by less than the noise floor; the reference
    # row is its ensemble against itself, computed like every other row
    noisy = table["quantity"].isin(["profile_rms", "apex_force_smoothed_N", "dip_index_D"])
    same = table[noisy & (table["setting"] == "same")]
    assert len(same) == 3
    assert (same["error"] > 0).all() and (same["error"] <= same["noise_floor"]).all()
    ref = table[noisy & (table["setting"] == "reference")]
    assert (ref["error"] == 0).all() and (ref["noise_floor"] > 0).all()
    # no synthetic run clogs: every clog rate equal, below noise
    clog = table[table["quantity"] == "clog_rate"].set_index("setting")
    assert (clog["error"] == 0.0).all() and clog["below_noise"].all()
    assert cheapest_below_noise(table)[0] in ("reference", "same")


# no warning: a synthetic run's zero wall time is no speed-up and no point on a log axis
@pytest.mark.filterwarnings("error")
def test_analyse_command_writes_table_figure_and_markdown(tmp_path):
    path, runs = synthetic_tree(tmp_path)
    out = tmp_path / "out"
    assert se_main(["analyse", "--study", str(path), "--runs", str(runs), "--out", str(out)]) == 0
    for f in ("speed_error.csv", "speed_error.md", "runs.csv", "pareto.png", "pareto.pdf"):
        assert (out / f).stat().st_size > 0
    assert "dip" in (out / "speed_error.md").read_text()


def test_one_real_pile_of_a_tiny_study(tmp_path):
    # a 150-particle smoke pile with soft springs and a loose end criterion: about 1 s of ours
    path = write_study(tmp_path, {"reference": {"group": "reference", "knobs": {
        "dt_fraction": 0.6, "stiffness_scale": 0.01, "ke_threshold_J": 1e-8}}},
        {"reference": [1], "variant": [2], "liggghts": [2]})
    res = run_one(load_study(path), "reference", "ours", 1, tmp_path / "r1")
    assert res["status"] == "ok" and res["wall_time_s"] > 0
    info = yaml.safe_load((tmp_path / "r1" / "run.json").read_text())
    assert info["dt_s"] == pytest.approx(0.6 * 1.44381e-5, rel=1e-4)


def test_the_study_dt_0_90_setting_is_a_refused_run_not_a_destroyed_pile(tmp_path):
    """dt 0.9 of the per-contact bound destroyed the smoke piles without a message (height
    -30 %, angle -50 %); it is above scene.load's dense-packing limit (0.70 of that bound), so the
    study's run records a refusal before any step, and the analysis counts it as failed."""
    study = load_study()
    assert study["settings"]["dt_0.90"]["knobs"]["dt_fraction"] == 0.9
    res = run_one(study, "dt_0.90", "ours", 11, tmp_path / "r")
    assert res["status"] == "failed" and res["reason"].startswith("refused: ")
    assert "dense-packing limit" in res["reason"]
    info = yaml.safe_load((tmp_path / "r" / "run.json").read_text())
    bound = min(stability_bounds_s(load_scene(SMOKE)).values())
    assert info["status"] == "failed" and info["steps"] == 0
    assert info["dt_s"] == pytest.approx(0.9 * bound, rel=1e-4)
    assert not (tmp_path / "r" / "particles.csv").exists()


def test_a_run_that_left_no_record_is_a_failed_seed_tried(tmp_path):
    """A seed of a setting whose run wrote no run.json counts in n_runs and in the clog rate's
    denominator, as failed with reason "no record"; a setting never run has no rows."""
    path, runs = synthetic_tree(tmp_path)
    (runs / "same" / "ours" / "seed15" / "run.json").unlink()
    table, recs = analyse(load_study(path), runs)
    row = table[table["setting"] == "same"].iloc[0]
    assert row["n_runs"] == 5 and row["n_ok"] == 4 and row["n_failed"] == 1
    assert row["failures"] == "no record"
    assert "dip" in set(table["setting"]) and len(recs) == 16
    # the clog rate over all 5 tried: 0 clogged of 5 (a "no record" run is not a clog)
    clog = table[(table["setting"] == "same") & (table["quantity"] == "clog_rate")].iloc[0]
    assert clog["error"] == 0.0
    assert "same" not in cheapest_below_noise(table)


def test_runs_in_two_processes_log_their_costs(tmp_path):
    """A study run with --jobs 2 starts each pile in a process of its own; each one's costs (its
    CPU seconds among them) reach RUNS/costs.csv as they do when the piles run in the study's own
    process.  Two refused runs (dt 0.9 of the bound): a process each, no step."""
    path = write_study(tmp_path, {"reference": {"group": "reference",
                                                "knobs": {"dt_fraction": 0.9}}},
                       {"reference": [3, 4], "variant": [5], "liggghts": [5]})
    runs = tmp_path / "runs"
    todo = [("reference", "ours", s, runs / "reference" / "ours" / f"seed{s}") for s in (3, 4)]
    run_missing(path, todo, runs, 2)
    costs = pd.read_csv(runs / "costs.csv")
    assert sorted(costs["seed"]) == [3, 4]
    assert set(costs["status"]) == {"failed"} and costs["cpu_time_s"].notna().all()
    recs = run_records(load_study(path), runs)
    assert recs["cpu_time_s"].notna().all() and len(recs) == 2


def test_a_refused_setting_is_counted_failed_and_never_chosen(tmp_path):
    path, runs = synthetic_tree(tmp_path)
    study = yaml.safe_load(path.read_text())
    study["settings"]["dt_0.90"] = {"group": "dt", "knobs": {"dt_fraction": 0.9}}
    path.write_text(yaml.safe_dump(study))
    study = load_study(path)
    for seed in range(11, 16):
        res = run_one(study, "dt_0.90", "ours", seed, runs / "dt_0.90" / "ours" / f"seed{seed}")
        assert res["reason"].startswith("refused: ")
    table, recs = analyse(study, runs)
    row = table[table["setting"] == "dt_0.90"].iloc[0]
    assert row["n_runs"] == 5 and row["n_ok"] == 0 and row["n_failed"] == 5
    assert "dense-packing limit" in row["failures"]
    assert "dt_0.90" not in cheapest_below_noise(table)


def test_preset_follows_the_knobs_on_the_paper_scene():
    study = load_study()
    name = study["reference"]
    study["settings"][name] = {"group": "reference", "knobs": {"dt_fraction": 0.6,
                                                               "ke_threshold_J": 1e-9}}
    scene, knobs, _ = preset_scene(study, name, "config/scenes/paper_mono.yaml", "fast_mono")
    bound = min(stability_bounds_s(scene).values())
    assert scene["numerics"]["dt_s"] == pytest.approx(0.6 * bound, rel=1e-5)
    # 1e-9 is 1000x the smoke scene's threshold (1e-12 J): the paper scene's own is multiplied by
    # the same factor
    smoke_limit = load_scene(SMOKE)["end"]["kinetic_energy_per_particle_J"]
    paper_limit = load_scene("config/scenes/paper_mono.yaml")["end"][
        "kinetic_energy_per_particle_J"]
    assert scene["end"]["kinetic_energy_per_particle_J"] == pytest.approx(
        paper_limit * 1e-9 / smoke_limit)
    assert scene["name"] == "fast_mono"


@pytest.mark.parametrize("preset,base", [("config/scenes/fast_mono.yaml",
                                          "config/scenes/paper_mono.yaml"),
                                         ("config/scenes/fast_multi.yaml",
                                          "config/scenes/paper_multi.yaml"),
                                         ("config/scenes/fast_smoke.yaml",
                                          "config/scenes/smoke_mono.yaml")])
def test_fast_presets_load_and_keep_the_paper_physics(preset, base):
    fast, paper = load_scene(preset), load_scene(base)
    assert fast["contact"] == paper["contact"]
    assert fast["particles"] == paper["particles"]
    assert fast["numerics"]["dt_s"] > paper["numerics"]["dt_s"]
    # below the dense-packing limit of its own dashpot scheme (the implicit ones: 0.55 of their
    # per-contact bound, tests/test_hard_cases.py reproduces it; explicit: 0.70)
    assert fast["numerics"]["dashpot"] in IMPLICIT_DASHPOTS
    limit = dense_packing_fraction(fast["numerics"]["dashpot"])
    assert limit == IMPLICIT_DENSE_PACKING_DT_FRACTION
    assert fast["numerics"]["dt_s"] < limit * load_resolved(preset).dt_bound_s


DIP_STUDIES = sorted(str(p) for p in Path("validation/speed_error/dip").glob("*.yaml"))


@pytest.mark.parametrize("path", DIP_STUDIES)
def test_each_dip_setting_study_checks_the_pile_its_study_runs(path):
    """Every study of the dip setting loads, its reference and candidate seeds are disjoint, and
    apart from numerics and seed its scene is the dip config's variant it names in its first
    line (the map's point, or the answer's five-thousand-grain point)."""
    study = load_study(path)
    assert not set(study["seeds"]["reference"]) & set(study["seeds"]["variant"])
    first = open(path).readline()
    name = next(w for w in first.split() if w.startswith(("map_", "large_"))).rstrip(",")
    cfg = yaml.safe_load(open("config/dip_map.yaml"))
    v = cfg["variants"][name]
    ours = load_scene(v["scene"], {**cfg.get("set_all", {}), **v.get("set", {})})
    for setting in study["settings"]:
        scene = resolved_scene(study, setting, 1)
        for key in ("particles", "geometry", "construction", "contact", "end"):
            assert scene[key] == ours[key], (setting, key)
