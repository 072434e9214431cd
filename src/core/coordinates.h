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

/* ---- coordinates_sparse.c: the structured storage's unit case by
 * coordinate partitioning (docs/performance.md, round eight) ---- */
typedef struct eomi_partition {
    int active;   /* the route is taken: the motion blocks were cleared */
    int *rows;    /* N1's picked rows (the positions' order), then the
                   * other rows it reaches */
    int nrows, nd; /* their count; of the others */
    int *mark;    /* per row of N1: its position (>= 0), -2 a row of D, -1 none */
    int *live;    /* eomi_partition_end's scratch (nd), in rows' block */
    /* the kept picks whose inverses this call uses (NULL: none), their
     * allocator, and whether their N_P(D, :) is this call's (the
     * inverses were taken from them: N_P = N1 T^-1 has the same bits) */
    struct eomi_kept_picks *kept;
    const eomi_allocator *kept_al;
    int reuse;
    int kind; /* what the kept N_P(D, :) is marked with (npd_valid): 1 with
               * T^-1's column norms in its round-off bound, 2 with N_P's */
} eomi_partition;

/* Sets pp->active when the route applies to the change of states of co
 * (positions all body motions: ng = 0 coordinate items; unit kinematic
 * rows; the structured storage with Phi = [N1 0], no nonholonomic rows, no
 * reference motion); EOM_OK, or an error (pp then holds nothing).  The
 * caller frees pp (eomi_partition_free) either way. */
int eomi_partition_begin(const eomi_allocator *al, const eomi_eqs *e, const eomi_ss *ss,
                         const eomi_coords *co, int ng, int unit, eomi_partition *pp);
/* Zeroes the motion blocks of A (rows k1:k1+k2, columns 0:k1+k2) and E
 * (the same rows, columns k1:k1+k2), so that coordinates.c's products
 * write exact zeros there and eomi_partition_end forms them. */
void eomi_partition_clear(eomi_ss *ss, int k1, int k2);
/* Writes Phi' = [N_P 0] and the motion blocks M', -N_P^T K N_P and
 * -N_P^T C N_P, given T^-1 (Ti, ld nr) and the norms tn of its columns
 * (pp's live is its scratch; pp stays the caller's to free); sets
 * ss->phi_finite when the entries of N_P it formed are finite.  With Ti
 * and tn NULL (no T^-1 formed) the norms of N_P's columns stand for tn
 * (equal in exact arithmetic: N_P = N1 T^-1, N1 orthonormal), and
 * EOMI_FALLBACK (nothing written) says that J_D's QR cannot give N_P(D, :). */
int eomi_partition_end(const eomi_allocator *al, const eomi_eqs *e, eomi_ss *ss, int k1,
                       const double *Ti, int nr, const double *tn, const eomi_partition *pp);
void eomi_partition_free(const eomi_allocator *al, eomi_partition *pp);

/* coordinates.c's helpers that coordinates_sparse.c shares: the 2-norms
 * of the rows / columns of X (m x n, ld) into norm, and the round-off test
 * of a product over k terms (rn, cn the norms of its factors' rows and
 * columns): its entries not above it are set to zero. */
void eomi_row_norms(int m, int n, const double *X, int ld, double *norm);
void eomi_column_norms(int m, int n, const double *X, int ld, double *norm);
void eomi_clean_roundoff(int m, int n, int k, double *P, int ld, const double *rn,
                         const double *cn);

#endif
