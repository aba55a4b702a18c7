/* One rigid wheel on soil: the Wong-Reece stress model of docs/model.md section 6, eqs. (4)-(23).
 * Plain C, no FMI types, no allocation, no I/O: the same functions serve the Tractor4WS FMU,
 * the RigidWheelSoil FMU, the benchmarks and the tests.
 *
 * Angles are measured from bottom dead centre, positive towards the entry (front):
 * theta2 (exit, < 0) <= theta0 (transition) <= theta1 (entry, > 0).
 * Forces: thrust H and tractive force F = H + R forward positive, rolling resistance R <= 0,
 * lateral force S positive to the left of the wheel plane (so S opposes the side slip alpha).
 */
#ifndef WHEEL_SOIL_H
#define WHEEL_SOIL_H

#include "soil.h"
#include "status.h"

/* The functions below return the PHYS_* bits of status.h (0 = all well): PHYS_WHEEL_LIFTED
 * (W <= 0: all forces zero), PHYS_SINKAGE_LIMIT (Z held just below r), PHYS_SLIP_SATURATED
 * (slip clamped to [WS_SLIP_MIN, WS_SLIP_MAX]), PHYS_ALPHA_CLAMPED (|alpha| beyond
 * WS_ALPHA_MAX), PHYS_INVALID (NaN/Inf or non-physical geometry, soil or contact: zero
 * forces). The caller decides what to log. */

#define WS_SLIP_MAX   1.0      /* i = 1: wheel spins without advancing */
#define WS_SLIP_MIN (-50.0)    /* wheel nearly locked while pushed along */
#define WS_ALPHA_MAX 1.5707963267948966 /* 90 deg, a wheel sliding sideways: tan(alpha) of the
                                           double nearest pi/2 is 1.6e16, finite, and the
                                           lateral shear is fully mobilised there */

/* The tyre (tire.model; tire.h, docs/pneumatic_tire.md). */
enum { TIRE_RIGID = 1,       /* the paper's rigid wheel (also tire_model = 0, unset) */
       TIRE_PNEUMATIC = 2 }; /* flattens where the rigid wheel would exert more than p_i + p_c */

typedef struct WheelGeom {
    double r;   /* radius [m] (the pneumatic tyre's unloaded radius) */
    double b;   /* width [m] */
    int tire_model;  /* tire.model: TIRE_RIGID (or 0) or TIRE_PNEUMATIC */
    double p_i;      /* tire.inflationPressure [Pa] (pneumatic only) */
    double p_c;      /* tire.carcassPressure [Pa] (pneumatic only) */
} WheelGeom;

/* The wheel-soil law options (the wheel.* variables; docs/wheel_soil_laws.md). */
enum { SLIP_LAW_CONTINUOUS = 1,   /* eq. (6)'s shear displacement for every slip */
       SLIP_LAW_PAPER = 2 };      /* eq. (6) for i >= 0, eqs. (7)-(10) for i < 0 */
enum { STRESS_PAPER = 1,          /* parabola of eq. (5), static sinkage of eqs. (22)-(23) */
       STRESS_WONG_REECE = 2 };   /* Wong & Reece 1967 stresses, sinkage from equilibrium */
enum { SLIP_SINKAGE_NONE = 1, SLIP_SINKAGE_LYASKO = 2 };
enum { COMBINED_SLIP_PAPER = 1,      /* eqs. (13)-(14): tangential and lateral shear mobilised
                                        independently, each by its own displacement */
       COMBINED_SLIP_RESULTANT = 2 }; /* (CS1)-(CS2) of docs/wheel_soil_laws.md: one shear
                                        stress along the resultant displacement (j_t, j_l) */
enum { BRAKED_PART_I = 1,   /* wongReece at i < 0: Part I's theta_m = (c1 + c2 i) theta1 and the
                               slip law in force */
       BRAKED_PART_II = 2 }; /* wongReece at i < 0: Wong & Reece 1967 Part II (towed and braked
                               wheels), (WR5)-(WR6): theta_m = theta0 of eq. (7), shear of
                               eqs. (8)-(10) */

typedef struct WheelOptions {
    int slip_law;        /* wheel.slipLaw: SLIP_LAW_CONTINUOUS (default) or SLIP_LAW_PAPER */
    int stress_model;    /* wheel.stressModel: STRESS_PAPER (default) or STRESS_WONG_REECE */
    double c1, c2;       /* wheel.maxStressC1, C2: Wong & Reece's angle of maximum stress
                            theta_m = (c1 + c2 i) theta1 */
    int slip_sinkage;    /* wheel.slipSinkage: SLIP_SINKAGE_NONE (default) or _LYASKO */
    int combined_slip;   /* wheel.combinedSlip: COMBINED_SLIP_PAPER (default) or _RESULTANT */
    int braked_stress;   /* wheel.brakedStress: BRAKED_PART_I (default) or BRAKED_PART_II */
} WheelOptions;

/* The defaults of docs/variables.md: continuous slip law, paper stresses, no slip sinkage,
 * c1 = 0.43, c2 = 0.32 (Wong & Reece 1967), the paper's independent combined slip. */
void wheel_options_default(WheelOptions *o);

/* NULL when the options are usable, else the reason (a static string naming the wheel.*
 * variable): known choices, 0 <= c1, 0 <= c2, c1 + c2 < 1 (theta_m below theta1 at every
 * slip <= 1). Part of every wheel_soil.h call's guard, with soil_check_params (soil.h). */
const char *wheel_options_check(const WheelOptions *o);

/* The options as text for a message ("wheel.slipLaw = 1, ..."); writes at most size bytes,
 * always terminated; returns buf. */
char *wheel_options_describe(const WheelOptions *o, char *buf, size_t size);
#define WHEEL_OPTIONS_DESCRIBE_SIZE 256   /* bytes that hold any options' text */

/* One wheel on its soil: what every wheel_soil.h call reads besides the load, the slip and
 * the contact. Three pointers, so a caller with one soil and two tire sizes (the tractor)
 * builds it per call without copies. */
typedef struct WheelSoil {
    const WheelGeom *geom;        /* tire.* */
    const SoilParams *soil;       /* soil.* */
    const WheelOptions *options;  /* wheel.* */
    int trusted;                  /* 1: the caller has validated these three as a whole (soil_check
                                     for this tire size, wheel_options_check, r and b finite and
                                     positive: tractor_configure) and they have not changed
                                     since, so the calls skip their per-call guard of them;
                                     0: every call checks them (the O(1) part) */
} WheelSoil;

/* The contact patch for one normal load: depends on W, not on slip, so a slip solve computes
 * it once (eqs. (22)-(23) and the angles of section 6.2). Under wheel.stressModel = wongReece
 * it is the equilibrium contact at zero slip (from wheel_contact_deferred: the static contact,
 * wr_deferred = 1); under wongReece or wheel.slipSinkage the contact
 * at a slip (Z, theta1, theta2 of WheelTangential / WheelForces) differs from it, and this one
 * is the start of its solve. */
typedef struct WheelContact {
    double W;        /* normal load the patch carries [N] */
    double Z;        /* sinkage [m] */
    double theta1;   /* entry angle [rad] */
    double theta2;   /* exit angle [rad], theta1 (1 - 2 a_w) */
    int nodes;       /* Gauss-Legendre nodes per segment the force functions use on this
                        contact (0: the default rule); WheelNumerics.nodes */
    double sin_theta1;  /* sin(theta1), and tan(phi) of the soil it was computed for: */
    double tan_phi;     /* what every force pass on this contact needs */
    int status;      /* PHYS_* bits */
    double wr_slope; /* wheel.stressModel = wongReece: d ln W / d ln theta1 of the vertical
                        equilibrium near theta1 (the sinkage solve's secant slope; the slip
                        solves start from it), else 0 */
    double r_e;      /* pneumatic tyre flattened (tire.h, (T4)): the radius of the substitute
                        circle the angles and Z are on; 0: the wheel's own circle */
    int wr_deferred; /* wheel.stressModel = wongReece, from wheel_contact_deferred: 1 when
                        theta1 is eq. (23)'s static contact, not the zero-slip equilibrium
                        (every force pass then solves the equilibrium at its slip, i = 0
                        included); else 0 */
} WheelContact;

typedef struct WheelForces {
    double Z;        /* sinkage at this slip [m] (= the contact's under paper + no slip sinkage) */
    double theta1;   /* entry angle at this slip [rad] */
    double theta2;   /* exit angle at this slip [rad] */
    double theta0;   /* transition angle [rad] (= theta1 when i >= 0, and always under the
                        continuous slip law: no transition construction) */
    double a;        /* constant of the parabolic radial stress, eq. (5) [Pa/rad^2]; under
                        wongReece the factor on its stress (1 but for slip sinkage) */
    double W;        /* normal load recomputed from the stress integrals, eqs. (15)-(16) [N] */
    double H;        /* thrust, eqs. (17)-(18) [N] */
    double R;        /* rolling resistance, eqs. (19)-(20) [N], <= 0 */
    double F;        /* tractive force H + R [N] */
    double S;        /* lateral force, eq. (21) [N] */
    double T;        /* wheel torque r^2 b int(tau) [N m] */
    int status;      /* PHYS_* bits */
} WheelForces;

/* Numerics of one call (NULL: the defaults). For accuracy studies and warm starts; the result
 * does not depend on theta1_guess or wr_slope beyond the sinkage solve's tolerance. */
typedef struct WheelNumerics {
    int nodes;            /* Gauss-Legendre nodes per contact segment (<= 0: the default rule;
                             for wheel_forces / wheel_tangential: the contact's rule) */
    double theta1_guess;  /* the entry angle of a previous contact of the same wheel, where
                             the sinkage solve starts (NaN or <= 0: none): wheel_contact's, and
                             under wongReece the equilibrium solve at the slip of wheel_forces /
                             wheel_tangential (a nearby slip's entry angle, or the prediction of
                             wheel_equilibrium_start) */
    double wr_slope;      /* under wongReece, for the equilibrium solve at a slip: d ln W /
                             d ln theta1 of the vertical equilibrium near theta1_guess (the
                             solve's first secant step; outside (0.2, 50), 0 or NaN: none, the
                             contact's) */
} WheelNumerics;

/* Operation 1, the contact: sinkage and angles for load W (eqs. (22)-(23)). Always fills *c
 * with finite values; the force functions integrate this contact with num->nodes nodes per
 * segment. Returns the PHYS_* bits (status.h; also in c->status). */
int wheel_contact(const WheelSoil *w, double W, const WheelNumerics *num, WheelContact *c);

/* wheel_contact for a caller that reads the contact only through the force functions (the
 * tractor): under wheel.stressModel = wongReece with wheel.slipSinkage = none and a rigid
 * contact it leaves out the vertical equilibrium at zero slip (c->wr_deferred = 1, theta1 the
 * static contact's, the start of each slip's equilibrium solve when no nearer warm start is
 * given), since the force functions solve the equilibrium at their own slip anyway; otherwise
 * wheel_contact itself. The forces agree with wheel_contact's within the equilibrium solve's
 * tolerance (its start differs); c's Z and theta1 are then not the wheel's sinkage. */
int wheel_contact_deferred(const WheelSoil *w, double W, const WheelNumerics *num,
                           WheelContact *c);

/* Operation 2, the forces: all of them for slip i and side slip angle alpha [rad] on a computed
 * contact. Always fills *f with finite values; returns the PHYS_* bits (also in f->status, with
 * c->status). It is wheel_tangential followed by wheel_forces_finish. */
int wheel_forces(const WheelSoil *w, const WheelContact *c, double i, double alpha,
                 const WheelNumerics *num, WheelForces *f);

/* The fast path: operation 2 in its two passes, for a caller that evaluates many slips and
 * needs the lateral force only at the last one. Used by the differential solve
 * (driveline.c: every trial slip needs only H or T, i.e. wheel_tangential; the solve keeps the
 * tangential parts of its last trial in AxleSlips) and by the tractor (tractor.c: the final
 * forces of each wheel are wheel_forces_finish on that last trial when its slip is the
 * solution, so a solve pays the lateral integral once, not per trial; docs/performance.md).
 * wheel_forces(w, c, i, alpha, num, f) is identical to wheel_tangential(w, c, i, num, &t)
 * then wheel_forces_finish(w, c, &t, alpha, f). */

/* The tangential part of a force evaluation: everything but the lateral force S (eqs. (15)-(20)
 * and the torque) for one slip on one contact. Read-only for callers; filled with finite
 * values always. */
typedef struct WheelTangential {
    double i;        /* the slip it is for, after the clamp to [WS_SLIP_MIN, WS_SLIP_MAX] */
    double Z, theta1, theta2;       /* the contact at this slip, as in WheelForces */
    double theta0, a, W, H, R, T;   /* as in WheelForces */
    double wr_slope; /* wheel.stressModel = wongReece, a pass that solved the vertical
                        equilibrium at its slip: d ln W / d ln theta1 there (the solve's last
                        secant slope); 0: none (another law, or the bracketing solve) */
    int nodes;       /* Gauss-Legendre nodes per segment used */
    int status;      /* PHYS_* bits (contact and slip) */
} WheelTangential;

/* A vertical equilibrium of a wheel under wheel.stressModel = wongReece (a tangential pass at
 * one slip), kept by its caller to start the next equilibrium solve of the same wheel: the next
 * trial of a slip solve, or the first trial of the next step's (docs/wheel_soil_laws.md,
 * (WR7)). theta1 = 0: none. Only a start: the forces do not depend on it beyond the solve's
 * tolerance. */
typedef struct WheelEquilibrium {
    double theta1;   /* entry angle [rad] (0: none) */
    double i;        /* the slip it is for */
    double W;        /* the load it carries [N] (0: not an equilibrium, a start only) */
    double slope;    /* d ln W / d ln theta1 there, at fixed slip (WheelTangential.wr_slope;
                        0: none) */
    double dslip;    /* d ln theta1 / d i there, at fixed load, from two equilibria at the
                        same load (0: none measured) */
} WheelEquilibrium;
#define WHEEL_EQUILIBRIUM_NONE {0.0, 0.0, 0.0, 0.0, 0.0}

/* Does every force pass at a slip solve the vertical equilibrium there, so that a caller keeps
 * each wheel's WheelEquilibrium for the next (wheel.stressModel = wongReece without slip
 * sinkage, whose sinkage at a slip is explicit)? The differential and the tractor's state ask
 * this one rule. */
static inline int wheel_solves_equilibrium_at_slip(const WheelOptions *o)
{
    return o && o->stress_model == STRESS_WONG_REECE && o->slip_sinkage == SLIP_SINKAGE_NONE;
}

/* The start of the equilibrium solve at load W and slip i from the kept equilibrium e, in
 * num->theta1_guess and num->wr_slope (num->nodes untouched): e's entry angle moved to first
 * order, ln theta1 + ln(W / e.W) / e.slope + e.dslip (i - e.i), when e has a slope and that
 * move is within 0.1; else e's entry angle as it is (NaN when e has none). */
void wheel_equilibrium_start(const WheelEquilibrium *e, double W, double i, WheelNumerics *num);

/* e updated to the equilibrium of the pass t at load W; its dslip measured against e's own
 * when e is an equilibrium of the same load at a slip at least 1e-7 away, else kept. A pass
 * that is not an equilibrium (a refused or lifted wheel, the sinkage limit) keeps its entry
 * angle as the start only (slope and dslip 0). */
void wheel_equilibrium_keep(WheelEquilibrium *e, const WheelTangential *t, double W);

/* Fast path, first pass: the tangential part for slip i (num->nodes <= 0 or num NULL: the
 * contact's rule). Returns the PHYS_* bits. */
int wheel_tangential(const WheelSoil *w, const WheelContact *c, double i,
                     const WheelNumerics *num, WheelTangential *t);

/* Fast path, second pass: all forces from a tangential part t computed on the same contact c,
 * adding the lateral force at side slip alpha (eq. (21)). Under wheel.combinedSlip = resultant
 * with alpha != 0 the tangential part depends on alpha too: this pass then redoes it with the
 * combined shear (one pass over the nodes for W, H, R, T and S), so t's H and T (what a slip
 * solve compared) are the side-slip-free ones and f's the combined ones. */
int wheel_forces_finish(const WheelSoil *w, const WheelContact *c, const WheelTangential *t,
                        double alpha, WheelForces *f);

/* The normal stress of a tangential pass at its quadrature nodes, for the lateral pass of the
 * same contact and slip (wheel.stressModel = wongReece, where the stress is the pressure-sinkage
 * law at each node's depth and costs most of a pass; the lateral pass takes the same nodes, so
 * the same values: its results are bit for bit those it computes itself). n = 0: none (the
 * paper's stresses, a rule with more than WS_NODE_STRESS_MAX nodes in all, a pneumatic tyre's
 * flattened contact, a pass that integrated nothing). Filled by wheel_tangential_keep, read by
 * wheel_forces_finish_keep only when its theta1, i and nodes are those of the WheelTangential
 * it is given. */
#define WS_NODE_STRESS_MAX 48
typedef struct WheelNodeStress {
    int n;                  /* values in sigma (0: none) */
    int nodes;              /* the rule per segment they are for */
    double theta1, i;       /* the contact's entry angle and the slip they are for */
    double sigma[WS_NODE_STRESS_MAX];   /* per unit of the stress factor a, node by node in the
                                           order of the passes (wheel_soil.c) */
} WheelNodeStress;

/* wheel_tangential that also keeps the pass's node stresses in *ns (ns NULL: as
 * wheel_tangential), and wheel_forces_finish that takes them (ns NULL or not matching t: as
 * wheel_forces_finish). The results are those of the plain calls, bit for bit. */
int wheel_tangential_keep(const WheelSoil *w, const WheelContact *c, double i,
                          const WheelNumerics *num, WheelTangential *t, WheelNodeStress *ns);
int wheel_forces_finish_keep(const WheelSoil *w, const WheelContact *c, const WheelTangential *t,
                             const WheelNodeStress *ns, double alpha, WheelForces *f);

/* Copies the header and the n values of src (not the whole array). */
void wheel_node_stress_copy(WheelNodeStress *dst, const WheelNodeStress *src);

/* The shear of the contact against its Mohr-Coulomb capacity, for a check of combined slip
 * (docs/wheel_soil_laws.md, (CS3)): from the forces f of wheel_forces at slip i and side slip
 * alpha on the contact c, one pass over the nodes with f's stress factor:
 *   *Fx = r b int tau_t cos theta  (the longitudinal shear force; H but for H's normal-stress
 *                                   part behind bottom dead centre, eqs. (17)-(18)),
 *   *Fy = r b int tau_l            (the lateral force S, eq. (21)),
 *   *N  = r b int sigma            (the normal force on the rim),
 *   *Q  = r b int (c + sigma tan phi) = c A + N tan phi, A = r b (theta1 - theta2): the
 *         capacity; |(Fx, Fy)| <= Q under wheel.combinedSlip = resultant.
 * All zero for a lifted or refused wheel. Returns f->status. */
int wheel_shear_capacity(const WheelSoil *w, const WheelContact *c, const WheelForces *f,
                         double i, double alpha, double *Fx, double *Fy, double *N, double *Q);

#endif
