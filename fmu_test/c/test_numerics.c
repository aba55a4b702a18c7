/* Standalone tests of numerics.c: Gauss-Legendre exactness, Brent on smooth and
 * discontinuous functions, Runge-Kutta-Gill order. Exits non-zero on failure. */
#include "numerics.h"
#include "c_test_util.h"

#include <math.h>
#include <stdio.h>



static double cubic(double x, void *ctx) { (void)ctx; return x * x * x - 2.0 * x - 5.0; }
static double step_fn(double x, void *ctx) { return x < *(double *)ctx ? -1.0 : 2.0; }
static double jump_lin(double x, void *ctx) { (void)ctx; return x < 0.3 ? x - 1.0 : x + 1.0; }
static int calls = 0;
static double counted_cos(double x, void *ctx) { (void)ctx; ++calls; return cos(x) - x; }

static void decay(double t, const double *y, double *dy, void *ctx)
{
    (void)t; (void)ctx;
    dy[0] = -y[0];
    dy[1] = y[0] - 0.5 * y[1];
}

static double rkg_error(int steps)
{
    double y[2] = {1.0, 0.0}, t = 0.0, h = 1.0 / steps;
    int k;
    for (k = 0; k < steps; ++k) { rk_gill_step(decay, NULL, t, h, 2, y); t += h; }
    /* y0 = e^-t, y1' = y0 - y1/2: y1 = 2 (e^{-t/2} - e^{-t}) */
    return fabs(y[0] - exp(-1.0)) + fabs(y[1] - 2.0 * (exp(-0.5) - exp(-1.0)));
}

int main(void)
{
    int n, k, rc;
    double x, maxerr = 0.0;

    /* Gauss-Legendre: n nodes integrate x^(2n-1) and x^(2n-2) exactly on [-1, 1]; weights sum to 2 */
    for (n = 1; n <= GL_MAX_NODES; ++n) {
        GaussRule g = gauss_legendre(n);
        double sw = 0.0, se = 0.0, so = 0.0;
        int p = (2 * n - 2 < 30) ? 2 * n - 2 : 30;
        for (k = 0; k < g.n; ++k) {
            sw += g.w[k];
            se += g.w[k] * pow(g.x[k], (double)p);
            so += g.w[k] * pow(g.x[k], (double)(p + 1));
        }
        if (g.n != n) maxerr = 1.0;
        maxerr = fmax(maxerr, fabs(sw - 2.0));
        maxerr = fmax(maxerr, fabs(se - 2.0 / (p + 1)));
        maxerr = fmax(maxerr, fabs(so));
    }
    check(maxerr < 1e-13, "gauss_legendre n=1..64 exact for polynomials, max err", maxerr, 0.0);
    check(gauss_legendre(0).n == 1 && gauss_legendre(999).n == GL_MAX_NODES,
          "gauss_legendre clamps n to 1..64", gauss_legendre(999).n, GL_MAX_NODES);

    rc = root_brent(&(RootBracket){cubic, NULL, 2.0, 3.0, cubic(2.0, NULL), cubic(3.0, NULL)}, 1e-14, 100, &x);
    check(rc == 0 && fabs(x - 2.0945514815423265) < 1e-13, "brent x^3-2x-5 root", x, 2.0945514815423265);

    calls = 0;
    rc = root_brent(&(RootBracket){counted_cos, NULL, 0.0, 1.0, 1.0, cos(1.0) - 1.0}, 1e-12, 100, &x);
    check(rc == 0 && fabs(x - 0.73908513321516064) < 1e-12 && calls < 12,
          "brent cos(x)=x root in < 12 evaluations", x, 0.73908513321516064);

    {
        double jump = 0.123456789;
        rc = root_brent(&(RootBracket){step_fn, &jump, -5.0, 5.0, -1.0, 2.0}, 1e-12, 200, &x);
        check(rc == 0 && fabs(x - jump) < 1e-11, "brent converges to the jump of a step", x, jump);
    }
    rc = root_brent(&(RootBracket){jump_lin, NULL, 0.0, 2.0, -1.0, 3.0}, 1e-12, 200, &x);
    check(rc == 0 && fabs(x - 0.3) < 1e-11, "brent converges to the jump of a discontinuous line", x, 0.3);

    rc = root_brent(&(RootBracket){cubic, NULL, 3.0, 4.0, cubic(3.0, NULL), cubic(4.0, NULL)}, 1e-12, 100, &x);
    check(rc == 1 && x == 3.0, "brent reports a non-straddling bracket", (double)rc, 1.0);

    rc = root_brent(&(RootBracket){cubic, NULL, 2.0, 3.0, cubic(2.0, NULL), cubic(3.0, NULL)}, 1e-300, 3, &x);
    check(rc == 2 && fabs(x - 2.0945514815423265) < 0.1, "brent reports maxit", (double)rc, 2.0);

    {
        double e1 = rkg_error(10), e2 = rkg_error(20);
        double order = log(e1 / e2) / log(2.0);
        check(e1 < 1e-5, "rk_gill 10 steps error", e1, 0.0);
        check(order > 3.8 && order < 4.3, "rk_gill order of convergence", order, 4.0);
    }

    return checks_summary("test_numerics");
}
