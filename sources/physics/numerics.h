/* Numerical building blocks: Gauss-Legendre quadrature, a bracketing root finder, and the
 * Runge-Kutta-Gill integrator of MODEL.md section 8. Plain C, no allocation, no globals. */
#ifndef NUMERICS_H
#define NUMERICS_H

/* Gauss-Legendre rule with n nodes on [-1, 1] (n = 1..GL_MAX_NODES), nodes and weights from
 * tables computed once at compile time (static const data; no runtime initialisation). */
#define GL_MAX_NODES 64
typedef struct GaussRule {
    int n;
    const double *x;   /* nodes on [-1, 1] */
    const double *w;   /* weights */
} GaussRule;

/* Returns the rule with n nodes, or the nearest supported n if that n is not tabulated. */
GaussRule gauss_legendre(int n);

/* Bracketing root finder (Brent's method) for f(x) = 0 on [a, b] with f(a) f(b) <= 0.
 * Returns 0 on success (root in *x), 1 if the bracket does not straddle a sign change
 * (then *x is the end with the smaller |f|), 2 if maxit was reached (best estimate in *x).
 * Tolerance: |x - root| <= xtol (absolute). Works on discontinuous monotone f as well:
 * it converges to the jump. */
typedef double (*RootFn)(double x, void *ctx);
int root_brent(RootFn f, void *ctx, double a, double b, double fa, double fb,
               double xtol, int maxit, double *x);

/* Runge-Kutta-Gill step for y' = f(t, y), n <= RKG_MAX_DIM equations (MODEL.md section 8). */
#define RKG_MAX_DIM 16
typedef void (*OdeFn)(double t, const double *y, double *dydt, void *ctx);
void rk_gill_step(OdeFn f, void *ctx, double t, double h, int n, double *y);

#endif
