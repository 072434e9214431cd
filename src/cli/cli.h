/* eom command line: what the subcommands share.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_CLI_H
#define EOM_CLI_H

#include <stdio.h>
#include <sys/types.h>

#include "base/file.h"
#include "base/text.h"
#include "eom/eom_json.h"

/* Exit statuses of every subcommand. */
enum { EOMCLI_OK = 0, EOMCLI_FAILED = 1, EOMCLI_USAGE = 2 };

/* A subcommand: argv[0] is its name. */
int eomcli_cmd_linearise(int argc, char **argv);
int eomcli_cmd_run(int argc, char **argv);
int eomcli_cmd_study(int argc, char **argv); /* with libeom-study */
/* eom built without HDF5 and libmatio (EOM_HDF5_HELPER, main.c): runs the
 * subcommand argv in the program eom-hdf5 instead (execv); returns only
 * when that fails, EOMCLI_FAILED having said why. */
int eomcli_run_in_helper(int argc, char **argv);

/* eom --version: the library's version, then its dependencies' as linked
 * (versions.c). */
void eomcli_print_versions(FILE *fp);

/* "eom: FILE: MESSAGE" on stderr; the file name is not repeated when the
 * library message already starts with it.  An empty message is replaced
 * by eom_strerror(status). */
void eomcli_report(const char *path, int status, const char *message);

/* One --set NAME=VALUE. */
typedef struct eomcli_setting {
    char *name;
    const char *text; /* VALUE as given (borrowed from argv) */
    double value;     /* when is_number */
    int is_number;    /* VALUE is a number in full; else an expression */
} eomcli_setting;

/* The name messages give the model read from standard input ("-"). */
#define EOMCLI_STDIN_NAME "<stdin>"

/* Parses "NAME=VALUE": VALUE read by strtod when it is a number in full,
 * else kept as an expression for eom_json_model_set_parameter_text.
 * Returns 0, or -1 with nothing allocated. */
int eomcli_parse_setting(const char *arg, eomcli_setting *out);
void eomcli_free_settings(eomcli_setting *s, int n);

/* The arguments every model-reading subcommand takes: the model file,
 * --set NAME=VALUE (also --set=...), --lenient (--strict), --coordinates
 * physical|orthonormal, --help and --. */
typedef struct eomcli_args {
    const char *command;    /* "linearise": messages start "eom linearise: " */
    const char *usage_text; /* printed after usage errors and by --help */
    const char *help_text;  /* printed by --help after the usage */
    const char *model;
    int flags;              /* the loader's: EOM_JSON_LENIENT */
    eom_coordinates coordinates; /* --coordinates; EOM_COORDINATES_DEFAULT without it */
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
/* An option with a value, "--NAME VALUE" or "--NAME=VALUE", at argv[*i]:
 * its value (advancing *i past a separate one), or NULL when argv[*i] is
 * not that option or (*missing set) it is the last argument. */
const char *eomcli_option_value(const char *name, int argc, char **argv, int *i, int *missing);
/* After the loop: EOMCLI_OK, or a usage error when no model was given. */
int eomcli_args_done(const eomcli_args *a);

/* Loads a's model with a's flags and coordinates, applies a's settings
 * and builds a system.  On failure reports the error and returns
 * EOMCLI_FAILED with *model and *sys NULL. */
int eomcli_build(const eomcli_args *a, eom_json_model **model, eom_system **sys);

/* OpenBLAS's own threads only cost time on a model's small matrices, and
 * eom run and eom study have threads of their own: one BLAS thread, and
 * OpenBLAS's idle server threads stopped, when the library is OpenBLAS
 * (docs/performance.md).  A process-wide setting, so the command line
 * makes it, never libeom. */
void eomcli_single_threaded_blas(void);

/* "NAME = VALUE UNITS" (the units of the model's parameter name, if any;
 * VALUE in the shortest round-trip form) into buf; "" when name is NULL. */
void eomcli_point_caption(const eom_json_model *model, const char *name, double value,
                          char *buf, size_t size);

/* JSON output: a string with escapes (always valid UTF-8: a byte that is
 * not part of a UTF-8 character is written as \ufffd), a number (the
 * shortest form that reads back as the same double, in the "C" locale;
 * null when not finite), an array of n numbers ("[]" for NULL), and a
 * matrix (column-major, rows x cols) as an array of rows, one row a line,
 * "[]" when empty. */
void eomcli_json_string(FILE *fp, const char *s);
void eomcli_json_number(FILE *fp, double x);
void eomcli_json_numbers(FILE *fp, const double *x, int n);
void eomcli_json_matrix(FILE *fp, const double *m, int rows, int cols, const char *indent);
/* An array of the n names name(res, i). */
void eomcli_json_names(FILE *fp, const eom_result *res, int n,
                       const char *(*name)(const eom_result *, int));
/* The members "state_names", "A", "B", "C", "D", "E", "phys" of an
 * object, one a line with a comma between, then after (",\n" or "\n"). */
void eomcli_json_state_space(FILE *fp, const eom_result *res, const char *after);
/* The same for a state space (eom linearise --explicit); a state without
 * a name is written as "". */
struct eom_ss;
void eomcli_json_ss(FILE *fp, const struct eom_ss *ss, const char *after);

/* A state space read through accessors of one signature, whether a result
 * of eom_linearise or an eom_ss (its explicit form), so that the JSON and
 * MAT-file writers have one code for both. */
typedef const char *(*eomcli_name_of)(const void *src, int index);
typedef struct eomcli_ss_source {
    const void *src; /* the eom_result or eom_ss */
    int states;
    const double *(*matrix)(const void *src, eom_matrix which, int *rows, int *cols);
    eomcli_name_of state_name;
} eomcli_ss_source;
eomcli_ss_source eomcli_result_source(const eom_result *res);
eomcli_ss_source eomcli_ss_source_of(const struct eom_ss *ss);
/* eom_result_input_name and eom_result_output_name as eomcli_name_of. */
const char *eomcli_result_input_name(const void *res, int index);
const char *eomcli_result_output_name(const void *res, int index);

/* Table output (tab-separated): text with '\\', tab, newline, CR, '#' and
 * the other control characters written as \\, \t, \n, \r, \x23 and
 * \xHH, so that a name never splits a column or a line nor starts a
 * comment; and a number written as by eomcli_json_number, but "nan",
 * "inf" and "-inf" for the non-finite. */
void eomcli_tsv_text(FILE *fp, const char *s);
void eomcli_tsv_number(FILE *fp, double x);
/* The text eomcli_tsv_number writes, into buf. */
void eomcli_tsv_number_text(char buf[EOMB_NUMBER_MAX], double x);

/* ---- output that never looks complete when it is not (output.c) ---- */

/* Installs the SIGINT and SIGTERM handlers (main, once).  The handler
 * kills the process group given to eomcli_on_signal_kill_group, removes
 * the temporary files of eomcli_file_open that are not yet committed, and
 * raises the signal again with its default action, so that eom's exit
 * status says it was killed by it. */
void eomcli_signals_install(void);

/* For a child run in its own process group (pdflatex: setpgid(0, 0) in
 * the child, then this with its pid in the parent): the handler sends
 * SIGKILL to group pgid before eom dies of SIGINT or SIGTERM.  0 (after
 * the child is reaped) forgets it.  Async-signal-safe: one store. */
void eomcli_on_signal_kill_group(pid_t pgid);

/* A file written under a temporary name beside path (base/file.h) that
 * the signal handler removes.  open returns the stream to write to, or
 * NULL with errno set; commit flushes, closes and renames it onto path
 * (0, or the errno value of the first failure, the temporary file then
 * removed); abort removes it. */
typedef struct eomcli_file {
    eomb_afile af;
    int slot;  /* in the handler's table, or -1 */
    char *buf; /* the stream's buffer (EOMCLI_FILE_BUFFER bytes), or NULL */
} eomcli_file;
/* The streams' buffer: a run folder is tens of MB, written 4 KiB a system
 * call with the C library's default (docs/performance.md). */
#define EOMCLI_FILE_BUFFER (64 * 1024)
FILE *eomcli_file_open(eomcli_file *f, const char *path);
/* For a library that creates its file by name (libmatio): the temporary
 * name to give it (the file exists there, empty), or NULL with errno
 * set; then commit or abort as for a stream. */
const char *eomcli_file_reserve(eomcli_file *f, const char *path);
int eomcli_file_commit(eomcli_file *f);
void eomcli_file_abort(eomcli_file *f);

/* Writes path through w(fp, ctx) with eomcli_file_*: complete, or not at
 * all.  w returns 0, or non-zero to give the file up (having said why).
 * Returns 0, or -1 ("eom COMMAND: cannot write PATH: REASON" on stderr
 * when the writing failed). */
typedef int (*eomcli_writer)(FILE *fp, const void *ctx);
int eomcli_write_file(const char *command, const char *path, eomcli_writer w, const void *ctx);

/* text(fp, i, ctx) for the points i = 0 .. n-1, in order, into fp; with
 * jobs > 1 formatted by jobs threads (the caller's among them) a few
 * points ahead and written in order by whichever of them is free: the
 * same bytes (point_text.c).  text must be safe to call from several
 * threads at once, and fp is written from any of them, one at a time. */
typedef void (*eomcli_point_text)(FILE *fp, int point, const void *ctx);
void eomcli_write_points(FILE *fp, int n, int jobs, eomcli_point_text text, const void *ctx);

/* eom linearise --format mat (mat_out.c): A, B, C, D, E and the state,
 * input and output names of res, or of its explicit form ex when not NULL
 * (--explicit; the same inputs and outputs), into the MAT-file path
 * (level 5, written atomically).  EOMCLI_OK, or EOMCLI_FAILED having said
 * why on stderr (also when eom was built without libmatio). */
int eomcli_write_mat(const char *path, const eom_result *res, const struct eom_ss *ex);

/* Flushes standard output: EOMCLI_OK, or EOMCLI_FAILED with a message on
 * stderr when anything written to it was lost (a full disk, a closed
 * pipe). */
int eomcli_stdout_flush(void);

#endif
