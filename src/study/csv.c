/* libeom-study: designs from a CSV file (a header of parameter names, one
 * design a row).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* The next comma-separated field of *p, trimmed and unquoted, in place. */
static char *next_field(char **p)
{
    char *s = *p, *e = strchr(s, ',');
    *p = e ? e + 1 : NULL;
    if (e)
        *e = '\0';
    while (isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    if (n >= 2 && s[0] == '"' && s[n - 1] == '"') {
        s[n - 1] = '\0';
        s++;
    }
    return s;
}

static int blank(const char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    return *s == '\0';
}

typedef struct csv {
    const char *path;
    char **names;
    int nnames;
    double *values;
    int64_t nrows, cap;
    char *msg;
    size_t msgsize;
} csv;

static int csv_header(csv *c, char *line)
{
    for (char *p = line; p;) {
        char **more = realloc(c->names, (size_t)(c->nnames + 1) * sizeof *more);
        if (!more)
            return study_fail(c->msg, c->msgsize, EOM_ERR_NOMEM, "out of memory");
        c->names = more;
        c->names[c->nnames++] = next_field(&p);
        if (!c->names[c->nnames - 1][0])
            return study_fail(c->msg, c->msgsize, EOM_ERR_PARSE,
                              "%s:1: header field %d is empty (expected parameter names)",
                              c->path, c->nnames);
    }
    return EOM_OK;
}

static int csv_row(csv *c, char *line, long lineno)
{
    if (c->nrows == c->cap) {
        c->cap = c->cap ? 2 * c->cap : 64;
        double *more = realloc(c->values, (size_t)c->cap * (size_t)c->nnames * sizeof *more);
        if (!more)
            return study_fail(c->msg, c->msgsize, EOM_ERR_NOMEM, "out of memory");
        c->values = more;
    }
    double *row = c->values + c->nrows * c->nnames;
    int k = 0;
    for (char *p = line; p; k++) {
        char *f = next_field(&p), *end;
        if (k >= c->nnames)
            continue; /* counted, not stored */
        errno = 0;
        row[k] = strtod(f, &end);
        if (!f[0] || *end || !isfinite(row[k]))
            return study_fail(c->msg, c->msgsize, EOM_ERR_PARSE,
                              "%s:%ld: field %d ('%s', parameter '%s') is not a finite number",
                              c->path, lineno, k + 1, f, c->names[k]);
    }
    if (k != c->nnames)
        return study_fail(c->msg, c->msgsize, EOM_ERR_PARSE,
                          "%s:%ld: %d fields, the header names %d parameters", c->path, lineno,
                          k, c->nnames);
    c->nrows++;
    return EOM_OK;
}

int eom_study_load_samples(eom_study *st, const char *path)
{
    if (!st || !path)
        return EOM_ERR_ARGUMENT;
    FILE *fp = fopen(path, "r");
    if (!fp)
        return study_fail(st->msg, sizeof st->msg, EOM_ERR_IO, "%s: cannot read: %s", path,
                          EOMB_ERRNO_TEXT(errno));
    csv c = {.path = path, .msg = st->msg, .msgsize = sizeof st->msg};
    char *header = NULL, *line = NULL;
    size_t hcap = 0, lcap = 0;
    long lineno = 1;
    int status = getline(&header, &hcap, fp) < 0 || blank(header)
                     ? study_fail(c.msg, c.msgsize, EOM_ERR_PARSE,
                                  "%s: no header of parameter names", path)
                     : csv_header(&c, header);
    while (!status && getline(&line, &lcap, fp) >= 0)
        if (++lineno, !blank(line))
            status = csv_row(&c, line, lineno);
    if (!status && c.nrows == 0)
        status = study_fail(c.msg, c.msgsize, EOM_ERR_PARSE, "%s: no designs after the header", path);
    fclose(fp);
    if (!status) {
        status = eom_study_set_samples(st, c.nnames, (const char *const *)c.names, c.nrows, c.values);
        if (status) { /* name the file: the message names the model */
            char inner[STUDY_MSG];
            snprintf(inner, sizeof inner, "%s", st->msg);
            study_fail(st->msg, sizeof st->msg, status, "%s: %s", path, inner);
        }
    }
    free(c.names);
    free(c.values);
    free(header);
    free(line);
    return status;
}
