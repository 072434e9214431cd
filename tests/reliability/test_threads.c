/* Threads: 8 threads load, build, linearise and analyse the example models
 * (the .json files of tests/data/models) at the same time, each its own models, several
 * rounds; every result must be bit-identical (memcmp) to a serial run:
 * A, B, C, D, E and the eigenvalues, and the status of any model that
 * fails.  Built with ThreadSanitizer by tsan.sh.
 * Arguments: [rounds] (default 2).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <dirent.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "test_util.h"

#define NTHREADS 8
#define MAXMODELS 128

typedef struct answer {
    int status;
    size_t nbytes; /* of data */
    double *data;  /* A, B, C, D, E column-major, then the eigenvalues */
    int dims[4];   /* states, inputs, outputs, eigenvalues */
} answer;

static char paths[MAXMODELS][REL_PATH_MAX];
static int nmodels;
static answer serial[MAXMODELS];

static void find_models(void)
{
    nmodels = rel_find_models(paths, MAXMODELS);
    CHECK_MSG(nmodels >= 0, "cannot open the folder of example models");
}

/* Everything for one model, through its own allocator (one per call: no
 * sharing between threads). */
static answer compute(const char *path)
{
    answer ans = {0};
    rel_alloc a = {0};
    eom_json_model *model = eom_json_model_create_with_allocator(rel_realloc, rel_free, &a);
    eom_system *sys = NULL;
    eom_result *res = NULL;
    eom_analysis *an = NULL;
    ans.status = model ? eom_json_model_load_file(model, path, 0) : EOM_ERR_NOMEM;
    if (!ans.status)
        ans.status = eom_json_model_build(model, &sys);
    if (!ans.status)
        ans.status = eom_linearise(sys, &res);
    if (!ans.status) {
        eom_analysis_options opts;
        eom_analysis_options_init(&opts);
        opts.flags = EOM_ANALYSE_MODES | EOM_ANALYSE_MINIMAL | EOM_ANALYSE_ZEROS |
                     EOM_ANALYSE_GAIN | EOM_ANALYSE_HSV;
        ans.status = eom_analyse_result(res, &opts, &an);
    }
    if (!ans.status) {
        int n = eom_result_dimension(res, EOM_DIM_STATES);
        int m = eom_result_dimension(res, EOM_DIM_INPUTS);
        int p = eom_result_dimension(res, EOM_DIM_OUTPUTS);
        int k = eom_analysis_eigen_count(an);
        size_t sizes[5] = {(size_t)n * n, (size_t)n * m, (size_t)p * n, (size_t)p * m,
                           (size_t)n * n};
        size_t total = 2 * (size_t)k;
        for (int w = 0; w < 5; w++)
            total += sizes[w];
        ans.data = malloc((total + 1) * sizeof(double));
        ans.nbytes = total * sizeof(double);
        ans.dims[0] = n, ans.dims[1] = m, ans.dims[2] = p, ans.dims[3] = k;
        size_t at = 0;
        for (int w = 0; w < 5 && ans.data; w++) {
            const double *x = eom_result_matrix(res, (eom_matrix)w, NULL, NULL);
            if (sizes[w] && x)
                memcpy(ans.data + at, x, sizes[w] * sizeof(double));
            at += sizes[w];
        }
        if (k && ans.data)
            memcpy(ans.data + at, eom_analysis_eigenvalues(an), 2 * (size_t)k * sizeof(double));
    }
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
    eom_json_model_free(model);
    if (a.live != 0)
        ans.status = 1000; /* a leak: never equal to the serial answer */
    return ans;
}

typedef struct worker {
    int id, rounds;
    int mismatches;
    char first[512];
} worker;

static void *run_worker(void *arg)
{
    worker *w = arg;
    for (int r = 0; r < w->rounds; r++)
        /* Thread t takes models t, t + 8, ..., starting at a different one
         * each round, so that all threads are busy with different models. */
        for (int i = w->id; i < nmodels; i += NTHREADS) {
            int j = (i + r * NTHREADS) % nmodels;
            answer got = compute(paths[j]);
            const answer *ref = &serial[j];
            int same = got.status == ref->status && got.nbytes == ref->nbytes &&
                       memcmp(got.dims, ref->dims, sizeof got.dims) == 0 &&
                       (got.nbytes == 0 || memcmp(got.data, ref->data, got.nbytes) == 0);
            if (!same && !w->mismatches++)
                snprintf(w->first, sizeof w->first,
                         "%s: round %d: status %d (serial %d), %zu bytes (serial %zu)", paths[j],
                         r, got.status, ref->status, got.nbytes, ref->nbytes);
            free(got.data);
        }
    return NULL;
}

int main(int argc, char **argv)
{
    int rounds = argc > 1 ? atoi(argv[1]) : 2;
    find_models();
    CHECK(nmodels >= NTHREADS);
    int ok = 0;
    for (int i = 0; i < nmodels; i++) {
        serial[i] = compute(paths[i]);
        ok += serial[i].status == EOM_OK;
        CHECK_MSG(serial[i].status != 1000, "%s: leak", paths[i]);
    }
    /* The serial run is itself repeatable. */
    for (int i = 0; i < nmodels; i++) {
        answer again = compute(paths[i]);
        CHECK_MSG(again.status == serial[i].status && again.nbytes == serial[i].nbytes &&
                      (again.nbytes == 0 || memcmp(again.data, serial[i].data, again.nbytes) == 0),
                  "%s: two serial runs differ", paths[i]);
        free(again.data);
    }
    pthread_t th[NTHREADS];
    worker w[NTHREADS];
    for (int t = 0; t < NTHREADS; t++) {
        w[t] = (worker){.id = t, .rounds = rounds};
        CHECK(pthread_create(&th[t], NULL, run_worker, &w[t]) == 0);
    }
    int mismatches = 0;
    for (int t = 0; t < NTHREADS; t++) {
        pthread_join(th[t], NULL);
        mismatches += w[t].mismatches;
        CHECK_MSG(w[t].mismatches == 0, "thread %d: %d results differ from the serial run; first: %s",
                  t, w[t].mismatches, w[t].first);
    }
    printf("threads: %d models (%d analysed), %d threads x %d rounds, %d mismatches\n", nmodels, ok,
           NTHREADS, rounds, mismatches);
    for (int i = 0; i < nmodels; i++)
        free(serial[i].data);
    return test_summary("reliability_threads");
}
