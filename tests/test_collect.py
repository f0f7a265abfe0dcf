"""A deck run by hand comes back as a run (decks/liggghts/collect.py, decks/yade/collect.py), and
an edited deck runs as a study's variant (docs/edited_decks.md).

Unit tests read hand-written log lines and dumps; integration tests run LIGGGHTS and YADE on
tiny piles (seconds each) by hand, through the launcher and through Snakemake; under CI=1 a
missing engine fails them.
"""
import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from decks.liggghts import adapter, render, worklog
from decks.liggghts.collect import main as collect_liggghts
from decks.yade import adapter as yade_adapter
from decks.yade.collect import main as collect_yade
from postprocess.deck_flag import DECK_COLUMN, NOTE, any_edited
from rundir.contract import read_run
from rundir.launch import launch
from rundir.workdir import WorkDirError, edited_files, read_manifest
from scene.load import load_scene, scene_hash
from tests.conftest import ROOT, require_binary

SMOKE = ROOT / "config/scenes/smoke_mono.yaml"
BUMPY = ROOT / "decks/liggghts/bumpy_base.liggghts"
# 40 grains of the smoke scene with a particle friction of 0.5: at rest by the end test at
# 0.59 s (flat base, seed 1); about 6 s of CPU each.  (At the scene's friction 1.0 the 40 grains
# of seed 1 on the flat base do not come to rest by 8 s.)
TINY = {"particles.count": 40, "contact.particle_particle.friction": 0.5}
TINY_OVERLAY = ("seeds: [1, 2]\npile_worker: false\n"
                "set_all: {particles.count: 40, contact.particle_particle.friction: 0.5}\n")
# the YADE tiny pile of tests/test_yade.py (crosscheck scene, a damping YADE can run)
YADE_SCENE = ROOT / "config/scenes/crosscheck_mono.yaml"
YADE_TINY = {"particles.count": 40,
             "contact.particle_particle.cn_kg_s": 0.4, "contact.particle_wall.cn_kg_s": 0.7,
             "contact.particle_particle.ct_kg_s": 0.1, "contact.particle_wall.ct_kg_s": 0.15,
             "end.kinetic_energy_per_particle_J": 1e-7, "end.min_time_s": 0.5,
             "end.max_time_s": 1.0, "end.rest_checks": 1}


# ------------------------------------------------------------------ unit tests

INFO_LOG = """LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26)
info            variables out log

Info-Info-Info-Info-Info-Info-Info-Info-Info-Info-Info
Printed on Thu Dec 24 10:59:23 2026


Variable information:
Variable[  0]: vars        style = index       def = vars.liggghts
Variable[  1]: friction_pp style = index       def = 0.5
Variable[  2]: dt_s        style = index       def = 1e-06
Variable[  3]: contact_model style = index       def = model hooke/stiffness tangential history

Info-Info-Info-Info-Info-Info-Info-Info-Info-Info-Info
Variable[  9]: later       style = index       def = 7
"""


def test_log_variables_reads_the_first_info_listing():
    assert worklog.log_variables(INFO_LOG) == {
        "vars": "vars.liggghts", "friction_pp": "0.5", "dt_s": "1e-06",
        "contact_model": "model hooke/stiffness tangential history"}
    assert worklog.log_variables("LIGGGHTS (Version x)\nrun 10\n") is None


def test_overrides_are_the_values_that_differ_from_the_file():
    file_values = worklog.vars_file_values(
        'variable friction_pp              index 1.0\n'
        'variable dt_s                     index 1e-06\n'
        'variable contact_model            index "model hooke/stiffness tangential history"\n'
        '# variable commented index 3\n')
    assert file_values == {"friction_pp": "1.0", "dt_s": "1e-06",
                           "contact_model": "model hooke/stiffness tangential history"}
    seen = {"friction_pp": "0.5", "dt_s": "0.000001", "contact_model":
            "model hooke/stiffness tangential history", "bump_d_m": "0.002"}
    # 1e-06 and 0.000001 are one number; a name the file lacks is an override too
    assert worklog.differences(seen, file_values) == {"friction_pp": "0.5", "bump_d_m": "0.002"}


def test_the_deck_head_must_be_echoed_in_order():
    deck = "# a deck\nvariable a index 1\ninclude ${vars}\n\nfix f all gravity\n" \
           "if \"${x} == 0\" then \"jump SELF done\"\nrun 10\n"
    assert worklog.deck_head(deck) == ["# a deck", "variable a index 1", "include ${vars}", "",
                                       "fix f all gravity"]
    log = "LIGGGHTS\n# a deck\nvariable a index 1\ninclude ${vars}\ninclude vars.liggghts\n" \
          "variable b index 2\n\nfix f all gravity\nrun 10\n"
    assert worklog.deck_echoed(deck, log)
    assert not worklog.deck_echoed(deck.replace("gravity", "gravity 9.8"), log)
    swapped = "LIGGGHTS\nvariable a index 1\n# a deck\ninclude ${vars}\n\nfix f all gravity\n"
    assert not worklog.deck_echoed(deck, swapped)


def test_a_contact_with_a_base_grain_is_a_base_contact_either_way_round():
    # force on i = (1, 0, 2) N; grain 9 as j, then the same contact with the grain as i
    row = dict(xi=0.0, yi=0.0, zi=0.002, xj=0.001, yj=0.0, zj=0.0007, periodic=0,
               cx=0.0005, cy=0.0, cz=0.0013)
    dump = pd.DataFrame([dict(row, id_i=3, id_j=9, fx=1.0, fy=0.0, fz=2.0),
                         dict(row, id_i=9, id_j=3, fx=-1.0, fy=0.0, fz=-2.0),
                         dict(row, id_i=3, id_j=4, fx=5.0, fy=0.0, fz=5.0)])
    particles = pd.DataFrame({"id": [3, 4], "radius_m": [0.0007, 0.0008]})
    base = adapter.base_grain_contacts_table(dump, {9}, particles)
    assert base["particle_id"].tolist() == [3, 3]
    assert base["fn_N"].tolist() == [2.0, 2.0] and base["ft_N"].tolist() == [-1.0, -1.0]
    assert base["x_m"].tolist() == [0.0005, 0.0005] and base["radius_m"].tolist() == [0.0007] * 2


def test_base_grains_must_not_move():
    p = pd.DataFrame({"id": [1, 2, 3], "vx_m_s": [0.1, 0.0, 0.0], "vz_m_s": [0.0, 0.0, 0.0],
                      "omega_y_rad_s": [0.0, 0.0, 0.0]})
    pile, grains = adapter.split_base_grains(p, 1)
    assert pile["id"].tolist() == [1] and grains == {2, 3}
    with pytest.raises(WorkDirError, match="move"):
        adapter.split_base_grains(p.assign(vz_m_s=[0.0, 0.0, 1e-9]), 1)


def test_render_records_the_scene_and_every_file(tmp_path):
    scene = load_scene(SMOKE, TINY)
    render.render(scene, 1, tmp_path, deck=BUMPY)
    manifest, written = read_manifest(tmp_path, "liggghts")
    assert scene_hash(written) == manifest["scene_sha256"] and written["seed"] == 1
    assert manifest["deck_source"] == "decks/liggghts/bumpy_base.liggghts"
    assert (tmp_path / "pile.liggghts").read_bytes() == BUMPY.read_bytes()
    assert {"pile.liggghts", "vars.liggghts", "particles.data", "meshes/base.stl"} <= \
        set(manifest["files"])
    # the bumpy deck is not the scene's: its sha256 differs from the stock deck's
    assert manifest["deck_sha256"] == render.deck_sha256(tmp_path) != manifest["scene_deck_sha256"]
    assert edited_files(tmp_path, manifest) == []
    with open(tmp_path / "meshes/base.stl", "a") as f:
        f.write("\n")
    assert edited_files(tmp_path, manifest) == ["meshes/base.stl"]
    assert manifest["variables"]["n_particles"] == "40"


def test_collect_refuses_in_one_line(tmp_path, capsys):
    assert collect_liggghts([str(tmp_path), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "render.json" in err
    work = tmp_path / "work"
    render.render(load_scene(SMOKE, TINY), 1, work)
    assert collect_liggghts([str(work), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no log.liggghts" in err
    (work / "scene.yaml").write_text((work / "scene.yaml").read_text() + "gravity_m_s2: 1.0\n")
    assert collect_liggghts([str(work), "--out", str(tmp_path / "run")]) == 2
    assert "scene.yaml was edited" in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


def test_figures_and_tables_say_when_a_deck_was_edited():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from postprocess.deck_flag import note_figure
    flagged = pd.DataFrame({"x": [1, 2], DECK_COLUMN: [False, True]})
    assert any_edited(flagged) and not any_edited(flagged.assign(**{DECK_COLUMN: False}))
    assert not any_edited(pd.DataFrame({"x": [1]}))          # tables of before the flag
    fig = plt.figure()
    note_figure(fig, True)
    assert [t.get_text() for t in fig.texts] == [NOTE]
    plt.close(fig)


# ------------------------------------------------------------------ LIGGGHTS by hand

def run_by_hand(work, *var_args):
    """cd work && liggghts -in pile.liggghts -var vars vars.liggghts [-var NAME VALUE ...]:
    LIGGGHTS writes its own log.liggghts there."""
    cmd = ["liggghts", "-in", "pile.liggghts", "-var", "vars", "vars.liggghts"]
    for name, value in var_args:
        cmd += ["-var", name, str(value)]
    return subprocess.run(cmd, cwd=work, capture_output=True, text=True, errors="replace",
                          timeout=300)


@pytest.fixture(scope="module")
def hand_run(tmp_path_factory):
    """The tiny pile rendered, run by hand with -var rest_checks 2 (it ends at the first two
    checks at rest in a row instead of three) and collected."""
    require_binary("liggghts")
    root = tmp_path_factory.mktemp("hand")
    render.render(load_scene(SMOKE, TINY), 1, root / "work")
    proc = run_by_hand(root / "work", ("rest_checks", "2"))
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert collect_liggghts([str(root / "work"), "--out", str(root / "run")]) == 0
    return root


def test_a_hand_run_is_collected_with_its_override(hand_run):
    run = read_run(hand_run / "run")
    info = run["info"]
    scene = load_scene(SMOKE, TINY)
    assert run["scene"] == scene and info["scene_sha256"] == scene_hash(scene)
    assert info["status"] == "ok" and info["engine"]["version"] == "LIGGGHTS-PUBLIC 3.8.0"
    end = worklog.end_record((hand_run / "work/log.liggghts").read_text())
    assert info["steps"] == end["steps"] and info["simulated_time_s"] == end["simulated_time_s"]
    assert info["n_lost"] == 40 - end["n_kept"] == 40 - len(run["particles"])
    assert info["wall_time_s"] > 0                 # the log's loop times
    # the override is read back from the log, and makes the run an edited one
    deck = info["deck"]
    assert deck["var_overrides"] == {"rest_checks": "2"}
    assert deck["files_edited"] == [] and deck["vars_edited"] == {}
    assert deck["sha256"] == deck["rendered_sha256"] == deck["scene_deck_sha256"]
    assert info["deck_edited"] is True
    # the contract: every pile particle rests on the base or on others
    weight = (run["particles"]["mass_kg"] * 9.8).sum()
    assert run["base_contacts"]["fn_N"].sum() == pytest.approx(weight, rel=0.03)


def test_the_launcher_reads_its_run_through_the_same_code(hand_run, tmp_path):
    """The adapter runs the same command in the same work directory: a by-hand run without
    overrides, collected, has the launcher's run's very tables, and neither is edited."""
    scene = load_scene(SMOKE, TINY)
    launch("liggghts", scene, tmp_path / "launched", quiet=True)
    work = tmp_path / "work"
    render.render(scene, 1, work)
    assert run_by_hand(work).returncode == 0
    assert collect_liggghts([str(work), "--out", str(tmp_path / "collected")]) == 0
    a, b = read_run(tmp_path / "launched"), read_run(tmp_path / "collected")
    for name in ("particles.csv", "base_contacts.csv", "pair_contacts.csv", "timeseries.csv"):
        assert (tmp_path / "launched" / name).read_bytes() == \
            (tmp_path / "collected" / name).read_bytes(), name
    for info in (a["info"], b["info"]):
        assert info["deck_edited"] is False and info["deck"]["var_overrides"] == {}
    assert a["info"]["deck_sha256"] == b["info"]["deck_sha256"]
    # the override ended the same pile sooner
    assert read_run(hand_run / "run")["info"]["steps"] < a["info"]["steps"]


def test_an_edited_work_deck_is_recorded(tmp_path):
    require_binary("liggghts")
    work = tmp_path / "work"
    render.render(load_scene(SMOKE, TINY), 1, work)
    deck = work / "pile.liggghts"
    deck.write_text(deck.read_text().replace("neigh_modify    delay 0",
                                             "neigh_modify    delay 0 every 1 check yes"))
    assert run_by_hand(work).returncode == 0
    assert collect_liggghts([str(work), "--out", str(tmp_path / "run")]) == 0
    info = read_run(tmp_path / "run")["info"]
    assert info["deck_edited"] is True and info["deck"]["files_edited"] == ["pile.liggghts"]
    assert info["deck_sha256"] == render.deck_sha256(work) != info["deck"]["rendered_sha256"]
    assert (tmp_path / "run/pile.liggghts").read_text() == deck.read_text()


def test_a_run_that_did_not_end_ok_is_refused(tmp_path, capsys):
    require_binary("liggghts")
    work = tmp_path / "work"
    render.render(load_scene(SMOKE, TINY), 1, work)
    # the gate opens at step 50000; checks from 60000 on, the time limit at 80000: still pouring
    assert run_by_hand(work, ("min_steps", 60000), ("max_steps", 80000)).returncode == 0
    assert collect_liggghts([str(work), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ended failed: did_not_settle (step 80000)" in err
    assert not (tmp_path / "run").exists()


def test_the_bumpy_deck_carries_the_pile_on_its_grains(tmp_path):
    require_binary("liggghts")
    scene = load_scene(SMOKE, TINY)
    out = tmp_path / "bumpy"
    launch("liggghts", scene, out, quiet=True, deck=BUMPY)
    run = read_run(out)
    info = run["info"]
    assert info["deck_edited"] is True and info["deck"]["source"] == str(BUMPY.relative_to(ROOT))
    # 2 floor(0.15 m / 2.1 mm - 0.5) + 1 grains on the 0.3 m base
    assert info["deck"]["base_grains"] == 141
    p, base = run["particles"], run["base_contacts"]
    assert sorted(p["id"]) == list(range(1, 41)) and info["n_lost"] == 0
    assert base["particle_id"].isin(p["id"]).all()
    assert base["fn_N"].sum() == pytest.approx((p["mass_kg"] * 9.8).sum(), rel=0.03)
    # no grain reaches the base between the bumps (gaps of half a diameter)
    assert p["z_m"].min() > 1.5 * 0.7e-3
    assert not run["pair_contacts"][["id_i", "id_j"]].isin(range(41, 200)).any().any()


# ------------------------------------------------------------------ YADE

def test_a_yade_work_directory_is_collected_with_its_edits(tmp_path, capsys):
    require_binary("yade")
    scene = load_scene(YADE_SCENE, YADE_TINY)
    work = tmp_path / "work"
    yade_adapter.render(scene, work)
    # the output folder is incomplete before the script ran
    assert collect_yade([str(work), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "out/result.json" in err
    # an edit of the run input by hand: a softer end test
    inp = json.loads((work / "input.json").read_text())
    inp["end"]["kinetic_energy_per_particle_J"] = 2e-7
    (work / "input.json").write_text(json.dumps(inp, indent=1))
    proc = subprocess.run(["yade", "-n", "-x", "-j1", "pile.py", "input.json", "out"], cwd=work,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert collect_yade([str(work / "out"), "--out", str(tmp_path / "run")]) == 0
    info = read_run(tmp_path / "run")["info"]
    assert info["status"] == "ok" and info["engine"]["version"].startswith("20")
    assert info["deck_edited"] is True and info["deck"]["files_edited"] == ["input.json"]
    assert info["deck"]["vars_edited"] == {
        "end.kinetic_energy_per_particle_J": {"rendered": 1e-7, "file": 2e-7}}
    assert info["wall_time_s"] == info["engine_loop_wall_time_s"] > 0


def test_a_yade_script_of_its_own_runs_through_the_launcher(tmp_path):
    require_binary("yade")
    script = tmp_path / "my_pile.py"
    script.write_text((ROOT / "decks/yade/pile.py").read_text() + "\n# an edited copy\n")
    out = tmp_path / "run"
    launch("yade", load_scene(YADE_SCENE, YADE_TINY), out, quiet=True, deck=script)
    info = read_run(out)["info"]
    assert info["deck_edited"] is True and info["deck"]["files_edited"] == []
    assert info["deck"]["source"] == str(script)
    assert (out / "yade_pile.py").read_text() == script.read_text()
    assert info["wall_time_s"] > info["engine_loop_wall_time_s"] > 0


# ------------------------------------------------------------------ a study with an edited deck

def snakemake(cwd, *args):
    exe = Path(sys.executable).with_name("snakemake")
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True,
                          env={"PATH": f"{exe.parent}:/usr/bin:/bin"})


def test_the_bumpy_base_study_runs_on_a_tiny_pile(project_copy):
    """config/bumpy_base.yaml, the worked example of docs/edited_decks.md, on 40 grains and 2
    seeds: the edited-deck variant's runs, tables and figure say so, and a change of the deck
    reruns its piles alone."""
    require_binary("liggghts")
    root = project_copy
    # laid over the example's config, key by key (snakemake --config reads a list's items as
    # strings, which the schema refuses as seeds)
    (root / "tiny_bumpy.yaml").write_text(TINY_OVERLAY)
    tiny = ["--configfile", "config/bumpy_base.yaml", "tiny_bumpy.yaml"]
    r = snakemake(root, "--cores", "2", *tiny)
    assert r.returncode == 0, r.stderr[-3000:]
    for variant, edited in (("flat", False), ("bumpy", True)):
        info = json.loads((root / f"runs/liggghts/{variant}/seed1/run.json").read_text())
        assert info["deck_edited"] is edited
        for table in ("profile", "summary", "runs", "dip"):
            df = pd.read_csv(root / f"results/tables/liggghts/{variant}/{table}.csv")
            assert df[DECK_COLUMN].astype(bool).all() == edited, (variant, table)
    bumpy = json.loads((root / "runs/liggghts/bumpy/seed1/run.json").read_text())
    assert bumpy["deck"]["source"] == "decks/liggghts/bumpy_base.liggghts"
    comparison = pd.read_csv(root / "results/liggghts/dip_conditions/bumpy_vs_flat.csv")
    assert comparison[DECK_COLUMN].tolist() == [False, True, True]
    assert NOTE in (root / "results/liggghts/dip_conditions/bumpy_vs_flat.md").read_text()
    assert (root / "results/figures/liggghts/bumpy_base_profiles.png").stat().st_size > 0
    # the deck changes: its piles rerun, the flat ones do not
    deck = root / "decks/liggghts/bumpy_base.liggghts"
    deck.write_text(deck.read_text() + "# edited again\n")
    r = snakemake(root, "-n", "--cores", "1", *tiny)
    assert r.returncode == 0, r.stderr[-3000:]
    out = r.stdout + r.stderr
    assert "runs/liggghts/bumpy/seed1" in out and "runs/liggghts/bumpy/seed2" in out
    assert "runs/liggghts/flat/seed1" not in out
