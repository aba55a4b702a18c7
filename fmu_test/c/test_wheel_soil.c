/* Standalone tests of the wheel-soil physics (docs/model.md section 6).
 *
 *   gcc -std=c99 -O2 -Isources/physics fmu_test/c/test_wheel_soil.c \
 *       sources/physics/wheel_soil.c sources/physics/soil.c sources/physics/numerics.c \
 *       build/generated/gauss_tables.c -lm -o test_wheel_soil
 *   ./test_wheel_soil fmu_test/reference/wheel_reference.csv
 *
 * (build/generated/gauss_tables.c: made by `make`, or scripts/gen_gauss_tables.py.)
 * Prints every check; exits non-zero if any fails. */
#define _POSIX_C_SOURCE 199309L   /* clock_gettime, in c_test_util.h */
#include "wheel_soil.h"
#include "numerics.h"
#define C_TEST_DIGITS 10   /* got/want in the check lines */
#include "c_test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* The contact for load W, then the forces at (i, alpha): the two operations in a row. */
static int contact_and_forces(const WheelSoil *w, double W, double i, double alpha,
                              WheelContact *c, WheelForces *f)
{
    wheel_contact(w, W, NULL, c);
    return wheel_forces(w, c, i, alpha, NULL, f);
}

static int all_finite(const WheelContact *c, const WheelForces *f)
{
    return isfinite(c->W) && isfinite(c->Z) && isfinite(c->theta1) && isfinite(c->theta2)
        && isfinite(f->theta0) && isfinite(f->a) && isfinite(f->W) && isfinite(f->H)
        && isfinite(f->R) && isfinite(f->F) && isfinite(f->S) && isfinite(f->T);
}

/* |got - want| relative to |want|, with an absolute floor for values near zero */
static double rel_dev(double got, double want, double floor_abs)
{
    return fabs(got - want) / fmax(fabs(want), floor_abs);
}

/* ---------------------------------------------------------------------------------- */
/* 1. The reference table                                                             */
/* ---------------------------------------------------------------------------------- */

/* The numbers of one CSV row into v[0..n): the count read. */
static int parse_row(const char *line, double *v, int n)
{
    const char *p = line;
    char *end;
    int k = 0;
    while (k < n) {
        v[k] = strtod(p, &end);
        if (end == p) break;
        ++k;
        p = end;
        if (*p == ',') ++p;
    }
    return k;
}

static void test_reference(const char *path)
{
    enum { NCOL = 13 };
    static const char *names[8] = {"sinkage_m", "entryAngle_rad", "exitAngle_rad", "thrust_N",
                                   "rollingResistance_N", "tractiveForce_N", "lateralForce_N",
                                   "torque_Nm"};
    double maxdev[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    char line[1024], what[160];
    int rows = 0, bad_rows = 0, k;
    FILE *fp = fopen(path, "r");

    printf("\n== 1. reference %s (0.5 %% relative, 1e-3 absolute floor)\n", path);
    if (!fp) {
        check(0, "reference file opens", 0.0, 1.0);
        return;
    }
    if (!fgets(line, sizeof line, fp)) line[0] = 0;   /* header */
    while (fgets(line, sizeof line, fp)) {
        double v[NCOL], got[8];
        WheelGeom g;
        SoilParams s;
        WheelOptions o;
        WheelContact c;
        WheelForces f;
        int row_ok = 1;
        if (parse_row(line, v, NCOL) < NCOL) continue;
        g.r = v[0]; g.b = v[1]; g.tire_model = TIRE_RIGID; g.p_i = g.p_c = 0.0;
        soil_default(&s);
        wheel_options_default(&o);
        o.slip_law = SLIP_LAW_PAPER;   /* the reference used the paper's eqs. (7)-(10) */
        contact_and_forces(WS(&g, &s, &o), v[2], v[3], v[4] * DEG, &c, &f);
        got[0] = c.Z; got[1] = c.theta1; got[2] = c.theta2; got[3] = f.H; got[4] = f.R;
        got[5] = f.F; got[6] = f.S; got[7] = f.T;
        for (k = 0; k < 8; ++k) {
            double floor_abs = k < 3 ? 1e-9 : 1e-3;
            double d = rel_dev(got[k], v[5 + k], floor_abs);
            if (d > maxdev[k]) maxdev[k] = d;
            if (d > 0.005) {
                row_ok = 0;
                printf("  row i=%g alpha=%g deg: %s got %.9g ref %.9g (%.3g %%)\n", v[3], v[4],
                       names[k], got[k], v[5 + k], 100.0 * d);
            }
        }
        ++rows;
        if (!row_ok) ++bad_rows;
    }
    fclose(fp);
    snprintf(what, sizeof what, "reference rows read (%d)", rows);
    check(rows > 0, what, rows, 32);
    for (k = 0; k < 8; ++k) {
        snprintf(what, sizeof what, "reference max rel deviation %s", names[k]);
        check(maxdev[k] <= 0.005, what, maxdev[k], 0.0);
    }
    check(bad_rows == 0, "reference rows outside 0.5 %", bad_rows, 0);
}

/* ---------------------------------------------------------------------------------- */
/* 2. W recomputed from the stress integrals                                          */
/* ---------------------------------------------------------------------------------- */

static const double loads[] = {500, 1000, 2000, 3500, 5000, 7500, 10000, 12500, 15000};
#define NLOADS ((int)(sizeof loads / sizeof loads[0]))

static void slip_grid(double *sl, int *n)
{
    int k, m = 0;
    for (k = -50; k <= 90; k += 5) sl[m++] = k / 100.0;
    sl[m++] = -0.001; sl[m++] = -1e-5; sl[m++] = 1e-5; sl[m++] = 0.001;
    sl[m++] = -0.03; sl[m++] = -0.015;
    *n = m;
}

/* An independent, deliberately plain evaluation of eqs. (4)-(21) from the library's `a` and
 * theta0: composite Simpson with 2000 panels per piece, pieces split at 0 and theta0. */
typedef struct Independent { double W, H, R, S, T; } Independent;

static double ind_tau(const SoilParams *s, double sig, double j)
{
    double m = (s->c + sig * tan(s->phi)) * (1.0 - exp(-fabs(j) / s->K));
    return j < 0.0 ? -m : m;
}

static void ind_integrand(const WheelSoil *w, const WheelContact *c, double i, double alpha,
                          double a, double th0, double th, double *v)
{
    const SoilParams *s = w->soil;
    double r = w->geom->r, t1 = c->theta1, t2 = c->theta2;
    double sig = a * (th - t1) * (th - t2);
    double j, tau, jl, taul;
    int front;
    if (i >= 0.0 || w->options->slip_law == SLIP_LAW_CONTINUOUS) {   /* eq. (6) */
        j = r * ((t1 - th) - (1.0 - i) * (sin(t1) - sin(th)));
        front = 1;
    } else if (th >= th0) {
        double kp = ((1.0 - i) * (sin(t1) - sin(th0)) / (t1 - th0) - 1.0) / (1.0 - i);
        j = r * ((t1 - th) * (1.0 + (1.0 - i) * kp) - (1.0 - i) * (sin(t1) - sin(th)));
        front = 1;
    } else {
        j = r * ((th0 - th) - (1.0 - i) * (sin(th0) - sin(th)));
        front = 0;
    }
    tau = ind_tau(s, sig, j);
    jl = r * (1.0 - i) * tan(alpha) * (t1 - th);
    taul = -ind_tau(s, sig, jl);
    v[0] = sig * cos(th) + tau * sin(th);                        /* W, eqs. (15)-(16) */
    v[1] = (front ? tau * cos(th) : 0.0) - (th < 0.0 ? sig * sin(th) : 0.0);   /* H */
    v[2] = -((th > 0.0 ? sig * sin(th) : 0.0) - (front ? 0.0 : tau * cos(th))); /* R */
    v[3] = taul;                                                  /* S, eq. (21) */
    v[4] = r * tau;                                               /* T / (r b) */
}

static Independent independent(const WheelSoil *w, const WheelContact *c, double i,
                               double alpha, double a, double th0)
{
    const WheelGeom *g = w->geom;
    double cuts[4];
    int ncut = 0, p, k, q;
    double sum[5] = {0, 0, 0, 0, 0};
    Independent out;
    cuts[ncut++] = c->theta2;
    cuts[ncut++] = 0.0;
    if (i < 0.0 && w->options->slip_law == SLIP_LAW_PAPER && th0 > 0.0 && th0 < c->theta1)
        cuts[ncut++] = th0;
    cuts[ncut++] = c->theta1;
    for (p = 0; p + 1 < ncut; ++p) {
        const int N = 2000;
        double lo = cuts[p], hi = cuts[p + 1], h = (hi - lo) / N;
        for (k = 0; k <= N; ++k) {
            double v[5], wgt = (k == 0 || k == N) ? 1.0 : ((k % 2) ? 4.0 : 2.0);
            double th = lo + k * h;
            /* keep each piece on its own side of a kink */
            if (k == 0) th = lo + 1e-15 * (hi - lo);
            if (k == N) th = hi - 1e-15 * (hi - lo);
            ind_integrand(w, c, i, alpha, a, th0, th, v);
            for (q = 0; q < 5; ++q) sum[q] += wgt * h / 3.0 * v[q];
        }
    }
    out.W = g->r * g->b * sum[0];
    out.H = g->r * g->b * sum[1];
    out.R = g->r * g->b * sum[2];
    out.S = g->r * g->b * sum[3];
    out.T = g->r * g->b * sum[4];
    return out;
}

/* eq. (7) closed form, independently: theta0 = acos(cos(psi) / (1 - i)) - psi,
 * psi = 45 deg - phi / 2, kept in [0, theta1]; theta1 for i >= 0. */
static double ind_theta0(const SoilParams *s, double i, double th1)
{
    double psi = PI / 4.0 - s->phi / 2.0, arg, t0;
    if (i >= 0.0) return th1;
    arg = cos(psi) / (1.0 - i);
    t0 = acos(arg > 1.0 ? 1.0 : arg) - psi;
    return t0 < 0.0 ? 0.0 : (t0 > th1 ? th1 : t0);
}

/* The independent evaluation with its own `a`: every integral is affine in a, so W(a) from
 * two Simpson evaluations (a = 0 and a = 1) gives a = (W - W(0)) / (W(1) - W(0)). */
static Independent independent_own_a(const WheelSoil *w, const WheelContact *c, double i,
                                     double alpha, double *a)
{
    double th0 = ind_theta0(w->soil, i, c->theta1);
    Independent x0 = independent(w, c, i, alpha, 0.0, th0);
    Independent x1 = independent(w, c, i, alpha, 1.0, th0);
    *a = (c->W - x0.W) / (x1.W - x0.W);
    return independent(w, c, i, alpha, *a, th0);
}

static void test_load_balance(void)
{
    double sl[64], maxdev = 0.0, maxW = 0.0, maxF = 0.0;
    int ns, il, is, ia, count = 0, ncheck = 0;
    WheelGeom geoms[2] = {{0.55, 0.28, TIRE_RIGID, 0.0, 0.0}, {0.40, 0.20, TIRE_RIGID, 0.0, 0.0}};
    int ig;
    char what[160];
    SoilParams s;
    WheelOptions o;
    int law;
    soil_default(&s);
    wheel_options_default(&o);
    slip_grid(sl, &ns);
    printf("\n== 2. W from the stress integrals = input load (1e-6 relative), both slip laws\n");
    for (law = SLIP_LAW_CONTINUOUS; law <= SLIP_LAW_PAPER; ++law)
    for (ig = 0; ig < 2; ++ig)
        for (il = 0; il < NLOADS; ++il) {
            WheelContact c;
            o.slip_law = law;
            wheel_contact(WS(&geoms[ig], &s, &o), loads[il], NULL, &c);
            for (is = 0; is < ns; ++is)
                for (ia = -20; ia <= 20; ia += 5) {
                    WheelForces f;
                    wheel_forces(WS(&geoms[ig], &s, &o), &c, sl[is], ia * DEG, NULL, &f);
                    ++count;
                    if ((is + ia / 5 + il) % 3 == 0) {   /* a third of the grid, independently */
                        double a_ind;
                        (void)independent_own_a(WS(&geoms[ig], &s, &o), &c, sl[is], ia * DEG, &a_ind);
                        maxdev = fmax(maxdev, fabs(f.a - a_ind) / fabs(a_ind));
                        Independent x = independent(WS(&geoms[ig], &s, &o), &c, sl[is], ia * DEG, f.a,
                                                    f.theta0);
                        maxW = fmax(maxW, fabs(x.W - loads[il]) / loads[il]);
                        maxF = fmax(maxF, rel_dev(f.H, x.H, 1e-3));
                        maxF = fmax(maxF, rel_dev(f.R, x.R, 1e-3));
                        maxF = fmax(maxF, rel_dev(f.S, x.S, 1e-3));
                        maxF = fmax(maxF, rel_dev(f.T, x.T, 1e-3));
                        ++ncheck;
                    }
                }
        }
    /* a from W = a A + B against a from the independent integrals (not the library's own
     * A and B again); 1e-6: Simpson with 2000 panels per piece is good to ~1e-9 here */
    snprintf(what, sizeof what, "a vs a of the independent integrals (Simpson), %d of %d cases",
             ncheck, count);
    check(maxdev <= 1e-6, what, maxdev, 0.0);
    snprintf(what, sizeof what, "W re-integrated independently (Simpson) vs input, %d cases", ncheck);
    check(maxW <= 1e-6, what, maxW, 0.0);
    snprintf(what, sizeof what, "H, R, S, T vs the independent integration, %d cases", ncheck);
    check(maxF <= 1e-5, what, maxF, 0.0);
}

/* ---------------------------------------------------------------------------------- */
/* 3. Default rule against 64 nodes per segment                                       */
/* ---------------------------------------------------------------------------------- */

static double compare_rules(const WheelSoil *w, int nodes, int *count)
{
    double sl[64], maxdev = 0.0;
    int ns, il, is, ia;
    slip_grid(sl, &ns);
    for (il = 0; il < NLOADS; ++il) {
        WheelContact c;
        wheel_contact(w, loads[il], NULL, &c);
        for (is = 0; is < ns; ++is)
            for (ia = -20; ia <= 20; ia += 5) {
                WheelForces f, f64;
                wheel_forces(w, &c, sl[is], ia * DEG, &(WheelNumerics){nodes, NAN, 0.0}, &f);
                wheel_forces(w, &c, sl[is], ia * DEG, &(WheelNumerics){64, NAN, 0.0}, &f64);
                maxdev = fmax(maxdev, rel_dev(f.H, f64.H, 1e-3));
                maxdev = fmax(maxdev, rel_dev(f.R, f64.R, 1e-3));
                maxdev = fmax(maxdev, rel_dev(f.F, f64.F, 1e-3));
                maxdev = fmax(maxdev, rel_dev(f.S, f64.S, 1e-3));
                maxdev = fmax(maxdev, rel_dev(f.T, f64.T, 1e-3));
                ++*count;
            }
    }
    return maxdev;
}

static void test_quadrature(void)
{
    WheelGeom rear = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0}, front = {0.40, 0.20, TIRE_RIGID, 0.0, 0.0};
    SoilParams s, sp, sk, sk3;
    int count = 0, n;
    double d;
    char what[160];
    printf("\n== 3. default rule vs 64 nodes per segment (1e-4 relative, 1e-3 N floor)\n");
    soil_default(&s);
    soil_polynomial(&sp);
    soil_default(&sk);
    sk.K = 0.01;
    soil_default(&sk3);
    sk3.K = 0.003;   /* the paper's measured 0.3 cm (section 3.3), which it rejected */
    for (n = 4; n <= 24; n += 2) {
        int cnt = 0;
        double dr = compare_rules(WS(&rear, &s, wheel_defaults()), n, &cnt);
        double df = compare_rules(WS(&front, &s, wheel_defaults()), n, &cnt);
        double dk = compare_rules(WS(&rear, &sk, wheel_defaults()), n, &cnt);
        double dk3 = compare_rules(WS(&rear, &sk3, wheel_defaults()), n, &cnt);
        printf("  info: %2d nodes/segment: max rel dev rear %.3g, front %.3g, rear K=1 cm %.3g,"
               " rear K=3 mm %.3g\n", n, dr, df, dk, dk3);
    }
    d = compare_rules(WS(&rear, &s, wheel_defaults()), 0, &count);
    snprintf(what, sizeof what, "default rule, rear wheel, default soil (%d cases)", count);
    check(d <= 1e-4, what, d, 0.0);
    count = 0;
    d = compare_rules(WS(&front, &s, wheel_defaults()), 0, &count);
    snprintf(what, sizeof what, "default rule, front wheel, default soil (%d cases)", count);
    check(d <= 1e-4, what, d, 0.0);
    count = 0;
    d = compare_rules(WS(&rear, &sp, wheel_defaults()), 0, &count);
    snprintf(what, sizeof what, "default rule, rear wheel, polynomial p(Z) (%d cases)", count);
    check(d <= 1e-4, what, d, 0.0);
}

/* ---------------------------------------------------------------------------------- */
/* 4. Physics and robustness                                                          */
/* ---------------------------------------------------------------------------------- */

/* The wheel of section 4: the rear tire on the default soil under the paper's slip law. */
static void physics_setup(WheelGeom *g, SoilParams *s, WheelOptions *o)
{
    g->r = 0.55;
    g->b = 0.28;
    g->tire_model = TIRE_RIGID;
    g->p_i = g->p_c = 0.0;
    soil_default(s);
    wheel_options_default(o);
    o->slip_law = SLIP_LAW_PAPER;
}

/* H and T against the slip at 5 kN, and the fast path against the independent integration. */
static void physics_thrust(void)
{
    WheelGeom g;
    SoilParams s;
    WheelOptions o;
    WheelContact c;
    WheelForces f;
    double prev, worst, i;
    int k;
    physics_setup(&g, &s, &o);
    wheel_contact(WS(&g, &s, &o), 5000.0, NULL, &c);

    /* thrust rises with slip on each side of i = 0 (the paper's formulas jump at i = 0) */
    worst = 1e300; prev = -1e300;
    for (i = 0.0; i <= 1.0 + 1e-12; i += 0.005) {
        double H = tangential_at(WS(&g, &s, &o), &c, i).H;
        worst = fmin(worst, H - prev);
        prev = H;
    }
    check(worst > 0.0, "H(i) strictly rising on [0, 1]: min step", worst, 0.0);
    /* i < 0: H rises with i from about i = -0.23 up to 0. Below that the paper's equations
     * give a shallow minimum: as i falls, theta0 approaches theta1 (reaching it at
     * i = -0.287 here), the front shear tau1 dies out, and H = r b [int tau1 cos -
     * int_{theta2}^{0} sigma sin] is left with the normal-stress term, which grows slowly
     * with |a| as the rear shear tau2 takes load. H then rises again by ~1 % towards i = -1
     * (docs/model.md section 5: "H stops depending on the slip"). So: strictly rising on
     * [-0.2, 0), and within 2 % of constant below -0.2; the torque T is strictly rising on
     * the whole of [-1, 0). */
    {
        double Hlo = 1e300, Hhi = -1e300, i_min = 0.0, Tprev = -1e300;
        int rising = 1, t_rising = 1, k_sat = -1000;
        prev = -1e300;
        for (k = -1000; k < 0; ++k) {
            double si = k * 0.001;
            wheel_forces(WS(&g, &s, &o), &c, si, 0.0, NULL, &f);
            if (f.theta0 >= c.theta1) k_sat = k;
            if (k >= -200) {
                if (!(f.H > prev)) rising = 0;
                prev = f.H;
            } else {
                if (f.H < Hlo) { Hlo = f.H; i_min = si; }
                Hhi = fmax(Hhi, f.H);
            }
            if (!(f.T > Tprev)) t_rising = 0;
            Tprev = f.T;
        }
        printf("  info: theta0 reaches theta1 at i = %.3f; below i = -0.2 H varies %.5g .. %.5g N"
               " (minimum at i = %.3f)\n", k_sat * 0.001, Hlo, Hhi, i_min);
        check(rising, "H(i) strictly rising on [-0.2, 0)", prev, 0.0);
        check(Hhi - Hlo < 0.02 * Hhi, "H(i) within 2 % of constant on [-1, -0.2)", Hhi - Hlo, 0.0);
        check(t_rising, "T(i) strictly rising on [-1, 0)", Tprev, 0.0);
    }
    {
        double Hm = tangential_at(WS(&g, &s, &o), &c, -1e-9).H, H0 = tangential_at(WS(&g, &s, &o), &c, 0.0).H;
        printf("  info: H(0-) = %.6g N, H(0) = %.6g N (the paper's formulas jump at i = 0)\n",
               Hm, H0);
        check(H0 > Hm, "H jumps up at i = 0 (i >= 0 formula above the i < 0 one)", H0, Hm);
    }
    /* wheel_tangential's H and T (the differential's fast path) against the independent
     * Simpson integration with its own a and theta0 (not against wheel_forces, which shares
     * their code); 1e-5 relative with a 1e-3 N floor, as the full-force check of section 2 */
    worst = 0.0;
    for (k = -50; k <= 90; k += 7) {
        double a_ind;
        Independent x = independent_own_a(WS(&g, &s, &o), &c, k / 100.0, 0.0, &a_ind);
        worst = fmax(worst, rel_dev(tangential_at(WS(&g, &s, &o), &c, k / 100.0).H, x.H, 1e-3));
        worst = fmax(worst, rel_dev(tangential_at(WS(&g, &s, &o), &c, k / 100.0).T, x.T, 1e-3));
    }
    check(worst < 1e-5, "wheel_tangential H / T vs the independent H / T (Simpson)", worst,
          0.0);
}

/* The signs of R and S and the range of theta0 over loads, slips and side slips; eq. (7). */
static void physics_signs(void)
{
    WheelGeom g;
    SoilParams s;
    WheelOptions o;
    WheelContact c;
    WheelForces f;
    double Rmax = -1e300;
    int k, il;
    physics_setup(&g, &s, &o);
    /* R <= 0, S opposes alpha, S = 0 at alpha = 0, theta0 = theta1 for i >= 0 */
    {
        int s_ok = 1, s0_ok = 1, th_ok = 1, th_rng = 1;
        for (il = 0; il < NLOADS; ++il) {
            wheel_contact(WS(&g, &s, &o), loads[il], NULL, &c);
            for (k = -100; k <= 100; k += 2) {
                int ia;
                for (ia = -30; ia <= 30; ia += 3) {
                    double al = ia * DEG, si = k / 100.0;
                    wheel_forces(WS(&g, &s, &o), &c, si, al, NULL, &f);
                    Rmax = fmax(Rmax, f.R);
                    if (ia == 0 && f.S != 0.0) s0_ok = 0;
                    if (ia != 0 && si < 1.0 && !(f.S * al < 0.0)) s_ok = 0;
                    if (si >= 0.0 && f.theta0 != c.theta1) th_ok = 0;
                    if (!(f.theta0 >= 0.0 && f.theta0 <= c.theta1)) th_rng = 0;
                }
            }
        }
        check(Rmax <= 0.0, "R <= 0 over loads x slips -1..1 x alpha -30..30 deg: max R", Rmax, 0.0);
        check(s_ok, "S opposes alpha (sign(S) = -sign(alpha), i < 1)", s_ok, 1);
        check(s0_ok, "S = 0 exactly at alpha = 0", s0_ok, 1);
        check(th_ok, "theta0 = theta1 for i >= 0", th_ok, 1);
        check(th_rng, "0 <= theta0 <= theta1 for i < 0", th_rng, 1);
    }
    {
        WheelContact c1;
        double t0;
        wheel_contact(WS(&g, &s, &o), 5000.0, NULL, &c1);
        wheel_forces(WS(&g, &s, &o), &c1, -0.1, 0.0, NULL, &f);
        /* eq. (7) itself: tan(45 deg - phi/2) = (cos theta0 - 1/(1-i)) / sin theta0 */
        t0 = f.theta0;
        check(fabs(tan(PI / 4 - s.phi / 2) - (cos(t0) - 1.0 / 1.1) / sin(t0)) < 1e-12,
              "theta0 at i = -0.1 satisfies eq. (7)", t0, 0.0);
    }
}

/* The sinkage: against load, kphi, eq. (23) and the polynomial law. */
static void physics_sinkage(void)
{
    WheelGeom g;
    SoilParams s;
    WheelOptions o;
    WheelContact c;
    double prev;
    int k, ok;
    physics_setup(&g, &s, &o);
    /* sinkage rises with load and falls with kphi */
    ok = 1;
    prev = 0.0;
    for (k = 1; k <= 200; ++k) {
        wheel_contact(WS(&g, &s, &o), 100.0 * k, NULL, &c);
        if (!(c.Z > prev)) ok = 0;
        prev = c.Z;
    }
    check(ok, "Z rises with W (100 .. 20000 N)", prev, 0.0);
    ok = 1;
    prev = 1e300;
    for (k = 1; k <= 40; ++k) {
        SoilParams s2 = s;
        s2.kphi = 1e5 * k;
        wheel_contact(WS(&g, &s2, &o), 5000.0, NULL, &c);
        if (!(c.Z < prev)) ok = 0;
        prev = c.Z;
    }
    check(ok, "Z falls with kphi (1e5 .. 4e6)", prev, 0.0);
    /* eq. (23) holds at the solution */
    wheel_contact(WS(&g, &s, &o), 5000.0, NULL, &c);
    {
        double p = soil_pressure(&s, g.b, c.Z);
        double q = 5000.0 / (2.0 * s.aw * g.b * g.r * acos((g.r - c.Z) / g.r));
        check(fabs(p - q) / q < 1e-10, "eq. (23): p(Z) = W / (2 a_w b r acos((r-Z)/r))", p, q);
        check(fabs(c.theta2 - c.theta1 * (1.0 - 2.0 * s.aw)) < 1e-15,
              "theta2 = theta1 (1 - 2 a_w)", c.theta2, c.theta1 * (1.0 - 2.0 * s.aw));
    }
    /* the polynomial law: p = k Z (Bekker n = 1) and poly[1] = k give the same sinkage */
    {
        SoilParams sb = s, sq = s;
        WheelContact cb, cq;
        int m;
        sb.n = 1.0;
        sq.sinkage_model = SINKAGE_POLYNOMIAL;
        for (m = 0; m < 7; ++m) sq.poly[m] = 0.0;
        sq.poly[1] = s.kc / g.b + s.kphi;
        wheel_contact(WS(&g, &sb, &o), 5000.0, NULL, &cb);
        wheel_contact(WS(&g, &sq, &o), 5000.0, NULL, &cq);
        check(fabs(cb.Z - cq.Z) < 1e-12 * cb.Z, "polynomial p = k Z gives Bekker n = 1 sinkage",
              cq.Z, cb.Z);
        soil_polynomial(&sq);
        wheel_contact(WS(&g, &sq, &o), 5000.0, NULL, &cq);
        check(cq.status == PHYS_OK && fabs(cq.Z - c.Z) < 0.05 * c.Z,
              "6th-order fit of Bekker: sinkage close to Bekker's, status OK", cq.Z, c.Z);
    }
}

static void test_physics(void)
{
    printf("\n== 4. physics (the paper's slip law: its own construction at i < 0 is checked)\n");
    physics_thrust();
    physics_signs();
    physics_sinkage();
}

/* xorshift64: reproducible pseudo-random bit patterns (NaN, Inf, huge, tiny, subnormal) */
static unsigned long long rng_state = 0x9E3779B97F4A7C15ULL;
static unsigned long long rng_next(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}
static double rng_bits_double(void)
{
    unsigned long long u = rng_next();
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}
static double rng_uniform(double lo, double hi)
{
    return lo + (hi - lo) * (double)(rng_next() >> 11) / 9007199254740992.0;
}

enum { P_W, P_I, P_ALPHA, P_R, P_B, P_C, P_PHI, P_K, P_KC, P_KPHI, P_N, P_AW, P_POLY0, P_POLY6,
       P_COUNT };
static const char *pnames[P_COUNT] = {"W", "i", "alpha", "r", "b", "c", "phi", "K", "kc", "kphi",
                                      "n", "aw", "poly0", "poly6"};

static int run_case(int which, double v, WheelContact *c, WheelForces *f)
{
    WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
    SoilParams s;
    double W = 5000.0, i = 0.1, alpha = 5.0 * DEG;
    double *field[P_COUNT];   /* in the order of the P_* names */
    field[P_W] = &W; field[P_I] = &i; field[P_ALPHA] = &alpha; field[P_R] = &g.r;
    field[P_B] = &g.b; field[P_C] = &s.c; field[P_PHI] = &s.phi; field[P_K] = &s.K;
    field[P_KC] = &s.kc; field[P_KPHI] = &s.kphi; field[P_N] = &s.n; field[P_AW] = &s.aw;
    field[P_POLY0] = &s.poly[0]; field[P_POLY6] = &s.poly[6];
    soil_default(&s);
    if (which >= P_POLY0) {
        soil_polynomial(&s);
    }
    if (which >= 0 && which < P_COUNT) *field[which] = v;
    return contact_and_forces(WS(&g, &s, wheel_defaults()), W, i, alpha, c, f);
}

static double g_r_rear(void) { return 0.55; }

static int forces_are_zero(const WheelForces *f)
{
    return f->H == 0.0 && f->R == 0.0 && f->F == 0.0 && f->S == 0.0 && f->T == 0.0
        && f->W == 0.0;
}

/* Every input alone at every special value: finite outputs, NaN refused. */
static void robustness_specials(void)
{
    static const double specials[] = {NAN, INFINITY, -INFINITY, 0.0, -0.0, 1e-300, -1e-300,
                                      5e-324, -5e-324, 1e-12, 1e12, 1e300, -1e300,
                                      1.7976931348623157e308, -1.7976931348623157e308, -1.0,
                                      1.0, 1.5, 100.0};
    int nsp = (int)(sizeof specials / sizeof specials[0]);
    int which, k, finite_ok = 1, nan_ok = 1, n_cases = 0;
    WheelContact c;
    WheelForces f;
    char what[200];

    for (which = 0; which < P_COUNT; ++which)
        for (k = 0; k < nsp; ++k) {
            int st = run_case(which, specials[k], &c, &f);
            ++n_cases;
            if (!all_finite(&c, &f) || st != f.status) {
                finite_ok = 0;
                printf("  non-finite or bad status: %s = %g (status %d)\n", pnames[which],
                       specials[k], st);
            }
            if (isnan(specials[k]) && !((st & PHYS_INVALID) && forces_are_zero(&f))) {
                nan_ok = 0;
                printf("  NaN %s not flagged PHYS_INVALID with zero forces (status %d)\n",
                       pnames[which], st);
            }
        }
    snprintf(what, sizeof what, "finite outputs for %d single-special-value cases", n_cases);
    check(finite_ok, what, finite_ok, 1);
    check(nan_ok, "NaN in any input -> PHYS_INVALID, zero forces", nan_ok, 1);
}

/* The status bit of each limit the wheel law meets. */
static void robustness_status_bits(void)
{
    WheelContact c;
    WheelForces f;
    /* specific status bits */
    {
        int st;
        st = run_case(P_W, 0.0, &c, &f);
        check(st == PHYS_WHEEL_LIFTED && forces_are_zero(&f), "W = 0: PHYS_WHEEL_LIFTED, zero forces", st,
              PHYS_WHEEL_LIFTED);
        st = run_case(P_W, -100.0, &c, &f);
        check(st == PHYS_WHEEL_LIFTED && forces_are_zero(&f), "W < 0: PHYS_WHEEL_LIFTED, zero forces", st,
              PHYS_WHEEL_LIFTED);
        st = run_case(P_W, 5e6, &c, &f);
        check((st & PHYS_SINKAGE_LIMIT) && c.Z < g_r_rear() && c.Z > 0.9 * g_r_rear()
                  && fabs(f.W - 5e6) < 1e-6 * 5e6,
              "W = 5 MN: PHYS_SINKAGE_LIMIT, Z held below r, load still carried", c.Z, g_r_rear());
        st = run_case(P_I, 1.5, &c, &f);
        check(st == PHYS_SLIP_SATURATED, "i = 1.5: PHYS_SLIP_SATURATED", st, PHYS_SLIP_SATURATED);
        st = run_case(P_I, -1e9, &c, &f);
        check(st == PHYS_SLIP_SATURATED, "i = -1e9: PHYS_SLIP_SATURATED", st, PHYS_SLIP_SATURATED);
        st = run_case(P_ALPHA, 1.6, &c, &f);
        check(st == PHYS_ALPHA_CLAMPED && f.S < 0.0, "alpha = 1.6 rad: PHYS_ALPHA_CLAMPED, S < 0", st,
              PHYS_ALPHA_CLAMPED);
        st = run_case(P_ALPHA, -1e300, &c, &f);
        check(st == PHYS_ALPHA_CLAMPED && f.S > 0.0, "alpha = -1e300: PHYS_ALPHA_CLAMPED, S > 0", st,
              PHYS_ALPHA_CLAMPED);
    }
}

/* ... and of each soil or geometry it refuses or accepts at the edge. */
static void robustness_status_bits_soil(void)
{
    WheelContact c;
    WheelForces f;
    {
        int st;
        st = run_case(P_PHI, 90.0 * DEG, &c, &f);
        check(st == PHYS_INVALID && forces_are_zero(&f), "phi = 90 deg: PHYS_INVALID", st,
              PHYS_INVALID);
        st = run_case(P_AW, 0.5, &c, &f);
        check(st == PHYS_OK && c.theta2 == 0.0 && all_finite(&c, &f) && f.H > 0.0,
              "aw = 0.5 (theta2 = 0): accepted, finite forces", st, PHYS_OK);
        st = run_case(P_AW, 0.49, &c, &f);
        check(st == PHYS_INVALID && forces_are_zero(&f), "aw = 0.49: PHYS_INVALID", st,
              PHYS_INVALID);
        st = run_case(P_AW, 1.0, &c, &f);
        check(st == PHYS_OK, "aw = 1: accepted", st, PHYS_OK);
        st = run_case(P_K, 0.0, &c, &f);
        check(st == PHYS_INVALID && forces_are_zero(&f), "K = 0: PHYS_INVALID", st, PHYS_INVALID);
        st = run_case(P_R, -0.55, &c, &f);
        check(st == PHYS_INVALID && forces_are_zero(&f), "r < 0: PHYS_INVALID", st, PHYS_INVALID);
        st = run_case(P_B, 0.0, &c, &f);
        check(st == PHYS_INVALID && forces_are_zero(&f), "b = 0: PHYS_INVALID", st, PHYS_INVALID);
        st = contact_and_forces(WS(NULL, NULL, NULL), 5000.0, 0.1, 0.0, &c, &f);
        check(st == PHYS_INVALID && all_finite(&c, &f), "NULL geometry/soil: PHYS_INVALID", st,
              PHYS_INVALID);
    }
}

/* Random bit patterns in every input at once, and random plausible-but-wide values. */
static void robustness_fuzz(void)
{
    WheelContact c;
    WheelForces f;
    /* random bit patterns in every input at once, and random plausible-but-wide values */
    {
        int n, bad = 0;
        for (n = 0; n < 200000; ++n) {
            WheelGeom g;
            SoilParams s;
            double W, i, alpha;
            int st;
            soil_default(&s);
            g.tire_model = TIRE_RIGID; g.p_i = g.p_c = 0.0;
            if (n % 2) {
                g.r = rng_bits_double(); g.b = rng_bits_double();
                s.c = rng_bits_double(); s.phi = rng_bits_double(); s.K = rng_bits_double();
                s.kc = rng_bits_double(); s.kphi = rng_bits_double(); s.n = rng_bits_double();
                s.aw = rng_bits_double();
                W = rng_bits_double(); i = rng_bits_double(); alpha = rng_bits_double();
            } else {
                g.r = rng_uniform(0.01, 3.0); g.b = rng_uniform(0.01, 1.5);
                s.c = rng_uniform(0.0, 1e5); s.phi = rng_uniform(1e-6, 89.999 * DEG);
                s.K = rng_uniform(1e-5, 0.2); s.kc = rng_uniform(-1e5, 1e6);
                s.kphi = rng_uniform(-1e5, 1e8); s.n = rng_uniform(0.0, 3.0);
                s.aw = rng_uniform(0.5001, 1.0);
                W = exp(rng_uniform(-700.0, 700.0)); i = rng_uniform(-100.0, 2.0);
                alpha = rng_uniform(-2.0, 2.0);
            }
            if (n % 7 == 0) {
                int m;
                s.sinkage_model = SINKAGE_POLYNOMIAL;
                for (m = 0; m < 7; ++m)
                    s.poly[m] = (n % 2) ? rng_bits_double() : rng_uniform(-1e6, 1e8);
            }
            st = contact_and_forces(WS(&g, &s, wheel_defaults()), W, i, alpha, &c, &f);
            if (!all_finite(&c, &f) || st != f.status || !(f.R <= 0.0 || (st & ~PHYS_SLIP_SATURATED & ~PHYS_ALPHA_CLAMPED))) {
                if (!all_finite(&c, &f) || st != f.status) {
                    ++bad;
                    if (bad < 10)
                        printf("  fuzz case %d non-finite: r %g b %g W %g i %g alpha %g\n", n,
                               g.r, g.b, W, i, alpha);
                }
            }
            {
                double H = tangential_at(WS(&g, &s, wheel_defaults()), &c, i).H, T = tangential_at(WS(&g, &s, wheel_defaults()), &c, i).T;
                if (!isfinite(H) || !isfinite(T)) ++bad;
            }
        }
        check(bad == 0, "200000 fuzz cases (random bits / wide ranges): all outputs finite", bad,
              0);
    }
}

static void test_robustness(void)
{
    printf("\n== 4. robustness: every input NaN/Inf/huge/tiny, outputs finite\n");
    robustness_specials();
    robustness_status_bits();
    robustness_status_bits_soil();
    robustness_fuzz();
}

/* ---------------------------------------------------------------------------------- */
/* 6. Continuity in slip:          no jump in H, F, T/r, S beyond what the slopes on   */
/*    either side predict, on four soils, loads 2-8 kN, side slips 0-0.3 rad             */
/* ---------------------------------------------------------------------------------- */

/* Worst jump of a scan f[0..n-1] (uniform steps): the step f[k+1] - f[k] against four times
 * the larger neighbouring step (plus a round-off floor); > 1 means a jump. *at: its index. */
static double worst_jump(const double *f, int n, double floor_abs, int *at)
{
    double worst = 0.0;
    int k;
    *at = -1;
    for (k = 1; k + 2 < n; ++k) {
        double d = fabs(f[k + 1] - f[k]);
        double nb = fmax(fabs(f[k] - f[k - 1]), fabs(f[k + 2] - f[k + 1]));
        double ratio = d / (4.0 * nb + floor_abs);
        if (ratio > worst) { worst = ratio; *at = k; }
    }
    return worst;
}

typedef struct ScanSoil { const char *name; SoilParams s; } ScanSoil;

static void scan_soils(ScanSoil *soils)
{
    int k;
    for (k = 0; k < 4; ++k) soil_default(&soils[k].s);
    soils[0].name = "default";
    soils[1].name = "default, K = 3 mm";
    soils[1].s.K = 0.003;   /* the paper's measured shear deformation modulus (section 3.3) */
    /* dry sand (Land Locomotion Lab), Wong, Theory of Ground Vehicles, Bekker values table */
    soils[2].name = "dry sand";
    soils[2].s.c = 1040.0; soils[2].s.phi = 28.0 * DEG; soils[2].s.n = 1.1;
    soils[2].s.kc = 990.0; soils[2].s.kphi = 1528430.0; soils[2].s.K = 0.025;
    /* heavy clay (25 % moisture), the same table; K = 1 cm chosen (the table gives none) */
    soils[3].name = "heavy clay";
    soils[3].s.c = 68950.0; soils[3].s.phi = 34.0 * DEG; soils[3].s.n = 0.13;
    soils[3].s.kc = 12700.0; soils[3].s.kphi = 1555950.0; soils[3].s.K = 0.01;
}

/* The worst jump ratio over the whole scan under one slip law (and stress model). */
static double continuity_scan(int law, int stress, int verbose)
{
    enum { NC = 1401, NF = 201 };
    static double scan[4][NC];
    static const double loads_kN[3] = {2.0, 5.0, 8.0}, alphas[3] = {0.0, 0.1, 0.3};
    static const char *qn[4] = {"thrust", "tractive force", "torque/r", "lateral force"};
    ScanSoil soils[4];
    WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
    double worst = 0.0;
    int is, il, ia, pass, k, q;
    scan_soils(soils);
    for (is = 0; is < 4; ++is)
        for (il = 0; il < 3; ++il)
            for (ia = 0; ia < 3; ++ia)
                for (pass = 0; pass < 2; ++pass) {   /* [-0.5, 0.9] by 1e-3; +-1e-5 by 1e-7 */
                    SoilParams s = soils[is].s;
                    WheelOptions o;
                    WheelContact c;
                    int n = pass ? NF : NC;
                    double W = 1000.0 * loads_kN[il];
                    wheel_options_default(&o);
                    o.slip_law = law;
                    o.stress_model = stress;
                    wheel_contact(WS(&g, &s, &o), W, NULL, &c);
                    for (k = 0; k < n; ++k) {
                        WheelForces f;
                        double i = pass ? -1e-5 + 1e-7 * k : -0.5 + 1e-3 * k;
                        wheel_forces(WS(&g, &s, &o), &c, i, alphas[ia], NULL, &f);
                        scan[0][k] = f.H; scan[1][k] = f.F; scan[2][k] = f.T / g.r;
                        scan[3][k] = f.S;
                    }
                    for (q = 0; q < 4; ++q) {
                        int at;
                        double wj = worst_jump(scan[q], n, 1e-9 * W, &at);
                        if (wj > 1.0 && verbose)
                            printf("     jump: %s, %g kN, alpha %g rad, %s at i = %.7g: "
                                   "%.6g -> %.6g N\n", soils[is].name, loads_kN[il],
                                   alphas[ia], qn[q],
                                   pass ? -1e-5 + 1e-7 * at : -0.5 + 1e-3 * at, scan[q][at],
                                   scan[q][at + 1]);
                        worst = fmax(worst, wj);
                    }
                }
    return worst;
}

static void test_continuity(void)
{
    double wc, wp, ww;
    printf("\n== 6. continuity in slip: 4 soils x 2, 5, 8 kN x alpha 0, 0.1, 0.3 rad,"
           " i in [-0.5, 0.9] by 1e-3 and +-1e-5 by 1e-7\n");
    wc = continuity_scan(SLIP_LAW_CONTINUOUS, STRESS_PAPER, 1);
    check(wc <= 1.0, "continuous law: worst step / (4 x neighbouring step) <= 1", wc, 1.0);
    ww = continuity_scan(SLIP_LAW_CONTINUOUS, STRESS_WONG_REECE, 1);
    check(ww <= 1.0, "continuous law, wongReece stresses: worst step ratio <= 1", ww, 1.0);
    wp = continuity_scan(SLIP_LAW_PAPER, STRESS_PAPER, 0);
    printf("     the paper's law (eqs. 7-10 for i < 0): worst step ratio %.3g\n", wp);
    check(wp > 100.0, "the same scan finds the paper's law's jump at i = 0 (ratio > 100)", wp,
          100.0);
}

/* ---------------------------------------------------------------------------------- */
/* 7. Wong & Reece stresses: vertical equilibrium and the default rule                 */
/* ---------------------------------------------------------------------------------- */

static void test_wong_reece(void)
{
    ScanSoil soils[4];
    WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
    double worst_a = 0.0, worst_rule = 0.0, worst_ly = 0.0;
    int is, il, k, n = 0, lim = 0;
    printf("\n== 7. wongReece: stress factor 1 at equilibrium, 8 vs 64 nodes, Lyasko sinkage\n");
    scan_soils(soils);
    for (is = 0; is < 4; ++is)
        for (il = 1; il <= 4; ++il)
            for (k = -6; k <= 18; ++k) {
                SoilParams s = soils[is].s;
                WheelOptions o;
                WheelContact c, c64;
                WheelForces f, f64, fl;
                double W = 2000.0 * il, i = 0.05 * k;
                wheel_options_default(&o);
                o.stress_model = STRESS_WONG_REECE;
                wheel_contact(WS(&g, &s, &o), W, NULL, &c);
                wheel_forces(WS(&g, &s, &o), &c, i, 0.1, NULL, &f);
                if (f.status & PHYS_SINKAGE_LIMIT) { ++lim; continue; }
                /* the entry angle solves r b [int sigma cos + int tau sin] = W: factor a = 1 */
                worst_a = fmax(worst_a, fabs(f.a - 1.0));
                wheel_contact(WS(&g, &s, &o), W, &(WheelNumerics){64, NAN, 0.0}, &c64);
                wheel_forces(WS(&g, &s, &o), &c64, i, 0.1, &(WheelNumerics){64, NAN, 0.0}, &f64);
                worst_rule = fmax(worst_rule, rel_dev(f.Z, f64.Z, 0.0));
                worst_rule = fmax(worst_rule, rel_dev(f.H, f64.H, 1e-3 * W));
                worst_rule = fmax(worst_rule, rel_dev(f.F, f64.F, 1e-3 * W));
                worst_rule = fmax(worst_rule, rel_dev(f.S, f64.S, 1e-3 * W));
                worst_rule = fmax(worst_rule, rel_dev(f.T, f64.T, 1e-3 * W * g.r));
                /* Lyasko 2010: Z = Z0 (1 + i)/(1 - 0.5 i) for i > 0, load still carried */
                o.slip_sinkage = SLIP_SINKAGE_LYASKO;
                wheel_forces(WS(&g, &s, &o), &c, i, 0.1, NULL, &fl);
                if (!(fl.status & PHYS_SINKAGE_LIMIT)) {
                    double want = c.Z * (i > 0.0 ? (1.0 + i) / (1.0 - 0.5 * i) : 1.0);
                    worst_ly = fmax(worst_ly, fabs(fl.Z - want) / want);
                    worst_ly = fmax(worst_ly, fabs(fl.W - W) / W);
                }
                ++n;
            }
    printf("     %d cases (%d at the sinkage limit skipped)\n", n, lim);
    check(worst_a < 1e-9, "wongReece: |a - 1| at the equilibrium entry angle", worst_a, 0.0);
    check(worst_rule < 1e-4, "wongReece: 8 vs 64 nodes per segment, Z H F S T (rel.)", worst_rule,
          0.0);
    check(worst_ly < 1e-12, "Lyasko: Z = Z0 (1 + i)/(1 - 0.5 i), W carried", worst_ly, 0.0);
}

/* One soil-validity rule (soil.h). The wheel functions' per-call guard is the O(1)
 * part of soil_check (soil_check_params) with wheel_options_check; only the sampled pressure
 * check is the FMUs' alone. Before, the guard had its own list, which let through what
 * soil_check refuses: a Bekker exponent n <= 0, kc / b + kphi <= 0, and maxStressC1/C2 out of
 * range under the paper's stress model. Each soil (with its options): the wheel (contact and
 * tangential pass) refuses it with PHYS_INVALID exactly when the O(1) part does, and a soil
 * that soil_check and wheel_options_check accept is never refused. */
enum { DEFAULT, N_ZERO, N_NEG, K_NEG, C_SUM, C1_NEG, PHI_90, POLY_FALLS, NCASE };

/* The soil and options of case k for a wheel of width b. */
static void soil_rule_case(int k, double b, SoilParams *s, WheelOptions *o)
{
    soil_default(s);
    wheel_options_default(o);
    switch (k) {
    case N_ZERO: s->n = 0.0; break;
    case N_NEG: s->n = -0.5; break;
    case K_NEG: s->kc = -2.0 * s->kphi * b; break;
    case C_SUM: o->c1 = 0.6; o->c2 = 0.6; break;
    case C1_NEG: o->c1 = -0.1; break;
    case PHI_90: s->phi = 90.0 * DEG; break;
    case POLY_FALLS:
        s->sinkage_model = SINKAGE_POLYNOMIAL;
        s->poly[1] = 4e6;    /* p = 4e6 Z - 8e6 Z^2: peak at Z = 0.25 m < r */
        s->poly[2] = -8e6;
        break;
    default: break;
    }
}

static void test_one_soil_rule(void)
{
    static const char *const names[NCASE] = {
        "default soil", "Bekker n = 0", "Bekker n = -0.5", "kc / b + kphi < 0",
        "paper stress, c1 + c2 = 1.2", "paper stress, c1 = -0.1", "phi = 90 deg",
        "polynomial p(Z) falling before r"};
    WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
    int k, agree = 1, accepted_refused = 0;
    printf("\n== 8. one soil-validity rule: the wheel's guard = soil_check's O(1) part\n");
    for (k = 0; k < NCASE; ++k) {
        SoilParams s, good;
        WheelOptions o;
        WheelContact c, cg;
        WheelForces f;
        WheelTangential t;
        const char *full, *fast;
        int refused, refused_t;
        soil_default(&good);
        soil_rule_case(k, g.b, &s, &o);
        full = soil_check(&s, g.b, g.r);
        if (!full) full = wheel_options_check(&o);
        fast = soil_check_params(&s, g.b);
        if (!fast) fast = wheel_options_check(&o);
        refused = (contact_and_forces(WS(&g, &s, &o), 5000.0, 0.1, 0.05, &c, &f) & PHYS_INVALID) != 0;
        /* the tangential pass guards its soil too (a contact of a good soil, then this one) */
        wheel_contact(WS(&g, &good, wheel_defaults()), 5000.0, NULL, &cg);
        refused_t = (wheel_tangential(WS(&g, &s, &o), &cg, 0.1, NULL, &t) & PHYS_INVALID) != 0;
        printf("     %-34s soil_check: %.44s; wheel: %s\n", names[k], full ? full : "ok",
               refused ? "refused" : "accepted");
        if (refused != (fast != NULL) || refused_t != refused) agree = 0;
        if (!full && refused) ++accepted_refused;
        if (fast && !full) agree = 0;   /* the O(1) part is part of the rule */
        if (!refused && !(all_finite(&c, &f) && isfinite(t.H))) agree = 0;
    }
    check(agree, "wheel guard refuses (PHYS_INVALID) exactly what soil_check_params refuses", agree,
          1);
    check(accepted_refused == 0, "no soil that soil_check accepts is refused by the wheel",
          accepted_refused, 0);
}

/* The table of the pressure-sinkage laws (soil.h, SINKAGE_LAWS): every entry complete and
 * found by its id, named with its id in the reason for an unknown soil.sinkageModel (so a new
 * entry cannot be left out of it), in its own reason for a p(Z) that does not rise and in
 * soil_describe; soil_pressure is the entry's pressure. */
static void test_law_table(void)
{
    size_t k;
    int ok = 1;
    SoilParams s;
    char text[SOIL_DESCRIBE_SIZE];
    printf("\n== 9. the table of the pressure-sinkage laws\n");
    for (k = 0; k < SINKAGE_LAW_COUNT; ++k) {
        const SinkageLaw *law = &SINKAGE_LAWS[k];
        char want[64];
        soil_polynomial(&s);   /* Bekker's parameters and a polynomial's */
        s.sinkage_model = law->id;
        snprintf(want, sizeof want, "%s (%d)", law->name, law->id);
        soil_describe(&s, text, sizeof text);
        printf("     %s\n", text);
        if (!(law->pressure && law->check && law->describe && law->not_rising)) ok = 0;
        if (sinkage_law(law->id) != law) ok = 0;
        if (!strstr(SINKAGE_UNKNOWN, want) || !strstr(law->not_rising, want)) ok = 0;
        if (!strstr(text, want)) ok = 0;
        if (soil_pressure(&s, 0.28, 0.05) != law->pressure(&s, 0.28, 0.05)) ok = 0;
    }
    check(ok, "every law of SINKAGE_LAWS: complete, unique id, named in every message", ok, 1);
    soil_default(&s);
    s.sinkage_model = 0;
    check(soil_check_params(&s, 0.28) == SINKAGE_UNKNOWN && soil_pressure(&s, 0.28, 0.05) == 0.0
              && sinkage_law(0) == NULL,
          "soil.sinkageModel = 0 (no law): refused with the list of the laws, p = 0",
          s.sinkage_model, 0);
}

int main(int argc, char **argv)
{
    const char *ref = argc > 1 ? argv[1] : "fmu_test/reference/wheel_reference.csv";
    test_reference(ref);
    test_load_balance();
    test_quadrature();
    test_physics();
    test_robustness();
    test_continuity();
    test_wong_reece();
    test_one_soil_rule();
    test_law_table();
    return checks_summary("test_wheel_soil");
}
