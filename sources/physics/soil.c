/* Soil parameters and pressure-sinkage laws (see soil.h). */
#include "soil.h"

#include <math.h>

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
