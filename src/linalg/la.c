/* libeom linear algebra: dense helpers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _DEFAULT_SOURCE /* madvise */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <cblas.h>
#include <lapacke.h>

#include "eom/eom.h"
#include "linalg/la.h"

void la_gemm(char ta, char tb, int m, int n, int k, double alpha, const double *A, int lda,
             const double *B, int ldb, double beta, double *C, int ldc)
{
    if (m <= 0 || n <= 0)
        return;
    if (k <= 0 || alpha == 0.0) {
        /* OpenBLAS scales C by beta and stops there. */
        for (int j = 0; j < n; j++)
            for (int i = 0; i < m; i++)
                C[i + (size_t)j * ldc] = beta == 0.0 ? 0.0 : beta * C[i + (size_t)j * ldc];
        return;
    }
    if (la_gemm_small(ta, tb, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc))
        return;
    cblas_dgemm(CblasColMajor, ta == 'T' ? CblasTrans : CblasNoTrans,
                tb == 'T' ? CblasTrans : CblasNoTrans, m, n, k, alpha, A, lda, B, ldb, beta, C,
                ldc);
}

void la_syrk_lower(int n, int k, double alpha, const double *A, int lda, double beta, double *C,
                   int ldc)
{
    if (n > 0)
        cblas_dsyrk(CblasColMajor, CblasLower, CblasTrans, n, k, alpha, A, lda, beta, C, ldc);
}

/* Large buffers are offered to the kernel for transparent huge pages
 * before their first touch (the whole 2 MiB pages inside the buffer only).
 * On a virtual machine a 4 KiB page fault costs about 10 us: touching the
 * 160 MB of results of chain_1000 took 0.4 s, against 20 ms with huge
 * pages (docs/performance.md).  The ends that cannot be huge (less than
 * 2 MiB each, the block being aligned as its allocator likes) are made
 * present at once (MADV_POPULATE_WRITE, Linux 5.14): one call instead of
 * up to 511 faults each.  Hints: they change no contents, and a refusal
 * (THP disabled, an older kernel, a mapping that cannot have them) changes
 * nothing. */
#define HUGE_PAGE ((uintptr_t)2 << 20)
#define HUGE_MIN ((size_t)8 << 20)
#define SMALL_PAGE ((uintptr_t)4096)

#if defined(__linux__) && defined(MADV_HUGEPAGE)
static void populate(uintptr_t from, uintptr_t to)
{
#if defined(MADV_POPULATE_WRITE)
    from &= ~(SMALL_PAGE - 1);
    if (to > from)
        (void)madvise((void *)from, to - from, MADV_POPULATE_WRITE);
#else
    (void)from;
    (void)to;
#endif
}
#endif

static void advise_huge(void *p, size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (!p || bytes < HUGE_MIN)
        return;
    uintptr_t a = ((uintptr_t)p + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
    uintptr_t e = ((uintptr_t)p + bytes) & ~(HUGE_PAGE - 1);
    if (e > a)
        (void)madvise((void *)a, e - a, MADV_HUGEPAGE);
    populate((uintptr_t)p, a);
    populate(e, (uintptr_t)p + bytes);
#else
    (void)p;
    (void)bytes;
#endif
}

double *la_scratch(const eomi_allocator *al, size_t n)
{
    size_t bytes = (n ? n : 1) * sizeof(double);
    double *p = eomi_realloc(al, NULL, bytes);
    advise_huge(p, bytes);
    return p;
}

double *la_lazy(const eomi_allocator *al, size_t n, int *zeroed)
{
    size_t bytes = (n ? n : 1) * sizeof(double);
    double *p = eomi_alloc_lazy(al, bytes, zeroed);
    advise_huge(p, bytes);
    return p;
}

double *la_zalloc(const eomi_allocator *al, size_t n)
{
    double *p = la_scratch(al, n);
    if (p)
        memset(p, 0, (n ? n : 1) * sizeof *p);
    return p;
}

void la_copy(int m, int n, const double *A, int lda, double *B, int ldb)
{
    for (int j = 0; j < n; j++)
        memcpy(B + (size_t)j * ldb, A + (size_t)j * lda, (size_t)m * sizeof(double));
}

double la_maxabs(int m, int n, const double *A, int lda)
{
    double r = 0.0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++) {
            double v = fabs(A[i + (size_t)j * lda]);
            if (v > r)
                r = v;
        }
    return r;
}

void la_ldexp(int m, int n, double *M, int ld, int e)
{
    for (int j = 0; M && e && j < n; j++)
        for (int i = 0; i < m; i++)
            M[i + (size_t)j * ld] = ldexp(M[i + (size_t)j * ld], e);
}

void la_negate(int m, int n, double *A, int lda)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++)
            A[i + (size_t)j * lda] = -A[i + (size_t)j * lda];
}

/* la_nonfinite_bits ORed over chunks, so a bad entry stops the scan
 * within one chunk. */
int la_all_finite(size_t n, const double *x)
{
    for (size_t c = 0; c < n; c += 4096) {
        size_t end = n - c < 4096 ? n : c + 4096;
        uint64_t bad = 0;
        for (size_t i = c; i < end; i++)
            bad |= la_nonfinite_bits(x[i]);
        if (bad >> 63)
            return 0;
    }
    return 1;
}

/* A column at a time, the bits of its entries ORed without their signs:
 * zero exactly when every entry is +0 or -0 (a NaN has bits left).  A
 * branch-free loop the compiler vectorises: the dense path scans its
 * n6 x n6 V and C, which are usually zero, so the whole matrix is read. */
int la_is_zero(int m, int n, const double *A, int lda)
{
    const uint64_t magnitude = ~((uint64_t)1 << 63);
    for (int j = 0; j < n; j++) {
        const double *a = A + (size_t)j * lda;
        uint64_t bits = 0;
        for (int i = 0; i < m; i++) {
            uint64_t b;
            memcpy(&b, a + i, sizeof b);
            bits |= b & magnitude;
        }
        if (bits)
            return 0;
    }
    return 1;
}

/* LAPACK through its _work variants: the plain LAPACKE calls scan every
 * input for NaN (the core checks its inputs once) and allocate their
 * workspace with malloc, outside the system's allocator.  The workspace is
 * the size a query returns, allocated once per call. */
static double *lapack_work(const eomi_allocator *al, double query, lapack_int *lw)
{
    *lw = query >= 1.0 ? (lapack_int)query : 1;
    return la_scratch(al, (size_t)*lw);
}

/* dgeqp3 of the n x m matrix W (ld n), perm 0-based (m entries). */
static int dgeqp3_pivoted(const eomi_allocator *al, int n, int m, double *W, int *perm,
                          double *tau)
{
    lapack_int *jpvt = eomi_alloc(al, (size_t)m * sizeof *jpvt); /* zeroed: all free */
    double query;
    lapack_int lw;
    int st = EOM_ERR_NOMEM;
    if (!jpvt)
        return st;
    st = EOM_ERR_NUMERICAL;
    if (LAPACKE_dgeqp3_work(LAPACK_COL_MAJOR, n, m, W, n, jpvt, tau, &query, -1) != 0)
        goto done;
    st = EOM_ERR_NOMEM;
    double *work = lapack_work(al, query, &lw);
    if (!work)
        goto done;
    lapack_int info = LAPACKE_dgeqp3_work(LAPACK_COL_MAJOR, n, m, W, n, jpvt, tau, work, lw);
    eomi_free(al, work);
    st = info == 0 ? EOM_OK : EOM_ERR_NUMERICAL;
    for (int j = 0; j < m && !st; j++)
        perm[j] = (int)jpvt[j] - 1;
done:
    eomi_free(al, jpvt);
    return st;
}

int la_qr_pivots(const eomi_allocator *al, int n, int m, double *W, int *perm, double *tau,
                 double *work)
{
    int kmin = m < n ? m : n, st;
    if (kmin <= LA_QRP_MAX) {
        double *own = work ? NULL : la_scratch(al, (size_t)3 * m);
        st = work || own ? EOM_OK : EOM_ERR_NOMEM;
        if (!st)
            la_qrp(n, m, W, n, perm, tau, work ? work : own);
        eomi_free(al, own);
    } else {
        st = dgeqp3_pivoted(al, n, m, W, perm, tau);
    }
    return st;
}

/* QR with column pivoting of the transpose of A (m x n, m > 0) into the
 * n x m work array W (ld n); returns the rank: the pivots above
 * max(m, n) eps |R_00| and above floor.  tau has min(m, n) entries, perm
 * m (0-based, may be NULL). */
static int qrp_transpose(const eomi_allocator *al, int m, int n, const double *A, int lda,
                         double floor, int forced, double *W, int *perm, double *tau, int *rank)
{
    for (int i = 0; i < m; i++)
        for (int j = 0; j < n; j++)
            W[j + (size_t)i * n] = A[i + (size_t)j * lda];
    int kmin = m < n ? m : n;
    int *p = perm ? perm : eomi_alloc(al, (size_t)m * sizeof *p);
    if (!p)
        return EOM_ERR_NOMEM;
    int st = la_qr_pivots(al, n, m, W, p, tau, NULL);
    if (p != perm)
        eomi_free(al, p);
    if (st)
        return st;
    if (forced >= 0) {
        *rank = forced < kmin ? forced : kmin;
        return EOM_OK;
    }
    double r00 = kmin > 0 ? fabs(W[0]) : 0.0;
    double tol = fmax((m > n ? m : n) * DBL_EPSILON * r00, floor);
    int r = 0;
    while (r < kmin && fabs(W[r + (size_t)r * n]) > tol)
        r++;
    *rank = r;
    return EOM_OK;
}

/* x := H_i x for one column (below). */
static void reflect_one(int n, const double *v, double tau, int i, double *x)
{
    double w = x[i];
    for (int l = i + 1; l < n; l++)
        w += v[l] * x[l];
    w *= tau;
    x[i] -= w;
    for (int l = i + 1; l < n; l++)
        x[l] -= w * v[l];
}

/* X := H_i X for the reflector H_i = I - tau_i v v^T, v = [1; F(i+1:n, i)]
 * (LAPACK's Householder form), on the rows i..n-1 of the ncols columns.
 * Four columns at a time: four independent sums, each in the order of
 * reflect_one (so the same bits), instead of one chain of dependent adds. */
static void reflect(int n, int ncols, const double *F, const double *tau, int i, double *X,
                    int ldx)
{
    const double *v = F + (size_t)i * n;
    double t = tau[i];
    int j = 0;
    for (; j + 4 <= ncols; j += 4) {
        double *x0 = X + (size_t)j * ldx, *x1 = x0 + ldx, *x2 = x1 + ldx, *x3 = x2 + ldx;
        double w0 = x0[i], w1 = x1[i], w2 = x2[i], w3 = x3[i];
        for (int l = i + 1; l < n; l++) {
            double vl = v[l];
            w0 += vl * x0[l];
            w1 += vl * x1[l];
            w2 += vl * x2[l];
            w3 += vl * x3[l];
        }
        w0 *= t;
        w1 *= t;
        w2 *= t;
        w3 *= t;
        x0[i] -= w0;
        x1[i] -= w1;
        x2[i] -= w2;
        x3[i] -= w3;
        for (int l = i + 1; l < n; l++) {
            double vl = v[l];
            x0[l] -= w0 * vl;
            x1[l] -= w1 * vl;
            x2[l] -= w2 * vl;
            x3[l] -= w3 * vl;
        }
    }
    for (; j < ncols; j++)
        reflect_one(n, v, t, i, X + (size_t)j * ldx);
}

/* Below this many multiply-adds the reflectors are applied by plain loops:
 * for the small systems of the dense path the per-call cost of dormqr
 * (dlarf's BLAS calls, the workspace) exceeds the arithmetic. */
#define SMALL_APPLY 200000

/* X (n x ncols) := Q X (trans 'N') or Q^T X ('T') for the Householder form
 * (F, tau) of k reflectors of length n. */
static int apply_q(const eomi_allocator *al, char trans, int n, int ncols, int k, const double *F,
                   const double *tau, double *X, int ldx)
{
    if (k == 0 || ncols == 0)
        return EOM_OK;
    if ((double)n * k * ncols < SMALL_APPLY) {
        for (int t = 0; t < k; t++)
            reflect(n, ncols, F, tau, trans == 'T' ? t : k - 1 - t, X, ldx);
        return EOM_OK;
    }
    double query;
    lapack_int lw;
    if (LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', trans, n, ncols, k, F, n, tau, X, ldx, &query,
                            -1) != 0)
        return EOM_ERR_NUMERICAL;
    double *work = lapack_work(al, query, &lw);
    if (!work)
        return EOM_ERR_NOMEM;
    lapack_int info =
        LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', trans, n, ncols, k, F, n, tau, X, ldx, work, lw);
    eomi_free(al, work);
    return info == 0 ? EOM_OK : EOM_ERR_NUMERICAL;
}

/* N (n x (n - r), ld n) = Q(:, r:): Q applied to the last n - r unit
 * vectors.  Q itself is never formed: the callers need only these columns
 * and products with Q, and dorgqr of the whole n x n Q cost the bicycle
 * more than all of its products with Q. */
static int null_columns(const eomi_allocator *al, int n, int k, const double *F,
                        const double *tau, int r, double *N)
{
    int c = n - r;
    memset(N, 0, (size_t)n * c * sizeof *N);
    for (int j = 0; j < c; j++)
        N[r + j + (size_t)j * n] = 1.0;
    return apply_q(al, 'N', n, c, k, F, tau, N, n);
}

/* One pass on X's Householder QR X = Q R, R's diagonal made positive
 * (*off := the largest |R - I| entry).  LA_ORTH_ROWS: X := X R^-1, each
 * row of X multiplied by R^-1, so that a row small against the others
 * keeps its own relative accuracy.  LA_ORTH_HOUSEHOLDER: X := Q, formed
 * from the Householder vectors, exactly orthonormal but in error by eps of
 * its columns' norm in every entry. */
static int orthonormal_pass(const eomi_allocator *al, int n, int k, double *X, int ldx,
                            la_orth_mode mode, double *off)
{
    double *F = eomi_dalloc(al, (size_t)n * k + 1), *tau = eomi_dalloc(al, (size_t)k + 1);
    double query, *work = NULL;
    lapack_int lw;
    int st = EOM_ERR_NOMEM;
    if (!F || !tau)
        goto done;
    la_copy(n, k, X, ldx, F, n);
    st = EOM_ERR_NUMERICAL;
    if (LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, n, k, F, n, tau, &query, -1) != 0)
        goto done;
    st = EOM_ERR_NOMEM;
    if (!(work = lapack_work(al, query, &lw)))
        goto done;
    st = EOM_ERR_NUMERICAL;
    if (LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, n, k, F, n, tau, work, lw) != 0)
        goto done;
    *off = 0;
    for (int j = 0; j < k; j++) {
        double sign = F[j + (size_t)j * n] < 0 ? -1.0 : 1.0;
        if (!(F[j + (size_t)j * n] != 0))
            goto done;
        for (int c = j; c < k && mode == LA_ORTH_ROWS; c++) {
            F[j + (size_t)c * n] *= sign;
            *off = fmax(*off, fabs(F[j + (size_t)c * n] - (c == j)));
        }
    }
    if (mode == LA_ORTH_ROWS) {
        cblas_dtrsm(CblasColMajor, CblasRight, CblasUpper, CblasNoTrans, CblasNonUnit, n, k, 1.0,
                    F, n, X, ldx);
        st = EOM_OK;
        goto done;
    }
    for (int j = 0; j < k; j++) {
        memset(X + (size_t)j * ldx, 0, (size_t)n * sizeof *X);
        X[j + (size_t)j * ldx] = 1.0;
    }
    st = apply_q(al, 'N', n, k, k, F, tau, X, ldx);
    /* R's diagonal made positive: for orthonormal columns X stays X */
    for (int j = 0; j < k && !st; j++)
        if (F[j + (size_t)j * n] < 0)
            for (int i = 0; i < n; i++)
                X[i + (size_t)j * ldx] = -X[i + (size_t)j * ldx];
done:
    eomi_free(al, work);
    eomi_free(al, F);
    eomi_free(al, tau);
    return st;
}

/* X R^-1 is orthonormal to eps cond(X) (as Gram-Schmidt): a pass whose R
 * is within 1/2 of I started from columns of condition below 3 and left
 * them orthonormal to round-off; X = D N1w of the weighted null space has
 * a condition up to the weight, so a few passes at most ("twice is
 * enough" for cond(X) below 1/eps).  After max_passes X is left as the
 * last pass made it (not met: on the bicycle at lengths from 1e-5 to
 * 1e150 the second pass's R is within 4e-14 of I).  The Householder Q is
 * orthonormal after one pass. */
int la_orthonormalise(const eomi_allocator *al, int n, int k, double *X, int ldx,
                      la_orth_mode mode)
{
    enum { max_passes = 4 };
    double off = 1.0;
    for (int pass = 0; pass < max_passes && off > 0.5; pass++) {
        int st = orthonormal_pass(al, n, k, X, ldx, mode, &off);
        if (st)
            return st;
    }
    return EOM_OK;
}

int la_null(const eomi_allocator *al, int m, int n, const double *A, int lda, double **N,
            int *k, int *rank)
{
    *N = NULL;
    *k = 0;
    double *W = eomi_dalloc(al, (size_t)n * m + 1);
    double *tau = eomi_dalloc(al, (size_t)(m < n ? m : n) + 1);
    double *B = NULL;
    int r = 0, status = EOM_ERR_NOMEM;
    if (!W || !tau)
        goto done;
    if (m > 0 && (status = qrp_transpose(al, m, n, A, lda, 0.0, -1, W, NULL, tau, &r)))
        goto done;
    status = EOM_ERR_NOMEM;
    if (!(B = eomi_dalloc(al, (size_t)n * (n - r) + 1)))
        goto done;
    if ((status = null_columns(al, n, m < n ? m : n, W, tau, r, B))) {
        eomi_free(al, B);
        goto done;
    }
    *N = B;
    *k = n - r;
    if (rank)
        *rank = r;
done:
    eomi_free(al, W);
    eomi_free(al, tau);
    return status;
}

int la_rank(const eomi_allocator *al, int m, int n, const double *A, int lda, int *rank)
{
    return la_rank_floor(al, m, n, A, lda, 0.0, rank);
}

int la_rank_floor(const eomi_allocator *al, int m, int n, const double *A, int lda, double floor,
                  int *rank)
{
    *rank = 0;
    if (m == 0 || n == 0)
        return EOM_OK;
    /* rank(A) = rank(A^T): factor A^T, as la_null does. */
    double *W = eomi_dalloc(al, (size_t)n * m);
    double *tau = eomi_dalloc(al, (size_t)(m < n ? m : n) + 1);
    int status = EOM_ERR_NOMEM;
    if (W && tau)
        status = qrp_transpose(al, m, n, A, lda, floor, -1, W, NULL, tau, rank);
    eomi_free(al, W);
    eomi_free(al, tau);
    return status;
}

int la_lstsq(const eomi_allocator *al, int m, int n, int nrhs, const double *A, int lda,
             const double *B, int ldb, double *X, int *rank)
{
    return la_lstsq_cond(al, m, n, nrhs, A, lda, B, ldb, X, rank, NULL);
}

/* max |T_kk| / min |T_kk| of the r x r upper triangle at T (ld ldt): the
 * pivot ratio, as the structured path's la_sqr_diag_cond; +Inf when a
 * pivot is zero. */
static double triangle_cond(int r, const double *T, int ldt)
{
    double big = 0, small = INFINITY;
    for (int k = 0; k < r; k++) {
        double d = fabs(T[k + (size_t)k * ldt]);
        big = fmax(big, d);
        small = fmin(small, d);
    }
    if (r == 0)
        return 1.0;
    return small > 0 ? big / small : INFINITY;
}

/* la_qrp_lstsq on Aw, Bw (copies of A, B): EOM_OK with *rank = n when
 * it solved, 1 when dgelsy must (Aw copied afresh if la_qrp_lstsq had
 * factored it; Bw is untouched), or EOM_ERR_NOMEM.  For the small systems
 * of the dense path dgelsy's own costs (two calls for the workspace,
 * ilaenv, the Fortran layers) were most of the solve. */
static int small_lstsq(const eomi_allocator *al, int m, int n, int nrhs, const double *A, int lda,
                       double *Aw, double *Bw, int ldw, double rcond, lapack_int *rank)
{
    if (!la_qrp_lstsq_shape(m, n))
        return 1;
    double *work = la_scratch(al, (size_t)6 * n + nrhs);
    if (!work)
        return EOM_ERR_NOMEM;
    int solved = la_qrp_lstsq(m, n, nrhs, Aw, m, Bw, ldw, rcond, work);
    eomi_free(al, work);
    if (solved == 1) {
        *rank = n;
        return EOM_OK;
    }
    if (solved < 0)
        la_copy(m, n, A, lda, Aw, m);
    return 1;
}

int la_lstsq_cond(const eomi_allocator *al, int m, int n, int nrhs, const double *A, int lda,
                  const double *B, int ldb, double *X, int *rank, double *cond)
{
    if (rank)
        *rank = 0;
    if (cond)
        *cond = 1.0;
    if (n == 0)
        return EOM_OK;
    if (m == 0) {
        memset(X, 0, (size_t)n * nrhs * sizeof(double));
        return EOM_OK;
    }
    int ldw = m > n ? m : n;
    double *Aw = eomi_dalloc(al, (size_t)m * n);
    double *Bw = eomi_dalloc(al, (size_t)ldw * nrhs);
    lapack_int *jpvt = eomi_alloc(al, (size_t)n * sizeof *jpvt);
    int status = EOM_ERR_NOMEM;
    if (!Aw || !Bw || !jpvt)
        goto done;
    la_copy(m, n, A, lda, Aw, m);
    for (int j = 0; j < nrhs; j++)
        memcpy(Bw + (size_t)j * ldw, B + (size_t)j * ldb, (size_t)m * sizeof(double));
    lapack_int rk = 0;
    double rcond = (m > n ? m : n) * DBL_EPSILON;
    if ((status = small_lstsq(al, m, n, nrhs, A, lda, Aw, Bw, ldw, rcond, &rk)) != 1)
        goto solved;
    double query;
    lapack_int lw;
    status = EOM_ERR_NUMERICAL;
    if (LAPACKE_dgelsy_work(LAPACK_COL_MAJOR, m, n, nrhs, Aw, m, Bw, ldw, jpvt, rcond, &rk, &query,
                            -1) != 0)
        goto done;
    status = EOM_ERR_NOMEM;
    double *work = lapack_work(al, query, &lw);
    if (!work)
        goto done;
    lapack_int info = LAPACKE_dgelsy_work(LAPACK_COL_MAJOR, m, n, nrhs, Aw, m, Bw, ldw, jpvt, rcond,
                                          &rk, work, lw);
    eomi_free(al, work);
    status = info == 0 ? EOM_OK : EOM_ERR_NUMERICAL;
solved:
    if (status)
        goto done;
    for (int j = 0; j < nrhs; j++)
        memcpy(X + (size_t)j * n, Bw + (size_t)j * ldw, (size_t)n * sizeof(double));
    if (rank)
        *rank = (int)rk;
    /* dgelsy leaves the triangle T11 of its complete orthogonal
     * factorisation in the leading rk x rk block: its condition is that of
     * the part of A the solution uses */
    if (cond)
        *cond = triangle_cond((int)rk, Aw, m);
    status = EOM_OK;
done:
    eomi_free(al, Aw);
    eomi_free(al, Bw);
    eomi_free(al, jpvt);
    return status;
}

int la_dependent_rows(const eomi_allocator *al, int m, int n, const double *A, int lda,
                      int *dep, int *ndep)
{
    memset(dep, 0, (size_t)m * sizeof *dep);
    *ndep = 0;
    if (m == 0)
        return EOM_OK;
    /* The left null space of A is the null space of A^T. */
    double *At = eomi_dalloc(al, (size_t)n * m);
    if (!At)
        return EOM_ERR_NOMEM;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++)
            At[j + (size_t)i * n] = A[i + (size_t)j * lda];
    double *N = NULL;
    int k = 0;
    int status = la_null(al, n, m, At, n, &N, &k, NULL);
    eomi_free(al, At);
    if (status)
        return status;
    for (int j = 0; j < k; j++)
        for (int i = 0; i < m; i++)
            if (fabs(N[i + (size_t)j * m]) > 1e-8)
                dep[i] = 1;
    *ndep = k;
    eomi_free(al, N);
    return EOM_OK;
}

/* ---- reusable QR of A^T ---- */

int la_qr_factor(const eomi_allocator *al, int m, int n, const double *A, int lda, la_qr *f)
{
    return la_qr_factor_floor(al, m, n, A, lda, 0.0, f);
}

/* The factor of A^T; its rank forced (>= 0) or decided by the pivots
 * above max(m, n) eps |R_00| and floor. */
static int qr_factor(const eomi_allocator *al, int m, int n, const double *A, int lda,
                     double floor, int forced, la_qr *f)
{
    memset(f, 0, sizeof *f);
    f->m = m;
    f->n = n;
    int kmin = m < n ? m : n;
    f->F = eomi_dalloc(al, (size_t)n * (m > 0 ? m : 1));
    f->tau = eomi_dalloc(al, (size_t)kmin + 1);
    f->perm = eomi_alloc(al, (size_t)(m + 1) * sizeof *f->perm);
    int st = EOM_ERR_NOMEM;
    if (!f->F || !f->tau || !f->perm)
        goto done;
    if (m > 0 && (st = qrp_transpose(al, m, n, A, lda, floor, forced, f->F, f->perm, f->tau, &f->rank)))
        goto done;
    st = EOM_ERR_NOMEM;
    if (!(f->N = eomi_dalloc(al, (size_t)n * (n - f->rank) + 1)))
        goto done;
    st = null_columns(al, n, kmin, f->F, f->tau, f->rank, f->N);
done:
    if (st)
        la_qr_free(al, f);
    return st;
}

int la_qr_factor_floor(const eomi_allocator *al, int m, int n, const double *A, int lda,
                       double floor, la_qr *f)
{
    return qr_factor(al, m, n, A, lda, floor, -1, f);
}

int la_qr_factor_rank(const eomi_allocator *al, int m, int n, const double *A, int lda, int rank,
                      la_qr *f)
{
    return qr_factor(al, m, n, A, lda, 0.0, rank < 0 ? 0 : rank, f);
}

double la_qr_diag_cond(const la_qr *f)
{
    int n = f->n, r = f->rank;
    if (r == 0)
        return 1.0;
    double small = fabs(f->F[(r - 1) + (size_t)(r - 1) * n]);
    return small > 0 ? fabs(f->F[0]) / small : INFINITY;
}

void la_qr_free(const eomi_allocator *al, la_qr *f)
{
    eomi_free(al, f->F);
    eomi_free(al, f->N);
    eomi_free(al, f->tau);
    eomi_free(al, f->perm);
    memset(f, 0, sizeof *f);
}

/* A block of bytes from al holding the first used bytes of p. */
static void *copy_block(const eomi_allocator *al, const void *p, size_t bytes, size_t used)
{
    void *q = eomi_realloc(al, NULL, bytes);
    if (q && used)
        memcpy(q, p, used);
    return q;
}

double *la_dup(const eomi_allocator *al, const double *x, size_t n)
{
    return copy_block(al, x, (n ? n : 1) * sizeof *x, n * sizeof *x);
}

int la_qr_copy(const eomi_allocator *al, const la_qr *src, la_qr *dst)
{
    int m = src->m, n = src->n, kmin = m < n ? m : n;
    size_t fb = (size_t)n * (m > 0 ? m : 1) * sizeof(double);
    size_t tb = ((size_t)kmin + 1) * sizeof(double), pb = (size_t)(m + 1) * sizeof(int);
    size_t nb = ((size_t)n * (n - src->rank) + 1) * sizeof(double);
    *dst = *src;
    dst->F = copy_block(al, src->F, fb, fb);
    dst->tau = copy_block(al, src->tau, tb, tb);
    dst->perm = copy_block(al, src->perm, pb, pb);
    dst->N = copy_block(al, src->N, nb, nb);
    if (dst->F && dst->tau && dst->perm && dst->N)
        return EOM_OK;
    la_qr_free(al, dst);
    return EOM_ERR_NOMEM;
}

const double *la_qr_null(const la_qr *f) { return f->N; }

/* The Householder products sum v^T x over entries that may be near the
 * overflow threshold (the fuzzing corpus has loads of 1e308, which an
 * explicit orthonormal Q multiplied without overflow): right-hand sides
 * that large are scaled by a power of 2, which is exact, and the result
 * scaled back (rare: the cost of ldexp does not matter).  Returns the
 * exponent e of the scale 2^e (0: none). */
static int scale_exponent(int m, int n, const double *A, int lda)
{
    double big = la_maxabs(m, n, A, lda);
    int e = 0;
    if (big > 0x1p500 && isfinite(big))
        frexp(big, &e);
    return e;
}

static void scale_pow2(int m, int n, double *A, int lda, int e)
{
    /* ldexp per entry: 2^e itself may not be representable (e = 1024) */
    for (int j = 0; e != 0 && j < n; j++)
        for (int i = 0; i < m; i++)
            A[i + (size_t)j * lda] = ldexp(A[i + (size_t)j * lda], e);
}

/* A = P R^T Q^T, so A x = b is R(1:r,:)^T Q1^T x = P^T b: with
 * x = Q1 z = Q [z; 0], R11^T z = (P^T b)(1:r). */
int la_qr_solve(const eomi_allocator *al, const la_qr *f, int nrhs, const double *b, int ldb,
                double *x, int ldx)
{
    int n = f->n, r = f->rank;
    for (int j = 0; j < nrhs; j++)
        memset(x + (size_t)j * ldx, 0, (size_t)n * sizeof(double));
    if (r == 0 || nrhs == 0)
        return EOM_OK;
    for (int j = 0; j < nrhs; j++)
        for (int i = 0; i < r; i++)
            x[i + (size_t)j * ldx] = b[f->perm[i] + (size_t)j * ldb];
    int e = scale_exponent(r, nrhs, x, ldx);
    scale_pow2(r, nrhs, x, ldx, -e);
    cblas_dtrsm(CblasColMajor, CblasLeft, CblasUpper, CblasTrans, CblasNonUnit, r, nrhs, 1.0,
                f->F, n, x, ldx);
    int st = apply_q(al, 'N', n, nrhs, f->m < n ? f->m : n, f->F, f->tau, x, ldx);
    scale_pow2(n, nrhs, x, ldx, e);
    return st;
}

/* A^T P = Q R: A^T y = c gives R (P^T y) = Q^T c; basic solution
 * (P^T y)(1:r) = R11^{-1} (Q^T c)(1:r), the rest zero. */
int la_qr_solve_transpose(const eomi_allocator *al, const la_qr *f, int nrhs, const double *c,
                          int ldc, double *y, int ldy)
{
    int n = f->n, m = f->m, r = f->rank;
    for (int j = 0; j < nrhs; j++)
        memset(y + (size_t)j * ldy, 0, (size_t)m * sizeof(double));
    if (r == 0 || nrhs == 0)
        return EOM_OK;
    double *z = la_scratch(al, (size_t)n * nrhs);
    if (!z)
        return EOM_ERR_NOMEM;
    la_copy(n, nrhs, c, ldc, z, n);
    int e = scale_exponent(n, nrhs, z, n);
    scale_pow2(n, nrhs, z, n, -e);
    int st = apply_q(al, 'T', n, nrhs, m < n ? m : n, f->F, f->tau, z, n);
    if (!st) {
        cblas_dtrsm(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, r, nrhs, 1.0,
                    f->F, n, z, n);
        scale_pow2(r, nrhs, z, n, e);
        for (int j = 0; j < nrhs; j++)
            for (int i = 0; i < r; i++)
                y[f->perm[i] + (size_t)j * ldy] = z[i + (size_t)j * n];
    }
    eomi_free(al, z);
    return st;
}

/* Left null vectors of A^T: P [-R11^{-1} R12; I]; a row takes part in a
 * dependence when its weight in one of them is not negligible. */
int la_qr_dependent_rows(const eomi_allocator *al, const la_qr *f, int *dep)
{
    int m = f->m, n = f->n, r = f->rank;
    memset(dep, 0, (size_t)m * sizeof *dep);
    if (r == m)
        return 0;
    double *w = eomi_dalloc(al, (size_t)r + 1);
    if (!w)
        return EOM_ERR_NOMEM;
    for (int j = r; j < m; j++) {
        dep[f->perm[j]] = 1;
        for (int i = 0; i < r; i++)
            w[i] = f->F[i + (size_t)j * n];
        if (r > 0)
            cblas_dtrsv(CblasColMajor, CblasUpper, CblasNoTrans, CblasNonUnit, r, f->F, n, w, 1);
        double big = 0;
        for (int i = 0; i < r; i++)
            big = fmax(big, fabs(w[i]));
        for (int i = 0; i < r; i++)
            if (fabs(w[i]) > LA_COMBINE_RTOL * fmax(1.0, big))
                dep[f->perm[i]] = 1;
    }
    eomi_free(al, w);
    return m - r;
}

int la_qr_apply_qt(const eomi_allocator *al, const la_qr *f, int ncols, double *X, int ldx)
{
    return apply_q(al, 'T', f->n, ncols, f->m < f->n ? f->m : f->n, f->F, f->tau, X, ldx);
}

int la_qr_near_dependent_rows(const eomi_allocator *al, const la_qr *f, double rtol, int *dep,
                              double *ratio)
{
    int m = f->m, n = f->n, r = f->rank, count = 0;
    memset(dep, 0, (size_t)m * sizeof *dep);
    *ratio = 1.0;
    if (r == 0)
        return 0;
    double r00 = fabs(f->F[0]);
    double *w = eomi_dalloc(al, (size_t)r + 1);
    if (!w)
        return EOM_ERR_NOMEM;
    for (int k = 1; k < r; k++) {
        double rkk = fabs(f->F[k + (size_t)k * n]);
        *ratio = fmin(*ratio, rkk / r00);
        if (rkk >= rtol * r00)
            continue;
        count++;
        dep[f->perm[k]] = 1;
        /* column k of R against the leading k x k triangle */
        for (int i = 0; i < k; i++)
            w[i] = f->F[i + (size_t)k * n];
        cblas_dtrsv(CblasColMajor, CblasUpper, CblasNoTrans, CblasNonUnit, k, f->F, n, w, 1);
        double big = 0;
        for (int i = 0; i < k; i++)
            big = fmax(big, fabs(w[i]));
        for (int i = 0; i < k; i++)
            if (fabs(w[i]) > LA_COMBINE_RTOL * fmax(1.0, big))
                dep[f->perm[i]] = 1;
    }
    eomi_free(al, w);
    return count;
}

_Static_assert(sizeof(lapack_int) == sizeof(int), "la.h passes LAPACK's pivots as int");

int la_lu_conditioned(int n, double *LU, int ld, int *piv, double anorm, double min_rcond,
                      double *work, int *iwork)
{
    double rcond = 0;
    if (LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, LU, ld, piv) != 0 ||
        LAPACKE_dgecon_work(LAPACK_COL_MAJOR, '1', n, LU, ld, anorm, &rcond, work, iwork) != 0 ||
        !(rcond > min_rcond))
        return EOM_ERR_NUMERICAL;
    return EOM_OK;
}

static double sumsq_over(int k, const double *x, size_t inc, double big)
{
    double s = 0.0;
    for (int i = 0; x && i < k; i++)
        s += (x[i * inc] / big) * (x[i * inc] / big);
    return s;
}

double la_norm_pair(int k, const double *x, size_t incx, int l, const double *y, size_t incy)
{
    double s = 0.0, t = 0.0;
    for (int i = 0; x && i < k; i++)
        s += x[i * incx] * x[i * incx];
    for (int i = 0; y && i < l; i++)
        t += y[i * incy] * y[i * incy];
    /* finite: nothing overflowed; above 2^-900, what underflowed is below
     * 2^-120 of it */
    if (isfinite(s + t) && s + t >= 0x1p-900)
        return sqrt(s + t);
    /* la_maxabs over k "columns" of one row: the entries inc apart; x or
     * y NULL with a count (a D not given) is empty */
    double big = fmax(x ? la_maxabs(1, k, x, (int)incx) : 0.0,
                      y ? la_maxabs(1, l, y, (int)incy) : 0.0);
    if (!(big > 0.0) || !isfinite(big))
        return big;
    return big * sqrt(sumsq_over(k, x, incx, big) + sumsq_over(l, y, incy, big));
}

/* S (n x n, ld) = X (ldx) with each row scaled by a power of two to about
 * unit length (scale: the factors), and its 1-norm: EOM_ERR_NUMERICAL
 * when a row's norm is subnormal (its factor would pass DBL_MAX, and an
 * inverse would hold a column of norm at least 1 / that norm: out of
 * range).  Inlined: on the small T of most models a call costs what the
 * loops do. */
static inline __attribute__((always_inline)) int scaled_rows(int n, const double *X, int ldx, double *S, int ld, double *scale,
                       double *anorm)
{
    for (int i = 0; i < n; i++) {
        int e;
        frexp(la_norm_pair(n, X + i, (size_t)ldx, 0, NULL, 0), &e);
        if (e < DBL_MIN_EXP)
            return EOM_ERR_NUMERICAL;
        scale[i] = ldexp(1.0, -e);
    }
    double big = 0;
    for (int j = 0; j < n; j++) {
        double sum = 0;
        for (int i = 0; i < n; i++)
            sum += fabs(S[i + (size_t)j * ld] = scale[i] * X[i + (size_t)j * ldx]);
        big = fmax(big, sum);
    }
    *anorm = big;
    return EOM_OK;
}

int la_regular_scaled(const eomi_allocator *al, int n, const double *X, int ldx)
{
    if (n == 0)
        return EOM_OK;
    double *S = la_scratch(al, (size_t)n * n + 5 * (size_t)n + 1), anorm;
    int *ints = eomi_alloc(al, 2 * ((size_t)n + 1) * sizeof *ints);
    int st = S && ints ? scaled_rows(n, X, ldx, S, n, S + (size_t)n * n, &anorm) : EOM_ERR_NOMEM;
    if (!st) /* the factors' room is free again for dgecon's 4 n */
        st = la_lu_conditioned(n, S, n, ints, anorm, n * DBL_EPSILON, S + (size_t)n * n, ints + n + 1);
    eomi_free(al, S);
    eomi_free(al, ints);
    return st;
}

/* inv (n x n, ld) = X^-1 for X n x n (ldx), by LU with partial pivoting
 * of X with each row scaled by a power of two to about unit length (exact,
 * undone on inv's columns; the test below then does not depend on the
 * units of the rows): EOM_ERR_NUMERICAL when the reciprocal 1-norm
 * condition number (from the computed inverse) is not above n eps, or
 * when a row's norm is subnormal or the inverse overflows (the
 * picks make X well conditioned: physical coordinates,
 * src/core/coordinates.c). */
int la_inverse_scaled(const eomi_allocator *al, int n, const double *X, int ldx, double *inv, int ld)
{
    if (n == 0) /* nothing to invert (and dgetri refuses a workspace of 0) */
        return EOM_OK;
    lapack_int lwork = (lapack_int)n * 64;
    double *buf = la_scratch(al, (size_t)lwork + (size_t)n + 1);
    lapack_int *piv = eomi_alloc(al, ((size_t)n + 1) * sizeof *piv);
    int st = buf && piv ? EOM_OK : EOM_ERR_NOMEM;
    if (st)
        goto done;
    double *scale = buf + lwork, anorm = 0, inorm = 0;
    if ((st = scaled_rows(n, X, ldx, inv, ld, scale, &anorm)))
        goto done;
    if (LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, inv, ld, piv) != 0 ||
        LAPACKE_dgetri_work(LAPACK_COL_MAJOR, n, inv, ld, piv, buf, lwork) != 0) {
        st = EOM_ERR_NUMERICAL;
        goto done;
    }
    /* the reciprocal condition number from the inverse itself (its 1-norm,
     * exact up to round-off, where dgecon estimates it from below at a
     * cost of several triangular solves: on the tiny T most of the call) */
    for (int j = 0; j < n; j++) {
        double sum = 0;
        for (int i = 0; i < n; i++)
            sum += fabs(inv[i + (size_t)j * ld]);
        inorm = fmax(inorm, sum);
    }
    if (!(1.0 / (anorm * inorm) > n * DBL_EPSILON)) {
        st = EOM_ERR_NUMERICAL;
        goto done;
    }
    uint64_t bad = 0; /* the unscaled inverse may still overflow */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            bad |= la_nonfinite_bits(inv[i + (size_t)j * ld] *= scale[j]);
    if (bad >> 63)
        st = EOM_ERR_NUMERICAL;
done:
    eomi_free(al, buf);
    eomi_free(al, piv);
    return st;
}
