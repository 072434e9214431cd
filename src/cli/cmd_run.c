/* eom run: linearise and analyse a model (or a sweep of one parameter) and
 * write the results into a new folder (docs/results-json.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _GNU_SOURCE /* renameat2 (RENAME_NOREPLACE) */

#include <errno.h>
#include <fcntl.h> /* AT_FDCWD */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "base/threads.h"
#include "cli.h"
#include "report_hook.h"
#include "vrml_hook.h"
#include "eom/eom_analysis.h"

static const char usage_text[] =
    "usage: eom run MODEL.json [--set NAME=VALUE]... [--sweep NAME=FIRST:STEP:LAST |\n"
    "       --sweep NAME=V1,V2,...] [--out DIR] [--jobs N] [--quiet] [--no-report] [--pdf]\n"
    "       [--no-animate] [--animate-at NAME=VALUE] [--time-response] [--lenient]\n"
    "       [--coordinates physical|orthonormal]\n";

static const char help_text[] =
    "\n"
    "Linearises MODEL.json, analyses it (eigenvalues, modes, zeros, gains,\n"
    "Hankel singular values, frequency and time responses) and writes the\n"
    "results into a new folder DIR/YYYY-MM-DD/HH-MM-SS (DIR: output), never\n"
    "overwriting one: results.json, the state space of every point and plain\n"
    "data tables.  With --sweep, every value of the parameter is analysed and\n"
    "the stability boundaries between them are found.\n"
    "\n"
    "MODEL.json '-' reads the model from standard input.\n"
    "\n"
    "  --set NAME=VALUE   override parameter NAME (repeatable); VALUE is a number\n"
    "                     or an expression of the model format (2*pi, m/2)\n"
    "  --sweep NAME=FIRST:STEP:LAST, --sweep NAME=V1,V2,...\n"
    "                     analyse every value of parameter NAME\n"
    "  --out DIR          where the dated folder is made (default: output)\n"
    "  --jobs N           analyse the sweep in N threads (same results)\n"
    "  --quiet            print nothing but errors\n"
    "  --no-report        no report.tex (the LaTeX report, compiled to report.pdf\n"
    "                     when pdflatex is on the PATH; --quiet also skips it;\n"
    "                     --noreport is the old spelling)\n"
    "  --pdf              a missing or failing pdflatex is an error\n"
    "  --no-animate       no VRML animations (vrml/system.wrl and vrml/mode_NN.wrl;\n"
    "                     --quiet also skips them; --noanimate is the old spelling)\n"
    "  --animate-at NAME=VALUE  animate the sweep point nearest VALUE (default:\n"
    "                     the point nearest the first stability boundary, else\n"
    "                     the middle one)\n"
    "  --time-response    also write time_response.tsv (impulse and step)\n"
    "  --lenient          unknown fields, keys and item types are warnings, not errors\n"
    "  --coordinates orthonormal  the orthonormal states of EoM, q1 .., w1 ..,\n"
    "                     instead of the named physical ones (coordinate items,\n"
    "                     body motions, their rates: the default)\n"
    "  --help             show this text\n"
    "\n"
    "Environment: EOM_PDFLATEX_TIMEOUT, the time limit of one pdflatex pass in\n"
    "seconds (default 300); a pass that takes longer is stopped and the report\n"
    "left as report.tex.\n"
    "\n"
    "Exit status: 0 success, 1 the model could not be loaded, linearised or\n"
    "analysed, or the results not written, 2 wrong arguments.\n";

typedef struct options {
    eomcli_args base; /* model, --set, --lenient */
    const char *out;
    int quiet, jobs, noreport, pdf, noanimate, time_response;
    const char *animate_at; /* NAME=VALUE, or NULL */
    char *sweep_name;
    double *values;
    int nvalues;
} options;

static int usage_error(const char *fmt, const char *arg)
{
    static const eomcli_args run_args = {.command = "run", .usage_text = usage_text};
    return eomcli_usage_error(&run_args, fmt, arg);
}

static int parse_sweep(options *o, const char *arg)
{
    const char *eq = strchr(arg, '=');
    if (o->sweep_name)
        return usage_error("%s", "only one --sweep");
    if (!eq || eq == arg || !eq[1])
        return usage_error("--sweep %s: expected NAME=FIRST:STEP:LAST or NAME=V1,V2,...", arg);
    const char *v = eq + 1;
    int e = eomb_parse_values(v, 1e6, &o->values, &o->nvalues);
    if (e == ENOMEM)
        return usage_error("%s", "out of memory");
    if (e && strchr(v, ':'))
        return usage_error("--sweep %s: expected NAME=FIRST:STEP:LAST with a non-zero "
                           "STEP towards LAST", arg);
    if (e)
        return usage_error("--sweep %s: a value is not a number", arg);
    size_t nn = (size_t)(eq - arg);
    o->sweep_name = malloc(nn + 1);
    if (!o->sweep_name)
        return usage_error("%s", "out of memory");
    memcpy(o->sweep_name, arg, nn);
    o->sweep_name[nn] = '\0';
    return EOMCLI_OK;
}

_Static_assert(EOMB_THREADS_MAX == 64, "take_jobs' message says 1 to 64");

static int take_jobs(options *o, const char *val)
{
    char *e;
    long j = strtol(val, &e, 10);
    if (*e || j < 1 || j > EOMB_THREADS_MAX)
        return usage_error("--jobs %s: expected a number of threads, 1 to 64", val);
    o->jobs = (int)j;
    return EOMCLI_OK;
}

/* Returns EOMCLI_OK, EOMCLI_USAGE, EOMCLI_FAILED, or -1 when --help was
 * shown. */
static int parse_args(int argc, char **argv, options *o)
{
    int st = eomcli_args_init(&o->base, "run", usage_text, help_text, argc);
    o->jobs = 1;
    for (int i = 1; i < argc && !st; i++) {
        const char *a = argv[i], *val;
        int taken = eomcli_take_arg(&o->base, argc, argv, &i), missing = 0;
        if (taken == 1)
            continue;
        if (taken != 0)
            return taken;
        if (strcmp(a, "--quiet") == 0)
            o->quiet = 1;
        else if (strcmp(a, "--no-report") == 0 || strcmp(a, "--noreport") == 0)
            o->noreport = 1;
        else if (strcmp(a, "--pdf") == 0)
            o->pdf = 1;
        else if (strcmp(a, "--no-animate") == 0 || strcmp(a, "--noanimate") == 0)
            o->noanimate = 1;
        else if (strcmp(a, "--time-response") == 0)
            o->time_response = 1;
        else if ((val = eomcli_option_value("--animate-at", argc, argv, &i, &missing)))
            o->animate_at = val; /* checked against the sweep in animated_point */
        else if ((val = eomcli_option_value("--sweep", argc, argv, &i, &missing)))
            st = parse_sweep(o, val);
        else if ((val = eomcli_option_value("--jobs", argc, argv, &i, &missing)))
            st = take_jobs(o, val);
        else if ((val = eomcli_option_value("--out", argc, argv, &i, &missing)))
            st = val[0] ? (o->out = val, EOMCLI_OK) : usage_error("%s", "--out needs a folder");
        else
            return usage_error(missing ? "%s needs a value" : "unknown option '%s'", a);
    }
    return st ? st : eomcli_args_done(&o->base);
}

/* ---- the sweep callback: one model shared by the threads, under a lock ---- */

typedef struct builder {
    eom_json_model *model;
    const char *name; /* swept parameter, or NULL */
    pthread_mutex_t lock;
    char msg[512];
} builder;

static int build_point(void *user, double value, eom_system **out)
{
    builder *b = user;
    pthread_mutex_lock(&b->lock);
    int st = b->name ? eom_json_model_set_parameter(b->model, b->name, value) : EOM_OK;
    if (!st)
        st = eom_json_model_build(b->model, out);
    if (st)
        snprintf(b->msg, sizeof b->msg, "%s", eom_json_errmsg(b->model));
    pthread_mutex_unlock(&b->lock);
    return st;
}

static void progress(void *user, int done, int total)
{
    (void)user;
    fprintf(stderr, "\reom run: %d/%d points", done, total);
    if (done == total)
        fputc('\n', stderr);
    fflush(stderr);
}

/* ---- the output folder ---- */

static int make_dirs(const char *path)
{
    char buf[4096];
    size_t n = strlen(path);
    if (n >= sizeof buf)
        return -1;
    memcpy(buf, path, n + 1);
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return (mkdir(buf, 0777) != 0 && errno != EEXIST) ? -1 : 0;
}

/* The run is written into base/YYYY-MM-DD/HH-MM-SS.part-PID (tmp), and
 * only a complete one is renamed to base/YYYY-MM-DD/HH-MM-SS[-k] (stem:
 * the name without -k).  0, or -1 with errno set. */
static int start_folder(const char *base, char *tmp, char *stem, size_t size)
{
    time_t now = time(NULL);
    struct tm tmv;
    localtime_r(&now, &tmv);
    char day[32], hms[32];
    strftime(day, sizeof day, "%Y-%m-%d", &tmv);
    strftime(hms, sizeof hms, "%H-%M-%S", &tmv);
    snprintf(stem, size, "%s/%s", base, day);
    if (make_dirs(stem) != 0)
        return -1;
    snprintf(stem, size, "%s/%s/%s", base, day, hms);
    for (int k = 1; k < 1000; k++) {
        snprintf(tmp, size, "%s.part-%ld%s%.0d", stem, (long)getpid(), k > 1 ? "-" : "", k > 1 ? k : 0);
        if (mkdir(tmp, 0777) == 0)
            return 0;
        if (errno != EEXIST)
            return -1;
    }
    return -1;
}

/* Renames tmp to stem, stem-2, stem-3, ...: the first that does not
 * exist, never replacing one (RENAME_NOREPLACE; where the file system
 * lacks it, the name is first taken by mkdir and the empty folder then
 * replaced).  The name given goes into final.  0, or -1 with errno set. */
static int finish_folder(const char *tmp, const char *stem, char *final, size_t size)
{
    for (int k = 1; k < 1000; k++) {
        if (k == 1)
            snprintf(final, size, "%s", stem);
        else
            snprintf(final, size, "%s-%d", stem, k);
        if (renameat2(AT_FDCWD, tmp, AT_FDCWD, final, RENAME_NOREPLACE) == 0)
            return 0;
        if (errno == EINVAL || errno == ENOSYS) {
            if (mkdir(final, 0777) != 0) {
                if (errno == EEXIST)
                    continue;
                return -1;
            }
            return rename(tmp, final);
        }
        if (errno != EEXIST)
            return -1;
    }
    errno = EEXIST;
    return -1;
}

/* ---- what every file of the run is written from ---- */

typedef struct run_data {
    const options *o;
    const eom_json_model *model;
    const eom_sweep *sw;
    const double *params; /* of every point, np each */
    int np;
    int point; /* the point of a per-point file */
    int animated; /* the point the animations show */
} run_data;

typedef void (*file_writer)(FILE *fp, const run_data *d);

typedef struct writer_call {
    file_writer w;
    const run_data *d;
} writer_call;

static int call_writer(FILE *fp, const void *ctx)
{
    const writer_call *c = ctx;
    c->w(fp, c->d);
    return 0;
}

/* dir/name, written by w, complete or not at all.  0, or -1 (a message
 * naming the file is on stderr). */
static int write_file(const char *dir, const char *name, file_writer w, const run_data *d)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    writer_call c = {w, d};
    return eomcli_write_file("run", path, call_writer, &c);
}

/* ---- results.json ---- */

static void json_complex_list(FILE *fp, const double *z, int n)
{
    fputc('[', fp);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", [" : "[", fp);
        eomcli_json_number(fp, z[2 * i]);
        fputs(", ", fp);
        eomcli_json_number(fp, z[2 * i + 1]);
        fputc(']', fp);
    }
    fputc(']', fp);
}

/* Parameter values of every point, computed serially from the model. */
static double *point_parameters(eom_json_model *model, const char *name, const double *values,
                                int n, int *np)
{
    *np = eom_json_model_parameter_count(model);
    double *p = malloc(((size_t)n * *np + 1) * sizeof *p);
    if (!p)
        return NULL;
    for (int i = 0; i < n; i++) {
        if (name)
            eom_json_model_set_parameter(model, name, values[i]);
        for (int k = 0; k < *np; k++)
            p[(size_t)i * *np + k] = eom_json_model_parameter_value(model, k);
    }
    return p;
}

/* Roots with Re > 0, and the other roots with Re = 0 (the analysis sets a
 * real part within its round-off bound to exactly 0; docs/analysis.md),
 * as the report counts them; marginally stable: none of the first, some
 * of the second. */
static void write_stability_counts(FILE *fp, const eom_analysis *an)
{
    int unstable, marginal;
    eom_analysis_root_counts(an, &unstable, &marginal, NULL);
    fprintf(fp, ",\n      \"unstable_roots\": %d,\n      \"marginal_roots\": %d", unstable,
            marginal);
    fprintf(fp, ",\n      \"marginally_stable\": %s",
            unstable == 0 && marginal > 0 ? "true" : "false");
}

static void write_point(FILE *fp, const eom_json_model *model, const double *params,
                        const eom_result *res, const eom_analysis *an)
{
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS), no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    int np = eom_json_model_parameter_count(model), n = eom_analysis_eigen_count(an);
    fputs("    {\n      \"parameters\": {", fp);
    for (int k = 0; k < np; k++) {
        fputs(k ? ", " : "", fp);
        eomcli_json_string(fp, eom_json_model_parameter_name(model, k));
        fputs(": ", fp);
        eomcli_json_number(fp, params[k]);
    }
    fprintf(fp, "},\n      \"states\": %d,\n      \"inputs\": %d,\n      \"outputs\": %d,\n",
            eom_result_dimension(res, EOM_DIM_STATES), ni, no);
    fputs("      \"input_names\": ", fp);
    eomcli_json_names(fp, res, ni, eom_result_input_name);
    fputs(",\n      \"output_names\": ", fp);
    eomcli_json_names(fp, res, no, eom_result_output_name);
    fputs(",\n      \"state_names\": ", fp);
    eomcli_json_names(fp, res, eom_result_dimension(res, EOM_DIM_STATES), eom_result_state_name);
    fputs(",\n      \"eigenvalues\": ", fp);
    json_complex_list(fp, eom_analysis_eigenvalues(an), n);
    static const struct {
        const char *key;
        eom_eigen_property p;
    } props[] = {{"natural_frequency_hz", EOM_NATURAL_FREQUENCY_HZ},
                 {"damping_ratio", EOM_DAMPING_RATIO},
                 {"time_constant_s", EOM_TIME_CONSTANT},
                 {"wavelength_s", EOM_WAVELENGTH}};
    for (int k = 0; k < 4; k++) {
        fprintf(fp, ",\n      \"%s\": ", props[k].key);
        eomcli_json_numbers(fp, eom_analysis_eigen_property(an, props[k].p), n);
    }
    fprintf(fp, ",\n      \"structural_zeros\": %d", eom_analysis_structural_zeros(an));
    write_stability_counts(fp, an);
    int gr, gc;
    const double *g = eom_analysis_gain(an, &gr, &gc);
    fputs(",\n      \"steady_state_gain\": ", fp);
    if (g && gr > 0 && gc > 0) {
        fputc('[', fp);
        for (int i = 0; i < gr; i++) {
            fputs(i ? ", [" : "[", fp);
            for (int j = 0; j < gc; j++) {
                fputs(j ? ", " : "", fp);
                eomcli_json_number(fp, g[i + (size_t)j * gr]);
            }
            fputc(']', fp);
        }
        fputc(']', fp);
    } else {
        fputs("[]", fp);
    }
    fputs(",\n      \"zeros\": ", fp);
    json_complex_list(fp, eom_analysis_zeros(an), eom_analysis_zero_count(an));
    int zinf = 0, zdropped = eom_analysis_zeros_dropped(an, &zinf);
    fprintf(fp, ",\n      \"zeros_infinite\": %d,\n      \"zeros_dropped\": %d", zinf, zdropped);
    fputs(",\n      \"hankel_singular_values\": ", fp);
    eomcli_json_numbers(fp, eom_analysis_hsv(an), eom_analysis_hsv_count(an));
    const eom_ss *mn = eom_analysis_minimal(an);
    fprintf(fp, ",\n      \"minimal_states\": %d\n    }", mn ? eom_ss_dimension(mn, EOM_DIM_STATES) : -1);
}

static void results_point(FILE *fp, int i, const void *ctx)
{
    const run_data *d = ctx;
    write_point(fp, d->model, d->params + (size_t)i * d->np, eom_sweep_result(d->sw, i),
                eom_sweep_analysis(d->sw, i));
    fputs(i + 1 < eom_sweep_count(d->sw) ? ",\n" : "\n", fp);
}

static void write_results(FILE *fp, const run_data *d)
{
    const options *o = d->o;
    int n = eom_sweep_count(d->sw);
    fputs("{\n  \"name\": ", fp);
    eomcli_json_string(fp, eom_json_model_name(d->model));
    fputs(",\n  \"sweep\": {\"parameter\": ", fp);
    if (o->sweep_name)
        eomcli_json_string(fp, o->sweep_name);
    else
        fputs("null", fp);
    fputs(", \"values\": ", fp);
    if (o->sweep_name)
        eomcli_json_numbers(fp, o->values, o->nvalues);
    else
        fputs("[]", fp);
    fprintf(fp, "},\n  \"animated_point\": %d,\n  \"parameter_info\": {", d->animated);
    for (int k = 0, first = 1; k < d->np; k++) {
        const char *u = eom_json_model_parameter_units(d->model, k);
        const char *t = eom_json_model_parameter_description(d->model, k);
        if (!u && !t)
            continue;
        fputs(first ? "\n    " : ",\n    ", fp);
        first = 0;
        eomcli_json_string(fp, eom_json_model_parameter_name(d->model, k));
        fputs(": {\"units\": ", fp);
        u ? eomcli_json_string(fp, u) : (void)fputs("null", fp);
        fputs(", \"description\": ", fp);
        t ? eomcli_json_string(fp, t) : (void)fputs("null", fp);
        fputc('}', fp);
    }
    fputs("},\n  \"points\": [\n", fp);
    eomcli_write_points(fp, n, o->jobs, results_point, d);
    fputs("  ],\n  \"stability_boundaries\": [", fp);
    int nb = eom_sweep_boundary_count(d->sw);
    for (int i = 0; i < nb; i++) {
        const eom_boundary *b = eom_sweep_boundary(d->sw, i);
        fputs(i ? ",\n    {\"parameter\": " : "\n    {\"parameter\": ", fp);
        eomcli_json_string(fp, o->sweep_name);
        fputs(", \"value\": ", fp);
        eomcli_json_number(fp, b->value);
        fprintf(fp, ", \"kind\": \"%s\", \"direction\": %d, \"eigenvalue\": [",
                b->kind == EOM_BOUNDARY_COMPLEX ? "complex" : "real", b->direction);
        eomcli_json_number(fp, b->re);
        fputs(", ", fp);
        eomcli_json_number(fp, b->im);
        fputs("]}", fp);
    }
    fputs(nb ? "\n  ]\n}\n" : "]\n}\n", fp);
}

/* ---- state spaces and tables ---- */

/* The value of point i in the first column of the tables: the swept
 * parameter, or the point's index. */
static double point_key(const run_data *d, int i)
{
    return d->o->sweep_name ? d->o->values[i] : (double)i;
}

/* The text of point i's key in a table (eomcli_tsv_number's), made once
 * for all the rows of the point. */
static void key_text(char buf[EOMB_NUMBER_MAX], const run_data *d, int i)
{
    eomcli_tsv_number_text(buf, point_key(d, i));
}

static void key_header(FILE *fp, const run_data *d)
{
    fputs("# ", fp);
    eomcli_tsv_text(fp, d->o->sweep_name ? d->o->sweep_name : "point");
}

static void statespace_point(FILE *fp, int i, const void *ctx)
{
    const run_data *d = ctx;
    fputs(i ? ",\n{\n\"value\": " : "{\n\"value\": ", fp);
    eomcli_json_number(fp, point_key(d, i));
    fputs(",\n", fp);
    eomcli_json_state_space(fp, eom_sweep_result(d->sw, i), "\n");
    fputs("}", fp);
}

/* The state spaces of all points in one file: {"points": [{"parameter":
 * value, "A": ...}, ...]}. */
static void write_statespaces(FILE *fp, const run_data *d)
{
    fputs("{\n  \"parameter\": ", fp);
    if (d->o->sweep_name)
        eomcli_json_string(fp, d->o->sweep_name);
    else
        fputs("null", fp);
    fputs(",\n  \"points\": [\n", fp);
    eomcli_write_points(fp, eom_sweep_count(d->sw), d->o->jobs, statespace_point, d);
    fputs("\n  ]\n}\n", fp);
}

static void eigen_point(FILE *fp, int i, const void *ctx)
{
    const run_data *d = ctx;
    const eom_analysis *an = eom_sweep_analysis(d->sw, i);
    const double *e = eom_analysis_eigenvalues(an);
    char key[EOMB_NUMBER_MAX];
    key_text(key, d, i);
    for (int k = 0; k < eom_analysis_eigen_count(an); k++) {
        fputs(key, fp);
        fprintf(fp, "\t%d", k);
        double row[6] = {e[2 * k], e[2 * k + 1]};
        for (int q = 0; q < 4; q++)
            row[2 + q] = eom_analysis_eigen_property(an, (eom_eigen_property)q)[k];
        for (int c = 0; c < 6; c++) {
            fputc('\t', fp);
            eomcli_tsv_number(fp, row[c]);
        }
        fputc('\n', fp);
    }
}

static void write_eigenvalues(FILE *fp, const run_data *d)
{
    key_header(fp, d);
    fputs("\tindex\tre\tim\tnatural_frequency_hz\tdamping_ratio\ttime_constant_s\twavelength_s\n", fp);
    eomcli_write_points(fp, eom_sweep_count(d->sw), d->o->jobs, eigen_point, d);
}

/* The header of a response table: first, then for each input j and
 * output r the columns "<a>OUT/IN<b>" and "<c>OUT/IN<d>". */
static void response_header(FILE *fp, const run_data *d, const char *first,
                            const char *const fix[4])
{
    const eom_result *res = eom_sweep_result(d->sw, 0);
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS), no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    key_header(fp, d);
    fputs(first, fp);
    for (int j = 0; j < ni; j++)
        for (int r = 0; r < no; r++)
            for (int half = 0; half < 2; half++) {
                fputs(fix[2 * half], fp);
                eomcli_tsv_text(fp, eom_result_output_name(res, r));
                fputc('/', fp);
                eomcli_tsv_text(fp, eom_result_input_name(res, j));
                fputs(fix[2 * half + 1], fp);
            }
    fputc('\n', fp);
}

/* x with digits significant digits (%.*g, C locale). */
static void digits_number(FILE *fp, double x, int digits)
{
    char buf[EOMB_NUMBER_MAX];
    eomb_fmt_double(buf, sizeof buf, x, digits);
    fputs(buf, fp);
}

/* Rows of a response table of point d->point: its key, x[k], then the
 * pairs (a, b) of every input/output pair q, with digits significant
 * digits (0: the shortest round-trip form), x[k] too. */
static void response_rows(FILE *fp, int nrows, const double *x, size_t pairs,
                          void (*pair)(const run_data *d, int k, size_t q, double ab[2]),
                          const run_data *d, int digits)
{
    char key[EOMB_NUMBER_MAX];
    key_text(key, d, d->point);
    for (int k = 0; k < nrows; k++) {
        fputs(key, fp);
        fputc('\t', fp);
        if (digits > 0)
            digits_number(fp, x[k], digits);
        else
            eomcli_tsv_number(fp, x[k]);
        for (size_t q = 0; q < pairs; q++) {
            double ab[2];
            pair(d, k, q, ab);
            for (int c = 0; c < 2; c++) {
                fputc('\t', fp);
                if (digits > 0 && isfinite(ab[c]))
                    digits_number(fp, ab[c] + 0.0, digits);
                else
                    eomcli_tsv_number(fp, ab[c]);
            }
        }
        fputc('\n', fp);
    }
}

static size_t io_pairs(const eom_result *res)
{
    return (size_t)eom_result_dimension(res, EOM_DIM_INPUTS) *
           (size_t)eom_result_dimension(res, EOM_DIM_OUTPUTS);
}

/* dB and degrees are derived for plotting (no round trip to a state-space
 * number): 7 digits, 1e-5 dB, keep a 51-point sweep's table small. */
#define BODE_DIGITS 7

static void bode_pair(const run_data *d, int k, size_t q, double ab[2])
{
    const eom_analysis *an = eom_sweep_analysis(d->sw, d->point);
    size_t pm = io_pairs(eom_sweep_result(d->sw, d->point));
    const double *G = eom_analysis_freq_response(an);
    double re = G[2 * (q + pm * k)], im = G[2 * (q + pm * k) + 1];
    ab[0] = 20.0 * log10(hypot(re, im));
    ab[1] = atan2(im, re) * 180.0 / 3.14159265358979323846;
}

static void frequency_point(FILE *fp, int i, const void *ctx)
{
    run_data p = *(const run_data *)ctx;
    p.point = i;
    const eom_analysis *an = eom_sweep_analysis(p.sw, i);
    response_rows(fp, eom_analysis_freq_count(an), eom_analysis_frequencies(an),
                  io_pairs(eom_sweep_result(p.sw, i)), bode_pair, &p, BODE_DIGITS);
}

static void write_frequency_response(FILE *fp, const run_data *d)
{
    response_header(fp, d, "\tfrequency_hz", (const char *const[]){"\t|", "| dB", "\tphase ", " deg"});
    eomcli_write_points(fp, eom_sweep_count(d->sw), d->o->jobs, frequency_point, d);
}

static void time_pair(const run_data *d, int k, size_t q, double ab[2])
{
    const eom_analysis *an = eom_sweep_analysis(d->sw, d->point);
    size_t pm = io_pairs(eom_sweep_result(d->sw, d->point));
    ab[0] = eom_analysis_impulse(an)[q + pm * k];
    ab[1] = eom_analysis_step(an)[q + pm * k];
}

static void time_point(FILE *fp, int i, const void *ctx)
{
    run_data p = *(const run_data *)ctx;
    p.point = i;
    const eom_analysis *an = eom_sweep_analysis(p.sw, i);
    response_rows(fp, eom_analysis_time_count(an), eom_analysis_times(an),
                  io_pairs(eom_sweep_result(p.sw, i)), time_pair, &p, 0);
}

static void write_time_response(FILE *fp, const run_data *d)
{
    response_header(fp, d, "\ttime_s", (const char *const[]){"\timpulse ", "", "\tstep ", ""});
    eomcli_write_points(fp, eom_sweep_count(d->sw), d->o->jobs, time_point, d);
}

static void point_modes(FILE *fp, int point, const void *ctx)
{
    const run_data *d = ctx;
    const eom_result *res = eom_sweep_result(d->sw, point);
    const eom_analysis *an = eom_sweep_analysis(d->sw, point);
    if (!eom_analysis_mode(an, 0))
        return;
    const double *e = eom_analysis_eigenvalues(an);
    int nb = eom_result_dimension(res, EOM_DIM_BODIES);
    char key[EOMB_NUMBER_MAX];
    key_text(key, d, point);
    for (int k = 0; k < eom_analysis_eigen_count(an); k++) {
        const double *md = eom_analysis_mode(an, k);
        for (int b = 0; b < nb; b++) {
            fputs(key, fp);
            fprintf(fp, "\t%d\t", k + 1);
            eomcli_tsv_number(fp, e[2 * k]);
            fputc('\t', fp);
            eomcli_tsv_number(fp, e[2 * k + 1]);
            fputc('\t', fp);
            eomcli_tsv_text(fp, eom_result_body_name(res, b));
            const double *cn = eom_analysis_centre(an, k, b);
            for (int c = 0; c < 18; c++) {
                fputc('\t', fp);
                eomcli_tsv_number(fp, c < 12 ? md[12 * b + c] : cn ? cn[c - 12] : NAN);
            }
            fputc('\n', fp);
        }
    }
}

/* Modes of every point; the mode number is k + 1, as in the report, the
 * VRML file names and the eigenvalue list of results.json. */
static void write_modes(FILE *fp, const run_data *d)
{
    key_header(fp, d);
    fputs("\tmode\teigen_re\teigen_im\tbody\tx_re\tx_im\ty_re\ty_im\tz_re\tz_im\t"
          "rx_re\trx_im\try_re\try_im\trz_re\trz_im\tcentre_x\tcentre_y\tcentre_z\t"
          "axis_x\taxis_y\taxis_z\n", fp);
    eomcli_write_points(fp, eom_sweep_count(d->sw), d->o->jobs, point_modes, d);
}

/* What each file holds (README.txt); the tables that are written. */
static void write_readme(FILE *fp, const run_data *d)
{
    const char *key = d->o->sweep_name ? d->o->sweep_name : "point";
    fprintf(fp, "Results of eom run on %s (docs/results-json.md, docs/cli.md).\n"
            "Tables are tab-separated; the first column of each is %s%s.\n\n",
            eom_json_model_name(d->model), key,
            d->o->sweep_name ? " (the swept parameter)" : " (the point index)");
    fputs("results.json          every point: parameters, eigenvalues, gains, zeros, Hankel\n"
          "                      singular values; the stability boundaries (the contract)\n"
          "eigenvalues.tsv       eigenvalues with frequency, damping, time constant\n"
          "modes.tsv             mode shapes of the bodies (mode N = eigenvalue N)\n"
          "statespaces.json      E, A, B, C, D of every point\n", fp);
    if (io_pairs(eom_sweep_result(d->sw, 0)) > 0)
        fputs("frequency_response.tsv  gain (dB) and phase of every input/output pair\n", fp);
    if (d->o->time_response)
        fputs("time_response.tsv     impulse and step responses\n", fp);
    fputs("report.pdf            the report (when pdflatex ran); report/ its LaTeX sources\n"
          "vrml/                 system.wrl and mode_NN.wrl (mode NN of the eigenvalue list)\n"
          "                      at the point named in their titles\n", fp);
}

/* results.json, then one table per kind (a parameter column for the
 * points) and the state spaces of all points.  0 or -1. */
static int write_all(const char *dir, run_data *d)
{
    int err = write_file(dir, "results.json", write_results, d);
    int pairs = io_pairs(eom_sweep_result(d->sw, 0)) > 0;
    if (!err)
        err = write_file(dir, "eigenvalues.tsv", write_eigenvalues, d);
    if (!err && pairs)
        err = write_file(dir, "frequency_response.tsv", write_frequency_response, d);
    if (!err && pairs && d->o->time_response)
        err = write_file(dir, "time_response.tsv", write_time_response, d);
    if (!err && eom_analysis_mode(eom_sweep_analysis(d->sw, 0), 0))
        err = write_file(dir, "modes.tsv", write_modes, d);
    if (!err)
        err = write_file(dir, "statespaces.json", write_statespaces, d);
    if (!err)
        err = write_file(dir, "README.txt", write_readme, d);
    return err;
}

/* The point to animate: the one nearest --animate-at's value, else the
 * one nearest the first stability boundary, else the middle one.  -1
 * (reported) for a --animate-at that does not name the swept parameter. */
static int animated_point(const options *o, const eom_sweep *sw)
{
    int n = o->sweep_name ? o->nvalues : 1, best = n / 2;
    double target = NAN;
    if (o->animate_at) {
        eomcli_setting at = {NULL, NULL, 0.0, 0};
        int ok = eomcli_parse_setting(o->animate_at, &at) == 0 && at.is_number &&
                 o->sweep_name && strcmp(at.name, o->sweep_name) == 0;
        free(at.name);
        if (!ok) {
            fprintf(stderr, "eom run: --animate-at %s: expected %s=VALUE with the swept "
                    "parameter\n", o->animate_at, o->sweep_name ? o->sweep_name : "NAME");
            return -1;
        }
        target = at.value;
    } else if (eom_sweep_boundary_count(sw) > 0) {
        target = eom_sweep_boundary(sw, 0)->value;
    }
    for (int i = 0; i < n && !isnan(target); i++)
        if (fabs(o->values[i] - target) < fabs(o->values[best] - target))
            best = i;
    return best;
}

/* FIRST + k STEP as the decimal it stands for: 0.2 * 3 is 0.6, not
 * 0.6000000000000001 (15 significant digits read back). */
static void decimal_values(double *v, int n)
{
    char buf[EOMB_NUMBER_MAX];
    for (int k = 0; k < n; k++) {
        eomb_fmt_double(buf, sizeof buf, v[k], 15);
        v[k] = eomb_strtod(buf, NULL) + 0.0;
    }
}

/* An analysis part that was requested and failed (not merely impossible
 * for the system: EOM_ERR_UNSUPPORTED) is reported, and the run fails
 * (issue 13, item 5); the files hold no data for it. */
static int failed_parts(const char *model, const eom_sweep *sw)
{
    static const struct {
        unsigned flag;
        const char *name;
    } parts[] = {{EOM_ANALYSE_MODES, "modes"},        {EOM_ANALYSE_MINIMAL, "minimal realisation"},
                 {EOM_ANALYSE_ZEROS, "zeros"},        {EOM_ANALYSE_GAIN, "steady-state gain"},
                 {EOM_ANALYSE_HSV, "Hankel singular values"},
                 {EOM_ANALYSE_FREQUENCY, "frequency response"},
                 {EOM_ANALYSE_TIME, "time responses"}};
    int failed = 0;
    for (int i = 0; i < eom_sweep_count(sw); i++)
        for (size_t k = 0; k < sizeof parts / sizeof parts[0]; k++) {
            int st = eom_analysis_status(eom_sweep_analysis(sw, i), parts[k].flag);
            if (st < 0 && st != EOM_ERR_UNSUPPORTED) {
                fprintf(stderr, "eom run: %s: point %d: the %s failed (%s)\n", model, i,
                        parts[k].name, eom_strerror(st));
                failed = 1;
            }
        }
    return failed;
}

/* ---- summary ---- */

static void print_summary(const options *o, const eom_json_model *model, const eom_sweep *sw,
                          int animated, const char *dir)
{
    printf("%s\n", eom_json_model_name(model));
    if (!o->sweep_name) {
        const eom_analysis *an = eom_sweep_analysis(sw, 0);
        const double *e = eom_analysis_eigenvalues(an);
        printf("%4s %22s %22s %14s %12s %14s %14s\n", "#", "real", "imaginary", "freq (Hz)",
               "damping", "tau (s)", "lambda (s)");
        for (int k = 0; k < eom_analysis_eigen_count(an); k++) {
            char re[EOMB_NUMBER_MAX], im[EOMB_NUMBER_MAX];
            eomb_fmt_shortest(re, sizeof re, e[2 * k] + 0.0); /* + 0.0: no "-0" */
            eomb_fmt_shortest(im, sizeof im, e[2 * k + 1] + 0.0);
            printf("%4d %22s %22s", k + 1, re, im);
            for (int q = 0; q < 4; q++) {
                double x = eom_analysis_eigen_property(an, (eom_eigen_property)q)[k];
                if (q == 0 && e[2 * k + 1] == 0.0)
                    x = NAN; /* a real root has no frequency */
                eomb_fprintf(stdout, q == 1 ? " %12.6g" : " %14.6g", x + 0.0);
            }
            putchar('\n');
        }
    } else {
        char first[256], last[256];
        eomcli_point_caption(model, o->sweep_name, o->values[0], first, sizeof first);
        eomcli_point_caption(model, o->sweep_name, o->values[o->nvalues - 1], last, sizeof last);
        printf("sweep of %s: %d points from %s to %s\n", o->sweep_name, o->nvalues, first, last);
        int nb = eom_sweep_boundary_count(sw);
        if (nb == 0)
            printf("no stability boundaries\n");
        for (int i = 0; i < nb; i++) {
            const eom_boundary *b = eom_sweep_boundary(sw, i);
            char at[256];
            eomcli_point_caption(model, o->sweep_name, b->value, at, sizeof at);
            eomb_fprintf(stdout, "stability boundary: %s (%s, %s, eigenvalue %.6g%+.6gi)\n", at,
                         b->kind == EOM_BOUNDARY_COMPLEX ? "complex pair" : "real root",
                         b->direction > 0 ? "becomes unstable" : "becomes stable", b->re + 0.0,
                         b->im + 0.0);
        }
    }
    if (o->sweep_name && !o->noanimate) {
        char at[256];
        eomcli_point_caption(model, o->sweep_name, o->values[animated], at, sizeof at);
        printf("animations: %s\n", at);
    }
    printf("results: %s\n", dir);
}

static void folder_error(const char *what, const char *dir)
{
    char msg[256];
    eomb_strerror(errno, msg, sizeof msg);
    fprintf(stderr, "eom run: cannot %s %s: %s\n", what, dir, msg);
}

/* The run folder, built under its temporary name and renamed when every
 * file of it is written; a failure leaves it under the temporary name,
 * which the message gives.  EOMCLI_OK or EOMCLI_FAILED. */
static int write_run(const options *o, run_data *data, eom_json_model *model)
{
    char tmp[4096], stem[4096], dir[4200];
    const char *base = o->out ? o->out : "output";
    if (start_folder(base, tmp, stem, sizeof stem) != 0) {
        folder_error("make the output folder in", base);
        return EOMCLI_FAILED;
    }
    int ok = write_all(tmp, data) == 0;
    int shown = o->quiet || o->noanimate || !o->sweep_name ? -1 : data->animated;
    if (ok && !o->quiet && !o->noreport)
        ok = eomcli_write_report(tmp, model, o->sweep_name, o->values, data->sw, shown,
                                 o->pdf) == 0;
    if (ok && !o->quiet && !o->noanimate)
        ok = eomcli_write_vrml(tmp, model, o->sweep_name, o->values, data->sw,
                               data->animated) == 0;
    if (ok && finish_folder(tmp, stem, dir, sizeof dir) != 0) {
        folder_error("rename the finished folder", tmp);
        ok = 0;
    }
    if (!ok) {
        fprintf(stderr, "eom run: the run is incomplete; what was written is in %s\n", tmp);
        return EOMCLI_FAILED;
    }
    if (!o->quiet)
        print_summary(o, model, data->sw, data->animated, dir);
    return EOMCLI_OK;
}

int eomcli_cmd_run(int argc, char **argv)
{
    options o;
    memset(&o, 0, sizeof o);
    int status = parse_args(argc, argv, &o);
    if (status) {
        eomcli_args_free(&o.base);
        free(o.values);
        free(o.sweep_name);
        return status < 0 ? EOMCLI_OK : status;
    }
    eomcli_single_threaded_blas();
    decimal_values(o.values, o.nvalues);
    builder b;
    memset(&b, 0, sizeof b);
    eom_system *sys = NULL;
    eom_sweep *sw = NULL;
    double *params = NULL;
    status = eomcli_build(&o.base, &b.model, &sys);
    eom_system_free(sys); /* the load is checked; the sweep builds its own */
    if (status)
        goto done;
    status = EOMCLI_FAILED;
    if (o.sweep_name) {
        int st = eom_json_model_set_parameter(b.model, o.sweep_name, o.values[0]);
        if (st) {
            eomcli_report(o.base.model, st, eom_json_errmsg(b.model));
            goto done;
        }
    }
    b.name = o.sweep_name;
    pthread_mutex_init(&b.lock, NULL);
    double single = 0.0;
    /* time responses only for time_response.tsv: nothing else of the run
     * (results.json, the tables, the report) uses them, and they were a
     * fifth of an analysis point */
    eom_analysis_options ao;
    eom_analysis_options_init(&ao);
    if (!o.time_response)
        ao.flags &= ~(unsigned)EOM_ANALYSE_TIME;
    eom_sweep_options so;
    eom_sweep_options_init(&so);
    so.analysis = &ao;
    so.jobs = o.jobs;
    so.boundaries = o.sweep_name != NULL;
    if (o.sweep_name && !o.quiet && isatty(2)) {
        so.progress = progress;
    }
    int st = eom_sweep_run(build_point, &b, o.sweep_name ? o.nvalues : 1,
                           o.sweep_name ? o.values : &single, &so, &sw);
    pthread_mutex_destroy(&b.lock);
    if (st) {
        if (b.msg[0])
            eomcli_report(o.base.model, st, b.msg);
        else
            eomcli_report(o.base.model, st, eom_sweep_errmsg(sw));
        goto done;
    }
    int np = 0;
    params = point_parameters(b.model, o.sweep_name, o.values, eom_sweep_count(sw), &np);
    if (!params) {
        fputs("eom run: out of memory\n", stderr);
        goto done;
    }
    run_data data = {.o = &o, .model = b.model, .sw = sw, .params = params, .np = np,
                     .animated = animated_point(&o, sw)};
    if (data.animated < 0) {
        status = EOMCLI_USAGE;
        goto done;
    }
    status = write_run(&o, &data, b.model);
    if (status == EOMCLI_OK && failed_parts(o.base.model, sw))
        status = EOMCLI_FAILED;
done:
    free(params);
    eom_sweep_free(sw);
    eom_json_model_free(b.model);
    eomcli_args_free(&o.base);
    free(o.values);
    free(o.sweep_name);
    return status;
}
