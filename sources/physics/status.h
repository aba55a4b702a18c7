/* The status bits of every physics module: one vocabulary (0 = all well). steering, wheel_soil,
 * driveline and tractor return these bits, each module the ones it can meet (listed at its
 * functions), and a caller ORs them together unchanged: the tractor's status of one call is the
 * OR of its own bits and those of the modules it called. The FMU model files turn the bits into
 * log messages with one table (sources/models/common/status_notes.h).
 * Plain C, no FMI types. The values are those of the former tractor bits TR_* (the status
 * fields of a serialized FMU state keep their meaning).
 */
#ifndef STATUS_H
#define STATUS_H

enum {
    PHYS_OK               = 0,
    /* steering */
    PHYS_STEER_LOCK       = 1u << 0,  /* |steering wheel angle| beyond steering.lock: lock used */
    PHYS_STEER_CLAMPED    = 1u << 1,  /* a mean tire angle beyond 85 deg was clamped */
    /* driveline (the open differential of one axle) */
    PHYS_FALLBACK         = 1u << 2,  /* equal thrust asked for but H_l = H_r has no root on the
                                         legal domain: solved by equal torque T_l = T_r instead.
                                         In the tractor's status: the front axle's (below) */
    PHYS_FALLBACK_REAR    = 1u << 3,  /* tractor only: the rear axle's PHYS_FALLBACK, which
                                         tractor.c moves to this bit so that the log names the
                                         axle (PHYS_FALLBACK_EITHER: either axle) */
    PHYS_NO_DIFF_ROOT     = 1u << 4,  /* not even equal torque has a root: the domain end with
                                         the smaller torque difference was taken */
    /* wheel_soil (and the tractor's loads) */
    PHYS_WHEEL_LIFTED     = 1u << 5,  /* W <= 0: wheel off the ground, all its forces zero (the
                                         tractor: its partner or the other axle carries the rest,
                                         the four loads sum to m g, docs/vehicle_motion.md) */
    PHYS_SINKAGE_LIMIT    = 1u << 6,  /* W too large: the sinkage would reach the radius; Z held
                                         just below r */
    PHYS_SLIP_SATURATED   = 1u << 7,  /* a slip at the edge of its legal range: the wheel's clamp
                                         to [WS_SLIP_MIN, WS_SLIP_MAX], a differential domain end,
                                         or an axle that does not turn */
    PHYS_ALPHA_CLAMPED    = 1u << 8,  /* |side slip angle| beyond 90 deg (WS_ALPHA_MAX) clamped */
    /* tractor */
    PHYS_LOW_SPEED        = 1u << 9,  /* |V| < TRACTOR_V_MIN: beta frozen (with the axles not
                                         turning the stick-slip rule of the locked wheels
                                         applies, docs/vehicle_motion.md section 2a) */
    PHYS_BAD_INPUT        = 1u << 10, /* a NaN/Inf input was taken as 0 and the call went on
                                         (steering: also an unusable geometry) */
    PHYS_BAD_PARAMS       = 1u << 11, /* not configured (tractor_configure refused the
                                         parameters): nothing computed, state kept */
    PHYS_INVALID          = 1u << 12, /* no valid result: a wheel's geometry, soil, contact or
                                         inputs are non-finite or non-physical (zero forces
                                         returned), or a step gave a non-finite state (rejected,
                                         state kept) */
    /* driveline */
    PHYS_NOT_DRIVEN       = 1u << 13, /* axle circumferential speed ~ 0: wheels locked */
    PHYS_DIFF_JUMP        = 1u << 14, /* a differential's sign change across a jump of the wheel
                                         law was refused as a root (docs/vehicle_motion.md); with
                                         PHYS_FALLBACK for the thrust rule, with PHYS_NO_DIFF_ROOT
                                         when the torque rule jumps too */
    PHYS_AGAINST_ROTATION = 1u << 15  /* a wheel travels against its rotation: kinematic slip
                                         > 1 (taken at the law's spin-in-place limit i = 1), or
                                         a locked wheel dragged backward (mirrored)
                                         (docs/vehicle_motion.md, "Any direction") */
};

/* Either axle fell back to equal torque (the tractor's status.equalTorqueFallback). */
#define PHYS_FALLBACK_EITHER (PHYS_FALLBACK | PHYS_FALLBACK_REAR)

#endif
