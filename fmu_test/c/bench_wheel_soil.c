/* Benchmark of the wheel-soil physics: ns per call of wheel_forces, wheel_tangential (the
 * fast path) and wheel_contact (Bekker and polynomial p(Z)) over ~1e6 varied inputs,
 * plus the accuracy of the default rule against 64 nodes per segment on the same inputs.
 *
 *   gcc -std=c99 -O2 -Isources/physics fmu_test/c/bench_wheel_soil.c \
 *       sources/physics/wheel_soil.c sources/physics/soil.c sources/physics/numerics.c \
 *       build/generated/gauss_tables.c -lm -o bench_wheel_soil && ./bench_wheel_soil [nodes]
 */
#define _POSIX_C_SOURCE 199309L
#include "wheel_soil.h"
#include "c_test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define NCASE 4096
#define NCALL 1000000

static unsigned long long rng = 88172645463325252ULL;

static volatile double sink;

/* Each timing is the best of REPS runs of NCALL/REPS calls (the machine is shared). */
#define REPS 5
#define TIME_LOOP(label, ncall, body)                                                        \
    do {                                                                                     \
        double best = 1e300, sum = 0.0;                                                      \
        int rep_;                                                                            \
        for (rep_ = 0; rep_ < REPS; ++rep_) {                                                \
            double acc_ = 0.0, t0_ = now_s(), dt_;                                           \
            for (k = 0; k < (ncall) / REPS; ++k) {                                           \
                int m = (k + rep_ * 977) & (NCASE - 1);                                      \
                body                                                                         \
            }                                                                                \
            dt_ = now_s() - t0_;                                                             \
            sink = acc_;                                                                     \
            sum += dt_;                                                                      \
            if (dt_ < best) best = dt_;                                                      \
        }                                                                                    \
        printf("  %-28s: %7.1f ns/call (mean of runs %7.1f)\n", label,                      \
               1e9 * best / ((ncall) / REPS), 1e9 * sum / (ncall));                          \
    } while (0)

static WheelContact cont[NCASE];
static double W[NCASE], slip[NCASE], alpha[NCASE];

/* ns per call of each entry point, on the default soil (w) and the polynomial one (wp). */
static void bench_calls(const WheelSoil *w, const WheelSoil *wp, int nodes)
{
    WheelForces f;
    int k;
    TIME_LOOP("wheel_forces", NCALL, {
        wheel_forces(w, &cont[m], slip[m], alpha[m], &(WheelNumerics){nodes, NAN, 0.0}, &f);
        acc_ += f.F;
    });
    TIME_LOOP("wheel_forces (alpha = 0)", NCALL, {
        wheel_forces(w, &cont[m], slip[m], 0.0, &(WheelNumerics){nodes, NAN, 0.0}, &f);
        acc_ += f.F;
    });
    TIME_LOOP("wheel_tangential (H, R, T)", NCALL, {
        WheelTangential t;
        wheel_tangential(w, &cont[m], slip[m], NULL, &t);
        acc_ += t.H;
    });
    TIME_LOOP("wheel_contact (Bekker)", NCALL, {
        WheelContact c;
        wheel_contact(w, W[m], NULL, &c);
        acc_ += c.Z;
    });
    TIME_LOOP("wheel_contact (polynomial)", NCALL, {
        WheelContact c;
        wheel_contact(wp, W[m], NULL, &c);
        acc_ += c.Z;
    });
    TIME_LOOP("contact+forces (polynomial)", NCALL, {
        WheelContact c;
        wheel_contact(wp, W[m], NULL, &c);
        wheel_forces(wp, &c, slip[m], alpha[m], &(WheelNumerics){nodes, NAN, 0.0}, &f);
        acc_ += f.F;
    });
}

/* The accuracy of the rule of `nodes` against 64 nodes per segment on the same inputs, both
 * soils: the largest relative deviation of H, R, F, S, T (1e-3 N floor). */
static double accuracy(const WheelSoil *w, const WheelSoil *wp, int nodes)
{
    double maxdev = 0.0;
    int k;
    for (k = 0; k < NCASE; ++k) {
        WheelForces f, f64;
        WheelContact cp;
        const double *a[5], *b[5];
        int q, pass;
        for (pass = 0; pass < 2; ++pass) {
            const WheelSoil *ws = pass ? wp : w;
            const WheelContact *cc = &cont[k];
            if (pass) {
                wheel_contact(wp, W[k], NULL, &cp);
                cc = &cp;
            }
            wheel_forces(ws, cc, slip[k], alpha[k], &(WheelNumerics){nodes, NAN, 0.0}, &f);
            wheel_forces(ws, cc, slip[k], alpha[k], &(WheelNumerics){64, NAN, 0.0}, &f64);
            a[0] = &f.H; a[1] = &f.R; a[2] = &f.F; a[3] = &f.S; a[4] = &f.T;
            b[0] = &f64.H; b[1] = &f64.R; b[2] = &f64.F; b[3] = &f64.S; b[4] = &f64.T;
            for (q = 0; q < 5; ++q) {
                double d = fabs(*a[q] - *b[q]) / fmax(fabs(*b[q]), 1e-3);
                if (d > maxdev) maxdev = d;
            }
        }
    }
    return maxdev;
}

int main(int argc, char **argv)
{
    WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
    SoilParams s, sp;
    WheelOptions o;
    WheelSoil w = {&g, &s, &o, 0}, wp = {&g, &sp, &o, 0};
    int nodes = argc > 1 ? atoi(argv[1]) : 0;
    int k;

    soil_default(&s);
    soil_polynomial(&sp);
    wheel_options_default(&o);
    for (k = 0; k < NCASE; ++k) {
        W[k] = uniform(&rng, 500.0, 15000.0);
        slip[k] = uniform(&rng, -0.5, 0.9);
        alpha[k] = uniform(&rng, -20.0, 20.0) * 3.14159265358979323846 / 180.0;
        wheel_contact(&w, W[k], NULL, &cont[k]);
    }
    if (nodes > 0)
        printf("wheel-soil benchmark, %d calls each, %d nodes per segment\n", NCALL, nodes);
    else
        printf("wheel-soil benchmark, %d calls each, default nodes per segment\n", NCALL);
    bench_calls(&w, &wp, nodes);
    printf("  accuracy vs 64 nodes/segment: max rel dev %.3g (H, R, F, S, T; 1e-3 N floor)\n",
           accuracy(&w, &wp, nodes));
    return 0;
}
