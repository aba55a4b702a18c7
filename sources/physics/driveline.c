/* Driveline: axle speeds (eq. (25)) and the open differential of each axle (eqs. (26)-(30)),
 * docs/model.md section 5. See driveline.h for the unknown u and its domain. */
#include "driveline.h"
#include "numerics.h"

#include <math.h>
#include <stddef.h>

#define DL_TWO_PI 6.283185307179586477
#define DL_U_EDGE 1e-9       /* u stays this far inside (0, 1): both wheels turn forward */
/* Tolerances (DL_DEFAULT_TOL = tol in driveline.h): a point whose residual is below
 * tol (|X_l| + |X_r|) is taken as the root (X thrust or torque), so no bracket is needed when
 * the warm start is already converged; Brent stops at a bracket of tol / 100 on u (slip about
 * 2e-10 near i = 0 for the default). */
#define DL_U_TOL_PER_TOL 1e-2
#define DL_MAXIT 60
#define DL_SECANT_STEPS 4    /* secant steps from a warm start before bracketing outward */
#define DL_STEP_WARM 2e-5    /* first bracket half-width around a warm start (slip ~ 4e-5) */
#define DL_STEP_COLD 2e-3    /* ... around the equal-slip guess */
#define DL_GROW 8.0          /* bracket growth per expansion */
#define DL_VC_MIN 1e-6       /* [m/s] below this circumferential speed the axle does not turn */

void driveline_axle_speeds(double v_n, double lead_ratio, double r_front, double r_rear,
                           AxleSpeeds *out)
{
    /* eq. (25): REV_e RAT_r = v_n / (2 pi r_r); the front turns faster by the lead ratio
     * kappa = (RAT_f r_f) / (RAT_r r_r) */
    out->rev_rear = v_n / (DL_TWO_PI * r_rear);
    out->rev_front = lead_ratio * v_n / (DL_TWO_PI * r_front);
    out->vc_rear = DL_TWO_PI * r_rear * out->rev_rear;
    out->vc_front = DL_TWO_PI * r_front * out->rev_front;
}

typedef struct DiffCtx {
    const WheelSoil *w;  /* the left wheel on its soil */
    WheelSoil w_r;       /* the right wheel on its soil (AxleProblem.soil_right) */
    const WheelContact *cl, *cr;
    double vf_l, vf_r;   /* wheel-centre velocities along the wheel planes [m/s] */
    double two_vc;       /* 2 V_c,axle [m/s] */
    int torque;          /* 0: H_l - H_r, 1: T_l - T_r */
    int evals;
    double scale;        /* |X_l| + |X_r| of the last evaluation */
    double res_rel;      /* residual tolerance, relative to scale */
    double u_tol;        /* bracket tolerance on u */
    double bound;        /* root acceptance bound of the thrust rule [N] (DL_ROOT_TOL_W) */
    double lo, hi;       /* the legal domain of u */
    int rule;            /* the rule asked for: DIFF_EQUAL_THRUST or DIFF_EQUAL_TORQUE */
    double slope;        /* the residual's slope in u for the next secant step (<= 0: none) */
    WheelTangential last[2];   /* left and right wheel at the last trial */
    WheelNodeStress stress_last[2];   /* their node stresses (Wong & Reece; n = 0: none) */
    double sign_last[2];       /* their mirror signs (wheel_law_any_direction) */
    double u_last, f_last;     /* u and residual of the last trial (u_last NaN: none) */
    int wr;                    /* wheel.stressModel = wongReece, no slip sinkage: the trials
                                  solve the vertical equilibrium at their slips */
    WheelEquilibrium eq[2];    /* left and right: the last trial's (the first trial's: the
                                  warm start's), where the next sinkage solve starts */
} DiffCtx;

static double clamp_slip(double i)
{
    if (i > WS_SLIP_MAX) return WS_SLIP_MAX;
    if (i < WS_SLIP_MIN) return WS_SLIP_MIN;
    return i;
}

/* eqs. (27)-(28): V_c,l = 2 V_c,axle u, i_l = 1 - V_f,l / V_c,l */
static double slip_left(const DiffCtx *c, double u)
{
    return 1.0 - c->vf_l / (c->two_vc * u);
}

/* eqs. (26), (29)-(30): V_c,r = 2 V_c,axle - V_c,l, i_r = (V_c,r - V_f,r) / V_c,r */
static double slip_right(const DiffCtx *c, double u)
{
    return 1.0 - c->vf_r / (c->two_vc * (1.0 - u));
}

/* The wheel law for any kinematic slip i = 1 - V_f / V_c of a wheel turning forward (V_c > 0),
 * docs/vehicle_motion.md section 2, "One law through V_f = 0".
 * i <= WS_SLIP_MAX: wheel_tangential at i (clamped below at WS_SLIP_MIN).
 * i > WS_SLIP_MAX (V_f < 0: the rim turns forward while the wheel travels backward, e.g. dragged
 * back by a pull, or a reverse-geared wheel still rolling forward): the slip is just above 1
 * (i - 1 = -V_f / V_c), and the shear displacement of the Janosi-Hanamoto law,
 * j = r [(theta1 - theta) - (1 - i)(sin theta1 - sin theta)], is the spin-in-place one plus
 * (i - 1) r (sin theta1 - sin theta): the law is taken at its spin-in-place limit i = 1
 * (WS_SLIP_MAX), continuous with the wheel spinning in place at V_f = 0. The rolling
 * resistance follows the wheel's travel (tractor.c, rut_resistance).
 * *sign is 1 (kept for the caller's frame bookkeeping). Returns the PHYS_* bits
 * (PHYS_SLIP_SATURATED past i = 1). */
static int wheel_law_any_direction(const WheelSoil *w, const WheelContact *c, double i, int wr,
                                   WheelEquilibrium *eq, WheelTangential *t, WheelNodeStress *ns,
                                   double *sign)
{
    WheelNumerics num;
    double il = clamp_slip(i);      /* WS_SLIP_MAX past i = 1 */
    int status;
    num.nodes = 0;                  /* the contact's rule */
    num.theta1_guess = NAN;         /* the other laws: the contact's angle */
    num.wr_slope = 0.0;
    *sign = 1.0;
    /* Wong & Reece: the sinkage solve starts from the last trial's equilibrium, moved to this
     * load and slip (wheel_equilibrium_start), and its equilibrium is kept for the next */
    if (wr) wheel_equilibrium_start(eq, c->W, il, &num);
    status = wheel_tangential_keep(w, c, il, &num, t, ns);
    if (wr) wheel_equilibrium_keep(eq, t, c->W);
    return i > WS_SLIP_MAX ? status | PHYS_SLIP_SATURATED : status;
}

/* The differential's residual, left minus right: thrust (the paper's rule, eq. (26) with
 * H_l = H_r) or torque, each wheel by wheel_law_any_direction (its spin-in-place limit past
 * i = 1). */
static double diff_residual(double u, void *vctx)
{
    DiffCtx *c = (DiffCtx *)vctx;
    double xl, xr;
    /* the sinkage solves of a slip-dependent contact (Wong & Reece) start from the equilibria
     * of the last trial (the first from those of the last solve) */
    c->evals += 2;
    wheel_law_any_direction(c->w, c->cl, slip_left(c, u), c->wr, &c->eq[0], &c->last[0],
                            &c->stress_last[0], &c->sign_last[0]);
    wheel_law_any_direction(&c->w_r, c->cr, slip_right(c, u), c->wr, &c->eq[1], &c->last[1],
                            &c->stress_last[1], &c->sign_last[1]);
    if (c->torque) {
        xl = c->sign_last[0] * c->last[0].T;
        xr = c->sign_last[1] * c->last[1].T;
    } else {
        xl = c->sign_last[0] * c->last[0].H;
        xr = c->sign_last[1] * c->last[1].H;
    }
    c->scale = fabs(xl) + fabs(xr);
    c->u_last = u;
    c->f_last = xl - xr;
    return xl - xr;
}

/* Root acceptance of eq. (26)'s rule (driveline.h, DL_ROOT_TOL_W; docs/vehicle_motion.md
 * section 1): is the residual at u small enough to be a
 * root, or is u only where the residual jumps across zero? Re-evaluates only when u was not
 * the last trial. */
static int true_root(DiffCtx *c, double u, double bound)
{
    double f = c->u_last == u ? c->f_last : diff_residual(u, c);
    return fabs(f) <= bound;
}

static int same_sign(double a, double b)
{
    return (a > 0.0) == (b > 0.0);
}

/* Root of the rising residual on the legal domain [c->lo, c->hi], starting at u0: step away
 * from u0 towards the root by d, 8 d, 64 d, ... until the sign changes (or a domain end is
 * reached), then Brent on the last bracket. Returns 0 with the root in *u, or 1 when the
 * residual keeps its sign up to the end it points to (no root; *u is that end, where
 * |residual| is least). */
static int solve_rising(DiffCtx *c, double u0, double d, double *u)
{
    double lo = c->lo, hi = c->hi;
    double f0 = diff_residual(u0, c), a = u0, fa = f0;
    double dir = f0 > 0.0 ? -1.0 : 1.0;

    if (fabs(f0) <= c->res_rel * c->scale) { *u = u0; return 0; }
    if (isnan(f0)) { *u = u0; return 1; }
    for (;;) {
        double b = u0 + dir * d, fb;
        int at_end = 0;
        if (b <= lo) { b = lo; at_end = 1; }
        if (b >= hi) { b = hi; at_end = 1; }
        fb = diff_residual(b, c);
        if (fb == 0.0 || !same_sign(fb, f0)) {
            RootBracket br = {diff_residual, c, a, b, fa, fb};
            root_brent(&br, c->u_tol, DL_MAXIT, u);
            return 0;   /* maxit (code 2) still leaves the best estimate in a tight bracket */
        }
        if (at_end || isnan(fb)) { *u = b; return 1; }
        a = b; fa = fb;
        d *= DL_GROW;
    }
}

/* Root of the rising residual near a warm start u0, by safeguarded secant steps (docs/model.md
 * section 5 asks for a bracketing finder because H jumps at i = 0: the bracketing is kept).
 * The first step uses the slope the last solve left (c->slope > 0), else a probe at u0 +- d;
 * then secant steps through the last two points. A point with a residual below the tolerance
 * is the root. Once the sign has changed, Brent takes the bracket (it closes on a jump as well);
 * a step that would leave the domain, a slope that is not positive, or DL_SECANT_STEPS steps
 * without a sign change hand over to solve_rising from the last point. On return c->slope is
 * the latest secant slope (the next solve's first step). Returns as solve_rising. */
/* The next secant point from x0: along the slope s when it is usable, else a probe of d. */
static double secant_next(double s, double x0, double f0, double d)
{
    if (isfinite(s) && s > 0.0) return x0 - f0 / s;
    return x0 + (f0 > 0.0 ? -d : d);   /* no slope yet: probe towards the root */
}

/* The slope to carry over: s when it is a usable (finite, positive) slope, else the old one. */
static double usable_slope(double s, double old)
{
    return isfinite(s) && s > 0.0 ? s : old;
}

static int solve_secant(DiffCtx *c, double u0, double d, double *u)
{
    double lo = c->lo, hi = c->hi, *slope = &c->slope;
    double x0 = u0, f0 = diff_residual(u0, c), s = *slope, ftol;
    int k;

    if (isnan(f0)) { *u = u0; return 1; }
    ftol = c->res_rel * c->scale;
    if (fabs(f0) <= ftol) { *u = u0; return 0; }
    for (k = 0; k < DL_SECANT_STEPS; ++k) {
        double x1 = secant_next(s, x0, f0, d), f1;
        if (!(x1 > lo && x1 < hi)) break;     /* leave the domain ends to solve_rising */
        f1 = diff_residual(x1, c);
        if (isnan(f1)) break;
        if (fabs(f1) <= c->res_rel * c->scale) {
            if (x1 != x0 && (f1 - f0) / (x1 - x0) > 0.0) s = (f1 - f0) / (x1 - x0);
            *slope = s;
            *u = x1;
            return 0;
        }
        if (x1 != x0) s = (f1 - f0) / (x1 - x0);
        if (!same_sign(f0, f1)) {
            *slope = s > 0.0 ? s : *slope;
            RootBracket br = x0 < x1 ? (RootBracket){diff_residual, c, x0, x1, f0, f1}
                                     : (RootBracket){diff_residual, c, x1, x0, f1, f0};
            root_brent_ftol(&br, c->u_tol, ftol, DL_MAXIT, u);
            return 0;
        }
        x0 = x1;
        f0 = f1;
    }
    *slope = usable_slope(s, *slope);
    return solve_rising(c, x0, d, u);
}

/* Does the residual change sign on [lo, hi] at all? Two evaluations at the ends. */
static int has_root(DiffCtx *c, double lo, double hi, double *flo, double *fhi)
{
    *flo = diff_residual(lo, c);
    *fhi = diff_residual(hi, c);
    return *flo <= 0.0 && *fhi >= 0.0;
}

/* A locked wheel (V_c = 0) slides: i = WS_SLIP_MIN when V_f != 0 (a wheel dragged backward
 * is the mirror image of one dragged forward: *against = 1), 0 at rest. */
static double slip_of_locked_wheel(double vf, int *against)
{
    *against = vf < 0.0;
    return vf != 0.0 ? WS_SLIP_MIN : 0.0;
}

/* The solve's data for one call: the wheels, the velocities (NaN/Inf taken as 0), the numerics
 * and, for the root acceptance of driveline.h (DL_ROOT_TOL_W), the bound on |H_l - H_r| [N]
 * (the torque rule's is this times the radius, [N m]). */
static void diff_setup(DiffCtx *c, const AxleProblem *ax, double tol)
{
    const WheelContact *cl = ax->cl, *cr = ax->cr;
    c->w = &ax->wheel; c->cl = cl; c->cr = cr;
    c->w_r = ax->wheel;
    if (ax->soil_right) c->w_r.soil = ax->soil_right;
    c->vf_l = isfinite(ax->vf_l) ? ax->vf_l : 0.0;
    c->vf_r = isfinite(ax->vf_r) ? ax->vf_r : 0.0;
    c->two_vc = 2.0 * ax->vc_axle;
    c->rule = ax->rule == DIFF_EQUAL_TORQUE ? DIFF_EQUAL_TORQUE : DIFF_EQUAL_THRUST;
    c->torque = 0;
    c->evals = 0;
    c->scale = 0.0;
    c->res_rel = tol;
    c->u_tol = tol * DL_U_TOL_PER_TOL;
    c->bound = fmax(DL_ROOT_TOL_W, 100.0 * tol) * 0.5 * (cl->W + cr->W);
    c->u_last = NAN;
    c->f_last = NAN;
    c->wr = wheel_solves_equilibrium_at_slip(ax->wheel.options);
}

/* Not driven: the axle does not turn (v_n = 0), both wheels are locked and dragged along.
 * out->against marks a wheel dragged backward; the status of a locked axle has never carried
 * PHYS_AGAINST_ROTATION for it (kept so: results and logs unchanged). */
static int axle_not_driven(const DiffCtx *c, AxleSlips *out)
{
    int status = PHYS_NOT_DRIVEN;
    out->i_l = slip_of_locked_wheel(c->vf_l, &out->against[0]);
    out->i_r = slip_of_locked_wheel(c->vf_r, &out->against[1]);
    out->vc_l = out->vc_r = 0.0;
    out->u = 0.5;
    out->evals = 0;
    if (out->i_l != 0.0 || out->i_r != 0.0) status |= PHYS_SLIP_SATURATED;
    return status;
}

/* Symmetric: both sides alike (straight ahead, one soil); the bound on vf keeps the slip >=
 * WS_SLIP_MIN. */
static int axle_is_symmetric(const DiffCtx *c)
{
    return c->vf_l == c->vf_r && c->cl->W == c->cr->W && c->cl->Z == c->cr->Z
        && c->w->soil == c->w_r.soil
        && c->vf_l < c->two_vc * (1.0 - WS_SLIP_MIN) * 0.5;
}

/* By symmetry u = 1/2 under either rule, exactly, and left and right keep identical slips (no
 * solver rounding to break symmetry): eqs. (27)-(30) at V_c,l = V_c,r = V_c,axle. */
static int axle_symmetric(const DiffCtx *c, double vc_axle, AxleSlips *out)
{
    double i_kin = 1.0 - c->vf_l / vc_axle;
    int status;
    out->i_l = out->i_r = clamp_slip(i_kin);
    out->u = 0.5;
    out->vc_l = out->vc_r = vc_axle;
    out->evals = 0;
    status = out->i_l == i_kin ? PHYS_OK : PHYS_SLIP_SATURATED;
    /* dragged backward against the rotation: the spin-in-place limit i = 1 (clamp_slip) */
    if (i_kin > WS_SLIP_MAX) status |= PHYS_AGAINST_ROTATION;
    return status;
}

/* The legal domain: 0 < u < 1 and both slips >= WS_SLIP_MIN (eqs. (27)-(30) solved for u).
 * Returns 0 when it is empty (both wheels dragged faster than the axle can follow). */
static int legal_domain(DiffCtx *c)
{
    c->lo = DL_U_EDGE;
    c->hi = 1.0 - DL_U_EDGE;
    if (c->vf_l > 0.0) c->lo = fmax(c->lo, c->vf_l / (c->two_vc * (1.0 - WS_SLIP_MIN)));
    if (c->vf_r > 0.0) c->hi = fmin(c->hi, 1.0 - c->vf_r / (c->two_vc * (1.0 - WS_SLIP_MIN)));
    return c->lo < c->hi;
}

/* The start point: the last solve's left slip (eq. (28) solved for u), else equal slips on both
 * sides; *d the first bracket half-width. */
static double start_point(const DiffCtx *c, double i_l_guess, double *d)
{
    if (isfinite(i_l_guess) && i_l_guess < 1.0 && c->vf_l > 0.0) {
        *d = DL_STEP_WARM;
        return c->vf_l / (c->two_vc * (1.0 - i_l_guess));
    }
    *d = DL_STEP_COLD;
    return (c->vf_l > 0.0 && c->vf_r > 0.0) ? c->vf_l / (c->vf_l + c->vf_r) : 0.5;
}

/* Solve by equal thrust, the paper's rule H_l = H_r (eq. (26)): from the warm start, or, when
 * the last solve needed the fallback, at the domain ends first. Root acceptance (true_root):
 * a sign change across a jump of H is refused. Returns PHYS_FALLBACK (with PHYS_DIFF_JUMP when
 * a jump was refused) when there is no root: the caller solves by equal torque. */
static int solve_equal_thrust(DiffCtx *c, double u0, double d, int prefer_torque, double *u)
{
    int none;
    if (prefer_torque) {
        double flo, fhi;
        none = !has_root(c, c->lo, c->hi, &flo, &fhi);
        RootBracket br = {diff_residual, c, c->lo, c->hi, flo, fhi};
        if (!none) root_brent(&br, c->u_tol, DL_MAXIT, u);
    } else {
        none = solve_secant(c, u0, d, u);
    }
    if (none) return PHYS_FALLBACK;
    if (!true_root(c, *u, c->bound)) return PHYS_FALLBACK | PHYS_DIFF_JUMP;   /* a jump of H */
    return PHYS_OK;
}

/* Solve by equal torque T_l = T_r (asked for, or the fallback). No root: the domain end with
 * the smaller torque difference; a jump of T that fails the root acceptance is kept. */
static int solve_equal_torque(DiffCtx *c, double u0, double d, double *u)
{
    c->torque = 1;
    if (solve_secant(c, u0, d, u))
        return PHYS_NO_DIFF_ROOT | PHYS_SLIP_SATURATED;
    if (!true_root(c, *u, c->bound * c->w->geom->r)) return PHYS_NO_DIFF_ROOT | PHYS_DIFF_JUMP;
    return PHYS_OK;
}

/* Solve on the legal domain by the asked rule (out->rule = c->rule), with the thrust rule's
 * fallback; fills out->rule (the rule used) and out->residual. */
static int solve_on_domain(DiffCtx *c, const DiffWarmStart *w, double u0, double d, double *u,
                           AxleSlips *out)
{
    int status = PHYS_OK;
    u0 = fmin(fmax(u0, c->lo), c->hi);
    if (out->rule == DIFF_EQUAL_THRUST) {
        status |= solve_equal_thrust(c, u0, d, w->prefer_torque, u);
        if (status & PHYS_FALLBACK) out->rule = DIFF_EQUAL_TORQUE;
    }
    if (out->rule == DIFF_EQUAL_TORQUE) {
        /* the slope carried over is the torque residual's only if the last solve used it */
        if (!(w->prefer_torque || c->rule == DIFF_EQUAL_TORQUE)) c->slope = 0.0;
        status |= solve_equal_torque(c, u0, d, u);
    }
    out->residual = c->u_last == *u ? c->f_last : diff_residual(*u, c);
    return status;
}

/* The slips of the solution u (eqs. (27)-(30)), clamped to the wheel's range [WS_SLIP_MIN,
 * WS_SLIP_MAX] (i > 1, a wheel travelling against its rotation: the spin-in-place limit), and
 * the last trial's tangential parts (the fast path). */
static int axle_result(const DiffCtx *c, double u, int status, AxleSlips *out)
{
    double il = slip_left(c, u), ir = slip_right(c, u);
    if (il != clamp_slip(il) || ir != clamp_slip(ir)) status |= PHYS_SLIP_SATURATED;
    /* a wheel travelling against its rotation (i > 1) keeps its own frame: the law's
     * spin-in-place limit i = 1 (wheel_law_any_direction) */
    if (il > WS_SLIP_MAX || ir > WS_SLIP_MAX) status |= PHYS_AGAINST_ROTATION;
    out->i_l = clamp_slip(il);
    out->i_r = clamp_slip(ir);
    out->u = u;
    out->vc_l = c->two_vc * u;
    out->vc_r = c->two_vc * (1.0 - u);
    out->evals = c->evals;
    if (c->evals > 0) {
        out->have_tangential = 1;
        out->tangential[0] = c->last[0];
        out->tangential[1] = c->last[1];
        wheel_node_stress_copy(&out->stress[0], &c->stress_last[0]);
        wheel_node_stress_copy(&out->stress[1], &c->stress_last[1]);
    }
    return status;
}

/* Domain, start point, solve and result of a driven, asymmetric axle. */
static int axle_solve(DiffCtx *c, DiffWarmStart *w, AxleSlips *out)
{
    double d, u;
    double u0 = start_point(c, w->i_l, &d);
    int status;
    c->slope = w->slope;
    if (legal_domain(c)) {
        status = solve_on_domain(c, w, u0, d, &u, out);
    } else {
        u = fmin(fmax(u0, DL_U_EDGE), 1.0 - DL_U_EDGE);
        status = PHYS_SLIP_SATURATED;
    }
    w->slope = c->slope;
    return axle_result(c, u, status, out);
}

int driveline_axle_slips(const AxleProblem *ax, const DiffNumerics *num, DiffWarmStart *warm,
                         AxleSlips *out)
{
    DiffCtx c;
    static const DiffWarmStart none = {NAN, 0.0, 0, {WHEEL_EQUILIBRIUM_NONE,
                                                     WHEEL_EQUILIBRIUM_NONE}};
    DiffWarmStart cold, *w = warm;
    double vc_axle = ax->vc_axle;
    int status;

    if (!w) {   /* a cold start: nothing kept */
        cold = none;
        w = &cold;
    }
    diff_setup(&c, ax, num && num->tol > 0.0 ? num->tol : DL_DEFAULT_TOL);
    out->have_tangential = 0;
    out->stress[0].n = out->stress[1].n = 0;
    out->against[0] = out->against[1] = 0;
    out->residual = 0.0;
    out->rule = c.rule;

    if (!(vc_axle > DL_VC_MIN)) status = axle_not_driven(&c, out);
    else if (axle_is_symmetric(&c)) status = axle_symmetric(&c, vc_axle, out);
    else {
        if (c.wr) {
            c.eq[0] = w->eq[0];
            c.eq[1] = w->eq[1];
        }
        status = axle_solve(&c, w, out);
        if (c.wr && out->have_tangential) {
            w->eq[0] = c.eq[0];
            w->eq[1] = c.eq[1];
        }
    }
    out->status = status;
    w->i_l = out->i_l;
    w->prefer_torque = (status & PHYS_FALLBACK) != 0;
    return status;
}
