/* The shared FMI layer (sources/fmi2/fmu_framework.c) on a mock model, for the paths no FMU
 * of the project reaches: variables no XML of ours has (a constant, a calculated parameter,
 * a local, the independent variable), a model step that is discarded or fails, and memory
 * allocation failing at every single allocation.
 *
 * Mock model: out = k * in + g. A step with in > 5 is discarded (fmi2Discard); one with
 * in < -5 writes NaN into out and fails (fmi2Error): the layer must put the old values back;
 * one with in > 7.5 "succeeds" with out = inf: the layer must turn that into an error.
 * Its output refresh scribbles on its state (steps += 1000), as a model with a warm-started
 * solve does: the layer must hand it a copy. Its validation refuses k * g > 1000 (a
 * cross-variable rule, checked when the values are used); its state check refuses steps < 0.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_model.h"

enum { V_IN, V_OUT, V_K, V_G, V_CONST, V_CALC, V_LOCAL, V_TIME, V_MODE, V_FLAG, V_N, NV };

static const FmuVarInfo VARS[NV] = {
    { "in", V_IN, FMU_REAL, FMU_INPUT, FMU_CONTINUOUS, 1.0, -10.0, 10.0, "" },
    { "out", V_OUT, FMU_REAL, FMU_OUTPUT, FMU_CONTINUOUS, 0.0, -HUGE_VAL, HUGE_VAL, "" },
    { "k", V_K, FMU_REAL, FMU_PARAMETER, FMU_FIXED, 2.0, 0.0, 100.0, "" },
    { "g", V_G, FMU_REAL, FMU_PARAMETER, FMU_TUNABLE, 1.0, -HUGE_VAL, HUGE_VAL, "" },
    { "c", V_CONST, FMU_REAL, FMU_OUTPUT, FMU_CONSTANT, 3.0, -HUGE_VAL, HUGE_VAL, "" },
    { "calc", V_CALC, FMU_REAL, FMU_CALCULATED_PARAMETER, FMU_FIXED, 0.0, -HUGE_VAL, HUGE_VAL, "" },
    { "loc", V_LOCAL, FMU_REAL, FMU_LOCAL, FMU_CONTINUOUS, 0.0, -HUGE_VAL, HUGE_VAL, "" },
    { "time", V_TIME, FMU_REAL, FMU_INDEPENDENT, FMU_CONTINUOUS, 0.0, -HUGE_VAL, HUGE_VAL, "" },
    { "mode", V_MODE, FMU_ENUMERATION, FMU_PARAMETER, FMU_FIXED, 1.0, 1.0, 3.0, "" },
    { "flag", V_FLAG, FMU_BOOLEAN, FMU_INPUT, FMU_DISCRETE, 0.0, 0.0, 1.0, "" },
    { "n", V_N, FMU_INTEGER, FMU_INPUT, FMU_DISCRETE, 0.0, 0.0, 5.0, "" },
};

typedef struct MockState { long steps; } MockState;

static FmuStatus mock_initialize(FmuContext *ctx, double *v, void *state, double t0)
{
    (void)ctx;
    (void)t0;
    ((MockState *)state)->steps = 0;
    v[V_OUT] = v[V_K] * v[V_IN] + v[V_G];
    return FMU_OK;
}

static FmuStatus mock_update(FmuContext *ctx, double *v, void *state)
{
    (void)ctx;
    ((MockState *)state)->steps += 1000;   /* must land in a copy, never in the instance */
    v[V_OUT] = v[V_K] * v[V_IN] + v[V_G];
    return FMU_OK;
}

static FmuStatus mock_validate(FmuContext *ctx, const double *v)
{
    if (v[V_K] * v[V_G] > 1000.0) {
        fmu_log(ctx, FMU_ERROR, "logStatusError", "mock: k = %g and g = %g: k * g > 1000",
                v[V_K], v[V_G]);
        return FMU_ERROR;
    }
    return FMU_OK;
}

static FmuStatus mock_check_state(FmuContext *ctx, const double *v, void *state)
{
    (void)v;
    if (((MockState *)state)->steps < 0) {
        fmu_log(ctx, FMU_ERROR, "logStatusError", "mock: steps = %ld < 0",
                ((MockState *)state)->steps);
        return FMU_ERROR;
    }
    return FMU_OK;
}

static FmuStatus mock_step(FmuContext *ctx, double *v, void *state, double t, double h)
{
    (void)t;
    (void)h;
    if (v[V_IN] > 7.5) {
        v[V_OUT] = INFINITY;   /* a model bug: fmi2OK with a non-finite output */
        return FMU_OK;
    }
    if (v[V_IN] > 5.0) {
        fmu_log(ctx, FMU_WARNING, "logStatusWarning", "mock: in = %g > 5: step discarded",
                v[V_IN]);
        return FMU_DISCARD;
    }
    if (v[V_IN] < -5.0) {
        v[V_OUT] = NAN;   /* half-computed garbage the layer must not let through */
        fmu_log(ctx, FMU_ERROR, "logStatusError", "mock: in = %g < -5: step failed", v[V_IN]);
        return FMU_ERROR;
    }
    ((MockState *)state)->steps++;
    v[V_OUT] = v[V_K] * v[V_IN] + v[V_G];
    return FMU_OK;
}

const FmuModelDef FMU_MODEL = {
    "Mock", "{mock-guid}", VARS, NV, sizeof(MockState), mock_validate, mock_initialize,
    mock_update, mock_step, mock_check_state, NULL
};

/* The layer itself, compiled into this test against the mock model. */
#include "fmu_framework.c"

/* ---- harness -------------------------------------------------------------------------- */

static int failures;
static int errors_logged, bad_format;
static char last_message[1024];

#define CHECK(cond)                                                                     \
    do {                                                                                \
        if (!(cond)) {                                                                  \
            failures++;                                                                 \
            printf("FAIL %s:%d: %s (last message: %s)\n", __FILE__, __LINE__, #cond,   \
                   last_message);                                                       \
        }                                                                               \
    } while (0)

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    va_list ap;
    (void)env;
    (void)name;
    (void)category;
    if (strcmp(message, "%s") != 0) {
        bad_format++;
        return;
    }
    if (status >= fmi2Error) errors_logged++;
    va_start(ap, message);
    vsnprintf(last_message, sizeof last_message, message, ap);
    va_end(ap);
}

/* An allocator that fails at allocation number fail_at (0: never) and counts live blocks. */
static long live_blocks, allocations, fail_at;

static void *test_alloc(size_t n, size_t size)
{
    void *p;
    allocations++;
    if (fail_at && allocations == fail_at) return NULL;
    p = calloc(n, size);
    if (p) live_blocks++;
    return p;
}

static void test_free(void *p)
{
    if (p) live_blocks--;
    free(p);
}

static fmi2CallbackFunctions callbacks = { logger, test_alloc, test_free, NULL, NULL };

static fmi2Component started(void)
{
    fmi2Component c = fmi2Instantiate("mock", fmi2CoSimulation, "{mock-guid}", NULL, &callbacks,
                                      fmi2False, fmi2False);
    CHECK(c != NULL);
    CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
    return c;
}

static fmi2Status set_real(fmi2Component c, unsigned vr, double x)
{
    fmi2ValueReference r = vr;
    return fmi2SetReal(c, &r, 1, &x);
}

static double get_real(fmi2Component c, unsigned vr)
{
    fmi2ValueReference r = vr;
    fmi2Real x = -1.0;
    CHECK(fmi2GetReal(c, &r, 1, &x) <= fmi2Warning);
    return x;
}

/* A set the layer must refuse with a reason, whatever the value. */
static void refused(fmi2Component c, unsigned vr, const char *reason)
{
    int before = errors_logged;
    CHECK(set_real(c, vr, 1.0) == fmi2Error);
    CHECK(errors_logged == before + 1);
    CHECK(strstr(last_message, reason) != NULL);
}

static void test_variables_that_cannot_be_set(void)
{
    fmi2Component c = fmi2Instantiate("mock", fmi2CoSimulation, "{mock-guid}", NULL, &callbacks,
                                      fmi2False, fmi2False);
    refused(c, V_CONST, "it is a constant");
    refused(c, V_CALC, "it is a calculated parameter");
    refused(c, V_LOCAL, "it is a local variable");
    refused(c, V_TIME, "it is the independent variable");
    refused(c, V_OUT, "it is an output");
    CHECK(set_real(c, V_K, 3.0) == fmi2OK);   /* fixed: fine before initialization */
    fmi2FreeInstance(c);
    c = started();
    refused(c, V_CONST, "it is a constant");
    refused(c, V_K, "fixed parameter");
    CHECK(set_real(c, V_G, 2.0) == fmi2OK);   /* tunable */
    CHECK(get_real(c, V_OUT) == 2.0 * 1.0 + 2.0);
    {
        fmi2ValueReference r = V_MODE;
        fmi2Integer four = 4, big = 99;
        fmi2Boolean seven = 7, flag = 0;
        fmi2Integer n = -1;
        CHECK(fmi2SetInteger(c, &r, 1, &four) == fmi2Error);   /* fixed, and not an item */
        r = V_N;
        CHECK(fmi2SetInteger(c, &r, 1, &big) == fmi2Warning);  /* input: clamped to 5 */
        CHECK(fmi2GetInteger(c, &r, 1, &n) == fmi2OK && n == 5);
        r = V_FLAG;
        CHECK(fmi2SetBoolean(c, &r, 1, &seven) == fmi2OK);
        CHECK(fmi2GetBoolean(c, &r, 1, &flag) == fmi2OK && flag == fmi2True);
        CHECK(fmi2SetReal(c, &r, 1, (const fmi2Real *)&(double){ 1.0 }) == fmi2Error);
    }
    fmi2FreeInstance(c);
}

static void test_discarded_step(void)
{
    fmi2Component c = started();
    fmi2FMUstate before = NULL;
    fmi2Real t = -1.0;
    fmi2Status st;
    CHECK(fmi2DoStep(c, 0.0, 0.1, fmi2False) == fmi2OK);
    CHECK(fmi2GetFMUstate(c, &before) == fmi2OK);
    CHECK(set_real(c, V_IN, 6.0) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.1, 0.1, fmi2False) == fmi2Discard);
    CHECK(fmi2DoStep(c, 0.1, 0.1, fmi2False) == fmi2Error);   /* stepFailed: no more steps */
    CHECK(strstr(last_message, "not allowed in state stepFailed") != NULL);
    CHECK(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t) == fmi2OK && fabs(t - 0.1) < 1e-15);
    CHECK(fmi2GetStatus(c, fmi2DoStepStatus, &st) == fmi2Discard);
    CHECK(fmi2SetFMUstate(c, before) == fmi2OK);              /* retry from the saved state */
    CHECK(set_real(c, V_IN, 0.5) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.1, 0.05, fmi2False) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.15, 0.05, fmi2False) == fmi2OK);
    CHECK(fmi2FreeFMUstate(c, &before) == fmi2OK && before == NULL);
    CHECK(set_real(c, V_IN, 6.0) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.2, 0.1, fmi2False) == fmi2Discard);
    CHECK(fmi2Terminate(c) == fmi2OK);                        /* legal from stepFailed */
    fmi2FreeInstance(c);
}

static void test_failed_step_leaves_the_old_values(void)
{
    fmi2Component c = started();
    fmi2FMUstate s = NULL;
    double out;
    CHECK(fmi2DoStep(c, 0.0, 0.1, fmi2False) == fmi2OK);
    out = get_real(c, V_OUT);
    CHECK(set_real(c, V_IN, -6.0) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.1, 0.1, fmi2False) == fmi2Error);
    CHECK(strstr(last_message, "error state") != NULL);
    CHECK(get_real(c, V_OUT) == out);                         /* not the model's NaN */
    CHECK(get_real(c, V_IN) == -6.0);                         /* the inputs as they were set */
    CHECK(set_real(c, V_IN, 0.0) == fmi2Error);               /* error state */
    CHECK(fmi2GetFMUstate(c, &s) == fmi2OK);                  /* for diagnosis: allowed */
    CHECK(fmi2SetFMUstate(c, s) == fmi2Error);
    CHECK(fmi2Reset(c) == fmi2OK);
    CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.0, 0.1, fmi2False) == fmi2OK);
    CHECK(get_real(c, V_OUT) == out);                         /* a fresh run, the same result */
    fmi2FreeInstance(c);                                      /* s is freed with the instance */
}

static void test_non_finite_result_is_an_error(void)
{
    fmi2Component c = started();
    double out;
    CHECK(fmi2DoStep(c, 0.0, 0.1, fmi2False) == fmi2OK);
    out = get_real(c, V_OUT);
    CHECK(set_real(c, V_IN, 8.0) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.1, 0.1, fmi2False) == fmi2Error);
    CHECK(strstr(last_message, "error state") != NULL);
    CHECK(get_real(c, V_OUT) == out);                         /* not the model's inf */
    CHECK(fmi2DoStep(c, 0.1, 0.1, fmi2False) == fmi2Error);   /* error state */
    fmi2FreeInstance(c);
}

/* A live FMU state written over (the master owns the memory) is checked like a serialized
 * one: type, range, validation, the model's state check; refused, the instance unchanged. */
static void test_a_written_over_state_is_refused(void)
{
    fmi2Component c = started();
    Instance *inst = (Instance *)c;
    fmi2FMUstate s = NULL;
    Snapshot *snap;
    double v_before[NV];
    int k;
    static const struct { unsigned vr; double x; const char *why; } BAD[] = {
        { V_K, 1e10, "outside its declared range" },     /* fixed parameter beyond max 100 */
        { V_MODE, 1e10, "not a value of its type" },     /* an Integer slot holding 1e10 */
        { V_MODE, 2.5, "not a value of its type" },
        { V_FLAG, 0.5, "not a value of its type" },
        { V_IN, NAN, "not a finite number" },
        { V_G, 600.0, "validation" },                    /* k * g > 1000 */
    };
    CHECK(fmi2DoStep(c, 0.0, 0.1, fmi2False) == fmi2OK);
    CHECK(fmi2GetFMUstate(c, &s) == fmi2OK);
    snap = (Snapshot *)s;
    CHECK(set_real(c, V_IN, 0.25) == fmi2OK);
    memcpy(v_before, inst->s.v, sizeof v_before);
    for (k = 0; k < (int)(sizeof BAD / sizeof BAD[0]); k++) {
        double keep = snap->v[BAD[k].vr];
        snap->v[BAD[k].vr] = BAD[k].x;
        CHECK(fmi2SetFMUstate(c, s) == fmi2Error);
        CHECK(strstr(last_message, BAD[k].why) != NULL);
        CHECK(memcmp(v_before, inst->s.v, sizeof v_before) == 0);
        snap->v[BAD[k].vr] = keep;
    }
    ((MockState *)snap->model_state)->steps = -5;
    CHECK(fmi2SetFMUstate(c, s) == fmi2Error);
    CHECK(strstr(last_message, "working data") != NULL);
    ((MockState *)snap->model_state)->steps = 1;
    snap->state = 12345;
    CHECK(fmi2SetFMUstate(c, s) == fmi2Error);
    snap->state = ST_STEP_COMPLETE;
    CHECK(fmi2SetFMUstate(c, s) == fmi2OK);
    CHECK(get_real(c, V_IN) == 1.0);                          /* the saved input is back */
    fmi2FreeInstance(c);
}

/* Reading outputs between steps computes them from a copy of the model state. */
static void test_reading_outputs_leaves_the_model_state_alone(void)
{
    fmi2Component c = started();
    Instance *inst = (Instance *)c;
    CHECK(fmi2DoStep(c, 0.0, 0.1, fmi2False) == fmi2OK);
    CHECK(((MockState *)inst->s.model_state)->steps == 1);
    CHECK(set_real(c, V_IN, 2.0) == fmi2OK);                  /* a provisional input */
    CHECK(get_real(c, V_OUT) == 2.0 * 2.0 + 1.0);             /* computed from it */
    CHECK(set_real(c, V_IN, 3.0) == fmi2OK);
    CHECK(get_real(c, V_OUT) == 2.0 * 3.0 + 1.0);
    CHECK(((MockState *)inst->s.model_state)->steps == 1);    /* never touched */
    CHECK(fmi2DoStep(c, 0.1, 0.1, fmi2False) == fmi2OK);
    CHECK(((MockState *)inst->s.model_state)->steps == 2);
    fmi2FreeInstance(c);
}

/* Cross-variable rules are checked when the values are used, so any set order works. */
static void test_cross_variable_rules_wait_for_their_use(void)
{
    fmi2Component c = fmi2Instantiate("mock", fmi2CoSimulation, "{mock-guid}", NULL, &callbacks,
                                      fmi2False, fmi2False);
    int before;
    CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(set_real(c, V_K, 60.0) == fmi2OK);
    CHECK(set_real(c, V_G, 20.0) == fmi2OK);                  /* k g = 1200: not yet used */
    CHECK(set_real(c, V_K, 40.0) == fmi2OK);                  /* k g = 800: consistent again */
    CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.0, 0.1, fmi2False) == fmi2OK);
    CHECK(set_real(c, V_G, 30.0) == fmi2OK);                  /* tunable: k g = 1200 */
    before = errors_logged;
    CHECK(fmi2DoStep(c, 0.1, 0.1, fmi2False) == fmi2Error);   /* refused, instance usable */
    CHECK(errors_logged > before && strstr(last_message, "inconsistent") != NULL);
    CHECK(set_real(c, V_G, 20.0) == fmi2OK);
    CHECK(fmi2DoStep(c, 0.1, 0.1, fmi2False) == fmi2OK);
    fmi2FreeInstance(c);
    c = fmi2Instantiate("mock", fmi2CoSimulation, "{mock-guid}", NULL, &callbacks, fmi2False,
                        fmi2False);
    CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
    CHECK(set_real(c, V_K, 60.0) == fmi2OK && set_real(c, V_G, 20.0) == fmi2OK);
    CHECK(fmi2ExitInitializationMode(c) == fmi2Error);
    fmi2FreeInstance(c);
}

/* Every allocation of a whole session fails once in turn: never a crash, never a leak. */
static void test_out_of_memory_everywhere(void)
{
    long n, total;
    fail_at = 0;
    allocations = 0;
    {
        fmi2Component c = started();
        fmi2FMUstate s = NULL;
        size_t size = 0;
        unsigned char buf[4096];
        CHECK(fmi2GetFMUstate(c, &s) == fmi2OK);
        CHECK(fmi2SerializedFMUstateSize(c, s, &size) == fmi2OK && size <= sizeof buf);
        CHECK(fmi2SerializeFMUstate(c, s, (fmi2Byte *)buf, size) == fmi2OK);
        CHECK(fmi2DeSerializeFMUstate(c, (fmi2Byte *)buf, size, &s) == fmi2OK);
        fmi2FreeInstance(c);
    }
    total = allocations;
    CHECK(live_blocks == 0);
    for (n = 1; n <= total; n++) {
        fmi2Component c;
        fmi2FMUstate s = NULL, t = NULL;
        size_t size = 0;
        unsigned char buf[4096];
        fail_at = n;
        allocations = 0;
        c = fmi2Instantiate("mock", fmi2CoSimulation, "{mock-guid}", NULL, &callbacks,
                            fmi2False, fmi2False);
        if (c) {
            CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK);
            CHECK(fmi2EnterInitializationMode(c) == fmi2OK);
            CHECK(fmi2ExitInitializationMode(c) == fmi2OK);
            if (fmi2GetFMUstate(c, &s) == fmi2OK) {
                CHECK(fmi2SerializedFMUstateSize(c, s, &size) == fmi2OK);
                CHECK(fmi2SerializeFMUstate(c, s, (fmi2Byte *)buf, size) == fmi2OK);
                if (fmi2DeSerializeFMUstate(c, (fmi2Byte *)buf, size, &t) == fmi2OK)
                    CHECK(fmi2SetFMUstate(c, t) == fmi2OK);
            }
            CHECK(fmi2DoStep(c, 0.0, 0.1, fmi2False) == fmi2OK);
            fmi2FreeInstance(c);
        }
        CHECK(live_blocks == 0);
    }
    fail_at = 0;
    printf("out of memory at each of the %ld allocations of a session: no crash, no leak\n",
           total);
}

int main(void)
{
    test_variables_that_cannot_be_set();
    test_discarded_step();
    test_failed_step_leaves_the_old_values();
    test_non_finite_result_is_an_error();
    test_a_written_over_state_is_refused();
    test_reading_outputs_leaves_the_model_state_alone();
    test_cross_variable_rules_wait_for_their_use();
    test_out_of_memory_everywhere();
    CHECK(live_blocks == 0);
    CHECK(bad_format == 0);
    if (failures) {
        printf("%d failures\n", failures);
        return 1;
    }
    printf("test_fmi_framework: all passed\n");
    return 0;
}
