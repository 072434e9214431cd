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
};

/* A zeroed result using allocator a, or NULL. */
eom_result *eomi_result_new(const eomi_allocator *a);

#endif
