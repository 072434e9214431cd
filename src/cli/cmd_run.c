/* eom run: linearise and analyse a model (or a sweep of one parameter) and
 * write the results into a new folder (docs/results-json.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE

#include <dlfcn.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "report_hook.h"
#include "vrml_hook.h"
#include "eom/eom_analysis.h"

static const char usage_text[] =
    "usage: eom run MODEL.json [--set NAME=VALUE]... [--sweep NAME=FIRST:STEP:LAST |\n"
    "       --sweep NAME=V1,V2,...] [--out DIR] [--jobs N] [--quiet] [--noreport] [--pdf]\n"
    "       [--noanimate] [--strict]\n";

static const char help_text[] =
    "\n"
    "Linearises MODEL.json, analyses it (eigenvalues, modes, zeros, gains,\n"
    "Hankel singular values, frequency and time responses) and writes the\n"
    "results into a new folder DIR/YYYY-MM-DD/HH-MM-SS (DIR: output), never\n"
    "overwriting one: results.json, the state space of every point and plain\n"
    "data tables.  With --sweep, every value of the parameter is analysed and\n"
    "the stability boundaries between them are found.\n"
    "\n"
    "  --set NAME=VALUE   override parameter NAME (repeatable)\n"
    "  --sweep NAME=FIRST:STEP:LAST, --sweep NAME=V1,V2,...\n"
    "                     analyse every value of parameter NAME\n"
    "  --out DIR          where the dated folder is made (default: output)\n"
    "  --jobs N           analyse the sweep in N threads (same results)\n"
    "  --quiet            print nothing but errors\n"
    "  --noreport         no report.tex (the LaTeX report, compiled to report.pdf\n"
    "                     when pdflatex is on the PATH; --quiet also skips it)\n"
    "  --pdf              a missing or failing pdflatex is an error\n"
    "  --noanimate        no VRML animations (vrml/system.wrl and vrml/mode_NN.wrl\n"
    "                     of the first point; --quiet also skips them)\n"
    "  --strict           unknown fields and keys are errors, not warnings\n"
    "  --help             show this text\n"
    "\n"
    "Exit status: 0 success, 1 the model could not be loaded, linearised or\n"
    "analysed, or the results not written, 2 wrong arguments.\n";

typedef struct options {
    eomcli_args base; /* model, --set, --strict */
    const char *out;
    int quiet, jobs, noreport, pdf, noanimate;
    char *sweep_name;
    double *values;
    int nvalues;
} options;

static int usage_error(const char *fmt, const char *arg)
{
    static const eomcli_args run_args = {.command = "run", .usage_text = usage_text};
    return eomcli_usage_error(&run_args, fmt, arg);
}

static int parse_number(const char *s, const char *end, double *x)
{
    char buf[64];
    size_t n = (size_t)(end - s);
    if (n == 0 || n >= sizeof buf)
        return -1;
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *e;
    *x = strtod(buf, &e);
    return (*e == '\0' && isfinite(*x)) ? 0 : -1;
}

static int parse_sweep(options *o, const char *arg)
{
    const char *eq = strchr(arg, '=');
    if (o->sweep_name)
        return usage_error("%s", "only one --sweep");
    if (!eq || eq == arg || !eq[1])
        return usage_error("--sweep %s: expected NAME=FIRST:STEP:LAST or NAME=V1,V2,...", arg);
    const char *v = eq + 1;
    if (strchr(v, ':')) {
        const char *c1 = strchr(v, ':'), *c2 = strchr(c1 + 1, ':');
        double first, step, last;
        if (!c2 || parse_number(v, c1, &first) || parse_number(c1 + 1, c2, &step) ||
            parse_number(c2 + 1, c2 + 1 + strlen(c2 + 1), &last) || step == 0.0 ||
            (last - first) / step < 0.0 || (last - first) / step > 1e6)
            return usage_error("--sweep %s: expected NAME=FIRST:STEP:LAST with a non-zero "
                               "STEP towards LAST", arg);
        /* each value computed from FIRST, not accumulated */
        int n = (int)floor((last - first) / step * (1.0 + 1e-12) + 1e-9) + 1;
        o->values = malloc((size_t)n * sizeof *o->values);
        if (!o->values)
            return usage_error("%s", "out of memory");
        for (int k = 0; k < n; k++)
            o->values[k] = first + k * step;
        o->nvalues = n;
    } else {
        int n = 1;
        for (const char *p = v; *p; p++)
            n += *p == ',';
        o->values = malloc((size_t)n * sizeof *o->values);
        if (!o->values)
            return usage_error("%s", "out of memory");
        const char *s = v;
        for (int k = 0; k < n; k++) {
            const char *e = strchr(s, ',');
            if (!e)
                e = s + strlen(s);
            if (parse_number(s, e, &o->values[k]))
                return usage_error("--sweep %s: a value is not a number", arg);
            s = e + 1;
        }
        o->nvalues = n;
    }
    size_t nn = (size_t)(eq - arg);
    o->sweep_name = malloc(nn + 1);
    if (!o->sweep_name)
        return usage_error("%s", "out of memory");
    memcpy(o->sweep_name, arg, nn);
    o->sweep_name[nn] = '\0';
    return EOMCLI_OK;
}

/* The options with a value: "--NAME VALUE" or "--NAME=VALUE"; sets
 * *missing when NAME is the last argument. */
static const char *option_value(const char *name, int argc, char **argv, int *i, int *missing)
{
    const char *a = argv[*i];
    size_t n = strlen(name);
    if (strncmp(a, name, n) != 0)
        return NULL;
    if (a[n] == '=')
        return a + n + 1;
    if (a[n] != '\0')
        return NULL;
    if (*i + 1 >= argc) {
        *missing = 1;
        return NULL;
    }
    return argv[++*i];
}

static int take_jobs(options *o, const char *val)
{
    char *e;
    long j = strtol(val, &e, 10);
    if (*e || j < 1 || j > 64)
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
        else if (strcmp(a, "--noreport") == 0)
            o->noreport = 1;
        else if (strcmp(a, "--pdf") == 0)
            o->pdf = 1;
        else if (strcmp(a, "--noanimate") == 0)
            o->noanimate = 1;
        else if ((val = option_value("--sweep", argc, argv, &i, &missing)))
            st = parse_sweep(o, val);
        else if ((val = option_value("--jobs", argc, argv, &i, &missing)))
            st = take_jobs(o, val);
        else if ((val = option_value("--out", argc, argv, &i, &missing)))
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

/* A new folder base/YYYY-MM-DD/HH-MM-SS[-k]; 0 or -1. */
static int new_folder(const char *base, char *dir, size_t size)
{
    time_t now = time(NULL);
    struct tm tmv;
    localtime_r(&now, &tmv);
    char day[32], hms[32];
    strftime(day, sizeof day, "%Y-%m-%d", &tmv);
    strftime(hms, sizeof hms, "%H-%M-%S", &tmv);
    snprintf(dir, size, "%s/%s", base, day);
    if (make_dirs(dir) != 0)
        return -1;
    for (int k = 1; k < 1000; k++) {
        if (k == 1)
            snprintf(dir, size, "%s/%s/%s", base, day, hms);
        else
            snprintf(dir, size, "%s/%s/%s-%d", base, day, hms, k);
        if (mkdir(dir, 0777) == 0)
            return 0;
        if (errno != EEXIST)
            return -1;
    }
    return -1;
}

static FILE *open_in(const char *dir, const char *name)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return fopen(path, "w");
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

static void json_names(FILE *fp, const eom_result *res, int n,
                       const char *(*name)(const eom_result *, int))
{
    fputc('[', fp);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", " : "", fp);
        eomcli_json_string(fp, name(res, i));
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
    json_names(fp, res, ni, eom_result_input_name);
    fputs(",\n      \"output_names\": ", fp);
    json_names(fp, res, no, eom_result_output_name);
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
    fputs(",\n      \"hankel_singular_values\": ", fp);
    eomcli_json_numbers(fp, eom_analysis_hsv(an), eom_analysis_hsv_count(an));
    const eom_ss *mn = eom_analysis_minimal(an);
    fprintf(fp, ",\n      \"minimal_states\": %d\n    }", mn ? eom_ss_dimension(mn, EOM_DIM_STATES) : -1);
}

static int write_results(const char *dir, const options *o, eom_json_model *model,
                         const eom_sweep *sw, const double *params, int np)
{
    FILE *fp = open_in(dir, "results.json");
    if (!fp)
        return -1;
    int n = eom_sweep_count(sw);
    fputs("{\n  \"name\": ", fp);
    eomcli_json_string(fp, eom_json_model_name(model));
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
    fputs("},\n  \"points\": [\n", fp);
    for (int i = 0; i < n; i++) {
        write_point(fp, model, params + (size_t)i * np, eom_sweep_result(sw, i),
                    eom_sweep_analysis(sw, i));
        fputs(i + 1 < n ? ",\n" : "\n", fp);
    }
    fputs("  ],\n  \"stability_boundaries\": [", fp);
    int nb = eom_sweep_boundary_count(sw);
    for (int i = 0; i < nb; i++) {
        const eom_boundary *b = eom_sweep_boundary(sw, i);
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
    return fclose(fp) == 0 ? 0 : -1;
}

/* ---- state spaces and tables ---- */

static int write_statespace(const char *dir, int i, const eom_result *res)
{
    char name[64];
    snprintf(name, sizeof name, "statespace_%03d.json", i);
    FILE *fp = open_in(dir, name);
    if (!fp)
        return -1;
    static const struct {
        const char *key;
        eom_matrix which;
    } mats[] = {{"A", EOM_A}, {"B", EOM_B}, {"C", EOM_C}, {"D", EOM_D}, {"E", EOM_E}, {"phys", EOM_PHI}};
    fputs("{\n", fp);
    for (size_t k = 0; k < sizeof mats / sizeof mats[0]; k++) {
        int r = 0, c = 0;
        const double *m = eom_result_matrix(res, mats[k].which, &r, &c);
        fprintf(fp, "  \"%s\": ", mats[k].key);
        eomcli_json_matrix(fp, m, r, c, "  ");
        fputs(k + 1 < sizeof mats / sizeof mats[0] ? ",\n" : "\n", fp);
    }
    fputs("}\n", fp);
    return fclose(fp) == 0 ? 0 : -1;
}

static void tsv_number(FILE *fp, double x)
{
    if (isfinite(x))
        fprintf(fp, "\t%.17g", x);
    else
        fputs(isnan(x) ? "\tnan" : x > 0 ? "\tinf" : "\t-inf", fp);
}

static int write_tables(const char *dir, const options *o, const eom_sweep *sw)
{
    int n = eom_sweep_count(sw), fail = 0;
    const char *pname = o->sweep_name ? o->sweep_name : "point";
    FILE *fp = open_in(dir, "eigenvalues.tsv");
    if (!fp)
        return -1;
    fprintf(fp, "# %s\tindex\tre\tim\tnatural_frequency_hz\tdamping_ratio\ttime_constant_s\twavelength_s\n", pname);
    for (int i = 0; i < n; i++) {
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        const double *e = eom_analysis_eigenvalues(an);
        for (int k = 0; k < eom_analysis_eigen_count(an); k++) {
            fprintf(fp, "%.17g\t%d", o->sweep_name ? o->values[i] : (double)i, k);
            tsv_number(fp, e[2 * k]);
            tsv_number(fp, e[2 * k + 1]);
            for (int q = 0; q < 4; q++)
                tsv_number(fp, eom_analysis_eigen_property(an, (eom_eigen_property)q)[k]);
            fputc('\n', fp);
        }
    }
    fail |= fclose(fp) != 0;
    for (int i = 0; i < n && !fail; i++) {
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        const eom_result *res = eom_sweep_result(sw, i);
        int ni = eom_result_dimension(res, EOM_DIM_INPUTS), no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
        char name[64];
        if (ni > 0 && no > 0) {
            snprintf(name, sizeof name, "frequency_response_%03d.tsv", i);
            if (!(fp = open_in(dir, name)))
                return -1;
            fputs("# frequency_hz", fp);
            for (int j = 0; j < ni; j++)
                for (int r = 0; r < no; r++)
                    fprintf(fp, "\t|%s/%s| dB\tphase %s/%s deg", eom_result_output_name(res, r),
                            eom_result_input_name(res, j), eom_result_output_name(res, r),
                            eom_result_input_name(res, j));
            fputc('\n', fp);
            const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
            size_t pm = (size_t)ni * no;
            for (int k = 0; k < eom_analysis_freq_count(an); k++) {
                fprintf(fp, "%.17g", f[k]);
                for (size_t q = 0; q < pm; q++) {
                    double re = G[2 * (q + pm * k)], im = G[2 * (q + pm * k) + 1];
                    tsv_number(fp, 20.0 * log10(hypot(re, im)));
                    tsv_number(fp, atan2(im, re) * 180.0 / 3.14159265358979323846);
                }
                fputc('\n', fp);
            }
            fail |= fclose(fp) != 0;
            snprintf(name, sizeof name, "time_response_%03d.tsv", i);
            if (!(fp = open_in(dir, name)))
                return -1;
            fputs("# time_s", fp);
            for (int j = 0; j < ni; j++)
                for (int r = 0; r < no; r++)
                    fprintf(fp, "\timpulse %s/%s\tstep %s/%s", eom_result_output_name(res, r),
                            eom_result_input_name(res, j), eom_result_output_name(res, r),
                            eom_result_input_name(res, j));
            fputc('\n', fp);
            const double *t = eom_analysis_times(an), *h = eom_analysis_impulse(an),
                         *s = eom_analysis_step(an);
            for (int k = 0; k < eom_analysis_time_count(an); k++) {
                fprintf(fp, "%.17g", t[k]);
                for (size_t q = 0; q < pm; q++) {
                    tsv_number(fp, h[q + pm * k]);
                    tsv_number(fp, s[q + pm * k]);
                }
                fputc('\n', fp);
            }
            fail |= fclose(fp) != 0;
        }
        int nb = eom_result_dimension(res, EOM_DIM_BODIES);
        if (eom_analysis_mode(an, 0)) {
            snprintf(name, sizeof name, "modes_%03d.tsv", i);
            if (!(fp = open_in(dir, name)))
                return -1;
            fputs("# mode\teigen_re\teigen_im\tbody\tx_re\tx_im\ty_re\ty_im\tz_re\tz_im\t"
                  "rx_re\trx_im\try_re\try_im\trz_re\trz_im\tcentre_x\tcentre_y\tcentre_z\t"
                  "axis_x\taxis_y\taxis_z\n", fp);
            const double *e = eom_analysis_eigenvalues(an);
            for (int k = 0; k < eom_analysis_eigen_count(an); k++) {
                const double *md = eom_analysis_mode(an, k);
                for (int b = 0; b < nb; b++) {
                    fprintf(fp, "%d", k);
                    tsv_number(fp, e[2 * k]);
                    tsv_number(fp, e[2 * k + 1]);
                    fprintf(fp, "\t%s", eom_result_body_name(res, b));
                    for (int c = 0; c < 12; c++)
                        tsv_number(fp, md[12 * b + c]);
                    const double *cn = eom_analysis_centre(an, k, b);
                    for (int c = 0; c < 6; c++)
                        tsv_number(fp, cn ? cn[c] : NAN);
                    fputc('\n', fp);
                }
            }
            fail |= fclose(fp) != 0;
        }
        fail |= write_statespace(dir, i, res) != 0;
    }
    return fail ? -1 : 0;
}

/* ---- summary ---- */

static void print_summary(const options *o, const eom_json_model *model, const eom_sweep *sw,
                          const char *dir)
{
    printf("%s\n", eom_json_model_name(model));
    if (!o->sweep_name) {
        const eom_analysis *an = eom_sweep_analysis(sw, 0);
        const double *e = eom_analysis_eigenvalues(an);
        printf("%4s %22s %22s %14s %12s %14s %14s\n", "#", "real", "imaginary", "freq (Hz)",
               "damping", "tau (s)", "lambda (s)");
        for (int k = 0; k < eom_analysis_eigen_count(an); k++) {
            printf("%4d %22.15g %22.15g", k + 1, e[2 * k], e[2 * k + 1]);
            for (int q = 0; q < 4; q++) {
                double x = eom_analysis_eigen_property(an, (eom_eigen_property)q)[k];
                printf(q == 1 ? " %12.6g" : " %14.6g", x);
            }
            putchar('\n');
        }
    } else {
        printf("sweep of %s: %d points from %.10g to %.10g\n", o->sweep_name, o->nvalues,
               o->values[0], o->values[o->nvalues - 1]);
        int nb = eom_sweep_boundary_count(sw);
        if (nb == 0)
            printf("no stability boundaries\n");
        for (int i = 0; i < nb; i++) {
            const eom_boundary *b = eom_sweep_boundary(sw, i);
            printf("stability boundary: %s = %.15g (%s, %s, eigenvalue %.6g%+.6gi)\n",
                   o->sweep_name, b->value, b->kind == EOM_BOUNDARY_COMPLEX ? "complex pair" : "real root",
                   b->direction > 0 ? "becomes unstable" : "becomes stable", b->re, b->im);
        }
    }
    printf("results: %s\n", dir);
}

/* OpenBLAS's own threads only cost time on these small matrices (and the
 * sweep has threads of its own): one thread, when the library is OpenBLAS.
 * A process-wide setting, so the command line makes it, not libeom. */
static void single_threaded_blas(void)
{
    void (*set)(int) = (void (*)(int))dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (set)
        set(1);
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
    single_threaded_blas();
    builder b;
    memset(&b, 0, sizeof b);
    eom_system *sys = NULL;
    eom_sweep *sw = NULL;
    double *params = NULL;
    status = eomcli_build(o.base.model, o.base.flags, o.base.sets, o.base.nsets, &b.model, &sys);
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
    char err[1024] = "";
    eom_sweep_options so;
    eom_sweep_options_init(&so);
    so.jobs = o.jobs;
    so.boundaries = o.sweep_name != NULL;
    so.errbuf = err;
    so.errsize = sizeof err;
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
            eomcli_report(o.base.model, st, err);
        goto done;
    }
    int np = 0;
    params = point_parameters(b.model, o.sweep_name, o.values, eom_sweep_count(sw), &np);
    char dir[4096];
    if (!params || new_folder(o.out ? o.out : "output", dir, sizeof dir) != 0) {
        fprintf(stderr, "eom run: cannot make the output folder in %s: %s\n",
                o.out ? o.out : "output", strerror(errno));
        goto done;
    }
    if (write_results(dir, &o, b.model, sw, params, np) != 0 || write_tables(dir, &o, sw) != 0) {
        fprintf(stderr, "eom run: writing into %s failed: %s\n", dir, strerror(errno));
        goto done;
    }
    if (!o.quiet && !o.noreport &&
        eomcli_write_report(dir, b.model, o.sweep_name, o.values, sw, o.pdf) != 0)
        goto done;
    if (!o.quiet && !o.noanimate &&
        eomcli_write_vrml(dir, b.model, o.sweep_name, o.values, sw) != 0)
        goto done;
    if (!o.quiet)
        print_summary(&o, b.model, sw, dir);
    status = EOMCLI_OK;
done:
    free(params);
    eom_sweep_free(sw);
    eom_json_model_free(b.model);
    eomcli_args_free(&o.base);
    free(o.values);
    free(o.sweep_name);
    return status;
}
