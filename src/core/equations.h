/* libeom core: the matrices of the unconstrained system (method.md 4-7).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * All matrices are dense, column-major, over the n6 = 6 * nbody body
 * coordinates (ground's columns dropped).
 */
#ifndef EOM_CORE_EQUATIONS_H
#define EOM_CORE_EQUATIONS_H

#include "core/model.h"
#include "linalg/la.h"

typedef struct eomi_eqs {
    int n6;
    int nrow[ROW_SET_COUNT];    /* q (J), t (J_nh), s (H), actuators, sensors */
    double *rows[ROW_SET_COUNT]; /* J, J_nh, H, J_a, J_s: nrow x n6 */
    double *Ks, *Cs, *Is;       /* s x s: stiffness, damping, inertance of H's rows */
    double *M;                  /* M0 + M_e */
    double *Ke;                 /* K_e = H^T K_s H alone (the preload solve needs it) */
    double *K;                  /* K_e + K_t + K_load, once eomi_tangent has run */
    double *C;                  /* C_e + C_g */
    double *V;                  /* reference-motion matrix */
    double *F;                  /* applied loads (n6) */
    double *lambda;             /* preloads: q of J, then s of H */
    double *defl;               /* static deflection, -x (n6) */
    /* The constraint bases (constraints.c): one factorisation of J^T and
     * one of (J_nh N1)^T serve the preloads, the redundancy warnings and
     * the elimination. */
    la_qr fJ, fN;
    int k1, k2;                 /* dimensions of null(J) and null([J; J_nh]) */
    const double *N1;           /* null(J), n6 x k1 (borrowed from fJ) */
    double *N2;                 /* null([J; J_nh]) = N1 null(J_nh N1), n6 x k2 */
} eomi_eqs;

/* Builds rows, mass, elastic, load and reference-motion matrices. */
int eomi_eqs_build(const eomi_model *m, eomi_eqs *e);
/* Factors the constraints and warns of redundant ones (constraints.c). */
int eomi_constraints(const eomi_model *m, eomi_eqs *e);
/* Solves for the preloads and the static deflection, checks equilibrium
 * (preload.c). */
int eomi_preload(const eomi_model *m, eomi_eqs *e);
/* Adds the tangent stiffness of the preloads to e->K (tangent.c). */
void eomi_tangent(const eomi_model *m, eomi_eqs *e);
void eomi_eqs_free(const eomi_allocator *al, eomi_eqs *e);

/* Adds s * B (3x3, column-major) into the n x n matrix K at the block of
 * (body rb, offset ro) rows and (body cb, offset co) columns; blocks of the
 * ground (body index >= nbody) are dropped. */
void eomi_add_block(double *K, int n6, int nbody, int rb, int ro, int cb, int co,
                    const double B[9], double s);

#endif
