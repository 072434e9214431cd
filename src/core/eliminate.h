/* libeom core: constraint elimination and the descriptor state space
 * (method.md sections 7 and 8).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_CORE_ELIMINATE_H
#define EOM_CORE_ELIMINATE_H

#include "core/equations.h"

/* The reduced system, dense column-major. */
typedef struct eomi_ss {
    int nl, nr, nin, nout; /* rows of E (equations), columns (states) */
    int nx;                /* states the items own, the last nx (rules hook states) */
    double *A, *B, *C, *D, *E, *Phi;
    int dof;               /* k1: configuration degrees of freedom */
    int phi_finite;        /* Phi known finite (a structured reuse: N1 was checked when
                            * kept), so the result's finiteness scan skips it; whatever
                            * rewrites Phi clears it */
    int ae_finite;         /* A and E known finite (the structured path checks each
                            * entry as it writes it), so the scan skips them too;
                            * whatever rewrites them clears it */
    int phi_n1;            /* Phi's first k1 columns are e->N1 (W was consistent): the
                            * coordinate picks kept with N1's factorisation apply */
    int partitioned;       /* the physical states took the coordinate partitioning's
                            * route (coordinates_sparse.c): told to tests only */
} eomi_ss;

/* Eliminates the constraints of e and forms A, B, C, D, E and Phi.  On the
 * structured path Phi takes over N1's storage (e->N1 then points into it). */
int eomi_eliminate(const eomi_model *m, eomi_eqs *e, eomi_ss *ss);
void eomi_ss_free(const eomi_allocator *al, eomi_ss *ss);

#endif
