/* FMU states freed through another instance while their own instance makes states on another
 * thread: the list of an instance's FMU states must be guarded (fmu_core.c's per-instance
 * lock). Built with -fsanitize=thread by fmu_test/test_state_threads.py together with the
 * FMI 2.0 layer, the core and a model's sources (not by CMake: it needs ThreadSanitizer), and
 * run: ThreadSanitizer reports a race on the list if it is not guarded.
 *
 * Thread A (the owner) makes FMU states of instance A and hands each to thread B, which frees
 * it through instance B; a mutex guards only the hand-over queue, never an FMI call. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "fmi2Functions.h"

#define ROUNDS 4000
#define QUEUE 64

static fmi2FMUstate queue[QUEUE];
static int head = 0, tail = 0, done = 0;
static pthread_mutex_t qlock = PTHREAD_MUTEX_INITIALIZER;
static fmi2Component A, B;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)env; (void)name; (void)category;
    if (status >= fmi2Error) fprintf(stderr, "FMU: %s\n", message);
}

static const fmi2CallbackFunctions CALLBACKS = { logger, calloc, free, NULL, NULL };

static void *owner(void *arg)
{
    int k;
    (void)arg;
    for (k = 0; k < ROUNDS; ++k) {
        fmi2FMUstate s = NULL;
        if (fmi2GetFMUstate(A, &s) != fmi2OK) { fprintf(stderr, "get failed\n"); exit(3); }
        for (;;) {
            int pushed = 0;
            pthread_mutex_lock(&qlock);
            if ((head + 1) % QUEUE != tail) { queue[head] = s; head = (head + 1) % QUEUE; pushed = 1; }
            pthread_mutex_unlock(&qlock);
            if (pushed) break;
        }
        {   /* and states it makes and frees itself meanwhile (at the head of its list) */
            int j;
            for (j = 0; j < 4; ++j) {
                fmi2FMUstate own = NULL;
                if (fmi2GetFMUstate(A, &own) != fmi2OK || fmi2FreeFMUstate(A, &own) != fmi2OK)
                    exit(3);
            }
        }
    }
    pthread_mutex_lock(&qlock);
    done = 1;
    pthread_mutex_unlock(&qlock);
    return NULL;
}

static void *freer(void *arg)
{
    (void)arg;
    for (;;) {
        fmi2FMUstate s = NULL;
        int finished;
        pthread_mutex_lock(&qlock);
        if (tail != head) { s = queue[tail]; tail = (tail + 1) % QUEUE; }
        finished = done && tail == head;
        pthread_mutex_unlock(&qlock);
        if (s && fmi2FreeFMUstate(B, &s) != fmi2OK) { fprintf(stderr, "free failed\n"); exit(3); }
        if (!s && finished) return NULL;
    }
}

int main(int argc, char **argv)
{
    pthread_t ta, tb;
    const char *guid = argc > 1 ? argv[1] : "";
    A = fmi2Instantiate("A", fmi2CoSimulation, guid, NULL, &CALLBACKS, fmi2False, fmi2False);
    B = fmi2Instantiate("B", fmi2CoSimulation, guid, NULL, &CALLBACKS, fmi2False, fmi2False);
    if (!A || !B) { fprintf(stderr, "instantiate failed\n"); return 2; }
    pthread_create(&ta, NULL, owner, NULL);
    pthread_create(&tb, NULL, freer, NULL);
    pthread_join(ta, NULL);
    pthread_join(tb, NULL);
    fmi2FreeInstance(A);
    fmi2FreeInstance(B);
    printf("race_free_state: %d states made by A, freed through B\n", ROUNDS);
    return 0;
}
