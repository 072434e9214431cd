/* Small matrix products (and the rank-one update of la_qrp) without
 * BLAS's per-call costs, with OpenBLAS's very sums.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The dense path makes a few dozen products of 24 x 24 and smaller per
 * linearisation; for those, cblas_dgemm's interface, its buffers and the
 * packing of both factors cost more than the arithmetic
 * (docs/performance.md, round seven).  OpenBLAS's Haswell kernel (the one
 * it runs on Haswell and Zen cores, and on the machines of the figures)
 * forms every entry of op(A)
 * op(B) as one fused multiply-add chain over k in order, except the last
 * column of an odd n on the rows of its blocks of four, which it sums in
 * four interleaved chains over blocks of eight k (the rest of k on the
 * first), added as (c0 + c1) + (c2 + c3); then C = alpha acc + beta C,
 * the product alpha acc rounded, then added to beta C (C itself for
 * beta = 1, zero for beta = 0).  That product and sum must not be fused:
 * this file is compiled with -ffp-contract=off.  The loops below make
 * exactly those operations, so the products are the same bits as
 * cblas_dgemm's on such a machine (tests/perf/test_gemm_small.c checks
 * every shape up to the bounds); on a CPU where OpenBLAS runs another
 * kernel they are the Haswell kernel's sums, which differ from that
 * kernel's by round-off only.  Without AVX2 and FMA in the CPU, la_gemm
 * calls cblas_dgemm as before.
 */
#include <stddef.h>

#include "linalg/la.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

#define FMA_TARGET __attribute__((target("avx2,fma")))

/* The entries C := alpha acc + beta C, OpenBLAS's rule (beta = 0 clears
 * whatever C held, NaN included), on the lanes of mask. */
FMA_TARGET static inline void combine(__m256d alpha, __m256d acc, double beta, double *c,
                                      __m256i mask)
{
    __m256d cb = beta == 0.0   ? _mm256_setzero_pd()
                 : beta == 1.0 ? _mm256_maskload_pd(c, mask)
                               : _mm256_mul_pd(_mm256_set1_pd(beta), _mm256_maskload_pd(c, mask));
    _mm256_maskstore_pd(c, mask, _mm256_add_pd(_mm256_mul_pd(alpha, acc), cb));
}

/* The first rows lanes of four (all four from 4 on). */
FMA_TARGET static inline __m256i lanes(int rows)
{
    return _mm256_cmpgt_epi64(_mm256_set1_epi64x(rows), _mm256_setr_epi64x(0, 1, 2, 3));
}

/* Rows [0, 4 r) of columns [0, w), r <= 2, w <= 4, one chain each (a lane
 * an entry); with part, r = 1 and only the lanes of mask are rows (the
 * rows past the last block of four).  B(p, j) is B[p * bk + j * bj].
 * Inlined with constant r, w and part, so the sums stay in registers. */
FMA_TARGET static inline __attribute__((always_inline)) void
block(int r, int w, int part, int k, double alpha, const double *A, int lda, const double *B,
      size_t bk, size_t bj, double beta, double *C, int ldc, __m256i mask)
{
    __m256d acc[2][4];
    for (int h = 0; h < r; h++)
        for (int c = 0; c < w; c++)
            acc[h][c] = _mm256_setzero_pd();
    for (int p = 0; p < k; p++) {
        const double *ap = A + (size_t)p * lda;
        __m256d a[2];
        for (int h = 0; h < r; h++)
            a[h] = part ? _mm256_maskload_pd(ap, mask) : _mm256_loadu_pd(ap + 4 * h);
        for (int c = 0; c < w; c++) {
            __m256d b = _mm256_set1_pd(B[p * bk + c * bj]);
            for (int h = 0; h < r; h++)
                acc[h][c] = _mm256_fmadd_pd(a[h], b, acc[h][c]);
        }
    }
    __m256d al = _mm256_set1_pd(alpha);
    for (int c = 0; c < w; c++)
        for (int h = 0; h < r; h++)
            combine(al, acc[h][c], beta, C + (size_t)c * ldc + 4 * h, mask);
}

/* rows (at most 8) of columns [0, w), w <= 4. */
FMA_TARGET static void blocks(int rows, int w, int k, double alpha, const double *A, int lda,
                              const double *B, size_t bk, size_t bj, double beta, double *C,
                              int ldc)
{
    __m256i mask = lanes(rows);
#define BLOCK(R, W, PART) block(R, W, PART, k, alpha, A, lda, B, bk, bj, beta, C, ldc, mask)
#define BLOCK_W(R, PART)                                                                           \
    switch (w) {                                                                                   \
    case 4: BLOCK(R, 4, PART); break;                                                              \
    case 3: BLOCK(R, 3, PART); break;                                                              \
    case 2: BLOCK(R, 2, PART); break;                                                              \
    default: BLOCK(R, 1, PART); break;                                                             \
    }
    if (rows == 8) {
        BLOCK_W(2, 0)
    } else if (rows == 4) {
        BLOCK_W(1, 0)
    } else {
        BLOCK_W(1, 1)
    }
#undef BLOCK_W
#undef BLOCK
}

/* Rows [i, i + 4) of the last column of an odd n: four chains, k in
 * blocks of eight (entry p on chain p mod 4), the rest of k on chain 0. */
FMA_TARGET static void block4_odd(int k, double alpha, const double *A, int lda, const double *B,
                                  size_t bk, double beta, double *C)
{
    __m256d acc[4] = {_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd(),
                      _mm256_setzero_pd()};
    int k8 = k / 8 * 8, p = 0;
    for (; p < k8; p += 4)
        for (int c = 0; c < 4; c++)
            acc[c] = _mm256_fmadd_pd(_mm256_loadu_pd(A + (size_t)(p + c) * lda),
                                     _mm256_set1_pd(B[(p + c) * bk]), acc[c]);
    for (; p < k; p++)
        acc[0] = _mm256_fmadd_pd(_mm256_loadu_pd(A + (size_t)p * lda), _mm256_set1_pd(B[p * bk]),
                                 acc[0]);
    __m256d sum = _mm256_add_pd(_mm256_add_pd(acc[0], acc[1]), _mm256_add_pd(acc[2], acc[3]));
    combine(_mm256_set1_pd(alpha), sum, beta, C, lanes(4));
}

/* C = alpha A op(B) + beta C, A m x k (ld lda), B(p, j) = B[p bk + j bj]. */
FMA_TARGET static void product(int m, int n, int k, double alpha, const double *A, int lda,
                               const double *B, size_t bk, size_t bj, double beta, double *C,
                               int ldc)
{
    int m4 = m / 4 * 4, odd = n % 2, nseq = n - odd;
    for (int j = 0; j < nseq; j += 4) {
        int w = nseq - j < 4 ? nseq - j : 4;
        /* Blocks of eight rows, then one of four, then the rest. */
        for (int i = 0, rows; i < m; i += rows) {
            rows = m - i >= 8 ? 8 : m - i >= 4 ? 4 : m - i;
            blocks(rows, w, k, alpha, A + i, lda, B + j * bj, bk, bj, beta,
                   C + i + (size_t)j * ldc, ldc);
        }
    }
    if (!odd)
        return;
    const double *b = B + (size_t)(n - 1) * bj;
    double *c = C + (size_t)(n - 1) * ldc;
    for (int i = 0; i < m4; i += 4)
        block4_odd(k, alpha, A + i, lda, b, bk, beta, c + i);
    if (m > m4)
        blocks(m - m4, 1, k, alpha, A + m4, lda, b, bk, bj, beta, c + m4, ldc);
}

static int have_fma(void)
{
    /* The compiler runtime's table of CPU features, filled by its own
     * constructor when the library is loaded (so __builtin_cpu_init is
     * not needed outside constructors): no state of our own. */
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

int la_gemm_small(char ta, char tb, int m, int n, int k, double alpha, const double *A, int lda,
                  const double *B, int ldb, double beta, double *C, int ldc)
{
    if (m > LA_GEMM_SMALL_MAX || n > LA_GEMM_SMALL_MAX || k > LA_GEMM_SMALL_MAX ||
        (size_t)m * n * k > LA_GEMM_SMALL_WORK || !have_fma())
        return 0;
    /* B(p, j): B[p + j ldb], or B[j + p ldb] for op(B) = B^T. */
    size_t bk = tb == 'T' ? (size_t)ldb : 1, bj = tb == 'T' ? 1 : (size_t)ldb;
    if (ta != 'T') {
        product(m, n, k, alpha, A, lda, B, bk, bj, beta, C, ldc);
        return 1;
    }
    /* op(A) = A^T: packed (the order of the sums does not depend on the
     * layout).  The packing's strided stores cost more than BLAS's call
     * when few columns share them (measured: 10 x 1 x 60, 60 x 4 x 50). */
    if (n < 8 && (size_t)m * k > 256)
        return 0;
    double At[LA_GEMM_SMALL_MAX * LA_GEMM_SMALL_MAX];
    for (int p = 0; p < k; p++)
        for (int i = 0; i < m; i++)
            At[i + (size_t)p * m] = A[p + (size_t)i * lda];
    product(m, n, k, alpha, At, m, B, bk, bj, beta, C, ldc);
    return 1;
}

/* OpenBLAS's dger (its daxpy kernel per column): t = alpha y_j, then
 * rows in blocks of sixteen by fused multiply-adds, the rest of them as
 * the product t x_i rounded and then added. */
FMA_TARGET static void ger(int m, int n, double alpha, const double *x, const double *y, double *A,
                           int lda)
{
    int m16 = m / 16 * 16;
    for (int j = 0; j < n; j++) {
        double t = alpha * y[j];
        double *a = A + (size_t)j * lda;
        __m256d tv = _mm256_set1_pd(t);
        for (int i = 0; i < m16; i += 4)
            _mm256_storeu_pd(a + i, _mm256_fmadd_pd(_mm256_loadu_pd(x + i), tv,
                                                    _mm256_loadu_pd(a + i)));
        for (int i = m16; i < m; i++)
            a[i] += t * x[i];
    }
}

int la_ger_small(int m, int n, double alpha, const double *x, const double *y, double *A, int lda)
{
    if (!have_fma())
        return 0;
    ger(m, n, alpha, x, y, A, lda);
    return 1;
}

#else

int la_ger_small(int m, int n, double alpha, const double *x, const double *y, double *A, int lda)
{
    return 0;
}

int la_gemm_small(char ta, char tb, int m, int n, int k, double alpha, const double *A, int lda,
                  const double *B, int ldb, double beta, double *C, int ldc)
{
    return 0;
}

#endif
