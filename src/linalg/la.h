/* libeom linear algebra: dense column-major helpers over LAPACKE and BLAS.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * This layer knows no mechanics.  Every function returns EOM_OK,
 * EOM_ERR_NOMEM or EOM_ERR_NUMERICAL (a LAPACK failure); results are
 * allocated with the allocator passed in and owned by the caller.
 *
 * Rank decisions follow EoM: a pivot (or singular value) counts when it is
 * above max(m, n) * eps * (the largest one).
 */
#ifndef EOM_LINALG_LA_H
#define EOM_LINALG_LA_H

#include "base/alloc.h"

/* C = alpha op(A) op(B) + beta C, op = 'N' or 'T' (dgemm). */
void la_gemm(char ta, char tb, int m, int n, int k, double alpha, const double *A, int lda,
             const double *B, int ldb, double beta, double *C, int ldc);

/* Orthonormal basis of the null space of the m x n matrix A: *N is n x *k.
 * With m == 0 the basis is the identity.  Found by QR with column pivoting
 * of A^T.  If rank is not NULL it receives the rank of A. */
int la_null(const eomi_allocator *al, int m, int n, const double *A, int lda, double **N,
            int *k, int *rank);

/* Numerical rank of A (QR with column pivoting). */
int la_rank(const eomi_allocator *al, int m, int n, const double *A, int lda, int *rank);

/* Minimum-norm least-squares solution X (n x nrhs) of A X = B, A m x n,
 * B m x nrhs; the rank used is returned in *rank (may be NULL). */
int la_lstsq(const eomi_allocator *al, int m, int n, int nrhs, const double *A, int lda,
             const double *B, int ldb, double *X, int *rank);

/* Marks (dep[i] = 1) the rows of A that take part in a linear dependence
 * among the rows: those with a weight above tolerance in some vector of the
 * left null space.  *ndep gets the dimension of that null space. */
int la_dependent_rows(const eomi_allocator *al, int m, int n, const double *A, int lda,
                      int *dep, int *ndep);

/* Copies an m x n block. */
void la_copy(int m, int n, const double *A, int lda, double *B, int ldb);

/* Largest absolute entry. */
double la_maxabs(int m, int n, const double *A, int lda);

#endif
