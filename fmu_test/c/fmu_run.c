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

static void run(FILE *script)
{
    static char line[MAX_LINE];
    char guid[256] = "", resources[2048] = "";
    int cur = 0, ln = 0;
    while (fgets(line, sizeof line, script)) {
        char *cmd, *a, *b;
        fmi2Status st = fmi2OK;
        int has_status = 1;
        ln++;
        line[strcspn(line, "\r\n")] = '\0';
        cmd = strtok(line, " ");
        if (!cmd || cmd[0] == '#') continue;
        a = strtok(NULL, " ");
        b = strtok(NULL, "");
        if (!strcmp(cmd, "guid") && a) {
            snprintf(guid, sizeof guid, "%s", a);
            has_status = 0;
        } else if (!strcmp(cmd, "resources") && a) {
            snprintf(resources, sizeof resources, "%s", a);
            has_status = 0;
        } else if (!strcmp(cmd, "new") && a) {
            int k = slot(a, MAX_INST, ln);
            fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
            cb.componentEnvironment = &inst_id[k];
            callbacks[k] = cb;
            if (inst[k]) api.free_instance(inst[k]);
            inst[k] = api.instantiate(b ? b : "fmu_run", fmi2CoSimulation, guid,
                                      resources[0] ? resources : NULL, &callbacks[k],
                                      fmi2False, fmi2True);
            inst_time[k] = 0.0;
            st = inst[k] ? fmi2OK : fmi2Error;
        } else if (!strcmp(cmd, "use") && a) {
            cur = slot(a, MAX_INST, ln);
            has_status = 0;
        } else if (!strcmp(cmd, "setup") && a) {
            inst_time[cur] = double_of(a);
            st = api.setup_experiment(current(cur, ln), fmi2False, 0.0, inst_time[cur], fmi2False, 0.0);
        } else if (!strcmp(cmd, "enter")) {
            st = api.enter_init(current(cur, ln));
        } else if (!strcmp(cmd, "exit")) {
            st = api.exit_init(current(cur, ln));
        } else if (cmd[1] == '\0' && strchr("ribs", cmd[0]) && a && b) {
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(a, NULL, 10);
            fmi2Component c = current(cur, ln);
            if (cmd[0] == 'r') {
                fmi2Real x = double_of(b);
                st = api.set_real(c, &vr, 1, &x);
            } else if (cmd[0] == 'i') {
                fmi2Integer x = atoi(b);
                st = api.set_integer(c, &vr, 1, &x);
            } else if (cmd[0] == 'b') {
                fmi2Boolean x = atoi(b) ? fmi2True : fmi2False;
                st = api.set_boolean(c, &vr, 1, &x);
            } else {
                fmi2String x = b;
                st = api.set_string(c, &vr, 1, &x);
            }
        } else if (!strcmp(cmd, "out")) {
            char *t = a;
            n_out = 0;
            while (t && n_out < MAX_OUT) {
                out_vr[n_out++] = (fmi2ValueReference)strtoul(t, NULL, 10);
                t = strtok(n_out == 1 ? b : NULL, " ");
            }
            has_status = 0;
        } else if (!strcmp(cmd, "get")) {
            record(cur);
            has_status = 0;
        } else if ((!strcmp(cmd, "step") || !strcmp(cmd, "stepq")) && a && b) {
            double h = double_of(a);
            long n = strtol(b, NULL, 10), k;
            fmi2Component c = current(cur, ln);
            for (k = 0; k < n; k++) {
                st = api.do_step(c, inst_time[cur], h, fmi2True);
                if (st != fmi2OK) {
                    printf("S %d %d step %ld\n", ln, (int)st, k);
                    if (st > fmi2Warning) break;
                }
                inst_time[cur] += h;
                if (cmd[4] == '\0' || k == n - 1) record(cur);
            }
            has_status = 0;
        } else if (!strcmp(cmd, "getstate") && a) {
            int k = slot(a, MAX_STATES, ln);
            if (states[k]) api.free_state(inst[state_owner[k]], &states[k]);
            states[k] = NULL;
            st = api.get_state(current(cur, ln), &states[k]);
            state_owner[k] = cur;
            state_time[k] = inst_time[cur];
        } else if (!strcmp(cmd, "setstate") && a) {
            int k = slot(a, MAX_STATES, ln);
            st = api.set_state(current(cur, ln), states[k]);
            if (st <= fmi2Warning) inst_time[cur] = state_time[k];
        } else if (!strcmp(cmd, "freestate") && a) {
            int k = slot(a, MAX_STATES, ln);
            st = api.free_state(inst[state_owner[k]], &states[k]);
            states[k] = NULL;
        } else if (!strcmp(cmd, "serialize") && a) {
            int k = slot(a, MAX_STATES, ln);
            size_t n = 0;
            st = api.serialized_size(current(cur, ln), states[k], &n);
            if (st <= fmi2Warning) {
                free(buffers[k]);
                buffers[k] = (fmi2Byte *)malloc(n ? n : 1);
                buffer_size[k] = n;
                buffer_time[k] = state_time[k];
                st = api.serialize(inst[cur], states[k], buffers[k], n);
                printf("Z %d %lu %016" PRIx64 "\n", k, (unsigned long)n, fnv1a(buffers[k], n));
            }
        } else if (!strcmp(cmd, "deserialize") && a) {
            int k = slot(a, MAX_STATES, ln);
            fmi2Component c = current(cur, ln);
            if (states[k]) api.free_state(inst[state_owner[k]], &states[k]);
            states[k] = NULL;
            st = api.deserialize(c, buffers[k], buffer_size[k], &states[k]);
            state_owner[k] = cur;
            state_time[k] = buffer_time[k];
        } else if ((!strcmp(cmd, "save") || !strcmp(cmd, "load")) && a && b) {
            int k = slot(a, MAX_STATES, ln);
            FILE *f = fopen(b, cmd[0] == 's' ? "wb" : "rb");
            st = fmi2Error;
            if (f && cmd[0] == 's') {
                if (fwrite(buffers[k], 1, buffer_size[k], f) == buffer_size[k]) st = fmi2OK;
            } else if (f) {
                long n = (fseek(f, 0, SEEK_END) == 0) ? ftell(f) : -1;
                if (n > 0 && fseek(f, 0, SEEK_SET) == 0) {
                    free(buffers[k]);
                    buffers[k] = (fmi2Byte *)malloc((size_t)n);
                    buffer_size[k] = (size_t)n;
                    if (buffers[k] && fread(buffers[k], 1, (size_t)n, f) == (size_t)n) st = fmi2OK;
                }
            }
            if (f) fclose(f);
        } else if (!strcmp(cmd, "time") && a) {
            inst_time[cur] = double_of(a);
            has_status = 0;
        } else if (!strcmp(cmd, "mark")) {
            printf("M %s%s%s\n", a ? a : "", b ? " " : "", b ? b : "");
            has_status = 0;
        } else if (!strcmp(cmd, "reset")) {
            st = api.reset(current(cur, ln));
        } else if (!strcmp(cmd, "terminate")) {
            st = api.terminate(current(cur, ln));
        } else if (!strcmp(cmd, "free")) {
            int k;
            for (k = 0; k < MAX_STATES; k++)
                if (states[k] && state_owner[k] == cur) {
                    api.free_state(inst[cur], &states[k]);
                    states[k] = NULL;
                }
            api.free_instance(current(cur, ln));
            inst[cur] = NULL;
            has_status = 0;
        } else {
            fprintf(stderr, "fmu_run: line %d: cannot read \"%s\"\n", ln, cmd);
            exit(2);
        }
        if (has_status) printf("S %d %d\n", ln, (int)st);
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
