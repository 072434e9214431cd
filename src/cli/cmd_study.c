/* eom study: a design study (a grid, CSV samples or a Latin hypercube of
 * parameter values) computed on threads, or on MPI ranks (study_mpi.c),
 * into one HDF5 file (docs/study.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/threads.h"
#include "cli.h"
#include "study_cli.h"

static const char usage_text[] =
    "usage: eom study MODEL.json [--set NAME=VALUE]... --out FILE.h5\n"
    "       (--grid NAME=FIRST:STEP:LAST | --grid NAME=V1,V2,...)... | --samples FILE.csv |\n"
    "       (--random NAME=LO:HI)... --count N [--seed S]\n"
    "       [--freq W1,W2,...] [--jobs N] [--chunk N] [--resume] [--force] [--quiet] [--lenient]\n";

static const char help_text[] =
    "\n"
    "Linearises and analyses MODEL.json at every point of a design and stores,\n"
    "per point, the parameter values, the eigenvalues, the number of unstable\n"
    "roots, the largest real part, the smallest damping ratio, the steady-state\n"
    "gains, G(jw) at the --freq frequencies and a status, in one HDF5 file.\n"
    "A point that fails is recorded and the study goes on.  Under mpirun the\n"
    "points are shared among the ranks; the file is the same.\n"
    "\n"
    "  --grid NAME=FIRST:STEP:LAST, --grid NAME=V1,V2,...\n"
    "                     a grid axis (repeatable: the Cartesian product)\n"
    "  --samples FILE.csv a header of parameter names, one design a row\n"
    "  --random NAME=LO:HI  a uniform parameter (repeatable), with\n"
    "  --count N --seed S N Latin-hypercube designs, reproducible from S (0)\n"
    "  --freq W1,W2,...   frequencies (rad/s) of the stored frequency responses\n"
    "  --out FILE.h5      the study's file (FILE.h5.part while it runs)\n"
    "  --jobs N           threads (per MPI rank); the results are the same\n"
    "  --chunk N          points per chunk (default 1024)\n"
    "  --resume           continue FILE.h5.part made by the same study\n"
    "  --force            replace an existing FILE.h5 or FILE.h5.part\n"
    "  --set NAME=VALUE   fixed override (repeatable)\n"
    "  --quiet            no summary\n"
    "  --lenient          unknown fields, keys and item types are warnings, not errors\n"
    "\n"
    "Exit status: 0 success, 1 the study could not be set up, run or written,\n"
    "2 wrong arguments.\n";

static int usage_error(const char *fmt, const char *arg)
{
    static const eomcli_args study_args = {.command = "study", .usage_text = usage_text};
    return eomcli_usage_error(&study_args, fmt, arg);
}

/* ---- arguments ---- */

static int whole_number(const char *s, long long lo, long long hi, long long *out)
{
    char *e;
    long long v = strtoll(s, &e, 10);
    if (!s[0] || *e || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

static int take_list(const char ***list, int *n, const char *value)
{
    const char **more = realloc(*list, (size_t)(*n + 1) * sizeof *more);
    if (!more)
        return usage_error("%s", "out of memory");
    *list = more;
    more[(*n)++] = value;
    return EOMCLI_OK;
}

static int take_number(const char *name, const char *value, long long lo, long long hi,
                       long long *out)
{
    if (whole_number(value, lo, hi, out) == 0)
        return EOMCLI_OK;
    fprintf(stderr, "eom study: %s %s: expected a whole number from %lld to %lld\n", name, value, lo, hi);
    fputs(usage_text, stderr);
    return EOMCLI_USAGE;
}

/* One option with a value ("--NAME VALUE" or "--NAME=VALUE"). */
static int take_valued(study_options *o, const char *name, const char *value)
{
    long long n;
    int st;
    if (!strcmp(name, "--grid"))
        return take_list(&o->grids, &o->ngrids, value);
    if (!strcmp(name, "--random"))
        return take_list(&o->randoms, &o->nrandoms, value);
    if (!strcmp(name, "--samples"))
        return o->samples = value, EOMCLI_OK;
    if (!strcmp(name, "--freq"))
        return o->freq = value, EOMCLI_OK;
    if (!strcmp(name, "--out"))
        return value[0] ? (o->out = value, EOMCLI_OK) : usage_error("%s", "--out needs a file");
    if (!strcmp(name, "--count"))
        return (st = take_number(name, value, 1, 1LL << 50, &n)) ? st : (o->count = n, EOMCLI_OK);
    if (!strcmp(name, "--seed"))
        return (st = take_number(name, value, 0, (long long)(~0ULL >> 1), &n)) ? st
                                                                      : (o->seed = (uint64_t)n, EOMCLI_OK);
    if (!strcmp(name, "--jobs"))
        return (st = take_number(name, value, 1, EOMB_THREADS_MAX, &n)) ? st : (o->jobs = (int)n, EOMCLI_OK);
    if (!strcmp(name, "--chunk"))
        return (st = take_number(name, value, 1, 1 << 20, &n)) ? st : (o->chunk = (int)n, EOMCLI_OK);
    return -1;
}

static const char *const valued[] = {"--grid", "--random", "--samples", "--freq", "--out",
                                     "--count", "--seed", "--jobs", "--chunk"};

/* 1 and the option's name length when arg is one of the valued options. */
static int valued_option(const char *arg, size_t *len)
{
    for (size_t i = 0; i < sizeof valued / sizeof *valued; i++) {
        size_t n = strlen(valued[i]);
        if (!strncmp(arg, valued[i], n) && (arg[n] == '\0' || arg[n] == '=')) {
            *len = n;
            return 1;
        }
    }
    return 0;
}

static int take_flag(study_options *o, const char *a)
{
    int *flag = !strcmp(a, "--resume") ? &o->resume : !strcmp(a, "--force") ? &o->force
              : !strcmp(a, "--quiet") ? &o->quiet : NULL;
    if (!flag)
        return usage_error("unknown option '%s'", a);
    *flag = 1;
    return EOMCLI_OK;
}

/* Every --set a number: an expression needs the model's parameters, which
 * a study varies per point; said before the model is read. */
static int numbers_only(const eomcli_args *a)
{
    for (int i = 0; i < a->nsets; i++)
        if (!a->sets[i].is_number) {
            char arg[256];
            snprintf(arg, sizeof arg, "%s=%s", a->sets[i].name, a->sets[i].text);
            return usage_error("--set %s: a study takes a number", arg);
        }
    return EOMCLI_OK;
}

/* EOMCLI_OK, EOMCLI_USAGE, EOMCLI_FAILED, or -1 when --help was shown. */
static int parse_args(int argc, char **argv, study_options *o)
{
    int st = eomcli_args_init(&o->base, "study", usage_text, help_text, argc);
    o->jobs = 1;
    for (int i = 1; i < argc && !st; i++) {
        const char *a = argv[i];
        size_t len;
        int taken = eomcli_take_arg(&o->base, argc, argv, &i);
        if (taken == 1)
            continue;
        if (taken != 0)
            return taken;
        if (!valued_option(a, &len)) {
            st = take_flag(o, a);
            continue;
        }
        char name[16];
        snprintf(name, sizeof name, "%.*s", (int)len, a);
        if (a[len] == '\0' && i + 1 >= argc)
            return usage_error("%s needs a value", name);
        st = take_valued(o, name, a[len] == '=' ? a + len + 1 : argv[++i]);
    }
    if (!st)
        st = eomcli_args_done(&o->base);
    if (!st && !o->out)
        st = usage_error("%s", "--out FILE.h5 is required");
    if (!st && o->count && !o->nrandoms)
        st = usage_error("%s", "--count goes with --random");
    if (!st)
        st = numbers_only(&o->base);
    return st;
}

static char *joined_command(int argc, char **argv)
{
    size_t n = strlen("eom") + 1;
    for (int i = 0; i < argc; i++)
        n += strlen(argv[i]) + 1;
    char *s = malloc(n);
    if (!s)
        return NULL;
    strcpy(s, "eom");
    for (int i = 0; i < argc; i++) {
        strcat(s, " ");
        strcat(s, argv[i]);
    }
    return s;
}

/* ---- the study from the options ---- */

static int add_randoms(eom_study *st, const study_options *o)
{
    int status = EOM_OK;
    for (int i = 0; i < o->nrandoms && !status; i++) {
        const char *spec = o->randoms[i], *eq = strchr(spec, '='), *colon = eq ? strchr(eq, ':') : NULL;
        char name[256], *end1, *end2;
        double lo = colon ? strtod(eq + 1, &end1) : NAN, hi = colon ? strtod(colon + 1, &end2) : NAN;
        if (!colon || end1 != colon || *end2 || eq == spec) {
            fprintf(stderr, "eom study: --random %s: expected NAME=LO:HI\n", spec);
            return EOM_ERR_INVALID_VALUE;
        }
        snprintf(name, sizeof name, "%.*s", (int)(eq - spec), spec);
        status = eom_study_add_random(st, name, lo, hi);
    }
    return status ? status : (o->nrandoms ? eom_study_set_random(st, o->count, o->seed) : EOM_OK);
}

static int set_frequencies(eom_study *st, const char *list)
{
    int n = 1, status;
    for (const char *p = list; *p; p++)
        n += *p == ',';
    double *w = malloc((size_t)n * sizeof *w);
    if (!w)
        return EOM_ERR_NOMEM;
    const char *s = list;
    for (int k = 0; k < n; k++) {
        char *e;
        w[k] = strtod(s, &e);
        if (e == s || (*e && *e != ',')) {
            free(w);
            fprintf(stderr, "eom study: --freq %s: expected numbers W1,W2,... (rad/s)\n", list);
            return EOM_ERR_INVALID_VALUE;
        }
        s = e + 1;
    }
    status = eom_study_set_frequencies(st, n, w);
    free(w);
    return status;
}

/* Creates and prepares the study; reports and returns EOMCLI_FAILED. */
static int make_study(const study_options *o, eom_study **out)
{
    char msg[1024];
    /* eigenvalues and responses do not depend on the coordinates */
    int status = eom_study_create(o->base.model, o->base.flags, out, msg, sizeof msg);
    if (status) {
        eomcli_report(o->base.model, status, msg);
        return EOMCLI_FAILED;
    }
    eom_study *st = *out;
    for (int i = 0; i < o->base.nsets && !status; i++)
        status = eom_study_set(st, o->base.sets[i].name, o->base.sets[i].value);
    for (int i = 0; i < o->ngrids && !status; i++)
        status = eom_study_add_grid_text(st, o->grids[i]);
    if (!status && o->samples)
        status = eom_study_load_samples(st, o->samples);
    if (!status)
        status = add_randoms(st, o);
    if (!status && o->freq)
        status = set_frequencies(st, o->freq);
    if (!status && o->chunk)
        status = eom_study_set_chunk_size(st, o->chunk);
    if (!status)
        status = eom_study_prepare(st);
    if (!status)
        return EOMCLI_OK;
    if (eom_study_errmsg(st)[0])
        eomcli_report(o->base.model, status, eom_study_errmsg(st));
    eom_study_free(st);
    *out = NULL;
    return EOMCLI_FAILED;
}

/* ---- the summary ---- */

static void print_map(const eom_study *st, const eom_study_file *f)
{
    int rows, cols, n0, n1;
    const signed char *map = eom_study_file_map(f, &rows, &cols);
    const double *a0 = eom_study_grid_axis(st, 0, &n0), *a1 = eom_study_grid_axis(st, 1, &n1);
    if (!map || rows > 200 || cols > 120)
        return;
    printf("stability map: rows %s (%.6g to %.6g), columns %s (%.6g to %.6g);\n"
           "'.' stable, 'x' unstable, '!' failed\n",
           eom_study_parameter_name(st, 0), a0[0], a0[n0 - 1], eom_study_parameter_name(st, 1),
           a1[0], a1[n1 - 1]);
    for (int i = 0; i < rows; i++) {
        printf("%12.6g  ", a0[i]);
        for (int j = 0; j < cols; j++)
            putchar(map[i * cols + j] > 0 ? '.' : map[i * cols + j] == 0 ? 'x' : '!');
        putchar('\n');
    }
}

static void print_summary(const eom_study *st, const eom_study_file *f, const char *out)
{
    eom_study_summary s;
    if (eom_study_file_summary(f, &s))
        return;
    double all = s.points > 0 ? (double)s.points : 1.0;
    printf("study %s: %lld points over", eom_study_id(st), (long long)s.points);
    for (int j = 0; j < eom_study_dimension(st, EOM_STUDY_PARAMETERS); j++)
        printf(" %s", eom_study_parameter_name(st, j));
    printf("\nstable %lld (%.1f%%), unstable %lld (%.1f%%), failed %lld\n", (long long)s.stable,
           100.0 * (double)s.stable / all, (long long)s.unstable, 100.0 * (double)s.unstable / all,
           (long long)s.failed);
    print_map(st, f);
    printf("results: %s\n", out);
}

static void progress(void *user, int64_t done, int64_t total)
{
    (void)user;
    fprintf(stderr, "\reom study: %lld/%lld chunks", (long long)done, (long long)total);
    if (done == total)
        fputc('\n', stderr);
    fflush(stderr);
}

/* ---- running ---- */

int eomcli_study_open(const study_options *o, const eom_study *st, eom_study_file **f)
{
    char msg[1024];
    int flags = (o->resume ? EOM_STUDY_RESUME : 0) | (o->force ? EOM_STUDY_FORCE : 0);
    int status = eom_study_file_open(st, o->out, flags, o->command, f, msg, sizeof msg);
    if (status) {
        fprintf(stderr, "eom: %s\n", msg);
        return EOMCLI_FAILED;
    }
    return EOMCLI_OK;
}

int eomcli_study_finish(const study_options *o, const eom_study *st, eom_study_file *f)
{
    if (eom_study_file_finish(f)) {
        fprintf(stderr, "eom: %s\n", eom_study_file_errmsg(f));
        return EOMCLI_FAILED;
    }
    if (!o->quiet)
        print_summary(st, f, o->out);
    return EOMCLI_OK;
}

static int run_threads(const study_options *o, const eom_study *st)
{
    eom_study_file *f = NULL;
    int rc = eomcli_study_open(o, st, &f);
    if (rc)
        return rc;
    eom_study_run_options ro;
    eom_study_run_options_init(&ro);
    ro.jobs = o->jobs;
    if (!o->quiet && isatty(STDERR_FILENO))
        ro.progress = progress;
    if (eom_study_run(st, f, &ro)) {
        fprintf(stderr, "eom: %s\n", eom_study_file_errmsg(f));
        rc = EOMCLI_FAILED;
    }
    if (!rc)
        rc = eomcli_study_finish(o, st, f);
    eom_study_file_close(f);
    return rc;
}

static void free_options(study_options *o)
{
    eomcli_args_free(&o->base);
    free(o->grids);
    free(o->randoms);
    free(o->command);
}

int eomcli_cmd_study(int argc, char **argv)
{
    study_options o;
    memset(&o, 0, sizeof o);
    int rc = parse_args(argc, argv, &o);
    if (rc == 0 && !(o.command = joined_command(argc, argv)))
        rc = EOMCLI_FAILED;
    if (rc) {
        free_options(&o);
        return rc < 0 ? EOMCLI_OK : rc;
    }
    eomcli_single_threaded_blas(); /* a study parallelises over its points */
    eom_study *st = NULL;
    int ranks = eomcli_study_mpi_size();
    if (ranks < 1)
        rc = EOMCLI_FAILED;
    else if (ranks > 1)
        rc = eomcli_study_mpi(&o, make_study);
    else if ((rc = make_study(&o, &st)) == EOMCLI_OK)
        rc = run_threads(&o, st);
    eom_study_free(st);
    free_options(&o);
    return rc;
}
