/* ASABE D497 drawn implement at the hitch; see implement.h for the equations. */
#include "implement.h"
#include "param_rules.h"

#include <math.h>
#include <stddef.h>

#define KMH_PER_MPS 3.6

void implement_default(ImplementParams *p)
{
    p->A = 86.0;   /* ASAE D497.4 Table 1, disk gang, single, secondary tillage */
    p->B = 4.5;
    p->C = 0.0;
    p->soil_factor = 1.0;   /* F_1, fine-textured soil (the clayey paddy of docs/variables.md) */
    p->width = 1.5;
    p->depth = 5.0;
    p->smoothing_speed = 0.1;
    p->engaged = 1;
}

/* The single-value rules, in order: finite coefficients, non-negative sizes, a positive
 * smoothing speed. */
#define IM_RULE(field, lo, open, why) \
    { offsetof(ImplementParams, field), RULE_REAL, lo, HUGE_VAL, open, why }
static const ParamRule IMPLEMENT_RULES[] = {
    IM_RULE(A, -HUGE_VAL, 0, "draft.A, draft.B and draft.C must be finite"),
    IM_RULE(B, -HUGE_VAL, 0, "draft.A, draft.B and draft.C must be finite"),
    IM_RULE(C, -HUGE_VAL, 0, "draft.A, draft.B and draft.C must be finite"),
    IM_RULE(soil_factor, 0.0, 0, "draft.soilFactor must be finite and >= 0"),
    IM_RULE(width, 0.0, 0, "draft.width must be finite and >= 0"),
    IM_RULE(depth, 0.0, 0, "draft.depth must be finite and >= 0"),
    IM_RULE(smoothing_speed, 0.0, RULE_LO_OPEN, "draft.smoothingSpeed must be finite and > 0"),
};

const char *implement_check(const ImplementParams *p)
{
    const char *why = param_rules_check(p, IMPLEMENT_RULES,
                                        sizeof IMPLEMENT_RULES / sizeof IMPLEMENT_RULES[0]);
    if (why) return why;
    /* A + B S + C S^2 >= 0 for all S >= 0: an implement resists motion, it never pushes. */
    if (p->A < 0.0)
        return "draft.A < 0: negative draft at standstill";
    if (p->C < 0.0)
        return "draft.C < 0: the draft turns negative at high speed";
    if (p->B < 0.0 && !(p->C > 0.0 && p->B * p->B <= 4.0 * p->A * p->C))
        return "draft.B < 0 with A + B S + C S^2 < 0 at some speed S >= 0 (a negative "
               "draft.B needs draft.C > 0 and draft.B^2 <= 4 draft.A draft.C)";
    return NULL;
}

double implement_draft_d497(const ImplementParams *p, double speed_kmh)
{
    double S = speed_kmh;
    if (!p->engaged)
        return 0.0;
    return p->soil_factor * (p->A + p->B * S + p->C * S * S) * p->width * p->depth; /* eq. 8 */
}

double implement_fade(double speed, double smoothing_speed)
{
    double x;
    if (speed >= smoothing_speed)
        return 1.0;
    x = speed / smoothing_speed;
    return x * (2.0 - x);
}

ImplementForce implement_hitch_force(const ImplementParams *p, double vx, double vy)
{
    ImplementForce f;
    double r = hypot(vx, vy);
    double D = implement_draft_d497(p, KMH_PER_MPS * r);
    /* g(r)/r, finite at r = 0: (2 - r/v_s)/v_s below v_s, 1/r above */
    double g_over_r = r >= p->smoothing_speed ? 1.0 / r
                                              : (2.0 - r / p->smoothing_speed) / p->smoothing_speed;
    f.fx = -D * g_over_r * vx;
    f.fy = -D * g_over_r * vy;
    f.draft = D * implement_fade(r, p->smoothing_speed);
    f.power = -(f.fx * vx + f.fy * vy);
    f.low_speed = r < p->smoothing_speed;
    return f;
}
