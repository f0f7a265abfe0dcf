"""Calibration of the dip index (postprocess.dip) on synthetic ensembles with a known answer:
false-dip rate, power against the number of seeds and the pile size, seeds needed.

    python -m postprocess.dip_power --profiles LABEL=dip_profile.csv [...] --out-dir results/dip \
        [--ensembles 2000] [--method fieller]

Synthetic ensembles (``synthetic_ensemble``): each seed's profile on the x / L bins of the dip
index is  force_b = shape(x_b) (1 + s + e_b): a per-seed level s ~ N(0, sigma_seed^2) and bin
noise e_b, Gaussian with sd sigma_bin and correlation lag1_corr between neighbouring bins (an
AR(1) chain along x).  The three numbers are measured on real piles (``measure_scatter``: each
seed's profile over |x| < 0.5 L divided by the ensemble mean profile).  Shapes (``shape``):
  flat   1 for |x| <= 0.5 L, falling linearly to 0 at L:    D = 0 exactly
  hump   1 - |x| / L (the hydrostatic triangle):             D = 1 - 0.95 / 0.70 = -0.357
  dip    flat times 1 - c (1 + cos(pi x / 0.2 L)) / 2 inside |x| < 0.2 L, c chosen so that D
         equals the dip's depth exactly (0.03, 0.05, 0.10 in the README), the flanks untouched.
Pile size: a bin of 0.05 L holds about 0.1 L / d base contacts, and L grows as sqrt(N), so the
bin noise of independent contact forces scales as N^-1/4 (sigma_bin(N) = sigma_bin(N0)
(N0 / N)^SIZE_EXPONENT); ``measure_scatter`` at two pile sizes checks the exponent where both
were run.  Power is the fraction of ensembles whose CI lies above 0 (ci_low > 0); the false-dip
rate is that fraction for the flat and hump shapes.  The analytic power (``analytic_power``)
is the normal approximation of the same test with the exact covariance of the window means
under the noise model; the seeds needed for 80 % power follow from it.
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from postprocess.dip import (APEX_WINDOW_L, BIN_WIDTH_L, CONFIDENCE, FLANK_WINDOW_L,
                             bootstrap_ratio_ci, fieller_ratio_ci)
from rundir.cli import read_table

SIZE_EXPONENT = 0.25
DIP_DEPTHS = (0.03, 0.05, 0.10)
SEED_COUNTS = (5, 10, 20, 40, 80, 160)
PILE_SIZES = (250, 1000, 5000, 10000)
TARGET_POWER = 0.8
FLAT_TOP_L = 0.5
DIP_HALF_WIDTH_L = 0.2


def bin_centres(extent_L=1.0, bin_width_L=BIN_WIDTH_L):
    k = int(round(extent_L / bin_width_L))
    return (np.arange(-k, k) + 0.5) * bin_width_L


def window_masks(x):
    a = np.abs(x)
    return a < APEX_WINDOW_L[1], (a > FLANK_WINDOW_L[0]) & (a < FLANK_WINDOW_L[1])


def dip_bump(x):
    a = np.abs(x)
    return np.where(a < DIP_HALF_WIDTH_L, 0.5 * (1 + np.cos(np.pi * x / DIP_HALF_WIDTH_L)), 0.0)


def shape(kind, x, depth=0.0):
    """Mean profile of a synthetic ensemble (module docstring); its D is exact."""
    a = np.abs(x)
    flat = np.clip(np.where(a <= FLAT_TOP_L, 1.0, (1 - a) / (1 - FLAT_TOP_L)), 0.0, None)
    if kind == "flat":
        return flat
    if kind == "hump":
        return np.clip(1 - a, 0.0, None)
    if kind == "dip":
        apex, _ = window_masks(x)
        c = depth / dip_bump(x[apex]).mean()
        return flat * (1 - c * dip_bump(x))
    raise ValueError(f"shape must be flat, hump or dip, got '{kind}'")


def true_D(profile, x):
    apex, flank = window_masks(x)
    return 1 - profile[apex].mean() / profile[flank].mean()


def noise_covariance(x, sigma_bin, lag1_corr, sigma_seed):
    """Covariance of (1 + s + e_b) across bins: sigma_seed^2 + sigma_bin^2 rho^|i-j|."""
    i = np.arange(len(x))
    return sigma_seed ** 2 + sigma_bin ** 2 * lag1_corr ** np.abs(i[:, None] - i[None, :])


def synthetic_forces(mu, n_ensembles, n_seeds, noise, rng):
    """(n_ensembles, n_seeds, n_bins) forces: mu (1 + s + e), e an AR(1) chain along the bins."""
    sb, rho, ss = noise["sigma_bin"], noise["lag1_corr"], noise["sigma_seed"]
    m = len(mu)
    z = rng.standard_normal((n_ensembles, n_seeds, m))
    e = np.empty_like(z)
    e[..., 0] = z[..., 0]
    c = math.sqrt(1 - rho * rho)
    for b in range(1, m):
        e[..., b] = rho * e[..., b - 1] + c * z[..., b]
    s = ss * rng.standard_normal((n_ensembles, n_seeds, 1))
    return mu * (1 + s + sb * e)


def synthetic_ensemble(kind, n_seeds, noise, rng, depth=0.0, force_scale_N=1e-3):
    """One synthetic ensemble as a tidy table (seed, x_over_L, force_N) for dip_index."""
    x = bin_centres()
    f = force_scale_N * synthetic_forces(shape(kind, x, depth), 1, n_seeds, noise, rng)[0]
    return pd.DataFrame({"seed": np.repeat(np.arange(1, n_seeds + 1), len(x)),
                         "x_over_L": np.tile(x, n_seeds), "force_N": f.ravel()})


def dip_rejections(kind, n_seeds, noise, n_ensembles, rng, depth=0.0, method="fieller",
                   confidence=CONFIDENCE, n_boot=1000):
    """Boolean array: for each of n_ensembles synthetic ensembles, does its CI lie above 0?"""
    x = bin_centres()
    apex, flank = window_masks(x)
    f = synthetic_forces(shape(kind, x, depth), n_ensembles, n_seeds, noise, rng)
    a, fl = f[..., apex].mean(-1), f[..., flank].mean(-1)
    if method == "fieller":
        _, _, hi = fieller_ratio_ci(a, fl, confidence)
    elif method == "bootstrap":
        hi = np.array([bootstrap_ratio_ci(a[i], fl[i], confidence, n_boot, rng_seed=i)[2]
                       for i in range(n_ensembles)])
    else:
        raise ValueError(f"method must be 'fieller' or 'bootstrap', got '{method}'")
    return hi < 1.0               # D's lower bound 1 - hi above 0


def window_moments(kind, noise, depth=0.0):
    """Means and (co)variances of one seed's apex and flank window means under the model."""
    x = bin_centres()
    apex, flank = window_masks(x)
    mu = shape(kind, x, depth)
    cov = noise_covariance(x, noise["sigma_bin"], noise["lag1_corr"], noise["sigma_seed"])
    wa = np.where(apex, mu, 0.0) / apex.sum()
    wf = np.where(flank, mu, 0.0) / flank.sum()
    return {"A": wa.sum(), "F": wf.sum(), "var_a": wa @ cov @ wa, "var_f": wf @ cov @ wf,
            "cov_af": wa @ cov @ wf}


def se_D(kind, noise, n_seeds, depth=0.0):
    """Standard error of D over n_seeds by the delta method (exact moments of the model)."""
    m = window_moments(kind, noise, depth)
    r = m["A"] / m["F"]
    var_z = m["var_a"] - 2 * r * m["cov_af"] + r * r * m["var_f"]
    return math.sqrt(var_z / n_seeds) / m["F"]


def analytic_power(depth, noise, n_seeds, confidence=CONFIDENCE):
    """Normal-approximation power of 'CI above 0' for a dip of this depth (t quantile)."""
    se = se_D("dip", noise, n_seeds, depth)
    t = stats.t.ppf(0.5 + confidence / 2, n_seeds - 1)
    return float(stats.norm.sf(t - depth / se))


def seeds_needed(depth, noise, power=TARGET_POWER, confidence=CONFIDENCE, n_max=100000):
    """Smallest seed count whose analytic power reaches `power`."""
    lo, hi = 2, 2
    while analytic_power(depth, noise, hi, confidence) < power:
        lo, hi = hi, hi * 2
        if hi > n_max:
            return math.inf
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if analytic_power(depth, noise, mid, confidence) < power else (lo, mid)
    return hi


def scaled_noise(noise, n_particles, n_reference):
    out = dict(noise)
    out["sigma_bin"] = noise["sigma_bin"] * (n_reference / n_particles) ** SIZE_EXPONENT
    return out


# ---------------------------------------------------------------- scatter of real piles

def measure_scatter(table, extent_L=FLAT_TOP_L, far_lag=4):
    """sigma_bin, lag1_corr, sigma_seed of a real tidy table, by moments of the across-seed
    covariance C of r_b = force_b / (ensemble mean of bin b) - 1 over |x| < extent_L:
    sigma_seed^2 = mean C at lags >= far_lag (where rho^lag has died out), sigma_bin^2 = mean
    diagonal - sigma_seed^2, lag1_corr = (mean C at lag 1 - sigma_seed^2) / sigma_bin^2.  Also
    the measured relative sd of the per-seed window means and their correlation (what the
    model must reproduce: model_window_sd)."""
    t = table[np.abs(table["x_over_L"]) < extent_L]
    wide = t.pivot_table(index="seed", columns="x_over_L", values="force_N", aggfunc="sum")
    wide = wide.dropna(axis=1)
    if len(wide) < 3:
        raise ValueError(f"measuring the scatter needs at least 3 seeds, got {len(wide)}")
    r = (wide / wide.mean(axis=0) - 1.0).to_numpy()
    c = np.cov(r, rowvar=False)
    m = c.shape[0]
    lag = np.abs(np.arange(m)[:, None] - np.arange(m)[None, :])
    ss2 = max(float(c[lag >= far_lag].mean()), 0.0)
    sb2 = float(np.diag(c).mean()) - ss2
    x = np.asarray(wide.columns, float)
    apex, flank = window_masks(x)
    a = (wide.to_numpy() * apex).sum(1) / apex.sum()
    f = (wide.to_numpy() * flank).sum(1) / flank.sum()
    # the spread of one seed's contribution to D (delta method on the measured window means)
    # and the seeds a 5 % dip needs at 80 % power by it, without the noise model
    z = a - a.mean() / f.mean() * f
    sd_one = float(z.std(ddof=1) / f.mean())
    n_measured = math.ceil(((stats.norm.ppf(0.975) + stats.norm.ppf(TARGET_POWER)) * sd_one
                            / 0.05) ** 2)
    return {"n_seeds": len(wide), "n_bins": m, "sigma_bin": math.sqrt(sb2),
            "se_D_one_seed": sd_one, "seeds_for_80pct_dip_0.05_measured": n_measured,
            "lag1_corr": float((c[lag == 1].mean() - ss2) / sb2), "sigma_seed": math.sqrt(ss2),
            "apex_window_rel_sd": float(a.std(ddof=1) / a.mean()),
            "flank_window_rel_sd": float(f.std(ddof=1) / f.mean()),
            "window_corr": float(np.corrcoef(a, f)[0, 1])}


def model_se_D_one_seed(noise):
    """The noise model's spread of one seed's contribution to D (flat shape)."""
    return se_D("flat", noise, 1)


def model_window_sd(noise):
    """Relative sd of the apex and flank window means the noise model implies (flat shape)."""
    m = window_moments("flat", noise)
    return math.sqrt(m["var_a"]) / m["A"], math.sqrt(m["var_f"]) / m["F"]


# ---------------------------------------------------------------- tables

def calibration_table(noise, n_ensembles, rng, seed_counts=(10, 20), method="fieller"):
    """False-dip rate (flat, hump) and power (dips) at each seed count, Monte Carlo."""
    rows = []
    for n in seed_counts:
        for kind, depth in [("flat", 0.0), ("hump", 0.0)] + [("dip", d) for d in DIP_DEPTHS]:
            rej = dip_rejections(kind, n, noise, n_ensembles, rng, depth, method)
            k = int(rej.sum())
            rows.append({"shape": kind, "depth": depth if kind == "dip" else
                         round(true_D(shape(kind, bin_centres()), bin_centres()), 4),
                         "n_seeds": n, "ensembles": n_ensembles, "dip_found": k,
                         "rate": k / n_ensembles,
                         "analytic": analytic_power(depth, noise, n) if kind == "dip" else np.nan,
                         "method": method})
    return pd.DataFrame(rows)


def power_table(noise, n_reference, depth=0.05, seed_counts=SEED_COUNTS, sizes=PILE_SIZES):
    rows = []
    for N in sizes:
        nz = scaled_noise(noise, N, n_reference)
        row = {"n_particles": N, "sigma_bin": nz["sigma_bin"],
               "se_D_20_seeds": se_D("dip", nz, 20, depth)}
        for n in seed_counts:
            row[f"power_{n}_seeds"] = analytic_power(depth, nz, n)
        for d in DIP_DEPTHS:
            row[f"seeds_for_80pct_dip_{d:g}"] = seeds_needed(d, nz)
        rows.append(row)
    return pd.DataFrame(rows)


def pooled_noise(measured):
    """Seed-weighted mean of measured noise parameters of several ensembles."""
    w = np.array([m["n_seeds"] for m in measured], float)
    return {k: float(np.average([m[k] for m in measured], weights=w))
            for k in ("sigma_bin", "lag1_corr", "sigma_seed")}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profiles", nargs="+", required=True, metavar="LABEL=CSV",
                    help="tidy tables (postprocess.dip --profile-out) of real ensembles")
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--ensembles", type=int, default=2000)
    ap.add_argument("--method", choices=("fieller", "bootstrap"), default="fieller")
    ap.add_argument("--rng-seed", type=int, default=12)
    args = ap.parse_args(argv)
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    measured = []
    for item in args.profiles:
        label, path = item.split("=", 1)
        t = read_table(path)
        m = measure_scatter(t)
        m["label"] = label
        m["model_apex_rel_sd"], m["model_flank_rel_sd"] = model_window_sd(m)
        m["model_se_D_one_seed"] = model_se_D_one_seed(m)
        measured.append(m)
    noise_df = pd.DataFrame(measured)
    noise = pooled_noise(measured)
    noise_df.to_csv(out / "noise.csv", index=False)
    rng = np.random.default_rng(args.rng_seed)
    cal = calibration_table(noise, args.ensembles, rng, method=args.method)
    cal.to_csv(out / "calibration.csv", index=False)
    pw = power_table(noise, 1000)
    pw.to_csv(out / "power.csv", index=False)
    pd.set_option("display.width", 200)
    print("pooled noise:", noise)
    print(noise_df.to_string(index=False))
    print(cal.to_string(index=False))
    print(pw.to_string(index=False))
    return 0


if __name__ == "__main__":
    from rundir.cli import run_main
    sys.exit(run_main(main))
