"""Numba kernels of the 2D engine: contact law, walls, neighbour list, velocity Verlet steps.

Every kernel takes all its parameters as arguments (no module state) and is compiled with
cache=True.  Conventions are LIGGGHTS' (`pair_style gran model hooke/stiffness tangential
history`, absolute damping, fix nve/sphere); engine/README.md lists what was matched and where.

Geometry of a contact (pair i-j or particle i on a wall, the wall playing j):
  en = (x_i - x_j) / |x_i - x_j|          unit normal, from j to i
  t  = (-en_z, en_x)                       unit tangent in the x-z plane
  delta = r_i + r_j - |x_i - x_j|          overlap (wall: r_j = 0, x_j = closest wall point)
  vn = (v_i - v_j) . en                    normal relative velocity, > 0 separating
  u  = (v_i - v_j) . t + c_i w_i + c_j w_j relative tangential speed of the contact points,
                                           c = r - delta/2 (LIGGGHTS' contact radius), w = omega_y
The force on i is Fn en + Ft t (on j the opposite); the torques (y) are c_i Ft on i, c_j Ft on j.
"""
import math

import numpy as np
from numba import njit

# failure kinds written to fail[0] by the kernels
FAIL_NONE = 0
FAIL_OVERLAP = 1


@njit(cache=True)
def spring_dashpot_coulomb(delta_m, vn_m_s, u_m_s, shear_m, kn_N_m, kt_N_m, cn_kg_s, ct_kg_s,
                           friction, clip_attractive, dt_history_s):
    """The contact law shared by pairs and walls: (Fn, Ft, new tangential displacement).

    Normal: Fn = kn delta - cn vn (dashpot on the approach speed), set to 0 where negative when
    clip_attractive (LIGGGHTS limitForce).  Tangential (LIGGGHTS tangential_model_history):
    the stored displacement, already projected on the current tangent, grows by u dt; Ft = -kt s;
    if kt |s| > mu |Fn| the force is scaled onto the Coulomb cap and s = -Ft / kt (no dashpot
    while sliding), else the dashpot -ct u is added (so a sticking contact may exceed the cap
    by its dashpot part, as in LIGGGHTS).  dt_history_s = 0 evaluates without updating history.
    """
    fn = kn_N_m * delta_m - cn_kg_s * vn_m_s
    if clip_attractive and fn < 0.0:
        fn = 0.0
    s = shear_m + u_m_s * dt_history_s
    ft = -kt_N_m * s
    ft_shear = kt_N_m * abs(s)
    ft_friction = friction * abs(fn)
    if ft_shear > ft_friction:
        ft *= ft_friction / ft_shear
        if dt_history_s > 0.0:
            s = -ft / kt_N_m
    else:
        ft -= ct_kg_s * u_m_s
    return fn, ft, s


@njit(cache=True)
def pair_forces(n_pairs, pair_i, pair_j, pair_h, x, z, vx, vz, w, radius, fx, fz, ty,
                kn_N_m, kt_N_m, cn_kg_s, ct_kg_s, friction, clip_attractive, dt_history_s,
                overlap_limit_fraction, fail):
    """Add the forces and torques of every touching pair of the list; update its history.

    pair_h[k] is the tangential displacement vector (x, z) of pair k, kept in the tangent plane
    (LIGGGHTS projects it on the current tangent every step); it is reset when the pair is apart.
    Returns the largest overlap; a contact deeper than overlap_limit_fraction of the smaller
    radius sets fail = (FAIL_OVERLAP, i, j).
    """
    overlap_max = 0.0
    for k in range(n_pairs):
        i = pair_i[k]
        j = pair_j[k]
        dx = x[i] - x[j]
        dz = z[i] - z[j]
        ri = radius[i]
        rj = radius[j]
        rsum = ri + rj
        rsq = dx * dx + dz * dz
        if rsq >= rsum * rsum:
            pair_h[k, 0] = 0.0
            pair_h[k, 1] = 0.0
            continue
        dist = math.sqrt(rsq)
        inv = 1.0 / dist
        ex = dx * inv
        ez = dz * inv
        delta = rsum - dist
        if delta > overlap_max:
            overlap_max = delta
        if delta > overlap_limit_fraction * min(ri, rj):
            fail[0] = FAIL_OVERLAP
            fail[1] = i
            fail[2] = j
        ci = ri - 0.5 * delta
        cj = rj - 0.5 * delta
        vrx = vx[i] - vx[j]
        vrz = vz[i] - vz[j]
        vn = vrx * ex + vrz * ez
        # tangent t = (-ez, ex)
        u = ez * -vrx + ex * vrz + ci * w[i] + cj * w[j]
        shear = ez * -pair_h[k, 0] + ex * pair_h[k, 1]
        fn, ft, s = spring_dashpot_coulomb(delta, vn, u, shear, kn_N_m, kt_N_m, cn_kg_s,
                                           ct_kg_s, friction, clip_attractive, dt_history_s)
        pair_h[k, 0] = -s * ez
        pair_h[k, 1] = s * ex
        fxi = fn * ex - ft * ez
        fzi = fn * ez + ft * ex
        fx[i] += fxi
        fz[i] += fzi
        fx[j] -= fxi
        fz[j] -= fzi
        ty[i] += ci * ft
        ty[j] += cj * ft
    return overlap_max


@njit(cache=True)
def closest_point_on_segment(px, pz, ax, az, bx, bz, inv_len_sq):
    """Closest point to p on the segment a-b (endpoints included)."""
    abx = bx - ax
    abz = bz - az
    s = ((px - ax) * abx + (pz - az) * abz) * inv_len_sq
    if s < 0.0:
        s = 0.0
    elif s > 1.0:
        s = 1.0
    return ax + s * abx, az + s * abz


@njit(cache=True)
def wall_forces(n, x, z, vx, vz, w, radius, fx, fz, ty, wall_mask, wall_h, wall_f,
                wax, waz, wbx, wbz, w_inv_len_sq, w_vz, w_active,
                kn_N_m, kt_N_m, cn_kg_s, ct_kg_s, friction, clip_attractive, dt_history_s,
                overlap_limit_fraction, fail):
    """Forces of the walls (segments a-b at their current place, vertical speed w_vz) on the
    particles whose candidate bit (wall_mask, set at neighbour-list builds) is set.

    wall_h[i, k] is the tangential displacement of particle i on wall k, wall_f[i, k] the
    (Fn, Fx, Fz) of that contact at this evaluation (0 when apart).  An inactive wall (the gate
    after it opens) exerts nothing and holds no history.
    Returns (largest overlap, power of the moving walls on the particles [W]).
    """
    overlap_max = 0.0
    power = 0.0
    n_walls = wax.shape[0]
    for i in range(n):
        mask = wall_mask[i]
        if mask == 0:
            continue
        ri = radius[i]
        for k in range(n_walls):
            if (mask >> k) & 1 == 0:
                continue
            if not w_active[k]:
                wall_h[i, k, 0] = 0.0
                wall_h[i, k, 1] = 0.0
                wall_f[i, k, 0] = 0.0
                wall_f[i, k, 1] = 0.0
                wall_f[i, k, 2] = 0.0
                continue
            cx, cz = closest_point_on_segment(x[i], z[i], wax[k], waz[k], wbx[k], wbz[k],
                                              w_inv_len_sq[k])
            dx = x[i] - cx
            dz = z[i] - cz
            rsq = dx * dx + dz * dz
            if rsq >= ri * ri:
                wall_h[i, k, 0] = 0.0
                wall_h[i, k, 1] = 0.0
                wall_f[i, k, 0] = 0.0
                wall_f[i, k, 1] = 0.0
                wall_f[i, k, 2] = 0.0
                continue
            dist = math.sqrt(rsq)
            inv = 1.0 / dist
            ex = dx * inv
            ez = dz * inv
            delta = ri - dist
            if delta > overlap_max:
                overlap_max = delta
            if delta > overlap_limit_fraction * ri:
                fail[0] = FAIL_OVERLAP
                fail[1] = i
                fail[2] = -1 - k
            ci = ri - 0.5 * delta
            vrx = vx[i]
            vrz = vz[i] - w_vz[k]
            vn = vrx * ex + vrz * ez
            u = ez * -vrx + ex * vrz + ci * w[i]
            shear = ez * -wall_h[i, k, 0] + ex * wall_h[i, k, 1]
            fn, ft, s = spring_dashpot_coulomb(delta, vn, u, shear, kn_N_m, kt_N_m, cn_kg_s,
                                               ct_kg_s, friction, clip_attractive, dt_history_s)
            wall_h[i, k, 0] = -s * ez
            wall_h[i, k, 1] = s * ex
            fxi = fn * ex - ft * ez
            fzi = fn * ez + ft * ex
            fx[i] += fxi
            fz[i] += fzi
            ty[i] += ci * ft
            wall_f[i, k, 0] = fn
            wall_f[i, k, 1] = fxi
            wall_f[i, k, 2] = fzi
            power += fzi * w_vz[k]
    return overlap_max, power


@njit(cache=True)
def place_walls(t_s, w0ax, w0az, w0bx, w0bz, w_moves, w_off_s, gate_open_s, rise_m_s,
                wax, waz, wbx, wbz, w_vz, w_active):
    """Walls at time t: funnel walls lifted by rise * max(0, t - gate_open) and moving at the
    rise speed once the gate opened; a wall is active while t < its switch-off time."""
    lifting = t_s > gate_open_s
    lift = (t_s - gate_open_s) * rise_m_s if lifting else 0.0
    for k in range(w0ax.shape[0]):
        dz = lift if w_moves[k] else 0.0
        wax[k] = w0ax[k]
        wbx[k] = w0bx[k]
        waz[k] = w0az[k] + dz
        wbz[k] = w0bz[k] + dz
        w_vz[k] = rise_m_s if (w_moves[k] and lifting) else 0.0
        w_active[k] = t_s < w_off_s[k]
    return lift


@njit(cache=True)
def cell_grid(n, x, z, cell_m):
    """Origin and size of a uniform cell grid over the particles' bounding box; the cell is
    enlarged if needed so that the grid never has more than ~4 cells per particle."""
    xmin = x[0]
    xmax = x[0]
    zmin = z[0]
    zmax = z[0]
    for i in range(1, n):
        if x[i] < xmin:
            xmin = x[i]
        if x[i] > xmax:
            xmax = x[i]
        if z[i] < zmin:
            zmin = z[i]
        if z[i] > zmax:
            zmax = z[i]
    max_cells = 4 * n + 64
    while True:
        ncx = int((xmax - xmin) / cell_m) + 1
        ncz = int((zmax - zmin) / cell_m) + 1
        if ncx * ncz <= max_cells:
            break
        cell_m *= 1.5
    return xmin, zmin, cell_m, ncx, ncz


@njit(cache=True)
def build_pair_list(n, x, z, radius, skin_m, r_max_m, old_i, old_j, old_h, n_old, capacity):
    """Verlet list of the pairs i < j whose gap is below the skin, sorted by (i, j), with the
    tangential history of pairs already in the old list (also sorted by (i, j)) carried over.

    Cells of size 2 r_max + skin; a counting sort puts particles in cells, each particle scans
    the 3x3 block of cells around it.  O(N).  Returns (pair_i, pair_j, pair_h, n_pairs).
    """
    xmin, zmin, cell, ncx, ncz = cell_grid(n, x, z, 2.0 * r_max_m + skin_m)
    n_cells = ncx * ncz
    cell_of = np.empty(n, np.int64)
    start = np.zeros(n_cells + 1, np.int64)
    for i in range(n):
        cx = int((x[i] - xmin) / cell)
        cz = int((z[i] - zmin) / cell)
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

    capacity = max(capacity, 4 * n + 16)
    new_i = np.empty(capacity, np.int32)
    new_j = np.empty(capacity, np.int32)
    found = np.empty(64, np.int64)
    n_new = 0
    for i in range(n):
        c = cell_of[i]
        cz0 = c // ncx
        cx0 = c - cz0 * ncx
        xi = x[i]
        zi = z[i]
        reach = radius[i] + skin_m
        n_found = 0
        for cz in range(max(cz0 - 1, 0), min(cz0 + 2, ncz)):
            for cx in range(max(cx0 - 1, 0), min(cx0 + 2, ncx)):
                cc = cz * ncx + cx
                for m in range(start[cc], start[cc + 1]):
                    j = members[m]
                    if j <= i:
                        continue
                    dx = xi - x[j]
                    dz = zi - z[j]
                    lim = reach + radius[j]
                    if dx * dx + dz * dz < lim * lim:
                        if n_found == found.shape[0]:
                            bigger = np.empty(2 * n_found, np.int64)
                            bigger[:n_found] = found[:n_found]
                            found = bigger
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
            bi = np.empty(capacity, np.int32)
            bj = np.empty(capacity, np.int32)
            bi[:n_new] = new_i[:n_new]
            bj[:n_new] = new_j[:n_new]
            new_i = bi
            new_j = bj
        for a in range(n_found):
            new_i[n_new] = i
            new_j[n_new] = found[a]
            n_new += 1

    new_h = np.zeros((capacity, 2), np.float64)
    # merge of two lists sorted by (i, j): carry the history of surviving pairs
    p = 0
    for k in range(n_new):
        ki = new_i[k]
        kj = new_j[k]
        while p < n_old and (old_i[p] < ki or (old_i[p] == ki and old_j[p] < kj)):
            p += 1
        if p < n_old and old_i[p] == ki and old_j[p] == kj:
            new_h[k, 0] = old_h[p, 0]
            new_h[k, 1] = old_h[p, 1]
    return new_i, new_j, new_h, n_new


@njit(cache=True)
def build_wall_candidates(n, x, z, radius, skin_m, wax, waz, wbx, wbz, w_inv_len_sq, w_active,
                          wall_mask, wall_h, wall_f):
    """Bit k of wall_mask[i] set when particle i is within the skin of active wall k; the
    history and force of dropped candidates are cleared (they are apart anyway)."""
    n_walls = wax.shape[0]
    for i in range(n):
        mask = 0
        for k in range(n_walls):
            near = False
            if w_active[k]:
                cx, cz = closest_point_on_segment(x[i], z[i], wax[k], waz[k], wbx[k], wbz[k],
                                                  w_inv_len_sq[k])
                dx = x[i] - cx
                dz = z[i] - cz
                reach = radius[i] + skin_m
                near = dx * dx + dz * dz < reach * reach
            if near:
                mask |= 1 << k
            else:
                wall_h[i, k, 0] = 0.0
                wall_h[i, k, 1] = 0.0
                wall_f[i, k, 0] = 0.0
                wall_f[i, k, 1] = 0.0
                wall_f[i, k, 2] = 0.0
        wall_mask[i] = mask


@njit(cache=True)
def inverse_length_sq(wax, waz, wbx, wbz, out):
    for k in range(wax.shape[0]):
        lx = wbx[k] - wax[k]
        lz = wbz[k] - waz[k]
        out[k] = 1.0 / (lx * lx + lz * lz)


@njit(cache=True)
def advance(n_steps, step0, dt_s, gx_m_s2, gz_m_s2,
            x, z, vx, vz, w, fx, fz, ty, radius, inv_mass, inv_inertia,
            pair_i, pair_j, pair_h, n_pairs, x_ref, z_ref, lift_ref, skin_m, r_max_m,
            wall_mask, wall_h, wall_f,
            w0ax, w0az, w0bx, w0bz, w_moves, w_off_s, gate_open_s, rise_m_s,
            wax, waz, wbx, wbz, w_inv_len_sq, w_vz, w_active,
            kn_pp, kt_pp, cn_pp, ct_pp, mu_pp, kn_pw, kt_pw, cn_pw, ct_pw, mu_pw,
            clip_attractive, overlap_limit_fraction, fail, stats):
    """n_steps of velocity Verlet as LIGGGHTS' fix nve/sphere does it, from step step0:

        v += dt/2 a;  w += dt/2 tau/I;  x += dt v          (a = F/m + g, forces of the last step)
        rebuild lists if max displacement + wall lift since the last build > skin/2
        forces at the new positions with the half-step velocities
        v += dt/2 a;  w += dt/2 tau/I

    stats (float64): [0] largest overlap seen (max-accumulated), [1] work of the moving walls
    [J] (accumulated), [2] list builds (accumulated).  Stops after the step in which a failure
    is flagged (fail[0] != 0, fail[3] = that step).  Returns
    (steps done, pair_i, pair_j, pair_h, n_pairs, lift_ref).
    """
    n = x.shape[0]
    half = 0.5 * dt_s
    half_skin = 0.5 * skin_m
    done = 0
    for s in range(n_steps):
        d2max = 0.0
        for i in range(n):
            vx[i] += half * (fx[i] * inv_mass[i] + gx_m_s2)
            vz[i] += half * (fz[i] * inv_mass[i] + gz_m_s2)
            w[i] += half * ty[i] * inv_inertia[i]
            x[i] += dt_s * vx[i]
            z[i] += dt_s * vz[i]
            ddx = x[i] - x_ref[i]
            ddz = z[i] - z_ref[i]
            d2 = ddx * ddx + ddz * ddz
            if d2 > d2max:
                d2max = d2
        step = step0 + s + 1
        t = step * dt_s
        lift = place_walls(t, w0ax, w0az, w0bx, w0bz, w_moves, w_off_s, gate_open_s, rise_m_s,
                           wax, waz, wbx, wbz, w_vz, w_active)
        inverse_length_sq(wax, waz, wbx, wbz, w_inv_len_sq)
        if math.sqrt(d2max) + (lift - lift_ref) > half_skin:
            pair_i, pair_j, pair_h, n_pairs = build_pair_list(
                n, x, z, radius, skin_m, r_max_m, pair_i, pair_j, pair_h, n_pairs,
                pair_i.shape[0])
            build_wall_candidates(n, x, z, radius, skin_m, wax, waz, wbx, wbz, w_inv_len_sq,
                                  w_active, wall_mask, wall_h, wall_f)
            for i in range(n):
                x_ref[i] = x[i]
                z_ref[i] = z[i]
            lift_ref = lift
            stats[2] += 1.0
        for i in range(n):
            fx[i] = 0.0
            fz[i] = 0.0
            ty[i] = 0.0
        ov_w, power = wall_forces(n, x, z, vx, vz, w, radius, fx, fz, ty, wall_mask, wall_h,
                                  wall_f, wax, waz, wbx, wbz, w_inv_len_sq, w_vz, w_active,
                                  kn_pw, kt_pw, cn_pw, ct_pw, mu_pw, clip_attractive, dt_s,
                                  overlap_limit_fraction, fail)
        ov_p = pair_forces(n_pairs, pair_i, pair_j, pair_h, x, z, vx, vz, w, radius, fx, fz, ty,
                           kn_pp, kt_pp, cn_pp, ct_pp, mu_pp, clip_attractive, dt_s,
                           overlap_limit_fraction, fail)
        for i in range(n):
            vx[i] += half * (fx[i] * inv_mass[i] + gx_m_s2)
            vz[i] += half * (fz[i] * inv_mass[i] + gz_m_s2)
            w[i] += half * ty[i] * inv_inertia[i]
        stats[0] = max(stats[0], ov_w, ov_p)
        stats[1] += power * dt_s
        done += 1
        if fail[0] != FAIL_NONE:
            fail[3] = step
            break
    return done, pair_i, pair_j, pair_h, n_pairs, lift_ref


@njit(cache=True)
def setup_forces(x, z, vx, vz, w, fx, fz, ty, radius,
                 pair_i, pair_j, pair_h, n_pairs, wall_mask, wall_h, wall_f,
                 wax, waz, wbx, wbz, w_inv_len_sq, w_vz, w_active,
                 kn_pp, kt_pp, cn_pp, ct_pp, mu_pp, kn_pw, kt_pw, cn_pw, ct_pw, mu_pw,
                 clip_attractive, overlap_limit_fraction, fail):
    """Forces of the initial state without touching the history (LIGGGHTS' setup pass)."""
    n = x.shape[0]
    for i in range(n):
        fx[i] = 0.0
        fz[i] = 0.0
        ty[i] = 0.0
    ov_w, _ = wall_forces(n, x, z, vx, vz, w, radius, fx, fz, ty, wall_mask, wall_h, wall_f,
                          wax, waz, wbx, wbz, w_inv_len_sq, w_vz, w_active,
                          kn_pw, kt_pw, cn_pw, ct_pw, mu_pw, clip_attractive, 0.0,
                          overlap_limit_fraction, fail)
    ov_p = pair_forces(n_pairs, pair_i, pair_j, pair_h, x, z, vx, vz, w, radius, fx, fz, ty,
                       kn_pp, kt_pp, cn_pp, ct_pp, mu_pp, clip_attractive, 0.0,
                       overlap_limit_fraction, fail)
    return max(ov_w, ov_p)


@njit(cache=True)
def pair_contact_table(n_pairs, pair_i, pair_j, pair_h, x, z, vx, vz, w, radius,
                       kn_N_m, kt_N_m, cn_kg_s, ct_kg_s, friction, clip_attractive):
    """Touching pairs of the current state: (k, contact x, contact z, Fn, |Ft|) per row,
    evaluated with the stored history and the current velocities, history left unchanged."""
    out = np.empty((n_pairs, 5), np.float64)
    m = 0
    for k in range(n_pairs):
        i = pair_i[k]
        j = pair_j[k]
        dx = x[i] - x[j]
        dz = z[i] - z[j]
        rsum = radius[i] + radius[j]
        rsq = dx * dx + dz * dz
        if rsq >= rsum * rsum:
            continue
        dist = math.sqrt(rsq)
        ex = dx / dist
        ez = dz / dist
        delta = rsum - dist
        ci = radius[i] - 0.5 * delta
        cj = radius[j] - 0.5 * delta
        vrx = vx[i] - vx[j]
        vrz = vz[i] - vz[j]
        vn = vrx * ex + vrz * ez
        u = ez * -vrx + ex * vrz + ci * w[i] + cj * w[j]
        shear = ez * -pair_h[k, 0] + ex * pair_h[k, 1]
        fn, ft, _ = spring_dashpot_coulomb(delta, vn, u, shear, kn_N_m, kt_N_m, cn_kg_s,
                                           ct_kg_s, friction, clip_attractive, 0.0)
        out[m, 0] = k
        out[m, 1] = x[i] - ci * ex
        out[m, 2] = z[i] - ci * ez
        out[m, 3] = fn
        out[m, 4] = abs(ft)
        m += 1
    return out[:m]


@njit(cache=True)
def elastic_energy(n_pairs, pair_i, pair_j, x, z, radius, kn_pp, wall_mask,
                   wax, waz, wbx, wbz, w_inv_len_sq, w_active, kn_pw):
    """Normal spring energy sum kn delta^2 / 2 of the current state (pairs and walls)."""
    e = 0.0
    for k in range(n_pairs):
        i = pair_i[k]
        j = pair_j[k]
        dx = x[i] - x[j]
        dz = z[i] - z[j]
        delta = radius[i] + radius[j] - math.sqrt(dx * dx + dz * dz)
        if delta > 0.0:
            e += 0.5 * kn_pp * delta * delta
    for i in range(x.shape[0]):
        for k in range(wax.shape[0]):
            if (wall_mask[i] >> k) & 1 and w_active[k]:
                cx, cz = closest_point_on_segment(x[i], z[i], wax[k], waz[k], wbx[k], wbz[k],
                                                  w_inv_len_sq[k])
                delta = radius[i] - math.sqrt((x[i] - cx) ** 2 + (z[i] - cz) ** 2)
                if delta > 0.0:
                    e += 0.5 * kn_pw * delta * delta
    return e
