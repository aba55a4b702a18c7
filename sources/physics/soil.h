/* Soil parameters and pressure-sinkage laws (docs/model.md section 6, eqs. (4), (22)-(23)).
 * Plain C, no FMI types. All quantities SI. */
#ifndef SOIL_H
#define SOIL_H

#include <math.h>
#include <stddef.h>

enum { SINKAGE_BEKKER = 1, SINKAGE_POLYNOMIAL = 2 };

/* The wheel-soil law options (the wheel.* variables; docs/wheel_soil_laws.md). */
enum { SLIP_LAW_CONTINUOUS = 1,   /* eq. (6)'s shear displacement for every slip */
       SLIP_LAW_PAPER = 2 };      /* eq. (6) for i >= 0, eqs. (7)-(10) for i < 0 */
enum { STRESS_PAPER = 1,          /* parabola of eq. (5), static sinkage of eqs. (22)-(23) */
       STRESS_WONG_REECE = 2 };   /* Wong & Reece 1967 stresses, sinkage from equilibrium */
enum { SLIP_SINKAGE_NONE = 1, SLIP_SINKAGE_LYASKO = 2 };

typedef struct SoilParams {
    double c;            /* cohesion [Pa] */
    double phi;          /* internal friction angle [rad], in (0, pi/2) */
    double K;            /* shear deformation modulus [m], > 0 (eq. 4) */
    int sinkage_model;   /* SINKAGE_BEKKER or SINKAGE_POLYNOMIAL */
    double kc;           /* Bekker cohesive modulus [N/m^(n+1)] */
    double kphi;         /* Bekker frictional modulus [N/m^(n+2)] */
    double n;            /* Bekker sinkage exponent [1] */
    double poly[7];      /* p(Z) = sum_k poly[k] Z^k [Pa/m^k], the paper's 6th-order fit */
    double aw;           /* rut recovery ratio a_w = (theta1 - theta2)/(2 theta1) [1], in [0.5, 1] */
    /* wheel.* options: how the wheel meets this soil */
    int slip_law;        /* SLIP_LAW_CONTINUOUS (default) or SLIP_LAW_PAPER */
    int stress_model;    /* STRESS_PAPER (default) or STRESS_WONG_REECE */
    double c1, c2;       /* Wong & Reece's angle of maximum stress theta_m = (c1 + c2 i) theta1 */
    int slip_sinkage;    /* SLIP_SINKAGE_NONE (default) or SLIP_SINKAGE_LYASKO */
} SoilParams;

/* The project's reference soil (docs/variables.md defaults), with the default wheel.* options. */
void soil_default(SoilParams *s);

/* Pressure-sinkage law p(Z) [Pa] for a plate of width b [m] at sinkage Z [m]
 * (Bekker: p = (kc/b + kphi) Z^n; polynomial: the paper's eq. after (21)). */
double soil_pressure(const SoilParams *s, double b, double Z);

/* The soil-validity rule, one rule in one place (soil.c), in two parts.
 *
 * soil_check: NULL when the soil is usable under a wheel of width b and radius r, else a reason
 * naming the offending soil.* parameter (a static string): soil_check_params, and then a
 * pressure p(Z) that is positive and rises with Z on (0, r] (else eqs. (22)-(23) have no unique
 * root), sampled on a grid of 400 points. What the FMUs validate a parameter set with, once per
 * set (Tractor4WS for both tire sizes, RigidWheelSoil).
 *
 * soil_check_params: the O(1) part, every check but the sampled one: c >= 0, phi in (0, 90 deg),
 * K > 0, a_w in [0.5, 1] (the exit angle must not be positive), known wheel.* choices,
 * 0 <= c1, 0 <= c2, c1 + c2 < 1 (theta_m below theta1 at every slip <= 1), a known sinkage law
 * with finite coefficients (Bekker: n > 0, kc/b + kphi > 0). The guard of every wheel_soil.h
 * call (a soil it refuses gives PHYS_INVALID and zero forces): the per-call price is a few
 * compares, not the 400 samples. A soil that passes it but not the sampled check (a fitted
 * polynomial that turns down before r) still gives finite forces: the sinkage solve takes the
 * first crossing of eq. (23) going up in theta1. */
const char *soil_check(const SoilParams *s, double b, double r);

static inline const char *soil_check_params(const SoilParams *s, double b)
{
    int k;
    if (!s) return "no soil parameters";
    if (!(isfinite(s->c) && s->c >= 0.0)) return "soil.cohesion must be >= 0";
    if (!(s->phi > 0.0 && s->phi < 0.5 * 3.14159265358979323846))   /* false for NaN, Inf */
        return "soil.frictionAngle must lie in (0, 90 deg)";
    if (!(isfinite(s->K) && s->K > 0.0)) return "soil.shearModulus must be > 0";
    if (!(s->aw >= 0.5 && s->aw <= 1.0))
        return "soil.rutRecovery must lie in [0.5, 1] (the exit angle must not be positive)";
    if (s->slip_law != SLIP_LAW_CONTINUOUS && s->slip_law != SLIP_LAW_PAPER)
        return "wheel.slipLaw must be continuous (1) or paper (2)";
    if (s->stress_model != STRESS_PAPER && s->stress_model != STRESS_WONG_REECE)
        return "wheel.stressModel must be paper (1) or wongReece (2)";
    if (s->slip_sinkage != SLIP_SINKAGE_NONE && s->slip_sinkage != SLIP_SINKAGE_LYASKO)
        return "wheel.slipSinkage must be none (1) or lyasko (2)";
    if (!(s->c1 >= 0.0 && s->c2 >= 0.0 && s->c1 + s->c2 < 1.0))   /* false for NaN, Inf */
        return "wheel.maxStressC1 and wheel.maxStressC2 [1] must be >= 0 with "
               "wheel.maxStressC1 + wheel.maxStressC2 < 1 (theta_m below theta1 up to slip 1)";
    if (s->sinkage_model == SINKAGE_BEKKER) {
        if (!(isfinite(s->n) && s->n > 0.0)) return "soil.n must be > 0";
        if (!isfinite(s->kc) || !isfinite(s->kphi)) return "soil.kc and soil.kphi must be finite";
        if (!(b > 0.0) || !(s->kc / b + s->kphi > 0.0))
            return "soil.kc / width + soil.kphi must be > 0";
    } else if (s->sinkage_model == SINKAGE_POLYNOMIAL) {
        for (k = 0; k < 7; ++k)
            if (!isfinite(s->poly[k])) return "soil.poly0 ... soil.poly6 must be finite";
    } else {
        return "soil.sinkageModel must be bekker (1) or polynomial (2)";
    }
    return NULL;
}

#endif
