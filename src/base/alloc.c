/* libeom base layer: allocation helpers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"


void *eomi_alloc(const eomi_allocator *a, size_t size)
{
    if (a->zalloc_fn)
        return a->zalloc_fn(a->user, size ? size : 1);
    void *p = a->realloc_fn(a->user, NULL, size ? size : 1);
    if (p)
        memset(p, 0, size ? size : 1);
    return p;
}

void *eomi_realloc(const eomi_allocator *a, void *p, size_t size)
{
    return a->realloc_fn(a->user, p, size ? size : 1);
}

void *eomi_alloc_lazy(const eomi_allocator *a, size_t size, int *zeroed)
{
    if (a->lazy_fn)
        return a->lazy_fn(a->user, size ? size : 1, zeroed);
    *zeroed = a->zalloc_fn != NULL;
    return *zeroed ? a->zalloc_fn(a->user, size ? size : 1) : eomi_realloc(a, NULL, size);
}

void eomi_free(const eomi_allocator *a, void *p)
{
    if (p)
        a->free_fn(a->user, p);
}

char *eomi_strdup(const eomi_allocator *a, const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s) + 1;
    char *d = eomi_alloc(a, n);
    if (d)
        memcpy(d, s, n);
    return d;
}

double *eomi_dalloc(const eomi_allocator *a, size_t n)
{
    return eomi_alloc(a, n * sizeof(double));
}

int eomi_strlist_push(const eomi_allocator *a, eomi_strlist *l, const char *s)
{
    if (l->count == l->cap) {
        int cap = l->cap ? 2 * l->cap : 8;
        char **items = eomi_realloc(a, l->items, (size_t)cap * sizeof *items);
        if (!items)
            return EOM_ERR_NOMEM;
        l->items = items;
        l->cap = cap;
    }
    char *copy = eomi_strdup(a, s);
    if (!copy)
        return EOM_ERR_NOMEM;
    l->items[l->count++] = copy;
    return EOM_OK;
}

void eomi_strlist_clear(const eomi_allocator *a, eomi_strlist *l)
{
    for (int i = 0; i < l->count; i++)
        eomi_free(a, l->items[i]);
    eomi_free(a, l->items);
    l->items = NULL;
    l->count = l->cap = 0;
}


static void *default_realloc(void *user, void *p, size_t n)
{
    (void)user;
    return realloc(p, n);
}

static void default_free(void *user, void *p)
{
    (void)user;
    free(p);
}

static void *default_zalloc(void *user, size_t n)
{
    (void)user;
    return calloc(1, n);
}

static const eomi_allocator default_allocator = {default_realloc, default_free, NULL,
                                                 default_zalloc, NULL};

const eomi_allocator *eomi_default_allocator(void) { return &default_allocator; }

int eomi_allocator_choose(eom_realloc_fn realloc_fn, eom_free_fn free_fn, void *user,
                          eomi_allocator *out)
{
    if (!realloc_fn != !free_fn)
        return -1;
    *out = realloc_fn ? (eomi_allocator){realloc_fn, free_fn, user, NULL, NULL} : default_allocator;
    return 0;
}
