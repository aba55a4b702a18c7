/* Benchmark of the tractor physics: microseconds per tractor_step and the real-time factor
 * (simulated seconds per wall-clock second) on the reference turn (4WS, steering wheel
 * -250 deg, 1.0 m/s, 10 s), at h = 0.01 s and 0.001 s, for the paper and the consistent
 * scheme, plus the wheel_tangential calls the differential solves spend per step.
 *
 *   gcc -std=c99 -O2 -Isources/physics fmu_test/c/bench_tractor.c \
 *       sources/physics/[a-z]*.c -lm -o bench_tractor && ./bench_tractor
 */
#define _POSIX_C_SOURCE 199309L
#include "tractor.h"
#include "c_test_util.h"

#include <stdio.h>
#include <time.h>

static void bench(int scheme, double h, int with_outputs)
{
    const double duration = 10.0;
    TractorParams p;
    TractorInputs in;
    TractorState st;
    TractorOutputs out;
    long k, n = (long)(duration / h + 0.5), evals = 0;
    double t0, t1, best = 1e30;
    int rep;

    tractor_default(&p);
    p.scheme = scheme;
    in.steering_wheel_angle = -250.0 * 3.14159265358979323846 / 180.0;
    in.nominal_speed = 1.0;
    in.hitch_force_x = 0.0;
    in.hitch_force_y = 0.0;
    for (rep = 0; rep < 3; ++rep) {   /* best of three */
        tractor_configure(&st, &p);
        tractor_init(&st, &in, &out);
        evals = 0;
        t0 = now_s();
        for (k = 0; k < n; ++k) {
            tractor_step(&st, &in, h, with_outputs ? &out : NULL);
            if (with_outputs) evals += out.wheel_evals;
        }
        t1 = now_s();
        if (t1 - t0 < best) best = t1 - t0;
    }
    tractor_outputs(&st, &in, &out);
    printf("%-10s h = %-6g %-13s %8.2f us/step  real-time factor %8.0f  "
           "(V %.6f m/s, omega %.4f deg/s)%s",
           scheme == TRACTOR_SCHEME_PAPER ? "paper" : "consistent", h,
           with_outputs ? "with outputs" : "no outputs", 1e6 * best / (double)n,
           duration / best, out.speed, out.yaw_rate * 180.0 / 3.14159265358979323846,
           with_outputs ? "" : "\n");
    if (with_outputs) printf("  %.1f wheel calls/step\n", (double)evals / (double)n);
}

int main(void)
{
    printf("Tractor4WS physics benchmark: 4WS, -250 deg, 1.0 m/s, 10 s simulated\n");
    bench(TRACTOR_SCHEME_PAPER, 0.01, 1);
    bench(TRACTOR_SCHEME_PAPER, 0.01, 0);
    bench(TRACTOR_SCHEME_PAPER, 0.001, 1);
    bench(TRACTOR_SCHEME_PAPER, 0.001, 0);
    bench(TRACTOR_SCHEME_CONSISTENT, 0.01, 1);
    bench(TRACTOR_SCHEME_CONSISTENT, 0.001, 1);
    return 0;
}
