/* eom-bench: times eom_linearise and eom_linearise + eom_analyse_result.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Usage: eom-bench [--json] [--quick] [--path auto|dense|sparse]
 *                  [--max-analysis-states N] [--max-bodies N] [--threads N]
 *                  [--case NAME]
 *
 * Cases: the benchmark bicycle, the full car (tests/data/models), Cook's
 * membrane (triangle_5, 4, 8, 16 elements a side) and chains of 10 ... 1000
 * hinged links.  Each case runs in a child process, so that its peak
 * resident memory (getrusage of the child) is its own.  Per case: states,
 * runs, the median time of one eom_linearise (the system is built once),
 * of one eom_linearise_into reusing the last result, the median time of eom_linearise + eom_analyse_result (all parts), and
 * the peak RSS; then the growth exponent of the chain times (least squares
 * of log t against log N).  docs/performance.md has the figures.
 */
#define _DEFAULT_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bicycle_model.h"
#include "chain_model.h"
#include "cook_model.h"
#include "core/equations.h"
#include "eom/eom.h"
#include "eom/eom_analysis.h"
#include "eom/eom_json.h"

#ifndef EOM_BENCH_DATA
#define EOM_BENCH_DATA "tests/data"
#endif

void openblas_set_num_threads(int); /* OpenBLAS; the bench may set it, the library never does */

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

typedef struct result_line {
    int states, runs, aruns, nbody;
    double lin, amed; /* medians; amed < 0: not timed */
    double lin_min;   /* fastest linearise */
    double into;      /* median of eom_linearise_into, the result reused */
    long rss;         /* bytes */
    int ok;
} result_line;

static eomi_path g_path = EOMI_PATH_AUTO;
static double g_budget = 1.0;
static int g_max_analysis = 700;

enum { TIME_LINEARISE, TIME_ANALYSIS, TIME_INTO };

/* One timed call: a new result (freed by the caller), or with TIME_INTO
 * *r reused (eom_linearise_into: auto path). */
static int one_call(eom_system *s, int what, eom_result **r)
{
    if (what == TIME_INTO)
        return *r ? eom_linearise_into(s, *r) : eom_linearise(s, r);
    return eomi_linearise_path(s, g_path, r);
}

/* Median of repeated calls, at least 1 run, up to budget seconds (at
 * least 3 runs when they are quick). */
static int time_it(eom_system *s, int what, int *states, int *runs, double *median,
                   double *minimum)
{
    int cap = 100000, n = 0, analyse = what == TIME_ANALYSIS;
    double *t = malloc(sizeof *t * (size_t)cap);
    double start = now();
    int st = 0;
    eom_result *kept = NULL;
    while (n < cap && (n < 1 || (n < 3 && now() - start < 10 * g_budget) || now() - start < g_budget)) {
        eom_result *r = what == TIME_INTO ? kept : NULL;
        double t0 = now();
        st = one_call(s, what, &r);
        if (!st && analyse) {
            eom_analysis *an = NULL;
            st = eom_analyse_result(r, NULL, &an);
            eom_analysis_free(an);
        }
        t[n++] = now() - t0;
        if (st) {
            fprintf(stderr, "eom-bench: %s\n", eom_errmsg(s));
            eom_result_free(r);
            break;
        }
        *states = eom_result_dimension(r, EOM_DIM_STATES);
        if (what == TIME_INTO)
            kept = r;
        else
            eom_result_free(r);
    }
    eom_result_free(kept);
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    *runs = n;
    *median = t[n / 2];
    *minimum = t[0];
    free(t);
    return st;
}

static eom_system *build_case(const char *name)
{
    int n;
    if (strcmp(name, "bicycle") == 0)
        return bicycle_build(5.0);
    if (strcmp(name, "full_car") == 0) {
        const char *dir = getenv("EOM_TEST_DATA") ? getenv("EOM_TEST_DATA") : EOM_BENCH_DATA;
        char path[4096];
        snprintf(path, sizeof path, "%s/models/full_car.json", dir);
        eom_json_model *jm = eom_json_model_create();
        eom_system *s = NULL;
        if (eom_json_model_load_file(jm, path, 0) || eom_json_model_build(jm, &s))
            fprintf(stderr, "eom-bench: %s\n", eom_json_errmsg(jm));
        eom_json_model_free(jm);
        return s;
    }
    if (sscanf(name, "cook_%d", &n) == 1)
        return cook_build(n, 5);
    if (sscanf(name, "chain_%d", &n) == 1)
        return chain_build(n, 0.5, 1.0, 1000.0);
    return NULL;
}

/* In the child: times the case and writes one result_line to fd. */
static void run_child(const char *name, int fd)
{
    result_line r;
    memset(&r, 0, sizeof r);
    r.amed = -1;
    eom_system *s = build_case(name);
    double amin, imin;
    int iruns;
    if (s && !time_it(s, TIME_LINEARISE, &r.states, &r.runs, &r.lin, &r.lin_min) &&
        !time_it(s, TIME_INTO, &r.states, &iruns, &r.into, &imin)) {
        r.ok = 1;
        if (r.states <= g_max_analysis &&
            time_it(s, TIME_ANALYSIS, &r.states, &r.aruns, &r.amed, &amin))
            r.ok = 0;
    }
    eom_system_free(s);
    if (write(fd, &r, sizeof r) != (ssize_t)sizeof r)
        _exit(1);
    _exit(0);
}

static int run_case(const char *name, result_line *out)
{
    int p[2];
    if (pipe(p))
        return 1;
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        close(p[0]);
        run_child(name, p[1]);
    }
    close(p[1]);
    memset(out, 0, sizeof *out);
    ssize_t got = read(p[0], out, sizeof *out);
    close(p[0]);
    int status = 0;
    struct rusage ru;
    if (pid < 0 || wait4(pid, &status, 0, &ru) < 0 || got != (ssize_t)sizeof *out || !out->ok)
        return 1;
    out->rss = ru.ru_maxrss * 1024L;
    return 0;
}

int main(int argc, char **argv)
{
    int json = 0, max_bodies = 1000, threads = 0;
    const char *only = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--json") == 0)
            json = 1;
        else if (strcmp(argv[i], "--quick") == 0)
            g_budget = 0.1;
        else if (strcmp(argv[i], "--path") == 0 && i + 1 < argc) {
            const char *p = argv[++i];
            g_path = strcmp(p, "dense") == 0 ? EOMI_PATH_DENSE
                     : strcmp(p, "sparse") == 0 ? EOMI_PATH_SPARSE : EOMI_PATH_AUTO;
        } else if (strcmp(argv[i], "--max-analysis-states") == 0 && i + 1 < argc)
            g_max_analysis = atoi(argv[++i]);
        else if (strcmp(argv[i], "--max-bodies") == 0 && i + 1 < argc)
            max_bodies = atoi(argv[++i]);
        else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
            threads = atoi(argv[++i]);
        else if (strcmp(argv[i], "--case") == 0 && i + 1 < argc)
            only = argv[++i];
        else if (strcmp(argv[i], "--help") == 0) {
            printf("usage: eom-bench [--json] [--quick] [--path auto|dense|sparse]\n"
                   "                 [--max-analysis-states N] [--max-bodies N] [--threads N]\n"
                   "                 [--case NAME]\n"
                   "Times eom_linearise and eom_linearise + eom_analyse_result on the bicycle,\n"
                   "the full car, Cook's membrane (4, 8, 16) and chains of 10 ... 1000 links;\n"
                   "prints medians, peak memory and the growth exponent over the chains.\n"
                   "The analysis is not timed above N states (default 700).  --threads sets\n"
                   "OpenBLAS's thread count for this process (default: OpenBLAS's own).\n"
                   "--case runs one case only (for profiling).\n");
            return 0;
        } else if (strcmp(argv[i], "--version") == 0) {
            printf("eom-bench %s\n", eom_version_string());
            return 0;
        } else {
            fprintf(stderr, "eom-bench: unknown option '%s' (try --help)\n", argv[i]);
            return 2;
        }
    }
    if (threads > 0)
        openblas_set_num_threads(threads);
    const char *names[] = {"bicycle", "full_car", "cook_4", "cook_8", "cook_16", "chain_10",
                           "chain_40", "chain_160", "chain_640", "chain_1000"};
    const int nbodies[] = {4, 0, 25, 81, 289, 10, 40, 160, 640, 1000};
    int nc = (int)(sizeof names / sizeof names[0]);
    result_line res[16];
    int done[16] = {0}, fail = 0, header = 0;
    for (int i = 0; i < nc; i++) {
        if (nbodies[i] > max_bodies || (only && strcmp(only, names[i]) != 0))
            continue;
        if (run_case(names[i], &res[i])) {
            fprintf(stderr, "eom-bench: case %s failed\n", names[i]);
            fail = 1;
            continue;
        }
        done[i] = 1;
        if (!json) {
            if (!header++)
                printf("%-12s %7s %6s %14s %14s %16s %10s\n", "case", "states", "runs",
                       "linearise", "reused", "lin.+analysis", "peak RSS");
            char an[32] = "-";
            if (res[i].amed >= 0)
                snprintf(an, sizeof an, "%.4g ms", 1e3 * res[i].amed);
            printf("%-12s %7d %6d %11.4g ms %11.4g ms %16s %7.1f MiB\n", names[i],
                   res[i].states, res[i].runs, 1e3 * res[i].lin, 1e3 * res[i].into, an,
                   res[i].rss / 1048576.0);
        }
    }
    /* growth exponent of the linearise time over the chains */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int k = 0;
    for (int i = 0; i < nc; i++)
        if (done[i] && strncmp(names[i], "chain_", 6) == 0) {
            double x = log(nbodies[i]), y = log(res[i].lin);
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            k++;
        }
    double slope = k >= 2 ? (k * sxy - sx * sy) / (k * sxx - sx * sx) : NAN;
    if (json) {
        printf("{\"path\": \"%s\", \"cases\": [",
               g_path == EOMI_PATH_DENSE ? "dense" : g_path == EOMI_PATH_SPARSE ? "sparse" : "auto");
        int first = 1;
        for (int i = 0; i < nc; i++) {
            if (!done[i])
                continue;
            printf("%s{\"name\": \"%s\", \"states\": %d, \"runs\": %d, \"linearise_median_s\": %.6e, "
                   "\"linearise_min_s\": %.6e, \"linearise_into_median_s\": %.6e, "
                   "\"analysis_median_s\": ",
                   first ? "" : ", ", names[i], res[i].states, res[i].runs, res[i].lin,
                   res[i].lin_min, res[i].into);
            if (res[i].amed >= 0)
                printf("%.6e", res[i].amed);
            else
                printf("null");
            printf(", \"peak_rss_bytes\": %ld}", res[i].rss);
            first = 0;
        }
        printf("], \"chain_growth_exponent\": ");
        if (isnan(slope))
            printf("null}\n");
        else
            printf("%.3f}\n", slope);
    } else if (k >= 2)
        printf("growth exponent of linearise over the chains: %.2f\n", slope);
    return fail;
}
