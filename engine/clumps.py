"""Rigid clumps in our engine: grains made of overlapping member discs (scene particles.shape,
scene/shapes.py).

The member discs are the particles of an ordinary System (engine.system): the same arrays, the
same contact law and force passes (engine.kernels.wall_forces, pair_forces,
pair_rolling_torques), the same neighbour lists, with three differences:

  - no contact between members of one body: its pairs are dropped from the pair list at every
    build (drop_same_body_pairs);
  - after the force pass the member forces and torques are summed onto their body: force
    F = sum F_k, torque T = sum (r_k x F_k)_y + tau_k, r_k = x_k - x_body (body_loads);
  - the bodies, not the members, are kicked and drifted (x, z, theta, vx, vz, omega; the
    union's mass m and inertia I about y through its centre of mass, scene.shapes), with the
    step of engine.team's loop (fix nve/sphere's velocity Verlet: half kick, drift, forces,
    half kick; within a call the closing and the next opening half kicks are one kick of dt),
    and the members placed from their body: x_k = x_body + R(theta) b_k (b_k the member's
    offset in the body frame), v_k = v_body + omega x r_k = v_body + omega (r_z, -r_x),
    omega_k = omega (place_members).

Rotation in the x-z plane about y (right-handed x, y, z): d r / dt = omega x r = omega (r_z, -r_x),
so R(theta) = [[cos, sin], [-sin, cos]] and the torque of a force F at r is r_z F_x - r_x F_z
(the sign of the contact function's torque c F_t, engine/README.md).

A separate step loop (advance_clumps), not a flag of engine.team's: round grains run the team's
kernels untouched (their bits: tests/test_engine_core_reference.py).  One thread
(scene.resolved refuses more for clumps).

The implicit dashpot schemes (numerics.dashpot implicit, implicit_onset; engine/README.md) on
rigid bodies: the force passes hold the springs (the kernels' implicit instances), and after
each kick the symmetric Gauss-Seidel sweep (clump_sweeps) applies each contact's backward-Euler
impulse to the bodies: dv = dp e / m, domega = dp (r x e)_y / I (r from the centre of mass to
the member's centre, through which the normal passes), the contact's relative normal velocity
that of the members as their bodies move, and its effective mass that of two rigid bodies at
their contact points, 1/m_eff = sum 1/m + (r x e)_y^2 / I.  An isolated contact's first visit
is its exact backward Euler, vn' = vn / (1 + cn dt / m_eff); the impulses act along the line of
the member centres, so linear and angular momentum are kept (tests/test_clumps.py).
"""
import math

import numpy as np
from numba import njit

from engine import kernels as K
from engine.kernels import (FAIL_NONE, FX, FZ, IMPLICIT_ONSET, LAW_CLIP, LAW_CN, LAW_IMPLICIT,
                            LAW_KN, R, TY, VX, VZ, VZ_WALL, W, X, Z)
from engine.system import PER_PARTICLE, SimulationFailure, System

# columns of the body state B (n_bodies, 8): centre of mass, orientation, velocity, angular
# velocity about y, 1/m, 1/I
B_X, B_Z, B_TH, B_VX, B_VZ, B_W, B_INV_M, B_INV_I = 0, 1, 2, 3, 4, 5, 6, 7


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def place_members(B, body_of, OFF, P, positions, REF):
    """Members from their bodies: velocities v_body + omega (r_z, -r_x) and omega (positions
    False: r_k as they are), and first the positions x_body + R(theta) b_k (positions True).
    Returns the members' largest squared displacement since the last list build (REF)."""
    d2max = 0.0
    for k in range(P.shape[0]):
        b = body_of[k]
        if positions:
            c = math.cos(B[b, B_TH])
            s = math.sin(B[b, B_TH])
            rx = c * OFF[k, 0] + s * OFF[k, 1]
            rz = c * OFF[k, 1] - s * OFF[k, 0]
            P[k, X] = B[b, B_X] + rx
            P[k, Z] = B[b, B_Z] + rz
            ddx = P[k, X] - REF[k, 0]
            ddz = P[k, Z] - REF[k, 1]
            d2max = max(d2max, ddx * ddx + ddz * ddz)
        else:
            rx = P[k, X] - B[b, B_X]
            rz = P[k, Z] - B[b, B_Z]
        w = B[b, B_W]
        P[k, VX] = B[b, B_VX] + w * rz
        P[k, VZ] = B[b, B_VZ] - w * rx
        P[k, W] = w
    return d2max


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def body_loads(B, body_of, P, F, FB):
    """FB[b] = (force x, force z, torque y about the centre of mass) of body b: its members'
    forces and torques, in member order."""
    for b in range(B.shape[0]):
        FB[b, 0] = 0.0
        FB[b, 1] = 0.0
        FB[b, 2] = 0.0
    for k in range(P.shape[0]):
        b = body_of[k]
        rx = P[k, X] - B[b, B_X]
        rz = P[k, Z] - B[b, B_Z]
        FB[b, 0] += F[k, FX]
        FB[b, 1] += F[k, FZ]
        FB[b, 2] += F[k, TY] + rz * F[k, FX] - rx * F[k, FZ]


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def drop_same_body_pairs(n_pairs, pair_i, pair_j, pair_h, body_of):
    """Compact the pair list (and its history) without the pairs of two members of one body;
    the order of the others is kept.  Returns the pairs left."""
    m = 0
    for k in range(n_pairs):
        if body_of[pair_i[k]] != body_of[pair_j[k]]:
            if m != k:
                pair_i[m] = pair_i[k]
                pair_j[m] = pair_j[k]
                for c in range(pair_h.shape[1]):
                    pair_h[m, c] = pair_h[k, c]
            m += 1
    return m


@njit(cache=True, error_model="numpy", fastmath={"contract"}, inline="always")
def body_impulse_terms(b, rx, rz, ex, ez, B):
    """(1/m, (r x e)_y, (r x e)_y / I) of body b for a normal impulse along e through a point at
    r from its centre of mass: its contribution to 1/m_eff is 1/m + (r x e)_y^2 / I."""
    arm = rz * ex - rx * ez
    return B[b, B_INV_M], arm, arm * B[b, B_INV_I]


@njit(cache=True, error_model="numpy", fastmath={"contract"}, inline="always")
def damping_impulse(vn, delta, old, inv_m_eff, cdt, kn_dt, inv_drift, onset, clip):
    """The contact's new backward-Euler dashpot impulse (engine.kernels.implicit_damping_pairs'
    rule, with 1/m_eff that of two rigid bodies at their contact points)."""
    inv_a1 = 1.0 / (1.0 + cdt * inv_m_eff)
    if onset:
        new = K.onset_damping_impulse(vn - old * inv_m_eff, delta, cdt, inv_drift, inv_a1)
        if clip:
            new = max(new, -kn_dt * max(delta, 0.0))
    else:
        new = old - (cdt * vn + old) * inv_a1
        if clip:
            new = max(new, -kn_dt * delta)
    return new


@njit(cache=True, error_model="numpy", fastmath={"contract"}, inline="always")
def damping_constants(law, dt_s, drift_s):
    """The sweep's constants of a packed law: (cn dt, kn dt, clip, onset scheme, 1/drift)."""
    return (law[LAW_CN] * dt_s, law[LAW_KN] * dt_s, law[LAW_CLIP] != 0.0,
            law[LAW_IMPLICIT] == IMPLICIT_ONSET, 1.0 / drift_s)


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def clump_damping_pairs(n_touch, touch_k, touch_inv, pair_i, pair_j, P, B, body_of, law, dt_s,
                        drift_s, lam, first, backward):
    """engine.kernels.implicit_damping_pairs for member discs of rigid bodies: the impulse dp
    along e (through both member centres) goes to the bodies, dv = dp e / m, domega =
    dp (r x e)_y / I (+ on i's body, - on j's), and the contact's relative normal velocity is
    that of the members as their bodies move, (v + omega (r_z, -r_x)) . e; 1/m_eff sums both
    bodies' 1/m + (r x e)_y^2 / I.  Member velocities are left stale (place_members after)."""
    cdt, kn_dt, clip, onset, inv_drift = damping_constants(law, dt_s, drift_s)
    for qq in range(n_touch):
        q = n_touch - 1 - qq if backward else qq
        k = touch_k[q]
        i = pair_i[k]
        j = pair_j[k]
        bi = body_of[i]
        bj = body_of[j]
        inv = abs(touch_inv[q])             # < 0: the onset scheme's pair about to touch
        dx = P[i, X] - P[j, X]
        dz = P[i, Z] - P[j, Z]
        ex = dx * inv
        ez = dz * inv
        rxi = P[i, X] - B[bi, B_X]
        rzi = P[i, Z] - B[bi, B_Z]
        rxj = P[j, X] - B[bj, B_X]
        rzj = P[j, Z] - B[bj, B_Z]
        wi = B[bi, B_W]
        wj = B[bj, B_W]
        vn = ((B[bi, B_VX] + wi * rzi) - (B[bj, B_VX] + wj * rzj)) * ex + \
            ((B[bi, B_VZ] - wi * rxi) - (B[bj, B_VZ] - wj * rxj)) * ez
        mi, ai, ti = body_impulse_terms(bi, rxi, rzi, ex, ez, B)
        mj, aj, tj = body_impulse_terms(bj, rxj, rzj, ex, ez, B)
        old = 0.0 if first else lam[q]
        delta = P[i, R] + P[j, R] - (dx * dx + dz * dz) * inv
        new = damping_impulse(vn, delta, old, mi + ai * ti + mj + aj * tj, cdt, kn_dt,
                              inv_drift, onset, clip)
        dp = new - old
        lam[q] = new
        B[bi, B_VX] += dp * mi * ex
        B[bi, B_VZ] += dp * mi * ez
        B[bi, B_W] += dp * ti
        B[bj, B_VX] -= dp * mj * ex
        B[bj, B_VZ] -= dp * mj * ez
        B[bj, B_W] -= dp * tj


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def clump_damping_walls(n_touch, wall_touch, wall_geom, cand, P, B, body_of, walls_now, law,
                        dt_s, drift_s, lam, first, backward):
    """engine.kernels.implicit_damping_walls for member discs of rigid bodies (as
    clump_damping_pairs).  Returns the work of the moving walls' damping impulses [J]."""
    work = 0.0
    cdt, kn_dt, clip, onset, inv_drift = damping_constants(law, dt_s, drift_s)
    for qq in range(n_touch):
        q = n_touch - 1 - qq if backward else qq
        c = wall_touch[q]
        i = cand[c, 0]
        k = cand[c, 1]
        b = body_of[i]
        inv = wall_geom[q, 2]
        ex = wall_geom[q, 0] * inv
        ez = wall_geom[q, 1] * inv
        vw = walls_now[k, VZ_WALL]
        rx = P[i, X] - B[b, B_X]
        rz = P[i, Z] - B[b, B_Z]
        w = B[b, B_W]
        vn = (B[b, B_VX] + w * rz) * ex + (B[b, B_VZ] - w * rx - vw) * ez
        m, a, t = body_impulse_terms(b, rx, rz, ex, ez, B)
        old = 0.0 if first else lam[q]
        delta = P[i, R] - (wall_geom[q, 0] * wall_geom[q, 0] +
                           wall_geom[q, 1] * wall_geom[q, 1]) * inv
        new = damping_impulse(vn, delta, old, m + a * t, cdt, kn_dt, inv_drift, onset, clip)
        dp = new - old
        lam[q] = new
        B[b, B_VX] += dp * m * ex
        B[b, B_VZ] += dp * m * ez
        B[b, B_W] += dp * t
        work += dp * ez * vw
    return work


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def clump_sweeps(n_sweeps, n_touch, touch_k, touch_inv, pair_i, pair_j, n_wtouch, wall_touch,
                 wall_geom, cand, P, B, body_of, walls_now, law_pp, law_pw, kick_s, drift_s,
                 lam_p, lam_w):
    """The implicit dashpot over a kick interval: n_sweeps symmetric Gauss-Seidel sweeps
    (walls, pairs, then back in reverse order: engine/README.md), then the members' velocities
    from their bodies.  Returns the work of the moving walls [J]."""
    work = 0.0
    for s in range(n_sweeps):
        work += clump_damping_walls(n_wtouch, wall_touch, wall_geom, cand, P, B, body_of,
                                    walls_now, law_pw, kick_s, drift_s, lam_w, s == 0, False)
        clump_damping_pairs(n_touch, touch_k, touch_inv, pair_i, pair_j, P, B, body_of, law_pp,
                            kick_s, drift_s, lam_p, s == 0, False)
        clump_damping_pairs(n_touch, touch_k, touch_inv, pair_i, pair_j, P, B, body_of, law_pp,
                            kick_s, drift_s, lam_p, False, True)
        work += clump_damping_walls(n_wtouch, wall_touch, wall_geom, cand, P, B, body_of,
                                    walls_now, law_pw, kick_s, drift_s, lam_w, False, True)
    return work


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def advance_clumps(n_steps, step0, dt_s, gx_m_s2, gz_m_s2, B, body_of, OFF, FB, P, F, REF,
                   lift_ref, skin_m, r_max_m, pair_i, pair_j, pair_h, n_pairs, touch_k,
                   touch_inv, wall_mask, cand, n_cand, wall_touch, wall_geom, wall_h, wall_f,
                   walls0, wall_moves, wall_off_s, gate_open_s, rise_m_s, walls_now, law_pp,
                   law_pw, overlap_limit_fraction, dashpot_sweeps, fail, stats):
    """n_steps steps of the bodies from step step0 (module docstring; the arguments those of
    engine.team.advance_team, plus the bodies B, the member -> body map body_of, the members'
    body-frame offsets OFF and the bodies' load scratch FB).  F holds the members' forces of
    the last evaluation on entry and on return.  With the implicit dashpot (the pair law's
    LAW_IMPLICIT) the forces hold no normal dashpot and every kick is followed by
    dashpot_sweeps symmetric sweeps of the contacts of the last force evaluation on the bodies
    (clump_sweeps), as engine.team's loop does for round grains.  Stops after the step in which
    a failure is flagged (fail[0] != 0, fail[3] = that step).  Returns (steps done, pair_i, pair_j, pair_h,
    n_pairs, touch_k, touch_inv, cand, n_cand, wall_touch, wall_geom, lift_ref)."""
    n = P.shape[0]
    n_walls = walls0.shape[0]
    half = 0.5 * dt_s
    half_skin = 0.5 * skin_m
    roll = K.rolling_on(law_pp)
    implicit = law_pp[LAW_IMPLICIT] != 0.0
    reach = K.ONSET_REACH * dt_s if law_pp[LAW_IMPLICIT] == IMPLICIT_ONSET else 0.0
    n_touch = 0
    n_wtouch = 0
    lam_p = np.empty(touch_k.shape[0], np.float64)
    lam_w = np.empty(wall_touch.shape[0], np.float64)
    if implicit:
        # the contacts of the state the call starts from (the last force evaluation)
        n_touch, n_wtouch = K.swept_contacts(n_pairs, pair_i, pair_j, pair_h, P, touch_k,
                                             touch_inv, roll, n_cand, cand, P, wall_h, wall_f,
                                             walls_now, wall_touch, wall_geom, reach)
    done = 0
    kick = half
    for s in range(n_steps + 1):
        closing = s == n_steps
        h = half if closing else kick
        body_loads(B, body_of, P, F, FB)
        for b in range(B.shape[0]):
            B[b, B_VX] += h * (FB[b, 0] * B[b, B_INV_M] + gx_m_s2)
            B[b, B_VZ] += h * (FB[b, 1] * B[b, B_INV_M] + gz_m_s2)
            B[b, B_W] += h * FB[b, 2] * B[b, B_INV_I]
        if implicit:
            if lam_p.shape[0] < touch_k.shape[0]:
                lam_p = np.empty(touch_k.shape[0], np.float64)
            if lam_w.shape[0] < wall_touch.shape[0]:
                lam_w = np.empty(wall_touch.shape[0], np.float64)
            stats[1] += clump_sweeps(dashpot_sweeps, n_touch, touch_k, touch_inv, pair_i,
                                     pair_j, n_wtouch, wall_touch, wall_geom, cand, P, B,
                                     body_of, walls_now, law_pp, law_pw, h, dt_s, lam_p, lam_w)
        if closing:
            place_members(B, body_of, OFF, P, False, REF)
            break
        for b in range(B.shape[0]):
            B[b, B_X] += dt_s * B[b, B_VX]
            B[b, B_Z] += dt_s * B[b, B_VZ]
            B[b, B_TH] += dt_s * B[b, B_W]
        d2max = place_members(B, body_of, OFF, P, True, REF)
        step = step0 + s + 1
        lift = K.place_walls(step * dt_s, walls0, wall_moves, wall_off_s, gate_open_s,
                             rise_m_s, walls_now)
        if math.sqrt(d2max) + (lift - lift_ref) > half_skin:
            pair_i, pair_j, pair_h, n_pairs = K.build_pair_list(
                n, P, skin_m, r_max_m, pair_i, pair_j, pair_h, n_pairs, pair_i.shape[0])
            n_pairs = drop_same_body_pairs(n_pairs, pair_i, pair_j, pair_h, body_of)
            if touch_k.shape[0] < pair_i.shape[0]:
                touch_k = np.empty(pair_i.shape[0], np.uint32)
                touch_inv = np.empty(pair_i.shape[0], np.float64)
            K.build_wall_candidates(n, P, skin_m, walls_now, wall_mask, wall_h, wall_f)
            cand, n_cand, wall_touch, wall_geom = K.wall_candidate_list(n, wall_mask, n_walls)
            for k in range(n):
                REF[k, 0] = P[k, X]
                REF[k, 1] = P[k, Z]
            lift_ref = lift
            stats[2] += 1.0
        for k in range(n):
            F[k, FX] = 0.0
            F[k, FZ] = 0.0
            F[k, TY] = 0.0
        if implicit:
            ov_w, power, _, n_wtouch = K.wall_forces_implicit_dashpot(
                n_cand, cand, P, F, wall_h, wall_f, walls_now, law_pw, dt_s, True,
                overlap_limit_fraction, fail, wall_touch, wall_geom, reach)
            ov_p, n_touch = K.pair_forces_implicit_dashpot(
                n_pairs, pair_i, pair_j, pair_h, P, F, law_pp, dt_s, True,
                overlap_limit_fraction, fail, touch_k, touch_inv, reach)
        else:
            ov_w, power, _, _ = K.wall_forces(n_cand, cand, P, F, wall_h, wall_f, walls_now,
                                              law_pw, dt_s, True, overlap_limit_fraction, fail,
                                              wall_touch, wall_geom)
            ov_p, _ = K.pair_forces(n_pairs, pair_i, pair_j, pair_h, P, F, law_pp, dt_s, True,
                                    overlap_limit_fraction, fail, touch_k, touch_inv)
        if roll:
            K.pair_rolling_torques(n_pairs, pair_i, pair_j, pair_h, P, F, law_pp, dt_s, True)
        stats[0] = max(stats[0], max(ov_w, ov_p))
        stats[1] += power * dt_s
        done += 1
        if fail[0] != FAIL_NONE:
            fail[3] = step
            break
        kick = dt_s
    return (done, pair_i, pair_j, pair_h, n_pairs, touch_k, touch_inv, cand, n_cand,
            wall_touch, wall_geom, lift_ref)


def member_layout(x_m, z_m, theta_rad, d_m, layout):
    """Member rows of grains (centres of mass x, z, orientations theta, sizes d) of one shape
    (layout (n_members, 3): x/d, z/d, dm/d about the centre of mass): (body of each member,
    body-frame offsets (n, 2) [m], member positions x, z [m], radii [m]), grain-major."""
    x_m, z_m, theta_rad, d_m = (np.asarray(a, float) for a in (x_m, z_m, theta_rad, d_m))
    nb, nm = len(x_m), len(layout)
    body_of = np.repeat(np.arange(nb), nm)
    off = np.asarray(layout, float)[np.tile(np.arange(nm), nb)][:, :2] * d_m[body_of, None]
    radius = np.asarray(layout, float)[np.tile(np.arange(nm), nb), 2] * 0.5 * d_m[body_of]
    c, s = np.cos(theta_rad[body_of]), np.sin(theta_rad[body_of])
    x = x_m[body_of] + c * off[:, 0] + s * off[:, 1]
    z = z_m[body_of] + c * off[:, 1] - s * off[:, 0]
    return body_of, off, x, z, radius


class ClumpSystem(System):
    """Rigid grains of member discs between segment walls (module docstring).

    Grains: centres of mass x_m, z_m, orientations theta_rad, velocities vx_m_s, vz_m_s,
    omega_y_rad_s, sizes d_m, masses mass_kg and inertias inertia_kg_m2 about y, ids; layout
    (n_members, 3): the shape's members x/d, z/d, dm/d about the centre of mass
    (scene.shapes.ClumpShape.members), the same for every grain.  The other arguments are
    System's.  The member arrays are System's (x, z, radius, F, wall_f, pair lists: one row per
    member disc); pid holds each member's grain id; the grains' state is B (B_* columns) with
    grain_id and reach_m (circumscribed radius) per body; grains() gives grain-level views.
    """
    per_particle = PER_PARTICLE + ("body_of", "OFF", "member_no")

    def __init__(self, x_m, z_m, theta_rad, vx_m_s, vz_m_s, omega_y_rad_s, d_m, mass_kg,
                 inertia_kg_m2, ids, layout, walls, schedule, pp, pw, clip_attractive_normal,
                 gravity_m_s2, dt_s, reach_d=None, **kwargs):
        if kwargs.get("threads", 1) != 1:
            raise ValueError("clumps run on one thread")
        nb = len(np.atleast_1d(x_m))
        layout = np.asarray(layout, float)
        body_of, off, x, z, radius = member_layout(x_m, z_m, theta_rad, d_m, layout)
        self.body_of = body_of
        self.OFF = np.ascontiguousarray(off)
        self.member_no = np.tile(np.arange(len(layout)), nb)
        B = np.zeros((nb, 8))
        B[:, B_X], B[:, B_Z], B[:, B_TH] = x_m, z_m, theta_rad
        B[:, B_VX], B[:, B_VZ], B[:, B_W] = vx_m_s, vz_m_s, omega_y_rad_s
        B[:, B_INV_M] = 1.0 / np.asarray(mass_kg, float)
        B[:, B_INV_I] = 1.0 / np.asarray(inertia_kg_m2, float)
        self.B = B
        self.FB = np.zeros((nb, 3))
        self.grain_id = np.asarray(ids, np.int64).copy()
        self.grain_mass = np.asarray(mass_kg, float).copy()
        self.B0 = B[:, [B_X, B_Z]].copy()
        if reach_d is None:
            reach_d = float(np.max(np.hypot(layout[:, 0], layout[:, 1]) + 0.5 * layout[:, 2]))
        self.reach_m = reach_d * np.asarray(d_m, float)
        self.n_grains_removed = 0
        rx, rz = x - B[body_of, B_X], z - B[body_of, B_Z]
        w = B[body_of, B_W]
        # the members' mass and inertia columns are their body's (no kernel of the explicit
        # dashpot reads them; the bodies carry the dynamics)
        super().__init__(x, z, B[body_of, B_VX] + w * rz, B[body_of, B_VZ] - w * rx, w,
                         radius, self.grain_mass[body_of], self.grain_id[body_of], 0.4, walls,
                         schedule, pp, pw, clip_attractive_normal, gravity_m_s2, dt_s,
                         **kwargs)
        self.P[:, K.INV_I] = B[body_of, B_INV_I]

    # -- members of one body never touch ---------------------------------------------------------
    def _rebuild(self):
        super()._rebuild()
        self.n_pairs = int(drop_same_body_pairs(self.n_pairs, self.pair_i, self.pair_j,
                                                self.pair_h, self.body_of))

    # -- energies of the bodies ----------------------------------------------------------------------
    def grain_kinetic_energy_each(self):
        B = self.B
        with np.errstate(over="ignore", invalid="ignore"):
            return 0.5 * (B[:, B_VX] ** 2 + B[:, B_VZ] ** 2) / B[:, B_INV_M] + \
                0.5 * B[:, B_W] ** 2 / B[:, B_INV_I]

    def kinetic_energy(self):
        return float(np.sum(self.grain_kinetic_energy_each()))

    def gravity_work(self):
        B = self.B
        return float(np.sum(self.grain_mass * (self.gx * (B[:, B_X] - self.B0[:, 0]) +
                                               self.gz * (B[:, B_Z] - self.B0[:, 1])))) + \
            self.gravity_work_lost

    def angular_momentum(self):
        """Total angular momentum about the origin, y component [kg m^2/s]."""
        B = self.B
        m = self.grain_mass
        return float(np.sum(m * (B[:, B_Z] * B[:, B_VX] - B[:, B_X] * B[:, B_VZ]) +
                            B[:, B_W] / B[:, B_INV_I]))

    def _check_energy(self):
        ke = self.grain_kinetic_energy_each()
        total = float(ke.sum())
        B = self.B
        if not np.isfinite(total) or not np.all(np.isfinite(B[:, :3])):
            bad = np.flatnonzero(~(np.isfinite(ke) & np.all(np.isfinite(B[:, :3]), axis=1)))
            raise SimulationFailure(
                f"blow-up: non-finite state at step {self.step} (t = {self.t:.6g} s)",
                diagnostics={"kind": "nan", "step": int(self.step), "t_s": self.t,
                             "particle_ids": [int(i) for i in self.grain_id[bad[:20]]]},
                run_info={"steps": int(self.step), "simulated_time_s": self.t})
        energy_in = self.energy_in0 + self.gravity_work() + self.stats[1]
        scale = float(np.sum(self.grain_mass) * math.hypot(self.gx, self.gz) * self.r_max)
        limit = 2.0 * energy_in + 1e-9 * (abs(energy_in) + scale) + 1e-300
        if total > limit:
            top = np.argsort(ke)[::-1][:5]
            raise SimulationFailure(
                f"blow-up: kinetic energy {total:.4g} J exceeds the energy put in "
                f"({energy_in:.4g} J: initial, gravity, moving walls) at step {self.step} "
                f"(t = {self.t:.6g} s)",
                diagnostics={"kind": "energy", "step": int(self.step), "t_s": self.t,
                             "particle_ids": [int(i) for i in self.grain_id[top]],
                             "kinetic_energy_J": total, "energy_in_J": energy_in},
                run_info={"steps": int(self.step), "simulated_time_s": self.t})

    # -- time stepping --------------------------------------------------------------------------------
    def advance(self, n_steps):
        """n_steps steps of the bodies in one kernel call; SimulationFailure on a blow-up."""
        if n_steps <= 0:
            return
        out = advance_clumps(
            n_steps, self.step, self.dt, self.gx, self.gz, self.B, self.body_of, self.OFF,
            self.FB, self.P, self.F, self.REF, self.lift_ref, self.skin, self.r_max,
            self.pair_i, self.pair_j, self.pair_h, self.n_pairs, self.touch_k, self.touch_inv,
            self.wall_mask, self.cand, self.n_cand, self.wall_touch, self.wall_geom,
            self.wall_h, self.wall_f, self.walls0, self.wall_moves, self.wall_off,
            self.schedule.gate_open_s, self.schedule.rise_m_s, self.walls_now, self.law_pp,
            self.law_pw, self.max_overlap_fraction, self.dashpot_sweeps, self.fail, self.stats)
        (done, self.pair_i, self.pair_j, self.pair_h, self.n_pairs, self.touch_k,
         self.touch_inv, self.cand, self.n_cand, self.wall_touch, self.wall_geom,
         self.lift_ref) = out
        self.step += done
        self._check_fail()
        self._check_energy()

    def remove_and_sort(self, keep=None):
        """System.remove_and_sort for whole grains: keep is per member; a grain goes when any
        of its members goes (and is counted once, in n_removed)."""
        nb = self.B.shape[0]
        keep = np.ones(self.n, bool) if keep is None else np.asarray(keep, bool)
        keep_b = np.ones(nb, bool)
        np.logical_and.at(keep_b, self.body_of, keep)
        gone = ~keep_b
        lost = float(np.sum(self.grain_mass[gone] * (
            self.gx * (self.B[gone, B_X] - self.B0[gone, 0]) +
            self.gz * (self.B[gone, B_Z] - self.B0[gone, 1]))))
        work_before = self.gravity_work_lost
        super().remove_and_sort(keep_b[self.body_of])
        self.gravity_work_lost = work_before + lost
        self.n_grains_removed += int(np.count_nonzero(gone))
        self.n_removed = self.n_grains_removed
        if gone.any():
            new_of_old = np.cumsum(keep_b) - 1
            for name in ("B", "B0", "FB", "grain_id", "grain_mass", "reach_m"):
                setattr(self, name, np.ascontiguousarray(getattr(self, name)[keep_b]))
            self.body_of = new_of_old[self.body_of]

    def grains(self):
        """The grain-level view (Grains) of the current state."""
        return Grains(self)


class Grains:
    """Grain-level arrays of a ClumpSystem, named as System's particle arrays (so the
    adapter's tables read them as they read round grains): pid, x, z (centre of mass), theta,
    vx, vz, w, radius (circumscribed), mass, n; kinetic_energy_each, pair_contacts (grain
    indices, one row per member contact), wall_normal_force_each and touches_wall_each (a
    member on a wall)."""

    def __init__(self, s):
        B = s.B
        self._s = s
        self.pid = s.grain_id
        self.x, self.z, self.theta = B[:, B_X], B[:, B_Z], B[:, B_TH]
        self.vx, self.vz, self.w = B[:, B_VX], B[:, B_VZ], B[:, B_W]
        self.radius = s.reach_m
        self.mass = s.grain_mass
        self.n = B.shape[0]
        self.n_removed = s.n_removed

    def kinetic_energy_each(self):
        return self._s.grain_kinetic_energy_each()

    def pair_contacts(self):
        i, j, *rest = self._s.pair_contacts()
        return (self._s.body_of[i], self._s.body_of[j], *rest)

    def wall_normal_force_each(self):
        s = self._s
        return np.bincount(s.body_of, weights=s.wall_normal_force_each(), minlength=self.n)

    def touches_wall_each(self):
        s = self._s
        member = (s.z < s.radius) | (s.wall_normal_force_each() != 0)
        return np.bincount(s.body_of, weights=member.astype(float), minlength=self.n) > 0
