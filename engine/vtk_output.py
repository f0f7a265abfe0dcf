"""Our engine's snapshots as VTK for ParaView (and OVITO): one XML unstructured-grid file
(.vtu) per snapshot, the particles as points in the (x, y = 0, z) frame of the contract, with
point data radius_m, velocity_m_s (vector), omega_y_rad_s, force_N (vector: the contact force on
the particle at that step, pairs and walls), n_contacts and id.

Written here with numpy, in the binary appended XML format ParaView reads (the layout pyevtk's
pointsToVTK writes, byte for byte: tests/test_vtk_snapshots.py), since pyevtk packs vectors
value by value with struct (0.6 s of a 1000-grain pile's 90 snapshots; this writer 0.03 s).
"""
import numpy as np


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


VTK_TYPES = {"int8": "Int8", "uint8": "UInt8", "int32": "Int32", "int64": "Int64",
             "float32": "Float32", "float64": "Float64"}
VTK_VERTEX = 1


def vtu_point_cloud_bytes(x_m, y_m, z_m, data):
    """The .vtu file of a point cloud (every point its own vertex cell) with point data
    {name: array or (x, y, z) arrays}, as bytes: binary appended, raw, UInt64 block headers."""
    n = len(x_m)
    blocks, lines, offset = [], [], 0

    def array(name, values):
        nonlocal offset
        parts = values if isinstance(values, tuple) else (values,)
        a = np.ascontiguousarray(np.stack(parts, axis=1) if len(parts) > 1 else parts[0])
        raw = a.tobytes()
        lines.append(f'<DataArray Name="{name}" NumberOfComponents="{len(parts)}" '
                     f'type="{VTK_TYPES[a.dtype.name]}" format="appended" offset="{offset}"/>')
        blocks.append(np.uint64(len(raw)).tobytes() + raw)
        offset += 8 + len(raw)

    head = ['<?xml version="1.0"?>',
            '<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
            'header_type="UInt64">', "<UnstructuredGrid>",
            f'<Piece NumberOfPoints="{n}" NumberOfCells="{n}">', "<Points>"]
    array("points", (x_m, y_m, z_m))
    lines += ["</Points>", "<Cells>"]
    array("connectivity", np.arange(n, dtype=np.int32))
    array("offsets", np.arange(1, n + 1, dtype=np.int32))
    array("types", np.full(n, VTK_VERTEX, dtype=np.uint8))
    lines.append("</Cells>")
    scalar = next((k for k, v in data.items() if not isinstance(v, tuple)), None)
    vector = next((k for k, v in data.items() if isinstance(v, tuple)), None)
    attrs = (f' Scalars="{scalar}"' if scalar else "") + (f' Vectors="{vector}"' if vector else "")
    lines.append(f"<PointData{attrs}>")
    for name, values in data.items():
        array(name, values)
    lines += ["</PointData>", "</Piece>", "</UnstructuredGrid>",
              '<AppendedData encoding="raw">', "_"]
    text = "\n".join(head + lines).encode()
    return text + b"".join(blocks) + b"\n</AppendedData>\n</VTKFile>"


def write_snapshot_vtu(path_stem, point_data):
    """Write path_stem.vtu from snapshot_point_data(...); returns the file path."""
    x, z = point_data["x_m"], point_data["z_m"]
    path = f"{path_stem}.vtu"
    with open(path, "wb") as f:
        f.write(vtu_point_cloud_bytes(x, np.zeros_like(x), z, point_data["data"]))
    return path
