/* libeom core: accessors of the result of a linearisation.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <string.h>

#include "core/equations.h"
#include "core/model.h"
#include "core/result.h"

eom_result *eomi_result_new(const eomi_allocator *work, const eomi_allocator *owner)
{
    eom_result *r = eomi_alloc(work, sizeof *r);
    if (r)
        r->alloc = *owner;
    return r;
}

const eomi_allocator *eomi_result_allocator(const eom_result *r)
{
    return r ? &r->alloc : eomi_default_allocator();
}

typedef void (*give_fn)(void *ctx, void *block, size_t size);

static void give_string(give_fn give, void *ctx, char *s)
{
    if (s)
        give(ctx, s, strlen(s) + 1);
}

/* A list of n strings allocated with n + 1 entries (fill_names). */
static void give_strings(give_fn give, void *ctx, char **s, int n)
{
    if (!s)
        return;
    for (int i = 0; i < n; i++)
        give_string(give, ctx, s[i]);
    give(ctx, s, (size_t)(n + 1) * sizeof *s);
}

static void give_block(give_fn give, void *ctx, void *p, size_t size)
{
    if (p)
        give(ctx, p, size);
}

void eomi_result_release(eom_result *r, give_fn give, void *ctx)
{
    for (int i = 0; i < 6; i++)
        give_block(give, ctx, r->mat[i], r->mat_bytes[i]);
    give_strings(give, ctx, r->input_names, r->dims[EOM_DIM_INPUTS]);
    give_strings(give, ctx, r->input_units, r->dims[EOM_DIM_INPUTS]);
    give_strings(give, ctx, r->output_names, r->dims[EOM_DIM_OUTPUTS]);
    give_strings(give, ctx, r->output_units, r->dims[EOM_DIM_OUTPUTS]);
    give_strings(give, ctx, r->body_names, r->dims[EOM_DIM_BODIES]);
    give_strings(give, ctx, r->state_names, r->dims[EOM_DIM_STATES]);
    int np = r->preload_slots;
    for (int i = 0; i < r->npreloads; i++)
        give_string(give, ctx, r->preload_names[i]);
    give_block(give, ctx, r->preload_names, (size_t)(np + 1) * sizeof(char *));
    give_block(give, ctx, r->preloads, (size_t)(np + 1) * sizeof *r->preloads);
    give_block(give, ctx, r->preload_values,
               ((size_t)EOMI_MAX_PRELOAD * np + 1) * sizeof(double));
    give_block(give, ctx, r->deflections,
               ((size_t)r->dims[EOM_DIM_COORDINATES] + 1) * sizeof(double));
    for (int i = 0; i < r->warnings.count; i++)
        give_string(give, ctx, r->warnings.items[i]);
    give_block(give, ctx, r->warnings.items, (size_t)r->warnings.cap * sizeof(char *));
    give_string(give, ctx, r->name);
}

static void give_to_allocator(void *ctx, void *block, size_t size)
{
    (void)size;
    eomi_free(ctx, block);
}

void eomi_result_free_with(eom_result *r, const eomi_allocator *a)
{
    if (!r)
        return;
    eomi_allocator keep = *a; /* a may live in r */
    eomi_factor_cache_free(r->factors);
    eomi_result_release(r, give_to_allocator, &keep);
    eomi_free(&keep, r);
}

long eomi_result_factor_reuses(const eom_result *r)
{
    long n = 0;
    for (const eomi_factor_cache *c = r ? r->factors : NULL; c; c = c->other)
        n += c->reuses;
    return n;
}

long eomi_result_pick_reuses(const eom_result *r)
{
    long n = 0;
    for (const eomi_factor_cache *c = r ? r->factors : NULL; c; c = c->other)
        n += c->picks.reuses;
    return n;
}

int eomi_result_partitioned(const eom_result *r)
{
    return r && r->partitioned;
}

void eom_result_free(eom_result *r)
{
    if (r)
        eomi_result_free_with(r, &r->alloc);
}

const double *eom_result_matrix(const eom_result *r, eom_matrix which, int *rows, int *cols)
{
    if (!r || (int)which < 0 || (int)which > EOM_PHI) {
        if (rows)
            *rows = 0;
        if (cols)
            *cols = 0;
        return NULL;
    }
    if (rows)
        *rows = r->rows[which];
    if (cols)
        *cols = r->cols[which];
    return r->mat[which];
}

int eom_result_dimension(const eom_result *r, eom_dimension which)
{
    if (!r || (int)which < 0 || (int)which > EOM_DIM_ITEMS)
        return 0;
    return r->dims[which];
}

const char *eom_result_name(const eom_result *r) { return r ? r->name : NULL; }

static const char *string_at(const eom_result *r, char **s, eom_dimension dim, int i)
{
    if (!r || !s || i < 0 || i >= r->dims[dim])
        return NULL;
    return s[i];
}

const char *eom_result_input_name(const eom_result *r, int i)
{
    return string_at(r, r ? r->input_names : NULL, EOM_DIM_INPUTS, i);
}
const char *eom_result_output_name(const eom_result *r, int i)
{
    return string_at(r, r ? r->output_names : NULL, EOM_DIM_OUTPUTS, i);
}
const char *eom_result_input_units(const eom_result *r, int i)
{
    return string_at(r, r ? r->input_units : NULL, EOM_DIM_INPUTS, i);
}
const char *eom_result_output_units(const eom_result *r, int i)
{
    return string_at(r, r ? r->output_units : NULL, EOM_DIM_OUTPUTS, i);
}
const char *eom_result_state_name(const eom_result *r, int i)
{
    return string_at(r, r ? r->state_names : NULL, EOM_DIM_STATES, i);
}
const char *eom_result_body_name(const eom_result *r, int i)
{
    return string_at(r, r ? r->body_names : NULL, EOM_DIM_BODIES, i);
}

const double *eom_result_deflection(const eom_result *r, int i)
{
    if (!r || i < 0 || i >= r->dims[EOM_DIM_BODIES])
        return NULL;
    return r->deflections + 6 * (size_t)i;
}

int eom_result_preload_count(const eom_result *r) { return r ? r->npreloads : 0; }

const eom_preload *eom_result_preload(const eom_result *r, int i)
{
    if (!r || i < 0 || i >= r->npreloads)
        return NULL;
    return &r->preloads[i];
}

int eom_result_warning_count(const eom_result *r) { return r ? r->warnings.count : 0; }

const char *eom_result_warning(const eom_result *r, int i)
{
    if (!r || i < 0 || i >= r->warnings.count)
        return NULL;
    return r->warnings.items[i];
}
