/* eom-bench: times eom_linearise on the benchmark bicycle and on chains.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Usage: eom-bench [--json] [--quick]
 * Prints, per case, the number of states, the number of runs and the median
 * and minimum wall time of one eom_linearise (the system is built once).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bicycle_model.h"
#include "chain_model.h"
#include "eom/eom.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct bench_case {
    const char *name;
    int states, runs;
    double median, min;
} bench_case;

/* Repeats linearise until about budget seconds or max_runs. */
static int time_case(const char *name, eom_system *s, double budget, int max_runs, bench_case *out)
{
    double *t = malloc(sizeof(double) * (size_t)max_runs);
    int runs = 0, states = 0;
    double start = now();
    while (runs < max_runs && (runs < 3 || now() - start < budget)) {
        eom_result *r = NULL;
        double t0 = now();
        int st = eom_linearise(s, &r);
        t[runs++] = now() - t0;
        if (st) {
            fprintf(stderr, "eom-bench: %s: %s\n", name, eom_errmsg(s));
            free(t);
            return 1;
        }
        states = eom_result_dimension(r, EOM_DIM_STATES);
        eom_result_free(r);
    }
    qsort(t, (size_t)runs, sizeof *t, cmp_double);
    *out = (bench_case){name, states, runs, t[runs / 2], t[0]};
    free(t);
    return 0;
}

int main(int argc, char **argv)
{
    int json = 0;
    double budget = 1.0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--json") == 0)
            json = 1;
        else if (strcmp(argv[i], "--quick") == 0)
            budget = 0.1;
        else if (strcmp(argv[i], "--help") == 0) {
            printf("usage: eom-bench [--json] [--quick]\n"
                   "Times eom_linearise on the benchmark bicycle and on chains of 10, 40\n"
                   "and 160 hinged links; prints median and minimum times.\n");
            return 0;
        } else if (strcmp(argv[i], "--version") == 0) {
            printf("eom-bench %s\n", eom_version_string());
            return 0;
        } else {
            fprintf(stderr, "eom-bench: unknown option '%s' (try --help)\n", argv[i]);
            return 2;
        }
    }
    bench_case cases[8];
    int nc = 0, fail = 0;
    eom_system *s = bicycle_build(5.0);
    fail |= time_case("bicycle", s, budget, 100000, &cases[nc++]);
    eom_system_free(s);
    const int sizes[] = {10, 40, 160};
    static char names[3][16];
    for (int i = 0; i < 3; i++) {
        snprintf(names[i], sizeof names[i], "chain_%d", sizes[i]);
        s = chain_build(sizes[i], 0.5, 1.0, 1000.0);
        fail |= time_case(names[i], s, budget, 1000, &cases[nc++]);
        eom_system_free(s);
    }
    if (fail)
        return 1;
    if (json) {
        printf("{\"cases\": [");
        for (int i = 0; i < nc; i++)
            printf("%s{\"name\": \"%s\", \"states\": %d, \"runs\": %d, "
                   "\"linearise_median_s\": %.6e, \"linearise_min_s\": %.6e}",
                   i ? ", " : "", cases[i].name, cases[i].states, cases[i].runs,
                   cases[i].median, cases[i].min);
        printf("]}\n");
    } else {
        printf("%-12s %8s %8s %14s %14s\n", "case", "states", "runs", "median", "min");
        for (int i = 0; i < nc; i++)
            printf("%-12s %8d %8d %12.3f us %12.3f us\n", cases[i].name, cases[i].states,
                   cases[i].runs, 1e6 * cases[i].median, 1e6 * cases[i].min);
    }
    return 0;
}
