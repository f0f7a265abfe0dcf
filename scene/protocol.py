"""The construction protocol every engine follows, as functions of simulated time.

funnel:  t in [0, settle_time_s): particles settle in the funnel behind the closed gate.
         t = settle_time_s: the gate is removed (instantly) and the funnel plates start rising
         at funnel_rise_speed_m_s; they keep rising to the end of the run.
rain:    no funnel; the particles fall from rest from their release rows from t = 0.
Both:    a particle whose centre falls below LOST_BELOW_Z_M has left the base and is removed
         (counted in n_lost).  From t >= end.min_time_s, every end.check_interval_s the heap is
         tested for rest (heap_at_rest): no particle may be airborne (touching neither a
         particle nor a wall), and the kinetic energy of the heap particles
         (those with at least one particle-particle contact) plus the vertical kinetic energy
         (1/2 m vz^2) of the free particles on a wall, per heap particle, must be below
         end.kinetic_energy_per_particle_J.  Free spheres rolling on the base are thus left out
         (a bouncing one is not): with no rolling resistance in this contact law they roll at constant speed
         until they fall off a base end, and would otherwise hold a settled heap's run open for
         seconds.  At rest the run ends (status ok, unless particles are still in the funnel:
         that run failed, "clogged").  At end.max_time_s without rest the run failed, "did not
         settle".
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


def heap_at_rest(kinetic_energy_J, vertical_kinetic_energy_J, has_particle_contact,
                 touches_wall, threshold_J):
    """End test of the protocol: (at rest?, heap energy per heap particle [J], n airborne).

    Per particle: kinetic_energy_J (translational + rotational), vertical_kinetic_energy_J
    (1/2 m vz^2), has_particle_contact (overlap with another particle), touches_wall (overlap
    with a wall: the base, z - r < 0, or a funnel plate).  Heap energy: kinetic energy of the
    heap particles plus the vertical kinetic energy of the free particles on a wall.  With no heap particle at all
    the mean kinetic energy over all particles is used.
    """
    import numpy as np
    ke = np.asarray(kinetic_energy_J, dtype=float)
    heap = np.asarray(has_particle_contact, dtype=bool)
    on_base = np.asarray(touches_wall, dtype=bool)
    airborne = int(np.count_nonzero(~heap & ~on_base))
    if heap.any():
        free_on_base = ~heap & on_base
        energy = ke[heap].sum() + np.asarray(vertical_kinetic_energy_J, dtype=float)[free_on_base].sum()
        per_particle = float(energy / np.count_nonzero(heap))
    else:
        per_particle = float(ke.mean()) if len(ke) else 0.0
    return airborne == 0 and per_particle < threshold_J, per_particle, airborne


def in_funnel_mask(scene, t_s, z_m):
    """Particles whose centre is above the outlet (still in or above the funnel)."""
    import numpy as np
    if scene["construction"]["method"] != "funnel":
        return np.zeros(len(z_m), dtype=bool)
    return np.asarray(z_m) > outlet_height_m(scene, t_s)
