"""YADE runner: scenarios -> one batch input -> `yade decks/yade/verify/contact.py` -> trajectories.

Materials, friction and wall facets come from the pile adapter (decks/yade/adapter.py:
yade_materials, whose per-material values YADE's series rule combines back into the scenario's
pair values, and strip_facet_vertices), so the verification runs what the pile runs.  A batch
runs in one YADE process (YADE's start costs about a second); wall_time_s of a run is its
in-process setup and stepping, the process start is reported by last_batch_overhead_s().
"""
import json
import math
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from geometry.stl import STL_DEPTH_MARGIN
from scene.derived import INERTIA_FACTOR
from scene.load import SceneError
from validation.runners import binary_missing

NAME = "yade"
BINARY = "yade"
SCRIPT = Path(__file__).resolve().parents[2] / "decks" / "yade" / "verify" / "contact.py"
THREADS = 1
_LAST = {"overhead_s": None}


def unavailable():
    return binary_missing(BINARY)


def version():
    from decks.yade.adapter import engine_version
    return engine_version()


def scene_like(contact, clip, inertia, density_kg_m3):
    """The parts of a scene the pile adapter's functions read."""
    return {"contact": {"particle_particle": contact["particle_particle"],
                        "particle_wall": contact["particle_wall"],
                        "clip_attractive_normal": clip},
            "particles": {"inertia": inertia, "density_kg_m3": density_kg_m3}}


def unsupported(scenario):
    """The pile adapter's own refusal (YADE always clips; series-rule limits)."""
    if scenario.dashpot != "explicit":
        return "YADE integrates the dashpot explicitly only"
    from decks.yade.adapter import check
    try:
        check(scene_like(scenario.contact, scenario.clip, scenario.inertia, 1.0))
    except SceneError as exc:
        return str(exc).replace("scene field ", "")
    return None


def run_input(name, particles, walls, contact, inertia, gravity_m_s2, dt_s, t_end_s,
              record_interval_s, clip_attractive_normal):
    from decks.yade.adapter import strip_facet_vertices, yade_materials
    r = [float(v) for v in particles["radius_m"]]
    m = [float(v) for v in particles["mass_kg"]]
    rho = m[0] / (4.0 / 3.0 * math.pi * r[0] ** 3)
    materials, angles = yade_materials(scene_like(contact, clip_attractive_normal, inertia, rho))
    kappa = INERTIA_FACTOR[inertia]
    half_depth = STL_DEPTH_MARGIN * 2.0 * max(r)
    parts = {k: [float(v) for v in particles[k]] for k in
             ("x_m", "z_m", "vx_m_s", "vz_m_s", "omega_y_rad_s", "radius_m", "mass_kg")}
    parts["id"] = list(range(1, len(r) + 1))
    parts["inertia_kg_m2"] = [kappa * mi * ri ** 2 for mi, ri in zip(m, r)]
    return {"name": name, "materials": materials, "friction_angle_rad": angles,
            "particles": parts,
            "walls": [{"name": w.name, "vertices_m": strip_facet_vertices(w, half_depth),
                       "moves_with_funnel": False} for w in walls],
            "gravity_m_s2": float(gravity_m_s2), "dt_s": float(dt_s),
            "n_steps": int(round(t_end_s / dt_s)),
            "record_steps": max(1, int(round(record_interval_s / dt_s)))}


def run_inputs(inputs):
    """Run a batch of run inputs in one YADE process; list of trajectory dicts or errors."""
    tmp = Path(tempfile.mkdtemp(prefix="stressdip-yade-"))
    try:
        (tmp / "input.json").write_text(json.dumps({"runs": inputs}))
        env = dict(os.environ, OMP_NUM_THREADS=str(THREADS))
        env.pop("DISPLAY", None)
        t0 = time.perf_counter()
        proc = subprocess.run([BINARY, "-n", "-x", f"-j{THREADS}", str(SCRIPT),
                               str(tmp / "input.json"), str(tmp / "out")],
                              cwd=tmp, capture_output=True, text=True, env=env)
        total = time.perf_counter() - t0
        res_path = tmp / "out" / "result.json"
        if not res_path.is_file():
            tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-10:])
            return [{"error": f"yade exited with {proc.returncode}: {tail}"}] * len(inputs)
        runs = json.loads(res_path.read_text())["runs"]
        results = []
        for k, info in enumerate(runs):
            if "error" in info:
                results.append({"error": info["error"]})
                continue
            with np.load(tmp / "out" / f"{k:03d}.npz") as z:
                traj = {key: z[key] for key in z.files}
            traj["engine_loop_s"] = info["loop_s"]
            traj["wall_time_s"] = info["setup_s"] + info["loop_s"]
            traj["steps"] = info["steps"]
            traj["pair_values"] = info["pair_values"]
            results.append(traj)
        if len(runs) < len(inputs):
            tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-10:])
            results += [{"error": f"yade stopped early ({proc.returncode}): {tail}"}] * \
                (len(inputs) - len(runs))
        _LAST["overhead_s"] = total - sum(r.get("wall_time_s", 0.0) for r in results)
        return results
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def last_batch_overhead_s():
    """Process start, imports and output of the last batch (not attributed to any run)."""
    return _LAST["overhead_s"]


def run_particles(particles, walls, contact, inertia, gravity_m_s2, dt_s, t_end_s,
                  record_interval_s, clip_attractive_normal=True):
    """One scenario in its own YADE process (the batch of one)."""
    out = run_inputs([run_input("single", particles, walls, contact, inertia, gravity_m_s2,
                                dt_s, t_end_s, record_interval_s, clip_attractive_normal)])[0]
    if "error" in out:
        raise RuntimeError(out["error"])
    return out


PAIR_VALUE_RTOL = 1e-9


def pair_value_mismatch(scenario, pair_values):
    """Where the contact parameters YADE built (found on its interactions) differ from the
    scenario's, as a message; None when they agree (or no contact formed)."""
    bad = []
    for kind, found in (pair_values or {}).items():
        want = scenario.contact[kind]
        for name, (lo, hi) in found.items():
            w = want[name]
            for v in (lo, hi):
                if abs(v - w) > PAIR_VALUE_RTOL * max(abs(w), 1e-300):
                    bad.append(f"{kind}.{name}: YADE {v:.12g}, scenario {w:.12g}")
    return "; ".join(sorted(set(bad))) or None


def clump_input(scenario):
    """The run input of a case-9 scenario: the grains as particles (centres of mass, the
    union's masses) and their clumps (decks/yade/verify/contact.py)."""
    out = run_input(scenario.name, **scenario.run_kwargs())
    p = scenario.params
    # YADE takes an initial velocity as the half step's before t = 0 (its leapfrog kicks
    # first); ours, as LIGGGHTS' fix nve/sphere, as the full step's: v(-dt/2) = v(0) + g dt/2
    # under gravity along -z gives both the same trajectory
    half = 0.5 * scenario.dt_s * float(scenario.gravity_m_s2)
    out["particles"]["vz_m_s"] = [v + half for v in out["particles"]["vz_m_s"]]
    out["particles"]["inertia_kg_m2"] = list(p["inertia_kg_m2"])
    out["clumps"] = {"layout_m": p["layout_m"], "theta_rad": list(p["theta_rad"]),
                     "inertia_kg_m2": list(p["inertia_kg_m2"])}
    return out


def run_batch(scenarios):
    return run_inputs([clump_input(s) if s.kind == "clump" else
                       run_input(s.name, **s.run_kwargs()) for s in scenarios])
