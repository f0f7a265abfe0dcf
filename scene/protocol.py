"""The construction protocol every engine follows, as functions of simulated time.

funnel:  t in [0, settle_time_s): particles settle in the funnel behind the closed gate.
         t = settle_time_s: the gate is removed (instantly) and the funnel plates start rising
         at funnel_rise_speed_m_s; they keep rising to the end of the run.
rain:    no funnel; the particles fall from rest from their release rows from t = 0.
Both:    a particle whose centre falls below LOST_BELOW_Z_M has left the base and is removed
         (counted in n_lost).  From t >= end.min_time_s, every end.check_interval_s the heap is
         tested for rest (heap_at_rest).  The heap (heap_cluster) is the contact cluster
         (particles linked by particle-particle contacts) that holds the particle with a
         contact nearest to the base centre, under the outlet.  No particle may be airborne
         (no particle contact, no wall, not the heap), and the kinetic energy of the heap plus
         the vertical kinetic energy (1/2 m vz^2) of every other particle, per heap particle,
         must be below end.kinetic_energy_per_particle_J.  So debris that left the heap -- single spheres,
         pairs and little carts of spheres rolling together on the base, which with no rolling
         resistance in this contact law roll at constant speed until they fall off a base end
         and would otherwise hold a settled heap's run open for seconds -- counts only with its
         vertical motion (a bouncing or falling one still holds the run).  The heap must be at
         rest at end.rest_checks consecutive checks (rest_checks, default 1).  Then the run ends
         (status ok, unless particles are still in the funnel: that run failed, "clogged").
         A rising funnel that lets no particle out while it rises CLOG_RISE_DIAMETERS largest
         diameters has clogged (an arch over the outlet rides up with it): at the check where
         the count of particles in the funnel has not changed for clog_window_steps, the run
         failed, "clogged" (funnel_clogged).  At end.max_time_s without rest the run failed,
         "did not settle".  Order at a check: at rest, then clogged, then out of time.
"""
from dataclasses import dataclass

from scene.derived import diameter_range_m
from scene.schema import setting

LOST_BELOW_Z_M = -0.01
# A pile's apex under the outlet holds the flow back only until the funnel has risen about a
# diameter; an arch across the outlet rides up with the funnel for good.
CLOG_RISE_DIAMETERS = 5.0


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


def clog_window_steps(scene):
    """Steps a non-empty rising funnel may keep its particle count before the run fails
    "clogged": the time to rise CLOG_RISE_DIAMETERS largest diameters, in steps (rounded as
    the deck rounds times); None without a rising funnel (rain, or a funnel that stays)."""
    c = scene["construction"]
    if c["method"] != "funnel" or c["funnel_rise_speed_m_s"] <= 0:
        return None
    window_s = CLOG_RISE_DIAMETERS * diameter_range_m(scene)[1] / c["funnel_rise_speed_m_s"]
    return max(1, round(window_s / scene["numerics"]["dt_s"]))


def step_count(time_s, dt_s):
    """A protocol time as a step number: the nearest step (LIGGGHTS' round(), every engine)."""
    return int(round(time_s / dt_s))


@dataclass(frozen=True)
class StepSchedule:
    """Every step number of the protocol, computed once (step_schedule) and handed to every
    engine: ours reads it, the LIGGGHTS variables and YADE's input are rendered from it, so
    one scene gives the same gate, check and output steps in all three."""
    dt_s: float
    gate_open_step: int          # the step whose force evaluation first lacks the gate
    first_check_step: int        # end.min_time_s
    check_every_steps: int       # end.check_interval_s (at least 1)
    max_steps: int               # end.max_time_s: the last check
    output_every_steps: int      # numerics.output_interval_s (at least 1)
    clog_window_steps: object    # int, or None without a rising funnel
    rest_checks: int

    def check_steps(self):
        """The end-test checks in order: first_check_step, then every check_every_steps,
        and the last at max_steps."""
        steps = list(range(self.first_check_step, self.max_steps, self.check_every_steps))
        return steps + [self.max_steps]

    def output_steps(self):
        """Time-series (and snapshot) records: every output_every_steps from step 0 to
        max_steps (a run also records its final state)."""
        return list(range(0, self.max_steps + 1, self.output_every_steps))


def step_schedule(scene):
    """The scene's StepSchedule."""
    dt = scene["numerics"]["dt_s"]
    end = scene["end"]
    return StepSchedule(
        dt_s=dt,
        gate_open_step=step_count(gate_open_time_s(scene), dt),
        first_check_step=step_count(end["min_time_s"], dt),
        check_every_steps=max(1, step_count(end["check_interval_s"], dt)),
        max_steps=step_count(end["max_time_s"], dt),
        output_every_steps=max(1, step_count(scene["numerics"]["output_interval_s"], dt)),
        clog_window_steps=clog_window_steps(scene),
        rest_checks=rest_checks(scene))


def funnel_clogged(n_in_funnel, step, since, window_steps):
    """The clog test at a check: (clogged?, since).  since = (count, step) of the check at which
    the count of particles in the funnel last changed (None before the first check); a
    non-empty funnel whose count has not changed for window_steps has clogged."""
    if since is None or n_in_funnel != since[0]:
        since = (n_in_funnel, step)
    clogged = window_steps is not None and n_in_funnel > 0 and step - since[1] >= window_steps
    return clogged, since


def rest_checks(scene):
    """How many consecutive checks must find the heap at rest (end.rest_checks, default 1)."""
    return int(setting(scene, "end.rest_checks"))


def contact_components(n, pair_i, pair_j):
    """Connected-component labels of n particles joined by the contacts pair_i[k]-pair_j[k]
    (int64 arrays of indices): every particle gets the smallest index of its cluster.  Each
    round hooks every cluster's root onto the smallest root it touches, then follows the
    pointers to the roots (label = label[label]); in numpy, exact, a few rounds, and no
    scipy.sparse import (0.2 s of every pile's start-up)."""
    import numpy as np
    label = np.arange(n, dtype=np.int64)
    while len(pair_i):
        ri, rj = label[pair_i], label[pair_j]
        hooked = label.copy()
        np.minimum.at(hooked, ri, rj)
        np.minimum.at(hooked, rj, ri)
        if np.array_equal(hooked, label):
            break
        while True:                   # a root hooked onto a root that itself hooked: follow
            jumped = hooked[hooked]
            if np.array_equal(jumped, hooked):
                break
            hooked = jumped
        label = hooked
    return label


def heap_cluster(pair_i, pair_j, x_m, z_m):
    """The heap of the end test: a mask of the particles in the contact cluster (connected
    through particle-particle contacts pair_i[k]-pair_j[k], indices into x_m) that holds the
    particle nearest to the base centre (x = 0, z = 0) among those with a contact (a rattler
    caged without contacts under the apex is no seed; with no contact at all, the nearest)."""
    import numpy as np
    x = np.asarray(x_m, dtype=float)
    z = np.asarray(z_m, dtype=float)
    n = len(x)
    if n == 0:
        return np.zeros(0, dtype=bool)
    i = np.asarray(pair_i, dtype=np.int64)
    j = np.asarray(pair_j, dtype=np.int64)
    label = contact_components(n, i, j)
    touching = (np.bincount(i, minlength=n) + np.bincount(j, minlength=n)) > 0
    dist_sq = x * x + z * z
    if touching.any():
        dist_sq = np.where(touching, dist_sq, np.inf)
    return label == label[np.argmin(dist_sq)]


def heap_at_rest(kinetic_energy_J, vertical_kinetic_energy_J, in_heap, n_particle_contacts,
                 touches_wall, threshold_J):
    """End test of the protocol: (at rest?, heap energy per heap particle [J], n airborne).

    Per particle: kinetic_energy_J (translational + rotational), vertical_kinetic_energy_J
    (1/2 m vz^2), in_heap (heap_cluster), n_particle_contacts (overlaps with other particles),
    touches_wall (overlap with a wall: the base, z - r < 0, or a funnel plate).  Airborne: not
    in the heap, no particle contact, no wall.  Heap energy: kinetic energy of the heap plus
    the vertical kinetic energy of every other particle.  A heap of one particle without
    contacts is no heap: the mean kinetic energy over all particles decides.
    """
    import numpy as np
    ke = np.asarray(kinetic_energy_J, dtype=float)
    heap = np.asarray(in_heap, dtype=bool)
    n_pp = np.asarray(n_particle_contacts)
    on_wall = np.asarray(touches_wall, dtype=bool)
    airborne = int(np.count_nonzero(~heap & (n_pp == 0) & ~on_wall))
    if np.count_nonzero(heap) > 1 or np.any(n_pp[heap] > 0):
        energy = ke[heap].sum() + np.asarray(vertical_kinetic_energy_J, dtype=float)[~heap].sum()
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
