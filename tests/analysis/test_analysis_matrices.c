/* Analysis layer on hand-made state spaces: analytic checks.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "eom/eom_analysis.h"
#include "bicycle_benchmark.h"
#include "test_util.h"

static const double PI = 3.14159265358979323846;

static eom_analysis *analyse(eom_ss *ss)
{
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse(ss, NULL, &an), EOM_OK);
    return an;
}

/* index of the eigenvalue nearest (re, im), or -1 */
static int find_eig(const eom_analysis *an, double re, double im, double tol)
{
    const double *e = eom_analysis_eigenvalues(an);
    for (int i = 0; i < eom_analysis_eigen_count(an); i++)
        if (hypot(e[2 * i] - re, e[2 * i + 1] - im) <= tol * (1.0 + hypot(re, im)))
            return i;
    return -1;
}

/* ---- spring-mass-damper ------------------------------------------------- */

static void test_smd(void)
{
    double m = 2.0, k = 50.0, c = 0.8;
    double A[4] = {0, -k / m, 1, -c / m}, B[2] = {0, 1 / m}, C[2] = {1, 0};
    /* the body moves along z: PHI maps q to coordinate z (index 2) */
    double PHI[12] = {0};
    PHI[2] = 1.0;
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(2, 1, 1, A, B, C, NULL, NULL, 6, PHI, &ss), EOM_OK);
    CHECK(eom_ss_is_explicit(ss));
    eom_analysis *an = analyse(ss);
    double wn = sqrt(k / m), z = c / (2 * sqrt(k * m)), wd = wn * sqrt(1 - z * z);
    CHECK(eom_analysis_eigen_count(an) == 2);
    const double *e = eom_analysis_eigenvalues(an);
    CHECK_CLOSE(e[0], -z * wn, 1e-12, 1e-14);
    CHECK_CLOSE(e[1], wd, 1e-12, 0);
    CHECK_CLOSE(e[3], -wd, 1e-12, 0);
    CHECK_CLOSE(eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ)[0], wn / (2 * PI), 1e-12, 0);
    CHECK_CLOSE(eom_analysis_eigen_property(an, EOM_DAMPING_RATIO)[0], z, 1e-12, 0);
    CHECK_CLOSE(eom_analysis_eigen_property(an, EOM_TIME_CONSTANT)[0], 1 / (z * wn), 1e-12, 0);
    CHECK_CLOSE(eom_analysis_eigen_property(an, EOM_WAVELENGTH)[0], 2 * PI / wd, 1e-12, 0);
    /* mode: z coordinate is exactly 1 */
    const double *md = eom_analysis_mode(an, 0);
    CHECK(md && md[4] == 1.0 && md[5] == 0.0);
    /* gain */
    int r, cc;
    const double *g = eom_analysis_gain(an, &r, &cc);
    CHECK(g && r == 1 && cc == 1);
    CHECK_CLOSE(g[0], 1 / k, 1e-12, 0);
    /* frequency response */
    int nf = eom_analysis_freq_count(an);
    CHECK(nf > 100);
    const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
    double maxerr = 0;
    for (int i = 0; i < nf; i++) {
        double w = 2 * PI * f[i];
        double complex ga = 1.0 / (k - m * w * w + I * c * w);
        double complex gc = G[2 * i] + I * G[2 * i + 1];
        double err = cabs(gc - ga) / cabs(ga);
        maxerr = err > maxerr ? err : maxerr;
    }
    CHECK_MSG(maxerr < 1e-11, "G(jw) error %g", maxerr);
    CHECK(f[0] <= wn / (2 * PI) && f[nf - 1] >= wn / (2 * PI));
    /* impulse and step */
    int nt = eom_analysis_time_count(an);
    const double *t = eom_analysis_times(an), *h = eom_analysis_impulse(an),
                 *s = eom_analysis_step(an);
    CHECK(nt > 100 && t[0] == 0.0);
    double ierr = 0, serr = 0, phi = atan2(sqrt(1 - z * z), z);
    for (int i = 0; i < nt; i++) {
        double ha = exp(-z * wn * t[i]) * sin(wd * t[i]) / (m * wd);
        double sa = (1 - exp(-z * wn * t[i]) * sin(wd * t[i] + phi) / sqrt(1 - z * z)) / k;
        ierr = fmax(ierr, fabs(h[i] - ha));
        serr = fmax(serr, fabs(s[i] - sa));
    }
    CHECK_MSG(ierr < 1e-12 / (m * wd) * 100, "impulse error %g", ierr);
    CHECK_MSG(serr < 1e-12 / k * 100, "step error %g", serr);
    CHECK(eom_analysis_hsv_count(an) == 2);
    CHECK(eom_analysis_zero_count(an) == 0);
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* the same with the input as an algebraic descriptor state: 0 = -z + u */
static void test_input_state(void)
{
    double m = 2.0, k = 50.0, c = 0.8;
    double E[9] = {1, 0, 0, 0, m, 0, 0, 0, 0};
    double A[9] = {0, -k, 0, 1, -c, 0, 0, 1, -1};
    double B[3] = {0, 0, 1}, C[3] = {1, 0, 0};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(3, 1, 1, A, B, C, NULL, E, 0, NULL, &ss), EOM_OK);
    CHECK(!eom_ss_is_explicit(ss));
    eom_ss *ex = NULL;
    CHECK_STATUS(eom_ss_explicit(ss, 0, &ex), EOM_OK);
    CHECK(ex && eom_ss_dimension(ex, EOM_DIM_STATES) == 2);
    eom_ss_free(ex);
    eom_analysis *an = analyse(ss);
    CHECK(eom_analysis_eigen_count(an) == 2);
    CHECK_CLOSE(eom_analysis_gain(an, NULL, NULL)[0], 1 / k, 1e-12, 0);
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* a massless node between a damper (to the mass) and a spring (to ground):
 * X/U = (cs + k) / (s (m c s^2 + m k s + k c)) */
static void test_massless_series(void)
{
    double m = 3.0, k = 40.0, c = 2.5;
    /* states x, y, vx, vy; E = diag(1, 1, m, 0) */
    double E[16] = {0};
    E[0] = 1;
    E[5] = 1;
    E[10] = m;
    double A[16] = {0};
#define AT(i, j) A[(i) + 4 * (j)]
    AT(0, 2) = 1;
    AT(1, 3) = 1;
    AT(2, 2) = -c;
    AT(2, 3) = c;
    AT(3, 2) = c;
    AT(3, 3) = -c;
    AT(3, 1) = -k;
#undef AT
    double B[4] = {0, 0, 1, 0}, C[4] = {1, 0, 0, 0};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(4, 1, 1, A, B, C, NULL, E, 0, NULL, &ss), EOM_OK);
    eom_analysis *an = analyse(ss);
    const eom_ss *ex = eom_analysis_explicit(an);
    CHECK(ex && eom_ss_dimension(ex, EOM_DIM_STATES) == 3);
    CHECK(eom_analysis_eigen_count(an) == 3);
    double disc = m * m * k * k - 4 * m * c * k * c;
    double complex r1 = (-m * k + csqrt(disc)) / (2 * m * c), r2 = (-m * k - csqrt(disc)) / (2 * m * c);
    CHECK(find_eig(an, 0, 0, 1e-12) >= 0);
    CHECK(find_eig(an, creal(r1), fabs(cimag(r1)), 1e-10) >= 0);
    CHECK(find_eig(an, creal(r2), -fabs(cimag(r2)), 1e-10) >= 0);
    int nf = eom_analysis_freq_count(an);
    const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
    double maxerr = 0;
    for (int i = 0; i < nf; i++) {
        double complex s = I * 2 * PI * f[i];
        double complex ga = (c * s + k) / (s * (m * c * s * s + m * k * s + k * c));
        double complex gc = G[2 * i] + I * G[2 * i + 1];
        maxerr = fmax(maxerr, cabs(gc - ga) / cabs(ga));
    }
    CHECK_MSG(maxerr < 1e-10, "G(jw) error %g", maxerr);
    /* an integrator: infinite steady-state gain */
    CHECK(isinf(eom_analysis_gain(an, NULL, NULL)[0]));
    /* zero at -k/c */
    CHECK(eom_analysis_zero_count(an) == 1);
    CHECK_CLOSE(eom_analysis_zeros(an)[0], -k / c, 1e-10, 0);
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* two-mass chain: k1, c1 ground-m1, k2, c2 m1-m2; states x1, x2, v1, v2 */
static eom_ss *chain(int force_on, int sense, int extra_output)
{
    double m1 = 1.5, m2 = 0.7, k1 = 30, k2 = 12, c1 = 0.4, c2 = 0.3;
    double A[16] = {0};
#define AT(i, j) A[(i) + 4 * (j)]
    AT(0, 2) = 1;
    AT(1, 3) = 1;
    AT(2, 0) = -(k1 + k2) / m1;
    AT(2, 1) = k2 / m1;
    AT(2, 2) = -(c1 + c2) / m1;
    AT(2, 3) = c2 / m1;
    AT(3, 0) = k2 / m2;
    AT(3, 1) = -k2 / m2;
    AT(3, 2) = c2 / m2;
    AT(3, 3) = -c2 / m2;
#undef AT
    double B[4] = {0}, C[8] = {0};
    B[2 + force_on] = force_on == 0 ? 1 / m1 : 1 / m2;
    int p = extra_output ? 2 : 1;
    C[0 + p * sense] = 1;
    if (extra_output)
        C[1 + p * 2] = 1; /* velocity of m1 */
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(4, 1, p, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
    return ss;
}

static void test_zeros(void)
{
    double m2 = 0.7, k2 = 12, c2 = 0.3;
    /* force on m2, sensor on m1: numerator c2 s + k2 */
    eom_ss *ss = chain(1, 0, 0);
    eom_analysis *an = analyse(ss);
    CHECK(eom_analysis_zero_count(an) == 1);
    CHECK_CLOSE(eom_analysis_zeros(an)[0], -k2 / c2, 1e-10, 0);
    CHECK_CLOSE(eom_analysis_zeros(an)[1], 0.0, 0, 1e-10);
    eom_analysis_free(an);
    eom_ss_free(ss);
    /* collocated on m1: m2 s^2 + c2 s + k2 */
    ss = chain(0, 0, 0);
    an = analyse(ss);
    CHECK(eom_analysis_zero_count(an) == 2);
    double re = -c2 / (2 * m2), im = sqrt(k2 / m2 - re * re);
    const double *z = eom_analysis_zeros(an);
    CHECK_CLOSE(z[0], re, 1e-10, 0);
    CHECK_CLOSE(z[1], im, 1e-10, 0);
    CHECK_CLOSE(z[3], -im, 1e-10, 0);
    eom_analysis_free(an);
    eom_ss_free(ss);
}

static void test_minimal(void)
{
    /* SMD plus a second oscillator driven by u and never measured */
    double A[16] = {0};
#define AT(i, j) A[(i) + 4 * (j)]
    AT(0, 1) = 1;
    AT(1, 0) = -25;
    AT(1, 1) = -0.5;
    AT(2, 3) = 1;
    AT(3, 2) = -4;
    AT(3, 3) = -0.2;
#undef AT
    double B[4] = {0, 1, 0, 1}, C[4] = {1, 0, 0, 0};
    eom_ss *ss = NULL, *mn = NULL;
    CHECK_STATUS(eom_ss_from_matrices(4, 1, 1, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
    CHECK_STATUS(eom_ss_minimal(ss, 0, &mn), EOM_OK);
    CHECK(mn && eom_ss_dimension(mn, EOM_DIM_STATES) == 2);
    eom_analysis *an = analyse(ss);
    CHECK(eom_analysis_eigen_count(an) == 4);
    CHECK(eom_ss_dimension(eom_analysis_minimal(an), EOM_DIM_STATES) == 2);
    CHECK(eom_analysis_hsv_count(an) == 2);
    CHECK_CLOSE(eom_analysis_gain(an, NULL, NULL)[0], 1 / 25.0, 1e-12, 0);
    eom_analysis_free(an);
    eom_ss_free(mn);
    eom_ss_free(ss);
}

/* Solve A X + X A' + Q = 0 by the Kronecker form (I (x) A + A (x) I). */
static void lyap(int n, const double *A, const double *Q, double *X)
{
    int nn = n * n;
    double *K = calloc((size_t)nn * nn, sizeof *K);
    lapack_int *piv = calloc((size_t)nn, sizeof *piv);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++) {
                /* vec index (row i, col j) = i + n j */
                K[(i + n * j) + nn * (k + n * j)] += A[i + n * k]; /* A X */
                K[(i + n * j) + nn * (i + n * k)] += A[j + n * k]; /* X A' */
            }
    for (int i = 0; i < nn; i++)
        X[i] = -Q[i];
    LAPACKE_dgesv(LAPACK_COL_MAJOR, nn, 1, K, nn, piv, X, nn);
    free(K);
    free(piv);
}

static void test_hsv(void)
{
    eom_ss *ss = chain(1, 0, 1);
    eom_analysis *an = analyse(ss);
    int n = 4, p = 2;
    const double *A = eom_ss_matrix(ss, EOM_A, NULL, NULL), *B = eom_ss_matrix(ss, EOM_B, NULL, NULL),
                 *C = eom_ss_matrix(ss, EOM_C, NULL, NULL);
    double BB[16], CC[16], At[16], P[16], Q[16], PQ[16], wr[4], wi[4];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            BB[i + n * j] = B[i] * B[j];
            double s = 0;
            for (int k = 0; k < p; k++)
                s += C[k + p * i] * C[k + p * j];
            CC[i + n * j] = s;
            At[i + n * j] = A[j + n * i];
        }
    lyap(n, A, BB, P);
    lyap(n, At, CC, Q);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0;
            for (int k = 0; k < n; k++)
                s += P[i + n * k] * Q[k + n * j];
            PQ[i + n * j] = s;
        }
    LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, PQ, n, wr, wi, NULL, 1, NULL, 1);
    double h[4];
    for (int i = 0; i < n; i++)
        h[i] = sqrt(fabs(wr[i]));
    for (int i = 0; i < n; i++) /* decreasing */
        for (int j = i + 1; j < n; j++)
            if (h[j] > h[i]) {
                double t = h[i];
                h[i] = h[j];
                h[j] = t;
            }
    CHECK(eom_analysis_hsv_count(an) == 4);
    for (int i = 0; i < 4 && i < eom_analysis_hsv_count(an); i++)
        CHECK_CLOSE(eom_analysis_hsv(an)[i], h[i], 1e-9, 0);
    eom_analysis_free(an);
    eom_ss_free(ss);
}

static void test_no_io(void)
{
    double m = 2.0, k = 50.0, c = 0.8;
    double A[4] = {0, -k / m, 1, -c / m}, C[2] = {1, 0}, B[2] = {0, 1 / m};
    double PHI[12] = {0};
    PHI[2] = 1.0;
    for (int variant = 0; variant < 3; variant++) {
        eom_ss *ss = NULL;
        int mm = variant == 1 ? 1 : 0, pp = variant == 2 ? 1 : 0;
        CHECK_STATUS(eom_ss_from_matrices(2, mm, pp, A, mm ? B : NULL, pp ? C : NULL, NULL,
                                          NULL, 6, PHI, &ss),
                     EOM_OK);
        eom_analysis *an = analyse(ss);
        CHECK(an && eom_analysis_eigen_count(an) == 2);
        CHECK(an && eom_analysis_mode(an, 0) != NULL);
        CHECK(an && eom_analysis_status(an, EOM_ANALYSE_MODES) == EOM_OK);
        CHECK(an && eom_analysis_zero_count(an) == 0 && eom_analysis_hsv_count(an) == 0);
        eom_analysis_free(an);
        eom_ss_free(ss);
    }
}

/* ---- benchmark bicycle from the published matrices ---------------------- */

typedef struct bike {
    double Q[36], R[36]; /* orthogonal mixing of rows and columns */
} bike;

static void orthogonal(double *Q, int n, unsigned seed)
{
    double tau[8];
    srand(seed);
    for (int i = 0; i < n * n; i++)
        Q[i] = rand() / (double)RAND_MAX - 0.5;
    LAPACKE_dgeqrf(LAPACK_COL_MAJOR, n, n, Q, n, tau);
    LAPACKE_dorgqr(LAPACK_COL_MAJOR, n, n, n, Q, n, tau);
}

static int build_bike(void *user, double v, eom_ss **out)
{
    const bike *bk = user;
    const double M[4] = {80.81722, 2.31941332208709, 2.31941332208709, 0.29784188199686};
    const double C1[4] = {0, -0.85035641456978, 33.86641391492494, 1.68540397397560};
    const double K0[4] = {-80.95, -2.59951685249872, -2.59951685249872, -0.80329488458618};
    const double K2[4] = {0, 0, 76.59734589573222, 2.65431523794604};
    const double g = 9.81, lam = PI / 10, w = 1.02, c = 0.08;
    double E[36] = {0}, A[36] = {0}, B[6] = {0}, Cm[12] = {0};
#define EE(i, j) E[(i) + 6 * (j)]
#define AA(i, j) A[(i) + 6 * (j)]
    for (int i = 0; i < 2; i++) {
        EE(i, i) = 1;
        AA(i, i + 2) = 1;
        EE(i + 4, i + 4) = 1;
        for (int j = 0; j < 2; j++) {
            EE(2 + i, 2 + j) = M[i + 2 * j];
            AA(2 + i, j) = -(g * K0[i + 2 * j] + v * v * K2[i + 2 * j]);
            AA(2 + i, 2 + j) = -v * C1[i + 2 * j];
        }
    }
    AA(4, 1) = v * cos(lam) / w; /* yaw rate */
    AA(4, 3) = c * cos(lam) / w;
    AA(5, 4) = v; /* lateral position */
    B[3] = 1;     /* steer torque */
    Cm[0] = 1;    /* roll angle */
    Cm[1 + 2 * 1] = 1; /* steer angle */
#undef EE
#undef AA
    /* E' = Q' E R, A' = Q' A R, B' = Q' B, C' = C R */
    double T[36], E2[36], A2[36], B2[6], C2[12];
    for (int pass = 0; pass < 2; pass++) {
        const double *X = pass ? A : E;
        double *Y = pass ? A2 : E2;
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                double s = 0;
                for (int k = 0; k < 6; k++)
                    s += X[i + 6 * k] * bk->R[k + 6 * j];
                T[i + 6 * j] = s;
            }
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                double s = 0;
                for (int k = 0; k < 6; k++)
                    s += bk->Q[k + 6 * i] * T[k + 6 * j];
                Y[i + 6 * j] = s;
            }
    }
    for (int i = 0; i < 6; i++) {
        double s = 0;
        for (int k = 0; k < 6; k++)
            s += bk->Q[k + 6 * i] * B[k];
        B2[i] = s;
    }
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0;
            for (int k = 0; k < 6; k++)
                s += Cm[i + 2 * k] * bk->R[k + 6 * j];
            C2[i + 2 * j] = s;
        }
    return eom_ss_from_matrices(6, 1, 2, A2, B2, C2, NULL, E2, 0, NULL, out);
}

static void test_bicycle(void)
{
    bike bk;
    orthogonal(bk.Q, 6, 7);
    orthogonal(bk.R, 6, 11);
    double values[51];
    for (int i = 0; i <= 50; i++)
        values[i] = 0.2 * i;
    eom_sweep_options so;
    eom_sweep_options_init(&so);
    eom_sweep *s1 = NULL, *s2 = NULL;
    CHECK_STATUS(eom_sweep_run_ss(build_bike, &bk, 51, values, &so, &s1), EOM_OK);
    so.jobs = 2;
    CHECK_STATUS(eom_sweep_run_ss(build_bike, &bk, 51, values, &so, &s2), EOM_OK);
    if (eom_sweep_count(s1) != 51 || eom_sweep_count(s2) != 51) {
        fprintf(stderr, "%s%s\n", eom_sweep_errmsg(s1), eom_sweep_errmsg(s2));
        eom_sweep_free(s1);
        eom_sweep_free(s2);
        return;
    }
    /* eigenvalues at v = 0..10 */
    for (int v = 0; v <= 10; v++) {
        const eom_analysis *an = eom_sweep_analysis(s1, 5 * v);
        CHECK(eom_analysis_eigen_count(an) == 6);
        CHECK_MSG(eom_analysis_structural_zeros(an) == 2, "v=%d: %d structural", v,
                  eom_analysis_structural_zeros(an));
        for (int j = 0; j < 4; j++) {
            double re = bicycle_benchmark[v][j][0], im = bicycle_benchmark[v][j][1];
            int k = find_eig(an, re, im, 1e-9);
            CHECK_MSG(k >= 0, "v=%d: eigenvalue %.12f%+.12fi not found", v, re, im);
        }
    }
    int nb = eom_sweep_boundary_count(s1);
    CHECK_MSG(nb == 2, "%d boundaries", nb);
    for (int i = 0; i < nb; i++)
        printf("boundary %.15g kind %d eig %g %g dir %d\n", eom_sweep_boundary(s1, i)->value, eom_sweep_boundary(s1, i)->kind, eom_sweep_boundary(s1, i)->re, eom_sweep_boundary(s1, i)->im, eom_sweep_boundary(s1, i)->direction);
    if (nb == 2) {
        const eom_boundary *w = eom_sweep_boundary(s1, 0), *c = eom_sweep_boundary(s1, 1);
        CHECK_CLOSE(w->value, 4.29238253634111, 0, 1e-8);
        CHECK(w->kind == EOM_BOUNDARY_COMPLEX && w->direction == -1);
        CHECK_CLOSE(c->value, 6.02426201538837, 0, 1e-8);
        CHECK(c->kind == EOM_BOUNDARY_REAL && c->direction == 1);
        printf("weave %.15f (err %.2e), capsize %.15f (err %.2e)\n", w->value,
               w->value - 4.29238253634111, c->value, c->value - 6.02426201538837);
    }
    /* jobs 2 identical */
    CHECK(eom_sweep_boundary_count(s2) == nb);
    for (int i = 0; i < nb && i < eom_sweep_boundary_count(s2); i++)
        CHECK(memcmp(eom_sweep_boundary(s1, i), eom_sweep_boundary(s2, i), sizeof(eom_boundary)) == 0);
    for (int i = 0; i < 51; i++) {
        const eom_analysis *a = eom_sweep_analysis(s1, i), *b = eom_sweep_analysis(s2, i);
        CHECK(eom_analysis_eigen_count(a) == eom_analysis_eigen_count(b));
        CHECK(memcmp(eom_analysis_eigenvalues(a), eom_analysis_eigenvalues(b),
                     2 * sizeof(double) * eom_analysis_eigen_count(a)) == 0);
        CHECK(memcmp(eom_analysis_freq_response(a), eom_analysis_freq_response(b),
                     2 * sizeof(double) * 2 * eom_analysis_freq_count(a)) == 0);
    }
    eom_sweep_free(s1);
    eom_sweep_free(s2);
}
/* ---- scale invariance of the structural-zero decision (issue 13) ------- */

/* eigenvalues of the explicit A = D^-1 A0 D / t (states scaled by D, time
 * by t) must be those of A0 times 1/t, and none of them structural */
static void check_scaled(const char *name, int n, const double *A0, const double *exact,
                         const double *d, double t)
{
    double A[16];
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            A[i + n * j] = A0[i + n * j] * d[j] / (d[i] * t);
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(n, 0, 0, A, NULL, NULL, NULL, NULL, 0, NULL, &ss), EOM_OK);
    eom_analysis *an = analyse(ss);
    CHECK_MSG(an && eom_analysis_structural_zeros(an) == 0, "%s: %d structural zeros", name,
              an ? eom_analysis_structural_zeros(an) : -1);
    CHECK(an && eom_analysis_eigen_count(an) == n);
    for (int k = 0; an && k < n; k++) {
        double re = exact[2 * k] / t, im = exact[2 * k + 1] / t;
        const double *e = eom_analysis_eigenvalues(an);
        double err = INFINITY;
        for (int j = 0; j < eom_analysis_eigen_count(an); j++)
            err = fmin(err, hypot(e[2 * j] - re, e[2 * j + 1] - im) / hypot(re, im));
        CHECK_MSG(err <= 1e-12, "%s: %g%+gi missing (relative error %g)", name, re, im, err);
    }
    eom_analysis_free(an);
    eom_ss_free(ss);
}

static void test_scale_invariance(void)
{
    const double one[4] = {1, 1, 1, 1}, units[4] = {1e3, 1e-3, 1e3, 1e6};
    /* a 10 g mass on a 2e9 N/m spring: +-i sqrt(2e11) */
    double w = sqrt(2e9 / 0.01), A1[4] = {0, -2e9 / 0.01, 1, 0}, e1[4] = {0, w, 0, -w};
    check_scaled("stiff oscillator", 2, A1, e1, one, 1.0);
    check_scaled("stiff oscillator, mm/ms", 2, A1, e1, units, 1e3);
    /* two independent oscillators, omega^2 = 1 and 1e12 */
    double A2[16] = {0}, e2[8] = {0, 1, 0, -1, 0, 1e6, 0, -1e6};
    A2[0 + 4 * 1] = 1;
    A2[1 + 4 * 0] = -1;
    A2[2 + 4 * 3] = 1;
    A2[3 + 4 * 2] = -1e12;
    check_scaled("two oscillators", 4, A2, e2, one, 1.0);
    check_scaled("two oscillators, scaled", 4, A2, e2, units, 1e-3);
    /* decoupled states: the eigenvalues are the entries themselves */
    double A3[4] = {-1e15, 0, 0, -1}, e3[4] = {-1e15, 0, -1, 0};
    check_scaled("diag(-1e15, -1)", 2, A3, e3, one, 1.0);
    double A4[4] = {-1e17, 3.0, 0, -1}, e4[4] = {-1e17, 0, -1, 0};
    check_scaled("triangular, 1e17", 2, A4, e4, units, 1.0);
}

/* ---- real parts within round-off are zero (issue 13) -------------------- */

/* n masses in a chain of springs, mass-normalised: x'' = -K x - c x' */
static eom_ss *spring_chain(int n, double c)
{
    int N = 2 * n;
    double *A = calloc((size_t)N * N, sizeof *A);
    for (int i = 0; i < n; i++) {
        A[i + N * (n + i)] = 1.0;
        double mi = 1.0 + 0.37 * i; /* unequal masses: K is not symmetric */
        A[n + i + N * i] = -2.0 * 1000.0 / mi;
        if (i > 0)
            A[n + i + N * (i - 1)] = 1000.0 / mi;
        if (i + 1 < n)
            A[n + i + N * (i + 1)] = 1000.0 / mi;
        A[n + i + N * (n + i)] = -c;
    }
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(N, 0, 0, A, NULL, NULL, NULL, NULL, 0, NULL, &ss), EOM_OK);
    free(A);
    return ss;
}

static void test_marginal(void)
{
    /* undamped: every real part is round-off, reported as exactly zero */
    eom_ss *ss = spring_chain(6, 0.0);
    eom_analysis *an = analyse(ss);
    const double *e = an ? eom_analysis_eigenvalues(an) : NULL;
    const double *z = an ? eom_analysis_eigen_property(an, EOM_DAMPING_RATIO) : NULL;
    const double *b = an ? eom_analysis_eigen_property(an, EOM_EIGEN_ERROR_BOUND) : NULL;
    for (int i = 0; e && i < eom_analysis_eigen_count(an); i++) {
        CHECK_MSG(e[2 * i] == 0.0, "undamped root %d: Re %g", i, e[2 * i]);
        CHECK(z[i] == 0.0);
        CHECK(b[i] > 0.0 && b[i] < 1e-10 * hypot(e[2 * i], e[2 * i + 1]));
    }
    /* the verdict counts them all marginal, none unstable for round-off */
    int unstable = -1, marginal = -1, stable = -1;
    CHECK_STATUS(eom_analysis_root_counts(an, &unstable, &marginal, &stable), EOM_OK);
    CHECK_MSG(unstable == 0 && marginal == 12 && stable == 0, "undamped chain: %d %d %d",
              unstable, marginal, stable);
    eom_analysis_free(an);
    eom_ss_free(ss);
    /* a damping far above round-off but small is kept: -c/2 exactly in
     * every root's real part (uniform damping) */
    double c = 2e-9;
    ss = spring_chain(6, c);
    an = analyse(ss);
    e = an ? eom_analysis_eigenvalues(an) : NULL;
    for (int i = 0; e && i < eom_analysis_eigen_count(an); i++)
        CHECK_CLOSE(e[2 * i], -c / 2, 1e-4, 0);
    /* and counted stable: small is not marginal */
    CHECK_STATUS(eom_analysis_root_counts(an, &unstable, &marginal, &stable), EOM_OK);
    CHECK_MSG(unstable == 0 && marginal == 0 && stable == 12, "damped chain: %d %d %d", unstable,
              marginal, stable);
    eom_analysis_free(an);
    eom_ss_free(ss);
}

static int one_state(void *user, double value, eom_ss **out)
{
    (void)user;
    const double A[1] = {-value}, B[1] = {1}, C[1] = {1};
    return eom_ss_from_matrices(1, 1, 1, A, B, C, NULL, NULL, 0, NULL, out);
}

/* Issue 13, item 7: unusable grid and time limits and non-finite B, C, D
 * are refused (eom_analysis_errmsg and eom_sweep_errmsg name the
 * option). */
static void check_option(double fmin, double fmax, double tmax, int expect, const char *name)
{
    const double A[1] = {-1}, B[1] = {1}, C[1] = {1};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.fmin_hz = fmin;
    o.fmax_hz = fmax;
    o.tmax = tmax;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse(ss, &o, &an), expect);
    /* issue 16.3: the failed analysis is handed back, holding no data and
     * the message naming the option */
    CHECK(an != NULL);
    CHECK_CONTAINS(eom_analysis_errmsg(an), name);
    CHECK(eom_analysis_eigen_count(an) == 0 && eom_analysis_eigenvalues(an) == NULL);
    CHECK(eom_analysis_status(an, EOM_ANALYSE_FREQUENCY) == expect);
    eom_analysis_free(an);
    eom_ss_free(ss);
    /* the same options through a sweep, handed back with the message */
    eom_sweep_options so;
    eom_sweep_options_init(&so);
    so.analysis = &o;
    double v = 1.0;
    eom_sweep *sw = NULL;
    CHECK_STATUS(eom_sweep_run_ss(one_state, NULL, 1, &v, &so, &sw), expect);
    CHECK(sw != NULL && eom_sweep_count(sw) == 0);
    CHECK_CONTAINS(eom_sweep_errmsg(sw), name);
    eom_sweep_free(sw);
}

/* one_state, but the build fails at 2.5 */
static int fails_at_2_5(void *user, double value, eom_ss **out)
{
    return value == 2.5 ? EOM_ERR_NUMERICAL : one_state(user, value, out);
}

/* Issue 16.3: a point that fails hands back the sweep, without points,
 * whose message names the value. */
static void test_sweep_failed_point(void)
{
    const double values[] = {1, 2.5, 4};
    for (int jobs = 1; jobs <= 2; jobs++) {
        eom_sweep_options so;
        eom_sweep_options_init(&so);
        so.jobs = jobs;
        eom_sweep *sw = NULL;
        CHECK_STATUS(eom_sweep_run_ss(fails_at_2_5, NULL, 3, values, &so, &sw), EOM_ERR_NUMERICAL);
        CHECK(sw != NULL && eom_sweep_count(sw) == 0 && eom_sweep_boundary_count(sw) == 0);
        CHECK_CONTAINS(eom_sweep_errmsg(sw), "2.5");
        eom_sweep_free(sw);
    }
}

static void test_unchecked_inputs(void)
{
    check_option(INFINITY, 0, 0, EOM_ERR_NOT_FINITE, "fmin_hz");
    check_option(NAN, 0, 0, EOM_ERR_NOT_FINITE, "fmin_hz");
    check_option(-1, 0, 0, EOM_ERR_ARGUMENT, "fmin_hz");
    check_option(0, INFINITY, 0, EOM_ERR_NOT_FINITE, "fmax_hz");
    check_option(10, 1, 0, EOM_ERR_ARGUMENT, "fmin_hz");
    check_option(0, 0, INFINITY, EOM_ERR_NOT_FINITE, "tmax");
    check_option(0, 0, -2, EOM_ERR_ARGUMENT, "tmax");
    const double A[1] = {-1}, ok[1] = {1}, bad[1] = {NAN}, inf[1] = {INFINITY};
    const double *mats[3][3] = {{bad, ok, ok}, {ok, inf, ok}, {ok, ok, bad}};
    for (int k = 0; k < 3; k++) {
        eom_ss *ss = NULL;
        CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, A, mats[k][0], mats[k][1], mats[k][2], NULL,
                                          0, NULL, &ss),
                     EOM_ERR_NOT_FINITE);
        CHECK(ss == NULL);
    }
}

/* Issue 13, item 5: a part not requested says so and hands out nothing. */
static void test_not_requested(void)
{
    const double A[1] = {-1}, B[1] = {1}, C[1] = {1};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = EOM_ANALYSE_MINIMAL;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse(ss, &o, &an), EOM_OK);
    CHECK(eom_analysis_status(an, EOM_ANALYSE_MINIMAL) == EOM_OK);
    const unsigned parts[] = {EOM_ANALYSE_ZEROS, EOM_ANALYSE_GAIN, EOM_ANALYSE_HSV,
                              EOM_ANALYSE_FREQUENCY, EOM_ANALYSE_TIME, EOM_ANALYSE_MODES};
    for (int i = 0; i < 6; i++)
        CHECK(eom_analysis_status(an, parts[i]) == EOM_ANALYSIS_NOT_REQUESTED);
    int rows = -1, cols = -1;
    CHECK(eom_analysis_zero_count(an) == 0 && eom_analysis_zeros(an) == NULL);
    CHECK(eom_analysis_gain(an, &rows, &cols) == NULL && rows == 0 && cols == 0);
    CHECK(eom_analysis_hsv_count(an) == 0 && eom_analysis_hsv(an) == NULL);
    CHECK(eom_analysis_freq_count(an) == 0 && eom_analysis_freq_response(an) == NULL);
    CHECK(eom_analysis_frequencies(an) == NULL);
    CHECK(eom_analysis_time_count(an) == 0 && eom_analysis_times(an) == NULL);
    CHECK(eom_analysis_impulse(an) == NULL && eom_analysis_step(an) == NULL);
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* A pencil of index 2 (no explicit form: the eigenvalues come from DGGEV
 * of the pencil): a damped oscillator x'' + 0.4 x' + 4 x = 0 beside the
 * nilpotent block N z' = z, turned by plane rotations from both sides.
 * Its pair -0.2 +- i sqrt(3.96) is stored as exact conjugates, Im > 0
 * first, as on the explicit path (DGGEV's two betas of a pair differ).
 * With u into v' and 0 = z2 + u, and y = x + z1 (so z1 = -u'), the
 * frequency response on the pencil is G(s) = 1/(s^2 + 0.4 s + 4) - s
 * (B turned by the left rotations, C by the right ones). */
static void test_pencil_pair(void)
{
    double A[16] = {0}, E[16] = {0}, B[4] = {0, 1.0, 0, 1.0}, C[4] = {1.0, 0, 1.0, 0};
    A[0 + 1 * 4] = 1.0;
    A[1 + 0 * 4] = -4.0;
    A[1 + 1 * 4] = -0.4;
    A[2 + 2 * 4] = A[3 + 3 * 4] = 1.0;
    E[0] = E[1 + 1 * 4] = 1.0;
    E[2 + 3 * 4] = 1.0;
    /* Q' (A, E) Z with plane rotations, so that QZ meets a full pencil */
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 2; k++) {
            double *X = k ? E : A, cl = cos(0.4 + r), sl = sin(0.4 + r), cr = cos(1.1 - r),
                   sr = sin(1.1 - r);
            for (int j = 0; j < 4; j++) {
                double a = X[r + j * 4], b = X[r + 1 + j * 4];
                X[r + j * 4] = cl * a + sl * b;
                X[r + 1 + j * 4] = -sl * a + cl * b;
            }
            double *v = k ? B : C; /* B once from the left, C once from the right */
            double va = v[r], vb = v[r + 1];
            v[r] = k ? cl * va + sl * vb : cr * va + sr * vb;
            v[r + 1] = k ? -sl * va + cl * vb : -sr * va + cr * vb;
            for (int i = 0; i < 4; i++) {
                double a = X[i + r * 4], b = X[i + (r + 1) * 4];
                X[i + r * 4] = cr * a + sr * b;
                X[i + (r + 1) * 4] = -sr * a + cr * b;
            }
        }
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(4, 1, 1, A, B, C, NULL, E, 0, NULL, &ss), EOM_OK);
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse(ss, NULL, &an), EOM_OK);
    CHECK(eom_analysis_explicit(an) == NULL);
    CHECK(eom_analysis_eigen_count(an) == 2);
    const double *e = eom_analysis_eigenvalues(an);
    if (eom_analysis_eigen_count(an) == 2) {
        CHECK_CLOSE(e[0], -0.2, 1e-13, 0);
        CHECK_CLOSE(e[1], sqrt(3.96), 1e-13, 0);
        CHECK(e[2] == e[0] && e[3] == -e[1]);
    }
    int nf = eom_analysis_freq_count(an);
    const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
    CHECK(nf > 0 && f && G);
    for (int k = 0; k < nf && f && G; k++) {
        double complex s = 2.0 * PI * f[k] * I, g = 1.0 / (s * s + 0.4 * s + 4.0) - s;
        CHECK_CLOSE(G[2 * k], creal(g), 0, 1e-12 * cabs(g));
        CHECK_CLOSE(G[2 * k + 1], cimag(g), 0, 1e-12 * cabs(g));
    }
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* A pencil whose E is negligible beside A on A's null space: A = ones(3)
 * (rank 1), E = 2^-50 I.  Exactly, its eigenvalues are 0, 0 and 3 2^50
 * (det(s E - A) = (2^-50 s)^2 (2^-50 s - 3)); at the structural-zero
 * count's rank tolerance E W is round-off beside A, so the Wong sequence
 * would count a null space larger than the state space (it wrote past its
 * basis: the fuzzer found this on a bicycle whose rear axle sat 4 m to its
 * side).  The count stops there and the eigenvalues come from the pencil. */
static void test_negligible_e(void)
{
    double A[9], E[9] = {0};
    for (int i = 0; i < 9; i++)
        A[i] = 1.0;
    for (int i = 0; i < 3; i++)
        E[i + 3 * i] = 0x1p-50;
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(3, 0, 0, A, NULL, NULL, NULL, E, 0, NULL, &ss), EOM_OK);
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse(ss, NULL, &an), EOM_OK);
    int n = eom_analysis_eigen_count(an), zeros = 0, big = 0;
    const double *e = eom_analysis_eigenvalues(an);
    for (int i = 0; i < n; i++) {
        double m = hypot(e[2 * i], e[2 * i + 1]);
        zeros += m <= 16 * DBL_EPSILON * 0x1p50; /* round-off of the 3 2^50 root */
        big += fabs(e[2 * i] - 3 * 0x1p50) <= 1e-12 * 3 * 0x1p50 && e[2 * i + 1] == 0.0;
    }
    CHECK_MSG(n == 3 && zeros == 2 && big == 1, "%d eigenvalues, %d at 0, %d at 3 2^50", n,
              zeros, big);
    CHECK(eom_analysis_structural_zeros(an) <= 2);
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* freqdamp.json (a block on a spring and a damper to ground, and a
 * massless body between a damper to the block and a spring to ground)
 * with its massless body cut in two and welded, in orthonormal states, as
 * eom_linearise gives it: the massless motion's row and column of E are
 * round-off, -eps/2 against the block's mass 1 and eps^2/4 on the
 * diagonal.  Its roots are those of 2 s^3 + 104 s^2 + 600 s + 10000
 * (m = 1, k = 100, c = 2: (m s^2 + 2 c s + k)(c s + k) = c^2 s^2), and the
 * massless motion is infinite.  Equilibrated by E alone, the round-off
 * row came out the size of the masses, and the roots 0, 0 and -4.5e14
 * (docs/reliability.md finding 20). */
static void test_massless_round_off(void)
{
    const double ulp = 0x1p-53, d = -1.2449156634005061e-14;
    const double A[25] = {0, 0, -5.0000000000000007e+01, d, 0,
                          0, 0, d, -1.0000000000000000e+02, 0,
                          1, 0, -9.9999999999999978e-01, -1.4142135623730951e+00, 0,
                          0, 1, -1.4142135623730954e+00, -4.0000000000000018e+00, 0,
                          0, 0, -1.0709707131580621e-16, 1, -1};
    const double E[25] = {1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, ulp * ulp, -ulp, 0,
                          0, 0, -ulp, 1, 0, 0, 0, 0, 0, 0};
    const double B[5] = {0, 0, 0, 0, 1}, C[5] = {1, 0, 0, 0, 0};
    /* the closed form's roots (numpy.roots of the cubic, checked by sympy) */
    const double root[3][2] = {{-47.916830720459103, 0},
                               {-2.0415846397704396, 10.008966029911015},
                               {-2.0415846397704396, -10.008966029911015}};
    for (int io = 0; io < 2; io++) {
        eom_ss *ss = NULL;
        CHECK_STATUS(eom_ss_from_matrices(5, io, io, A, io ? B : NULL, io ? C : NULL, NULL, E, 0,
                                          NULL, &ss),
                     EOM_OK);
        eom_analysis *an = NULL;
        CHECK_STATUS(eom_analyse(ss, NULL, &an), EOM_OK);
        int n = an ? eom_analysis_eigen_count(an) : 0, found = 0;
        const double *e = an ? eom_analysis_eigenvalues(an) : NULL;
        for (int k = 0; k < 3; k++)
            for (int i = 0; i < n; i++)
                found += hypot(e[2 * i] - root[k][0], e[2 * i + 1] - root[k][1]) <= 1e-12 * 48;
        CHECK_MSG(n == 3 && found == 3, "inputs %d: %d eigenvalues, %d of the 3 roots", io, n,
                  found);
        eom_analysis_free(an);
        eom_ss_free(ss);
    }
}

int main(void)
{
    test_massless_round_off();
    test_negligible_e();
    test_pencil_pair();
    test_not_requested();
    test_unchecked_inputs();
    test_sweep_failed_point();
    test_scale_invariance();
    test_marginal();
    test_smd();
    test_input_state();
    test_massless_series();
    test_zeros();
    test_minimal();
    test_hsv();
    test_no_io();
    test_bicycle();
    return test_summary("analysis_matrices");
}
