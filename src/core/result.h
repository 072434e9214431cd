/* libeom core: the result of a linearisation.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_CORE_RESULT_H
#define EOM_CORE_RESULT_H

#include "core/internal.h"

struct eom_result {
    eomi_allocator alloc;
    char *name;
    int dims[EOM_DIM_ITEMS + 1];
    /* A, B, C, D, E, PHI in the order of eom_matrix, with their sizes. */
    double *mat[6];
    int rows[6], cols[6];
    char **input_names, **input_units;
    char **output_names, **output_units;
    char **body_names;
    char **state_names;
    double *deflections; /* 6 per body */
    eom_preload *preloads;
    int npreloads;
    double *preload_values;
    char **preload_names;
    eomi_strlist warnings;
    /* For reuse by eom_linearise_into: each block's requested size is
     * known when the result was made through the system's pool (pooled),
     * the matrices' from the pool (they were allocated by the pipeline),
     * the others from the counts below. */
    int pooled;
    size_t mat_bytes[6];
    int preload_slots; /* entries allocated for preloads and their names */
    /* The dense constraint factorisation kept for the next
     * eom_linearise_into on this result (equations.h), or NULL; owns its
     * allocator, and is not among the blocks eomi_result_release gives. */
    struct eomi_factor_cache *factors;
    int partitioned; /* the physical states took the coordinate partitioning's route */
};

/* A zeroed result whose blocks are allocated by work and freed by owner
 * (the pool of a linearisation and the caller's allocator it draws on),
 * or NULL. */
eom_result *eomi_result_new(const eomi_allocator *work, const eomi_allocator *owner);

/* Calls give(ctx, block, requested size) for every block r holds (r
 * itself not included); strings have the sizes eomi_strdup asked for. */
void eomi_result_release(eom_result *r, void (*give)(void *ctx, void *block, size_t size),
                         void *ctx);
/* Frees r and its blocks with a (the allocator that made them: the
 * system's pool while a linearisation runs). */
void eomi_result_free_with(eom_result *r, const eomi_allocator *a);

/* How many eom_linearise_into calls on r took its kept constraint
 * factorisation instead of factoring (tests: a sweep reuses it, a change
 * of geometry does not). */
long eomi_result_factor_reuses(const eom_result *r);
/* How many took the physical coordinates' picks kept beside it
 * (equations.h, eomi_kept_picks). */
long eomi_result_pick_reuses(const eom_result *r);
/* Whether r's physical states took the coordinate partitioning's route
 * (coordinates_sparse.c; tests: which models take it). */
int eomi_result_partitioned(const eom_result *r);

#endif
