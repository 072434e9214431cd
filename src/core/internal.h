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
    /* The caller's allocator; while eom_linearise runs, the pool's, which
     * draws on it (pool.h: blocks kept between calls for reuse). */
    eomi_allocator alloc;
    struct eomi_pool *pool; /* NULL until the first linearisation */
    int pooling;            /* alloc is the pool's */
    eomi_item *items;
    int item_count, item_cap;
    eomi_strlist warnings;
    /* While eom_linearise runs, warnings of the current attempt wait here
     * (collecting = 1) and are committed to warnings and the callback
     * when the attempt decides the outcome; an attempt that falls back to
     * the dense path is discarded, so a warning is never doubled or lost. */
    eomi_strlist pending;
    int collecting;
    eom_warning_fn warn_fn;
    void *warn_user;
    char errmsg[EOMI_ERRMSG_SIZE];
    int coordinates; /* eom_coordinates: which states eom_linearise returns */
    int pick_all;    /* tests only: the picks' QR of all candidates, without the
                      * length cut (coordinates.c pick_pivoted) */
};

/* Sets sys's error message (printf style) and returns status. */
int eomi_error(eom_system *sys, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Formats a warning, stores it on sys and calls the callback.  Returns
 * EOM_OK or EOM_ERR_NOMEM. */
int eomi_warn(eom_system *sys, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Starts collecting the warnings of one attempt (the pending ones of an
 * earlier attempt dropped). */
void eomi_warnings_begin(eom_system *sys);
/* Drops the pending warnings after the first count (a discarded attempt). */
void eomi_warnings_rewind(eom_system *sys, int count);
/* Commits the pending warnings (list, then callback) and stops collecting;
 * EOM_ERR_NOMEM when one could not be stored. */
int eomi_warnings_commit(eom_system *sys);

/* The field table of item type (common fields first). */
const eom_field_info *eomi_fields(int type, int *count);

/* "item 'NAME' (TYPE)" or "item #INDEX (TYPE)" into buf. */
const char *eomi_item_label(const eom_system *sys, int index, char *buf, size_t size);

#define EOMI_LABEL_SIZE 160

#endif
