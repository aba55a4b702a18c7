/* fmu_run: run a script of FMI 2.0 co-simulation calls on one FMU binary and print every
 * result bit-exactly, so that two builds of the same FMU (binaries/linux64/<id>.so natively,
 * binaries/win64/<id>.dll under Wine) can be compared line by line.
 *
 *     fmu_run <binary (.so or .dll)> <script>
 *
 * Built natively and, as fmu_run.exe, by the mingw-w64 cross build (cmake/platforms.cmake);
 * driven by fmu_test/test_win64.py, which writes the scripts. One command a line, '#'
 * starts a comment; reals are given as the 16 hex digits of their IEEE-754 bits (0x...), so
 * no decimal conversion of either C library is involved:
 *
 *   guid G | resources URI          for the next `new`
 *   new I NAME                      fmi2Instantiate (co-simulation, logging on) into slot I
 *   use I                           later calls go to instance I
 *   setup T0 | enter | exit         fmi2SetupExperiment(no tolerance, T0, no stop), init mode
 *   r VR BITS | i VR N | b VR 0/1 | s VR TEXT      fmi2Set<Type> of one variable
 *   out VR...                       the real variables recorded
 *   get                             record once
 *   step H N | stepq H N            N fmi2DoStep of H; record after each step (stepq: last only)
 *   getstate K | setstate K | freestate K          fmi2Get/Set/FreeFMUstate, state slot K
 *   serialize K | deserialize K     state K to byte buffer K (printed: size and FNV-1a hash),
 *                                   buffer K back into state K (the old state K freed first)
 *   save K FILE | load K FILE       byte buffer K to / from a file (a state moved between
 *                                   platforms); `time BITS` then sets the driver's clock
 *   reset | terminate | free
 *   mark TEXT                       print "M TEXT" (to find a part of the output)
 *
 * Output lines: "R <inst> <time bits> <value bits>..." for records, "S <line> <status>" for
 * the status of every call (fmi2DoStep: only when not fmi2OK), "Z <K> <size> <hash>" for a
 * serialized state, "L <inst> <status> <category> <message>" for each logged message.
 * Exit code 0 when the script ran to its end (whatever the FMU answered), 2 on a bad
 * script or binary. */
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmu_loader.h"

#define MAX_INST 4
#define MAX_STATES 8
#define MAX_OUT 512
#define MAX_LINE 8192


static Fmi2Api api;
static fmi2Component inst[MAX_INST];
static int inst_id[MAX_INST] = {0, 1, 2, 3};
static double inst_time[MAX_INST];
static fmi2FMUstate states[MAX_STATES];
static int state_owner[MAX_STATES];
static double state_time[MAX_STATES];
static fmi2Byte *buffers[MAX_STATES];
static size_t buffer_size[MAX_STATES];
static double buffer_time[MAX_STATES];
static fmi2ValueReference out_vr[MAX_OUT];
static size_t n_out;

static uint64_t bits_of(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static double double_of(const char *s)
{
    uint64_t u;
    double x;
    if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        u = (uint64_t)strtoull(s + 2, NULL, 16);
        memcpy(&x, &u, sizeof x);
        return x;
    }
    return strtod(s, NULL);
}

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    char text[4096];
    va_list ap;
    char *p;
    (void)name;
    va_start(ap, message);
    vsnprintf(text, sizeof text, message ? message : "", ap);
    va_end(ap);
    for (p = text; *p; p++)
        if (*p == '\n' || *p == '\r') *p = ' ';
    printf("L %d %d %s %s\n", env ? *(const int *)env : -1, (int)status,
           category ? category : "-", text);
}

static fmi2CallbackFunctions callbacks[MAX_INST];

static void record(int k)
{
    static fmi2Real v[MAX_OUT];
    size_t j;
    fmi2Status st = n_out ? api.get_real(inst[k], out_vr, n_out, v) : fmi2OK;
    printf("R %d %016" PRIx64, k, bits_of(inst_time[k]));
    if (st != fmi2OK) {
        printf(" status %d\n", (int)st);
        return;
    }
    for (j = 0; j < n_out; j++) printf(" %016" PRIx64, bits_of(v[j]));
    printf("\n");
}

static uint64_t fnv1a(const fmi2Byte *p, size_t n)
{
    uint64_t h = 14695981039346656037ULL;
    size_t k;
    for (k = 0; k < n; k++) {
        h ^= (unsigned char)p[k];
        h *= 1099511628211ULL;
    }
    return h;
}

static int slot(const char *s, int max, int line)
{
    int k = s ? atoi(s) : -1;
    if (k < 0 || k >= max) {
        fprintf(stderr, "fmu_run: line %d: slot %s not in 0..%d\n", line, s ? s : "?", max - 1);
        exit(2);
    }
    return k;
}

static fmi2Component current(int cur, int line)
{
    if (!inst[cur]) {
        fprintf(stderr, "fmu_run: line %d: instance %d not instantiated\n", line, cur);
        exit(2);
    }
    return inst[cur];
}

/* The script being run: the line (its number, command and arguments: a the first, b the rest
 * of the line) and what the commands before it set. */
typedef struct Script {
    int ln, cur;
    char *cmd, *a, *b;
    char guid[256], resources[2048];
} Script;

/* A command: fills *st with the FMU's answer and returns 1 when that is to be printed (an "S"
 * line), 0 for a command of the driver alone (or one that prints its own). */
typedef int (*CommandFn)(Script *sc, fmi2Status *st);

static int cmd_guid(Script *sc, fmi2Status *st)
{
    (void)st;
    snprintf(sc->guid, sizeof sc->guid, "%s", sc->a);
    return 0;
}

static int cmd_resources(Script *sc, fmi2Status *st)
{
    (void)st;
    snprintf(sc->resources, sizeof sc->resources, "%s", sc->a);
    return 0;
}

static int cmd_new(Script *sc, fmi2Status *st)
{
    int k = slot(sc->a, MAX_INST, sc->ln);
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    cb.componentEnvironment = &inst_id[k];
    callbacks[k] = cb;
    if (inst[k]) api.free_instance(inst[k]);
    inst[k] = api.instantiate(sc->b ? sc->b : "fmu_run", fmi2CoSimulation, sc->guid,
                              sc->resources[0] ? sc->resources : NULL, &callbacks[k],
                              fmi2False, fmi2True);
    inst_time[k] = 0.0;
    *st = inst[k] ? fmi2OK : fmi2Error;
    return 1;
}

static int cmd_use(Script *sc, fmi2Status *st)
{
    (void)st;
    sc->cur = slot(sc->a, MAX_INST, sc->ln);
    return 0;
}

static int cmd_setup(Script *sc, fmi2Status *st)
{
    inst_time[sc->cur] = double_of(sc->a);
    *st = api.setup_experiment(current(sc->cur, sc->ln), fmi2False, 0.0, inst_time[sc->cur],
                               fmi2False, 0.0);
    return 1;
}

/* enter, exit, reset, terminate: the one call of that name on the current instance */
static int cmd_call(Script *sc, fmi2Status *st)
{
    fmi2Component c = current(sc->cur, sc->ln);
    fmi2Status (*call)(fmi2Component) = !strcmp(sc->cmd, "enter") ? api.enter_init
                                        : !strcmp(sc->cmd, "exit") ? api.exit_init
                                        : !strcmp(sc->cmd, "reset") ? api.reset : api.terminate;
    *st = call(c);
    return 1;
}

/* r, i, b, s: fmi2Set<Type> of one variable */
static int cmd_set(Script *sc, fmi2Status *st)
{
    fmi2ValueReference vr = (fmi2ValueReference)strtoul(sc->a, NULL, 10);
    fmi2Component c = current(sc->cur, sc->ln);
    if (sc->cmd[0] == 'r') {
        fmi2Real x = double_of(sc->b);
        *st = api.set_real(c, &vr, 1, &x);
    } else if (sc->cmd[0] == 'i') {
        fmi2Integer x = atoi(sc->b);
        *st = api.set_integer(c, &vr, 1, &x);
    } else if (sc->cmd[0] == 'b') {
        fmi2Boolean x = atoi(sc->b) ? fmi2True : fmi2False;
        *st = api.set_boolean(c, &vr, 1, &x);
    } else {
        fmi2String x = sc->b;
        *st = api.set_string(c, &vr, 1, &x);
    }
    return 1;
}

static int cmd_out(Script *sc, fmi2Status *st)
{
    char *t = sc->a;
    (void)st;
    n_out = 0;
    while (t && n_out < MAX_OUT) {
        out_vr[n_out++] = (fmi2ValueReference)strtoul(t, NULL, 10);
        t = strtok(n_out == 1 ? sc->b : NULL, " ");
    }
    return 0;
}

static int cmd_get(Script *sc, fmi2Status *st)
{
    (void)st;
    record(sc->cur);
    return 0;
}

/* step, stepq: N steps of H, recorded after each (stepq: after the last) */
static int cmd_step(Script *sc, fmi2Status *st)
{
    double h = double_of(sc->a);
    long n = strtol(sc->b, NULL, 10), k;
    fmi2Component c = current(sc->cur, sc->ln);
    for (k = 0; k < n; k++) {
        *st = api.do_step(c, inst_time[sc->cur], h, fmi2True);
        if (*st != fmi2OK) {
            printf("S %d %d step %ld\n", sc->ln, (int)*st, k);
            if (*st > fmi2Warning) break;
        }
        inst_time[sc->cur] += h;
        if (sc->cmd[4] == '\0' || k == n - 1) record(sc->cur);
    }
    return 0;
}

static int cmd_getstate(Script *sc, fmi2Status *st)
{
    int k = slot(sc->a, MAX_STATES, sc->ln);
    if (states[k]) api.free_state(inst[state_owner[k]], &states[k]);
    states[k] = NULL;
    *st = api.get_state(current(sc->cur, sc->ln), &states[k]);
    state_owner[k] = sc->cur;
    state_time[k] = inst_time[sc->cur];
    return 1;
}

static int cmd_setstate(Script *sc, fmi2Status *st)
{
    int k = slot(sc->a, MAX_STATES, sc->ln);
    *st = api.set_state(current(sc->cur, sc->ln), states[k]);
    if (*st <= fmi2Warning) inst_time[sc->cur] = state_time[k];
    return 1;
}

static int cmd_freestate(Script *sc, fmi2Status *st)
{
    int k = slot(sc->a, MAX_STATES, sc->ln);
    *st = api.free_state(inst[state_owner[k]], &states[k]);
    states[k] = NULL;
    return 1;
}

static int cmd_serialize(Script *sc, fmi2Status *st)
{
    int k = slot(sc->a, MAX_STATES, sc->ln);
    size_t n = 0;
    *st = api.serialized_size(current(sc->cur, sc->ln), states[k], &n);
    if (*st <= fmi2Warning) {
        free(buffers[k]);
        buffers[k] = (fmi2Byte *)malloc(n ? n : 1);
        buffer_size[k] = n;
        buffer_time[k] = state_time[k];
        *st = api.serialize(inst[sc->cur], states[k], buffers[k], n);
        printf("Z %d %lu %016" PRIx64 "\n", k, (unsigned long)n, fnv1a(buffers[k], n));
    }
    return 1;
}

static int cmd_deserialize(Script *sc, fmi2Status *st)
{
    int k = slot(sc->a, MAX_STATES, sc->ln);
    fmi2Component c = current(sc->cur, sc->ln);
    if (states[k]) api.free_state(inst[state_owner[k]], &states[k]);
    states[k] = NULL;
    *st = api.deserialize(c, buffers[k], buffer_size[k], &states[k]);
    state_owner[k] = sc->cur;
    state_time[k] = buffer_time[k];
    return 1;
}

/* buffer k from the file f (its whole content) */
static fmi2Status load_buffer(int k, FILE *f)
{
    long n = (fseek(f, 0, SEEK_END) == 0) ? ftell(f) : -1;
    if (!(n > 0 && fseek(f, 0, SEEK_SET) == 0)) return fmi2Error;
    free(buffers[k]);
    buffers[k] = (fmi2Byte *)malloc((size_t)n);
    buffer_size[k] = (size_t)n;
    return buffers[k] && fread(buffers[k], 1, (size_t)n, f) == (size_t)n ? fmi2OK : fmi2Error;
}

/* save, load: byte buffer K to / from a file */
static int cmd_file(Script *sc, fmi2Status *st)
{
    int k = slot(sc->a, MAX_STATES, sc->ln);
    FILE *f = fopen(sc->b, sc->cmd[0] == 's' ? "wb" : "rb");
    *st = fmi2Error;
    if (f && sc->cmd[0] == 's') {
        if (fwrite(buffers[k], 1, buffer_size[k], f) == buffer_size[k]) *st = fmi2OK;
    } else if (f) {
        *st = load_buffer(k, f);
    }
    if (f) fclose(f);
    return 1;
}

static int cmd_time(Script *sc, fmi2Status *st)
{
    (void)st;
    inst_time[sc->cur] = double_of(sc->a);
    return 0;
}

static int cmd_mark(Script *sc, fmi2Status *st)
{
    (void)st;
    printf("M %s%s%s\n", sc->a ? sc->a : "", sc->b ? " " : "", sc->b ? sc->b : "");
    return 0;
}

static int cmd_free(Script *sc, fmi2Status *st)
{
    int k;
    (void)st;
    for (k = 0; k < MAX_STATES; k++)
        if (states[k] && state_owner[k] == sc->cur) {
            api.free_state(inst[sc->cur], &states[k]);
            states[k] = NULL;
        }
    api.free_instance(current(sc->cur, sc->ln));
    inst[sc->cur] = NULL;
    return 0;
}

/* The commands of the header comment, with the arguments each needs (1: a, 2: a and b). */
static const struct { const char *name; int nargs; CommandFn fn; } COMMANDS[] = {
    {"guid", 1, cmd_guid}, {"resources", 1, cmd_resources}, {"new", 1, cmd_new},
    {"use", 1, cmd_use}, {"setup", 1, cmd_setup}, {"enter", 0, cmd_call},
    {"exit", 0, cmd_call}, {"r", 2, cmd_set}, {"i", 2, cmd_set}, {"b", 2, cmd_set},
    {"s", 2, cmd_set}, {"out", 0, cmd_out}, {"get", 0, cmd_get}, {"step", 2, cmd_step},
    {"stepq", 2, cmd_step}, {"getstate", 1, cmd_getstate}, {"setstate", 1, cmd_setstate},
    {"freestate", 1, cmd_freestate}, {"serialize", 1, cmd_serialize},
    {"deserialize", 1, cmd_deserialize}, {"save", 2, cmd_file}, {"load", 2, cmd_file},
    {"time", 1, cmd_time}, {"mark", 0, cmd_mark}, {"reset", 0, cmd_call},
    {"terminate", 0, cmd_call}, {"free", 0, cmd_free},
};

/* The command of the line with the arguments it needs, NULL when there is none. */
static CommandFn command_of(const Script *sc)
{
    size_t k;
    for (k = 0; k < sizeof COMMANDS / sizeof COMMANDS[0]; k++) {
        if (strcmp(sc->cmd, COMMANDS[k].name)) continue;
        if (COMMANDS[k].nargs >= 1 && !sc->a) return NULL;
        if (COMMANDS[k].nargs >= 2 && !sc->b) return NULL;
        return COMMANDS[k].fn;
    }
    return NULL;
}

static void run(FILE *script)
{
    static char line[MAX_LINE];
    Script sc;
    memset(&sc, 0, sizeof sc);
    while (fgets(line, sizeof line, script)) {
        fmi2Status st = fmi2OK;
        CommandFn fn;
        sc.ln++;
        line[strcspn(line, "\r\n")] = '\0';
        sc.cmd = strtok(line, " ");
        if (!sc.cmd || sc.cmd[0] == '#') continue;
        sc.a = strtok(NULL, " ");
        sc.b = strtok(NULL, "");
        fn = command_of(&sc);
        if (!fn) {
            fprintf(stderr, "fmu_run: line %d: cannot read \"%s\"\n", sc.ln, sc.cmd);
            exit(2);
        }
        if (fn(&sc, &st)) printf("S %d %d\n", sc.ln, (int)st);
    }
}

int main(int argc, char **argv)
{
    FILE *script;
    int k;
    if (argc != 3) {
        fprintf(stderr, "usage: fmu_run <FMU binary> <script>\n");
        return 2;
    }
    fmi2_api_load("fmu_run", argv[1], &api);
    script = fopen(argv[2], "r");
    if (!script) {
        fprintf(stderr, "fmu_run: cannot read %s\n", argv[2]);
        return 2;
    }
    run(script);
    fclose(script);
    for (k = 0; k < MAX_STATES; k++) {
        if (states[k]) api.free_state(inst[state_owner[k]], &states[k]);
        free(buffers[k]);
    }
    for (k = 0; k < MAX_INST; k++)
        if (inst[k]) api.free_instance(inst[k]);
    fmu_lib_close(api.lib);
    fflush(stdout);
    return 0;
}
