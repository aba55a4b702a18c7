/* Standalone checks of the tractor physics (steering.c, driveline.c, tractor.c on top of
 * wheel_soil.c): the reference steady turns, the steady-state balances, the symmetries,
 * eqs. (33) at t = 0, the phase-change identity 4WS == 2WS, the differential rules and the
 * robustness cases. Prints every check; exits non-zero on any failure.
 *
 *   gcc -std=c99 -O2 -Isources/physics fmu_test/c/test_tractor.c \
 *       sources/physics/[a-z]*.c -lm -o test_tractor
 *   ./test_tractor fmu_test/reference/tractor_reference.csv
 */
#include "tractor.h"
#define C_TEST_DIGITS 8   /* got/want in the check lines */
#include "c_test_util.h"
#include "tractor_test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
/* One axle's equal-thrust problem for driveline_axle_slips: the wheel on its soil *w, the
 * contacts, the wheel-centre velocities and the axle speed. */
#define AXLE(w, cl, cr, vf_l, vf_r, vc) \
    (&(AxleProblem){ *(w), (cl), (cr), (vf_l), (vf_r), (vc), DIFF_EQUAL_THRUST, NULL })


static int close_to(double got, double want, double rel, double abs_tol)
{
    return fabs(got - want) <= rel * fabs(want) + abs_tol;
}

/* init, then n steps of h; returns the OR of all status bits */
static unsigned simulate(const TractorParams *p, const TractorInputs *in, int n, double h,
                         TractorState *st, TractorOutputs *out)
{
    unsigned s;
    int k;
    tractor_configure(st, p);
    s = tractor_init(st, in, out);
    for (k = 0; k < n; ++k) s |= tractor_step(st, in, h, out);
    return s;
}

static int outputs_finite(const TractorOutputs *o)
{
    const double *d = &o->speed;
    size_t k, n = (size_t)(&o->moment_z - &o->speed) + 1;
    int w;
    for (k = 0; k < n; ++k)
        if (!isfinite(d[k])) return 0;
    for (w = 0; w < TIRE_COUNT; ++w) {
        const TireOutputs *t = &o->tire[w];
        double v[] = { t->steer_angle, t->side_slip_angle, t->slip, t->normal_load, t->thrust,
                       t->rolling_resistance, t->tractive_force, t->lateral_force, t->sinkage,
                       t->entry_angle, t->exit_angle, t->transition_angle, t->torque,
                       t->long_velocity, t->circ_speed };
        for (k = 0; k < sizeof v / sizeof v[0]; ++k)
            if (!isfinite(v[k])) return 0;
    }
    return 1;
}

/* ---------------------------------------------------------------------------------------- */
/* The reference steady turns */

#define MAX_COLS 40
static const char *const tire_names[TIRE_COUNT] = { "fl", "fr", "rl", "rr" };

static double tire_value(const TireOutputs *t, const char *field)
{
    if (!strcmp(field, "normalLoad_N")) return t->normal_load;
    if (!strcmp(field, "slip")) return t->slip;
    if (!strcmp(field, "sideSlipAngle_deg")) return t->side_slip_angle / DEG;
    if (!strcmp(field, "tractiveForce_N")) return t->tractive_force;
    if (!strcmp(field, "lateralForce_N")) return t->lateral_force;
    return NAN;
}

static double column_value(const TractorOutputs *o, const char *col)
{
    int w;
    if (!strcmp(col, "speed_mps")) return o->speed;
    if (!strcmp(col, "sideSlipAngle_deg")) return o->side_slip_angle / DEG;
    if (!strcmp(col, "yawRate_degps")) return o->yaw_rate / DEG;
    for (w = 0; w < TIRE_COUNT; ++w) {
        size_t n = strlen(tire_names[w]);
        if (!strncmp(col, tire_names[w], n) && col[n] == '.') return tire_value(&o->tire[w], col + n + 1);
    }
    return NAN;
}

/* The tire forces in vehicle axes summed independently of tractor.c (section 2). */
static void tire_force_sums(const TractorParams *p, const TractorOutputs *o, double *fx,
                            double *fy, double *mz)
{
    double lf = p->cg_ratio * p->wheelbase, lr = p->wheelbase - lf;
    double x[TIRE_COUNT], y[TIRE_COUNT];
    int w;
    x[0] = x[1] = lf; x[2] = x[3] = -lr;
    y[0] = 0.5 * p->tread_front; y[1] = -y[0]; y[2] = 0.5 * p->tread_rear; y[3] = -y[2];
    *fx = *fy = *mz = 0.0;
    for (w = 0; w < TIRE_COUNT; ++w) {
        const TireOutputs *t = &o->tire[w];
        double d = t->steer_angle;
        double tx = t->tractive_force * cos(d) + t->lateral_force * sin(d);
        double ty = -t->tractive_force * sin(d) + t->lateral_force * cos(d);
        *fx += tx; *fy += ty; *mz += x[w] * ty - y[w] * tx;
    }
}

static void steady_state_balances(const TractorParams *p, const TractorOutputs *o,
                                  const char *label)
{
    double fx, fy, mz, load = 0.0, along, normal, mg;
    char what[160];
    int w;
    tire_force_sums(p, o, &fx, &fy, &mz);
    for (w = 0; w < TIRE_COUNT; ++w) load += o->tire[w].normal_load;
    along = fx * cos(o->side_slip_angle) + fy * sin(o->side_slip_angle);
    normal = -fx * sin(o->side_slip_angle) + fy * cos(o->side_slip_angle);
    mg = p->mass * TRACTOR_GRAVITY;
    snprintf(what, sizeof what, "%s steady: |dV/dt| [m/s^2]", label);
    check(fabs(o->speed_dot) < 1e-9, what, o->speed_dot, 0.0);
    snprintf(what, sizeof what, "%s steady: |dbeta/dt| [rad/s]", label);
    check(fabs(o->side_slip_angle_dot) < 1e-9, what, o->side_slip_angle_dot, 0.0);
    snprintf(what, sizeof what, "%s steady: |domega/dt| [rad/s^2]", label);
    check(fabs(o->yaw_rate_dot) < 1e-9, what, o->yaw_rate_dot, 0.0);
    snprintf(what, sizeof what, "%s steady: tire forces along the path [N]", label);
    check(fabs(along) < 1e-6, what, along, 0.0);
    snprintf(what, sizeof what, "%s steady: tire forces along the CG normal = m V omega [N]", label);
    check(close_to(normal, p->mass * o->speed * o->yaw_rate, 1e-9, 1e-6), what, normal,
          p->mass * o->speed * o->yaw_rate);
    snprintf(what, sizeof what, "%s steady: tire yaw moment [N m]", label);
    check(fabs(mz) < 1e-6, what, mz, 0.0);
    snprintf(what, sizeof what, "%s steady: summed tire forces = reported force sums [N]", label);
    check(fabs(fx - o->force_x) + fabs(fy - o->force_y) + fabs(mz - o->moment_z) < 1e-9, what,
          fabs(fx - o->force_x) + fabs(fy - o->force_y) + fabs(mz - o->moment_z), 0.0);
    printf("     %s: normal - m V omega = %.3g N, sum W - m g = %.3g N\n", label,
           normal - p->mass * o->speed * o->yaw_rate, load - mg);
    snprintf(what, sizeof what, "%s: sum of normal loads = m g [N]", label);
    check(close_to(load, mg, 1e-13, 0.0), what, load, mg);
    snprintf(what, sizeof what, "%s: a = V omega (-sin(beta), cos(beta)) at steady state [m/s^2]", label);
    check(close_to(o->acceleration_y, o->speed * o->yaw_rate * cos(o->side_slip_angle), 1e-9, 1e-12)
          && close_to(o->acceleration_x, -o->speed * o->yaw_rate * sin(o->side_slip_angle), 1e-9, 1e-12),
          what, o->acceleration_y, o->speed * o->yaw_rate * cos(o->side_slip_angle));
    snprintf(what, sizeof what, "%s: turning centre x_c = -V sin(beta)/omega [m]", label);
    check(o->turning_centre_x == -o->speed * sin(o->side_slip_angle) / o->yaw_rate
          && o->turning_centre_y == o->speed * cos(o->side_slip_angle) / o->yaw_rate
          && o->turning_radius == o->speed / fabs(o->yaw_rate), what, o->turning_centre_x,
          -o->speed * sin(o->side_slip_angle) / o->yaw_rate);
}

static void reference_cases(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[4096], *cols[MAX_COLS], header[4096];
    int ncols = 0, row = 0;
    double worst_all = 0.0;

    if (!f) {
        printf("FAIL cannot open %s\n", path);
        ++failures;
        return;
    }
    if (!fgets(header, sizeof header, f)) { fclose(f); ++failures; return; }
    header[strcspn(header, "\r\n")] = 0;
    for (cols[ncols] = strtok(header, ","); cols[ncols] && ncols < MAX_COLS - 1;
         cols[++ncols] = strtok(NULL, ","))
        ;
    while (fgets(line, sizeof line, f)) {
        char *field[MAX_COLS], label[96];
        int n = 0, c;
        TractorParams p;
        TractorInputs in;
        TractorState st;
        TractorOutputs o;
        double worst = 0.0;
        const char *worst_col = "";
        unsigned seen;

        line[strcspn(line, "\r\n")] = 0;
        if (!line[0]) continue;
        for (field[n] = strtok(line, ","); field[n] && n < MAX_COLS - 1; field[++n] = strtok(NULL, ","))
            ;
        if (n != ncols) { printf("FAIL row %d has %d fields, header %d\n", row, n, ncols); ++failures; continue; }
        tractor_default(&p);
        p.steering_mode = !strcmp(field[0], "twoWheel") ? STEER_TWO_WHEEL : STEER_FOUR_WHEEL;
        p.cg_ratio = atof(field[3]);
        in = inputs(atof(field[1]), atof(field[2]));
        seen = simulate(&p, &in, 600, 0.01, &st, &o);   /* 6 s at 0.01 s */
        snprintf(label, sizeof label, "%s %+g deg %g m/s", field[0], atof(field[1]), atof(field[2]));
        printf("---- reference %s after 6 s (status seen 0x%x)\n", label, seen);
        for (c = 4; c < ncols; ++c) {
            double want = atof(field[c]), got = column_value(&o, cols[c]);
            double dev = fabs(got - want) / fabs(want);
            printf("     %-24s got %-14.8g ref %-14.8g rel dev %.2e\n", cols[c], got, want, dev);
            if (!(dev <= worst)) { worst = dev; worst_col = cols[c]; }
        }
        {
            char what[160];
            snprintf(what, sizeof what, "%s: worst column (%s) within 0.5 %%", label, worst_col);
            check(worst <= 5e-3, what, worst, 0.0);
        }
        if (worst > worst_all) worst_all = worst;
        steady_state_balances(&p, &o, label);
        ++row;
    }
    fclose(f);
    check(row == 4, "reference rows read", row, 4);
    printf("     worst relative deviation over all reference columns: %.2e\n", worst_all);
}

/* ---------------------------------------------------------------------------------------- */

static void steering_checks(void)
{
    TractorParams p;
    SteeringParams sp;
    SteerAngles a, b;
    double lf, L;
    int w, ok;

    tractor_default(&p);
    lf = p.cg_ratio * p.wheelbase;
    L = p.wheelbase;
    sp.mode = STEER_FOUR_WHEEL; sp.ratio = p.steering_ratio; sp.rear_gain = p.rear_gain;
    sp.theta_c = p.phase_change_angle; sp.lock = p.steering_lock;
    sp.lf = lf; sp.lr = L - lf; sp.tf = p.tread_front; sp.tr = p.tread_rear;

    steering_angles(&sp, -250.0 * DEG, &a);
    check(a.delta_f == -250.0 * DEG / 9.0, "steering: delta_f = theta_sw / N_s", a.delta_f, -250.0 * DEG / 9.0);
    check(close_to(a.delta_r, a.delta_f * 0.25 * (1.0 - 250.0 / 200.0), 1e-15, 0.0),
          "steering: 4WS rear mean angle, opposite phase beyond theta_c", a.delta_r,
          a.delta_f * 0.25 * (1.0 - 250.0 / 200.0));
    check_true(a.delta[0] < a.delta[1] && a.delta[1] < 0.0 && a.delta[2] > 0.0 && a.delta[2] > a.delta[3],
               "steering: left turn -250 deg: fronts negative (inner larger), rears positive (inner larger)");
    {
        /* every axle line passes through one point: intersect fl's line with the others' */
        double xw[4], yw[4], xc, yc, err = 0.0;
        xw[0] = xw[1] = lf; xw[2] = xw[3] = lf - L;
        yw[0] = yw[2] = 0.55; yw[1] = yw[3] = -0.55;
        /* centre on the virtual wheels' lines: y_c = -L/(tan df - tan dr), x_c = l_f + y_c tan df */
        yc = -L / (tan(a.delta_f) - tan(a.delta_r));
        xc = lf + yc * tan(a.delta_f);
        for (w = 0; w < 4; ++w) err = fmax(err, fabs(tan(a.delta[w]) - (xw[w] - xc) / (yw[w] - yc)));
        check(err < 1e-14, "steering: Ackermann, all four axle lines through the centre", err, 0.0);
    }
    steering_angles(&sp, 250.0 * DEG, &b);
    ok = 1;
    for (w = 0; w < 4; ++w) ok &= b.delta[w] == -a.delta[w ^ 1];
    check_true(ok, "steering: +250 deg is the exact mirror of -250 deg (left/right swapped)");
    steering_angles(&sp, 0.0, &a);
    check_true(a.delta[0] == 0.0 && a.delta[1] == 0.0 && a.delta[2] == 0.0 && a.delta[3] == 0.0,
               "steering: straight ahead, all angles 0");
    sp.rear_gain = 1.0 / (1.0 - 100.0 / 200.0);   /* delta_r = delta_f at 100 deg: crab */
    steering_angles(&sp, -100.0 * DEG, &a);
    check_true(a.delta_r == a.delta_f && a.delta[0] == a.delta_f && a.delta[3] == a.delta_f,
               "steering: parallel axle lines (crab) give every wheel the common angle");
    sp.rear_gain = p.rear_gain;
    steering_angles(&sp, -200.0 * DEG, &a);
    sp.mode = STEER_TWO_WHEEL;
    steering_angles(&sp, -200.0 * DEG, &b);
    ok = 1;
    for (w = 0; w < 4; ++w) ok &= a.delta[w] == b.delta[w];
    check_true(ok, "steering: at |theta_sw| = theta_c the 4WS angles equal the 2WS ones exactly");
    check_true(b.delta[2] == 0.0 && b.delta[3] == 0.0, "steering: 2WS rear angles 0");
    steering_angles(&sp, -1000.0 * DEG, &a);
    check_true((a.status & PHYS_STEER_LOCK) && a.theta_sw == -p.steering_lock,
               "steering: beyond the lock: lock used, PHYS_STEER_LOCK");
    steering_angles(&sp, NAN, &a);
    check_true((a.status & PHYS_BAD_INPUT) && a.delta[0] == 0.0, "steering: NaN angle -> straight, PHYS_BAD_INPUT");
}

static void initial_values(void)
{
    TractorParams p;
    TractorInputs in = inputs(-250.0, 1.0);
    TractorState st;
    TractorOutputs o;
    double lf, lr, gf, gr, beta, omega;
    int mode;

    for (mode = STEER_TWO_WHEEL; mode <= STEER_FOUR_WHEEL; ++mode) {
        tractor_default(&p);
        p.steering_mode = mode;
        tractor_configure(&st, &p);
        tractor_init(&st, &in, &o);
        lf = p.cg_ratio * p.wheelbase;
        lr = p.wheelbase - lf;
        gf = -(o.tire[TIRE_FL].steer_angle + o.tire[TIRE_FR].steer_angle) / 2.0;   /* eq. (32) */
        gr = -(o.tire[TIRE_RL].steer_angle + o.tire[TIRE_RR].steer_angle) / 2.0;
        beta = atan((lf * tan(gr) + lr * tan(gf)) / (lf + lr));                    /* eq. (33) */
        omega = 1.0 * (tan(gf) * cos(beta) - sin(beta)) / lf;
        check(o.side_slip_angle == beta, mode == 1 ? "init 2WS: beta = eq. (33) exactly" : "init 4WS: beta = eq. (33) exactly", o.side_slip_angle, beta);
        check(o.yaw_rate == omega, mode == 1 ? "init 2WS: omega = eq. (33) exactly" : "init 4WS: omega = eq. (33) exactly", o.yaw_rate, omega);
        check_true(o.speed == 1.0 && o.position_x == 0.0 && o.position_y == 0.0 && o.heading == 0.0,
                   "init: V = v_n, position and heading 0");
        check_true(outputs_finite(&o) && o.tire[0].normal_load > 0.0 && o.tire[0].thrust != 0.0,
                   "init: tire forces computed for the outputs");
    }
}

static void phase_change_identity(void)
{
    TractorParams p2, p4;
    TractorInputs in = inputs(-200.0, 1.0);
    TractorState s2, s4;
    TractorOutputs o2, o4;
    int w, same;
    tractor_default(&p2); p2.steering_mode = STEER_TWO_WHEEL;
    tractor_default(&p4); p4.steering_mode = STEER_FOUR_WHEEL;
    simulate(&p2, &in, 300, 0.01, &s2, &o2);
    simulate(&p4, &in, 300, 0.01, &s4, &o4);
    same = o2.speed == o4.speed && o2.side_slip_angle == o4.side_slip_angle
        && o2.yaw_rate == o4.yaw_rate && o2.position_x == o4.position_x
        && o2.position_y == o4.position_y && o2.heading == o4.heading;
    for (w = 0; w < TIRE_COUNT; ++w)
        same &= o2.tire[w].steer_angle == o4.tire[w].steer_angle
             && o2.tire[w].slip == o4.tire[w].slip
             && o2.tire[w].lateral_force == o4.tire[w].lateral_force
             && o2.tire[w].tractive_force == o4.tire[w].tractive_force;
    check_true(same, "theta_sw = -theta_c: 4WS and 2WS identical (bitwise) after 3 s");
}

static void mirror_and_straight(void)
{
    TractorParams p;
    TractorInputs left = inputs(-300.0, 1.5), right = inputs(300.0, 1.5), straight = inputs(0.0, 1.5);
    TractorState sl, sr, ss;
    TractorOutputs ol, or_, os;
    double dev = 0.0;
    int w;
    tractor_default(&p);
    simulate(&p, &left, 300, 0.01, &sl, &ol);
    simulate(&p, &right, 300, 0.01, &sr, &or_);
    dev = fmax(dev, fabs(ol.speed - or_.speed));
    dev = fmax(dev, fabs(ol.side_slip_angle + or_.side_slip_angle));
    dev = fmax(dev, fabs(ol.yaw_rate + or_.yaw_rate));
    dev = fmax(dev, fabs(ol.position_x - or_.position_x));
    dev = fmax(dev, fabs(ol.position_y + or_.position_y));
    dev = fmax(dev, fabs(ol.heading + or_.heading));
    check(dev < 1e-9, "mirror: right turn = left turn with beta, omega, Y, psi negated", dev, 0.0);
    dev = 0.0;
    for (w = 0; w < TIRE_COUNT; ++w) {
        const TireOutputs *a = &ol.tire[w], *b = &or_.tire[w ^ 1];
        dev = fmax(dev, fabs(a->normal_load - b->normal_load) * 1e-3);
        dev = fmax(dev, fabs(a->slip - b->slip));
        dev = fmax(dev, fabs(a->side_slip_angle + b->side_slip_angle));
        dev = fmax(dev, fabs(a->steer_angle + b->steer_angle));
        dev = fmax(dev, fabs(a->tractive_force - b->tractive_force) * 1e-3);
        dev = fmax(dev, fabs(a->lateral_force + b->lateral_force) * 1e-3);
    }
    check(dev < 1e-8, "mirror: left/right tires swap (loads, slips, forces; angles negated)", dev, 0.0);

    simulate(&p, &straight, 300, 0.01, &ss, &os);
    check(fabs(os.side_slip_angle) + fabs(os.yaw_rate) + fabs(os.position_y) + fabs(os.heading) < 1e-14,
          "straight ahead: beta = omega = Y = psi = 0", fabs(os.side_slip_angle) + fabs(os.yaw_rate), 0.0);
    dev = 0.0;
    for (w = 0; w < TIRE_COUNT; w += 2) {
        dev = fmax(dev, fabs(os.tire[w].normal_load - os.tire[w + 1].normal_load));
        dev = fmax(dev, fabs(os.tire[w].slip - os.tire[w + 1].slip));
        dev = fmax(dev, fabs(os.tire[w].tractive_force - os.tire[w + 1].tractive_force));
        dev = fmax(dev, fabs(os.tire[w].lateral_force) + fabs(os.tire[w].side_slip_angle));
    }
    check(dev < 1e-12, "straight ahead: left and right tires identical, no lateral force", dev, 0.0);
    check(os.turning_radius == TRACTOR_RADIUS_MAX, "straight ahead: turning radius is the finite cap",
          os.turning_radius, TRACTOR_RADIUS_MAX);
    check(close_to(os.pto_x, os.position_x - p.pto_offset, 1e-15, 1e-15) && os.pto_y == 0.0,
          "straight ahead: PTO end l_pto behind the CG", os.pto_x, os.position_x - p.pto_offset);
}

static void advance_checks(void)
{
    TractorParams p;
    TractorInputs in = inputs(-250.0, 1.0);
    TractorState a, b;
    TractorOutputs oa, ob;
    int k;
    double dev;
    tractor_default(&p);
    tractor_configure(&a, &p);
    tractor_init(&a, &in, &oa);
    tractor_advance(&a, &in, 0.1, 0.01, &oa);
    check(a.steps == 10, "advance: 0.1 s at hmax 0.01 s takes exactly 10 steps", (double)a.steps, 10);
    tractor_advance(&a, &in, 0.3, 0.1, &oa);
    check(a.steps == 13, "advance: 0.3 s at hmax 0.1 s takes 3 steps (no tiny extra step)", (double)a.steps, 13);
    tractor_advance(&a, &in, 0.025, 0.01, &oa);
    check(a.steps == 16, "advance: 0.025 s at hmax 0.01 s: 2 full steps and a short one", (double)a.steps, 16);

    tractor_configure(&a, &p);
    tractor_init(&a, &in, &oa);
    tractor_configure(&b, &p);
    tractor_init(&b, &in, &ob);
    tractor_advance(&a, &in, 0.5, 0.01, &oa);
    for (k = 0; k < 50; ++k) tractor_step(&b, &in, 0.01, &ob);
    dev = fabs(oa.speed - ob.speed) + fabs(oa.side_slip_angle - ob.side_slip_angle) + fabs(oa.yaw_rate - ob.yaw_rate);
    check(dev < 1e-12, "advance(0.5 s) = 50 single steps", dev, 0.0);

    tractor_configure(&a, &p);
    tractor_init(&a, &in, &oa);
    tractor_advance(&a, &in, 0.0, 0.01, &oa);
    check_true(a.steps == 0 && oa.speed == 1.0, "advance: H = 0 only evaluates the outputs");
}

static void scheme_and_differential(void)
{
    TractorParams p;
    TractorInputs in = inputs(-250.0, 1.0);
    TractorState sp, sc, st;
    TractorOutputs op, oc, ot;
    double dev;
    tractor_default(&p);
    simulate(&p, &in, 800, 0.01, &sp, &op);
    p.scheme = TRACTOR_SCHEME_CONSISTENT;
    simulate(&p, &in, 800, 0.01, &sc, &oc);
    dev = fabs(op.speed - oc.speed) + fabs(op.side_slip_angle - oc.side_slip_angle) + fabs(op.yaw_rate - oc.yaw_rate);
    check(dev < 1e-7, "consistent scheme reaches the same steady turn as the paper scheme", dev, 0.0);
    check(fabs(oc.speed_dot) + fabs(oc.side_slip_angle_dot) + fabs(oc.yaw_rate_dot) < 1e-7,
          "consistent scheme: steady state", fabs(oc.speed_dot) + fabs(oc.side_slip_angle_dot) + fabs(oc.yaw_rate_dot), 0.0);

    {
        /* in the transient the schemes differ: held forces are first order in h, the
         * consistent scheme is Runge-Kutta-Gill proper */
        double e_paper, e_cons, ref_beta;
        TractorState s1;
        TractorOutputs o1;
        tractor_default(&p);
        p.scheme = TRACTOR_SCHEME_CONSISTENT;
        simulate(&p, &in, 10000, 0.0001, &s1, &o1);
        ref_beta = o1.side_slip_angle;
        simulate(&p, &in, 100, 0.01, &s1, &o1);
        e_cons = fabs(o1.side_slip_angle - ref_beta);
        p.scheme = TRACTOR_SCHEME_PAPER;
        simulate(&p, &in, 100, 0.01, &s1, &o1);
        e_paper = fabs(o1.side_slip_angle - ref_beta);
        printf("     beta at t = 1 s, h = 0.01 s vs h = 1e-4 s consistent: paper scheme off by %.3g rad, consistent by %.3g rad\n",
               e_paper, e_cons);
        check(e_cons < e_paper, "transient: the consistent scheme is closer to the converged solution", e_cons, e_paper);
    }
    /* the thrust rule: H_l = H_r on both axles */
    dev = fabs(op.tire[0].thrust - op.tire[1].thrust) + fabs(op.tire[2].thrust - op.tire[3].thrust);
    /* the root is found to the driveline's slip tolerance: |H_l - H_r| is dH/di times that */
    check(dev < 2e-5, "equal thrust: |H_l - H_r| summed over the axles [N]", dev, 0.0);
    tractor_default(&p);
    p.differential = DIFF_EQUAL_TORQUE;
    simulate(&p, &in, 600, 0.01, &st, &ot);
    dev = fabs(ot.tire[0].torque - ot.tire[1].torque) + fabs(ot.tire[2].torque - ot.tire[3].torque);
    check(dev < 1e-5, "equal torque option: |T_l - T_r| summed over the axles [N m]", dev, 0.0);
    check(fabs(ot.speed_dot) + fabs(ot.side_slip_angle_dot) + fabs(ot.yaw_rate_dot) < 1e-8,
          "equal torque option: steady state", fabs(ot.speed_dot), 0.0);
    printf("     equal torque steady turn: V %.6g m/s, beta %.6g deg, omega %.6g deg/s (equal thrust: %.6g, %.6g, %.6g)\n",
           ot.speed, ot.side_slip_angle / DEG, ot.yaw_rate / DEG, op.speed, op.side_slip_angle / DEG, op.yaw_rate / DEG);
    {
        /* differential kinematics, eqs. (26)-(30): V_c,l + V_c,r = 2 V_c,axle */
        double s = op.tire[2].circ_speed + op.tire[3].circ_speed;
        check(close_to(s, 2.0 * in.nominal_speed, 1e-14, 0.0), "differential: V_c,rl + V_c,rr = 2 v_n (eq. 26)", s, 2.0);
        s = op.tire[0].circ_speed + op.tire[1].circ_speed;
        check(close_to(s, 2.0 * p.lead_ratio * in.nominal_speed, 1e-14, 0.0), "differential: V_c,fl + V_c,fr = 2 kappa v_n (eq. 25)", s, 2.0 * p.lead_ratio);
        s = (op.tire[0].circ_speed - op.tire[0].long_velocity) / op.tire[0].circ_speed;
        check(close_to(s, op.tire[0].slip, 1e-12, 1e-14), "slip i = (V_c - V_f)/V_c (fl)", s, op.tire[0].slip);
    }
}

/* One axle for the differential checks: a tyre size on the default soil with the default
 * wheel options (either changed by the caller), and the contacts of its two wheels. */
typedef struct AxleBench {
    SoilParams s;
    WheelOptions o;
    WheelGeom g;
    WheelSoil w;
    WheelContact cl, cr;
} AxleBench;

static void axle_bench(AxleBench *b, double radius, double width)
{
    soil_default(&b->s);
    wheel_options_default(&b->o);
    b->g = (WheelGeom){ radius, width, TIRE_RIGID, 0.0, 0.0 };
    b->w = (WheelSoil){ &b->g, &b->s, &b->o, 0 };
}

/* The equal-torque fallback at the differential level: a pushed left wheel whose thrust
 * saturates at strongly negative slip. */
static void fallback_checks(void)
{
    AxleBench b;
    AxleSlips a;
    double vf_l = 2.0, vf_r = 1.95, vc = 1.0, tl, tr;
    int st;
    axle_bench(&b, 0.55, 0.28);
    wheel_contact(&b.w, 5000.0, NULL, &b.cl);
    wheel_contact(&b.w, 2000.0, NULL, &b.cr);
    /* the continuous slip law (default): H keeps falling with i < 0, so even this pushed axle
     * has a true equal-thrust root */
    st = driveline_axle_slips(AXLE(&b.w, &b.cl, &b.cr, vf_l, vf_r, vc), NULL, NULL,
                              &a);
    tl = tangential_at(&b.w, &b.cl, a.i_l).H;
    tr = tangential_at(&b.w, &b.cr, a.i_r).H;
    printf("     pushed axle, continuous slip law: status 0x%x i_l %.6g i_r %.6g H_l - H_r %.3g N\n",
           (unsigned)st, a.i_l, a.i_r, tl - tr);
    check(!(st & PHYS_FALLBACK) && fabs(tl - tr) < 1e-6 * 2000.0,
          "differential, continuous slip law: pushed wheel has an equal-thrust root [N]", tl - tr, 0.0);
    /* the paper's law: H stops depending on slip once theta0 reaches theta1, no root */
    b.o.slip_law = SLIP_LAW_PAPER;
    st = driveline_axle_slips(AXLE(&b.w, &b.cl, &b.cr, vf_l, vf_r, vc), NULL, NULL,
                              &a);
    printf("     pushed axle: status 0x%x rule %d i_l %.6g i_r %.6g evals %d\n", (unsigned)st, a.rule, a.i_l, a.i_r, a.evals);
    check_true((st & PHYS_FALLBACK) && a.rule == DIFF_EQUAL_TORQUE,
               "differential: pushed wheel, no equal-thrust root -> equal-torque fallback");
    tl = tangential_at(&b.w, &b.cl, a.i_l).T;
    tr = tangential_at(&b.w, &b.cr, a.i_r).T;
    check(fabs(tl - tr) < 1e-4, "differential fallback: T_l = T_r [N m]", tl - tr, 0.0);
    check(close_to(a.vc_l + a.vc_r, 2.0 * vc, 1e-14, 0.0), "differential fallback: V_c,l + V_c,r = 2 V_c", a.vc_l + a.vc_r, 2.0 * vc);
    st = driveline_axle_slips(AXLE(&b.w, &b.cl, &b.cr, vf_l, vf_r, vc), NULL,
                              &(DiffWarmStart){a.i_l, 0.0, 1, {WHEEL_EQUILIBRIUM_NONE, WHEEL_EQUILIBRIUM_NONE}}, &a);
    check_true((st & PHYS_FALLBACK) != 0, "differential fallback again with the hint (ends checked first)");
    printf("     with hint: evals %d\n", a.evals);

    st = driveline_axle_slips(AXLE(&b.w, &b.cl, &b.cr, 1.0, 0.9, vc), NULL, NULL, &a);
    tl = tangential_at(&b.w, &b.cl, a.i_l).H;
    tr = tangential_at(&b.w, &b.cr, a.i_r).H;
    check(st == PHYS_OK && fabs(tl - tr) < 1e-4, "differential: ordinary case solves H_l = H_r [N]", tl - tr, 0.0);
    printf("     ordinary axle, cold start: evals %d\n", a.evals);
    st = driveline_axle_slips(AXLE(&b.w, &b.cl, &b.cr, 1.0, 0.9, vc), NULL,
                              &(DiffWarmStart){a.i_l + 1e-4, 0.0, 0, {WHEEL_EQUILIBRIUM_NONE, WHEEL_EQUILIBRIUM_NONE}}, &a);
    printf("     ordinary axle, warm start 1e-4 off: evals %d\n", a.evals);
    st = driveline_axle_slips(AXLE(&b.w, &b.cl, &b.cr, 1.0, 0.9, 0.0), NULL, NULL, &a);
    check_true((st & PHYS_NOT_DRIVEN) && a.i_l == WS_SLIP_MIN, "differential: axle not turning -> locked wheels");
}

/* Only true roots: the paper's wheel law jumps at i = 0 (eq. (6) for i >= 0, eqs. (7)-(10)
 * below); on K = 3 mm soil by several hundred N. Scanning the axle speed across the slips
 * where one wheel of an unequally loaded axle crosses 0, every equal-thrust solve must give
 * |H_l - H_r| <= 1e-6 W (a true root) or report the equal-torque fallback: a sign change
 * across the jump is not a root. */
static void jump_roots(void)
{
    AxleBench b;
    AxleSlips a;
    int k, taken_at_jump = 0, fallbacks = 0;
    double worst = 0.0;
    axle_bench(&b, 0.40, 0.20);
    b.s.K = 0.003;
    b.o.slip_law = SLIP_LAW_PAPER;   /* the law with the jump; the default one is continuous */
    wheel_contact(&b.w, 5300.0, NULL, &b.cl);
    wheel_contact(&b.w, 4300.0, NULL, &b.cr);
    for (k = 0; k <= 400; ++k) {
        double vc = 0.99 + 0.06 * k / 400.0, hl, hr;
        int st = driveline_axle_slips(AXLE(&b.w, &b.cl, &b.cr, 1.0, 1.04, vc), NULL,
                                      NULL, &a);
        if (st & PHYS_FALLBACK) { ++fallbacks; continue; }
        hl = tangential_at(&b.w, &b.cl, a.i_l).H;
        hr = tangential_at(&b.w, &b.cr, a.i_r).H;
        if (fabs(hl - hr) > 1e-6 * 0.5 * (b.cl.W + b.cr.W)) ++taken_at_jump;
        if (fabs(hl - hr) > worst) worst = fabs(hl - hr);
    }
    printf("     K = 3 mm axle scan: %d fallbacks, worst |H_l - H_r| of accepted roots %.3g N\n",
           fallbacks, worst);
    check(taken_at_jump == 0, "differential: no jump of H taken as an equal-thrust root (K = 3 mm)",
          taken_at_jump, 0);
    check_true(fallbacks > 0, "differential: the jump cases fall back to equal torque");
}

static void episode_logging(void)
{
    TractorParams p;
    TractorInputs in = inputs(-450.0, 3.0);
    TractorState st;
    TractorOutputs o;
    int k, rising = 0, news = 0;
    unsigned prev;
    tractor_default(&p);
    tractor_configure(&st, &p);
    prev = tractor_init(&st, &in, &o);
    for (k = 0; k < 300; ++k) {
        unsigned s = tractor_step(&st, &in, 0.01, &o);
        /* per axle bit: front and rear episodes may overlap */
        rising += ((s & PHYS_FALLBACK) && !(prev & PHYS_FALLBACK))
                  + ((s & PHYS_FALLBACK_REAR) && !(prev & PHYS_FALLBACK_REAR));
        news += ((o.status_new & PHYS_FALLBACK) != 0) + ((o.status_new & PHYS_FALLBACK_REAR) != 0);
        prev = s;
    }
    printf("     4WS -450 deg 3 m/s: status seen 0x%x, fallback episodes %d\n", st.status_seen, rising);
    check(news == rising, "status_new flags each episode once (fallback)", news, rising);
    check_true(outputs_finite(&o), "4WS -450 deg 3 m/s (spin): outputs finite");
}

/* v_n = 0: at rest, braked to rest, driving off again; a pull beyond the soil, a steering
 * wheel beyond the lock, NaN/Inf inputs. */
static void robustness_inputs(void)
{
    TractorParams p;
    TractorInputs in;
    TractorState st;
    TractorOutputs o;
    unsigned s;
    int k;

    tractor_default(&p);
    in = inputs(-250.0, 0.0);
    s = simulate(&p, &in, 200, 0.01, &st, &o);
    check_true(outputs_finite(&o) && (s & PHYS_LOW_SPEED) && (s & PHYS_NOT_DRIVEN) && o.speed == 0.0
               && o.yaw_rate == 0.0 && o.position_x == 0.0 && o.position_y == 0.0,
               "v_n = 0 from the start: held at rest (V = omega = 0, no creep), PHYS_LOW_SPEED, PHYS_NOT_DRIVEN");
    in = inputs(-250.0, 1.0);
    simulate(&p, &in, 200, 0.01, &st, &o);
    in.nominal_speed = 0.0;   /* engine stopped while turning: locked wheels brake it */
    for (k = 0; k < 300; ++k) s = tractor_step(&st, &in, 0.01, &o);
    check_true(outputs_finite(&o) && o.speed == 0.0 && o.yaw_rate == 0.0,
               "v_n 1 -> 0 while turning (V -> 0): comes to rest, finite");
    printf("     at rest %.3g m from the start, heading %.4g deg, status 0x%x\n", hypot(o.position_x, o.position_y), o.heading / DEG, s);
    in.nominal_speed = 0.5;   /* and drives off again from rest */
    for (k = 0; k < 300; ++k) s = tractor_step(&st, &in, 0.01, &o);
    check_true(outputs_finite(&o) && o.speed > 0.3, "drives off again from rest (v_n 0 -> 0.5 m/s)");
    printf("     after 3 s: V %.4g m/s, beta %.4g deg, omega %.4g deg/s, status 0x%x\n", o.speed, o.side_slip_angle / DEG, o.yaw_rate / DEG, s);

    in = inputs(-250.0, 1.0);
    in.hitch_force_x = -3.0e4;   /* far more than the soil can take: dragged backwards */
    s = simulate(&p, &in, 500, 0.01, &st, &o);
    check_true(outputs_finite(&o) && o.speed >= 0.0, "30 kN drawbar pull (tractor dragged backwards): finite");
    printf("     dragged: status 0x%x V %.3g m/s, beta %.4g deg\n", s, o.speed, o.side_slip_angle / DEG);

    in = inputs(-1.0e5, 1.0);
    s = simulate(&p, &in, 100, 0.01, &st, &o);
    check_true(outputs_finite(&o) && (s & PHYS_STEER_LOCK), "huge steering wheel angle: lock, finite");

    in = inputs(-250.0, 1.0);
    in.steering_wheel_angle = NAN; in.nominal_speed = INFINITY; in.hitch_force_y = NAN;
    s = simulate(&p, &in, 10, 0.01, &st, &o);
    check_true(outputs_finite(&o) && (s & PHYS_BAD_INPUT), "NaN/Inf inputs: PHYS_BAD_INPUT, finite");
}

/* Lift-off (flagged, and a lifted wheel carries nothing); 30 m/s at full lock; parameters
 * refused between two steps. */
static void robustness_parameters(void)
{
    TractorParams p;
    TractorInputs in;
    TractorState st, keep;
    TractorOutputs o;
    unsigned s;
    int k;

    tractor_default(&p);
    in = inputs(-450.0, 3.0);
    p.cg_height = 6.0;
    s = simulate(&p, &in, 300, 0.01, &st, &o);
    check_true(outputs_finite(&o) && (s & PHYS_WHEEL_LIFTED), "huge cgHeight: wheel lift-off flagged, finite");
    {
        int w, lifted = 0, zero = 1;
        TractorState s2 = st;
        TractorOutputs o2;
        for (k = 0; k < 300 && !lifted; ++k) {
            tractor_step(&s2, &in, 0.01, &o2);
            for (w = 0; w < TIRE_COUNT; ++w) {
                const TireOutputs *t = &o2.tire[w];
                if (!(t->status & PHYS_WHEEL_LIFTED)) continue;
                ++lifted;
                zero &= t->normal_load == 0.0 && t->tractive_force == 0.0 && t->lateral_force == 0.0
                     && t->thrust == 0.0 && t->torque == 0.0;
            }
        }
        check_true(lifted > 0 && zero, "huge cgHeight: a lifted wheel reports W = 0 and zero forces");
    }
    p.cg_height = 0.7;
    in = inputs(-450.0, 30.0);
    s = simulate(&p, &in, 300, 0.01, &st, &o);
    check_true(outputs_finite(&o), "30 m/s at full lock: finite");
    printf("     30 m/s: status seen 0x%x\n", s);

    in = inputs(-250.0, 1.0);
    simulate(&p, &in, 10, 0.01, &st, &o);
    keep = st;
    p.cg_ratio = 1.0;
    check_true(tractor_configure(&st, &p) != NULL, "invalid parameters: tractor_configure refuses them");
    s = tractor_step(&st, &in, 0.01, &o);
    check_true(s == PHYS_BAD_PARAMS && st.V == keep.V && st.X == keep.X && outputs_finite(&o),
               "invalid parameters: PHYS_BAD_PARAMS, state kept, outputs finite");
}

static void robustness(void)
{
    robustness_inputs();
    robustness_parameters();
}

static void validation(void)
{
    TractorParams p, q;
    const char *why;
    tractor_default(&p);
    why = tractor_validate(&p);
    check_true(why == NULL, "validate: defaults accepted");
#define REJECT(field, value)                                                    \
    do {                                                                        \
        q = p; q.field = value; why = tractor_validate(&q);                     \
        ++checks;                                                               \
        printf("%s validate rejects %s = %g: %s\n", why ? "PASS" : "FAIL", #field, \
               (double)(value), why ? why : "(accepted)");                      \
        if (!why) ++failures;                                                   \
    } while (0)
    REJECT(cg_ratio, 0.0);
    REJECT(cg_ratio, 1.0);
    REJECT(cg_ratio, NAN);
    REJECT(mass, 0.0);
    REJECT(mass, -1.0);
    REJECT(yaw_inertia, 0.0);
    REJECT(wheelbase, 0.0);
    REJECT(tread_front, 0.0);
    REJECT(tread_rear, -1.0);
    REJECT(front_radius, 0.0);
    REJECT(rear_radius, NAN);
    REJECT(front_width, 0.0);
    REJECT(rear_width, -0.1);
    REJECT(steering_ratio, 0.0);
    REJECT(phase_change_angle, 0.0);
    REJECT(steering_lock, 0.0);
    REJECT(lead_ratio, 0.0);
    REJECT(roll_share_front, 1.5);
    REJECT(step_size, 0.0);
    REJECT(steering_mode, 3);
    REJECT(differential, 0);
    REJECT(scheme, 7);
    REJECT(soil.K, 0.0);
    REJECT(soil.phi, 0.0);
    REJECT(soil.aw, 0.4);
    REJECT(soil.n, 0.0);
    REJECT(soil.c, NAN);
#undef REJECT
}

static void hitch_checks(void)
{
    TractorParams p;
    TractorInputs in = inputs(0.0, 1.0);
    TractorState st;
    TractorOutputs o;
    double lf, lr, wf, want, tire_fx = 0.0;
    int w;
    tractor_default(&p);
    in.hitch_force_x = -1500.0;
    simulate(&p, &in, 1500, 0.01, &st, &o);
    lf = p.cg_ratio * p.wheelbase; lr = p.wheelbase - lf;
    wf = o.tire[0].normal_load + o.tire[1].normal_load;
    want = p.mass * TRACTOR_GRAVITY * lr / p.wheelbase - (p.mass * st.ax * p.cg_height - in.hitch_force_x * p.hitch_height) / p.wheelbase;
    check(close_to(wf, want, 1e-12, 0.0), "drawbar pull: front axle load of section 7", wf, want);
    check(wf < p.mass * TRACTOR_GRAVITY * lr / p.wheelbase, "drawbar pull unloads the front axle", wf, p.mass * TRACTOR_GRAVITY * lr / p.wheelbase);
    for (w = 0; w < TIRE_COUNT; ++w) tire_fx += o.tire[w].tractive_force;
    check(close_to(tire_fx, -in.hitch_force_x, 1e-8, 1e-6), "drawbar pull: steady, tire tractive forces balance the draft [N]", tire_fx, -in.hitch_force_x);
    printf("     straight with 1.5 kN draft: V %.6g m/s, rear slip %.6g\n", o.speed, o.tire[2].slip);
    in = inputs(0.0, 1.0);
    in.hitch_force_y = 200.0;
    tractor_configure(&st, &p);
    tractor_init(&st, &in, &o);
    {
        double fx, fy, mz;
        tire_force_sums(&p, &o, &fx, &fy, &mz);
        check(close_to(o.moment_z - mz, -p.hitch_offset * in.hitch_force_y, 1e-12, 1e-9)
              && close_to(o.force_y - fy, 200.0, 1e-12, 1e-9) && fabs(o.force_x - fx) < 1e-9,
              "hitch side force joins F_y and the yaw moment -l_h F_hy", o.moment_z - mz,
              -p.hitch_offset * in.hitch_force_y);
        check(close_to(o.tire[TIRE_RL].normal_load - o.tire[TIRE_RR].normal_load,
                       2.0 * in.hitch_force_y * p.hitch_height / p.tread_rear, 1e-9, 1e-9), "hitch side force: lateral transfer (F_hy h_h) to the left",
              o.tire[TIRE_RL].normal_load - o.tire[TIRE_RR].normal_load, 2.0 * in.hitch_force_y * p.hitch_height / p.tread_rear);
    }
    check(o.hitch_velocity_y == o.speed * sin(o.side_slip_angle) - o.yaw_rate * p.hitch_offset,
          "hitch velocity v_y = V sin(beta) - omega l_h", o.hitch_velocity_y, 0.0);
}


/* The evaluation cache follows every parameter: wheel.slipLaw, wheel.stressModel,
 * wheel.slipSinkage, wheel.maxStressC1/C2 are tunable, so a change between two calls at the
 * same state (tractor_configure in between) must give the new law's forces (before: the
 * cached ones). */
static void cache_follows_wheel_options(void)
{
    TractorParams p;
    TractorInputs in = inputs(-150.0, 0.41);
    TractorState st;
    TractorOutputs o1, o2, o3;
    tractor_default(&p);
    p.soil.K = 0.003;
    tractor_configure(&st, &p);
    tractor_init(&st, &in, &o1);
    tractor_advance(&st, &in, 1.0, p.step_size, &o1);
    p.wheel.slip_law = SLIP_LAW_PAPER;
    tractor_configure(&st, &p);
    tractor_outputs(&st, &in, &o2);
    {
        TractorState fresh = st;
        fresh.cache_valid = 0;
        tractor_outputs(&fresh, &in, &o3);
    }
    check(close_to(o2.force_x, o3.force_x, 1e-9, 1e-9),
          "slipLaw changed at the same state: force x from the new law",
          o2.force_x, o3.force_x);
    check_true(o2.force_x != o1.force_x, "slipLaw changed: the force x differs from the old law's");
    p.wheel.slip_law = 3;   /* not a law: refused, not computed with the last good set */
    check_true(tractor_configure(&st, &p) != NULL
               && (tractor_outputs(&st, &in, &o2) & PHYS_BAD_PARAMS) != 0,
               "slipLaw = 3 set between two calls is refused (PHYS_BAD_PARAMS)");
}

/* tractor_restore (a state from outside): the configuration it carries is not trusted, so
 * written-over parameters and geometry are derived again from the caller's parameters, and
 * the dynamic state, warm starts and cache are kept: the restored state is bitwise the saved
 * one and continues bit for bit. tractor_configure with the same values drops the cache. */
static void restore_rederives(void)
{
    TractorParams p;
    TractorInputs in = inputs(-250.0, 1.0);
    TractorState saved, forged;
    TractorOutputs o1, o2;
    memset(&saved, 0, sizeof saved);   /* as the FMU's model state: padding defined */
    tractor_default(&p);
    tractor_configure(&saved, &p);
    tractor_init(&saved, &in, &o1);
    tractor_advance(&saved, &in, 0.5, p.step_size, &o1);
    forged = saved;
    forged.params.mass = 1.0e9;
    forged.params.soil.K = 7.0;
    forged.geometry.lf = 1.0e9;
    forged.geometry.x[TIRE_RL] = 5.0;
    forged.geometry.wheel[1].r = 0.0;
    forged.geometry.steer.lock = -1.0;
    forged.geometry.steer.mode = 7;
    forged.steer.delta[TIRE_FL] = 1.0;   /* the kept steer angles are derived again too */
    forged.steer.status = 0x7f;
    check_true(saved.steer_valid == 1, "restore: the saved state keeps steer angles");
    check_true(tractor_restore(&forged, &p) == NULL && memcmp(&forged, &saved, sizeof saved) == 0,
               "restore: a written-over configuration is derived again, the rest kept bitwise");
    memset(&o1, 0, sizeof o1);   /* padding defined: the outputs are compared bytewise */
    memset(&o2, 0, sizeof o2);
    tractor_step(&saved, &in, 0.01, &o1);
    tractor_step(&forged, &in, 0.01, &o2);
    check_true(memcmp(&o1, &o2, sizeof o1) == 0 && memcmp(&forged, &saved, sizeof saved) == 0,
               "restore: the restored state continues bit for bit");
    forged.params.soil.K = -1.0;
    check_true(tractor_restore(&forged, &forged.params) != NULL && !forged.configured
               && (tractor_step(&forged, &in, 0.01, &o2) & PHYS_BAD_PARAMS) != 0,
               "restore: parameters that fail validation leave it unconfigured (PHYS_BAD_PARAMS)");
    check_true(tractor_configure(&saved, &p) == NULL && saved.cache_valid == 0,
               "configure: drops the evaluation cache");
    check_true(saved.steer_valid == 0, "configure: drops the kept steer angles");
}

/* The kept steer angles (TractorState.steer) follow the steering input: a step at another
 * angle, at -0 after +0, and after a change of the steering set-up gives the angles a state
 * that never kept any gives. */
static void steer_angles_follow_input(void)
{
    TractorParams p;
    TractorState st, fresh;
    TractorOutputs o, of;
    TractorInputs in = inputs(-250.0, 1.0);
    const double angles[] = { -250.0 * DEG, -300.0 * DEG, 0.0, -0.0, 120.0 * DEG };
    int k, w, same = 1;
    tractor_default(&p);
    simulate(&p, &in, 5, 0.01, &st, &o);
    for (k = 0; k < 5; ++k) {
        SteerAngles want;
        in.steering_wheel_angle = angles[k];
        tractor_step(&st, &in, 0.01, &o);
        (void)steering_angles(&st.geometry.steer, angles[k], &want);
        for (w = 0; w < TIRE_COUNT; ++w)
            same &= memcmp(&o.tire[w].steer_angle, &want.delta[w], sizeof(double)) == 0;
    }
    check_true(same, "steer angles: each step's are those of its own steering input");
    p.steering_ratio *= 1.5;   /* the same input, another set-up */
    tractor_configure(&st, &p);
    tractor_step(&st, &in, 0.01, &o);
    simulate(&p, &in, 0, 0.01, &fresh, &of);
    same = 1;
    for (w = 0; w < TIRE_COUNT; ++w)
        same &= o.tire[w].steer_angle == of.tire[w].steer_angle;
    check_true(same, "steer angles: a new steering ratio gives the new angles at the same input");
}

/* Under wheel.stressModel = wongReece the state keeps each wheel's last equilibrium
 * (TractorState.slip_equilibrium, where the next step's sinkage solves start): after an
 * evaluation they are its wheels' entry angles and loads, with a measured slope; a second
 * evaluation of the same state and inputs starts every solve there and accepts it unmoved
 * (the same entry angles, bit for bit); and the paper's stresses keep none. */
static void wong_reece_keeps_equilibria(void)
{
    TractorParams p;
    TractorInputs in = inputs(-250.0, 1.0);
    TractorState st;
    TractorOutputs o1, o2;
    int w, kept = 1, same = 1;
    tractor_default(&p);
    p.wheel.stress_model = STRESS_WONG_REECE;
    tractor_configure(&st, &p);
    tractor_init(&st, &in, &o1);
    tractor_advance(&st, &in, 1.0, p.step_size, &o1);
    tractor_outputs(&st, &in, &o1);
    for (w = 0; w < TIRE_COUNT; ++w) {
        const WheelEquilibrium *e = &st.slip_equilibrium[w];
        kept &= e->theta1 == o1.tire[w].entry_angle && e->W == o1.tire[w].normal_load
                && e->i == o1.tire[w].slip && e->slope > 0.2 && e->slope < 50.0;
    }
    check(kept, "wongReece: the state keeps each wheel's equilibrium of the last evaluation",
          kept, 1);
    tractor_configure(&st, &p);   /* the same values: the cache goes, the warm starts stay */
    tractor_outputs(&st, &in, &o2);
    for (w = 0; w < TIRE_COUNT; ++w) same &= o2.tire[w].entry_angle == o1.tire[w].entry_angle;
    check(same && o2.wheel_evals == 4, "wongReece: the same state again: one trial a wheel, "
          "started and accepted at the kept equilibria", o2.wheel_evals, 4);
    p.wheel.stress_model = STRESS_PAPER;
    tractor_configure(&st, &p);
    tractor_init(&st, &in, &o1);
    tractor_advance(&st, &in, 0.5, p.step_size, &o1);
    check_true(st.slip_equilibrium[0].theta1 == 0.0 && st.slip_equilibrium[3].W == 0.0,
               "paper: the state keeps no equilibrium");
}

int main(int argc, char **argv)
{
    const char *ref = argc > 1 ? argv[1] : "fmu_test/reference/tractor_reference.csv";
    steering_checks();
    initial_values();
    reference_cases(ref);
    phase_change_identity();
    mirror_and_straight();
    advance_checks();
    scheme_and_differential();
    fallback_checks();
    jump_roots();
    episode_logging();
    hitch_checks();
    robustness();
    validation();
    cache_follows_wheel_options();
    restore_rederives();
    steer_angles_follow_input();
    wong_reece_keeps_equilibria();
    return checks_summary("test_tractor");
}
