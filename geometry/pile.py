"""The pile scene's walls and initial particles, in the (x, z) plane.

x runs along the base (origin under the funnel outlet), z up from the base surface.  Walls are
line segments; 3D engines extrude them over y in [-T/2, T/2] (``geometry.stl``).  Each segment
carries the unit normal of the side particles touch, so engines and tests agree on orientation.

Walls at t = 0:
  base          z = 0, |x| <= L/2, normal +z
  funnel_left   from (-w/2, g) up and out at the wall angle, normal into the funnel
  funnel_right  mirror image
  gate          z = g, |x| <= w/2, normal +z (closes the outlet until the gate opens)
The funnel plates and the gate move with the funnel; only the base is fixed.

The scene is a scene.resolved.ResolvedScene (a dict is resolved at the door where a derived
number is needed): the diameter range and defaults are read from it, not re-derived.
"""
from dataclasses import dataclass
import math

import numpy as np

from scene.resolved import resolve
from scene.schema import SceneError

# Initial lattice spacing, in largest diameters: loose enough that no two particles overlap.
INITIAL_SPACING_DIAMETERS = 1.05


@dataclass(frozen=True)
class Segment:
    name: str
    x0_m: float
    z0_m: float
    x1_m: float
    z1_m: float
    normal: tuple          # unit normal (nx, nz) on the particle side
    moves_with_funnel: bool

    @property
    def length_m(self):
        return math.hypot(self.x1_m - self.x0_m, self.z1_m - self.z0_m)


def funnel_top_half_width_m(geom):
    return geom["funnel_outlet_width_m"] / 2 + geom["funnel_height_m"] * math.tan(
        math.radians(geom["funnel_wall_angle_deg"]))


def wall_segments(scene):
    """All walls of the scene at t = 0 (a rain scene has only the base)."""
    rs = resolve(scene)
    g = rs["geometry"]
    half_base = rs.half_base_length_m
    walls = [Segment("base", -half_base, 0.0, half_base, 0.0, (0.0, 1.0), False)]
    if not rs.funnel:
        return walls
    w2, gap, h = g["funnel_outlet_width_m"] / 2, g["outlet_gap_m"], g["funnel_height_m"]
    top = funnel_top_half_width_m(g)
    a = math.radians(g["funnel_wall_angle_deg"])
    # plate direction (sin a, cos a) outward-up on the right; interior normal points inward-up
    walls += [
        Segment("funnel_left", -w2, gap, -top, gap + h, (math.cos(a), math.sin(a)), True),
        Segment("funnel_right", w2, gap, top, gap + h, (-math.cos(a), math.sin(a)), True),
        Segment("gate", -w2, gap, w2, gap, (0.0, 1.0), True),
    ]
    return walls


def particle_diameters_m(scene, rng):
    rs = resolve(scene)
    lo, hi = rs.diameter_min_m, rs.diameter_max_m
    n = rs["particles"]["count"]
    if lo == hi:
        return np.full(n, lo)
    return rng.uniform(lo, hi, n)


def funnel_lattice_sites(scene):
    """Hexagonal lattice sites inside the funnel, lowest rows first, that hold a largest particle
    clear of both plates and the gate."""
    rs = resolve(scene)
    g = rs["geometry"]
    d_max = rs.grain_extent_max_m           # a clump's circumscribed diameter
    r = d_max / 2
    s = INITIAL_SPACING_DIAMETERS * d_max
    a = math.radians(g["funnel_wall_angle_deg"])
    gap, h, w2 = g["outlet_gap_m"], g["funnel_height_m"], g["funnel_outlet_width_m"] / 2
    sites = []
    z = gap + 1.02 * r
    row = 0
    while z <= gap + h - r:
        # a centre at height z is clear of a plate when |x| <= half-width(z) - r / cos(a)
        x_lim = w2 + (z - gap) * math.tan(a) - 1.02 * r / math.cos(a)
        offset = 0.5 * s if row % 2 else 0.0
        j_max = int(math.floor((x_lim + offset) / s)) + 1
        for j in range(-j_max, j_max + 1):
            x = j * s - offset
            if abs(x) <= x_lim:
                sites.append((x, z))
        z += s * math.sqrt(3) / 2
        row += 1
    return np.array(sites).reshape(-1, 2)


def rain_lattice_sites(scene):
    """Rows of release sites over the rain width, from the rain height upward."""
    rs = resolve(scene)
    c = rs["construction"]
    s = c["rain_spacing_diameters"] * rs.grain_extent_max_m
    n = rs["particles"]["count"]
    per_row = max(1, int(c["rain_width_m"] // s))
    xs = (np.arange(per_row) - (per_row - 1) / 2) * s
    rows = -(-n // per_row)
    zs = c["rain_height_m"] + np.arange(rows) * s
    return np.array([(x, z) for z in zs for x in xs])[:n]


def funnel_capacity(scene):
    return len(funnel_lattice_sites(scene))


def check_fits(scene):
    """SceneError (one line, the field named) when the scene's particles do not fit the
    geometry it builds: a funnel scene whose count exceeds the funnel's lattice sites.  Called
    by the launcher before any work (geometry sits above scene/, so scene.resolved cannot)."""
    rs = resolve(scene)
    if not rs.funnel:
        return
    cap = funnel_capacity(rs)
    n = rs["particles"]["count"]
    if cap < n:
        raise SceneError(
            f"scene field particles.count: the funnel holds at most {cap} particles of "
            f"diameter {rs.grain_extent_max_m:.3g} m (geometry.funnel_height_m = "
            f"{rs['geometry']['funnel_height_m']} m), but count is {n}")


def initial_particles(scene, seed):
    """Initial particle table (numpy structured arrays as a dict): ids, positions, diameters.

    Positions: lowest lattice sites of the funnel (or the rain rows), with a seeded jitter small
    enough to keep every pair apart; diameters drawn from the scene's distribution.  Particles
    start at rest.  Clumps (scene particles.shape): the positions are their centres of mass
    (the lattice spaced by their circumscribed diameter) and theta_rad their orientations,
    uniform in [0, 2 pi) from the same generator.  The same seed gives the same particles in every engine.
    """
    rs = resolve(scene)
    rng = np.random.default_rng(seed)
    n = rs["particles"]["count"]
    d = particle_diameters_m(rs, rng)
    if rs.funnel:
        sites = funnel_lattice_sites(rs)[:n]
    else:
        sites = rain_lattice_sites(rs)
    # jitter within the lattice's clearance breaks the lattice's symmetry
    clearance = (INITIAL_SPACING_DIAMETERS - 1.0) * rs.grain_extent_max_m
    jitter = rng.uniform(-0.1 * clearance, 0.1 * clearance, sites.shape)
    sites = sites + jitter
    order = rng.permutation(n)          # which diameter sits at which site
    out = {
        "id": np.arange(1, n + 1),
        "x_m": sites[:, 0],
        "z_m": sites[:, 1],
        "diameter_m": d[order],
    }
    if rs.clump is not None:
        # drawn after everything else: round grains keep their draws
        out["theta_rad"] = rng.uniform(0.0, 2.0 * math.pi, n)
    return out
