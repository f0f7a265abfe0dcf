"""Energies and overlaps of a particle state in the (x, z) plane, from positions and velocities.

Used to watch runs for creeping energy and deep contacts.  Elastic energy counts the normal
springs only (0.5 kn overlap^2, pairs and walls); tangential spring energy needs the engines'
contact history, which their outputs do not carry.
"""
import numpy as np
from scipy.spatial import cKDTree

from scene.derived import INERTIA_FACTOR


def pair_overlaps_m(x_m, z_m, radius_m):
    """Overlaps r_i + r_j - |x_i - x_j| > 0 of every touching pair, and the pairs' smaller radii."""
    xz = np.column_stack([x_m, z_m])
    pairs = cKDTree(xz).query_pairs(2.0 * float(np.max(radius_m)), output_type="ndarray")
    if len(pairs) == 0:
        return np.zeros(0), np.zeros(0)
    i, j = pairs[:, 0], pairs[:, 1]
    d = (radius_m[i] + radius_m[j]) - np.hypot(x_m[i] - x_m[j], z_m[i] - z_m[j])
    keep = d > 0
    return d[keep], np.minimum(radius_m[i], radius_m[j])[keep]


def base_overlaps_m(x_m, z_m, radius_m, half_length_m):
    """Overlaps with the base z = 0, |x| <= half_length_m (a particle's own radius is the smaller)."""
    d = radius_m - z_m
    keep = (d > 0) & (np.abs(x_m) <= half_length_m)
    return d[keep], radius_m[keep]


def max_overlap_fraction_of_radius(x_m, z_m, radius_m, half_length_m):
    """Deepest contact as a fraction of the smaller radius (the engine's blow-up measure)."""
    dp, rp = pair_overlaps_m(x_m, z_m, radius_m)
    db, rb = base_overlaps_m(x_m, z_m, radius_m, half_length_m)
    fr = np.concatenate([dp / rp, db / rb]) if len(dp) + len(db) else np.zeros(1)
    return float(fr.max())


def kinetic_energy_J(mass_kg, radius_m, vx, vz, omega, inertia):
    i_kg_m2 = INERTIA_FACTOR[inertia] * mass_kg * radius_m ** 2
    return float(np.sum(0.5 * mass_kg * (vx ** 2 + vz ** 2) + 0.5 * i_kg_m2 * omega ** 2))


def energy_terms_J(frame, mass_kg, radius_m, contact, inertia, gravity_m_s2, half_length_m):
    """{kinetic, potential (m g z), elastic_normal, total} of one frame {x_m, z_m, vx_m_s, ...}."""
    x, z = frame["x_m"], frame["z_m"]
    ke = kinetic_energy_J(mass_kg, radius_m, frame["vx_m_s"], frame["vz_m_s"],
                          frame["omega_y_rad_s"], inertia)
    pe = float(np.sum(mass_kg * gravity_m_s2 * z))
    dp, _ = pair_overlaps_m(x, z, radius_m)
    db, _ = base_overlaps_m(x, z, radius_m, half_length_m)
    el = 0.5 * contact["particle_particle"]["kn_N_m"] * float(np.sum(dp ** 2)) + \
        0.5 * contact["particle_wall"]["kn_N_m"] * float(np.sum(db ** 2))
    return {"kinetic_J": ke, "potential_J": pe, "elastic_normal_J": el, "total_J": ke + pe + el}


def energy_series(traj, mass_kg, radius_m, contact, inertia, gravity_m_s2, half_length_m):
    """Energy terms at every recorded frame of an engine.api-style trajectory dict."""
    rows = []
    for k, t in enumerate(traj["t_s"]):
        frame = {f: traj[f][k] for f in ("x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s")}
        row = energy_terms_J(frame, mass_kg, radius_m, contact, inertia, gravity_m_s2,
                             half_length_m)
        row["t_s"] = float(t)
        rows.append(row)
    return rows


def largest_rise_J(values):
    """Largest rise of a series above its running minimum (0 for a non-increasing series)."""
    v = np.asarray(values, dtype=float)
    return float(np.max(v - np.minimum.accumulate(v)))
