/* Running the built `eom` program from a test and capturing its output.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_CLI_RUN_H
#define EOM_TEST_CLI_RUN_H

#define _POSIX_C_SOURCE 200809L /* WEXITSTATUS */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "test_util.h"

/* Standard output and error of the last cli_run (malloc'd). */
static char *cli_out, *cli_err;

/* The file as text, "" when it cannot be read (test_read_text). */
static inline char *slurp(const char *path)
{
    char *s = test_read_text(path);
    return s ? s : calloc(1, 1);
}

/* A file of tests/data, in a static buffer. */
static inline const char *cli_data(const char *name)
{
    static char buf[4096];
    const char *dir = getenv("EOM_TEST_DATA");
    snprintf(buf, sizeof buf, "%s/%s", dir && *dir ? dir : EOM_TEST_DATA, name);
    return buf;
}

/* Runs `eom ARGS` through the shell (args is shell text), output into
 * files named after tag in the current (build) directory.  Returns the
 * exit status, -1 if it did not exit normally. */
static inline int cli_run(const char *tag, const char *args)
{
    char out[256], err[256], cmd[8192];
    snprintf(out, sizeof out, "%s.stdout", tag);
    snprintf(err, sizeof err, "%s.stderr", tag);
    snprintf(cmd, sizeof cmd, "'%s' %s >'%s' 2>'%s'", EOM_CLI, args, out, err);
    int st = system(cmd);
    free(cli_out);
    free(cli_err);
    cli_out = slurp(out);
    cli_err = slurp(err);
    remove(out);
    remove(err);
    return st != -1 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Writes text into a file of the current directory. */
static inline void cli_write(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
}

/* Occurrences of needle in s. */
static inline int count_of(const char *s, const char *needle)
{
    int n = 0;
    for (const char *p = strstr(s, needle); p; p = strstr(p + 1, needle))
        n++;
    return n;
}

#endif
