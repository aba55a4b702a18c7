/* Every force of wheel_forces, and a short run of the tractor, over a grid of wheel options,
 * soils, loads, slips, side slips and node counts, printed as the exact bits (%a). Built
 * twice by CMake: build/wheel_dump (the node pairs of the quadrature loops in the two lanes
 * of T4Pair, numerics.h) and build/wheel_dump_scalar (the same physics compiled with
 * -DT4WS_SCALAR_PAIRS, the path of compilers without the vector extension).
 * fmu_test/test_scalar_pairs.py checks that both print the same bytes.
 *
 *   build/wheel_dump > a.txt     (one line per case)
 */
#include "wheel_soil.h"
#include "tractor.h"

#include <math.h>
#include <stdio.h>

static void print_forces(const char *tag, const WheelForces *f)
{
    printf("%s Z=%a th1=%a th2=%a th0=%a a=%a W=%a H=%a R=%a F=%a S=%a T=%a st=%d\n", tag,
           f->Z, f->theta1, f->theta2, f->theta0, f->a, f->W, f->H, f->R, f->F, f->S, f->T,
           f->status);
}

static void wheel_grid(void)
{
    static const WheelGeom geoms[2] = {{0.55, 0.28, TIRE_RIGID, 0.0, 0.0},
                                        {0.40, 0.20, TIRE_RIGID, 0.0, 0.0}};
    static const double loads[3] = {800.0, 3000.0, 12000.0};
    static const double slips[7] = {-2.0, -0.4, -0.05, 0.0, 0.1, 0.5, 0.99};
    static const double alphas[3] = {0.0, 0.15, -0.6};
    static const int rules[3] = {0, 7, 16};
    int gi, law, stress, sinkage, comb, part, soil, li, si, ai, ri;
    for (gi = 0; gi < 2; ++gi)
    for (soil = 0; soil < 2; ++soil)
    for (law = SLIP_LAW_CONTINUOUS; law <= SLIP_LAW_PAPER; ++law)
    for (stress = STRESS_PAPER; stress <= STRESS_WONG_REECE; ++stress)
    for (sinkage = SLIP_SINKAGE_NONE; sinkage <= SLIP_SINKAGE_LYASKO; ++sinkage)
    for (comb = COMBINED_SLIP_PAPER; comb <= COMBINED_SLIP_RESULTANT; ++comb)
    for (part = BRAKED_PART_I; part <= BRAKED_PART_II; ++part) {
        SoilParams s;
        WheelOptions o;
        WheelSoil w;
        if (part == BRAKED_PART_II && stress != STRESS_WONG_REECE) continue;
        soil_default(&s);
        if (soil) {   /* a soft, frictional soil: deeper contacts, the long sin/cos kernel */
            s.sinkage_model = SINKAGE_BEKKER;
            s.K = 0.004;
        }
        wheel_options_default(&o);
        o.slip_law = law; o.stress_model = stress; o.slip_sinkage = sinkage;
        o.combined_slip = comb; o.braked_stress = part;
        w.geom = &geoms[gi]; w.soil = &s; w.options = &o; w.trusted = 0;
        for (li = 0; li < 3; ++li)
        for (ri = 0; ri < 3; ++ri) {
            WheelContact c;
            WheelNumerics num;
            num.nodes = rules[ri];
            num.theta1_guess = NAN;
            num.wr_slope = 0.0;
            wheel_contact(&w, loads[li], &num, &c);
            for (si = 0; si < 7; ++si)
            for (ai = 0; ai < 3; ++ai) {
                WheelForces f;
                char tag[96];
                wheel_forces(&w, &c, slips[si], alphas[ai], &num, &f);
                snprintf(tag, sizeof tag, "g%d s%d l%d st%d sk%d c%d p%d W%d n%d i%d a%d", gi,
                         soil, law, stress, sinkage, comb, part, li, ri, si, ai);
                print_forces(tag, &f);
            }
        }
    }
}

static void tractor_run(int stress)
{
    TractorParams p;
    TractorState st;
    TractorInputs in = {-250.0 * 3.14159265358979323846 / 180.0, 1.0, 0.0, 0.0};
    TractorOutputs o;
    int k, w;
    tractor_default(&p);
    p.wheel.stress_model = stress;
    tractor_configure(&st, &p);
    tractor_init(&st, &in, &o);
    for (k = 0; k < 200; ++k) tractor_step(&st, &in, 0.01, &o);
    printf("tractor%d V=%a beta=%a omega=%a", stress, o.speed, o.side_slip_angle, o.yaw_rate);
    for (w = 0; w < TIRE_COUNT; ++w)
        printf(" F%d=%a S%d=%a", w, o.tire[w].tractive_force, w, o.tire[w].lateral_force);
    printf("\n");
}

int main(void)
{
    wheel_grid();
    tractor_run(STRESS_PAPER);
    tractor_run(STRESS_WONG_REECE);
    return 0;
}
