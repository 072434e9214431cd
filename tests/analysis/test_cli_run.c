/* eom run: the bicycle sweep through the command line; --jobs 2 writes a
 * byte-identical results.json and tables.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "test_util.h"

/* Runs eom run with args; returns the exit status and the results folder
 * (from the "results: DIR" line) in dir. */
static int run(const char *args, char *dir, size_t size)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' run %s > '%s/stdout.txt' 2> '%s/stderr.txt'", EOM_CLI_PATH,
             args, EOM_TEST_OUT, EOM_TEST_OUT);
    int rc = system(cmd);
    rc = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    char path[1024];
    snprintf(path, sizeof path, "%s/stdout.txt", EOM_TEST_OUT);
    char *out = test_read_text(path);
    dir[0] = '\0';
    const char *r = out ? strstr(out, "results: ") : NULL;
    if (r) {
        r += 9;
        size_t n = strcspn(r, "\n");
        if (n < size) {
            memcpy(dir, r, n);
            dir[n] = '\0';
        }
    }
    if (rc != 0) {
        snprintf(path, sizeof path, "%s/stderr.txt", EOM_TEST_OUT);
        char *err = test_read_text(path);
        fprintf(stderr, "eom run %s: exit %d: %s\n", args, rc, err ? err : "");
        free(err);
    }
    free(out);
    return rc;
}

/* The "value" of stability boundary i in results.json. */
static double boundary(const char *json, int i, char *kind, size_t ksize)
{
    const char *p = strstr(json, "\"stability_boundaries\"");
    for (int k = 0; p && k <= i; k++) {
        p = strstr(p + 1, "\"value\": ");
    }
    if (!p)
        return NAN;
    double v = strtod(p + 9, NULL);
    const char *kd = strstr(p, "\"kind\": \"");
    if (kd) {
        kd += 9;
        size_t n = strcspn(kd, "\"");
        if (n < ksize) {
            memcpy(kind, kd, n);
            kind[n] = '\0';
        }
    }
    return v;
}

/* eom run ARGS must succeed and its results.json hold every string of
 * expect (NULL-terminated); dir gets the folder. */
static void check_results(const char *args, char *dir, size_t size, const char *const *expect)
{
    char path[1200];
    CHECK(run(args, dir, size) == 0);
    snprintf(path, sizeof path, "%s/results.json", dir);
    char *text = dir[0] ? test_read_text(path) : NULL;
    CHECK(text != NULL);
    for (int i = 0; text && expect[i]; i++)
        CHECK_CONTAINS(text, expect[i]);
    free(text);
}

/* Every file of run folder d1 is in d2, byte for byte (what: how d2 was
 * run); time_response.tsv is in both when timed. */
static void same_tables(const char *d1, const char *d2, const char *what, int timed)
{
    static const char *const files[] = {"results.json", "eigenvalues.tsv", "frequency_response.tsv",
                                        "modes.tsv", "statespaces.json", "time_response.tsv",
                                        "README.txt"};
    char p1[1200], p2[1200];
    for (size_t t = 0; t < sizeof files / sizeof files[0]; t++) {
        snprintf(p1, sizeof p1, "%s/%s", d1, files[t]);
        snprintf(p2, sizeof p2, "%s/%s", d2, files[t]);
        char *t1 = test_read_text(p1), *t2 = test_read_text(p2);
        int wanted = timed || strcmp(files[t], "time_response.tsv") != 0;
        CHECK_MSG(wanted ? t1 && t2 && strcmp(t1, t2) == 0 : !t1 && !t2,
                  "%s differs between --jobs 1 and %s", files[t], what);
        free(t1);
        free(t2);
    }
}

/* The bicycle swept over sweep with --jobs 1 and --jobs jobs, with time
 * responses: the same files. */
static void same_with_jobs(const char *sweep, int jobs)
{
    char args[2048], d[2][1024], what[64];
    for (int k = 0; k < 2; k++) {
        snprintf(args, sizeof args, "'%s/bicycle.json' --sweep %s --out '%s/out' --jobs %d "
                 "--time-response --no-report --no-animate", EOM_TEST_DATA, sweep, EOM_TEST_OUT,
                 k ? jobs : 1);
        CHECK(run(args, d[k], sizeof d[k]) == 0);
    }
    snprintf(what, sizeof what, "--jobs %d (--sweep %s)", jobs, sweep);
    same_tables(d[0], d[1], what, 1);
}

int main(void)
{
    char cmd[1024], d1[1024], d2[1024], args[2048];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", EOM_TEST_OUT, EOM_TEST_OUT);
    CHECK(system(cmd) == 0);
    snprintf(args, sizeof args, "'%s/bicycle.json' --sweep v=0:0.2:10 --out '%s/out' --jobs 1",
             EOM_TEST_DATA, EOM_TEST_OUT);
    CHECK(run(args, d1, sizeof d1) == 0);
    snprintf(args, sizeof args, "'%s/bicycle.json' --sweep v=0:0.2:10 --out '%s/out' --jobs 2",
             EOM_TEST_DATA, EOM_TEST_OUT);
    CHECK(run(args, d2, sizeof d2) == 0);
    CHECK(d1[0] && d2[0] && strcmp(d1, d2) != 0); /* never the same folder */
    char p1[1200], p2[1200];
    snprintf(p1, sizeof p1, "%s/results.json", d1);
    snprintf(p2, sizeof p2, "%s/results.json", d2);
    char *r1 = test_read_text(p1), *r2 = test_read_text(p2);
    CHECK(r1 && r2);
    if (r1 && r2) {
        CHECK_MSG(strcmp(r1, r2) == 0, "results.json differ between --jobs 1 and --jobs 2");
        char k0[32] = "", k1[32] = "";
        double w = boundary(r1, 0, k0, sizeof k0), c = boundary(r1, 1, k1, sizeof k1);
        CHECK_CLOSE(w, 4.29238253634111, 0, 1e-8);
        CHECK_CLOSE(c, 6.02426201538837, 0, 1e-8);
        CHECK(strcmp(k0, "complex") == 0 && strcmp(k1, "real") == 0);
        CHECK_CONTAINS(r1, "\"sweep\": {\"parameter\": \"v\"");
        CHECK_CONTAINS(r1, "\"hankel_singular_values\"");
    }
    free(r1);
    free(r2);
    /* every table too: --jobs 2 formats them in two threads, at most 32
     * points ahead of the writing (src/cli/point_text.c), and must write
     * the same bytes */
    same_tables(d1, d2, "--jobs 2", 0);
    /* three threads (48 points ahead: the window wraps), the time
     * responses; and more threads than points */
    same_with_jobs("v=0:0.2:10", 3);
    same_with_jobs("v=1,5", 5);
    /* single model: eigenvalue table and files; damped, no marginal root
     * (issue 13, item 3) */
    static const char *const damped[] = {
        "\"sweep\": {\"parameter\": null, \"values\": []}", "\"stability_boundaries\": []",
        "\"unstable_roots\": 0,\n      \"marginal_roots\": 0", "\"marginally_stable\": false",
        NULL};
    snprintf(args, sizeof args, "'%s/smd.json' --out '%s/out'", EOM_TEST_DATA, EOM_TEST_OUT);
    check_results(args, d1, sizeof d1, damped);
    /* undamped (c = 0): the pair +-i sqrt(k/m) is marginal, not unstable */
    static const char *const undamped[] = {
        "\"unstable_roots\": 0,\n      \"marginal_roots\": 2", "\"marginally_stable\": true",
        "\"zeros_infinite\": ", "\"zeros_dropped\": ", NULL};
    snprintf(args, sizeof args, "'%s/smd.json' --set c=0 --out '%s/out' --no-report --no-animate",
             EOM_TEST_DATA, EOM_TEST_OUT);
    check_results(args, d1, sizeof d1, undamped);
    snprintf(p1, sizeof p1, "%s/frequency_response.tsv", d1);
    r1 = test_read_text(p1);
    CHECK(r1 != NULL);
    free(r1);
    /* bad arguments */
    CHECK(run("x.json --sweep v=0:0:1", d1, sizeof d1) == 2);
    CHECK(run("x.json --jobs 0", d1, sizeof d1) == 2);
    snprintf(args, sizeof args, "'%s/smd.json' --sweep nosuch=1,2 --out '%s/out'", EOM_TEST_DATA,
             EOM_TEST_OUT);
    CHECK(run(args, d1, sizeof d1) == 1);
    return test_summary("analysis_cli_run");
}
