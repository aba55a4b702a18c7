/* The tractor: wheel kinematics (eq. (24)), normal loads (docs/model.md section 7), equations of
 * motion (1)-(3), (35), path, initial values (31)-(33) and the Runge-Kutta-Gill step
 * (section 8). See tractor.h for the conventions and the API. */
#include "tractor.h"
#include "numerics.h"
#include "param_rules.h"
#include "soil_map.h"
#include "terrain.h"
#include "tire.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define TR_PI 3.14159265358979323846
#define TR_DEG (TR_PI / 180.0)
#define TR_STEP_REL_TOL 1e-9   /* tractor_advance: a remainder within this of hmax is one step */

/* ------------------------------------------------------------------------------------------
 * Parameters
 */

void tractor_default(TractorParams *p)
{
    memset(p, 0, sizeof *p);   /* padding too: a configured state's bytes are reproducible */
    p->steering_mode = STEER_FOUR_WHEEL;
    p->mass = 1900.0;
    p->yaw_inertia = 1500.0;
    p->wheelbase = 1.70;
    p->cg_ratio = 0.45;
    p->cg_height = 0.70;
    p->tread_front = 1.10;
    p->tread_rear = 1.10;
    p->roll_share_front = 0.0;
    p->pto_offset = 1.35;
    p->hitch_offset = 1.20;
    p->hitch_height = 0.40;
    p->front_radius = 0.40;
    p->front_width = 0.20;
    p->rear_radius = 0.55;
    p->rear_width = 0.28;
    p->tire_model = TIRE_RIGID;
    p->front_inflation = 200e3;   /* docs/pneumatic_tire.md: typical field settings */
    p->front_carcass = 30e3;
    p->rear_inflation = 120e3;
    p->rear_carcass = 30e3;
    p->lead_ratio = 1.02;
    p->differential = DIFF_EQUAL_THRUST;
    p->steering_ratio = 9.0;
    p->rear_gain = 0.25;
    p->phase_change_angle = 200.0 * TR_DEG;
    p->steering_lock = 450.0 * TR_DEG;
    soil_default(&p->soil);
    wheel_options_default(&p->wheel);
    p->step_size = 0.01;
    p->scheme = TRACTOR_SCHEME_PAPER;
    p->initial_state = TRACTOR_START_PAPER;
    terrain_default(&p->terrain);
    p->quadrature_nodes = 0;
    p->slip_tolerance = 0.0;
}

/* A size, mass or ratio that must be positive. Denormal and tiny values pass "> 0" but
 * overflow the equations of motion, so the floor is 1e-6 in SI units (1 mm is 1e-3). */
#define TR_POSITIVE_MIN 1e-6
#define TR_RULE(field, kind, lo, hi, open, why) \
    { offsetof(TractorParams, field), kind, lo, hi, open, why }
#define TR_POSITIVE(field, name) \
    TR_RULE(field, RULE_REAL, TR_POSITIVE_MIN, HUGE_VAL, 0, \
            name " must be positive (>= 1e-6 in SI units)")
#define TR_FINITE(field, name) \
    TR_RULE(field, RULE_REAL, -HUGE_VAL, HUGE_VAL, 0, name " must be finite")

/* The rules of the vehicle, hitch, tires, driveline and steering, in the XML's order. */
static const ParamRule VEHICLE_RULES[] = {
    TR_RULE(steering_mode, RULE_INT, STEER_TWO_WHEEL, STEER_FOUR_WHEEL, 0,
            "steeringMode must be twoWheel (1) or fourWheel (2)"),
    TR_POSITIVE(mass, "vehicle.mass"),
    TR_POSITIVE(yaw_inertia, "vehicle.yawInertia"),
    TR_POSITIVE(wheelbase, "vehicle.wheelbase"),
    TR_RULE(cg_ratio, RULE_REAL, 0.0, 1.0, RULE_LO_OPEN | RULE_HI_OPEN,
            "vehicle.cgRatio must lie in (0, 1)"),
    TR_RULE(cg_height, RULE_REAL, 0.0, HUGE_VAL, 0, "vehicle.cgHeight must be >= 0"),
    TR_POSITIVE(tread_front, "vehicle.treadFront"),
    TR_POSITIVE(tread_rear, "vehicle.treadRear"),
    TR_RULE(roll_share_front, RULE_REAL, 0.0, 1.0, 0,
            "vehicle.rollShareFront must lie in [0, 1]"),
    TR_FINITE(pto_offset, "vehicle.ptoOffset"),
    TR_FINITE(hitch_offset, "hitch.offset"),
    TR_RULE(hitch_height, RULE_REAL, 0.0, HUGE_VAL, 0, "hitch.height must be >= 0"),
    TR_POSITIVE(front_radius, "tire.front.radius"),
    TR_POSITIVE(front_width, "tire.front.width"),
    TR_POSITIVE(rear_radius, "tire.rear.radius"),
    TR_POSITIVE(rear_width, "tire.rear.width"),
    TR_RULE(tire_model, RULE_INT, TIRE_RIGID, TIRE_PNEUMATIC, 0,
            "tire.model must be rigid (1) or pneumatic (2)"),
    TR_RULE(front_inflation, RULE_REAL, 0.0, HUGE_VAL, RULE_LO_OPEN,
            "tire.front.inflationPressure must be > 0 Pa and finite"),
    TR_RULE(front_carcass, RULE_REAL, 0.0, HUGE_VAL, 0,
            "tire.front.carcassPressure must be >= 0 Pa and finite"),
    TR_RULE(rear_inflation, RULE_REAL, 0.0, HUGE_VAL, RULE_LO_OPEN,
            "tire.rear.inflationPressure must be > 0 Pa and finite"),
    TR_RULE(rear_carcass, RULE_REAL, 0.0, HUGE_VAL, 0,
            "tire.rear.carcassPressure must be >= 0 Pa and finite"),
    TR_POSITIVE(lead_ratio, "driveline.leadRatio"),
    TR_RULE(differential, RULE_INT, DIFF_EQUAL_THRUST, DIFF_EQUAL_TORQUE, 0,
            "driveline.differential must be equalThrust (1) or equalTorque (2)"),
    TR_POSITIVE(steering_ratio, "steering.ratio"),
    TR_FINITE(rear_gain, "steering.rearGain"),
    TR_POSITIVE(phase_change_angle, "steering.phaseChangeAngle"),
    TR_POSITIVE(steering_lock, "steering.lock"),
};

/* The rules of the solver, checked after the soil. */
static const ParamRule SOLVER_RULES[] = {
    TR_POSITIVE(step_size, "solver.stepSize"),
    TR_RULE(scheme, RULE_INT, TRACTOR_SCHEME_PAPER, TRACTOR_SCHEME_CONSISTENT, 0,
            "solver.scheme must be paper (1) or consistent (2)"),
    TR_RULE(initial_state, RULE_INT, TRACTOR_START_PAPER, TRACTOR_START_REST, 0,
            "initialState must be paper (1), straight (2) or rest (3)"),
};

#define TR_COUNT(rules) (sizeof rules / sizeof rules[0])

const char *tractor_validate(const TractorParams *p)
{
    const char *why = param_rules_check(p, VEHICLE_RULES, TR_COUNT(VEHICLE_RULES));
    if (why) return why;
    /* the soil must carry both tire sizes (one set of rules, shared with RigidWheelSoil) */
    why = soil_check(&p->soil, p->front_width, p->front_radius);
    if (why) return why;
    why = soil_check(&p->soil, p->rear_width, p->rear_radius);
    if (why) return why;
    why = wheel_options_check(&p->wheel);
    if (why) return why;
    return param_rules_check(p, SOLVER_RULES, TR_COUNT(SOLVER_RULES));
}

/* ------------------------------------------------------------------------------------------
 * Geometry and inputs
 */

typedef TractorGeometry Geometry;

/* The soil each wheel stands on (TIRE_COUNT): &p->soil for every wheel without a soil map;
 * with one, the set of the cell under the wheel's contact point, chosen at the start of each
 * step (soil_refresh) and held through it. trusted: the soil was checked for the wheel's tire
 * (tractor_validate, soil_map_check), so the wheel calls skip their per-call guard. */
typedef struct WheelSoils {
    const SoilParams *soil[TIRE_COUNT];
    int trusted[TIRE_COUNT];
    int index[TIRE_COUNT];       /* the map's set index (soil_map.h), 0: p->soil */
} WheelSoils;

/* What every force evaluation of one call reads: the configuration, the call's (sanitized)
 * inputs and their steer angles (section 4). */
typedef struct EvalCtx {
    const TractorParams *p;
    const Geometry *g;
    const TractorInputs *in;
    const SteerAngles *sa;
    const double *sd, *cd;       /* sin and cos of sa->delta (TractorState.steer_sin, _cos) */
    Terrain *terrain;            /* terrain memory hook: NULL = every wheel on virgin soil */
    TerrainView *view;           /* the memory under each wheel (TIRE_COUNT), with terrain */
    WheelSoils *soils;           /* the soil under each wheel, held through a step */
    const SoilMap *map;          /* soil map hook: NULL = every wheel on p->soil */
} EvalCtx;

/* The motion one evaluation is at: (V, beta, omega), and the accelerations (ax, ay) of the
 * load transfer (section 7). */
typedef struct Motion {
    double V, beta, omega;
    double ax, ay;
} Motion;

/* The configuration's derived data (tractor_configure): section 1's wheel positions, the
 * tire sizes, section 4's steering set-up. */
static void geometry(const TractorParams *p, Geometry *g)
{
    g->lf = p->cg_ratio * p->wheelbase;
    g->lr = p->wheelbase - g->lf;
    g->x[TIRE_FL] = g->lf;  g->y[TIRE_FL] = 0.5 * p->tread_front;
    g->x[TIRE_FR] = g->lf;  g->y[TIRE_FR] = -0.5 * p->tread_front;
    g->x[TIRE_RL] = -g->lr; g->y[TIRE_RL] = 0.5 * p->tread_rear;
    g->x[TIRE_RR] = -g->lr; g->y[TIRE_RR] = -0.5 * p->tread_rear;
    g->wheel[0].r = p->front_radius; g->wheel[0].b = p->front_width;
    g->wheel[1].r = p->rear_radius;  g->wheel[1].b = p->rear_width;
    g->wheel[0].tire_model = g->wheel[1].tire_model = p->tire_model;   /* tire.h */
    g->wheel[0].p_i = p->front_inflation; g->wheel[0].p_c = p->front_carcass;
    g->wheel[1].p_i = p->rear_inflation;  g->wheel[1].p_c = p->rear_carcass;
    g->steer.mode = p->steering_mode;
    g->steer.ratio = p->steering_ratio;
    g->steer.rear_gain = p->rear_gain;
    g->steer.theta_c = p->phase_change_angle;
    g->steer.lock = p->steering_lock;
    g->steer.lf = g->lf;
    g->steer.lr = g->lr;
    g->steer.tf = p->tread_front;
    g->steer.tr = p->tread_rear;
}

static double finite_or_zero(double x, unsigned *status)
{
    if (isfinite(x)) return x;
    *status |= PHYS_BAD_INPUT;
    return 0.0;
}

static unsigned sanitize_inputs(const TractorInputs *in, TractorInputs *out)
{
    unsigned status = 0;
    out->steering_wheel_angle = finite_or_zero(in->steering_wheel_angle, &status);
    out->nominal_speed = finite_or_zero(in->nominal_speed, &status);
    out->hitch_force_x = finite_or_zero(in->hitch_force_x, &status);
    out->hitch_force_y = finite_or_zero(in->hitch_force_y, &status);
    /* v_n < 0 is the reverse gear (docs/vehicle_motion.md) */
    if (fabs(out->nominal_speed) < TRACTOR_VN_STOP) out->nominal_speed = 0.0;
    return status;
}

/* ------------------------------------------------------------------------------------------
 * Section 7: normal loads from the last step's accelerations and the hitch force
 */
/* Lift-off, docs/model.md section 7 with docs/vehicle_motion.md section 3, rule 1: an axle load
 * below 0 is set to 0 and the other axle carries m g (the pitch moment beyond that is not
 * carried: the tractor is on the point of tipping over that axle); a transfer beyond half the axle load is capped there, the
 * inner wheel carries 0 and the outer the whole axle load (the roll moment beyond that is not
 * carried: on the point of tipping sideways). The four loads sum to m g in every case, and
 * each axle's loads to its axle load. Returns 1 when a load was capped. */
static int lift_off(double *Wa, double *Wb, double mg)
{
    if (*Wa < 0.0) { *Wa = 0.0; *Wb = mg; return 1; }
    if (*Wb < 0.0) { *Wb = 0.0; *Wa = mg; return 1; }
    return 0;
}

/* docs/vehicle_motion.md section 3, rule 2: roll transfer dW capped at half the axle load */
static int cap_transfer(double W_axle, double *dW)
{
    double cap = 0.5 * W_axle;
    if (*dW > cap) { *dW = cap; return 1; }
    if (*dW < -cap) { *dW = -cap; return 1; }
    return 0;
}

/* docs/model.md section 7: W of each wheel from the static axle loads, the pitch transfer
 * (m a_x h - F_hx h_h) / L and the roll transfer (m a_y h - F_hy h_h) shared by lambda_f,
 * then the lift-off rule above. */
static int normal_loads(const TractorParams *p, const Geometry *g, const TractorInputs *in,
                        double ax, double ay, double W[TIRE_COUNT])
{
    int lifted;
    double m = p->mass, L = p->wheelbase, h = p->cg_height, hh = p->hitch_height;
    double pitch = m * ax * h - in->hitch_force_x * hh;   /* longitudinal transfer moment */
    double roll = m * ay * h - in->hitch_force_y * hh;    /* lateral transfer moment */
    double Wf = m * TRACTOR_GRAVITY * g->lr / L - pitch / L;
    double Wr = m * TRACTOR_GRAVITY * g->lf / L + pitch / L;
    double dWf = p->roll_share_front * roll / p->tread_front;
    double dWr = (1.0 - p->roll_share_front) * roll / p->tread_rear;
    /* lift-off: loads >= 0 that still sum to m g (docs/vehicle_motion.md) */
    lifted = lift_off(&Wf, &Wr, m * TRACTOR_GRAVITY);
    lifted |= cap_transfer(Wf, &dWf);
    lifted |= cap_transfer(Wr, &dWr);
    /* taken from the left (inner in a left turn), added to the right; a capped wheel gets
     * exactly 0 and its partner exactly the axle load */
    W[TIRE_FL] = dWf == 0.5 * Wf ? 0.0 : 0.5 * Wf - dWf;
    W[TIRE_FR] = dWf == -0.5 * Wf ? 0.0 : 0.5 * Wf + dWf;
    W[TIRE_RL] = dWr == 0.5 * Wr ? 0.0 : 0.5 * Wr - dWr;
    W[TIRE_RR] = dWr == -0.5 * Wr ? 0.0 : 0.5 * Wr + dWr;
    return lifted;
}

/* ------------------------------------------------------------------------------------------
 * One force evaluation at (V, beta, omega)
 */

/* What one evaluation knows of each wheel before its forces. */
typedef struct WheelWork {
    double W;                    /* normal load (section 7) [N] */
    double delta;                /* steer angle (section 4) [rad] */
    double cd, sd;               /* cos and sin of delta */
    double alpha, alpha_law, vf; /* eq. (24): side slip angle, the wheel law's, V_f */
    WheelContact contact;        /* eqs. (22)-(23) */
    double rut, trafficked;      /* terrain memory under the wheel (0 without it) */
} WheelWork;

/* Kinematics of one wheel, eq. (24) and section 3: wheel-centre velocity
 * v = (V cos(beta) - omega y, V sin(beta) + omega x); V_f and V_l its components along and
 * across (to the left of) the wheel plane (c, s: cos and sin of the steer angle delta); alpha = atan2(v_y, v_x) + delta, taken in
 * (-pi, pi] as atan2(V_l, V_f). Below TRACTOR_V_MIN the direction of a (nearly) resting
 * wheel is meaningless, so alpha fades out linearly with the wheel speed. */
static void wheel_kinematics(const Motion *mo, double cb, double sb, double x, double y,
                             WheelWork *wk)
{
    double V = mo->V, omega = mo->omega, c = wk->cd, s = wk->sd;
    double *alpha = &wk->alpha, *alpha_law = &wk->alpha_law;
    double vx = V * cb - omega * y;       /* cb, sb: cos(beta), sin(beta) */
    double vy = V * sb + omega * x;
    double v_long = vx * c - vy * s;      /* |v| cos(alpha) */
    double v_lat = vx * s + vy * c;       /* |v| sin(alpha), eq. (11) */
    double speed2 = vx * vx + vy * vy;   /* |v|^2: the fade below needs |v| only there */
    wk->vf = v_long;
    *alpha = atan2(v_lat, v_long);
    /* the side slip angle of the forward-travelling mirror image (docs/vehicle_motion.md,
     * "Any direction"): the wheel law's alpha, in [-90, 90] deg */
    *alpha_law = v_long > 0.0 ? *alpha : atan2(v_lat, fabs(v_long));   /* the same call then */
    if (speed2 < TRACTOR_V_MIN * TRACTOR_V_MIN) {
        double speed = hypot(vx, vy);
        *alpha *= speed / TRACTOR_V_MIN;
        *alpha_law *= speed / TRACTOR_V_MIN;
    }
}

/* Warm start carried from one solve to the next. */
typedef struct SlipGuess {
    DiffWarmStart axle[2];       /* front, rear */
    double theta1[TIRE_COUNT];   /* entry angles, for the sinkage solves (0: none) */
} SlipGuess;

/* The slip-dependent sinkage solves' equilibria (DiffWarmStart.eq) exist only where the
 * differential keeps them (wheel_solves_equilibrium_at_slip): the other laws' solves neither
 * read nor keep them. */
static int keeps_equilibria(const TractorState *st)
{
    return wheel_solves_equilibrium_at_slip(&st->params.wheel);
}

static void guess_from_state(const TractorState *st, SlipGuess *g)
{
    int k;
    for (k = 0; k < 2; ++k) {
        g->axle[k].i_l = st->slip_guess[k];
        g->axle[k].slope = st->slip_slope[k];
        g->axle[k].prefer_torque = st->fallback_last[k];
        if (keeps_equilibria(st)) {
            g->axle[k].eq[0] = st->slip_equilibrium[2 * k];
            g->axle[k].eq[1] = st->slip_equilibrium[2 * k + 1];
        }
    }
    for (k = 0; k < TIRE_COUNT; ++k) g->theta1[k] = st->theta1_guess[k];
}

static void guess_to_state(const SlipGuess *g, TractorState *st)
{
    int k;
    for (k = 0; k < 2; ++k) {
        st->slip_guess[k] = g->axle[k].i_l;
        st->slip_slope[k] = g->axle[k].slope;
        st->fallback_last[k] = g->axle[k].prefer_torque;
        if (keeps_equilibria(st)) {
            st->slip_equilibrium[2 * k] = g->axle[k].eq[0];
            st->slip_equilibrium[2 * k + 1] = g->axle[k].eq[1];
        }
    }
    for (k = 0; k < TIRE_COUNT; ++k) st->theta1_guess[k] = g->theta1[k];
}

/* Step 1, kinematics: each wheel's velocity along and across its plane, eq. (24). */
static void eval_kinematics(const EvalCtx *x, const Motion *mo, WheelWork wk[TIRE_COUNT])
{
    int w;
    double cb, sb;
    sincos_libm(mo->beta, &sb, &cb);
    for (w = 0; w < TIRE_COUNT; ++w) {
        wk[w].delta = x->sa->delta[w];
        wk[w].sd = x->sd[w];
        wk[w].cd = x->cd[w];
        wheel_kinematics(mo, cb, sb, x->g->x[w], x->g->y[w], &wk[w]);
    }
}

/* Wheel w's tire (front or rear) of the configuration on the wheel's soil, for the
 * wheel_soil.h calls. */
static WheelSoil wheel_on_soil(const EvalCtx *x, int w)
{
    WheelSoil ws;
    ws.geom = &x->g->wheel[w / 2];
    ws.soil = x->soils->soil[w];
    ws.options = &x->p->wheel;
    /* an evaluation runs only in a configured state: tractor_validate passed (soil_check for
     * both tire sizes, wheel_options_check, the radii and widths), and a soil map's sets were
     * checked for both tire sizes (soil_map_check), so the wheel calls skip their per-call
     * guard */
    ws.trusted = x->soils->trusted[w];
    return ws;
}

/* Wheel w's centre in ground axes for the vehicle at (X, Y) with heading cos c, sin s
 * (section 1): the point the soil map and the terrain memory look up. */
static void wheel_point(const Geometry *g, double X, double Y, double c, double s, int w,
                        double *px, double *py)
{
    *px = X + g->x[w] * c - g->y[w] * s;
    *py = Y + g->x[w] * s + g->y[w] * c;
}

/* Every wheel on the configuration's soil p->soil (no soil map). */
static void soils_uniform(const TractorParams *p, WheelSoils *s)
{
    int w;
    for (w = 0; w < TIRE_COUNT; ++w) {
        s->soil[w] = &p->soil;
        s->trusted[w] = 1;
        s->index[w] = 0;
    }
}

/* Soil map hook (soil_map.h, docs/soil_map.md): the soil of each wheel at the state st, the
 * set of the map's cell under the wheel's contact point (the centre's ground point of
 * wheel_ground, section 1) by (SM1) of soil_map.h; held until the next refresh (the step's
 * start, or the outputs' evaluation after it). A map's sets are trusted when soil_map_check
 * passed them for this configuration's tire sizes, else every wheel call checks them. */
static void soil_refresh(const EvalCtx *x, const TractorState *st)
{
    const SoilMap *m = x->map;
    const Geometry *g = x->g;
    double c, s;
    int w, trusted;
    if (!m) return;
    trusted = soil_map_checked(m, g->wheel[0].b, g->wheel[0].r, g->wheel[1].b, g->wheel[1].r);
    c = cos(st->psi);
    s = sin(st->psi);
    for (w = 0; w < TIRE_COUNT; ++w) {
        double px, py;
        int k;
        wheel_point(g, st->X, st->Y, c, s, w, &px, &py);
        k = soil_map_index(m, px, py);
        x->soils->index[w] = k;
        x->soils->soil[w] = soil_map_soil(m, k, &x->p->soil);
        x->soils->trusted[w] = k == 0 || trusted;
    }
}

/* Terrain memory hook: the contact of wheel w on the memory ahead of it, (TM4) of terrain.h,
 * in the form of wheel_contact's (the force functions integrate it as any contact). */
static void terrain_wheel_contact(const EvalCtx *x, int w, const WheelSoil *ws, double W,
                                  double guess, WheelWork *wk)
{
    const TerrainView *v = &x->view[w];
    WheelContact *c = &wk->contact;
    double th1, th2, Z;
    int limit = terrain_contact(x->terrain, v, ws->soil, ws->geom->r, ws->geom->b, W, guess,
                                &th1, &th2, &Z);
    *c = (WheelContact){ 0 };   /* r_e = 0: the wheel's own circle (on trafficked soil a
                                   pneumatic tyre is taken as rigid); wr_slope = 0: unused */
    c->W = W;
    c->Z = Z;
    c->theta1 = th1;
    c->theta2 = th2;
    c->nodes = x->p->quadrature_nodes > 0 ? x->p->quadrature_nodes : 0;
    c->sin_theta1 = sin(th1);
    c->tan_phi = tan(ws->soil->phi);
    c->status = limit ? PHYS_SINKAGE_LIMIT : PHYS_OK;
    wk->rut = v->rut;
    wk->trafficked = 1.0 - v->w_virgin;
}

/* Step 2, loads: the normal loads (section 7) and each wheel's contact patch for its load,
 * eqs. (22)-(23), warm-started from the entry angle of the last evaluation. */
static unsigned eval_loads(const EvalCtx *x, const Motion *mo, SlipGuess *guess,
                           WheelWork wk[TIRE_COUNT])
{
    double W[TIRE_COUNT];
    unsigned status = normal_loads(x->p, x->g, x->in, mo->ax, mo->ay, W) ? PHYS_WHEEL_LIFTED : 0u;
    int w;
    for (w = 0; w < TIRE_COUNT; ++w) {
        WheelNumerics num;
        WheelSoil ws = wheel_on_soil(x, w);
        num.nodes = x->p->quadrature_nodes;
        num.theta1_guess = guess->theta1[w];
        num.wr_slope = 0.0;
        wk[w].W = W[w];
        wk[w].rut = wk[w].trafficked = 0.0;
        /* terrain memory hook: a wheel with trafficked soil ahead takes (TM4) of terrain.h */
        if (x->terrain && x->view[w].terms > 0 && W[w] > 0.0
            && x->p->wheel.stress_model == STRESS_PAPER)
            terrain_wheel_contact(x, w, &ws, W[w], num.theta1_guess, &wk[w]);
        else
            wheel_contact_deferred(&ws, W[w], &num, &wk[w].contact);
        guess->theta1[w] = wk[w].contact.theta1;
    }
    return status;
}

/* Step 3, the axle solves: the open differential of axle a (0 front, 1 rear), eqs. (26)-(30),
 * at circumferential speed vc_axle (eq. (25)). Reverse gear (docs/vehicle_motion.md, "Any
 * direction"): the axle is solved as its mirror image x -> -x, which turns forward; slips are
 * the same, thrust, rolling resistance and torque change sign, the lateral force keeps it.
 * The rear axle's PHYS_FALLBACK is reported as PHYS_FALLBACK_REAR (status.h). */
static unsigned eval_axle(const EvalCtx *x, int a, double vc_axle, const WheelWork wk[TIRE_COUNT],
                          DiffWarmStart *warm, AxleSlips *slips)
{
    double sign = vc_axle < 0.0 ? -1.0 : 1.0;
    const WheelWork *l = &wk[2 * a], *r = &wk[2 * a + 1];
    DiffNumerics num;
    AxleProblem ax;
    int ds;
    num.tol = x->p->slip_tolerance;
    ax.wheel = wheel_on_soil(x, 2 * a);
    ax.soil_right = x->soils->soil[2 * a + 1];   /* the same pointer: one soil (driveline.h) */
    ax.cl = &l->contact;
    ax.cr = &r->contact;
    ax.vf_l = sign * l->vf;
    ax.vf_r = sign * r->vf;
    ax.vc_axle = sign * vc_axle;
    ax.rule = x->p->differential;
    ds = driveline_axle_slips(&ax, &num, warm, slips);
    if (a == 1 && (ds & PHYS_FALLBACK)) ds = (ds & ~PHYS_FALLBACK) | PHYS_FALLBACK_REAR;
    return (unsigned)ds;
}

/* The rolling (compaction) resistance R of a wheel travelling at v along its law frame's
 * forward direction (docs/vehicle_motion.md, "Standstill and V = 0", eq. (S1)):
 * R = R_law sat(v / TRACTOR_V_RUT), sat(x) = max(-1, min(1, x)): the rut work per distance
 * (Bekker's compaction resistance) needs travel, so R vanishes at standstill and follows the
 * travel direction continuously through v = 0 (a bounded denominator, as tyre models treat
 * low speed). Above TRACTOR_V_RUT the law's R and F are kept bit for bit. */
static void rut_resistance(double v, WheelForces *f)
{
    double s;
    if (v >= TRACTOR_V_RUT) return;
    s = v <= -TRACTOR_V_RUT ? -1.0 : v / TRACTOR_V_RUT;
    f->R *= s;
    f->F = f->H + f->R;
}

/* Step 4, the wheel forces of wheel side k (0 left, 1 right) of a solved axle: from the solve's
 * last trial when its slip is the solution (the fast path of wheel_soil.h: only the lateral
 * pass is new), else a full wheel_forces. axle_sign: the axle's mirror (step 3). */
static unsigned eval_tire(const WheelSoil *ws, const WheelWork *wk, const AxleSlips *slips, int k,
                          double axle_sign, TireOutputs *t)
{
    WheelForces f;
    double slip = k == 0 ? slips->i_l : slips->i_r;
    const WheelTangential *tg = &slips->tangential[k];
    /* the wheel law's frame: the axle's mirror, and the wheel's own when it travels against
     * its rotation (driveline.c); m = +-1 maps H, R, F, T back */
    double m = slips->against[k] ? -axle_sign : axle_sign;
    int st;
    if (slips->have_tangential && tg->i == slip)   /* the solve's last trial */
        st = wheel_forces_finish_keep(ws, &wk->contact, tg, &slips->stress[k], wk->alpha_law,
                                      &f);
    else
        st = wheel_forces(ws, &wk->contact, slip, wk->alpha_law, NULL, &f);
    if ((st & PHYS_WHEEL_LIFTED) || !(wk->W > 0.0)) {
        st |= PHYS_WHEEL_LIFTED;
        f.H = f.R = f.F = f.S = f.T = 0.0;
    }
    rut_resistance(m * wk->vf, &f);
    t->steer_angle = wk->delta;
    t->side_slip_angle = wk->alpha;
    t->slip = slip;
    t->normal_load = wk->W > 0.0 ? wk->W : 0.0;
    t->thrust = m * f.H;
    t->rolling_resistance = m * f.R;
    t->tractive_force = m * f.F;
    t->lateral_force = f.S;
    t->sinkage = f.Z;            /* the contact at this slip (wheel_soil.h) */
    t->entry_angle = f.theta1;
    t->exit_angle = f.theta2;
    t->transition_angle = f.theta0;
    t->torque = m * f.T;
    t->long_velocity = wk->vf;
    t->circ_speed = axle_sign * (k == 0 ? slips->vc_l : slips->vc_r);
    t->rut_depth = wk->rut;
    t->trafficked_fraction = wk->trafficked;
    t->status = st;
    {   /* the contact as a user sees it (tire.h) */
        TireShape sh;
        tire_shape(ws, &wk->contact, &f, &sh);
        t->deflection = sh.deflection;
        t->contact_length = sh.contact_length;
        t->mean_ground_pressure = sh.mean_ground_pressure;
    }
    return (unsigned)st;
}

/* Step 5, the sums of eqs. (1)-(3): the implement's force at the hitch (section 7) and each
 * wheel's force in vehicle axes with its yaw moment, in wheel order. */
static void eval_sums(const EvalCtx *x, const WheelWork wk[TIRE_COUNT], TractorEval *e)
{
    const TractorParams *p = x->p;
    const Geometry *g = x->g;
    const TractorInputs *in = x->in;
    int w;
    e->force_x = in->hitch_force_x;
    e->force_y = in->hitch_force_y;
    e->moment_z = -p->hitch_offset * in->hitch_force_y;
    for (w = 0; w < TIRE_COUNT; ++w) {
        const TireOutputs *t = &e->tire[w];
        double fx = t->tractive_force * wk[w].cd + t->lateral_force * wk[w].sd;
        double fy = -t->tractive_force * wk[w].sd + t->lateral_force * wk[w].cd;
        e->force_x += fx;
        e->force_y += fy;
        e->moment_z += g->x[w] * fy - g->y[w] * fx;
    }
}

/* Standstill of a tractor whose axles do not turn (v_n = 0) inside the band |V| < TRACTOR_V_MIN
 * (docs/vehicle_motion.md, "Standstill and V = 0", eqs. (S2)-(S4)): Karnopp's stick-slip rule.
 * Each locked wheel resists up to its locked-wheel capacity, the law's sliding resistance at
 * the band edge, C_w = -(H(WS_SLIP_MIN) + R sat(TRACTOR_V_MIN / TRACTOR_V_RUT)) (eq. (S2));
 * C = sum C_w. Stick (eq. (S3)), |F_hx| <= C: the wheels carry the hitch force as reactions
 * shared by capacity (F_w = -F_hx C_w / C along vehicle x, the lateral hitch force shared by
 * load), the sums F_x = F_y = M_z = 0, e->stuck = 1: the tractor stays at rest with zero
 * acceleration. Slip (eq. (S4)), |F_hx| > C: each wheel resists with its capacity against the
 * pull, F_x = F_hx - sgn(F_hx) C, so the tractor moves off continuously from rest. */
static void standstill(const EvalCtx *x, const WheelWork wk[TIRE_COUNT], TractorEval *e)
{
    double C[TIRE_COUNT], Ctot = 0.0, Wtot = 0.0, P = x->in->hitch_force_x;
    double Py = x->in->hitch_force_y, sat = TRACTOR_V_MIN / TRACTOR_V_RUT;
    int w, stick;
    for (w = 0; w < TIRE_COUNT; ++w) {
        WheelSoil ws = wheel_on_soil(x, w);
        WheelForces f;
        C[w] = 0.0;
        if (!(wk[w].W > 0.0)) continue;
        if (wheel_forces(&ws, &wk[w].contact, WS_SLIP_MIN, 0.0, NULL, &f) & PHYS_WHEEL_LIFTED)
            continue;
        C[w] = fmax(0.0, -(f.H + f.R * sat));   /* eq. (S2) */
        Ctot += C[w];
        Wtot += wk[w].W;
    }
    stick = fabs(P) <= Ctot;
    for (w = 0; w < TIRE_COUNT; ++w) {
        TireOutputs *t = &e->tire[w];
        double r = x->g->wheel[w / 2].r;
        /* vehicle-axes force of the wheel, eq. (S3) or (S4) */
        double fx = stick ? (Ctot > 0.0 ? -P * C[w] / Ctot : 0.0) : (P > 0.0 ? -C[w] : C[w]);
        double fy = Wtot > 0.0 ? -Py * wk[w].W / Wtot : 0.0;
        t->tractive_force = fx * wk[w].cd - fy * wk[w].sd + 0.0;   /* + 0.0: no -0 */
        t->lateral_force = fx * wk[w].sd + fy * wk[w].cd + 0.0;
        t->thrust = t->tractive_force;      /* shear reaction; no travel: no rut resistance */
        t->rolling_resistance = 0.0;
        t->torque = r * t->thrust;          /* the locked axle holds the rim */
        if (stick) t->slip = 0.0;
    }
    e->stuck = stick;
    e->force_x = stick ? 0.0 : P - (P > 0.0 ? Ctot : -Ctot);
    e->force_y = 0.0;
    e->moment_z = 0.0;
}

/* One force evaluation at (V, beta, omega) with the loads of the accelerations (ax, ay): the
 * steps of tractor.h's tractor_step, item 1. */
static unsigned evaluate(const EvalCtx *x, const Motion *mo, SlipGuess *guess, TractorEval *e)
{
    const TractorParams *p = x->p;
    WheelWork wk[TIRE_COUNT];
    AxleSpeeds axle;
    unsigned status;
    int a, k;

    eval_kinematics(x, mo, wk);
    status = eval_loads(x, mo, guess, wk);
    driveline_axle_speeds(x->in->nominal_speed, p->lead_ratio, p->front_radius, p->rear_radius,
                          &axle);   /* eq. (25) */
    e->evals = 0;
    for (a = 0; a < 2; ++a) {
        double vc_axle = a == 0 ? axle.vc_front : axle.vc_rear;
        double axle_sign = vc_axle < 0.0 ? -1.0 : 1.0;
        AxleSlips slips;
        status |= eval_axle(x, a, vc_axle, wk, &guess->axle[a], &slips);
        e->evals += slips.evals;
        for (k = 0; k < 2; ++k) {
            WheelSoil ws = wheel_on_soil(x, 2 * a + k);
            status |= eval_tire(&ws, &wk[2 * a + k], &slips, k, axle_sign, &e->tire[2 * a + k]);
        }
    }
    eval_sums(x, wk, e);
    e->stuck = 0;
    if (x->in->nominal_speed == 0.0 && fabs(mo->V) < TRACTOR_V_MIN) standstill(x, wk, e);
    e->status = status;
    return status;
}

/* eq. (35): the equations of motion (1)-(3) solved for the derivatives, with V signed
 * (docs/vehicle_motion.md: V < 0 moves along beta + pi; eq. (35) holds as written).
 * Below |V| = TRACTOR_V_MIN eq. (35) is singular in beta: beta is frozen. A tractor whose
 * axles do not turn (v_n = 0) does not yaw there, and it is at rest while the standstill rule
 * says it sticks (e->stuck, eq. (S3): the slip-based tire model has no static friction of
 * its own). */
static unsigned derivatives(const TractorParams *p, const double y[3], const TractorEval *e,
                            int not_driven, double d[3])
{
    unsigned status = 0;
    double V = y[0], beta = y[1], omega = y[2];
    double Fx = e->force_x, Fy = e->force_y, Mz = e->moment_z;
    double m = p->mass, cb, sb;
    sincos_any(beta, &sb, &cb);
    d[0] = (Fx * cb + Fy * sb) / m;
    d[2] = Mz / p->yaw_inertia;
    if (fabs(V) >= TRACTOR_V_MIN) {
        d[1] = (-Fx * sb + Fy * cb) / (m * V) - omega;
    } else {
        d[1] = 0.0;
        status |= PHYS_LOW_SPEED;
        /* locked axles: the yaw is held; at rest within the locked-wheel capacity the tractor
         * sticks (standstill, eq. (S3)), else it slides off along V (eq. (S4)) */
        if (not_driven) d[2] = 0.0;
        if (e->stuck) d[0] = 0.0;
    }
    return status;
}

/* ------------------------------------------------------------------------------------------
 * The evaluation cache and the outputs
 */

static void cache_key(const TractorState *st, const TractorInputs *in, double ki[4],
                      double ks[5])
{
    ki[0] = in->steering_wheel_angle; ki[1] = in->nominal_speed;
    ki[2] = in->hitch_force_x; ki[3] = in->hitch_force_y;
    ks[0] = st->V; ks[1] = st->beta; ks[2] = st->omega; ks[3] = st->ax; ks[4] = st->ay;
}

/* The evaluation at the current state (from the cache when it still holds). */
static const TractorEval *current_eval(const EvalCtx *x, TractorState *st, int *evals)
{
    double ki[4], ks[5];
    SlipGuess guess;
    Motion mo;
    int k, hit = st->cache_valid;

    cache_key(st, x->in, ki, ks);
    for (k = 0; hit && k < 4; ++k) hit = ki[k] == st->cache_key_inputs[k];
    for (k = 0; hit && k < 5; ++k) hit = ks[k] == st->cache_key_state[k];
    if (hit) return &st->cache;

    guess_from_state(st, &guess);
    mo.V = st->V; mo.beta = st->beta; mo.omega = st->omega; mo.ax = st->ax; mo.ay = st->ay;
    evaluate(x, &mo, &guess, &st->cache);
    guess_to_state(&guess, st);
    *evals += st->cache.evals;
    memcpy(st->cache_key_inputs, ki, sizeof ki);
    memcpy(st->cache_key_state, ks, sizeof ks);
    st->cache_valid = 1;
    return &st->cache;
}

static void fill_outputs(const TractorParams *p, const TractorState *st, const TractorEval *e,
                         int not_driven, TractorOutputs *out)
{
    double V = st->V, beta = st->beta, omega = st->omega, d[3];
    double y[3];
    int w;

    out->speed = V;
    out->side_slip_angle = beta;
    out->yaw_rate = omega;
    /* eqs. (36)-(37), which reduce to x_c = -V sin(beta)/omega, y_c = V cos(beta)/omega */
    if (fabs(omega) * TRACTOR_RADIUS_MAX <= fabs(V)) {
        double sgn = omega < 0.0 ? -1.0 : 1.0;
        out->turning_radius = TRACTOR_RADIUS_MAX;
        out->turning_centre_x = -sgn * TRACTOR_RADIUS_MAX * sin(beta);
        out->turning_centre_y = sgn * TRACTOR_RADIUS_MAX * cos(beta);
    } else {
        out->turning_radius = fabs(V) / fabs(omega);
        out->turning_centre_x = -V * sin(beta) / omega;
        out->turning_centre_y = V * cos(beta) / omega;
    }
    /* a = F / m, from eqs. (1)-(2) */
    out->acceleration_x = e->force_x / p->mass;
    out->acceleration_y = e->force_y / p->mass;
    out->position_x = st->X;
    out->position_y = st->Y;
    out->heading = st->psi;
    out->pto_x = st->X - p->pto_offset * cos(st->psi);
    out->pto_y = st->Y - p->pto_offset * sin(st->psi);
    /* eq. (24) at the hitch point (-l_h, 0) */
    out->hitch_velocity_x = V * cos(beta);
    out->hitch_velocity_y = V * sin(beta) - omega * p->hitch_offset;
    y[0] = V; y[1] = beta; y[2] = omega;
    derivatives(p, y, e, not_driven, d);
    out->speed_dot = d[0];
    out->side_slip_angle_dot = d[1];
    out->yaw_rate_dot = d[2];
    out->force_x = e->force_x;
    out->force_y = e->force_y;
    out->moment_z = e->moment_z;
    for (w = 0; w < TIRE_COUNT; ++w) out->tire[w] = e->tire[w];
    for (w = 0; w < TIRE_COUNT; ++w) out->soil_index[w] = 0;   /* a soil map's: its caller */
}

static unsigned finish(TractorState *st, unsigned status, int evals, TractorOutputs *out)
{
    if (out) {
        out->status = status;
        out->status_new = status & ~st->status;
        out->wheel_evals = evals;
    }
    st->status = status;
    st->status_seen |= status;
    return status;
}

/* Outputs when the tractor is not configured: the state as it is, no forces. */
static unsigned refuse(TractorState *st, TractorOutputs *out)
{
    if (out) {
        TractorEval zero;
        TractorParams safe;
        memset(&zero, 0, sizeof zero);
        tractor_default(&safe);   /* finite mass/offsets so the outputs stay finite */
        fill_outputs(&safe, st, &zero, 0, out);
    }
    return finish(st, PHYS_BAD_PARAMS, 0, out);
}

/* ------------------------------------------------------------------------------------------
 * Configuration: the parameters and what is derived from them (tractor.h)
 */

/* The kept steer angles of theta_sw (steering_angles, section 4) and their sin and cos,
 * derived from the configured steering set-up. */
static void steer_derive(TractorState *st, double theta_sw)
{
    int w;
    (void)steering_angles(&st->geometry.steer, theta_sw, &st->steer);
    for (w = 0; w < TIRE_COUNT; ++w)
        sincos_libm(st->steer.delta[w], &st->steer_sin[w], &st->steer_cos[w]);
    st->steer_key = theta_sw;
    st->steer_valid = 1;
}

/* The four steer angles of theta_sw, the kept ones when theta_sw has their key's bits (a
 * master holds the steering input over many steps; the same call gives the same angles).
 * Returns the PHYS_* bits. */
static unsigned steer_angles_of(TractorState *st, double theta_sw, SteerAngles *sa)
{
    if (!(st->steer_valid && memcmp(&st->steer_key, &theta_sw, sizeof theta_sw) == 0))
        steer_derive(st, theta_sw);
    *sa = st->steer;
    return (unsigned)sa->status;
}

/* validate, store, derive; the dynamic state untouched */
static const char *adopt(TractorState *st, const TractorParams *p)
{
    const char *why = tractor_validate(p);
    st->configured = 0;
    if (why) return why;
    if (&st->params != p) memcpy(&st->params, p, sizeof *p);
    geometry(&st->params, &st->geometry);
    st->configured = 1;
    return NULL;
}

const char *tractor_configure(TractorState *st, const TractorParams *p)
{
    st->cache_valid = 0;   /* every result of other parameters goes */
    st->steer_valid = 0;   /* so do the steer angles of the old set-up */
    return adopt(st, p);
}

const char *tractor_restore(TractorState *st, const TractorParams *p)
{
    const char *why = adopt(st, p);
    /* the kept steer angles are derived again from the set-up just derived and their key,
     * as the geometry is: a state saved by this model gets the same bits back, any other
     * the angles of its key */
    if (why || !st->steer_valid) st->steer_valid = 0;
    else steer_derive(st, st->steer_key);
    return why;
}

/* ------------------------------------------------------------------------------------------
 * Initial values and time stepping
 */

unsigned tractor_init(TractorState *st, const TractorInputs *in, TractorOutputs *out)
{
    return tractor_init_field(st, NULL, in, out);
}

unsigned tractor_init_field(TractorState *st, const SoilMap *map, const TractorInputs *in,
                            TractorOutputs *out)
{
    TractorInputs u;
    const TractorParams *p = &st->params;
    const Geometry *g = &st->geometry;
    SteerAngles sa;
    EvalCtx x;
    WheelSoils soils;
    double gamma_f, gamma_r;
    unsigned status;
    int evals = 0;
    const TractorEval *e;

    /* everything but the configuration (the last members) back to zero */
    memset(st, 0, offsetof(TractorState, configured));
    st->slip_guess[0] = st->slip_guess[1] = NAN;   /* no warm start yet */
    if (!st->configured) return refuse(st, out);

    status = sanitize_inputs(in, &u);
    status |= steer_angles_of(st, u.steering_wheel_angle, &sa);

    /* eq. (32): mean directions of the front and rear tire pairs, counter-clockwise positive */
    gamma_f = -(sa.delta[TIRE_FL] + sa.delta[TIRE_FR]) / 2.0;
    gamma_r = -(sa.delta[TIRE_RL] + sa.delta[TIRE_RR]) / 2.0;
    /* eq. (33): the virtual front and rear wheels have no side slip; V_ini = v_n */
    st->V = u.nominal_speed;
    st->beta = atan((g->lf * tan(gamma_r) + g->lr * tan(gamma_f)) / (g->lf + g->lr));
    st->omega = st->V * (tan(gamma_f) * cos(st->beta) - sin(st->beta)) / g->lf;
    if (p->initial_state != TRACTOR_START_PAPER) {
        /* straight ahead at v_n, or at rest (docs/model.md section 8) */
        st->V = p->initial_state == TRACTOR_START_REST ? 0.0 : u.nominal_speed;
        st->beta = st->omega = 0.0;
    }
    st->X = st->Y = st->psi = 0.0;   /* section 5.4: start at the origin, heading 0 */
    st->ax = st->ay = 0.0;           /* no previous step: static loads */

    x.p = p; x.g = g; x.in = &u; x.sa = &sa; x.sd = st->steer_sin; x.cd = st->steer_cos;
    x.terrain = NULL; x.view = NULL;
    soils_uniform(p, &soils);
    x.soils = &soils;
    x.map = map;
    soil_refresh(&x, st);   /* the soil under each wheel at the start */
    e = current_eval(&x, st, &evals);
    status |= e->status;
    if (fabs(st->V) < TRACTOR_V_MIN) status |= PHYS_LOW_SPEED;
    if (out) {
        fill_outputs(p, st, e, u.nominal_speed == 0.0, out);
        if (map) memcpy(out->soil_index, soils.index, sizeof out->soil_index);
    }
    return finish(st, status, evals, out);
}

/* Right-hand side for rk_gill_step: y = (V, beta, omega, X, Y, psi). */
typedef struct StepCtx {
    const EvalCtx *x;
    const TractorEval *e0;      /* the evaluation at the step start */
    double ax, ay;              /* load transfer held through the step */
    SlipGuess guess;
    int consistent;
    int calls;
    int evals;
    unsigned status;
} StepCtx;

static void step_rhs(double t, const double *y, double *dy, void *vctx)
{
    StepCtx *c = (StepCtx *)vctx;
    const TractorEval *e = c->e0;
    TractorEval stage;
    (void)t;
    if (c->consistent && c->calls > 0) {
        /* "consistent" scheme: slips, side slip angles and forces at every stage */
        Motion mo;
        mo.V = y[0]; mo.beta = y[1]; mo.omega = y[2]; mo.ax = c->ax; mo.ay = c->ay;
        c->status |= evaluate(c->x, &mo, &c->guess, &stage);
        c->evals += stage.evals;
        e = &stage;
    }
    c->calls++;
    c->status |= derivatives(c->x->p, y, e, c->x->in->nominal_speed == 0.0, dy);
    /* path in ground axes (section 5.4) */
    {
        double sh, ch;
        sincos_reduced(y[5] + y[1], &sh, &ch);
        dy[3] = y[0] * ch;
        dy[4] = y[0] * sh;
    }
    dy[5] = y[2];
}

/* Step stability (docs/vehicle_motion.md, "Step stability"). The paper scheme holds the forces
 * of the step start through the step, so for (V, beta, omega) it is the explicit Euler step
 * y_(n+1) = y_n + h f(y_n) of eqs. (1)-(3), (35); along a direction where f has the local rate
 * -rho (rho = -lambda > 0) it multiplies a deviation from the equilibrium by 1 - h rho: for
 * h rho > 1 the state overshoots the equilibrium every step, for h rho >= 2 the overshoot no
 * longer decays (a period-2 cycle: y_(n+2) = y_n with f(y_(n+1)) = -f(y_n), exactly h rho = 2).
 * rho grows as the tyres stiffen (small shear modulus K) and as V falls (1 / (m V) in eq. (35)),
 * so no fixed step holds it on every soil. The rate is measured from two successive step
 * starts (no extra evaluation), rho = |f(y_n) - f(y_(n-1))| / |y_n - y_(n-1)| (the Lipschitz
 * quotient along the path), only when the inputs did not change and |y_n - y_(n-1)| is well
 * above rounding (TR_RATE_DY_MIN). */
#define TR_RATE_DY_MIN 1e-9

static void rate_update(const TractorParams *p, const TractorInputs *in, TractorState *st,
                        const TractorEval *e0)
{
    double y[3], f[3], dy2 = 0.0, df2 = 0.0;
    double ki[4];
    int k, same;
    y[0] = st->V; y[1] = st->beta; y[2] = st->omega;
    derivatives(p, y, e0, in->nominal_speed == 0.0, f);
    ki[0] = in->steering_wheel_angle; ki[1] = in->nominal_speed;
    ki[2] = in->hitch_force_x; ki[3] = in->hitch_force_y;
    same = st->rate_valid;
    for (k = 0; same && k < 4; ++k) same = ki[k] == st->rate_inputs[k];
    if (same) {
        for (k = 0; k < 3; ++k) {
            double dy = y[k] - st->rate_y[k], df = f[k] - st->rate_f[k];
            dy2 += dy * dy;
            df2 += df * df;
        }
        if (dy2 > TR_RATE_DY_MIN * TR_RATE_DY_MIN && isfinite(df2)) {
            double rho = sqrt(df2 / dy2);
            /* bounded: beyond TRACTOR_RATE_MAX every step of at least 64 / TRACTOR_RATE_MAX
             * takes TRACTOR_SUBSTEPS_MAX sub-steps anyway, and a state never holds more */
            st->stiffness = rho < TRACTOR_RATE_MAX ? rho : TRACTOR_RATE_MAX;
        }
    }
    for (k = 0; k < 3; ++k) { st->rate_y[k] = y[k]; st->rate_f[k] = f[k]; }
    for (k = 0; k < 4; ++k) st->rate_inputs[k] = ki[k];
    st->rate_valid = 1;
}

/* Sub-steps of one step h of the paper scheme: the fewest n with (h / n) rho <= 1 (no
 * overshoot), at most TRACTOR_SUBSTEPS_MAX; 1 while h rho <= 1 (the paper's step unchanged). */
static long substeps(const TractorParams *p, const TractorState *st, double h)
{
    double n;
    if (p->scheme != TRACTOR_SCHEME_PAPER || !(st->stiffness * h > 1.0)) return 1;
    n = ceil(st->stiffness * h);
    return n < TRACTOR_SUBSTEPS_MAX ? (long)n : TRACTOR_SUBSTEPS_MAX;
}

/* Terrain memory hook: wheel w's bottom point in ground axes, its plane's direction (ex, ey)
 * and the sign of its travel along it, at the state st (section 1, eq. (24)). */
typedef struct Pose {
    double X, Y, psi, V, beta, omega;
} Pose;

static Pose pose_of(const TractorState *st)
{
    Pose q;
    q.X = st->X; q.Y = st->Y; q.psi = st->psi;
    q.V = st->V; q.beta = st->beta; q.omega = st->omega;
    return q;
}

static void wheel_ground(const EvalCtx *x, const Pose *st, int w, double *px,
                         double *py, double *ex, double *ey, double *travel)
{
    double xw = x->g->x[w], yw = x->g->y[w], c = cos(st->psi), s = sin(st->psi);
    double d = x->sa->delta[w], a = st->psi - d;
    double vx = st->V * cos(st->beta) - st->omega * yw;
    double vy = st->V * sin(st->beta) + st->omega * xw;
    wheel_point(x->g, st->X, st->Y, c, s, w, px, py);
    *ex = cos(a);
    *ey = sin(a);
    *travel = vx * cos(d) - vy * sin(d) < 0.0 ? -1.0 : 1.0;
}

/* Terrain memory hook: the memory ahead of each wheel at the state st (terrain.h: a quarter
 * radius, at least three cells, ahead in the direction of travel). */
static void terrain_refresh(const EvalCtx *x, const TractorState *st)
{
    int w;
    if (!x->terrain) return;
    for (w = 0; w < TIRE_COUNT; ++w) {
        const WheelGeom *g = &x->g->wheel[w / 2];
        double px, py, ex, ey, tr, ahead = 0.25 * g->r;
        Pose q = pose_of(st);
        if (ahead < 3.0 * x->terrain->cell_size) ahead = 3.0 * x->terrain->cell_size;
        wheel_ground(x, &q, w, &px, &py, &ex, &ey, &tr);
        terrain_view(x->terrain, px, py, tr * ex, tr * ey, g->b, ahead, &x->view[w]);
    }
}

/* Terrain memory hook: the passage of the step from `from` to st, (TM5) of terrain.h, with the
 * depths of the evaluation e0 at the step start. */
static void terrain_record(const EvalCtx *x, const Pose *from, const TractorState *st,
                           const TractorEval *e0)
{
    Pose to = pose_of(st);
    int w;
    for (w = 0; w < TIRE_COUNT; ++w) {
        const TireOutputs *t = &e0->tire[w];
        double x0, y0, x1, y1, ex, ey, tr, D = t->rut_depth + t->sinkage;
        if (!(t->normal_load > 0.0) || (t->status & (PHYS_WHEEL_LIFTED | PHYS_INVALID))) continue;
        wheel_ground(x, from, w, &x0, &y0, &ex, &ey, &tr);
        wheel_ground(x, &to, w, &x1, &y1, &ex, &ey, &tr);
        terrain_pass(x->terrain, x->soils->soil[w], x->g->wheel[w / 2].b, D, x0, y0, x1, y1,
                     ex, ey, st->X, st->Y);
    }
}

static unsigned step_core(const EvalCtx *x, TractorState *st, double h, int *evals)
{
    const TractorParams *p = x->p;
    const TractorInputs *in = x->in;
    StepCtx c;
    double y[6];
    int k;
    const TractorEval *e0;
    Pose before = pose_of(st);

    soil_refresh(x, st);
    terrain_refresh(x, st);
    e0 = current_eval(x, st, evals);

    if (p->scheme == TRACTOR_SCHEME_PAPER) rate_update(p, in, st, e0);

    c.x = x; c.e0 = e0;
    c.ax = st->ax; c.ay = st->ay;
    guess_from_state(st, &c.guess);
    c.consistent = p->scheme == TRACTOR_SCHEME_CONSISTENT;
    c.calls = 0;
    c.evals = 0;
    c.status = e0->status;

    y[0] = st->V; y[1] = st->beta; y[2] = st->omega;
    y[3] = st->X; y[4] = st->Y; y[5] = st->psi;
    rk_gill_step(step_rhs, &c, 0.0, h, 6, y);
    *evals += c.evals;
    for (k = 0; k < 6; ++k)
        if (!isfinite(y[k])) return c.status | PHYS_INVALID;   /* rejected: state kept */

    /* section 7: the loads of the next evaluation follow this step's accelerations,
     * a = F / m of the forces at the step start (eqs. (1)-(2)) */
    st->ax = e0->force_x / p->mass;
    st->ay = e0->force_y / p->mass;
    if (e0->stuck) {
        y[0] = 0.0;     /* stick (eq. (S3)): the locked wheels hold the tractor at rest */
        y[2] = 0.0;
        c.status |= PHYS_LOW_SPEED;
    }
    st->V = y[0];
    st->beta = remainder(y[1], 2.0 * TR_PI);
    st->omega = y[2];
    st->X = y[3]; st->Y = y[4]; st->psi = y[5];
    if (c.consistent) guess_to_state(&c.guess, st);
    if (x->terrain) terrain_record(x, &before, st, e0);   /* e0: st->cache, still held */
    st->cache_valid = 0;
    if (st->steps < TRACTOR_STEPS_MAX) st->steps++;   /* a counter: never a signed overflow */
    return c.status;
}

/* One step h, split into substeps() equal sub-steps when the paper scheme's local rate asks
 * for it (docs/vehicle_motion.md, "Step stability"). */
static unsigned stable_step(const EvalCtx *x, TractorState *st, double h, int *evals)
{
    long n = substeps(x->p, st, h), k;
    unsigned status = 0;
    if (n == 1) return step_core(x, st, h, evals);
    for (k = 0; k < n; ++k) {
        unsigned s = step_core(x, st, h / (double)n, evals);
        status |= s;
        if (s & PHYS_INVALID) break;
    }
    return status;
}

/* The work of a run so far (tractor_advance_bounded): wheel_tangential calls of the solves
 * plus one per step and sub-step taken, times the caller's cost of one call. */
typedef struct Work {
    double eval_cost;   /* <= 0: unbounded (tractor_advance) */
    double max, done;
    long long steps0;   /* st->steps at the start */
    int stopped;        /* 1 when the run stopped at the bound */
} Work;

static double work_so_far(const Work *w, const TractorState *st, int evals)
{
    return ((double)evals + (double)(st->steps - w->steps0)) * w->eval_cost;
}

/* Everything tractor_step and tractor_advance share: the steps, then the outputs, with the
 * configuration (validated and derived once, by tractor_configure). */
static unsigned run_bounded(TractorState *st, Terrain *terrain, const SoilMap *map,
                            const TractorInputs *in, double H, double hmax, int split, Work *w,
                            TractorOutputs *out)
{
    TerrainView view[TIRE_COUNT];
    WheelSoils soils;
    TractorInputs u;
    const TractorParams *p = &st->params;
    const Geometry *g = &st->geometry;
    SteerAngles sa;
    EvalCtx x;
    unsigned status;
    int evals = 0;

    if (!st->configured) return refuse(st, out);
    status = sanitize_inputs(in, &u);
    status |= steer_angles_of(st, u.steering_wheel_angle, &sa);
    x.p = p; x.g = g; x.in = &u; x.sa = &sa; x.sd = st->steer_sin; x.cd = st->steer_cos;
    x.terrain = terrain; x.view = view;
    soils_uniform(p, &soils);
    x.soils = &soils;
    x.map = map;

    if (H > 0.0 && isfinite(H)) {
        if (!split) {
            status |= stable_step(&x, st, H, &evals);
        } else {
            long k;
            if (!(hmax > 0.0) || !isfinite(hmax)) hmax = p->step_size;
            for (k = 0;; ++k) {
                /* remaining time from the step count, not a running sum: no drift, and no
                 * tiny extra step when H is a multiple of hmax up to rounding */
                double rem = H - (double)k * hmax;
                int last = rem <= hmax * (1.0 + TR_STEP_REL_TOL);
                unsigned s = stable_step(&x, st, last ? rem : hmax, &evals);
                status |= s;
                if (last || (s & PHYS_INVALID)) break;
                if (w->eval_cost > 0.0 && work_so_far(w, st, evals) > w->max) {
                    /* the bound: (k + 1) steps of hmax done, the rest not computed */
                    w->done = (double)(k + 1) * hmax;
                    w->stopped = 1;
                    return finish(st, status, evals, NULL);
                }
            }
        }
    }
    if (out) {
        const TractorEval *e;
        soil_refresh(&x, st);
        terrain_refresh(&x, st);
        e = current_eval(&x, st, &evals);
        status |= e->status;
        if (fabs(st->V) < TRACTOR_V_MIN) status |= PHYS_LOW_SPEED;
        fill_outputs(p, st, e, u.nominal_speed == 0.0, out);
        if (map) memcpy(out->soil_index, soils.index, sizeof out->soil_index);
    }
    return finish(st, status, evals, out);
}

static unsigned run(TractorState *st, const TractorInputs *in, double H, double hmax, int split,
                    TractorOutputs *out)
{
    Work w;
    memset(&w, 0, sizeof w);
    return run_bounded(st, NULL, NULL, in, H, hmax, split, &w, out);
}

unsigned tractor_advance_field(TractorState *st, Terrain *terrain, const SoilMap *map,
                               const TractorInputs *in, double H, double hmax,
                               double eval_cost, double work_max, double *done,
                               TractorOutputs *out)
{
    Work w;
    unsigned status;
    memset(&w, 0, sizeof w);
    w.eval_cost = eval_cost;
    w.max = work_max;
    w.steps0 = st->steps;
    status = run_bounded(st, terrain, map, in, H, hmax, 1, &w, out);
    if (done) *done = w.stopped ? w.done : H;
    return status;
}

unsigned tractor_outputs_field(TractorState *st, Terrain *terrain, const SoilMap *map,
                               const TractorInputs *in, TractorOutputs *out)
{
    Work w;
    memset(&w, 0, sizeof w);
    return run_bounded(st, terrain, map, in, 0.0, 0.0, 0, &w, out);
}

unsigned tractor_advance_terrain(TractorState *st, Terrain *terrain, const TractorInputs *in,
                                 double H, double hmax, double eval_cost, double work_max,
                                 double *done, TractorOutputs *out)
{
    return tractor_advance_field(st, terrain, NULL, in, H, hmax, eval_cost, work_max, done,
                                 out);
}

unsigned tractor_outputs_terrain(TractorState *st, Terrain *terrain, const TractorInputs *in,
                                 TractorOutputs *out)
{
    return tractor_outputs_field(st, terrain, NULL, in, out);
}

unsigned tractor_advance_bounded(TractorState *st, const TractorInputs *in, double H,
                                 double hmax, double eval_cost, double work_max, double *done,
                                 TractorOutputs *out)
{
    return tractor_advance_terrain(st, NULL, in, H, hmax, eval_cost, work_max, done, out);
}

unsigned tractor_step(TractorState *st, const TractorInputs *in, double h, TractorOutputs *out)
{
    return run(st, in, h, 0.0, 0, out);
}

unsigned tractor_advance(TractorState *st, const TractorInputs *in, double H, double hmax,
                         TractorOutputs *out)
{
    return run(st, in, H, hmax, 1, out);
}

unsigned tractor_outputs(TractorState *st, const TractorInputs *in, TractorOutputs *out)
{
    return run(st, in, 0.0, 0.0, 0, out);
}
