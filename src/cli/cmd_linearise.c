/* eom linearise: one model in, one JSON object with its state space out.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L /* strdup */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "eom/eom_analysis.h"

static const char usage_text[] =
    "usage: eom linearise MODEL.json [--set NAME=VALUE]... [--lenient] [--output FILE]\n"
    "                     [--format json|mat] [--explicit] [--coordinates physical|orthonormal]\n";

static const char help_text[] =
    "\n"
    "Builds the linearised equations of motion E x' = A x + B u, y = C x + D u\n"
    "of MODEL.json and prints them as one JSON object on standard output.\n"
    "\n"
    "  --set NAME=VALUE  override parameter NAME of the model (repeatable)\n"
    "  --lenient         unknown fields, keys and item types are warnings, not errors\n"
    "  --output FILE     write the JSON into FILE (complete, or not at all)\n"
    "                    instead of standard output\n"
    "  --format FORMAT   json (the default) or mat: A, B, C, D, E and the state,\n"
    "                    input and output names as a MAT-file (level 5) into\n"
    "                    the --output FILE\n"
    "  --explicit        the explicit form x' = A x + B u (E = I): the algebraic\n"
    "                    states (inputs, massless motions) eliminated, the\n"
    "                    others kept with their names\n"
    "  --coordinates orthonormal  the orthonormal states of EoM, q1 .., w1 ..,\n"
    "                    instead of the named physical ones (coordinate items,\n"
    "                    body motions, their rates: the default)\n"
    "  --help            show this text\n"
    "\n"
    "Exit status: 0 success, 1 the model could not be loaded or linearised,\n"
    "2 wrong arguments.\n";

/* Returns EOMCLI_OK, EOMCLI_USAGE, EOMCLI_FAILED, or -1 when --help was
 * shown.  *output: the --output file, or NULL; *mat: --format mat;
 * *explicit_form: --explicit. */
static int parse_args(int argc, char **argv, eomcli_args *o, const char **output, int *mat,
                      int *explicit_form)
{
    int st = eomcli_args_init(o, "linearise", usage_text, help_text, argc);
    *output = NULL;
    *mat = *explicit_form = 0;
    for (int i = 1; i < argc && !st; i++) {
        int taken = eomcli_take_arg(o, argc, argv, &i), missing = 0;
        if (taken == 1)
            continue;
        if (taken != 0)
            return taken;
        if (strcmp(argv[i], "--explicit") == 0) {
            *explicit_form = 1;
            continue;
        }
        const char *format = eomcli_option_value("--format", argc, argv, &i, &missing);
        if (format && (strcmp(format, "json") == 0 || strcmp(format, "mat") == 0)) {
            *mat = strcmp(format, "mat") == 0;
            continue;
        }
        if (format || missing)
            return eomcli_usage_error(o, "--format needs json or mat, not '%s'",
                                      format ? format : "");
        const char *val = eomcli_option_value("--output", argc, argv, &i, &missing);
        if (val && val[0])
            *output = val;
        else
            return eomcli_usage_error(o, missing || val ? "%s needs a file name"
                                                        : "unknown option '%s'", argv[i]);
    }
    if (!st && *mat && !*output)
        return eomcli_usage_error(o, "%s needs --output FILE", "--format mat");
    return st ? st : eomcli_args_done(o);
}

/* ---- the output ---- */

static void print_parameters(FILE *fp, const eom_json_model *model)
{
    int n = eom_json_model_parameter_count(model);
    fputc('{', fp);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", " : "", fp);
        eomcli_json_string(fp, eom_json_model_parameter_name(model, i));
        fputs(": ", fp);
        eomcli_json_number(fp, eom_json_model_parameter_value(model, i));
    }
    fputc('}', fp);
}

typedef struct preload_key {
    char *text;
    int preload; /* its index in the result */
} preload_key;

static int compare_keys(const void *a, const void *b)
{
    const preload_key *x = a, *y = b;
    int c = strcmp(x->text, y->text);
    return c ? c : (x->preload > y->preload) - (x->preload < y->preload);
}

/* "KEY#ITEM" in place of key (freed); NULL when memory runs out. */
static char *with_item(char *key, int item)
{
    size_t n = strlen(key) + 16;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s#%d", key, item);
    free(key);
    return s;
}

/* The keys of "preloads", one per preload, all different (the rule of the
 * Python binding, StateSpace.preloads): the item's name, "#ITEM" for an
 * unnamed item; a key that an earlier preload already has gets "#ITEM"
 * appended, again until it is unique.  Sorting finds the repeats, so a
 * model of 10^5 items costs n log n.  NULL when memory runs out. */
static char **preload_keys(const eom_result *res, int n)
{
    char **keys = calloc((size_t)n + 1, sizeof *keys);
    preload_key *order = malloc(((size_t)n + 1) * sizeof *order);
    unsigned char *repeat = malloc((size_t)n + 1);
    int ok = keys && order && repeat;
    for (int i = 0; ok && i < n; i++) {
        const eom_preload *p = eom_result_preload(res, i);
        if (p->name && p->name[0]) {
            keys[i] = strdup(p->name);
        } else if ((keys[i] = malloc(16))) {
            snprintf(keys[i], 16, "#%d", p->item); /* unnamed: its index in the model */
        }
        ok = keys[i] != NULL;
    }
    for (int again = 1; ok && again;) {
        for (int i = 0; i < n; i++)
            order[i] = (preload_key){keys[i], i};
        qsort(order, (size_t)n, sizeof *order, compare_keys);
        again = 0;
        for (int j = 0; j < n; j++)
            repeat[order[j].preload] = j > 0 && strcmp(order[j - 1].text, order[j].text) == 0;
        for (int i = 0; ok && i < n; i++)
            if (repeat[i]) {
                keys[i] = with_item(keys[i], eom_result_preload(res, i)->item);
                ok = keys[i] != NULL;
                again = 1;
            }
    }
    free(order);
    free(repeat);
    if (!ok && keys) {
        for (int i = 0; i < n; i++)
            free(keys[i]);
        free(keys);
        keys = NULL;
    }
    return keys;
}

static int print_preloads(FILE *fp, const eom_result *res)
{
    int n = eom_result_preload_count(res);
    char **keys = preload_keys(res, n);
    if (!keys)
        return EOMCLI_FAILED;
    fputs("  \"preloads\": {", fp);
    for (int i = 0; i < n; i++) {
        const eom_preload *p = eom_result_preload(res, i);
        fputs(i ? ",\n    " : "\n    ", fp);
        eomcli_json_string(fp, keys[i]);
        fputs(": ", fp);
        eomcli_json_numbers(fp, p->values, p->count);
        free(keys[i]);
    }
    free(keys);
    fputs(n ? "\n  },\n" : "},\n", fp);
    return EOMCLI_OK;
}

static void print_deflections(FILE *fp, const eom_result *res)
{
    int n = eom_result_dimension(res, EOM_DIM_BODIES);
    fputs("  \"deflections\": {", fp);
    for (int i = 0; i < n; i++) {
        fputs(i ? ",\n    " : "\n    ", fp);
        eomcli_json_string(fp, eom_result_body_name(res, i));
        fputs(": ", fp);
        eomcli_json_numbers(fp, eom_result_deflection(res, i), 6);
    }
    fputs(n ? "\n  },\n" : "},\n", fp);
}

/* Every warning raised on sys: the loader's and the linearisation's. */
static void print_warnings(FILE *fp, const eom_system *sys)
{
    int n = eom_warning_count(sys);
    fputs("  \"warnings\": [", fp);
    for (int i = 0; i < n; i++) {
        fputs(i ? ",\n    " : "\n    ", fp);
        eomcli_json_string(fp, eom_warning(sys, i));
    }
    fputs(n ? "\n  ]\n" : "]\n", fp);
}

/* ex: the explicit form (--explicit), or NULL. */
static int print_result(FILE *fp, const eom_json_model *model, const eom_system *sys,
                        const eom_result *res, const eom_ss *ex)
{
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS);
    int no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    fputs("{\n  \"name\": ", fp);
    eomcli_json_string(fp, eom_result_name(res));
    fputs(",\n  \"parameters\": ", fp);
    print_parameters(fp, model);
    fprintf(fp, ",\n  \"states\": %d,\n  \"inputs\": %d,\n  \"outputs\": %d,\n",
            ex ? eom_ss_dimension(ex, EOM_DIM_STATES) : eom_result_dimension(res, EOM_DIM_STATES),
            ni, no);
    fputs("  \"input_names\": ", fp);
    eomcli_json_names(fp, res, ni, eom_result_input_name);
    fputs(",\n  \"output_names\": ", fp);
    eomcli_json_names(fp, res, no, eom_result_output_name);
    fputs(",\n", fp);
    if (ex)
        eomcli_json_ss(fp, ex, ",\n");
    else
        eomcli_json_state_space(fp, res, ",\n");
    if (print_preloads(fp, res) != EOMCLI_OK) {
        fputs("eom linearise: out of memory\n", stderr);
        return EOMCLI_FAILED;
    }
    print_deflections(fp, res);
    print_warnings(fp, sys);
    fputs("}\n", fp);
    return EOMCLI_OK;
}

typedef struct linearised {
    const eom_json_model *model;
    const eom_system *sys;
    const eom_result *res;
    const eom_ss *ex;
} linearised;

static int print_linearised(FILE *fp, const void *ctx)
{
    const linearised *l = ctx;
    return print_result(fp, l->model, l->sys, l->res, l->ex);
}

/* Into output (written under a temporary name, renamed when complete), or
 * onto standard output (main checks that it got there). */
static int write_result(const char *output, const eom_json_model *model, const eom_system *sys,
                        const eom_result *res, const eom_ss *ex)
{
    linearised l = {model, sys, res, ex};
    if (!output)
        return print_linearised(stdout, &l);
    return eomcli_write_file("linearise", output, print_linearised, &l) ? EOMCLI_FAILED
                                                                         : EOMCLI_OK;
}

/* The explicit form of res into *ex; reports and returns EOMCLI_FAILED. */
static int explicit_form(const char *path, const eom_result *res, eom_ss **ex)
{
    eom_ss *ss = NULL;
    int status = eom_ss_from_result(res, &ss);
    if (!status)
        status = eom_ss_explicit(ss, 0.0, ex);
    eom_ss_free(ss);
    if (!status)
        return EOMCLI_OK;
    eomcli_report(path, status,
                  status == EOM_ERR_UNSUPPORTED
                      ? "--explicit: the algebraic states are not determined by the equations "
                        "(index above 1): there is no explicit form"
                      : "--explicit: the explicit form could not be computed");
    return EOMCLI_FAILED;
}

static int linearise(const eomcli_args *o, const char *output, int mat, int want_explicit)
{
    eom_json_model *model;
    eom_system *sys;
    int code = eomcli_build(o, &model, &sys);
    if (code)
        return code;
    eom_result *res = NULL;
    int status = eom_linearise(sys, &res);
    if (status != EOM_OK) {
        eomcli_report(o->model, status, eom_errmsg(sys));
        code = EOMCLI_FAILED;
    } else {
        /* Also on stderr: whoever reads only the JSON may miss them. */
        for (int i = 0; i < eom_warning_count(sys); i++)
            fprintf(stderr, "eom: warning: %s\n", eom_warning(sys, i));
        eom_ss *ex = NULL;
        code = want_explicit ? explicit_form(o->model, res, &ex) : EOMCLI_OK;
        if (!code)
            code = mat ? eomcli_write_mat(output, res, ex) : write_result(output, model, sys, res, ex);
        eom_ss_free(ex);
    }
    eom_result_free(res);
    eom_system_free(sys);
    eom_json_model_free(model);
    return code;
}

int eomcli_cmd_linearise(int argc, char **argv)
{
    eomcli_args o;
    const char *output;
    int mat, want_explicit;
    int code = parse_args(argc, argv, &o, &output, &mat, &want_explicit);
#ifdef EOM_HELPER_MATIO
    /* --format mat as these arguments mean it: libmatio is in eom-hdf5 */
    if (code == EOMCLI_OK && mat) {
        eomcli_args_free(&o);
        return eomcli_run_in_helper(argc, argv);
    }
#endif
    if (code == EOMCLI_OK)
        code = linearise(&o, output, mat, want_explicit);
    else if (code < 0)
        code = EOMCLI_OK; /* --help */
    eomcli_args_free(&o);
    return code;
}
