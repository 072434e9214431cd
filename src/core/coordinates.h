/* libeom core: physical coordinates and state names (method.md
 * "Coordinates").
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_CORE_COORDINATES_H
#define EOM_CORE_COORDINATES_H

#include "core/eliminate.h"

/* What the states of the reduced system are. */
typedef struct eomi_coords {
    int k1, k2;   /* position and velocity states (the first k1 + k2) */
    int physical; /* 1: transformed into coordinates; 0: orthonormal kept */
    int *pos;     /* position i: index in m->items of its coordinate item
                     (>= 0), or -1 - j for body motion j (row j of Phi) */
    int *vel;     /* velocity j: the position whose rate it is */
} eomi_coords;

/* Transforms the reduced system ss (from eomi_eliminate) into physical
 * coordinates unless the system asks for orthonormal ones, and records
 * what every state is in co.  An error names the coordinate items of a
 * dependent set. */
int eomi_coordinates(const eomi_model *m, const eomi_eqs *e, eomi_ss *ss, eomi_coords *co);
void eomi_coords_free(const eomi_allocator *al, eomi_coords *co);

/* The name of every state (ns of them, allocated with al) into names. */
int eomi_state_names(const eomi_model *m, const eomi_coords *co, const eomi_allocator *al,
                     char **names);

#endif
