/* Helpers shared by the JSON loader tests.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_JSON_HELPERS_H
#define EOM_TEST_JSON_HELPERS_H

#include <stdio.h>
#include <stdlib.h>

#include "eom/eom_json.h"

/* path of a file of tests/data (EOM_TEST_DATA from the environment, else
 * the one compiled in) in a static buffer. */
static inline const char *data_path(const char *name)
{
    static char buf[4096];
    const char *dir = getenv("EOM_TEST_DATA");
    snprintf(buf, sizeof buf, "%s/%s", dir && *dir ? dir : EOM_TEST_DATA, name);
    return buf;
}

/* The stored descriptor of item index of sys, checked for its type. */
static inline const void *item_of(const eom_system *sys, int index, int type)
{
    int t = -1;
    const void *d = eom_system_item(sys, index, &t);
    if (!d || t != type) {
        fprintf(stderr, "item %d: type %d, expected %d\n", index, t, type);
        return NULL;
    }
    return d;
}

#endif
