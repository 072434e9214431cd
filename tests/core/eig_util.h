/* Test helper: finite generalised eigenvalues of (A, E) by LAPACK's dggev,
 * computed independently of libeom's analysis layer.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_EIG_UTIL_H
#define EOM_TEST_EIG_UTIL_H

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eom/eom.h"

typedef struct test_eig {
    int n;
    double re[512], im[512];
} test_eig;

static int cmp_eig_(const void *a, const void *b)
{
    const double *x = a, *y = b;
    if (x[0] != y[0])
        return x[0] < y[0] ? -1 : 1;
    return (x[1] > y[1]) - (x[1] < y[1]);
}

/* Orthonormal basis of the null space of the m x n matrix M (singular
 * values below rtol * the largest), by SVD: returns k, basis in N (n x k). */
static inline int test_null(int m, int n, const double *M, double rtol, double *N)
{
    double *a = malloc(sizeof(double) * (m > 0 ? m : 1) * n);
    double *sv = malloc(sizeof(double) * (n + 1)), *vt = malloc(sizeof(double) * n * n);
    double *sup = malloc(sizeof(double) * (n + 1));
    memcpy(a, M, sizeof(double) * m * n);
    int k;
    if (m == 0) {
        memset(vt, 0, sizeof(double) * n * n);
        for (int i = 0; i < n; i++)
            vt[i + i * n] = 1;
        k = n;
    } else {
        LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', m, n, a, m, sv, NULL, 1, vt, n, sup);
        int r = 0, mn = m < n ? m : n;
        while (r < mn && sv[r] > rtol * sv[0])
            r++;
        k = n - r;
        /* rows r.. of V^T */
        double *t = malloc(sizeof(double) * n * n);
        for (int j = 0; j < k; j++)
            for (int i = 0; i < n; i++)
                t[i + j * n] = vt[(r + j) + i * n];
        memcpy(vt, t, sizeof(double) * n * k);
        free(t);
    }
    memcpy(N, vt, sizeof(double) * n * k);
    free(a); free(sv); free(vt); free(sup);
    return k;
}

/* Removes exact zero eigenvalues of the pencil (A, E) (n x n, overwritten,
 * new size returned), one null space of A at a time, so that defective
 * rigid-body zeros do not blur nearby roots. */
static inline int test_deflate_zeros(int n, double *A, double *E, double rtol, int *removed)
{
    *removed = 0;
    for (;;) {
        double *X = malloc(sizeof(double) * n * n);
        int k = test_null(n, n, A, rtol, X);
        if (k == 0 || k == n) {
            free(X);
            return n;
        }
        /* E X, then Pb = complement of its range, Xp = complement of X */
        double *EX = calloc((size_t)n * k, sizeof(double));
        for (int j = 0; j < k; j++)
            for (int l = 0; l < n; l++)
                for (int i = 0; i < n; i++)
                    EX[i + j * n] += E[i + l * n] * X[l + j * n];
        double *EXt = malloc(sizeof(double) * n * k), *Xt = malloc(sizeof(double) * n * k);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < k; j++) {
                EXt[j + i * k] = EX[i + j * n];
                Xt[j + i * k] = X[i + j * n];
            }
        double *Pb = malloc(sizeof(double) * n * n), *Xp = malloc(sizeof(double) * n * n);
        int kp = test_null(k, n, EXt, 1e-12, Pb), kx = test_null(k, n, Xt, 1e-12, Xp);
        int m = n - k;
        if (kp != m || kx != m) {
            free(X); free(EX); free(EXt); free(Xt); free(Pb); free(Xp);
            return n;
        }
        double *A2 = calloc((size_t)m * m, sizeof(double)), *E2 = calloc((size_t)m * m, sizeof(double));
        for (int j = 0; j < m; j++)
            for (int i = 0; i < m; i++) {
                double sa = 0, se = 0;
                for (int r = 0; r < n; r++)
                    for (int c = 0; c < n; c++) {
                        double w = Pb[r + i * n] * Xp[c + j * n];
                        sa += w * A[r + c * n];
                        se += w * E[r + c * n];
                    }
                A2[i + j * m] = sa;
                E2[i + j * m] = se;
            }
        memcpy(A, A2, sizeof(double) * m * m);
        memcpy(E, E2, sizeof(double) * m * m);
        free(X); free(EX); free(EXt); free(Xt); free(Pb); free(Xp); free(A2); free(E2);
        *removed += k;
        n = m;
    }
}

/* Finite eigenvalues of the n x n pencil (A, E) with |lambda| >= zero_tol,
 * sorted by (re, im); with deflate_rtol > 0 exact zeros are deflated first
 * (test_deflate_zeros). */
static inline void test_pencil_eigenvalues(int n, const double *A, const double *E,
                                           double zero_tol, double deflate_rtol, test_eig *out,
                                           int *removed)
{
    out->n = 0;
    *removed = 0;
    if (n == 0)
        return;
    double *a = malloc(sizeof(double) * n * n), *e = malloc(sizeof(double) * n * n);
    double *ar = malloc(sizeof(double) * n), *ai = malloc(sizeof(double) * n),
           *be = malloc(sizeof(double) * n);
    memcpy(a, A, sizeof(double) * n * n);
    memcpy(e, E, sizeof(double) * n * n);
    if (deflate_rtol > 0)
        n = test_deflate_zeros(n, a, e, deflate_rtol, removed);
    LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', n, a, n, e, n, ar, ai, be, NULL, 1, NULL, 1);
    double pairs[1024][2];
    int k = 0;
    for (int i = 0; i < n && k < 512; i++) {
        if (fabs(be[i]) < 1e-10 * (fabs(ar[i]) + fabs(ai[i])) || be[i] == 0)
            continue;
        double re = ar[i] / be[i], im = ai[i] / be[i];
        if (hypot(re, im) < zero_tol)
            continue;
        pairs[k][0] = re;
        pairs[k][1] = im;
        k++;
    }
    qsort(pairs, k, sizeof pairs[0], cmp_eig_);
    for (int i = 0; i < k; i++) {
        out->re[i] = pairs[i][0];
        out->im[i] = pairs[i][1];
    }
    out->n = k;
    free(a); free(e); free(ar); free(ai); free(be);
}

/* The same for the pencil of a result. */
static inline void test_eigenvalues_deflated(const eom_result *r, double zero_tol,
                                             double deflate_rtol, test_eig *out, int *removed)
{
    int n;
    const double *A = eom_result_matrix(r, EOM_A, &n, NULL);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    test_pencil_eigenvalues(n, A, E, zero_tol, deflate_rtol, out, removed);
}

static inline void test_eigenvalues(const eom_result *r, double zero_tol, test_eig *out)
{
    int removed;
    test_eigenvalues_deflated(r, zero_tol, 0, out, &removed);
}

/* Index of the computed eigenvalue nearest to (re, im), or -1. */
static inline int test_nearest(const test_eig *ev, double re, double im)
{
    int best = -1;
    double bd = INFINITY;
    for (int i = 0; i < ev->n; i++) {
        double d = hypot(ev->re[i] - re, ev->im[i] - im);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}

#endif
