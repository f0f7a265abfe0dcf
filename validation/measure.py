"""Observables read off an engine's trajectory, the same way for every engine.

A trajectory is the dict every runner returns (engine.api.run_particles): t_s (n_rec,);
x_m, z_m, vx_m_s, vz_m_s, omega_y_rad_s, wall_fn_N (n_rec, N).

Impacts are read on the free flight before and after the contact, where motion is a straight
line at constant velocity in every engine (whatever half-step the engine reports its velocity
at), so the rebound and the contact's start and end are exact readings, not sampled ones:

* first touch: the incoming line's overlap d(t) = d(0) + v_in t reaches 0;
* end of force: on the outgoing line, clipped law: kn d + cn d' = 0, i.e. d = (cn / kn) v_out
  (the engine's force went to zero there and the particles then flew apart); unclipped: d = 0.
"""
import math

import numpy as np


def _last(a):
    return np.asarray(a)[-1]


def _first(a):
    return np.asarray(a)[0]


# ---------------------------------------------------------------- normal impact

def pair_normal_overlap_and_speed(traj, radius_m, record):
    """(overlap d, approach speed d') of particles 0 and 1 at a record, along their line."""
    x, z = np.asarray(traj["x_m"])[record], np.asarray(traj["z_m"])[record]
    vx, vz = np.asarray(traj["vx_m_s"])[record], np.asarray(traj["vz_m_s"])[record]
    dx, dz = x[1] - x[0], z[1] - z[0]
    dist = math.hypot(dx, dz)
    nx, nz = dx / dist, dz / dist
    d = radius_m[0] + radius_m[1] - dist
    approach = -((vx[1] - vx[0]) * nx + (vz[1] - vz[0]) * nz)
    return d, approach


def wall_normal_overlap_and_speed(traj, radius_m, record, wall):
    """(overlap, approach speed) of particle 0 on a straight wall, from its centre distance."""
    nx, nz = wall.normal
    x, z = np.asarray(traj["x_m"])[record][0], np.asarray(traj["z_m"])[record][0]
    vx, vz = np.asarray(traj["vx_m_s"])[record][0], np.asarray(traj["vz_m_s"])[record][0]
    dist = (x - wall.x0_m) * nx + (z - wall.z0_m) * nz
    return radius_m[0] - dist, -(vx * nx + vz * nz)


def impact_restitution_and_duration(traj, overlap_and_speed, kn_N_m, cn_kg_s, clip):
    """(restitution, contact duration) from the first and last record (module docstring)."""
    t = np.asarray(traj["t_s"])
    d0, v_in = overlap_and_speed(0)
    d1, approach_out = overlap_and_speed(len(t) - 1)
    v_out = -approach_out
    if v_in <= 0:
        raise ValueError("the particles do not approach at the first record")
    if d0 >= 0:
        raise ValueError("the particles already touch at the first record")
    t_touch = t[0] - d0 / v_in
    if v_out <= 0:
        return 0.0, math.inf
    d_end = (cn_kg_s / kn_N_m) * v_out if clip else 0.0
    # outgoing line: d(t) = d1 - v_out (t - t_last); solve d(t) = d_end
    t_end = t[-1] + (d1 - d_end) / v_out
    return v_out / v_in, t_end - t_touch


def overlap_after_touch(traj, overlap_and_speed):
    """(time since first touch, overlap) at the last record, for a contact that never opens."""
    t = np.asarray(traj["t_s"])
    d0, v_in = overlap_and_speed(0)
    if v_in <= 0 or d0 >= 0:
        raise ValueError("the particles must approach from apart at the first record")
    t_touch = t[0] - d0 / v_in
    d1, _ = overlap_and_speed(len(t) - 1)
    return t[-1] - t_touch, d1


# ---------------------------------------------------------------- oblique impact on a wall

def contact_point_slip_m_s(vx, omega_y, radius_m):
    """Slip of the contact point of a particle on a +z wall (tangent +x)."""
    return vx - radius_m * omega_y


def wall_rebound(traj, radius_m, inertia_kg_m2, mass_kg):
    """Velocities of particle 0 before (first record) and after (last) an impact on the base."""
    first = {k: float(_first(traj[k])[0]) for k in ("vx_m_s", "vz_m_s", "omega_y_rad_s")}
    last = {k: float(_last(traj[k])[0]) for k in ("vx_m_s", "vz_m_s", "omega_y_rad_s")}
    u_in = contact_point_slip_m_s(first["vx_m_s"], first["omega_y_rad_s"], radius_m)
    u_out = contact_point_slip_m_s(last["vx_m_s"], last["omega_y_rad_s"], radius_m)
    ke = lambda s: 0.5 * mass_kg * (s["vx_m_s"] ** 2 + s["vz_m_s"] ** 2) + \
        0.5 * inertia_kg_m2 * s["omega_y_rad_s"] ** 2
    return {
        "vt_out_m_s": last["vx_m_s"],
        "vn_out_m_s": last["vz_m_s"],
        "omega_out_rad_s": last["omega_y_rad_s"],
        "tangential_restitution": -u_out / u_in if u_in != 0 else math.nan,
        "rebound_angle_deg": math.degrees(math.atan2(last["vx_m_s"], last["vz_m_s"])),
        "energy_ratio": ke(last) / ke(first),
    }


# ---------------------------------------------------------------- sliding to rolling

def sliding_deceleration_m_s2(traj, t_roll_s, window=(0.15, 0.75)):
    """-slope of v_x(t) fitted over the middle of the sliding phase."""
    t = np.asarray(traj["t_s"])
    vx = np.asarray(traj["vx_m_s"])[:, 0]
    sel = (t >= window[0] * t_roll_s) & (t <= window[1] * t_roll_s)
    if sel.sum() < 3:
        raise ValueError("too few records in the sliding phase")
    slope = np.polyfit(t[sel], vx[sel], 1)[0]
    return -slope


def rolling_speed_m_s(traj, t_from_s, period_s):
    """Mean v_x over a whole number of tangential oscillation periods from t_from_s to the end
    (the stuck tangential spring keeps ringing without a tangential dashpot)."""
    t = np.asarray(traj["t_s"])
    vx = np.asarray(traj["vx_m_s"])[:, 0]
    span = t[-1] - t_from_s
    n_periods = math.floor(span / period_s)
    if n_periods < 1:
        raise ValueError("the rolling window is shorter than one tangential period")
    sel = (t >= t[-1] - n_periods * period_s)
    # trapezoidal mean over the window
    ts, vs = t[sel], vx[sel]
    return float(np.trapezoid(vs, ts) / (ts[-1] - ts[0]))


# ---------------------------------------------------------------- statics

def base_force_N(traj, average_fraction):
    """Total normal force on the walls, averaged over the last part of the run."""
    t = np.asarray(traj["t_s"])
    fn = np.asarray(traj["wall_fn_N"]).sum(axis=1)
    sel = t >= t[-1] - average_fraction * (t[-1] - t[0])
    return float(fn[sel].mean())


# ---------------------------------------------------------------- rolling resistance (case 8)

def along_wall(traj, wall):
    """(t, displacement along the wall from the start, speed along it) of particle 0; the
    wall's direction a -> b."""
    t = np.asarray(traj["t_s"])
    ux, uz = wall.x1_m - wall.x0_m, wall.z1_m - wall.z0_m
    n = np.hypot(ux, uz)
    ux, uz = ux / n, uz / n
    x, z = np.asarray(traj["x_m"])[:, 0], np.asarray(traj["z_m"])[:, 0]
    vx, vz = np.asarray(traj["vx_m_s"])[:, 0], np.asarray(traj["vz_m_s"])[:, 0]
    return t, (x - x[0]) * ux + (z - z[0]) * uz, vx * ux + vz * uz


def rolling_deceleration_m_s2(traj, wall, t_stop_s, window=(0.2, 0.8)):
    """-slope of the speed along the wall fitted over the middle of the rolling phase."""
    t, _, v = along_wall(traj, wall)
    sel = (t >= window[0] * t_stop_s) & (t <= window[1] * t_stop_s)
    if sel.sum() < 3:
        raise ValueError("too few records in the rolling phase")
    return -np.polyfit(t[sel], v[sel], 1)[0]


def stopping_distance_m(traj, wall):
    """Displacement along the wall where the speed first reaches 0 (linear interpolation)."""
    t, s, v = along_wall(traj, wall)
    k = np.flatnonzero((v[:-1] > 0) & (v[1:] <= 0))
    if not len(k):
        raise ValueError("the particle never stops")
    k = k[0]
    f = v[k] / (v[k] - v[k + 1])
    return s[k] + f * (s[k + 1] - s[k])


def incline_acceleration_m_s2(traj, wall, t_from_s):
    """Slope of the speed along the wall after t_from (least squares over the ringing)."""
    t, _, v = along_wall(traj, wall)
    sel = t >= t_from_s
    if sel.sum() < 3:
        raise ValueError("too few records after the start")
    return np.polyfit(t[sel], v[sel], 1)[0]


def largest_displacement_m(traj, wall):
    return float(np.max(np.abs(along_wall(traj, wall)[1])))


def oscillation_period_s(traj):
    """Mean period of v_x(t) of particle 0 from its first to its last upward zero crossing
    (linear interpolation)."""
    t = np.asarray(traj["t_s"])
    v = np.asarray(traj["vx_m_s"])[:, 0]
    k = np.flatnonzero((v[:-1] < 0) & (v[1:] >= 0))
    if len(k) < 2:
        raise ValueError("fewer than two upward zero crossings")
    tc = t[k] - v[k] * (t[k + 1] - t[k]) / (v[k + 1] - v[k])
    return (tc[-1] - tc[0]) / (len(tc) - 1)
