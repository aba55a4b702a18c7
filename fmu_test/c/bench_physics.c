/* Benchmark of the physics under the Tractor4WS FMU, for `make bench` (scripts/bench.py):
 *   1. the cost of one wheel-soil evaluation: wheel_contact (cold, and warm-started from the
 *      entry angle of a load 1 % off), wheel_forces, wheel_tangential (key wheel_thrust), on
 *      4096 varied inputs;
 *   2. the cost of one differential slip solve on the axle states of the reference turn (4WS,
 *      steering wheel -250 deg, 1.0 m/s, 10 s at h = 0.01 s): cold, warm-started from the slip
 *      of the step before, warm-started with slip and residual slope carried from solve to solve
 *      (as the tractor does), and at a converged state (the steady part of a run);
 *   3. the accuracy of the default numerics: steady states (10 s) of four turns against a run
 *      with 64 Gauss-Legendre nodes per segment and a slip tolerance of 1e-13.
 * Lines starting with "RESULT" are for scripts/bench.py. Timings: best of 5 runs.
 *
 *   build/bench_physics
 */
#define _POSIX_C_SOURCE 199309L
#include "tractor.h"
#include "c_test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define NCASE 4096
#define REPS 5

static unsigned long long rng = 88172645463325252ULL;

static volatile double sink;

static void report(const char *key, const char *label, double ns, double calls)
{
    if (calls > 0.0)
        printf("  %-44s %9.1f ns  (%.2f wheel calls)\n", label, ns, calls);
    else
        printf("  %-44s %9.1f ns\n", label, ns);
    printf("RESULT physics %s ns=%.6g calls=%.6g\n", key, ns, calls);
}

/* ---- 1. one wheel ------------------------------------------------------------------- */

static void bench_wheel(void)
{
    static WheelContact cont[NCASE];
    static double W[NCASE], slip[NCASE], alpha[NCASE], th_near[NCASE];
    WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
    SoilParams s;
    WheelOptions o;
    WheelSoil w = {&g, &s, &o, 0};
    WheelForces f;
    double best, t0, dt, acc;
    int k, rep, passes = 50;

    soil_default(&s);
    wheel_options_default(&o);
    for (k = 0; k < NCASE; ++k) {
        WheelContact near;
        W[k] = uniform(&rng, 500.0, 15000.0);
        slip[k] = uniform(&rng, -0.5, 0.9);
        alpha[k] = uniform(&rng, -20.0, 20.0) * DEG;
        wheel_contact(&w, W[k], NULL, &cont[k]);
        wheel_contact(&w, W[k] * 1.01, NULL, &near);
        th_near[k] = near.theta1;
    }

#define TIME(body)                                                                           \
    best = 1e300;                                                                            \
    for (rep = 0; rep < REPS; ++rep) {                                                       \
        int pass;                                                                            \
        acc = 0.0;                                                                           \
        t0 = now_s();                                                                        \
        for (pass = 0; pass < passes; ++pass)                                                \
            for (k = 0; k < NCASE; ++k) { body }                                             \
        dt = now_s() - t0;                                                                   \
        sink = acc;                                                                          \
        if (dt < best) best = dt;                                                            \
    }                                                                                        \
    best *= 1e9 / ((double)passes * NCASE);

    printf("one wheel (r 0.55 m, b 0.28 m, reference soil; W 0.5-15 kN, i -0.5..0.9, "
           "alpha +-20 deg):\n");
    TIME({ WheelContact c; wheel_contact(&w, W[k], NULL, &c); acc += c.Z; })
    report("wheel_contact", "wheel_contact (sinkage solve, cold)", best, 0.0);
    TIME({ WheelContact c; WheelNumerics warm; warm.nodes = 0; warm.theta1_guess = th_near[k]; warm.wr_slope = 0.0;
           wheel_contact(&w, W[k], &warm, &c); acc += c.Z; })
    report("wheel_contact_warm", "wheel_contact (warm, load 1 % off)", best, 0.0);
    TIME({ wheel_forces(&w, &cont[k], slip[k], alpha[k], NULL, &f); acc += f.F; })
    report("wheel_forces", "wheel_forces (H, R, F, S, T)", best, 0.0);
    TIME({ WheelTangential t; wheel_tangential(&w, &cont[k], slip[k], NULL, &t); acc += t.H; })
    report("wheel_thrust", "wheel_tangential (H, R, T: the fast path)", best, 0.0);
#undef TIME
}

/* ---- 2. the differential solve ------------------------------------------------------ */

#define NSTEP 1000
typedef struct AxleCase {
    double W[2], vf[2], vc, slip_l;
} AxleCase;

/* The axle states of the reference turn's first NSTEP steps, from the tractor itself. */
static void record_axle_cases(const TractorParams *p, AxleCase ax[2][NSTEP])
{
    TractorInputs in;
    TractorState st;
    TractorOutputs out;
    int a, k;
    in.steering_wheel_angle = -250.0 * DEG;
    in.nominal_speed = 1.0;
    in.hitch_force_x = in.hitch_force_y = 0.0;
    tractor_configure(&st, p);
    tractor_init(&st, &in, &out);
    for (k = 0; k < NSTEP; ++k) {
        for (a = 0; a < 2; ++a) {
            AxleCase *c = &ax[a][k];
            c->W[0] = out.tire[2 * a].normal_load;
            c->W[1] = out.tire[2 * a + 1].normal_load;
            c->vf[0] = out.tire[2 * a].long_velocity;
            c->vf[1] = out.tire[2 * a + 1].long_velocity;
            c->vc = a == 0 ? p->lead_ratio * in.nominal_speed : in.nominal_speed;
            c->slip_l = out.tire[2 * a].slip;
        }
        tractor_step(&st, &in, 0.01, &out);
    }
}

/* The tire of axle a of p on p's soil (its geometry in *g). */
static WheelSoil axle_wheel(const TractorParams *p, int a, WheelGeom *g)
{
    WheelSoil w;
    g->r = a == 0 ? p->front_radius : p->rear_radius;
    g->b = a == 0 ? p->front_width : p->rear_width;
    g->tire_model = TIRE_RIGID;
    g->p_i = g->p_c = 0.0;
    w.geom = g;
    w.soil = &p->soil;
    w.options = &p->wheel;
    w.trusted = 1;   /* tractor_validate passed, as the tractor's calls */
    return w;
}

/* Best time [s] of all the solves of one mode (0 cold, 1 last slip, 2 carried warm start, 3
 * converged), with their two contacts, or of the contacts alone (mode -1); *calls: the
 * wheel_tangential calls of one run. */
static double time_solves(const TractorParams *p, AxleCase ax[2][NSTEP], int mode, long *calls)
{
    double best = 1e300;
    int rep, a, k;
    for (rep = 0; rep < REPS; ++rep) {
        double t0 = now_s(), dt, acc = 0.0;
        *calls = 0;
        for (a = 0; a < 2; ++a) {
            WheelGeom g;
            WheelSoil w = axle_wheel(p, a, &g);
            DiffWarmStart warm;   /* mode 2: carried from solve to solve */
            warm.i_l = ax[a][0].slip_l;
            warm.slope = 0.0;
            warm.prefer_torque = 0;
            warm.eq[0] = warm.eq[1] = (WheelEquilibrium)WHEEL_EQUILIBRIUM_NONE;
            for (k = 1; k < NSTEP; ++k) {
                const AxleCase *c = &ax[a][k];
                WheelContact cl, cr;
                AxleSlips sl;
                double guess = mode == 0 ? NAN : (mode == 1 ? ax[a][k - 1].slip_l : c->slip_l);
                AxleProblem pr;
                wheel_contact(&w, c->W[0], NULL, &cl);
                wheel_contact(&w, c->W[1], NULL, &cr);
                if (mode < 0) {   /* the contacts alone */
                    acc += cl.Z + cr.Z;
                    continue;
                }
                pr.wheel = w;
                pr.cl = &cl;
                pr.cr = &cr;
                pr.vf_l = c->vf[0];
                pr.vf_r = c->vf[1];
                pr.vc_axle = c->vc;
                pr.rule = DIFF_EQUAL_THRUST;
                pr.soil_right = NULL;   /* both wheels on w's soil */
                if (mode == 2)
                    driveline_axle_slips(&pr, NULL, &warm, &sl);
                else
                    driveline_axle_slips(&pr, NULL, &(DiffWarmStart){guess, 0.0, 0, {WHEEL_EQUILIBRIUM_NONE, WHEEL_EQUILIBRIUM_NONE}}, &sl);
                acc += sl.i_l;
                *calls += sl.evals;
            }
        }
        dt = now_s() - t0;
        sink = acc;
        if (dt < best) best = dt;
    }
    return best;
}

static void bench_solve(void)
{
    static AxleCase ax[2][NSTEP];
    TractorParams p;
    int mode;
    const char *label[4] = {"cold (equal-slip start)", "warm (last step's slip only)",
                            "warm (slip + residual slope, as tractor)",
                            "warm, converged (same state)"};
    const char *key[4] = {"solve_cold", "solve_warm_slip", "solve_warm", "solve_steady"};

    tractor_default(&p);
    record_axle_cases(&p, ax);
    printf("one differential slip solve (equal thrust), over the %d axle states of the "
           "reference turn:\n", 2 * NSTEP);
    for (mode = 0; mode < 4; ++mode) {
        long calls = 0, contact_calls;
        double best = time_solves(&p, ax, mode, &calls) - time_solves(&p, ax, -1, &contact_calls);
        report(key[mode], label[mode], 1e9 * best / (2.0 * (NSTEP - 1)),
               (double)calls / (2.0 * (NSTEP - 1)));
    }
}

/* ---- 3. accuracy against fine numerics ---------------------------------------------- */

typedef struct Steady {
    double V, beta, omega, F[4], S[4], slip[4];
} Steady;

static double steady_turn(int mode, double swa_deg, int nodes, double tol, Steady *r)
{
    TractorParams p;
    TractorInputs in;
    TractorState st;
    TractorOutputs out;
    double t0, dt;
    int w;
    tractor_default(&p);
    p.steering_mode = mode;
    p.quadrature_nodes = nodes;
    p.slip_tolerance = tol;
    in.steering_wheel_angle = swa_deg * DEG;
    in.nominal_speed = 1.0;
    in.hitch_force_x = in.hitch_force_y = 0.0;
    tractor_configure(&st, &p);
    tractor_init(&st, &in, &out);
    t0 = now_s();
    tractor_advance(&st, &in, 10.0, 0.01, &out);
    dt = now_s() - t0;
    r->V = out.speed;
    r->beta = out.side_slip_angle;
    r->omega = out.yaw_rate;
    for (w = 0; w < 4; ++w) {
        r->F[w] = out.tire[w].tractive_force;
        r->S[w] = out.tire[w].lateral_force;
        r->slip[w] = out.tire[w].slip;
    }
    return dt;
}

static double rel(double a, double b, double floor_)
{
    return fabs(a - b) / fmax(fabs(b), floor_);
}

static void bench_accuracy(void)
{
    static const struct { int mode; double swa; const char *name; } cases[4] = {
        {STEER_FOUR_WHEEL, -250.0, "4WS -250"}, {STEER_TWO_WHEEL, -250.0, "2WS -250"},
        {STEER_FOUR_WHEEL, -450.0, "4WS -450"}, {STEER_TWO_WHEEL, 150.0, "2WS +150"}};
    double worst_state = 0.0, worst_force = 0.0, worst_slip = 0.0, t_def = 0.0, t_fine = 0.0;
    int k, w;
    printf("accuracy: steady state at 10 s (h 0.01 s, 1.0 m/s), default numerics vs 64 nodes "
           "per segment and slip tolerance 1e-13 (relative; forces with a 1 N floor):\n");
    printf("  %-9s %10s %10s %10s %12s %12s %12s\n", "case", "V", "beta", "omega",
           "max tire F", "max tire S", "max slip");
    for (k = 0; k < 4; ++k) {
        Steady d, f;
        double eF = 0.0, eS = 0.0, ei = 0.0, eV, eb, eo;
        t_def += steady_turn(cases[k].mode, cases[k].swa, 0, 0.0, &d);
        t_fine += steady_turn(cases[k].mode, cases[k].swa, 64, 1e-13, &f);
        eV = rel(d.V, f.V, 1e-12);
        eb = rel(d.beta, f.beta, 1e-12);
        eo = rel(d.omega, f.omega, 1e-12);
        for (w = 0; w < 4; ++w) {
            eF = fmax(eF, rel(d.F[w], f.F[w], 1.0));
            eS = fmax(eS, rel(d.S[w], f.S[w], 1.0));
            ei = fmax(ei, rel(d.slip[w], f.slip[w], 1e-6));
        }
        printf("  %-9s %10.2e %10.2e %10.2e %12.2e %12.2e %12.2e\n", cases[k].name, eV, eb, eo,
               eF, eS, ei);
        worst_state = fmax(worst_state, fmax(eV, fmax(eb, eo)));
        worst_force = fmax(worst_force, fmax(eF, eS));
        worst_slip = fmax(worst_slip, ei);
    }
    printf("  (the fine runs took %.1fx the default's time)\n", t_fine / t_def);
    printf("RESULT accuracy state=%.6g force=%.6g slip=%.6g fine_cost=%.6g\n", worst_state,
           worst_force, worst_slip, t_fine / t_def);
}

int main(void)
{
    bench_wheel();
    bench_solve();
    bench_accuracy();
    return 0;
}
