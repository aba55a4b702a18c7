/* Steering: steering wheel angle -> the four tire steer angles (docs/model.md section 4).
 * Plain C, no FMI types, no allocation, no I/O.
 *
 * Signs as docs/model.md section 1: a steer angle delta > 0 is clockwise (wheel turned to the
 * right), and the steering wheel angle theta_sw has the same sign, so a left turn has
 * theta_sw < 0 and every delta < 0. Wheel order: fl, fr, rl, rr (STEER_FL ... STEER_RR).
 */
#ifndef STEERING_H
#define STEERING_H

#include "status.h"

enum { STEER_TWO_WHEEL = 1, STEER_FOUR_WHEEL = 2 };   /* docs/variables.md steeringMode */

enum { STEER_FL = 0, STEER_FR = 1, STEER_RL = 2, STEER_RR = 3 };

/* steering_angles returns the PHYS_* bits of status.h (0 = all well): PHYS_STEER_LOCK
 * (|theta_sw| beyond the lock: the lock was used), PHYS_STEER_CLAMPED (a mean tire angle beyond
 * STEER_DELTA_MAX was clamped), PHYS_BAD_INPUT (NaN/Inf theta_sw, taken as 0, or an unusable
 * geometry). */

/* Largest mean tire angle the geometry accepts (85 deg): tan() stays finite. */
#define STEER_DELTA_MAX 1.4835298641951802

typedef struct SteeringParams {
    int mode;             /* STEER_TWO_WHEEL or STEER_FOUR_WHEEL */
    double ratio;         /* overall steering ratio N_s [1], > 0 */
    double rear_gain;     /* k_r [1]: rear/front mean angle near straight ahead (4WS) */
    double theta_c;       /* phase change angle theta_c [rad], > 0 */
    double lock;          /* largest |theta_sw| [rad], > 0 */
    double lf, lr;        /* CG to front / rear axle [m], > 0 */
    double tf, tr;        /* front / rear tread [m], > 0 */
} SteeringParams;

typedef struct SteerAngles {
    double theta_sw;      /* steering wheel angle actually used (after the lock) [rad] */
    double delta_f;       /* mean front angle theta_sw / N_s [rad] */
    double delta_r;       /* mean rear angle [rad] (0 in 2WS) */
    double delta[4];      /* tire angles fl, fr, rl, rr [rad], Ackermann about one centre */
    int status;           /* PHYS_* bits */
} SteerAngles;

/* Mean rear angle of section 4: delta_f k_r (1 - |theta_sw|/theta_c) in 4WS, 0 in 2WS. */
double steering_rear_mean(const SteeringParams *p, double theta_sw, double delta_f);

/* The four tire angles for steering wheel angle theta_sw (section 4, assumption 7):
 * each wheel's axle line passes through the point where the axle lines of the virtual
 * front wheel (l_f, 0, delta_f) and rear wheel (-l_r, 0, delta_r) meet; parallel lines
 * (delta_f = delta_r, crab steering, including straight ahead) give every wheel that angle.
 * Always fills *out with finite values; returns the PHYS_* bits (also in out->status). */
int steering_angles(const SteeringParams *p, double theta_sw, SteerAngles *out);

#endif
