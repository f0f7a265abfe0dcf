"""The construction protocol every engine follows, as functions of simulated time.

funnel:  t in [0, settle_time_s): particles settle in the funnel behind the closed gate.
         t = settle_time_s: the gate is removed (instantly) and the funnel plates start rising
         at funnel_rise_speed_m_s; they keep rising to the end of the run.
rain:    no funnel; the particles fall from rest from their release rows from t = 0.
Both:    a particle whose centre falls below LOST_BELOW_Z_M has left the base and is removed
         (counted in n_lost).  From t >= end.min_time_s, every end.check_interval_s the mean
         kinetic energy per remaining particle is compared with
         end.kinetic_energy_per_particle_J; below it the run ends (status ok, unless particles
         are still in the funnel: that run failed, "clogged").  At end.max_time_s without
         settling the run failed, "did not settle".
"""

LOST_BELOW_Z_M = -0.01


def gate_open_time_s(scene):
    return scene["construction"]["settle_time_s"] if scene["construction"]["method"] == "funnel" \
        else 0.0


def funnel_lift_m(scene, t_s):
    """Height the funnel (plates and gate) has risen at time t."""
    c = scene["construction"]
    if c["method"] != "funnel":
        return 0.0
    return max(0.0, t_s - c["settle_time_s"]) * c["funnel_rise_speed_m_s"]


def outlet_height_m(scene, t_s):
    return scene["geometry"]["outlet_gap_m"] + funnel_lift_m(scene, t_s)


def in_funnel_mask(scene, t_s, z_m):
    """Particles whose centre is above the outlet (still in or above the funnel)."""
    import numpy as np
    if scene["construction"]["method"] != "funnel":
        return np.zeros(len(z_m), dtype=bool)
    return np.asarray(z_m) > outlet_height_m(scene, t_s)
