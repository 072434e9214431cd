/* Numerical honesty: no NaN or Inf in a returned matrix without an error
 * (every example model), redundant and nearly redundant constraint sets
 * warn and name the items involved, and a system with zero degrees of
 * freedom linearises to an empty state space (not an error).
 * With --ill-conditioned only the nearly redundant case runs (a separate
 * test: the core does not warn about it yet).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "test_util.h"

static const char *data_dir(void)
{
    const char *dir = getenv("EOM_TEST_DATA");
    return dir && *dir ? dir : EOM_TEST_DATA;
}

/* Linearises a model (file under tests/data, or JSON text); returns the
 * result (or NULL) and leaves the system in *sys. */
static eom_result *linearise(const char *file, const char *text, eom_system **sys, int *status)
{
    eom_json_model *m = eom_json_model_create();
    char path[2048];
    *sys = NULL;
    if (file) {
        snprintf(path, sizeof path, "%s/%s", data_dir(), file);
        *status = eom_json_model_load_file(m, path, 0);
    } else {
        *status = eom_json_model_load_string(m, text, "honesty", 0);
    }
    if (!*status)
        *status = eom_json_model_build(m, sys);
    eom_result *res = NULL;
    if (!*status)
        *status = eom_linearise(*sys, &res);
    if (*status)
        fprintf(stderr, "%s: %s%s\n", file ? file : "text", eom_json_errmsg(m),
                *sys ? eom_errmsg(*sys) : "");
    eom_json_model_free(m);
    return res;
}

static int finite_result(const char *name, const eom_result *res)
{
    int ok = 1;
    const char *label[6] = {"A", "B", "C", "D", "E", "PHI"};
    for (int w = EOM_A; w <= EOM_PHI; w++) {
        int r = 0, c = 0;
        const double *x = eom_result_matrix(res, (eom_matrix)w, &r, &c);
        long bad = r > 0 && c > 0 && x ? rel_first_nonfinite(x, (long)r * c) : -1;
        CHECK_MSG(bad < 0, "%s: %s has a non-finite entry (%ld)", name, label[w], bad);
        ok &= bad < 0;
    }
    return ok;
}

/* Index of the warning of res containing every needle, or -1. */
static int find_warning(const eom_result *res, const char *const *needles, int n)
{
    for (int i = 0; i < eom_result_warning_count(res); i++) {
        const char *w = eom_result_warning(res, i);
        int all = 1;
        for (int k = 0; k < n; k++)
            all &= strstr(w, needles[k]) != NULL;
        if (all)
            return i;
    }
    return -1;
}

static void print_warnings(const char *name, const eom_result *res)
{
    for (int i = 0; i < eom_result_warning_count(res); i++)
        fprintf(stderr, "  %s warning: %s\n", name, eom_result_warning(res, i));
}

static void every_model_finite(void)
{
    char folder[1024];
    snprintf(folder, sizeof folder, "%s/models", data_dir());
    char *names[256];
    int nn = test_dir_files(folder, ".json", names, 256);
    CHECK(nn > 0);
    int count = 0;
    for (int i = 0; i < nn; i++) {
        char file[512];
        snprintf(file, sizeof file, "models/%s", names[i]);
        eom_system *sys;
        int st;
        eom_result *res = linearise(file, NULL, &sys, &st);
        CHECK_MSG(st == EOM_OK, "%s: %s", file, rel_status_name(st));
        if (res) {
            finite_result(file, res);
            eom_analysis *an = NULL;
            CHECK_STATUS(eom_analyse_result(res, NULL, &an), EOM_OK);
            int k = eom_analysis_eigen_count(an);
            CHECK_MSG(k == 0 || rel_first_nonfinite(eom_analysis_eigenvalues(an), 2L * k) < 0,
                      "%s: eigenvalues not finite", file);
            eom_analysis_free(an);
            count++;
        }
        eom_result_free(res);
        eom_system_free(sys);
    }
    test_dir_files_free(names, nn);
    CHECK(count >= 30);
}

static void redundant(const char *file, const char *const *items, int nitems)
{
    eom_system *sys;
    int st;
    eom_result *res = linearise(file, NULL, &sys, &st);
    CHECK_STATUS(st, EOM_OK);
    if (res) {
        finite_result(file, res);
        const char *needles[8] = {"redundant constraints"};
        for (int i = 0; i < nitems && i < 7; i++)
            needles[i + 1] = items[i];
        int w = find_warning(res, needles, nitems + 1);
        CHECK_MSG(w >= 0, "%s: no redundancy warning naming all of the items", file);
        if (w < 0)
            print_warnings(file, res);
    }
    eom_result_free(res);
    eom_system_free(sys);
}

static const char block_links[] =
    "{\"items\": [{\"type\": \"body\", \"name\": \"block\", \"mass\": 1, \"momentsofinertia\": "
    "[1, 1, 1], \"location\": [0, 0, 0.5]},"
    "{\"type\": \"link\", \"name\": \"link 1\", \"body1\": \"block\", \"body2\": \"ground\", "
    "\"location1\": [0.5, 0.5, 0.75], \"location2\": [0.5, 0.5, 1]},"
    "{\"type\": \"link\", \"name\": \"link 2\", \"body1\": \"block\", \"body2\": \"ground\", "
    "\"location1\": [-0.5, 0.5, 0.75], \"location2\": [-0.5, 0.5, 1]},"
    "{\"type\": \"link\", \"name\": \"link 3\", \"body1\": \"block\", \"body2\": \"ground\", "
    "\"location1\": [0, -0.5, 0.75], \"location2\": [0, -0.5, 1]},"
    "{\"type\": \"link\", \"name\": \"link 4\", \"body1\": \"block\", \"body2\": \"ground\", "
    "\"location1\": [1, -0.5, 0.75], \"location2\": [%s, -0.5, 1]},"
    "{\"type\": \"spring\", \"name\": \"s\", \"body1\": \"block\", \"body2\": \"ground\", "
    "\"location1\": [0, 0, 0.5], \"location2\": [0, 0, 0], \"stiffness\": 100}]}";

/* Four vertical links on one body where three would do, the fourth tilted
 * by 1e-13: the rank is 4 in exact arithmetic, but the set is so badly
 * conditioned that its reactions mean nothing.  It must warn and name the
 * links. */
static void ill_conditioned(void)
{
    char text[4096];
    snprintf(text, sizeof text, block_links, "1.0000000000001");
    eom_system *sys;
    int st;
    eom_result *res = linearise(NULL, text, &sys, &st);
    CHECK_STATUS(st, EOM_OK);
    if (res) {
        finite_result("ill-conditioned links", res);
        const char *needles[] = {"link 1", "link 4"};
        int w = find_warning(res, needles, 2);
        CHECK_MSG(w >= 0, "nearly redundant links: no warning naming the links");
        if (w < 0)
            print_warnings("ill-conditioned links", res);
    }
    eom_result_free(res);
    eom_system_free(sys);
}

static void zero_dof(void)
{
    const char *text =
        "{\"items\": [{\"type\": \"body\", \"name\": \"block\", \"mass\": 1, \"location\": [0, 0, "
        "1]}, {\"type\": \"rigid_point\", \"name\": \"weld\", \"body1\": \"block\", \"body2\": "
        "\"ground\", \"location\": [0, 0, 1], \"forces\": 3, \"moments\": 3},"
        "{\"type\": \"weight\", \"body\": \"block\"},"
        "{\"type\": \"actuator\", \"name\": \"f\", \"body1\": \"block\", \"body2\": \"ground\", "
        "\"location1\": [0, 0, 1], \"location2\": [0, 0, 0]},"
        "{\"type\": \"sensor\", \"name\": \"z\", \"body1\": \"block\", \"body2\": \"ground\", "
        "\"location1\": [0, 0, 1], \"location2\": [0, 0, 0]}]}";
    eom_system *sys;
    int st;
    eom_result *res = linearise(NULL, text, &sys, &st);
    CHECK_STATUS(st, EOM_OK);
    if (!res) {
        eom_system_free(sys);
        return;
    }
    CHECK(eom_result_dimension(res, EOM_DIM_DOF) == 0);
    CHECK_MSG(eom_result_dimension(res, EOM_DIM_STATES) <= 1, "states %d",
              eom_result_dimension(res, EOM_DIM_STATES)); /* at most the actuator's input state */
    CHECK(eom_result_dimension(res, EOM_DIM_INPUTS) == 1);
    CHECK(eom_result_dimension(res, EOM_DIM_OUTPUTS) == 1);
    int r = -1, c = -1;
    const double *D = eom_result_matrix(res, EOM_D, &r, &c);
    CHECK(r == 1 && c == 1 && D && D[0] == 0.0); /* a welded block does not move */
    finite_result("zero dof", res);
    /* The weld carries the weight: its preload is the reaction. */
    int found = 0;
    for (int i = 0; i < eom_result_preload_count(res); i++) {
        const eom_preload *p = eom_result_preload(res, i);
        if (p && strcmp(p->name, "weld") == 0 && p->count == 6) {
            found = 1;
            CHECK_CLOSE(fabs(p->values[2]), 9.81, 1e-12, 0);
        }
    }
    CHECK(found);
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse_result(res, NULL, &an), EOM_OK);
    CHECK(an && eom_analysis_eigen_count(an) == 0);
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--ill-conditioned") == 0) {
        ill_conditioned();
        return test_summary("reliability_ill_conditioned");
    }
    every_model_finite();
    static const char *const ex9b[] = {"'link 1'", "'link 2'", "'link 3'", "'link 4'"};
    redundant("models/ex_9b.json", ex9b, 4);
    static const char *const trailer[] = {"'left tire'", "'right tire'"};
    redundant("models/bike_trailer.json", trailer, 2);
    /* Exactly redundant, built here: the same links with the fourth
     * parallel. */
    {
        char text[4096];
        snprintf(text, sizeof text, block_links, "1");
        eom_system *sys;
        int st;
        eom_result *res = linearise(NULL, text, &sys, &st);
        CHECK_STATUS(st, EOM_OK);
        const char *needles[] = {"redundant constraints", "'link 1'", "'link 4'"};
        CHECK(res && find_warning(res, needles, 3) >= 0);
        eom_result_free(res);
        eom_system_free(sys);
    }
    /* No redundancy: no such warning. */
    {
        eom_system *sys;
        int st;
        eom_result *res = linearise("smd.json", NULL, &sys, &st);
        const char *needles[] = {"redundant"};
        CHECK(res && find_warning(res, needles, 1) < 0);
        eom_result_free(res);
        eom_system_free(sys);
    }
    zero_dof();
    return test_summary("reliability_honesty");
}
