/* la_qrp (src/linalg/qrp.c), the small column-pivoted QR of the dense
 * path, against LAPACK's dgeqp3 on the same matrix: the same pivots and
 * the same bits of R, the reflectors and tau (la_qrp makes dgeqp3's BLAS
 * calls in its order); and, independently of both, Q R = A P to round-off
 * with Q formed by dorgqr.  Random matrices of the shapes the core meets
 * (tall, wide, square, one row or column, up to LA_QRP_MAX), rank-deficient
 * ones (repeated and scaled columns, zero columns), exact ties (columns
 * that are permutations of integers, whose norms are exact, so the first
 * of the tied columns must be the pivot), tiny ones (the rescaled
 * reflector below the safe minimum) and huge ones.  And la_qrp_lstsq
 * against dgelsy: the same bits of the solution and of R where it solves
 * (full column rank), declined where dgelsy finds a lower rank.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "linalg/la.h"
#include "test_util.h"

static unsigned long long rng = 2026;

static double uniform(void)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng >> 11) / 9007199254740992.0 - 0.5;
}

static int random_int(int n)
{
    return (int)((uniform() + 0.5) * n) % n;
}

typedef enum kind { RANDOM, DEFICIENT, TIED, ZERO_COLUMNS } kind;

/* m x n of the kind, every entry times scale. */
static void fill(int m, int n, kind k, double scale, double *A)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++)
            A[i + (size_t)j * m] = uniform();
    if (k == DEFICIENT) /* every third column a multiple of an earlier one */
        for (int j = 2; j < n; j += 3)
            for (int i = 0; i < m; i++)
                A[i + (size_t)j * m] = -2.5 * A[i + (size_t)(j / 3) * m];
    if (k == TIED) { /* small integers; columns in pairs, each a permutation of the other */
        for (int j = 0; j < n; j++)
            for (int i = 0; i < m; i++)
                A[i + (size_t)j * m] = (j % 2 && j > 0) ? A[(i + 1) % m + (size_t)(j - 1) * m]
                                                         : (double)(random_int(7) - 3);
    }
    if (k == ZERO_COLUMNS)
        for (int j = 1; j < n; j += 2)
            memset(A + (size_t)j * m, 0, (size_t)m * sizeof *A);
    for (size_t i = 0; i < (size_t)m * n; i++)
        A[i] *= scale;
}

/* max |Q R - A P| / max |A|, Q from dorgqr of the factor F. */
static double reconstruction_error(int m, int n, const double *A, const double *F,
                                   const double *tau, const int *perm)
{
    int kmin = m < n ? m : n;
    double *Q = calloc((size_t)m * kmin + 1, sizeof *Q);
    for (int j = 0; j < kmin; j++)
        memcpy(Q + (size_t)j * m, F + (size_t)j * m, (size_t)m * sizeof *Q);
    double err = INFINITY, big = 0;
    if (kmin == 0 || LAPACKE_dorgqr(LAPACK_COL_MAJOR, m, kmin, kmin, Q, m, tau) == 0) {
        err = 0;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < m; i++) {
                double qr = 0;
                for (int l = 0; l <= (j < kmin - 1 ? j : kmin - 1); l++)
                    qr += Q[i + (size_t)l * m] * F[l + (size_t)j * m];
                double a = A[i + (size_t)perm[j] * m];
                err = fmax(err, fabs(qr - a));
                big = fmax(big, fabs(a));
            }
    }
    free(Q);
    return big > 0 ? err / big : err;
}

static int first_pivot_is_first_of_largest(int m, int n, const double *A, const int *perm)
{
    double best = -1;
    int first = -1;
    for (int j = 0; j < n; j++) {
        double s = 0;
        for (int i = 0; i < m; i++)
            s += A[i + (size_t)j * m] * A[i + (size_t)j * m];
        if (s > best) {
            best = s;
            first = j;
        }
    }
    return n == 0 || perm[0] == first;
}

static void compare(int m, int n, kind k, double scale)
{
    size_t mn = (size_t)m * n + 1;
    int kmin = m < n ? m : n;
    double *A = calloc(mn, sizeof *A), *F = calloc(mn, sizeof *F), *G = calloc(mn, sizeof *G);
    double *tau1 = calloc((size_t)kmin + 1, sizeof *tau1);
    double *tau2 = calloc((size_t)kmin + 1, sizeof *tau2);
    double *work = calloc((size_t)3 * n + 1, sizeof *work);
    int *perm = calloc((size_t)n + 1, sizeof *perm);
    lapack_int *jpvt = calloc((size_t)n + 1, sizeof *jpvt);
    fill(m, n, k, scale, A);
    memcpy(F, A, (mn - 1) * sizeof *A);
    memcpy(G, A, (mn - 1) * sizeof *A);
    la_qrp(m, n, F, m, perm, tau1, work);
    CHECK(LAPACKE_dgeqp3(LAPACK_COL_MAJOR, m, n, G, m, jpvt, tau2) == 0);
    int same_pivots = 1;
    for (int j = 0; j < n; j++)
        same_pivots &= perm[j] == (int)jpvt[j] - 1;
    CHECK_MSG(same_pivots, "%d x %d kind %d scale %g: pivots differ from dgeqp3's", m, n, k,
              scale);
    CHECK_MSG(memcmp(F, G, (mn - 1) * sizeof *F) == 0 &&
                  memcmp(tau1, tau2, (size_t)kmin * sizeof *tau1) == 0,
              "%d x %d kind %d scale %g: R, reflectors or tau differ from dgeqp3's", m, n, k,
              scale);
    /* (subnormal entries carry too few digits for a relative bound) */
    double err = scale < 1e-300 ? 0 : reconstruction_error(m, n, A, F, tau1, perm);
    CHECK_MSG(err <= 1e-14 * (m > n ? m : n), "%d x %d kind %d: |QR - AP| = %g of max |A|", m,
              n, k, err);
    if (k == TIED && scale == 1.0)
        CHECK_MSG(first_pivot_is_first_of_largest(m, n, A, perm),
                  "%d x %d: the first pivot is not the first of the tied largest columns", m, n);
    free(A);
    free(F);
    free(G);
    free(tau1);
    free(tau2);
    free(work);
    free(perm);
    free(jpvt);
}

/* A tie must exist in the tied matrices for the test to say anything. */
static void tied_matrix_has_ties(void)
{
    int m = 6, n = 8, ties = 0;
    double A[48];
    rng = 99;
    fill(m, n, TIED, 1.0, A);
    for (int j = 1; j < n; j += 2) {
        double a = 0, b = 0;
        for (int i = 0; i < m; i++) {
            a += A[i + j * m] * A[i + j * m];
            b += A[i + (j - 1) * m] * A[i + (j - 1) * m];
        }
        ties += a == b && a > 0;
    }
    CHECK(ties == n / 2);
}

/* la_qrp_lstsq against dgelsy: the same bits of X and of R when it
 * solves; it declines (-1) a rank-deficient matrix, (0) a too large or wide one. */
static void compare_lstsq(int m, int n, int nrhs, kind k, double scale)
{
    size_t mn = (size_t)m * n + 1, ldb = m > n ? m : n;
    double *A = calloc(mn, sizeof *A), *F = calloc(mn, sizeof *F), *G = calloc(mn, sizeof *G);
    double *B = calloc(ldb * nrhs + 1, sizeof *B), *X = calloc(ldb * nrhs + 1, sizeof *X);
    double *work = calloc((size_t)6 * n + nrhs + 1, sizeof *work);
    lapack_int *jpvt = calloc((size_t)n + 1, sizeof *jpvt), rank = 0;
    fill(m, n, k, scale, A);
    for (size_t i = 0; i < ldb * nrhs; i++)
        B[i] = i % ldb < (size_t)m ? uniform() : 0.0;
    memcpy(F, A, (mn - 1) * sizeof *A);
    memcpy(G, A, (mn - 1) * sizeof *A);
    memcpy(X, B, ldb * nrhs * sizeof *B);
    double rcond = (m > n ? m : n) * 2.220446049250313e-16;
    int rc = la_qrp_lstsq(m, n, nrhs, F, m, X, (int)ldb, rcond, work), solved = rc == 1;
    /* a decline leaves B alone, and A too unless it was factored (-1) */
    CHECK_MSG(solved || (memcmp(X, B, ldb * nrhs * sizeof *X) == 0 &&
                         (rc < 0 || memcmp(F, A, (mn - 1) * sizeof *F) == 0)),
              "%d x %d kind %d scale %g: la_qrp_lstsq declined (%d) but changed its inputs", m, n,
              k, scale, rc);
    CHECK(LAPACKE_dgelsy(LAPACK_COL_MAJOR, m, n, nrhs, G, m, B, (lapack_int)ldb, jpvt, rcond,
                         &rank) == 0);
    /* (dgelsy rescales entries outside [2^-970, 2^970]: those are left to it) */
    int expect = rank == n && n <= m && (m < n ? m : n) <= LA_QRP_LSTSQ_MAX && scale == 1.0;
    CHECK_MSG(solved == expect, "%d x %d kind %d scale %g: la_qrp_lstsq %s (dgelsy's rank %d)", m,
              n, k, scale, solved ? "solved" : "declined", (int)rank);
    if (solved) {
        int same = memcmp(F, G, (mn - 1) * sizeof *F) == 0;
        for (int j = 0; j < nrhs; j++)
            same &= memcmp(X + (size_t)j * ldb, B + (size_t)j * ldb, (size_t)n * sizeof *X) == 0;
        CHECK_MSG(same, "%d x %d kind %d scale %g: X or R differs from dgelsy's", m, n, k, scale);
    }
    free(A);
    free(F);
    free(G);
    free(B);
    free(X);
    free(work);
    free(jpvt);
}

int main(void)
{
    static const int shapes[][2] = {{24, 20}, {20, 24}, {7, 7},    {1, 5},    {5, 1},  {1, 1},
                                    {3, 2},   {36, 30}, {66, 60},  {100, 90}, {90, 100},
                                    {128, 128}, {140, 128}, {12, 0}};
    static const double scales[] = {1.0, 1e-310, 1e300};
    tied_matrix_has_ties();
    for (size_t s = 0; s < sizeof shapes / sizeof *shapes; s++)
        for (int k = RANDOM; k <= ZERO_COLUMNS; k++)
            for (size_t c = 0; c < sizeof scales / sizeof *scales; c++)
                for (int rep = 0; rep < 3; rep++)
                    compare(shapes[s][0], shapes[s][1], (kind)k, scales[c]);
    static const int ls_shapes[][2] = {{10, 10}, {60, 10}, {24, 7}, {7, 7}, {1, 1}, {32, 32},
                                       {40, 32}, {40, 33}, {5, 8}, {3, 1}};
    for (size_t s = 0; s < sizeof ls_shapes / sizeof *ls_shapes; s++)
        for (int k = RANDOM; k <= ZERO_COLUMNS; k++)
            for (int nrhs = 1; nrhs <= 3; nrhs++)
                for (size_t c = 0; c < sizeof scales / sizeof *scales; c++)
                    compare_lstsq(ls_shapes[s][0], ls_shapes[s][1], nrhs, (kind)k, scales[c]);
    return test_summary("perf_qrp");
}
