/* Verdicts that must not depend on the system's time scale (issue: the
 * stable part of the Hankel singular values was Re l < -sqrt(eps), the
 * frequency grid's floor 2e-5 Hz, both absolute):
 * - G(s) in modal form (stable roots -1 and -4, an unstable one at +2)
 *   in a dense orthogonal basis, its A scaled by rho = 2^e for every e
 *   from -600 to 600 and by 1e9 and 1e-9: two Hankel singular values at
 *   every rho, equal to the closed form of the stable part (its Gramians
 *   in modal form, b_i b_j / (a_i + a_j)) over rho;
 * - the same stable part next to a stable root -1e-10 (below sqrt(eps)
 *   of the system's scale: not separable from a zero root) and next to a
 *   double integrator (a free mass, position output: a double zero root
 *   that round-off splits by about sqrt(eps) ||A||): one value at every
 *   rho, |c1 b1| / (2 rho);
 * - integrators only (A = 0): no stable part, EOM_OK;
 * - the frequency grid of the first system at rho = 10^j follows the
 *   roots: its limits are 10^j times those at rho = 1 (same count);
 * - a stiff mass coupled by the mass matrix to a free one, in physical
 *   form with an actuator's algebraic state (stiff_oscillator), k from
 *   1e3 to 1e19 and c = 1: the double zero root structural and the pair
 *   the closed form to 1e-13 of its modulus (old code: 3.5e-11 at k =
 *   1e12, above 1e-13 up to 1e15: TG01FD's row mixing on the jointly
 *   equilibrated pencil, docs/reliability.md finding 15); and with a
 *   block of index 2 added, so that the roots come from the pencil
 *   (DGGEV on the equilibrated pencil), the pair to the same 1e-13.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <string.h>

#include "eom/eom_analysis.h"
#include "test_util.h"

#define NMAX 4

/* A modal system: A = Q diag-block Q', B = Q b, C = c Q' with Q the
 * Householder reflection I - 2 v v' / v'v (dense, orthogonal). */
typedef struct {
    int n;
    double a[NMAX * NMAX], b[NMAX], c[NMAX];
} modal;

static void reflect(int n, const modal *s, double rho, double *A, double *B, double *C)
{
    const double v[NMAX] = {1.0, -2.0, 0.5, 3.0};
    double vv = 0.0, Q[NMAX * NMAX], T[NMAX * NMAX];
    for (int i = 0; i < n; i++)
        vv += v[i] * v[i];
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            Q[i + j * n] = (i == j) - 2.0 * v[i] * v[j] / vv;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            T[i + j * n] = 0.0;
            for (int k = 0; k < n; k++)
                T[i + j * n] += s->a[i + k * n] * Q[j + k * n]; /* diag-block Q' */
        }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double x = 0.0;
            for (int k = 0; k < n; k++)
                x += Q[i + k * n] * T[k + j * n];
            A[i + j * n] = rho * x;
        }
    for (int i = 0; i < n; i++) {
        B[i] = C[i] = 0.0;
        for (int k = 0; k < n; k++) {
            B[i] += Q[i + k * n] * s->b[k];
            C[i] += s->c[k] * Q[k + i * n];
        }
    }
}

/* eom_analyse of the system, A times rho; its Hankel singular values in
 * hsv (count returned, -1 when the part failed), the grid's first and
 * last frequency in f (NULL: not computed). */
static int analyse(const modal *s, double rho, double *hsv, double *f, int *nf)
{
    int n = s->n, cnt = -1;
    double A[NMAX * NMAX], B[NMAX], C[NMAX], D = 0.0;
    reflect(n, s, rho, A, B, C);
    eom_ss *ss = NULL;
    eom_analysis *an = NULL;
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = EOM_ANALYSE_MINIMAL | EOM_ANALYSE_HSV | (f ? EOM_ANALYSE_FREQUENCY : 0);
    CHECK_STATUS(eom_ss_from_matrices(n, 1, 1, A, B, C, &D, NULL, 0, NULL, &ss), EOM_OK);
    if (ss && eom_analyse(ss, &o, &an) == EOM_OK &&
        eom_analysis_status(an, EOM_ANALYSE_HSV) == EOM_OK) {
        cnt = eom_analysis_hsv_count(an);
        memcpy(hsv, eom_analysis_hsv(an), (size_t)cnt * sizeof *hsv);
    }
    if (f && an) {
        *nf = eom_analysis_freq_count(an);
        const double *fr = eom_analysis_frequencies(an);
        f[0] = *nf > 0 ? fr[0] : NAN;
        f[1] = *nf > 0 ? fr[*nf - 1] : NAN;
    }
    eom_analysis_free(an);
    eom_ss_free(ss);
    return cnt;
}

/* Hankel singular values of b_i c_i / (s + a_i), i = 0, 1 (a_i > 0): the
 * square roots of the eigenvalues of P Q, P_ij = b_i b_j / (a_i + a_j),
 * Q_ij = c_i c_j / (a_i + a_j), from the trace and the determinant. */
static void two_mode_hsv(const double *a, const double *b, const double *c, double *h)
{
    double P[4], Q[4];
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            P[i + 2 * j] = b[i] * b[j] / (a[i] + a[j]);
            Q[i + 2 * j] = c[i] * c[j] / (a[i] + a[j]);
        }
    double M[4] = {P[0] * Q[0] + P[2] * Q[1], P[1] * Q[0] + P[3] * Q[1],
                   P[0] * Q[2] + P[2] * Q[3], P[1] * Q[2] + P[3] * Q[3]};
    double tr = M[0] + M[3], det = M[0] * M[3] - M[1] * M[2];
    double disc = sqrt(tr * tr / 4.0 - det);
    h[0] = sqrt(tr / 2.0 + disc);
    h[1] = sqrt(det / (tr / 2.0 + disc));
}

/* rho 2^e for e in -600 .. 600, then 1e9 and 1e-9 */
#define NRHO (1201 + 2)
static double rho_at(int i, int *e)
{
    *e = i - 600;
    return i < 1201 ? ldexp(1.0, *e) : i == 1201 ? 1e9 : 1e-9;
}

static void stable_and_unstable(void)
{
    modal s = {3, {-1.0, 0, 0, 0, -4.0, 0, 0, 0, 2.0}, {1.0, 2.0, 1.0}, {1.0, 1.0, 3.0}};
    const double a[2] = {1.0, 4.0};
    double h0[2], hsv[NMAX];
    two_mode_hsv(a, s.b, s.c, h0);
    int wrong = 0;
    for (int i = 0; i < NRHO; i++) {
        int e;
        double rho = rho_at(i, &e);
        int cnt = analyse(&s, rho, hsv, NULL, NULL);
        int ok = cnt == 2;
        for (int k = 0; ok && k < 2; k++)
            ok = fabs(hsv[k] * rho - h0[k]) <= 1e-12 * h0[k];
        if (!ok && wrong++ < 5)
            CHECK_MSG(0, "rho = %g: %d Hankel singular values %g %g, closed form %g %g", rho,
                      cnt, cnt > 0 ? hsv[0] * rho : NAN, cnt > 1 ? hsv[1] * rho : NAN, h0[0],
                      h0[1]);
    }
    CHECK_MSG(wrong == 0, "stable and unstable: %d of %d time scales wrong", wrong, NRHO);
}

/* One stable root -1 (b c = 1) next to a part that has no genuine stable
 * root: one value, 1 / (2 rho), at every rho. */
static void one_stable_next_to(const char *what, const modal *s)
{
    double hsv[NMAX];
    int wrong = 0;
    for (int i = 0; i < NRHO; i++) {
        int e;
        double rho = rho_at(i, &e);
        int cnt = analyse(s, rho, hsv, NULL, NULL);
        int ok = cnt == 1 && fabs(hsv[0] * rho - 0.5) <= 1e-12 * 0.5;
        if (!ok && wrong++ < 5)
            CHECK_MSG(0, "%s, rho = %g: %d Hankel singular values, the first %g times 1 / (2 rho)",
                      what, rho, cnt, cnt > 0 ? hsv[0] * rho * 2.0 : NAN);
    }
    CHECK_MSG(wrong == 0, "%s: %d of %d time scales wrong", what, wrong, NRHO);
}

static void integrators_only(void)
{
    double A[4] = {0}, B[2] = {1.0, 2.0}, C[2] = {1.0, 0.5}, D = 0.0;
    eom_ss *ss = NULL;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_ss_from_matrices(2, 1, 1, A, B, C, &D, NULL, 0, NULL, &ss), EOM_OK);
    CHECK_STATUS(eom_analyse(ss, NULL, &an), EOM_OK);
    CHECK_STATUS(eom_analysis_status(an, EOM_ANALYSE_HSV), EOM_OK);
    CHECK_MSG(eom_analysis_hsv_count(an) == 0, "A = 0: %d Hankel singular values",
              eom_analysis_hsv_count(an));
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* The default grid at rho = 10^j is 10^j times the one at rho = 1: its
 * decades come from the roots (|l| / 2 pi from 0.16 to 0.64 Hz: 0.01 to
 * 10 Hz), at
 * every time scale. */
static void grid_follows_roots(void)
{
    modal s = {3, {-1.0, 0, 0, 0, -4.0, 0, 0, 0, 2.0}, {1.0, 2.0, 1.0}, {1.0, 1.0, 3.0}};
    double hsv[NMAX], f0[2], f[2];
    int nf0 = 0, nf = 0;
    analyse(&s, 1.0, hsv, f0, &nf0);
    CHECK_MSG(nf0 == 301 && fabs(f0[0] - 0.01) <= 1e-15 && fabs(f0[1] - 10.0) <= 1e-14,
              "grid at rho = 1: %d points %g .. %g Hz, expected 301 from 0.01 to 10", nf0, f0[0],
              f0[1]);
    for (int j = -200; j <= 200; j += 10) {
        double rho = pow(10.0, j);
        analyse(&s, rho, hsv, f, &nf);
        CHECK_MSG(nf == nf0 && fabs(f[0] / rho - f0[0]) <= 1e-12 * f0[0] &&
                      fabs(f[1] / rho - f0[1]) <= 1e-12 * f0[1],
                  "grid at rho = 1e%d: %d points %g .. %g Hz, expected %d from %g to %g", j, nf,
                  f[0], f[1], nf0, f0[0] * rho, f0[1] * rho);
    }
}

/* A stiff mass coupled by its mass matrix to a free one, in physical
 * form: x1, x2, x1', x2' and an actuator's force z on x1 (0 = -z + u),
 * E = [I 0 0; 0 M 0; 0 0 0], M = [m1 mc; mc m2], A = [0 I 0; -K -C b;
 * 0 0 -1], K = diag(k, 0), C = diag(c, 0).  det(l^2 M + l C + K) =
 * l^2 (m2 (me l^2 + c l + k)), me = m1 - mc^2 / m2: a double zero root
 * (the free motion, structural) and -c / (2 me) +- i sqrt(k / me - (c /
 * (2 me))^2).  With index2, two more states with E = [0 1; 0 0] and A =
 * I (x7 = 0, x6 = x7': infinite roots of index 2, no explicit form): the
 * roots come from the pencil (DGGEV), the zero pair unstructured. */
static void stiff_oscillator(double k, double c, int index2)
{
    enum { NM = 7 };
    const int N = index2 ? 7 : 5;
    const double m1 = 3.0, m2 = 2.0, mc = 1.0, me = m1 - mc * mc / m2;
    double A[NM * NM] = {0}, E[NM * NM] = {0}, B[NM] = {0, 0, 0, 0, 1.0}, C[NM] = {1.0};
    double D = 0.0;
    E[0] = E[1 + N] = 1.0;
    E[2 + 2 * N] = m1;
    E[3 + 3 * N] = m2;
    E[2 + 3 * N] = E[3 + 2 * N] = mc;
    A[2 * N] = A[1 + 3 * N] = 1.0;
    A[2] = -k;
    A[2 + 2 * N] = -c;
    A[2 + 4 * N] = 1.0;
    A[4 + 4 * N] = -1.0;
    if (index2) {
        E[5 + 6 * N] = 1.0;
        A[5 + 5 * N] = A[6 + 6 * N] = 1.0;
    }
    double re = -c / (2.0 * me), im = sqrt(k / me - re * re), big = hypot(re, im);
    eom_ss *ss = NULL;
    eom_analysis *an = NULL;
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0;
    CHECK_STATUS(eom_ss_from_matrices(N, 1, 1, A, B, C, &D, E, 0, NULL, &ss), EOM_OK);
    CHECK_STATUS(ss ? eom_analyse(ss, &o, &an) : EOM_ERR_ARGUMENT, EOM_OK);
    int n = an ? eom_analysis_eigen_count(an) : 0;
    CHECK_MSG(n == 4 && eom_analysis_structural_zeros(an) == (index2 ? 0 : 2),
              "oscillator, k = %g%s: %d eigenvalues, %d structural zeros", k,
              index2 ? " (pencil)" : "", n, an ? eom_analysis_structural_zeros(an) : -1);
    const double *l = n == 4 ? eom_analysis_eigenvalues(an) : NULL;
    for (int i = 0; l && i < 2; i++) {
        double d = INFINITY, want = i ? -im : im;
        for (int j = 0; j < 4; j++)
            d = fmin(d, hypot(l[2 * j] - re, l[2 * j + 1] - want));
        CHECK_MSG(d <= 1e-13 * big, "oscillator, k = %g%s: root %.17g%+.17gi off by %.2g of "
                  "its modulus", k, index2 ? " (pencil)" : "", re, want, d / big);
    }
    eom_analysis_free(an);
    eom_ss_free(ss);
}

int main(void)
{
    stable_and_unstable();
    modal slow = {2, {-1.0, 0, 0, -1e-10}, {1.0, 1.0}, {1.0, 1.0}};
    one_stable_next_to("next to a root -1e-10", &slow);
    /* x2' = x3, x3' = u, y = x1 + x2 (1-based); beyond 2^537 its
     * eigenvalues failed (the structural-zero count's SVD, eigen.c) */
    modal mass = {3, {-1.0, 0, 0, 0, 0, 0, 0, 1.0, 0}, {1.0, 0.0, 1.0}, {1.0, 1.0, 0.0}};
    one_stable_next_to("next to a double integrator", &mass);
    integrators_only();
    grid_follows_roots();
    for (double k = 1e3; k <= 1e19; k *= 10.0)
        for (int index2 = 0; index2 < 2; index2++)
            stiff_oscillator(k, 1.0, index2);
    return test_summary("analysis_scale");
}
