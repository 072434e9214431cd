/* libeom core: accessors of the result of a linearisation.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "core/result.h"

eom_result *eomi_result_new(const eomi_allocator *a)
{
    eom_result *r = eomi_alloc(a, sizeof *r);
    if (r)
        r->alloc = *a;
    return r;
}

const eomi_allocator *eomi_result_allocator(const eom_result *r)
{
    return r ? &r->alloc : eomi_default_allocator();
}

static void free_strings(const eomi_allocator *a, char **s, int n)
{
    if (!s)
        return;
    for (int i = 0; i < n; i++)
        eomi_free(a, s[i]);
    eomi_free(a, s);
}

void eom_result_free(eom_result *r)
{
    if (!r)
        return;
    eomi_allocator a = r->alloc;
    for (int i = 0; i < 6; i++)
        eomi_free(&a, r->mat[i]);
    free_strings(&a, r->input_names, r->dims[EOM_DIM_INPUTS]);
    free_strings(&a, r->input_units, r->dims[EOM_DIM_INPUTS]);
    free_strings(&a, r->output_names, r->dims[EOM_DIM_OUTPUTS]);
    free_strings(&a, r->output_units, r->dims[EOM_DIM_OUTPUTS]);
    free_strings(&a, r->body_names, r->dims[EOM_DIM_BODIES]);
    free_strings(&a, r->state_names, r->dims[EOM_DIM_STATES]);
    free_strings(&a, r->preload_names, r->npreloads);
    eomi_free(&a, r->deflections);
    eomi_free(&a, r->preloads);
    eomi_free(&a, r->preload_values);
    eomi_strlist_clear(&a, &r->warnings);
    eomi_free(&a, r->name);
    eomi_free(&a, r);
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
