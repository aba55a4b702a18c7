/* Soil parameters and pressure-sinkage laws (docs/model.md section 6, eqs. (4), (22)-(23)).
 * Plain C, no FMI types. All quantities SI. */
#ifndef SOIL_H
#define SOIL_H

#include <math.h>
#include <stddef.h>

#include "param_rules.h"

/* soil.sinkageModel: the ids of the pressure-sinkage laws of SINKAGE_LAWS (soil.c) */
enum { SINKAGE_BEKKER = 1, SINKAGE_POLYNOMIAL = 2 };

typedef struct SoilParams {
    double c;            /* cohesion [Pa] */
    double phi;          /* internal friction angle [rad], in (0, pi/2) */
    double K;            /* shear deformation modulus [m], > 0 (eq. 4) */
    int sinkage_model;   /* soil.sinkageModel: the id of a law of SINKAGE_LAWS */
    double kc;           /* Bekker cohesive modulus [N/m^(n+1)] */
    double kphi;         /* Bekker frictional modulus [N/m^(n+2)] */
    double n;            /* Bekker sinkage exponent [1] */
    double poly[7];      /* p(Z) = sum_k poly[k] Z^k [Pa/m^k], the paper's 6th-order fit */
    double aw;           /* rut recovery ratio a_w = (theta1 - theta2)/(2 theta1) [1], in [0.5, 1] */
} SoilParams;

/* One pressure-sinkage law p(Z) (soil.sinkageModel): everything the code knows of it, so
 * that adding a law is one entry of SINKAGE_LAWS (soil.c), its functions and its parameters
 * (docs/development.md, "Adding a pressure-sinkage law"). */
typedef struct SinkageLaw {
    int id;                 /* its soil.sinkageModel value */
    const char *name;       /* its name in the XML's choice list */
    /* p(Z) [Pa] for a plate of width b [m] at sinkage Z [m] */
    double (*pressure)(const SoilParams *s, double b, double Z);
    /* the O(1) check of its own parameters for plate width b: NULL or the reason (a static
     * string naming the soil.* parameter) */
    const char *(*check)(const SoilParams *s, double b);
    /* NULL, or: p(Z) = k Z^n for plate width b, *k [Pa/m^n] and *n filled; the sinkage
     * solve of eq. (23) then starts from the small-angle root and takes Newton's method
     * (wheel_soil.c), else it brackets */
    void (*power_law)(const SoilParams *s, double b, double *k, double *n);
    /* its parameters as text ("soil.kc = ..., ..."), for the models' messages; returns what
     * snprintf returns */
    int (*describe)(const SoilParams *s, char *buf, size_t size);
    /* soil_check's reason when p(Z) is not positive and rising on (0, r] */
    const char *not_rising;
} SinkageLaw;

extern const SinkageLaw SINKAGE_LAWS[];
extern const size_t SINKAGE_LAW_COUNT;
/* soil_check_params' reason for a soil.sinkageModel that is no law of SINKAGE_LAWS (lists
 * them all, checked by fmu_test/c/test_wheel_soil.c) */
extern const char SINKAGE_UNKNOWN[];

/* The law of soil.sinkageModel = id, NULL when SINKAGE_LAWS has none (inline: it is part of
 * every wheel call's guard). */
static inline const SinkageLaw *sinkage_law(int id)
{
    size_t k;
    /* the entries are in id order from 1, so this is the first look (checked by the loop) */
    if (id >= 1 && (size_t)id <= SINKAGE_LAW_COUNT && SINKAGE_LAWS[id - 1].id == id)
        return &SINKAGE_LAWS[id - 1];
    for (k = 0; k < SINKAGE_LAW_COUNT; ++k)
        if (SINKAGE_LAWS[k].id == id) return &SINKAGE_LAWS[k];
    return NULL;
}

/* The project's reference soil (docs/variables.md defaults). */
void soil_default(SoilParams *s);

/* Pressure-sinkage law p(Z) [Pa] for a plate of width b [m] at sinkage Z [m], by the law of
 * s->sinkage_model (Bekker: p = (kc/b + kphi) Z^n; polynomial: the paper's eq. after (21));
 * 0 for a soil.sinkageModel that is no law. */
double soil_pressure(const SoilParams *s, double b, double Z);

/* The soil as text for a message: every soil.* parameter the law of s->sinkage_model reads,
 * with its unit ("soil.cohesion = 4140 Pa, ..., soil.sinkageModel = bekker (1), soil.kc =
 * ..."). Writes at most size bytes, always terminated; returns buf. */
char *soil_describe(const SoilParams *s, char *buf, size_t size);
#define SOIL_DESCRIBE_SIZE 400   /* bytes that hold any soil's text */

/* The soil-validity rule, one rule in one place (soil.c), in two parts.
 *
 * soil_check: NULL when the soil is usable under a wheel of width b and radius r, else a reason
 * naming the offending soil.* parameter (a static string): soil_check_params, and then a
 * pressure p(Z) that is positive and rises with Z on (0, r] (else eqs. (22)-(23) have no unique
 * root), sampled on a grid of 400 points. What the FMUs validate a parameter set with, once per
 * set (Tractor4WS for both tire sizes, RigidWheelSoil).
 *
 * soil_check_params: the O(1) part, every check but the sampled one: c >= 0, phi in (0, 90 deg),
 * K > 0, a_w in [0.5, 1] (the exit angle must not be positive), a known sinkage law with its
 * own check (Bekker: finite coefficients, n > 0, kc/b + kphi > 0; polynomial: finite
 * coefficients). The guard of every wheel_soil.h call (a soil it refuses gives PHYS_INVALID
 * and zero forces): the per-call price is a few compares, not the 400 samples. A soil that
 * passes it but not the sampled check (a fitted polynomial that turns down before r) still
 * gives finite forces: the sinkage solve takes the first crossing of eq. (23) going up in
 * theta1. The wheel.* options have their own check (wheel_options_check, wheel_soil.h). */
const char *soil_check(const SoilParams *s, double b, double r);

static inline const char *soil_check_params(const SoilParams *s, double b)
{
    /* the fields every law shares, in order */
    static const ParamRule rules[] = {
        { offsetof(SoilParams, c), RULE_REAL, 0.0, HUGE_VAL, 0, "soil.cohesion must be >= 0" },
        { offsetof(SoilParams, phi), RULE_REAL, 0.0, 0.5 * 3.14159265358979323846,
          RULE_LO_OPEN | RULE_HI_OPEN, "soil.frictionAngle must lie in (0, 90 deg)" },
        { offsetof(SoilParams, K), RULE_REAL, 0.0, HUGE_VAL, RULE_LO_OPEN,
          "soil.shearModulus must be > 0" },
        { offsetof(SoilParams, aw), RULE_REAL, 0.5, 1.0, 0,
          "soil.rutRecovery must lie in [0.5, 1] (the exit angle must not be positive)" },
    };
    const SinkageLaw *law;
    const char *why;
    if (!s) return "no soil parameters";
    why = param_rules_check(s, rules, sizeof rules / sizeof rules[0]);
    if (why) return why;
    law = sinkage_law(s->sinkage_model);
    return law ? law->check(s, b) : SINKAGE_UNKNOWN;
}

#endif
