/* The soil.* variables and the wheel.* law options, which every FMU with soil declares under
 * the same names (docs/variables.md, docs/wheel_soil_laws.md), mapped to the physics'
 * SoilParams and WheelOptions in one place.
 *
 * Include after the FMU's generated <Model>_vars.h: the function compiles against that FMU's
 * own VR_soil_* value references, so each FMU gets its own copy of this one definition. */
#ifndef SOIL_VALUES_H
#define SOIL_VALUES_H

#include "soil.h"
#include "wheel_soil.h"

static void soil_from_values(const double *v, SoilParams *s)
{
    int k;
    s->c = v[VR_soil_cohesion];
    s->phi = v[VR_soil_frictionAngle];
    s->K = v[VR_soil_shearModulus];
    s->sinkage_model = fmu_int(v[VR_soil_sinkageModel]);
    s->kc = v[VR_soil_kc];
    s->kphi = v[VR_soil_kphi];
    s->n = v[VR_soil_n];
    /* soil.poly0 ... soil.poly6 are declared consecutively (checked at compile time) */
    for (k = 0; k < 7; k++) s->poly[k] = v[VR_soil_poly0 + k];
    s->aw = v[VR_soil_rutRecovery];
}

/* the wheel.* law options (every FMU with soil declares them too) */
static void wheel_options_from_values(const double *v, WheelOptions *o)
{
    o->slip_law = (int)v[VR_wheel_slipLaw];
    o->stress_model = (int)v[VR_wheel_stressModel];
    o->c1 = v[VR_wheel_maxStressC1];
    o->c2 = v[VR_wheel_maxStressC2];
    o->slip_sinkage = (int)v[VR_wheel_slipSinkage];
    o->combined_slip = (int)v[VR_wheel_combinedSlip];
    o->braked_stress = (int)v[VR_wheel_brakedStress];
}

typedef char soil_poly_block[(VR_soil_poly6 - VR_soil_poly0 == 6 && VR_soil_poly3 - VR_soil_poly0 == 3)
                             ? 1 : -1];

#endif
