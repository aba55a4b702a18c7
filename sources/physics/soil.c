/* Soil parameters and pressure-sinkage laws (see soil.h). */
#include "soil.h"

#include <math.h>
#include <stddef.h>

void soil_default(SoilParams *s)
{
    int k;
    if (!s) return;
    s->c = 4140.0;                                   /* Pa, Wong: clayey soil, 38 % moisture */
    s->phi = 13.0 * 3.14159265358979323846 / 180.0;  /* 13 deg */
    s->K = 0.035;                                    /* m, the paper's 3.5 cm (section 3.3) */
    s->sinkage_model = SINKAGE_BEKKER;
    s->kc = 13190.0;                                 /* N/m^(n+1) */
    s->kphi = 692150.0;                              /* N/m^(n+2) */
    s->n = 0.5;
    for (k = 0; k < 7; ++k) s->poly[k] = 0.0;
    s->aw = 0.7;                                     /* paper section 2 */
    s->slip_law = SLIP_LAW_CONTINUOUS;
    s->stress_model = STRESS_PAPER;
    s->c1 = 0.43;                                    /* Wong & Reece 1967 */
    s->c2 = 0.32;
    s->slip_sinkage = SLIP_SINKAGE_NONE;
}

/* Bekker: p = (kc/b + kphi) Z^n, zero for Z <= 0 (or a plate of no width).
 * Polynomial (the paper's 6th-order fit after eq. (21)): p = sum_k poly[k] Z^k, by Horner. */
double soil_pressure(const SoilParams *s, double b, double Z)
{
    if (!s) return 0.0;
    if (s->sinkage_model == SINKAGE_POLYNOMIAL) {
        double p = s->poly[6];
        int k;
        for (k = 5; k >= 0; --k) p = p * Z + s->poly[k];
        return p;
    }
    if (!(Z > 0.0) || !(b > 0.0)) return 0.0;
    return (s->kc / b + s->kphi) * pow(Z, s->n);
}

/* The pressure-sinkage law must be positive and rise with Z over the whole possible sinkage
 * (0, r], or the sinkage equation (22)-(23) has no unique root. Checked on a fine grid. */
static int pressure_rises(const SoilParams *s, double b, double r)
{
    enum { N = 400 };
    int k;
    double prev = soil_pressure(s, b, 0.0);
    for (k = 1; k <= N; k++) {
        double p = soil_pressure(s, b, r * (double)k / (double)N);
        if (!isfinite(p) || !(p > prev) || !(p > 0.0)) return 0;
        prev = p;
    }
    return 1;
}

const char *soil_check(const SoilParams *s, double b, double r)
{
    const char *why = soil_check_params(s, b);
    if (why) return why;
    if (!(r > 0.0 && b > 0.0)) return "the wheel needs a positive radius and width";
    if (!pressure_rises(s, b, r))
        return s->sinkage_model == SINKAGE_POLYNOMIAL
                   ? "soil.sinkageModel = polynomial (2): the pressure-sinkage law p(Z) = "
                     "soil.poly0 + soil.poly1 Z + ... + soil.poly6 Z^6 [Pa, Z in m] must be "
                     "positive and increasing with the sinkage Z on (0, r], r the tire radius "
                     "(tire.radius, tire.front.radius, tire.rear.radius)"
                   : "soil.sinkageModel = bekker (1): the pressure-sinkage law p(Z) = "
                     "(soil.kc / b + soil.kphi) Z^soil.n must be positive and increasing with the "
                     "sinkage Z on (0, r], b and r the tire width and radius";
    return NULL;
}
