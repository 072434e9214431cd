/* Helpers of the reliability tests: a counting allocator that can fail the
 * k-th allocation or refuse to go over a byte budget, status names, file
 * reading, and finiteness checks of results.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_REL_UTIL_H
#define EOM_REL_UTIL_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dir_files.h"
#include "eom/eom.h"
#include "eom/eom_analysis.h"
#include "eom/eom_json.h"

/* One per handle family (not shared between threads). */
typedef struct rel_alloc {
    long calls;    /* calls of the realloc function so far */
    long fail_at;  /* the call that fails (1-based; 0: none) */
    long failed;   /* calls that returned NULL */
    long live;     /* blocks not yet freed */
    size_t bytes;  /* bytes not yet freed */
    size_t budget; /* refuse to hold more than this (0: no limit) */
    size_t peak;
    size_t refused; /* the largest request refused for the budget */
} rel_alloc;

/* The size is kept in a header, so that the budget can be enforced. */
#define REL_HEADER 16

static inline void *rel_realloc(void *user, void *ptr, size_t size)
{
    rel_alloc *a = user;
    a->calls++;
    size_t old = 0;
    char *base = NULL;
    if (ptr) {
        base = (char *)ptr - REL_HEADER;
        memcpy(&old, base, sizeof old);
    }
    if (size > SIZE_MAX - REL_HEADER || (a->budget && a->bytes - old + size > a->budget)) {
        if (size > a->refused)
            a->refused = size;
        a->failed++;
        return NULL;
    }
    if (a->fail_at > 0 && a->calls == a->fail_at) {
        a->failed++;
        return NULL;
    }
    char *p = realloc(base, size + REL_HEADER);
    if (!p) {
        a->failed++;
        return NULL;
    }
    memcpy(p, &size, sizeof size);
    if (!ptr)
        a->live++;
    a->bytes = a->bytes - old + size;
    if (a->bytes > a->peak)
        a->peak = a->bytes;
    return p + REL_HEADER;
}

static inline void rel_free(void *user, void *ptr)
{
    rel_alloc *a = user;
    if (!ptr)
        return;
    char *base = (char *)ptr - REL_HEADER;
    size_t old;
    memcpy(&old, base, sizeof old);
    a->live--;
    a->bytes -= old;
    free(base);
}

static const struct {
    int code;
    const char *name;
} rel_status_names[] = {
    {EOM_OK, "EOM_OK"},
    {EOM_ERR_NOMEM, "EOM_ERR_NOMEM"},
    {EOM_ERR_ARGUMENT, "EOM_ERR_ARGUMENT"},
    {EOM_ERR_UNKNOWN_BODY, "EOM_ERR_UNKNOWN_BODY"},
    {EOM_ERR_DUPLICATE_NAME, "EOM_ERR_DUPLICATE_NAME"},
    {EOM_ERR_GROUND_REDEFINED, "EOM_ERR_GROUND_REDEFINED"},
    {EOM_ERR_COUNT, "EOM_ERR_COUNT"},
    {EOM_ERR_AXIS, "EOM_ERR_AXIS"},
    {EOM_ERR_ZERO_LENGTH, "EOM_ERR_ZERO_LENGTH"},
    {EOM_ERR_SELF_JOINED, "EOM_ERR_SELF_JOINED"},
    {EOM_ERR_MISSING_FIELD, "EOM_ERR_MISSING_FIELD"},
    {EOM_ERR_NOT_FINITE, "EOM_ERR_NOT_FINITE"},
    {EOM_ERR_OFF_AXIS_SPIN, "EOM_ERR_OFF_AXIS_SPIN"},
    {EOM_ERR_NOT_EQUILIBRIUM, "EOM_ERR_NOT_EQUILIBRIUM"},
    {EOM_ERR_UNDEFINED_OUTPUT, "EOM_ERR_UNDEFINED_OUTPUT"},
    {EOM_ERR_UNKNOWN_ACTUATOR, "EOM_ERR_UNKNOWN_ACTUATOR"},
    {EOM_ERR_INVALID_VALUE, "EOM_ERR_INVALID_VALUE"},
    {EOM_ERR_NUMERICAL, "EOM_ERR_NUMERICAL"},
    {EOM_ERR_PARSE, "EOM_ERR_PARSE"},
    {EOM_ERR_TYPE, "EOM_ERR_TYPE"},
    {EOM_ERR_UNKNOWN_TYPE, "EOM_ERR_UNKNOWN_TYPE"},
    {EOM_ERR_UNKNOWN_FIELD, "EOM_ERR_UNKNOWN_FIELD"},
    {EOM_ERR_EXPRESSION, "EOM_ERR_EXPRESSION"},
    {EOM_ERR_UNKNOWN_PARAMETER, "EOM_ERR_UNKNOWN_PARAMETER"},
    {EOM_ERR_IO, "EOM_ERR_IO"},
    {EOM_ERR_DEGENERATE, "EOM_ERR_DEGENERATE"},
    {EOM_ERR_EMPTY, "EOM_ERR_EMPTY"},
    {EOM_ERR_UNSUPPORTED, "EOM_ERR_UNSUPPORTED"},
};

static inline const char *rel_status_name(int code)
{
    for (size_t i = 0; i < sizeof rel_status_names / sizeof rel_status_names[0]; i++)
        if (rel_status_names[i].code == code)
            return rel_status_names[i].name;
    return "(unknown status)";
}

/* 1 and the code, or 0 for a name not in the table. */
static inline int rel_status_from_name(const char *name, int *code)
{
    for (size_t i = 0; i < sizeof rel_status_names / sizeof rel_status_names[0]; i++)
        if (strcmp(rel_status_names[i].name, name) == 0) {
            *code = rel_status_names[i].code;
            return 1;
        }
    return 0;
}

/* Index of the first non-finite entry of an r x c matrix, or -1. */
static inline long rel_first_nonfinite(const double *x, long count)
{
    for (long i = 0; i < count; i++)
        if (!isfinite(x[i]))
            return i;
    return -1;
}

/* The example models: the .json files of tests/data/models
 * (EOM_TEST_DATA from the environment, else the compiled-in folder) as
 * paths, sorted (dir_files.h).  Their number, or -1 when the folder
 * cannot be read or holds more than max. */
#define REL_PATH_MAX 1536
static inline int rel_find_models(char (*paths)[REL_PATH_MAX], int max)
{
    const char *dir = getenv("EOM_TEST_DATA");
    char folder[1024];
    snprintf(folder, sizeof folder, "%s/models", dir && *dir ? dir : EOM_TEST_DATA);
    char **names = malloc((size_t)(max > 0 ? max : 1) * sizeof *names);
    int n = names ? test_dir_files(folder, ".json", names, max) : -1;
    for (int i = 0; i < n; i++)
        snprintf(paths[i], REL_PATH_MAX, "%s/%s", folder, names[i]);
    test_dir_files_free(names, n);
    free(names);
    return n;
}

#endif
