"""The particle system of the 2D engine: state arrays, walls, and the driver around the kernels.

A `System` owns numpy arrays (positions, velocities, forces, lists, histories) and advances
them with engine.team.advance_team (the step loop), many steps per call.  Between calls
(chunk boundaries) it can drop particles and re-sort the rest along a cell curve (cache
locality); the neighbour list and
its tangential history are remapped, not rebuilt, so a re-sort does not change the physics.
Blow-ups (NaN, too deep an overlap, kinetic energy above the energy put in) raise the engine's
own SimulationFailure with {kind, step, t_s, particle_ids} (engine.adapter records it in the run
directory as rundir.contract.EngineFailure; the engine does not import the run contract).
"""
import math
import os
import weakref
from dataclasses import dataclass

import numpy as np

from engine import kernels as K
# normal dashpot schemes: explicit (LIGGGHTS', force with the half-step velocity) or implicit
# (the kernels' implicit damping sub-model: backward-Euler impulses)
from scene.derived import DASHPOTS, DEFAULT_SKIN_DIAMETERS, rolling_friction
from scene.schema import field_schema


class SimulationFailure(RuntimeError):
    """A blow-up of the simulation: reason, diagnostics {kind, step, t_s, particle_ids, ...}
    and what run.json should record of the run so far (run_info)."""

    def __init__(self, reason, diagnostics=None, run_info=None):
        super().__init__(reason)
        self.reason = reason
        self.diagnostics = diagnostics
        self.run_info = run_info or {}


# Contacts deeper than this fraction of the smaller radius stop the run (a blow-up); the
# default is the scene schema's (numerics.max_overlap_fraction).
DEFAULT_MAX_OVERLAP_FRACTION = field_schema("numerics.max_overlap_fraction")["default"]
# Kinetic energy may not exceed this factor times the energy put in (initial kinetic and spring
# energy, work of gravity and of moving walls); the leapfrog's own energy wobble is far smaller.
ENERGY_GROWTH_FACTOR = 2.0
# symmetric Gauss-Seidel sweeps of the implicit dashpot per step (engine/README.md)
DEFAULT_DASHPOT_SWEEPS = field_schema("numerics.dashpot_sweeps")["default"]


def resolved_threads(threads):
    """The thread count a run uses: threads >= 1 as given, 0 the cores this process may use
    (its CPU affinity).  ValueError for anything else."""
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 0:
        raise ValueError(f"threads must be an integer >= 0 (0: the cores the process may use), "
                         f"got {threads!r}")
    return int(threads) if threads > 0 else len(os.sched_getaffinity(0))


@dataclass(frozen=True)
class ContactLaw:
    """The coefficients of one contact kind (pair or wall), SI: normal spring kn and absolute
    dashpot cn, tangential spring kt, dashpot ct and Coulomb friction, rolling friction mu_r
    (dimensionless; 0 = no rolling term).  The sub-models are in engine.kernels."""
    kn_N_m: float
    kt_N_m: float
    cn_kg_s: float
    ct_kg_s: float
    friction: float
    rolling_friction: float = 0.0

    @classmethod
    def from_scene(cls, d):
        return cls(float(d["kn_N_m"]), float(d["kt_N_m"]), float(d["cn_kg_s"]),
                   float(d["ct_kg_s"]), float(d["friction"]), rolling_friction(d))

    def packed(self, clip_attractive_normal, dashpot="explicit"):
        """The law as the kernels take it: one float64 array, columns K.LAW_*; dashpot: the
        scheme (scene.derived.DASHPOTS)."""
        law = np.zeros(K.LAW_SIZE)
        law[K.LAW_KN] = self.kn_N_m
        law[K.LAW_KT] = self.kt_N_m
        law[K.LAW_CN] = self.cn_kg_s
        law[K.LAW_CT] = self.ct_kg_s
        law[K.LAW_MU] = self.friction
        law[K.LAW_MU_R] = self.rolling_friction
        law[K.LAW_CLIP] = 1.0 if clip_attractive_normal else 0.0
        law[K.LAW_IMPLICIT] = {"explicit": 0.0, "implicit": K.IMPLICIT_PLAIN,
                               "implicit_onset": K.IMPLICIT_ONSET}[dashpot]
        return law


@dataclass(frozen=True)
class WallSchedule:
    """How the walls move: walls flagged `moves` rise at rise_m_s from gate_open_s on;
    wall k exists while t < off_s[k]."""
    moves: np.ndarray
    off_s: np.ndarray
    gate_open_s: float = math.inf
    rise_m_s: float = 0.0

    @classmethod
    def static(cls, n_walls):
        return cls(np.zeros(n_walls, np.bool_), np.full(n_walls, math.inf))


# per-particle arrays, permuted together by remove_and_sort
PER_PARTICLE = ("P", "F", "REF", "mass", "wall_mask", "wall_h", "wall_f", "pid", "x0", "z0")


class System:
    """Particles (x-z plane, rotation about y) between segment walls.

    x_m, z_m, vx_m_s, vz_m_s, omega_y_rad_s, radius_m, mass_kg: 1-D arrays; ids: particle ids
    (reported in diagnostics); inertia_factor: I = factor m r^2; walls: geometry.pile.Segment
    list (positions at t = 0); schedule: WallSchedule; gravity (gx, gz) [m/s^2].
    """
    per_particle = PER_PARTICLE         # the arrays remove_and_sort permutes (a subclass adds)

    def __init__(self, x_m, z_m, vx_m_s, vz_m_s, omega_y_rad_s, radius_m, mass_kg, ids,
                 inertia_factor, walls, schedule, pp, pw, clip_attractive_normal, gravity_m_s2,
                 dt_s, skin_m=None, max_overlap_fraction=DEFAULT_MAX_OVERLAP_FRACTION,
                 dashpot="explicit", dashpot_sweeps=DEFAULT_DASHPOT_SWEEPS, threads=1):
        cols = [np.asarray(a, dtype=np.float64).ravel() for a in
                (x_m, z_m, vx_m_s, vz_m_s, omega_y_rad_s, radius_m, mass_kg)]
        n = len(cols[0])
        for name, a in zip(("z", "vx", "vz", "omega_y", "radius", "mass"), cols[1:]):
            if len(a) != n:
                raise ValueError(f"particle array {name} has {len(a)} entries, x has {n}")
        if n == 0:
            raise ValueError("no particles")
        radius, mass = cols[5], cols[6]
        if np.any(radius <= 0) or np.any(mass <= 0):
            raise ValueError("particle radii and masses must be positive")
        self.P = np.zeros((n, 8))
        for c, a in zip((K.X, K.Z, K.VX, K.VZ, K.W, K.R), cols[:6]):
            self.P[:, c] = a
        self.P[:, K.INV_M] = 1.0 / mass
        self.P[:, K.INV_I] = 1.0 / (inertia_factor * mass * radius ** 2)
        self.F = np.zeros((n, 4))
        self.mass = mass.copy()
        self.pid = np.asarray(ids, dtype=np.int64).copy()
        self.x0, self.z0 = cols[0].copy(), cols[1].copy()
        self.r_max = float(radius.max())
        self.skin = float(skin_m) if skin_m is not None else DEFAULT_SKIN_DIAMETERS * 2 * self.r_max
        self.dt = float(dt_s)
        self.gx, self.gz = (float(g) for g in gravity_m_s2)
        self.pp, self.pw = pp, pw
        self.clip = bool(clip_attractive_normal)
        if dashpot not in DASHPOTS:
            raise ValueError(f"dashpot must be one of {DASHPOTS}, got {dashpot!r}")
        if int(dashpot_sweeps) < 1:
            raise ValueError(f"dashpot_sweeps must be >= 1, got {dashpot_sweeps!r}")
        self.dashpot = dashpot
        self.dashpot_sweeps = int(dashpot_sweeps)
        # engine.team.advance_team: 1 the caller alone; more, a team of that
        # many threads on static slabs, whose results depend on the count, not on the cores
        self.threads = resolved_threads(threads)
        self._team = None                       # its engine.team.Team, made at the first step
        self.law_pp = pp.packed(self.clip, dashpot)
        self.law_pw = pw.packed(self.clip, dashpot)
        self.max_overlap_fraction = float(max_overlap_fraction)

        nw = len(walls)
        if nw > 62:
            raise ValueError(f"at most 62 walls, got {nw}")
        self.walls = list(walls)
        self.walls0 = np.array([[s.x0_m, s.z0_m, s.x1_m, s.z1_m] for s in walls],
                               np.float64).reshape(nw, 4)
        if nw and np.any(np.hypot(self.walls0[:, 2] - self.walls0[:, 0],
                                  self.walls0[:, 3] - self.walls0[:, 1]) <= 0):
            raise ValueError("a wall segment has zero length")
        self.schedule = schedule
        self.wall_moves = np.asarray(schedule.moves, np.bool_)
        self.wall_off = np.asarray(schedule.off_s, np.float64)
        self.walls_now = np.zeros((nw, 8))
        self.wall_mask = np.zeros(n, np.int64)
        self.wall_h = np.zeros((n, nw, K.H_SIZE))
        self.wall_f = np.zeros((n, nw, 3))

        self.step = 0
        self.fail = np.zeros(4, np.int64)
        self.stats = np.zeros(3)          # overlap max (since reset), wall work, list builds
        self.pair_i = np.zeros(0, np.uint32)
        self.pair_j = np.zeros(0, np.uint32)
        self.pair_h = np.zeros((0, K.H_SIZE))
        self.n_pairs = 0
        self.lift_ref = 0.0
        self.gravity_work_lost = 0.0      # gravity work on particles since removed
        self.n_removed = 0

        self._place_walls()
        self._rebuild()
        ov = K.setup_forces(self.P, self.F, self.pair_i, self.pair_j, self.pair_h, self.n_pairs,
                            self.touch_k, self.touch_inv, self.cand, self.n_cand,
                            self.wall_touch, self.wall_geom, self.wall_h, self.wall_f,
                            self.walls_now, self.law_pp, self.law_pw, self.dt,
                            self.max_overlap_fraction, self.fail)
        self.stats[0] = ov
        self._check_fail()
        self.energy_in0 = self.kinetic_energy() + self.elastic_energy()

    # -- state ---------------------------------------------------------------------------------
    @property
    def n(self):
        return self.P.shape[0]

    @property
    def t(self):
        return self.step * self.dt

    # views of the state columns (read them; write through P)
    x = property(lambda self: self.P[:, K.X])
    z = property(lambda self: self.P[:, K.Z])
    vx = property(lambda self: self.P[:, K.VX])
    vz = property(lambda self: self.P[:, K.VZ])
    w = property(lambda self: self.P[:, K.W])
    radius = property(lambda self: self.P[:, K.R])

    def _place_walls(self):
        return K.place_walls(self.t, self.walls0, self.wall_moves, self.wall_off,
                             self.schedule.gate_open_s, self.schedule.rise_m_s, self.walls_now)

    def _rebuild(self):
        self.pair_i, self.pair_j, self.pair_h, self.n_pairs = K.build_pair_list(
            self.n, self.P, self.skin, self.r_max, self.pair_i, self.pair_j, self.pair_h,
            self.n_pairs, self.pair_i.shape[0])
        self._scratch()
        K.build_wall_candidates(self.n, self.P, self.skin, self.walls_now, self.wall_mask,
                                self.wall_h, self.wall_f)
        self._wall_list()
        self.REF = np.ascontiguousarray(self.P[:, [K.X, K.Z]])
        self.lift_ref = self._place_walls()

    def _scratch(self):
        """Scratch of the touching-pair pass, as long as the pair list."""
        cap = max(len(self.pair_i), 1)
        self.touch_k = np.empty(cap, np.uint32)
        self.touch_inv = np.empty(cap)

    def _wall_list(self):
        self.cand, self.n_cand, self.wall_touch, self.wall_geom = K.wall_candidate_list(
            self.n, self.wall_mask, len(self.walls))

    def kinetic_energy_each(self):
        P = self.P
        with np.errstate(over="ignore", invalid="ignore"):   # a blow-up is reported, not warned
            return 0.5 * self.mass * (P[:, K.VX] ** 2 + P[:, K.VZ] ** 2) + \
                0.5 * P[:, K.W] ** 2 / P[:, K.INV_I]

    def kinetic_energy(self):
        return float(np.sum(self.kinetic_energy_each()))

    def elastic_energy(self):
        return K.elastic_energy(self.n_pairs, self.pair_i, self.pair_j, self.P, self.pp.kn_N_m,
                                self.wall_mask, self.walls_now, self.pw.kn_N_m)

    def gravity_work(self):
        return float(np.sum(self.mass * (self.gx * (self.x - self.x0) +
                                         self.gz * (self.z - self.z0)))) + self.gravity_work_lost

    def wall_normal_force_each(self):
        """Normal force of each particle on the walls (sum over walls) at the last step [N]."""
        return self.wall_f[:, :, 0].sum(axis=1)

    # -- time stepping --------------------------------------------------------------------------
    def advance(self, n_steps):
        """Run n_steps steps in one kernel call; raise SimulationFailure on a blow-up."""
        if n_steps <= 0:
            return
        args = (n_steps, self.step, self.dt, self.gx, self.gz, self.P, self.F, self.REF,
                self.lift_ref, self.skin, self.r_max, self.pair_i, self.pair_j, self.pair_h,
                self.n_pairs, self.touch_k, self.touch_inv, self.wall_mask, self.cand,
                self.n_cand, self.wall_touch, self.wall_geom, self.wall_h,
                self.wall_f, self.walls0, self.wall_moves, self.wall_off,
                self.schedule.gate_open_s, self.schedule.rise_m_s, self.walls_now,
                self.law_pp, self.law_pw, self.max_overlap_fraction, self.dashpot_sweeps,
                self.fail, self.stats)
        from engine import team
        if self._team is None:
            self._team = team.Team(min(self.threads, self.n))
            weakref.finalize(self, self._team.close)
        out = team.advance_team(self.threads, *args, team=self._team)
        (done, self.pair_i, self.pair_j, self.pair_h, self.n_pairs, self.touch_k, self.touch_inv,
         self.cand, self.n_cand, self.wall_touch, self.wall_geom, self.lift_ref) = out
        self.step += done
        self._check_fail()
        self._check_energy()

    def _failure(self, kind, reason, indices, **extra):
        ids = [int(self.pid[i]) for i in indices]
        diag = {"kind": kind, "step": int(self.step), "t_s": self.t, "particle_ids": ids}
        diag.update(extra)
        raise SimulationFailure(reason, diagnostics=diag,
                            run_info={"steps": int(self.step), "simulated_time_s": self.t})

    def _check_fail(self):
        if self.fail[0] == K.FAIL_OVERLAP:
            i, j = int(self.fail[1]), int(self.fail[2])
            if j >= 0:
                other, idx = f"particle {self.pid[j]}", [i, j]
            else:
                other, idx = f"wall {self.walls[-1 - j].name}", [i]
            self._failure("overlap", f"blow-up: overlap of particle {self.pid[i]} with {other} "
                          f"above {self.max_overlap_fraction} of the radius at step "
                          f"{self.step} (t = {self.t:.6g} s)", idx)

    def _check_energy(self):
        ke = self.kinetic_energy_each()
        total = float(ke.sum())
        if not np.isfinite(total) or not (np.all(np.isfinite(self.x)) and
                                          np.all(np.isfinite(self.z))):
            bad = np.flatnonzero(~(np.isfinite(ke) & np.isfinite(self.x) & np.isfinite(self.z)))
            self._failure("nan", f"blow-up: non-finite state at step {self.step} "
                          f"(t = {self.t:.6g} s)", bad[:20])
        energy_in = self.energy_in0 + self.gravity_work() + self.stats[1]
        scale = float(np.sum(self.mass) * math.hypot(self.gx, self.gz) * self.r_max)
        limit = ENERGY_GROWTH_FACTOR * energy_in + 1e-9 * (abs(energy_in) + scale) + 1e-300
        if total > limit:
            top = np.argsort(ke)[::-1][:5]
            self._failure("energy", f"blow-up: kinetic energy {total:.4g} J exceeds the energy "
                          f"put in ({energy_in:.4g} J: initial, gravity, moving walls) at step "
                          f"{self.step} (t = {self.t:.6g} s)", top,
                          kinetic_energy_J=total, energy_in_J=energy_in)

    # -- chunk-boundary maintenance ---------------------------------------------------------------
    def remove_and_sort(self, keep=None):
        """Drop particles where keep is False, re-sort the rest along rows of cells.

        The pair list (with history) and the reference positions are permuted with the
        particles, so the list stays valid and no rebuild is needed."""
        n = self.n
        keep = np.ones(n, bool) if keep is None else np.asarray(keep, bool)
        kept = np.flatnonzero(keep)
        if len(kept) == 0:
            raise SimulationFailure("every particle was removed", diagnostics={
                "kind": "empty", "step": int(self.step), "t_s": self.t, "particle_ids": []})
        gone = np.flatnonzero(~keep)
        if len(gone):
            self.gravity_work_lost += float(np.sum(self.mass[gone] * (
                self.gx * (self.x[gone] - self.x0[gone]) +
                self.gz * (self.z[gone] - self.z0[gone]))))
            self.n_removed += len(gone)
        cell = 2 * self.r_max + self.skin
        cx = np.floor((self.x[kept] - self.x[kept].min()) / cell).astype(np.int64)
        cz = np.floor((self.z[kept] - self.z[kept].min()) / cell).astype(np.int64)
        order = kept[np.lexsort((cx, cz))]
        if len(gone) == 0 and np.array_equal(order, np.arange(n)):
            return
        for name in self.per_particle:
            setattr(self, name, np.ascontiguousarray(getattr(self, name)[order]))
        new_of_old = np.full(n, -1, np.int64)
        new_of_old[order] = np.arange(len(order))
        m = self.n_pairs
        pi, pj = new_of_old[self.pair_i[:m]], new_of_old[self.pair_j[:m]]
        h = self.pair_h[:m].copy()
        ok = (pi >= 0) & (pj >= 0)
        pi, pj, h = pi[ok], pj[ok], h[ok]
        # the history of pair (j, i) is minus that of (i, j): the normal and tangent flip
        swap = pi > pj
        pi[swap], pj[swap] = pj[swap], pi[swap].copy()
        h[swap] *= -1.0
        srt = np.argsort(pi * np.int64(len(order)) + pj, kind="stable")
        self.pair_i = pi[srt].astype(np.uint32)
        self.pair_j = pj[srt].astype(np.uint32)
        self.pair_h = np.ascontiguousarray(h[srt])
        self.n_pairs = len(srt)
        self._scratch()
        self._wall_list()

    # -- reports ----------------------------------------------------------------------------------
    def pair_contacts(self):
        """Touching pairs now: arrays (i, j, contact x, contact z, Fn, |Ft|) (indices, not ids)."""
        return self.pair_contact_forces()[:6]

    def pair_contact_forces(self):
        """pair_contacts() and the force on i as a vector: (i, j, contact x, contact z, Fn,
        |Ft|, Fx on i, Fz on i)."""
        rows = K.pair_contact_table(self.n_pairs, self.pair_i, self.pair_j, self.pair_h,
                                    self.P, self.law_pp, self.dt)
        k = rows[:, 0].astype(np.int64)
        return (self.pair_i[k].astype(np.int64), self.pair_j[k].astype(np.int64),
                rows[:, 1], rows[:, 2], rows[:, 3], rows[:, 4], rows[:, 6], rows[:, 7])
