/* One rigid wheel on soil: docs/model.md section 6, the paper's eqs. (4)-(23).
 *
 * Layout: one small function per quantity of the paper (sigma, j_t, j_1, j_2, j_l, theta0, ...),
 * then the quadrature that assembles W, H, R, S, T, then the public entry points.
 *
 * How the integrals are done. sigma = a P(theta) with P = (theta - theta1)(theta - theta2)
 * (eq. 5), and every shear stress is tau = (c + sigma tan phi) e(j) with the mobilisation
 * e(j) = sign(j) (1 - exp(-|j|/K)) (eq. 4). So every force is affine in the unknown `a`:
 * a pass over the quadrature nodes accumulates the a-free and the per-unit-a parts of the
 * integrals, `a` follows from W = a A + B (eqs. 15-16) without iteration, and the forces are
 * assembled from the sums. Two passes: the tangential one (W, H, R, T; wheel_tangential: per
 * node one exp, and one sin/cos pair per mirror pair of nodes) and, for alpha != 0, the lateral
 * one (S; wheel_forces_finish: one exp per node pair), so a slip solve pays only the first for
 * each trial and the second once. The exp and sin/cos are the inlined kernels of numerics.h:
 * the node loops make no calls.
 *
 * The integrands have kinks at theta = 0 (H and R split the normal stress there), at
 * theta = theta0 (j1 / j2 switch), at Wong & Reece's theta_m and, under the continuous slip
 * law at i < 0, where j_t changes sign, so the contact is split there into up to six segments
 * (contact_segments), each with a fixed Gauss-Legendre rule.
 *
 * The paper's j1 and j2 are spelt j_1 and j_2 here: POSIX <math.h> declares Bessel functions
 * j1() and y1(), which would clash when the FMU is built in gnu99 / POSIX mode.
 */
#include "wheel_soil.h"
#include "numerics.h"
#include "tire.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>

/* Default Gauss-Legendre nodes per segment: chosen from fmu_test/c/test_wheel_soil.c
 * (agreement with 64 nodes to 1e-4) and fmu_test/c/bench_wheel_soil.c (cost). */
#define WS_DEFAULT_NODES 8

#define WS_PI 3.14159265358979323846

/* Largest entry angle the sinkage solve allows: theta1 = 88 deg, Z = r (1 - cos 88 deg)
 * = 0.965 r. A heavier load than the soil can carry there sets PHYS_SINKAGE_LIMIT. */
static const double theta1_max = 88.0 * WS_PI / 180.0;
/* Where the bracketing of the sinkage root starts (about 0.9 deg). */
static const double theta1_start = 1.0 / 64.0;
/* Smallest entry angle the sinkage solve resolves (a load of ~1e-19 N on the default soil). */
static const double theta1_min = 1e-12;

/* ------------------------------------------------------------------------------------ */
/* Input checks                                                                         */
/* ------------------------------------------------------------------------------------ */

static int finite_positive(double x) { return isfinite(x) && x > 0.0; }

static int geom_ok(const WheelGeom *g)
{
    return g && finite_positive(g->r) && finite_positive(g->b);
}


/* ------------------------------------------------------------------------------------ */
/* The wheel.* options                                                                  */
/* ------------------------------------------------------------------------------------ */

void wheel_options_default(WheelOptions *o)
{
    if (!o) return;
    o->slip_law = SLIP_LAW_CONTINUOUS;
    o->stress_model = STRESS_PAPER;
    o->c1 = 0.43;                                    /* Wong & Reece 1967 */
    o->c2 = 0.32;
    o->slip_sinkage = SLIP_SINKAGE_NONE;
    o->combined_slip = COMBINED_SLIP_PAPER;
    o->braked_stress = BRAKED_PART_I;
}

/* wheel_options_check, static so that the per-call guard (wheel_soil_ok) inlines it */
static inline const char *options_check(const WheelOptions *o)
{
    static const ParamRule rules[] = {
        { offsetof(WheelOptions, slip_law), RULE_INT, SLIP_LAW_CONTINUOUS, SLIP_LAW_PAPER, 0,
          "wheel.slipLaw must be continuous (1) or paper (2)" },
        { offsetof(WheelOptions, stress_model), RULE_INT, STRESS_PAPER, STRESS_WONG_REECE, 0,
          "wheel.stressModel must be paper (1) or wongReece (2)" },
        { offsetof(WheelOptions, slip_sinkage), RULE_INT, SLIP_SINKAGE_NONE,
          SLIP_SINKAGE_LYASKO, 0, "wheel.slipSinkage must be none (1) or lyasko (2)" },
        { offsetof(WheelOptions, combined_slip), RULE_INT, COMBINED_SLIP_PAPER,
          COMBINED_SLIP_RESULTANT, 0, "wheel.combinedSlip must be paper (1) or resultant (2)" },
        { offsetof(WheelOptions, braked_stress), RULE_INT, BRAKED_PART_I, BRAKED_PART_II, 0,
          "wheel.brakedStress must be partI (1) or partII (2)" },
    };
    const char *why;
    if (!o) return "no wheel options";
    why = param_rules_check(o, rules, sizeof rules / sizeof rules[0]);
    if (why) return why;
    if (!(o->c1 >= 0.0 && o->c2 >= 0.0 && o->c1 + o->c2 < 1.0))   /* false for NaN, Inf */
        return "wheel.maxStressC1 and wheel.maxStressC2 [1] must be >= 0 with "
               "wheel.maxStressC1 + wheel.maxStressC2 < 1 (theta_m below theta1 up to slip 1)";
    return NULL;
}

const char *wheel_options_check(const WheelOptions *o)
{
    return options_check(o);
}

char *wheel_options_describe(const WheelOptions *o, char *buf, size_t size)
{
    if (!buf || size == 0) return buf;
    buf[0] = '\0';
    if (o)
        snprintf(buf, size, "wheel.slipLaw = %d, wheel.stressModel = %d, wheel.maxStressC1 = "
                 "%.15g, wheel.maxStressC2 = %.15g, wheel.slipSinkage = %d, wheel.combinedSlip = %d, "
                 "wheel.brakedStress = %d", o->slip_law, o->stress_model, o->c1, o->c2,
                 o->slip_sinkage, o->combined_slip, o->braked_stress);
    return buf;
}

/* The per-call guard of the geometry, the soil and the options: the O(1) part of the one
 * soil-validity rule (soil.h, soil_check_params) and wheel_options_check; the sampled part is
 * the FMUs' validation, once per parameter set. */
static int wheel_soil_ok(const WheelSoil *w)
{
    if (w && w->trusted) return 1;   /* validated by the caller (WheelSoil.trusted) */
    return w && geom_ok(w->geom) && soil_check_params(w->soil, w->geom->b) == NULL
        && options_check(w->options) == NULL;
}

/* ------------------------------------------------------------------------------------ */
/* Sinkage and angles, eqs. (22)-(23) and section 6.2                                   */
/* ------------------------------------------------------------------------------------ */

/* section 6.2: Z = r (1 - cos theta1), written without cancellation for small theta1 */
static double sinkage_of_theta1(double r, double th1)
{
    double sh = sin(0.5 * th1);
    return 2.0 * r * sh * sh;
}

/* Z = 2 r sin^2(theta1/2) and sin theta1 = 2 sin(theta1/2) cos(theta1/2) from one sin/cos of
 * theta1/2 (<= 0.77 for theta1 <= theta1_max: the inline kernel) */
static void contact_trig(double r, double th1, double *Z, double *sin_th1)
{
    double sh, ch, h = 0.5 * th1;
    if (fabs(h) <= 0.8) sincos_short(h, &sh, &ch);
    else sincos_libm(h, &sh, &ch);
    *Z = 2.0 * r * sh * sh;
    *sin_th1 = 2.0 * sh * ch;
}

/* eq. (22): theta2 = theta1 (1 - 2 a_w), from a_w = (theta1 - theta2) / (2 theta1) */
static double theta2_of_theta1(double th1, double aw)
{
    return th1 * (1.0 - 2.0 * aw);
}

typedef struct SinkageCtx {
    const SoilParams *s;
    double r, b, W;
} SinkageCtx;

/* eq. (23): f(Z) = W / (2 a_w b r acos((r - Z)/r)), as a load balance in theta1 = acos(1 - Z/r):
 * p(Z(theta1)) 2 a_w b r theta1 - W, rising with theta1 */
static double sinkage_residual(double th1, void *vctx)
{
    const SinkageCtx *x = (const SinkageCtx *)vctx;
    double Z = sinkage_of_theta1(x->r, th1);
    return soil_pressure(x->s, x->b, Z) * 2.0 * x->s->aw * x->b * x->r * th1 - x->W;
}

/* Where the bracketing of eq. (23) starts. A power law p = k Z^n (SinkageLaw.power_law, e.g.
 * Bekker's k = kc/b + kphi): the small-angle root, Z ~ r theta1^2 / 2 in
 * W = k Z^n 2 a_w b r theta1, a lower bound of the true theta1 (the exact Z is smaller), so
 * the bracket is usually [guess, 2 guess]. Otherwise a fixed small angle. */
static double sinkage_start(const WheelSoil *w, double W)
{
    const WheelGeom *g = w->geom;
    const SoilParams *s = w->soil;
    const SinkageLaw *law = sinkage_law(s->sinkage_model);
    double k, n, t;
    if (!law->power_law) return theta1_start;
    law->power_law(s, g->b, &k, &n);
    if (!(k > 0.0) || !(n >= 0.0)) return theta1_start;
    t = pow(W / (2.0 * s->aw * g->b * g->r * k * pow(0.5 * g->r, n)), 1.0 / (2.0 * n + 1.0));
    if (!(t > theta1_min)) return theta1_min;
    if (!(t < 0.5 * theta1_max)) return theta1_start;
    return t;
}

/* eq. (23) for a power law p = k Z^n (Bekker's, k = kc/b + kphi) by Newton's method, in the
 * log form
 *     F(theta1) = n ln Z + ln(X theta1) = 0,  Z = 2 r sin^2(theta1/2),  X = k 2 a_w b r / W
 * (from k Z^n 2 a_w b r theta1 = W), dF/dtheta1 = n cot(theta1/2) + 1/theta1. F rises
 * and is concave on (0, pi), so after the first step every iterate lies left of the root and
 * climbs to it monotonically: from a warm start (the entry angle of the wheel's last contact)
 * two steps reach the last bits. Stops when the step is below 1e-9 theta1 (the error left is
 * then ~ step^2 / theta1, ~1e-18 theta1). Returns 0 (so the caller brackets) when n <= 0,
 * k <= 0, or an iterate leaves (theta1_min, theta1_max) (the sinkage limit). */
static int sinkage_newton(const WheelSoil *w, double W, double th, double *root)
{
    const WheelGeom *g = w->geom;
    const SoilParams *s = w->soil;
    double k, n, X;
    int it;
    sinkage_law(s->sinkage_model)->power_law(s, g->b, &k, &n);
    if (!(k > 0.0) || !(n > 0.0) || !(th > theta1_min) || !(th < theta1_max)) return 0;
    X = k * 2.0 * s->aw * g->b * g->r / W;
    for (it = 0; it < 50; ++it) {
        double h = 0.5 * th, sh, ch, Z, Xt, F, dF, step, next;
        sincos_short(h, &sh, &ch);   /* h < theta1_max / 2 = 0.77 */
        Z = 2.0 * g->r * sh * sh;
        Xt = X * th;
        /* the logs' arguments positive normal numbers (log_positive), else the caller
         * brackets */
        if (!(Z >= DBL_MIN && Z <= DBL_MAX && Xt >= DBL_MIN && Xt <= DBL_MAX)) return 0;
        F = n * log_positive(Z) + log_positive(Xt);
        dF = n * ch / sh + 1.0 / th;
        step = F / dF;
        next = th - step;
        if (!isfinite(next)) return 0;
        if (!(next > theta1_min)) next = 0.5 * th;   /* far right of the root: come back */
        if (!(next < theta1_max)) return 0;
        th = next;
        if (fabs(step) <= 1e-9 * th) {
            *root = th;
            return 1;
        }
    }
    return 0;
}

static void contact_zero(double W, int status, WheelContact *c)
{
    int nodes = c->nodes;
    static const WheelContact zero;   /* every field 0 */
    *c = zero;
    c->W = isfinite(W) ? W : 0.0;
    c->nodes = nodes;
    c->status = status;
}

/* The contact from its entry angle (section 6.2), with what every force pass needs of it. */
static void contact_set(const WheelSoil *w, double W, double th1, int status, WheelContact *c)
{
    const WheelGeom *g = w->geom;
    const SoilParams *s = w->soil;
    c->W = W;
    c->theta1 = th1;
    c->theta2 = theta2_of_theta1(th1, s->aw);
    contact_trig(g->r, th1, &c->Z, &c->sin_theta1);
    c->tan_phi = tan_any(s->phi);
    c->status = status;
    c->wr_slope = 0.0;
    c->wr_deferred = 0;
}

/* Bracket the root of eq. (23) from the start angle lo. For a rising p(Z) there is one root; a
 * fitted polynomial may turn down beyond its data, so take the first crossing going up in
 * theta1: scan up (doubling) for the first residual >= 0, or, if the residual is already >= 0
 * there, halve down for a residual < 0. Returns 0 when a residual is NaN. */
static int sinkage_bracket(SinkageCtx *ctx, double lo, double *blo, double *bhi, double *flo_,
                           double *fhi_)
{
    double hi, flo = sinkage_residual(lo, ctx), fhi;
    if (isnan(flo)) return 0;
    if (flo >= 0.0) {
        hi = lo; fhi = flo;
        while (flo >= 0.0 && lo > theta1_min) {
            hi = lo; fhi = flo;
            lo *= 0.5;
            flo = sinkage_residual(lo, ctx);
        }
    } else {
        hi = lo; fhi = flo;
        while (fhi < 0.0 && hi < theta1_max) {
            lo = hi; flo = fhi;
            hi = 2.0 * hi < theta1_max ? 2.0 * hi : theta1_max;
            fhi = sinkage_residual(hi, ctx);
        }
    }
    *blo = lo; *bhi = hi; *flo_ = flo; *fhi_ = fhi;
    return !(isnan(flo) || isnan(fhi));
}

/* eq. (23) for any p(Z) law, by bracketing and Brent: the entry angle, or theta1_max with
 * PHYS_SINKAGE_LIMIT when the soil cannot carry W before Z reaches r. */
static int contact_bracketed(const WheelSoil *w, double W, WheelContact *c)
{
    const WheelGeom *g = w->geom;
    SinkageCtx ctx;
    double lo, hi, flo, fhi, th1;
    int status = PHYS_OK;

    ctx.s = w->soil; ctx.r = g->r; ctx.b = g->b; ctx.W = W;
    if (!sinkage_bracket(&ctx, sinkage_start(w, W), &lo, &hi, &flo, &fhi)) {
        contact_zero(0.0, PHYS_INVALID, c);
        return c->status;
    }
    if (fhi < 0.0) {
        /* the soil cannot carry W before Z reaches r: hold theta1 at its limit */
        th1 = theta1_max;
        status |= PHYS_SINKAGE_LIMIT;
    } else if (flo >= 0.0) {
        th1 = lo;   /* a load below what theta1_min resolves */
    } else {
        RootBracket br = {sinkage_residual, &ctx, lo, hi, flo, fhi};
        root_brent(&br, 1e-15 * lo, 200, &th1);
    }
    contact_set(w, W, th1, status, c);
    if (!(isfinite(c->Z) && isfinite(c->theta1) && c->theta1 > 0.0)) {
        contact_zero(0.0, PHYS_INVALID, c);   /* absurd geometry (overflow): finite zeros */
    }
    return c->status;
}

/* The static contact of eqs. (22)-(23) (the paper's stress model): the guard, a lifted wheel,
 * a power law (Bekker's) by Newton (from the warm start theta1_guess), any other law by
 * bracketing. */
static int contact_static(const WheelSoil *w, double W, int nodes, double theta1_guess,
                          WheelContact *c)
{
    double th1;

    if (!c) return PHYS_INVALID;
    c->nodes = nodes > 0 ? nodes : 0;
    if (!wheel_soil_ok(w) || !isfinite(W)) {
        contact_zero(0.0, PHYS_INVALID, c);
        return c->status;
    }
    if (W <= 0.0) {
        contact_zero(W, PHYS_WHEEL_LIFTED, c);
        return c->status;
    }
    if (sinkage_law(w->soil->sinkage_model)->power_law
        && sinkage_newton(w, W, theta1_guess > 0.0 ? theta1_guess : sinkage_start(w, W), &th1)) {
        contact_set(w, W, th1, PHYS_OK, c);
        return c->status;
    }
    return contact_bracketed(w, W, c);
}

static double wong_reece_theta1_zero(const WheelSoil *w, const WheelContact *c, int nodes,
                                     double th, double *slope, int *status);

static int contact_of_load(const WheelSoil *w, double W, const WheelNumerics *num,
                           WheelContact *c, int defer)
{
    int nodes = num ? num->nodes : 0;
    int status, flat = 0;
    WheelGeom tire_g;
    WheelSoil tire_w;
    /* pneumatic tyre hook (tire.c): a flattened tyre's contact on its substitute circle
     * instead of the static contact, which the rest of this function and the force passes
     * then integrate */
    if (c && w && tire_is_pneumatic(w->geom) && isfinite(W) && W > 0.0 && wheel_soil_ok(w)) {
        c->nodes = nodes > 0 ? nodes : 0;
        flat = tire_flat_contact(w, W, num ? num->theta1_guess : NAN, c);
        if (flat < 0) { contact_zero(0.0, PHYS_INVALID, c); return c->status; }
    }
    if (flat) {
        status = c->status;
        w = tire_substitute(w, c, &tire_g, &tire_w);
    } else {
        status = contact_static(w, W, nodes, num ? num->theta1_guess : NAN, c);
        if (c) c->r_e = 0.0;
    }
    if (status & (PHYS_WHEEL_LIFTED | PHYS_INVALID)
        || w->options->stress_model != STRESS_WONG_REECE)
        return status;
    if (defer && !flat && w->options->slip_sinkage == SLIP_SINKAGE_NONE) {
        /* wheel_contact_deferred: the equilibrium is left to the force passes' slips; the
         * static contact's sinkage limit is not Wong & Reece's */
        c->status = status & ~PHYS_SINKAGE_LIMIT;
        c->wr_deferred = 1;
        return c->status;
    }
    /* Wong & Reece 1967: the sinkage from vertical equilibrium at zero slip, from the static
     * entry angle of eq. (23) (a lower bound: the average pressure there is the law's at Z),
     * or from the warm start num->theta1_guess (a previous equilibrium of the same wheel) */
    status &= ~PHYS_SINKAGE_LIMIT;
    {
        double guess = num && num->theta1_guess > 0.0 && num->theta1_guess < theta1_max
                           ? num->theta1_guess : c->theta1;
        double slope = 0.0;
        double th1 = wong_reece_theta1_zero(w, c, nodes, guess, &slope, &status);
        if (status & PHYS_INVALID) {
            contact_zero(0.0, status, c);
            return status;
        }
        contact_set(w, W, th1, status, c);
        c->wr_slope = slope;
    }
    return c->status;
}

int wheel_contact(const WheelSoil *w, double W, const WheelNumerics *num, WheelContact *c)
{
    return contact_of_load(w, W, num, c, 0);
}

int wheel_contact_deferred(const WheelSoil *w, double W, const WheelNumerics *num,
                           WheelContact *c)
{
    return contact_of_load(w, W, num, c, 1);
}

/* ------------------------------------------------------------------------------------ */
/* Stresses and shear displacements, eqs. (4)-(14)                                      */
/* ------------------------------------------------------------------------------------ */

/* eq. (5): radial stress sigma = a (theta - theta1)(theta - theta2) */
static double sigma(double a, double th, double th1, double th2)
{
    return a * (th - th1) * (th - th2);
}

/* eq. (4): shear stress tau = (c + sigma tan phi) e, with e the signed mobilisation below,
 * in its two parts: per unit cohesion (tau_c = e) and the friction part sigma tan phi e (the
 * node loops sum them apart; written out, the compiler cannot drop the 1 + 0 tan phi and
 * 0 + sigma tan phi of the general form, whose values are the same) */
static inline double tau_c(double e)
{
    return e;
}

static inline double tau_a(double sig, double tanphi, double e)
{
    return sig * tanphi * e;
}

/* eq. (4), (13): signed mobilisation e(j) = sign(j) (1 - exp(-|j|/K)) of tau_p, tau1, tau2
 * (inv_K = 1/K; the exponential by the inlined kernel of numerics.h) */
static double mobilisation(double j, double inv_K)
{
    double m = 1.0 - exp_nonpositive(-fabs(j) * inv_K);
    return j < 0.0 ? -m : m;
}

/* eq. (14): lateral mobilisation, tau_l = -sign(j_l) (c + sigma tan phi)(1 - exp(-|j_l|/K)) */
static double mobilisation_lateral(double jl, double inv_K)
{
    return -mobilisation(jl, inv_K);
}

/* eq. (7): transition angle, tan(45 deg - phi/2) = (cos theta0 - 1/(1 - i)) / sin theta0.
 * With psi = 45 deg - phi/2 = atan T: cos(theta0 + psi) = cos(psi) / (1 - i), i.e. the
 * closed form theta0 = acos(s / sqrt(1 + T^2)) - atan T; kept in [0, theta1]. */
static double theta0(double i, double phi, double th1)
{
    double psi = 0.25 * WS_PI - 0.5 * phi;
    double arg = cos(psi) / (1.0 - i);
    double t0;
    if (arg > 1.0) arg = 1.0;
    t0 = acos(arg) - psi;
    if (!(t0 > 0.0)) t0 = 0.0;
    if (t0 > th1) t0 = th1;
    return t0;
}

/* eq. (9): K' = [(1 - i)(sin theta1 - sin theta0)/(theta1 - theta0) - 1] / (1 - i), so that
 * j1(theta0) = 0. The chord slope is written as cos(mid) sin(h)/h (no 0/0 as theta0 -> theta1). */
static double k_prime(double q, double th0, double th1)
{
    double h = 0.5 * (th1 - th0);
    double slope = cos(0.5 * (th1 + th0)) * (h > 1e-8 ? sin(h) / h : 1.0 - h * h / 6.0);
    return (q * slope - 1.0) / q;
}

/* The shear displacements j_t, j_1, j_2 (eqs. (6), (8), (10)) are with the kinematics of
 * the contact (Kinematics, below), whose r, q = 1 - i, theta1, theta0, K' they read. */

/* eq. (6) at i < 0, the continuous slip law: where j_t changes sign on [theta2, theta1].
 * j_t / r = (theta1 - theta) - q (sin theta1 - sin theta) with q = 1 - i > 1 vanishes at theta1;
 * d(j_t / r)/d theta = q cos theta - 1 vanishes at +-theta*, theta* = acos(1/q), so j_t is
 * monotone on [theta2, -theta*], [-theta*, theta*], [theta*, theta1] (within the contact):
 * positive on the front piece, rising through at most one zero z_front on the middle piece
 * (j_t < 0 behind it), falling through at most one zero z_rear on the rear piece (j_t > 0
 * behind it again). Each zero by Newton's method safeguarded by bisection on its monotone
 * bracket. Returns the number of zeros (0..2) in z[] (z[0] the front one), and *front: the
 * front zero, theta1 if j_t < 0 right behind theta1, NaN if j_t > 0 there and no zero. */
static double jt_over_r(double q, double th, double th1, double sth1)
{
    return (th1 - th) - q * (sth1 - sin(th));
}

static double jt_zero(double q, double lo, double hi, double th1, double sth1)
{
    /* j_t / r changes sign on [lo, hi] and is monotone there */
    double flo = jt_over_r(q, lo, th1, sth1), x = 0.5 * (lo + hi);
    int it;
    for (it = 0; it < 60; ++it) {
        double f = jt_over_r(q, x, th1, sth1), df = q * cos(x) - 1.0, nx;
        if ((f < 0.0) == (flo < 0.0)) lo = x; else hi = x;
        if (f == 0.0 || hi - lo <= 1e-15 * (fabs(lo) + fabs(hi)) + 1e-300) return x;
        nx = df != 0.0 ? x - f / df : 0.5 * (lo + hi);
        if (!(nx > lo && nx < hi)) nx = 0.5 * (lo + hi);
        if (fabs(nx - x) <= 1e-14 * fabs(x) + 1e-300) return nx;
        x = nx;
    }
    return x;
}

static int jt_sign_changes(double q, double th1, double th2, double sth1, double z[2],
                           double *front)
{
    double ts = acos(1.0 / q), lo, hi;
    int nz = 0;
    *front = th1 <= ts ? th1 : NAN;
    /* middle piece: j_t rising */
    lo = -ts > th2 ? -ts : th2;
    hi = ts < th1 ? ts : th1;
    if (hi < th1 && lo < hi && jt_over_r(q, lo, th1, sth1) < 0.0) {
        z[nz++] = jt_zero(q, lo, hi, th1, sth1);
        *front = z[0];
    }
    /* rear piece: j_t falling */
    if (-ts > th2) {
        double fr = jt_over_r(q, -ts, th1, sth1);
        if (fr < 0.0 && jt_over_r(q, th2, th1, sth1) > 0.0)
            z[nz++] = jt_zero(q, th2, -ts, th1, sth1);
    }
    return nz;
}

/* eq. (12): lateral shear displacement j_l = r (1 - i) tan(alpha) (theta1 - theta) */
static double j_l(double r, double q, double tan_alpha, double th, double th1)
{
    return r * q * tan_alpha * (th1 - th);
}
/* ------------------------------------------------------------------------------------ */
/* Forces, eqs. (15)-(21)                                                               */
/* ------------------------------------------------------------------------------------ */

enum { REGION_FRONT = 0, REGION_REAR = 1 };  /* tau_p / tau1, or tau2 */

/* Integrals over the contact, each split into its part per unit cohesion (suffix _c) and its
 * part per unit `a` (suffix _a): sigma = a P and tau = c tau_c + a tau_a, with
 * tau_c = e and tau_a = P tan(phi) e (eq. (4) with c = 1, sigma = 0 and c = 0, sigma = P). */
typedef struct Sums {
    double Pcos;              /* int P cos                     (W, eqs. 15-16) */
    double tsin_c, tsin_a;    /* int tau sin                   (W) */
    double tcos_c[2];         /* int tau cos per region        (H front, R rear) */
    double tcos_a[2];
    double Psin_neg;          /* int_{theta2}^{0} P sin        (H, eqs. 17-18) */
    double Psin_pos;          /* int_{0}^{theta1} P sin        (R, eqs. 19-20) */
    double t_c, t_a;          /* int tau                       (torque) */
} Sums;

typedef struct Segment {
    double lo, hi;
    int region;           /* REGION_FRONT or REGION_REAR */
    int negative;         /* segment lies in theta <= 0 */
    int graded;           /* Wong & Reece: nodes crowded toward the end where sigma ~ depth^n
                             has an infinite slope, +1 the upper end (theta1), -1 the lower
                             (theta2); 0: the plain rule */
} Segment;

/* Node n of a graded segment: theta = hi - L u^2 (graded > 0) or lo + L u^2 (graded < 0) with
 * u = (x_n + 1)/2, L = hi - lo, weight w_n L u: the integrand ~ (theta1 - theta)^n becomes
 * ~ u^(2n+1), smooth for n = 1/2 and far milder for other n, so the Gauss rule keeps its order. */
static void graded_node(const Segment *seg, const GaussRule *rule, int n, double *th, double *w)
{
    double u = 0.5 * (rule->x[n] + 1.0), L = seg->hi - seg->lo;
    *th = seg->graded > 0 ? seg->hi - L * u * u : seg->lo + L * u * u;
    *w = rule->w[n] * L * u;
}

typedef struct Kinematics {
    double r, inv_K, q, tanphi;
    double th0, th1, th2, sth0, sth1, kp;
    int negative_slip;    /* the paper's construction for i < 0, eqs. (7)-(10) */
    int wong_reece;       /* normal stress of Wong & Reece 1967 instead of eq. (5) */
    int part2;            /* Wong & Reece 1967 Part II at i < 0 (wheel.brakedStress) */
    double thm;           /* Wong & Reece: angle of the maximum normal stress */
    double b;
    const SoilParams *s;
    const SinkageLaw *law;   /* the law of s->sinkage_model (Wong & Reece's stresses; else
                                NULL) */
    double kpow, npow;       /* its power form p = kpow Z^npow (SinkageLaw.power_law), when it
                                has one with 0 < npow <= 50 (else kpow = 0) */
    int nseg;
    Segment seg[6];       /* the contact split at theta = 0, theta0, theta_m, j_t = 0 */
    GaussRule rule;
} Kinematics;

/* Wong & Reece 1967 normal stress, (WR2) and (WR3) of docs/wheel_soil_laws.md (docs/model.md
 * section 6b): in front of theta_m the
 * pressure-sinkage law at the local depth, sigma1 = p(r (cos theta - cos theta1)); behind it
 * the mirror image sigma2 = p(r (cos theta* - cos theta1)) with
 * theta* = theta1 - (theta - theta2)(theta1 - theta_m)/(theta_m - theta2). The depth is written
 * as 2 r sin((theta1 + t)/2) sin((theta1 - t)/2), without cancellation near theta1. */
static inline double sin_any(double y)
{
    double s, c;
    if (!(fabs(y) <= 0.8)) return sin(y);
    sincos_short(y, &s, &c);
    return s;
}

static double sigma_wong_reece(const Kinematics *k, double th)
{
    double t = th, d;
    if (th < k->thm && k->thm > k->th2)
        t = k->th1 - (th - k->th2) * (k->th1 - k->thm) / (k->thm - k->th2);
    d = 2.0 * k->r * sin_any(0.5 * (k->th1 + t)) * sin_any(0.5 * (k->th1 - t));
    if (k->kpow > 0.0) {   /* the law's power form, its pressure at d without a libm pow */
        if (!(d > 0.0)) return 0.0;
        return k->kpow * (d <= 1.0 && d >= 1e-300 ? pow_unit(d, k->npow) : pow(d, k->npow));
    }
    return k->law->pressure(k->s, k->b, d);
}

#ifdef T4WS_PAIRS
/* sigma_wong_reece on both lanes, each lane the scalar function's bits: the same operations,
 * and the scalar function itself on both lanes where a lane leaves the inline kernels' ranges
 * (a half angle beyond 0.8, a depth outside [1e-300, 1], a law without a power form) */
static inline T4Pair sigma_wong_reece_pair(const Kinematics *k, T4Pair th)
{
    T4Pair t = th, a1, a2, s1, s2, unused, d;
    if (k->thm > k->th2) {
        T4Pair ts = k->th1 - (th - k->th2) * (k->th1 - k->thm) / (k->thm - k->th2);
        T4PairBits rear = (T4PairBits)(th < k->thm);
        t = (T4Pair)(((T4PairBits)ts & rear) | ((T4PairBits)th & ~rear));
    }
    a1 = 0.5 * (k->th1 + t);
    a2 = 0.5 * (k->th1 - t);
    if (k->kpow > 0.0 && fabs(a1[0]) <= 0.8 && fabs(a1[1]) <= 0.8 && fabs(a2[0]) <= 0.8
        && fabs(a2[1]) <= 0.8) {
        sincos_short_pair(a1, &s1, &unused);
        sincos_short_pair(a2, &s2, &unused);
        d = 2.0 * k->r * s1 * s2;
        if (d[0] > 0.0 && d[1] > 0.0 && d[0] <= 1.0 && d[1] <= 1.0 && d[0] >= 1e-300
            && d[1] >= 1e-300)
            return k->kpow * exp_nonpositive_pair(k->npow * log_positive_pair(d));
    }
    return (T4Pair){sigma_wong_reece(k, th[0]), sigma_wong_reece(k, th[1])};
}
#endif

/* The normal stress per unit of its factor `a`: eq. (5)'s parabola P = (theta - theta1)(theta -
 * theta2) (then a < 0), or Wong & Reece's sigma (then a = 1 at vertical equilibrium). */
static inline double stress_shape(const Kinematics *k, double th)
{
    return k->wong_reece ? sigma_wong_reece(k, th) : sigma(1.0, th, k->th1, k->th2);
}

/* eq. (6): tangential shear displacement at slip i >= 0 (and for every slip under the
 * continuous slip law), at theta with sin theta = sth */
static double j_t(const Kinematics *k, double th, double sth)
{
    return k->r * ((k->th1 - th) - k->q * (k->sth1 - sth));
}

/* eq. (8): shear displacement in the front region [theta0, theta1] at i < 0 */
static double j_1(const Kinematics *k, double th, double sth)
{
    return k->r * ((k->th1 - th) * (1.0 + k->q * k->kp) - k->q * (k->sth1 - sth));
}

/* eq. (10): shear displacement in the rear region [theta2, theta0] at i < 0 */
static double j_2(const Kinematics *k, double th, double sth)
{
    return k->r * ((k->th0 - th) - k->q * (k->sth0 - sth));
}

/* One quadrature node: theta, its weight, sin theta and cos theta. */
typedef struct Node {
    double th, w, sth, cth;
} Node;

/* The tangential sums of the nodes of one segment (kept in registers while the loop runs). */
typedef struct NodeSums {
    double Pcos, tsin_c, tsin_a, tcos_c, tcos_a, Psin, t_c, t_a;
} NodeSums;

/* The shear displacement of a segment's nodes over K, u = j / K, in one form for eqs. (6),
 * (8) and (10): u = a (T - theta) - b (ST - sin theta) with, per segment,
 *     eq. (6)  (i >= 0, and the continuous law):  T = theta1, a = r / K,             b = r q / K
 *     eq. (8)  (i < 0, the front region):         T = theta1, a = r (1 + q K') / K,  b = r q / K
 *     eq. (10) (i < 0, the rear region):          T = theta0, a = r / K,             b = r q / K
 * and ST = sin T; the differences T - theta and ST - sin theta first, as j_t, j_1 and j_2
 * write them (no cancellation near T). */
typedef struct SegShear {
    double T, ST, a, b;
} SegShear;

static SegShear segment_shear(const Kinematics *k, int region)
{
    SegShear sh;
    sh.T = k->th1;
    sh.ST = k->sth1;
    sh.a = k->r * k->inv_K;
    sh.b = k->r * k->q * k->inv_K;
    if (k->negative_slip && region == REGION_FRONT) {
        sh.a = k->r * (1.0 + k->q * k->kp) * k->inv_K;   /* eq. (8) */
    } else if (k->negative_slip) {
        sh.T = k->th0;                                    /* eq. (10) */
        sh.ST = k->sth0;
    }
    return sh;
}

/* A node's terms of the tangential sums (P w, tau_c w, tau_a w / tan phi at sin, cos of its
 * angle) into the sums a: one text for the scalar node and the two-lane pair */
#define NODE_SUMS_ADD(a, P, tc, ta, sth, cth)                                                 \
    do {                                                                                     \
        (a)->Pcos += (P) * (cth);                                                            \
        (a)->tsin_c += (tc) * (sth);                                                         \
        (a)->tsin_a += (ta) * (sth);                                                         \
        (a)->tcos_c += (tc) * (cth);                                                         \
        (a)->tcos_a += (ta) * (cth);                                                         \
        (a)->Psin += (P) * (sth);                                                            \
        (a)->t_c += (tc);                                                                    \
        (a)->t_a += (ta);                                                                    \
    } while (0)

/* One node of the tangential pass: the normal stress P (eq. (5)'s parabola or Wong & Reece's
 * sigma), the mobilisation e(u) of eq. (4) (signed, 1 - exp(-|u|)), and the node's terms of
 * the sums of W, H, R, T. The friction part is summed without its factor tan phi
 * (add_segment_sums puts it on the segment's sums). */
T4WS_ALWAYS_INLINE void tangential_node(const Kinematics *k, const SegShear *sh, const Node *nd,
                                        NodeSums *a, int wong_reece, double *keep)
{
    double th = nd->th, w = nd->w, sth = nd->sth, cth = nd->cth;
    /* stress_shape, with the stress model a constant of the caller's loop */
    double P = wong_reece ? sigma_wong_reece(k, th) : sigma(1.0, th, k->th1, k->th2);
    double u = sh->a * (sh->T - th) - sh->b * (sh->ST - sth);
    double m = 1.0 - exp_nonpositive(-fabs(u));
    double tc = tau_c(copysign(m, u)) * w;   /* eq. (4) per unit cohesion, times w (m >= 0) */
    double ta = P * tc;                        /* its friction part over tan phi */
    if (keep) *keep = P;   /* WheelNodeStress: for the lateral pass */
    P *= w;
    NODE_SUMS_ADD(a, P, tc, ta, sth, cth);
}

/* One segment's node sums into the wheel's sums: the integrals over theta of W, H, R, T
 * (eqs. (15)-(20)) are the sums over the segments; the normal-stress sine term is kept apart
 * by the sign of theta. fa: the factor of the friction sums (tan phi when the nodes left it
 * out, else 1). */
static inline void add_segment_sums(Sums *S, const Segment *seg, const NodeSums *a, double fa)
{
    S->Pcos += a->Pcos;
    S->tsin_c += a->tsin_c;
    S->tsin_a += fa * a->tsin_a;
    S->t_c += a->t_c;
    S->t_a += fa * a->t_a;
    S->tcos_c[seg->region] += a->tcos_c;
    S->tcos_a[seg->region] += fa * a->tcos_a;
    if (seg->negative) S->Psin_neg += a->Psin;
    else S->Psin_pos += a->Psin;
}

/* The sums of the pairs' two nodes apart (m + y, m - y), added at the end: both paths of
 * tangential_pairs add in this order, so they give the same bits. */
static inline void pair_sums_add(const NodeSums *up, const NodeSums *down, NodeSums *a)
{
    a->Pcos = up->Pcos + down->Pcos;
    a->tsin_c = up->tsin_c + down->tsin_c;
    a->tsin_a = up->tsin_a + down->tsin_a;
    a->tcos_c = up->tcos_c + down->tcos_c;
    a->tcos_a = up->tcos_a + down->tcos_a;
    a->Psin = up->Psin + down->Psin;
    a->t_c = up->t_c + down->t_c;
    a->t_a = up->t_a + down->t_a;
}

#ifdef T4WS_PAIRS
/* tangential_node on the two nodes of a pair at once, one in each lane (lane 0: m + y): the
 * same operations, so each lane's sums are those of the scalar path */
typedef struct PairSums {
    T4Pair Pcos, tsin_c, tsin_a, tcos_c, tcos_a, Psin, t_c, t_a;
} PairSums;

/* The two lanes' sums apart (lane 0: up) */
static inline void pair_sums_lanes(const PairSums *acc, NodeSums *up, NodeSums *down)
{
    up->Pcos = acc->Pcos[0]; down->Pcos = acc->Pcos[1];
    up->tsin_c = acc->tsin_c[0]; down->tsin_c = acc->tsin_c[1];
    up->tsin_a = acc->tsin_a[0]; down->tsin_a = acc->tsin_a[1];
    up->tcos_c = acc->tcos_c[0]; down->tcos_c = acc->tcos_c[1];
    up->tcos_a = acc->tcos_a[0]; down->tcos_a = acc->tcos_a[1];
    up->Psin = acc->Psin[0]; down->Psin = acc->Psin[1];
    up->t_c = acc->t_c[0]; down->t_c = acc->t_c[1];
    up->t_a = acc->t_a[0]; down->t_a = acc->t_a[1];
}

T4WS_ALWAYS_INLINE void tangential_node_pair(const Kinematics *k, const SegShear *sh, T4Pair th,
                                             T4Pair w, T4Pair sth, T4Pair cth, PairSums *a,
                                             int wong_reece, double *keep)
{
    const T4PairBits sign = {0x8000000000000000ULL, 0x8000000000000000ULL};
    T4Pair P, u, m, tc, ta;
    if (wong_reece) P = sigma_wong_reece_pair(k, th);
    else P = (th - k->th1) * (th - k->th2);   /* eq. (5) with a = 1 */
    u = sh->a * (sh->T - th) - sh->b * (sh->ST - sth);
    m = 1.0 - exp_nonpositive_pair((T4Pair)((T4PairBits)u | sign));   /* exp(-|u|) */
    tc = (T4Pair)((T4PairBits)m | ((T4PairBits)u & sign)) * w;   /* copysign(m, u) */
    ta = P * tc;
    if (keep) { keep[0] = P[0]; keep[1] = P[1]; }
    P = P * w;
    NODE_SUMS_ADD(a, P, tc, ta, sth, cth);
}
#endif

#ifdef T4WS_PAIRS
/* Pair n of a plain segment (m, h; sm, cm: sin m, cos m) with sy, cy = sin, cos of its
 * y = h x_n: sin(m -+ y), cos(m -+ y) by the addition theorems, as the scalar path has them */
T4WS_ALWAYS_INLINE void tangential_pair_at(const Kinematics *k, const SegShear *sh, double m,
                                           double h, double sm, double cm, int n, double sy,
                                           double cy, PairSums *acc, int wong_reece,
                                           double *keep)
{
    const T4Pair pm = {1.0, -1.0};
    double y = h * k->rule.x[n], w = h * k->rule.w[n];
    tangential_node_pair(k, sh, m + y * pm, (T4Pair){w, w}, sm * cy + (cm * pm) * sy,
                         cm * cy - (sm * pm) * sy, acc, wong_reece, keep ? keep + 2 * n : NULL);
}
#endif

/* The mirror pairs of a plain segment (integrate_tangential_with), with the sin/cos kernel a
 * constant of the caller: sincos_small when |m| and h are both <= 0.25, else sincos_short.
 * The two nodes of a pair in the two lanes of T4Pair where the compiler has them, else one
 * after the other; the same bits either way. */
#if defined(__GNUC__)   /* gcc too: its two calls differ in the constant `small` */
__attribute__((always_inline))
#endif
static inline void tangential_pairs(const Kinematics *k, const Segment *seg, const SegShear *sh,
                                    NodeSums *a, int wong_reece, double *keep, int small)
{
    double m = 0.5 * (seg->hi + seg->lo), h = 0.5 * (seg->hi - seg->lo), sm, cm;
    NodeSums up = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, down = up;
    int n, N = k->rule.n;
    if (small) sincos_small(m, &sm, &cm);
    else sincos_short(m, &sm, &cm);   /* |m|, |y| <= theta1 / 2 <= 0.77 (contact_ok) */
#ifdef T4WS_PAIRS
    {
        const T4Pair z = {0.0, 0.0};
        PairSums acc = {z, z, z, z, z, z, z, z};
        for (n = 0; n + 1 < N / 2; n += 2) {   /* sin/cos of two pairs' y at once */
            T4Pair y2 = {h * k->rule.x[n], h * k->rule.x[n + 1]}, sy2, cy2;
            if (small) sincos_small_pair(y2, &sy2, &cy2);
            else sincos_short_pair(y2, &sy2, &cy2);
            tangential_pair_at(k, sh, m, h, sm, cm, n, sy2[0], cy2[0], &acc, wong_reece, keep);
            tangential_pair_at(k, sh, m, h, sm, cm, n + 1, sy2[1], cy2[1], &acc, wong_reece,
                               keep);
        }
        if (n < N / 2) {   /* an odd number of pairs: the last alone */
            double sy, cy;
            if (small) sincos_small(h * k->rule.x[n], &sy, &cy);
            else sincos_short(h * k->rule.x[n], &sy, &cy);
            tangential_pair_at(k, sh, m, h, sm, cm, n, sy, cy, &acc, wong_reece, keep);
        }
        pair_sums_lanes(&acc, &up, &down);
    }
#else
    for (n = 0; n < N / 2; ++n) {
        double y = h * k->rule.x[n], w = h * k->rule.w[n], sy, cy;
        Node nu, nd;
        if (small) sincos_small(y, &sy, &cy);
        else sincos_short(y, &sy, &cy);
        nu.th = m + y; nu.w = w; nu.sth = sm * cy + cm * sy; nu.cth = cm * cy - sm * sy;
        nd.th = m - y; nd.w = w; nd.sth = sm * cy - cm * sy; nd.cth = cm * cy + sm * sy;
        tangential_node(k, sh, &nu, &up, wong_reece, keep ? keep + 2 * n : NULL);
        tangential_node(k, sh, &nd, &down, wong_reece, keep ? keep + 2 * n + 1 : NULL);
    }
#endif
    pair_sums_add(&up, &down, a);
    if (N & 1) {
        Node mid;
        mid.th = m; mid.w = h * k->rule.w[N / 2]; mid.sth = sm; mid.cth = cm;
        tangential_node(k, sh, &mid, a, wong_reece, keep ? keep + N - 1 : NULL);
    }
}

/* The nodes of a graded segment (Wong & Reece's end segments), one sin/cos each: nodes 2j and
 * 2j + 1 summed apart and added at the end (in the two lanes of T4Pair where the compiler has
 * them; the same bits either way), an odd last node alone. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void tangential_graded(const Kinematics *k, const Segment *seg, const SegShear *sh,
                                     NodeSums *a, int wong_reece, double *keep)
{
    NodeSums up = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, down = up;
    int n, N = k->rule.n;
    Node nd;
#ifdef T4WS_PAIRS
    {
        const T4Pair z = {0.0, 0.0};
        PairSums acc = {z, z, z, z, z, z, z, z};
        for (n = 0; n + 1 < N; n += 2) {
            double t0, w0, t1, w1;
            T4Pair sth, cth;
            graded_node(seg, &k->rule, n, &t0, &w0);
            graded_node(seg, &k->rule, n + 1, &t1, &w1);
            if (fabs(t0) <= 0.8 && fabs(t1) <= 0.8) {
                sincos_short_pair((T4Pair){t0, t1}, &sth, &cth);
            } else {   /* sincos_any, lane by lane */
                double s0, c0, s1, c1;
                sincos_any(t0, &s0, &c0);
                sincos_any(t1, &s1, &c1);
                sth = (T4Pair){s0, s1};
                cth = (T4Pair){c0, c1};
            }
            tangential_node_pair(k, sh, (T4Pair){t0, t1}, (T4Pair){w0, w1}, sth, cth, &acc,
                                 wong_reece, keep ? keep + n : NULL);
        }
        pair_sums_lanes(&acc, &up, &down);
    }
#else
    for (n = 0; n + 1 < N; n += 2) {
        graded_node(seg, &k->rule, n, &nd.th, &nd.w);
        sincos_any(nd.th, &nd.sth, &nd.cth);
        tangential_node(k, sh, &nd, &up, wong_reece, keep ? keep + n : NULL);
        graded_node(seg, &k->rule, n + 1, &nd.th, &nd.w);
        sincos_any(nd.th, &nd.sth, &nd.cth);
        tangential_node(k, sh, &nd, &down, wong_reece, keep ? keep + n + 1 : NULL);
    }
#endif
    pair_sums_add(&up, &down, a);
    if (n < N) {
        graded_node(seg, &k->rule, n, &nd.th, &nd.w);
        sincos_any(nd.th, &nd.sth, &nd.cth);
        tangential_node(k, sh, &nd, a, wong_reece, keep ? keep + n : NULL);
    }
}

/* The tangential pass over one segment: accumulates the sums of W, H, R, T into *S.
 * The Gauss-Legendre nodes come in mirror pairs m -+ y (the tables are exactly symmetric), so
 * one sin/cos of y serves both through the addition theorems with sin m, cos m; one exp per
 * node; no calls (numerics.h kernels). keep (NULL: none) takes the segment's N node stresses
 * in the order of node_stress_index. */
#if defined(__GNUC__)   /* each caller its own copy: wong_reece and keep are its constants */
__attribute__((always_inline))
#endif
static inline void integrate_tangential_with(const Kinematics *k, const Segment *seg, Sums *S,
                                             int wong_reece, double *keep)
{
    double m = 0.5 * (seg->hi + seg->lo), h = 0.5 * (seg->hi - seg->lo);
    NodeSums a = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    SegShear sh = segment_shear(k, seg->region);
    if (seg->graded) {   /* Wong & Reece's end segments: one sin and cos per node */
        tangential_graded(k, seg, &sh, &a, wong_reece, keep);
    } else if (fabs(m) <= 0.25 && h <= 0.25) {
        tangential_pairs(k, seg, &sh, &a, wong_reece, keep, 1);
    } else {
        tangential_pairs(k, seg, &sh, &a, wong_reece, keep, 0);
    }
    add_segment_sums(S, seg, &a, k->tanphi);
}

/* integrate_tangential_with for each stress model, so that the node loop has no branch on it
 * (the node stresses are kept only under Wong & Reece, where they are worth it) */
static void integrate_tangential(const Kinematics *k, const Segment *seg, Sums *S)
{
    if (k->wong_reece) integrate_tangential_with(k, seg, S, 1, NULL);
    else integrate_tangential_with(k, seg, S, 0, NULL);
}

/* Where node n of a segment of N nodes keeps its stress in the tangential pass's order
 * (integrate_tangential_with): a graded segment node by node; a plain one by mirror pairs,
 * m + h x_n at 2n and m - h x_n at 2n + 1 for x_n < 0 (n < N/2), the middle node last. Node n
 * of the plain rule theta = m + h x_n is the pair N-1-n's second for n > N/2 (x_n = -x_(N-1-n)
 * exactly: the same theta, bit for bit). */
static int node_stress_index(const Segment *seg, int n, int N)
{
    if (seg->graded) return n;
    if (n < N / 2) return 2 * n;
    if (2 * n + 1 == N) return N - 1;   /* the middle node */
    return 2 * (N - 1 - n) + 1;
}

/* Node n of integrate_lateral_with's node-by-node path: theta and w (graded or plain), and
 * the normal stress P (kept, in the tangential pass's order, or computed) */
static inline void lateral_node(const Kinematics *k, const Segment *seg, const double *kept, int n,
                                double *th, double *w, double *P)
{
    double m = 0.5 * (seg->hi + seg->lo), h = 0.5 * (seg->hi - seg->lo);
    *th = m + h * k->rule.x[n];
    *w = h * k->rule.w[n];
    if (seg->graded) graded_node(seg, &k->rule, n, th, w);
    *P = kept ? kept[node_stress_index(seg, n, k->rule.n)] : stress_shape(k, *th);
}

/* Node n's terms of integrate_lateral_with's node-by-node path, eqs. (12), (14): tau_l w per
 * unit cohesion into *sc, per unit a into *sa */
#if defined(__GNUC__)   /* three callers in one loop: inline in each */
__attribute__((always_inline))
#endif
static inline void lateral_node_terms(const Kinematics *k, const Segment *seg,
                                      const double *kept, double tan_alpha, int n, double *sc,
                                      double *sa)
{
    double th, w, P, el;
    lateral_node(k, seg, kept, n, &th, &w, &P);
    el = mobilisation_lateral(j_l(k->r, k->q, tan_alpha, th, k->th1), k->inv_K);
    *sc += tau_c(el) * w;
    *sa += tau_a(P * w, k->tanphi, el);
}

#ifdef T4WS_PAIRS
/* One mirror pair of integrate_lateral_with's fast path, its nodes m - y and m + y in the two
 * lanes (y = -h x_n > 0): g = e^(-c y), the mobilisations sgn (1 - E0 g^-+1) of eq. (14) and
 * the pair's terms of int tau_l per unit cohesion (vc) and per unit a (va). */
T4WS_ALWAYS_INLINE void lateral_pair(const Kinematics *k, double m, double h, int n, double g,
                                     double E0, double sgn, const double *kept, T4Pair *vc,
                                     T4Pair *va)
{
    const T4Pair pm = {-1.0, 1.0};
    double y = -h * k->rule.x[n], w = h * k->rule.w[n];
    T4Pair e = sgn * (1.0 - (T4Pair){E0 * g, E0 / g}), P;
    /* m - y = m + h x_n and m + y = m - h x_n: the kept pair 2n, 2n + 1 */
    if (kept) {
        P = (T4Pair){kept[2 * n], kept[2 * n + 1]};
    } else if (k->wong_reece) {
        P = sigma_wong_reece_pair(k, m + y * pm);
    } else {
        T4Pair th = m + y * pm;
        P = (th - k->th1) * (th - k->th2);   /* eq. (5) with a = 1 */
    }
    *vc += e * w;                     /* tau_c w */
    *va += (P * w) * k->tanphi * e;   /* tau_a of P w */
}
#endif

/* The lateral pass over one segment, eqs. (12), (14), (21): int tau_l per unit cohesion and
 * per unit a. No sin/cos. j_l is linear in theta, so on a mirror pair of nodes m -+ y the
 * exponentials are E0 e^(-+c y) with E0 = e^(-c (theta1 - m)): one exp per pair and one for
 * the segment, the partner by a division. When c (theta1 - lo) is so large that those factors
 * would underflow, one exp per node instead. kept (NULL: computed here): the normal stresses
 * of the tangential pass at the same nodes (WheelNodeStress), in its order (node_stress_index). */
#if defined(__GNUC__)   /* gcc and clang: both callers get their own copy (kept NULL folds) */
__attribute__((always_inline))
#endif
static inline void integrate_lateral_with(const Kinematics *k, const Segment *seg,
                                          double tan_alpha, const double *kept, double *tl_c,
                                          double *tl_a)
{
    double m = 0.5 * (seg->hi + seg->lo), h = 0.5 * (seg->hi - seg->lo);
    double rqt = k->r * k->q * tan_alpha;          /* j_l = rqt (theta1 - theta), eq. (12) */
    double cj = fabs(rqt) * k->inv_K;
    double sgn = rqt < 0.0 ? 1.0 : -1.0;           /* eq. (14): tau_l against j_l */
    double sc = 0.0, sa = 0.0;
    int n, N = k->rule.n;
    if (!seg->graded && cj * (k->th1 - seg->lo) < 700.0) {
        double E0 = exp_nonpositive(-cj * (k->th1 - m));
        /* the pair's nodes m - y and m + y summed apart and added at the end (in the two
         * lanes of T4Pair where the compiler has them: the same bits either way) */
#ifdef T4WS_PAIRS
        const T4Pair z = {0.0, 0.0};
        T4Pair vc = z, va = z;
        for (n = 0; n + 1 < N / 2; n += 2) {   /* the exps of two pairs at once */
            T4Pair g2 = exp_nonpositive_pair(-cj * (T4Pair){-h * k->rule.x[n],
                                                            -h * k->rule.x[n + 1]});
            lateral_pair(k, m, h, n, g2[0], E0, sgn, kept, &vc, &va);
            lateral_pair(k, m, h, n + 1, g2[1], E0, sgn, kept, &vc, &va);
        }
        if (n < N / 2) {   /* an odd number of pairs: the last alone */
            double y = -h * k->rule.x[n];
            lateral_pair(k, m, h, n, exp_nonpositive(-cj * y), E0, sgn, kept, &vc, &va);
        }
        sc = vc[0] + vc[1];
        sa = va[0] + va[1];
#else
        double scl = 0.0, scr = 0.0, sal = 0.0, sar = 0.0;
        for (n = 0; n < N / 2; ++n) {
            double y = -h * k->rule.x[n], w = h * k->rule.w[n];   /* x_n < 0: y > 0 */
            double g = exp_nonpositive(-cj * y);
            double el = sgn * (1.0 - E0 * g), er = sgn * (1.0 - E0 / g);
            /* m - y = m + h x_n and m + y = m - h x_n: the kept pair 2n, 2n + 1 */
            double Pl = kept ? kept[2 * n] : stress_shape(k, m - y);
            double Pr = kept ? kept[2 * n + 1] : stress_shape(k, m + y);
            scl += tau_c(el) * w;
            scr += tau_c(er) * w;
            sal += tau_a(Pl * w, k->tanphi, el);
            sar += tau_a(Pr * w, k->tanphi, er);
        }
        sc = scl + scr;
        sa = sal + sar;
#endif
        if (N & 1) {
            double w = h * k->rule.w[N / 2], e = sgn * (1.0 - E0);
            sc += tau_c(e) * w;
            sa += tau_a((kept ? kept[N - 1] : stress_shape(k, m)) * w, k->tanphi, e);
        }
    } else {   /* node by node: nodes 2j and 2j + 1 summed apart, added at the end */
        double sc1 = 0.0, sa1 = 0.0;
#ifdef T4WS_PAIRS
        const T4PairBits sign = {0x8000000000000000ULL, 0x8000000000000000ULL};
        const T4Pair z = {0.0, 0.0};
        T4Pair vc = z, va = z;
        for (n = 0; n + 1 < N; n += 2) {   /* both nodes in the two lanes, one exp */
            double th, w, P, th1, w1, P1;
            T4Pair j, mm, el, Pw, ww;
            lateral_node(k, seg, kept, n, &th, &w, &P);
            lateral_node(k, seg, kept, n + 1, &th1, &w1, &P1);
            ww = (T4Pair){w, w1};
            Pw = (T4Pair){P, P1} * ww;
            j = k->r * k->q * tan_alpha * (k->th1 - (T4Pair){th, th1});   /* eq. (12) */
            mm = 1.0 - exp_nonpositive_pair((T4Pair)((T4PairBits)j | sign) * k->inv_K);
            /* eq. (14): el = -sign(j) m, as mobilisation_lateral (j = -0 gives -0 there) */
            el = (T4Pair)((T4PairBits)mm ^ (~(T4PairBits)(j < 0.0) & sign));
            vc += el * ww;
            va += Pw * k->tanphi * el;
        }
        sc = vc[0];
        sa = va[0];
        sc1 = vc[1];
        sa1 = va[1];
#else
        for (n = 0; n + 1 < N; n += 2) {
            lateral_node_terms(k, seg, kept, tan_alpha, n, &sc, &sa);
            lateral_node_terms(k, seg, kept, tan_alpha, n + 1, &sc1, &sa1);
        }
#endif
        sc += sc1;
        sa += sa1;
        if (n < N) lateral_node_terms(k, seg, kept, tan_alpha, n, &sc, &sa);   /* odd last */
    }
    *tl_c += sc;
    *tl_a += sa;
}

/* integrate_lateral_with computing the stresses (no kept ones: no branch on them per node) */
static void integrate_lateral(const Kinematics *k, const Segment *seg, double tan_alpha,
                              double *tl_c, double *tl_a)
{
    integrate_lateral_with(k, seg, tan_alpha, NULL, tl_c, tl_a);
}

/* wheel.combinedSlip = resultant, (CS1)-(CS2) of docs/wheel_soil_laws.md: the shear stress
 * mobilised along the resultant shear displacement j = (j_t, j_l) (Wong, Theory of Ground
 * Vehicles, the Janosi-Hanamoto law of eq. (4) on |j|; j_l of eq. (12), as Ishigami et al. 2007
 * write j_y): |tau| = (c + sigma tan phi)(1 - exp(-|j|/K)), directed along j, so
 *     e_t = (j_t / |j|)(1 - exp(-|j|/K)),   e_l = -(j_l / |j|)(1 - exp(-|j|/K))
 * (e_l against j_l as in eq. (14)); e_t^2 + e_l^2 < 1, so the local shear never exceeds the
 * Mohr-Coulomb strength c + sigma tan phi. At j_l = 0 it is eq. (4) exactly. */
static void mobilisation_resultant(double jt, double jl, double inv_K, double *et, double *el)
{
    double jr = hypot(jt, jl), m;
    if (!(jr > 0.0)) { *et = 0.0; *el = 0.0; return; }
    m = 1.0 - exp_nonpositive(-jr * inv_K);
    *et = m * (jt / jr);
    *el = -m * (jl / jr);
}

/* The combined pass over one segment under wheel.combinedSlip = resultant: the tangential sums
 * (W, H, R, T, eqs. (15)-(20)) and the lateral ones (S, eq. (21)) with the shear of
 * mobilisation_resultant, one sin/cos and one exp per node. */
static void integrate_combined(const Kinematics *k, const Segment *seg, double tan_alpha, Sums *S,
                               double *tl_c, double *tl_a)
{
    double m = 0.5 * (seg->hi + seg->lo), h = 0.5 * (seg->hi - seg->lo);
    NodeSums a = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double sc = 0.0, sa = 0.0;
    int n, N = k->rule.n;
    for (n = 0; n < N; ++n) {
        double th = m + h * k->rule.x[n], w = h * k->rule.w[n], sth, cth, P, j, et, el, tc, ta;
        if (seg->graded) graded_node(seg, &k->rule, n, &th, &w);
        sincos_libm(th, &sth, &cth);
        P = stress_shape(k, th);
        if (!k->negative_slip)
            j = j_t(k, th, sth);
        else if (seg->region == REGION_FRONT)
            j = j_1(k, th, sth);
        else
            j = j_2(k, th, sth);
        mobilisation_resultant(j, j_l(k->r, k->q, tan_alpha, th, k->th1), k->inv_K, &et, &el);
        tc = tau_c(et) * w;
        ta = tau_a(P, k->tanphi, et) * w;
        sc += tau_c(el) * w;
        sa += tau_a(P * w, k->tanphi, el);
        P *= w;
        NODE_SUMS_ADD(&a, P, tc, ta, sth, cth);
    }
    add_segment_sums(S, seg, &a, 1.0);
    *tl_c += sc;
    *tl_a += sa;
}

static void forces_zero(int status, WheelForces *f)
{
    static const WheelForces zero;   /* every field 0 */
    *f = zero;
    f->status = status;
}

static void tangential_zero(double i, int status, WheelTangential *t)
{
    static const WheelTangential zero;   /* every field 0 */
    *t = zero;
    t->i = isfinite(i) ? i : 0.0;
    t->status = status;
}

static int contact_ok(const WheelContact *c)
{
    return c && isfinite(c->W) && c->W > 0.0 && c->theta1 > 0.0 && c->theta1 <= 0.5 * WS_PI
        && c->theta2 <= 0.0 && c->theta2 >= -c->theta1 && isfinite(c->Z);
}

/* The scalars of the contact at slip i (already clamped): eq. (6)'s q = 1 - i, the paper's
 * construction for i < 0 (eqs. (7)-(10): theta0, K') and Wong & Reece's theta_m.
 * tangential: the transition angle is to be computed (else k->th0 is th0_known). */
static void kinematics_scalars(const WheelSoil *w, const WheelContact *c, double i,
                               int tangential, double th0_known, Kinematics *k)
{
    const WheelGeom *g = w->geom;
    const SoilParams *s = w->soil;
    const WheelOptions *o = w->options;
    k->r = g->r;
    k->inv_K = 1.0 / s->K;
    k->tanphi = c->tan_phi;
    k->q = 1.0 - i;
    k->th1 = c->theta1;
    k->th2 = c->theta2;
    k->sth1 = c->sin_theta1;
    /* the paper's construction for i < 0 only under wheel.slipLaw = paper; the continuous law
     * keeps eq. (6)'s j for every slip (negative behind the point where it changes sign) */
    k->wong_reece = o->stress_model == STRESS_WONG_REECE;
    /* Wong & Reece 1967 Part II (towed and braked wheels), (WR5): the kinematics of eqs.
     * (7)-(10) at i < 0 under wongReece, whatever the slip law */
    k->part2 = i < 0.0 && k->wong_reece && o->braked_stress == BRAKED_PART_II;
    k->negative_slip = i < 0.0 && (o->slip_law == SLIP_LAW_PAPER || k->part2);
    k->th0 = !k->negative_slip ? k->th1 : (tangential ? theta0(i, s->phi, k->th1) : th0_known);
    k->sth0 = k->negative_slip && tangential ? sin(k->th0) : k->sth1;
    k->kp = k->negative_slip && tangential ? k_prime(k->q, k->th0, k->th1) : 0.0;
    k->b = g->b;
    k->s = s;
    k->law = k->wong_reece ? sinkage_law(s->sinkage_model) : NULL;   /* its stresses only */
    k->kpow = 0.0;
    k->npow = 0.0;
    if (k->law && k->law->power_law) {
        k->law->power_law(s, g->b, &k->kpow, &k->npow);
        if (!(k->kpow > 0.0 && isfinite(k->kpow) && k->npow > 0.0 && k->npow <= 50.0))
            k->kpow = 0.0;
    }
    k->thm = k->th1;
    if (k->wong_reece) {
        /* Wong & Reece 1967, (WR1): theta_m = (c1 + c2 i) theta1, kept in [theta2, theta1] */
        k->thm = (o->c1 + o->c2 * i) * k->th1;
        /* Part II, (WR6): the maximum normal stress at the transition angle theta0 of eq. (7),
         * where the shear changes direction */
        if (k->part2) k->thm = k->th0;
        if (!(k->thm > k->th2)) k->thm = k->th2;
        if (k->thm > k->th1) k->thm = k->th1;
    }
}

/* The kinks of the integrands, in order: theta2 <= 0 <= theta0 <= theta1, theta_m (Wong &
 * Reece) and, under the continuous law at i < 0, the sign changes of j_t (kinks of tau; the
 * front one is the transition angle reported by the tangential pass). Returns their number. */
static int contact_kinks(Kinematics *k, double i, int tangential, double pts[7])
{
    double extra[3], front = NAN;
    int np = 0, ne = 0, m, e;
    pts[np++] = k->th2;
    pts[np++] = 0.0;
    if (k->negative_slip) pts[np++] = k->th0;
    pts[np++] = k->th1;
    if (k->wong_reece) extra[ne++] = k->thm;
    if (i < 0.0 && !k->negative_slip) {
        ne += jt_sign_changes(k->q, k->th1, k->th2, k->sth1, extra + ne, &front);
        /* the transition angle reported: where the shear turns from forward to backward */
        if (tangential) k->th0 = isnan(front) ? k->th1 : front;
    }
    for (e = 0; e < ne; ++e) {   /* insert in order */
        for (m = np; m > 0 && pts[m - 1] > extra[e]; --m) pts[m] = pts[m - 1];
        pts[m] = extra[e];
        ++np;
    }
    return np;
}

/* The segments between successive kinks (empty ones skipped: theta2 = 0, theta0 at an end),
 * with their region (eqs. (7)-(10)) and, under Wong & Reece, the graded end segments. */
static void contact_segments(Kinematics *k, double i, int tangential)
{
    double pts[7];
    int m, np = contact_kinks(k, i, tangential, pts);
    k->nseg = 0;
    for (m = 0; m + 1 < np; ++m) {
        Segment *sg;
        if (!(pts[m + 1] > pts[m])) continue;
        sg = &k->seg[k->nseg++];
        sg->lo = pts[m];
        sg->hi = pts[m + 1];
        sg->negative = sg->hi <= 0.0;
        sg->region = k->negative_slip && sg->hi <= k->th0 ? REGION_REAR : REGION_FRONT;
        sg->graded = 0;
    }
    if (k->wong_reece && k->nseg > 0) {   /* sigma ~ depth^n at theta1 and theta2 */
        k->seg[k->nseg - 1].graded = 1;
        if (k->nseg > 1) k->seg[0].graded = -1;
    }
}

/* Kinematics of the contact at slip i (already clamped), its segments and rule.
 * th0_known: the transition angle when already known (the lateral pass, from the tangential
 * one), else NaN; the lateral pass needs only the segments, not sin theta0 and K'. */
static void kinematics(const WheelSoil *w, const WheelContact *c, double i, int nodes,
                       double th0_known, Kinematics *k)
{
    int tangential = isnan(th0_known);
    kinematics_scalars(w, c, i, tangential, th0_known, k);
    contact_segments(k, i, tangential);
    if (nodes <= 0) nodes = c->nodes;
    k->rule = gauss_legendre(nodes > 0 ? nodes : WS_DEFAULT_NODES);
}

/* The Wong & Reece tangential pass over all segments, keeping the node stresses in *ns (the
 * segments' N values one after the other) when they fit; returns 0 when they do not (nothing
 * integrated then). */
static int tangential_keep_wong_reece(const Kinematics *k, double th1, double i, Sums *S,
                                      WheelNodeStress *ns)
{
    int n, N = k->rule.n;
    if (!(k->wong_reece && k->nseg * N <= WS_NODE_STRESS_MAX)) return 0;
    ns->n = k->nseg * N;
    ns->nodes = N;
    ns->theta1 = th1;
    ns->i = i;
    for (n = 0; n < k->nseg; ++n)
        integrate_tangential_with(k, &k->seg[n], S, 1, ns->sigma + n * N);
    return 1;
}

/* The tangential sums of one contact geometry cs at slip i (already clamped); under Wong &
 * Reece the node stresses into *ns as well (ns NULL: not kept; ns->n = 0 when they do not fit). */
static void tangential_sums(const WheelSoil *w, const WheelContact *cs, double i, int nodes,
                            Kinematics *k, Sums *S, WheelNodeStress *ns)
{
    int n;
    Sums zero = {0.0, 0.0, 0.0, {0.0, 0.0}, {0.0, 0.0}, 0.0, 0.0, 0.0, 0.0};
    *S = zero;
    kinematics(w, cs, i, nodes, NAN, k);
    if (ns) {
        ns->n = 0;
        if (tangential_keep_wong_reece(k, cs->theta1, i, S, ns)) return;
    }
    for (n = 0; n < k->nseg; ++n) integrate_tangential(k, &k->seg[n], S);
}

/* cs = c with the entry angle th1 (section 6.2: Z, theta2 = theta1 (1 - 2 a_w), eq. (22)) */
static void contact_with_theta1(const WheelSoil *w, const WheelContact *c, double th1,
                                WheelContact *cs)
{
    *cs = *c;
    cs->theta1 = th1;
    cs->theta2 = theta2_of_theta1(th1, w->soil->aw);
    contact_trig(w->geom->r, th1, &cs->Z, &cs->sin_theta1);
}

typedef struct EquilibriumCtx {
    const WheelSoil *w;
    const WheelContact *c;
    double i;
    int nodes;
    /* the last evaluation: its entry angle, contact, kinematics and sums (the caller's final
     * tangential pass at the root is this one) */
    double th1;
    WheelContact cs;
    Kinematics k;
    Sums S;
    WheelNodeStress *ns;   /* the node stresses of the last evaluation (NULL: not kept) */
} EquilibriumCtx;

/* Wong & Reece 1967, (WR4) of docs/wheel_soil_laws.md: vertical equilibrium with the stress
 * of the entry angle th1, r b [int sigma cos + int tau sin] - W (the factor on sigma = 1);
 * rises with th1. Keeps the evaluation in the context. */
static double equilibrium_residual(double th1, void *vctx)
{
    EquilibriumCtx *x = (EquilibriumCtx *)vctx;
    double rb = x->w->geom->r * x->w->geom->b;
    x->th1 = th1;
    contact_with_theta1(x->w, x->c, th1, &x->cs);
    tangential_sums(x->w, &x->cs, x->i, x->nodes, &x->k, &x->S, x->ns);
    return rb * (x->S.Pcos + x->S.tsin_a) + rb * x->w->soil->c * x->S.tsin_c - x->c->W;
}

/* The bracketing solve of (WR4) from the guess th: bracket by factors of 1.25, then Brent to
 * 1e-12 theta1. */
static double wong_reece_bracketed(EquilibriumCtx *x, double th, int *status)
{
    double lo, hi, flo, fhi, root = th;
    int it;
    lo = hi = th;
    flo = fhi = equilibrium_residual(th, x);
    if (isnan(flo)) { *status |= PHYS_INVALID; return th; }
    for (it = 0; fhi < 0.0 && it < 200; ++it) {   /* too shallow: go deeper */
        if (hi >= theta1_max) { *status |= PHYS_SINKAGE_LIMIT; return theta1_max; }
        lo = hi; flo = fhi;
        hi = 1.25 * hi < theta1_max ? 1.25 * hi : theta1_max;
        fhi = equilibrium_residual(hi, x);
    }
    for (it = 0; flo >= 0.0 && it < 200; ++it) {  /* too deep: go shallower */
        if (lo <= theta1_min) return lo;
        hi = lo; fhi = flo;
        lo *= 0.8;
        flo = equilibrium_residual(lo, x);
    }
    if (isnan(flo) || isnan(fhi)) { *status |= PHYS_INVALID; return th; }
    {
        RootBracket br = {equilibrium_residual, x, lo, hi, flo, fhi};
        root_brent(&br, 1e-12 * lo, 100, &root);
    }
    return root;
}

/* Relative step in theta1 at which the secant solve of (WR4) stops: the point just evaluated
 * is then within about this of the root (the steps shrink superlinearly). */
#define WR_THETA1_RTOL 1e-10
/* Without the sums at the root (the contact only): the secant's next point is taken without
 * evaluating it when that step is below this and the product of it with the step before is
 * below WR_THETA1_RTOL^2 (the secant's error is about their product times G''/(2 G')). */
#define WR_PREDICT_STEP 1e-6
#define WR_PREDICT_PRODUCT 1e-14
/* ... and already after the first evaluation when that step is below this (a warm start within
 * 1e-8 theta1 of the root): the point is then off by the step times the first slope's relative
 * error, a few per cent (about 1e-9 theta1 at most) */
#define WR_PREDICT_FIRST 1e-8
#define WR_SECANT_MAXIT 12

/* The entry angle of Wong & Reece's vertical equilibrium (WR4) at slip i, from the guess th (a
 * previous solution): secant steps on G(u) = ln(W_supported / W) over u = ln theta1, nearly
 * linear (W_supported ~ theta1^(2n+1) for sigma ~ depth^n). The first step takes the slope
 * *slope when it is plausible (a solve's nearby slope, in (0.2, 50)), else 2n + 1 with n of
 * the law's power form (else 3); each step is limited to a factor e^0.5. It stops at a point
 * whose next step is below WR_THETA1_RTOL theta1, so the context holds the evaluation at the
 * returned root; with need_sums = 0 (the contact only) it may also return the next secant
 * point unevaluated (WR_PREDICT_STEP, WR_PREDICT_FIRST: then within about 1e-9 theta1). *slope is left at the last secant slope. Falls back to the bracketing
 * solve when a residual is not finite, the supported load is not positive, a step leaves
 * (theta1_min, theta1_max) or the iteration does not settle. Sets PHYS_SINKAGE_LIMIT (and
 * returns theta1_max) when the soil cannot carry W before theta1_max. */
static double wong_reece_theta1(const WheelSoil *w, const WheelContact *c, double i, int nodes,
                                double th, int need_sums, double *slope_io,
                                EquilibriumCtx *x, int *status)
{
    double W = c->W, u, G, f, slope = *slope_io, du_prev = 1.0;
    int it;
    x->w = w; x->c = c; x->i = i; x->nodes = nodes;
    if (!(th > theta1_min) || !(th < theta1_max)) th = theta1_start;
    if (!(slope > 0.2 && slope < 50.0)) {
        const SinkageLaw *law = sinkage_law(w->soil->sinkage_model);
        slope = 3.0;
        if (law->power_law) {
            double kk, n;
            law->power_law(w->soil, w->geom->b, &kk, &n);
            if (n >= 0.0 && n < 10.0) slope = 2.0 * n + 1.0;
        }
    }
    u = log(th);
    f = equilibrium_residual(th, x);
    if (!(isfinite(f) && f + W > 0.0)) return wong_reece_bracketed(x, th, status);
    G = log1p(f / W);
    for (it = 0; it < WR_SECANT_MAXIT; ++it) {
        double du = -G / slope, un, thn, fn, Gn, sn;
        if (fabs(du) <= WR_THETA1_RTOL) { *slope_io = slope; return th; }
        if (!need_sums && (it > 0 ? fabs(du) <= WR_PREDICT_STEP
                                      && fabs(du * du_prev) <= WR_PREDICT_PRODUCT
                                    : fabs(du) <= WR_PREDICT_FIRST)) {
            thn = exp(u + du);
            if (thn > theta1_min && thn < theta1_max) { *slope_io = slope; return thn; }
        }
        if (du > 0.5) du = 0.5;
        if (du < -0.5) du = -0.5;
        un = u + du;
        thn = exp(un);
        if (!(thn > theta1_min && thn < theta1_max)) break;
        fn = equilibrium_residual(thn, x);
        if (!(isfinite(fn) && fn + W > 0.0)) break;
        Gn = log1p(fn / W);
        sn = (Gn - G) / (un - u);
        if (sn > 0.0 && isfinite(sn)) slope = sn;
        u = un; th = thn; G = Gn; du_prev = du;
    }
    *slope_io = 0.0;
    return wong_reece_bracketed(x, th, status);
}

/* (WR4) at zero slip, for wheel_contact (the contact only) */
static double wong_reece_theta1_zero(const WheelSoil *w, const WheelContact *c, int nodes,
                                     double th, double *slope, int *status)
{
    EquilibriumCtx x;
    x.ns = NULL;
    return wong_reece_theta1(w, c, 0.0, nodes, th, 0, slope, &x, status);
}

/* Lyasko 2010 (J. Terramechanics 47, 21-31), slip sinkage (L1): Z = Z0 (1 + i)/(1 - 0.5 i) for a
 * driven wheel, Z0 the sinkage at zero slip; no slip sinkage for i < 0 (continuous at 0). */
static double lyasko_factor(double i)
{
    double d = i > 0.0 ? i : 0.0;
    return (1.0 + d) / (1.0 - 0.5 * d);
}

/* Does the contact at slip i differ from c itself? Under slip sinkage, and under Wong & Reece
 * (but for c's own zero-slip equilibrium); the paper's stresses keep c at every slip. */
static int contact_depends_on_slip(const WheelSoil *w, const WheelContact *c, double i)
{
    return w->options->slip_sinkage == SLIP_SINKAGE_LYASKO
        || (w->options->stress_model == STRESS_WONG_REECE && (i != 0.0 || c->wr_deferred));
}

/* The contact at slip i where it depends on slip (contact_depends_on_slip): the slip-sinkage
 * contact, or Wong & Reece's vertical equilibrium at i (from guess, a previous solution at a
 * nearby slip, when it is in (0, theta1_max), else from c, its zero-slip solution, with the
 * first secant slope *slope when it is plausible, else c's; x then holds the solve's last
 * evaluation and *slope is left at the solve's last secant slope, else 0). */
#if defined(__GNUC__)   /* out of line: inlined, gcc allocates the tangential pass's registers
                           worse (+300 instructions a step of the default, docs/performance.md) */
__attribute__((noinline))
#endif
static int contact_at_slip(const WheelSoil *w, const WheelContact *c, double i, int nodes,
                           double guess, double *slope, EquilibriumCtx *x, WheelContact *cs)
{
    const WheelGeom *g = w->geom;
    int status = 0;
    double th1, s0 = *slope;
    *slope = 0.0;
    if (w->options->slip_sinkage == SLIP_SINKAGE_LYASKO) {
        double Z = c->Z * lyasko_factor(i);
        double zmax = sinkage_of_theta1(g->r, theta1_max);
        if (Z >= zmax) {
            th1 = theta1_max;
            status |= PHYS_SINKAGE_LIMIT;
        } else {
            th1 = 2.0 * asin(sqrt(0.5 * Z / g->r));   /* section 6.2: Z = r (1 - cos theta1) */
        }
    } else {
        *slope = s0 > 0.2 && s0 < 50.0 ? s0 : c->wr_slope;
        if (!(guess > 0.0 && guess < theta1_max)) guess = c->theta1;
        th1 = wong_reece_theta1(w, c, i, nodes, guess, 1, slope, x, &status);
    }
    contact_with_theta1(w, c, th1, cs);
    return status;
}

/* The guard of the tangential pass: a contact with no load or no valid result, an unusable
 * geometry, soil (soil.h, the O(1) rule) or contact, a non-finite slip. Returns 1 with *t
 * filled (zero forces) when there is nothing to integrate. */
static int tangential_refused(const WheelSoil *w, const WheelContact *c, double i,
                              WheelTangential *t)
{
    if (!c) { tangential_zero(i, PHYS_INVALID, t); return 1; }
    if (c->status & (PHYS_WHEEL_LIFTED | PHYS_INVALID)) {
        tangential_zero(i, c->status, t);
        t->Z = c->Z; t->theta1 = c->theta1; t->theta2 = c->theta2;
        return 1;
    }
    if (!wheel_soil_ok(w) || !contact_ok(c) || !isfinite(i)) {
        tangential_zero(i, c->status | PHYS_INVALID, t);
        return 1;
    }
    return 0;
}

/* The forces of the tangential pass from the sums S over the contact cs at slip i, for the
 * load W. */
static void tangential_forces(const WheelSoil *w, double W, const WheelContact *cs,
                              const Kinematics *k, const Sums *S, WheelTangential *t)
{
    const WheelGeom *g = w->geom;
    const SoilParams *s = w->soil;
    /* eqs. (15)-(16): W = r b [int sigma cos + int tau sin] = a A + B */
    double rb = g->r * g->b;
    double A = rb * (S->Pcos + S->tsin_a);
    double B = rb * s->c * S->tsin_c;
    double a = (W - B) / A;

    t->Z = cs->Z;
    t->theta1 = cs->theta1;
    t->theta2 = cs->theta2;
    t->theta0 = k->th0;
    t->a = a;
    t->W = a * A + B;
    /* eqs. (17)-(18): H = r b [int tau_front cos - int_{theta2}^{0} sigma sin] (tau_front: the
     * whole contact's tau but under the paper's law at i < 0) */
    t->H = rb * (s->c * S->tcos_c[REGION_FRONT] + a * S->tcos_a[REGION_FRONT]
                 - a * S->Psin_neg);
    /* eqs. (19)-(20): R = -r b [int_0^{theta1} sigma sin - int_{theta2}^{theta0} tau2 cos] */
    t->R = -rb * (a * S->Psin_pos
                  - (s->c * S->tcos_c[REGION_REAR] + a * S->tcos_a[REGION_REAR]));
    /* torque T = r^2 b int tau */
    t->T = g->r * rb * (s->c * S->t_c + a * S->t_a);
    t->nodes = k->rule.n;
}

/* ---- pneumatic tyre hooks (tire.h, docs/pneumatic_tire.md) --------------------------------
 * A flattened contact (c->r_e > 0) is integrated on its substitute circle (T4): each public
 * force function passes it, as a contact of that circle's own wheel, to itself, and maps the
 * torque back to the tyre's axle (T5). The rigid wheel pays one comparison. */

static int tangential_flat(const WheelSoil *w, const WheelContact *c, double i,
                           const WheelNumerics *num, WheelTangential *t)
{
    WheelGeom g;
    WheelSoil sub;
    WheelContact cs = *c;
    cs.r_e = 0.0;
    wheel_tangential(tire_substitute(w, c, &g, &sub), &cs, i, num, t);
    t->T = tire_axle_torque(w, c, t->T);   /* (T5) */
    return t->status;
}

static int forces_finish_flat(const WheelSoil *w, const WheelContact *c,
                              const WheelTangential *t, double alpha, WheelForces *f)
{
    WheelGeom g;
    WheelSoil sub;
    WheelContact cs = *c;
    cs.r_e = 0.0;
    wheel_forces_finish(tire_substitute(w, c, &g, &sub), &cs, t, alpha, f);
    /* t's torque is the axle's already; the combined pass recomputes it on the circle */
    if (alpha != 0.0 && w && w->options && w->options->combined_slip == COMBINED_SLIP_RESULTANT)
        f->T = tire_axle_torque(w, c, f->T);   /* (T5) */
    return f->status;
}

static int shear_capacity_flat(const WheelSoil *w, const WheelContact *c, const WheelForces *f,
                               double i, double alpha, double *Fx, double *Fy, double *N,
                               double *Q)
{
    WheelGeom g;
    WheelSoil sub;
    WheelContact cs = *c;
    cs.r_e = 0.0;
    return wheel_shear_capacity(tire_substitute(w, c, &g, &sub), &cs, f, i, alpha, Fx, Fy, N,
                                Q);
}

int wheel_tangential(const WheelSoil *w, const WheelContact *c, double i,
                     const WheelNumerics *num, WheelTangential *t)
{
    return wheel_tangential_keep(w, c, i, num, t, NULL);
}

int wheel_tangential_keep(const WheelSoil *w, const WheelContact *c, double i,
                          const WheelNumerics *num, WheelTangential *t, WheelNodeStress *ns)
{
    int nodes = num ? num->nodes : 0;
    Kinematics k;
    Sums S;
    WheelContact cs;
    const WheelContact *at = c;   /* the contact at slip i */
    int status;
    double slope = 0.0;

    if (ns) ns->n = 0;
    if (!t) return PHYS_INVALID;
    if (c && c->r_e > 0.0) return tangential_flat(w, c, i, num, t);   /* pneumatic tyre */
    if (tangential_refused(w, c, i, t)) return t->status;
    status = c->status;
    if (i > WS_SLIP_MAX) { i = WS_SLIP_MAX; status |= PHYS_SLIP_SATURATED; }
    if (i < WS_SLIP_MIN) { i = WS_SLIP_MIN; status |= PHYS_SLIP_SATURATED; }

    if (contact_depends_on_slip(w, c, i)) {
        EquilibriumCtx x;
        x.th1 = NAN;
        x.ns = ns;
        slope = num ? num->wr_slope : 0.0;
        status |= contact_at_slip(w, c, i, nodes, num ? num->theta1_guess : NAN, &slope, &x,
                                  &cs);
        if (status & PHYS_INVALID) {
            if (ns) ns->n = 0;
            tangential_zero(i, status, t);
            return t->status;
        }
        at = &cs;
        if (x.th1 == cs.theta1) {   /* the equilibrium solve's last evaluation: this pass (and
                                       its node stresses, in *ns) */
            k = x.k;
            S = x.S;
        } else {
            tangential_sums(w, at, i, nodes, &k, &S, ns);
        }
    } else {
        tangential_sums(w, at, i, nodes, &k, &S, ns);
    }
    tangential_forces(w, c->W, at, &k, &S, t);
    t->i = i;
    t->wr_slope = slope;
    t->status = status;
    if (!(isfinite(t->a) && isfinite(t->W) && isfinite(t->H) && isfinite(t->R)
          && isfinite(t->T))) {
        tangential_zero(i, status | PHYS_INVALID, t);   /* overflow (absurd loads) */
        if (ns) ns->n = 0;
    }
    return t->status;
}

void wheel_node_stress_copy(WheelNodeStress *dst, const WheelNodeStress *src)
{
    int n;
    dst->n = src->n;
    dst->nodes = src->nodes;
    dst->theta1 = src->theta1;
    dst->i = src->i;
    for (n = 0; n < src->n && n < WS_NODE_STRESS_MAX; ++n) dst->sigma[n] = src->sigma[n];
}

int wheel_forces_finish(const WheelSoil *w, const WheelContact *c, const WheelTangential *t,
                        double alpha, WheelForces *f)
{
    return wheel_forces_finish_keep(w, c, t, NULL, alpha, f);
}

int wheel_forces_finish_keep(const WheelSoil *w, const WheelContact *c, const WheelTangential *t,
                             const WheelNodeStress *ns, double alpha, WheelForces *f)
{
    Kinematics k;
    double tl_c = 0.0, tl_a = 0.0, rb;
    int n, status;

    if (!f) return PHYS_INVALID;
    if (!t || !c) { forces_zero(PHYS_INVALID, f); return f->status; }
    if (c->r_e > 0.0) return forces_finish_flat(w, c, t, alpha, f);   /* pneumatic tyre */
    status = t->status;
    if (status & (PHYS_WHEEL_LIFTED | PHYS_INVALID)) {
        forces_zero(status, f);
        f->Z = t->Z; f->theta1 = t->theta1; f->theta2 = t->theta2;
        return status;
    }
    if (!isfinite(alpha)) { forces_zero(status | PHYS_INVALID, f); return f->status; }
    if (alpha > WS_ALPHA_MAX) { alpha = WS_ALPHA_MAX; status |= PHYS_ALPHA_CLAMPED; }
    if (alpha < -WS_ALPHA_MAX) { alpha = -WS_ALPHA_MAX; status |= PHYS_ALPHA_CLAMPED; }

    f->Z = t->Z;
    f->theta1 = t->theta1;
    f->theta2 = t->theta2;
    f->theta0 = t->theta0;
    f->a = t->a;
    f->W = t->W;
    f->H = t->H;
    f->R = t->R;
    f->F = t->H + t->R;
    f->T = t->T;
    f->S = 0.0;
    f->status = status;
    if (alpha != 0.0 && w->options->combined_slip == COMBINED_SLIP_RESULTANT) {
        /* (CS1)-(CS2): W, H, R, T and S together from the resultant shear, on the contact
         * of the tangential pass; `a` again from the load balance (15)-(16) */
        WheelContact cs;
        WheelTangential tc;
        Sums Sc = {0.0, 0.0, 0.0, {0.0, 0.0}, {0.0, 0.0}, 0.0, 0.0, 0.0, 0.0};
        double ta = tan(alpha);
        if (t->theta1 != c->theta1) contact_with_theta1(w, c, t->theta1, &cs);
        else cs = *c;
        kinematics(w, &cs, t->i, t->nodes, NAN, &k);
        for (n = 0; n < k.nseg; ++n) integrate_combined(&k, &k.seg[n], ta, &Sc, &tl_c, &tl_a);
        tangential_forces(w, c->W, &cs, &k, &Sc, &tc);
        f->theta0 = tc.theta0;
        f->a = tc.a;
        f->W = tc.W;
        f->H = tc.H;
        f->R = tc.R;
        f->F = tc.H + tc.R;
        f->T = tc.T;
        rb = w->geom->r * w->geom->b;
        f->S = rb * (w->soil->c * tl_c + tc.a * tl_a);
        if (!(isfinite(f->S) && isfinite(f->H) && isfinite(f->R) && isfinite(f->T)
              && isfinite(f->W)))
            forces_zero(status | PHYS_INVALID, f);
    } else if (alpha != 0.0) {
        /* eq. (21): S = r b int tau_l, on the segments and rule of the tangential pass */
        WheelContact cs;
        if (t->theta1 != c->theta1) contact_with_theta1(w, c, t->theta1, &cs);
        else cs = *c;
        kinematics(w, &cs, t->i, t->nodes, t->theta0, &k);
        /* the tangential pass's node stresses, when they are this pass's (the same contact,
         * slip and rule: the same nodes, bit for bit) */
        if (!(ns && ns->n > 0 && ns->n == k.nseg * k.rule.n && ns->nodes == k.rule.n
              && ns->theta1 == t->theta1 && ns->i == t->i && k.wong_reece))
            ns = NULL;
        double ta = tan_any(alpha);   /* once for all segments */
        if (ns) {
            for (n = 0; n < k.nseg; ++n)
                integrate_lateral_with(&k, &k.seg[n], ta, ns->sigma + n * k.rule.n, &tl_c,
                                       &tl_a);
        } else {
            for (n = 0; n < k.nseg; ++n) integrate_lateral(&k, &k.seg[n], ta, &tl_c, &tl_a);
        }
        rb = w->geom->r * w->geom->b;
        f->S = rb * (w->soil->c * tl_c + t->a * tl_a);
        if (!isfinite(f->S)) forces_zero(status | PHYS_INVALID, f);
    }
    return f->status;
}

int wheel_forces(const WheelSoil *w, const WheelContact *c, double i, double alpha,
                 const WheelNumerics *num, WheelForces *f)
{
    WheelTangential t;
    WheelNodeStress ns;
    if (!f) return PHYS_INVALID;
    wheel_tangential_keep(w, c, i, num, &t, &ns);
    return wheel_forces_finish_keep(w, c, &t, &ns, alpha, f);
}

/* (CS3) of docs/wheel_soil_laws.md: the shear forces and the Mohr-Coulomb capacity
 * r b int (c + sigma tan phi) of the contact, node by node with the mobilisation of the
 * combined-slip option (eqs. (13)-(14) or mobilisation_resultant) and sigma = a shape. */
int wheel_shear_capacity(const WheelSoil *w, const WheelContact *c, const WheelForces *f,
                         double i, double alpha, double *Fx, double *Fy, double *N, double *Q)
{
    WheelContact cs;
    Kinematics k;
    double fx = 0.0, fy = 0.0, fn = 0.0, q = 0.0, ta, rb;
    int seg, n;
    *Fx = *Fy = *N = *Q = 0.0;
    if (c && c->r_e > 0.0) return shear_capacity_flat(w, c, f, i, alpha, Fx, Fy, N, Q);
    if (!f || !c || (f->status & (PHYS_WHEEL_LIFTED | PHYS_INVALID)) || !wheel_soil_ok(w)
        || !contact_ok(c) || !isfinite(i) || !isfinite(alpha))
        return f ? f->status : PHYS_INVALID;
    if (i > WS_SLIP_MAX) i = WS_SLIP_MAX;
    if (i < WS_SLIP_MIN) i = WS_SLIP_MIN;
    if (alpha > WS_ALPHA_MAX) alpha = WS_ALPHA_MAX;
    if (alpha < -WS_ALPHA_MAX) alpha = -WS_ALPHA_MAX;
    ta = tan(alpha);
    contact_with_theta1(w, c, f->theta1, &cs);
    kinematics(w, &cs, i, 0, NAN, &k);
    for (seg = 0; seg < k.nseg; ++seg) {
        const Segment *sg = &k.seg[seg];
        double m = 0.5 * (sg->hi + sg->lo), h = 0.5 * (sg->hi - sg->lo);
        for (n = 0; n < k.rule.n; ++n) {
            double th = m + h * k.rule.x[n], wt = h * k.rule.w[n], sth, j, jl, et, el, sig, tm;
            if (sg->graded) graded_node(sg, &k.rule, n, &th, &wt);
            sth = sin(th);
            if (!k.negative_slip) j = j_t(&k, th, sth);
            else if (sg->region == REGION_FRONT) j = j_1(&k, th, sth);
            else j = j_2(&k, th, sth);
            jl = j_l(k.r, k.q, ta, th, k.th1);
            if (w->options->combined_slip == COMBINED_SLIP_RESULTANT) {
                mobilisation_resultant(j, jl, k.inv_K, &et, &el);
            } else {
                et = mobilisation(j, k.inv_K);
                el = mobilisation_lateral(jl, k.inv_K);
            }
            sig = f->a * stress_shape(&k, th);
            tm = w->soil->c + sig * k.tanphi;     /* eq. (4)'s Mohr-Coulomb strength */
            fx += tm * et * cos(th) * wt;
            fy += tm * el * wt;
            fn += sig * wt;
            q += tm * wt;
        }
    }
    rb = w->geom->r * w->geom->b;
    *Fx = rb * fx;
    *Fy = alpha != 0.0 ? rb * fy : 0.0;
    *N = rb * fn;
    *Q = rb * q;
    return f->status;
}

/* The start of a slip's equilibrium solve from a kept equilibrium (wheel_soil.h,
 * WheelEquilibrium; docs/wheel_soil_laws.md, (WR7)): the root of G(u, i) = ln W_supported - ln W
 * moved to first order from e's, du = ln(W / e.W) / (dG/du) + (du/di) (i - e.i), with e's
 * secant slope dG/du and its measured du/di. WR_START_MAX bounds the move (a forged or stale e
 * then starts at its own angle); WR_DSLIP_MIN_DI is the least slip step du/di is measured
 * over (the roots' own error, about 1e-10 in u, over 1e-7 of slip). */
#define WR_START_MAX 0.1
#define WR_DSLIP_MIN_DI 1e-7
#define WR_DSLIP_MAX 100.0

void wheel_equilibrium_start(const WheelEquilibrium *e, double W, double i, WheelNumerics *num)
{
    double th = e->theta1;
    num->theta1_guess = th > 0.0 && th < theta1_max ? th : NAN;
    num->wr_slope = e->slope;
    if (isnan(num->theta1_guess) || !(e->slope > 0.2 && e->slope < 50.0)) return;
    if (W != e->W || i != e->i) {
        double du = (W != e->W ? log(W / e->W) / e->slope : 0.0) + e->dslip * (i - e->i);
        if (fabs(du) <= WR_START_MAX) num->theta1_guess = th * exp(du);   /* (WR7) */
    }
}

void wheel_equilibrium_keep(WheelEquilibrium *e, const WheelTangential *t, double W)
{
    double th = t->theta1, di = t->i - e->i;
    if ((t->status & (PHYS_INVALID | PHYS_WHEEL_LIFTED | PHYS_SINKAGE_LIMIT))
        || !(th > 0.0 && th < theta1_max && W > 0.0)) {
        e->theta1 = th > 0.0 && th < theta1_max ? th : 0.0;
        e->i = t->i;
        e->W = 0.0;   /* not an equilibrium: no du/di is measured against it */
        e->slope = e->dslip = 0.0;
        return;
    }
    if (e->theta1 > 0.0 && e->W == W && fabs(di) >= WR_DSLIP_MIN_DI) {
        double d = log(th / e->theta1) / di;   /* (WR7): du/di at fixed W */
        if (fabs(d) <= WR_DSLIP_MAX) e->dslip = d;
    }
    e->theta1 = th;
    e->i = t->i;
    e->W = W;
    e->slope = t->wr_slope;
}
