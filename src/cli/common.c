/* eom command line: error reports, --set, loading, JSON output.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _GNU_SOURCE /* RTLD_DEFAULT */

#include <dlfcn.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "eom/eom_analysis.h"

void eomcli_report(const char *path, int status, const char *message)
{
    if (strcmp(path, "-") == 0)
        path = EOMCLI_STDIN_NAME;
    if (!message || !message[0])
        message = eom_strerror(status); /* better than nothing */
    size_t n = strlen(path);
    if (strncmp(message, path, n) == 0 && message[n] == ':')
        fprintf(stderr, "eom: %s\n", message);
    else
        fprintf(stderr, "eom: %s: %s\n", path, message);
}

int eomcli_parse_setting(const char *arg, eomcli_setting *out)
{
    const char *eq = strchr(arg, '=');
    if (!eq || eq == arg || eq[1] == '\0')
        return -1;
    char *end;
    out->value = eomb_strtod(eq + 1, &end); /* '.' whatever the locale */
    out->is_number = *end == '\0';
    out->text = eq + 1;
    size_t n = (size_t)(eq - arg);
    out->name = malloc(n + 1);
    if (!out->name)
        return -1;
    memcpy(out->name, arg, n);
    out->name[n] = '\0';
    return 0;
}

void eomcli_free_settings(eomcli_setting *s, int n)
{
    for (int i = 0; s && i < n; i++)
        free(s[i].name);
    free(s);
}

/* The whole of standard input, NUL-terminated, or NULL (errno set). */
static char *read_stdin(void)
{
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        n += fread(buf + n, 1, cap - n - 1, stdin);
        if (ferror(stdin) || feof(stdin))
            break;
        char *bigger = realloc(buf, 2 * cap);
        if (!bigger)
            free(buf);
        buf = bigger;
        cap *= 2;
    }
    if (buf && ferror(stdin)) {
        free(buf);
        return NULL;
    }
    if (buf)
        buf[n] = '\0';
    return buf;
}

/* The model file, or standard input for "-" (messages name it <stdin>). */
static int load_model(eom_json_model *model, const char *path, int flags)
{
    if (strcmp(path, "-") != 0)
        return eom_json_model_load_file(model, path, flags);
    char *text = read_stdin();
    if (!text) {
        eomcli_report(EOMCLI_STDIN_NAME, EOM_ERR_IO, "cannot read standard input");
        return EOM_ERR_IO;
    }
    int status = eom_json_model_load_string(model, text, EOMCLI_STDIN_NAME, flags);
    free(text);
    return status;
}

int eomcli_build(const eomcli_args *a, eom_json_model **model, eom_system **sys)
{
    const char *path = a->model;
    const eomcli_setting *s = a->sets;
    *sys = NULL;
    *model = eom_json_model_create();
    if (!*model) {
        eomcli_report(path, EOM_ERR_NOMEM, "out of memory");
        return EOMCLI_FAILED;
    }
    int status = eom_json_model_set_coordinates(*model, a->coordinates);
    if (!status)
        status = load_model(*model, path, a->flags);
    for (int i = 0; i < a->nsets && !status; i++)
        status = s[i].is_number ? eom_json_model_set_parameter(*model, s[i].name, s[i].value)
                                : eom_json_model_set_parameter_text(*model, s[i].name, s[i].text);
    if (!status)
        status = eom_json_model_build(*model, sys);
    if (status) {
        eomcli_report(path, status, eom_json_errmsg(*model));
        eom_json_model_free(*model);
        *model = NULL;
        return EOMCLI_FAILED;
    }
    return EOMCLI_OK;
}

void eomcli_json_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    const unsigned char *p = (const unsigned char *)(s ? s : "");
    size_t left = strlen((const char *)p);
    while (*p) {
        int len = eomb_utf8_char(p, left);
        if (len == 0) {
            fputs("\\ufffd", fp); /* the replacement character: output stays UTF-8 */
            len = 1;
        } else if (len > 1) {
            fwrite(p, 1, (size_t)len, fp);
        } else {
            switch (*p) {
            case '"': fputs("\\\"", fp); break;
            case '\\': fputs("\\\\", fp); break;
            case '\n': fputs("\\n", fp); break;
            case '\r': fputs("\\r", fp); break;
            case '\t': fputs("\\t", fp); break;
            default:
                if (*p < 0x20)
                    fprintf(fp, "\\u%04x", *p);
                else
                    fputc(*p, fp);
            }
        }
        p += len;
        left -= (size_t)len;
    }
    fputc('"', fp);
}

void eomcli_json_number(FILE *fp, double x)
{
    char buf[EOMB_NUMBER_MAX];
    if (isfinite(x) && eomb_fmt_shortest(buf, sizeof buf, x) > 0)
        fputs(buf, fp);
    else
        fputs("null", fp);
}

void eomcli_tsv_number_text(char buf[EOMB_NUMBER_MAX], double x)
{
    /* + 0.0: tables print "0", not "-0" (a sign a reader takes for a
     * meaning; JSON keeps the bits); "nan", "inf", "-inf" too */
    eomb_fmt_shortest(buf, EOMB_NUMBER_MAX, x + 0.0);
}

void eomcli_tsv_number(FILE *fp, double x)
{
    char buf[EOMB_NUMBER_MAX];
    eomcli_tsv_number_text(buf, x);
    fputs(buf, fp);
}

void eomcli_tsv_text(FILE *fp, const char *s)
{
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
        switch (*p) {
        case '\\': fputs("\\\\", fp); break;
        case '\t': fputs("\\t", fp); break;
        case '\n': fputs("\\n", fp); break;
        case '\r': fputs("\\r", fp); break;
        default:
            if (*p < 0x20 || *p == 0x7f || *p == '#')
                fprintf(fp, "\\x%02x", *p);
            else
                fputc(*p, fp);
        }
    }
}

void eomcli_json_numbers(FILE *fp, const double *x, int n)
{
    fputc('[', fp);
    for (int i = 0; x && i < n; i++) {
        if (i)
            fputs(", ", fp);
        eomcli_json_number(fp, x[i]);
    }
    fputc(']', fp);
}

void eomcli_json_names(FILE *fp, const eom_result *res, int n,
                       const char *(*name)(const eom_result *, int))
{
    fputc('[', fp);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", " : "", fp);
        eomcli_json_string(fp, name(res, i));
    }
    fputc(']', fp);
}

static void json_state_space(FILE *fp, const eomcli_ss_source *s, const char *after)
{
    static const struct {
        const char *key;
        eom_matrix which;
    } mats[] = {{"A", EOM_A}, {"B", EOM_B}, {"C", EOM_C},
                {"D", EOM_D}, {"E", EOM_E}, {"phys", EOM_PHI}};
    size_t n = sizeof mats / sizeof mats[0];
    fputs("  \"state_names\": [", fp);
    for (int i = 0; i < s->states; i++) {
        fputs(i ? ", " : "", fp);
        eomcli_json_string(fp, s->state_name(s->src, i));
    }
    fputs("],\n", fp);
    for (size_t k = 0; k < n; k++) {
        int rows = 0, cols = 0;
        const double *m = s->matrix(s->src, mats[k].which, &rows, &cols);
        fprintf(fp, "  \"%s\": ", mats[k].key);
        eomcli_json_matrix(fp, m, rows, cols, "  ");
        fputs(k + 1 < n ? ",\n" : after, fp);
    }
}

/* The accessors of eom.h and eom_analysis.h in the one signature of
 * eomcli_ss_source. */
static const double *result_matrix(const void *src, eom_matrix which, int *rows, int *cols)
{
    return eom_result_matrix(src, which, rows, cols);
}
static const char *result_state(const void *src, int i) { return eom_result_state_name(src, i); }
static const double *ss_matrix(const void *src, eom_matrix which, int *rows, int *cols)
{
    return eom_ss_matrix(src, which, rows, cols);
}
static const char *ss_state(const void *src, int i) { return eom_ss_state_name(src, i); }
const char *eomcli_result_input_name(const void *res, int i)
{
    return eom_result_input_name(res, i);
}
const char *eomcli_result_output_name(const void *res, int i)
{
    return eom_result_output_name(res, i);
}

eomcli_ss_source eomcli_result_source(const eom_result *res)
{
    eomcli_ss_source s = {res, eom_result_dimension(res, EOM_DIM_STATES), result_matrix,
                          result_state};
    return s;
}

eomcli_ss_source eomcli_ss_source_of(const eom_ss *ss)
{
    eomcli_ss_source s = {ss, eom_ss_dimension(ss, EOM_DIM_STATES), ss_matrix, ss_state};
    return s;
}

void eomcli_json_state_space(FILE *fp, const eom_result *res, const char *after)
{
    eomcli_ss_source s = eomcli_result_source(res);
    json_state_space(fp, &s, after);
}

void eomcli_json_ss(FILE *fp, const eom_ss *ss, const char *after)
{
    eomcli_ss_source s = eomcli_ss_source_of(ss);
    json_state_space(fp, &s, after);
}

void eomcli_json_matrix(FILE *fp, const double *m, int rows, int cols, const char *indent)
{
    if (!m || rows <= 0 || cols <= 0) {
        fputs("[]", fp);
        return;
    }
    fputs("[\n", fp);
    for (int i = 0; i < rows; i++) {
        fprintf(fp, "%s  [", indent);
        for (int j = 0; j < cols; j++) {
            if (j)
                fputs(", ", fp);
            eomcli_json_number(fp, m[i + (size_t)j * (size_t)rows]);
        }
        fprintf(fp, "]%s\n", i + 1 < rows ? "," : "");
    }
    fprintf(fp, "%s]", indent);
}

/* ---- the arguments shared by the subcommands ---- */

int eomcli_args_init(eomcli_args *a, const char *command, const char *usage_text,
                     const char *help_text, int argc)
{
    memset(a, 0, sizeof *a);
    a->command = command;
    a->usage_text = usage_text;
    a->help_text = help_text;
    a->coordinates = EOM_COORDINATES_DEFAULT;
    a->sets = calloc((size_t)argc + 1, sizeof *a->sets);
    if (!a->sets) {
        fprintf(stderr, "eom %s: out of memory\n", command);
        return EOMCLI_FAILED;
    }
    return EOMCLI_OK;
}

void eomcli_args_free(eomcli_args *a)
{
    eomcli_free_settings(a->sets, a->nsets);
    a->sets = NULL;
    a->nsets = 0;
}

int eomcli_usage_error(const eomcli_args *a, const char *fmt, const char *arg)
{
    fprintf(stderr, "eom %s: ", a->command);
    fprintf(stderr, fmt, arg);
    fputc('\n', stderr);
    fputs(a->usage_text, stderr);
    return EOMCLI_USAGE;
}

static int take_setting(eomcli_args *a, const char *arg)
{
    if (eomcli_parse_setting(arg, &a->sets[a->nsets]) != 0)
        return eomcli_usage_error(a, "--set %s: expected NAME=VALUE (VALUE a number or an expression)", arg);
    a->nsets++;
    return 1;
}

int eomcli_take_arg(eomcli_args *a, int argc, char **argv, int *i)
{
    const char *arg = argv[*i];
    if (a->only_files || arg[0] != '-' || strcmp(arg, "-") == 0) {
        if (a->model)
            return eomcli_usage_error(a, "more than one model given ('%s')", arg);
        a->model = arg;
        return 1;
    }
    if (strcmp(arg, "--") == 0) {
        a->only_files = 1;
        return 1;
    }
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
        fputs(a->usage_text, stdout);
        fputs(a->help_text, stdout);
        return -1;
    }
    if (strcmp(arg, "--lenient") == 0) {
        a->flags |= EOM_JSON_LENIENT;
        return 1;
    }
    if (strcmp(arg, "--strict") == 0) { /* the default; kept for old scripts */
        a->flags &= ~EOM_JSON_LENIENT;
        return 1;
    }
    int missing = 0;
    const char *coords = eomcli_option_value("--coordinates", argc, argv, i, &missing);
    if (coords && (strcmp(coords, "physical") == 0 || strcmp(coords, "orthonormal") == 0)) {
        a->coordinates = strcmp(coords, "physical") == 0 ? EOM_COORDINATES_PHYSICAL
                                                         : EOM_COORDINATES_ORTHONORMAL;
        return 1;
    }
    if (coords || missing)
        return eomcli_usage_error(a, "--coordinates needs physical or orthonormal, not '%s'",
                                  coords ? coords : "");
    if (strcmp(arg, "--set") == 0) {
        if (*i + 1 >= argc)
            return eomcli_usage_error(a, "%s needs NAME=VALUE", arg);
        return take_setting(a, argv[++*i]);
    }
    if (strncmp(arg, "--set=", 6) == 0)
        return take_setting(a, arg + 6);
    return 0;
}

int eomcli_args_done(const eomcli_args *a)
{
    return a->model ? EOMCLI_OK : eomcli_usage_error(a, "%s", "no model file given");
}

const char *eomcli_option_value(const char *name, int argc, char **argv, int *i, int *missing)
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

void eomcli_point_caption(const eom_json_model *model, const char *name, double value,
                          char *buf, size_t size)
{
    char num[EOMB_NUMBER_MAX];
    if (!name) {
        snprintf(buf, size, "%s", "");
        return;
    }
    eomb_fmt_shortest(num, sizeof num, value == 0.0 ? 0.0 : value); /* no "-0" */
    const char *units = eom_json_model_parameter_units(
        model, eom_json_model_parameter_index(model, name));
    snprintf(buf, size, "%s = %s%s%s", name, num, units && units[0] ? " " : "", units ? units : "");
}

void eomcli_single_threaded_blas(void)
{
    void (*set)(int) = (void (*)(int))dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (!set)
        return;
    set(1);
    /* OpenBLAS's own call before a fork: it joins the server threads, which
     * otherwise spin (sched_yield) on a core of their own for the first
     * 2^28 cycles of the process, about 0.13 s here, against the caller's
     * threads; a later threaded call would start them again.  Exported by
     * libopenblas but declared in no header: optional (without it, only
     * speed is lost). */
    int (*stop_servers)(void) = (int (*)(void))dlsym(RTLD_DEFAULT, "blas_thread_shutdown_");
    if (stop_servers)
        stop_servers();
}
