/* Steering: steering wheel angle -> four tire angles (docs/model.md section 4). */
#include "steering.h"

#include <math.h>

static double clamp_abs(double x, double max, int *clamped)
{
    if (x > max) { *clamped = 1; return max; }
    if (x < -max) { *clamped = 1; return -max; }
    return x;
}

/* Angle of a wheel whose axle line passes through the turning centre, from
 * tan(delta) = num / den; the wheel plane is a line, so delta stays in [-pi/2, pi/2]
 * (den = 0: the centre lies on the wheel's own x line, delta = +-90 deg). */
static double axle_line_angle(double num, double den)
{
    return den < 0.0 ? atan2(-num, -den) : atan2(num, den);
}

double steering_rear_mean(const SteeringParams *p, double theta_sw, double delta_f)
{
    if (p->mode != STEER_FOUR_WHEEL)
        return 0.0;
    /* in phase below |theta_sw| = theta_c, opposite phase beyond (section 4) */
    return delta_f * p->rear_gain * (1.0 - fabs(theta_sw) / p->theta_c);
}

/* A set-up the angles can be computed for: positive ratio, theta_c, lock and wheelbase,
 * finite treads and gains. */
static int steering_usable(const SteeringParams *p, double L)
{
    return p->ratio > 0.0 && p->theta_c > 0.0 && p->lock > 0.0 && L > 0.0 && isfinite(L)
        && isfinite(p->tf) && isfinite(p->tr) && isfinite(p->rear_gain) && isfinite(p->ratio)
        && isfinite(p->theta_c);
}

/* Ackermann about the common centre (assumption 7). With D = tan(delta_f) - tan(delta_r)
 * the centre is y_c = -L / D, x_c = l_f + y_c tan(delta_f) (the paper's eq. (37) with
 * gamma = -delta); for a wheel at (x, y) tan(delta) = (x - x_c)/(y - y_c), which for a
 * front wheel (x = l_f) is L tan(delta_f) / (L + y D) and for a rear wheel (x = -l_r)
 * L tan(delta_r) / (L + y D). D = 0 (parallel axle lines, straight ahead included)
 * needs no special case: every wheel then takes the common angle. */
static void ackermann(const SteeringParams *p, double L, SteerAngles *out)
{
    double tan_f = tan(out->delta_f), tan_r = tan(out->delta_r), D = tan_f - tan_r, den;
    double y[4];
    int w;
    y[STEER_FL] = 0.5 * p->tf;
    y[STEER_FR] = -0.5 * p->tf;
    y[STEER_RL] = 0.5 * p->tr;
    y[STEER_RR] = -0.5 * p->tr;
    for (w = 0; w < 4; ++w) {
        if (D == 0.0) {   /* exactly parallel: skip the atan(tan()) round trip */
            out->delta[w] = w < 2 ? out->delta_f : out->delta_r;
            continue;
        }
        den = L + y[w] * D;
        out->delta[w] = axle_line_angle(L * (w < 2 ? tan_f : tan_r), den);
    }
}

int steering_angles(const SteeringParams *p, double theta_sw, SteerAngles *out)
{
    int status = PHYS_OK, clamped = 0;
    double L = p->lf + p->lr;
    int w;

    if (!isfinite(theta_sw)) {
        theta_sw = 0.0;
        status |= PHYS_BAD_INPUT;
    }
    if (!steering_usable(p, L)) {
        /* unusable geometry: report straight ahead rather than garbage */
        out->theta_sw = theta_sw;
        out->delta_f = out->delta_r = 0.0;
        for (w = 0; w < 4; ++w) out->delta[w] = 0.0;
        out->status = status | PHYS_BAD_INPUT;
        return out->status;
    }

    /* steering lock */
    if (fabs(theta_sw) > p->lock) {
        theta_sw = theta_sw > 0.0 ? p->lock : -p->lock;
        status |= PHYS_STEER_LOCK;
    }
    out->theta_sw = theta_sw;

    /* mean front and rear angles (section 4) */
    out->delta_f = clamp_abs(theta_sw / p->ratio, STEER_DELTA_MAX, &clamped);
    out->delta_r = clamp_abs(steering_rear_mean(p, theta_sw, out->delta_f), STEER_DELTA_MAX,
                             &clamped);
    if (clamped) status |= PHYS_STEER_CLAMPED;

    ackermann(p, L, out);
    out->status = status;
    return status;
}
