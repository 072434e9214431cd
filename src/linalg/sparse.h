/* libeom linear algebra: sparse matrices (compressed columns) and the
 * sparse QR of SuiteSparseQR, for the structured path of the core.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Like la.h this layer knows no mechanics.  Matrices are allocated with the
 * allocator passed in; the factorisations of la_sqr live partly in SPQR's
 * own memory (CHOLMOD's malloc: its allocator hooks are process-wide in
 * SuiteSparse 5, so they are left alone; docs/dependencies.md).
 */
#ifndef EOM_LINALG_SPARSE_H
#define EOM_LINALG_SPARSE_H

#include <stddef.h>

#include "base/alloc.h"

/* Compressed sparse columns, row indices sorted, no duplicates.  The index
 * type is SuiteSparse's (long on LP64), so that SPQR reads it in place. */
typedef long la_index;
typedef struct la_sp {
    int m, n;
    la_index *p; /* n + 1 column starts */
    la_index *i; /* row indices */
    double *x;
} la_sp;

/* Triplets (i, j, x), duplicates summed on conversion. */
typedef struct la_trip {
    int m, n;
    size_t nz, cap;
    int *i, *j;
    double *x;
} la_trip;

void la_trip_init(la_trip *t, int m, int n);
/* Adds s * B (rows x cols, column-major, ld ldb) at (r0, c0); exact zeros
 * are skipped.  EOM_OK or EOM_ERR_NOMEM. */
int la_trip_block(const eomi_allocator *al, la_trip *t, int r0, int c0, int rows, int cols,
                  const double *B, int ldb, double s);
int la_trip_add(const eomi_allocator *al, la_trip *t, int i, int j, double x);
void la_trip_free(const eomi_allocator *al, la_trip *t);

/* A = the sum of the triplets of t[0..nt-1] (all m x n). */
int la_sp_from_trips(const eomi_allocator *al, const la_trip *t, int nt, la_sp *A);
int la_sp_transpose(const eomi_allocator *al, const la_sp *A, la_sp *At);
void la_sp_free(const eomi_allocator *al, la_sp *A);
/* B = a copy of A in blocks of al. */
int la_sp_copy(const eomi_allocator *al, const la_sp *A, la_sp *B);
/* 1 when A and B have the same pattern and the same bits. */
int la_sp_same(const la_sp *A, const la_sp *B);
/* Y = alpha op(A) X + beta Y for X with ncols columns (op 'N' or 'T'). */
void la_sp_mul(char op, double alpha, const la_sp *A, int ncols, const double *X, int ldx,
               double beta, double *Y, int ldy);
/* Y(i, :) = alpha A(i, :) X + beta Y(i, :) for the rows i = only[0 ..
 * nonly) only, given At = A^T: the same numbers as la_sp_mul('N') gives
 * on those rows; the other rows of Y are not touched. */
void la_sp_mul_rows(const la_sp *At, double alpha, int ncols, const double *X, int ldx,
                    double beta, double *Y, int ldy, const int *only, int nonly);
/* The same rows, written packed: row only[r] of the product into row r of
 * Y (nonly x ncols, ld ldy); only may list them in any order. */
void la_sp_mul_rows_packed(const la_sp *At, double alpha, int ncols, const double *X, int ldx,
                           double beta, double *Y, int ldy, const int *only, int nonly);
/* The dense copy (m x n, ld m) of A, allocated. */
double *la_sp_dense(const eomi_allocator *al, const la_sp *A);
/* Largest 2-norm of a column. */
double la_sp_max_colnorm(const la_sp *A);

/* ---- sparse QR (SuiteSparseQR) ----
 *
 * A E = Q R for the m x n matrix A, with the rank decided as la_null does
 * for a pivoted QR: a column counts when its remaining 2-norm is above
 * max(m, n) * eps * (the largest column norm of A).  Q is m x m, kept as
 * Householder vectors and applied in place.  All factors live in libeom's
 * memory (the allocator passed to la_sqr_factor). */
typedef struct la_sqr {
    int m, n, rank;
    la_sp H;             /* Householder vectors, m x nh: H_k = I - tau_k h_k h_k^T */
    double *tau;         /* nh */
    la_index *hpinv;     /* row i of A is row hpinv[i] of the factored matrix */
    la_sp R;             /* rank x n, upper triangular */
    la_index *E;         /* A(:, E[k]) is column k of A E; NULL: identity */
    int *reach, nreach;  /* la_sqr_reach_null's rows (NULL until it runs) */
    const eomi_allocator *al; /* workspace of the solves and products */
} la_sqr;

int la_sqr_factor(const eomi_allocator *al, const la_sp *A, la_sqr *f);
void la_sqr_free(const eomi_allocator *al, la_sqr *f);
/* g = a copy of f in blocks of al (g->al = al). */
int la_sqr_copy(const eomi_allocator *al, const la_sqr *f, la_sqr *g);
/* X (m x ncols, ld ldx) := Q^T X (trans 'T') or Q X (trans 'N'), in column
 * blocks. */
int la_sqr_qmult(const la_sqr *f, char trans, int ncols, double *X, int ldx);
/* The rows i of X (m x ncols) on which rows [r0, r0 + nrows) of Q^T X
 * depend: *only gets them ascending (in f->al's blocks).  Returns their
 * count, or -1 when out of memory. */
int la_sqr_rows_reaching(const la_sqr *f, int r0, int nrows, int **only);
/* f->reach, f->nreach = la_sqr_rows_reaching(f, n, m - n): the rows of X
 * that the rows of Q^T X beyond A's columns (its left null space's
 * projections) depend on, formed once (nothing done when formed) and
 * copied and freed with f.  EOM_OK or EOM_ERR_NOMEM. */
int la_sqr_reach_null(la_sqr *f);
/* X (m x ncols, ld ldx, zero on entry) := Q(:, r0 : r0 + ncols), Q applied
 * to those unit vectors, given out[0 .. nout) = la_sqr_rows_reaching of
 * the same r0, ncols (the rows that can be non-zero; the others are not
 * written); *finite = 1 when every entry is finite. */
int la_sqr_q_unit(const la_sqr *f, int r0, int ncols, double *X, int ldx, const int *out,
                  int nout, int *finite);
/* dst (nrows x ncols, ld ldd) = alpha (Q^T X)(r0 : r0 + nrows, :) for X
 * m x ncols, which is not changed and of which only the rows only[0 ..
 * nonly) (la_sqr_rows_reaching of the same r0, nrows) are read.  *finite
 * becomes 0 when an entry of dst is not finite (else it is left). */
int la_sqr_qt_rows(const la_sqr *f, int ncols, const double *X, int ldx, int r0, int nrows,
                   double alpha, double *dst, int ldd, const int *only, int nonly, int *finite);
/* dep[i] = 1 for the rows i of A where some column of Q(:, rank:) (the
 * left null space of A) has an entry above tol in magnitude.  Works in
 * blocks of columns: Q(:, rank:) is never stored. */
int la_sqr_null_rows(const la_sqr *f, double tol, int *dep);
/* max |R_kk| / min |R_kk| over the rank: an estimate (a lower bound) of
 * the condition number of the full-rank part of A. */
double la_sqr_diag_cond(const la_sqr *f);
/* Near dependences among the columns of A (full column rank assumed):
 * pivots k < rank with |R_kk| below rtol times the largest |R_jj|.  Marks
 * in dep (n) the column of each and the columns it nearly combines
 * (R(0:k, 0:k)^{-1} R(0:k, k), entries above 1e-8 of the largest, as
 * la_qr_near_dependent_rows does); returns how many such pivots, or
 * EOM_ERR_NOMEM. */
int la_sqr_near_dependent_cols(const eomi_allocator *al, const la_sqr *f, double rtol, int *dep);
/* X (n x ncols) = E R^{-1} B(1:n) for B m x ncols (the rows of B beyond n
 * are ignored).  The solves need A of full column rank (EOM_ERR_NUMERICAL
 * otherwise). */
int la_sqr_solve_r(const la_sqr *f, int ncols, const double *B, int ldb, double *X, int ldx);
/* X (m x ncols) = [R^{-T} E^T B; 0] for B n x ncols. */
int la_sqr_solve_rt(const la_sqr *f, int ncols, const double *B, int ldb, double *X, int ldx);
/* Least-squares solution of A x = b (full column rank assumed):
 * x = E R^{-1} (Q^T b)(1:n).  b (m x ncols) is not changed. */
int la_sqr_lstsq(const eomi_allocator *al, const la_sqr *f, int ncols, const double *b, int ldb,
                 double *x, int ldx);
/* Minimum-norm solution of A^T x = b (A of full column rank): x = Q [R^{-T} E^T b; 0]. */
int la_sqr_minnorm_t(const la_sqr *f, int ncols, const double *b, int ldb, double *x, int ldx);

#endif
