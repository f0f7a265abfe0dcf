"""The construction protocol every engine follows, as functions of simulated time.

funnel:  t in [0, settle_time_s): particles settle in the funnel behind the closed gate.
         t = settle_time_s: the gate is removed (instantly) and the funnel plates start rising
         at funnel_rise_speed_m_s; they keep rising to the end of the run.
rain:    no funnel; the particles fall from rest from their release rows from t = 0.
Both:    a particle whose centre falls below LOST_BELOW_Z_M has left the base and is removed
         (counted in n_lost).  From t >= end.min_time_s, every end.check_interval_s the heap is
         tested for rest (heap_at_rest): no particle may be airborne (touching neither a
         particle nor a wall), and the kinetic energy of the heap particles plus the vertical
         kinetic energy (1/2 m vz^2) of the other particles on a wall, per heap particle, must be
         below end.kinetic_energy_per_particle_J.  Heap particles (heap_members): at least two
         particle-particle contacts, or one and no wall contact (a particle resting on another).
         Left out with their horizontal motion: particles on a wall with at most one particle
         contact -- free spheres and pairs of spheres rolling together on the base, which with
         no rolling resistance in this contact law roll at constant speed until they fall off a
         base end and would otherwise hold a settled heap's run open for seconds (a bouncing one
         still counts).  At rest the run ends (status ok, unless particles are still in the
         funnel: that run failed, "clogged").  At end.max_time_s without rest the run failed,
         "did not settle".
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


def heap_members(n_particle_contacts, touches_wall):
    """Heap particles of the end test: at least two particle-particle contacts, or one and no
    wall contact.  A sphere on a wall with one particle contact is not in the heap: it is one of
    a pair rolling together on the base (or a toe particle leaning on the heap, at rest anyway)."""
    import numpy as np
    n = np.asarray(n_particle_contacts)
    on_wall = np.asarray(touches_wall, dtype=bool)
    return (n >= 2) | ((n == 1) & ~on_wall)


def heap_at_rest(kinetic_energy_J, vertical_kinetic_energy_J, n_particle_contacts,
                 touches_wall, threshold_J):
    """End test of the protocol: (at rest?, heap energy per heap particle [J], n airborne).

    Per particle: kinetic_energy_J (translational + rotational), vertical_kinetic_energy_J
    (1/2 m vz^2), n_particle_contacts (overlaps with other particles), touches_wall (overlap
    with a wall: the base, z - r < 0, or a funnel plate).  Heap (heap_members): two particle
    contacts or more, or one and no wall.  Heap energy: kinetic energy of the heap particles
    plus the vertical kinetic energy of the other particles on a wall.  Airborne: no particle
    contact and no wall.  With no heap particle at all the mean kinetic energy over all
    particles is used.
    """
    import numpy as np
    ke = np.asarray(kinetic_energy_J, dtype=float)
    n_pp = np.asarray(n_particle_contacts)
    on_wall = np.asarray(touches_wall, dtype=bool)
    heap = heap_members(n_pp, on_wall)
    airborne = int(np.count_nonzero((n_pp == 0) & ~on_wall))
    if heap.any():
        off_heap_on_wall = ~heap & on_wall
        energy = ke[heap].sum() + \
            np.asarray(vertical_kinetic_energy_J, dtype=float)[off_heap_on_wall].sum()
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
