/* The Driver FMU's model: its variables (Driver_vars.h, generated from modelDescription.xml)
 * mapped onto the path-following driver of sources/physics/driver.c (pure pursuit, Coulter
 * 1992, CMU-RI-TR-92-01). The path is derived from the fixed parameters in initialize and
 * again in check_state (derived data in a state from outside is not trusted); the tunable
 * gains, speeds and shuttle times are read from v in each step. */
#include <math.h>

#include "Driver_vars.h"
#include "driver.h"
#include "fmu_model.h"

/* The model's working data: POD, copied and serialized verbatim by the FMI layer. */
typedef struct DriverModel {
    DriverState st;
    int lock_noted;        /* the lock note was logged in this episode */
    double implement;      /* the implement command, ramped towards the path's flag */
    DriverPath path;       /* derived from the fixed parameters */
} DriverModel;

static void params_from(const double *v, DriverParams *p)
{
    p->lookahead_min = v[VR_pursuit_lookahead];
    p->lookahead_gain = v[VR_pursuit_lookaheadGain];
    p->steering_mode = fmu_int(v[VR_steeringMode]);
    p->wheelbase = v[VR_vehicle_wheelbase];
    p->cg_ratio = v[VR_vehicle_cgRatio];
    p->steer_ratio = v[VR_steering_ratio];
    p->rear_gain = v[VR_steering_rearGain];
    p->phase_change = v[VR_steering_phaseChangeAngle];
    p->lock = v[VR_steering_lock];
    p->steer_rate = v[VR_steering_rate];
    p->speed_work = v[VR_speed_work];
    p->speed_turn = v[VR_speed_turn];
    p->accel = v[VR_speed_acceleration];
    p->shuttle_threshold = v[VR_shuttle_speedThreshold];
    p->shuttle_dwell = v[VR_shuttle_dwell];
    p->shuttle_max_wait = v[VR_shuttle_maxWait];
    p->manoeuvre = fmu_int(v[VR_path_manoeuvre]);
    p->side = fmu_int(v[VR_path_side]);
    p->width = v[VR_path_width];
    p->radius = v[VR_path_turnRadius];
    p->lock_fraction = v[VR_path_lockFraction];
    p->edge = v[VR_path_edge];
    p->implement_offset = v[VR_path_implementOffset];
    p->exit_length = v[VR_path_exitLength];
    p->reverse_length = v[VR_path_reverseLength];
    p->spacing = v[VR_path_spacing];
}

static DriverInput input_from(const double *v)
{
    DriverInput in;
    in.x = v[VR_position_x];
    in.y = v[VR_position_y];
    in.psi = v[VR_heading];
    in.speed = v[VR_speed];
    return in;
}

static double path_length(const DriverPath *P)
{
    double len = 0.0;
    int k;
    for (k = 0; k < P->nlegs; ++k) len += P->s[P->leg_start[k + 1] - 1];
    return len;
}

static void write_outputs(double *v, const DriverModel *m)
{
    v[VR_steeringWheelAngle] = m->st.theta;
    v[VR_nominalSpeed] = m->st.v_cmd;
    v[VR_implement_lowered] = m->implement;
    v[VR_lateralError] = m->st.lateral_error;
    v[VR_headingError] = m->st.heading_error;
    v[VR_distanceToGo] = m->st.distance_to_go;
    v[VR_leg] = m->st.leg;
    v[VR_done] = m->st.phase == DRV_DONE ? 1.0 : 0.0;
    v[VR_turnRadius] = m->path.radius;
    v[VR_pathLength] = path_length(&m->path);
}

/* The commands are the state's (they change only in a step): a restored FMU state, or a set
 * input, gives back the outputs of the state it holds. */
static FmuStatus driver_update_outputs(FmuContext *ctx, double *v, void *state)
{
    (void)ctx;
    write_outputs(v, (const DriverModel *)state);
    return FMU_OK;
}

/* The parameters and the path they give: NULL when usable, else why not. */
static const char *derive(const double *v, DriverParams *p, DriverPath *path)
{
    const char *why;
    params_from(v, p);
    why = driver_check(p);
    if (!why) why = driver_build_path(p, path);
    return why;
}

static FmuStatus refuse(FmuContext *ctx, const char *why, const DriverParams *p)
{
    fmu_log(ctx, FMU_ERROR, "logStatusError",
            "Driver: %s (path.manoeuvre %d, path.side %d, path.width %g m, path.turnRadius %g m, "
            "path.lockFraction %g, steering.lock %g rad, steering.rearGain %g, "
            "steering.phaseChangeAngle %g rad, path.spacing %g m)",
            why, p->manoeuvre, p->side, p->width, p->radius, p->lock_fraction, p->lock,
            p->rear_gain, p->phase_change, p->spacing);
    return FMU_ERROR;
}

/* The parameters must give a path (built here in a scratch copy, about 70 kB of stack); a
 * semicircle tighter than the tractor's kinematic radius at the lock is accepted with a
 * warning (the driver then steers at the lock). */
static FmuStatus driver_validate(FmuContext *ctx, const double *v)
{
    DriverParams p, q;
    DriverModel scratch;
    const char *why = derive(v, &p, &scratch.path);
    if (why) return refuse(ctx, why, &p);
    q = p;
    q.radius = 0.0;
    q.lock_fraction = 1.0;
    if (p.manoeuvre == DRV_SEMICIRCLE && 0.5 * p.width < driver_turn_radius(&q)) {
        fmu_log(ctx, FMU_WARNING, "logStatusWarning",
                "Driver: the semicircle's radius path.width/2 = %g m is below the tractor's "
                "kinematic radius at the lock: it cannot be followed exactly", 0.5 * p.width);
        return FMU_WARNING;
    }
    return FMU_OK;
}

static FmuStatus driver_initialize(FmuContext *ctx, double *v, void *state, double t0)
{
    DriverModel *m = (DriverModel *)state;
    DriverParams p;
    DriverInput in = input_from(v);
    const char *why = derive(v, &p, &m->path);
    (void)t0;
    if (why) return refuse(ctx, why, &p);
    driver_init(&p, &m->path, &in, &m->st);
    m->lock_noted = 0;
    m->implement = 1.0;   /* the tractor starts at work: lowered, raised (ramped) if not */
    write_outputs(v, m);
    return FMU_OK;
}

static FmuStatus driver_do_step(FmuContext *ctx, double *v, void *state, double t, double h)
{
    DriverModel *m = (DriverModel *)state;
    DriverParams p;
    DriverInput in = input_from(v);
    FmuStatus status = FMU_OK;
    int notes;
    double ramp;
    params_from(v, &p);
    notes = driver_step(&p, &m->path, &in, h, &m->st);
    /* the implement command ramps towards the point's flag over implement.liftTime */
    ramp = v[VR_implement_liftTime] > 0.0 ? h / v[VR_implement_liftTime] : 1.0;
    m->implement = m->st.implement > m->implement + ramp ? m->implement + ramp
                 : (m->st.implement < m->implement - ramp ? m->implement - ramp
                                                          : m->st.implement);
    if (notes & DRV_NOTE_BAD_INPUT) {
        fmu_log(ctx, FMU_ERROR, "logStatusError",
                "Driver: the pose or speed input is not finite at t = %g s", t);
        return FMU_ERROR;
    }
    if ((notes & DRV_NOTE_LOCK) && !m->lock_noted)
        fmu_log(ctx, FMU_OK, "logEvents",
                "Driver: the steering command reached steering.lock %g rad at t = %g s "
                "(the path is tighter than the tractor turns here)", p.lock, t);
    m->lock_noted = (notes & DRV_NOTE_LOCK) ? 1 : 0;
    if (notes & DRV_NOTE_LEG)
        fmu_log(ctx, FMU_OK, "logEvents", "Driver: leg %d (%s) begins at t = %g s",
                m->st.leg, m->path.leg_dir[m->st.leg] > 0 ? "forward" : "reverse", t + h);
    if (notes & DRV_NOTE_DONE)
        fmu_log(ctx, FMU_OK, "logEvents", "Driver: end of the path at t = %g s", t + h);
    if (notes & DRV_NOTE_SHUTTLE_TIMEOUT) {
        fmu_log(ctx, FMU_WARNING, "logStatusWarning",
                "Driver: shuttle: |speed| did not stay below shuttle.speedThreshold %g m/s for "
                "shuttle.dwell %g s within shuttle.maxWait %g s (speed %g m/s): direction "
                "changed anyway at t = %g s", p.shuttle_threshold, p.shuttle_dwell,
                p.shuttle_max_wait, in.speed, t + h);
        status = FMU_WARNING;
    }
    write_outputs(v, m);
    return status;
}

/* A state from outside: the path is derived again from v, then the run's state is checked
 * against it. */
static FmuStatus model_check_state(FmuContext *ctx, const double *v, void *state)
{
    DriverModel *m = (DriverModel *)state;
    DriverParams p;
    const char *why = derive(v, &p, &m->path);
    if (why) return refuse(ctx, why, &p);
    why = driver_check_state(&p, &m->path, &m->st);
    if (!why && m->lock_noted != 0 && m->lock_noted != 1) why = "corrupt lock flag";
    if (!why && !(m->implement >= 0.0 && m->implement <= 1.0))
        why = "implement command outside [0, 1]";
    if (why) {
        fmu_log(ctx, FMU_ERROR, "logStatusError", "Driver state: %s", why);
        return FMU_ERROR;
    }
    return FMU_OK;
}

const FmuModelDef FMU_MODEL = {
    FMU_MODEL_IDENTITY,
    sizeof(DriverModel),
    driver_validate,
    driver_initialize,
    driver_update_outputs,
    driver_do_step,
    model_check_state,
    NULL,   /* parameters_changed: the path is derived in initialize and check_state */
};
