/* The Wong & Reece sinkage solve (wheel_soil.c, wong_reece_theta1: (WR4) of
 * docs/wheel_soil_laws.md) does not depend on where it starts: for loads, slips, side slip
 * angles and both tires of the default soil, and under partII, the forces of wheel_forces from
 * a cold start (no guess: the contact's zero-slip angle), a guess just off the root, one far
 * below and one far above agree within 1e-9 relative (1e-6 N floor), and each is a vertical
 * equilibrium: the stress factor a = 1 within 1e-9, so the patch carries W. The contact's own
 * zero-slip solve is the same from a cold and a warm start within 2e-9 theta1.
 *
 * wheel_contact_deferred (the tractor's contact: the zero-slip equilibrium left to the force
 * passes) gives the same forces as wheel_contact's contact within 1e-9, at every slip of the
 * grid and at i = 0 exactly (where wheel_contact's contact is itself the equilibrium), and its
 * own passes are vertical equilibria; under lyasko (which needs the zero-slip sinkage) it is
 * wheel_contact bit for bit.
 *
 * The node stresses a tangential pass keeps (WheelNodeStress: wheel_tangential_keep) give the
 * lateral pass (wheel_forces_finish_keep) its own results bit for bit: every rule (odd and
 * even node counts, one that no longer fits the array), Part II, a side slip so large that the
 * lateral pass takes its node-by-node branch; stresses kept for another slip are not used; the
 * paper's stresses and a lifted wheel's pass keep none. An axle's differential solve hands the stresses of its last trial
 * on (AxleSlips.stress) whole: the forces finished from them are those finished without.
 *
 *   build/test_wong_reece_solve          exit status 0 when all checks pass
 */
#define _POSIX_C_SOURCE 199309L   /* clock_gettime, in c_test_util.h */
#include "driveline.h"
#include "wheel_soil.h"
#include "c_test_util.h"

#include <math.h>
#include <stdio.h>

static double rel(double a, double b, double floor_abs)
{
    return fabs(a - b) / fmax(fmax(fabs(a), fabs(b)), floor_abs);
}

/* the largest relative difference of theta1, H, R, T, S of two force results (1e-6 N floor) */
static double forces_rel(const WheelForces *f, const WheelForces *f0)
{
    double d = rel(f->theta1, f0->theta1, 0.0);
    d = fmax(d, rel(f->H, f0->H, 1e-6));
    d = fmax(d, rel(f->R, f0->R, 1e-6));
    d = fmax(d, rel(f->T, f0->T, 1e-6));
    return fmax(d, rel(f->S, f0->S, 1e-6));
}

/* *w: the wheel g on the default soil *s under Wong & Reece (*o), Part II at i < 0 if part2 */
static void wong_reece_wheel(const WheelGeom *g, int part2, SoilParams *s, WheelOptions *o,
                             WheelSoil *w)
{
    soil_default(s);
    wheel_options_default(o);
    o->stress_model = STRESS_WONG_REECE;
    if (part2) o->braked_stress = BRAKED_PART_II;
    w->geom = g; w->soil = s; w->options = o; w->trusted = 0;
}

static int same_forces(const WheelForces *a, const WheelForces *b)
{
    return a->Z == b->Z && a->theta1 == b->theta1 && a->theta2 == b->theta2
        && a->theta0 == b->theta0 && a->a == b->a && a->W == b->W && a->H == b->H
        && a->R == b->R && a->F == b->F && a->S == b->S && a->T == b->T
        && a->status == b->status;
}

/* The kept node stresses against the lateral pass's own (see the head of the file). */
static void kept_node_stresses(void)
{
    static const WheelGeom geoms[2] = {{0.55, 0.28, TIRE_RIGID, 0.0, 0.0},
                                        {0.40, 0.20, TIRE_RIGID, 0.0, 0.0}};
    static const double loads[2] = {3000.0, 12000.0};
    static const double slips[5] = {-0.4, -0.05, 0.0, 0.1, 0.5};
    static const double alphas[3] = {0.15, -0.6, 1.5707};   /* the last: node by node */
    static const int rules[5] = {0, 7, 9, 16, 20};          /* 20: 3 x 20 > the array */
    int part2, gi, li, si, ai, ri, cases = 0, kept = 0, all_same = 1, foreign_same = 1;
    int not_kept_past_cap = 1, read = 1;
    for (part2 = 0; part2 < 2; ++part2)
    for (gi = 0; gi < 2; ++gi) {
        SoilParams s;
        WheelOptions o;
        WheelSoil w;
        wong_reece_wheel(&geoms[gi], part2, &s, &o, &w);
        for (li = 0; li < 2; ++li) {
            WheelContact c;
            wheel_contact(&w, loads[li], NULL, &c);
            for (ri = 0; ri < 5; ++ri)
            for (si = 0; si < 5; ++si) {
                WheelNumerics num;
                WheelTangential t, tk, tother;
                WheelNodeStress ns, other;
                num.nodes = rules[ri];
                num.theta1_guess = NAN;
                num.wr_slope = 0.0;
                wheel_tangential(&w, &c, slips[si], &num, &t);
                wheel_tangential_keep(&w, &c, slips[si], &num, &tk, &ns);
                wheel_tangential_keep(&w, &c, slips[(si + 1) % 5], &num, &tother, &other);
                if (ns.n > 0) ++kept;
                if (rules[ri] == 20 && ns.n != 0) not_kept_past_cap = 0;
                for (ai = 0; ai < 3; ++ai) {
                    WheelForces f, fk, ff;
                    wheel_forces_finish(&w, &c, &t, alphas[ai], &f);
                    wheel_forces_finish_keep(&w, &c, &tk, &ns, alphas[ai], &fk);
                    wheel_forces_finish_keep(&w, &c, &t, &other, alphas[ai], &ff);
                    all_same &= same_forces(&f, &fk) && f.S != 0.0;
                    foreign_same &= same_forces(&f, &ff);
                    if (ns.n > 0) {   /* the lateral pass reads them: doubled, S changes */
                        WheelNodeStress twice = ns, off;
                        WheelForces f2;
                        int n, key;
                        for (n = 0; n < twice.n; ++n) twice.sigma[n] *= 2.0;
                        wheel_forces_finish_keep(&w, &c, &tk, &twice, alphas[ai], &f2);
                        read &= f2.S != fk.S && f2.H == fk.H;
                        /* ... but not when one of what they are for differs */
                        for (key = 0; key < 4; ++key) {
                            off = twice;
                            if (key == 0) off.theta1 = nextafter(off.theta1, 2.0);
                            if (key == 1) off.i = nextafter(off.i, 2.0);
                            if (key == 2) off.nodes += 1;
                            if (key == 3) off.n -= 1;
                            wheel_forces_finish_keep(&w, &c, &tk, &off, alphas[ai], &f2);
                            foreign_same &= same_forces(&f, &f2);
                        }
                    }
                    ++cases;
                }
            }
        }
    }
    printf("%d lateral passes with kept node stresses (%d tangential passes kept them)\n", cases,
           kept);
    check(all_same, "kept node stresses: the lateral pass's own W, H, R, S, T bit for bit",
          all_same, 1);
    check(foreign_same, "node stresses kept for another slip, entry angle or rule are not used",
          foreign_same, 1);
    check(read, "the lateral pass reads the kept stresses (doubled ones change S only)", read, 1);
    check(not_kept_past_cap, "a rule whose nodes do not fit the array keeps none",
          not_kept_past_cap, 1);
    check(kept >= 140, "most passes of a rule that fits keep their stresses (of 160)", kept, 160);
    {   /* the differential's last trial: AxleSlips.stress, finished as without */
        static const double vfs[3][2] = {{0.9, 1.1}, {0.95, 0.6}, {1.2, 1.25}};
        SoilParams s;
        WheelOptions o;
        WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
        WheelContact cl, cr;
        int v, k, handed = 0, same = 1;
        AxleProblem ax;
        wong_reece_wheel(&g, 0, &s, &o, &ax.wheel);
        wheel_contact_deferred(&ax.wheel, 7000.0, NULL, &cl);
        wheel_contact_deferred(&ax.wheel, 9000.0, NULL, &cr);
        ax.cl = &cl; ax.cr = &cr; ax.rule = DIFF_EQUAL_THRUST; ax.soil_right = NULL;
        for (v = 0; v < 3; ++v) {
            AxleSlips out;
            ax.vf_l = vfs[v][0];
            ax.vf_r = vfs[v][1];
            ax.vc_axle = 1.2;
            driveline_axle_slips(&ax, NULL, NULL, &out);
            for (k = 0; k < 2 && out.have_tangential; ++k) {
                WheelForces f, fk;
                const WheelContact *c = k == 0 ? &cl : &cr;
                if (out.stress[k].n > 0) ++handed;
                wheel_forces_finish(&ax.wheel, c, &out.tangential[k], 0.2, &f);
                wheel_forces_finish_keep(&ax.wheel, c, &out.tangential[k], &out.stress[k], 0.2,
                                         &fk);
                same &= same_forces(&f, &fk);
            }
        }
        check(handed == 6, "the differential hands on its last trial's node stresses", handed, 6);
        check(same, "... and the forces finished from them are those finished without", same, 1);
    }
    {   /* the paper's stresses: nothing kept */
        SoilParams s;
        WheelOptions o;
        WheelSoil w;
        WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
        WheelContact c;
        WheelTangential t;
        WheelNodeStress ns;
        soil_default(&s);
        wheel_options_default(&o);
        w.geom = &g; w.soil = &s; w.options = &o; w.trusted = 0;
        wheel_contact(&w, 8000.0, NULL, &c);
        ns.n = 99;
        wheel_tangential_keep(&w, &c, 0.1, NULL, &t, &ns);
        check(ns.n == 0, "the paper's stresses keep no node stresses", ns.n, 0);
        {   /* nor does a pass with nothing to integrate (a lifted wheel), under Wong & Reece */
            WheelContact lifted;
            o.stress_model = STRESS_WONG_REECE;
            wheel_contact(&w, 0.0, NULL, &lifted);
            ns.n = 99;
            wheel_tangential_keep(&w, &lifted, 0.1, NULL, &t, &ns);
            check(ns.n == 0, "a lifted wheel's pass keeps none (n = 0, not left as it was)", ns.n,
                  0);
        }
    }
}

/* The root of the equilibrium at load W and slip i, from a cold start (the tractor's deferred
 * contact): its pass in *t. */
static void root_at(const WheelSoil *w, double W, double i, WheelTangential *t)
{
    WheelContact c;
    wheel_contact_deferred(w, W, NULL, &c);
    wheel_tangential(w, &c, i, NULL, t);
}

/* The pass at load W and slip i started from the kept equilibrium e (wheel_equilibrium_start):
 * the start in *start, the pass in *t. */
static void started_at(const WheelSoil *w, const WheelEquilibrium *e, double W, double i,
                       double *start, WheelTangential *t)
{
    WheelContact c;
    WheelNumerics num;
    num.nodes = 0;
    wheel_contact_deferred(w, W, NULL, &c);
    wheel_equilibrium_start(e, W, i, &num);
    *start = num.theta1_guess;
    wheel_tangential(w, &c, i, &num, t);
}

/* Where the sinkage solve of the next trial starts (WheelEquilibrium, (WR5) of
 * docs/wheel_soil_laws.md): what wheel_equilibrium_keep measures, how close
 * wheel_equilibrium_start's first-order move comes to the next root, that a solve started at a
 * root accepts it in one pass, that a start it does not trust is not moved, and that the forces
 * do not depend on the start. */
static void equilibrium_starts(void)
{
    static const WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
    const double W0 = 5000.0, i0 = 0.15;
    SoilParams s;
    WheelOptions o;
    WheelSoil w;
    WheelEquilibrium e = WHEEL_EQUILIBRIUM_NONE, kept;
    WheelTangential t0, t1, tw, tt, tp;
    double start, slope_fd, plain, moved;
    wong_reece_wheel(&g, 0, &s, &o, &w);

    root_at(&w, W0, i0, &t0);
    wheel_equilibrium_keep(&e, &t0, W0);
    check_true(e.theta1 == t0.theta1 && e.i == t0.i && e.W == W0,
               "keep: the pass's entry angle, slip and load");
    check(e.slope > 0.2 && e.slope < 50.0, "keep: the solve's secant slope d ln W / d ln theta1",
          e.slope, 0.0);
    check(e.dslip == 0.0, "keep: no du/di from one equilibrium", e.dslip, 0.0);

    /* the slope is d ln W / d ln theta1 at fixed slip: against two roots 1e-4 apart in W */
    root_at(&w, W0 * (1.0 + 1e-4), i0, &tw);
    slope_fd = log1p(1e-4) / log(tw.theta1 / t0.theta1);
    check(fabs(e.slope / slope_fd - 1.0) <= 1e-3, "keep: the slope within 1e-3 of the roots' "
          "finite difference in W", e.slope, slope_fd);

    /* du/di from a second equilibrium at the same load */
    root_at(&w, W0, i0 + 1e-3, &t1);
    kept = e;
    wheel_equilibrium_keep(&e, &t1, W0);
    check(fabs(e.dslip - log(t1.theta1 / t0.theta1) / (t1.i - t0.i)) <= 1e-12 * fabs(e.dslip),
          "keep: du/di = ln(theta1' / theta1) / (i' - i) at the same load", e.dslip,
          log(t1.theta1 / t0.theta1) / (t1.i - t0.i));
    check(e.dslip != 0.0, "keep: ... a measured (non-zero) du/di", e.dslip, 0.0);
    {   /* not at another load, nor over a slip step below 1e-7 */
        WheelEquilibrium x = kept;
        WheelTangential tn = t1, tl;
        root_at(&w, W0 * (1.0 + 1e-4), i0 + 1e-3, &tl);   /* another load and another slip */
        wheel_equilibrium_keep(&x, &tl, W0 * (1.0 + 1e-4));
        check(x.dslip == kept.dslip, "keep: no du/di across two loads", x.dslip, kept.dslip);
        x = e;
        tn.i = e.i + 5e-8;
        wheel_equilibrium_keep(&x, &tn, W0);
        check(x.dslip == e.dslip, "keep: no du/di over a slip step below 1e-7", x.dslip, e.dslip);
    }

    /* the first-order move: each term alone and both, against the root there */
    {
        static const double dW[3] = {3e-4, 0.0, 3e-4}, di[3] = {0.0, 4e-4, 4e-4};
        int k;
        double worst = 0.0;
        for (k = 0; k < 3; ++k) {
            double W = W0 * (1.0 + dW[k]), i = t1.i + di[k];
            root_at(&w, W, i, &tt);
            started_at(&w, &e, W, i, &start, &tp);
            plain = fabs(log(e.theta1 / tt.theta1));
            moved = fabs(log(start / tt.theta1));
            worst = fmax(worst, moved / plain);
        }
        check(worst <= 1e-2, "start: the first-order move is within 1e-2 of the plain start's "
              "distance to the root (a load step, a slip step, both)", worst, 1e-2);
    }
    /* started at a root with its slope: accepted as it is (one pass); and a nearby prediction */
    started_at(&w, &e, W0, t1.i, &start, &tp);
    check_true(start == t1.theta1 && tp.theta1 == t1.theta1,
               "a solve started at its own root accepts it unmoved (one pass)");
    check(tp.wr_slope == e.slope, "... and keeps the slope it was given", tp.wr_slope, e.slope);
    {
        double W = W0 * (1.0 + 1e-6), i = t1.i + 1e-6;
        started_at(&w, &e, W, i, &start, &tp);
        root_at(&w, W, i, &tt);
        check(fabs(log(start / tt.theta1)) <= 1e-9, "a load and slip step of 1e-6: the moved "
              "start within 1e-9 of the root there", fabs(log(start / tt.theta1)), 1e-9);
        check(fabs(tp.H / tt.H - 1.0) <= 1e-9 && fabs(tp.T / tt.T - 1.0) <= 1e-9,
              "... with H and T within 1e-9 of the cold solve's", fabs(tp.H / tt.H - 1.0), 1e-9);
    }

    /* a start it does not trust is not moved; and the forces never depend on the start */
    {
        static const double bad_slope[3] = {0.0, 60.0, NAN};
        WheelEquilibrium x;
        int k, same = 1;
        double worst = 0.0;
        for (k = 0; k < 3; ++k) {
            x = e;
            x.slope = bad_slope[k];
            started_at(&w, &x, W0 * 1.01, 0.3, &start, &tp);
            same &= start == x.theta1;
        }
        x = e;
        x.dslip = 100.0;   /* a move of 100 x 0.2 > 0.1 */
        started_at(&w, &x, W0, e.i + 0.2, &start, &tp);
        same &= start == x.theta1;
        check(same, "start: no move without a plausible slope, nor one beyond 0.1", same, 1);
        x = e;
        x.theta1 = 0.0;
        started_at(&w, &x, W0, 0.3, &start, &tp);
        check_true(isnan(start), "start: none from an equilibrium without an angle");
        root_at(&w, W0 * 1.2, 0.4, &tt);
        for (k = 0; k < 4; ++k) {   /* plausible but wrong slopes and slip slopes */
            static const double sl[4] = {0.3, 49.0, 3.0, 3.0}, ds[4] = {0.0, 0.0, 99.0, -99.0};
            x = e;
            x.slope = sl[k];
            x.dslip = ds[k];
            started_at(&w, &x, W0 * 1.2, 0.4, &start, &tp);
            worst = fmax(worst, fmax(rel(tp.H, tt.H, 1e-6), rel(tp.T, tt.T, 1e-6)));
            worst = fmax(worst, rel(tp.theta1, tt.theta1, 0.0));
        }
        check(worst <= 1e-9, "forces from wrong slopes within 1e-9 of the cold start's", worst,
              1e-9);
    }

    /* a pass that is no equilibrium: its angle as a start only */
    {
        WheelTangential tl = t1;
        WheelEquilibrium x = e;
        tl.status |= PHYS_SINKAGE_LIMIT;
        wheel_equilibrium_keep(&x, &tl, W0);
        check_true(x.theta1 == tl.theta1 && x.W == 0.0 && x.slope == 0.0 && x.dslip == 0.0,
                   "keep: the sinkage limit leaves a start only (W, slope, du/di 0)");
        tl.theta1 = 2.0;   /* beyond theta1_max */
        wheel_equilibrium_keep(&x, &tl, W0);
        check(x.theta1 == 0.0, "keep: no angle beyond theta1_max", x.theta1, 0.0);
    }
}

/* The differential solve keeps each wheel's equilibrium of its last trial in the warm start
 * (DiffWarmStart.eq) under Wong & Reece, and the next solve started from it finds the same
 * slips; under the paper's stresses it keeps none. */
static void axle_keeps_equilibria(void)
{
    SoilParams s;
    WheelOptions o;
    WheelGeom g = {0.55, 0.28, TIRE_RIGID, 0.0, 0.0};
    WheelContact cl, cr;
    AxleProblem ax;
    AxleSlips out, again, cold;
    DiffWarmStart warm = {NAN, 0.0, 0, {WHEEL_EQUILIBRIUM_NONE, WHEEL_EQUILIBRIUM_NONE}};
    int k, filled = 1;
    wong_reece_wheel(&g, 0, &s, &o, &ax.wheel);
    wheel_contact_deferred(&ax.wheel, 7000.0, NULL, &cl);
    wheel_contact_deferred(&ax.wheel, 9000.0, NULL, &cr);
    ax.cl = &cl; ax.cr = &cr; ax.rule = DIFF_EQUAL_THRUST; ax.soil_right = NULL;
    ax.vf_l = 0.95; ax.vf_r = 1.05; ax.vc_axle = 1.2;
    driveline_axle_slips(&ax, NULL, &warm, &out);
    for (k = 0; k < 2; ++k) {
        const WheelEquilibrium *e = &warm.eq[k];
        filled &= e->theta1 == out.tangential[k].theta1 && e->i == out.tangential[k].i
                  && e->W == (k ? cr.W : cl.W) && e->slope > 0.2 && e->slope < 50.0;
    }
    check(filled, "Wong & Reece: the warm start keeps each wheel's last equilibrium", filled, 1);
    {   /* the same axle again: its first trial is the solution, started at the kept angles;
           each kept angle replaced by the same root reached from another start (other bits
           within the solve's tolerance), which only a solve started there returns */
        DiffWarmStart before;
        int other = 1;
        for (k = 0; k < 2; ++k) {
            WheelTangential t;
            WheelNumerics num;
            num.nodes = 0;
            num.theta1_guess = warm.eq[k].theta1 * 1.01;
            num.wr_slope = 0.0;
            wheel_tangential(&ax.wheel, k ? &cr : &cl, warm.eq[k].i, &num, &t);
            other &= t.theta1 != warm.eq[k].theta1
                     && fabs(t.theta1 / warm.eq[k].theta1 - 1.0) <= 1e-9;
            warm.eq[k].theta1 = t.theta1;
        }
        check(other, "(two starts of one root give other bits within 1e-9)", other, 1);
        before = warm;
        driveline_axle_slips(&ax, NULL, &warm, &again);
        check_true(again.evals == 2 && again.tangential[0].theta1 == before.eq[0].theta1
                   && again.tangential[1].theta1 == before.eq[1].theta1,
                   "the same axle from its warm start: one trial, the kept equilibria unmoved");
    }
    ax.vf_r = 1.0501;   /* the next step */
    driveline_axle_slips(&ax, NULL, &warm, &again);
    driveline_axle_slips(&ax, NULL, NULL, &cold);
    check(fabs(again.i_l - cold.i_l) <= 1e-8 && fabs(again.i_r - cold.i_r) <= 1e-8,
          "... and the next solve from it finds the cold solve's slips within 1e-8",
          fabs(again.i_l - cold.i_l), 1e-8);
    {
        DiffWarmStart paper = {NAN, 0.0, 0, {WHEEL_EQUILIBRIUM_NONE, WHEEL_EQUILIBRIUM_NONE}};
        WheelContact pl, pr;
        o.stress_model = STRESS_PAPER;
        wheel_contact_deferred(&ax.wheel, 7000.0, NULL, &pl);
        wheel_contact_deferred(&ax.wheel, 9000.0, NULL, &pr);
        ax.cl = &pl; ax.cr = &pr;
        driveline_axle_slips(&ax, NULL, &paper, &out);
        check_true(out.have_tangential && paper.eq[0].theta1 == 0.0 && paper.eq[1].W == 0.0,
                   "the paper's stresses: the warm start keeps no equilibrium");
    }
}

int main(void)
{
    static const WheelGeom geoms[2] = {{0.55, 0.28, TIRE_RIGID, 0.0, 0.0},
                                        {0.40, 0.20, TIRE_RIGID, 0.0, 0.0}};
    static const double loads[3] = {3000.0, 8000.0, 15000.0};
    static const double slips[7] = {-0.3, -0.05, 0.0, 0.02, 0.1, 0.3, 0.6};
    static const double alphas[2] = {0.0, 0.15};
    double worst_force = 0.0, worst_a = 0.0, worst_contact = 0.0, worst_deferred = 0.0;
    int gi, li, si, ai, part2, cases = 0, deferred_cases = 0, lyasko_same = 1, flagged = 1;

    for (part2 = 0; part2 < 2; ++part2)
    for (gi = 0; gi < 2; ++gi) {
        SoilParams s;
        WheelOptions o;
        WheelSoil w;
        wong_reece_wheel(&geoms[gi], part2, &s, &o, &w);
        for (li = 0; li < 3; ++li) {
            WheelContact c, cw;
            WheelNumerics warm;
            wheel_contact(&w, loads[li], NULL, &c);
            warm.nodes = 0;
            warm.theta1_guess = c.theta1 * (1.0 + 3e-3);
            warm.wr_slope = 0.0;
            wheel_contact(&w, loads[li], &warm, &cw);
            worst_contact = fmax(worst_contact, rel(cw.theta1, c.theta1, 0.0));
            {
                WheelContact cd, cl, cld;
                WheelOptions ol = o;
                WheelSoil wl = w;
                wheel_contact_deferred(&w, loads[li], NULL, &cd);
                flagged &= cd.wr_deferred == 1 && c.wr_deferred == 0;
                for (si = 0; si < 7; ++si)
                for (ai = 0; ai < 2; ++ai) {
                    WheelForces f0, fd;
                    wheel_forces(&w, &c, slips[si], alphas[ai], NULL, &f0);
                    wheel_forces(&w, &cd, slips[si], alphas[ai], NULL, &fd);
                    worst_deferred = fmax(worst_deferred, forces_rel(&fd, &f0));
                    worst_deferred = fmax(worst_deferred, rel(fd.Z, f0.Z, 0.0));
                    worst_a = fmax(worst_a, fabs(fd.a - 1.0));
                    ++deferred_cases;
                }
                ol.slip_sinkage = SLIP_SINKAGE_LYASKO;
                wl.options = &ol;
                wheel_contact(&wl, loads[li], NULL, &cl);
                wheel_contact_deferred(&wl, loads[li], NULL, &cld);
                lyasko_same &= cl.theta1 == cld.theta1 && cl.Z == cld.Z && cld.wr_deferred == 0;
            }
            for (si = 0; si < 7; ++si)
            for (ai = 0; ai < 2; ++ai) {
                static const double starts[3] = {1.0 + 1e-6, 0.5, 2.5};   /* x the root */
                WheelForces f0, f;
                WheelNumerics num;
                int k;
                wheel_forces(&w, &c, slips[si], alphas[ai], NULL, &f0);
                worst_a = fmax(worst_a, fabs(f0.a - 1.0));
                for (k = 0; k < 3; ++k) {
                    num.nodes = 0;
                    num.theta1_guess = fmin(f0.theta1 * starts[k], 1.5);
                    num.wr_slope = 0.0;
                    wheel_forces(&w, &c, slips[si], alphas[ai], &num, &f);
                    worst_force = fmax(worst_force, forces_rel(&f, &f0));
                    worst_a = fmax(worst_a, fabs(f.a - 1.0));
                    ++cases;
                }
            }
        }
    }
    printf("%d warm-started Wong-Reece force evaluations against cold ones\n", cases);
    check(worst_force <= 1e-9, "theta1, H, R, T, S from any start within 1e-9 of the cold start",
          worst_force, 1e-9);
    check(worst_a <= 1e-9, "vertical equilibrium: |a - 1| <= 1e-9", worst_a, 1e-9);
    check(worst_contact <= 2e-9, "contact theta1 from a warm start within 2e-9 of the cold one",
          worst_contact, 2e-9);
    printf("%d force evaluations on wheel_contact_deferred's contact\n", deferred_cases);
    check(worst_deferred <= 1e-9, "wheel_contact_deferred: theta1, Z, H, R, T, S within 1e-9 of "
          "wheel_contact's, i = 0 included", worst_deferred, 1e-9);
    check(flagged, "wheel_contact_deferred marks its contact (wr_deferred), wheel_contact does "
          "not", flagged, 1);
    check(lyasko_same, "under lyasko wheel_contact_deferred is wheel_contact", lyasko_same, 1);
    kept_node_stresses();
    equilibrium_starts();
    axle_keeps_equilibria();
    return checks_summary("test_wong_reece_solve");
}
