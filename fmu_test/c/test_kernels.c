/* The inlined kernels of numerics.h against libm: exp_nonpositive on [-745, 0],
 * sincos_short on [-0.8, 0.8], sincos_small on [-0.25, 0.25], log_positive over
 * [1e-300, 1e300], pow_unit on (0, 1] and sincos_reduced on [-1e5, 1e5], each within a few
 * ulp (relative 1e-15; sin near 0 relative to |y|; the reduced sin/cos absolute), plus the
 * edge values (0, -708 boundary, -inf, NaN).
 *
 *   build/test_kernels          exit status 0 when all checks pass
 */
#define _POSIX_C_SOURCE 199309L   /* clock_gettime, in c_test_util.h */
#include "numerics.h"
#include "c_test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>



static unsigned long long rng = 0x9E3779B97F4A7C15ULL;

int main(void)
{
    double worst_exp = 0.0, worst_sin = 0.0, worst_cos = 0.0, at_exp = 0.0, at_sin = 0.0;
    double s, c;
    long k;

    for (k = 0; k < 2000000; ++k) {
        /* exponents spread over the whole range, dense near 0 where 1 - e matters */
        double x = k % 2 ? uniform(&rng, -708.0, 0.0) : -exp(uniform(&rng, -40.0, 2.0));
        double got = exp_nonpositive(x), want = exp(x);
        double d = fabs(got - want) / want;
        if (d > worst_exp) { worst_exp = d; at_exp = x; }
    }
    printf("exp_nonpositive: worst relative error %.3g at x = %.17g\n", worst_exp, at_exp);
    check(worst_exp <= 1e-15, "exp_nonpositive within 1e-15 of exp on [-708, 0]", worst_exp, 1e-15);
    check(exp_nonpositive(0.0) == 1.0, "exp_nonpositive(0) == 1", exp_nonpositive(0.0), 1.0);
    check(exp_nonpositive(-0.0) == 1.0, "exp_nonpositive(-0) == 1", exp_nonpositive(-0.0), 1.0);
    check(exp_nonpositive(-709.0) == 0.0 && exp_nonpositive(-HUGE_VAL) == 0.0,
          "exp_nonpositive below -708 and at -inf is 0", exp_nonpositive(-709.0), 0.0);
    check(isnan(exp_nonpositive(NAN)), "exp_nonpositive(NaN) is NaN", exp_nonpositive(NAN), NAN);
    check(1.0 - exp_nonpositive(-40.0) == 1.0, "1 - exp_nonpositive(-40) == 1 (saturated shear)",
          1.0 - exp_nonpositive(-40.0), 1.0);

    for (k = 0; k < 2000000; ++k) {
        double y = k % 2 ? uniform(&rng, -0.8, 0.8) : uniform(&rng, -1e-3, 1e-3);
        double ds, dc;
        sincos_short(y, &s, &c);
        ds = fabs(s - sin(y)) / fmax(fabs(sin(y)), 1e-300);
        dc = fabs(c - cos(y)) / cos(y);
        if (ds > worst_sin) { worst_sin = ds; at_sin = y; }
        if (dc > worst_cos) worst_cos = dc;
    }
    printf("sincos_short: worst relative error sin %.3g (at %.17g), cos %.3g\n", worst_sin, at_sin,
           worst_cos);
    check(worst_sin <= 1e-15, "sincos_short: sin within 1e-15 of sin on [-0.8, 0.8]", worst_sin, 1e-15);
    check(worst_cos <= 1e-15, "sincos_short: cos within 1e-15 of cos on [-0.8, 0.8]", worst_cos, 1e-15);
    sincos_short(0.0, &s, &c);
    check(s == 0.0 && c == 1.0, "sincos_short(0) = (0, 1)", s, 0.0);
    sincos_short(-0.5, &s, &c);
    {
        double s2, c2;
        sincos_short(0.5, &s2, &c2);
        check(s == -s2 && c == c2, "sincos_short is odd/even exactly", s + s2, 0.0);
    }

    {
        double worst_log = 0.0, worst_pow = 0.0, at_log = 0.0, at_pow = 0.0;
        for (k = 0; k < 2000000; ++k) {
            /* over many binades, and dense around 1 where ln x is small */
            double x = k % 2 ? exp(uniform(&rng, -690.0, 690.0)) : 1.0 + uniform(&rng, -0.3, 0.3);
            double n = uniform(&rng, 0.05, 3.0), d;
            d = fabs(log_positive(x) - log(x)) / fmax(fabs(log(x)), 1e-300);
            if (d > worst_log) { worst_log = d; at_log = x; }
            if (x <= 1.0 && x >= 1e-300 && n * log(x) > -700.0) {
                d = fabs(pow_unit(x, n) - pow(x, n)) / pow(x, n);
                /* the error of n ln x is absolute: relative to max(1, |n ln x|) */
                d /= fmax(1.0, fabs(n * log(x)));
                if (d > worst_pow) { worst_pow = d; at_pow = x; }
            }
        }
        printf("log_positive: worst relative error %.3g at x = %.17g; pow_unit %.3g at %.17g\n",
               worst_log, at_log, worst_pow, at_pow);
        check(worst_log <= 1e-15, "log_positive within 1e-15 of log over [1e-300, 1e300]",
              worst_log, 1e-15);
        check(worst_pow <= 2e-15, "pow_unit within 2e-15 max(1, |n ln x|) of pow on (0, 1]",
              worst_pow, 2e-15);
        check(log_positive(1.0) == 0.0, "log_positive(1) == 0", log_positive(1.0), 0.0);
        check(pow_unit(1.0, 0.7) == 1.0, "pow_unit(1, n) == 1", pow_unit(1.0, 0.7), 1.0);
    }

    {   /* sincos_small on [-0.25, 0.25] */
        double ws = 0.0, wc = 0.0;
        for (k = 0; k < 1000000; ++k) {
            double y = k % 2 ? uniform(&rng, -0.25, 0.25) : uniform(&rng, -1e-3, 1e-3);
            sincos_small(y, &s, &c);
            ws = fmax(ws, fabs(s - sin(y)) / fmax(fabs(sin(y)), 1e-300));
            wc = fmax(wc, fabs(c - cos(y)) / cos(y));
        }
        printf("sincos_small: worst relative error sin %.3g, cos %.3g\n", ws, wc);
        check(ws <= 1e-15, "sincos_small: sin within 1e-15 of sin on [-0.25, 0.25]", ws, 1e-15);
        check(wc <= 1e-15, "sincos_small: cos within 1e-15 of cos on [-0.25, 0.25]", wc, 1e-15);
    }

    {   /* sincos_reduced over [-1e5, 1e5], dense near the quadrant boundaries k pi/2 */
        double ws = 0.0, wc = 0.0;
        for (k = 0; k < 2000000; ++k) {
            double x = k % 2 ? uniform(&rng, -1e5, 1e5)
                             : (double)(k % 4001 - 2000) * 1.5707963267948966
                                 + uniform(&rng, -1e-6, 1e-6);
            double ds, dc;
            sincos_reduced(x, &s, &c);
            /* absolute: near a zero of sin or cos the reduction's error is absolute */
            ds = fabs(s - sin(x));
            dc = fabs(c - cos(x));
            ws = fmax(ws, ds);
            wc = fmax(wc, dc);
        }
        printf("sincos_reduced: worst absolute error sin %.3g, cos %.3g\n", ws, wc);
        check(ws <= 4e-16 && wc <= 4e-16,
              "sincos_reduced: sin and cos within 4e-16 of libm's on [-1e5, 1e5]", fmax(ws, wc),
              4e-16);
        sincos_reduced(2e5, &s, &c);
        check(s == sin(2e5) && c == cos(2e5), "sincos_reduced: beyond 1e5 libm's", s, sin(2e5));
    }

#ifdef T4WS_PAIRS
    {   /* the two-lane kernels give each lane the scalar kernel's bits */
        int same_exp = 1, same_log = 1, same_sc = 1;
        for (k = 0; k < 400000; ++k) {
            double a = k % 3 ? -exp(uniform(&rng, -30.0, 6.6)) : uniform(&rng, -720.0, 0.0);
            double b = k % 5 ? -exp(uniform(&rng, -30.0, 6.6)) : (k % 2 ? -0.0 : NAN);
            double x0 = exp(uniform(&rng, -690.0, 690.0)), x1 = uniform(&rng, 1e-300, 1.0);
            double y0 = uniform(&rng, -0.8, 0.8), y1 = uniform(&rng, -0.25, 0.25);
            double s0, c0, s1, c1;
            T4Pair e = exp_nonpositive_pair((T4Pair){a, b});
            T4Pair l = log_positive_pair((T4Pair){x0, x1}), ps, pc, qs, qc;
            same_exp &= memcmp(&e[0], &(double){exp_nonpositive(a)}, 8) == 0
                        && memcmp(&e[1], &(double){exp_nonpositive(b)}, 8) == 0;
            same_log &= l[0] == log_positive(x0) && l[1] == log_positive(x1);
            sincos_short_pair((T4Pair){y0, y1}, &ps, &pc);
            sincos_small_pair((T4Pair){y1, -y1}, &qs, &qc);
            sincos_short(y0, &s0, &c0);
            sincos_small(y1, &s1, &c1);
            same_sc &= ps[0] == s0 && pc[0] == c0 && qs[0] == s1 && qc[0] == c1 && qs[1] == -s1
                       && qc[1] == c1;
            sincos_short(y1, &s1, &c1);
            same_sc &= ps[1] == s1 && pc[1] == c1;
        }
        check(same_exp, "exp_nonpositive_pair: each lane the bits of exp_nonpositive (NaN, -0, "
              "below -708 included)", 0.0, 0.0);
        check(same_log, "log_positive_pair: each lane the bits of log_positive", 0.0, 0.0);
        check(same_sc, "sincos_short_pair, sincos_small_pair: each lane the scalar kernel's bits",
              0.0, 0.0);
    }
#endif

    return checks_summary("test_kernels");
}
