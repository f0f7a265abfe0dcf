"""Our 2D engine as a stressdip adapter: scene -> pile -> run-directory contract.

    python -m rundir.launch --engine ours --scene config/scenes/smoke_mono.yaml --out DIR

The pile starts from geometry.pile.initial_particles(scene, scene["seed"]) between the walls of
geometry.pile.wall_segments(scene) and follows scene/protocol.py, with step counts as the
LIGGGHTS deck rounds them (round(time / dt)):
  - the gate acts up to and including the step that reaches the gate-open time, then is gone;
    the funnel walls rise at funnel_rise_speed_m_s from that step on;
  - particles below protocol.LOST_BELOW_Z_M are removed (and counted) at every chunk
    boundary (at least every check and output interval);
  - checks at step round(min_time/dt) and every round(check_interval/dt) steps after it, up to
    round(max_time/dt): scene.protocol.heap_at_rest (no airborne particle, heap kinetic energy
    per heap particle below the threshold) at end.rest_checks consecutive checks ends the run
    (debris rolling off the heap counts with its vertical motion only; failed "clogged" if
    particles are still above the outlet); failed "clogged" when the funnel's particle count
    has not changed for scene.protocol.clog_window_steps (funnel_clogged); at max_time the
    run failed, "did not settle".
Time series (and snapshots when numerics.snapshots) every round(output_interval/dt) steps from
t = 0, and at the final step.  Final contact forces are evaluated at the final positions with
the final (full-step) velocities and the stored tangential history for pair contacts; base
contacts report the force of the last step (positions at the end, half-step velocities).
"""
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from engine import kernels as K
from engine.clumps import ClumpSystem
from engine.system import ContactLaw, SimulationFailure, System, WallSchedule
from geometry.pile import initial_particles, wall_segments
from engine.vtk_output import snapshot_point_data, write_snapshot_vtu
from rundir.contract import EngineFailure, write_run
from scene.derived import sphere_mass_kg
from scene.protocol import LOST_BELOW_Z_M, funnel_clogged, heap_at_rest, heap_cluster, in_funnel_mask
from scene.resolved import resolve
from scene.schema import SceneError

ENGINE_NAME = "ours"
__version__ = "1.0.0"
# progress at most this often [s of wall time]: a rewritten line on a terminal, else (a log
# file: Snakemake's) one line each
PROGRESS_EVERY_S = 1.0
PROGRESS_LOG_EVERY_S = float(os.environ.get("STRESSDIP_PROGRESS_EVERY_S", 10.0))


def engine_version():
    import numba
    return f"{__version__} (numba {numba.__version__})"


def check(scene):
    """Raise SceneError for what this engine cannot run (after the scene's own validation);
    returns the resolved scene."""
    scene = resolve(scene)
    d_max, skin = scene.diameter_max_m, scene.neighbor_skin_m
    if skin > 2 * d_max:
        raise SceneError(f"scene field numerics.neighbor_skin_m ({skin} m) is above two largest "
                         f"diameters ({2 * d_max} m): the neighbour list would be needlessly long")
    walls = wall_segments(scene)
    if len(walls) > 62:
        raise SceneError(f"the scene has {len(walls)} walls; the engine takes at most 62")
    return scene


# -- building the system ------------------------------------------------------------------------



def build_system(scene):
    """The System of a scene at t = 0 (particles, walls and their schedule, contact laws); a
    ClumpSystem (engine.clumps) when the scene's grains are clumps."""
    scene = resolve(scene)
    p, num = scene["particles"], scene["numerics"]
    dt = num["dt_s"]
    init = initial_particles(scene, scene["seed"])
    d = np.asarray(init["diameter_m"], float)
    n = len(d)
    walls = wall_segments(scene)
    funnel = scene.funnel
    # the gate goes, and the funnel starts rising, at the step that reaches the gate-open time
    t_open = scene.schedule.gate_open_step * dt if funnel else math.inf
    # a wall acts while t < off: the gate still acts in the force evaluation at t_open
    off = np.array([t_open + 0.5 * dt if s.name == "gate" else math.inf for s in walls])
    schedule = WallSchedule(
        moves=np.array([s.moves_with_funnel for s in walls], np.bool_), off_s=off,
        gate_open_s=t_open,
        rise_m_s=float(scene["construction"].get("funnel_rise_speed_m_s", 0.0)) if funnel
        else 0.0)
    if scene.clump is not None:
        c, rho = scene.clump, p["density_kg_m3"]
        return ClumpSystem(
            init["x_m"], init["z_m"], init["theta_rad"], np.zeros(n), np.zeros(n), np.zeros(n),
            d, c.mass_kg(d, rho), c.inertia_kg_m2(d, rho), init["id"], c.members, walls,
            schedule, ContactLaw.from_scene(scene["contact"]["particle_particle"]),
            ContactLaw.from_scene(scene["contact"]["particle_wall"]),
            scene["contact"]["clip_attractive_normal"], (0.0, -scene["gravity_m_s2"]), dt,
            reach_d=c.reach_d, skin_m=scene.neighbor_skin_m,
            max_overlap_fraction=num["max_overlap_fraction"], dashpot=scene.dashpot,
            dashpot_sweeps=num["dashpot_sweeps"])
    return System(
        init["x_m"], init["z_m"], np.zeros(n), np.zeros(n), np.zeros(n), d / 2,
        sphere_mass_kg(d, p["density_kg_m3"]), init["id"], scene.inertia_factor,
        walls, schedule, ContactLaw.from_scene(scene["contact"]["particle_particle"]),
        ContactLaw.from_scene(scene["contact"]["particle_wall"]),
        scene["contact"]["clip_attractive_normal"], (0.0, -scene["gravity_m_s2"]), dt,
        skin_m=scene.neighbor_skin_m,
        max_overlap_fraction=num["max_overlap_fraction"],
        dashpot=scene.dashpot,
        dashpot_sweeps=num["dashpot_sweeps"],
        threads=int(num["threads"]))


# -- tables of the contract -----------------------------------------------------------------------
# each a dict of columns (rundir.contract.table_columns): a pile's run is written without pandas

def grains(s):
    """The grains of a system: itself for round grains, a ClumpSystem's grain view
    (engine.clumps.Grains: centres of mass, orientations, circumscribed radii)."""
    return s.grains() if isinstance(s, ClumpSystem) else s


def particle_columns(s, mass=True):
    """The particles table's columns in id order, a dict of arrays (mass False: a snapshot's
    columns, rundir.contract.table_columns); s: a System or a clumps' Grains view (which adds
    theta_rad)."""
    order = np.argsort(s.pid)
    cols = {"id": s.pid[order], "x_m": s.x[order], "z_m": s.z[order],
            "radius_m": s.radius[order]}
    if mass:
        cols["mass_kg"] = s.mass[order]
    cols.update(vx_m_s=s.vx[order], vz_m_s=s.vz[order], omega_y_rad_s=s.w[order])
    if hasattr(s, "theta"):
        cols["theta_rad"] = s.theta[order]
    return cols


def clump_members_table(s):
    """A ClumpSystem's member discs now (rundir.contract.CLUMP_MEMBER_COLUMNS), by grain id
    and member number."""
    order = np.lexsort((s.member_no, s.pid))
    return {"particle_id": s.pid[order], "member": s.member_no[order], "x_m": s.x[order],
            "z_m": s.z[order], "radius_m": s.radius[order]}


def particles_table(s):
    return particle_columns(s)


def snapshot_table(s):
    return particle_columns(s, mass=False)


def base_contacts_table(s):
    """Particle-base contacts now: force of the particle on the base (fn_N > 0 pushes down,
    ft_N its x component), contact point = closest base point (clumps: one row per member
    disc on the base, particle_id its grain's, radius_m the member's)."""
    k = next(i for i, w in enumerate(s.walls) if w.name == "base")
    wall = s.walls[k]
    f = s.wall_f[:, k, :]
    touching = np.flatnonzero(((s.wall_mask >> k) & 1).astype(bool) & (
        np.hypot(s.x - np.clip(s.x, min(wall.x0_m, wall.x1_m), max(wall.x0_m, wall.x1_m)),
                 s.z - wall.z0_m) < s.radius))
    touching = touching[np.argsort(s.pid[touching], kind="stable")]
    x_c = np.clip(s.x[touching], min(wall.x0_m, wall.x1_m), max(wall.x0_m, wall.x1_m))
    return {"particle_id": s.pid[touching], "x_m": x_c,
            "fn_N": f[touching, 2], "ft_N": -f[touching, 1], "radius_m": s.radius[touching]}


def heap_rest(s, ke_limit_J):
    """scene.protocol.heap_at_rest on the system's current contacts (s: a System or a
    clumps' Grains view, whose touches_wall_each asks its members)."""
    i, j = s.pair_contacts()[:2]
    n_pair = np.bincount(i, minlength=s.n) + np.bincount(j, minlength=s.n)
    on_wall = (s.touches_wall_each() if hasattr(s, "touches_wall_each") else
               (s.z < s.radius) | (s.wall_normal_force_each() != 0))
    return heap_at_rest(s.kinetic_energy_each(), 0.5 * s.mass * s.vz ** 2,
                        heap_cluster(i, j, s.x, s.z), n_pair, on_wall, ke_limit_J)


def contact_force_balance(s):
    """The last step's contact forces summed over the particles (pair forces cancel: what is
    left is the walls' push), and how many particles touch a wall other than the base: with
    none, the base load of base_contacts.csv must equal the z sum, whatever the motion."""
    base = next(i for i, w in enumerate(s.walls) if w.name == "base")
    others = [i for i in range(len(s.walls)) if i != base]
    return {"particle_contact_force_sum_N": [float(s.F[:, K.FX].sum()), float(s.F[:, K.FZ].sum())],
            "n_contacts_with_other_walls": int(np.count_nonzero(s.wall_f[:, others, 2]))}


def pair_contacts_table(s):
    """Touching pairs, id_i < id_j, with the force on id_i (a pair stored the other way round
    flips its force); clumps: one row per touching pair of member discs, ids their grains'."""
    i, j, cx, cz, fn, ft, fx, fz = s.pair_contact_forces()
    a, b = s.pid[i], s.pid[j]
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    sign = np.where(a <= b, 1.0, -1.0)
    order = np.lexsort((hi, lo))                    # by id_i, then id_j
    cols = {"id_i": lo, "id_j": hi, "x_m": cx, "z_m": cz, "fn_N": fn, "ft_N": ft,
            "fx_N": sign * fx, "fz_N": sign * fz}
    return {c: col[order] for c, col in cols.items()}


def timeseries_columns(rows):
    """The time series' rows (dicts of numbers) as a dict of columns."""
    return {c: np.array([r[c] for r in rows]) for c in rows[0]}


# -- the run --------------------------------------------------------------------------------------

class Progress:
    """Progress on stderr unless quiet: simulated time, kinetic energy, particles in the funnel
    and an upper bound of the time left (the run to end.max_time_s at the rate so far).  On a
    terminal one rewritten line; elsewhere (a log file) one line every PROGRESS_LOG_EVERY_S."""

    def __init__(self, quiet, t_end_s):
        self.on = not quiet
        self.tty = sys.stderr.isatty()
        self.every = PROGRESS_EVERY_S if self.tty else PROGRESS_LOG_EVERY_S
        self.t_end = t_end_s
        self.last = time.perf_counter()

    def show(self, t_s, ke_J, n_funnel, wall_s, force=False):
        now = time.perf_counter()
        if not self.on or (now - self.last < self.every and not force):
            return
        self.last = now
        eta = wall_s / t_s * (self.t_end - t_s) if t_s > 0 else math.nan
        line = (f"[ours] t = {t_s:.4f} s  KE = {ke_J:.3e} J  in funnel = {n_funnel}"
                f"  ETA <= {eta:.0f} s")
        sys.stderr.write(f"\r{line}   " if self.tty else f"{line}\n")
        sys.stderr.flush()

    def done(self):
        if self.on and self.tty:
            sys.stderr.write("\n")


def warm_up(threads=(1, 2)):
    """Load (or compile) the kernels of `threads` threads (a count or counts; the default, the
    serial and the team's: rundir.engines' warm_up hook) on a two-particle system so that the
    timed run excludes JIT compilation."""
    if not isinstance(threads, int):
        for t in threads:
            warm_up(t)
        return
    from geometry.pile import Segment
    law = ContactLaw(1.0, 1.0, 0.1, 0.1, 0.5)
    walls = [Segment("base", -1.0, 0.0, 1.0, 0.0, (0.0, 1.0), False),
             Segment("gate", -1.0, 0.5, 1.0, 0.5, (0.0, 1.0), True)]
    s = System([0.0, 0.25], [0.2, 0.2], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.1, 0.1],
               [1.0, 1.0], [1, 2], 0.4, walls,
               WallSchedule(np.array([False, True]), np.array([math.inf, 0.01]), 0.01, 0.1),
               law, law, True, (0.0, -1.0), 1e-3, threads=threads)
    s.advance(20)
    s.remove_and_sort()
    s.pair_contacts()


def run(scene, out_dir, quiet=False):
    """Run the scene's pile (a ResolvedScene, or a scene dict resolved here) and write the run
    directory; EngineFailure on a failed run."""
    scene = check(scene)
    warm_up(int(scene["numerics"]["threads"]))
    num, end = scene["numerics"], scene["end"]
    dt = num["dt_s"]
    sched = scene.schedule                # every step number of the protocol, as in the decks
    n_out, n_check = sched.output_every_steps, sched.check_every_steps
    n_min, n_max = sched.first_check_step, sched.max_steps
    ke_limit = end["kinetic_energy_per_particle_J"]
    snapshots_on = bool(num["snapshots"])
    n_total = scene["particles"]["count"]

    s = build_system(scene)
    info = {"engine": {"name": ENGINE_NAME, "version": engine_version()},
            "seed": scene["seed"], "dt_s": dt, "deck_sha256": None, "threads": s.threads}
    rows, snaps, vtk_points = [], [], []
    progress = Progress(quiet, end["max_time_s"])
    wall = 0.0

    def n_in_funnel():
        return int(np.count_nonzero(in_funnel_mask(scene, s.t, grains(s).z)))

    def record():
        if rows and rows[-1]["t_s"] == s.t:
            return
        rows.append({"t_s": s.t, "kinetic_energy_J": s.kinetic_energy(),
                     "n_in_funnel": n_in_funnel(), "n_lost": s.n_removed})
        if snapshots_on:
            snaps.append((s.t, snapshot_table(grains(s))))
            vtk_points.append(snapshot_point_data(s))

    def fail(reason, **diag):
        info.update(steps=s.step, simulated_time_s=s.t, wall_time_s=wall, n_lost=s.n_removed)
        diag.update(step=s.step, t_s=s.t)
        raise EngineFailure(reason, diagnostics=diag, run_info=info)

    record()
    next_check = n_min
    calm_needed, calm = sched.rest_checks, 0       # consecutive checks with the heap at rest
    rest = None                                    # the last check's heap_rest
    clog_steps, funnel_since = sched.clog_window_steps, None
    status = None
    try:
        while status is None:
            next_out = (s.step // n_out + 1) * n_out
            target = min(next_out, next_check, n_max)
            t0 = time.perf_counter()
            s.advance(target - s.step)
            s.remove_and_sort(keep=s.z >= LOST_BELOW_Z_M)
            wall += time.perf_counter() - t0
            if s.step % n_out == 0:
                record()
            # the deck's order: at a check (and at max_time) settled first, then clogged,
            # then out of time
            if s.step == next_check or s.step >= n_max:
                next_check += n_check
                rest = heap_rest(grains(s), ke_limit)
                calm = calm + 1 if rest[0] and s.step >= n_min else 0
                jammed, funnel_since = funnel_clogged(n_in_funnel(), s.step, funnel_since,
                                                      clog_steps)
                if calm >= calm_needed:
                    status = "settled"
                elif jammed:
                    status = "clogged"
                elif s.step >= n_max:
                    status = "did not settle"
            progress.show(s.t, s.kinetic_energy(), n_in_funnel(), wall)
    except SimulationFailure as exc:
        progress.done()
        info.update(steps=s.step, simulated_time_s=s.t, wall_time_s=wall, n_lost=s.n_removed)
        info.update(exc.run_info)
        raise EngineFailure(exc.reason, exc.diagnostics, info) from None
    progress.show(s.t, s.kinetic_energy(), n_in_funnel(), wall, force=True)
    progress.done()
    record()
    if status == "did not settle":
        _, ke_heap, airborne = rest          # the check at max_time, on the final state
        fail("did not settle", kind="protocol", heap_ke_per_particle_J=ke_heap,
             n_airborne=airborne, ke_limit_J=ke_limit)
    # at rest with particles in the funnel, or status "clogged" (funnel_clogged needs some)
    g = grains(s)
    stuck = in_funnel_mask(scene, s.t, g.z)
    if stuck.any():
        fail("clogged", kind="protocol", n_in_funnel=int(np.count_nonzero(stuck)),
             funnel_count_unchanged_since_s=funnel_since[1] * dt if funnel_since else None,
             heap_at_rest=bool(rest[0]) if rest else None,
             particle_ids=[int(i) for i in g.pid[stuck][:50]])

    info.update(status="ok", reason=None, steps=s.step, simulated_time_s=s.t,
                wall_time_s=wall, n_lost=s.n_removed, neighbor_list_builds=int(s.stats[2]),
                **contact_force_balance(s))
    assert g.n + s.n_removed == n_total
    with tempfile.TemporaryDirectory(prefix="stressdip-vtk-") as vtk_dir:
        vtk_files = {}
        for k, points in enumerate(vtk_points):
            path = Path(write_snapshot_vtu(Path(vtk_dir) / f"{k:05d}", points))
            vtk_files[path.name] = path
        return write_run(out_dir, info, scene.plain(), particles_table(g), base_contacts_table(s),
                         timeseries=timeseries_columns(rows), snapshots=snaps if snapshots_on else None,
                         pair_contacts=pair_contacts_table(s), snapshot_files=vtk_files,
                         clump_members=clump_members_table(s) if g is not s else None)
