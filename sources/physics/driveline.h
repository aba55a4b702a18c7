/* Driveline: axle speeds from the nominal speed and the front-wheel lead (eq. (25)), and the
 * open differential of each axle (eqs. (26)-(30)), docs/model.md section 5.
 * Plain C, no FMI types, no allocation, no I/O.
 *
 * The differential solve works in u = V_c,l / (2 V_c,axle), the left wheel's share of the
 * axle's circumferential speed; eq. (26) gives the right wheel 1 - u. The legal domain
 * "both wheels turn forward", 0 < V_c,l < 2 V_c,axle, is 0 < u < 1; it is narrowed to the
 * part where both slips stay within [WS_SLIP_MIN, WS_SLIP_MAX] of wheel_soil.h. Left and
 * right slips follow from u by eqs. (27)-(30):
 *     i_l = 1 - V_f,l / (2 V_c,axle u),   i_r = 1 - V_f,r / (2 V_c,axle (1 - u)).
 * Both the thrust and the torque difference (left - right) rise with u.
 */
#ifndef DRIVELINE_H
#define DRIVELINE_H

#include "wheel_soil.h"

enum { DIFF_EQUAL_THRUST = 1, DIFF_EQUAL_TORQUE = 2 };   /* docs/variables.md driveline.differential */

/* driveline_axle_slips returns the PHYS_* bits of status.h (0 = all well): PHYS_FALLBACK
 * (no equal-thrust root on the legal domain: equal torque used), PHYS_NO_DIFF_ROOT (not even
 * equal torque has a root: the domain end with the smaller torque difference), PHYS_SLIP_SATURATED
 * (a slip at the edge of its legal range: domain end, wheel slip clamp, or an axle that does
 * not turn), PHYS_NOT_DRIVEN (axle circumferential speed <= 0: wheels locked), PHYS_DIFF_JUMP
 * (a sign change across a jump of the wheel law refused as a root, docs/vehicle_motion.md),
 * PHYS_AGAINST_ROTATION (a wheel travels against its rotation: kinematic slip above 1, taken
 * at the law's spin-in-place limit i = 1; or a locked wheel dragged backward, mirrored). */

/* Root acceptance (docs/vehicle_motion.md, "Differential"): a bracketed root u is accepted only
 * when the residual there is at most DL_ROOT_TOL_W times the mean wheel load of the axle
 * (thrust rule, [N]) or times the mean load and the radius (torque rule, [N m]); for a solve
 * tolerance tol above DL_DEFAULT_TOL the bound is widened to 100 tol W. A sign change
 * across a discontinuity of the wheel law fails this test and is never taken as a root. */
#define DL_ROOT_TOL_W 1e-6

/* Circumferential speed of the axle at a straight run, eq. (25): the rear axle turns at
 * REV_r = v_n / (2 pi r_r), the front at REV_f = kappa v_n / (2 pi r_f), so
 * V_c,rear = 2 pi r_r REV_r = v_n and V_c,front = 2 pi r_f REV_f = kappa v_n. */
typedef struct AxleSpeeds {
    double rev_front, rev_rear;   /* REV_f, REV_r [1/s] */
    double vc_front, vc_rear;     /* 2 pi r REV [m/s] */
} AxleSpeeds;

void driveline_axle_speeds(double v_n, double lead_ratio, double r_front, double r_rear,
                           AxleSpeeds *out);

/* Result of one axle's differential solve. */
typedef struct AxleSlips {
    double i_l, i_r;      /* slips of the left and right wheel [1], within the wheel's range */
    double vc_l, vc_r;    /* circumferential speeds r omega_t [m/s], eqs. (27)-(29) */
    double u;             /* V_c,l / (2 V_c,axle) */
    double residual;      /* H_l - H_r (or T_l - T_r under equal torque) at the solution */
    int rule;             /* DIFF_EQUAL_THRUST or DIFF_EQUAL_TORQUE: the rule actually used */
    int against[2];       /* left, right: a locked wheel (axle not turning) dragged backward
                             (V_f < 0). Its forces are the law's at slip i (= WS_SLIP_MIN) for
                             its mirror image x -> -x, a locked wheel sliding forward: thrust,
                             resistance, torque change sign (tractor.c). A turning wheel that
                             travels against its rotation (slip 1 - V_f / V_c above 1) is not
                             mirrored: its slip is WS_SLIP_MAX, the spin-in-place limit */
    int evals;            /* wheel_tangential calls spent */
    int status;           /* PHYS_* bits */
    /* the tangential parts of the solve's last trial (left, right): when their slips equal
     * i_l and i_r, wheel_forces_finish gives the wheel forces without a new tangential pass
     * (the fast path of wheel_soil.h) */
    int have_tangential;
    WheelTangential tangential[2];
    /* their node stresses (wheel_soil.h, WheelNodeStress; n = 0: none), for the lateral pass */
    WheelNodeStress stress[2];
} AxleSlips;

/* The warm start of one axle's solve, carried from one solve to the next: the caller keeps it
 * (i_l = NaN, slope = 0, prefer_torque = 0, eq all 0: none) and driveline_axle_slips updates it. */
typedef struct DiffWarmStart {
    double i_l;          /* left slip of the last solve (NaN: none) */
    double slope;        /* slope of the residual in u the last solve found (<= 0: none): the
                            first secant step of the next solve */
    int prefer_torque;   /* the last solve needed the equal-torque fallback: the thrust rule
                            is first checked at the domain ends only */
    WheelEquilibrium eq[2]; /* the last solve's last trial, left and right (theta1 0: none):
                            where the first trials' sinkage solves start when the passes
                            solve the equilibrium at their slip
                            (wheel_solves_equilibrium_at_slip; each later trial's from the
                            last one's, by wheel_equilibrium_start); under the other laws
                            neither read nor written */
} DiffWarmStart;

/* Default relative tolerance of the slip solve: a slip is accepted when the residual is below
 * tol (|X_l| + |X_r|) or the bracket on u is narrower than tol / 100. */
#define DL_DEFAULT_TOL 1e-8

/* Numerics of the solve (NULL: the defaults), for accuracy studies. */
typedef struct DiffNumerics {
    double tol;          /* relative tolerance (<= 0 or NaN: DL_DEFAULT_TOL) */
} DiffNumerics;

/* One axle's differential problem: the wheels of the axle on their soil (both sides have the
 * same tire; the right wheel may stand on another soil, soil_right), the left and right
 * contacts cl, cr (computed once per load with wheel_contact, each on its wheel's soil), the
 * wheel-centre velocities along the wheel planes vf_l, vf_r (eq. (24)), the axle
 * circumferential speed vc_axle (eq. (25)) and the rule: DIFF_EQUAL_THRUST (the paper; falls
 * back to equal torque when no thrust root exists, PHYS_FALLBACK) or DIFF_EQUAL_TORQUE. */
typedef struct AxleProblem {
    WheelSoil wheel;      /* the left wheel on its soil, and the right one unless soil_right */
    const WheelContact *cl, *cr;
    double vf_l, vf_r;    /* [m/s] */
    double vc_axle;       /* [m/s] */
    int rule;
    const SoilParams *soil_right; /* the right wheel's soil (a soil map: docs/soil_map.md);
                             NULL: wheel.soil, both wheels on one soil. Trusted as wheel is
                             (wheel.trusted: checked by the caller for this tire) */
} AxleProblem;

/* Solves one axle's open differential (eqs. (26)-(30)) for the problem ax. num: the
 * tolerance (NULL: DL_DEFAULT_TOL). warm: the last solve's slip, residual slope and rule,
 * updated for the next solve (NULL: a cold start, nothing kept); what the tractor passes.
 * From a warm start the solve takes secant steps with the last slope and brackets (Brent)
 * once the residual changes sign.
 * The steps, in the order of docs/vehicle_motion.md section 1: an axle that does not turn
 * (not driven), both sides alike (symmetric: u = 1/2), the legal domain of u, the start point,
 * the solve by the rule with its root acceptance (DL_ROOT_TOL_W).
 * Always fills *out with finite values; returns the PHYS_* bits. */
int driveline_axle_slips(const AxleProblem *ax, const DiffNumerics *num, DiffWarmStart *warm,
                         AxleSlips *out);

#endif
