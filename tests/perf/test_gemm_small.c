/* la_gemm's own small products (src/linalg/gemm_small.c) against
 * cblas_dgemm on the same operands: every m, n, k up to LA_GEMM_SMALL_MAX
 * (n and k in steps above 12) within LA_GEMM_SMALL_WORK, all four
 * transpositions, alpha 1, -1, 0.3 and beta 0, 1, -1, leading dimensions
 * above the sizes (a transposed A with n < 8 and m k > 256 is declined,
 * and must be).  Independently of both, each entry against a sum in
 * long double to k eps of the sum of |terms|.  Where OpenBLAS runs its
 * Haswell kernel (Haswell and Zen cores: the sums gemm_small.c makes),
 * the bits must be cblas_dgemm's; on other cores only the bound is
 * required, and the test says so.  Also: the products are taken (1) on a
 * CPU with AVX2 and FMA and declined (0) outside the bounds; beta = 0
 * clears a NaN in C as BLAS does; a NaN or an infinity in A reaches C
 * through a zero of B (no zero is skipped).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cblas.h>

#include "linalg/la.h"
#include "test_util.h"

#define DIM (LA_GEMM_SMALL_MAX + 3)

static unsigned long long rng = 2026;

static double uniform(void)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng >> 11) / 9007199254740992.0 - 0.5;
}

/* Entries of mixed magnitudes, so that the order of the sums shows. */
static void fill(double *x, int n)
{
    for (int i = 0; i < n; i++)
        x[i] = uniform() * ldexp(1.0, (int)((uniform() + 0.5) * 20) - 10);
}

static int fma_cpu(void)
{
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
    return 0;
#endif
}

static int haswell_kernel(void)
{
    const char *core = openblas_get_corename();
    return core && (strcmp(core, "Haswell") == 0 || strncmp(core, "Zen", 3) == 0);
}

static double A[DIM * DIM], B[DIM * DIM], C0[DIM * DIM], C1[DIM * DIM], C2[DIM * DIM];

/* |C2 - alpha op(A) op(B) - beta C0| against k eps (|alpha| sum |terms| +
 * |beta C0|), entry by entry. */
static int within_bound(int ta, int tb, int m, int n, int k, double alpha, int lda, int ldb,
                        double beta, int ldc)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++) {
            long double s = 0, mag = 0;
            for (int p = 0; p < k; p++) {
                double a = ta ? A[p + (size_t)i * lda] : A[i + (size_t)p * lda];
                double b = tb ? B[j + (size_t)p * ldb] : B[p + (size_t)j * ldb];
                s += (long double)a * b;
                mag += fabsl((long double)a * b);
            }
            double c = C0[i + (size_t)j * ldc];
            long double ref = alpha * s + (beta == 0.0 ? 0.0L : (long double)beta * c);
            long double tol =
                (k + 2) * DBL_EPSILON * (fabs(alpha) * mag + fabs(beta * c)) + DBL_MIN;
            if (fabsl(C2[i + (size_t)j * ldc] - ref) > tol)
                return 0;
        }
    return 1;
}

static void products(int bits)
{
    const double alphas[] = {1.0, -1.0, 0.3}, betas[] = {0.0, 1.0, -1.0};
    int compared = 0, bit_diff = 0, bound_fail = 0, declined = 0, wrong_choice = 0;
    fill(A, DIM * DIM);
    fill(B, DIM * DIM);
    fill(C0, DIM * DIM);
    for (int ta = 0; ta < 2; ta++)
        for (int tb = 0; tb < 2; tb++)
            for (int m = 1; m <= LA_GEMM_SMALL_MAX; m++)
                for (int n = 1; n <= LA_GEMM_SMALL_MAX; n += n < 12 ? 1 : 5)
                    for (int k = 1; k <= LA_GEMM_SMALL_MAX; k += k < 12 ? 1 : 7) {
                        if ((size_t)m * n * k > LA_GEMM_SMALL_WORK)
                            continue;
                        int lda = (ta ? k : m) + 1, ldb = (tb ? n : k) + 2, ldc = m + 3;
                        int ab = (m + n + k) % 9;
                        double alpha = alphas[ab / 3], beta = betas[ab % 3];
                        /* C's span: its n columns, the rows between them included
                         * (neither product may write those) */
                        size_t span = ((size_t)(n - 1) * ldc + m) * sizeof C0[0];
                        memcpy(C1, C0, span);
                        memcpy(C2, C0, span);
                        cblas_dgemm(CblasColMajor, ta ? CblasTrans : CblasNoTrans,
                                    tb ? CblasTrans : CblasNoTrans, m, n, k, alpha, A, lda, B,
                                    ldb, beta, C1, ldc);
                        /* A transposed A with few columns of B is left to BLAS. */
                        int own = !(ta && n < 8 && m * k > 256);
                        int taken = la_gemm_small(ta ? 'T' : 'N', tb ? 'T' : 'N', m, n, k, alpha,
                                                  A, lda, B, ldb, beta, C2, ldc);
                        if (taken != own)
                            wrong_choice++;
                        if (!taken) {
                            declined++;
                            continue;
                        }
                        compared++;
                        if (bits && memcmp(C1, C2, span) != 0 && bit_diff++ < 5)
                            printf("  %c%c %d x %d x %d alpha %g beta %g: not cblas_dgemm's "
                                   "bits\n",
                                   ta ? 'T' : 'N', tb ? 'T' : 'N', m, n, k, alpha, beta);
                        if (!within_bound(ta, tb, m, n, k, alpha, lda, ldb, beta, ldc) &&
                            bound_fail++ < 5)
                            printf("  %c%c %d x %d x %d: beyond k eps of the exact sum\n",
                                   ta ? 'T' : 'N', tb ? 'T' : 'N', m, n, k);
                    }
    printf("  %d products compared, %d declined\n", compared, declined);
    CHECK_MSG(wrong_choice == 0, "%d products taken or declined against the rule", wrong_choice);
    CHECK(compared > 10000);
    CHECK_MSG(bit_diff == 0, "%d products differ from cblas_dgemm", bit_diff);
    CHECK_MSG(bound_fail == 0, "%d products beyond the round-off bound", bound_fail);
}

static void bounds(void)
{
    const int big = LA_GEMM_SMALL_MAX + 1;
    CHECK(!la_gemm_small('N', 'N', big, 1, 1, 1.0, A, big, B, 1, 0.0, C2, big));
    CHECK(!la_gemm_small('N', 'N', 1, big, 1, 1.0, A, 1, B, 1, 0.0, C2, 1));
    CHECK(!la_gemm_small('T', 'N', 1, 1, big, 1.0, A, big, B, big, 0.0, C2, 1));
    int side = 1;
    while ((size_t)(side + 1) * (side + 1) * (side + 1) <= LA_GEMM_SMALL_WORK)
        side++;
    side++; /* the smallest cube above the work bound */
    if (side <= LA_GEMM_SMALL_MAX)
        CHECK(!la_gemm_small('N', 'N', side, side, side, 1.0, A, side, B, side, 0.0, C2, side));
}

/* BLAS's treatment of special values: beta = 0 clears C (NaN too); a NaN
 * or an infinity of A meets a zero of B and gives NaN. */
static void specials(void)
{
    double a[8 * 3], b[3 * 2], c[8 * 2];
    for (int i = 0; i < 24; i++)
        a[i] = i + 1.0;
    for (int i = 0; i < 6; i++)
        b[i] = 0.0;
    b[0] = 1.0;
    for (int i = 0; i < 16; i++)
        c[i] = NAN;
    CHECK(la_gemm_small('N', 'N', 8, 2, 3, 1.0, a, 8, b, 3, 0.0, c, 8));
    int clean = 1;
    for (int i = 0; i < 16; i++)
        clean &= c[i] == (i < 8 ? a[i] : 0.0);
    CHECK_MSG(clean, "beta = 0 must clear C, NaN included");
    a[5 + 8] = NAN;      /* row 5, column 1 of A: meets B(1, 0) = 0 */
    a[2 + 16] = INFINITY; /* row 2, column 2: meets B(2, 1) = 0 */
    CHECK(la_gemm_small('N', 'N', 8, 2, 3, 1.0, a, 8, b, 3, 0.0, c, 8));
    CHECK_MSG(isnan(c[5]) && isnan(c[2 + 8]) && isnan(c[5 + 8]),
              "a NaN or infinity times zero must reach C");
}

int main(void)
{
    if (!fma_cpu()) {
        CHECK(!la_gemm_small('N', 'N', 4, 4, 4, 1.0, A, 4, B, 4, 0.0, C2, 4));
        printf("perf_gemm_small: no AVX2/FMA on this CPU: la_gemm calls BLAS throughout\n");
        return test_summary("perf_gemm_small");
    }
    int bits = haswell_kernel();
    printf("OpenBLAS core %s: %s\n", openblas_get_corename(),
           bits ? "the same bits as cblas_dgemm required"
                : "not the Haswell kernel; the round-off bound only");
    products(bits);
    bounds();
    specials();
    return test_summary("perf_gemm_small");
}
