"""Threaded stepping of the 2D engine (numerics.threads > 1): the serial kernels of
engine.kernels run on static, contiguous chunks of the lists, one chunk per thread.

Scheme (engine/README.md, "Threads"):
  - the pair list, the wall candidate list and the particles are cut into n_chunks contiguous
    chunks, chunk c = [c n / n_chunks, (c + 1) n / n_chunks); numba's prange runs one chunk per
    iteration, so what a chunk computes depends on c only, never on which thread runs it or when;
  - the force pass of chunk c is the serial kernels themselves (wall_forces, pair_forces,
    pair_rolling_torques or their implicit-dashpot twins) called on the chunk's slices of the
    lists, adding into a force buffer of its own (n, 4; chunk 0 into F itself, chunk c > 0
    into Fbuf[c - 1]): a pair's history row, a wall contact's history and force rows belong
    to one chunk, so no two threads write one place;
  - then the reduction F[i] = ((F[i] + Fbuf[0, i]) + Fbuf[1, i]) + ..., in that fixed chunk
    order for every particle (and the buffers cleared), in parallel over particle chunks, done
    by the next kick (one parallel region, one barrier, less per step);
  - the largest overlap and displacement are maxima (exact in any order); the moving walls'
    power is summed over chunks in chunk order; an overlap failure is picked as the serial pass
    picks it (walls: the last failing contact; pairs, which come after: the deepest);
  - the kick and the drift are per particle, in parallel over particle chunks;
  - serial: the implicit dashpot's symmetric Gauss-Seidel sweep (sequential by construction),
    the list builds (every few hundred steps), placing the walls, the setup force pass.

So a run with a fixed thread count is bit-identical from rerun to rerun (whatever numba's
threading layer and however many cores run the chunks), and differs from the serial kernels (threads = 1) only by
the order of the force sums: round-off.  Every kernel takes all its parameters as arguments;
the caller (engine.system.System.advance) sets numba's thread count around the call.
"""
import math

import numpy as np
from numba import njit, prange

from engine import kernels as K
from engine.kernels import (FAIL_NONE, FX, FZ, INV_I, INV_M, LAW_IMPLICIT, R, TY, VX, VZ, W, X,
                            Z)

# rows of the per-chunk failure records fails[c]: the wall pass's and the pair pass's
FAIL_WALLS, FAIL_PAIRS = 0, 1


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def chunk_bounds(n, n_chunks, c):
    """[start, stop) of chunk c of n items cut into n_chunks contiguous static chunks."""
    return (c * n) // n_chunks, ((c + 1) * n) // n_chunks


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def pick_failure(n_chunks, fails, P, overlap_limit_fraction, fail):
    """The failure the serial passes would report, from the chunks' records: the wall pass
    writes every failing contact (the last one stays), the pair pass after it keeps its
    deepest contact (pair_forces' rule across chunks: first of equals, NaN counted deepest)."""
    for c in range(n_chunks):
        if fails[c, FAIL_WALLS, 0] != FAIL_NONE:
            for k in range(3):
                fail[k] = fails[c, FAIL_WALLS, k]
            fails[c, FAIL_WALLS, 0] = FAIL_NONE
    worst = 0.0
    for c in range(n_chunks):
        if fails[c, FAIL_PAIRS, 0] != FAIL_NONE:
            i = fails[c, FAIL_PAIRS, 1]
            j = fails[c, FAIL_PAIRS, 2]
            dx = P[i, X] - P[j, X]
            dz = P[i, Z] - P[j, Z]
            delta = P[i, R] + P[j, R] - math.sqrt(dx * dx + dz * dz)
            excess = delta - overlap_limit_fraction * min(P[i, R], P[j, R])
            if not excess <= worst:
                worst = excess if excess > worst else math.inf
                for k in range(3):
                    fail[k] = fails[c, FAIL_PAIRS, k]
            fails[c, FAIL_PAIRS, 0] = FAIL_NONE


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def compact_pairs(n_chunks, n_pairs, counts, touch_k, touch_inv):
    """Move the chunks' touching-pair lists (chunk c's in touch_k[c0:c0 + counts[c]], list
    indices local to the chunk, 1/distance in touch_inv) into one list touch_k[:m] of global
    indices, in chunk order: the list the serial pass makes (the implicit dashpot's sweeps
    read it).  Returns m.  Forward copies: the destination never passes the source."""
    m = 0
    for c in range(n_chunks):
        c0, _ = chunk_bounds(n_pairs, n_chunks, c)
        for q in range(counts[c]):
            touch_k[m] = touch_k[c0 + q] + c0
            touch_inv[m] = touch_inv[c0 + q]
            m += 1
    return m


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def compact_walls(n_chunks, n_cand, counts, wall_touch, wall_geom):
    """compact_pairs for the touching wall contacts (wall_touch: candidate rows, wall_geom:
    (dx, dz, 1/distance) rows)."""
    m = 0
    for c in range(n_chunks):
        c0, _ = chunk_bounds(n_cand, n_chunks, c)
        for q in range(counts[c]):
            wall_touch[m] = wall_touch[c0 + q] + c0
            for col in range(3):
                wall_geom[m, col] = wall_geom[c0 + q, col]
            m += 1
    return m


@njit(cache=True, error_model="numpy", fastmath={"contract"}, parallel=True)
def chunk_forces(n_chunks, P, F, Fbuf, pair_i, pair_j, pair_h, n_pairs, touch_k, touch_inv,
                 cand, n_cand, wall_touch, wall_geom, wall_h, wall_f, walls_now, law_pp,
                 law_pw, dt_s, update_history, overlap_limit_fraction, fails, ov, power,
                 n_touch, n_wtouch):
    """The force pass of every chunk, in parallel: chunk c runs the serial kernels on its
    slices of the wall candidates and of the pair list, adding into F (chunk 0, F cleared
    before) or Fbuf[c - 1] (cleared before) (and its failure record,
    largest overlap, wall power and touching counts into row c of fails, ov, power, n_touch,
    n_wtouch)."""
    implicit = law_pp[LAW_IMPLICIT] != 0.0
    roll = K.rolling_on(law_pp)
    for c in prange(n_chunks):
        w0, w1 = chunk_bounds(n_cand, n_chunks, c)
        p0, p1 = chunk_bounds(n_pairs, n_chunks, c)
        Fc = F if c == 0 else Fbuf[c - 1]
        if implicit:
            ov_w, pw, nw = K.wall_forces_implicit_dashpot(
                w1 - w0, cand[w0:w1], P, Fc, wall_h, wall_f, walls_now, law_pw, dt_s,
                update_history, overlap_limit_fraction, fails[c, FAIL_WALLS],
                wall_touch[w0:w1], wall_geom[w0:w1])
            ov_p, npp = K.pair_forces_implicit_dashpot(
                p1 - p0, pair_i[p0:p1], pair_j[p0:p1], pair_h[p0:p1], P, Fc, law_pp, dt_s,
                update_history, overlap_limit_fraction, fails[c, FAIL_PAIRS], touch_k[p0:p1],
                touch_inv[p0:p1])
        else:
            ov_w, pw, nw = K.wall_forces(
                w1 - w0, cand[w0:w1], P, Fc, wall_h, wall_f, walls_now, law_pw, dt_s,
                update_history, overlap_limit_fraction, fails[c, FAIL_WALLS],
                wall_touch[w0:w1], wall_geom[w0:w1])
            ov_p, npp = K.pair_forces(
                p1 - p0, pair_i[p0:p1], pair_j[p0:p1], pair_h[p0:p1], P, Fc, law_pp, dt_s,
                update_history, overlap_limit_fraction, fails[c, FAIL_PAIRS], touch_k[p0:p1],
                touch_inv[p0:p1])
        if roll:
            K.pair_rolling_torques(p1 - p0, pair_i[p0:p1], pair_j[p0:p1], pair_h[p0:p1], P, Fc,
                                   law_pp, dt_s, update_history)
        ov[c] = max(ov_w, ov_p)
        power[c] = pw
        n_touch[c] = npp
        n_wtouch[c] = nw


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def threaded_forces(n_chunks, P, F, Fbuf, pair_i, pair_j, pair_h, n_pairs, touch_k, touch_inv,
                    cand, n_cand, wall_touch, wall_geom, wall_h, wall_f, walls_now, law_pp,
                    law_pw, dt_s, update_history, overlap_limit_fraction, fail, fails, compact):
    """The forces and torques of the walls and pairs into F (chunk 0's) and the other chunks'
    buffers Fbuf (all cleared before; kick_drift's reduce sums them), histories updated when update_history, as
    wall_forces then pair_forces (and the rolling pass) do serially.  compact: also leave the touching lists as the serial passes do
    (touch_k[:n_touch], touch_inv[:n_touch], wall_touch[:n_wtouch], wall_geom: the
    implicit dashpot's sweeps read them).  Returns (largest overlap, power of the moving walls
    [W], n_wtouch, n_touch); sets fail as the serial passes would."""
    ov = np.zeros(n_chunks)
    power = np.zeros(n_chunks)
    n_touch = np.zeros(n_chunks, np.int64)
    n_wtouch = np.zeros(n_chunks, np.int64)
    chunk_forces(n_chunks, P, F, Fbuf, pair_i, pair_j, pair_h, n_pairs, touch_k, touch_inv, cand,
                 n_cand, wall_touch, wall_geom, wall_h, wall_f, walls_now, law_pp, law_pw, dt_s,
                 update_history, overlap_limit_fraction, fails, ov, power, n_touch, n_wtouch)
    pick_failure(n_chunks, fails, P, overlap_limit_fraction, fail)
    total_power = 0.0
    for c in range(n_chunks):
        total_power += power[c]
    nt = 0
    nw = 0
    if compact:
        nt = compact_pairs(n_chunks, n_pairs, n_touch, touch_k, touch_inv)
        nw = compact_walls(n_chunks, n_cand, n_wtouch, wall_touch, wall_geom)
    else:
        for c in range(n_chunks):
            nt += n_touch[c]
            nw += n_wtouch[c]
    return ov.max(), total_power, nw, nt


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def kick_chunk(i0, i1, kick_s, dt_s, gx_m_s2, gz_m_s2, P, F, Fbuf, REF, reduce, clear,
               drift_too):
    """kick_drift on the particles i0 <= i < i1 (a function of its own, not the prange body:
    numba compiles it as the serial loops are compiled).  Returns their largest squared
    displacement since the last list build (0 without drift)."""
    n_rest = Fbuf.shape[0]
    d2max = 0.0
    for i in range(i0, i1):
        fx = F[i, FX]
        fz = F[i, FZ]
        ty = F[i, TY]
        if reduce:
            # chunk order: F holds chunk 0's sums, Fbuf[c - 1] chunk c's
            for u in range(n_rest):
                fx += Fbuf[u, i, FX]
                fz += Fbuf[u, i, FZ]
                ty += Fbuf[u, i, TY]
                Fbuf[u, i, FX] = 0.0
                Fbuf[u, i, FZ] = 0.0
                Fbuf[u, i, TY] = 0.0
        if clear:
            F[i, FX] = 0.0
            F[i, FZ] = 0.0
            F[i, TY] = 0.0
        else:
            F[i, FX] = fx
            F[i, FZ] = fz
            F[i, TY] = ty
        vx = P[i, VX] + kick_s * (fx * P[i, INV_M] + gx_m_s2)
        vz = P[i, VZ] + kick_s * (fz * P[i, INV_M] + gz_m_s2)
        P[i, W] += kick_s * ty * P[i, INV_I]
        P[i, VX] = vx
        P[i, VZ] = vz
        if drift_too:
            x = P[i, X] + dt_s * vx
            z = P[i, Z] + dt_s * vz
            P[i, X] = x
            P[i, Z] = z
            ddx = x - REF[i, 0]
            ddz = z - REF[i, 1]
            d2max = max(d2max, ddx * ddx + ddz * ddz)
    return d2max


@njit(cache=True, error_model="numpy", fastmath={"contract"}, parallel=True)
def kick_drift(n_chunks, kick_s, dt_s, gx_m_s2, gz_m_s2, P, F, Fbuf, REF, reduce, clear,
               drift_too, d2):
    """The kick (v += kick a, w += kick tau / I) of every particle, then, when drift_too, the
    drift x += dt v, in parallel over particle chunks; d2[c]: chunk c's largest squared
    displacement since the last list build.  The force of particle i is F[i] (chunk 0's sums
    of the last force pass) plus, when reduce, Fbuf[0, i], Fbuf[1, i], ... (chunks 1, 2, ...)
    in that order, the buffers cleared: the reduction of the force pass, done here to spare
    the step a parallel region (a barrier) of its own.  clear: F zeroed for the next force
    pass (as the serial drift does), else F keeps the reduced force (the call's last kick:
    what the caller reads).  Per particle the arithmetic of engine.kernels.advance's loop."""
    n = P.shape[0]
    for c in prange(n_chunks):
        i0, i1 = chunk_bounds(n, n_chunks, c)
        d2[c] = kick_chunk(i0, i1, kick_s, dt_s, gx_m_s2, gz_m_s2, P, F, Fbuf, REF, reduce,
                           clear, drift_too)


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def drift_chunk(i0, i1, dt_s, P, REF):
    """x += dt v of the particles i0 <= i < i1; their largest squared displacement since the
    last list build."""
    d2max = 0.0
    for i in range(i0, i1):
        x = P[i, X] + dt_s * P[i, VX]
        z = P[i, Z] + dt_s * P[i, VZ]
        P[i, X] = x
        P[i, Z] = z
        ddx = x - REF[i, 0]
        ddz = z - REF[i, 1]
        d2max = max(d2max, ddx * ddx + ddz * ddz)
    return d2max


@njit(cache=True, error_model="numpy", fastmath={"contract"}, parallel=True)
def drift_only(n_chunks, dt_s, P, REF, d2):
    """x += dt v of every particle in parallel over particle chunks (the implicit dashpot's
    drift, after its sweep); d2 as kick_drift."""
    n = P.shape[0]
    for c in prange(n_chunks):
        i0, i1 = chunk_bounds(n, n_chunks, c)
        d2[c] = drift_chunk(i0, i1, dt_s, P, REF)


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def advance_threaded(n_chunks, n_steps, step0, dt_s, gx_m_s2, gz_m_s2, P, F, REF, lift_ref,
                     skin_m, r_max_m, pair_i, pair_j, pair_h, n_pairs, touch_k, touch_inv,
                     wall_mask, cand, n_cand, wall_touch, wall_geom, wall_h, wall_f, walls0,
                     wall_moves, wall_off_s, gate_open_s, rise_m_s, walls_now, law_pp, law_pw,
                     overlap_limit_fraction, dashpot_sweeps, fail, stats):
    """engine.kernels.advance with the per-step passes on n_chunks threads (module docstring):
    the same steps, arguments and return value; a mirror of that kernel's step loop, whose
    force passes are threaded_forces and whose kicks and drifts are kick_drift / drift_only.
    The implicit dashpot's sweeps and the list builds stay serial."""
    n = P.shape[0]
    n_walls = walls0.shape[0]
    half = 0.5 * dt_s
    half_skin = 0.5 * skin_m
    implicit = law_pp[LAW_IMPLICIT] != 0.0
    roll_pp = K.rolling_on(law_pp)
    Fbuf = np.zeros((n_chunks - 1, n, 4))       # chunks 1, 2, ...; chunk 0 adds into F
    fails = np.zeros((n_chunks, 2, 4), np.int64)
    d2 = np.zeros(n_chunks)
    done = 0
    kick = half
    n_touch = 0
    n_wtouch = 0
    lam_p = np.empty(touch_k.shape[0] if implicit else 0, np.float64)
    lam_w = np.empty(wall_touch.shape[0] if implicit else 0, np.float64)
    if implicit:
        # the touching contacts of the state the call starts from (the last force evaluation)
        n_touch = K.touching_pairs(n_pairs, pair_i, pair_j, pair_h, P, touch_k, touch_inv,
                                   roll_pp)
        n_wtouch = K.touching_walls(n_cand, cand, P, wall_h, wall_f, walls_now, wall_touch,
                                    wall_geom)
    for s in range(n_steps):
        if implicit:
            kick_drift(n_chunks, kick, dt_s, gx_m_s2, gz_m_s2, P, F, Fbuf, REF, s > 0, True,
                       False, d2)
            if lam_p.shape[0] < touch_k.shape[0]:
                lam_p = np.empty(touch_k.shape[0], np.float64)
            if lam_w.shape[0] < wall_touch.shape[0]:
                lam_w = np.empty(wall_touch.shape[0], np.float64)
            # the damping of the velocity's own (half or whole) kick interval: serial
            stats[1] += K.implicit_damping_sweeps(dashpot_sweeps, n_wtouch, wall_touch,
                                                  wall_geom, cand, walls_now, n_touch, touch_k,
                                                  touch_inv, pair_i, pair_j, P, law_pp,
                                                  law_pw, kick, lam_w, lam_p)
            drift_only(n_chunks, dt_s, P, REF, d2)
        else:
            kick_drift(n_chunks, kick, dt_s, gx_m_s2, gz_m_s2, P, F, Fbuf, REF, s > 0, True,
                       True, d2)
        d2max = d2.max()
        kick = dt_s
        step = step0 + s + 1
        t = step * dt_s
        lift = K.place_walls(t, walls0, wall_moves, wall_off_s, gate_open_s, rise_m_s,
                             walls_now)
        if math.sqrt(d2max) + (lift - lift_ref) > half_skin:
            pair_i, pair_j, pair_h, n_pairs = K.build_pair_list(
                n, P, skin_m, r_max_m, pair_i, pair_j, pair_h, n_pairs, pair_i.shape[0])
            if touch_k.shape[0] < pair_i.shape[0]:
                touch_k = np.empty(pair_i.shape[0], np.uint32)
                touch_inv = np.empty(pair_i.shape[0], np.float64)
            K.build_wall_candidates(n, P, skin_m, walls_now, wall_mask, wall_h, wall_f)
            cand, n_cand, wall_touch, wall_geom = K.wall_candidate_list(n, wall_mask, n_walls)
            for i in range(n):
                REF[i, 0] = P[i, X]
                REF[i, 1] = P[i, Z]
            lift_ref = lift
            stats[2] += 1.0
        ov, power, n_wtouch, n_touch = threaded_forces(
            n_chunks, P, F, Fbuf, pair_i, pair_j, pair_h, n_pairs, touch_k, touch_inv, cand,
            n_cand, wall_touch, wall_geom, wall_h, wall_f, walls_now, law_pp, law_pw, dt_s, True,
            overlap_limit_fraction, fail, fails, implicit)
        stats[0] = max(stats[0], ov)
        stats[1] += power * dt_s
        done += 1
        if fail[0] != FAIL_NONE:
            fail[3] = step
            break
    if done > 0:
        # closing half kick: full-step velocities
        kick_drift(n_chunks, half, dt_s, gx_m_s2, gz_m_s2, P, F, Fbuf, REF, True, False,
                   False, d2)
        if implicit:
            # and the damping of that half step: the reported velocities are damped ones
            if lam_p.shape[0] < touch_k.shape[0]:
                lam_p = np.empty(touch_k.shape[0], np.float64)
            if lam_w.shape[0] < wall_touch.shape[0]:
                lam_w = np.empty(wall_touch.shape[0], np.float64)
            stats[1] += K.implicit_damping_sweeps(dashpot_sweeps, n_wtouch, wall_touch,
                                                  wall_geom, cand, walls_now, n_touch, touch_k,
                                                  touch_inv, pair_i, pair_j, P, law_pp,
                                                  law_pw, half, lam_w, lam_p)
    return (done, pair_i, pair_j, pair_h, n_pairs, touch_k, touch_inv, cand, n_cand, wall_touch,
            wall_geom, lift_ref)
