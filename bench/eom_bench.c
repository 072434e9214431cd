/* eom-bench: times eom_linearise and eom_linearise + eom_analyse_result.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Usage: eom-bench [--json] [--quick] [--path auto|dense|sparse]
 *                  [--max-analysis-states N] [--max-bodies N] [--threads N]
 *                  [--case NAME] [--peers] [--peers-max-bodies N] [--peers-eps E]
 *
 * Cases: the benchmark bicycle, the full car (tests/data/models), Cook's
 * membrane (triangle_5, 4, 8, 16 elements a side) and chains of 10 ... 1000
 * hinged links.  Each case runs in a child process, so that its peak
 * resident memory (getrusage of the child) is its own.  Per case: states,
 * runs, the median time of one eom_linearise (the system is built once),
 * of one eom_linearise_into reusing the last result, the median time of eom_linearise + eom_analyse_result (all parts), and
 * the peak RSS; then the growth exponent of the chain times (least squares
 * of log t against log N).  --peers times MuJoCo's mjd_transitionFD on the
 * chains as well (bench/peer_mujoco.c) and checks its eigenvalues against
 * libeom's.  docs/performance.md has the figures.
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
#include "match_util.h"
#include "chain_model.h"
#include "cook_model.h"
#include "core/equations.h"
#include "eom/eom.h"
#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "peer_mujoco.h"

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

/* The chain cases' links: length, mass, hinge stiffness (chain_build), and
 * the weights' g (a weight's default, docs/model-format.md), which the
 * MuJoCo peer must match. */
#define CHAIN_L 0.5
#define CHAIN_M 1.0
#define CHAIN_K 1000.0
#define CHAIN_G 9.81

/* What the peer child reports for one chain (mj: MuJoCo). */
typedef struct peer_line {
    int runs, states, ok;
    double median, minimum; /* mjd_transitionFD */
    double eig_rel;         /* largest |lambda_mj - lambda_eom| / |lambda_eom|; < 0: not compared */
    double eig_of_max;      /* largest |lambda_mj - lambda_eom| / max |lambda_eom| */
    double residual;        /* net force at MuJoCo's reference state / spring torque */
} peer_line;

static eomi_path g_path = EOMI_PATH_AUTO;
/* --coordinates: the states every case is linearised in (the library's
 * default unless given; orthonormal ones are EoM's, without the change
 * of states of docs/method.md "Coordinates") */
static int g_coords = EOM_COORDINATES_DEFAULT;
static double g_budget = 1.0;
static int g_max_analysis = 700;

enum { TIME_LINEARISE, TIME_ANALYSIS, TIME_INTO };

/* One timed call: a new result (freed by the caller), or with TIME_INTO
 * *r reused (eom_linearise_into: auto path). */
static int one_call(eom_system *s, int what, eom_result **r)
{
    eom_system_set_coordinates(s, g_coords);
    if (what == TIME_INTO)
        return *r ? eom_linearise_into(s, *r) : eom_linearise(s, r);
    return eomi_linearise_path(s, g_path, r);
}

/* Median and minimum of repeated calls of call(ctx), at least 1 run, up to
 * budget seconds (at least 3 runs when they are quick); after(ctx), when
 * given, runs after each call outside the timing (frees its result). */
static int time_calls(int (*call)(void *), void (*after)(void *), void *ctx, int *runs,
                      double *median, double *minimum)
{
    int cap = 100000, n = 0;
    double *t = malloc(sizeof *t * (size_t)cap);
    double start = now();
    int st = 0;
    while (n < cap && (n < 1 || (n < 3 && now() - start < 10 * g_budget) || now() - start < g_budget)) {
        double t0 = now();
        st = call(ctx);
        t[n++] = now() - t0;
        if (st)
            break;
        if (after)
            after(ctx);
    }
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    *runs = n;
    *median = t[n / 2];
    *minimum = t[0];
    free(t);
    return st;
}

/* One libeom call being timed: the system, what is timed, the result
 * (kept across calls for TIME_INTO) and its state count. */
typedef struct eom_call {
    eom_system *s;
    int what, states;
    eom_result *r;
} eom_call;

static int eom_timed(void *ctx)
{
    eom_call *c = ctx; /* c->r: NULL, or the result to reuse (TIME_INTO) */
    int st = one_call(c->s, c->what, &c->r);
    if (!st && c->what == TIME_ANALYSIS) {
        eom_analysis *an = NULL;
        st = eom_analyse_result(c->r, NULL, &an);
        eom_analysis_free(an);
    }
    if (st)
        fprintf(stderr, "eom-bench: %s\n", eom_errmsg(c->s));
    return st;
}

/* Outside the timing: the state count, and the result freed unless reused. */
static void eom_timed_after(void *ctx)
{
    eom_call *c = ctx;
    c->states = eom_result_dimension(c->r, EOM_DIM_STATES);
    if (c->what != TIME_INTO) {
        eom_result_free(c->r);
        c->r = NULL;
    }
}

static int time_it(eom_system *s, int what, int *states, int *runs, double *median,
                   double *minimum)
{
    eom_call c = {s, what, 0, NULL};
    int st = time_calls(eom_timed, eom_timed_after, &c, runs, median, minimum);
    eom_result_free(c.r);
    if (!st)
        *states = c.states;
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
        return chain_build(n, CHAIN_L, CHAIN_M, CHAIN_K);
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

/* Runs child(name, fd) in a forked process that writes size bytes to fd
 * into out; the child's peak RSS into *rss (bytes).  0 when it did. */
static int run_forked(void (*child)(const char *, int), const char *name, void *out,
                      size_t size, long *rss)
{
    int p[2];
    if (pipe(p))
        return 1;
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        close(p[0]);
        child(name, p[1]);
    }
    close(p[1]);
    memset(out, 0, size);
    ssize_t got = read(p[0], out, size);
    close(p[0]);
    int status = 0;
    struct rusage ru;
    if (pid < 0 || wait4(pid, &status, 0, &ru) < 0 || got != (ssize_t)size)
        return 1;
    *rss = ru.ru_maxrss * 1024L;
    return 0;
}

static int run_case(const char *name, result_line *out)
{
    return run_forked(run_child, name, out, sizeof *out, &out->rss) || !out->ok;
}

/* ---- peers (--peers): the chains in MuJoCo, bench/peer_mujoco.c ---- */

static int g_peer_max_bodies = 640;
static double g_peer_eps = PEER_FD_EPS;

/* The peer must agree with libeom to this (relative, per eigenvalue), and
 * its reference state be at rest to this fraction of the spring torque. */
#define PEER_EIG_TOL 1e-6
#define PEER_REST_TOL 1e-12

static int peer_timed(void *ctx)
{
    peer_chain_transition(ctx, g_peer_eps);
    return 0;
}

/* Matches each eigenvalue of a to the nearest not yet matched one of b
 * (count of each: n); the largest distance relative to the modulus of a's
 * into *own, and relative to the largest modulus of a into *of_max.  0
 * when done. */
static int eigen_disagreement(const double *a, const double *b, int n, double *own,
                              double *of_max)
{
    double *dist = malloc(((size_t)n + 1) * sizeof *dist);
    if (!dist || test_match_nearest(n, a, b, dist, NULL)) {
        free(dist);
        return 1;
    }
    double worst = 0, dmax = 0, amax = 0;
    for (int i = 0; i < n; i++) {
        double dbest = dist[i], mod = hypot(a[2 * i], a[2 * i + 1]);
        worst = fmax(worst, mod > 0 ? dbest / mod : dbest > 0 ? INFINITY : 0);
        dmax = fmax(dmax, dbest);
        amax = fmax(amax, mod);
    }
    free(dist);
    *own = worst;
    *of_max = amax > 0 ? dmax / amax : dmax;
    return 0;
}

/* libeom's eigenvalues of chain n into *eig (2 * count doubles, malloc);
 * returns the count, -1 on failure. */
static int eom_chain_eigenvalues(int n, double **eig)
{
    eom_system *s = chain_build(n, CHAIN_L, CHAIN_M, CHAIN_K);
    eom_result *r = NULL;
    eom_analysis *an = NULL;
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0; /* eigenvalues only */
    int count = -1;
    if (s && !eom_linearise(s, &r) && !eom_analyse_result(r, &o, &an)) {
        count = eom_analysis_eigen_count(an);
        *eig = malloc(sizeof **eig * 2 * (size_t)(count ? count : 1));
        if (*eig)
            memcpy(*eig, eom_analysis_eigenvalues(an), sizeof **eig * 2 * (size_t)count);
        else
            count = -1;
    }
    eom_analysis_free(an);
    eom_result_free(r);
    eom_system_free(s);
    return count;
}

/* The peer's eigenvalues against libeom's (chains up to
 * --max-analysis-states states): 1 with out->eig_rel and eig_of_max set,
 * 0 (and a message) when they cannot be compared. */
static int compare_eigenvalues(peer_chain *c, int n, peer_line *out)
{
    double *mine = NULL, *theirs = malloc(sizeof *theirs * 2 * (size_t)out->states);
    char err[256] = "";
    int count = eom_chain_eigenvalues(n, &mine);
    int got = theirs ? peer_chain_eigenvalues(c, theirs, err, sizeof err) : -1;
    int ok = count == out->states && got == count &&
             !eigen_disagreement(mine, theirs, count, &out->eig_rel, &out->eig_of_max);
    if (!ok) {
        out->eig_rel = -1;
        fprintf(stderr,
                "eom-bench: chain_%d: eigenvalues not compared (libeom %d, MuJoCo %d%s%s)\n", n,
                count, got, *err ? ": " : "", err);
    }
    free(mine);
    free(theirs);
    return ok;
}

/* In the child: builds chain `name` in MuJoCo, times mjd_transitionFD and
 * compares the eigenvalues; writes one peer_line to fd. */
static void run_peer_child(const char *name, int fd)
{
    peer_line r = {0};
    r.eig_rel = -1;
    int n = 0;
    sscanf(name, "chain_%d", &n);
    peer_chain_params p = {n, CHAIN_L, CHAIN_M, CHAIN_K, CHAIN_G};
    char err[1100] = "";
    peer_chain *c = peer_chain_create(&p, err, sizeof err);
    if (c) {
        r.states = peer_chain_states(c);
        r.residual = peer_chain_residual(c);
        time_calls(peer_timed, NULL, c, &r.runs, &r.median, &r.minimum);
        r.ok = r.states > g_max_analysis || compare_eigenvalues(c, n, &r);
    } else
        fprintf(stderr, "eom-bench: %s in MuJoCo: %s\n", name, err);
    peer_chain_free(c);
    if (write(fd, &r, sizeof r) != (ssize_t)sizeof r)
        _exit(1);
    _exit(0);
}

static int run_peer(const char *name, peer_line *out)
{
    long rss;
    return run_forked(run_peer_child, name, out, sizeof *out, &rss) || !out->ok;
}

/* The peer's verdict: its reference state must be an equilibrium and its
 * eigenvalues libeom's (PEER_EIG_TOL); 1 (and a message) when not. */
static int peer_check(const char *name, const peer_line *p, const result_line *r)
{
    int bad = 0;
    if (p->states != r->states) {
        fprintf(stderr, "eom-bench: %s: MuJoCo has %d states, libeom %d\n", name, p->states,
                r->states);
        bad = 1;
    }
    if (!(p->residual <= PEER_REST_TOL)) {
        fprintf(stderr, "eom-bench: %s: MuJoCo's reference state is not at rest (net force "
                        "%.3g of the spring torque)\n", name, p->residual);
        bad = 1;
    }
    if (p->eig_rel >= 0 && !(p->eig_rel <= PEER_EIG_TOL)) {
        fprintf(stderr, "eom-bench: %s: MuJoCo's eigenvalues differ from libeom's by %.3g\n",
                name, p->eig_rel);
        bad = 1;
    }
    return bad;
}

static void print_peer_row(const peer_line *p, const result_line *r)
{
    char agree[96] = "";
    if (p->eig_rel >= 0)
        snprintf(agree, sizeof agree, ", eigenvalues to %.2g (%.2g of the largest)", p->eig_rel,
                 p->eig_of_max);
    printf("  %-10s %7d %6d %11.4g ms   libeom/MuJoCo %.3g%s\n", "MuJoCo FD", p->states,
           p->runs, 1e3 * p->median, r->lin / p->median, agree);
}

static void print_peer_json(const peer_line *p)
{
    if (!p) {
        printf(", \"mujoco_median_s\": null");
        return;
    }
    printf(", \"mujoco_median_s\": %.6e, \"mujoco_min_s\": %.6e, \"mujoco_runs\": %d, "
           "\"mujoco_rest_residual\": %.3e, \"mujoco_eigen_rel_diff\": ",
           p->median, p->minimum, p->runs, p->residual);
    if (p->eig_rel >= 0)
        printf("%.3e, \"mujoco_eigen_diff_of_max\": %.3e", p->eig_rel, p->eig_of_max);
    else
        printf("null, \"mujoco_eigen_diff_of_max\": null");
}

int main(int argc, char **argv)
{
    int json = 0, max_bodies = 1000, threads = 0, peers = 0;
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
        } else if (strcmp(argv[i], "--coordinates") == 0 && i + 1 < argc) {
            const char *c = argv[++i];
            if (strcmp(c, "physical") != 0 && strcmp(c, "orthonormal") != 0) {
                fprintf(stderr, "eom-bench: --coordinates takes physical or orthonormal\n");
                return 2;
            }
            g_coords = strcmp(c, "physical") == 0 ? EOM_COORDINATES_PHYSICAL
                                                  : EOM_COORDINATES_ORTHONORMAL;
        } else if (strcmp(argv[i], "--max-analysis-states") == 0 && i + 1 < argc)
            g_max_analysis = atoi(argv[++i]);
        else if (strcmp(argv[i], "--max-bodies") == 0 && i + 1 < argc)
            max_bodies = atoi(argv[++i]);
        else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
            threads = atoi(argv[++i]);
        else if (strcmp(argv[i], "--case") == 0 && i + 1 < argc)
            only = argv[++i];
        else if (strcmp(argv[i], "--peers") == 0)
            peers = 1;
        else if (strcmp(argv[i], "--peers-max-bodies") == 0 && i + 1 < argc)
            g_peer_max_bodies = atoi(argv[++i]);
        else if (strcmp(argv[i], "--peers-eps") == 0 && i + 1 < argc)
            g_peer_eps = atof(argv[++i]);
        else if (strcmp(argv[i], "--help") == 0) {
            printf("usage: eom-bench [--json] [--quick] [--path auto|dense|sparse]\n"
                   "                 [--coordinates physical|orthonormal]\n"
                   "                 [--max-analysis-states N] [--max-bodies N] [--threads N]\n"
                   "                 [--case NAME] [--peers] [--peers-max-bodies N]\n"
                   "                 [--peers-eps E]\n"
                   "Times eom_linearise and eom_linearise + eom_analyse_result on the bicycle,\n"
                   "the full car, Cook's membrane (4, 8, 16) and chains of 10 ... 1000 links;\n"
                   "prints medians, peak memory and the growth exponent over the chains.\n"
                   "The analysis is not timed above N states (default 700).  --threads sets\n"
                   "OpenBLAS's thread count for this process (default: OpenBLAS's own).\n"
                   "--case runs one case only (for profiling).  --peers also times MuJoCo's\n"
                   "mjd_transitionFD (centred, step E, default 1e-6) on each chain of up to N\n"
                   "bodies (default 640), prints libeom/MuJoCo and checks MuJoCo's eigenvalues\n"
                   "against libeom's (fails above 1e-6); it needs eom-bench built with\n"
                   "libmujoco-dev.  --coordinates: the states of every case (default: the\n"
                   "library's, physical).\n");
            return 0;
        } else if (strcmp(argv[i], "--version") == 0) {
            printf("eom-bench %s\n", eom_version_string());
            return 0;
        } else {
            fprintf(stderr, "eom-bench: unknown option '%s' (try --help)\n", argv[i]);
            return 2;
        }
    }
    if (peers && !peer_mujoco_built()) {
        fprintf(stderr, "eom-bench: --peers: MuJoCo was not found at build time "
                        "(install libmujoco-dev and configure again)\n");
        return 2;
    }
    if (threads > 0)
        openblas_set_num_threads(threads);
    const char *names[] = {"bicycle", "full_car", "cook_4", "cook_8", "cook_16", "chain_10",
                           "chain_40", "chain_160", "chain_640", "chain_1000"};
    const int nbodies[] = {4, 0, 25, 81, 289, 10, 40, 160, 640, 1000};
    int nc = (int)(sizeof names / sizeof names[0]);
    result_line res[16];
    peer_line peer[16];
    int done[16] = {0}, peered[16] = {0}, fail = 0, header = 0;
    for (int i = 0; i < nc; i++) {
        if (nbodies[i] > max_bodies || (only && strcmp(only, names[i]) != 0))
            continue;
        if (run_case(names[i], &res[i])) {
            fprintf(stderr, "eom-bench: case %s failed\n", names[i]);
            fail = 1;
            continue;
        }
        done[i] = 1;
        int is_chain = strncmp(names[i], "chain_", 6) == 0;
        if (peers && is_chain && nbodies[i] <= g_peer_max_bodies) {
            if (run_peer(names[i], &peer[i])) {
                fprintf(stderr, "eom-bench: case %s in MuJoCo failed\n", names[i]);
                fail = 1;
            } else {
                peered[i] = 1;
                fail |= peer_check(names[i], &peer[i], &res[i]);
            }
        }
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
            if (peered[i])
                print_peer_row(&peer[i], &res[i]);
            else if (peers && is_chain)
                printf("  %-10s (not timed above %d bodies: --peers-max-bodies)\n", "MuJoCo FD",
                       g_peer_max_bodies);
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
        printf("{\"path\": \"%s\", \"coordinates\": \"%s\", ",
               g_path == EOMI_PATH_DENSE ? "dense" : g_path == EOMI_PATH_SPARSE ? "sparse" : "auto",
               g_coords == EOM_COORDINATES_PHYSICAL ? "physical" : "orthonormal");
        if (peers)
            printf("\"mujoco_version\": %d, \"mujoco_fd_eps\": %g, ", peer_mujoco_version(),
                   g_peer_eps);
        printf("\"cases\": [");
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
            printf(", \"peak_rss_bytes\": %ld", res[i].rss);
            if (peers && strncmp(names[i], "chain_", 6) == 0)
                print_peer_json(peered[i] ? &peer[i] : NULL);
            printf("}");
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
