"""Grain shapes (scene field particles.shape): round discs, or rigid clumps of overlapping discs.

    {kind: disc}                                   a round grain of diameter d (the default)
    {kind: clump, members: [[x, z, dm], ...]}      a rigid body of member discs, centre (x, z)
                                                   and diameter dm in units of the grain's d
    {kind: clump, preset: dimer}                   a named layout (PRESETS)

Every grain's size d is drawn from particles.diameter as for discs; a clump grain is its
member layout scaled by d and turned by a random angle (geometry.pile.initial_particles).

Mass and moment of inertia of a clump (the sphere-mass convention of round grains, which
weigh density x sphere volume): the grain is the UNION of the 3D spheres of its members'
diameters, centred in the plane y = 0 of the quasi-2D slab, so

    m = rho V(union),   I_y = rho integral over the union of (x^2 + z^2) dV

about the out-of-plane axis y through the union's centre of mass (a sphere: 2/5 m r^2, as
particles.inertia sphere).  Overlaps count once.  The member layout is re-centred on that
centre of mass.  particles.inertia disc (1/2 m r^2 of a round grain) has no union analogue in
this convention and is refused for clumps.

Quadrature (union_moments): the spheres all have their centres at y = 0, so along y the union
is the one interval |y| <= H(x, z) = max_k sqrt(r_k^2 - (x - x_k)^2 - (z - z_k)^2), and

    V = integral 2 H dx dz,   centroid and I_y likewise with weights x, z and x^2 + z^2,

a 2D integral taken with the midpoint rule on a grid of cells QUADRATURE_CELLS_PER_RADIUS per
smallest member radius over the members' bounding box.  Its error is O(h^1.5) (the square root
at the rim): at 400 cells per radius below 1e-5 relative on the mass and the inertia of one
sphere and of two disjoint spheres (tests/test_clumps.py, against the closed forms).  Computed
once per shape, in units of d (mass scales as d^3, inertia as d^5).
"""
import functools
import math

import numpy as np

from scene.schema import SceneError

# cells of the quadrature grid per smallest member radius (module docstring)
QUADRATURE_CELLS_PER_RADIUS = 400
# the quadrature grid is summed in slabs of about this many points (memory)
QUADRATURE_CHUNK_POINTS = 2_000_000
# the most members a clump may have
MAX_MEMBERS = 16
# a member must overlap another by at least this fraction of the smaller member's diameter
# (a touching pair alone would make a hinge of zero width)
MIN_OVERLAP_FRACTION = 0.01


def _ring(n, radius, diameter, phase_deg=90.0):
    return [[radius * math.cos(math.radians(phase_deg + 360.0 * k / n)),
             radius * math.sin(math.radians(phase_deg + 360.0 * k / n)), diameter]
            for k in range(n)]


# named layouts, [x/d, z/d, dm/d] per member (before re-centring; each is symmetric about its
# origin, so the centre of mass stays there)
PRESETS = {
    # two discs of diameter d, centres d/2 apart: aspect ratio 1.5
    "dimer": [[-0.25, 0.0, 1.0], [0.25, 0.0, 1.0]],
    # three discs of diameter d at the corners of an equilateral triangle of side d/2
    "trimer": _ring(3, 0.5 / math.sqrt(3.0), 1.0),
    # five discs of diameter d/2 on a regular pentagon of circumradius 0.3 d around a disc of
    # diameter 0.6 d that fills its middle: a rounded pentagon of width 1.1 d
    "pentagon": _ring(5, 0.3, 0.5) + [[0.0, 0.0, 0.6]],
}
SHAPE_KINDS = ("disc", "clump")


class ShapeError(SceneError):
    """A particles.shape that cannot be a grain; the message is one line naming the field."""


def members_of(shape):
    """The member layout [[x/d, z/d, dm/d], ...] a shape dict names (its members, or its
    preset's); None for a disc.  ShapeError (one line) for a bad shape."""
    kind = shape.get("kind", "disc")
    if kind not in SHAPE_KINDS:
        raise ShapeError(f"scene field particles.shape.kind must be one of {list(SHAPE_KINDS)}, "
                         f"got {kind!r}")
    has_m, has_p = "members" in shape, "preset" in shape
    if kind == "disc":
        if has_m or has_p:
            raise ShapeError("scene field particles.shape: a disc has no members or preset "
                             "(kind: clump for a clump)")
        return None
    if has_m == has_p:
        raise ShapeError("scene field particles.shape: a clump needs either members or a "
                         f"preset (one of {sorted(PRESETS)}), not both, not neither")
    if has_p:
        if shape["preset"] not in PRESETS:
            raise ShapeError(f"scene field particles.shape.preset must be one of "
                             f"{sorted(PRESETS)}, got {shape['preset']!r}")
        return [list(m) for m in PRESETS[shape["preset"]]]
    members = shape["members"]
    check_members(members)
    return [[float(v) for v in m] for m in members]


def check_members(members):
    """ShapeError (one line) unless members is a list of 1..MAX_MEMBERS triples of finite
    numbers, diameters positive, no two members at the same place, every member overlapping
    the others' union (its overlap graph connected, each overlap at least
    MIN_OVERLAP_FRACTION of the smaller diameter)."""
    field = "scene field particles.shape.members"
    if not isinstance(members, (list, tuple)) or len(members) == 0:
        raise ShapeError(f"{field} is empty: a clump needs at least one member")
    if len(members) > MAX_MEMBERS:
        raise ShapeError(f"{field} has {len(members)} members, at most {MAX_MEMBERS}")
    for k, m in enumerate(members):
        if (not isinstance(m, (list, tuple)) or len(m) != 3 or
                not all(isinstance(v, (int, float)) and not isinstance(v, bool) and
                        math.isfinite(v) for v in m)):
            raise ShapeError(f"{field}[{k}] must be [x_over_d, z_over_d, diameter_over_d] "
                             f"(three finite numbers), got {m!r}")
        if m[2] <= 0:
            raise ShapeError(f"{field}[{k}] has diameter {m[2]}; it must be positive")
    a = np.asarray(members, float)
    n = len(a)
    for i in range(n):
        for j in range(i + 1, n):
            if a[i, 0] == a[j, 0] and a[i, 1] == a[j, 1]:
                raise ShapeError(f"{field}[{i}] and [{j}] have the same centre")
    # overlap graph: members i, j overlap when their centres are closer than the sum of the
    # radii less MIN_OVERLAP_FRACTION of the smaller diameter
    reached = {0}
    frontier = [0]
    while frontier:
        i = frontier.pop()
        for j in range(n):
            if j in reached:
                continue
            gap = math.hypot(a[i, 0] - a[j, 0], a[i, 1] - a[j, 1])
            if gap < 0.5 * (a[i, 2] + a[j, 2]) - MIN_OVERLAP_FRACTION * min(a[i, 2], a[j, 2]):
                reached.add(j)
                frontier.append(j)
    if len(reached) < n:
        alone = min(set(range(n)) - reached)
        raise ShapeError(f"{field}[{alone}] does not overlap the rest of the clump (members "
                         f"must overlap by at least {MIN_OVERLAP_FRACTION} of the smaller "
                         f"diameter: one rigid grain)")


def union_moments(members, cells_per_radius=QUADRATURE_CELLS_PER_RADIUS):
    """(volume, centroid x, centroid z, I_y per unit density about the centroid) of the union
    of the 3D spheres of members [[x, z, diameter], ...] (centres at y = 0): the midpoint rule
    of the module docstring.  Units: those of the members (d = 1: V in d^3, I in d^5)."""
    a = np.asarray(members, float)
    x, z, r = a[:, 0], a[:, 1], 0.5 * a[:, 2]
    h = float(r.min()) / cells_per_radius
    x0, x1 = float((x - r).min()), float((x + r).max())
    z0, z1 = float((z - r).min()), float((z + r).max())
    nx, nz = int(math.ceil((x1 - x0) / h)), int(math.ceil((z1 - z0) / h))
    hx, hz = (x1 - x0) / nx, (z1 - z0) / nz
    xs = x0 + (np.arange(nx) + 0.5) * hx
    zs = z0 + (np.arange(nz) + 0.5) * hz
    v = sx = sz = sxx = 0.0
    for zc in np.array_split(zs, nz * nx // QUADRATURE_CHUNK_POINTS + 1):
        X, Z = np.meshgrid(xs, zc)
        h2 = np.zeros_like(X)
        for k in range(len(r)):
            np.maximum(h2, r[k] ** 2 - (X - x[k]) ** 2 - (Z - z[k]) ** 2, out=h2)
        w = 2.0 * np.sqrt(h2) * (hx * hz)
        v += float(w.sum())
        sx += float((w * X).sum())
        sz += float((w * Z).sum())
        sxx += float((w * (X * X + Z * Z)).sum())
    cx, cz = sx / v, sz / v
    return v, cx, cz, sxx - v * (cx * cx + cz * cz)


@functools.lru_cache(maxsize=64)
def _clump_geometry(members):
    v, cx, cz, i_y = union_moments(members)
    a = np.asarray(members, float)
    layout = np.column_stack([a[:, 0] - cx, a[:, 1] - cz, a[:, 2]])
    # farthest point of the grain from its centre of mass (its circumscribed radius), in d
    reach = float(np.max(np.hypot(layout[:, 0], layout[:, 1]) + 0.5 * layout[:, 2]))
    return v, i_y, layout, reach


class ClumpShape:
    """A clump's geometry in units of its grain size d: the member layout re-centred on the
    union's centre of mass (members, (n, 3): x/d, z/d, dm/d), the union's volume / d^3 and
    I_y / (rho d^5), and its circumscribed radius / d (the farthest member surface from the
    centre of mass)."""

    def __init__(self, members):
        v, i_y, layout, reach = _clump_geometry(tuple(tuple(float(c) for c in m)
                                                      for m in members))
        self.members = layout.copy()
        self.volume_d3 = v
        self.inertia_d5 = i_y
        self.reach_d = reach

    @property
    def n_members(self):
        return len(self.members)

    def mass_kg(self, d_m, density_kg_m3):
        """Mass of grains of size d: density x the union's volume."""
        return density_kg_m3 * self.volume_d3 * np.asarray(d_m, float) ** 3

    def inertia_kg_m2(self, d_m, density_kg_m3):
        """I_y of grains of size d about their centre of mass."""
        return density_kg_m3 * self.inertia_d5 * np.asarray(d_m, float) ** 5

    def contact_mass_kg(self, d_m, density_kg_m3):
        """contact_masses' tangential mass of grains of size d (the stability bounds' mass of
        a clump's tangential modes, scene.derived.contact_mode_bounds_s)."""
        return self._masses(d_m, density_kg_m3)[1]

    def normal_mass_kg(self, d_m, density_kg_m3):
        """contact_masses' normal mass of grains of size d (the normal modes' mass)."""
        return self._masses(d_m, density_kg_m3)[0]

    def _masses(self, d_m, density_kg_m3):
        d = np.asarray(d_m, float)
        return contact_masses(self.members, self.mass_kg(d, density_kg_m3),
                              self.inertia_kg_m2(d, density_kg_m3) / (d * d))

    def flat_contacts(self):
        return flat_contacts(self.members)

    def rolling_kappa(self):
        """I / (m r_big^2) with r_big the largest member radius: the kappa for which a
        round grain of radius r_big has this clump's inertia (the rolling spring's bound)."""
        r_big = 0.5 * float(self.members[:, 2].max())
        return self.inertia_d5 / (self.volume_d3 * r_big * r_big)


def contact_masses(members, mass_kg, inertia_kg_m2):
    """(normal, tangential) effective mass of a grain of members [[x, z, diameter], ...] about
    its centre of mass (any length unit L; inertia in kg L^2), the smallest at any contact, the
    masses of a clump's stability bounds (scene.derived.contact_mode_bounds_s; engine.api and
    the verification cases call this too):
      normal: a normal passes through its member's centre, so its arm about the centre of mass
        is at most the farthest member centre c: 1 / (1/m + c^2 / I); and no more than m / p
        when p members can press on one straight wall at once (flat_contacts: the grain's
        translation against p springs);
      tangential: 1 / (1/m + rho^2 / I), rho the farthest surface point."""
    a = np.asarray(members, float)
    centre = float(np.max(np.hypot(a[:, 0], a[:, 1])))
    rho = float(np.max(np.hypot(a[:, 0], a[:, 1]) + 0.5 * a[:, 2]))
    m = np.asarray(mass_kg, float)
    i_y = np.asarray(inertia_kg_m2, float)
    normal = np.minimum(1.0 / (1.0 / m + centre * centre / i_y), m / flat_contacts(a))
    return normal, 1.0 / (1.0 / m + rho * rho / i_y)


def flat_contacts(members):
    """The most members [[x, z, diameter], ...] that touch one straight line with the whole
    grain on one side (the common outer tangents of every pair of members; 1 for one)."""
    a = np.asarray(members, float)
    x, z, r = a[:, 0], a[:, 1], 0.5 * a[:, 2]
    tol = 1e-9 * float(np.max(np.abs(a)))
    best = 1
    for i in range(len(a)):
        for j in range(len(a)):
            dx, dz = x[j] - x[i], z[j] - z[i]
            dist = math.hypot(dx, dz)
            if i == j or dist <= abs(r[j] - r[i]):
                continue
            # unit normal n of a line tangent to both on the same side: n.(c_j - c_i) =
            # r_i - r_j (the line n.p = n.c_i + r_i)
            base = math.atan2(dz, dx)
            half = math.acos((r[i] - r[j]) / dist)
            for ang in (base + half, base - half):
                nx, nz = math.cos(ang), math.sin(ang)
                level = nx * x[i] + nz * z[i] + r[i]
                reach = nx * x + nz * z + r
                if np.all(reach <= level + tol):
                    best = max(best, int(np.count_nonzero(reach >= level - tol)))
    return best


def clump_shape(shape):
    """The ClumpShape of a particles.shape dict, None for a disc (ShapeError when bad)."""
    members = members_of(shape)
    return None if members is None else ClumpShape(members)
