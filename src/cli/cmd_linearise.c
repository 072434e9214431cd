/* eom linearise: one model in, one JSON object with its state space out.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char usage_text[] =
    "usage: eom linearise MODEL.json [--set NAME=VALUE]... [--strict]\n";

static const char help_text[] =
    "\n"
    "Builds the linearised equations of motion E x' = A x + B u, y = C x + D u\n"
    "of MODEL.json and prints them as one JSON object on standard output.\n"
    "\n"
    "  --set NAME=VALUE  override parameter NAME of the model (repeatable)\n"
    "  --strict          unknown fields and keys are errors, not warnings\n"
    "  --help            show this text\n"
    "\n"
    "Exit status: 0 success, 1 the model could not be loaded or linearised,\n"
    "2 wrong arguments.\n";

typedef struct options {
    const char *model;
    int flags;
    eomcli_setting *sets;
    int nsets;
} options;

static int usage_error(const char *fmt, const char *arg)
{
    fputs("eom linearise: ", stderr);
    fprintf(stderr, fmt, arg);
    fputc('\n', stderr);
    fputs(usage_text, stderr);
    return EOMCLI_USAGE;
}

static int add_setting(options *o, const char *arg)
{
    if (eomcli_parse_setting(arg, &o->sets[o->nsets]) != 0)
        return usage_error("--set %s: expected NAME=VALUE with a number as VALUE", arg);
    o->nsets++;
    return EOMCLI_OK;
}

/* Returns EOMCLI_OK, EOMCLI_USAGE, or -1 when --help was shown. */
static int parse_args(int argc, char **argv, options *o)
{
    o->sets = calloc((size_t)argc, sizeof *o->sets);
    if (!o->sets) {
        fputs("eom linearise: out of memory\n", stderr);
        return EOMCLI_FAILED;
    }
    int only_files = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int status = EOMCLI_OK;
        if (only_files || a[0] != '-' || strcmp(a, "-") == 0) {
            if (o->model)
                return usage_error("more than one model given ('%s')", a);
            o->model = a;
        } else if (strcmp(a, "--") == 0) {
            only_files = 1;
        } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage_text, stdout);
            fputs(help_text, stdout);
            return -1;
        } else if (strcmp(a, "--strict") == 0) {
            o->flags |= EOM_JSON_STRICT;
        } else if (strcmp(a, "--set") == 0) {
            if (i + 1 >= argc)
                return usage_error("%s needs NAME=VALUE", a);
            status = add_setting(o, argv[++i]);
        } else if (strncmp(a, "--set=", 6) == 0) {
            status = add_setting(o, a + 6);
        } else {
            return usage_error("unknown option '%s'", a);
        }
        if (status)
            return status;
    }
    if (!o->model)
        return usage_error("%s", "no model file given");
    return EOMCLI_OK;
}

/* ---- the output ---- */

static void print_names(FILE *fp, const eom_result *res, int n,
                        const char *(*name)(const eom_result *, int))
{
    fputc('[', fp);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", " : "", fp);
        eomcli_json_string(fp, name(res, i));
    }
    fputc(']', fp);
}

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

static void print_matrices(FILE *fp, const eom_result *res)
{
    static const struct {
        const char *key;
        eom_matrix which;
    } mats[] = {{"A", EOM_A}, {"B", EOM_B}, {"C", EOM_C},
                {"D", EOM_D}, {"E", EOM_E}, {"phys", EOM_PHI}};
    for (size_t k = 0; k < sizeof mats / sizeof mats[0]; k++) {
        int rows = 0, cols = 0;
        const double *m = eom_result_matrix(res, mats[k].which, &rows, &cols);
        fprintf(fp, "  \"%s\": ", mats[k].key);
        eomcli_json_matrix(fp, m, rows, cols, "  ");
        fputs(",\n", fp);
    }
}

static void print_preloads(FILE *fp, const eom_result *res)
{
    int n = eom_result_preload_count(res);
    fputs("  \"preloads\": {", fp);
    for (int i = 0; i < n; i++) {
        const eom_preload *p = eom_result_preload(res, i);
        fputs(i ? ",\n    " : "\n    ", fp);
        if (p->name && p->name[0]) {
            eomcli_json_string(fp, p->name);
        } else {
            char key[32];
            snprintf(key, sizeof key, "#%d", p->item); /* unnamed: its index in the model */
            eomcli_json_string(fp, key);
        }
        fputs(": ", fp);
        eomcli_json_numbers(fp, p->values, p->count);
    }
    fputs(n ? "\n  },\n" : "},\n", fp);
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

static void print_result(FILE *fp, const eom_json_model *model, const eom_system *sys,
                         const eom_result *res)
{
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS);
    int no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    fputs("{\n  \"name\": ", fp);
    eomcli_json_string(fp, eom_result_name(res));
    fputs(",\n  \"parameters\": ", fp);
    print_parameters(fp, model);
    fprintf(fp, ",\n  \"states\": %d,\n  \"inputs\": %d,\n  \"outputs\": %d,\n",
            eom_result_dimension(res, EOM_DIM_STATES), ni, no);
    fputs("  \"input_names\": ", fp);
    print_names(fp, res, ni, eom_result_input_name);
    fputs(",\n  \"output_names\": ", fp);
    print_names(fp, res, no, eom_result_output_name);
    fputs(",\n", fp);
    print_matrices(fp, res);
    print_preloads(fp, res);
    print_deflections(fp, res);
    print_warnings(fp, sys);
    fputs("}\n", fp);
}

static int linearise(const options *o)
{
    eom_json_model *model;
    eom_system *sys;
    int code = eomcli_build(o->model, o->flags, o->sets, o->nsets, &model, &sys);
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
        print_result(stdout, model, sys, res);
        if (fflush(stdout) != 0 || ferror(stdout)) {
            fputs("eom: cannot write the output\n", stderr);
            code = EOMCLI_FAILED;
        }
    }
    eom_result_free(res);
    eom_system_free(sys);
    eom_json_model_free(model);
    return code;
}

int eomcli_cmd_linearise(int argc, char **argv)
{
    options o = {0};
    int code = parse_args(argc, argv, &o);
    if (code == EOMCLI_OK)
        code = linearise(&o);
    else if (code < 0)
        code = EOMCLI_OK; /* --help */
    eomcli_free_settings(o.sets, o.nsets);
    return code;
}
