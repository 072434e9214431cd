/* The files of a folder whose names end in a suffix, sorted by name: the
 * one listing of the tests (every model *.json of examples/models,
 * tests/data/models or tests/data, the reference files, the .wrl files a
 * run wrote).  Sorted with strcmp so that a test walks the same files in
 * the same order on every machine and file system (readdir's order is the
 * file system's).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_DIR_FILES_H
#define EOM_TEST_DIR_FILES_H

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

static inline int test_dir_files_by_name(const void *x, const void *y)
{
    return strcmp(*(char *const *)x, *(char *const *)y);
}

static inline void test_dir_files_free(char **names, int count)
{
    for (int i = 0; i < count; i++)
        free(names[i]);
}

/* names[0 .. count) (malloc'd each, at most cap) of the files of dir whose
 * names end in suffix (".json") and are longer than it, sorted; -1 when
 * dir cannot be opened, a name cannot be copied or more than cap files
 * match (a file left out would pass unseen), with nothing left allocated.
 * test_dir_files_free frees them. */
static inline int test_dir_files(const char *dir, const char *suffix, char **names, int cap)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    size_t ls = strlen(suffix);
    int nn = 0;
    struct dirent *de;
    while ((de = readdir(d))) {
        size_t l = strlen(de->d_name);
        if (l <= ls || strcmp(de->d_name + l - ls, suffix) != 0)
            continue;
        if (nn == cap || !(names[nn] = malloc(l + 1))) {
            test_dir_files_free(names, nn);
            closedir(d);
            return -1;
        }
        memcpy(names[nn++], de->d_name, l + 1);
    }
    closedir(d);
    qsort(names, (size_t)nn, sizeof names[0], test_dir_files_by_name);
    return nn;
}

#endif
