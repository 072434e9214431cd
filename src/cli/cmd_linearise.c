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

/* Returns EOMCLI_OK, EOMCLI_USAGE, EOMCLI_FAILED, or -1 when --help was
 * shown. */
static int parse_args(int argc, char **argv, eomcli_args *o)
{
    int st = eomcli_args_init(o, "linearise", usage_text, help_text, argc);
    for (int i = 1; i < argc && !st; i++) {
        int taken = eomcli_take_arg(o, argc, argv, &i);
        if (taken == 0)
            return eomcli_usage_error(o, "unknown option '%s'", argv[i]);
        if (taken != 1)
            return taken;
    }
    return st ? st : eomcli_args_done(o);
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

static int linearise(const eomcli_args *o)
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
    eomcli_args o;
    int code = parse_args(argc, argv, &o);
    if (code == EOMCLI_OK)
        code = linearise(&o);
    else if (code < 0)
        code = EOMCLI_OK; /* --help */
    eomcli_args_free(&o);
    return code;
}
