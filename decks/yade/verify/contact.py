"""Verification runs in YADE: a batch of small scenarios (a few spheres, flat facet walls), built
with the pile script's own functions so that materials, MatchMaker friction, facets, confinement
and engines are exactly the pile's (decks/yade/pile.py).

    yade -n -x -j1 decks/yade/verify/contact.py BATCH_INPUT.json OUTPUT_DIR

Runs under YADE's own python.  BATCH_INPUT.json (written by validation/runners/yade.py):
{"runs": [{name, materials, friction_angle_rad, particles {id, x_m, z_m, vx_m_s, vz_m_s,
omega_y_rad_s, radius_m, mass_kg, inertia_kg_m2}, walls [{name, vertices_m,
moves_with_funnel}], gravity_m_s2, dt_s, n_steps, record_steps}]}.  Writes OUTPUT_DIR/NNN.npz
per run (t_s, x_m, z_m, vx_m_s, vz_m_s, omega_y_rad_s, wall_fn_N as (n_rec, N)) and
OUTPUT_DIR/result.json (per run: steps, setup and loop wall times, pair values found).

Clumps (the suite's case 9): a run with "clumps" {layout_m [[x, z, diameter], ...] about the
centre of mass, theta_rad, inertia_kg_m2} builds each grain as a YADE clump
(O.bodies.appendClumped) of member spheres at x_body + R(theta) b_k (R(theta) = [[cos, sin],
[-sin, cos]] in x-z, the sense of omega_y), held in the x-z plane (blockedDOFs yXZ), with the
union's mass and its inertia about y set on the clump (on every axis; YADE's own values sum
the members' volumes);
the particles are then the grains (centres of mass, velocities, masses) and the records the
clumps', wall_fn_N summed over each clump's members.  The layouts must have their centre of
mass at the members' volume centroid (symmetric layouts: every case-9 shape), where YADE puts
the clump.

Records: at t = 0 and after every record_steps steps.  YADE's leapfrog holds positions at the
recorded time and velocities half a step earlier; wall_fn_N is each particle's normal force on
the walls from the last step's InteractionLoop.
"""
import json
import math
import os
import runpy
import sys
import time

import numpy as np

# yade -x runs this file with __file__ set to yade's own launcher; argv[0] is this script
HERE = os.path.dirname(os.path.abspath(sys.argv[0]))
PILE_SCRIPT = os.path.join(os.path.dirname(HERE), "pile.py")
# the pile script's functions, defined in this interpreter's namespace (YADE's classes and O
# are globals of the -x script, not importable names); run_name keeps its main() from running
PILE = runpy.run_path(PILE_SCRIPT, init_globals=dict(globals()), run_name="stressdip_yade_pile")


def add_clumps(run, mat_id):
    """The grains of a clump run as YADE clumps (module docstring).  Returns ({clump body id:
    particle id}, {clump body id: member body ids})."""
    parts, c = run["particles"], run["clumps"]
    yade_to_pid, members = {}, {}
    for k in range(len(parts["id"])):
        cs, sn = math.cos(c["theta_rad"][k]), math.sin(c["theta_rad"][k])
        spheres = [utils.sphere((parts["x_m"][k] + cs * ox + sn * oz, 0.0,
                                 parts["z_m"][k] + cs * oz - sn * ox), 0.5 * dm,
                                material=mat_id) for ox, oz, dm in c["layout_m"]]
        cid, mids = O.bodies.appendClumped(spheres)
        st = O.bodies[cid].state
        st.mass = parts["mass_kg"][k]
        # the same value on every principal axis: with rotations blocked NewtonIntegrator
        # turns the body as a sphere (omega += dt T / I component by component, in the global
        # frame), so the value on local y would act on global y whatever the clump's frame
        # (seen: a clump turned 90 deg about x rocked at sqrt(2) the closed form's rate)
        i_y = c["inertia_kg_m2"][k]
        st.inertia = Vector3(i_y, i_y, i_y)
        st.blockedDOFs = "yXZ"
        yade_to_pid[cid] = parts["id"][k]
        members[cid] = list(mids)
        START_ORI[cid] = (Quaternion(st.ori), c["theta_rad"][k])
    return yade_to_pid, members


def build(run):
    """Reset YADE and build one scenario with the pile script's functions."""
    O.reset()
    mat_ids = PILE["add_materials"](run["materials"])
    parts = run["particles"]
    MEMBERS.clear()
    START_ORI.clear()
    if "clumps" in run:
        yade_to_pid, members = add_clumps(run, mat_ids["particle"])
        MEMBERS.update(members)
    else:
        yade_to_pid = PILE["add_particles"](parts, mat_ids["particle"])
    for k, bid in enumerate(sorted(yade_to_pid)):
        s = O.bodies[bid].state
        s.vel = Vector3(parts["vx_m_s"][k], 0.0, parts["vz_m_s"][k])
        s.angVel = Vector3(0.0, parts["omega_y_rad_s"][k], 0.0)
    wall_ids = PILE["add_walls"](run["walls"], mat_ids["wall"])
    PILE["set_engines"](run["gravity_m_s2"],
                        PILE["friction_angle_matcher"](mat_ids, run["friction_angle_rad"]),
                        None)
    O.dt = run["dt_s"]
    return sorted(yade_to_pid), set(wall_ids.values()), yade_to_pid


# clump body id -> its member sphere ids (clump runs; empty otherwise); its initial
# orientation (quaternion) and angle theta
MEMBERS = {}
START_ORI = {}


def clump_angle_rad(bid):
    """theta of a clump: its start angle plus its rotation about y since the start, in
    (-pi, pi] (unwrapped by the reader: validation.clumps.rotation_rad)."""
    q0, theta0 = START_ORI[bid]
    axis, angle = (O.bodies[bid].state.ori * q0.conjugate()).toAxisAngle()
    return theta0 + angle * axis[1]


def wall_normal_forces(bodies, wall_ids):
    """Normal force of each particle (a clump: its members) on the walls (sum over their real
    wall interactions)."""
    out = []
    for bid in bodies:
        f = 0.0
        for part in MEMBERS.get(bid, [bid]):
            for i in O.interactions.withBody(part):
                if i.isReal and (i.id1 in wall_ids or i.id2 in wall_ids):
                    f += i.phys.normalForce.norm()
        out.append(f)
    return out


def record(rec, bodies, wall_ids, t_s):
    rec["t_s"].append(t_s)
    states = [O.bodies[b].state for b in bodies]
    rec["x_m"].append([s.pos[0] for s in states])
    rec["z_m"].append([s.pos[2] for s in states])
    rec["vx_m_s"].append([s.vel[0] for s in states])
    rec["vz_m_s"].append([s.vel[2] for s in states])
    rec["omega_y_rad_s"].append([s.angVel[1] for s in states])
    rec["y_m"].append([s.pos[1] for s in states])
    rec["wall_fn_N"].append(wall_normal_forces(bodies, wall_ids))
    if MEMBERS:
        rec.setdefault("theta_rad", []).append([clump_angle_rad(b) for b in bodies])


# what the PyRunner records into (PyRunner commands run in this script's global namespace)
CURRENT = {}


def record_current():
    """Called by the PyRunner every record_steps steps, after NewtonIntegrator."""
    c = CURRENT
    # inside the step O.time is still the step's start, the positions already its end
    record(c["rec"], c["bodies"], c["wall_ids"], O.time + O.dt)
    if not c["pair_values"]:
        c["pair_values"] = PILE["pair_values_found"](c["yade_to_pid"])


def run_one(run, path):
    t0 = time.perf_counter()
    bodies, wall_ids, yade_to_pid = build(run)
    keys = ("t_s", "x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s", "y_m", "wall_fn_N")
    rec = {k: [] for k in keys}
    record(rec, bodies, wall_ids, O.time)
    CURRENT.clear()
    CURRENT.update(rec=rec, bodies=bodies, wall_ids=wall_ids, yade_to_pid=yade_to_pid,
                   pair_values={})
    # one O.run for the whole scenario: O.run(k, True) costs tens of ms per call
    O.engines = O.engines + [PyRunner(command="record_current()",
                                      iterPeriod=run["record_steps"])]
    n = run["n_steps"]
    setup_s = time.perf_counter() - t0
    t1 = time.perf_counter()
    O.run(n, True)
    loop_s = time.perf_counter() - t1
    if rec["t_s"][-1] < O.time - 0.5 * O.dt:
        record(rec, bodies, wall_ids, O.time)          # the final state
    np.savez(path, **{k: np.array(v, dtype=float) for k, v in rec.items()})
    return {"name": run["name"], "steps": O.iter, "setup_s": setup_s, "loop_s": loop_s,
            "pair_values": CURRENT["pair_values"]}


def main(input_path, out_dir):
    with open(input_path) as fh:
        batch = json.load(fh)
    os.makedirs(out_dir, exist_ok=True)
    results = []
    for k, run in enumerate(batch["runs"]):
        try:
            results.append(run_one(run, os.path.join(out_dir, "%03d.npz" % k)))
        except Exception as exc:      # one failed run must not lose the others
            results.append({"name": run["name"], "error": "%s: %s" % (type(exc).__name__, exc)})
        with open(os.path.join(out_dir, "result.json"), "w") as fh:
            json.dump({"runs": results}, fh, indent=1)
        print("run %d/%d %s" % (k + 1, len(batch["runs"]), run["name"]), flush=True)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: yade -n -x -j1 contact.py BATCH_INPUT.json OUTPUT_DIR")
    main(sys.argv[1], sys.argv[2])
