/* Soil parameters and pressure-sinkage laws (see soil.h). */
#include "soil.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>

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
}

/* ------------------------------------------------------------------------------------
 * Bekker's law: p = (kc/b + kphi) Z^n (docs/model.md section 6)
 */

/* Bekker's law, p = (kc/b + kphi) Z^n: zero for Z <= 0 (or a plate of no width). */
static double bekker_pressure(const SoilParams *s, double b, double Z)
{
    if (!(Z > 0.0) || !(b > 0.0)) return 0.0;
    return (s->kc / b + s->kphi) * pow(Z, s->n);
}

static const char *bekker_check(const SoilParams *s, double b)
{
    if (!(isfinite(s->n) && s->n > 0.0)) return "soil.n must be > 0";
    if (!isfinite(s->kc) || !isfinite(s->kphi)) return "soil.kc and soil.kphi must be finite";
    if (!(b > 0.0) || !(s->kc / b + s->kphi > 0.0))
        return "soil.kc / width + soil.kphi must be > 0";
    return NULL;
}

/* Bekker's law is the power law k Z^n with k = kc/b + kphi. */
static void bekker_power_law(const SoilParams *s, double b, double *k, double *n)
{
    *k = s->kc / b + s->kphi;
    *n = s->n;
}

static int bekker_describe(const SoilParams *s, char *buf, size_t size)
{
    return snprintf(buf, size, "soil.kc = %g N/m^(n+1), soil.kphi = %g N/m^(n+2), soil.n = %g",
                    s->kc, s->kphi, s->n);
}

/* ------------------------------------------------------------------------------------
 * The paper's polynomial: p(Z) = sum_k poly[k] Z^k, the 6th-order fit after eq. (21)
 */

/* The paper's 6th-order fit after eq. (21): p = sum_k poly[k] Z^k, by Horner. */
static double polynomial_pressure(const SoilParams *s, double b, double Z)
{
    double p = s->poly[6];
    int k;
    (void)b;
    for (k = 5; k >= 0; --k) p = p * Z + s->poly[k];
    return p;
}

static const char *polynomial_check(const SoilParams *s, double b)
{
    int k;
    (void)b;
    for (k = 0; k < 7; ++k)
        if (!isfinite(s->poly[k])) return "soil.poly0 ... soil.poly6 must be finite";
    return NULL;
}

static int polynomial_describe(const SoilParams *s, char *buf, size_t size)
{
    return snprintf(buf, size, "soil.poly0..6 = %g %g %g %g %g %g %g [Pa/m^k]", s->poly[0],
                    s->poly[1], s->poly[2], s->poly[3], s->poly[4], s->poly[5], s->poly[6]);
}

/* ------------------------------------------------------------------------------------
 * The table of the laws: one entry per soil.sinkageModel choice
 */

const SinkageLaw SINKAGE_LAWS[] = {
    { SINKAGE_BEKKER, "bekker", bekker_pressure, bekker_check, bekker_power_law,
      bekker_describe,
      "soil.sinkageModel = bekker (1): the pressure-sinkage law p(Z) = "
      "(soil.kc / b + soil.kphi) Z^soil.n must be positive and increasing with the "
      "sinkage Z on (0, r], b and r the tire width and radius" },
    { SINKAGE_POLYNOMIAL, "polynomial", polynomial_pressure, polynomial_check, NULL,
      polynomial_describe,
      "soil.sinkageModel = polynomial (2): the pressure-sinkage law p(Z) = "
      "soil.poly0 + soil.poly1 Z + ... + soil.poly6 Z^6 [Pa, Z in m] must be "
      "positive and increasing with the sinkage Z on (0, r], r the tire radius "
      "(tire.radius, tire.front.radius, tire.rear.radius)" },
};
const size_t SINKAGE_LAW_COUNT = sizeof SINKAGE_LAWS / sizeof SINKAGE_LAWS[0];

const char SINKAGE_UNKNOWN[] = "soil.sinkageModel must be bekker (1) or polynomial (2)";

double soil_pressure(const SoilParams *s, double b, double Z)
{
    const SinkageLaw *law = s ? sinkage_law(s->sinkage_model) : NULL;
    return law ? law->pressure(s, b, Z) : 0.0;
}

char *soil_describe(const SoilParams *s, char *buf, size_t size)
{
    const SinkageLaw *law;
    int n;
    if (!buf || size == 0) return buf;
    buf[0] = '\0';
    if (!s) return buf;
    law = sinkage_law(s->sinkage_model);
    n = snprintf(buf, size, "soil.cohesion = %g Pa, soil.frictionAngle = %g deg, "
                 "soil.shearModulus = %g m, soil.rutRecovery = %g, soil.sinkageModel = %s (%d)",
                 s->c, s->phi * (180.0 / 3.14159265358979323846), s->K, s->aw,
                 law ? law->name : "unknown", s->sinkage_model);
    if (law && n >= 0 && (size_t)n + 2 < size) {
        buf[n] = ':';
        buf[n + 1] = ' ';
        law->describe(s, buf + n + 2, size - (size_t)n - 2);
    }
    return buf;
}

/* The pressure-sinkage law must be positive and rise with Z over the whole possible sinkage
 * (0, r], or the sinkage equation (22)-(23) has no unique root. Checked on a fine grid. */
static int pressure_rises(const SinkageLaw *law, const SoilParams *s, double b, double r)
{
    enum { N = 400 };
    int k;
    double prev = law->pressure(s, b, 0.0);
    for (k = 1; k <= N; k++) {
        double p = law->pressure(s, b, r * (double)k / (double)N);
        if (!isfinite(p) || !(p > prev) || !(p > 0.0)) return 0;
        prev = p;
    }
    return 1;
}

const char *soil_check(const SoilParams *s, double b, double r)
{
    const char *why = soil_check_params(s, b);
    const SinkageLaw *law;
    if (why) return why;
    if (!(r > 0.0 && b > 0.0)) return "the wheel needs a positive radius and width";
    law = sinkage_law(s->sinkage_model);   /* known: soil_check_params passed */
    if (!pressure_rises(law, s, b, r)) return law->not_rising;
    return NULL;
}
