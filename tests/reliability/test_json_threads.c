/* Two threads load models at the same time, and cJSON's parse is part of
 * it.  cJSON 1.7.15 writes a process-global error variable in every
 * cJSON_ParseWithLengthOpts, so libeom must never run two of them at once
 * (src/json/load.c takes one lock around it).
 *
 * This program defines cJSON_ParseWithLengthOpts itself, ahead of
 * libcjson's (it is linked with its symbols exported, so libeom's call
 * comes here): the wrapper does what cJSON does to its global (a plain
 * write, which ThreadSanitizer sees in this instrumented file, where it
 * cannot see into the system's libcjson), notes whether another parse is
 * under way, holds the parse open a little to widen the window, and calls
 * the real one.  Each thread loads the example models and a malformed
 * text (cJSON's failure path) and must get the same status, parameters
 * and message as a serial run.  Run plainly by ctest, and with
 * -fsanitize=thread by tests/reliability/tsan.sh.
 * Arguments: [rounds] (default 3).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _GNU_SOURCE /* RTLD_NEXT */
#include <cjson/cJSON.h>
#include <dirent.h>
#include <dlfcn.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rel_util.h"
#include "test_util.h"

#define NTHREADS 2
#define MAXMODELS 64

/* ---- the wrapper ---- */

static atomic_int parses_inside, overlaps, wrapper_calls;
/* what cJSON's global_error.json is; volatile, or the compiler drops the
 * first of the two stores and ThreadSanitizer has nothing to see */
static const char *volatile last_parsed;

typedef cJSON *(*parse_fn)(const char *, size_t, const char **, cJSON_bool);

/* default visibility: the project builds with hidden symbols */
__attribute__((visibility("default"))) cJSON *
cJSON_ParseWithLengthOpts(const char *value, size_t length, const char **end,
                          cJSON_bool null_terminated)
{
    static parse_fn real;
    if (!real) /* set once, before the threads start (main calls it) */
        real = (parse_fn)dlsym(RTLD_NEXT, "cJSON_ParseWithLengthOpts");
    atomic_fetch_add(&wrapper_calls, 1);
    if (atomic_fetch_add(&parses_inside, 1) > 0)
        atomic_fetch_add(&overlaps, 1);
    last_parsed = value; /* unsynchronised, as in cJSON */
    struct timespec pause = {0, 200000};
    nanosleep(&pause, NULL);
    cJSON *root = real(value, length, end, null_terminated);
    last_parsed = NULL;
    atomic_fetch_sub(&parses_inside, 1);
    return root;
}

/* ---- the loads ---- */

typedef struct answer {
    int status, nparams;
    char message[256];
} answer;

static char paths[MAXMODELS][REL_PATH_MAX];
static int nmodels;
static answer serial[MAXMODELS + 1];

static const char malformed[] = "{\"items\": [{\"type\": \"body\", \"name\": \"b\",}]}";

/* Model i, or (i == nmodels) the malformed text. */
static answer load(int i)
{
    answer a = {0};
    rel_alloc al = {0};
    eom_json_model *m = eom_json_model_create_with_allocator(rel_realloc, rel_free, &al);
    if (!m) {
        a.status = EOM_ERR_NOMEM;
        return a;
    }
    a.status = i < nmodels ? eom_json_model_load_file(m, paths[i], 0)
                           : eom_json_model_load_string(m, malformed, "malformed.json", 0);
    a.nparams = eom_json_model_parameter_count(m);
    snprintf(a.message, sizeof a.message, "%s", eom_json_errmsg(m));
    eom_json_model_free(m);
    if (al.live)
        a.status = 1000;
    return a;
}

static int same(const answer *x, const answer *y)
{
    return x->status == y->status && x->nparams == y->nparams &&
           strcmp(x->message, y->message) == 0;
}

typedef struct worker {
    int id, rounds, mismatches;
} worker;

static void *run_worker(void *arg)
{
    worker *w = arg;
    for (int r = 0; r < w->rounds; r++)
        for (int k = 0; k <= nmodels; k++) {
            int i = (k + w->id * (nmodels / 2)) % (nmodels + 1); /* the threads apart */
            answer got = load(i);
            w->mismatches += !same(&got, &serial[i]);
        }
    return NULL;
}

static void find_models(void)
{
    nmodels = rel_find_models(paths, MAXMODELS);
    CHECK_MSG(nmodels >= 0, "cannot open the folder of example models");
}

int main(int argc, char **argv)
{
    int rounds = argc > 1 ? atoi(argv[1]) : 3;
    find_models();
    CHECK(nmodels > 4);
    for (int i = 0; i <= nmodels; i++)
        serial[i] = load(i);
    CHECK_MSG(serial[nmodels].status == EOM_ERR_PARSE, "the malformed text gave %d",
              serial[nmodels].status);
    /* The wrapper is the parse libeom calls: else this test tests nothing. */
    CHECK_MSG(atomic_load(&wrapper_calls) == nmodels + 1,
              "libeom called the wrapper %d times for %d loads", atomic_load(&wrapper_calls),
              nmodels + 1);
    pthread_t th[NTHREADS];
    worker w[NTHREADS];
    for (int t = 0; t < NTHREADS; t++) {
        w[t] = (worker){.id = t, .rounds = rounds};
        CHECK(pthread_create(&th[t], NULL, run_worker, &w[t]) == 0);
    }
    for (int t = 0; t < NTHREADS; t++) {
        pthread_join(th[t], NULL);
        CHECK_MSG(w[t].mismatches == 0, "thread %d: %d loads differ from the serial run", t,
                  w[t].mismatches);
    }
    CHECK_MSG(atomic_load(&overlaps) == 0, "%d cJSON parses ran while another was under way",
              atomic_load(&overlaps));
    printf("json threads: %d threads x %d rounds x %d texts, %d parses, %d overlapping\n",
           NTHREADS, rounds, nmodels + 1, atomic_load(&wrapper_calls), atomic_load(&overlaps));
    return test_summary("reliability_json_threads");
}
