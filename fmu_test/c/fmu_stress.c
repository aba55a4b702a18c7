/* Robustness driver for the project's FMUs: dlopen()s an FMU binary and calls its FMI 2.0
 * co-simulation API the way no polite master would. Built once per FMU (fmu_stress_<Model>),
 * with that FMU's generated variable table (<Model>_vars.h, from its modelDescription.xml),
 * so it knows every variable's type, causality, variability, start and range. The .so may be
 * the plain build (build/lib/), the ASan+UBSan one (build/sanitize/lib/) or run under
 * valgrind: the driver only checks what the FMU answers; the tools check the memory.
 *
 *   fmu_stress_<Model> fuzz <Model.so> <cases> [seed] [first_case]
 *       random call orders with random values (NaN, +-Inf, +-1e308, denormals, negatives,
 *       out-of-range, random in range, the start values) on every variable, random step
 *       sizes and communication points, FMU states, serialization (also corrupted), reset,
 *       terminate, status inquiries, unsupported functions. A case fails on: a status out of
 *       0..4 or fmi2Fatal, an fmi2Error without a logged reason, a logger call whose format
 *       is not "%s", a non-finite Real read with fmi2OK/fmi2Warning, a rejected set that
 *       changed the instance (its serialized state), memory left allocated after
 *       fmi2FreeInstance (half the cases leave their FMU states to it), or a crash (the
 *       tools).
 *   fmu_stress_<Model> threads <Model.so> <threads> [steps] [step size]
 *       the same deterministic runs, first one after another, then on <threads> pthreads at
 *       once (each thread stepping two instances interleaved): the outputs must be bitwise
 *       the same. Prints the CPU/wall ratio of the parallel part (> 1: they really overlapped).
 *
 *   fmu_stress_<Model> clock <Model.so> <steps> <step size> [ns]
 *       a fixed-step master: <steps> doSteps of <step size>, the communication point of step k
 *       given as k * h (with "ns", as libcosim does: integer nanoseconds k * h_ns * 1e-9). The
 *       FMU must accept every one (its time must not drift from the master's).
 *
 * Exit status 0 when every case passed, 1 otherwise (each failure printed with its case
 * number: `fuzz <so> 1 <seed> <case>` replays it), 2 on a usage or loading problem.
 *
 * What does not depend on the FMI version (a case, its checks, the random values, FMU states
 * and serialization, the call orders, threads, clock, main) is in stress_core.h, shared with
 * the FMI 3 driver fmu3_stress.c; this file has the FMI 2 calls.
 */
#define _POSIX_C_SOURCE 200809L
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include VARS_HEADER
#include "fmu_loader.h"

#define FMI(name) fmi2##name
#define STRESS_FMI "fmi2"
#define STRESS_TOOL "fmu_stress"
#define STRESS_TAG ""
#define STRESS_STATE "FMUstate"
#define STRESS_BAD_MESSAGE "a format other than \"%%s\" or a bad category"
#define STRESS_GET_END 48       /* no other getters in free order */
#define STRESS_INQUIRE_END 92   /* the status inquiries */
#define STRESS_CASE_FIELDS                                                                \
    fmi2CallbackFunctions cb;                                                             \
    int counting;   /* our memory callbacks (else NULL ones: the FMU's fallback) */
#define STRESS_INST_FIELDS fmi2CallbackFunctions cb;

static Fmi2Api api;

#include "stress_core.h"

static void load_api(const char *so) { fmi2_api_load(STRESS_TOOL, so, &api); }

/* ---- memory: counting callbacks (thread-safe) --------------------------------------- */

static pthread_mutex_t mem_lock = PTHREAD_MUTEX_INITIALIZER;
static long live_blocks;

static void *counting_alloc(size_t n, size_t size)
{
    void *p = calloc(n, size);
    if (p) {
        pthread_mutex_lock(&mem_lock);
        live_blocks++;
        pthread_mutex_unlock(&mem_lock);
    }
    return p;
}
static void counting_free(void *p)
{
    if (!p) return;
    pthread_mutex_lock(&mem_lock);
    live_blocks--;
    pthread_mutex_unlock(&mem_lock);
    free(p);
}
static long blocks_alive(void)
{
    long n;
    pthread_mutex_lock(&mem_lock);
    n = live_blocks;
    pthread_mutex_unlock(&mem_lock);
    return n;
}

/* ---- logging: the message must come behind "%s", with a name and a known category ---- */

static void logger(fmi2ComponentEnvironment e, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    Env *env = (Env *)e;
    char buf[2048];
    va_list ap;
    if (!env) return;
    if (!env_message(env, (int)status, category,
                     message && strcmp(message, "%s") == 0 && name != NULL))
        return;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);   /* "%s" checked above */
    va_end(ap);
    printf("    [%s %d %s] %s\n", name, (int)status, category, buf);
}

/* ---- values ------------------------------------------------------------------------- */

static int is_real(unsigned vr) { return FMU_VARS[vr].type == FMU_REAL; }
static int is_integer(unsigned vr)
{
    return FMU_VARS[vr].type == FMU_INTEGER || FMU_VARS[vr].type == FMU_ENUMERATION;
}

/* A double as an fmi2Integer, saturated: no out-of-range conversion (undefined behaviour;
 * the sanitizer build traps it with float-cast-overflow). Also used on Real variables, whose
 * ranges (soil.kphi up to 1e10) exceed the int range, to call fmi2SetInteger on them. */
static fmi2Integer to_integer(double x)
{
    if (!(x >= (double)INT_MIN)) return INT_MIN;   /* NaN too */
    if (x > (double)INT_MAX) return INT_MAX;
    return (fmi2Integer)x;
}

static fmi2Integer random_integer(Rng *r, const FmuVarInfo *v)
{
    unsigned k = below(r, 10);
    if (k < 4) return to_integer(v->start);
    if (k < 8 && isfinite(v->min) && isfinite(v->max))
        return to_integer(v->min - 2.0 + floor((v->max - v->min + 5.0) * uniform(r)));
    switch (below(r, 4)) {
    case 0: return INT_MIN;
    case 1: return INT_MAX;
    case 2: return -1;
    default: return 0;
    }
}

/* ---- the FMI 2 calls -------------------------------------------------------------- */

static FMI(Status) get_real_value(void *c, unsigned vr, double *x)
{
    fmi2ValueReference r = vr;
    return api.get_real(c, &r, 1, x);
}

static void check_reals_finite(Case *k)
{
    fmi2ValueReference vr[FMU_NVARS];
    fmi2Real val[FMU_NVARS];
    size_t n = 0, j;
    unsigned i;
    fmi2Status st;
    for (i = 0; i < FMU_NVARS; i++)
        if (is_real(i)) vr[n++] = i;
    st = CALL(k, api.get_real(k->c, vr, n, val));
    if (st > fmi2Warning) return;
    for (j = 0; j < n; j++)
        if (!isfinite(val[j])) {
            fail(k, "%s = %g read with status %d", FMU_VARS[vr[j]].name, val[j], (int)st);
            return;
        }
}

static void op_set(Case *k, int settable_only)
{
    fmi2ValueReference vr[4];
    fmi2Real rv[4];
    fmi2Integer iv[4];
    fmi2Boolean bv[4];
    unsigned n = 1 + below(&k->rng, 4), j, kind = below(&k->rng, 10);
    /* one call per type; kind 9: a deliberately wrong call (unknown vr or wrong type) */
    FmuType type = kind < 6 ? FMU_REAL : kind < 8 ? FMU_INTEGER : FMU_BOOLEAN;
    if (settable_only && kind == 9) kind = 0;
    for (j = 0; j < n; j++) {
        unsigned v = below(&k->rng, FMU_NVARS), tries = 0;
        while (tries++ < 200 && (!(type == FMU_REAL ? is_real(v) : type == FMU_INTEGER ?
                                   is_integer(v) : FMU_VARS[v].type == FMU_BOOLEAN) ||
                                 (settable_only && FMU_VARS[v].causality != FMU_INPUT &&
                                  FMU_VARS[v].causality != FMU_PARAMETER)))
            v = below(&k->rng, FMU_NVARS);
        if (kind == 9) v = chance(&k->rng, 0.5) ? FMU_NVARS + below(&k->rng, 1000)
                                                : below(&k->rng, FMU_NVARS);
        vr[j] = v;
        if (v < FMU_NVARS) {
            rv[j] = settable_only ? random_value(&k->rng, &FMU_VARS[v], k->weird)
                                  : random_real(&k->rng, &FMU_VARS[v]);
            iv[j] = chance(&k->rng, settable_only ? 1.0 - k->weird : 0.0)
                        ? to_integer(FMU_VARS[v].start) : random_integer(&k->rng, &FMU_VARS[v]);
        } else {
            rv[j] = 1.0;
            iv[j] = 1;
        }
        bv[j] = chance(&k->rng, 0.1) ? 7 : (fmi2Boolean)below(&k->rng, 2);
    }
    op(k, "set type %d n %u vr[0] %u (%s) = %g / %d", (int)type, n, vr[0],
       vr[0] < FMU_NVARS ? FMU_VARS[vr[0]].name : "unknown", rv[0], (int)iv[0]);
    if (k->verbose)
        for (j = 0; j < n; j++)
            printf("      vr %u (%s) = %.17g / %d / %d\n", vr[j],
                   vr[j] < FMU_NVARS ? FMU_VARS[vr[j]].name : "unknown", rv[j], (int)iv[j],
                   (int)bv[j]);
    if (type == FMU_REAL) SET_CHECKED(k, api.set_real(k->c, vr, n, rv));
    else if (type == FMU_INTEGER) SET_CHECKED(k, api.set_integer(k->c, vr, n, iv));
    else SET_CHECKED(k, api.set_boolean(k->c, vr, n, bv));
}

static void step_call(Case *k, double t, double h)
{
    op(k, "doStep(%.17g, %g) at t %.17g", t, h, k->t);
    if (CALL(k, api.do_step(k->c, t, h, fmi2False)) <= fmi2Warning) {
        k->steps_ok++;
        k->t += h;
        check_reals_finite(k);
    }
}

static void sync_time(Case *k)
{
    fmi2Real t;
    long before = k->env.errors_logged;
    if (api.get_real_status(k->c, fmi2LastSuccessfulTime, &t) == fmi2OK) k->t = t;
    k->env.errors_logged = before;
}

static void op_inquire(Case *k)
{
    fmi2StatusKind kind = (fmi2StatusKind)below(&k->rng, 4);
    fmi2Status s;
    fmi2Real r;
    fmi2Integer i;
    fmi2Boolean b;
    fmi2String str;
    op(k, "status inquiries kind %d", (int)kind);
    CALL(k, api.get_status(k->c, kind, &s));
    CALL(k, api.get_real_status(k->c, kind, &r));
    CALL(k, api.get_integer_status(k->c, kind, &i));
    CALL(k, api.get_boolean_status(k->c, kind, &b));
    CALL(k, api.get_string_status(k->c, kind, &str));
}

static void op_unsupported(Case *k)
{
    fmi2ValueReference vr[1] = { 0 };
    fmi2Real x[1] = { 1.0 }, dx[1];
    fmi2Integer order[1] = { 1 };
    fmi2Status st;
    op(k, "unsupported functions");
    st = CALL(k, api.directional_derivative(k->c, vr, 1, vr, 1, x, dx));
    if (st != fmi2Error) fail(k, "fmi2GetDirectionalDerivative gave %d", (int)st);
    st = CALL(k, api.set_input_derivatives(k->c, vr, 1, order, x));
    if (st != fmi2Error) fail(k, "fmi2SetRealInputDerivatives gave %d", (int)st);
    st = CALL(k, api.get_output_derivatives(k->c, vr, 1, order, dx));
    if (st != fmi2Error) fail(k, "fmi2GetRealOutputDerivatives gave %d", (int)st);
    st = CALL(k, api.cancel_step(k->c));
}

static void op_setup(Case *k)
{
    double start = 0.0, stop = 1.0 + 20.0 * uniform(&k->rng);
    int stop_defined = (int)below(&k->rng, 2);
    switch (below(&k->rng, 8)) {
    case 0: start = NAN; break;
    case 1: start = -5.0 * uniform(&k->rng); break;
    case 2: start = 3.0; break;
    default: break;
    }
    if (chance(&k->rng, 0.1)) stop = start - 1.0;
    if (chance(&k->rng, 0.05)) stop = INFINITY;
    op(k, "setupExperiment(%g, %d, %g)", start, stop_defined, stop);
    if (CALL(k, api.setup_experiment(k->c, (fmi2Boolean)below(&k->rng, 2), 1e-6, start,
                                     (fmi2Boolean)stop_defined, stop)) == fmi2OK)
        k->t = start;
}

static void op_start(Case *k, unsigned w)
{
    if (w < 6) op_setup(k);
    else { op(k, "enterInit"); CALL(k, api.enter_init(k->c)); }
}

static void enter_initialization(Case *k)
{
    if (chance(&k->rng, 0.8)) {
        double stop = 2.0 + 10.0 * uniform(&k->rng);
        int defined = (int)below(&k->rng, 2);
        op(k, "setupExperiment(0, %d, %g)", defined, stop);
        CALL(k, api.setup_experiment(k->c, 0, 0.0, 0.0, (fmi2Boolean)defined, stop));
    }
    op(k, "enterInit");
    CALL(k, api.enter_init(k->c));
}

static void *instantiate(Case *k)
{
    static const char *locations[] = { NULL, "", "file:///tmp", "file:///nowhere/%s%n",
                                       "not a URI" };
    k->counting = chance(&k->rng, 0.8);
    memset(&k->cb, 0, sizeof k->cb);
    if (chance(&k->rng, 0.85)) k->cb.logger = logger;
    k->with_logger = k->cb.logger != NULL;
    if (k->counting) {
        k->cb.allocateMemory = counting_alloc;
        k->cb.freeMemory = counting_free;
    }
    k->cb.componentEnvironment = &k->env;
    k->env.name = chance(&k->rng, 0.1) ? "fuzz%s%n" : "fuzz";
    op(k, "instantiate");
    k->t = 0.0;
    k->env.error_on = 1;   /* errors and warnings are reported unless switched off */
    k->env.all_on = (int)below(&k->rng, 2);
    return api.instantiate(k->env.name, fmi2CoSimulation, FMU_GUID,
                           locations[below(&k->rng, 5)], &k->cb, fmi2False,
                           (fmi2Boolean)k->env.all_on);
}

static void *instantiate_peer(Case *k)
{
    return api.instantiate("peer", fmi2CoSimulation, FMU_GUID, NULL, &k->cb, fmi2False,
                           fmi2False);
}

static void bad_instantiate(Case *k)
{
    fmi2CallbackFunctions cb;
    fmi2Component bad;
    int empty_name = (int)below(&k->rng, 2), wrong_guid = (int)below(&k->rng, 2);
    int no_callbacks = chance(&k->rng, 0.3);
    memset(&cb, 0, sizeof cb);
    cb.logger = logger;
    cb.componentEnvironment = &k->env;
    op(k, "bad instantiate (empty name %d, wrong GUID %d, NULL callbacks %d)", empty_name,
       wrong_guid, no_callbacks);
    bad = api.instantiate(empty_name ? "" : "x", fmi2CoSimulation,
                          wrong_guid ? "{wrong}" : FMU_GUID, NULL,
                          no_callbacks ? NULL : &cb, 0, 0);
    if (bad && (empty_name || wrong_guid || no_callbacks))
        fail(k, "an invalid fmi2Instantiate returned an instance");
    if (!bad && !no_callbacks && (empty_name || wrong_guid) && k->env.errors_logged == 0)
        fail(k, "an invalid fmi2Instantiate logged no reason");
    if (bad) api.free_instance(bad);
    k->env.errors_logged = 0;
}

/* ---- threads and clock: the runs ---------------------------------------------------- */

static int start_run(Inst *in, Run *run)
{
    unsigned i;
    memset(&in->cb, 0, sizeof in->cb);
    in->cb.logger = logger;
    in->cb.allocateMemory = counting_alloc;
    in->cb.freeMemory = counting_free;
    in->cb.componentEnvironment = &in->env;
    memset(&in->env, 0, sizeof in->env);
    in->env.quiet = 1;
    in->env.name = "run";
    in->run = run;
    run->hash = 1469598103934665603ull;
    run->ok = 1;
    in->c = api.instantiate("run", fmi2CoSimulation, FMU_GUID, NULL, &in->cb, fmi2False,
                            fmi2False);
    if (!in->c || api.setup_experiment(in->c, 0, 0.0, 0.0, 0, 0.0) != fmi2OK ||
        api.enter_init(in->c) != fmi2OK) return 0;
    for (i = 0; i < FMU_NVARS; i++) {   /* inputs: start values moved by the seed */
        fmi2ValueReference vr = i;
        if (FMU_VARS[i].causality == FMU_INPUT && is_real(i)) {
            fmi2Real x = FMU_VARS[i].start + 0.01 * (double)(run->seed % 7);
            if (api.set_real(in->c, &vr, 1, &x) > fmi2Warning) return 0;
        }
    }
    return api.exit_init(in->c) <= fmi2Warning;
}

static int step_run(Inst *in, long step)
{
    fmi2ValueReference vr[FMU_NVARS];
    fmi2Real val[FMU_NVARS];
    size_t n = 0;
    unsigned i;
    double h = in->run->h, t = (double)step * h;
    for (i = 0; i < FMU_NVARS; i++) {
        if (FMU_VARS[i].causality == FMU_INPUT && is_real(i)) {
            fmi2ValueReference r = i;
            fmi2Real x = FMU_VARS[i].start + 0.1 * (fabs(FMU_VARS[i].start) + 0.1) *
                                                  sin(0.7 * t + (double)(in->run->seed + i));
            if (api.set_real(in->c, &r, 1, &x) > fmi2Warning) return 0;
        }
        if (is_real(i)) vr[n++] = i;
    }
    if (api.do_step(in->c, t, h, fmi2True) > fmi2Warning) return 0;
    if (api.get_real(in->c, vr, n, val) > fmi2Warning) return 0;
    in->run->hash = fnv64(in->run->hash, val, n * sizeof val[0]);
    return 1;
}

static FMI(Status) fixed_step(Inst *in, double t, double h)
{
    return api.do_step(in->c, t, h, fmi2True);
}
