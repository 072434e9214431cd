/* libeom linear algebra: a column-pivoted Householder QR for small matrices.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The small matrices of the dense path (J^T of a bicycle: 24 x 20) spent
 * most of their factorisation time in LAPACK's dgeqp3 around the
 * arithmetic: the workspace query, ilaenv, the Fortran reflector routines
 * and their scans, each BLAS call made through another layer.  This is the
 * same algorithm (the unblocked one dgeqp3 uses whenever min(m, n) is at
 * or below its block crossover) making the same BLAS calls with the same
 * arguments (dnrm2 for every norm, dgemv and dger for every reflector, on
 * the same trimmed blocks), and the scalar steps in the same order, so the
 * pivots, R and the reflectors are bit for bit those of dgeqp3
 * (tests/perf/test_qrp.c checks it on random, tied and rank-deficient
 * matrices).  What makes that hold: the same OpenBLAS kernels, and scalar
 * arithmetic that the compiler does not fuse (no -ffp-contract with FMA
 * instructions on, which the default x86-64 build has not).
 */
#include <float.h>
#include <math.h>

#include <cblas.h>

#include "linalg/la.h"

/* sqrt(x^2 + y^2) without needless overflow, as LAPACK's dlapy2. */
static double hypot2(double x, double y)
{
    double ax = fabs(x), ay = fabs(y);
    double w = ax > ay ? ax : ay, z = ax > ay ? ay : ax;
    if (z == 0.0 || w > DBL_MAX)
        return w;
    double t = z / w;
    return w * sqrt(1.0 + t * t);
}

/* The reflector H = I - tau v v^T with v = [1; x / (alpha - beta)] that
 * maps [alpha; x] (len entries from a) to [beta; 0]; a[0] becomes beta,
 * x becomes v's tail.  Tiny columns are scaled up first (by 1/safmin, up
 * to 20 times) so that 1 / (alpha - beta) does not overflow. */
static double make_reflector(int len, double *a)
{
    if (len <= 1)
        return 0.0;
    double *x = a + 1, alpha = a[0];
    double xnorm = cblas_dnrm2(len - 1, x, 1);
    if (xnorm == 0.0)
        return 0.0;
    double beta = -copysign(hypot2(alpha, xnorm), alpha);
    const double safmin = DBL_MIN / (DBL_EPSILON / 2);
    int scaled = 0;
    if (fabs(beta) < safmin) {
        const double up = 1.0 / safmin;
        do {
            scaled++;
            cblas_dscal(len - 1, up, x, 1);
            beta *= up;
            alpha *= up;
        } while (fabs(beta) < safmin && scaled < 20);
        xnorm = cblas_dnrm2(len - 1, x, 1);
        beta = -copysign(hypot2(alpha, xnorm), alpha);
    }
    double tau = (beta - alpha) / beta;
    cblas_dscal(len - 1, 1.0 / (alpha - beta), x, 1);
    for (int k = 0; k < scaled; k++)
        beta *= safmin;
    a[0] = beta;
    return tau;
}

/* The last column of C (rows x cols, ld) with a non-zero entry, plus one
 * (0: all zero). */
static int last_nonzero_column(int rows, int cols, const double *C, int ld)
{
    for (int j = cols; j > 0; j--) {
        const double *c = C + (size_t)(j - 1) * ld;
        for (int i = 0; i < rows; i++)
            if (c[i] != 0.0)
                return j;
    }
    return 0;
}

/* C (len x cols, ld) := H^T C for H = I - tau v v^T, v = [1; ...] of len
 * entries (v[0] is 1 on entry).  The trailing zeros of v and the trailing
 * zero columns of C are left out of the BLAS calls (they change nothing;
 * dgeqp3 leaves them out too, and the kernels' sums depend on the sizes). */
static void apply_reflector(int len, int cols, const double *v, double tau, double *C, int ld,
                            double *w)
{
    if (tau == 0.0)
        return;
    int rows = len;
    while (rows > 0 && v[rows - 1] == 0.0)
        rows--;
    int used = last_nonzero_column(rows, cols, C, ld);
    if (rows == 0 || used == 0)
        return;
    cblas_dgemv(CblasColMajor, CblasTrans, rows, used, 1.0, C, ld, v, 1, 0.0, w, 1);
    if (!la_ger_small(rows, used, -tau, v, w, C, ld))
        cblas_dger(CblasColMajor, rows, used, -tau, v, 1, w, 1, C, ld);
}

/* Down-dates the remaining norms of columns i+1.. after step i: the part
 * in row i leaves each; a norm that has lost most of its digits that way
 * (dgeqp3's threshold sqrt(eps) on its square, against the norm last
 * computed in full) is computed again from rows i+1... */
static void update_norms(int m, int n, const double *A, int lda, int i, double *vn1, double *vn2)
{
    const double tol = sqrt(DBL_EPSILON / 2);
    for (int j = i + 1; j < n; j++) {
        if (vn1[j] == 0.0)
            continue;
        const double *a = A + (size_t)j * lda;
        double r = fabs(a[i]) / vn1[j];
        double left = 1.0 - r * r;
        if (left < 0.0)
            left = 0.0;
        double g = vn1[j] / vn2[j];
        if (left * (g * g) <= tol) {
            vn1[j] = i < m - 1 ? cblas_dnrm2(m - i - 1, a + i + 1, 1) : 0.0;
            vn2[j] = vn1[j];
        } else {
            vn1[j] *= sqrt(left);
        }
    }
}

/* Swaps columns i and p (p > i) with their pivot numbers and norms. */
static void swap_columns(int m, double *A, int lda, int *perm, double *vn1, double *vn2, int i,
                         int p)
{
    double *a = A + (size_t)i * lda, *b = A + (size_t)p * lda;
    for (int k = 0; k < m; k++) {
        double t = a[k];
        a[k] = b[k];
        b[k] = t;
    }
    int t = perm[p];
    perm[p] = perm[i];
    perm[i] = t;
    vn1[p] = vn1[i];
    vn2[p] = vn2[i];
}

void la_qrp(int m, int n, double *A, int lda, int *perm, double *tau, double *work)
{
    double *vn1 = work, *vn2 = work + n, *w = work + 2 * n;
    for (int j = 0; j < n; j++) {
        perm[j] = j;
        vn1[j] = vn2[j] = cblas_dnrm2(m, A + (size_t)j * lda, 1);
    }
    int steps = m < n ? m : n;
    for (int i = 0; i < steps; i++) {
        /* the first of the largest remaining norms (idamax's rule on ties) */
        int p = i;
        for (int j = i + 1; j < n; j++)
            if (vn1[j] > vn1[p])
                p = j;
        if (p != i)
            swap_columns(m, A, lda, perm, vn1, vn2, i, p);
        double *col = A + i + (size_t)i * lda;
        tau[i] = make_reflector(m - i, col);
        if (i < n - 1) {
            double diag = col[0];
            col[0] = 1.0;
            apply_reflector(m - i, n - i - 1, col, tau[i], col + lda, lda, w);
            col[0] = diag;
        }
        update_norms(m, n, A, lda, i, vn1, vn2);
    }
}

/* ---- dgelsy's least squares for a small matrix of full column rank ---- */

/* LAPACK's incremental condition estimator (no LAPACKE interface): the
 * very routine dgelsy calls, so that its rank decision is dgelsy's. */
extern void dlaic1_(const int *job, const int *j, const double *x, const double *sest,
                    const double *w, const double *gamma, double *sestpr, double *s, double *c);

/* dgelsy's rank of the factored A (m x n, R on and above the diagonal):
 * the leading triangles whose estimated condition stays below 1 / rcond.
 * xmin, xmax: room for min(m, n) doubles each. */
static int condition_rank(int m, int n, const double *A, int lda, double rcond, double *xmin,
                          double *xmax)
{
    const int largest = 1, smallest = 2;
    int mn = m < n ? m : n, rank = 1;
    double smax = fabs(A[0]), smin = smax;
    xmin[0] = xmax[0] = 1.0;
    while (rank < mn) {
        const double *col = A + (size_t)rank * lda, *diag = col + rank;
        double sminpr, smaxpr, s1, c1, s2, c2;
        dlaic1_(&smallest, &rank, xmin, &smin, col, diag, &sminpr, &s1, &c1);
        dlaic1_(&largest, &rank, xmax, &smax, col, diag, &smaxpr, &s2, &c2);
        if (!(smaxpr * rcond <= sminpr))
            break;
        for (int i = 0; i < rank; i++) {
            xmin[i] *= s1;
            xmax[i] *= s2;
        }
        xmin[rank] = c1;
        xmax[rank] = c2;
        smin = sminpr;
        smax = smaxpr;
        rank++;
    }
    return rank;
}

/* dgelsy's scaling range: it rescales A or B whose largest entry is
 * outside it (then the caller lets dgelsy do it all). */
static int needs_scaling(int m, int n, const double *A, int lda)
{
    const double small = DBL_MIN / DBL_EPSILON, big = 1.0 / small;
    double a = la_maxabs(m, n, A, lda);
    return (a > 0.0 && a < small) || a > big;
}

int la_qrp_lstsq_shape(int m, int n)
{
    int mn = m < n ? m : n;
    return mn > 0 && mn <= LA_QRP_LSTSQ_MAX && n <= m;
}

int la_qrp_lstsq(int m, int n, int nrhs, double *A, int lda, double *B, int ldb, double rcond,
                 double *work)
{
    int mn = m < n ? m : n;
    if (!la_qrp_lstsq_shape(m, n) || nrhs == 0 || la_maxabs(m, n, A, lda) == 0.0 ||
        needs_scaling(m, n, A, lda) || needs_scaling(m, nrhs, B, ldb))
        return 0; /* A and B untouched */
    int *perm = (int *)(work + 5 * (size_t)n + nrhs);
    double *tau = work, *qrp_work = work + n, *xmin = qrp_work, *xmax = qrp_work + n;
    double *w = work + 4 * (size_t)n, *x = work + 4 * (size_t)n + nrhs;
    la_qrp(m, n, A, lda, perm, tau, qrp_work);
    if (condition_rank(m, n, A, lda, rcond, xmin, xmax) < n)
        return -1; /* A factored, B untouched */
    /* B := Q^T B, reflector by reflector (dgelsy's dormqr below its block
     * size is dorm2r: dlarf per reflector) */
    for (int i = 0; i < mn; i++) {
        double *v = A + i + (size_t)i * lda, diag = *v;
        *v = 1.0;
        apply_reflector(m - i, nrhs, v, tau[i], B + i, ldb, w);
        *v = diag;
    }
    cblas_dtrsm(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, n, nrhs, 1.0, A,
                lda, B, ldb);
    for (int j = 0; j < nrhs; j++) {
        double *b = B + (size_t)j * ldb;
        for (int i = 0; i < n; i++)
            x[perm[i]] = b[i];
        for (int i = 0; i < n; i++)
            b[i] = x[i];
    }
    return 1;
}
