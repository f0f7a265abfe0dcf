"""YADE adapter: scene -> run input JSON -> `yade pile.py` -> run directory (rundir.contract).

    python -m rundir.launch --engine yade --scene config/scenes/smoke_mono.yaml --out DIR

YADE gives every body a material and builds each contact's parameters from the two materials
(Ip2_ViscElMat_ViscElMat_ViscElPhys).  This module chooses the per-material values so that the
combination gives exactly the scene's particle-particle and particle-wall values, writes them,
the initial particles (geometry.pile.initial_particles) and the wall facets into the run input,
runs the YADE script decks/yade/pile.py in YADE's own python, and converts its CSV output to the
contract.  The mapping is written down in decks/yade/README.md.
"""
import argparse
import hashlib
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

from geometry.pile import initial_particles, wall_segments
from geometry.stl import STL_DEPTH_MARGIN
from rundir.contract import EngineFailure, staging_dir, write_run
from rundir.workdir import (MANIFEST, WorkDirError, edited_files, missing_files, read_manifest,
                            write_manifest)
from rundir.process import start_engine_process, stop_process_group
from scene.derived import INERTIA_FACTOR, rolling_friction, sphere_mass_kg
from scene.protocol import LOST_BELOW_Z_M, in_funnel_mask
from scene.resolved import resolve
from scene.schema import SceneError

YADE_SCRIPT = Path(__file__).with_name("pile.py")
YADE_COMMAND = "yade"
# One OpenMP thread: the machine is shared, and single-thread timings compare across engines.
YADE_THREADS = 1
LOG_NAME = "yade.log"
# Each wall is one facet whose far vertex lies this many segment lengths out in y, so that its
# end edges cross the particle plane y = 0 almost square (within 1/(2 * factor) rad).
FACET_APEX_DISTANCE_SEGMENTS = 100.0
# Contact parameters YADE takes per material and combines per pair (scene name -> YADE name).
SERIES_PARAMETERS = {"kn_N_m": "kn_N_m", "kt_N_m": "ks_N_m", "cn_kg_s": "cn_kg_s",
                     "ct_kg_s": "cs_kg_s"}


# ---------------------------------------------------------------- YADE's combination rules

def yade_series_combination(a, b):
    """YADE's contactParameterCalculation for kn, ks, cn, cs of a pair of materials: the values
    act in series, 1 / (1/a + 1/b), where a zero value drops out (and two zeros give zero)."""
    s = (1.0 / a if a else 0.0) + (1.0 / b if b else 0.0)
    return 1.0 / s if s else 0.0


def per_material_values(pp, pw, field):
    """(particle value, wall value) whose series combinations are pp (particle-particle) and
    pw (particle-wall).  SceneError names the field when no pair of values can do it."""
    particle = 2.0 * pp                       # series(2 pp, 2 pp) = pp
    if particle == 0.0:
        return 0.0, pw                        # the zero drops out: series(0, pw) = pw
    if pw == particle:
        return particle, 0.0                  # series(2 pp, 0) = 2 pp
    if 0.0 < pw < particle:
        return particle, particle * pw / (particle - pw)
    raise SceneError(
        f"scene field contact.particle_wall.{field} = {pw:g} cannot be run in YADE: its "
        f"Ip2_ViscElMat_ViscElMat_ViscElPhys puts the particle and wall values in series, so the "
        f"particle-wall value must be in (0, 2 x contact.particle_particle.{field}] = "
        f"(0, {particle:g}] (or both zero)")


def yade_materials(scene):
    """ViscElMat values for the particle and the wall material, plus the pair friction angles
    (set through a MatchMaker, so YADE's min-angle rule is not used)."""
    c = scene["contact"]
    pp, pw = c["particle_particle"], c["particle_wall"]
    density = scene["particles"]["density_kg_m3"]
    particle, wall = {"density_kg_m3": density}, {"density_kg_m3": density}
    for name, yade_name in SERIES_PARAMETERS.items():
        particle[yade_name], wall[yade_name] = per_material_values(pp[name], pw[name], name)
    angles = {"particle_particle": math.atan(pp["friction"]),
              "particle_wall": math.atan(pw["friction"])}
    # the material angles only matter if the MatchMaker is bypassed; keep them consistent
    particle["friction_angle_rad"] = angles["particle_particle"]
    wall["friction_angle_rad"] = angles["particle_wall"]
    return {"particle": particle, "wall": wall}, angles


def pair_values_from_materials(materials, angles):
    """What YADE builds from the materials: {pair kind: scene-style contact values}."""
    p, w = materials["particle"], materials["wall"]
    out = {}
    for kind, other in (("particle_particle", p), ("particle_wall", w)):
        vals = {name: yade_series_combination(p[y], other[y])
                for name, y in SERIES_PARAMETERS.items()}
        vals["friction"] = math.tan(angles[kind])
        out[kind] = vals
    return out


# ---------------------------------------------------------------- geometry

def strip_facet_vertices(seg, half_depth_m):
    """One triangle covering the wall segment extruded over y in [-h, h], whose cross-section
    at y = 0 is exactly the segment.

    Two triangles (as in geometry.stl) would share a diagonal crossing y = 0 in mid-segment, and
    YADE's facet-sphere contact, which knows nothing of neighbouring facets, then counts a
    particle near the diagonal on both triangles.  The triangle has its two near vertices at
    y = -h, pushed out along the segment by a factor k = h / Y, and its apex at the segment
    midpoint, y = Y: its edges then meet y = 0 at the segment's end points."""
    a = (seg.x0_m, seg.z0_m)
    b = (seg.x1_m, seg.z1_m)
    m = (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))
    apex_y = FACET_APEX_DISTANCE_SEGMENTS * max(seg.length_m, half_depth_m)
    k = half_depth_m / apex_y
    near_a = (a[0] + (a[0] - m[0]) * k, -half_depth_m, a[1] + (a[1] - m[1]) * k)
    near_b = (b[0] + (b[0] - m[0]) * k, -half_depth_m, b[1] + (b[1] - m[1]) * k)
    return [list(near_a), list(near_b), [m[0], apex_y, m[1]]]


def wall_facets(scene):
    half_depth = STL_DEPTH_MARGIN * scene["geometry"]["slab_thickness_m"]
    return [{"name": s.name, "vertices_m": strip_facet_vertices(s, half_depth),
             "moves_with_funnel": s.moves_with_funnel} for s in wall_segments(scene)]


# ---------------------------------------------------------------- checks and input

# Why the YADE deck refuses rolling friction (read in YADE's source, ViscoelasticPM.cpp and
# CohesiveFrictional): see decks/yade/README.md.
YADE_ROLLING_REASON = (
    "YADE has no elastic-plastic rolling spring on the deck's ViscElMat law: its mR gives "
    "M = -mR |Fn| (w_i - w_j) (Law2_ScGeom_ViscElPhys_Basic discards relAngVel.normalized(), "
    "so the torque grows with the spin: viscous, not capped), not epsd2's spring kt r_eff^2 "
    "capped at mu_r r_eff |Fn|; CohFrictMat's moment law (kr = alphaKr ks R1 R2, cap etaRoll "
    "min(R1, R2) |Fn|) is a different material family with its own normal and tangential law, "
    "not the law of this deck")


# the pile deck (decks/yade/pile.py) builds spheres only
YADE_CLUMP_REASON = ("clump grains are not built by the YADE pile deck (decks/yade/pile.py "
                     "makes spheres); the clump verification cases run in "
                     "decks/yade/verify/contact.py")


def check(scene):
    """SceneError for a scene this adapter cannot run exactly in YADE.  It reads the contact,
    particles and numerics sections only, so that the verification runner can check its
    scene-like dicts (validation/runners/yade.py); a ResolvedScene passes as well."""
    if scene["particles"].get("shape", {"kind": "disc"}).get("kind", "disc") != "disc":
        raise SceneError(f"scene field particles.shape: {YADE_CLUMP_REASON}")
    if scene.get("numerics", {}).get("dashpot", "explicit") != "explicit":
        raise SceneError("scene field numerics.dashpot: YADE integrates the dashpot "
                         "explicitly only; the implicit schemes are our engine's "
                         "(engine/README.md)")
    if not scene["contact"]["clip_attractive_normal"]:
        raise SceneError("scene field contact.clip_attractive_normal is false, but YADE's "
                         "Law2_ScGeom_ViscElPhys_Basic always clips the normal force at zero")
    for kind in ("particle_particle", "particle_wall"):
        if rolling_friction(scene["contact"][kind]) > 0:
            raise SceneError(f"scene field contact.{kind}.rolling_friction > 0: {YADE_ROLLING_REASON}")
    yade_materials(scene)        # raises for pair values the series rule cannot reach
    if scene["particles"]["inertia"] not in INERTIA_FACTOR:
        raise SceneError(f"scene field particles.inertia: unknown '{scene['particles']['inertia']}'")


def particle_table(scene):
    """Initial particles with the scene's masses and moments of inertia."""
    scene = resolve(scene)
    p = initial_particles(scene, scene["seed"])
    rho = scene["particles"]["density_kg_m3"]
    kappa = scene.inertia_factor
    d = p["diameter_m"]
    m = [sphere_mass_kg(float(di), rho) for di in d]
    r = [float(di) / 2.0 for di in d]
    return {"id": [int(i) for i in p["id"]], "x_m": [float(x) for x in p["x_m"]],
            "z_m": [float(z) for z in p["z_m"]], "radius_m": r, "mass_kg": m,
            "inertia_kg_m2": [kappa * mi * ri ** 2 for mi, ri in zip(m, r)]}


def run_input(scene):
    """Everything pile.py needs, as plain JSON data (SI units)."""
    scene = resolve(scene)
    written = scene.scene                  # the scene as written: YADE's own defaults
    materials, angles = yade_materials(scene)
    c = scene["construction"]
    sched = scene.schedule
    return {
        "scene_name": scene["name"],
        "seed": scene["seed"],
        "gravity_m_s2": scene["gravity_m_s2"],
        "dt_s": scene["numerics"]["dt_s"],
        "output_interval_s": scene["numerics"]["output_interval_s"],
        # left out: YADE's own verletDist (not the other engines' default skin)
        "verlet_distance_m": written["numerics"].get("neighbor_skin_m"),
        "materials": materials,
        "friction_angle_rad": angles,
        "particles": particle_table(scene),
        "walls": wall_facets(scene),
        "protocol": {
            "method": c["method"],
            "gate_open_time_s": sched.gate_open_step * sched.dt_s,   # the step the gate goes
            "funnel_rise_speed_m_s": c.get("funnel_rise_speed_m_s", 0.0),
            "outlet_gap_m": scene["geometry"]["outlet_gap_m"],
            "lost_below_z_m": LOST_BELOW_Z_M,
            "clog_window_steps": sched.clog_window_steps,       # None: no clog test
        },
        # every step number of the protocol (scene.protocol.step_schedule, as in the others)
        "schedule": {"gate_open_step": sched.gate_open_step, "max_steps": sched.max_steps,
                     "check_steps": sched.check_steps(), "output_steps": sched.output_steps(),
                     "rest_checks": sched.rest_checks},
        "end": dict(written["end"]),           # as written: the input (deck_sha256) as it was
        "snapshots": bool(scene["numerics"]["snapshots"]),
    }


# ---------------------------------------------------------------- running

_VERSION = None


def engine_version():
    """YADE's version string, e.g. '2023.02a' (None when yade is not installed)."""
    global _VERSION
    if _VERSION is None:
        exe = shutil.which(YADE_COMMAND)
        if exe is None:
            return None
        out = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=120)
        m = re.search(r"Yade version:\s*(\S+)", out.stdout + out.stderr)
        _VERSION = m.group(1) if m else (out.stdout.strip() or None)
    return _VERSION


# ---------------------------------------------------------------- the work directory

WORK_SCRIPT = "pile.py"
INPUT = "input.json"
OUTPUT = "out"


def check_script(script):
    """The script file a work directory gets (default YADE_SCRIPT); SceneError (one line) when
    it is not a Python file that reads the run input and the output folder."""
    path = Path(script) if script is not None else YADE_SCRIPT
    if not path.is_file():
        raise SceneError(f"script {path} is not a file")
    if "sys.argv" not in path.read_text(errors="replace"):
        raise SceneError(f"script {path} does not read its command line (RUN_INPUT.json "
                         f"OUTPUT_DIR): copy decks/yade/pile.py and edit it")
    return path


check_deck = check_script        # the launcher's name for it (rundir.launch --deck)


def input_bytes(scene):
    """The run input of a scene, as written into input.json."""
    return json.dumps(run_input(scene), indent=1).encode()


def script_sha256(script_bytes, input_json_bytes):
    """sha256 of a YADE script followed by its run input: what a run executed."""
    h = hashlib.sha256()
    h.update(script_bytes)
    h.update(input_json_bytes)
    return h.hexdigest()


def deck_sha256(work):
    """script_sha256 of a work directory's script and input as they are now."""
    work = Path(work)
    return script_sha256((work / WORK_SCRIPT).read_bytes(), (work / INPUT).read_bytes())


def render(scene, out_dir, script=None):
    """Write the script, input.json, an empty out/, the scene and the manifest into out_dir."""
    scene = resolve(scene)
    script = check_script(script)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(script, out / WORK_SCRIPT)
    blob = input_bytes(scene)
    (out / INPUT).write_bytes(blob)
    (out / OUTPUT).mkdir(exist_ok=True)
    write_manifest(out, "yade", scene, scene["seed"], script, [WORK_SCRIPT, INPUT],
                   deck_sha256(out), scene_deck_sha256=script_sha256(YADE_SCRIPT.read_bytes(), blob))
    return out


def log_tail(path, lines=40):
    try:
        return "\n".join(Path(path).read_text(errors="replace").splitlines()[-lines:])
    except OSError:
        return ""


def fastest_particles(particles, n=5):
    """The n fastest particles of a final state, for a run that did not settle (rolling
    particles on the base have z = r and vx = -omega_y r)."""
    p = particles.assign(speed_m_s=(particles["vx_m_s"] ** 2 + particles["vz_m_s"] ** 2) ** 0.5)
    cols = ["id", "x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s"]
    return p.nlargest(n, "speed_m_s")[cols].to_dict(orient="records")


def run_yade(work, quiet):
    """Run the work directory's pile.py in YADE, as by hand (render's command line); stdout and
    stderr go to the log (and the terminal unless quiet)."""
    exe = shutil.which(YADE_COMMAND)
    if exe is None:
        raise EngineFailure(f"{YADE_COMMAND} is not installed")
    cmd = [exe, "-n", "-x", f"-j{YADE_THREADS}", WORK_SCRIPT, INPUT, OUTPUT]
    env = dict(os.environ, OMP_NUM_THREADS=str(YADE_THREADS))
    env.pop("DISPLAY", None)
    t0 = time.perf_counter()
    with open(work / LOG_NAME, "w") as log:
        proc = start_engine_process(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    text=True, cwd=work, env=env)
        try:
            for line in proc.stdout:
                log.write(line)
                if not quiet:
                    sys.stdout.write(line)
                    sys.stdout.flush()
            rc = proc.wait()
        finally:
            stop_process_group(proc)      # Ctrl-C or SIGTERM: YADE stops with the launcher
    return rc, time.perf_counter() - t0


OUTPUT_FILES = ("particles.csv", "base_contacts.csv", "pair_contacts.csv", "timeseries.csv",
                "snapshots/index.csv", "result.json")


def read_outputs(out):
    """The script's CSV output as DataFrames (contract column names already)."""
    snaps = []
    index = pd.read_csv(out / "snapshots" / "index.csv")
    for row in index.itertuples():
        snaps.append((row.t_s, pd.read_csv(out / "snapshots" / f"{int(row.snapshot):05d}.csv")))
    return {"particles": pd.read_csv(out / "particles.csv"),
            "base_contacts": pd.read_csv(out / "base_contacts.csv"),
            "pair_contacts": pd.read_csv(out / "pair_contacts.csv"),
            "timeseries": pd.read_csv(out / "timeseries.csv"),
            "snapshots": snaps,
            "result": json.loads((out / "result.json").read_text())}


def snapshot_vtk_files(out):
    """{NNNNN.vtu: path} of VTKRecorder's files out/vtk/NNNNN-spheres.<step>.vtu (point data
    radii, id, linVelVec, angVelVec, forceVec, torqueVec; cell data coordNumber)."""
    return {f"{p.name.split('-')[0]}.vtu": p for p in sorted((out / "vtk").glob("*-spheres.*.vtu"))}


def outcome(scene, o):
    """(reason, diagnostics) of a run that did not end ok, None for one that did: how its
    result.json and final particles say it ended."""
    res = o["result"]
    if res["ending"] not in ("settled", "clogged"):
        return (f"did not settle by end.max_time_s = {scene['end']['max_time_s']} s",
                {"kinetic_energy_per_particle_J": res["kinetic_energy_per_particle_J"],
                 "fastest_particles": fastest_particles(o["particles"])})
    if res["n_remaining"] == 0:
        return "every particle was lost", {"n_lost": res["n_lost"]}
    # clogged: the clog window ran out, or the heap came to rest with particles in the funnel
    stuck = in_funnel_mask(scene, res["simulated_time_s"], o["particles"]["z_m"].to_numpy())
    if res["ending"] == "clogged" or stuck.any():
        since = res.get("funnel_count_unchanged_since_s")
        return (f"clogged: {int(stuck.sum())} particles in the funnel"
                + (f", their count unchanged since t = {since:.6g} s"
                   if res["ending"] == "clogged" else " at rest"),
                {"particle_ids": [int(i) for i in o["particles"]["id"][stuck]]})
    return None


def flat_values(value, prefix=""):
    """{dotted path: value} of the scalars of nested dicts; a list is one value."""
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            out.update(flat_values(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: value}


def input_edits(work, scene):
    """{dotted path: {rendered, file}} of the run input's values edited by hand (lists, such
    as the particles, reported by path alone)."""
    rendered = flat_values(run_input(scene))
    try:
        found = flat_values(json.loads((Path(work) / INPUT).read_text()))
    except ValueError as exc:
        raise WorkDirError(f"{Path(work) / INPUT} is not JSON ({exc})") from None
    edits = {}
    for path in sorted(set(rendered) | set(found)):
        a, b = rendered.get(path), found.get(path)
        if a != b:
            edits[path] = ({"rendered": None, "file": None} if isinstance(a, list) or
                           isinstance(b, list) else {"rendered": a, "file": b})
    return edits


def inspect_work(work):
    """(manifest, resolved scene, outputs) of a YADE work directory whose script ran to its end;
    WorkDirError (one line) when it is incomplete."""
    work = Path(work)
    manifest, scene = read_manifest(work, "yade")
    scene = resolve(scene)
    out = work / OUTPUT
    missing = missing_files(work, [WORK_SCRIPT, INPUT, *(f"{OUTPUT}/{f}" for f in OUTPUT_FILES)])
    if missing:
        raise WorkDirError(f"{work} is incomplete: no {', '.join(missing)} (run: cd {work} && "
                           f"yade -n -x -j1 {WORK_SCRIPT} {INPUT} {OUTPUT} > {LOG_NAME} 2>&1)")
    try:
        return manifest, scene, read_outputs(out)
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise WorkDirError(f"{out}: {exc}") from None


def collect_work(work, out_dir, wall_time_s=None, version=None):
    """Write the run directory out_dir from a YADE work directory whose script ended ok (by
    hand or by run()): the scene it was rendered from, the script's and input's sha256 against
    the rendered ones' with every edit in run.json, the output folder in the contract.
    wall_time_s: the process time when known (run()), else the script's loop time.
    WorkDirError (one line) for a work directory that is incomplete or did not end ok."""
    work = Path(work)
    manifest, scene, o = inspect_work(work)
    bad = outcome(scene, o)
    if bad:
        raise WorkDirError(f"the run in {work} did not end ok: {bad[0]}; only a run that "
                           f"ended ok is collected")
    res = o["result"]
    sha = deck_sha256(work)
    files = edited_files(work, manifest)
    edits = input_edits(work, scene) if INPUT in files else {}
    record = {"source": manifest["deck_source"], "sha256": sha,
              "rendered_sha256": manifest["deck_sha256"],
              "scene_deck_sha256": manifest["scene_deck_sha256"], "files_edited": files,
              "var_overrides": {}, "vars_edited": edits}
    info = {"engine": {"name": "yade", "version": version or res.get("yade_version")},
            "seed": manifest["seed"], "dt_s": scene["numerics"]["dt_s"],
            "steps": res["steps"], "simulated_time_s": res["simulated_time_s"],
            "wall_time_s": res["loop_wall_time_s"] if wall_time_s is None else wall_time_s,
            "engine_loop_wall_time_s": res["loop_wall_time_s"], "n_lost": res["n_lost"],
            "deck_sha256": sha, "deck_edited": bool(sha != manifest["scene_deck_sha256"] or files),
            "deck": record, "status": "ok", "reason": None}
    snapshots_on = bool(scene["numerics"]["snapshots"])
    extra = {"yade_result.json": work / OUTPUT / "result.json", "yade_input.json": work / INPUT,
             "yade_pile.py": work / WORK_SCRIPT, MANIFEST: work / MANIFEST}
    if (work / LOG_NAME).is_file():
        extra[LOG_NAME] = work / LOG_NAME
    write_run(out_dir, info, scene.plain(), o["particles"], o["base_contacts"],
              timeseries=o["timeseries"], snapshots=o["snapshots"] if snapshots_on else None,
              pair_contacts=o["pair_contacts"],
              snapshot_files=snapshot_vtk_files(work / OUTPUT) if snapshots_on else None,
              extra_files=extra)
    return Path(out_dir)


def run(scene, out_dir, quiet=False, deck=None):
    """Run the scene (a ResolvedScene, or a scene dict resolved here) in YADE and write the
    run directory out_dir; EngineFailure on failure.  deck: a script of its own (a copy of
    pile.py edited by hand; default the stock script)."""
    scene = resolve(scene)
    check(scene)
    check_script(deck)
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    work = staging_dir(out_dir.parent / f"{out_dir.name}.yade-work").resolve()
    base_info = {"engine": {"name": "yade", "version": engine_version()}, "seed": scene["seed"],
                 "dt_s": scene["numerics"]["dt_s"]}
    try:
        render(scene, work, script=deck)
        base_info["deck_sha256"] = deck_sha256(work)
        rc, wall_s = run_yade(work, quiet)
        base_info["wall_time_s"] = wall_s
        if rc != 0 or not (work / OUTPUT / "result.json").is_file():
            raise EngineFailure(f"yade exited with status {rc}",
                                {"returncode": rc, "log_tail": log_tail(work / LOG_NAME)},
                                base_info)
        o = read_outputs(work / OUTPUT)
        res = o["result"]
        info = dict(base_info, steps=res["steps"], simulated_time_s=res["simulated_time_s"],
                    n_lost=res["n_lost"], engine_loop_wall_time_s=res["loop_wall_time_s"])
        bad = outcome(scene, o)
        if bad:
            reason, diagnostics = bad
            if reason.startswith("did not settle"):
                diagnostics["log_tail"] = log_tail(work / LOG_NAME, 5)
            raise EngineFailure(reason, diagnostics, info)
        try:
            collect_work(work, out_dir, wall_time_s=wall_s, version=base_info["engine"]["version"])
        except WorkDirError as exc:
            raise EngineFailure(f"YADE work directory: {exc}", None, info) from None
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return out_dir


def main(argv=None):
    """Write the run input of a scene, to run pile.py by hand:
    python -m decks.yade.adapter SCENE.yaml input.json [--seed N] [--set FIELD=VALUE ...]
    yade -n -x -j1 decks/yade/pile.py input.json OUTDIR"""
    from scene.load import load_resolved
    ap = argparse.ArgumentParser(description="Write the YADE run input JSON of a scene.")
    ap.add_argument("scene")
    ap.add_argument("input_json")
    ap.add_argument("--seed", type=int)
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    args = ap.parse_args(argv)
    try:
        scene = load_resolved(args.scene, set_args=args.set, seed=args.seed)
        check(scene)
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    Path(args.input_json).write_text(json.dumps(run_input(scene), indent=1))
    print(f"wrote {args.input_json}; run: yade -n -x -j1 {YADE_SCRIPT} {args.input_json} OUTDIR")
    return 0


if __name__ == "__main__":
    sys.exit(main())
