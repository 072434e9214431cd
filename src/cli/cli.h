/* eom command line: what the subcommands share.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_CLI_H
#define EOM_CLI_H

#include <stdio.h>

#include "eom/eom_json.h"

/* Exit statuses of every subcommand. */
enum { EOMCLI_OK = 0, EOMCLI_FAILED = 1, EOMCLI_USAGE = 2 };

/* A subcommand: argv[0] is its name. */
int eomcli_cmd_linearise(int argc, char **argv);
int eomcli_cmd_run(int argc, char **argv);
int eomcli_cmd_study(int argc, char **argv); /* with libeom-study */

/* "eom: FILE: MESSAGE" on stderr; the file name is not repeated when the
 * library message already starts with it.  An empty message is replaced
 * by eom_strerror(status). */
void eomcli_report(const char *path, int status, const char *message);

/* One --set NAME=VALUE. */
typedef struct eomcli_setting {
    char *name;
    double value;
} eomcli_setting;

/* Parses "NAME=VALUE" (VALUE read by strtod, all of it).  Returns 0, or -1
 * with nothing allocated. */
int eomcli_parse_setting(const char *arg, eomcli_setting *out);
void eomcli_free_settings(eomcli_setting *s, int n);

/* The arguments every model-reading subcommand takes: the model file,
 * --set NAME=VALUE (also --set=...), --strict, --help and --. */
typedef struct eomcli_args {
    const char *command;    /* "linearise": messages start "eom linearise: " */
    const char *usage_text; /* printed after usage errors and by --help */
    const char *help_text;  /* printed by --help after the usage */
    const char *model;
    int flags;              /* EOM_JSON_STRICT */
    eomcli_setting *sets;
    int nsets;
    int only_files;         /* after "--" */
} eomcli_args;

/* Room for argc settings; EOMCLI_FAILED (reported) when memory runs out. */
int eomcli_args_init(eomcli_args *a, const char *command, const char *usage_text,
                     const char *help_text, int argc);
void eomcli_args_free(eomcli_args *a);
/* "eom COMMAND: " + fmt (with arg) + the usage on stderr; EOMCLI_USAGE. */
int eomcli_usage_error(const eomcli_args *a, const char *fmt, const char *arg);
/* Takes argv[*i] when it is one of the shared arguments (advancing *i past
 * a separate value): 1 taken, 0 not one of them, EOMCLI_USAGE, or -1 when
 * --help was shown. */
int eomcli_take_arg(eomcli_args *a, int argc, char **argv, int *i);
/* After the loop: EOMCLI_OK, or a usage error when no model was given. */
int eomcli_args_done(const eomcli_args *a);

/* Loads path, applies the settings and builds a system.  On failure
 * reports the error and returns EOMCLI_FAILED with *model and *sys NULL. */
int eomcli_build(const char *path, int flags, const eomcli_setting *s, int n,
                 eom_json_model **model, eom_system **sys);

/* JSON output: a string with escapes, a number ("%.17g", null when not
 * finite), an array of n numbers ("[]" for NULL), and a matrix
 * (column-major, rows x cols) as an array of rows, one row a line, "[]"
 * when empty. */
void eomcli_json_string(FILE *fp, const char *s);
void eomcli_json_number(FILE *fp, double x);
void eomcli_json_numbers(FILE *fp, const double *x, int n);
void eomcli_json_matrix(FILE *fp, const double *m, int rows, int cols, const char *indent);

#endif
