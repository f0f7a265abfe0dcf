/* The pair pass of engine/kernels.py (touching_pairs + pair_forces, the paper's unclipped
 * law) written in plain C, to tell the cost of the algorithm on this CPU from the cost of
 * numba's code generation.  Same data layout: P rows of 8 doubles (x, z, vx, vz, w, r, 1/m,
 * 1/I), F rows of 4, history rows of H (3: tangential x, z, rolling), uint32 pair indices.  bench/kernels.py compiles it
 * (gcc -O3 -march=native) with --c-reference, checks its forces and history against the numba
 * kernel on the same state, then times `reps` passes. */
#include <math.h>
#include <stdint.h>
#include <string.h>

enum { X, Z, VX, VZ, W, R };
enum { H = 3 };   /* columns of a history row (engine.kernels.H_SIZE) */

static int64_t touching_pairs(int64_t n_pairs, const uint32_t *pi, const uint32_t *pj,
                              double *h, const double *P, uint32_t *touch_k, double *touch_inv)
{
    int64_t m = 0;
    for (int64_t k = 0; k < n_pairs; k++) {
        const double *a = P + 8 * (int64_t)pi[k], *b = P + 8 * (int64_t)pj[k];
        double dx = a[X] - b[X], dz = a[Z] - b[Z], rsum = a[R] + b[R];
        double rsq = dx * dx + dz * dz;
        int t = rsq < rsum * rsum;
        touch_k[m] = (uint32_t)k;
        touch_inv[m] = rsq;
        m += t;
        if (!t) { h[H * k] = 0.0; h[H * k + 1] = 0.0; h[H * k + 2] = 0.0; }
    }
    for (int64_t q = 0; q < m; q++) touch_inv[q] = 1.0 / sqrt(touch_inv[q]);
    return m;
}

/* One pass; returns the largest overlap. */
double pair_forces(int64_t n_pairs, const uint32_t *pi, const uint32_t *pj, double *h,
                   const double *P, double *F, double kn, double kt, double cn, double ct,
                   double mu, double dt, uint32_t *touch_k, double *touch_inv)
{
    int64_t m = touching_pairs(n_pairs, pi, pj, h, P, touch_k, touch_inv);
    double overlap_max = 0.0;
    for (int64_t q = 0; q < m; q++) {
        int64_t k = touch_k[q];
        double inv = touch_inv[q];
        int64_t i = pi[k], j = pj[k];
        const double *a = P + 8 * i, *b = P + 8 * j;
        double dx = a[X] - b[X], dz = a[Z] - b[Z];
        double ex = dx * inv, ez = dz * inv;
        double delta = a[R] + b[R] - (dx * dx + dz * dz) * inv;
        overlap_max = overlap_max > delta ? overlap_max : delta;
        double ci = a[R] - 0.5 * delta, cj = b[R] - 0.5 * delta;
        double vrx = a[VX] - b[VX], vrz = a[VZ] - b[VZ];
        double vn = vrx * ex + vrz * ez;
        double u = ex * vrz - ez * vrx + ci * a[W] + cj * b[W];
        double shear = ex * h[H * k + 1] - ez * h[H * k];
        double fn = kn * delta - cn * vn;
        double s = shear + u * dt;
        double ft = -kt * s;
        double ft_shear = kt * fabs(s), ft_friction = mu * fabs(fn);
        if (ft_shear > ft_friction) {
            double ratio = ft_friction / ft_shear;
            ft *= ratio;
            s *= ratio;
        } else {
            ft -= ct * u;
        }
        h[H * k] = -s * ez;
        h[H * k + 1] = s * ex;
        double fx = fn * ex - ft * ez, fz = fn * ez + ft * ex;
        double *fi = F + 4 * i, *fj = F + 4 * j;
        fi[0] += fx; fi[1] += fz; fi[2] += ci * ft;
        fj[0] -= fx; fj[1] -= fz; fj[2] += cj * ft;
    }
    return overlap_max;
}

/* reps passes, each from the same history h0 (copied into h), as the numba timing loop does. */
double time_pair_forces(int64_t reps, int64_t n_pairs, const uint32_t *pi, const uint32_t *pj,
                        const double *h0, double *h, const double *P, double *F, double kn,
                        double kt, double cn, double ct, double mu, double dt,
                        uint32_t *touch_k, double *touch_inv)
{
    double acc = 0.0;
    for (int64_t r = 0; r < reps; r++) {
        memcpy(h, h0, sizeof(double) * H * (size_t)n_pairs);
        acc += pair_forces(n_pairs, pi, pj, h, P, F, kn, kt, cn, ct, mu, dt, touch_k, touch_inv);
    }
    return acc;
}
