/* eom_ss_discretise, eom_ss_simulate and eom_ss_freqresp against the
 * closed forms of the spring-mass-damper m x'' + c x' + k x = u.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eom/eom_analysis.h"
#include "test_util.h"

static const double M_ = 2.0, K_ = 50.0, C_ = 0.8;
#define TOL 1e-9

/* the damped oscillation: x = e^{-s t} (a cos wd t + b sin wd t) */
static double sigma(void) { return C_ / (2 * M_); }
static double omega_d(void) { return sqrt(K_ / M_ - sigma() * sigma()); }

/* explicit (E = I), states position and velocity, outputs both */
static eom_ss *smd_explicit(void)
{
    double A[4] = {0, -K_ / M_, 1, -C_ / M_}, B[2] = {0, 1 / M_}, C[4] = {1, 0, 0, 1};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(2, 1, 2, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
    return ss;
}

/* descriptor E = diag(1, m), position out */
static eom_ss *smd_descriptor(void)
{
    double A[4] = {0, -K_, 1, -C_}, B[2] = {0, 1}, C[2] = {1, 0}, E[4] = {1, 0, 0, M_};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(2, 1, 1, A, B, C, NULL, E, 0, NULL, &ss), EOM_OK);
    return ss;
}

/* exp(A t) of the 2 x 2 A with eigenvalues -s +- j wd:
 * e^{-s t} (cos(wd t) I + sin(wd t) / wd (A + s I)) */
static void expm_closed(const double *A, double t, double *F)
{
    double s = sigma(), wd = omega_d(), e = exp(-s * t);
    double c = cos(wd * t), sn = sin(wd * t) / wd;
    for (int i = 0; i < 4; i++)
        F[i] = e * sn * (A[i] + (i == 0 || i == 3 ? s : 0.0)) + (i == 0 || i == 3 ? e * c : 0.0);
}

static double maxabs(const double *v, int k)
{
    double m = 0.0;
    for (int i = 0; i < k; i++)
        m = fmax(m, fabs(v[i]));
    return m;
}

/* every entry within TOL of the largest of the reference */
static void check_matrix(const double *got, const double *want, int k, const char *what)
{
    double scale = maxabs(want, k);
    for (int i = 0; i < k; i++)
        CHECK_MSG(fabs(got[i] - want[i]) <= TOL * scale, "%s[%d] = %.17g, want %.17g", what, i,
                  got[i], want[i]);
}

static void test_zoh(void)
{
    eom_ss *ss = smd_explicit(), *d = NULL;
    double dt = 0.37;
    CHECK_STATUS(eom_ss_discretise(ss, dt, EOM_DISCRETE_ZOH, &d, NULL, 0), EOM_OK);
    const double *A = eom_ss_matrix(ss, EOM_A, NULL, NULL);
    double F[4], Bd[2];
    expm_closed(A, dt, F);
    /* Bd = A^-1 (F - I) B, with A^-1 = [-c/k -m/k; 1 0] and B = (0, 1/m) */
    double G[2] = {F[2] / M_, (F[3] - 1.0) / M_}; /* (F - I) B */
    Bd[0] = (-C_ / K_) * G[0] + (-M_ / K_) * G[1];
    Bd[1] = G[0];
    int r, c;
    check_matrix(eom_ss_matrix(d, EOM_A, &r, &c), F, 4, "zoh Ad");
    CHECK(r == 2 && c == 2);
    check_matrix(eom_ss_matrix(d, EOM_B, NULL, NULL), Bd, 2, "zoh Bd");
    check_matrix(eom_ss_matrix(d, EOM_C, NULL, NULL), eom_ss_matrix(ss, EOM_C, NULL, NULL), 4,
                 "zoh Cd");
    CHECK(eom_ss_is_explicit(d));
    eom_ss_free(d);
    eom_ss_free(ss);
}

/* ZOH at steps short against the system's rates (||A dt|| from 3e-3 to
 * 3e-12), where MB05ND's integral had a relative error near eps / ||A
 * dt|| (Bd of a = -1 was 1.6e-11 off at dt = 1e-6, 2.2e-5 at 1e-12): the
 * one-state systems x' = -l x + u against Ad = e^{-l dt} and Bd =
 * -expm1(-l dt) / l, each to 4 eps of itself. */
static void test_zoh_short_steps(void)
{
    const double dts[] = {1e-3, 1e-6, 1e-9, 1e-12}, rates[] = {1.0, 3.0};
    for (size_t k = 0; k < sizeof dts / sizeof dts[0]; k++)
        for (int r = 0; r < 2; r++) {
            double a = -rates[r], b = 1.0, c = 1.0, l = rates[r];
            eom_ss *ss = NULL, *d = NULL;
            CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, &a, &b, &c, NULL, NULL, 0, NULL, &ss),
                         EOM_OK);
            CHECK_STATUS(eom_ss_discretise(ss, dts[k], EOM_DISCRETE_ZOH, &d, NULL, 0), EOM_OK);
            const double *Ad = eom_ss_matrix(d, EOM_A, NULL, NULL);
            const double *Bd = eom_ss_matrix(d, EOM_B, NULL, NULL);
            double ad = exp(-l * dts[k]), bd = -expm1(-l * dts[k]) / l;
            CHECK_MSG(Ad && fabs(Ad[0] - ad) <= 4 * DBL_EPSILON * ad, "dt %g, l %g: Ad = %.17g, "
                      "want %.17g", dts[k], l, Ad ? Ad[0] : NAN, ad);
            CHECK_MSG(Bd && fabs(Bd[0] - bd) <= 4 * DBL_EPSILON * bd, "dt %g, l %g: Bd = %.17g, "
                      "want %.17g", dts[k], l, Bd ? Bd[0] : NAN, bd);
            eom_ss_free(d);
            eom_ss_free(ss);
        }
}

/* The same on A = [-1 1; 0 -2], B = (0, 1) (non-normal: the series' term
 * products and column norms matter), whose exp(A t) = [e1, -e1 expm1(-t);
 * 0, e2] and Bd = (expm1(-t)^2 / 2, -expm1(-2 t) / 2) have no cancelling
 * terms: to 8 eps of each entry at steps below the switch to MB05ND
 * (||A t||_1 = 3 t <= 2^-6) and to 128 eps just above it, where MB05ND's
 * error is near eps / ||A t||. */
static void test_zoh_short_steps_triangular(void)
{
    double A[4] = {-1.0, 0.0, 1.0, -2.0}, B[2] = {0.0, 1.0}, C[2] = {1.0, 0.0};
    const double dts[] = {1e-7, 0.005, 0.006};
    for (size_t k = 0; k < sizeof dts / sizeof dts[0]; k++) {
        double t = dts[k], tol = (3 * t <= 0x1p-6 ? 8 : 128) * DBL_EPSILON;
        double want_a[4] = {exp(-t), 0.0, -exp(-t) * expm1(-t), exp(-2 * t)};
        double want_b[2] = {expm1(-t) * expm1(-t) / 2, -expm1(-2 * t) / 2};
        eom_ss *ss = NULL, *d = NULL;
        CHECK_STATUS(eom_ss_from_matrices(2, 1, 1, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
        CHECK_STATUS(eom_ss_discretise(ss, t, EOM_DISCRETE_ZOH, &d, NULL, 0), EOM_OK);
        const double *Ad = eom_ss_matrix(d, EOM_A, NULL, NULL);
        const double *Bd = eom_ss_matrix(d, EOM_B, NULL, NULL);
        for (int i = 0; Ad && i < 4; i++)
            CHECK_MSG(fabs(Ad[i] - want_a[i]) <= tol * fabs(want_a[i]), "dt %g: Ad[%d] = %.17g, "
                      "want %.17g", t, i, Ad[i], want_a[i]);
        for (int i = 0; Bd && i < 2; i++)
            CHECK_MSG(fabs(Bd[i] - want_b[i]) <= tol * want_b[i], "dt %g: Bd[%d] = %.17g, want "
                      "%.17g", t, i, Bd[i], want_b[i]);
        eom_ss_free(d);
        eom_ss_free(ss);
    }
}

static void test_tustin(void)
{
    eom_ss *ss = smd_explicit(), *d = NULL;
    double dt = 0.37, h = dt / 2;
    CHECK_STATUS(eom_ss_discretise(ss, dt, EOM_DISCRETE_TUSTIN, &d, NULL, 0), EOM_OK);
    const double *A = eom_ss_matrix(ss, EOM_A, NULL, NULL), *B = eom_ss_matrix(ss, EOM_B, NULL, NULL);
    /* Mi = (I - A h)^-1 by the adjugate of the 2 x 2 */
    double Mm[4] = {1 - h * A[0], -h * A[1], -h * A[2], 1 - h * A[3]};
    double det = Mm[0] * Mm[3] - Mm[1] * Mm[2];
    double Mi[4] = {Mm[3] / det, -Mm[1] / det, -Mm[2] / det, Mm[0] / det};
    double P[4] = {1 + h * A[0], h * A[1], h * A[2], 1 + h * A[3]}, Ad[4], Bd[2];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            Ad[i + 2 * j] = Mi[i] * P[2 * j] + Mi[i + 2] * P[2 * j + 1];
    for (int i = 0; i < 2; i++)
        Bd[i] = dt * (Mi[i] * B[0] + Mi[i + 2] * B[1]);
    /* C = I: Cd = Mi, Dd = Bd / 2 */
    double Dd[2] = {Bd[0] / 2, Bd[1] / 2};
    check_matrix(eom_ss_matrix(d, EOM_A, NULL, NULL), Ad, 4, "tustin Ad");
    check_matrix(eom_ss_matrix(d, EOM_B, NULL, NULL), Bd, 2, "tustin Bd");
    check_matrix(eom_ss_matrix(d, EOM_C, NULL, NULL), Mi, 4, "tustin Cd");
    check_matrix(eom_ss_matrix(d, EOM_D, NULL, NULL), Dd, 2, "tustin Dd");
    eom_ss_free(d);
    eom_ss_free(ss);
}

/* Ramp u = a t from (x0, v0): x = xp + e^{-s t}(P cos wd t + Q sin wd t),
 * xp = (a / k)(t - c / k).  Returns x (and x' in *v). */
static double ramp_closed(double a, double x0, double v0, double t, double *v)
{
    double s = sigma(), wd = omega_d();
    double P = x0 + a * C_ / (K_ * K_);
    double Q = (v0 - a / K_ + s * P) / wd;
    double e = exp(-s * t), cs = cos(wd * t), sn = sin(wd * t);
    *v = a / K_ + e * (-s * (P * cs + Q * sn) + wd * (-P * sn + Q * cs));
    return (a / K_) * (t - C_ / K_) + e * (P * cs + Q * sn);
}

/* A piecewise-linear input is exact at any spacing: few, uneven steps. */
static void test_simulate_ramp(void)
{
    eom_ss *ss = smd_explicit();
    enum { NT = 7 };
    double t[NT] = {0.0, 0.05, 0.3, 0.31, 1.2, 2.0, 3.7}, u[NT], y[2 * NT], x[2 * NT];
    double a = 3.0, x0[2] = {0.02, -0.4};
    for (int k = 0; k < NT; k++)
        u[k] = a * t[k];
    CHECK_STATUS(eom_ss_simulate(ss, NT, t, u, x0, y, x, NULL, 0), EOM_OK);
    for (int k = 0; k < NT; k++) {
        double v, xc = ramp_closed(a, x0[0], x0[1], t[k], &v);
        double scale = 0.1; /* the size of the motion (x0, a / k) */
        CHECK_MSG(fabs(x[2 * k] - xc) <= TOL * scale, "x(%g) = %.17g, want %.17g", t[k],
                  x[2 * k], xc);
        CHECK_MSG(fabs(x[2 * k + 1] - v) <= TOL * 10 * scale, "v(%g) = %.17g, want %.17g", t[k],
                  x[2 * k + 1], v);
        CHECK(y[2 * k] == x[2 * k] && y[2 * k + 1] == x[2 * k + 1]); /* C = I, D = 0 */
    }
    /* no x, x0 NULL: from rest */
    double y2[2 * NT];
    CHECK_STATUS(eom_ss_simulate(ss, NT, t, u, NULL, y2, NULL, NULL, 0), EOM_OK);
    for (int k = 0; k < NT; k++) {
        double v, xc = ramp_closed(a, 0.0, 0.0, t[k], &v);
        CHECK_CLOSE(y2[2 * k], xc, 0, TOL * 0.1);
    }
    eom_ss_free(ss);
}

/* Step from rest of the descriptor form (the explicit form is used):
 * x = (1/k)(1 - e^{-s t}(cos wd t + s / wd sin wd t)).  The step is the
 * ramp of slope 1/tau over the first tau, constant after: its closed form
 * is the difference of two ramps (a ramp delayed by tau). */
static void test_simulate_descriptor(void)
{
    eom_ss *ss = smd_descriptor();
    enum { NT = 40 };
    double t[NT], u[NT], y[NT], tau = 1e-3;
    for (int k = 0; k < NT; k++) {
        t[k] = k == 0 ? 0.0 : tau + 0.1 * (k - 1);
        u[k] = k == 0 ? 0.0 : 1.0;
    }
    CHECK_STATUS(eom_ss_simulate(ss, NT, t, u, NULL, y, NULL, NULL, 0), EOM_OK);
    for (int k = 0; k < NT; k++) {
        double v, r1 = ramp_closed(1.0 / tau, 0, 0, t[k], &v);
        double r2 = t[k] > tau ? ramp_closed(1.0 / tau, 0, 0, t[k] - tau, &v) : 0.0;
        /* ramp of slope 1/tau from rest, minus the same delayed by tau */
        CHECK_MSG(fabs(y[k] - (r1 - r2)) <= TOL / K_, "y(%g) = %.17g, want %.17g", t[k], y[k],
                  r1 - r2);
    }
    eom_ss_free(ss);
}

static void test_freqresp(void)
{
    eom_ss *ss = smd_descriptor();
    double w[4] = {0.0, 1.5, -7.0, 40.0}, G[8];
    CHECK_STATUS(eom_ss_freqresp(ss, 4, w, G, NULL, 0), EOM_OK);
    for (int k = 0; k < 4; k++) {
        double complex g = 1.0 / (K_ - M_ * w[k] * w[k] + I * C_ * w[k]);
        CHECK_CLOSE(G[2 * k], creal(g), 1e-12, 1e-14 * cabs(g));
        CHECK_CLOSE(G[2 * k + 1], cimag(g), 1e-12, 1e-14 * cabs(g));
    }
    /* an integrator at w = 0: exactly singular, NaN */
    double A = 0.0, B = 1.0, C = 1.0, wz = 0.0, Gz[2];
    eom_ss *integ = NULL;
    CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, &A, &B, &C, NULL, NULL, 0, NULL, &integ), EOM_OK);
    CHECK_STATUS(eom_ss_freqresp(integ, 1, &wz, Gz, NULL, 0), EOM_OK);
    CHECK(isnan(Gz[0]) && isnan(Gz[1]));
    eom_ss_free(integ);
    eom_ss_free(ss);
}

static void test_errors(void)
{
    eom_ss *ss = smd_explicit(), *d = (eom_ss *)1;
    char msg[256] = "";
    CHECK_STATUS(eom_ss_discretise(ss, 0.0, EOM_DISCRETE_ZOH, &d, msg, sizeof msg),
                 EOM_ERR_ARGUMENT);
    CHECK(d == NULL);
    CHECK_CONTAINS(msg, "dt");
    CHECK_STATUS(eom_ss_discretise(ss, NAN, EOM_DISCRETE_ZOH, &d, msg, sizeof msg),
                 EOM_ERR_ARGUMENT);
    CHECK_STATUS(eom_ss_discretise(ss, 0.1, (eom_discretisation)7, &d, msg, sizeof msg),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(msg, "method");
    CHECK_STATUS(eom_ss_discretise(NULL, 0.1, EOM_DISCRETE_ZOH, &d, msg, sizeof msg),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(msg, "ss is NULL");
    double t[3] = {0, 1, 1}, u[3] = {0, 0, 0}, y[6], x0[2] = {0, NAN};
    CHECK_STATUS(eom_ss_simulate(ss, 3, t, u, NULL, y, NULL, msg, sizeof msg), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(msg, "t[2]");
    t[2] = 2;
    u[1] = INFINITY;
    CHECK_STATUS(eom_ss_simulate(ss, 3, t, u, NULL, y, NULL, msg, sizeof msg),
                 EOM_ERR_NOT_FINITE);
    CHECK_CONTAINS(msg, "u[1]");
    u[1] = 0;
    CHECK_STATUS(eom_ss_simulate(ss, 3, t, u, x0, y, NULL, msg, sizeof msg), EOM_ERR_NOT_FINITE);
    CHECK_CONTAINS(msg, "x0[1]");
    CHECK_STATUS(eom_ss_simulate(ss, 0, t, u, NULL, y, NULL, msg, sizeof msg), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(msg, "nt");
    CHECK_STATUS(eom_ss_simulate(ss, 3, t, NULL, NULL, y, NULL, msg, sizeof msg),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(msg, "u is NULL");
    CHECK_STATUS(eom_ss_simulate(ss, 3, t, u, NULL, NULL, NULL, msg, sizeof msg),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(msg, "y is NULL");
    double w = NAN, G[4];
    CHECK_STATUS(eom_ss_freqresp(ss, 1, &w, G, msg, sizeof msg), EOM_ERR_NOT_FINITE);
    CHECK_CONTAINS(msg, "w[0]");
    /* index 2 (E nilpotent): no explicit form */
    double A2[4] = {1, 0, 0, 1}, E2[4] = {0, 0, 1, 0}, B2[2] = {1, 1}, C2[2] = {1, 0};
    eom_ss *ix2 = NULL;
    CHECK_STATUS(eom_ss_from_matrices(2, 1, 1, A2, B2, C2, NULL, E2, 0, NULL, &ix2), EOM_OK);
    CHECK_STATUS(eom_ss_discretise(ix2, 0.1, EOM_DISCRETE_ZOH, &d, msg, sizeof msg),
                 EOM_ERR_UNSUPPORTED);
    CHECK_CONTAINS(msg, "no explicit form");
    eom_ss_free(ix2);
    eom_ss_free(ss);
}

int main(void)
{
    test_zoh();
    test_zoh_short_steps();
    test_zoh_short_steps_triangular();
    test_tustin();
    test_simulate_ramp();
    test_simulate_descriptor();
    test_freqresp();
    test_errors();
    return test_summary("analysis_discrete");
}
