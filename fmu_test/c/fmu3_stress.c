/* Robustness driver for the FMI 3.0 variants of the project's FMUs (the FMI 3 counterpart of
 * fmu_stress.c): dlopen()s an FMU's FMI 3 binary and calls its API the way no polite master
 * would. Built once per FMU (fmu3_stress_<Model>) with that FMU's generated variable table
 * (<Model>_vars.h) and FMI 3 type table (fmi3_model_types.h), so it knows every variable's
 * FMI 3 type, causality, variability, start and range. The .so may be the plain build
 * (build/fmi3/lib/), the ASan+UBSan one (build/sanitize/fmi3/lib/) or run under valgrind.
 *
 *   fmu3_stress_<Model> fuzz <Model.so> <cases> [seed] [first_case]
 *       random call orders and values (NaN, +-Inf, +-1e308, denormals, out of range, items
 *       that are not in an enumeration, nValues != nValueReferences, the time variable, NULL
 *       arrays and NULL doStep outputs) on every variable, random step sizes and points, FMU
 *       states (got, set, serialized, corrupted, forged with the checksum recomputed, through
 *       a peer instance), reset, terminate,
 *       event mode and the other functions the FMU does not provide. A case fails on: a
 *       status out of 0..4 or fmi3Fatal, an fmi3Error without a logged reason, a logger call
 *       with a NULL message or an unknown category, a non-finite Float64 read with
 *       fmi3OK/fmi3Warning, a rejected set that changed the instance (its serialized state),
 *       fmi3DoStep returning eventHandlingNeeded or earlyReturn, or a lastSuccessfulTime
 *       other than the end of an accepted step (the start of a refused one), an unsupported
 *       function that did not return fmi3Error, or a crash (the tools check the memory: the
 *       FMI 3 API has no memory callbacks to count with).
 *   fmu3_stress_<Model> threads <Model.so> <threads> [steps] [step size]
 *       deterministic runs one after another, then on <threads> pthreads (two instances
 *       interleaved on each): the outputs must be bitwise the same.
 *   fmu3_stress_<Model> clock <Model.so> <steps> <step size> [ns]
 *       a fixed-step master: every communication point given as k * h (with "ns", as
 *       libcosim does: integer nanoseconds k * h_ns * 1e-9); every step must be accepted.
 *
 * Exit status 0 when every case passed, 1 otherwise (`fuzz <so> 1 <seed> <case>` replays a
 * case verbosely), 2 on a usage or loading problem.
 *
 * The version-independent part (a case, its checks, FMU states, call orders, threads, clock,
 * main) is stress_core.h, shared with fmu_stress.c; this file has the FMI 3 calls.
 */
#define _POSIX_C_SOURCE 200809L
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include VARS_HEADER
#include "fmi3_model_types.h"
#include "fmu_loader.h"

#define FMI(name) fmi3##name
#define STRESS_FMI "fmi3"
#define STRESS_TOOL "fmu3_stress"
#define STRESS_TAG "3"
#define STRESS_STATE "FMUState"
#define STRESS_BAD_MESSAGE "a NULL message or a bad category"
#define STRESS_GET_END 46       /* then the other getters */
#define STRESS_INQUIRE_END 88   /* no status inquiries in FMI 3 */
#define STRESS_LAST_TIME        /* fmi3DoStep reports lastSuccessfulTime */
#define STRESS_CASE_FIELDS
#define STRESS_INST_FIELDS

/* ---- the FMU's API ------------------------------------------------------------------ */

typedef struct Api {
    FmuLib lib;
    fmi3InstantiateCoSimulationTYPE *instantiate;
    fmi3InstantiateModelExchangeTYPE *instantiate_me;
    fmi3FreeInstanceTYPE *free_instance;
    fmi3SetDebugLoggingTYPE *set_debug_logging;
    fmi3EnterInitializationModeTYPE *enter_init;
    fmi3ExitInitializationModeTYPE *exit_init;
    fmi3EnterEventModeTYPE *enter_event_mode;
    fmi3EnterStepModeTYPE *enter_step_mode;
    fmi3UpdateDiscreteStatesTYPE *update_discrete_states;
    fmi3EnterConfigurationModeTYPE *enter_configuration_mode;
    fmi3TerminateTYPE *terminate;
    fmi3ResetTYPE *reset;
    fmi3GetFloat64TYPE *get_float64;
    fmi3GetInt32TYPE *get_int32;
    fmi3GetInt64TYPE *get_int64;
    fmi3GetBooleanTYPE *get_boolean;
    fmi3GetFloat32TYPE *get_float32;
    fmi3GetStringTYPE *get_string;
    fmi3SetFloat64TYPE *set_float64;
    fmi3SetInt32TYPE *set_int32;
    fmi3SetInt64TYPE *set_int64;
    fmi3SetBooleanTYPE *set_boolean;
    fmi3SetUInt8TYPE *set_uint8;
    fmi3GetFMUStateTYPE *get_state;
    fmi3SetFMUStateTYPE *set_state;
    fmi3FreeFMUStateTYPE *free_state;
    fmi3SerializedFMUStateSizeTYPE *serialized_size;
    fmi3SerializeFMUStateTYPE *serialize;
    fmi3DeserializeFMUStateTYPE *deserialize;
    fmi3GetDirectionalDerivativeTYPE *directional_derivative;
    fmi3GetOutputDerivativesTYPE *get_output_derivatives;
    fmi3DoStepTYPE *do_step;
} Api;

static Api api;

#include "stress_core.h"

static void load_api(const char *so)
{
#define BIND(field, name) fmu_lib_bind(STRESS_TOOL, api.lib, name, &api.field)
    api.lib = fmu_lib_open(STRESS_TOOL, so);
    BIND(instantiate, "fmi3InstantiateCoSimulation");
    BIND(instantiate_me, "fmi3InstantiateModelExchange");
    BIND(free_instance, "fmi3FreeInstance");
    BIND(set_debug_logging, "fmi3SetDebugLogging");
    BIND(enter_init, "fmi3EnterInitializationMode");
    BIND(exit_init, "fmi3ExitInitializationMode");
    BIND(enter_event_mode, "fmi3EnterEventMode");
    BIND(enter_step_mode, "fmi3EnterStepMode");
    BIND(update_discrete_states, "fmi3UpdateDiscreteStates");
    BIND(enter_configuration_mode, "fmi3EnterConfigurationMode");
    BIND(terminate, "fmi3Terminate");
    BIND(reset, "fmi3Reset");
    BIND(get_float64, "fmi3GetFloat64");
    BIND(get_int32, "fmi3GetInt32");
    BIND(get_int64, "fmi3GetInt64");
    BIND(get_boolean, "fmi3GetBoolean");
    BIND(get_float32, "fmi3GetFloat32");
    BIND(get_string, "fmi3GetString");
    BIND(set_float64, "fmi3SetFloat64");
    BIND(set_int32, "fmi3SetInt32");
    BIND(set_int64, "fmi3SetInt64");
    BIND(set_boolean, "fmi3SetBoolean");
    BIND(set_uint8, "fmi3SetUInt8");
    BIND(get_state, "fmi3GetFMUState");
    BIND(set_state, "fmi3SetFMUState");
    BIND(free_state, "fmi3FreeFMUState");
    BIND(serialized_size, "fmi3SerializedFMUStateSize");
    BIND(serialize, "fmi3SerializeFMUState");
    BIND(deserialize, "fmi3DeserializeFMUState");
    BIND(directional_derivative, "fmi3GetDirectionalDerivative");
    BIND(get_output_derivatives, "fmi3GetOutputDerivatives");
    BIND(do_step, "fmi3DoStep");
#undef BIND
}

/* The FMI 3 API has no memory callbacks to count with: the tools check the memory. */
static long blocks_alive(void) { return 0; }

/* ---- logging: a message and a known category ---------------------------------------- */

static void logger(fmi3InstanceEnvironment e, fmi3Status status, fmi3String category,
                   fmi3String message)
{
    Env *env = (Env *)e;
    if (!env) return;
    if (env_message(env, (int)status, category, message != NULL))
        printf("    [%d %s] %s\n", (int)status, category, message);
}

/* ---- values ------------------------------------------------------------------------- */

static int type_of(unsigned vr) { return vr == FMI3_TIME_VR ? FMI3_T_FLOAT64 : FMI3_VAR_TYPES[vr]; }

static int64_t random_integer(Rng *r, const FmuVarInfo *v, int wide)
{
    unsigned k = below(r, 10);
    if (k < 4) return (int64_t)v->start;
    if (k < 8 && isfinite(v->min) && isfinite(v->max))
        return (int64_t)(v->min - 2.0 + floor((v->max - v->min + 5.0) * uniform(r)));
    switch (below(r, 4)) {
    case 0: return wide ? INT64_MIN : INT_MIN;
    case 1: return wide ? INT64_MAX : INT_MAX;
    case 2: return -1;
    default: return 0;
    }
}

/* ---- the FMI 3 calls -------------------------------------------------------------- */

static FMI(Status) get_real_value(void *c, unsigned vr, double *x)
{
    fmi3ValueReference r = vr;
    return api.get_float64(c, &r, 1, x, 1);
}

static void check_reals_finite(Case *k)
{
    fmi3ValueReference vr[FMU_NVARS + 1];
    fmi3Float64 val[FMU_NVARS + 1];
    size_t n = 0, j;
    unsigned i;
    fmi3Status st;
    for (i = 0; i < FMU_NVARS; i++)
        if (type_of(i) == FMI3_T_FLOAT64) vr[n++] = i;
    vr[n++] = FMI3_TIME_VR;
    st = CALL(k, api.get_float64(k->c, vr, n, val, n));
    if (st > fmi3Warning) return;
    for (j = 0; j < n; j++)
        if (!isfinite(val[j])) {
            fail(k, "vr %u = %g read with status %d", vr[j], val[j], (int)st);
            return;
        }
}

static const int KINDS[] = { FMI3_T_FLOAT64, FMI3_T_FLOAT64, FMI3_T_FLOAT64, FMI3_T_FLOAT64,
                             FMI3_T_INT32, FMI3_T_ENUMERATION, FMI3_T_ENUMERATION,
                             FMI3_T_BOOLEAN };

static void op_set(Case *k, int settable_only)
{
    fmi3ValueReference vr[4];
    fmi3Float64 rv[4];
    fmi3Int32 iv[4];
    fmi3Int64 lv[4];
    fmi3Boolean bv[4];
    fmi3UInt8 uv[4] = { 0, 0, 0, 0 };
    unsigned n = 1 + below(&k->rng, 4), j, wrong = !settable_only && chance(&k->rng, 0.2);
    int kind = KINDS[below(&k->rng, (unsigned)(sizeof KINDS / sizeof KINDS[0]))];
    size_t n_values = n;
    for (j = 0; j < n; j++) {
        unsigned v = below(&k->rng, FMU_NVARS), tries = 0;
        while (tries++ < 300 && (type_of(v) != kind ||
                                 (settable_only && FMU_VARS[v].causality != FMU_INPUT &&
                                  FMU_VARS[v].causality != FMU_PARAMETER)))
            v = below(&k->rng, FMU_NVARS);
        if (wrong) {
            switch (below(&k->rng, 4)) {
            case 0: v = FMU_NVARS + 1 + below(&k->rng, 1000); break;   /* unknown */
            case 1: v = FMI3_TIME_VR; break;                          /* the independent */
            case 2: v = below(&k->rng, FMU_NVARS); break;             /* any type */
            default: n_values = n + 1; break;                         /* count mismatch */
            }
        }
        vr[j] = v;
        if (v < FMU_NVARS) {
            rv[j] = settable_only ? random_value(&k->rng, &FMU_VARS[v], k->weird)
                                  : random_real(&k->rng, &FMU_VARS[v]);
            iv[j] = chance(&k->rng, settable_only ? 1.0 - k->weird : 0.0)
                        ? (fmi3Int32)FMU_VARS[v].start
                        : (fmi3Int32)random_integer(&k->rng, &FMU_VARS[v], 0);
            lv[j] = chance(&k->rng, settable_only ? 1.0 - k->weird : 0.0)
                        ? (fmi3Int64)FMU_VARS[v].start : random_integer(&k->rng, &FMU_VARS[v], 1);
        } else {
            rv[j] = 1.0;
            iv[j] = 1;
            lv[j] = 1;
        }
        bv[j] = (fmi3Boolean)below(&k->rng, 2);
    }
    op(k, "set kind %d n %u nValues %lu vr[0] %u (%s) = %g / %d / %lld", kind, n,
       (unsigned long)n_values, vr[0], vr[0] < FMU_NVARS ? FMU_VARS[vr[0]].name : "other",
       rv[0], (int)iv[0], (long long)lv[0]);
    SET_CHECKED(k, wrong && chance(&k->rng, 0.1) ? api.set_uint8(k->c, vr, n, uv, n)
                   : kind == FMI3_T_FLOAT64 ? api.set_float64(k->c, vr, n, rv, n_values)
                   : kind == FMI3_T_INT32 ? api.set_int32(k->c, vr, n, iv, n_values)
                   : kind == FMI3_T_ENUMERATION ? api.set_int64(k->c, vr, n, lv, n_values)
                   : api.set_boolean(k->c, vr, n, bv, n_values));
}

static void op_inquire(Case *k)
{
    fmi3ValueReference vr[2];
    fmi3Int32 iv[2];
    fmi3Int64 lv[2];
    fmi3Boolean bv[2];
    fmi3Float32 fv[2];
    unsigned w = below(&k->rng, 5);
    vr[0] = below(&k->rng, FMU_NVARS + 3);
    vr[1] = below(&k->rng, FMU_NVARS);
    op(k, "get other %u vr %u %u", w, vr[0], vr[1]);
    if (w == 0) CALL(k, api.get_int32(k->c, vr, 2, iv, 2));
    else if (w == 1) CALL(k, api.get_int64(k->c, vr, 2, lv, 2));
    else if (w == 2) CALL(k, api.get_boolean(k->c, vr, 2, bv, 2));
    else if (w == 3) {
        if (CALL(k, api.get_float32(k->c, vr, 2, fv, 2)) != fmi3Error)
            fail(k, "fmi3GetFloat32 of a Float32-less FMU did not fail");
    } else CALL(k, api.get_float64(k->c, chance(&k->rng, 0.5) ? NULL : vr, 2, NULL, 2));
}

static void step_call(Case *k, double t, double h)
{
    fmi3Status st;
    fmi3Boolean event = 7, terminate = 7, early = 7;
    fmi3Float64 last = NAN;
    int null_out = chance(&k->rng, k->weird * 0.1);
    op(k, "doStep(%.17g, %g) at t %.17g%s", t, h, k->t, null_out ? " NULL outputs" : "");
    if (null_out) {
        st = CALL(k, api.do_step(k->c, t, h, fmi3False, NULL, &terminate, &early, &last));
        if (st != fmi3Error) fail(k, "fmi3DoStep with a NULL output gave %d", (int)st);
        return;
    }
    st = CALL(k, api.do_step(k->c, t, h, fmi3False, &event, &terminate, &early, &last));
    if (st <= fmi3Warning) {
        if (event != fmi3False || early != fmi3False || terminate != fmi3False)
            fail(k, "accepted step with eventHandlingNeeded %d earlyReturn %d "
                    "terminateSimulation %d", (int)event, (int)early, (int)terminate);
        /* time belongs to the master: the step ends at its communication point + h */
        if (last != t + h) fail(k, "lastSuccessfulTime %.17g, step ended at %.17g", last,
                                t + h);
        k->steps_ok++;
        k->t = t + h;
        check_reals_finite(k);
    } else if (event == fmi3False && early == fmi3False && last == last) {
        /* a refused step that reached the outputs: the FMU stays where it was (where it is
         * when the driver could not read it, e.g. a restored state with parameters pending) */
        if (k->t != k->t) k->t = last;
        else if (last != k->t)
            fail(k, "refused step: lastSuccessfulTime %.17g, FMU at %.17g", last, k->t);
    }
}

static void sync_time(Case *k)
{
    fmi3ValueReference vr = FMI3_TIME_VR;
    fmi3Float64 t;
    long before = k->env.errors_logged;
    /* a get refused (a restored state whose parameters are pending validation): the time is
     * not known until a step says where the FMU is */
    k->t = api.get_float64(k->c, &vr, 1, &t, 1) <= fmi3Warning ? t : NAN;
    k->env.errors_logged = before;
}

/* Event mode and everything else not provided must fail with a reason, never crash. */
static void op_unsupported(Case *k)
{
    fmi3ValueReference vr[1] = { 0 };
    fmi3Float64 x[1] = { 1.0 }, dx[1];
    fmi3Int32 order[1] = { 1 };
    fmi3Boolean b1, b2, b3, b4, b5;
    fmi3Float64 next;
    fmi3Status st;
    unsigned w = below(&k->rng, 6);
    op(k, "unsupported function %u", w);
    switch (w) {
    case 0: st = CALL(k, api.enter_event_mode(k->c)); break;
    case 1: st = CALL(k, api.enter_step_mode(k->c)); break;
    case 2: st = CALL(k, api.update_discrete_states(k->c, &b1, &b2, &b3, &b4, &b5, &next)); break;
    case 3: st = CALL(k, api.enter_configuration_mode(k->c)); break;
    case 4: st = CALL(k, api.directional_derivative(k->c, vr, 1, vr, 1, x, 1, dx, 1)); break;
    default: st = CALL(k, api.get_output_derivatives(k->c, vr, 1, order, dx, 1)); break;
    }
    if (st != fmi3Error) fail(k, "unsupported function %u gave %d", w, (int)st);
}

static void op_enter_init(Case *k, int odd)
{
    double start = 0.0, stop = 2.0 + 10.0 * uniform(&k->rng);
    int stop_defined = (int)below(&k->rng, 2);
    if (odd) {
        static const double starts[] = { 0.0, -1.0, 1e9, NAN, INFINITY };
        start = starts[below(&k->rng, 5)];
        if (chance(&k->rng, 0.3)) stop = start - 1.0;
        if (chance(&k->rng, 0.1)) stop = NAN;
    }
    op(k, "enterInit(start %g, stop %d %g)", start, stop_defined, stop);
    if (CALL(k, api.enter_init(k->c, (fmi3Boolean)below(&k->rng, 2), 1e-6, start,
                               (fmi3Boolean)stop_defined, stop)) == fmi3OK)
        k->t = start;
}

static void op_start(Case *k, unsigned w)
{
    (void)w;
    op_enter_init(k, (int)below(&k->rng, 2));
}

static void enter_initialization(Case *k)
{
    unsigned n;
    for (n = below(&k->rng, 3); n > 0; n--) op_set(k, 1);   /* in Instantiated */
    op_enter_init(k, 0);
}

static void *instantiate(Case *k)
{
    static const char *paths[] = { NULL, "", "/tmp/", "/nowhere/%s%n", "not a path" };
    k->with_logger = chance(&k->rng, 0.85);
    op(k, "instantiate");
    k->t = 0.0;
    k->env.error_on = 1;
    k->env.all_on = (int)below(&k->rng, 2);
    return api.instantiate(chance(&k->rng, 0.1) ? "fuzz%s%n" : "fuzz", FMU_GUID,
                           paths[below(&k->rng, 5)], fmi3False, (fmi3Boolean)k->env.all_on,
                           fmi3False, (fmi3Boolean)below(&k->rng, 2), NULL, 0, &k->env,
                           k->with_logger ? logger : NULL, NULL);
}

static void *instantiate_peer(Case *k)
{
    return api.instantiate("peer", FMU_GUID, NULL, fmi3False, fmi3False, fmi3False, fmi3False,
                           NULL, 0, &k->env, logger, NULL);
}

static void bad_instantiate(Case *k)
{
    unsigned what = below(&k->rng, 5);
    fmi3Instance bad;
    k->env.errors_logged = 0;
    op(k, "bad instantiate %u", what);
    switch (what) {
    case 0:
        bad = api.instantiate("", FMU_GUID, NULL, 0, 0, 0, 0, NULL, 0, &k->env, logger, NULL);
        break;
    case 1:
        bad = api.instantiate("x", "{wrong}", NULL, 0, 0, 0, 0, NULL, 0, &k->env, logger, NULL);
        break;
    case 2:
        bad = api.instantiate("x", NULL, NULL, 0, 0, 0, 0, NULL, 0, &k->env, logger, NULL);
        break;
    case 3:   /* event mode requested from an FMU without one */
        bad = api.instantiate("x", FMU_GUID, NULL, 0, 0, fmi3True, 0, NULL, 0, &k->env, logger,
                              NULL);
        break;
    default:
        bad = api.instantiate_me("x", FMU_GUID, NULL, 0, 0, &k->env, logger);
        break;
    }
    if (bad) {
        fail(k, "an invalid instantiation (%u) returned an instance", what);
        api.free_instance(bad);
    } else if (k->env.errors_logged == 0) {
        fail(k, "an invalid instantiation (%u) logged no reason", what);
    }
    k->env.errors_logged = 0;
}

/* ---- threads and clock: the runs ---------------------------------------------------- */

static int start_run(Inst *in, Run *run)
{
    unsigned i;
    memset(&in->env, 0, sizeof in->env);
    in->env.quiet = 1;
    in->run = run;
    run->hash = 1469598103934665603ull;
    run->ok = 1;
    in->c = api.instantiate("run", FMU_GUID, NULL, fmi3False, fmi3False, fmi3False, fmi3False,
                            NULL, 0, &in->env, logger, NULL);
    if (!in->c || api.enter_init(in->c, 0, 0.0, 0.0, 0, 0.0) != fmi3OK) return 0;
    for (i = 0; i < FMU_NVARS; i++) {
        fmi3ValueReference vr = i;
        if (FMU_VARS[i].causality == FMU_INPUT && type_of(i) == FMI3_T_FLOAT64) {
            fmi3Float64 x = FMU_VARS[i].start + 0.01 * (double)(run->seed % 7);
            if (api.set_float64(in->c, &vr, 1, &x, 1) > fmi3Warning) return 0;
        }
    }
    return api.exit_init(in->c) <= fmi3Warning;
}

static int step_run(Inst *in, long step)
{
    fmi3ValueReference vr[FMU_NVARS];
    fmi3Float64 val[FMU_NVARS], last;
    fmi3Boolean event, terminate, early;
    size_t n = 0;
    unsigned i;
    double h = in->run->h, t = (double)step * h;
    for (i = 0; i < FMU_NVARS; i++) {
        if (FMU_VARS[i].causality == FMU_INPUT && type_of(i) == FMI3_T_FLOAT64) {
            fmi3ValueReference r = i;
            fmi3Float64 x = FMU_VARS[i].start + 0.1 * (fabs(FMU_VARS[i].start) + 0.1) *
                                                    sin(0.7 * t + (double)(in->run->seed + i));
            if (api.set_float64(in->c, &r, 1, &x, 1) > fmi3Warning) return 0;
        }
        if (type_of(i) == FMI3_T_FLOAT64) vr[n++] = i;
    }
    if (api.do_step(in->c, t, h, fmi3True, &event, &terminate, &early, &last) > fmi3Warning)
        return 0;
    if (api.get_float64(in->c, vr, n, val, n) > fmi3Warning) return 0;
    in->run->hash = fnv64(in->run->hash, val, n * sizeof val[0]);
    return 1;
}

static FMI(Status) fixed_step(Inst *in, double t, double h)
{
    fmi3Boolean event, terminate, early;
    return api.do_step(in->c, t, h, fmi3True, &event, &terminate, &early, &in->last_time);
}
