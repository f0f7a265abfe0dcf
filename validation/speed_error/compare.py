"""Errors of an ensemble against the reference ensemble, each with its statistical noise floor.

Quantities (postprocess conventions; one row per run from postprocess.metrics):
  profile_rms        RMS over the reference pile's footprint window of the difference of the two
                     apex-aligned mean base profiles (force_N per bin), divided by the peak of the
                     reference mean profile in that window.  Window: bins whose centre is within
                     half the reference's mean footprint width of the apex (rolled-out particles
                     far out on the base are left out).
  dip_index_D        D(setting) - D(reference) of the dip index (postprocess.dip: ratio of the
                     ensemble means of the apex and flank windows), an absolute difference (D
                     is near 0), its noise floor the half width of the bootstrap 95 % CI of the
                     difference (postprocess.dip.dip_difference).
  apex_force_N, apex_force_smoothed_N (the apex bin alone, and the mean of the 5 bins around
                     it), dip_ratio_mean_smoothed, height_m, angle_of_repose_deg,
                     weight_balance
                     relative difference of the ensemble means, (mean - mean_ref) / |mean_ref|.
  lost_fraction      the particles lost (n_lost) over those released, an absolute difference of
                     the ensemble means (the reference may lose none).
  clog_rate          the fraction of a setting's runs that clogged the funnel (every run tried,
                     not only the settled ones), an absolute difference; its noise floor is the
                     Wald 95 % half width of a difference of two proportions (0 when neither
                     setting clogs).  A numerics that changes how often the outlet arches is
                     not of equal error, even when its settled piles are.
Noise floor: the 95 % CI half width of the difference of two independent ensemble means (Welch:
t(0.975, nu) sqrt(s1^2/n1 + s2^2/n2), nu by Welch-Satterthwaite), in the same units as the
error: divided by |mean_ref| for the scalars; for the profile the RMS over the window of the
per-bin half widths, divided by the same peak.  An error below its noise floor is "below
noise": the ensembles cannot tell the setting from the reference.
"""
import numpy as np
import pandas as pd
from scipy.spatial import cKDTree

from postprocess.dip import dip_difference, tidy_table, welch_half_width
from postprocess.ensemble import mean_profile
from postprocess.metrics import pile_metrics
from postprocess.profile import base_profile
from postprocess.seeds import is_clog
from rundir.contract import read_run

SCALARS = ("apex_force_N", "apex_force_smoothed_N", "dip_ratio_mean_smoothed", "height_m",
           "angle_of_repose_deg", "weight_balance", "lost_fraction")
# reported as absolute differences of the means (relative ones are undefined near 0)
ABSOLUTE = ("dip_index_D", "lost_fraction", "clog_rate")
QUANTITIES = ("profile_rms", "dip_index_D") + SCALARS + ("clog_rate",)
LABELS = {
    "profile_rms": "mean base profile (RMS / peak)",
    "apex_force_N": "apex force (apex bin)",
    "apex_force_smoothed_N": "apex force (5 bins)",
    "dip_ratio_mean_smoothed": "dip ratio (smoothed)",
    "height_m": "pile height",
    "angle_of_repose_deg": "angle of repose",
    "dip_index_D": "dip index D (absolute)",
    "weight_balance": "weight balance",
    "lost_fraction": "lost particles (fraction, absolute)",
    "clog_rate": "clog rate (fraction of runs, absolute)",
}


def max_overlap_fraction(run):
    """Deepest overlap of the final state (pairs and base), as a fraction of the mean diameter."""
    p = run["particles"]
    xz = p[["x_m", "z_m"]].to_numpy()
    r = p["radius_m"].to_numpy()
    pairs = cKDTree(xz).query_pairs(2.0 * r.max(), output_type="ndarray")
    deepest = 0.0
    if len(pairs):
        i, j = pairs[:, 0], pairs[:, 1]
        gap = np.hypot(*(xz[i] - xz[j]).T) - (r[i] + r[j])
        deepest = max(deepest, float(-gap.min()))
    base = r - p["z_m"].to_numpy()          # the base is z = 0
    on = np.abs(p["x_m"].to_numpy()) <= 0.5 * run["scene"]["geometry"]["base_length_m"]
    if on.any():
        deepest = max(deepest, float(base[on].max()))
    return max(deepest, 0.0) / (2.0 * float(r.mean()))


class Ensemble:
    """The ok runs of one setting and engine: per-run metrics, profiles, costs."""

    def __init__(self, run_dirs, bin_width_m):
        runs = [read_run(d) for d in run_dirs]
        metrics = pd.DataFrame([pile_metrics(r, bin_width_m) for r in runs])
        metrics["max_overlap_fraction_d"] = [max_overlap_fraction(r) for r in runs]
        metrics["lost_fraction"] = [float(m) / r["scene"]["particles"]["count"]
                                    for m, r in zip(metrics["n_lost"], runs)]
        self._hold(list(run_dirs), runs, bin_width_m, metrics,
                   [base_profile(r, bin_width_m) for r in runs])

    def _hold(self, dirs, runs, bin_width_m, metrics, base_profiles):
        """Every field of an ensemble, set in this one place (the constructor and subset)."""
        self.dirs, self.runs, self.w = dirs, runs, bin_width_m
        self.metrics, self.base_profiles = metrics, base_profiles
        self.profile = mean_profile(base_profiles, bin_width_m)

    def subset(self, idx):
        """The ensemble of some of these runs, by index (a permutation null regroups a pooled
        ensemble without reading a run again)."""
        idx = [int(i) for i in idx]
        out = Ensemble.__new__(Ensemble)
        out._hold([self.dirs[i] for i in idx], [self.runs[i] for i in idx], self.w,
                  self.metrics.iloc[idx].reset_index(drop=True),
                  [self.base_profiles[i] for i in idx])
        seeds = {r["info"].get("seed") for r in out.runs}
        table = self.dip_table
        out._dip_table = table[table["seed"].isin(seeds)].reset_index(drop=True)
        return out

    def __len__(self):
        return len(self.runs)

    @property
    def dip_table(self):
        """The tidy table of the dip index (seed, x_over_L, force_N), built on first use."""
        if not hasattr(self, "_dip_table"):
            self._dip_table = tidy_table(self.dirs)[0]
        return self._dip_table


def clog_rate_error(reasons, ref_reasons, z=1.959964):
    """(|p - p_ref|, Wald half width of p - p_ref, p - p_ref) of the clogged fractions of two
    sets of runs, given each run's failure reason (None for a settled run)."""
    n, n_ref = len(reasons), len(ref_reasons)
    if n == 0 or n_ref == 0:
        return np.nan, np.nan, np.nan
    p = sum(is_clog(r) for r in reasons) / n
    p_ref = sum(is_clog(r) for r in ref_reasons) / n_ref
    half = z * np.sqrt(p * (1 - p) / n + p_ref * (1 - p_ref) / n_ref)
    return abs(p - p_ref), float(half), p - p_ref


def dip_index_error(table, ref_table):
    """(|D - D_ref|, half width of the bootstrap 95 % CI of D - D_ref, D - D_ref) of two tidy
    dip tables (module docstring)."""
    d = dip_difference(table, ref_table)
    return abs(d["D_difference"]), 0.5 * (d["ci_high"] - d["ci_low"]), d["D_difference"]


def profile_error(ens, ref):
    """(error, noise floor) of the mean profile (module docstring)."""
    half = 0.5 * float(ref.metrics["footprint_width_m"].mean())
    cols = ["bin", "force_N_mean", "force_N_sd", "n_runs"]
    both = ref.profile[cols].merge(ens.profile[cols], on="bin", suffixes=("_ref", ""))
    both = both[np.abs(both["bin"] * ref.w) <= half]
    peak = float(both["force_N_mean_ref"].max())
    diff = both["force_N_mean"] - both["force_N_mean_ref"]
    half_widths = [welch_half_width(a, na, b, nb) for a, na, b, nb in zip(
        both["force_N_sd_ref"], both["n_runs_ref"], both["force_N_sd"], both["n_runs"])]
    err = float(np.sqrt(np.mean(diff ** 2))) / peak
    noise = float(np.sqrt(np.nanmean(np.square(half_widths)))) / peak
    return err, noise, float(diff.mean() / peak)


def scalar_error(ens, ref, name):
    """(|relative difference|, relative noise floor, signed relative difference); for the
    ABSOLUTE quantities the differences themselves."""
    a = ref.metrics[name].to_numpy(float)
    b = ens.metrics[name].to_numpy(float)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if len(a) == 0 or len(b) == 0:
        return np.nan, np.nan, np.nan
    scale = 1.0 if name in ABSOLUTE else abs(a.mean())
    diff = (b.mean() - a.mean()) / scale
    sd_a = a.std(ddof=1) if len(a) > 1 else np.nan
    sd_b = b.std(ddof=1) if len(b) > 1 else np.nan
    return abs(diff), welch_half_width(sd_a, len(a), sd_b, len(b)) / scale, diff


def errors(ens, ref):
    """{quantity: (error, noise floor, signed difference)} of ens against ref."""
    out = {"profile_rms": profile_error(ens, ref),
           "dip_index_D": dip_index_error(ens.dip_table, ref.dip_table)}
    for q in SCALARS:
        out[q] = scalar_error(ens, ref, q)
    return out
