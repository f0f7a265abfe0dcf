"""ASCII STL of the scene's walls for 3D engines: each segment extruded over the slab depth."""
from pathlib import Path

from geometry.pile import wall_segments

# The extruded walls reach past the slab so particles never meet a wall edge in y.
STL_DEPTH_MARGIN = 2.0


def segment_triangles(seg, half_depth_m):
    """Two triangles covering the segment extruded over y in [-h, h], wound so that the
    right-hand normal is the segment's particle-side normal."""
    (x0, z0), (x1, z1) = (seg.x0_m, seg.z0_m), (seg.x1_m, seg.z1_m)
    h = half_depth_m
    a, b = (x0, -h, z0), (x1, -h, z1)
    c, d = (x1, h, z1), (x0, h, z0)
    tris = [(a, b, c), (a, c, d)]
    nx, nz = seg.normal
    if _normal(*tris[0])[0] * nx + _normal(*tris[0])[2] * nz < 0:
        tris = [(a, c, b), (a, d, c)]
    return tris


def _normal(p, q, r):
    u = [q[i] - p[i] for i in range(3)]
    v = [r[i] - p[i] for i in range(3)]
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    norm = sum(c * c for c in n) ** 0.5
    return tuple(c / norm for c in n)


def stl_text(seg, half_depth_m):
    lines = [f"solid {seg.name}"]
    for tri in segment_triangles(seg, half_depth_m):
        n = _normal(*tri)
        lines.append(f"  facet normal {n[0]:.9e} {n[1]:.9e} {n[2]:.9e}")
        lines.append("    outer loop")
        lines += [f"      vertex {p[0]:.9e} {p[1]:.9e} {p[2]:.9e}" for p in tri]
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {seg.name}")
    return "\n".join(lines) + "\n"


def write_stl_meshes(scene, out_dir):
    """Write one STL per wall (base.stl, funnel_left.stl, ...); returns {name: path}."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    half_depth = STL_DEPTH_MARGIN * scene["geometry"]["slab_thickness_m"]
    paths = {}
    for seg in wall_segments(scene):
        p = out / f"{seg.name}.stl"
        p.write_text(stl_text(seg, half_depth))
        paths[seg.name] = p
    return paths
