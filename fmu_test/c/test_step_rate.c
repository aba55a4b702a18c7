/* Step stability of the paper scheme with an input that changes mid-run
 * (docs/vehicle_motion.md, "Step stability"): the local rate rho is measured only between two
 * step starts with the same inputs, so a 3 kN jump of the hitch force is not taken for
 * stiffness (it would split the next step into some 9 sub-steps); and the sub-stepped run of
 * a stiff case (soil.shearModulus at its minimum, 0.3 m/s) follows a fine reference through
 * the jump.
 *
 * The sub-steps of a step are the steps the state counts (TractorState.steps). */
#include "tractor.h"
#include "c_test_util.h"

#include <math.h>

#define JUMP_AT 200        /* steps before the hitch force jumps */
#define AFTER 200          /* steps after it */
#define JUMP_N (-3000.0)   /* N: the implement's draft appears at once */

static void start(TractorState *st, TractorInputs *in, double K, double speed)
{
    TractorParams p;
    TractorOutputs out;
    tractor_default(&p);
    if (K > 0.0) p.soil.K = K;   /* 1e-4: soil.shearModulus at its declared minimum */
    in->steering_wheel_angle = -250.0 * 3.14159265358979323846 / 180.0;
    in->nominal_speed = speed;
    in->hitch_force_x = 0.0;
    in->hitch_force_y = 0.0;
    CHECK(tractor_configure(st, &p) == NULL);
    tractor_init(st, in, &out);
}

static void stiff_start(TractorState *st, TractorInputs *in)
{
    start(st, in, 1e-4, 0.3);
}

/* JUMP_AT steps of h, the jump, AFTER steps: the sub-steps of each step into subs[], the
 * rate before the jump step and after it (not measured across the jump: the same), the
 * speed at the end into *V. */
static void run(double K, double speed, double h, long *subs, double *V, double *rate_before,
                double *rate_after)
{
    TractorState st;
    TractorInputs in;
    long k;
    start(&st, &in, K, speed);
    for (k = 0; k < JUMP_AT + AFTER; ++k) {
        long long s0 = st.steps;
        if (k == JUMP_AT) {
            in.hitch_force_x = JUMP_N;
            *rate_before = st.stiffness;
        }
        tractor_step(&st, &in, h, NULL);
        subs[k] = (long)(st.steps - s0);
        if (k == JUMP_AT) *rate_after = st.stiffness;
    }
    *V = st.V;
}

int main(void)
{
    static long subs_jump[JUMP_AT + AFTER], subs_none[JUMP_AT + AFTER];
    double V_jump, V_none, V_ref, V_coarse, rate_before = 0.0, rate_after = 0.0, r0 = 0, r1 = 0;
    const double h = 0.002, coarse = 0.02;   /* both sub-stepped in the stiff case */
    long k, most = 0;

    /* The default soil at 1 m/s with steps of 0.01 s (h rho well below 1: no sub-steps), and
     * the stiff case with steps of 2 ms (sub-stepped): the jump step does not measure the
     * rate (its start has other inputs than the last), and the steps from it are split as
     * before it. */
    run(0.0, 1.0, 0.01, subs_none, &V_none, &r0, &r1);
    check(r0 > 0.0 && r1 == r0, "default soil: the rate over the jump step is not measured [1/s]",
          r1, r0);
    for (k = JUMP_AT; k < JUMP_AT + 10; ++k)
        if (subs_none[k] > most) most = subs_none[k];
    check(most == 1, "default soil: sub-steps of the 10 steps from the jump", (double)most, 1);
    run(1e-4, 0.3, h, subs_jump, &V_jump, &rate_before, &rate_after);
    /* (its jump step is split: the sub-steps after the first have the new inputs on both
     * sides and measure the rate, so rate_after is a measured one) */
    (void)rate_after;
    most = 0;
    {
        long before_max = 0;
        for (k = JUMP_AT - 20; k < JUMP_AT; ++k)
            if (subs_jump[k] > before_max) before_max = subs_jump[k];
        for (k = JUMP_AT; k < JUMP_AT + 3; ++k)
            if (subs_jump[k] > most) most = subs_jump[k];
        check(most <= before_max && before_max < TRACTOR_SUBSTEPS_MAX,
              "stiff case: most sub-steps of the 3 steps from the jump (<= the 20 before)",
              (double)most, (double)before_max);
    }

    /* the coarse, sub-stepped run against a fine reference through the jump (the same
     * 0.8 s, steps of h / 20 give the reference) */
    {
        TractorState st;
        TractorInputs in;
        double t;
        stiff_start(&st, &in);
        for (t = 0.0, k = 0; k < 400; ++k) {   /* 0.4 s, the jump, 0.4 s in 1e-4 s steps */
            if (k == 200) in.hitch_force_x = JUMP_N;
            tractor_advance(&st, &in, 0.002, 0.0001, NULL);
            t += 0.002;
        }
        V_ref = st.V;
        stiff_start(&st, &in);
        for (k = 0; k < 40; ++k) {
            if (k == 20) in.hitch_force_x = JUMP_N;
            tractor_step(&st, &in, coarse, NULL);
        }
        V_coarse = st.V;
        (void)t;
    }
    check(fabs(V_coarse - V_ref) < 0.01,
          "coarse sub-stepped speed against the fine reference after the jump [m/s]", V_coarse,
          V_ref);
    check(fabs(V_jump - V_ref) < 0.01,
          "speed with steps of 2 ms against the fine reference after the jump [m/s]", V_jump,
          V_ref);
    return checks_summary("test_step_rate");
}
