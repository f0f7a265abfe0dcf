"""High-accuracy reference: the contact ODE of one impact, solved with scipy (DOP853 + events).

This is the continuous-time model the engines discretise, with no closed form needed:

  normal   m_n d'' = -F_n,   F_n = kn d + cn d'   (clipped: max(0, .))
  slip     u = v_t - R omega_y of the contact point; m v_t' = F_t,  I omega_y' = -R F_t
  stick    xi' = u,  F_t = -kt xi - ct u
  slide    kt |xi| reached mu |F_n|: xi stays on the cap, xi = s mu |F_n| / kt (s = sign xi),
           F_t = -s mu |F_n| (no dashpot); it sticks again once the spring would unload,
           i.e. when s u < mu |F_n|' / kt.

The stick/slide test is made on the spring force alone and the cap uses |F_n|, as LIGGGHTS'
tangential_model_history, YADE's Law2_ScGeom_ViscElPhys_Basic and engine/kernels.py do.  The
contact starts at first touch (d = 0, d' = v_n0 > 0) and ends when the (clipped) force reaches
zero, or, unclipped, when d returns to zero.  Each stick/slide phase is integrated separately,
the switches located as events, at rtol 1e-12.

Lever arm: ``lever="contact radius"`` (default) is R - d/2, LIGGGHTS' contact radius, which
engine/kernels.py and YADE's mid-overlap contact point also use, so the ODE is exactly the
engines' continuous model; ``lever="rigid"`` is R, the rigid-body idealisation of the closed forms
in validation.analytic (the two differ by order d/R, below 0.3 % in the cases).
"""
import math

import numpy as np
from scipy.integrate import solve_ivp

RTOL = 1e-12
# absolute tolerance per state, as a fraction of its natural scale
ATOL_FRACTION = 1e-14
MAX_PHASES = 200
STICK, SLIDE_POS, SLIDE_NEG = "stick", "slide+", "slide-"


def wall_impact(kn_N_m, kt_N_m, cn_kg_s, ct_kg_s, friction, mass_kg, inertia_kg_m2, radius_m,
                vn0_m_s, vt0_m_s=0.0, omega0_rad_s=0.0, clip=True, normal_mass_kg=None,
                lever="contact radius"):
    """Solve one impact; returns a dict with the rebound state and the contact history.

    normal_mass_kg: effective mass of the normal motion (default the particle's own mass, a
    wall; m/2 for a head-on pair of identical particles, whose tangential part is then unused).
    Keys: vn_m_s (normal velocity after, positive away from the wall), vt_m_s, omega_y_rad_s,
    contact_time_s (first touch to the end of the force), phases [(mode, t_start_s)], and
    separation_overlap_m (overlap left when the force ends).
    """
    m_n = mass_kg if normal_mass_kg is None else normal_mass_kg
    if lever not in ("contact radius", "rigid"):
        raise ValueError(f"lever must be 'contact radius' or 'rigid', got {lever!r}")
    overlap_share = 0.5 if lever == "contact radius" else 0.0

    def arm(d):
        return radius_m - overlap_share * d
    w0 = math.sqrt(kn_N_m / m_n)
    d_scale = max(abs(vn0_m_s), abs(vt0_m_s), abs(radius_m * omega0_rad_s)) / w0
    v_scale = max(abs(vn0_m_s), abs(vt0_m_s), abs(radius_m * omega0_rad_s))
    atol = ATOL_FRACTION * np.array([d_scale, v_scale, d_scale, v_scale, v_scale / radius_m])

    def normal_force(d, dd):
        f = kn_N_m * d + cn_kg_s * dd
        return max(f, 0.0) if clip else f

    def normal_force_rate(d, dd):
        """d|F_n|/dt (F_n > 0 inside a clipped contact)."""
        f = kn_N_m * d + cn_kg_s * dd
        ddd = -normal_force(d, dd) / m_n
        rate = kn_N_m * dd + cn_kg_s * ddd
        return rate if f >= 0 else -rate

    def slip(y):
        return y[3] - arm(y[0]) * y[4]

    def tangential_force(y, mode):
        d, dd, xi = y[0], y[1], y[2]
        if mode == STICK:
            return -kt_N_m * xi - ct_kg_s * slip(y)
        s = 1.0 if mode == SLIDE_POS else -1.0
        return -s * friction * abs(normal_force(d, dd))

    def rhs(mode):
        def f(t, y):
            d, dd = y[0], y[1]
            fn = normal_force(d, dd)
            ft = tangential_force(y, mode)
            if mode == STICK:
                dxi = slip(y)
            else:
                s = 1.0 if mode == SLIDE_POS else -1.0
                dxi = s * friction * normal_force_rate(d, dd) / kt_N_m
            return [dd, -fn / m_n, dxi, ft / mass_kg, -arm(d) * ft / inertia_kg_m2]
        return f

    def contact_end(t, y):
        return (kn_N_m * y[0] + cn_kg_s * y[1]) if clip else y[0]
    contact_end.terminal, contact_end.direction = True, -1

    def cap_events():
        def reach_pos(t, y):
            return kt_N_m * y[2] - friction * abs(normal_force(y[0], y[1]))
        def reach_neg(t, y):
            return -kt_N_m * y[2] - friction * abs(normal_force(y[0], y[1]))
        for ev in (reach_pos, reach_neg):
            ev.terminal, ev.direction = True, 1
        return [reach_pos, reach_neg]

    def unload_event(mode):
        s = 1.0 if mode == SLIDE_POS else -1.0
        def unload(t, y):
            return s * slip(y) - friction * normal_force_rate(y[0], y[1]) / kt_N_m
        unload.terminal, unload.direction = True, -1
        return unload

    # initial mode: a dashpot gives a finite cap at first touch (stick); an elastic normal
    # spring starts from a zero cap, so the spring slides at once if it loads faster than it
    u0 = vt0_m_s - radius_m * omega0_rad_s
    mode = STICK
    if kt_N_m > 0 and friction * normal_force(0.0, vn0_m_s) == 0.0:
        if kt_N_m * abs(u0) > friction * kn_N_m * vn0_m_s:
            mode = SLIDE_POS if u0 > 0 else SLIDE_NEG
    if kt_N_m == 0:
        raise ValueError("the reference ODE needs a tangential spring (kt > 0)")

    t, y = 0.0, np.array([0.0, vn0_m_s, 0.0, vt0_m_s, omega0_rad_s])
    t_max = 50.0 * math.pi / w0 + 100.0 * cn_kg_s / kn_N_m
    phases = [(mode, 0.0)]
    for _ in range(MAX_PHASES):
        events = [contact_end] + (cap_events() if mode == STICK else [unload_event(mode)])
        sol = solve_ivp(rhs(mode), (t, t_max), y, method="DOP853", rtol=RTOL, atol=atol,
                        events=events)
        hit = [(te[0], k) for k, te in enumerate(sol.t_events) if len(te)]
        if not hit:
            raise RuntimeError(f"contact did not end within {t_max:.3g} s")
        t_hit, k = min(hit)
        y = sol.y_events[k][0].copy()
        t = t_hit
        if k == 0:
            break
        if mode == STICK:
            mode = SLIDE_POS if k == 1 else SLIDE_NEG
        else:
            s = 1.0 if mode == SLIDE_POS else -1.0
            y[2] = s * friction * abs(normal_force(y[0], y[1])) / kt_N_m
            mode = STICK
        phases.append((mode, t))
    else:
        raise RuntimeError(f"more than {MAX_PHASES} stick/slide phases")
    return {"vn_m_s": -y[1], "vt_m_s": y[3], "omega_y_rad_s": y[4], "contact_time_s": t,
            "separation_overlap_m": y[0], "phases": phases}


def normal_impact(kn_N_m, cn_kg_s, m_eff_kg, v0_m_s, clip=True):
    """Head-on impact (no tangential motion): (restitution, contact_time_s)."""
    r = wall_impact(kn_N_m, kn_N_m, cn_kg_s, 0.0, 1.0, m_eff_kg, 0.4 * m_eff_kg, 1.0, v0_m_s,
                    clip=clip)
    return r["vn_m_s"] / v0_m_s, r["contact_time_s"]
