"""LIGGGHTS adapter: scene -> rendered work directory -> liggghts -> run-directory contract.

    python -m rundir.launch --engine liggghts --scene config/scenes/smoke_mono.yaml --out DIR \
        [--deck decks/liggghts/my_pile.liggghts]

run() renders the scene next to the run directory (DIR.liggghts-work) with its deck (default
decks/liggghts/pile.liggghts), runs the work directory's pile.liggghts there (serial;
STRESSDIP_MPI_RANKS=N or mpi_ranks=N for mpirun -np N), turns the work directory into the
contract with collect_work -- the reader of a work directory run by hand too
(decks/liggghts/collect.py) -- and removes it.  A failed run keeps the work directory (rerun it
by hand there) and raises EngineFailure with the reason and the tail of LIGGGHTS' screen
output.  LIGGGHTS' log, the deck and its variables are kept in the run directory as
log.liggghts, pile.liggghts and vars.liggghts.
"""
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

# check lives with the deck it guards (render.py), so the render CLI refuses the same scenes
from decks.liggghts.render import (CLUMP_REASON, CONTACT_LAW_DECK, MESH_ORDER,  # noqa: F401
                                   WORK_DECK, check, check_deck, deck_sha256, render)
from decks.liggghts.worklog import LOG, deck_record, end_record, inspect, loop_time_s
from rundir.contract import EngineFailure, write_run
from rundir.process import start_engine_process, stop_process_group
from rundir.workdir import MANIFEST, WorkDirError
from scene.resolved import resolve

BINARY = "liggghts"
MPI_RANKS_ENV = "STRESSDIP_MPI_RANKS"
BASE_MESH_INDEX = MESH_ORDER.index("base")
# LIGGGHTS' screen output in the work directory (log.liggghts is LIGGGHTS' own log)
SCREEN = "screen.liggghts"
VERSION_LINE = re.compile(r"LIGGGHTS \(Version ([^,]+)")
# the deck's reasons are single words for LIGGGHTS' string variables; the contract's are prose
REASONS = {"did_not_settle": "did not settle", "clogged": "clogged",
           "all_lost": "all particles lost"}


def engine_version():
    """'LIGGGHTS-PUBLIC 3.8.0' from the banner of the installed binary, None if absent."""
    if shutil.which(BINARY) is None:
        return None
    try:
        # "-log none": liggghts -h would otherwise leave a log.liggghts in the current folder
        out = subprocess.run([BINARY, "-log", "none", "-h"], capture_output=True, text=True,
                             timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired):
        return None
    return version_from_log(out)


def version_from_log(text):
    m = VERSION_LINE.search(text)
    return m.group(1).replace("Version ", "").strip() if m else None


def mpi_ranks_from_env():
    raw = os.environ.get(MPI_RANKS_ENV, "").strip()
    if not raw:
        return 1
    if not raw.isdigit() or int(raw) < 1:
        raise EngineFailure(f"{MPI_RANKS_ENV}={raw!r} is not a positive integer")
    return int(raw)


def liggghts_command(mpi_ranks):
    """The command line, run inside the work directory (LIGGGHTS writes its log.liggghts
    there, as by hand)."""
    cmd = [BINARY, "-in", WORK_DECK, "-var", "vars", "vars.liggghts", "-log", LOG]
    if mpi_ranks > 1:
        if shutil.which("mpirun") is None:
            raise EngineFailure(f"{mpi_ranks} MPI ranks asked for, but mpirun is not installed")
        cmd = ["mpirun", "-np", str(mpi_ranks)] + cmd
    # LIGGGHTS aborts through MPI_Abort, which drops buffered output: line-buffer it so the
    # ERROR line reaches the log
    if shutil.which("stdbuf"):
        cmd = ["stdbuf", "-oL", "-eL"] + cmd
    return cmd


def is_progress_line(line):
    s = line.strip()
    return s[:1].isdigit() or s.startswith(("Step", "stressdip-end", "ERROR", "WARNING"))


def run_liggghts(work, mpi_ranks, quiet):
    """Run the deck in work/, teeing its screen output to work/screen.liggghts; returns
    (return code, screen text, wall time of the process in s)."""
    env = dict(os.environ)
    if mpi_ranks > 1 and hasattr(os, "geteuid") and os.geteuid() == 0:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    log_path = work / SCREEN
    t0 = time.perf_counter()
    try:
        proc = start_engine_process(liggghts_command(mpi_ranks), cwd=work, env=env, text=True,
                                    errors="replace",   # a LIGGGHTS crash may print garbage bytes
                                    stdout=subprocess.PIPE, stderr=subprocess.STDOUT, bufsize=1)
    except OSError as exc:
        raise EngineFailure(f"could not start liggghts: {exc}") from None
    try:
        with open(log_path, "w") as log:
            for line in proc.stdout:
                log.write(line)
                log.flush()
                # thermo lines to the pile's log (Snakemake's) as they come
                if not quiet and is_progress_line(line):
                    sys.stdout.write(line)
                    sys.stdout.flush()
        rc = proc.wait()
    finally:
        stop_process_group(proc)          # Ctrl-C or SIGTERM: LIGGGHTS and its MPI ranks stop
    wall = time.perf_counter() - t0
    return rc, log_path.read_text(errors="replace"), wall


def log_tail(text, n=30):
    return text.rstrip().splitlines()[-n:]


def liggghts_error(text):
    for line in text.splitlines():
        if line.startswith("ERROR"):
            return line.strip()
    return None


# ------------------------------------------------------------------ dump readers

def read_dump(path):
    """One frame of a LIGGGHTS text dump (custom or local) as a DataFrame named by its header."""
    lines = Path(path).read_text(errors="replace").splitlines()
    for k, line in enumerate(lines):
        if line.startswith("ITEM: ATOMS") or line.startswith("ITEM: ENTRIES"):
            names = line.split()[2:]
            rows = [r.split() for r in lines[k + 1:] if r.strip()]
            data = np.array(rows, dtype=float).reshape(len(rows), len(names))
            return pd.DataFrame(data, columns=names)
    raise EngineFailure(f"LIGGGHTS dump {path} has no ATOMS/ENTRIES section")


def dump_timestep(path):
    lines = Path(path).read_text(errors="replace").splitlines()
    return int(lines[lines.index("ITEM: TIMESTEP") + 1])


def particles_table(dump):
    """Final particles in the contract's columns (LIGGGHTS' frame is the contract's frame)."""
    return pd.DataFrame({
        "id": dump["id"].astype(int),
        "x_m": dump["x"], "z_m": dump["z"], "radius_m": dump["radius"], "mass_kg": dump["mass"],
        "vx_m_s": dump["vx"], "vz_m_s": dump["vz"], "omega_y_rad_s": dump["omegay"],
    }).sort_values("id").reset_index(drop=True)


# wall/gran/local 'pos id force' columns (compute_pair_gran_local.cpp add_wall_1/add_wall_2)
WALL_LOCAL = ["cx", "cy", "cz", "px", "py", "pz", "mesh", "tri", "id", "fx", "fy", "fz"]
# pair/gran/local 'pos id force contactPoint' columns
PAIR_LOCAL = ["xi", "yi", "zi", "xj", "yj", "zj", "id_i", "id_j", "periodic", "fx", "fy", "fz",
              "cx", "cy", "cz"]


def local_table(dump, names):
    if dump.shape[1] != len(names):
        raise EngineFailure(f"LIGGGHTS local dump has {dump.shape[1]} columns, expected {len(names)}")
    dump.columns = names
    return dump


def base_contacts_table(wall_dump, particles):
    """Particle-base contacts: mesh 0 of the wall fix.  The force in the dump acts on the
    particle; the contract wants the particle's force on the base (fn_N > 0 pushes down).
    A particle touching both base triangles (on their shared diagonal) is summed into one row."""
    w = wall_dump[wall_dump["mesh"] == BASE_MESH_INDEX]
    g = w.assign(id=w["id"].astype(int)).groupby("id", as_index=False).agg(
        x_m=("cx", "mean"), fx=("fx", "sum"), fz=("fz", "sum"))
    radius = particles.set_index("id")["radius_m"]
    return pd.DataFrame({
        "particle_id": g["id"], "x_m": g["x_m"], "fn_N": g["fz"], "ft_N": -g["fx"],
        "radius_m": radius.reindex(g["id"]).to_numpy(),
    })


def pair_contacts_table(pair_dump):
    """Pair contacts: normal force positive in compression, tangential magnitude, and the
    force on i as a vector (the dump's own force columns)."""
    p = pair_dump
    n = p[["xj", "yj", "zj"]].to_numpy() - p[["xi", "yi", "zi"]].to_numpy()
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    f = p[["fx", "fy", "fz"]].to_numpy()          # force on i
    f_n = np.einsum("ij,ij->i", f, n)              # < 0 when j pushes i away
    f_t = f - f_n[:, None] * n
    return pd.DataFrame({
        "id_i": p["id_i"].astype(int), "id_j": p["id_j"].astype(int),
        "x_m": p["cx"], "z_m": p["cz"], "fn_N": -f_n, "ft_N": np.linalg.norm(f_t, axis=1),
        "fx_N": f[:, 0], "fz_N": f[:, 2],
    })


def timeseries_table(path):
    ts = pd.read_csv(path, sep=r"\s+")
    for c in ("n_in_funnel", "n_lost"):
        ts[c] = ts[c].round().astype(int)
    return ts


def snapshot_list(post, dt_s):
    """[(t_s, DataFrame)] of the deck's snapshot dumps, in time order."""
    snaps = []
    for path in sorted(post.glob("snapshot.*.txt"), key=dump_timestep):
        d = read_dump(path)
        snaps.append((dump_timestep(path) * dt_s, pd.DataFrame({
            "id": d["id"].astype(int), "x_m": d["x"], "z_m": d["z"], "radius_m": d["radius"],
            "vx_m_s": d["vx"], "vz_m_s": d["vz"], "omega_y_rad_s": d["omegay"],
        }).sort_values("id").reset_index(drop=True)))
    return snaps


def snapshot_vtk_files(post):
    """{NNNNN.vtu: path} of the deck's dump custom/vtk files (arrays id, radius, v, f, omegay, c_pair_count_atom), numbered in time order as the CSV
    snapshots (snapshot_list)."""
    paths = sorted(post.glob("snapshot_*.vtu"), key=lambda p: int(p.stem.split("_")[-1]))
    return {f"{k:05d}.vtu": p for k, p in enumerate(paths)}


# ------------------------------------------------------------------ run

def work_dir_for(out_dir):
    out = Path(out_dir)
    return out.parent / f"{out.name}.liggghts-work"


def run(scene, out_dir, quiet=False, mpi_ranks=None, deck=None):
    """Run the scene (a ResolvedScene, or a scene dict resolved here) with LIGGGHTS and write
    the run directory out_dir.  deck: a deck file of its own (a copy of pile.liggghts edited by
    hand; default the stock deck)."""
    scene = check(scene)
    check_deck(deck)
    if shutil.which(BINARY) is None:
        raise EngineFailure("liggghts is not installed (Debian package liggghts)")
    ranks = mpi_ranks or mpi_ranks_from_env()
    work = work_dir_for(out_dir)
    if work.exists():
        shutil.rmtree(work)
    render(scene, scene["seed"], work, deck=deck)
    info = {"engine": {"name": "liggghts", "version": None}, "seed": scene["seed"],
            "dt_s": scene["numerics"]["dt_s"], "deck_sha256": deck_sha256(work)}

    rc, screen, wall = run_liggghts(work, ranks, quiet)
    info["engine"]["version"] = version_from_log(screen)
    info["wall_time_s"] = wall
    end = end_record(screen)
    if end:
        info.update(steps=end["steps"], simulated_time_s=end["simulated_time_s"],
                    n_lost=scene["particles"]["count"] - end["n_kept"])
    diagnostics = {"log_tail": log_tail(screen), "liggghts_work_dir": str(work)}
    error = liggghts_error(screen)
    if error or rc != 0 or end is None:
        reason = f"LIGGGHTS failed: {error}" if error else (
            f"liggghts exited with status {rc}" if rc != 0 else "the deck did not reach its end")
        raise EngineFailure(reason, diagnostics, info)
    if end["status"] != "ok":
        reason = REASONS.get(end["reason"], end["reason"])
        diagnostics.update(n_in_funnel=end["n_in_funnel"],
                           ke_per_particle_J=end["ke_per_particle_J"])
        raise EngineFailure(reason, diagnostics, info)
    try:
        collect_work(work, out_dir, wall_time_s=wall)
    except WorkDirError as exc:
        raise EngineFailure(f"LIGGGHTS work directory: {exc}", diagnostics, info) from None
    shutil.rmtree(work)
    return Path(out_dir)


# ------------------------------------------------------------------ a work directory -> a run

def split_base_grains(particles, n_scene):
    """(pile particles, ids of base grains): atoms beyond the scene's particle count were
    created by the deck (an edited deck's fixed grains on the base: docs/edited_decks.md); they
    belong to the base.  WorkDirError when one of them moves: the contract knows no other kind
    of added atom."""
    extra = particles[particles["id"] > n_scene]
    moving = extra[(extra[["vx_m_s", "vz_m_s", "omega_y_rad_s"]].abs() > 0).any(axis=1)]
    if len(moving):
        raise WorkDirError(f"the deck created {len(extra)} atoms beyond the scene's {n_scene} "
                           f"particles and {len(moving)} of them move (id {int(moving['id'].iloc[0])}): "
                           f"only fixed base grains can be collected")
    return (particles[particles["id"] <= n_scene].reset_index(drop=True),
            set(int(i) for i in extra["id"]))


def base_grain_contacts_table(pair_dump, grains, particles):
    """Contacts of pile particles with fixed base grains, as base contacts: the force of the
    particle on the grain (fn_N its downward z part, ft_N its x part, as for the base mesh)."""
    p = pair_dump
    i_grain, j_grain = p["id_i"].astype(int).isin(grains), p["id_j"].astype(int).isin(grains)
    rows = p[i_grain ^ j_grain]
    # the dump's force acts on i: on the particle when j is the grain, else on the grain
    sign = np.where(j_grain[i_grain ^ j_grain], 1.0, -1.0)
    pid = np.where(j_grain[i_grain ^ j_grain], rows["id_i"], rows["id_j"]).astype(int)
    radius = particles.set_index("id")["radius_m"]
    return pd.DataFrame({"particle_id": pid, "x_m": rows["cx"].to_numpy(),
                         "fn_N": sign * rows["fz"].to_numpy(), "ft_N": -sign * rows["fx"].to_numpy(),
                         "radius_m": radius.reindex(pid).to_numpy()})


def collect_work(work, out_dir, wall_time_s=None):
    """Write the run directory out_dir from a LIGGGHTS work directory that ran to the deck's end
    with status ok (by hand or by run()): the scene it was rendered from, the deck's sha256 with
    every edit and -var override in run.json (decks/liggghts/worklog.py), the dumps of post/ in
    the contract.  wall_time_s: the process time when known (run()); else the summed loop times
    of the log.  WorkDirError (one line) for a work directory that is incomplete or did not end
    ok; nothing is written then."""
    work = Path(work)
    rec = inspect(work, WORK_DECK)
    scene = resolve(rec["scene"])
    n_scene = scene["particles"]["count"]
    post = work / "post"
    try:
        everything = particles_table(read_dump(post / "particles_final.txt"))
        particles, grains = split_base_grains(everything, n_scene)
        wall_dump = local_table(read_dump(post / "wall_contacts_final.txt"), WALL_LOCAL)
        wall_dump = wall_dump[~wall_dump["id"].astype(int).isin(grains)]
        base = base_contacts_table(wall_dump, particles)
        pair_dump = local_table(read_dump(post / "pair_contacts_final.txt"), PAIR_LOCAL)
        if grains:
            base = pd.concat([base, base_grain_contacts_table(pair_dump, grains, particles)],
                             ignore_index=True).sort_values("x_m").reset_index(drop=True)
            touches = pair_dump["id_i"].astype(int).isin(grains) | \
                pair_dump["id_j"].astype(int).isin(grains)
            pair_dump = pair_dump[~touches].reset_index(drop=True)
        pairs = pair_contacts_table(pair_dump)
        ts = timeseries_table(post / "timeseries.txt")
    except EngineFailure as exc:
        raise WorkDirError(f"{work}/post: {exc}") from None
    snaps = snapshot_list(post, scene["numerics"]["dt_s"])
    if grains:
        snaps = [(t, df[df["id"] <= n_scene].reset_index(drop=True)) for t, df in snaps]
    sha = deck_sha256(work)
    edited, record = deck_record(rec, sha)
    end = rec["end"]
    info = {"engine": {"name": "liggghts", "version": version_from_log(rec["log"])},
            "seed": rec["manifest"]["seed"], "dt_s": scene["numerics"]["dt_s"],
            "steps": end["steps"], "simulated_time_s": end["simulated_time_s"],
            "wall_time_s": loop_time_s(rec["log"]) if wall_time_s is None else wall_time_s,
            "deck_sha256": sha, "deck_edited": edited, "deck": record,
            "status": "ok", "reason": None, "n_lost": n_scene - len(particles)}
    if grains:
        record["base_grains"] = len(grains)
    extra = {name: work / name for name in (LOG, "vars.liggghts", WORK_DECK,
                                            CONTACT_LAW_DECK.name, MANIFEST)}
    extra["heap_final.txt"] = post / "heap_final.txt"     # the end test's heap, per particle id
    write_run(out_dir, info, scene.plain(), particles, base, timeseries=ts, snapshots=snaps,
              pair_contacts=pairs, extra_files=extra, snapshot_files=snapshot_vtk_files(post))
    return Path(out_dir)
