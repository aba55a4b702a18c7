/* Table-driven parameter checks: one rule per parameter (the struct field it reads, its legal
 * range and the message that names it), walked in order by param_rules_check. Used by
 * soil_check_params (soil.h), wheel_options_check (wheel_soil.c), tractor_validate
 * (tractor.c) and implement_check (implement.c) instead of one `if` per parameter.
 * Plain C, no FMI types. */
#ifndef PARAM_RULES_H
#define PARAM_RULES_H

#include <math.h>
#include <stddef.h>

enum { RULE_REAL = 0,   /* a double: finite and within [lo, hi] (ends open per flags) */
       RULE_INT = 1 };  /* an int: a choice lo, lo + 1, ..., hi */
enum { RULE_LO_OPEN = 1, RULE_HI_OPEN = 2 };

typedef struct ParamRule {
    size_t offset;      /* offsetof the field in its struct */
    int kind;           /* RULE_REAL or RULE_INT */
    double lo, hi;      /* the legal range (HUGE_VAL: no bound above, but finite) */
    int open;           /* RULE_LO_OPEN, RULE_HI_OPEN: the end itself is not legal */
    const char *why;    /* the reason when the value is outside: names the parameter, the
                           limit and the unit */
} ParamRule;

/* The rule's predicate: an int in {lo, ..., hi}; a finite real in [lo, hi], (lo, hi], ...
 * as its open ends say (NaN and Inf never pass). */
static inline int param_rule_ok(const ParamRule *r, const void *params)
{
    const char *base = (const char *)params + r->offset;
    if (r->kind == RULE_INT) {
        const int *px = (const int *)(const void *)base;
        return *px >= r->lo && *px <= r->hi;
    } else {
        const double *px = (const double *)(const void *)base;
        double x = *px;
        if (!isfinite(x)) return 0;
        if (r->open & RULE_LO_OPEN ? !(x > r->lo) : !(x >= r->lo)) return 0;
        if (r->open & RULE_HI_OPEN ? !(x < r->hi) : !(x <= r->hi)) return 0;
        return 1;
    }
}

/* NULL when every rule of rules[0..n) holds for *params, else the reason of the first that
 * does not. */
static inline const char *param_rules_check(const void *params, const ParamRule *rules,
                                            size_t n)
{
    size_t k;
    for (k = 0; k < n; ++k)
        if (!param_rule_ok(&rules[k], params)) return rules[k].why;
    return NULL;
}

#endif
