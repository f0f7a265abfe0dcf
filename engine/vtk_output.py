"""Our engine's snapshots as VTK for ParaView (and OVITO): one XML unstructured-grid file
(.vtu) per snapshot, the particles as points in the (x, y = 0, z) frame of the contract, with
point data radius_m, velocity_m_s (vector), omega_y_rad_s, force_N (vector: the contact force on
the particle at that step, pairs and walls), n_contacts and id.

Written with pyevtk (PyPI, numpy only; its pointsToVTK writes exactly this point cloud in the
binary appended XML format ParaView reads).  meshio would also do, but needs vertex cells built
by hand and pulls more dependencies for one file format.
"""
import numpy as np
from pyevtk.hl import pointsToVTK


def snapshot_point_data(s):
    """{name: array or (x, y, z) arrays} of a System now, sorted by id (as the CSV snapshots)."""
    from engine import kernels as K
    order = np.argsort(s.pid)
    i, j = s.pair_contacts()[:2]
    n_pair = np.bincount(i, minlength=s.n) + np.bincount(j, minlength=s.n)
    n_wall = np.count_nonzero(np.any(s.wall_f != 0.0, axis=2), axis=1)
    zero = np.zeros(s.n)
    pick = lambda a: np.ascontiguousarray(a[order], dtype=np.float64)    # noqa: E731
    return {
        "x_m": pick(s.x), "z_m": pick(s.z),
        "data": {
            "id": np.ascontiguousarray(s.pid[order], dtype=np.int64),
            "radius_m": pick(s.radius),
            "velocity_m_s": (pick(s.vx), pick(zero), pick(s.vz)),
            "omega_y_rad_s": pick(s.w),
            "force_N": (pick(s.F[:, K.FX]), pick(zero), pick(s.F[:, K.FZ])),
            "n_contacts": np.ascontiguousarray((n_pair + n_wall)[order], dtype=np.int32),
        },
    }


def write_snapshot_vtu(path_stem, point_data):
    """Write path_stem.vtu from snapshot_point_data(...); returns the file path."""
    x, z = point_data["x_m"], point_data["z_m"]
    return pointsToVTK(str(path_stem), x, np.zeros_like(x), z, data=point_data["data"])
