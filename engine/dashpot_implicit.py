"""Implicit normal dashpot: pairwise damping impulses, backward Euler per contact.

The explicit scheme (engine.kernels, LIGGGHTS') applies the dashpot force -cn vn with the
velocity half a step behind; for the paper's overdamped dashpots that pins dt below
2 m_eff / cn.  Here the step is split:

    v* = v + dt (F_spring / m + g)            springs, tangential law, gravity (explicit)
    v  = D(v*)                                normal dashpots (this module, implicit)
    x += dt v

D is a symmetric sweep over the touching contacts of the last force evaluation (positions
unchanged since), walls first, then pairs in list order.  Each contact, with the velocities
as the sweep has left them, gives i and j equal and opposite impulses along its normal that
remove the fraction a / (1 + a) of its relative normal velocity, a = cn dt / m_eff
(1 / m_eff = 1/m_i + 1/m_j; wall: 1/m_i): the backward-Euler update of that contact alone,
vn' = vn - dt cn vn' / m_eff.  More sweeps are Gauss-Seidel iterations of the backward-Euler
system of the whole network (lam: accumulated impulse of each contact).

Properties (engine/README.md derives them; tests/test_engine_implicit.py checks them):
momentum conserved to round-off (pairwise impulses along the line of centres: no torque);
a contact with no relative normal velocity gets no impulse (a touching pair falls at g);
each impulse lowers the kinetic energy (it is a partial inelastic collision along the
normal), so the dashpot can never create energy; stable for any cn.

clip_attractive: the normal force may not pull, so the contact's total impulse over the step,
spring kn delta dt plus damping lam, is kept >= 0 (lam >= -kn delta dt; projected
Gauss-Seidel).
"""
import math

from numba import njit

from engine.layout import X, Z, VX, VZ, R, INV_M, VZ_WALL


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def damp_walls(n_touch, wall_touch, wall_geom, cand, P, walls_now, kn_N_m, cn_kg_s, dt_s,
               clip_attractive, lam, first, backward):
    """One sweep of the wall contacts listed by engine.kernels.touching_walls (rows
    wall_touch[:n_touch], (dx, dz, 1/distance) in wall_geom).  lam[q]: impulse of contact q so
    far (reset when first); backward: the contacts in reverse order.  Returns the work of the
    moving walls' damping impulses [J]."""
    work = 0.0
    cdt = cn_kg_s * dt_s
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
def damp_pairs(n_touch, touch_k, touch_inv, pair_i, pair_j, P, kn_N_m, cn_kg_s, dt_s,
               clip_attractive, lam, first, backward):
    """One sweep of the pair contacts listed by engine.kernels.touching_pairs (list indices
    touch_k[:n_touch], 1/distance in touch_inv).  lam, first, backward as damp_walls."""
    cdt = cn_kg_s * dt_s
    for qq in range(n_touch):
        q = n_touch - 1 - qq if backward else qq
        k = touch_k[q]
        i = pair_i[k]
        j = pair_j[k]
        inv = touch_inv[q]
        dx = P[i, X] - P[j, X]
        dz = P[i, Z] - P[j, Z]
        ex = dx * inv
        ez = dz * inv
        vn = (P[i, VX] - P[j, VX]) * ex + (P[i, VZ] - P[j, VZ]) * ez
        wi = P[i, INV_M]
        wj = P[j, INV_M]
        inv_a1 = 1.0 / (1.0 + cdt * (wi + wj))  # off the sweep's dependency chain
        old = 0.0 if first else lam[q]
        new = old - (cdt * vn + old) * inv_a1
        if clip_attractive:
            delta = P[i, R] + P[j, R] - (dx * dx + dz * dz) * inv
            new = max(new, -kn_N_m * delta * dt_s)
        dp = new - old
        lam[q] = new
        P[i, VX] += dp * wi * ex
        P[i, VZ] += dp * wi * ez
        P[j, VX] -= dp * wj * ex
        P[j, VZ] -= dp * wj * ez


@njit(cache=True, error_model="numpy", fastmath={"contract"})
def damp_contacts(n_sweeps, n_wtouch, wall_touch, wall_geom, cand, walls_now,
                  n_touch, touch_k, touch_inv, pair_i, pair_j, P,
                  kn_pp, cn_pp, kn_pw, cn_pw, dt_s, clip_attractive, lam_w, lam_p):
    """n_sweeps symmetric Gauss-Seidel sweeps of the implicit normal dashpots: walls then
    pairs, then the same contacts back in reverse order.  Returns the moving walls' work [J].

    Symmetric, because the update a symmetric sweep makes, v = (I - M^-1 B' P^-1 B) v*, is
    M-self-adjoint with eigenvalues in (0, 1]: backward Euler with some symmetric damping
    matrix below C, which keeps the springs' stability limit.  A forward sweep alone is not
    self-adjoint and blew up a jammed cluster at 0.8 of its springs' limit (2e-5 s, paper law).
    """
    work = 0.0
    for s in range(n_sweeps):
        work += damp_walls(n_wtouch, wall_touch, wall_geom, cand, P, walls_now, kn_pw, cn_pw,
                           dt_s, clip_attractive, lam_w, s == 0, False)
        damp_pairs(n_touch, touch_k, touch_inv, pair_i, pair_j, P, kn_pp, cn_pp, dt_s,
                   clip_attractive, lam_p, s == 0, False)
        damp_pairs(n_touch, touch_k, touch_inv, pair_i, pair_j, P, kn_pp, cn_pp, dt_s,
                   clip_attractive, lam_p, False, True)
        work += damp_walls(n_wtouch, wall_touch, wall_geom, cand, P, walls_now, kn_pw, cn_pw,
                           dt_s, clip_attractive, lam_w, False, True)
    return work
