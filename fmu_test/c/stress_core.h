/* The robustness driver's core, shared by the FMI 2.0 driver (fmu_stress.c, built as
 * fmu_stress_<Model>) and the FMI 3.0 one (fmu3_stress.c, fmu3_stress_<Model>): what a fuzz
 * case is and how it is checked, the random values, the call orders that do not depend on the
 * FMI version (FMU states and their serialization, steps, reset, terminate, debug logging),
 * the threads and clock modes and main(). Each driver's file says what these modes do; both
 * take the same command line (fuzz, threads, clock).
 *
 * Included once, by the driver, after it has defined:
 *   FMI(name)           fmi2##name or fmi3##name (the FMI version's status, boolean, byte)
 *   STRESS_TOOL         the driver's name in messages ("fmu_stress")
 *   STRESS_TAG          "" or "3": the FUZZ / THREADS / CLOCK lines are FUZZ<tag> ...
 *   STRESS_STATE        "FMUstate" or "FMUState", as the API spells it (in the replay log)
 *   STRESS_GET_END, STRESS_INQUIRE_END   the version's shares of the free-order operations
 *                       (see run_case: reads up to STRESS_GET_END, then the version's
 *                       inquiries up to 48; the version's inquiries again from 88 up to
 *                       STRESS_INQUIRE_END, then the unsupported functions up to 94)
 *   STRESS_CASE_FIELDS, STRESS_INST_FIELDS   the version's own members of Case and Inst
 *   `api`               the binary's functions, with the members get_state, set_state,
 *                       free_state, serialized_size, serialize, deserialize, reset,
 *                       terminate, exit_init, free_instance, set_debug_logging and lib
 * and it defines the functions declared under "the driver's part" below. The random stream
 * of a case is the same as when each driver had its own copy of this code: the same seed
 * gives the same calls.
 */
#ifndef STRESS_CORE_H
#define STRESS_CORE_H

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- random numbers: splitmix64, one stream per case (replayable) ------------------- */

typedef struct Rng { uint64_t s; } Rng;

static uint64_t next_u64(Rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
static double uniform(Rng *r) { return (double)(next_u64(r) >> 11) * (1.0 / 9007199254740992.0); }
static unsigned below(Rng *r, unsigned n) { return (unsigned)(next_u64(r) % n); }
static int chance(Rng *r, double p) { return uniform(r) < p; }

/* ---- values ------------------------------------------------------------------------- */

/* Anywhere in a finite declared range, else (uniform - 0.5) times 10^-3 to 10^9 (log-uniform). */
static double in_range_or_any_magnitude(Rng *r, const FmuVarInfo *v)
{
    if (isfinite(v->min) && isfinite(v->max)) return v->min + (v->max - v->min) * uniform(r);
    return (uniform(r) - 0.5) * pow(10.0, 12.0 * uniform(r) - 3.0);
}

static double random_real(Rng *r, const FmuVarInfo *v)
{
    static const double special[] = { 0.0, -0.0, 1.0, -1.0, 1e308, -1e308, 1e-308, -1e-308,
                                      DBL_MIN, DBL_MAX, -DBL_MAX, 4.9e-324, 1e30, -1e30, 1e-30 };
    unsigned k = below(r, 100);
    if (k < 25) return v->start;
    if (k < 45) return v->start * (1.0 + 0.2 * (uniform(r) - 0.5)) + 1e-3 * (uniform(r) - 0.5);
    if (k < 60) return in_range_or_any_magnitude(r, v);
    if (k < 64) return NAN;
    if (k < 67) return INFINITY;
    if (k < 70) return -INFINITY;
    if (k < 75 && isfinite(v->min)) return chance(r, 0.5) ? v->min : nextafter(v->min, -INFINITY);
    if (k < 80 && isfinite(v->max)) return chance(r, 0.5) ? v->max : nextafter(v->max, INFINITY);
    if (k < 85) return -fabs(v->start) * (1.0 + uniform(r)) - uniform(r);
    return special[below(r, (unsigned)(sizeof special / sizeof special[0]))];
}

/* A plausible value (the start value moved a little, or anywhere in a finite range) with
 * probability 1 - weird, else anything random_real gives. */
static double random_value(Rng *r, const FmuVarInfo *v, double weird)
{
    if (!chance(r, weird)) {
        if (chance(r, 0.3) && isfinite(v->min) && isfinite(v->max))
            return v->min + (v->max - v->min) * uniform(r);
        return v->start * (1.0 + 0.3 * (uniform(r) - 0.5)) + 0.05 * (uniform(r) - 0.5);
    }
    return random_real(r, v);
}

/* ---- logging: per-instance environment ---------------------------------------------- */

typedef struct Env {
    const char *name;
    long errors_logged;     /* messages with status >= Error */
    long messages;
    long bad_message;       /* a malformed logger call: see the driver's logger */
    int quiet;
    int error_on, all_on;   /* the FMU's logStatusError and logAll categories, as set */
} Env;

/* Counts one logger call; 1 when it is well formed (well_formed, from the driver's own
 * checks, and a category the XMLs declare) and should be printed. */
static int env_message(Env *env, int status, const char *category, int well_formed)
{
    env->messages++;
    if (status >= (int)FMI(Error)) env->errors_logged++;
    if (!well_formed || !category ||
        (strcmp(category, "logEvents") && strcmp(category, "logStatusWarning") &&
         strcmp(category, "logStatusError") && strcmp(category, "logAll"))) {
        env->bad_message++;
        return 0;
    }
    return !env->quiet;
}

/* ---- one fuzz case ------------------------------------------------------------------ */

enum { MAX_STATES = 3 };

typedef struct Case {
    Rng rng;
    long index;
    Env env;
    int with_logger;        /* the instance has a logger (else the FMU must stay quiet) */
    void *c;
    void *peer;             /* sometimes a second instance: FMU states cross between them */
    void *states[MAX_STATES];
    double t;               /* the driver's idea of the FMU's time */
    double weird;           /* share of odd values in the lifecycle part */
    int verbose;            /* a replayed case: print every call and message */
    long calls, error_returns, failures, steps_ok;
    char last_op[160];
    STRESS_CASE_FIELDS
} Case;

static void fail(Case *k, const char *fmt, ...)
{
    va_list ap;
    k->failures++;
    printf("FAIL case %ld after %s: ", k->index, k->last_op);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
}

/* Every status must be one of the five; Fatal never; Error always with a reason. */
static FMI(Status) checked(Case *k, FMI(Status) st, long errors_before)
{
    k->calls++;
    if ((int)st < (int)FMI(OK) || (int)st > (int)FMI(Fatal))
        fail(k, "status %d is not an " STRESS_FMI "Status", (int)st);
    else if (st == FMI(Fatal))
        fail(k, STRESS_FMI "Fatal");
    if (st >= FMI(Error)) {
        k->error_returns++;
        if (k->with_logger && (k->env.error_on || k->env.all_on) &&
            k->env.errors_logged == errors_before)
            fail(k, STRESS_FMI "Error without a logged reason");
    }
    return st;
}
#define CALL(k, expr) (checked((k), (expr), (k)->env.errors_logged))

static void op(Case *k, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(k->last_op, sizeof k->last_op, fmt, ap);
    va_end(ap);
    if (k->verbose) printf("  > %s\n", k->last_op);
}

/* ---- the driver's part -------------------------------------------------------------- */

static void load_api(const char *so);
static void *instantiate(Case *k);          /* the case's instance (its callbacks in k) */
static void *instantiate_peer(Case *k);     /* a second, plain one */
static void bad_instantiate(Case *k);       /* invalid arguments: NULL and a reason */
static long blocks_alive(void);             /* the FMU's memory in use (0: not counted) */
static void check_reals_finite(Case *k);    /* read every real: finite when OK/Warning */
static void op_set(Case *k, int settable_only);
static void op_start(Case *k, unsigned w);  /* w < 12 of run_case: setup, initialization */
static void enter_initialization(Case *k);  /* the lifecycle's way into initialization */
static void op_inquire(Case *k);            /* the version's other getters / status */
static void op_unsupported(Case *k);        /* what the FMU does not provide: Error */
static FMI(Status) get_real_value(void *c, unsigned vr, double *x);
static void step_call(Case *k, double t, double h);   /* one doStep, checked */
static void sync_time(Case *k);             /* k->t from the FMU (after a set state) */

/* ---- operations of every FMI version ------------------------------------------------ */

/* The instance's whole mutable data as bytes (its serialized FMU state); 0 if unavailable. */
static size_t snapshot_bytes(Case *k, unsigned char **out)
{
    void *s = NULL;
    size_t n = 0;
    long before = k->env.errors_logged;
    *out = NULL;
    if (api.get_state(k->c, &s) != FMI(OK)) return 0;
    if (api.serialized_size(k->c, s, &n) == FMI(OK) && n > 0) {
        *out = (unsigned char *)malloc(n);
        if (*out && api.serialize(k->c, s, (FMI(Byte) *)*out, n) != FMI(OK)) {
            free(*out);
            *out = NULL;
            n = 0;
        }
    }
    api.free_state(k->c, &s);
    k->env.errors_logged = before;
    return *out ? n : 0;
}

/* Calls set (a set of 1..4 values the driver made), checking that a rejected one left the
 * instance as it was (its serialized state). */
#define SET_CHECKED(k, set_call)                                                          \
    do {                                                                                  \
        unsigned char *before_ = NULL, *after_ = NULL;                                    \
        size_t nb_ = snapshot_bytes((k), &before_), na_;                                  \
        if (CALL((k), (set_call)) >= FMI(Error) && nb_ > 0) {                             \
            na_ = snapshot_bytes((k), &after_);                                           \
            if (na_ != nb_ || memcmp(before_, after_, nb_) != 0)                          \
                fail((k), "a rejected set changed the instance");                         \
        }                                                                                 \
        free(before_);                                                                    \
        free(after_);                                                                     \
    } while (0)

static double random_step(Case *k)
{
    if (!chance(&k->rng, k->weird)) return 0.001 + 0.1 * uniform(&k->rng);
    switch (below(&k->rng, 20)) {
    case 0: return 0.0;
    case 1: return -0.01;
    case 2: return NAN;
    case 3: return INFINITY;
    case 4: return 1e-12;
    case 5: return 1.0 + uniform(&k->rng);
    case 6: return chance(&k->rng, 0.5) ? 1e300 : 1e12;   /* must be refused, not hang */
    case 7: return chance(&k->rng, 0.5) ? 1e-300 : 4.9e-324;
    default: return 0.001 + 0.1 * uniform(&k->rng);
    }
}

static void op_do_step(Case *k)
{
    double t = k->t, h = random_step(k);
    unsigned pick = chance(&k->rng, k->weird) ? below(&k->rng, 20) : 99;
    unsigned vr;
    if (pick == 0) t = k->t + 0.5;
    else if (pick == 1) t = NAN;
    else if (pick == 2) t = k->t + 1e-13;   /* within the FMU's tolerance */
    /* keep a case cheap: at most ~400 internal steps (solver.stepSize) per doStep, but for
     * the absurd ones (>= 1e12 s), which the FMU must refuse at once */
    for (vr = 0; vr < FMU_NVARS; vr++)
        if (strcmp(FMU_VARS[vr].name, "solver.stepSize") == 0) break;
    if (vr < FMU_NVARS) {
        double dt = 0.0;
        long before = k->env.errors_logged;
        if (get_real_value(k->c, vr, &dt) <= FMI(Warning) && dt > 0.0 && h > 400.0 * dt &&
            h < 1e12)
            h = 400.0 * dt;
        k->env.errors_logged = before;
    }
    if (pick == 3 && isfinite(t) && chance(&k->rng, 0.25)) {
        /* now and then a large step, up to the work bound or beyond it (1e2 .. 1e6 s): timed
         * in CPU seconds; with T4WS_STRESS_STEP_CPU_MAX set (seconds), a longer one fails */
        const char *limit = getenv("T4WS_STRESS_STEP_CPU_MAX");
        double c0, cpu;
        h = pow(10.0, 2.0 + 4.0 * uniform(&k->rng));
        c0 = (double)clock() / CLOCKS_PER_SEC;
        step_call(k, t, h);
        cpu = (double)clock() / CLOCKS_PER_SEC - c0;
        op(k, "  the large step of %g s took %.3f s of CPU", h, cpu);
        if (limit && cpu > atof(limit)) fail(k, "one doStep took longer than the work bound");
        return;
    }
    step_call(k, t, h);
}

/* What anyone can do to a serialized state (layout in sources/fmu/fmu_core.c): replace one
 * value v[vr] with a random (often weird) one and recompute the FNV-1a checksum. The FMU must
 * check the values themselves (type, range, its validation), not trust the intact checksum. */
static int forge_state(Case *k, unsigned char *buf, size_t n)
{
    /* the model's working data too: any 8-byte slot of it (the step-stability rate, its
     * point, the warm starts, the counters), written with a value the physics never writes */
    static const double WEIRD[] = { NAN, -INFINITY, INFINITY, -1.0, 1e300, -1e300, 2e7,
                                    9.2233720368547758e18 };
    size_t off = 8 + 4 + 8 + 4 + strlen(FMU_MODEL_IDENTIFIER) + 4 + strlen(FMU_GUID) + 4 + 8 +
                 3 * 4 + 4 * 8;
    size_t model = off + 8 * (size_t)FMU_NVARS, model_size = n > model + 4 ? n - 4 - model : 0;
    unsigned vr = below(&k->rng, FMU_NVARS);
    double x = random_value(&k->rng, &FMU_VARS[vr], 0.5);
    uint32_t h = 2166136261u;
    size_t j;
    if (off + 8 * (size_t)FMU_NVARS + 4 > n) return 0;
    if (model_size >= 8 && chance(&k->rng, 0.5)) {
        size_t slot = 8 * (size_t)below(&k->rng, (unsigned)(model_size / 8));
        x = WEIRD[below(&k->rng, (unsigned)(sizeof WEIRD / sizeof WEIRD[0]))];
        memcpy(buf + model + slot, &x, sizeof x);
        op(k, "forged model state bytes %lu..%lu = %g (checksum recomputed)",
           (unsigned long)slot, (unsigned long)(slot + 7), x);
    } else {
        memcpy(buf + off + 8 * (size_t)vr, &x, sizeof x);   /* little-endian hosts only */
        op(k, "forged %s = %g (checksum recomputed)", FMU_VARS[vr].name, x);
    }
    for (j = 0; j + 4 < n; j++) { h ^= buf[j]; h *= 16777619u; }
    for (j = 0; j < 4; j++) buf[n - 4 + j] = (unsigned char)((h >> (8 * j)) & 0xffu);
    return 1;
}

/* A state serialized, perhaps corrupted (a flipped byte, truncated, forged), deserialized. */
static void op_serialize(Case *k, void *via, unsigned slot, unsigned what)
{
    size_t n = 0;
    unsigned char *buf;
    void *copy = NULL;
    FMI(Status) st;
    op(k, "serialize slot %u%s", slot, what == 4 ? " (corrupted)" : "");
    if (CALL(k, api.serialized_size(via, k->states[slot], &n)) != FMI(OK)) return;
    buf = (unsigned char *)malloc(n);
    if (!buf) return;
    st = CALL(k, api.serialize(k->c, k->states[slot], (FMI(Byte) *)buf, n));
    if (st == FMI(OK)) {
        size_t len = n;
        int forged = 0;
        if (what == 4) {
            unsigned how = below(&k->rng, 3);
            if (how == 0) buf[below(&k->rng, (unsigned)n)] ^=
                (unsigned char)(1u + below(&k->rng, 255));
            else if (how == 1) len = below(&k->rng, (unsigned)n);
            else forged = forge_state(k, buf, n);
        }
        st = CALL(k, api.deserialize(k->c, (const FMI(Byte) *)buf, len, &copy));
        if (what == 4 && st == FMI(OK) && len != n)
            fail(k, "a truncated serialized state was accepted");
        if (st == FMI(OK) && forged && chance(&k->rng, 0.5)) {
            /* an accepted forged state must be one the FMU can go on from */
            op(k, "set" STRESS_STATE " (the accepted forged state)");
            if (CALL(k, api.set_state(k->c, copy)) == FMI(OK)) sync_time(k);
        }
        if (st == FMI(OK)) CALL(k, api.free_state(k->c, &copy));
    }
    free(buf);
}

static void op_states(Case *k)
{
    unsigned slot = below(&k->rng, MAX_STATES), what = below(&k->rng, 5);
    /* a state made by one instance may be set into, serialized by or freed through another */
    void *via = k->peer && chance(&k->rng, 0.25) ? k->peer : k->c;
    if (what == 0 || !k->states[slot]) {
        op(k, "get" STRESS_STATE " slot %u%s", slot, via == k->c ? "" : " (peer)");
        CALL(k, api.get_state(via, &k->states[slot]));
    } else if (what == 1) {
        op(k, "set" STRESS_STATE " slot %u%s", slot, via == k->c ? "" : " into the peer");
        CALL(k, api.set_state(via, k->states[slot]));
        sync_time(k);   /* the time moved with the state: ask the FMU */
    } else if (what == 2) {
        op(k, "free" STRESS_STATE " slot %u%s", slot, via == k->c ? "" : " (peer)");
        CALL(k, api.free_state(via, &k->states[slot]));
    } else {
        op_serialize(k, via, slot, what);
    }
}

/* Half the time the master frees its FMU states; else freeInstance must free them. */
static void free_held_states(Case *k)
{
    int s, free_them = chance(&k->rng, 0.5);
    for (s = 0; s < MAX_STATES; s++) {
        if (k->states[s] && free_them) CALL(k, api.free_state(k->c, &k->states[s]));
        k->states[s] = NULL;
    }
}

static void op_debug_logging(Case *k)
{
    static const char *names[] = { "logEvents", "logStatusWarning", "logStatusError", "logAll",
                                   "noSuchCategory" };
    FMI(String) cats[2];
    int on = (int)below(&k->rng, 2);
    size_t n = below(&k->rng, 3), m;
    cats[0] = names[below(&k->rng, 5)];
    cats[1] = names[below(&k->rng, 5)];
    op(k, "setDebugLogging(%d, %lu)", on, (unsigned long)n);
    if (CALL(k, api.set_debug_logging(k->c, (FMI(Boolean))on, n, cats)) == FMI(OK)) {
        if (n == 0) k->env.error_on = k->env.all_on = on;
        for (m = 0; m < n; m++) {
            if (strcmp(cats[m], "logStatusError") == 0) k->env.error_on = on;
            if (strcmp(cats[m], "logAll") == 0) k->env.all_on = on;
        }
    }
}

/* A master that mostly follows the rules: initialization with some values set, then steps
 * with inputs and tunable parameters changed between them, FMU states, a reset now and then;
 * odd values and odd calls with probability k->weird. */
static void lifecycle(Case *k, unsigned n_ops)
{
    unsigned j, n;
    for (j = 0; j < n_ops; j++) {
        unsigned w = below(&k->rng, 100);
        if (j == 0 || w < 3) {   /* (re)start */
            if (j > 0) {
                op(k, "reset");
                CALL(k, api.reset(k->c));
            }
            k->t = 0.0;
            enter_initialization(k);
            for (n = below(&k->rng, 6); n > 0; n--) op_set(k, 1);
            if (chance(&k->rng, 0.3)) { op(k, "get in init"); check_reals_finite(k); }
            op(k, "exitInit");
            CALL(k, api.exit_init(k->c));
        } else if (w < 45) op_set(k, 1);
        else if (w < 80) op_do_step(k);
        else if (w < 88) op_states(k);
        else if (w < 92) { op(k, "get"); check_reals_finite(k); }
        else if (w < 94) op_inquire(k);
        else if (w < 95) op_unsupported(k);
        else if (w < 96) { op(k, "terminate"); CALL(k, api.terminate(k->c)); }
        else op_set(k, 0);
    }
}

/* Any order: mostly a sensible one, so that deep states are reached. */
static void free_order(Case *k, unsigned n_ops)
{
    unsigned j;
    for (j = 0; j < n_ops; j++) {
        unsigned w = below(&k->rng, 100);
        if (w < 12) op_start(k, w);
        else if (w < 18) { op(k, "exitInit"); CALL(k, api.exit_init(k->c)); }
        else if (w < 40) op_set(k, (int)below(&k->rng, 2));
        else if (w < STRESS_GET_END) { op(k, "get"); check_reals_finite(k); }
        else if (w < 48) op_inquire(k);
        else if (w < 72) op_do_step(k);
        else if (w < 82) op_states(k);
        else if (w < 85) { op(k, "reset"); if (CALL(k, api.reset(k->c)) == FMI(OK)) k->t = 0.0; }
        else if (w < 88) { op(k, "terminate"); CALL(k, api.terminate(k->c)); }
        else if (w < STRESS_INQUIRE_END) op_inquire(k);
        else if (w < 94) op_unsupported(k);
        else if (w < 96) op_debug_logging(k);
        else {   /* start over on a fresh instance */
            free_held_states(k);
            op(k, "freeInstance");
            api.free_instance(k->c);
            k->c = instantiate(k);
            if (!k->c) {
                fail(k, "valid instantiation returned NULL");
                return;
            }
        }
        if (k->env.bad_message) {
            fail(k, "%ld logger calls with " STRESS_BAD_MESSAGE, k->env.bad_message);
            k->env.bad_message = 0;
        }
    }
}

static void run_case(Case *k, int verbose)
{
    unsigned n_ops = 10 + below(&k->rng, 40);
    long blocks_before = blocks_alive();
    k->env.quiet = !verbose;
    k->verbose = verbose;
    /* an invalid instantiation first, sometimes: it must give NULL (and log why), not crash */
    if (chance(&k->rng, 0.1)) bad_instantiate(k);
    k->c = instantiate(k);
    if (!k->c) {
        fail(k, "valid instantiation returned NULL");
        return;
    }
    if (chance(&k->rng, 0.3)) {
        k->peer = instantiate_peer(k);
        if (!k->peer) fail(k, "valid instantiation of a peer returned NULL");
    }
    if (chance(&k->rng, 0.7)) {
        static const double weirdness[] = { 0.0, 0.02, 0.1, 0.3 };
        k->weird = weirdness[below(&k->rng, 4)];
        lifecycle(k, 4 * n_ops);
        n_ops = 0;
    } else {
        k->weird = 1.0;
    }
    free_order(k, n_ops);
    if (!k->c) return;
    free_held_states(k);
    op(k, "final freeInstance");
    if (k->peer && chance(&k->rng, 0.5)) {   /* either order */
        api.free_instance(k->peer);
        k->peer = NULL;
    }
    api.free_instance(k->c);
    k->c = NULL;
    if (k->peer) api.free_instance(k->peer);
    k->peer = NULL;
    if (blocks_alive() != blocks_before)
        fail(k, "%ld blocks still allocated after " STRESS_FMI "FreeInstance",
             blocks_alive() - blocks_before);
}

static double now_s(clockid_t clock)
{
    struct timespec ts;
    clock_gettime(clock, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int fuzz(long cases, uint64_t seed, long first, int verbose)
{
    long i, failures = 0, calls = 0, errors = 0, steps = 0;
    double t0 = now_s(CLOCK_MONOTONIC);
    for (i = first; i < first + cases; i++) {
        Case k;
        memset(&k, 0, sizeof k);
        k.index = i;
        k.rng.s = seed ^ (0x9e3779b97f4a7c15ull * (uint64_t)(i + 1));
        next_u64(&k.rng);
        run_case(&k, verbose);
        failures += k.failures;
        calls += k.calls;
        errors += k.error_returns;
        steps += k.steps_ok;
    }
    printf("FUZZ" STRESS_TAG " %s: %ld cases, %ld checked calls (%ld returned " STRESS_FMI
           "Error with a reason, %ld successful doSteps), %ld failures, %.2f s\n",
           FMU_MODEL_IDENTIFIER, cases, calls, errors, steps, failures,
           now_s(CLOCK_MONOTONIC) - t0);
    return failures ? 1 : 0;
}

/* ---- threads: parallel runs must be bitwise the sequential ones --------------------- */

typedef struct Run {
    unsigned seed;
    long steps;
    double h;
    uint64_t hash;
    int ok;
} Run;

static uint64_t fnv64(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t j;
    for (j = 0; j < n; j++) { h ^= b[j]; h *= 1099511628211ull; }
    return h;
}

/* A valid run: start values, inputs that vary with the seed and the time; the hash of all
 * reals after every step. Two runs advance interleaved (a, b) to mix instances in a thread. */
typedef struct Inst {
    void *c;
    Env env;
    Run *run;
    double last_time;   /* the last step's lastSuccessfulTime, where the API gives one */
    STRESS_INST_FIELDS
} Inst;

static int start_run(Inst *in, Run *run);    /* instantiated and initialized */
static int step_run(Inst *in, long step);    /* inputs set, one step, the hash */
static FMI(Status) fixed_step(Inst *in, double t, double h);

static void run_pair(Run *a, Run *b)
{
    Inst ia, ib;
    long s;
    memset(&ia, 0, sizeof ia);
    memset(&ib, 0, sizeof ib);
    a->ok = start_run(&ia, a);
    b->ok = start_run(&ib, b);
    for (s = 0; s < a->steps && a->ok && b->ok; s++) {
        a->ok = step_run(&ia, s);
        b->ok = step_run(&ib, s);
    }
    if (ia.c) api.free_instance(ia.c);
    if (ib.c) api.free_instance(ib.c);
}

static void run_alone(Run *a)
{
    Inst ia;
    long s;
    memset(&ia, 0, sizeof ia);
    a->ok = start_run(&ia, a);
    for (s = 0; s < a->steps && a->ok; s++) a->ok = step_run(&ia, s);
    if (ia.c) api.free_instance(ia.c);
}

static void *thread_main(void *p)
{
    Run *pair = (Run *)p;
    run_pair(&pair[0], &pair[1]);
    return NULL;
}

static int threads(int nthreads, long steps, double h)
{
    int n = 2 * nthreads, i, bad = 0;
    Run *seq, *par;
    pthread_t *tid;
    double w0, c0, w1, c1, wall_seq;
    if (nthreads < 1) return 2;
    seq = (Run *)calloc((size_t)n, sizeof(Run));
    par = (Run *)calloc((size_t)n, sizeof(Run));
    tid = (pthread_t *)calloc((size_t)nthreads, sizeof(pthread_t));
    if (!seq || !par || !tid) return 2;
    for (i = 0; i < n; i++) {
        seq[i].seed = par[i].seed = (unsigned)(i + 1);
        seq[i].steps = par[i].steps = steps;
        seq[i].h = par[i].h = h;
    }
    w0 = now_s(CLOCK_MONOTONIC);
    for (i = 0; i < n; i++) run_alone(&seq[i]);
    wall_seq = now_s(CLOCK_MONOTONIC) - w0;
    w0 = now_s(CLOCK_MONOTONIC);
    c0 = now_s(CLOCK_PROCESS_CPUTIME_ID);
    for (i = 0; i < nthreads; i++)
        if (pthread_create(&tid[i], NULL, thread_main, &par[2 * i]) != 0) return 2;
    for (i = 0; i < nthreads; i++) pthread_join(tid[i], NULL);
    w1 = now_s(CLOCK_MONOTONIC) - w0;
    c1 = now_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    for (i = 0; i < n; i++) {
        if (!seq[i].ok || !par[i].ok) {
            printf("FAIL run %d could not be completed (sequential ok %d, parallel ok %d)\n", i,
                   seq[i].ok, par[i].ok);
            bad++;
        } else if (seq[i].hash != par[i].hash) {
            printf("FAIL run %d: parallel outputs differ from the sequential ones\n", i);
            bad++;
        }
    }
    printf("THREADS" STRESS_TAG " %s: %d runs of %ld steps of %g s on %d threads (2 instances "
           "interleaved each), %d differ; sequential %.3f s, parallel %.3f s wall, %.3f s CPU "
           "(CPU/wall %.2f)\n", FMU_MODEL_IDENTIFIER, n, steps, h, nthreads, bad, wall_seq, w1,
           c1, w1 > 0 ? c1 / w1 : 0.0);
    if (blocks_alive() != 0) {
        printf("FAIL %ld blocks still allocated\n", blocks_alive());
        bad++;
    }
    free(seq);
    free(par);
    free(tid);
    return bad ? 1 : 0;
}

/* A fixed-step master: t_k = k h (or, like libcosim, integer nanoseconds), never a sum. */
static int clock_run(long steps, double h, int nanoseconds)
{
    Inst in;
    Run run;
    long k;
    long long h_ns = (long long)llround(h * 1e9);
    double w0 = now_s(CLOCK_MONOTONIC);
    FMI(Status) st = FMI(OK);
    memset(&in, 0, sizeof in);
    memset(&run, 0, sizeof run);
    if (!start_run(&in, &run)) {
        printf("FAIL could not start %s\n", FMU_MODEL_IDENTIFIER);
        return 1;
    }
    in.env.quiet = 0;   /* the FMU's reason, should a step be refused */
    for (k = 0; k < steps; k++) {
        double t = nanoseconds ? (double)((long long)k * h_ns) * 1e-9 : (double)k * h;
        st = fixed_step(&in, t, h);
        if (st > FMI(Warning)) break;
    }
    printf("CLOCK" STRESS_TAG " %s: %ld of %ld fixed steps of %g s accepted (communication "
           "points %s), last status %d", FMU_MODEL_IDENTIFIER, k, steps, h,
           nanoseconds ? "integer nanoseconds" : "k * h", (int)st);
#ifdef STRESS_LAST_TIME
    printf(", lastSuccessfulTime %.17g", in.last_time);
#endif
    printf(", %.2f s wall\n", now_s(CLOCK_MONOTONIC) - w0);
    api.free_instance(in.c);
    return k == steps ? 0 : 1;
}

int main(int argc, char **argv)
{
    int rc;
    if (argc < 4 || (strcmp(argv[1], "fuzz") && strcmp(argv[1], "threads") &&
                     strcmp(argv[1], "clock"))) {
        fprintf(stderr, "usage: %s fuzz <FMU.so> <cases> [seed] [first_case]\n"
                        "       %s threads <FMU.so> <threads> [steps] [step size]\n"
                        "       %s clock <FMU.so> <steps> <step size> [ns]\n", argv[0],
                argv[0], argv[0]);
        return 2;
    }
    load_api(argv[2]);
    if (strcmp(argv[1], "clock") == 0) {
        rc = clock_run(strtol(argv[3], NULL, 10), argc > 4 ? strtod(argv[4], NULL) : 1e-3,
                       argc > 5 && strcmp(argv[5], "ns") == 0);
    } else if (strcmp(argv[1], "fuzz") == 0) {
        long first = argc > 5 ? strtol(argv[5], NULL, 10) : 0;
        long cases = strtol(argv[3], NULL, 10);
        rc = fuzz(cases, argc > 4 ? strtoull(argv[4], NULL, 10) : 1u, first,
                  cases == 1 && argc > 5);
    } else {
        rc = threads((int)strtol(argv[3], NULL, 10), argc > 4 ? strtol(argv[4], NULL, 10) : 200,
                     argc > 5 ? strtod(argv[5], NULL) : 0.01);
    }
    fmu_lib_close(api.lib);
    return rc;
}

#endif
