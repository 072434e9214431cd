/* The model files (*.json) of a folder, sorted by name: the perf tests run
 * every model of examples/models, tests/data/models and tests/data.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_MODEL_FILES_H
#define EOM_TEST_MODEL_FILES_H

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

static int model_files_by_name(const void *x, const void *y)
{
    return strcmp(*(char *const *)x, *(char *const *)y);
}

/* names[0 .. count) (malloc'd each, at most cap) of the *.json files of
 * dir, sorted; -1 when dir cannot be opened. */
static inline int model_files(const char *dir, char **names, int cap)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int nn = 0;
    struct dirent *de;
    while ((de = readdir(d)) && nn < cap) {
        size_t l = strlen(de->d_name);
        if (l > 5 && strcmp(de->d_name + l - 5, ".json") == 0)
            names[nn++] = strdup(de->d_name);
    }
    closedir(d);
    qsort(names, (size_t)nn, sizeof names[0], model_files_by_name);
    return nn;
}

#endif
