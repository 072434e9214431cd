/* The sparse QR of src/linalg/sparse.c on its own: Q applied by libeom
 * from SPQR's Householder factors (orthogonal, the left null space for
 * rank-deficient matrices), the R solves (least squares, minimum norm),
 * and la_sqr_null_rows against Q(:, r:) formed explicitly.  Tall, wide,
 * rank-deficient and singleton-rich matrices; column counts that are not
 * multiples of the internal block; a leading dimension above m.  And
 * la_sqr_near_dependent_cols against a near dependence built in, and
 * against the dense la_qr_near_dependent_rows of the same matrix.  And
 * the row-restricted forms of the structured path (la_sqr_q_unit,
 * la_sqr_qt_rows, la_sp_mul_rows) bit for bit against the full ones.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/alloc.h"
#include "eom/eom.h"
#include "linalg/la.h"
#include "linalg/sparse.h"
#include "test_util.h"

static unsigned long long rng = 12345;

static double uniform(void)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng >> 11) / 9007199254740992.0 - 0.5;
}

/* m x n with about density * m * n random entries, plus (dup) columns that
 * repeat earlier ones scaled (rank n - dup), plus a diagonal when diag. */
static void build(const eomi_allocator *al, int m, int n, double density, int dup, int diag,
                  la_sp *A)
{
    la_trip t;
    la_trip_init(&t, m, n);
    for (int j = 0; j < n - dup; j++) {
        for (int i = 0; i < m; i++)
            if (uniform() + 0.5 < density)
                la_trip_add(al, &t, i, j, uniform());
        if (diag && j < m)
            la_trip_add(al, &t, j, j, 2.0 + uniform());
    }
    la_sp B;
    la_sp_from_trips(al, &t, 1, &B);
    for (int j = n - dup; j < n; j++) {
        int src = (j * 7) % (n - dup);
        for (la_index p = B.p[src]; p < B.p[src + 1]; p++)
            la_trip_add(al, &t, (int)B.i[p], j, 3.0 * B.x[p]);
    }
    la_sp_free(al, &B);
    la_sp_from_trips(al, &t, 1, A);
    la_trip_free(al, &t);
}

static double max_dev_identity(int n, const double *G)
{
    double d = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            d = fmax(d, fabs(G[i + (size_t)j * n] - (i == j)));
    return d;
}

/* The row-restricted forms of the structured path give the bits of the
 * full ones: la_sqr_q_unit against la_sqr_qmult of unit vectors,
 * la_sqr_qt_rows against la_sqr_qmult('T') and a copy (reading only the
 * rows la_sqr_rows_reaching lists: the others are NaN here), and
 * la_sp_mul_rows against la_sp_mul on those rows (X with exact zeros,
 * beta 0, 1 and 0.5; the other rows of Y untouched). */
static void restricted_forms(const char *name, const la_sp *A, const la_sqr *f)
{
    const eomi_allocator *al = eomi_default_allocator();
    int m = A->m, r0 = m / 3, k = m - r0, ld = m + 2, nc = 21;
    double *full = calloc((size_t)ld * k, sizeof *full), *part = calloc((size_t)ld * k, sizeof *part);
    for (int j = 0; j < k; j++)
        full[r0 + j + (size_t)j * ld] = 1.0;
    CHECK_STATUS(la_sqr_qmult(f, 'N', k, full, ld), EOM_OK);
    int finite = 0;
    int *only = NULL, nonly = la_sqr_rows_reaching(f, r0, k, &only);
    CHECK(nonly >= k && nonly <= m);
    CHECK_STATUS(la_sqr_q_unit(f, r0, k, part, ld, only, nonly, &finite), EOM_OK);
    CHECK_MSG(finite && memcmp(full, part, sizeof *full * (size_t)ld * k) == 0,
              "%s: la_sqr_q_unit differs from la_sqr_qmult", name);
    double *X = malloc(sizeof *X * (size_t)ld * nc), *Xq = malloc(sizeof *Xq * (size_t)ld * nc);
    double *dst = malloc(sizeof *dst * (size_t)k * nc);
    for (int i = 0; i < ld * nc; i++)
        X[i] = uniform();
    memcpy(Xq, X, sizeof *X * (size_t)ld * nc);
    CHECK_STATUS(la_sqr_qmult(f, 'T', nc, Xq, ld), EOM_OK);
    unsigned char *read = calloc((size_t)m, 1);
    for (int r = 0; r < nonly; r++)
        read[only[r]] = 1;
    for (int j = 0; j < nc; j++)
        for (int i = 0; i < m; i++)
            if (!read[i])
                X[i + (size_t)j * ld] = NAN;
    finite = 1;
    CHECK_STATUS(la_sqr_qt_rows(f, nc, X, ld, r0, k, -1.0, dst, k, only, nonly, &finite), EOM_OK);
    int same = finite;
    for (int j = 0; j < nc; j++)
        for (int i = 0; i < k; i++)
            same &= memcmp(&dst[i + (size_t)j * k], &(double){-Xq[r0 + i + (size_t)j * ld]},
                           sizeof(double)) == 0;
    CHECK_MSG(same, "%s: la_sqr_qt_rows differs from la_sqr_qmult('T')", name);
    /* A x on the listed rows: x of n entries, a third of them zero */
    la_sp At;
    CHECK_STATUS(la_sp_transpose(al, A, &At), EOM_OK);
    int n = A->n;
    double *x = malloc(sizeof *x * (size_t)n * nc), *y1 = malloc(sizeof *y1 * (size_t)m * nc);
    double *y2 = malloc(sizeof *y2 * (size_t)m * nc), *y0 = malloc(sizeof *y0 * (size_t)m * nc);
    for (int i = 0; i < n * nc; i++)
        x[i] = i % 3 ? uniform() : 0.0;
    const double betas[] = {0.0, 1.0, 0.5};
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < m * nc; i++)
            y0[i] = y1[i] = y2[i] = uniform();
        la_sp_mul('N', 0.75, A, nc, x, n, betas[b], y1, m);
        la_sp_mul_rows(&At, 0.75, nc, x, n, betas[b], y2, m, only, nonly);
        int rows_same = 1, others = 1;
        for (int j = 0; j < nc; j++)
            for (int i = 0; i < m; i++) {
                size_t at = i + (size_t)j * m;
                if (read[i])
                    rows_same &= memcmp(&y1[at], &y2[at], sizeof *y1) == 0;
                else
                    others &= memcmp(&y2[at], &y0[at], sizeof *y2) == 0;
            }
        CHECK_MSG(rows_same, "%s: la_sp_mul_rows differs from la_sp_mul (beta %g)", name,
                  betas[b]);
        CHECK_MSG(others, "%s: la_sp_mul_rows wrote rows not listed", name);
    }
    la_sp_free(al, &At);
    free(full), free(part), free(X), free(Xq), free(dst), free(read), free(x), free(y0), free(y1), free(y2);
    eomi_free(al, only);
}

static void check_case(const char *name, int m, int n, double density, int dup, int diag)
{
    const eomi_allocator *al = eomi_default_allocator();
    la_sp A;
    build(al, m, n, density, dup, diag, &A);
    double *D = la_sp_dense(al, &A);
    la_sqr f;
    CHECK_STATUS(la_sqr_factor(al, &A, &f), EOM_OK);
    int expect = (n - dup) < m ? n - dup : m;
    CHECK_MSG(f.rank == expect, "%s: rank %d, expected %d", name, f.rank, expect);
    /* Q explicitly, with a leading dimension above m */
    int ld = m + 3;
    double *Q = calloc((size_t)ld * m, sizeof *Q);
    for (int i = 0; i < m; i++)
        Q[i + (size_t)i * ld] = 1.0;
    CHECK_STATUS(la_sqr_qmult(&f, 'N', m, Q, ld), EOM_OK);
    double *G = calloc((size_t)m * m, sizeof *G);
    la_gemm('T', 'N', m, m, m, 1.0, Q, ld, Q, ld, 0.0, G, m);
    CHECK_MSG(max_dev_identity(m, G) < 1e-13 * m, "%s: Q^T Q - I = %.3g", name,
              max_dev_identity(m, G));
    /* Q^T applied to Q gives I */
    CHECK_STATUS(la_sqr_qmult(&f, 'T', m, Q, ld), EOM_OK);
    double dev = 0;
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++)
            dev = fmax(dev, fabs(Q[i + (size_t)j * ld] - (i == j)));
    CHECK_MSG(dev < 1e-13 * m, "%s: Q^T Q e - e = %.3g", name, dev);
    /* the left null space: A^T Q(:, r:) = 0, and la_sqr_null_rows */
    for (int i = 0; i < m * ld; i++)
        Q[i] = 0;
    for (int i = 0; i < m; i++)
        Q[i + (size_t)i * ld] = 1.0;
    la_sqr_qmult(&f, 'N', m, Q, ld);
    int k = m - f.rank;
    double *AtN = calloc((size_t)n * (k + 1), sizeof *AtN);
    la_gemm('T', 'N', n, k, m, 1.0, D, m, Q + (size_t)f.rank * ld, ld, 0.0, AtN, n);
    double scale = la_maxabs(m, n, D, m);
    CHECK_MSG(la_maxabs(n, k, AtN, n) < 1e-12 * scale * m, "%s: A^T Q(:, r:) = %.3g", name,
              la_maxabs(n, k, AtN, n));
    int *dep = calloc((size_t)m, sizeof *dep), mismatch = 0;
    CHECK_STATUS(la_sqr_null_rows(&f, 1e-8, dep), EOM_OK);
    for (int i = 0; i < m; i++) {
        int want = 0;
        for (int j = 0; j < k; j++)
            want |= fabs(Q[i + (size_t)(f.rank + j) * ld]) > 1e-8;
        mismatch += want != dep[i];
    }
    CHECK_MSG(mismatch == 0, "%s: %d rows differ in la_sqr_null_rows", name, mismatch);
    if (f.rank == n) {
        /* least squares: A x = A x0 gives x0; minimum norm: A^T y = A^T y0
         * gives the part of y0 in the range of A */
        int nc = 19;
        double *x0 = malloc(sizeof *x0 * (size_t)n * nc), *b = malloc(sizeof *b * (size_t)m * nc);
        double *x = malloc(sizeof *x * (size_t)n * nc), *y = malloc(sizeof *y * (size_t)m * nc);
        double *c = malloc(sizeof *c * (size_t)n * nc), *r = malloc(sizeof *r * (size_t)n * nc);
        for (int i = 0; i < n * nc; i++)
            x0[i] = uniform();
        la_gemm('N', 'N', m, nc, n, 1.0, D, m, x0, n, 0.0, b, m);
        CHECK_STATUS(la_sqr_lstsq(al, &f, nc, b, m, x, n), EOM_OK);
        double e = 0;
        for (int i = 0; i < n * nc; i++)
            e = fmax(e, fabs(x[i] - x0[i]));
        CHECK_MSG(e < 1e-10, "%s: least squares error %.3g", name, e);
        la_gemm('T', 'N', n, nc, m, 1.0, D, m, b, m, 0.0, c, n);
        CHECK_STATUS(la_sqr_minnorm_t(&f, nc, c, n, y, m), EOM_OK);
        la_gemm('T', 'N', n, nc, m, 1.0, D, m, y, m, 0.0, r, n);
        e = 0;
        for (int i = 0; i < n * nc; i++)
            e = fmax(e, fabs(r[i] - c[i]));
        CHECK_MSG(e < 1e-10 * la_maxabs(n, nc, c, n), "%s: A^T y - c = %.3g", name, e);
        /* y = b exactly here (b is in the range of A): minimum norm */
        e = 0;
        for (int i = 0; i < m * nc; i++)
            e = fmax(e, fabs(y[i] - b[i]));
        CHECK_MSG(e < 1e-10 * la_maxabs(m, nc, b, m), "%s: minimum-norm y - b = %.3g", name, e);
        free(x0), free(b), free(x), free(y), free(c), free(r);
    } else {
        double *x = malloc(sizeof *x * (size_t)(m > n ? m : n));
        CHECK_STATUS(la_sqr_solve_r(&f, 1, D, m, x, n), EOM_ERR_NUMERICAL);
        free(x);
    }
    free(Q), free(G), free(AtN), free(dep);
    restricted_forms(name, &A, &f);
    eomi_free(al, D);
    la_sqr_free(al, &f);
    la_sp_free(al, &A);
}

/* A (m x n, dense column-major) with three entries per column, then
 * column 7 = column 2 - 0.5 column 9 + 1e-10 e_0: the near dependence of
 * columns 2, 7 and 9, which both screens must mark, and nothing else. */
static void check_near_dependence(void)
{
    const eomi_allocator *al = eomi_default_allocator();
    enum { M = 40, N = 12 };
    double A[M * N], At[N * M];
    memset(A, 0, sizeof A);
    for (int j = 0; j < N; j++)
        for (int k = 0; k < 3; k++)
            A[(3 * j + 7 * k) % M + j * M] = 1.0 + uniform();
    for (int i = 0; i < M; i++)
        A[i + 7 * M] = A[i + 2 * M] - 0.5 * A[i + 9 * M];
    A[0 + 7 * M] += 1e-10;
    la_trip t;
    la_trip_init(&t, M, N);
    CHECK(la_trip_block(al, &t, 0, 0, M, N, A, M, 1.0) == EOM_OK);
    la_sp S;
    la_sqr f;
    CHECK(la_sp_from_trips(al, &t, 1, &S) == EOM_OK);
    CHECK(la_sqr_factor(al, &S, &f) == EOM_OK);
    CHECK_MSG(f.rank == N, "rank %d", f.rank);
    int dep[N] = {0}, dense_dep[N] = {0}; /* defined even if a call fails */
    CHECK_MSG(la_sqr_near_dependent_cols(al, &f, 1e-8, dep) >= 1, "no near dependence");
    for (int j = 0; j < N; j++)
        for (int i = 0; i < M; i++)
            At[j + i * N] = A[i + j * M];
    la_qr d;
    double ratio;
    CHECK(la_qr_factor(al, N, M, At, N, &d) == EOM_OK);
    CHECK(la_qr_near_dependent_rows(al, &d, 1e-8, dense_dep, &ratio) >= 1);
    for (int j = 0; j < N; j++) {
        int want = j == 2 || j == 7 || j == 9;
        CHECK_MSG(dep[j] == want, "column %d: marked %d, expected %d", j, dep[j], want);
        CHECK_MSG(dense_dep[j] == want, "dense row %d: marked %d", j, dense_dep[j]);
    }
    /* the same matrix without the dependence: nothing marked */
    la_sqr_free(al, &f);
    la_sp_free(al, &S);
    la_trip_free(al, &t);
    for (int i = 0; i < M; i++)
        A[i + 7 * M] = 0;
    A[(21 + 0) % M + 7 * M] = 1.0;
    A[(21 + 7) % M + 7 * M] = -0.7;
    la_trip_init(&t, M, N);
    CHECK(la_trip_block(al, &t, 0, 0, M, N, A, M, 1.0) == EOM_OK);
    CHECK(la_sp_from_trips(al, &t, 1, &S) == EOM_OK);
    CHECK(la_sqr_factor(al, &S, &f) == EOM_OK);
    CHECK(la_sqr_near_dependent_cols(al, &f, 1e-8, dep) == 0);
    for (int j = 0; j < N; j++)
        CHECK(dep[j] == 0);
    la_sqr_free(al, &f);
    la_sp_free(al, &S);
    la_trip_free(al, &t);
    la_qr_free(al, &d);
}

int main(void)
{
    check_case("tall", 60, 40, 0.08, 0, 1);
    check_case("tall, no diagonal", 70, 33, 0.15, 0, 0);
    check_case("rank-deficient", 50, 30, 0.1, 5, 1);
    check_case("wide", 20, 41, 0.2, 0, 1);
    check_case("singletons", 45, 45, 0.0, 0, 1);
    check_case("singletons, dependent", 37, 37, 0.02, 4, 1);
    check_near_dependence();
    return test_summary("perf_sqr");
}
