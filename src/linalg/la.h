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

#include <stdint.h>
#include <string.h>

#include "base/alloc.h"

/* A row (column) takes part in a dependence when its coefficient in the
 * combination is above this fraction of the largest (or of 1): the one
 * significance rule of the dense and the structured screens. */
#define LA_COMBINE_RTOL 1e-8

/* C = alpha op(A) op(B) + beta C, op = 'N' or 'T' (dgemm). */
void la_gemm(char ta, char tb, int m, int n, int k, double alpha, const double *A, int lda,
             const double *B, int ldb, double beta, double *C, int ldc);

/* The lower triangle of C (n x n) = alpha A^T A + beta C (A k x n; dsyrk);
 * the strict upper triangle is not touched. */
void la_syrk_lower(int n, int k, double alpha, const double *A, int lda, double beta, double *C,
                   int ldc);

/* la_gemm's own products (gemm_small.c): op(A) op(B) with every
 * dimension at most LA_GEMM_SMALL_MAX and m n k at most
 * LA_GEMM_SMALL_WORK, made with OpenBLAS's sums where the CPU has FMA
 * (1: done), else 0 (the caller calls BLAS; also for a transposed A of
 * m k > 256 with n < 8, whose packing would cost more than BLAS's call).
 * A transposed A is packed on the stack (LA_GEMM_SMALL_MAX^2 doubles,
 * 32 KiB). */
#define LA_GEMM_SMALL_MAX 64
#define LA_GEMM_SMALL_WORK 80000
int la_gemm_small(char ta, char tb, int m, int n, int k, double alpha, const double *A, int lda,
                  const double *B, int ldb, double beta, double *C, int ldc);

/* A += alpha x y^T (m x n, x and y of stride 1) with OpenBLAS's dger's
 * sums where the CPU has FMA (1: done), else 0 (call cblas_dger). */
int la_ger_small(int m, int n, double alpha, const double *x, const double *y, double *A, int lda);

/* Orthonormal basis of the null space of the m x n matrix A: *N is n x *k.
 * With m == 0 the basis is the identity.  Found by QR with column pivoting
 * of A^T.  If rank is not NULL it receives the rank of A. */
int la_null(const eomi_allocator *al, int m, int n, const double *A, int lda, double **N,
            int *k, int *rank);

/* Numerical rank of A (QR with column pivoting). */
int la_rank(const eomi_allocator *al, int m, int n, const double *A, int lda, int *rank);
/* la_rank, with the pivots at or below floor (an absolute size) not
 * counted either (la_qr_factor_floor's rule). */
int la_rank_floor(const eomi_allocator *al, int m, int n, const double *A, int lda, double floor,
                  int *rank);

/* Minimum-norm least-squares solution X (n x nrhs) of A X = B, A m x n,
 * B m x nrhs; the rank used is returned in *rank (may be NULL). */
int la_lstsq(const eomi_allocator *al, int m, int n, int nrhs, const double *A, int lda,
             const double *B, int ldb, double *X, int *rank);
/* The same, with *cond (may be NULL) an estimate (a lower bound) of the
 * condition number of the full-rank part of A that the solution uses: the
 * ratio of the largest to the smallest pivot of its triangular factor. */
int la_lstsq_cond(const eomi_allocator *al, int m, int n, int nrhs, const double *A, int lda,
                  const double *B, int ldb, double *X, int *rank, double *cond);

/* Marks (dep[i] = 1) the rows of A that take part in a linear dependence
 * among the rows: those with a weight above tolerance in some vector of the
 * left null space.  *ndep gets the dimension of that null space. */
int la_dependent_rows(const eomi_allocator *al, int m, int n, const double *A, int lda,
                      int *dep, int *ndep);

/* n doubles, not zeroed (eomi_dalloc zeroes): for buffers that are written
 * before they are read, so that large temporaries cost no memset.  Large
 * ones are advised for transparent huge pages before the first touch. */
double *la_scratch(const eomi_allocator *al, size_t n);
/* n doubles zeroed only where that is free (eomi_alloc_lazy: *zeroed
 * says whether they are), advised as la_scratch's: for large results
 * whose zero parts are then neither cleared nor touched (but for the
 * ends outside whole huge pages, made present at once as la_scratch's:
 * on chain_1000 A's and E's ends are written anyway, and were most of its
 * page faults, docs/performance.md round seven). */
double *la_lazy(const eomi_allocator *al, size_t n, int *zeroed);
/* The same, zeroed: for the large dense results. */
double *la_zalloc(const eomi_allocator *al, size_t n);
/* A copy of the n doubles at x (a block of one at least), or NULL. */
double *la_dup(const eomi_allocator *al, const double *x, size_t n);

/* ---- independent rows in order (pick.c) ---- */

/* X (n x k, ld ldx, k <= n, full column rank) := Q of X = Q R (R upper
 * triangular with a positive diagonal): an orthonormal basis of its span,
 * column j in the span of its first j + 1 columns.  LA_ORTH_ROWS forms it
 * as X R^-1, repeated until R is near I, so that each row keeps its own
 * relative accuracy (rows of sizes 1 and 1/L: method.md "Weighted null
 * space"); LA_ORTH_HOUSEHOLDER from the Householder vectors (cheaper; in
 * error by eps of the columns' norm in every entry).  EOM_ERR_NUMERICAL for
 * an exactly rank-deficient X. */
typedef enum { LA_ORTH_ROWS, LA_ORTH_HOUSEHOLDER } la_orth_mode;
int la_orthonormalise(const eomi_allocator *al, int n, int k, double *X, int ldx,
                      la_orth_mode mode);
/* 2-norm of the k entries r[0], r[ld], ... (a row of a column-major
 * matrix with leading dimension ld, or a vector with ld 1). */
double la_row_norm(int k, const double *r, int ld);
/* Whether a norm from a plain sum of squares (sqrt of it) is la_norm_pair's
 * too: 0, or between 2^-450 and DBL_MAX (its sum neither overflowed nor
 * fell below 2^-900).  Where not (a NaN included), la_row_norm forms it
 * again: a norm that overflowed to infinity made every entry of a product
 * pass a round-off test against it (masses of 1e155: M' of zeros). */
int la_norm_plain(double norm);
/* The 2-norm of x (k entries, incx apart) and y (l entries) together,
 * either NULL when empty: sqrt of the plain sums of squares (x's, then
 * y's: la_row_norm's bits for x alone) where they neither overflow nor
 * underflow, else the sums over the entries divided by the largest
 * modulus (a norm near DBL_MAX may then still round to infinity).  The
 * scaled path is taken when the plain sum overflows or falls below
 * 2^-900 (norms below 2^-450): not the analysis layer's [2^-500, 2^500]
 * range rule, only how the norm is computed, with the plain sum's bits
 * wherever it is used. */
double la_norm_pair(int k, const double *x, size_t incx, int l, const double *y, size_t incy);
/* v (k) := v minus its part in the span of the np orthonormal columns of
 * Q (k x np): classical Gram-Schmidt, done twice for accuracy. */
void la_orthogonalise(int k, int np, const double *Q, double *v);
/* Goes through the rows of R (n x k, ld) in order, skipping those with
 * skip[i] set (skip may be NULL), and appends to pick (*np of them so
 * far, with Q, k x need, the orthonormal basis of their span) each row
 * whose part normal to the rows picked is above rtol of its own length,
 * until need are picked; a row that is not gets dep[i] = 1 (dep may be
 * NULL).  v: room for k doubles.  The test is invariant to the scale of
 * each row. */
void la_pick_rows(int n, int k, const double *R, int ld, const char *skip, double rtol, int need,
                  int *pick, int *np, int *dep, double *Q, double *v);

/* Copies an m x n block. */
void la_copy(int m, int n, const double *A, int lda, double *B, int ldb);

/* Largest absolute entry. */
double la_maxabs(int m, int n, const double *A, int lda);
/* M (m x n, ld) := M 2^e, entry by entry with ldexp: exact where a factor
 * 2^e formed on its own would leave the double range (|e| > 1023); a
 * vector x of len entries inc apart is the 1 x len matrix of ld inc.
 * Nothing when M is NULL or e is 0. */
void la_ldexp(int m, int n, double *M, int ld, int e);
/* A = -A (m x n). */
void la_negate(int m, int n, double *A, int lda);
/* 1 when none of the n entries of x is an infinity or a NaN. */
int la_all_finite(size_t n, const double *x);
/* The test on one entry: bit 63 is set when v's exponent bits are all
 * ones (an infinity or a NaN), that is when (bits & exponent) + 2^52
 * reaches 2^63.  ORed over many entries, branch-free (it vectorises), one
 * shift at the end answers for all. */
static inline uint64_t la_nonfinite_bits(double v)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return (b & ((uint64_t)0x7ff << 52)) + ((uint64_t)1 << 52);
}
/* 1 when every entry of the m x n matrix A is exactly zero (a NaN is not). */
int la_is_zero(int m, int n, const double *A, int lda);


/* ---- column-pivoted QR of small matrices (qrp.c) ---- */

/* Up to this min(m, n), dgeqp3 factors without blocking (LAPACK's
 * crossover for DGEQRF), and la_qrp gives its very numbers. */
#define LA_QRP_MAX 128

/* A P = Q R (m x n, ld lda) in LAPACK's form: R on and above the diagonal,
 * the reflectors' tails below it, tau (min(m, n)); perm (n, 0-based):
 * column j of A P is column perm[j] of A.  work: 3 n doubles.  dgeqp3's
 * algorithm and BLAS calls for min(m, n) <= LA_QRP_MAX without its
 * per-call costs (tests/perf/test_qrp.c: the same bits). */
void la_qrp(int m, int n, double *A, int lda, int *perm, double *tau, double *work);
/* QR with column pivoting of the n x m matrix W (ld n) in place: la_qrp
 * when min(m, n) <= LA_QRP_MAX (dgeqp3's numbers without its per-call
 * costs), dgeqp3 (blocked) above; perm (m, 0-based), tau (min(m, n)),
 * work (3 m doubles for la_qrp, or NULL: allocated then).
 * EOM_ERR_NOMEM, EOM_ERR_NUMERICAL. */
int la_qr_pivots(const eomi_allocator *al, int n, int m, double *W, int *perm, double *tau,
                 double *work);

/* Up to this min(m, n), dgelsy applies Q^T reflector by reflector
 * (dormqr's block size). */
#define LA_QRP_LSTSQ_MAX 32

/* dgelsy's least-squares solution of A X = B (A m x n, B m x nrhs, ld
 * lda, ldb >= n) with rank tolerance rcond, computed with dgelsy's very
 * calls when dgelsy would find A of full column rank n, min(m, n) <=
 * LA_QRP_LSTSQ_MAX and no scaling: then X is in B's first n rows, A holds
 * dgelsy's R, and 1 is returned.  Otherwise B is untouched, and A too when
 * 0 is returned (too large, wide, all zero or in need of scaling: the
 * caller's copies go to dgelsy as they are); -1 when A was factored and
 * found of lower rank (dgelsy needs a fresh copy of A).  work: 6 n + nrhs
 * doubles. */
int la_qrp_lstsq(int m, int n, int nrhs, double *A, int lda, double *B, int ldb, double rcond,
                 double *work);
/* 1 when la_qrp_lstsq takes an m x n A by its shape (tall or square,
 * 0 < min(m, n) <= LA_QRP_LSTSQ_MAX): a caller asks before it allocates
 * la_qrp_lstsq's work. */
int la_qrp_lstsq_shape(int m, int n);

/* ---- QR with column pivoting of A^T, kept for reuse ----
 *
 * For an m x n matrix A (the rows of a constraint set), A^T P = Q R with Q
 * n x n orthogonal.  The rank r is decided as in la_null.  From one
 * factorisation: the null space of A (Q's last n - r columns), the range of
 * A^T (the first r), minimum-norm solutions of A x = b, least-squares
 * solutions of A^T y = c, and the dependences among the rows of A.
 */
typedef struct la_qr {
    int m, n, rank;
    double *F;  /* the factored A^T, n x m (Householder form of Q) */
    double *N;  /* Q(:, r:), n x (n - r): Q is applied, never formed */
    double *tau;
    int *perm;  /* column permutation of A^T (0-based): A^T[:, perm[j]] = (Q R)[:, j] */
} la_qr;

int la_qr_factor(const eomi_allocator *al, int m, int n, const double *A, int lda, la_qr *f);
/* la_qr_factor, with the pivots at or below floor (an absolute size, the
 * caller's bound on A's round-off) not counted in the rank either. */
int la_qr_factor_floor(const eomi_allocator *al, int m, int n, const double *A, int lda,
                       double floor, la_qr *f);
/* la_qr_factor with the rank given (decided on another matrix of the same
 * rank, e.g. A times an invertible one): its first rank pivots are kept. */
int la_qr_factor_rank(const eomi_allocator *al, int m, int n, const double *A, int lda, int rank,
                      la_qr *f);
/* |R_00| / |R_(r-1)(r-1)| of the factor's kept pivots (1 when the rank is
 * 0): an estimate of A's condition on its range, like la_sqr_diag_cond. */
double la_qr_diag_cond(const la_qr *f);
void la_qr_free(const eomi_allocator *al, la_qr *f);
/* *dst = a copy of src in blocks of al (the sizes la_qr_factor asks for). */
int la_qr_copy(const eomi_allocator *al, const la_qr *src, la_qr *dst);
/* Columns r..n-1 of Q: the null space of A (borrowed, n x (n - r), ld n). */
const double *la_qr_null(const la_qr *f);
/* x (n x nrhs, ld n) = minimum-norm solution of A x = b (b m x nrhs, ld m),
 * exact when b is in the range of A; b is not changed. */
int la_qr_solve(const eomi_allocator *al, const la_qr *f, int nrhs, const double *b, int ldb,
                double *x, int ldx);
/* y (m x nrhs) = a least-squares solution of A^T y = c (c n x nrhs), with
 * y = 0 on the dependent rows (the basic solution). */
int la_qr_solve_transpose(const eomi_allocator *al, const la_qr *f, int nrhs, const double *c,
                          int ldc, double *y, int ldy);
/* X (n x ncols, ld ldx) := Q^T X, Q applied in its Householder form. */
int la_qr_apply_qt(const eomi_allocator *al, const la_qr *f, int ncols, double *X, int ldx);
/* Near dependences: pivots k < rank with |R_kk| < rtol |R_00| (rows that
 * count as independent, but only just).  Marks those rows and the rows they
 * nearly depend on in dep; returns how many such pivots (0: well
 * conditioned), or EOM_ERR_NOMEM; *ratio gets the smallest |R_kk| / |R_00|. */
int la_qr_near_dependent_rows(const eomi_allocator *al, const la_qr *f, double rtol, int *dep,
                              double *ratio);
/* dep[i] = 1 for the rows of A that take part in a dependence; returns the
 * number of dependences (m - r), or EOM_ERR_NOMEM. */
int la_qr_dependent_rows(const eomi_allocator *al, const la_qr *f, int *dep);

/* LU with partial pivoting of the n x n matrix LU (ld; overwritten, the
 * pivots into piv, n) and the test of its reciprocal condition number
 * (LAPACK's 1-norm estimate, anorm the 1-norm of the matrix factorised):
 * EOM_OK when it is above min_rcond, EOM_ERR_NUMERICAL when it is not or
 * a pivot is exactly zero.  work: 4 n doubles, iwork: n ints.  (For the
 * gain G(0), src/analysis/analysis.c, which solves with the factors.) */
int la_lu_conditioned(int n, double *LU, int ld, int *piv, double anorm, double min_rcond,
                      double *work, int *iwork);
/* inv (n x n, ld) = X^-1 (n x n, ldx) by LU of X with its rows scaled by
 * powers of two: EOM_ERR_NUMERICAL when the reciprocal 1-norm condition
 * number of the scaled X (from the computed inverse's norm) is not above
 * n eps (a unit-invariant test), EOM_ERR_NOMEM. */
int la_inverse_scaled(const eomi_allocator *al, int n, const double *X, int ldx, double *inv,
                      int ld);
/* la_inverse_scaled's verdict without the inverse: EOM_ERR_NUMERICAL when
 * the reciprocal 1-norm condition number of X with its rows so scaled is
 * not above n eps by LAPACK's estimate (dgetrf, dgecon: a lower bound of
 * the condition number, within a small factor in practice), EOM_ERR_NOMEM. */
int la_regular_scaled(const eomi_allocator *al, int n, const double *X, int ldx);

#endif
