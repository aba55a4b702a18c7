/* Numerical building blocks (see numerics.h): Gauss-Legendre rules from generated tables,
 * Brent's bracketing root finder, and the Runge-Kutta-Gill step. */
#include "numerics.h"
#include "gauss_tables.h"

#include <float.h>
#include <math.h>

GaussRule gauss_legendre(int n)
{
    GaussRule g;
    int k;
    if (n < 1) n = 1;
    if (n > GL_MAX_NODES) n = GL_MAX_NODES;
    k = gl_table_offset[n - 1];
    g.n = n;
    g.x = &gl_table_x[k];
    g.w = &gl_table_w[k];
    return g;
}

/* Brent (1973), "Algorithms for minimization without derivatives", ch. 4: inverse quadratic
 * interpolation / secant steps, with bisection whenever they do not shrink the bracket fast
 * enough. The bracket [b, c] always straddles the sign change, so on a discontinuous
 * monotone f it closes on the jump. Signs are compared, never multiplied (no overflow). */
int root_brent(RootFn f, void *ctx, double a, double b, double fa, double fb,
               double xtol, int maxit, double *x)
{
    double c, fc, d, e;
    int it;

    if (isnan(fa) || isnan(fb) || !isfinite(a) || !isfinite(b)) {
        *x = (fabs(fa) <= fabs(fb) || isnan(fb)) ? a : b;
        return 1;
    }
    if (fa == 0.0) { *x = a; return 0; }
    if (fb == 0.0) { *x = b; return 0; }
    if ((fa > 0.0) == (fb > 0.0)) {
        *x = (fabs(fa) <= fabs(fb)) ? a : b;
        return 1;
    }
    if (!(xtol > 0.0)) xtol = 0.0;

    c = a; fc = fa;
    d = b - a; e = d;
    for (it = 0; it < maxit; ++it) {
        double tol1, m;
        if ((fb > 0.0) == (fc > 0.0)) {        /* keep the sign change inside [b, c] */
            c = a; fc = fa;
            d = b - a; e = d;
        }
        if (fabs(fc) < fabs(fb)) {             /* b is the best estimate */
            a = b; b = c; c = a;
            fa = fb; fb = fc; fc = fa;
        }
        tol1 = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * xtol;
        m = 0.5 * (c - b);
        if (fabs(m) <= tol1 || fb == 0.0) {
            *x = b;
            return 0;
        }
        if (fabs(e) >= tol1 && fabs(fa) > fabs(fb)) {
            double p, q, r, s = fb / fa;
            if (a == c) {                      /* secant */
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {                           /* inverse quadratic interpolation */
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0) q = -q; else p = -p;
            /* accept the interpolation only if it falls well inside the bracket and the
             * step is shrinking (comparisons with NaN are false: bisection) */
            if (2.0 * p < 3.0 * m * q - fabs(tol1 * q) && 2.0 * p < fabs(e * q)) {
                e = d;
                d = p / q;
            } else {
                d = m; e = m;
            }
        } else {
            d = m; e = m;
        }
        a = b; fa = fb;
        if (fabs(d) > tol1) b += d;
        else b += (m > 0.0) ? tol1 : -tol1;
        fb = f(b, ctx);
        if (isnan(fb)) {                       /* f failed: give back the last good point */
            *x = a;
            return 2;
        }
    }
    *x = b;
    return 2;
}

/* Runge-Kutta-Gill, 4th order (Gill 1951), written with explicit stages:
 *   k1 = h f(t, y)
 *   k2 = h f(t + h/2, y + k1/2)
 *   k3 = h f(t + h/2, y + (-1/2 + 1/sqrt2) k1 + (1 - 1/sqrt2) k2)
 *   k4 = h f(t + h,   y - (1/sqrt2) k2 + (1 + 1/sqrt2) k3)
 *   y += (k1 + (2 - sqrt2) k2 + (2 + sqrt2) k3 + k4) / 6
 * n outside 1..RKG_MAX_DIM: y is left unchanged. */
void rk_gill_step(OdeFn f, void *ctx, double t, double h, int n, double *y)
{
    const double rs2 = 0.70710678118654752440;  /* 1/sqrt(2) */
    const double s2 = 1.41421356237309504880;   /* sqrt(2) */
    double k1[RKG_MAX_DIM], k2[RKG_MAX_DIM], k3[RKG_MAX_DIM], k4[RKG_MAX_DIM];
    double yt[RKG_MAX_DIM];
    int j;

    if (n < 1 || n > RKG_MAX_DIM) return;

    f(t, y, k1, ctx);
    for (j = 0; j < n; ++j) {
        k1[j] *= h;
        yt[j] = y[j] + 0.5 * k1[j];
    }
    f(t + 0.5 * h, yt, k2, ctx);
    for (j = 0; j < n; ++j) {
        k2[j] *= h;
        yt[j] = y[j] + (rs2 - 0.5) * k1[j] + (1.0 - rs2) * k2[j];
    }
    f(t + 0.5 * h, yt, k3, ctx);
    for (j = 0; j < n; ++j) {
        k3[j] *= h;
        yt[j] = y[j] - rs2 * k2[j] + (1.0 + rs2) * k3[j];
    }
    f(t + h, yt, k4, ctx);
    for (j = 0; j < n; ++j) {
        k4[j] *= h;
        y[j] += (k1[j] + (2.0 - s2) * k2[j] + (2.0 + s2) * k3[j] + k4[j]) / 6.0;
    }
}
