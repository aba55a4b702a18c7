/* The FMI 3 layer (sources/fmi3/fmi3_framework.c) on a mock model, for the paths no FMU of
 * the project reaches from outside: a model step that is discarded, fails, or "succeeds" with
 * a non-finite output, and variables no XML of ours has (a constant, a calculated parameter,
 * a local), so fmi3DoStep's terminateSimulation / lastSuccessfulTime and the error state are
 * checked on every branch. The same mock as test_fmi_framework.c (FMI 2 layer):
 * out = k * in + g; a step with in > 7.5 gives out = inf with "OK"; in > 5 is discarded;
 * in < -5 writes NaN and fails.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_model.h"
#include "fmi3_var_types.h"

enum { V_IN, V_OUT, V_K, V_G, V_CONST, V_CALC, V_LOCAL, V_MODE, V_FLAG, V_N, NV };

static const FmuVarInfo VARS[NV] = {
    { "in", V_IN, FMU_REAL, FMU_INPUT, FMU_CONTINUOUS, 1.0, -10.0, 10.0, "" },
    { "out", V_OUT, FMU_REAL, FMU_OUTPUT, FMU_CONTINUOUS, 0.0, -HUGE_VAL, HUGE_VAL, "" },
    { "k", V_K, FMU_REAL, FMU_PARAMETER, FMU_FIXED, 2.0, 0.0, 100.0, "" },
    { "g", V_G, FMU_REAL, FMU_PARAMETER, FMU_TUNABLE, 1.0, -HUGE_VAL, HUGE_VAL, "" },
    { "c", V_CONST, FMU_REAL, FMU_OUTPUT, FMU_CONSTANT, 3.0, -HUGE_VAL, HUGE_VAL, "" },
    { "calc", V_CALC, FMU_REAL, FMU_CALCULATED_PARAMETER, FMU_FIXED, 0.0, -HUGE_VAL, HUGE_VAL, "" },
    { "loc", V_LOCAL, FMU_REAL, FMU_LOCAL, FMU_CONTINUOUS, 0.0, -HUGE_VAL, HUGE_VAL, "" },
    { "mode", V_MODE, FMU_INTEGER, FMU_PARAMETER, FMU_TUNABLE, 1.0, 1.0, 3.0, "" },
    { "flag", V_FLAG, FMU_BOOLEAN, FMU_INPUT, FMU_DISCRETE, 0.0, 0.0, 1.0, "" },
    { "n", V_N, FMU_INTEGER, FMU_INPUT, FMU_DISCRETE, 0.0, 0.0, 5.0, "" },
};

/* what scripts/gen_fmi3.py would generate: `mode` has named choices, `n` not */
#define FMI3_MODEL_TYPES_H
#define FMI3_TIME_VR 10u
#define FMI3_NVARS 10u
static const unsigned char FMI3_VAR_TYPES[NV] = {
    FMI3_T_FLOAT64, FMI3_T_FLOAT64, FMI3_T_FLOAT64, FMI3_T_FLOAT64, FMI3_T_FLOAT64,
    FMI3_T_FLOAT64, FMI3_T_FLOAT64, FMI3_T_ENUMERATION, FMI3_T_BOOLEAN, FMI3_T_INT32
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
    (void)state;
    v[V_OUT] = v[V_K] * v[V_IN] + v[V_G];
    return FMU_OK;
}

static FmuStatus mock_step(FmuContext *ctx, double *v, void *state, double t, double h)
{
    (void)t;
    (void)h;
    if (v[V_IN] > 7.5) {
        v[V_OUT] = INFINITY;
        return FMU_OK;
    }
    if (v[V_IN] > 5.0) {
        fmu_log(ctx, FMU_WARNING, "logStatusWarning", "mock: in = %g > 5: step discarded",
                v[V_IN]);
        return FMU_DISCARD;
    }
    if (v[V_IN] < -5.0) {
        v[V_OUT] = NAN;
        fmu_log(ctx, FMU_ERROR, "logStatusError", "mock: in = %g < -5: step failed", v[V_IN]);
        return FMU_ERROR;
    }
    ((MockState *)state)->steps++;
    v[V_OUT] = v[V_K] * v[V_IN] + v[V_G];
    return FMU_OK;
}

const FmuModelDef FMU_MODEL = {
    "Mock", "{mock-token}", VARS, NV, sizeof(MockState), NULL, mock_initialize, mock_update,
    mock_step, NULL, NULL
};

#include "fmi3_framework.c"

/* ---- harness -------------------------------------------------------------------------- */

static int failures, errors_logged;
static char last_message[1024];

#define CHECK(cond)                                                                     \
    do {                                                                                \
        if (!(cond)) {                                                                  \
            failures++;                                                                 \
            printf("FAIL %s:%d: %s (last message: %s)\n", __FILE__, __LINE__, #cond,   \
                   last_message);                                                       \
        }                                                                               \
    } while (0)

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                   fmi3String message)
{
    (void)env;
    (void)category;
    if (status >= fmi3Error) errors_logged++;
    snprintf(last_message, sizeof last_message, "%s", message);
}

static fmi3Instance instantiate(void)
{
    fmi3Instance c = fmi3InstantiateCoSimulation("mock", "{mock-token}", NULL, fmi3False,
                                                 fmi3False, fmi3False, fmi3False, NULL, 0,
                                                 NULL, logger, NULL);
    CHECK(c != NULL);
    return c;
}

static fmi3Instance started(double t0)
{
    fmi3Instance c = instantiate();
    CHECK(fmi3EnterInitializationMode(c, fmi3False, 0.0, t0, fmi3False, 0.0) == fmi3OK);
    CHECK(fmi3ExitInitializationMode(c) == fmi3OK);
    return c;
}

static fmi3Status set_real(fmi3Instance c, unsigned vr, double x)
{
    fmi3ValueReference r = vr;
    return fmi3SetFloat64(c, &r, 1, &x, 1);
}

static double get_real(fmi3Instance c, unsigned vr)
{
    fmi3ValueReference r = vr;
    fmi3Float64 x = -1.0;
    CHECK(fmi3GetFloat64(c, &r, 1, &x, 1) <= fmi3Warning);
    return x;
}

typedef struct StepOut { fmi3Status st; fmi3Boolean ev, term, early; fmi3Float64 last; } StepOut;

static StepOut step(fmi3Instance c, double t, double h)
{
    StepOut o;
    o.ev = o.term = o.early = fmi3True;
    o.last = -1.0;
    o.st = fmi3DoStep(c, t, h, fmi3False, &o.ev, &o.term, &o.early, &o.last);
    return o;
}

static void refused(fmi3Instance c, unsigned vr, const char *reason)
{
    int before = errors_logged;
    CHECK(set_real(c, vr, 1.0) == fmi3Error);
    CHECK(errors_logged == before + 1);
    CHECK(strstr(last_message, reason) != NULL);
}

static void test_steps_ok_discarded_failed_nonfinite(void)
{
    fmi3Instance c = started(2.0);
    StepOut o = step(c, 2.0, 0.5);
    int before;
    CHECK(o.st == fmi3OK && !o.ev && !o.term && !o.early && o.last == 2.5);
    CHECK(get_real(c, V_OUT) == 2.0 * 1.0 + 1.0);

    /* discarded: fmi3Discard, the FMU stays at 2.5, the master may retry or terminate */
    CHECK(set_real(c, V_IN, 6.0) == fmi3OK);
    o = step(c, 2.5, 0.5);
    CHECK(o.st == fmi3Discard && !o.ev && !o.term && !o.early && o.last == 2.5);
    before = errors_logged;
    o = step(c, 2.5, 0.5);   /* no step after a discarded one: set a state or terminate */
    CHECK(o.st == fmi3Error && errors_logged == before + 1 &&
          strstr(last_message, "last step discarded") != NULL);
    CHECK(fmi3Terminate(c) == fmi3OK);
    CHECK(fmi3Reset(c) == fmi3OK);
    CHECK(fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK);
    CHECK(fmi3ExitInitializationMode(c) == fmi3OK);

    /* failed: fmi3Error, terminateSimulation, the values from before the step, error state */
    CHECK(set_real(c, V_IN, -6.0) == fmi3OK);
    CHECK(get_real(c, V_OUT) == 2.0 * -6.0 + 1.0);
    before = errors_logged;
    o = step(c, 0.0, 0.1);
    CHECK(o.st == fmi3Error && o.term && !o.ev && !o.early && o.last == 0.0);
    CHECK(errors_logged >= before + 2);   /* the model's reason and the layer's */
    CHECK(get_real(c, V_OUT) == 2.0 * -6.0 + 1.0);   /* not the NaN */
    before = errors_logged;
    CHECK(set_real(c, V_IN, 1.0) == fmi3Error && errors_logged == before + 1 &&
          strstr(last_message, "state error") != NULL);
    {
        fmi3FMUState s = NULL;
        CHECK(fmi3GetFMUState(c, &s) == fmi3OK);   /* allowed for diagnosis */
        CHECK(fmi3SetFMUState(c, s) == fmi3Error);   /* but not restoring into error */
        CHECK(fmi3FreeFMUState(c, &s) == fmi3OK && s == NULL);
    }
    CHECK(fmi3Terminate(c) == fmi3Error);
    CHECK(fmi3Reset(c) == fmi3OK);

    /* a model that says OK with a non-finite output: an error naming the variable */
    CHECK(fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK);
    CHECK(fmi3ExitInitializationMode(c) == fmi3OK);
    CHECK(set_real(c, V_IN, 8.0) == fmi3OK);
    o = step(c, 0.0, 0.1);
    CHECK(o.st == fmi3Error && o.term && o.last == 0.0);
    CHECK(strstr(last_message, "error state") != NULL);
    CHECK(get_real(c, V_OUT) == 2.0 * 1.0 + 1.0);   /* the last computed value, not inf (the
                                                     * set of in = 8 was never read back) */
    fmi3FreeInstance(c);
}

static void test_variables_and_types(void)
{
    fmi3Instance c = instantiate();
    fmi3ValueReference r;
    refused(c, V_CONST, "it is a constant");
    refused(c, V_CALC, "it is a calculated parameter");
    refused(c, V_LOCAL, "it is a local variable");
    refused(c, V_OUT, "it is an output");
    refused(c, FMI3_TIME_VR, "independent variable");
    CHECK(set_real(c, V_K, 3.0) == fmi3OK);   /* fixed: fine before initialization */
    fmi3FreeInstance(c);
    c = started(0.0);
    refused(c, V_K, "fixed parameter");
    {
        fmi3Int64 mode = 2, bad = 4;
        fmi3Int32 n = 9, got = -1, mode32 = 2;
        fmi3Boolean flag = fmi3True, fget = fmi3False;
        fmi3Float64 t = -1.0;
        r = V_MODE;
        CHECK(fmi3SetInt64(c, &r, 1, &mode, 1) == fmi3OK);   /* tunable enumeration */
        CHECK(fmi3SetInt64(c, &r, 1, &bad, 1) == fmi3Error &&
              strstr(last_message, "not an item") != NULL);
        CHECK(fmi3SetInt32(c, &r, 1, &mode32, 1) == fmi3Error &&
              strstr(last_message, "Enumeration") != NULL);
        CHECK(fmi3GetInt64(c, &r, 1, &mode, 1) == fmi3OK && mode == 2);
        r = V_N;
        CHECK(fmi3SetInt32(c, &r, 1, &n, 1) == fmi3Error);   /* integers are not clamped */
        n = 4;
        CHECK(fmi3SetInt32(c, &r, 1, &n, 1) == fmi3OK);
        CHECK(fmi3GetInt32(c, &r, 1, &got, 1) == fmi3OK && got == 4);
        CHECK(fmi3GetInt32(c, &r, 1, &got, 2) == fmi3Error &&
              strstr(last_message, "nValues = 2") != NULL);
        r = V_FLAG;
        CHECK(fmi3SetBoolean(c, &r, 1, &flag, 1) == fmi3OK);
        CHECK(fmi3GetBoolean(c, &r, 1, &fget, 1) == fmi3OK && fget == fmi3True);
        r = FMI3_TIME_VR;
        CHECK(fmi3GetFloat64(c, &r, 1, &t, 1) == fmi3OK && t == 0.0);
        CHECK(fmi3GetFloat64(c, NULL, 1, &t, 1) == fmi3Error);
        CHECK(fmi3GetFloat64(c, NULL, 0, NULL, 0) == fmi3OK);
    }
    CHECK(set_real(c, V_IN, 50.0) == fmi3Warning);   /* input: clamped */
    CHECK(get_real(c, V_IN) == 10.0);
    fmi3FreeInstance(c);
}

static void test_no_logger_no_crash(void)
{
    fmi3Instance c = fmi3InstantiateCoSimulation("quiet", "{mock-token}", NULL, fmi3False,
                                                 fmi3True, fmi3False, fmi3False, NULL, 0, NULL,
                                                 NULL, NULL);
    StepOut o;
    CHECK(c != NULL);
    CHECK(fmi3InstantiateCoSimulation("x", "{other}", NULL, 0, 0, 0, 0, NULL, 0, NULL, NULL,
                                      NULL) == NULL);
    CHECK(fmi3EnterStepMode(c) == fmi3Error);
    CHECK(fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK);
    CHECK(fmi3ExitInitializationMode(c) == fmi3OK);
    CHECK(fmi3DoStep(c, 0.0, 0.1, fmi3False, NULL, NULL, NULL, NULL) == fmi3Error);
    o = step(c, 0.0, 0.1);
    CHECK(o.st == fmi3OK);
    fmi3FreeInstance(c);
    fmi3FreeInstance(NULL);
    CHECK(fmi3Reset(NULL) == fmi3Error);
}

int main(void)
{
    test_steps_ok_discarded_failed_nonfinite();
    test_variables_and_types();
    test_no_logger_no_crash();
    printf("test_fmi3_framework: %d failures\n", failures);
    return failures ? 1 : 0;
}
