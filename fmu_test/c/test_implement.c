/* Standalone tests of implement.c: D497 draft by hand, force against the velocity, the
 * smooth fade near standstill, parameter checks. Exits non-zero on failure. */
#include "implement.h"
#include "c_test_util.h"

#include <math.h>
#include <stdio.h>



static int close_to(double a, double b, double rel) { return fabs(a - b) <= rel * fmax(1.0, fabs(b)); }

int main(void)
{
    ImplementParams p, q;
    ImplementForce f;
    double v, maxdiff = 0.0, prev = 0.0, maxjump = 0.0;
    int k;

    implement_default(&p);
    check(implement_check(&p) == NULL, "defaults are valid", 0.0, 0.0);

    /* by hand: (86 + 4.5 * 3.6) * 1.5 * 5 = 766.5 N at 1 m/s */
    f = implement_hitch_force(&p, 1.0, 0.0);
    check(close_to(f.draft, 766.5, 1e-14), "default draft at 1 m/s straight ahead", f.draft, 766.5);
    check(close_to(f.fx, -766.5, 1e-14) && f.fy == 0.0, "force on tractor is -D along x", f.fx, -766.5);
    check(close_to(f.power, 766.5, 1e-14), "absorbed power D |v|", f.power, 766.5);

    /* quadratic term and soil factor: F 0.85 (A 46, B 2.8, C 0.5), w 2, d 10 at 7.2 km/h */
    q = p; q.A = 46.0; q.B = 2.8; q.C = 0.5; q.soil_factor = 0.85; q.width = 2.0; q.depth = 10.0;
    f = implement_hitch_force(&q, 1.2, 1.6);  /* |v| = 2 m/s = 7.2 km/h */
    v = 0.85 * (46.0 + 2.8 * 7.2 + 0.5 * 7.2 * 7.2) * 2.0 * 10.0;
    check(close_to(f.draft, v, 1e-14), "D497 with B, C and F_i at 7.2 km/h", f.draft, v);
    check(close_to(f.fx, -v * 0.6, 1e-14) && close_to(f.fy, -v * 0.8, 1e-14),
          "force is -D v/|v| for an oblique velocity", f.fy, -v * 0.8);

    /* the fade: zero at standstill, finite, continuous, exact D497 from v_s up */
    f = implement_hitch_force(&p, 0.0, 0.0);
    check(f.fx == 0.0 && f.fy == 0.0 && f.draft == 0.0 && f.low_speed, "no force at standstill", f.fx, 0.0);
    f = implement_hitch_force(&p, p.smoothing_speed, 0.0);
    v = implement_draft_d497(&p, 3.6 * p.smoothing_speed);
    check(close_to(-f.fx, v, 1e-14) && !f.low_speed, "full D497 draft at the smoothing speed", -f.fx, v);
    f = implement_hitch_force(&p, -0.5 * p.smoothing_speed, 0.0);
    v = implement_draft_d497(&p, 1.8 * p.smoothing_speed) * 0.75;
    check(close_to(f.fx, v, 1e-14), "reversing at v_s/2: force +x, 3/4 of the draft", f.fx, v);
    for (k = -2000; k <= 2000; ++k) {
        double fx = implement_hitch_force(&p, k * 1e-4, 0.0).fx;
        if (k > -2000) maxjump = fmax(maxjump, fabs(fx - prev));
        prev = fx;
        if (!isfinite(fx)) maxdiff = 1e300;
    }
    /* slope bound 2 D(0)/v_s ~ 1.3e4 N/(m/s): steps of 1e-4 m/s move the force by < 2 N */
    check(maxjump < 2.0 && maxdiff == 0.0, "force continuous and finite across v = 0", maxjump, 2.0);

    q = p; q.engaged = 0;
    f = implement_hitch_force(&q, 1.0, 0.3);
    check(f.fx == 0.0 && f.fy == 0.0 && f.draft == 0.0, "raised implement: no force", f.draft, 0.0);

    /* rejected parameters */
    q = p; q.width = -1.0;         check(implement_check(&q) != NULL, "negative width rejected", q.width, 0.0);
    q = p; q.depth = -0.1;         check(implement_check(&q) != NULL, "negative depth rejected", q.depth, 0.0);
    q = p; q.A = NAN;              check(implement_check(&q) != NULL, "NaN A rejected", 0.0, 0.0);
    q = p; q.B = INFINITY;         check(implement_check(&q) != NULL, "infinite B rejected", 0.0, 0.0);
    q = p; q.soil_factor = -0.5;   check(implement_check(&q) != NULL, "negative soil factor rejected", q.soil_factor, 0.0);
    q = p; q.smoothing_speed = 0;  check(implement_check(&q) != NULL, "zero smoothing speed rejected", 0.0, 0.0);
    q = p; q.C = -0.1;             check(implement_check(&q) != NULL, "C < 0 rejected", q.C, 0.0);
    q = p; q.B = -20.0; q.C = 1.0; check(implement_check(&q) != NULL, "B^2 > 4AC with B < 0 rejected", q.B, 0.0);
    q = p; q.B = -15.0; q.C = 1.0; check(implement_check(&q) == NULL, "B < 0 with B^2 <= 4AC accepted", q.B, 0.0);

    return checks_summary("test_implement");
}
