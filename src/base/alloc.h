/* libeom base layer: allocation through a caller-chosen allocator.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_BASE_ALLOC_H
#define EOM_BASE_ALLOC_H

#include <stddef.h>

#include "eom/eom.h"

/* An allocator: every allocation of a system and its results goes through
 * eomi_alloc/eomi_realloc/eomi_free with the system's allocator, so that a
 * test can make any single allocation fail. */
typedef struct eomi_allocator {
    eom_realloc_fn realloc_fn;
    eom_free_fn free_fn;
    void *user;
    /* Optional: zeroed blocks (NULL: realloc_fn and memset).  The C
     * library's calloc gets large blocks as fresh pages from the kernel,
     * already zero, so they cost no memset and no page touched twice. */
    void *(*zalloc_fn)(void *user, size_t size);
    /* Optional: a block that is zeroed when that costs nothing (*zeroed 1:
     * a fresh block from zalloc_fn), else as it comes (*zeroed 0: a block
     * kept for reuse).  NULL: eomi_alloc_lazy decides from zalloc_fn. */
    void *(*lazy_fn)(void *user, size_t size, int *zeroed);
} eomi_allocator;

/* The C library's malloc family (read-only, shared). */
const eomi_allocator *eomi_default_allocator(void);

/* A caller's allocator: both functions, or neither (the C library's).
 * Returns 0, or -1 when only one is given. */
int eomi_allocator_choose(eom_realloc_fn realloc_fn, eom_free_fn free_fn, void *user,
                          eomi_allocator *out);

void *eomi_alloc(const eomi_allocator *a, size_t size);   /* zeroed */
void *eomi_realloc(const eomi_allocator *a, void *p, size_t size);
/* A block zeroed only where that is free (*zeroed says which): with the C
 * library's calloc behind it, a large block is fresh pages from the kernel,
 * so the caller clears nothing and the pages it never writes are never
 * touched; a block kept for reuse, or an allocator without zalloc_fn,
 * comes as it is (*zeroed 0) and the caller clears what it needs. */
void *eomi_alloc_lazy(const eomi_allocator *a, size_t size, int *zeroed);
void eomi_free(const eomi_allocator *a, void *p);
char *eomi_strdup(const eomi_allocator *a, const char *s); /* NULL -> NULL */
/* Allocates n doubles, zeroed; n == 0 returns a valid unique pointer. */
double *eomi_dalloc(const eomi_allocator *a, size_t n);

/* A growing list of strings (warnings). */
typedef struct eomi_strlist {
    char **items;
    int count, cap;
} eomi_strlist;
int eomi_strlist_push(const eomi_allocator *a, eomi_strlist *l, const char *s);
void eomi_strlist_clear(const eomi_allocator *a, eomi_strlist *l);

/* The allocator of a result (its system's): implemented by the core, for
 * the layers above it that derive objects from results. */
const eomi_allocator *eomi_result_allocator(const eom_result *res);

#endif
