/* The frequency response solved four frequencies side by side
 * (src/analysis/freq.c, eoma_freq_explicit) against the same routine one
 * frequency at a time (side_by_side = 0, its reference): bit for bit, on
 * systems that take every branch of the lanes and of their fall-back to
 * the one-at-a-time solve: generic dense systems, zero and -0 entries
 * (l = 0 skips an update), exactly singular points (a pole at the
 * frequency 0: NaN), entries whose squares underflow or overflow (the
 * pivot is then chosen by cabs), entries near DBL_MAX (the elimination
 * overflows) and an upper corner that overflows the back substitution,
 * n = 1 and 2, one state at scales from 1e-310 to 1e300 (also against
 * the closed form c b / (jw + a)), and frequency counts that do not
 * fill the last group of four.  (The finiteness guard of the lanes,
 * lanes_check, is kept for the C library's complex-product special
 * cases, whose results differ from the plain formulas only for
 * non-finite intermediates; these systems do not reach such a case, so
 * removing the guard alone would not fail here; removing the range test
 * fails 3 checks, a changed product 25.)  The generic systems are also
 * checked against eom_ss_freqresp (a dense complex LU of the pencil: an
 * independent calculation) to 1e-12 of the response's size.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/internal.h"
#include "eom/eom_analysis.h"
#include "test_util.h"

static double two_pi = 6.283185307179586476925286766559;

static unsigned long long seed = 0x9e3779b97f4a7c15ULL;

static double uniform(void) /* in [-1, 1) */
{
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(seed >> 11) / 4503599627370496.0 - 1.0;
}

/* The two routes' responses of ss at the nf frequencies f: bit for bit
 * (NaN patterns included); the number of frequencies with a NaN part into
 * *nan_points.  Returns the side-by-side response (malloc'd) or NULL. */
static double *compare(const char *what, const eom_ss *ss, int nf, const double *f,
                       int *nan_points)
{
    int p = ss->p, m = ss->m;
    size_t len = 2 * (size_t)p * m * nf;
    double *lanes = calloc(len + 1, sizeof *lanes), *one = calloc(len + 1, sizeof *one);
    CHECK(lanes && one);
    if (!lanes || !one) {
        free(lanes);
        free(one);
        return NULL;
    }
    CHECK_STATUS(eoma_freq_explicit(&ss->alloc, ss, nf, f, lanes, 1), EOM_OK);
    CHECK_STATUS(eoma_freq_explicit(&ss->alloc, ss, nf, f, one, 0), EOM_OK);
    CHECK_MSG(memcmp(lanes, one, len * sizeof *one) == 0, "%s: side by side differs", what);
    *nan_points = 0;
    for (int k = 0; k < nf; k++) {
        int nan = 0;
        for (size_t e = 0; e < 2 * (size_t)p * m; e++)
            nan |= isnan(lanes[2 * (size_t)p * m * k + e]);
        *nan_points += nan;
    }
    free(one);
    return lanes;
}

/* A random n x n system (m inputs, p outputs) with entries scale * U(-1, 1),
 * A shifted by -shift I; every zero_every-th entry of A, B, C made 0 or
 * -0 (0: none). */
static eom_ss *random_system(int n, int m, int p, double scale, double shift, int zero_every)
{
    double *A = malloc(sizeof *A * n * n + 1), *B = malloc(sizeof *B * n * m + 1),
           *C = malloc(sizeof *C * p * n + 1), *D = calloc((size_t)p * m + 1, sizeof *D);
    eom_ss *ss = NULL;
    if (A && B && C && D) {
        for (int i = 0; i < n * n; i++)
            A[i] = scale * uniform() - (i % (n + 1) == 0 ? shift : 0.0);
        for (int i = 0; i < n * m; i++)
            B[i] = uniform();
        for (int i = 0; i < p * n; i++)
            C[i] = uniform();
        for (int i = 0; zero_every > 0 && i < n * n; i += zero_every)
            A[i] = i % 2 ? -0.0 : 0.0;
        for (int i = 0; zero_every > 0 && i < n * m; i += zero_every)
            B[i] = -0.0;
        for (int i = 0; i < p * m; i++)
            D[i] = uniform();
        CHECK_STATUS(eom_ss_from_matrices(n, m, p, A, B, C, D, NULL, 0, NULL, &ss), EOM_OK);
    }
    free(A);
    free(B);
    free(C);
    free(D);
    return ss;
}

/* nf log-spaced frequencies from lo to hi Hz. */
static void grid(int nf, double lo, double hi, double *f)
{
    for (int k = 0; k < nf; k++)
        f[k] = nf > 1 ? lo * pow(hi / lo, (double)k / (nf - 1)) : lo;
}

/* The generic case against the pencil's dense LU (eom_ss_freqresp). */
static void against_pencil(const eom_ss *ss, int nf, const double *f, const double *G)
{
    size_t len = 2 * (size_t)ss->p * ss->m * nf;
    double *w = malloc(sizeof *w * nf + 1), *ref = malloc(sizeof *ref * len + 1), big = 0.0,
           diff = 0.0;
    char err[256];
    CHECK(w && ref);
    if (w && ref) {
        for (int k = 0; k < nf; k++)
            w[k] = two_pi * f[k];
        CHECK_STATUS(eom_ss_freqresp(ss, nf, w, ref, err, sizeof err), EOM_OK);
        for (size_t e = 0; e < len; e++) {
            big = fmax(big, fabs(ref[e]));
            diff = fmax(diff, fabs(G[e] - ref[e]));
        }
        CHECK_MSG(diff <= 1e-12 * big, "against the pencil: %g of %g", diff, big);
    }
    free(w);
    free(ref);
}

static void generic(void)
{
    const int sizes[][3] = {{6, 1, 2}, {7, 2, 3}, {1, 1, 1}, {2, 3, 1}, {12, 2, 2}};
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++)
        for (int nf = 1; nf <= 13; nf += 4) { /* 1, 5, 9, 13: a short last group each */
            eom_ss *ss = random_system(sizes[s][0], sizes[s][1], sizes[s][2], 3.0, 4.0, 0);
            double f[13];
            int nan_points = -1;
            grid(nf, 0.01, 30.0, f);
            double *G = ss ? compare("generic", ss, nf, f, &nan_points) : NULL;
            CHECK(nan_points == 0);
            if (G)
                against_pencil(ss, nf, f, G);
            free(G);
            eom_ss_free(ss);
        }
}

/* Zeros and -0 in A, B and C: exact zero subdiagonals (l = 0). */
static void signed_zeros(void)
{
    for (int every = 1; every <= 3; every++) {
        eom_ss *ss = random_system(5, 2, 2, 1.0, 0.0, every);
        double f[7];
        int nan_points;
        grid(7, 0.1, 10.0, f);
        free(ss ? compare("zeros", ss, 7, f, &nan_points) : NULL);
        eom_ss_free(ss);
    }
    /* A diagonal with -0 on it: every l is 0, and the pivots at f = 0 are -0 */
    double A[9] = {-0.0, 0, 0, 0, -2.0, 0, 0, 0, -0.0}, B[3] = {1, -0.0, 2}, C[3] = {1, 1, -0.0},
           D[1] = {-0.0}, f[6] = {0.0, 0.5, 1.0, 0.0, 2.0, 0.0};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(3, 1, 1, A, B, C, D, NULL, 0, NULL, &ss), EOM_OK);
    int nan_points = -1;
    free(ss ? compare("diagonal", ss, 6, f, &nan_points) : NULL);
    CHECK_MSG(nan_points == 3, "diagonal: %d singular points, expected 3", nan_points);
    eom_ss_free(ss);
    /* the same with only zeros reaching G (the signs of its zeros tell
     * whether an update with l = 0 was skipped, as the reference skips it) */
    double B2[3] = {1, -0.0, 0.0}, C2[3] = {-0.0, 1, 0.0};
    for (int sign = 0; sign < 2; sign++) {
        D[0] = sign ? -0.0 : 0.0;
        A[0] = sign ? -1.0 : 1.0;
        ss = NULL;
        CHECK_STATUS(eom_ss_from_matrices(3, 1, 1, A, B2, C2, D, NULL, 0, NULL, &ss), EOM_OK);
        free(ss ? compare("diagonal zeros", ss, 6, f, &nan_points) : NULL);
        eom_ss_free(ss);
    }
}

/* Integrators: jw I - A exactly singular at f = 0, in every lane position. */
static void singular_points(void)
{
    /* a double integrator beside a damped mode */
    double A[9] = {0, 0, 0, 1, 0, 0, 0, 0, -3}, B[3] = {0, 1, 1}, C[6] = {1, 0, 0, 1, 1, 1},
           D[2] = {0, 0};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(3, 1, 2, A, B, C, D, NULL, 0, NULL, &ss), EOM_OK);
    for (int pos = 0; ss && pos < 6; pos++) {
        double f[6] = {0.3, 0.7, 1.1, 1.9, 2.3, 4.0};
        f[pos] = 0.0;
        int nan_points = -1;
        double *G = compare("singular", ss, 6, f, &nan_points);
        CHECK_MSG(nan_points == 1, "singular at %d: %d NaN points", pos, nan_points);
        /* the closed form elsewhere (x1 = u / s^2, x2 = u / s, x3 = u / (s + 3)):
         * y1 = 1/s^2 + 1/(s + 3), y2 = 1/s + 1/(s + 3) at s = jw */
        for (int k = 0; G && k < 6; k++) {
            if (k == pos)
                continue;
            double w = two_pi * f[k], d = 9.0 + w * w;
            CHECK_CLOSE(G[4 * k], -1.0 / (w * w) + 3.0 / d, 1e-13, 0.0);
            CHECK_CLOSE(G[4 * k + 1], -w / d, 1e-13, 0.0);
            CHECK_CLOSE(G[4 * k + 2], 3.0 / d, 1e-13, 0.0);
            CHECK_CLOSE(G[4 * k + 3], -1.0 / w - w / d, 1e-13, 0.0);
        }
        free(G);
    }
    eom_ss_free(ss);
}

/* Entries outside (1e-140, 1e150), where squared moduli could overflow or
 * lose digits: the pivot choice goes to
 * cabs (the lanes fall back); and entries that overflow the elimination. */
static void extreme_scales(void)
{
    const double scales[] = {1e-160, 1e-150, 1e-300, 1e152, 1e200, DBL_MAX / 4};
    for (size_t s = 0; s < sizeof scales / sizeof *scales; s++) {
        eom_ss *ss = random_system(6, 1, 2, scales[s], 0.0, 0);
        double f[9];
        int nan_points;
        /* frequencies of the size of A's entries (where they are representable) */
        double hz = scales[s] > 1e300 ? 1e300 : scales[s] / two_pi;
        grid(9, 0.3 * hz, 3.0 * hz, f);
        free(ss ? compare("extreme", ss, 9, f, &nan_points) : NULL);
        eom_ss_free(ss);
    }
}

/* One state: no elimination step, the last pivot alone, at scales inside
 * and outside (1e-140, 1e150), where the pivot choice leaves the squared
 * moduli; also against the closed form c b / (jw + a) (the C library's
 * complex division), which a division by a reciprocal out of range
 * (1 / 1e-310 = inf) would miss. */
static void one_state(void)
{
    const double scales[] = {1.0, 1e-130, 1e-200, 1e-300, 1e-310, 1e140, 1e200, 1e300};
    for (size_t s = 0; s < sizeof scales / sizeof *scales; s++)
        for (int trial = 0; trial < 4; trial++) {
            double a = scales[s] * (1.0 + 0.5 * uniform()), b = scales[s] * (1.0 + 0.5 * uniform());
            double A[1] = {-a}, B[1] = {b}, C[1] = {2.0 + uniform()}, D[1] = {0.0}, f[9];
            eom_ss *ss = NULL;
            CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, A, B, C, D, NULL, 0, NULL, &ss), EOM_OK);
            grid(9, 0.1 * a / two_pi, 10.0 * a / two_pi, f);
            int nan_points = -1;
            double *G = ss ? compare("one state", ss, 9, f, &nan_points) : NULL;
            /* subnormal entries carry fewer digits */
            double tol = scales[s] < 1e-300 ? 1e-9 : 1e-14;
            for (int k = 0; G && k < 9; k++) {
                double complex ref = C[0] * b / (a + I * (two_pi * f[k]));
                double complex g = G[2 * k] + I * G[2 * k + 1];
                CHECK_MSG(cabs(g - ref) <= tol * cabs(ref), "one state, scale %g, f %g: %g%+gi",
                          scales[s], f[k], G[2 * k], G[2 * k + 1]);
            }
            free(G);
            eom_ss_free(ss);
        }
}

/* An upper triangular A whose corner overflows the back substitution
 * (x1 = (b1 + 1e300 x3) / (s + 1)) while every pivot is in range. */
static void overflow_back(void)
{
    double A[9] = {-1, 0, 0, 0, -1, 0, -1e300, 0, -1}, B[3] = {1e10, 1, 1e10},
           C[3] = {1, 1, 1}, D[1] = {0}, f[5] = {0.0, 0.01, 0.1, 1.0, 10.0};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(3, 1, 1, A, B, C, D, NULL, 0, NULL, &ss), EOM_OK);
    int nan_points;
    free(ss ? compare("overflow", ss, 5, f, &nan_points) : NULL);
    eom_ss_free(ss);
}

int main(void)
{
    generic();
    signed_zeros();
    singular_points();
    extreme_scales();
    one_state();
    overflow_back();
    return test_summary("perf_freq_lanes");
}
