/* Allocation failure: for k = 1, 2, ... the k-th allocation of loading,
 * building, linearising and analysing the bicycle (tests/data/bicycle.json)
 * fails.  Each failure must give EOM_ERR_NOMEM from the call that made it,
 * leave the handles freeable and usable (the same call retried with a
 * working allocator succeeds, and so does the rest), and leak nothing (the
 * allocator's live-block count is zero at the end).  cJSON's own
 * allocations cannot be hooked from a library (its hooks are global), nor
 * can the work arrays LAPACKE allocates: both are outside this walk.
 * With --analysis-allocator: only checks that the analysis allocates
 * through its result's allocator (a separate test, failing until it does).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "test_util.h"

static char model_path[4096];

typedef struct walk_stats {
    long failures[5]; /* per stage: create, load, build, linearise, analyse */
    long swallowed;   /* failed allocations that did not fail the call */
} walk_stats;

static const char *stage_name[5] = {"create", "load", "build", "linearise", "analyse"};

static void analysis_options(eom_analysis_options *o)
{
    eom_analysis_options_init(o);
    o->nfreq = 20;
    o->ntime = 30;
}

/* One pass with allocation k failing.  Returns 1 when no allocation was
 * made to fail (k is past the end: the walk is over). */
static int one_pass(long k, walk_stats *ws, double *ref_eig, int *ref_count)
{
    rel_alloc a = {.fail_at = k};
    int stage = 0;
    long failed_before;
    eom_json_model *model = NULL;
    eom_system *sys = NULL;
    eom_result *res = NULL;
    eom_analysis *an = NULL;

    /* Each step: run it; if the injected failure happened inside, the
     * status must be NOMEM, and the step is retried with a working
     * allocator (a.fail_at = 0), which must succeed. */
#define STEP(idx, call, okcond, msgexpr)                                                      \
    do {                                                                                      \
        stage = idx;                                                                          \
        failed_before = a.failed;                                                             \
        int st_ = (call);                                                                     \
        if (a.failed > failed_before) {                                                       \
            ws->failures[idx]++;                                                              \
            if (st_ == EOM_OK && (okcond))                                                    \
                ws->swallowed++;                                                              \
            else                                                                              \
                CHECK_MSG(st_ == EOM_ERR_NOMEM, "k=%ld %s: status %s (%s), expected NOMEM", k, \
                          stage_name[idx], rel_status_name(st_), msgexpr);                    \
            a.fail_at = 0;                                                                    \
            st_ = (call);                                                                     \
        }                                                                                     \
        CHECK_MSG(st_ == EOM_OK && (okcond), "k=%ld %s: retry gave %s (%s)", k,               \
                  stage_name[idx], rel_status_name(st_), msgexpr);                            \
        if (st_ != EOM_OK || !(okcond))                                                       \
            goto done;                                                                        \
    } while (0)

    STEP(0, (model = eom_json_model_create_with_allocator(rel_realloc, rel_free, &a)) ? EOM_OK
                                                                                        : EOM_ERR_NOMEM,
         model != NULL, "no model");
    STEP(1, eom_json_model_load_file(model, model_path, 0), eom_json_model_parameter_count(model) == 3,
         eom_json_errmsg(model));
    STEP(2, eom_json_model_build(model, &sys), sys != NULL, eom_json_errmsg(model));
    STEP(3, eom_linearise(sys, &res), res != NULL, eom_errmsg(sys));
    eom_analysis_options opts;
    analysis_options(&opts);
    /* a failed analysis is handed back holding its message: freed before
     * the retry */
    STEP(4, (eom_analysis_free(an), an = NULL, eom_analyse_result(res, &opts, &an)), an != NULL,
         an ? eom_analysis_errmsg(an) : "analysis");
#undef STEP
    /* The pass that survived a failure gives the same answer as a clean
     * one. */
    int n = eom_analysis_eigen_count(an);
    const double *ev = eom_analysis_eigenvalues(an);
    if (*ref_count < 0) {
        *ref_count = n;
        memcpy(ref_eig, ev, 2 * (size_t)n * sizeof *ev);
    } else {
        CHECK_MSG(n == *ref_count && memcmp(ev, ref_eig, 2 * (size_t)n * sizeof *ev) == 0,
                  "k=%ld: eigenvalues differ after a failure in %s", k, stage_name[stage]);
    }
    for (unsigned f = EOM_ANALYSE_MODES; f <= EOM_ANALYSE_TIME; f <<= 1)
        CHECK_MSG(eom_analysis_status(an, f) != EOM_ERR_NOMEM,
                  "k=%ld: part 0x%x of the analysis kept EOM_ERR_NOMEM after a retry", k, f);
done:
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
    eom_json_model_free(model);
    CHECK_MSG(a.live == 0 && a.bytes == 0, "k=%ld (failure in %s): %ld blocks, %zu bytes leaked", k,
              stage_name[stage], a.live, a.bytes);
    return a.failed == 0 && k > 0;
}

/* Every allocation after the handle fails (a process that has really run
 * out): NOMEM, a message, nothing kept. */
static void run_out(void)
{
    rel_alloc a = {0};
    eom_json_model *model = eom_json_model_create_with_allocator(rel_realloc, rel_free, &a);
    if (!model)
        return;
    a.budget = 1;
    int st = eom_json_model_load_file(model, model_path, 0);
    CHECK_MSG(st == EOM_ERR_NOMEM, "exhausted: load gave %s", rel_status_name(st));
    CHECK_CONTAINS(eom_json_errmsg(model), "memory");
    eom_json_model_free(model);
    CHECK(a.live == 0);
}

/* eom_analysis.h: the analysis layer allocates through its result's
 * allocator.  Checked apart from the walk, which covers the analysis only
 * once it does. */
static int analysis_allocator(void)
{
    rel_alloc a = {0};
    eom_json_model *model = eom_json_model_create_with_allocator(rel_realloc, rel_free, &a);
    eom_system *sys = NULL;
    eom_result *res = NULL;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_json_model_load_file(model, model_path, 0), EOM_OK);
    CHECK_STATUS(eom_json_model_build(model, &sys), EOM_OK);
    CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    long before = a.calls;
    eom_analysis_options opts;
    analysis_options(&opts);
    CHECK_STATUS(eom_analyse_result(res, &opts, &an), EOM_OK);
    CHECK_MSG(a.calls > before,
              "eom_analyse_result made no allocation through the result's allocator (the "
              "analysis layer uses malloc: eom_ss_from_result calls eom_ss_from_matrices, which "
              "takes eomi_default_allocator())");
    /* And a failure there is NOMEM. */
    if (a.calls > before) {
        eom_analysis_free(an);
        an = NULL;
        a.fail_at = a.calls + 1;
        CHECK_STATUS(eom_analyse_result(res, &opts, &an), EOM_ERR_NOMEM);
        /* no handle, or one holding only the message */
        CHECK(an == NULL || (eom_analysis_eigen_count(an) == 0 &&
                             strstr(eom_analysis_errmsg(an), "out of memory")));
    }
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
    eom_json_model_free(model);
    CHECK(a.live == 0);
    return test_summary("reliability_analysis_allocator");
}

int main(int argc, char **argv)
{
    const char *dir = getenv("EOM_TEST_DATA");
    snprintf(model_path, sizeof model_path, "%s/bicycle.json", dir && *dir ? dir : EOM_TEST_DATA);
    if (argc > 1 && strcmp(argv[1], "--analysis-allocator") == 0)
        return analysis_allocator();
    walk_stats ws = {{0}, 0};
    double ref[2 * 256];
    int ref_count = -1;
    CHECK(one_pass(0, &ws, ref, &ref_count) == 0); /* the reference, no failure */
    CHECK(ref_count > 0 && ref_count <= 256);
    long k;
    for (k = 1; k < 1000000; k++)
        if (one_pass(k, &ws, ref, &ref_count))
            break;
    printf("allocation failures walked: %ld (create %ld, load %ld, build %ld, linearise %ld, "
           "analyse %ld); ignored by the library: %ld\n",
           k - 1, ws.failures[0], ws.failures[1], ws.failures[2], ws.failures[3], ws.failures[4],
           ws.swallowed);
    CHECK_MSG(ws.swallowed == 0, "%ld allocation failures did not fail their call", ws.swallowed);
    run_out();
    return test_summary("reliability_nomem");
}
