"""LIGGGHTS runner: a scenario -> work directory -> decks/liggghts/verify/contact.liggghts.

The deck carries the pile deck's contact law, walls and confinement (decks/liggghts/pile.liggghts);
this module writes its variables, the particles and the wall meshes, runs liggghts serially and
parses the trajectory dump.  Wall segments become STL meshes extruded over y (geometry.stl) of
half-depth STL_DEPTH_MARGIN particle diameters, as the pile's meshes are over the slab.
"""
import math
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from decks.liggghts.contact import contact_variables, copy_contact_law
from geometry.stl import STL_DEPTH_MARGIN, stl_text
from validation.runners import binary_missing

NAME = "liggghts"
BINARY = "liggghts"
DECK = Path(__file__).resolve().parents[2] / "decks" / "liggghts" / "verify" / "contact.liggghts"
# Verlet skin in particle diameters (decks/liggghts/render.py's default)
SKIN_DIAMETERS = 0.25
# box margin around everything a particle can reach, in particle diameters
BOX_MARGIN_DIAMETERS = 4.0
LOOP_TIME = re.compile(r"Loop time of (\S+) on")
PARTICLE_TYPE, WALL_TYPE = 1, 2


def unavailable():
    return binary_missing(BINARY)


def version():
    from decks.liggghts.adapter import engine_version
    return engine_version()


# what the pile adapter (decks/liggghts/adapter.check) refuses for the same reason
DISC_INERTIA_REASON = ("LIGGGHTS 3.8 gives sphere inertia only (fix nve/sphere: I = 2/5 m r^2 in "
                       "3D; its disc inertia needs dimension 2, which fails with mesh walls; "
                       "decks/liggghts/adapter.check refuses it for piles too)")


def unsupported(scenario):
    if scenario.dashpot != "explicit":
        return "LIGGGHTS integrates the dashpot explicitly only"
    if scenario.kind == "clump":
        from decks.liggghts.adapter import CLUMP_REASON
        return CLUMP_REASON
    if scenario.inertia != "sphere":
        return DISC_INERTIA_REASON
    return None


def number(value):
    """A float as LIGGGHTS reads it back exactly."""
    return repr(float(value))


def box_bounds(particles, walls, t_end_s):
    """(lo, hi) in x, y, z holding the walls and every place a free particle could reach."""
    r = np.asarray(particles["radius_m"])
    d = 2.0 * float(r.max())
    margin = BOX_MARGIN_DIAMETERS * d
    xs, zs = [], []
    for k in range(len(r)):
        x, z = particles["x_m"][k], particles["z_m"][k]
        vx, vz = particles["vx_m_s"][k], particles["vz_m_s"][k]
        speed = math.hypot(vx, vz)
        reach = speed * t_end_s + r[k]
        xs += [x - reach, x + reach]
        zs += [z - reach, z + reach]
    for w in walls:
        xs += [w.x0_m, w.x1_m]
        zs += [w.z0_m, w.z1_m]
    half_y = STL_DEPTH_MARGIN * d + d
    return ((min(xs) - margin, max(xs) + margin), (-half_y, half_y),
            (min(zs) - margin, max(zs) + margin))


def particle_lines(particles):
    """create_atoms and set lines: diameter, density of the given mass, velocity, spin."""
    lines = []
    n = len(particles["x_m"])
    for k in range(n):
        r, m = particles["radius_m"][k], particles["mass_kg"][k]
        rho = m / (4.0 / 3.0 * math.pi * r ** 3)
        lines.append(f"create_atoms {PARTICLE_TYPE} single {number(particles['x_m'][k])} 0.0 "
                     f"{number(particles['z_m'][k])} units box")
        lines.append(f"set atom {k + 1} diameter {number(2 * r)} density {number(rho)} "
                     f"vx {number(particles['vx_m_s'][k])} vy 0.0 vz {number(particles['vz_m_s'][k])} "
                     f"omegax 0.0 omegay {number(particles['omega_y_rad_s'][k])} omegaz 0.0")
    return "\n".join(lines) + "\n"


def render(work, particles, walls, contact, gravity_m_s2, dt_s, t_end_s, record_steps, clip):
    """Write vars.liggghts, particles.liggghts, walls.liggghts, meshes/ and post/ into work."""
    work = Path(work)
    (work / "meshes").mkdir(parents=True, exist_ok=True)
    (work / "post").mkdir(exist_ok=True)
    d = 2.0 * max(particles["radius_m"])
    mesh_ids = []
    wall_lines = []
    for k, w in enumerate(walls):
        mid = f"w{k}"
        (work / "meshes" / f"{mid}.stl").write_text(stl_text(w, STL_DEPTH_MARGIN * d))
        wall_lines.append(f"fix {mid} all mesh/surface file meshes/{mid}.stl type {WALL_TYPE}")
        mesh_ids.append(mid)
    (work / "walls.liggghts").write_text("\n".join(wall_lines) + "\n")
    (work / "particles.liggghts").write_text(particle_lines(particles))
    (xlo, xhi), (ylo, yhi), (zlo, zhi) = box_bounds(particles, walls, t_end_s)
    v = {"xlo_m": xlo, "xhi_m": xhi, "ylo_m": ylo, "yhi_m": yhi, "zlo_m": zlo, "zhi_m": zhi,
         "neighbor_skin_m": SKIN_DIAMETERS * d,
         "gravity_m_s2": gravity_m_s2, "dt_s": dt_s}
    lines = ["# variables of decks/liggghts/verify/contact.liggghts, written by "
             "validation/runners/liggghts.py (SI units)"]
    lines += [f"variable {k:<18s} index {number(x)}" for k, x in v.items()]
    lines += [f"variable {k:<18s} index {x}" for k, x in contact_variables(contact, clip).items()]
    copy_contact_law(work)
    n_steps = int(round(t_end_s / dt_s))
    lines += [f"variable {'n_steps':<18s} index {n_steps}",
              f"variable {'record_steps':<18s} index {record_steps}",
              f"variable {'n_meshes':<18s} index {len(mesh_ids)}",
              f"variable {'mesh_ids':<18s} index \"{' '.join(mesh_ids) or 'none'}\"",
              f"variable {'particles_file':<18s} index particles.liggghts",
              f"variable {'walls_file':<18s} index walls.liggghts",
              f"variable {'post_dir':<18s} index post"]
    (work / "vars.liggghts").write_text("\n".join(lines) + "\n")
    return n_steps


def parse_dump(path):
    """Frames of a dump custom file: (steps, {column: (n_frames, n_atoms) array})."""
    steps, frames, columns = [], [], None
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            steps.append(int(lines[k + 1]))
            n = int(lines[k + 3])
            header = lines[k + 8].split()[2:]
            columns = columns or header
            rows = np.array([list(map(float, ln.split())) for ln in lines[k + 9:k + 9 + n]])
            frames.append(rows.reshape(n, len(header)))
            k += 9 + n
        else:
            k += 1
    data = np.array(frames)
    return np.array(steps), {c: data[:, :, i] for i, c in enumerate(columns)}


def trajectory(steps, cols, dt_s, walls):
    """The runner trajectory dict from parsed dump columns."""
    out = {"t_s": steps * dt_s, "x_m": cols["x"], "z_m": cols["z"], "vx_m_s": cols["vx"],
           "vz_m_s": cols["vz"], "omega_y_rad_s": cols["omegay"], "y_m": cols["y"]}
    if walls:
        # force of the walls on each particle along the (first) wall's normal = the particle's
        # normal force on the wall; the cases have one wall
        nx, nz = walls[0].normal
        out["wall_fn_N"] = cols["f_force_walls[1]"] * nx + cols["f_force_walls[3]"] * nz
    else:
        out["wall_fn_N"] = np.zeros_like(cols["x"])
    return out


def run_particles(particles, walls, contact, inertia, gravity_m_s2, dt_s, t_end_s,
                  record_interval_s, clip_attractive_normal=True, keep_dir=None):
    """Run one scenario in LIGGGHTS; the trajectory dict (runners/__init__.py)."""
    if inertia != "sphere":
        raise ValueError(f"LIGGGHTS runs sphere inertia only, got {inertia!r}")
    record_steps = max(1, int(round(record_interval_s / dt_s)))
    tmp = tempfile.mkdtemp(prefix="stressdip-liggghts-")
    work = Path(tmp)
    try:
        render(work, particles, walls, contact, gravity_m_s2, dt_s, t_end_s, record_steps,
               clip_attractive_normal)
        t0 = time.perf_counter()
        # the screen output is the log (LIGGGHTS 3.8's mesh reader crashes with -screen none)
        proc = subprocess.run([BINARY, "-in", str(DECK), "-var", "vars", "vars.liggghts",
                               "-log", "none", "-echo", "none"],
                              cwd=work, capture_output=True, text=True, errors="replace")
        wall = time.perf_counter() - t0
        log = proc.stdout
        if proc.returncode != 0 or not (work / "post" / "traj.dump").is_file():
            tail = "\n".join((log + proc.stderr).splitlines()[-8:])
            raise RuntimeError(f"liggghts exited with {proc.returncode}: {tail}")
        steps, cols = parse_dump(work / "post" / "traj.dump")
        out = trajectory(steps, cols, dt_s, walls)
        m = LOOP_TIME.search(log)
        out["engine_loop_s"] = float(m.group(1)) if m else math.nan
        out["wall_time_s"] = wall
        out["steps"] = int(steps[-1])
        if keep_dir is not None:
            shutil.copytree(work, keep_dir, dirs_exist_ok=True)
        return out
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def run_batch(scenarios):
    results = []
    for s in scenarios:
        try:
            results.append(run_particles(**s.run_kwargs()))
        except Exception as exc:
            results.append({"error": f"{type(exc).__name__}: {exc}"})
    return results
