/* libeom core: the storage interface of the pipeline (docs/architecture.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * One pipeline, two storages.  constraints.c, preload.c and eliminate.c
 * hold what both storages share (the branch decisions of the preload
 * solve, the equilibrium check, the consistency check of W, every
 * warning); the operations whose arithmetic depends on how the matrices
 * are stored go through one eomi_storage, chosen once per attempt when the
 * equations are built (e->store):
 * - storage_dense.c: dense column-major matrices, LAPACK's pivoted QR;
 * - storage_sparse.c: compressed columns, SuiteSparseQR of J^T.
 * An operation the structured storage cannot carry out returns
 * EOMI_FALLBACK (before any warning of its own), and eom_linearise starts
 * again on the dense storage.
 */
#ifndef EOM_CORE_STORAGE_H
#define EOM_CORE_STORAGE_H

#include "core/eliminate.h"

/* Elastic items whose preload is given (their rules' given_preload): their
 * H row, stiffness and value (preload.c). */
typedef struct given_preloads {
    int p;
    int *row;
    double *k, *value;
} given_preloads;

/* The bases of the elimination: left N1 (n6 x k1), N2 (n6 x k2); right
 * [Rq; Rw] = [N1 0; W N2] (nr columns), or the null space of the whole
 * J_r when W is inconsistent (eliminate.c). */
typedef struct bases {
    int n6, k1, k2, nr;
    const double *N1, *N2; /* left bases, borrowed from eqs */
    double *Rq, *Rw;       /* right basis rows for q and w (n6 x nr each) */
    int rq_borrowed;       /* Rq is the first nr columns of Phi */
    /* The structured storage keeps Rw = [W N2] in its parts (Rw NULL); W
     * is NULL when it is exactly zero (no reference motion, V = 0). */
    double *W;
    int v_zero; /* dense: V is exactly zero (scanned once, by init_bases) */
    int from_n1; /* the bases are N1's and N2's (W consistent), not inconsistent_w's */
} bases;

typedef struct eomi_storage {
    const char *name;
    /* ---- constraints (constraints.c) ----
     * Factors J^T and (J_nh N1)^T: sets rankJ, fN, k1, k2, N1, N2.
     * EOM_OK, EOM_ERR_NOMEM or EOM_ERR_NUMERICAL (not reported yet), or
     * EOMI_FALLBACK. */
    int (*factor_constraints)(const eomi_model *m, eomi_eqs *e);
    /* dep[i] = 1 for the rows of J that rank J < q makes dependent; the
     * count of dependent rows, or a negative status. */
    int (*redundant_rows)(const eomi_allocator *al, const eomi_eqs *e, int *dep);
    /* The screen for near dependence on the storage's own factor of J^T:
     * dep[i] = 1 for the rows of J whose pivot |R_kk| is below rtol times
     * the largest, and for the rows these combine with; the count of such
     * pivots, or a negative status. */
    int (*near_dependent_rows)(const eomi_allocator *al, const eomi_eqs *e, double rtol, int *dep);
    /* Row pos[i] of out (count x n6, ld count, zeroed) = row i of the set
     * for pos[i] >= 0. */
    void (*copy_rows)(const eomi_eqs *e, row_set set, const int *pos, int count, double *out);
    /* Y = alpha R X + beta Y, R the rows of the set (nrow x n6). */
    void (*mul_rows)(const eomi_eqs *e, row_set set, double alpha, int ncols, const double *X,
                     int ldx, double beta, double *Y, int ldy);
    /* The largest magnitude of an entry of the rows of the set. */
    double (*max_abs_rows)(const eomi_eqs *e, row_set set);
    /* dep[i] = 1 for the rows of the set in the left null space of the
     * set's rows (la_dependent_rows); *ndep their rank deficiency. */
    int (*dependent_rows)(const eomi_allocator *al, const eomi_eqs *e, row_set set, int *dep,
                          int *ndep);

    /* ---- preloads (preload.c, method.md 5); J of full row rank ----
     * Rigid: J^T lambda_J = -F. */
    int (*rigid_forces)(const eomi_model *m, eomi_eqs *e);
    /* Decides whether the system is statically determinate and, when it
     * is, solves lambda and the deflection (*determinate 1). */
    int (*determinate)(const eomi_model *m, eomi_eqs *e, const given_preloads *g,
                       int *determinate);
    /* Indeterminate: the augmented system when regular (*regular 1);
     * *regular 0 changes nothing. */
    int (*regular)(const eomi_model *m, eomi_eqs *e, const given_preloads *g, int *regular);
    /* The singular (or rank-deficient J) case: EoM's minimum-norm best
     * guess of the augmented system, *guess 1 when it was singular. */
    int (*best_guess)(const eomi_model *m, eomi_eqs *e, const given_preloads *g, int *guess);
    /* r = J^T lambda_J + H^T lambda_H + F and a = the sum of the
     * magnitudes of its terms, per body coordinate (n6 each). */
    void (*equilibrium_terms)(const eomi_eqs *e, double *r, double *a);

    /* ---- elimination (eliminate.c, method.md 7 and 8) ----
     * Y = V X (n6 x ncols). */
    void (*mul_V)(const eomi_eqs *e, int ncols, const double *X, double *Y);
    /* W = the minimum-norm solution of J W = B (q x ncols). */
    int (*minnorm_J)(const eomi_allocator *al, const eomi_eqs *e, int ncols, const double *B,
                     int ldb, double *W, int ldw);
    /* W += N1 beta, beta (k1 x ncols) the minimum-norm solution of
     * (J_nh N1) beta = B (t x ncols). */
    int (*add_n1_nh)(const eomi_allocator *al, const eomi_eqs *e, int ncols, const double *B,
                     int ldb, double *W, int ldw);
    /* Allocates the right basis of b (its sizes and N1, N2 set) and
     * points *W at the room for W (n6 x k1, ld n6), NULL when W is exactly
     * zero (nothing to solve). */
    int (*init_bases)(const eomi_allocator *al, const eomi_eqs *e, bases *b, double **W);
    /* W does not satisfy J_nh W = 0: replaces the right basis by the null
     * space of the whole J_r, or EOMI_FALLBACK. */
    int (*inconsistent_w)(const eomi_allocator *al, const eomi_eqs *e, bases *b);
    /* Forms E, A, B and Phi of the reduced system (eliminate.c's
     * set_sizes); Fu and Fr have nin + nx columns. */
    int (*assemble)(const eomi_allocator *al, eomi_eqs *e, bases *b, const double *Fu,
                    const double *Fr, int nin, int nx, eomi_ss *ss);
} eomi_storage;

extern const eomi_storage eomi_storage_dense;
extern const eomi_storage eomi_storage_sparse;

/* Shared helpers the storages call. */
/* Records the condition estimate of a determinate equilibrium solve
 * (preload.c). */
void eomi_note_preload_cond(eomi_eqs *e, double cond);
/* The model's length L behind the constraint factor's weights D
 * (constraints.c; D: a body's translations by L, its rotations by 1), and
 * X := D X for X with n6 rows, X := X D for X with n6 columns (exact: L
 * is a power of 2). */
double eomi_null_length(const eomi_model *m);
void eomi_null_scale_rows(double len, int n6, int ncols, double *X, int ldx);
void eomi_null_scale_cols(double len, int m, int n6, double *X, int ldx);
/* 1 where the length len (eomi_null_length's) takes the whole of the
 * weights: S (eomi_force_rows_scale with eomi_row_length(len)) and N1 =
 * X R^-1 (LA_ORTH_ROWS); 0 where only D applies (N1 the Householder Q of
 * D null(J D), LA_ORTH_HOUSEHOLDER) or none (len 1).  The one rule, for
 * every caller (docs/method.md "Weighted null space"). */
int eomi_null_full(double len);
/* The length S divides J's force rows by: len where eomi_null_full, else
 * 1 (S = I). */
double eomi_row_length(double len);
/* X := S X (X m x ncols), S the row weights of J (m x n6, ld ldj): 1 / len
 * on J's force rows (a translation entry not zero), 1 on its moment rows,
 * so that S J D has rows of like size as well as columns (exact: a power
 * of 2; null(S J D) = null(J D)). */
void eomi_force_rows_scale(double len, int m, int n6, const double *J, int ldj, int ncols,
                           double *X, int ldx);
/* The same weights for the structured storage: D's entry of coordinate j
 * (len on a translation, 1 on a rotation), and s (J->m) the diagonal of
 * S for J in compressed columns (1 / len on the force rows, else 1). */
double eomi_null_weight(double len, int j);
void eomi_force_rows_weights(double len, const la_sp *J, double *s);
/* The round-off floor of the pivots of (J_nh N1)^T (constraints.c,
 * docs/method.md "Constraint elimination"): N1 is J's null space only to
 * max(q, n6) eps cond(J), so a row of J_nh that repeats constraints of J
 * (exactly zero on null(J)) comes out of J_nh N1 at up to that times its
 * size.  cond_j is the factor's estimate of cond(J) (of S J D when N1 is
 * weighted), nh_row the largest 2-norm of J_nh's rows (of J_nh D). */
double eomi_nh_rank_floor(int q, int n6, double cond_j, double nh_row);
/* The largest 2-norm of the rows of X D (m x n6 dense, D the weights of
 * len; eomi_null_scale_cols). */
double eomi_weighted_row_size(double len, int m, int n6, const double *X, int ldx);
/* The sizes of the reduced system (eliminate.c). */
void eomi_ss_set_sizes(const bases *b, int nin, int nx, eomi_ss *ss);
/* E(0:k1, 0:nr) = [I 0] and A(0:k1, k1:nr) = N1^T N2, exactly, for the
 * bases [N1 0; W N2] (eliminate.c); 1 when what it wrote is finite. */
int eomi_kinematic_rows(const eomi_eqs *e, eomi_ss *ss);

#endif
