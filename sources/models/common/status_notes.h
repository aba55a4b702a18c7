/* The one message table of the FMU model files: what each physics status bit (status.h, one
 * vocabulary for every physics module) means to a user, and how serious it is. Tractor4WS logs
 * these texts; RigidWheelSoil logs, for the bits a single wheel meets, texts that name its
 * input values, with the severity of this table. The order of the table is the order of the log.
 * Each model file that includes it gets its own copy (static data, no build change). */
#ifndef STATUS_NOTES_H
#define STATUS_NOTES_H

#include <stddef.h>

#include "fmu_model.h"
#include "status.h"

typedef struct StatusNote {
    unsigned bit;
    FmuStatus status;     /* FMU_WARNING: a condition; FMU_ERROR: no valid result */
    const char *text;
} StatusNote;

static const StatusNote STATUS_NOTES[] = {
    { PHYS_STEER_LOCK, FMU_WARNING,
      "|steeringWheelAngle| is beyond steering.lock: the lock angle is used" },
    { PHYS_STEER_CLAMPED, FMU_WARNING, "a mean tire steer angle beyond 85 deg was clamped" },
    { PHYS_FALLBACK, FMU_WARNING,
      "front axle: the equal-thrust rule has no slip root (a wheel is pushed hard); solved by "
      "equal torque (docs/model.md section 5) until it has one again" },
    { PHYS_FALLBACK_REAR, FMU_WARNING,
      "rear axle: the equal-thrust rule has no slip root (a wheel is pushed hard); solved by "
      "equal torque (docs/model.md section 5) until it has one again" },
    { PHYS_NO_DIFF_ROOT, FMU_WARNING,
      "an axle's differential has no root even by equal torque: the slip at the end of the "
      "legal range was used" },
    { PHYS_WHEEL_LIFTED, FMU_WARNING,
      "a wheel has lifted off (normal load <= 0): its forces are zero, its partner carries the "
      "axle load (the four loads still sum to m g)" },
    { PHYS_SINKAGE_LIMIT, FMU_WARNING,
      "a wheel's load is more than the soil carries: its sinkage is held just below its radius" },
    { PHYS_SLIP_SATURATED, FMU_WARNING, "a tire slip reached the edge of its legal range" },
    { PHYS_ALPHA_CLAMPED, FMU_WARNING, "a tire side slip angle beyond 90 deg was clamped" },
    { PHYS_LOW_SPEED, FMU_WARNING,
      "speed below 0.01 m/s: the side slip angle is frozen (eq. (35) is singular at V = 0)" },
    { PHYS_BAD_INPUT, FMU_WARNING, "a non-finite input was replaced by 0" },
    { PHYS_NOT_DRIVEN, FMU_WARNING, "nominalSpeed ~ 0: the axles do not turn, the wheels are locked" },
    { PHYS_DIFF_JUMP, FMU_WARNING,
      "an axle's left-minus-right thrust (or torque) changes sign only across a jump of the "
      "wheel law: refused as a root (docs/vehicle_motion.md); the torque rule is used, or the "
      "jump itself when the torque jumps too" },
    { PHYS_AGAINST_ROTATION, FMU_WARNING,
      "a wheel travels against its rotation (dragged backward, or reverse gear while rolling "
      "forward): its forces are the wheel law's at its spin-in-place limit, slip 1; a locked "
      "wheel sliding backward has its mirror image's (docs/vehicle_motion.md)" },
    { PHYS_BAD_PARAMS, FMU_ERROR, "the parameters are inconsistent: nothing was computed" },
    { PHYS_INVALID, FMU_ERROR, "the step gave a non-finite state and was rejected" },
};

#define STATUS_NOTE_COUNT (sizeof STATUS_NOTES / sizeof STATUS_NOTES[0])

/* The log category of a note. */
static const char *status_note_category(const StatusNote *n)
{
    return n->status >= FMU_ERROR ? "logStatusError" : "logStatusWarning";
}

#endif
