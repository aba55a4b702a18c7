/* Numerical building blocks (see numerics.h): the exp kernel's table, Brent's bracketing root
 * finder, and the Runge-Kutta-Gill step (the Gauss-Legendre rules are numerics.h's, from the
 * generated tables). */
#include "numerics.h"

#include <float.h>
#include <math.h>

/* 2^(j/64) for exp_nonpositive (numerics.h), correctly rounded: computed with Python's decimal
 * module at 60 digits, float(Decimal(2) ** (Decimal(j) / 64)). */
const double exp2_frac_table[64] = {
    1, 1.0108892860517005, 1.0218971486541166,
    1.0330248790212284, 1.0442737824274138, 1.0556451783605572,
    1.0671404006768237, 1.0787607977571199, 1.0905077326652577,
    1.1023825833078409, 1.1143867425958924, 1.1265216186082418,
    1.1387886347566916, 1.1511892299529827, 1.1637248587775775,
    1.1763969916502812, 1.189207115002721, 1.2021567314527031,
    1.215247359980469, 1.22848053610687, 1.241857812073484,
    1.2553807570246911, 1.2690509571917332, 1.2828700160787783,
    1.2968395546510096, 1.3109612115247644, 1.3252366431597413,
    1.3396675240533029, 1.3542555469368927, 1.3690024229745905,
    1.383909881963832, 1.3989796725383112, 1.4142135623730951,
    1.42961333839197, 1.4451808069770467, 1.460917794180647,
    1.4768261459394993, 1.4929077282912648, 1.5091644275934228,
    1.5255981507445384, 1.5422108254079407, 1.5590044002378369,
    1.5759808451078865, 1.593142151342267, 1.6104903319492543,
    1.6280274218573478, 1.6457554781539649, 1.6636765803267364,
    1.681792830507429, 1.7001063537185235, 1.7186192981224779,
    1.7373338352737062, 1.7562521603732995, 1.7753764925265212,
    1.7947090750031072, 1.8142521755003989, 1.8340080864093424,
    1.8539791250833855, 1.8741676341103, 1.8945759815869656,
    1.9152065613971474, 1.9360617934922943, 1.9571441241754002,
    1.9784560263879509,
};

/* Brent (1973), "Algorithms for minimization without derivatives", ch. 4: inverse quadratic
 * interpolation / secant steps, with bisection whenever they do not shrink the bracket fast
 * enough. The bracket [b, c] always straddles the sign change, so on a discontinuous
 * monotone f it closes on the jump. Signs are compared, never multiplied (no overflow). */
int root_brent(const RootBracket *br, double xtol, int maxit, double *x)
{
    return root_brent_ftol(br, xtol, 0.0, maxit, x);
}

/* The bracket as given: -1 when it straddles a sign change (the iteration starts), else the
 * return code of root_brent with *x set: 0 at an end where f = 0, 1 for no sign change or a
 * NaN / non-finite end (then the end with the smaller |f|). */
static int brent_bracket(double a, double b, double fa, double fb, double *x)
{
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
    return -1;
}

/* The iteration of Brent's method: the best estimate b, the previous one a, the other end of
 * the bracket c, f at each, the step d and the one before, e. */
typedef struct BrentState {
    double a, b, c, fa, fb, fc, d, e;
} BrentState;

/* One step of Brent's method from the best estimate b (m = (c - b) / 2): inverse quadratic
 * interpolation (a != c) or the secant, accepted only if it falls well inside the bracket and
 * the step is shrinking (comparisons with NaN are false: bisection); else bisection. Updates
 * the step d and the one before, e. */
static void brent_step(BrentState *st, double m, double tol1)
{
    double a = st->a, b = st->b, c = st->c, fa = st->fa, fb = st->fb, fc = st->fc;
    double *d = &st->d, *e = &st->e;
    if (fabs(*e) >= tol1 && fabs(fa) > fabs(fb)) {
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
        if (2.0 * p < 3.0 * m * q - fabs(tol1 * q) && 2.0 * p < fabs(*e * q)) {
            *e = *d;
            *d = p / q;
            return;
        }
    }
    *d = m;
    *e = m;
}

int root_brent_ftol(const RootBracket *br, double xtol, double ftol, int maxit, double *x)
{
    BrentState s;
    int it, code = brent_bracket(br->a, br->b, br->fa, br->fb, x);

    if (code >= 0) return code;
    if (!(xtol > 0.0)) xtol = 0.0;

    s.a = br->a; s.b = br->b; s.fa = br->fa; s.fb = br->fb;
    s.c = s.a; s.fc = s.fa;
    s.d = s.b - s.a; s.e = s.d;
    for (it = 0; it < maxit; ++it) {
        double tol1, m;
        if ((s.fb > 0.0) == (s.fc > 0.0)) {    /* keep the sign change inside [b, c] */
            s.c = s.a; s.fc = s.fa;
            s.d = s.b - s.a; s.e = s.d;
        }
        if (fabs(s.fc) < fabs(s.fb)) {         /* b is the best estimate */
            s.a = s.b; s.b = s.c; s.c = s.a;
            s.fa = s.fb; s.fb = s.fc; s.fc = s.fa;
        }
        tol1 = 2.0 * DBL_EPSILON * fabs(s.b) + 0.5 * xtol;
        m = 0.5 * (s.c - s.b);
        if (fabs(m) <= tol1 || s.fb == 0.0) {
            *x = s.b;
            return 0;
        }
        brent_step(&s, m, tol1);
        s.a = s.b; s.fa = s.fb;
        if (fabs(s.d) > tol1) s.b += s.d;
        else s.b += (m > 0.0) ? tol1 : -tol1;
        s.fb = br->f(s.b, br->ctx);
        if (isnan(s.fb)) {                     /* f failed: give back the last good point */
            *x = s.a;
            return 2;
        }
        if (fabs(s.fb) <= ftol) {              /* small enough residual: done */
            *x = s.b;
            return 0;
        }
    }
    *x = s.b;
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
