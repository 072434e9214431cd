/* libeom core: the system handle and the helpers every core file uses.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_CORE_INTERNAL_H
#define EOM_CORE_INTERNAL_H

#include <stdarg.h>
#include <stddef.h>

#include "eom/eom.h"
#include "base/alloc.h"

typedef struct eomi_item {
    int type;
    void *desc; /* full-size copy of the descriptor, strings owned */
} eomi_item;

#define EOMI_ERRMSG_SIZE 1024

struct eom_system {
    char *name;
    eomi_allocator alloc;
    eomi_item *items;
    int item_count, item_cap;
    eomi_strlist warnings;
    eom_warning_fn warn_fn;
    void *warn_user;
    char errmsg[EOMI_ERRMSG_SIZE];
};

/* Sets sys's error message (printf style) and returns status. */
int eomi_error(eom_system *sys, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Formats a warning, stores it on sys and calls the callback.  Returns
 * EOM_OK or EOM_ERR_NOMEM. */
int eomi_warn(eom_system *sys, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The field table of item type (common fields first). */
const eom_field_info *eomi_fields(int type, int *count);

/* "item 'NAME' (TYPE)" or "item #INDEX (TYPE)" into buf. */
const char *eomi_item_label(const eom_system *sys, int index, char *buf, size_t size);

#define EOMI_LABEL_SIZE 160

#endif
