"""Which particles form the pile, where its apex is, and its free surface (from the contract only).

Pile membership rule (``pile_mask``):
  1. a particle whose centre is above the funnel outlet at the end of the run
     (scene.protocol.in_funnel_mask at run.json simulated_time_s) is still in or hanging from the
     funnel: not pile;
  2. a particle whose centre is below scene.protocol.LOST_BELOW_Z_M has left the base: not pile;
  3. of the rest, two particles touch when their centre distance is at most
     (r_i + r_j) * (1 + TOUCH_TOLERANCE); a particle touches the base when it has a row in
     base_contacts.csv;
  4. the pile is the largest cluster of touching particles that contains a particle touching the
     base.  Particles resting alone on the base (rolled-off loners), or clusters not connected to
     the base (e.g. a stream still falling), are not pile.
The rule uses positions only, so it works for any engine, with or without pair_contacts.csv.

Apex: the pile particle with the highest top (z + r); ties go to the one nearest the base centre.
Pile height: that top, z + r.

Free surface (``surface_points``): pile particles binned by centre x in bins of width
surface_bin_m centred on the apex (the profile's half-open convention); in each bin the particle
with the highest top gives one surface point (its centre x, its top z + r).
"""
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from scene.protocol import LOST_BELOW_Z_M, in_funnel_mask
from scene.resolved import resolve_unchecked

# Relative gap below which two discs count as touching (float round-off in CSV, soft overlaps).
TOUCH_TOLERANCE = 1e-3


def final_time_s(run):
    t = run["info"].get("simulated_time_s")
    if t is None:
        raise ValueError(f"run {run.get('dir')}: run.json has no simulated_time_s, needed to place "
                         f"the funnel outlet at the end of the run")
    return float(t)


def outside_funnel_mask(run):
    """True for particles not in (or above) the funnel at the end of the run."""
    p = run["particles"]
    return ~in_funnel_mask(run["scene"], final_time_s(run), p["z_m"].to_numpy())


def touching_pairs(x_m, z_m, radius_m, tolerance=TOUCH_TOLERANCE):
    """Index pairs (i, j), i < j, of discs whose centre distance is <= (r_i + r_j)(1 + tol)."""
    pts = np.column_stack([x_m, z_m])
    if len(pts) < 2:
        return np.zeros((0, 2), dtype=int)
    tree = cKDTree(pts)
    candidates = tree.query_pairs(2.0 * float(np.max(radius_m)) * (1.0 + tolerance),
                                  output_type="ndarray")
    if len(candidates) == 0:
        return np.zeros((0, 2), dtype=int)
    i, j = candidates[:, 0], candidates[:, 1]
    dist = np.hypot(pts[i, 0] - pts[j, 0], pts[i, 1] - pts[j, 1])
    touching = dist <= (radius_m[i] + radius_m[j]) * (1.0 + tolerance)
    return candidates[touching]


def pile_mask(run):
    """Boolean array over particles.csv rows: True for particles of the pile (module docstring)."""
    p = run["particles"]
    n = len(p)
    candidate = outside_funnel_mask(run) & (p["z_m"].to_numpy() >= LOST_BELOW_Z_M)
    idx = np.flatnonzero(candidate)
    on_base_ids = set(run["base_contacts"]["particle_id"].astype(int))
    on_base = p["id"].astype(int).isin(on_base_ids).to_numpy()[idx]
    if not on_base.any():
        raise ValueError(f"run {run.get('dir')}: no particle outside the funnel touches the base "
                         f"(base_contacts.csv is empty or names no such particle): no pile")
    pairs = touching_pairs(p["x_m"].to_numpy()[idx], p["z_m"].to_numpy()[idx],
                           p["radius_m"].to_numpy()[idx])
    m = len(idx)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(m, m))
    _, label = connected_components(graph, directed=False)
    sizes = np.bincount(label)
    grounded = np.unique(label[on_base])
    pile_label = grounded[np.argmax(sizes[grounded])]
    mask = np.zeros(n, dtype=bool)
    mask[idx[label == pile_label]] = True
    return mask


def apex(run, mask=None):
    """(apex_x_m, height_m): centre x and top z + r of the highest pile particle."""
    p = run["particles"]
    mask = pile_mask(run) if mask is None else mask
    x = p["x_m"].to_numpy()[mask]
    top = (p["z_m"] + p["radius_m"]).to_numpy()[mask]
    highest = np.flatnonzero(top == top.max())
    k = highest[np.argmin(np.abs(x[highest]))]
    return float(x[k]), float(top[k])


def apex_x_m(run):
    return apex(run)[0]


def default_bin_width_m(run):
    """One mean particle diameter of the run's scene."""
    return resolve_unchecked(run["scene"]).mean_diameter_m


def bin_index(x_m, x_ref_m, bin_width_m):
    """Index k of the half-open bin [x_ref + (k - 1/2) w, x_ref + (k + 1/2) w) holding x.

    Positions within 1e-9 bin widths of an edge count as on the edge (so decimal positions that
    lie on an edge up to float round-off go to the bin on the right, as the convention says).
    """
    u = (np.asarray(x_m, dtype=float) - x_ref_m) / bin_width_m + 0.5
    return np.floor(np.round(u, 9)).astype(int)


def surface_points(run, surface_bin_m=None, mask=None):
    """Free-surface points of the pile: DataFrame with x_m, top_m (one per occupied bin)."""
    import pandas as pd

    p = run["particles"]
    mask = pile_mask(run) if mask is None else mask
    w = default_bin_width_m(run) if surface_bin_m is None else surface_bin_m
    ax, _ = apex(run, mask)
    x = p["x_m"].to_numpy()[mask]
    top = (p["z_m"] + p["radius_m"]).to_numpy()[mask]
    df = pd.DataFrame({"bin": bin_index(x, ax, w), "x_m": x, "top_m": top})
    best = df.loc[df.groupby("bin")["top_m"].idxmax()].sort_values("x_m")
    return best[["x_m", "top_m"]].reset_index(drop=True)


# Flank fits (the rules: postprocess.metrics' docstring).  They belong with the pile's
# geometry: the profile aligns on their apex and the metrics report them.
FLANK_FIT_FRACTION = (0.2, 0.8)
MIN_FLANK_POINTS = 3


def fit_line(x, z):
    """(intercept, slope) of the least-squares line z = a + b x."""
    b, a = np.polyfit(x, z, 1)
    return float(a), float(b)


def flank_fits(run, surface_bin_m=None, fit_fraction=FLANK_FIT_FRACTION, mask=None):
    """Linear fits to the two flanks of the free surface (module docstring) and what follows."""
    mask = pile_mask(run) if mask is None else mask
    ax, height = apex(run, mask)
    surf = surface_points(run, surface_bin_m, mask)
    lo, hi = fit_fraction[0] * height, fit_fraction[1] * height
    band = surf[(surf["top_m"] >= lo) & (surf["top_m"] <= hi)]
    out = {"apex_x_m": ax, "height_m": height}
    lines = {}
    for side, sel, sign in (("left", band["x_m"] < ax, 1.0), ("right", band["x_m"] > ax, -1.0)):
        pts = band[sel]
        out[f"n_surface_points_{side}"] = len(pts)
        if len(pts) < MIN_FLANK_POINTS:
            out[f"angle_{side}_deg"] = np.nan
            lines[side] = None
            continue
        a, b = fit_line(pts["x_m"].to_numpy(), pts["top_m"].to_numpy())
        lines[side] = (a, b)
        out[f"angle_{side}_deg"] = float(np.degrees(np.arctan(sign * b)))
    out["angle_of_repose_deg"] = 0.5 * (out["angle_left_deg"] + out["angle_right_deg"])
    if lines["left"] and lines["right"] and lines["left"][1] != lines["right"][1]:
        (al, bl), (ar, br) = lines["left"], lines["right"]
        out["apex_fit_x_m"] = (ar - al) / (bl - br)
        out["base_width_fit_m"] = (-ar / br) - (-al / bl)
    else:
        out["apex_fit_x_m"] = np.nan
        out["base_width_fit_m"] = np.nan
    return out
