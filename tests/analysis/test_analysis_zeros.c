/* Transmission zeros (issue 13, item 4), each against a calculation of
 * this test that does not use AB08ND:
 * - small square systems: the finite generalised eigenvalues of the
 *   Rosenbrock pencil ([A B; C D], [I 0; 0 0]) built here, by
 *   LAPACKE_dggev directly;
 * - two masses on springs, force on mass 1, written in a rotated state
 *   basis (so that C B is round-off, not an exact 0): with the position of
 *   mass 1 measured (collocated) the zeros are the anti-resonance
 *   +-i sqrt(k / m2) and 2 zeros are infinite; with the position of mass 2
 *   (non-collocated) there is no finite zero and 4 are infinite; a
 *   position reading with 1e-14 s of velocity in it (C B round-off, not
 *   0) has the same zeros (the one near -1e14 is left out);
 * - the full car: no pair listed twice (each pair is exact conjugates, Im
 *   > 0 first, and no two pairs equal), every zero within 100 times the
 *   largest eigenvalue modulus (it showed 1.6 MHz), and the same zeros as
 *   the Rosenbrock pencil of its minimal realisation within that bound;
 * - unit scaling: the full car's explicit system with every state, input
 *   and output in other units and time in ms (or in 1e9 s) has the same
 *   zeros after conversion (z_ms = z_s / 1000).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "test_util.h"

#define MAXN 24

static eom_analysis *analyse_zeros(const eom_ss *ss)
{
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = EOM_ANALYSE_MINIMAL | EOM_ANALYSE_ZEROS;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse(ss, &o, &an), EOM_OK);
    if (an)
        CHECK_STATUS(eom_analysis_status(an, EOM_ANALYSE_ZEROS), EOM_OK);
    return an;
}

/* Finite eigenvalues of the Rosenbrock pencil of (A, B, C, D), square
 * (m == p): 2 * count doubles into z, those with |z| <= zmax only. */
static int rosenbrock_zeros(int n, int m, const double *A, const double *B, const double *C,
                            const double *D, double zmax, double *z)
{
    int q = n + m;
    double S[MAXN * MAXN] = {0}, T[MAXN * MAXN] = {0}, ar[MAXN], ai[MAXN], be[MAXN];
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++)
            S[i + j * q] = A[i + j * n];
        for (int i = 0; i < m; i++)
            S[n + i + j * q] = C[i + j * m];
        T[j + j * q] = 1.0;
    }
    for (int j = 0; j < m; j++) {
        for (int i = 0; i < n; i++)
            S[i + (n + j) * q] = B[i + j * n];
        for (int i = 0; i < m; i++)
            S[n + i + (n + j) * q] = D ? D[i + j * m] : 0.0;
    }
    CHECK(LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', q, S, q, T, q, ar, ai, be, NULL, 1, NULL, 1) ==
          0);
    int k = 0;
    for (int i = 0; i < q; i++) {
        if (!(fabs(be[i]) > 1e-300))
            continue;
        double re = ar[i] / be[i], im = ai[i] / be[i];
        if (hypot(re, im) <= zmax) {
            z[2 * k] = re;
            z[2 * k + 1] = im;
            k++;
        }
    }
    return k;
}

/* Matches the nz zeros z (times scale) one to one with the nref zeros
 * ref: each takes the nearest reference not yet taken, which must lie
 * within rtol of its modulus.  Returns the index of the first zero left
 * without a partner (a doubled zero finds its reference taken), -1 when
 * every zero has one; *gap is that zero's distance to its nearest free
 * reference. */
static int unmatched_zero(const double *z, int nz, const double *ref, int nref, double rtol,
                          double scale, double *gap)
{
    char taken[MAXN] = {0};
    if (nref > MAXN)
        return nz > 0 ? 0 : -1;
    for (int k = 0; k < nz; k++) {
        int nearest = -1;
        double best = INFINITY;
        for (int i = 0; i < nref; i++) {
            double d = hypot(z[2 * k] * scale - ref[2 * i], z[2 * k + 1] * scale - ref[2 * i + 1]);
            if (!taken[i] && d < best) {
                best = d;
                nearest = i;
            }
        }
        double mod = hypot(z[2 * k], z[2 * k + 1]) * scale;
        *gap = best;
        if (nearest < 0 || !(best <= rtol * fmax(mod, 1e-300)))
            return k;
        taken[nearest] = 1;
    }
    return -1;
}

/* The zeros of the analysis and ref are the same list: counts equal and
 * a one to one matching within rtol. */
static void check_same_zeros(const eom_analysis *an, const double *ref, int nref, double rtol,
                             double scale)
{
    int nz = eom_analysis_zero_count(an);
    const double *z = eom_analysis_zeros(an);
    CHECK_MSG(nz == nref, "%d zeros, expected %d", nz, nref);
    CHECK(nref <= MAXN);
    double gap = 0.0;
    int k = unmatched_zero(z, nz, ref, nref, rtol, scale, &gap);
    CHECK_MSG(k < 0, "zero %.17g%+.17gi: nearest free reference %.3g away", z[2 * k] * scale,
              z[2 * k + 1] * scale, gap);
}

/* The matching itself can fail: a doubled zero against two distinct
 * references, a zero matched to a reference far away, and the exact
 * list (in another order) matches. */
static void matching_is_one_to_one(void)
{
    const double ref[6] = {-1.0, 2.0, -1.0, -2.0, -3.0, 0.0};
    const double shuffled[6] = {-3.0, 0.0, -1.0, -2.0, -1.0, 2.0};
    const double doubled[6] = {-1.0, 2.0, -1.0, 2.0, -3.0, 0.0};
    const double moved[6] = {-1.0, 2.0, -1.0, -2.0, -3.0, 1e-6};
    double gap = 0.0;
    CHECK(unmatched_zero(shuffled, 3, ref, 3, 1e-12, 1.0, &gap) == -1);
    CHECK(unmatched_zero(doubled, 3, ref, 3, 1e-12, 1.0, &gap) == 1);
    CHECK(unmatched_zero(moved, 3, ref, 3, 1e-12, 1.0, &gap) == 2);
    CHECK(unmatched_zero(ref, 3, ref, 2, 1e-12, 1.0, &gap) == 2); /* a reference missing */
}

/* Pairs listed once: Im > 0 first, the next exactly its conjugate, no
 * two zeros (pairs) identical. */
static void check_pairs(const eom_analysis *an)
{
    int nz = eom_analysis_zero_count(an);
    const double *z = eom_analysis_zeros(an);
    for (int k = 0; k < nz; k++) {
        if (z[2 * k + 1] > 0.0) {
            CHECK_MSG(k + 1 < nz && z[2 * k + 2] == z[2 * k] && z[2 * k + 3] == -z[2 * k + 1],
                      "zero %d: its conjugate does not follow exactly", k);
            k++;
        } else {
            CHECK_MSG(z[2 * k + 1] == 0.0, "zero %d: Im < 0 without its pair before it", k);
        }
    }
    for (int k = 0; k < nz; k++)
        for (int i = k + 1; i < nz; i++)
            CHECK_MSG(z[2 * k] != z[2 * i] || z[2 * k + 1] != z[2 * i + 1],
                      "zeros %d and %d are the same number", k, i);
}

static void small_square_systems(void)
{
    /* generic 4 states, 1 input, 1 output (D = 0): 3 finite zeros */
    const double A[16] = {-1.0, 0.4, 0.2, -0.3, 2.0, -0.5, 1.1, 0.7,
                          0.3, -2.0, -0.2, 1.5, -0.6, 0.8, -1.2, -3.0};
    const double B[4] = {1.0, 0.5, -0.3, 2.0}, C[4] = {0.7, -1.0, 0.4, 0.9};
    /* 5 states, 2 inputs, 2 outputs, D != 0: 5 finite zeros */
    const double A5[25] = {-2.0, 1.0, 0.0, 0.5, 0.1, 0.3, -1.0, 2.0, 0.0, -0.4,
                           1.2, -0.7, -0.5, 1.0, 0.2, 0.0, 0.6, -1.5, -3.0, 0.8,
                           0.9, 0.0, 0.3, -0.2, -1.1};
    const double B5[10] = {1.0, 0.0, 0.5, -1.0, 0.2, 0.0, 2.0, -0.3, 0.4, 1.0};
    const double C5[10] = {1.0, 0.3, 0.0, -1.0, 0.5, 0.2, 0.7, 0.0, -0.4, 1.1};
    const double D5[4] = {0.5, 0.1, -0.2, 0.3};
    struct {
        int n, m;
        const double *A, *B, *C, *D;
        int expected;
    } cases[] = {{4, 1, A, B, C, NULL, 3}, {5, 2, A5, B5, C5, D5, 5}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        eom_ss *ss = NULL;
        CHECK_STATUS(eom_ss_from_matrices(cases[c].n, cases[c].m, cases[c].m, cases[c].A,
                                          cases[c].B, cases[c].C, cases[c].D, NULL, 0, NULL, &ss),
                     EOM_OK);
        eom_analysis *an = analyse_zeros(ss);
        double ref[2 * MAXN];
        int nref = rosenbrock_zeros(cases[c].n, cases[c].m, cases[c].A, cases[c].B, cases[c].C,
                                    cases[c].D, 1e8, ref);
        CHECK(nref == cases[c].expected);
        check_same_zeros(an, ref, nref, 1e-10, 1.0);
        check_pairs(an);
        eom_analysis_free(an);
        eom_ss_free(ss);
    }
}

/* X <- Q' X Q (n x n) or Q' X / X Q for the rotation Q = product of
 * Givens rotations by angle 0.3 + 0.2 i in planes (i, i + 1). */
static void rotate(int n, int rows, int cols, double *X, int left, int right)
{
    for (int r = 0; r + 1 < n; r++) {
        double c = cos(0.3 + 0.2 * r), s = sin(0.3 + 0.2 * r);
        if (left) /* rows r, r+1 of X (rows x cols) <- Q_r' X */
            for (int j = 0; j < cols; j++) {
                double a = X[r + j * rows], b = X[r + 1 + j * rows];
                X[r + j * rows] = c * a + s * b;
                X[r + 1 + j * rows] = -s * a + c * b;
            }
        if (right) /* columns r, r+1 <- X Q_r */
            for (int i = 0; i < rows; i++) {
                double a = X[i + r * rows], b = X[i + (r + 1) * rows];
                X[i + r * rows] = c * a + s * b;
                X[i + (r + 1) * rows] = -s * a + c * b;
            }
    }
}

static void two_masses(void)
{
    const double m1 = 2.0, m2 = 0.5, k1 = 800.0, k = 200.0;
    /* x = (x1, x2, v1, v2), u = force on mass 1 */
    double A[16] = {0}, B[4] = {0, 0, 1.0 / m1, 0};
    A[0 + 2 * 4] = A[1 + 3 * 4] = 1.0;
    A[2 + 0 * 4] = -(k1 + k) / m1;
    A[2 + 1 * 4] = k / m1;
    A[3 + 0 * 4] = k / m2;
    A[3 + 1 * 4] = -k / m2;
    rotate(4, 4, 4, A, 1, 1);
    rotate(4, 4, 1, B, 1, 0);
    /* sensor 0: x1; 1: x2; 2: x1 read with 1e-14 s of v1 in it, an error
     * below the minimal realisation's accuracy (1e-10) that makes C B
     * non-zero: its zero near -1e14 is not kept */
    for (int sensor = 0; sensor < 3; sensor++) {
        double C[4] = {0};
        C[sensor % 2] = 1.0;
        C[2] = sensor == 2 ? 1e-14 : 0.0;
        rotate(4, 1, 4, C, 0, 1);
        eom_ss *ss = NULL;
        CHECK_STATUS(eom_ss_from_matrices(4, 1, 1, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
        eom_analysis *an = analyse_zeros(ss);
        int inf = -1, dropped = eom_analysis_zeros_dropped(an, &inf);
        if (sensor != 1) {
            double ref[4] = {0.0, sqrt(k / m2), 0.0, -sqrt(k / m2)};
            check_same_zeros(an, ref, 2, 1e-9, 1.0);
            check_pairs(an);
            CHECK_MSG(inf + dropped == 2, "collocated: %d infinite + %d dropped, expected 2",
                      inf, dropped);
        } else {
            CHECK_MSG(eom_analysis_zero_count(an) == 0, "non-collocated: %d zeros, expected 0",
                      eom_analysis_zero_count(an));
            CHECK_MSG(inf + dropped == 4, "non-collocated: %d infinite + %d dropped, expected 4",
                      inf, dropped);
        }
        eom_analysis_free(an);
        eom_ss_free(ss);
    }
}

static eom_ss *full_car_explicit(double *lmax)
{
    char err[512] = "";
    eom_system *sys = NULL;
    eom_result *res = NULL;
    eom_ss *ss = NULL, *ex = NULL;
    CHECK_STATUS(eom_json_load_file(EOM_TEST_DATA "/models/full_car.json", 0, 0, NULL, NULL, &sys,
                                    err, sizeof err),
                 EOM_OK);
    if (sys)
        CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    if (res)
        CHECK_STATUS(eom_ss_from_result(res, &ss), EOM_OK);
    if (ss)
        CHECK_STATUS(eom_ss_explicit(ss, 0.0, &ex), EOM_OK);
    eom_analysis *an = NULL;
    if (ex)
        CHECK_STATUS(eom_analyse(ex, NULL, &an), EOM_OK);
    *lmax = 0.0;
    for (int k = 0; an && k < eom_analysis_eigen_count(an); k++)
        *lmax = fmax(*lmax, hypot(eom_analysis_eigenvalues(an)[2 * k],
                                  eom_analysis_eigenvalues(an)[2 * k + 1]));
    eom_analysis_free(an);
    eom_ss_free(ss);
    eom_result_free(res);
    eom_system_free(sys);
    return ex;
}

static void full_car(const eom_ss *ex, double lmax)
{
    eom_analysis *an = analyse_zeros(ex);
    if (!an)
        return;
    check_pairs(an);
    int nz = eom_analysis_zero_count(an);
    const double *z = eom_analysis_zeros(an);
    CHECK_MSG(nz > 0, "the full car has zeros");
    for (int k = 0; k < nz; k++)
        CHECK_MSG(hypot(z[2 * k], z[2 * k + 1]) <= 100.0 * lmax,
                  "zero %.6g%+.6gi beyond 100 |lambda|max = %.6g", z[2 * k], z[2 * k + 1],
                  100.0 * lmax);
    const eom_ss *mn = eom_analysis_minimal(an);
    int n, m, p, r, c;
    const double *A = eom_ss_matrix(mn, EOM_A, &n, &c), *B = eom_ss_matrix(mn, EOM_B, &r, &m);
    const double *C = eom_ss_matrix(mn, EOM_C, &p, &c), *D = eom_ss_matrix(mn, EOM_D, &r, &c);
    CHECK(m == 1 && p == 1 && n + m <= MAXN);
    if (m == 1 && p == 1 && n + m <= MAXN) {
        double ref[2 * MAXN];
        int nref = rosenbrock_zeros(n, m, A, B, C, D, 100.0 * lmax, ref);
        check_same_zeros(an, ref, nref, 1e-8, 1.0);
    }
    eom_analysis_free(an);
}

/* The explicit system in other units: state i times f_i, the input times
 * 1e3, the output times 1e-3 and time t~ = ft t (ft = 1e3: ms). */
static void full_car_units(const eom_ss *ex, double ft)
{
    int n, m, p, r, c;
    const double *A = eom_ss_matrix(ex, EOM_A, &n, &c), *B = eom_ss_matrix(ex, EOM_B, &r, &m);
    const double *C = eom_ss_matrix(ex, EOM_C, &p, &c), *D = eom_ss_matrix(ex, EOM_D, &r, &c);
    double f[MAXN], As[MAXN * MAXN], Bs[MAXN], Cs[MAXN], Ds[1];
    const double fu = 1e3, fy = 1e-3;
    CHECK(n <= MAXN && m == 1 && p == 1);
    if (!(n <= MAXN && m == 1 && p == 1))
        return;
    for (int i = 0; i < n; i++)
        f[i] = pow(10.0, (i % 5) - 2);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            As[i + j * n] = f[i] * A[i + j * n] / f[j] / ft;
    for (int i = 0; i < n; i++) {
        Bs[i] = f[i] * B[i] / fu / ft;
        Cs[i] = fy * C[i] / f[i];
    }
    Ds[0] = fy * D[0] / fu;
    eom_ss *sc = NULL;
    CHECK_STATUS(eom_ss_from_matrices(n, 1, 1, As, Bs, Cs, Ds, NULL, 0, NULL, &sc), EOM_OK);
    eom_analysis *a_si = analyse_zeros(ex), *a_ms = sc ? analyse_zeros(sc) : NULL;
    if (a_si && a_ms)
        check_same_zeros(a_ms, eom_analysis_zeros(a_si), eom_analysis_zero_count(a_si), 1e-8, ft);
    eom_analysis_free(a_si);
    eom_analysis_free(a_ms);
    eom_ss_free(sc);
}

int main(void)
{
    matching_is_one_to_one();
    small_square_systems();
    two_masses();
    double lmax = 0.0;
    eom_ss *ex = full_car_explicit(&lmax);
    if (ex) {
        full_car(ex, lmax);
        /* ms, and a unit of 1e9 s in which the minimal realisation of
         * the unscaled system had order 0 */
        full_car_units(ex, 1e3);
        full_car_units(ex, 1e-9);
    }
    eom_ss_free(ex);
    return test_summary("analysis_zeros");
}
