/* The linearised steady turn (docs/vehicle_motion.md sections 4 and 6): the steady state of
 * eqs. (1)-(3), (35) with the loads of section 7 following the accelerations instantly, found
 * by Newton's method on x = (V, beta, omega, a_x, a_y) with the residual
 *     (dV/dt, dbeta/dt, domega/dt, a_x - F_x/m, a_y - F_y/m),
 * and the eigenvalues of its Jacobian reduced to (V, beta, omega) (the loads eliminated: the
 * Schur complement J_yy - J_ya J_aa^-1 J_ay), by finite differences of tractor_outputs.
 *
 * Checks, K = 3 mm (soil.shearModulus = 0.003 m):
 *  - 4WS -150 deg, 0.41 m/s: three real eigenvalues of -130 ... -210 1/s, so the paper
 *    scheme's explicit step of 0.01 s is at its stability edge (h |lambda| ~ 2) and has to
 *    sub-step (section 6);
 *  - 4WS -350 deg, 3 m/s: a complex pair with a positive real part (0.095 +- 1.26i 1/s), so the
 *    steady state is unstable and the turn ends on a limit cycle of the equations (section 4).
 * Prints the eigenvalues; exits non-zero on a failure.
 */
#include "tractor.h"
#include "c_test_util.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846



typedef struct Case {
    TractorParams p;
    TractorInputs in;
    TractorState base;
} Case;

static void residual(Case *c, const double x[5], double r[5])
{
    TractorState st = c->base;
    TractorOutputs o;
    st.V = x[0]; st.beta = x[1]; st.omega = x[2]; st.ax = x[3]; st.ay = x[4];
    st.cache_valid = 0;
    tractor_outputs(&st, &c->in, &o);
    r[0] = o.speed_dot;
    r[1] = o.side_slip_angle_dot;
    r[2] = o.yaw_rate_dot;
    r[3] = x[3] - o.force_x / c->p.mass;
    r[4] = x[4] - o.force_y / c->p.mass;
}

static void jacobian(Case *c, const double x[5], double J[5][5])
{
    double r0[5], r1[5];
    int i, j;
    residual(c, x, r0);
    for (j = 0; j < 5; ++j) {
        double xx[5], h = 1e-7 * (fabs(x[j]) + 1e-3);
        memcpy(xx, x, sizeof xx);
        xx[j] += h;
        residual(c, xx, r1);
        for (i = 0; i < 5; ++i) J[i][j] = (r1[i] - r0[i]) / h;
    }
}

/* Gaussian elimination with partial pivoting, n <= 5: solves A z = b in place (b <- z). */
static void solve(int n, double A[5][5], double b[5])
{
    int i, j, k;
    for (k = 0; k < n; ++k) {
        int pv = k;
        double t;
        for (i = k + 1; i < n; ++i) if (fabs(A[i][k]) > fabs(A[pv][k])) pv = i;
        for (j = 0; j < n; ++j) { t = A[k][j]; A[k][j] = A[pv][j]; A[pv][j] = t; }
        t = b[k]; b[k] = b[pv]; b[pv] = t;
        for (i = k + 1; i < n; ++i) {
            double m = A[i][k] / A[k][k];
            for (j = k; j < n; ++j) A[i][j] -= m * A[k][j];
            b[i] -= m * b[k];
        }
    }
    for (k = n - 1; k >= 0; --k) {
        for (j = k + 1; j < n; ++j) b[k] -= A[k][j] * b[j];
        b[k] /= A[k][k];
    }
}

/* The steady state near the mean of the last 10 s of a 30 s run (damped Newton). Returns the
 * final residual norm. */
static double steady_state(Case *c, double x[5])
{
    TractorOutputs o;
    double acc[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, nr = INFINITY;
    int k, it;
    tractor_configure(&c->base, &c->p);
    tractor_init(&c->base, &c->in, &o);
    tractor_advance(&c->base, &c->in, 20.0, c->p.step_size, &o);
    for (k = 0; k < 1000; ++k) {
        tractor_advance(&c->base, &c->in, 0.01, c->p.step_size, &o);
        acc[0] += c->base.V; acc[1] += c->base.beta; acc[2] += c->base.omega;
        acc[3] += c->base.ax; acc[4] += c->base.ay;
    }
    for (k = 0; k < 5; ++k) x[k] = acc[k] / 1000.0;
    for (it = 0; it < 60; ++it) {
        double r[5], J[5][5], d[5], lam = 1.0;
        residual(c, x, r);
        nr = 0.0;
        for (k = 0; k < 5; ++k) nr += fabs(r[k]);
        if (nr < 1e-10) break;
        jacobian(c, x, J);
        for (k = 0; k < 5; ++k) d[k] = -r[k];
        solve(5, J, d);
        for (k = 0; k < 5; ++k) if (fabs(d[k]) * lam > 0.2) lam = 0.2 / fabs(d[k]);
        for (k = 0; k < 5; ++k) x[k] += lam * d[k];
    }
    return nr;
}

/* Eigenvalues of a 3x3 matrix: roots of lambda^3 - t lambda^2 + m lambda - d (Cardano). */
static void eig3(double A[3][3], double complex ev[3])
{
    double t = A[0][0] + A[1][1] + A[2][2];
    double m = A[0][0] * A[1][1] - A[0][1] * A[1][0] + A[0][0] * A[2][2] - A[0][2] * A[2][0]
             + A[1][1] * A[2][2] - A[1][2] * A[2][1];
    double d = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1])
             - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
             + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    /* lambda = y + t/3: y^3 + P y + Q = 0 */
    double P = m - t * t / 3.0, Q = -2.0 * t * t * t / 27.0 + t * m / 3.0 - d;
    double complex D = csqrt((double complex)(Q * Q / 4.0 + P * P * P / 27.0));
    double complex u = cpow(-Q / 2.0 + D, 1.0 / 3.0), v;
    double complex w = -0.5 + 0.5 * sqrt(3.0) * I;
    int k;
    if (cabs(u) < 1e-300) u = cpow(-Q / 2.0 - D, 1.0 / 3.0);
    v = cabs(u) > 0.0 ? -P / (3.0 * u) : 0.0;
    for (k = 0; k < 3; ++k) {
        ev[k] = u + v + t / 3.0;
        u *= w;
        v *= conj(w);
    }
}

static void modes(double sw_deg, double vn, double complex ev[3], double x[5])
{
    Case c;
    double J[5][5], A[3][3], Jaa[5][5], col[5];
    double nr;
    int i, j;
    tractor_default(&c.p);
    c.p.soil.K = 0.003;
    c.p.scheme = TRACTOR_SCHEME_CONSISTENT;
    c.p.step_size = 0.002;
    c.in.steering_wheel_angle = sw_deg * PI / 180.0;
    c.in.nominal_speed = vn;
    c.in.hitch_force_x = c.in.hitch_force_y = 0.0;
    nr = steady_state(&c, x);
    jacobian(&c, x, J);
    /* A = J_yy - J_ya J_aa^-1 J_ay */
    for (j = 0; j < 3; ++j) {
        memset(Jaa, 0, sizeof Jaa);
        Jaa[0][0] = J[3][3]; Jaa[0][1] = J[3][4]; Jaa[1][0] = J[4][3]; Jaa[1][1] = J[4][4];
        col[0] = J[3][j]; col[1] = J[4][j];
        solve(2, Jaa, col);
        for (i = 0; i < 3; ++i) A[i][j] = J[i][j] - (J[i][3] * col[0] + J[i][4] * col[1]);
    }
    eig3(A, ev);
    printf("K = 3 mm, 4WS %g deg, %g m/s: steady V %.6f m/s, beta %.6f rad, omega %.6f rad/s "
           "(residual %.1e); eigenvalues %.4f%+.4fi, %.4f%+.4fi, %.4f%+.4fi 1/s\n",
           sw_deg, vn, x[0], x[1], x[2], nr, creal(ev[0]), cimag(ev[0]), creal(ev[1]),
           cimag(ev[1]), creal(ev[2]), cimag(ev[2]));
    check_true(nr < 1e-8, "Newton found the steady state");
}

int main(void)
{
    double complex ev[3];
    double x[5], max_re = -INFINITY, max_im = 0.0, min_re = INFINITY;
    int k;

    modes(-150.0, 0.41, ev, x);
    for (k = 0; k < 3; ++k) {
        if (creal(ev[k]) > max_re) max_re = creal(ev[k]);
        if (creal(ev[k]) < min_re) min_re = creal(ev[k]);
        if (fabs(cimag(ev[k])) > max_im) max_im = fabs(cimag(ev[k]));
    }
    check_true(fabs(x[0] - 0.4135295) < 1e-6, "-150 deg 0.41 m/s: V = 0.4135295 m/s (> v_n)");
    check_true(max_im < 1e-6 * fabs(min_re) && max_re < -100.0 && min_re > -250.0,
               "-150 deg 0.41 m/s: three real eigenvalues in [-250, -100] 1/s (stiff)");

    modes(-350.0, 3.0, ev, x);
    max_re = -INFINITY;
    max_im = 0.0;
    for (k = 0; k < 3; ++k) {
        if (fabs(cimag(ev[k])) > 0.5 && creal(ev[k]) > max_re) max_re = creal(ev[k]);
        if (fabs(cimag(ev[k])) > max_im) max_im = fabs(cimag(ev[k]));
    }
    check_true(max_re > 0.05 && max_re < 0.15 && max_im > 1.1 && max_im < 1.4,
               "-350 deg 3 m/s: an unstable complex pair, Re in (0.05, 0.15), Im in (1.1, 1.4)");
    return checks_summary("test_linearized_modes");
}
