"""Numba kernels of the 2D engine: the contact law, the force passes, walls, neighbour lists and
the implicit dashpot's sweeps (the step loop that calls them: engine.team.advance_team).

Every kernel takes all its parameters as arguments (no module state besides the column
numbers below) and is compiled with cache=True and error_model="numpy" (a division by zero
gives inf instead of a Python exception: no check per division, so loops vectorize; a blow-up
then shows as a non-finite state, which the driver reports).  Conventions are LIGGGHTS' (`pair_style gran
model hooke/stiffness tangential history`, absolute damping, fix nve/sphere);
engine/README.md lists what was matched and where.

Geometry of a contact (pair i-j or particle i on a wall, the wall playing j):
  en = (x_i - x_j) / |x_i - x_j|          unit normal, from j to i
  t  = (-en_z, en_x)                       unit tangent in the x-z plane
  delta = r_i + r_j - |x_i - x_j|          overlap (wall: r_j = 0, x_j = closest wall point)
  vn = (v_i - v_j) . en                    normal relative velocity, > 0 separating
  u  = (v_i - v_j) . t + c_i w_i + c_j w_j relative tangential speed of the contact points,
                                           c = r - delta/2 (LIGGGHTS' contact radius), w = omega_y
The force on i is Fn en + Ft t (on j the opposite); the torques (y) are c_i Ft on i, c_j Ft on j,
plus the rolling torque -M on i, +M on j.

The contact law is one function, contact_forces, in the manner of LAMMPS GRANULAR
(granular_model.cpp calculate_forces, gran_sub_mod_*.cpp): from contact_geometry's result,
normal_hooke_N (normal_spring_N + normal_damping_N) -> tangential_history_N ->
contact_rolling_Nm (rolling_epsd2_Nm).  Every pass (pair_forces, wall_forces,
pair_rolling_torques, pair_contact_table) calls it; the contact kind and the dashpot scheme
are constants of the pass (one compiled instance each: pair_pass, wall_pass).  The
coefficients come packed, one float64 array per contact kind (pair, wall), and a contact's
history is one row; their columns (LAW_*, H_*) are derived from the sub-models' declarations
(SUB_MODELS).

Data layout, for speed: one row of 8 float64 per particle (one cache line) holding everything
a contact or a step reads, a row of 4 for the force and torque, pair and candidate indices as
uint32 (numba then skips its negative-index wraparound code).
"""
import math

import numpy as np
from numba import njit

from engine.numba_cache import lean_cache_loads

lean_cache_loads()      # loading the kernels' machine code loads none of numba's compiler

# columns of the particle state P (N, 8)
X, Z, VX, VZ, W, R, INV_M, INV_I = 0, 1, 2, 3, 4, 5, 6, 7
# columns of the force array F (N, 4): force x, force z, torque y
FX, FZ, TY = 0, 1, 2
# columns of the current walls (n_walls, 8): segment a-b, 1/|b-a|^2, vertical speed, active
AX, AZ, BX, BZ, INV_LEN_SQ, VZ_WALL, ACTIVE = 0, 1, 2, 3, 4, 5, 6

# failure kinds written to fail[0] by the kernels
FAIL_NONE = 0
FAIL_OVERLAP = 1


# -- the packed law and a contact's history, derived from the sub-models' declarations --------
# Each sub-model of the contact law (below) declares the coefficients it reads, columns of the
# packed law (one float64 array per contact kind, pair and wall, built by
# engine.system.ContactLaw.packed), and the history it keeps per contact, columns of a history
# row (pairs: pair_h[k]; walls: wall_h[i, k]).  A column belongs to its first declaration.
SUB_MODELS = (
    # (sub-model, coefficients it reads, history it keeps)
    ("normal_hooke_N", ("KN", "CN", "CLIP"), ()),
    ("tangential_history_N", ("KT", "CT", "MU"), ("SX", "SZ")),   # displacement vector
    ("rolling_epsd2_Nm", ("KT", "MU_R"), ("ROLL",)),                # the rolling spring's torque
    # the normal dashpot scheme (numerics.dashpot): 0 explicit; IMPLICIT_PLAIN, IMPLICIT_ONSET:
    # the step's symmetric sweep (engine.team.team_sweeps) applies the dashpot over the whole
    # step (plain) or over the part of the drift with the surfaces overlapping (onset:
    # onset_damping_impulse)
    ("implicit_damping_pairs", ("KN", "CN", "CLIP", "IMPLICIT"), ()),
)


def packing(declarations):
    """{column name: index} of the names declared, in the order of their first declaration."""
    columns = {}
    for names in declarations:
        for name in names:
            columns.setdefault(name, len(columns))
    return columns


LAW_COLUMNS = packing(law for _, law, _ in SUB_MODELS)
H_COLUMNS = packing(history for _, _, history in SUB_MODELS)
LAW_SIZE, H_SIZE = len(LAW_COLUMNS), len(H_COLUMNS)
LAW_KN, LAW_CN, LAW_CLIP, LAW_KT, LAW_CT, LAW_MU, LAW_MU_R, LAW_IMPLICIT = (
    LAW_COLUMNS[c] for c in ("KN", "CN", "CLIP", "KT", "CT", "MU", "MU_R", "IMPLICIT"))
H_SX, H_SZ, H_ROLL = (H_COLUMNS[c] for c in ("SX", "SZ", "ROLL"))
IMPLICIT_PLAIN, IMPLICIT_ONSET = 1.0, 2.0
# contact kinds: each pass is compiled for its kind (the contact function's branches on the
# kind and on the dashpot scheme are constants there, folded away)
PAIR, WALL = 0, 1

# -- the contact law, as sub-models (in the manner of LAMMPS GRANULAR) -----------------------------
# geometry -> normal (spring, damping, clip) -> tangential (history spring, dashpot, Coulomb cap)
# -> rolling (elastic-plastic spring).  Each takes the packed law array of its contact kind.

@njit(cache=True, error_model="numpy", fastmath={"contract"})
def law_values(law):
    """The packed law as a tuple: the force loops read their coefficients from it (a tuple is a
    value, so the compiler keeps it in registers; array loads would be repeated after every
    store to the force array, which might alias them)."""
    return (law[0], law[1], law[2], law[3], law[4], law[5], law[6], law[7])


assert LAW_SIZE == 8, "law_values unpacks 8 columns: add the new ones there"


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def contact_geometry(dx_m, dz_m, inv_dist_1_m, ri_m, rj_m):
    """(ex, ez, delta, ci, cj) of a contact whose centres are (dx, dz) apart at 1/distance inv:
    unit normal from j to i, overlap, contact radii c = r - delta/2 (a wall: rj = 0)."""
    ex = dx_m * inv_dist_1_m
    ez = dz_m * inv_dist_1_m
    delta = ri_m + rj_m - (dx_m * dx_m + dz_m * dz_m) * inv_dist_1_m
    return ex, ez, delta, ri_m - 0.5 * delta, rj_m - 0.5 * delta


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def normal_damping_N(vn_m_s, law):
    """Absolute normal dashpot (LIGGGHTS absolute_damping on): -cn vn, opposes the approach."""
    return -law[LAW_CN] * vn_m_s


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def normal_spring_N(delta_m, law):
    """Linear normal spring kn delta (LIGGGHTS hooke/stiffness)."""
    return law[LAW_KN] * delta_m


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def normal_hooke_N(delta_m, vn_m_s, law):
    """Normal force: the spring plus the dashpot, set to 0 where negative when the law clips
    attractive forces (LIGGGHTS hooke/stiffness limitForce)."""
    fn = normal_spring_N(delta_m, law) + normal_damping_N(vn_m_s, law)
    if law[LAW_CLIP] != 0.0:
        fn = max(fn, 0.0)
    return fn


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def tangential_history_N(shear_m, u_m_s, fn_N, law, dt_history_s):
    """Tangential force (LIGGGHTS tangential_model_history, tangential_damping on): (Ft, new s).

    The stored displacement, already projected on the current tangent, grows by u dt; Ft = -kt s;
    if kt |s| > mu |Fn| the force is scaled onto the Coulomb cap, Ft *= mu |Fn| / (kt |s|), and
    s = -Ft / kt (no dashpot while sliding), else the dashpot -ct u is added (so a sticking
    contact may exceed the cap by its dashpot part, as in LIGGGHTS).  dt_history_s = 0
    evaluates without touching the history (LIGGGHTS' setup pass).
    """
    kt = law[LAW_KT]
    s = shear_m + u_m_s * dt_history_s
    ft = -kt * s
    ft_shear = kt * abs(s)
    ft_friction = law[LAW_MU] * abs(fn_N)
    if ft_shear > ft_friction:
        ratio = ft_friction / ft_shear
        ft *= ratio
        if dt_history_s > 0.0:
            s *= ratio
    else:
        ft -= law[LAW_CT] * u_m_s
    return ft, s


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def rolling_epsd2_Nm(torque_old_Nm, w_roll_rad_s, fn_N, r_eff_m, law, dt_s):
    """Rolling resistance torque M (LIGGGHTS rolling_model_epsd2): an elastic-plastic spring.

    M = M_old + kr w_roll dt with kr = kt r_eff^2, w_roll the relative rotation rate (pair:
    w_i - w_j; wall: LIGGGHTS' c w_i / distance), capped at |M| <= mu_r r_eff |Fn|; no dashpot.
    The torque on i is -M (on j +M).  The caller stores M as the new history only when it
    updates the history (LIGGGHTS adds the increment in its setup pass too, without storing).
    """
    m = torque_old_Nm + w_roll_rad_s * (dt_s * (law[LAW_KT] * r_eff_m * r_eff_m))
    m_max = abs(fn_N) * r_eff_m * law[LAW_MU_R]
    if abs(m) > m_max:
        m *= m_max / abs(m)
    return m


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def rolling_on(law):
    """Whether the law has a rolling term: mu_r = 0 is today's law (the epsd2 torque is then
    0 exactly, so the term is skipped)."""
    return law[LAW_MU_R] > 0.0


# -- the one contact function ---------------------------------------------------------------------

@njit(inline="always", error_model="numpy", fastmath={"contract"})
def contact_rolling_Nm(kind, fn_N, ci_m, wi_rad_s, wj_rad_s, inv_dist_1_m, ri_m, rj_m,
                       h_roll_Nm, law, dt_s):
    """The rolling stage of contact_forces: rolling_epsd2_Nm with the contact kind's rate and
    radius (pair: w_i - w_j, r_i r_j / (r_i + r_j); wall: LIGGGHTS' c_i w_i / distance
    (surface_model_default), r_i), capped by the law's normal force fn_N."""
    if kind == PAIR:
        return rolling_epsd2_Nm(h_roll_Nm, wi_rad_s - wj_rad_s, fn_N,
                                ri_m * rj_m / (ri_m + rj_m), law, dt_s)
    return rolling_epsd2_Nm(h_roll_Nm, ci_m * wi_rad_s * inv_dist_1_m, fn_N, ri_m, law, dt_s)


@njit(inline="always", error_model="numpy", fastmath={"contract"})
def contact_forces(kind, implicit, roll, keep, ex, ez, delta_m, ci_m, cj_m, inv_dist_1_m, ri_m,
                   rj_m, vrx_m_s, vrz_m_s, wi_rad_s, wj_rad_s, hist, at, law, dt_history_s,
                   dt_s):
    """The contact law of one touching contact, in the manner of LAMMPS GRANULAR's
    calculate_forces: normal (spring, damping, clip) -> tangential (history spring, dashpot,
    Coulomb cap) -> rolling (elastic-plastic spring), from the contact's geometry
    (contact_geometry: normal (ex, ez) from j to i, overlap, contact radii c_i, c_j;
    1/distance), the relative velocity of the centres v_i - v_j (a wall's velocity is v_j),
    the rotation rates, and its history row hist[at] (H_* columns; at: the row's index, a
    tuple: (k,) in pair_h, (i, k) in wall_h; not a view, which cost the wall pass a reference
    count per contact, 30 %: measured).  dt_history_s = 0 evaluates
    without advancing the history (LIGGGHTS' setup pass; the rolling increment uses dt_s);
    keep: the tangential displacement (projected, advanced) is stored in h, as the force
    passes do (the report table evaluates only).  The rolling torque is not stored (the
    passes store it when they update the history).

    kind (PAIR, WALL), implicit (the implicit dashpot: the step's damping sweep applies the
    normal damping, so the normal force applied is the spring alone, while the caps see the
    law's kn delta - cn vn), roll and keep are constants of the calling pass: numba inlines
    this function into every pass and the branches on them fold away, so each kind and scheme
    is a compiled instance of its own, with the bits a copy written for it has (a runtime
    branch in a force loop changed its FMA contraction: measured).

    Returns (normal force applied, the law's normal force, Ft along t = (-ez, ex), the rolling
    torque M: -M on i, +M on j; 0 when not roll)."""
    vn = vrx_m_s * ex + vrz_m_s * ez
    # the relative tangential speed of the contact points: a wall does not rotate
    if kind == PAIR:
        u = ex * vrz_m_s - ez * vrx_m_s + ci_m * wi_rad_s + cj_m * wj_rad_s
    else:
        u = ex * vrz_m_s - ez * vrx_m_s + ci_m * wi_rad_s
    # the stored displacement projected on the current tangent
    shear = ex * hist[at + (H_SZ,)] - ez * hist[at + (H_SX,)]
    fn_law = normal_hooke_N(delta_m, vn, law)
    ft, s = tangential_history_N(shear, u, fn_law, law, dt_history_s)
    if keep:
        hist[at + (H_SX,)] = -s * ez
        hist[at + (H_SZ,)] = s * ex
    # the spring's coefficient is read again after the history is stored (the force loops'
    # FMA contraction, and so their bits, depend on it)
    fn = normal_spring_N(delta_m, law) if implicit else fn_law
    m = 0.0
    if roll:
        m = contact_rolling_Nm(kind, fn_law, ci_m, wi_rad_s, wj_rad_s, inv_dist_1_m, ri_m, rj_m,
                               hist[at + (H_ROLL,)], law, dt_s)
    return fn, fn_law, ft, m

# -- the normal dashpot, implicit (numerics.dashpot: implicit; engine/README.md derives it) -----
# The force pass then applies the spring alone in the normal force (pair_forces_implicit_dashpot,
# wall_forces_implicit_dashpot: the caps still see the law's kn delta - cn vn); after each kick the step
# damps the touching contacts of the last force evaluation (positions unchanged since) by
# pairwise impulses along their normals: contact by contact, with the velocities as the sweep
# left them, the backward-Euler (Gauss-Seidel) update of that contact, removing the fraction
# a / (1 + a) of its relative normal velocity on the first visit (a = cn dt / m_eff,
# 1/m_eff = 1/m_i + 1/m_j, wall 1/m_i).  Momentum conserved to round-off, no torque, a
# touching pair in free fall untouched, kinetic energy never raised, stable for any cn.
# Clipped law: the step's total normal impulse may not pull (lam >= -kn delta dt).

@njit(cache=True, error_model="numpy", fastmath={"contract"})
def onset_damping_impulse(v0_m_s, delta0_m, cdt_kg, inv_drift_1_s, inv_a1):
    """The onset scheme's backward-Euler dashpot impulse over a kick interval tau [N s, > 0
    pushes apart] of a contact whose overlap is delta0 now (< 0: a gap) and whose relative
    normal velocity (> 0 opening) is v0 without this impulse: the dashpot acts while the
    surfaces overlap during the drift that follows (dt = 1 / inv_drift) at the new velocity
    v' = v0 + p / m_eff, so its impulse is cn (tau / dt) times the overlap gained then,
    p = cn (tau / dt) (max(delta0 - v' dt, 0) - max(delta0, 0)).  Solved piece by piece (p is
    monotone in v'): overlapping all the drift, p = -cn tau v' (the plain scheme's); opening
    within it, -cn tau delta0 / dt; closing within it, cn tau (delta0 / dt - v'); apart, 0.
    cdt = cn tau, inv_a1 = 1 / (1 + cn tau / m_eff).  (A call's opening and closing half
    kicks, tau = dt / 2, each give half of one drift's impulse.)"""
    # the v' at which the surfaces just meet at dt (a product: a division per visit cost the
    # sweep 30 %; the branches are predictable, and cheaper than a branch-free max: measured)
    reach_m_s = delta0_m * inv_drift_1_s
    if delta0_m >= 0.0:
        if v0_m_s * inv_a1 <= reach_m_s:
            return -cdt_kg * v0_m_s * inv_a1
        return -cdt_kg * reach_m_s
    if v0_m_s < reach_m_s:
        return cdt_kg * (reach_m_s - v0_m_s) * inv_a1
    return 0.0


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def implicit_damping_walls(n_touch, wall_touch, wall_geom, cand, P, walls_now, law, dt_s,
                           drift_s, lam, first, backward):
    """One sweep of the wall contacts listed by touching_walls (rows
    wall_touch[:n_touch], (dx, dz, 1/distance) in wall_geom).  lam[q]: impulse of contact q so
    far (reset when first); backward: the contacts in reverse order.  Returns the work of the
    moving walls' damping impulses [J]."""
    work = 0.0
    cdt = law[LAW_CN] * dt_s
    kn_N_m = law[LAW_KN]
    clip_attractive = law[LAW_CLIP] != 0.0
    onset = law[LAW_IMPLICIT] == IMPLICIT_ONSET
    inv_drift = 1.0 / drift_s
    for qq in range(n_touch):
        q = n_touch - 1 - qq if backward else qq
        c = wall_touch[q]
        i = cand[c, 0]
        k = cand[c, 1]
        inv = wall_geom[q, 2]
        ex = wall_geom[q, 0] * inv
        ez = wall_geom[q, 1] * inv
        vw = walls_now[k, VZ_WALL]
        vn = P[i, VX] * ex + (P[i, VZ] - vw) * ez
        w = P[i, INV_M]
        inv_a1 = 1.0 / (1.0 + cdt * w)          # off the sweep's dependency chain
        old = 0.0 if first else lam[q]
        if onset:
            delta = P[i, R] - (wall_geom[q, 0] * wall_geom[q, 0] +
                               wall_geom[q, 1] * wall_geom[q, 1]) * inv
            new = onset_damping_impulse(vn - old * w, delta, cdt, inv_drift, inv_a1)
            if clip_attractive:
                new = max(new, -kn_N_m * max(delta, 0.0) * dt_s)
        else:
            new = old - (cdt * vn + old) * inv_a1
            if clip_attractive:
                delta = P[i, R] - (wall_geom[q, 0] * wall_geom[q, 0] +
                                   wall_geom[q, 1] * wall_geom[q, 1]) * inv
                new = max(new, -kn_N_m * delta * dt_s)
        dp = new - old
        lam[q] = new
        P[i, VX] += dp * w * ex
        P[i, VZ] += dp * w * ez
        work += dp * ez * vw
    return work


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def implicit_damping_pairs(n_touch, touch_k, touch_inv, pair_i, pair_j, P, law, dt_s, drift_s,
                           lam, first, backward):
    """One sweep of the pair contacts listed by touching_pairs (list indices
    touch_k[:n_touch], 1/distance in touch_inv).  lam, first, backward as
    implicit_damping_walls."""
    cdt = law[LAW_CN] * dt_s
    kn_N_m = law[LAW_KN]
    clip_attractive = law[LAW_CLIP] != 0.0
    onset = law[LAW_IMPLICIT] == IMPLICIT_ONSET
    inv_drift = 1.0 / drift_s
    # the list is sorted by i, so a particle's contacts as i come in a run: its velocity is
    # held in registers along the run (the same operations in the same order: the same bits;
    # the sweep is a chain of dependent updates, and a store and reload of v_i lengthened
    # every link of it: 18.6 -> 17.3 us per symmetric sweep of 1331 contacts, measured)
    cur = -1
    xi = zi = vxi = vzi = wi = ri = 0.0
    for qq in range(n_touch):
        q = n_touch - 1 - qq if backward else qq
        k = touch_k[q]
        i = np.int64(pair_i[k])
        j = pair_j[k]
        if i != cur:
            if cur >= 0:
                P[cur, VX] = vxi
                P[cur, VZ] = vzi
            cur = i
            xi, zi, vxi, vzi, wi, ri = P[i, X], P[i, Z], P[i, VX], P[i, VZ], P[i, INV_M], P[i, R]
        inv = abs(touch_inv[q])             # < 0: the onset scheme's pair about to touch
        dx = xi - P[j, X]
        dz = zi - P[j, Z]
        ex = dx * inv
        ez = dz * inv
        vn = (vxi - P[j, VX]) * ex + (vzi - P[j, VZ]) * ez
        wj = P[j, INV_M]
        inv_a1 = 1.0 / (1.0 + cdt * (wi + wj))  # off the sweep's dependency chain
        old = 0.0 if first else lam[q]
        if onset:
            delta = ri + P[j, R] - (dx * dx + dz * dz) * inv
            new = onset_damping_impulse(vn - old * (wi + wj), delta, cdt, inv_drift, inv_a1)
            if clip_attractive:
                new = max(new, -kn_N_m * max(delta, 0.0) * dt_s)
        else:
            new = old - (cdt * vn + old) * inv_a1
            if clip_attractive:
                delta = ri + P[j, R] - (dx * dx + dz * dz) * inv
                new = max(new, -kn_N_m * delta * dt_s)
        dp = new - old
        lam[q] = new
        vxi += dp * wi * ex
        vzi += dp * wi * ez
        P[j, VX] -= dp * wj * ex
        P[j, VZ] -= dp * wj * ez
    if cur >= 0:
        P[cur, VX] = vxi
        P[cur, VZ] = vzi


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def pair_offset(k, pair_i, pair_j, P):
    """(i, j, r_i + r_j, squared distance of the centres) of pair k of the list."""
    i = pair_i[k]
    j = pair_j[k]
    dx = P[i, X] - P[j, X]
    dz = P[i, Z] - P[j, Z]
    return i, j, P[i, R] + P[j, R], dx * dx + dz * dz


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def keep_history_if_touching(t, k, pair_h, roll):
    """Pair k's history kept when it touches (t), else reset (LIGGGHTS forgets a contact's
    history as soon as it opens); the rolling column only when roll: else it is never written
    and stays 0.  Branch-free selects."""
    pair_h[k, H_SX] = pair_h[k, H_SX] if t else 0.0
    pair_h[k, H_SZ] = pair_h[k, H_SZ] if t else 0.0
    if roll:
        pair_h[k, H_ROLL] = pair_h[k, H_ROLL] if t else 0.0


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def touching_pairs(n_pairs, pair_i, pair_j, pair_h, P, touch_k, touch_inv, roll):
    """Compact the pairs of the Verlet list that overlap now into touch_k (their list index)
    and touch_inv (1/distance); reset the history of the others (LIGGGHTS forgets a contact's
    history as soon as it opens; the rolling column only when roll: else it is never written).
    Returns their count.

    Two branch-free loops: the touching test is a coin toss for the branch predictor, and
    square roots and divisions done back to back pipeline instead of stalling the force loop.
    """
    m = 0
    for k in range(n_pairs):
        _, _, rsum, rsq = pair_offset(k, pair_i, pair_j, P)
        t = rsq < rsum * rsum
        touch_k[m] = k
        touch_inv[m] = rsq
        m += 1 if t else 0
        keep_history_if_touching(t, k, pair_h, roll)
    for q in range(m):
        touch_inv[q] = 1.0 / math.sqrt(touch_inv[q])
    return m


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def touching_pairs_onset(n_pairs, pair_i, pair_j, pair_h, P, touch_k, touch_inv, roll, reach_s):
    """touching_pairs for the onset scheme: the list also holds the pairs about to touch, those
    whose gap their relative velocity can close within reach_s (ONSET_REACH x dt: gap <
    reach_s (|dvx| + |dvz|), an upper bound of the normal closing speed), in list order (sorted
    by i, as the team's sweeps need), marked by a negative touch_inv (-1/distance): the force
    pass skips them, the sweep damps them (onset_damping_impulse).  Returns the count."""
    m = 0
    for k in range(n_pairs):
        i, j, rsum, rsq = pair_offset(k, pair_i, pair_j, P)
        rnear = rsum + reach_s * (abs(P[i, VX] - P[j, VX]) + abs(P[i, VZ] - P[j, VZ]))
        t = rsq < rsum * rsum
        touch_k[m] = k
        touch_inv[m] = rsq if t else -rsq
        m += 1 if rsq < rnear * rnear else 0
        keep_history_if_touching(t, k, pair_h, roll)
    for q in range(m):
        inv = 1.0 / math.sqrt(abs(touch_inv[q]))
        touch_inv[q] = inv if touch_inv[q] > 0.0 else -inv
    return m


# the onset scheme's sweep visits the contacts whose gap their relative velocity at the force
# pass closes within ONSET_REACH steps (the margin: the next kick may speed the approach up);
# a pair the kick alone brings into contact is missed for one step and damped as the plain
# scheme damps every first step: it sinks at most about dt^2 a into its partner (1e-8 m at 1e-5
# s and 100 g)
ONSET_REACH = 1.25


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def pair_rolling_torques(n_pairs, pair_i, pair_j, pair_h, P, F, law, dt_s, update_history):
    """Add the rolling torques of the touching pairs of the list (rolling_epsd2_Nm, r_eff =
    ri rj / (ri + rj), w_roll = w_i - w_j), the normal force recomputed as pair_forces does,
    and update their rolling history (pair_forces resets it for the pairs apart).

    A pass of its own, called by the step only when the law has a rolling term: the same
    term as a branch inside pair_forces' loop costs that pass 6-15 % even when it is never
    taken (measured), so the law without it does not pay for it."""
    for k in range(n_pairs):
        i = pair_i[k]
        j = pair_j[k]
        dx = P[i, X] - P[j, X]
        dz = P[i, Z] - P[j, Z]
        ri = P[i, R]
        rj = P[j, R]
        rsum = ri + rj
        rsq = dx * dx + dz * dz
        if not rsq < rsum * rsum:
            continue
        inv = 1.0 / math.sqrt(rsq)
        ex, ez, delta, ci, cj = contact_geometry(dx, dz, inv, ri, rj)
        _, _, _, m = contact_forces(
            PAIR, False, True, False, ex, ez, delta, ci, cj, inv, ri, rj, P[i, VX] - P[j, VX],
            P[i, VZ] - P[j, VZ], P[i, W], P[j, W], pair_h, (k,), law, 0.0, dt_s)
        if update_history:
            pair_h[k, H_ROLL] = m
        F[i, TY] -= m
        F[j, TY] += m


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def next_first_particle(P, F, cur, fix, fiz, tiy, i):
    """The force passes' switch to the next run of pairs (first particle i): particle cur's
    force sums, held in registers along its run, stored (cur < 0: none yet); i's state and
    force sums loaded.  Returns (x, z, vx, vz, w, r, fx, fz, ty) of i."""
    if cur >= 0:
        F[cur, FX] = fix
        F[cur, FZ] = fiz
        F[cur, TY] = tiy
    return P[i, X], P[i, Z], P[i, VX], P[i, VZ], P[i, W], P[i, R], F[i, FX], F[i, FZ], F[i, TY]


def pair_pass(implicit):
    """The pair force pass of a dashpot scheme, compiled once per scheme (implicit: the
    implicit dashpot's, whose list may hold the onset scheme's pairs about to touch)."""

    @njit(cache=True, error_model="numpy", fastmath={"contract"})
    def pair_forces(n_pairs, pair_i, pair_j, pair_h, P, F, law, dt_s, update_history,
                    overlap_limit_fraction, fail, touch_k, touch_inv, reach_s=0.0):
        """Add the forces and torques of every touching pair of the list (contact_forces);
        update its history.

        law: the packed pair law (LAW_* columns).  pair_h[k] is the history of pair k (H_*
        columns): the tangential displacement vector (x, z), kept in the tangent plane
        (LIGGGHTS projects it on the current tangent every step), and the rolling torque
        (written by pair_rolling_torques); all reset here when the pair is apart.
        update_history False evaluates without changing it (LIGGGHTS' setup pass).  touch_k,
        touch_inv: scratch arrays of at least n_pairs entries; afterwards they list the
        touching pairs (the implicit dashpot's sweep reads them).  The implicit dashpot's pass
        applies the spring alone as normal force; with reach_s > 0 (the onset scheme) its
        list also holds the pairs about to touch (touching_pairs_onset), which it skips.
        Returns (largest overlap, listed pairs); a contact deeper than overlap_limit_fraction
        of the smaller radius sets fail = (FAIL_OVERLAP, i, j).
        """
        roll = rolling_on(law)
        if implicit and reach_s > 0.0:
            n_touch = touching_pairs_onset(n_pairs, pair_i, pair_j, pair_h, P, touch_k,
                                           touch_inv, roll, reach_s)
        else:
            n_touch = touching_pairs(n_pairs, pair_i, pair_j, pair_h, P, touch_k, touch_inv,
                                     roll)
        dt_history = dt_s if update_history else 0.0
        overlap_max = 0.0
        worst = 0.0
        worst_k = -1
        # particle i's state and force sums held in registers along its run of pairs (the
        # list is sorted by i; the same operations in the same order: the same bits)
        cur = -1
        xi = zi = vxi = vzi = wi = ri = fix = fiz = tiy = 0.0
        for q in range(n_touch):
            inv = touch_inv[q]
            if implicit and inv < 0.0:      # the onset scheme's pair about to touch: no force
                continue
            k = touch_k[q]
            i = np.int64(pair_i[k])
            j = pair_j[k]
            if i != cur:
                xi, zi, vxi, vzi, wi, ri, fix, fiz, tiy = next_first_particle(P, F, cur, fix,
                                                                              fiz, tiy, i)
                cur = i
            rj = P[j, R]
            ex, ez, delta, ci, cj = contact_geometry(xi - P[j, X], zi - P[j, Z], inv, ri, rj)
            overlap_max = max(overlap_max, delta)
            # too deep: beyond the limit fraction of the smaller radius (no division needed)
            excess = delta - overlap_limit_fraction * min(ri, rj)
            if not excess <= worst:             # deeper, or NaN (coincident centres)
                worst = excess if excess > worst else math.inf
                worst_k = k
            fn, _, ft, _ = contact_forces(
                PAIR, implicit, False, True, ex, ez, delta, ci, cj, inv, ri, rj,
                vxi - P[j, VX], vzi - P[j, VZ], wi, P[j, W], pair_h, (k,), law, dt_history,
                dt_s)
            fxi = fn * ex - ft * ez
            fzi = fn * ez + ft * ex
            fix += fxi
            fiz += fzi
            tiy += ci * ft
            F[j, FX] -= fxi
            F[j, FZ] -= fzi
            F[j, TY] += cj * ft
        if cur >= 0:
            F[cur, FX] = fix
            F[cur, FZ] = fiz
            F[cur, TY] = tiy
        if worst_k >= 0:
            fail[0] = FAIL_OVERLAP
            fail[1] = pair_i[worst_k]
            fail[2] = pair_j[worst_k]
        return overlap_max, n_touch

    return pair_forces


pair_forces = pair_pass(False)
pair_forces_implicit_dashpot = pair_pass(True)


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def closest_point_on_segment(px, pz, ax, az, bx, bz, inv_len_sq):
    """Closest point to p on the segment a-b (endpoints included)."""
    abx = bx - ax
    abz = bz - az
    s = ((px - ax) * abx + (pz - az) * abz) * inv_len_sq
    s = min(max(s, 0.0), 1.0)
    return ax + s * abx, az + s * abz


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def wall_offset(q, cand, P, walls_now):
    """(i, k, r_i, dx, dz, dx^2 + dz^2) of wall candidate q = (particle i, wall k): the offset
    of i's centre from the closest point of wall k."""
    i = cand[q, 0]
    k = cand[q, 1]
    xi = P[i, X]
    zi = P[i, Z]
    cx, cz = closest_point_on_segment(xi, zi, walls_now[k, AX], walls_now[k, AZ],
                                      walls_now[k, BX], walls_now[k, BZ], walls_now[k, INV_LEN_SQ])
    dx = xi - cx
    dz = zi - cz
    return i, k, P[i, R], dx, dz, dx * dx + dz * dz


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def touching_walls(n_cand, cand, P, wall_h, wall_f, walls_now, wall_touch, wall_geom):
    """Compact the particle-wall candidates that overlap an active wall now: their index into
    wall_touch, (dx, dz, 1/distance) from the closest wall point into wall_geom; reset the
    history and force of the others.  Returns their count.  Branch-free, like touching_pairs."""
    m = 0
    for q in range(n_cand):
        i, k, ri, dx, dz, rsq = wall_offset(q, cand, P, walls_now)
        t = (rsq < ri * ri) and walls_now[k, ACTIVE] != 0.0
        wall_touch[m] = q
        wall_geom[m, 0] = dx
        wall_geom[m, 1] = dz
        wall_geom[m, 2] = rsq
        m += 1 if t else 0
        for c in range(H_SIZE):
            wall_h[i, k, c] = wall_h[i, k, c] if t else 0.0
        wall_f[i, k, 0] = wall_f[i, k, 0] if t else 0.0
        wall_f[i, k, 1] = wall_f[i, k, 1] if t else 0.0
        wall_f[i, k, 2] = wall_f[i, k, 2] if t else 0.0
    for q in range(m):
        wall_geom[q, 2] = 1.0 / math.sqrt(wall_geom[q, 2])
    return m


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def near_walls(n_cand, cand, P, walls_now, wall_touch, wall_geom, m, reach_s):
    """The onset scheme's sweep list of wall contacts: after the m touching ones (as
    touching_walls left them), the candidates on an active wall whose gap their velocity
    relative to the wall closes within reach_s (as touching_pairs_onset).  Returns the new
    count."""
    for q in range(n_cand):
        i, k, ri, dx, dz, rsq = wall_offset(q, cand, P, walls_now)
        rnear = ri + reach_s * (abs(P[i, VX]) + abs(P[i, VZ] - walls_now[k, VZ_WALL]))
        if rsq >= ri * ri and rsq < rnear * rnear and walls_now[k, ACTIVE] != 0.0:
            wall_touch[m] = q
            wall_geom[m, 0] = dx
            wall_geom[m, 1] = dz
            wall_geom[m, 2] = 1.0 / math.sqrt(rsq)
            m += 1
    return m


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def swept_contacts(n_pairs, pair_i, pair_j, pair_h, P, touch_k, touch_inv, roll, n_cand, cand,
                   Pw, wall_h, wall_f, walls_now, wall_touch, wall_geom, reach_s):
    """The contacts the implicit dashpot's sweep visits in the state of the last force
    evaluation, as its force passes list them: the touching pairs and wall contacts, and with
    the onset scheme (reach_s > 0) those about to touch.  Pw: the rows of P the wall
    candidates index (a team member's own).  Returns (pairs, wall contacts)."""
    n_wall = touching_walls(n_cand, cand, Pw, wall_h, wall_f, walls_now, wall_touch, wall_geom)
    if reach_s > 0.0:
        return (touching_pairs_onset(n_pairs, pair_i, pair_j, pair_h, P, touch_k, touch_inv,
                                     roll, reach_s),
                near_walls(n_cand, cand, Pw, walls_now, wall_touch, wall_geom, n_wall, reach_s))
    return touching_pairs(n_pairs, pair_i, pair_j, pair_h, P, touch_k, touch_inv, roll), n_wall


def wall_pass(implicit):
    """The wall force pass of a dashpot scheme, compiled once per scheme (implicit: the
    implicit dashpot's, which also lists the onset scheme's contacts about to touch)."""

    @njit(cache=True, error_model="numpy", fastmath={"contract"})
    def wall_forces(n_cand, cand, P, F, wall_h, wall_f, walls_now, law, dt_s, update_history,
                    overlap_limit_fraction, fail, wall_touch, wall_geom, reach_s=0.0):
        """Forces of the walls (walls_now rows: segment a-b at its current place, 1/length^2,
        vertical speed, active flag) on the particle-wall candidates cand[m] = (i, k) listed
        at the last neighbour-list build (contact_forces); law: the packed wall law.

        wall_h[i, k] is the history of particle i on wall k (H_* columns, as pair_h),
        wall_f[i, k] the (Fn, Fx, Fz) of that contact at this evaluation (0 when apart; the
        implicit dashpot's: the spring's Fn).  An inactive wall (the gate after it opens)
        exerts nothing and holds no history.  wall_touch, wall_geom: scratch of at least
        n_cand rows (afterwards they list the touching contacts; with the implicit dashpot
        and reach_s > 0, the onset scheme, the near contacts appended: near_walls).  Returns
        (largest overlap, power of the moving walls on the particles [W], touching contacts,
        contacts the implicit dashpot's sweep visits).
        """
        n_touch = touching_walls(n_cand, cand, P, wall_h, wall_f, walls_now, wall_touch,
                                 wall_geom)
        dt_history = dt_s if update_history else 0.0
        law = law_values(law)
        roll = rolling_on(law)
        overlap_max = 0.0
        power = 0.0
        for q in range(n_touch):
            c = wall_touch[q]
            i = cand[c, 0]
            k = cand[c, 1]
            inv = wall_geom[q, 2]
            ri = P[i, R]
            ex, ez, delta, ci, _ = contact_geometry(wall_geom[q, 0], wall_geom[q, 1], inv, ri,
                                                    0.0)
            overlap_max = max(overlap_max, delta)
            if not delta <= overlap_limit_fraction * ri:        # deeper, or NaN
                fail[0] = FAIL_OVERLAP
                fail[1] = i
                fail[2] = -1 - k
            vw = walls_now[k, VZ_WALL]
            fn, fn_law, ft, _ = contact_forces(
                WALL, implicit, False, True, ex, ez, delta, ci, 0.0, inv, ri, 0.0, P[i, VX],
                P[i, VZ] - vw, P[i, W], 0.0, wall_h, (i, k), law, dt_history, dt_s)
            fxi = fn * ex - ft * ez
            fzi = fn * ez + ft * ex
            F[i, FX] += fxi
            F[i, FZ] += fzi
            F[i, TY] += ci * ft
            if roll:
                # contact_forces' rolling stage, with the rotation rate read after the force
                # is stored (read before, its c_i w_i was shared with the tangential speed's,
                # which changed that FMA contraction: measured)
                m = contact_rolling_Nm(WALL, fn_law, ci, P[i, W], 0.0, inv, ri, 0.0,
                                       wall_h[i, k, H_ROLL], law, dt_s)
                if update_history:
                    wall_h[i, k, H_ROLL] = m
                F[i, TY] -= m
            wall_f[i, k, 0] = fn
            wall_f[i, k, 1] = fxi
            wall_f[i, k, 2] = fzi
            power += fzi * vw
        n_sweep = n_touch
        if implicit and reach_s > 0.0:
            n_sweep = near_walls(n_cand, cand, P, walls_now, wall_touch, wall_geom, n_touch,
                                 reach_s)
        return overlap_max, power, n_touch, n_sweep

    return wall_forces


wall_forces = wall_pass(False)
wall_forces_implicit_dashpot = wall_pass(True)


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def place_walls(t_s, walls0, wall_moves, wall_off_s, gate_open_s, rise_m_s, walls_now):
    """Walls at time t into walls_now: walls0 rows (ax, az, bx, bz) at t = 0; moving walls
    lifted by rise * max(0, t - gate_open) and rising at that speed once the gate opened; a
    wall is active while t < its switch-off time.  Returns the lift."""
    lifting = t_s > gate_open_s
    lift = (t_s - gate_open_s) * rise_m_s if lifting else 0.0
    for k in range(walls0.shape[0]):
        dz = lift if wall_moves[k] else 0.0
        ax = walls0[k, 0]
        az = walls0[k, 1] + dz
        bx = walls0[k, 2]
        bz = walls0[k, 3] + dz
        walls_now[k, AX] = ax
        walls_now[k, AZ] = az
        walls_now[k, BX] = bx
        walls_now[k, BZ] = bz
        walls_now[k, INV_LEN_SQ] = 1.0 / ((bx - ax) ** 2 + (bz - az) ** 2)
        walls_now[k, VZ_WALL] = rise_m_s if (wall_moves[k] and lifting) else 0.0
        walls_now[k, ACTIVE] = 1.0 if t_s < wall_off_s[k] else 0.0
    return lift


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def cell_grid(n, P, cell_m):
    """Origin and size of a uniform cell grid over the particles' bounding box; the cell is
    enlarged if needed so that the grid never has more than 16 cells per particle (+4096)."""
    xmin = P[0, X]
    xmax = P[0, X]
    zmin = P[0, Z]
    zmax = P[0, Z]
    for i in range(1, n):
        xmin = min(xmin, P[i, X])
        xmax = max(xmax, P[i, X])
        zmin = min(zmin, P[i, Z])
        zmax = max(zmax, P[i, Z])
    max_cells = 16 * n + 4096
    while True:
        ncx = int((xmax - xmin) / cell_m) + 1
        ncz = int((zmax - zmin) / cell_m) + 1
        if ncx * ncz <= max_cells:
            break
        cell_m *= 1.5
    return xmin, zmin, cell_m, ncx, ncz


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def build_pair_list(n, P, skin_m, r_max_m, old_i, old_j, old_h, n_old, capacity):
    """Verlet list of the pairs i < j whose gap is below the skin, sorted by (i, j), with the
    tangential history of pairs already in the old list (also sorted by (i, j)) carried over.

    Cells of size 2 r_max + skin; a counting sort puts particles in cells, each particle scans
    the 3x3 block of cells around it.  O(N).  Returns (pair_i, pair_j, pair_h, n_pairs).
    """
    return build_pair_list_range(0, n, n, P, skin_m, r_max_m, old_i, old_j, old_h, n_old,
                                 capacity)


@njit(nogil=True, cache=True, error_model="numpy", fastmath={"contract"})
def build_pair_list_range(i0, i1, n, P, skin_m, r_max_m, old_i, old_j, old_h, n_old, capacity):
    """build_pair_list restricted to the pairs whose first particle is in [i0, i1) (the
    partners j > i among all n); old_i, old_j, old_h: the old list of those pairs (a list
    sorted by (i, j) that may hold others too: the merge skips them).  engine.team's members
    build their own slices of the list with it."""
    xmin, zmin, cell, ncx, ncz = cell_grid(n, P, 2.0 * r_max_m + skin_m)
    n_cells = ncx * ncz
    cell_of = np.empty(n, np.int64)
    start = np.zeros(n_cells + 1, np.int64)
    for i in range(n):
        cx = int((P[i, X] - xmin) / cell)
        cz = int((P[i, Z] - zmin) / cell)
        c = cz * ncx + cx
        cell_of[i] = c
        start[c + 1] += 1
    for c in range(n_cells):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    members = np.empty(n, np.int64)
    for i in range(n):
        c = cell_of[i]
        members[fill[c]] = i
        fill[c] += 1

    capacity = max(capacity, 4 * (i1 - i0) + 16)
    new_i = np.empty(capacity, np.uint32)
    new_j = np.empty(capacity, np.uint32)
    found = np.empty(64, np.int64)
    n_new = 0
    for i in range(i0, i1):
        c = cell_of[i]
        cz0 = c // ncx
        cx0 = c - cz0 * ncx
        xi = P[i, X]
        zi = P[i, Z]
        reach = P[i, R] + skin_m
        # room for every particle of the 3x3 block, grown here and not in the scan: an array
        # reassigned inside the innermost loop cost numba 40 ns per pair found (measured:
        # 300 against 70 us per build of 1054 grains)
        block = 0
        for cz in range(max(cz0 - 1, 0), min(cz0 + 2, ncz)):
            c0 = cz * ncx
            block += (start[c0 + min(cx0 + 2, ncx)] - start[c0 + max(cx0 - 1, 0)])
        if block > found.shape[0]:
            found = np.empty(2 * block, np.int64)
        n_found = 0
        for cz in range(max(cz0 - 1, 0), min(cz0 + 2, ncz)):
            for cx in range(max(cx0 - 1, 0), min(cx0 + 2, ncx)):
                cc = cz * ncx + cx
                for m in range(start[cc], start[cc + 1]):
                    j = members[m]
                    if j <= i:
                        continue
                    dx = xi - P[j, X]
                    dz = zi - P[j, Z]
                    lim = reach + P[j, R]
                    if dx * dx + dz * dz < lim * lim:
                        found[n_found] = j
                        n_found += 1
        # insertion sort: each particle has a handful of neighbours
        for a in range(1, n_found):
            v = found[a]
            b = a - 1
            while b >= 0 and found[b] > v:
                found[b + 1] = found[b]
                b -= 1
            found[b + 1] = v
        if n_new + n_found > capacity:
            capacity = 2 * (n_new + n_found)
            bi = np.empty(capacity, np.uint32)
            bj = np.empty(capacity, np.uint32)
            bi[:n_new] = new_i[:n_new]
            bj[:n_new] = new_j[:n_new]
            new_i = bi
            new_j = bj
        for a in range(n_found):
            new_i[n_new] = i
            new_j[n_new] = found[a]
            n_new += 1

    new_h = np.zeros((capacity, H_SIZE), np.float64)
    # merge of two lists sorted by (i, j): carry the history of surviving pairs
    p = 0
    for k in range(n_new):
        ki = np.int64(new_i[k])
        kj = np.int64(new_j[k])
        while p < n_old and (np.int64(old_i[p]) < ki or
                             (np.int64(old_i[p]) == ki and np.int64(old_j[p]) < kj)):
            p += 1
        if p < n_old and np.int64(old_i[p]) == ki and np.int64(old_j[p]) == kj:
            for c in range(H_SIZE):
                new_h[k, c] = old_h[p, c]
    return new_i, new_j, new_h, n_new


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def build_wall_candidates(n, P, skin_m, walls_now, wall_mask, wall_h, wall_f):
    """Bit k of wall_mask[i] set when particle i is within the skin of active wall k; the
    history and force of dropped candidates are cleared (they are apart anyway)."""
    n_walls = walls_now.shape[0]
    for i in range(n):
        mask = 0
        for k in range(n_walls):
            near = False
            if walls_now[k, ACTIVE] != 0.0:
                cx, cz = closest_point_on_segment(P[i, X], P[i, Z], walls_now[k, AX],
                                                  walls_now[k, AZ], walls_now[k, BX],
                                                  walls_now[k, BZ], walls_now[k, INV_LEN_SQ])
                dx = P[i, X] - cx
                dz = P[i, Z] - cz
                reach = P[i, R] + skin_m
                near = dx * dx + dz * dz < reach * reach
            if near:
                mask |= 1 << k
            else:
                for c in range(H_SIZE):
                    wall_h[i, k, c] = 0.0
                wall_f[i, k, 0] = 0.0
                wall_f[i, k, 1] = 0.0
                wall_f[i, k, 2] = 0.0
        wall_mask[i] = mask


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def wall_candidate_list(n, wall_mask, n_walls):
    """Candidate rows (i, k) of the set bits of wall_mask, in particle order, with the
    scratch of the touching-wall pass: (cand, n_cand, wall_touch, wall_geom)."""
    count = 0
    for i in range(n):
        for k in range(n_walls):
            if ((wall_mask[i] >> k) & 1) == 1:
                count += 1
    cap = max(count, 1)
    cand = np.empty((cap, 2), np.uint32)
    m = 0
    for i in range(n):
        for k in range(n_walls):
            if ((wall_mask[i] >> k) & 1) == 1:
                cand[m, 0] = i
                cand[m, 1] = k
                m += 1
    return cand, count, np.empty(cap, np.uint32), np.empty((cap, 3), np.float64)


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def setup_forces(P, F, pair_i, pair_j, pair_h, n_pairs, touch_k, touch_inv, cand, n_cand,
                 wall_touch, wall_geom, wall_h, wall_f, walls_now, law_pp, law_pw, dt_s,
                 overlap_limit_fraction, fail):
    """Forces of the initial state without touching the history (LIGGGHTS' setup pass)."""
    for i in range(P.shape[0]):
        F[i, FX] = 0.0
        F[i, FZ] = 0.0
        F[i, TY] = 0.0
    if law_pp[LAW_IMPLICIT] != 0.0:
        # the setup pass needs no sweep list (the step loop makes its own at a call's start)
        ov_w, _, _, _ = wall_forces_implicit_dashpot(n_cand, cand, P, F, wall_h, wall_f,
                                                     walls_now, law_pw, dt_s, False,
                                                     overlap_limit_fraction, fail, wall_touch,
                                                     wall_geom, 0.0)
        ov_p, _ = pair_forces_implicit_dashpot(n_pairs, pair_i, pair_j, pair_h, P, F, law_pp,
                                               dt_s, False, overlap_limit_fraction, fail,
                                               touch_k, touch_inv, 0.0)
    else:
        ov_w, _, _, _ = wall_forces(n_cand, cand, P, F, wall_h, wall_f, walls_now, law_pw, dt_s,
                                 False, overlap_limit_fraction, fail, wall_touch, wall_geom)
        ov_p, _ = pair_forces(n_pairs, pair_i, pair_j, pair_h, P, F, law_pp, dt_s, False,
                              overlap_limit_fraction, fail, touch_k, touch_inv)
    if rolling_on(law_pp):
        pair_rolling_torques(n_pairs, pair_i, pair_j, pair_h, P, F, law_pp, dt_s, False)
    return max(ov_w, ov_p)


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def pair_contact_table(n_pairs, pair_i, pair_j, pair_h, P, law, dt_s):
    """Touching pairs of the current state: (k, contact x, contact z, Fn, |Ft|, rolling torque
    on i, force on i x, force on i z) per row, evaluated as the force pass does (same geometry
    and law) with the stored history and the current velocities, history left unchanged."""
    out = np.empty((n_pairs, 8), np.float64)
    law = law_values(law)
    roll = rolling_on(law)
    m = 0
    for k in range(n_pairs):
        i = pair_i[k]
        j = pair_j[k]
        dx = P[i, X] - P[j, X]
        dz = P[i, Z] - P[j, Z]
        ri = P[i, R]
        rj = P[j, R]
        rsum = ri + rj
        rsq = dx * dx + dz * dz
        if rsq >= rsum * rsum:
            continue
        inv = 1.0 / math.sqrt(rsq)
        ex, ez, delta, ci, cj = contact_geometry(dx, dz, inv, ri, rj)
        _, fn, ft, m_roll = contact_forces(
            PAIR, False, roll, False, ex, ez, delta, ci, cj, inv, ri, rj,
            P[i, VX] - P[j, VX], P[i, VZ] - P[j, VZ], P[i, W], P[j, W], pair_h, (k,), law,
            0.0, dt_s)
        mr = -m_roll if roll else 0.0
        out[m, 0] = k
        out[m, 1] = P[i, X] - ci * ex
        out[m, 2] = P[i, Z] - ci * ez
        out[m, 3] = fn
        out[m, 4] = abs(ft)
        out[m, 5] = mr
        out[m, 6] = fn * ex - ft * ez
        out[m, 7] = fn * ez + ft * ex
        m += 1
    return out[:m]


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def elastic_energy(n_pairs, pair_i, pair_j, P, kn_pp, wall_mask, walls_now, kn_pw):
    """Normal spring energy sum kn delta^2 / 2 of the current state (pairs and walls)."""
    e = 0.0
    for k in range(n_pairs):
        i = pair_i[k]
        j = pair_j[k]
        dx = P[i, X] - P[j, X]
        dz = P[i, Z] - P[j, Z]
        delta = P[i, R] + P[j, R] - math.sqrt(dx * dx + dz * dz)
        if delta > 0.0:
            e += 0.5 * kn_pp * delta * delta
    for i in range(P.shape[0]):
        for k in range(walls_now.shape[0]):
            if ((wall_mask[i] >> k) & 1) == 1 and walls_now[k, ACTIVE] != 0.0:
                cx, cz = closest_point_on_segment(P[i, X], P[i, Z], walls_now[k, AX],
                                                  walls_now[k, AZ], walls_now[k, BX],
                                                  walls_now[k, BZ], walls_now[k, INV_LEN_SQ])
                delta = P[i, R] - math.sqrt((P[i, X] - cx) ** 2 + (P[i, Z] - cz) ** 2)
                if delta > 0.0:
                    e += 0.5 * kn_pw * delta * delta
    return e
