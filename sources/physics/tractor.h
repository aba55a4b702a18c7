/* The 4WD-4WS tractor of Itoh, Oida & Yamazaki (1999): kinematics of each wheel (eq. (24)),
 * normal loads with load transfer and hitch force (docs/model.md section 7), equations of motion
 * (1)-(3), (35), path, initial values (31)-(33) and the Runge-Kutta-Gill time step (section 8).
 * Plain C, no FMI types, no allocation, no I/O, no written globals: all data lives in the
 * caller's structs, which are POD (no pointers) and may be copied or serialized verbatim.
 *
 * Signs as docs/model.md section 1: vehicle axes x forward, y left, origin at the CG; omega > 0
 * counter-clockwise; beta > 0 when the CG velocity points left of x; steer angles delta > 0
 * clockwise; a left turn has steering wheel angle < 0, every delta < 0, omega > 0.
 */
#ifndef TRACTOR_H
#define TRACTOR_H

#include <stdint.h>

#include "soil.h"
#include "wheel_soil.h"
#include "steering.h"
#include "driveline.h"
#include "terrain.h"

enum { TIRE_FL = 0, TIRE_FR = 1, TIRE_RL = 2, TIRE_RR = 3, TIRE_COUNT = 4 };

/* Time schemes (docs/variables.md / modelDescription.xml solver.scheme). */
enum {
    TRACTOR_SCHEME_PAPER = 1,      /* tire slips, side slip angles and forces computed once at
                                      the start of each step and held through it (the paper) */
    TRACTOR_SCHEME_CONSISTENT = 2  /* forces re-evaluated at every Runge-Kutta stage */
};

/* Start states (initialState): the paper's steady start of eqs. (31)-(33), straight ahead at
 * the nominal speed, or at rest. */
enum {
    TRACTOR_START_PAPER = 1,
    TRACTOR_START_STRAIGHT = 2,
    TRACTOR_START_REST = 3
};

#define TRACTOR_GRAVITY 9.80665     /* [m/s^2] standard gravity */
#define TRACTOR_V_MIN 0.01          /* [m/s] below this CG speed beta is frozen (eq. (35) is
                                       singular at V = 0) and wheel side slip fades out */
#define TRACTOR_VN_STOP 1e-6        /* [m/s] |nominal speed| below this is taken as 0: the axles
                                       do not turn, and below TRACTOR_V_MIN the locked wheels
                                       hold the tractor at rest up to their locked-wheel
                                       capacity, beyond it it slides (tractor.c, standstill) */
#define TRACTOR_V_RUT 0.1           /* [m/s] regularisation speed of the rolling (compaction)
                                       resistance: below this wheel travel speed R is scaled by
                                       V_f / TRACTOR_V_RUT, so it passes through 0 at V_f = 0
                                       (docs/vehicle_motion.md, "Standstill and V = 0") */
#define TRACTOR_RADIUS_MAX 1.0e6    /* [m] turning radius reported when omega ~ 0 */
#define TRACTOR_SUBSTEPS_MAX 64     /* most sub-steps the paper scheme splits a step into when
                                       its local rate rho says h rho > 1 (docs/vehicle_motion.md,
                                       "Step stability") */
#define TRACTOR_RATE_MAX 1.0e7      /* [1/s] largest local rate rho a state holds (measured
                                       rates beyond it are taken as it: every step of 6.4 us or
                                       more then takes TRACTOR_SUBSTEPS_MAX sub-steps anyway) */
#define TRACTOR_STEPS_MAX 9007199254740992LL  /* 2^53: the step counter stops there (exact in
                                       a double, far below the 64-bit limit) */

/* Status: the PHYS_* bits of status.h (0 = all well). Returned by tractor_init/step/advance/
 * outputs and reported in TractorOutputs.status: the tractor's own (PHYS_LOW_SPEED,
 * PHYS_BAD_INPUT, PHYS_BAD_PARAMS, PHYS_INVALID for a rejected step, PHYS_WHEEL_LIFTED for a
 * load rule) ORed with those of the steering, wheel and differential calls, the rear axle's
 * PHYS_FALLBACK moved to PHYS_FALLBACK_REAR. status_new has the bits that were not set in the
 * previous call, so a caller that logs status_new logs each episode once. */

/* All parameters of docs/variables.md, SI units (angles in rad). */
typedef struct TractorParams {
    int steering_mode;          /* steeringMode: STEER_TWO_WHEEL = 1, STEER_FOUR_WHEEL = 2 */
    double mass;                /* vehicle.mass m [kg] */
    double yaw_inertia;         /* vehicle.yawInertia I [kg m^2] */
    double wheelbase;           /* vehicle.wheelbase L [m] */
    double cg_ratio;            /* vehicle.cgRatio rho_cg = l_f / L [1], in (0, 1) */
    double cg_height;           /* vehicle.cgHeight h [m] */
    double tread_front;         /* vehicle.treadFront t_f [m] */
    double tread_rear;          /* vehicle.treadRear t_r [m] */
    double roll_share_front;    /* vehicle.rollShareFront lambda_f [1], 0 = pivoted front axle */
    double pto_offset;          /* vehicle.ptoOffset l_pto [m], behind the CG */
    double hitch_offset;        /* hitch.offset l_h [m], behind the CG */
    double hitch_height;        /* hitch.height h_h [m] */
    double front_radius;        /* tire.front.radius r_f [m] */
    double front_width;         /* tire.front.width b_f [m] */
    double rear_radius;         /* tire.rear.radius r_r [m] */
    double rear_width;          /* tire.rear.width b_r [m] */
    int tire_model;             /* tire.model: TIRE_RIGID (the paper) or TIRE_PNEUMATIC */
    double front_inflation;     /* tire.front.inflationPressure p_i [Pa] */
    double front_carcass;       /* tire.front.carcassPressure p_c [Pa] */
    double rear_inflation;      /* tire.rear.inflationPressure p_i [Pa] */
    double rear_carcass;        /* tire.rear.carcassPressure p_c [Pa] */
    double lead_ratio;          /* driveline.leadRatio kappa [1] */
    int differential;           /* driveline.differential: DIFF_EQUAL_THRUST, DIFF_EQUAL_TORQUE */
    double steering_ratio;      /* steering.ratio N_s [1] */
    double rear_gain;           /* steering.rearGain k_r [1] */
    double phase_change_angle;  /* steering.phaseChangeAngle theta_c [rad] */
    double steering_lock;       /* steering.lock [rad] */
    SoilParams soil;            /* soil.* */
    WheelOptions wheel;         /* wheel.*: the wheel-soil law options */
    double step_size;           /* solver.stepSize [s]: largest step of tractor_advance */
    int scheme;                 /* solver.scheme: TRACTOR_SCHEME_PAPER, _CONSISTENT */
    int initial_state;          /* initialState: TRACTOR_START_PAPER, _STRAIGHT, _REST */
    TerrainParams terrain;      /* terrain.*, soil.reload*: the terrain memory's parameters
                                   (terrain.h; checked by terrain_check, not tractor_validate:
                                   the tractor's equations do not read them, the memory does) */
    /* numerics, not in the FMU interface (accuracy studies, scripts/bench.py): */
    int quadrature_nodes;       /* Gauss-Legendre nodes per contact segment, 0 = default rule */
    double slip_tolerance;      /* relative tolerance of the slip solves, 0 = DL_DEFAULT_TOL */
} TractorParams;

typedef struct TractorInputs {
    double steering_wheel_angle; /* theta_sw [rad], < 0 turns left */
    double nominal_speed;        /* v_n [m/s], theoretical forward speed (eq. (25)); < 0 is the
                                    reverse gear (docs/vehicle_motion.md) */
    double hitch_force_x;        /* implement force on the tractor at the hitch, vehicle x [N] */
    double hitch_force_y;        /* ... vehicle y [N] */
} TractorInputs;

/* One tire, as evaluated (also the outputs tire.<w>.*). */
typedef struct TireOutputs {
    double steer_angle;         /* delta [rad] */
    double side_slip_angle;     /* alpha [rad], eq. (24) */
    double slip;                /* i [1] */
    double normal_load;         /* W [N] (0 when lifted off) */
    double thrust;              /* H [N] */
    double rolling_resistance;  /* R [N], <= 0 */
    double tractive_force;      /* F = H + R [N] */
    double lateral_force;       /* S [N], positive to the left of the wheel plane */
    double sinkage;             /* Z [m] */
    double entry_angle;         /* theta1 [rad] */
    double exit_angle;          /* theta2 [rad] */
    double transition_angle;    /* theta0 [rad] (= theta1 when i >= 0) */
    double torque;              /* wheel torque [N m] */
    double long_velocity;       /* V_f: wheel-centre velocity along the wheel plane [m/s] */
    double circ_speed;          /* V_c = r omega_t [m/s] */
    double rut_depth;           /* terrain memory: mean rut surface under the tyre's footprint,
                                   (TM3) of terrain.h [m]; 0 without terrain memory */
    double trafficked_fraction; /* terrain memory: share of the footprint on trafficked soil
                                   [1]; 0 without terrain memory */
    int status;                 /* PHYS_* bits of this wheel (wheel_soil.h, status.h) */
    double deflection;          /* pneumatic tyre deflection [m] (0 for the rigid wheel; tire.h) */
    double contact_length;      /* contact length r (theta1 - theta2) [m] */
    double mean_ground_pressure; /* W / (b contact length) [Pa] */
} TireOutputs;

/* A complete force evaluation at one state (kept in the state as a cache, see below). */
typedef struct TractorEval {
    TireOutputs tire[TIRE_COUNT];
    double force_x, force_y, moment_z;   /* sums of eqs. (1)-(3), hitch included [N, N m] */
    unsigned status;                     /* PHYS_* bits */
    int evals;                           /* wheel_tangential calls of the solves */
    int stuck;                           /* 1: at rest held by the locked wheels (stick state,
                                            docs/vehicle_motion.md, "Standstill and V = 0") */
} TractorEval;

/* What tractor_configure derives from the parameters, once per parameter set: the wheel
 * positions (section 1), the tire sizes and the steering set-up (section 4). */
typedef struct TractorGeometry {
    double lf, lr;               /* CG to front / rear axle, l_f = rho_cg L, l_r = L - l_f */
    double x[TIRE_COUNT], y[TIRE_COUNT]; /* wheel-centre positions (section 1) */
    WheelGeom wheel[2];          /* front, rear tire */
    SteeringParams steer;
} TractorGeometry;

/* The tractor: everything that evolves, and its configuration (the parameters and what is
 * derived from them, set by tractor_configure). POD, no pointers: copy it to save/restore the
 * tractor (the FMU state). */
typedef struct TractorState {
    double V;                   /* CG speed [m/s], signed: the CG velocity is V (cos beta,
                                   sin beta) in vehicle axes, so V < 0 (reverse, or dragged
                                   backward) moves along beta + pi (docs/vehicle_motion.md) */
    double beta;                /* CG side slip angle [rad] */
    double omega;               /* yaw rate [rad/s] */
    double X, Y;                /* CG position, ground axes [m] */
    double psi;                 /* heading [rad] */
    double ax, ay;              /* CG accelerations of the last step, vehicle axes [m/s^2]:
                                   the load transfer of the next evaluation (section 7) */
    double slip_guess[2];       /* left slips of the last solve, front and rear (warm start) */
    double slip_slope[2];       /* residual slopes of the last solve (warm start; 0: none) */
    double theta1_guess[TIRE_COUNT]; /* entry angles of the last evaluation (warm start of the
                                   sinkage solves; 0: none) */
    int fallback_last[2];       /* the last solve of front/rear used the equal-torque fallback */
    WheelEquilibrium slip_equilibrium[TIRE_COUNT]; /* under wheel.stressModel = wongReece
                                   without slip sinkage the vertical equilibria of the last
                                   solves' last trials, where the next slip-dependent sinkage
                                   solves start (warm start, wheel_soil.h); under the other
                                   laws none (all 0) */
    unsigned status;            /* PHYS_* bits of the last call */
    unsigned status_seen;       /* PHYS_* bits of every call since tractor_init */
    long long steps;            /* steps taken since tractor_init (long long, not long: the
                                   same state layout, so serialized FMU states, on win64) */
    /* cache: the evaluation at the current state, valid while the inputs and the state below
     * still hold (saves the start-of-step evaluation after an output evaluation); dropped by
     * tractor_configure, so it never outlives the parameters it was computed with */
    int cache_valid;
    double cache_key_inputs[4];
    double cache_key_state[5];
    TractorEval cache;
    /* step stability of the paper scheme (docs/vehicle_motion.md, "Step stability"): the
     * state (V, beta, omega) and its derivatives at the last step start, and the local rate
     * rho = |f(y_n) - f(y_(n-1))| / |y_n - y_(n-1)| [1/s] they give (0: none measured) */
    int rate_valid;
    double rate_y[3], rate_f[3], rate_inputs[4];
    double stiffness;
    /* the configuration (last, so the dynamics above start the state): written only by
     * tractor_configure / tractor_restore, kept by tractor_init */
    int configured;             /* 1 while `params` passed tractor_validate and `geometry` is
                                   derived from them; 0: every call returns PHYS_BAD_PARAMS */
    TractorParams params;       /* the parameters every call uses */
    TractorGeometry geometry;   /* derived from params */
    /* the steer angles of the last steering wheel angle steer_key (its exact bits), valid
     * while steer_valid: the steering set-up of `geometry` and that input give them, so
     * tractor_configure drops them and tractor_restore derives them again from the key with
     * the set-up it derives again (a restored state never brings angles of its own) */
    int steer_valid;
    double steer_key;
    SteerAngles steer;
    double steer_sin[TIRE_COUNT], steer_cos[TIRE_COUNT];   /* sin, cos of steer.delta */
} TractorState;

typedef struct TractorOutputs {
    double speed;               /* V [m/s] */
    double side_slip_angle;     /* beta [rad] */
    double yaw_rate;            /* omega [rad/s] */
    double turning_radius;      /* RAD = V / |omega| [m], TRACTOR_RADIUS_MAX when omega ~ 0 */
    double turning_centre_x;    /* x_c = -V sin(beta) / omega [m], vehicle axes, eqs. (36)-(37) */
    double turning_centre_y;    /* y_c =  V cos(beta) / omega [m] */
    double acceleration_x;      /* a_x = F_x / m [m/s^2], vehicle axes */
    double acceleration_y;      /* a_y = F_y / m [m/s^2] */
    double position_x, position_y; /* CG, ground axes [m] */
    double heading;             /* psi [rad] */
    double pto_x, pto_y;        /* PTO shaft end (l_pto behind the CG), ground axes [m] */
    double hitch_velocity_x;    /* hitch point velocity, vehicle axes [m/s] */
    double hitch_velocity_y;
    double speed_dot;           /* dV/dt [m/s^2], eq. (35), at the reported state */
    double side_slip_angle_dot; /* dbeta/dt [rad/s] */
    double yaw_rate_dot;        /* domega/dt [rad/s^2] */
    double force_x, force_y, moment_z; /* force sums of eqs. (1)-(3), hitch included */
    TireOutputs tire[TIRE_COUNT];
    int soil_index[TIRE_COUNT]; /* soil map (soil_map.h): the index of the set under each
                                   wheel, 1 ... its sets; 0: the tractor's own soil
                                   (params.soil), always without a map */
    unsigned status;            /* PHYS_* bits of this call */
    unsigned status_new;        /* bits of this call not set in the previous call */
    int wheel_evals;            /* wheel_tangential calls of the solves in this call */
} TractorOutputs;

/* docs/variables.md defaults (every byte of *p written: padding zeroed, so a configured
 * state serializes to the same bytes however often it is configured). */
void tractor_default(TractorParams *p);

/* NULL when p is consistent, else a reason (static string) naming the parameter. */
const char *tractor_validate(const TractorParams *p);

/* Parameters and derived state (docs/development.md, "Parameters and derived state").
 *
 * The state owns its parameters. tractor_configure is the one call that takes new ones: it
 * validates them (tractor_validate), stores a copy in st->params, derives st->geometry (the
 * wheel positions and the steering set-up) once, and drops every result computed with other
 * parameters (the evaluation cache). tractor_init/step/advance/outputs then use only what
 * was configured; nothing is re-derived or re-checked per call. Call it whenever any
 * parameter changes, before or after tractor_init (a tunable parameter between steps keeps
 * the dynamic state). On failure it returns the reason, the state is left unconfigured
 * (every call returns PHYS_BAD_PARAMS with the state kept) until a configure succeeds.
 * Only the configuration and the cache flags (the evaluation's, the steer angles') are
 * written: a never-initialized st is fine (then tractor_init). */
const char *tractor_configure(TractorState *st, const TractorParams *p);

/* A state from outside (a saved copy, a deserialized FMU state), with the parameters it was
 * computed with, given again by the caller: its configuration is not trusted, so p is
 * validated, stored and derived again exactly as tractor_configure does, but the dynamic
 * state and its evaluation cache are kept (they belong to these parameters; a state whose
 * parameters changed goes through tractor_configure); the kept steer angles are derived
 * again from their key. NULL, or the reason (unconfigured). */
const char *tractor_restore(TractorState *st, const TractorParams *p);

/* Initial state of the configured tractor by params.initial_state: TRACTOR_START_PAPER,
 * eqs. (31)-(33): V = v_n, beta, omega from the virtual wheels without side slip;
 * TRACTOR_START_STRAIGHT: V = v_n, beta = omega = 0; TRACTOR_START_REST: V = beta = omega = 0; X = Y = psi = 0; static loads for the first evaluation.
 * The configuration is kept, everything else reset. Fills *out (may be NULL). */
unsigned tractor_init(TractorState *st, const TractorInputs *in, TractorOutputs *out);

/* One Runge-Kutta-Gill step of length h of eqs. (35) and the path (scheme st->params.scheme).
 * *out (may be NULL) is filled at the state after the step.
 *
 * The step, as in the paper (section 8):
 *   1. E0 = the force evaluation at the step start: wheel kinematics (24) from (V, beta,
 *      omega), normal loads (section 7) from the accelerations (ax, ay) of the last step,
 *      the differential slip solves (25)-(30), the wheel forces, their sums F_x, F_y, M_z.
 *   2. Runge-Kutta-Gill on y = (V, beta, omega, X, Y, psi): scheme paper holds E0's F_x,
 *      F_y, M_z through all four stages (the trigonometry of (35) and the path still follow
 *      the stage values); scheme consistent re-evaluates the forces at stages 2-4 (loads
 *      still from the last step's accelerations).
 *   3. (ax, ay) := (F_x, F_y) / m of E0, which is a_x = dV/dt cos(beta) - V (dbeta/dt +
 *      omega) sin(beta), a_y likewise, by eqs. (1)-(2): the loads of the next step.
 * The output evaluation at the new state uses those (ax, ay), so it is exactly the next
 * step's E0; it is kept in the state and reused while the inputs are unchanged (and until
 * tractor_configure), so outputs every step cost no extra evaluation. */
unsigned tractor_step(TractorState *st, const TractorInputs *in, double h, TractorOutputs *out);

/* Advances by H in steps of at most hmax (hmax <= 0: st->params.step_size), the last one
 * shorter; outputs (may be NULL) at the end. H <= 0 only evaluates the outputs. */
unsigned tractor_advance(TractorState *st, const TractorInputs *in, double H, double hmax,
                         TractorOutputs *out);

/* tractor_advance with a bound on its work: it stops after the first step of hmax at which
 * the work done so far exceeds work_max, where work is (the wheel_tangential calls of the
 * solves + the steps and sub-steps taken) * eval_cost. *done is the time advanced: H when the
 * run completed (then *out is filled as tractor_advance fills it), else a multiple of hmax
 * below H, the state part-way and *out untouched: the caller puts back its copy of the state
 * (the FMU discards the step). Deterministic: the same state, inputs and H stop at the same
 * step, so a run of any H up to *done repeats the steps that fitted. */
unsigned tractor_advance_bounded(TractorState *st, const TractorInputs *in, double H,
                                 double hmax, double eval_cost, double work_max, double *done,
                                 TractorOutputs *out);

/* Outputs at the current state and inputs, without advancing. */
unsigned tractor_outputs(TractorState *st, const TractorInputs *in, TractorOutputs *out);

/* Terrain memory (terrain.h, docs/terrain_memory.md): tractor_advance_bounded and
 * tractor_outputs on a field that remembers. Each wheel's contact reads the memory ahead of
 * it ((TM4) of terrain.h) and each step's passage is written into it ((TM5)). terrain NULL:
 * exactly tractor_advance_bounded / tractor_outputs. The memory is not part of TractorState:
 * the caller keeps it with the state (save and restore both together). */
struct Terrain;
unsigned tractor_advance_terrain(TractorState *st, struct Terrain *terrain,
                                 const TractorInputs *in, double H, double hmax,
                                 double eval_cost, double work_max, double *done,
                                 TractorOutputs *out);
unsigned tractor_outputs_terrain(TractorState *st, struct Terrain *terrain,
                                 const TractorInputs *in, TractorOutputs *out);

/* Soil that varies over the field (soil_map.h, docs/soil_map.md): tractor_init,
 * tractor_advance_terrain and tractor_outputs_terrain on a soil map. Each wheel stands on the
 * set of the map's cell under its contact point (the ground point of its centre, section 1),
 * chosen at the start of each step and sub-step and held through it (the consistent scheme's
 * stage evaluations too): piecewise constant, a wheel is on a set as soon as its contact point
 * is in one of its cells; outside the grid and on a "-" cell, params.soil. Only which soil
 * each wheel's calls take changes (the two wheels of an axle may stand on different soils:
 * AxleProblem.soil_right); a map whose sets are all params.soil's values gives exactly the
 * results without a map. The map's sets must have passed soil_map_check for the configured
 * tire sizes to skip the wheel calls' per-call guard (else each call checks its soil).
 * map NULL: exactly the calls without a map. The map is not part of TractorState: the caller
 * keeps the same map for a state it restores (the FMU reads it from its fixed soil.map). */
struct SoilMap;
unsigned tractor_init_field(TractorState *st, const struct SoilMap *map,
                            const TractorInputs *in, TractorOutputs *out);
unsigned tractor_advance_field(TractorState *st, struct Terrain *terrain,
                               const struct SoilMap *map, const TractorInputs *in, double H,
                               double hmax, double eval_cost, double work_max, double *done,
                               TractorOutputs *out);
unsigned tractor_outputs_field(TractorState *st, struct Terrain *terrain,
                               const struct SoilMap *map, const TractorInputs *in,
                               TractorOutputs *out);

#endif
