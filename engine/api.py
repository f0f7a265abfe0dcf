"""Low-level API of the 2D engine for verification cases (stable; validation/ builds on it).

    from engine.api import run_particles
    out = run_particles(particles, walls, contact, inertia, gravity_m_s2, dt_s, t_end_s,
                        record_interval_s, clip_attractive_normal=True)

particles  dict of equal-length 1-D arrays: x_m, z_m, vx_m_s, vz_m_s, omega_y_rad_s, radius_m,
           mass_kg (optional: id, reported in failure diagnostics; default 1..N)
walls      list of geometry.pile.Segment, static (closest-point contact, both sides)
contact    a scene's contact dict: {particle_particle: {kn_N_m, kt_N_m, cn_kg_s, ct_kg_s,
           friction, rolling_friction (optional, default 0)}, particle_wall: {...}}
           (clip_attractive_normal in it is ignored: the argument decides); any other field
           is refused
inertia    "sphere" (I = 2/5 m r^2) or "disc" (I = 1/2 m r^2)
gravity_m_s2  a number g (pointing -z) or a pair (gx, gz)

Optional: max_overlap_fraction (blow-up limit, default 0.3 of the smaller radius), skin_m
(Verlet skin, default 0.2 largest diameters), dashpot ("explicit", LIGGGHTS' scheme, default;
or "implicit": backward-Euler damping impulses, "implicit_onset": the same while the surfaces
overlap within the step, engine/README.md, with dashpot_sweeps
symmetric Gauss-Seidel sweeps per step), threads (default 1: the serial scheme; K > 1: a team
of K threads on static particle slabs, bit-identical from rerun to rerun at a fixed K; 0: the
cores the process may use; engine/README.md "Threads").

Runs round(t_end_s / dt_s) steps and returns a dict of arrays recorded at t = 0, every
round(record_interval_s / dt_s) steps and at the last step:
  t_s (n_rec,); x_m, z_m, vx_m_s, vz_m_s, omega_y_rad_s (n_rec, N);
  wall_fn_N (n_rec, N): normal force of each particle on the walls (sum over walls) of the
      force evaluation of the recorded step;
  wall_force_N (n_rec, n_walls, 2): total force (Fx, Fz) the particles exert on each wall;
  overlap_max_m (n_rec,): largest overlap of any contact over the steps since the previous
      record (at t = 0: of the initial state);
  steps (int), wall_time_s and cpu_time_s (the process's CPU time, every thread) of the
  time-stepping only, without the first untimed_s of the run (a benchmark's warm-up on the
  same arrays, their memory already touched).
Velocities are full-step (velocity Verlet) values.  Particles keep their input order.

Refusals: a contact field it does not know; a dt at or above the stability bound of the
lightest particle under the dashpot scheme (scene.derived.contact_mode_bounds_s, every contact
mode present) raises InputError naming the bound; a blow-up during the run raises
engine.api.SimulationFailure with diagnostics.
"""
import math
import time

import numpy as np

from engine.system import (ContactLaw, SimulationFailure, System, WallSchedule,  # noqa: F401
                           DEFAULT_DASHPOT_SWEEPS, DEFAULT_MAX_OVERLAP_FRACTION)
from scene.derived import DASHPOTS, INERTIA_FACTOR, contact_mode_bounds_s

PARTICLE_FIELDS = ("x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s", "radius_m", "mass_kg")
# re-sort particles along the cell curve at most this often (cache locality)
SORT_EVERY_STEPS = 2000
CONTACT_FIELDS = ("kn_N_m", "kt_N_m", "cn_kg_s", "ct_kg_s", "friction")
OPTIONAL_CONTACT_FIELDS = ("rolling_friction",)          # default 0: scene.schema
CONTACT_KINDS = ("particle_particle", "particle_wall")


class InputError(ValueError):
    """Input run_particles cannot run; the message says which and why."""


def stability_bounds_s(mass_kg, inertia, contact, has_pairs, has_walls, dashpot="explicit"):
    """dt bound of each contact mode present, for the lightest particle, under the normal
    dashpot scheme (scene.derived.contact_mode_bounds_s)."""
    return contact_mode_bounds_s(float(np.min(mass_kg)), INERTIA_FACTOR[inertia],
                                 contact["particle_particle"] if has_pairs else None,
                                 contact["particle_wall"] if has_walls else None, dashpot)


def check_dt(dt_s, bounds):
    if not bounds:
        return
    mode = min(bounds, key=bounds.get)
    if dt_s >= bounds[mode]:
        raise InputError(f"dt_s = {dt_s:.4g} s is at or above the stability bound "
                         f"{bounds[mode]:.4g} s of the {mode} contact (lightest particle); "
                         f"use dt below it")


def contact_laws(contact):
    """The two ContactLaw of a contact dict; InputError for a missing, bad or unknown field."""
    if not isinstance(contact, dict):
        raise InputError(f"contact must be a dict, got {contact!r}")
    for key in contact:
        if key not in CONTACT_KINDS + ("clip_attractive_normal",):
            raise InputError(f"contact.{key} is not a contact field this engine knows "
                             f"(it knows {', '.join(CONTACT_KINDS)}, clip_attractive_normal)")
    laws = []
    for key in CONTACT_KINDS:
        d = contact.get(key)
        if not isinstance(d, dict):
            raise InputError(f"contact.{key} is missing")
        for f in d:
            if f not in CONTACT_FIELDS + OPTIONAL_CONTACT_FIELDS:
                raise InputError(f"contact.{key}.{f} is not a contact field this engine knows "
                                 f"(it knows {', '.join(CONTACT_FIELDS + OPTIONAL_CONTACT_FIELDS)})")
        for f in CONTACT_FIELDS:
            if f not in d:
                raise InputError(f"contact.{key}.{f} is missing")
        for f in d:
            if not (isinstance(d[f], (int, float)) and not isinstance(d[f], bool)
                    and math.isfinite(d[f]) and d[f] >= 0):
                raise InputError(f"contact.{key}.{f} must be a finite number >= 0, got {d[f]!r}")
        if d["kn_N_m"] <= 0:
            raise InputError(f"contact.{key}.kn_N_m must be positive")
        laws.append(ContactLaw.from_scene(d))
    return laws


def gravity_vector(gravity_m_s2):
    if np.ndim(gravity_m_s2) == 0:
        return 0.0, -float(gravity_m_s2)
    g = tuple(float(v) for v in gravity_m_s2)
    if len(g) != 2:
        raise InputError(f"gravity_m_s2 must be a number or (gx, gz), got {gravity_m_s2!r}")
    return g


def run_particles(particles, walls, contact, inertia, gravity_m_s2, dt_s, t_end_s,
                  record_interval_s, clip_attractive_normal=True,
                  max_overlap_fraction=DEFAULT_MAX_OVERLAP_FRACTION, skin_m=None,
                  dashpot="explicit", dashpot_sweeps=DEFAULT_DASHPOT_SWEEPS, threads=1,
                  untimed_s=0.0):
    """Run free particles between static segment walls; see the module docstring."""
    for f in PARTICLE_FIELDS:
        if f not in particles:
            raise InputError(f"particles.{f} is missing")
    arrays = {f: np.asarray(particles[f], dtype=np.float64) for f in PARTICLE_FIELDS}
    n = len(arrays["x_m"])
    for f, a in arrays.items():
        if a.ndim != 1 or len(a) != n:
            raise InputError(f"particles.{f} must be a 1-D array of {n} values")
        if not np.all(np.isfinite(a)):
            raise InputError(f"particles.{f} has non-finite values")
    if n == 0:
        raise InputError("particles are empty")
    if np.any(arrays["radius_m"] <= 0) or np.any(arrays["mass_kg"] <= 0):
        raise InputError("particles.radius_m and particles.mass_kg must be positive")
    if inertia not in INERTIA_FACTOR:
        raise InputError(f"inertia must be one of {sorted(INERTIA_FACTOR)}, got {inertia!r}")
    for name, v in (("dt_s", dt_s), ("t_end_s", t_end_s), ("record_interval_s",
                                                           record_interval_s)):
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"{name} must be a positive number, got {v!r}")
    for w in walls:
        if not all(hasattr(w, a) for a in ("name", "x0_m", "z0_m", "x1_m", "z1_m")):
            raise InputError(f"walls must be geometry.pile.Segment objects, got {w!r}")
    if skin_m is not None and not (math.isfinite(skin_m) and skin_m > 0):
        raise InputError(f"skin_m must be a positive number, got {skin_m!r}")
    if not (math.isfinite(untimed_s) and 0.0 <= untimed_s <= t_end_s):
        raise InputError(f"untimed_s must be in [0, t_end_s], got {untimed_s!r}")
    if not 0 < max_overlap_fraction <= 1:
        raise InputError(f"max_overlap_fraction must be in (0, 1], got {max_overlap_fraction!r}")
    if dashpot not in DASHPOTS:
        raise InputError(f"dashpot must be one of {list(DASHPOTS)}, got {dashpot!r}")
    if not (isinstance(dashpot_sweeps, int) and dashpot_sweeps >= 1):
        raise InputError(f"dashpot_sweeps must be an integer >= 1, got {dashpot_sweeps!r}")
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise InputError(f"threads must be an integer >= 0 (0: the cores the process may use), "
                         f"got {threads!r}")
    pp, pw = contact_laws(contact)
    check_dt(dt_s, stability_bounds_s(arrays["mass_kg"], inertia, contact, n > 1,
                                      len(walls) > 0, dashpot))
    rec_every = max(1, int(round(record_interval_s / dt_s)))
    n_steps = int(round(t_end_s / dt_s))
    n_untimed = int(round(untimed_s / dt_s))
    ids = np.asarray(particles.get("id", np.arange(1, n + 1)), dtype=np.int64)
    if ids.shape != (n,) or len(np.unique(ids)) != n:
        raise InputError(f"particles.id must be {n} unique integers")

    sysm = System(arrays["x_m"], arrays["z_m"], arrays["vx_m_s"], arrays["vz_m_s"],
                  arrays["omega_y_rad_s"], arrays["radius_m"], arrays["mass_kg"], ids,
                  INERTIA_FACTOR[inertia], walls, WallSchedule.static(len(walls)), pp, pw,
                  clip_attractive_normal, gravity_vector(gravity_m_s2), dt_s, skin_m=skin_m,
                  max_overlap_fraction=max_overlap_fraction, dashpot=dashpot,
                  dashpot_sweeps=dashpot_sweeps, threads=threads)
    records = {k: [] for k in ("t_s", "x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s",
                               "wall_fn_N", "wall_force_N", "overlap_max_m")}

    def record():
        # the system re-sorts its particles; records keep the input order
        at = np.empty(n, np.int64)
        at[_rows_of(ids, sysm.pid)] = np.arange(n)
        records["t_s"].append(sysm.t)
        for key, arr in (("x_m", sysm.x), ("z_m", sysm.z), ("vx_m_s", sysm.vx),
                         ("vz_m_s", sysm.vz), ("omega_y_rad_s", sysm.w),
                         ("wall_fn_N", sysm.wall_normal_force_each())):
            records[key].append(arr[at])
        records["wall_force_N"].append(-sysm.wall_f[:, :, 1:3].sum(axis=0))
        records["overlap_max_m"].append(float(sysm.stats[0]))
        sysm.stats[0] = 0.0

    record()
    wall = cpu = 0.0
    last_sort = 0
    while sysm.step < n_steps:
        nxt = min(n_steps, (sysm.step // rec_every + 1) * rec_every)
        if sysm.step < n_untimed:
            nxt = min(nxt, n_untimed)
        timed = sysm.step >= n_untimed
        t0, c0 = time.perf_counter(), time.process_time()
        sysm.advance(nxt - sysm.step)
        if sysm.step - last_sort >= SORT_EVERY_STEPS:
            sysm.remove_and_sort()
            last_sort = sysm.step
        if timed:
            wall += time.perf_counter() - t0
            cpu += time.process_time() - c0
        if sysm.step % rec_every == 0 or sysm.step == n_steps:
            record()
    out = {k: np.array(v) for k, v in records.items()}
    out["steps"] = sysm.step
    out["wall_time_s"] = wall
    out["cpu_time_s"] = cpu
    return out


def _rows_of(ids, pid):
    """Input row of each current particle (ids unique)."""
    srt = np.argsort(ids, kind="stable")
    return srt[np.searchsorted(ids[srt], pid)]


GRAIN_FIELDS = ("x_m", "z_m", "theta_rad", "vx_m_s", "vz_m_s", "omega_y_rad_s", "mass_kg",
                "inertia_kg_m2")


def run_clumps(grains, layout_m, walls, contact, gravity_m_s2, dt_s, t_end_s,
               record_interval_s, clip_attractive_normal=True,
               max_overlap_fraction=DEFAULT_MAX_OVERLAP_FRACTION, skin_m=None,
               dashpot="explicit", dashpot_sweeps=DEFAULT_DASHPOT_SWEEPS):
    """Rigid clumps (engine.clumps) between static segment walls, as run_particles runs
    discs: grains, a dict of equal-length arrays GRAIN_FIELDS (centre of mass, orientation,
    velocities, the union's mass and inertia about y; optional id); layout_m (n_members, 3):
    the members' x, z about the centre of mass and diameter [m], the same for every grain
    (scene.shapes.ClumpShape.members times d).  dashpot, dashpot_sweeps as run_particles';
    one thread.  Returns
    run_particles' records of the grains (x_m ... omega_y_rad_s their centres of mass, plus
    theta_rad; wall_fn_N summed over each grain's members), kinetic_energy_J and
    angular_momentum_kg_m2_s (about the origin, y) per record, steps, wall_time_s.
    InputError for bad input or a dt at or above the clumps' stability bound (the contact
    masses of scene.shapes.contact_masses)."""
    from engine.clumps import ClumpSystem
    from scene.shapes import contact_masses
    for f in GRAIN_FIELDS:
        if f not in grains:
            raise InputError(f"grains.{f} is missing")
    g = {f: np.asarray(grains[f], dtype=np.float64) for f in GRAIN_FIELDS}
    n = len(g["x_m"])
    if n == 0 or any(a.shape != (n,) or not np.all(np.isfinite(a)) for a in g.values()):
        raise InputError(f"grains fields must be 1-D arrays of {n} finite values")
    if np.any(g["mass_kg"] <= 0) or np.any(g["inertia_kg_m2"] <= 0):
        raise InputError("grains.mass_kg and grains.inertia_kg_m2 must be positive")
    layout = np.asarray(layout_m, dtype=np.float64)
    if layout.ndim != 2 or layout.shape[1] != 3 or len(layout) == 0 or np.any(layout[:, 2] <= 0):
        raise InputError("layout_m must be rows of (x_m, z_m, diameter_m), diameters positive")
    if dashpot not in DASHPOTS:
        raise InputError(f"dashpot must be one of {list(DASHPOTS)}, got {dashpot!r}")
    pp, pw = contact_laws(contact)
    m = float(g["mass_kg"].min())
    i_y = float(g["inertia_kg_m2"][np.argmin(g["mass_kg"])])
    normal, tangential = contact_masses(layout, m, i_y)
    r_big = 0.5 * float(layout[:, 2].max())
    check_dt(dt_s, contact_mode_bounds_s(
        m, i_y / (m * r_big ** 2), contact["particle_particle"] if n > 1 else None,
        contact["particle_wall"] if walls else None, dashpot, float(tangential), float(normal)))
    ids = np.asarray(grains.get("id", np.arange(1, n + 1)), dtype=np.int64)
    # the layout in units of d = 1 m: member_layout scales it by the grain size
    s = ClumpSystem(g["x_m"], g["z_m"], g["theta_rad"], g["vx_m_s"], g["vz_m_s"],
                    g["omega_y_rad_s"], np.ones(n), g["mass_kg"], g["inertia_kg_m2"], ids,
                    layout, walls, WallSchedule.static(len(walls)), pp, pw,
                    clip_attractive_normal, gravity_vector(gravity_m_s2), dt_s, skin_m=skin_m,
                    max_overlap_fraction=max_overlap_fraction, dashpot=dashpot,
                    dashpot_sweeps=dashpot_sweeps)
    rec_every = max(1, int(round(record_interval_s / dt_s)))
    n_steps = int(round(t_end_s / dt_s))
    keys = ("x_m", "z_m", "theta_rad", "vx_m_s", "vz_m_s", "omega_y_rad_s", "wall_fn_N")
    records = {k: [] for k in ("t_s", "kinetic_energy_J", "angular_momentum_kg_m2_s") + keys}

    def record():
        view = s.grains()
        at = np.argsort(view.pid)
        records["t_s"].append(s.t)
        records["kinetic_energy_J"].append(s.kinetic_energy())
        records["angular_momentum_kg_m2_s"].append(s.angular_momentum())
        for key, arr in (("x_m", view.x), ("z_m", view.z), ("theta_rad", view.theta),
                         ("vx_m_s", view.vx), ("vz_m_s", view.vz), ("omega_y_rad_s", view.w),
                         ("wall_fn_N", view.wall_normal_force_each())):
            records[key].append(np.array(arr[at]))

    record()
    wall = 0.0
    while s.step < n_steps:
        nxt = min(n_steps, (s.step // rec_every + 1) * rec_every)
        t0 = time.perf_counter()
        s.advance(nxt - s.step)
        wall += time.perf_counter() - t0
        record()
    out = {k: np.array(v) for k, v in records.items()}
    out["steps"] = s.step
    out["wall_time_s"] = wall
    return out
