/* Systems at the edges of the double range, where a power-of-two factor
 * formed on its own leaves the range (the fuzzer found the first: a
 * one-state system whose A is subnormal hung in the unit-free scaling of
 * the minimal realisation, because 4^-k overflowed and made a NaN that
 * TB01ID's scaling loop never leaves):
 * - the minimal realisation and the transmission zeros of systems whose
 *   A is 2^-1065 (subnormal) or 2^600 times a unit one: the one-state
 *   system keeps its A and C B, and G = 1/(s + 2 sigma) + 1/(s + 3 sigma)
 *   has its zero at -2.5 sigma (closed form), as at sigma = 1;
 * - TB01ID's wrapper refuses a NaN (EOM_ERR_NUMERICAL) instead of looping;
 * - la_inverse_scaled refuses a row of subnormal norm and an inverse that
 *   overflows once unscaled, and inverts diag(1e-300, 1) exactly.
 * - the sweep: systems of 1, 2, 4 and 8 states (explicit, and descriptor
 *   with E = 2^ee 2 I), m, p in 0..2, whose A, B, C (and E) are scaled by
 *   2^e for e in {-1070, -1030, -1000, -600, 0, 600, 1000}, together and
 *   apart (B 2^e next to C 2^-e, A and E alike), plus a matrix whose
 *   entries span 2^-1000 .. 2^1000, through eom_analyse (every part),
 *   eom_ss_minimal, eom_ss_explicit, eom_ss_freqresp, eom_ss_simulate and
 *   eom_ss_discretise.  G(s) = g G0(s / rho) (rho, g powers of 2): with
 *   EOM_OK every output is finite (but the documented infinity of a time
 *   constant, of the sign of -1 / Re l, or of a wavelength beyond DBL_MAX), the eigenvalues are rho times
 *   the closed form (block-triangular A), the damping ratios the same,
 *   and the zeros / rho, the gain, the Hankel singular values, the step
 *   response, G(j rho w), y(t / rho) and the Markov parameters of the
 *   discrete system at dt / rho, all over g, are those of the unit system;
 *   where they are representable, the parts must succeed;
 * - the SLICOT wrappers and the exponential refuse NaN and infinity;
 * - the zero-order hold of a = -1e-320 at dt = 0.01 and 1e-4 (Bd = dt b),
 *   the gain 2 of a system whose A's 1-norm overflows (closed form), and
 *   the time constant -Inf of an unstable root 1e-320, and G(j w) of a
 *   pencil at 2^1000 at w = 3e-15 (closed form).
 * An alarm fails the test if any of it hangs again.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <unistd.h>

#include "analysis/internal.h"
#include "analysis/slicot.h"
#include "base/alloc.h"
#include "eom/eom_analysis.h"
#include "linalg/la.h"
#include "test_util.h"

static void one_state(double a)
{
    double b = 3.0, c = 0.5;
    eom_ss *ss = NULL, *mn = NULL;
    CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, &a, &b, &c, NULL, NULL, 0, NULL, &ss), EOM_OK);
    CHECK_STATUS(eom_ss_minimal(ss, 0.0, &mn), EOM_OK);
    if (mn) {
        int r = 0, k = 0;
        const double *A = eom_ss_matrix(mn, EOM_A, &r, &k);
        const double *B = eom_ss_matrix(mn, EOM_B, &r, &k);
        const double *C = eom_ss_matrix(mn, EOM_C, &r, &k);
        CHECK_MSG(eom_ss_dimension(mn, EOM_DIM_STATES) == 1, "a = %g", a);
        CHECK_MSG(A && A[0] == a, "a = %g: A = %g", a, A ? A[0] : NAN);
        CHECK_CLOSE(B[0] * C[0], b * c, 1e-15, 0.0);
    }
    eom_ss_free(mn);
    eom_ss_free(ss);
}

/* The one finite zero of 1/(s + 2 sigma) + 1/(s + 3 sigma): -2.5 sigma. */
static void two_poles_one_zero(double sigma)
{
    double A[4] = {-2.0 * sigma, 0.0, 0.0, -3.0 * sigma}, B[2] = {1.0, 1.0}, C[2] = {1.0, 1.0};
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(2, 1, 1, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = EOM_ANALYSE_MINIMAL | EOM_ANALYSE_ZEROS;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse(ss, &o, &an), EOM_OK);
    if (an) {
        CHECK_STATUS(eom_analysis_status(an, EOM_ANALYSE_ZEROS), EOM_OK);
        const double *z = eom_analysis_zeros(an);
        CHECK_MSG(eom_analysis_zero_count(an) == 1, "sigma = %g: %d zeros", sigma,
                  eom_analysis_zero_count(an));
        if (eom_analysis_zero_count(an) == 1) {
            /* the subnormal grid's spacing, 2^-1074, is the absolute floor */
            CHECK_CLOSE(z[0], -2.5 * sigma, 1e-12, 4 * DBL_TRUE_MIN);
            CHECK(z[1] == 0.0);
        }
    }
    eom_analysis_free(an);
    eom_ss_free(ss);
}

static void tb01id_refuses_nan(void)
{
    double A[4] = {1.0, NAN, 1.0, 1.0}, B[2] = {1.0, 1.0}, C[2] = {1.0, 1.0}, scale[2];
    CHECK_STATUS(eoma_tb01id("A", 2, 1, 1, A, B, C, 1, scale), EOM_ERR_NUMERICAL);
    double A2[4] = {1.0, 2.0, 3.0, 4.0}, B2[2] = {1.0, INFINITY};
    CHECK_STATUS(eoma_tb01id("A", 2, 1, 1, A2, B2, C, 1, scale), EOM_ERR_NUMERICAL);
    double C3[2] = {NAN, 1.0};
    CHECK_STATUS(eoma_tb01id("N", 2, 1, 1, A2, B, C3, 1, scale), EOM_ERR_NUMERICAL);
}

static void inverse_range(void)
{
    const eomi_allocator *al = eomi_default_allocator();
    double inv[4];
    double tiny_row[4] = {1e-310, 0.0, 0.0, 1.0};
    CHECK_STATUS(la_inverse_scaled(al, 2, tiny_row, 2, inv, 2), EOM_ERR_NUMERICAL);
    double small_row[4] = {1e-300, 0.0, 0.0, 1.0};
    CHECK_STATUS(la_inverse_scaled(al, 2, small_row, 2, inv, 2), EOM_OK);
    CHECK(inv[0] == 1.0 / 1e-300 && inv[1] == 0.0 && inv[2] == 0.0 && inv[3] == 1.0);
    /* rows of normal norm, condition 1e10: the inverse's first column is
     * about 1e10 2^1020, beyond DBL_MAX */
    double r = ldexp(1.0, -1020);
    double near_singular[4] = {r, 1.0, r * (1.0 + 1e-10), 1.0};
    CHECK_STATUS(la_inverse_scaled(al, 2, near_singular, 2, inv, 2), EOM_ERR_NUMERICAL);
    /* the same at unit scale is inverted */
    double unit[4] = {1.0, 1.0, 1.0 + 1e-10, 1.0};
    CHECK_STATUS(la_inverse_scaled(al, 2, unit, 2, inv, 2), EOM_OK);
    CHECK_CLOSE(inv[0] * unit[0] + inv[2] * unit[1], 1.0, 1e-5, 0.0);
}

/* ---- the wrappers on non-finite input ------------------------------------ */

/* On a NaN TB01PD loops for ever, AB13AD's Schur form prints through
 * XERBLA, TG01FD, AB08ND and MB05ND return garbage with INFO = 0, and the
 * Pade exponential squares an infinity: each wrapper refuses. */
static void wrappers_refuse_nonfinite(void)
{
    const eomi_allocator *al = eomi_default_allocator();
    double bad[2] = {NAN, INFINITY};
    for (int b = 0; b < 2; b++)
        for (int where = 0; where < 3; where++) {
            double A[4] = {-1.0, 2.0, -2.0, -1.0}, E[4] = {1.0, 0.0, 0.0, 1.0};
            double B[4] = {1.0, 0.5, 1.0, 1.0}, C[4] = {1.0, 0.25, 1.0, 1.0}, D[4] = {0};
            double Z[4], af[16], bf[16], hsv[2], F[4], H[4];
            int r, r22, nr, nu, ninf, ns;
            (where == 0 ? A : where == 1 ? B : C)[1] = bad[b];
            CHECK_STATUS(eoma_tg01fd(al, 2, 2, 2, A, E, B, C, Z, 0.0, &r, &r22), EOM_ERR_NUMERICAL);
            CHECK_STATUS(eoma_tb01pd(al, 2, 2, 2, A, B, 2, C, 2, 0.0, &nr), EOM_ERR_NUMERICAL);
            CHECK_STATUS(eoma_ab08nd(al, 2, 2, 2, A, B, C, D, 0.0, af, bf, &nu, &ninf),
                         EOM_ERR_NUMERICAL);
            CHECK_STATUS(eoma_ab13ad(al, 2, 2, 2, A, B, C, 0.0, hsv, &ns, NULL),
                         EOM_ERR_NUMERICAL);
            if (where == 0) {
                CHECK_STATUS(eoma_mb05nd(al, 2, 1.0, A, F, H), EOM_ERR_NUMERICAL);
                CHECK_STATUS(eoma_expm(al, 2, A, F), EOM_ERR_NUMERICAL);
            }
        }
}

/* ---- the sweep ------------------------------------------------------------ */

enum { NMAX = 8, NW = 3, NSIM = 3 };

/* n states, m inputs, p outputs; A0 2^ea, B0 2^eb, C0 2^ec and, for a
 * descriptor system, E = 2^ee 2 I (not the identity: the explicit form is
 * computed).  G(s) = g G0(s / rho) with rho = 2^re, g = 2^ge. */
typedef struct sys_case {
    int n, m, p, desc, ea, eb, ec, ee;
} sys_case;

static int rho_exp(const sys_case *c) { return c->ea - c->ee - c->desc; }
static int gain_exp(const sys_case *c) { return c->ec + c->eb - c->ea; }

static char case_name[160];

/* A0: 2 x 2 blocks [-k 2; -2 -k] (eigenvalues -k +- 2i, k = 1, 3, ...)
 * and a last -k when n is odd, coupled by 0.5 above the blocks, so that
 * its eigenvalues are those of the blocks.  B0, C0 small dyadic numbers:
 * every entry is exact at every scale. */
static int build(const sys_case *c, double *A, double *B, double *C, double *D, double *E)
{
    int n = c->n;
    memset(A, 0, sizeof(double) * NMAX * NMAX);
    memset(E, 0, sizeof(double) * NMAX * NMAX);
    for (int i = 0; i < n; i += 2) {
        A[i + i * n] = -(i + 1);
        if (i + 1 < n) {
            A[i + 1 + (i + 1) * n] = -(i + 1);
            A[i + (i + 1) * n] = 2.0;
            A[i + 1 + i * n] = -2.0;
        }
        if (i + 2 < n)
            A[i + (i + 2) * n] = 0.5;
    }
    for (int i = 0; i < n * n; i++)
        A[i] = ldexp(A[i], c->ea);
    for (int i = 0; i < n; i++)
        E[i + i * n] = c->desc ? ldexp(2.0, c->ee) : 1.0;
    for (int i = 0; i < n * c->m; i++)
        B[i] = ldexp(1.0 + 0.5 * (i % 3), c->eb);
    for (int i = 0; i < n * c->p; i++)
        C[i] = ldexp(1.0 - 0.25 * (i % 2), c->ec);
    for (int i = 0; i < c->m * c->p; i++)
        D[i] = 0.0;
    int fits = 1;
    for (int i = 0; i < n * n; i++)
        fits = fits && isfinite(A[i]) && isfinite(E[i]);
    for (int i = 0; i < n * c->m; i++)
        fits = fits && isfinite(B[i]) && B[i] != 0.0;
    for (int i = 0; i < n * c->p; i++)
        fits = fits && isfinite(C[i]) && C[i] != 0.0;
    return fits;
}

/* The eigenvalues of A0, sorted as eom_analysis_eigenvalues sorts them. */
static void closed_form_eigs(int n, double *l)
{
    for (int i = 0; i < n; i += 2) {
        l[2 * i] = -(i + 1);
        l[2 * i + 1] = i + 1 < n ? 2.0 : 0.0;
        if (i + 1 < n) {
            l[2 * i + 2] = -(i + 1);
            l[2 * i + 3] = -2.0;
        }
    }
    eoma_sort_complex(l, n);
}

/* The scale-free quantities of one system: each divided by the power of
 * 2 it scales with; st[] their statuses. */
typedef struct measured {
    int st_min, st_zero, st_gain, st_hsv, st_time, st_fr, st_sim, st_disc[2];
    int nz, nhsv, nt;
    double z[2 * NMAX], gain[4], hsv[NMAX], t[3], step[3 * 4];
    double fr[2 * 4 * NW], y[2 * NSIM];
    double disc[2][1 + 3 * 4];
} measured;

static const double w0[NW] = {0.5, 1.0, 3.0}, t0[NSIM] = {0.0, 0.5, 1.5};

/* x / 2^e, entry by entry, in place */
static void unscale(int len, double *x, int e)
{
    for (int i = 0; i < len; i++)
        x[i] = ldexp(x[i], -e);
}

static void check_eigen(const sys_case *c, const eom_analysis *an)
{
    int n = eom_analysis_eigen_count(an), re = rho_exp(c);
    CHECK_MSG(n == c->n, "%s: %d eigenvalues", case_name, n);
    const double *l = eom_analysis_eigenvalues(an);
    CHECK_MSG(la_all_finite(2 * (size_t)n, l), "%s: eigenvalues not finite", case_name);
    double exact[2 * NMAX];
    closed_form_eigs(c->n, exact);
    /* rho l0, exact data: the subnormal grid (2^-1074) is the floor */
    for (int i = 0; n == c->n && i < 2 * n; i++)
        CHECK_MSG(fabs(l[i] - ldexp(exact[i], re)) <=
                      1e-12 * ldexp(fabs(exact[i]) + 2.0, re) + 4 * DBL_TRUE_MIN,
                  "%s: eigenvalue %d: %.17g, closed form %.17g", case_name, i / 2, l[i],
                  ldexp(exact[i], re));
    const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
    const double *tc = eom_analysis_eigen_property(an, EOM_TIME_CONSTANT);
    const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
    const double *wl = eom_analysis_eigen_property(an, EOM_WAVELENGTH);
    for (int i = 0; i < n; i++) {
        /* the damping ratio is free of units: the same at every scale */
        double r = hypot(exact[2 * i], exact[2 * i + 1]);
        CHECK_MSG(fabs(zeta[i] + exact[2 * i] / r) <= 1e-12,
                  "%s: damping ratio %d: %.17g", case_name, i, zeta[i]);
        CHECK_MSG(isfinite(fn[i]) && isfinite(zeta[i]), "%s: property %d", case_name, i);
        /* an infinity only where 1 / |Re l| or 2 pi / |Im l| exceeds
         * DBL_MAX, of the sign of -1 / Re l */
        CHECK_MSG(isfinite(tc[i]) || fabs(l[2 * i]) < 1.0 / DBL_MAX, "%s: time constant %d",
                  case_name, i);
        CHECK_MSG(isfinite(tc[i]) || tc[i] == (l[2 * i] > 0.0 ? -INFINITY : INFINITY),
                  "%s: time constant %d = %g", case_name, i, tc[i]);
        CHECK_MSG(isfinite(wl[i]) || l[2 * i + 1] == 0.0 || fabs(l[2 * i + 1]) < 6.3 / DBL_MAX,
                  "%s: wavelength %d", case_name, i);
    }
}

/* every array a part with EOM_OK hands out is finite (the frequency
 * response of these systems has no pole on the axis) */
static void check_finite_parts(const eom_analysis *an)
{
    int r = 0, k = 0, nf = eom_analysis_freq_count(an), nt = eom_analysis_time_count(an);
    int pm = eom_analysis_dimension(an, EOM_DIM_INPUTS) * eom_analysis_dimension(an, EOM_DIM_OUTPUTS);
    const double *g = eom_analysis_gain(an, &r, &k);
    CHECK_MSG(la_all_finite(2 * (size_t)eom_analysis_zero_count(an), eom_analysis_zeros(an)),
              "%s: zeros", case_name);
    for (int i = 0; i < r * k; i++) /* +Inf: a channel with a pole at 0 */
        CHECK_MSG(!isnan(g[i]) && g[i] != -INFINITY, "%s: gain", case_name);
    CHECK_MSG(la_all_finite((size_t)eom_analysis_hsv_count(an), eom_analysis_hsv(an)), "%s: hsv",
              case_name);
    CHECK_MSG(la_all_finite((size_t)nf, eom_analysis_frequencies(an)) &&
                  la_all_finite(2 * (size_t)pm * nf, eom_analysis_freq_response(an)),
              "%s: frequency response", case_name);
    CHECK_MSG(la_all_finite((size_t)nt, eom_analysis_times(an)) &&
                  la_all_finite((size_t)pm * nt, eom_analysis_impulse(an)) &&
                  la_all_finite((size_t)pm * nt, eom_analysis_step(an)),
              "%s: time responses", case_name);
    const eom_ss *mn = eom_analysis_minimal(an);
    for (int w = EOM_A; mn && w <= EOM_E; w++) {
        const double *M = eom_ss_matrix(mn, w, &r, &k);
        CHECK_MSG(la_all_finite((size_t)r * k, M), "%s: minimal matrix %d", case_name, w);
    }
}

static void measure_analysis(const sys_case *c, const eom_ss *ss, measured *o)
{
    eom_analysis_options opt;
    eom_analysis_options_init(&opt);
    eom_analysis *an = NULL;
    int st = eom_analyse(ss, &opt, &an);
    /* eigenvalues are representable at every scale of the sweep */
    CHECK_MSG(st == EOM_OK, "%s: eom_analyse %d (%s)", case_name, st, eom_analysis_errmsg(an));
    if (st != EOM_OK) {
        eom_analysis_free(an);
        return;
    }
    check_eigen(c, an);
    check_finite_parts(an);
    int re = rho_exp(c), ge = gain_exp(c), m = c->m, p = c->p, r, k;
    o->st_min = eom_analysis_status(an, EOM_ANALYSE_MINIMAL);
    o->st_zero = eom_analysis_status(an, EOM_ANALYSE_ZEROS);
    o->st_gain = eom_analysis_status(an, EOM_ANALYSE_GAIN);
    o->st_hsv = eom_analysis_status(an, EOM_ANALYSE_HSV);
    o->st_time = eom_analysis_status(an, EOM_ANALYSE_TIME);
    o->nz = eom_analysis_zero_count(an);
    if (o->nz <= NMAX && o->st_zero == EOM_OK) {
        memcpy(o->z, eom_analysis_zeros(an), 2 * sizeof(double) * o->nz);
        unscale(2 * o->nz, o->z, re);
    }
    if (o->st_gain == EOM_OK) {
        memcpy(o->gain, eom_analysis_gain(an, &r, &k), sizeof(double) * m * p);
        unscale(m * p, o->gain, ge);
    }
    o->nhsv = eom_analysis_hsv_count(an);
    if (o->st_hsv == EOM_OK) {
        memcpy(o->hsv, eom_analysis_hsv(an), sizeof(double) * o->nhsv);
        unscale(o->nhsv, o->hsv, ge);
    }
    o->nt = eom_analysis_time_count(an);
    for (int q = 0; o->st_time == EOM_OK && q < 3 && o->nt > 1; q++) {
        int at = (o->nt - 1) * (q + 1) / 3;
        o->t[q] = ldexp(eom_analysis_times(an)[at], re);
        memcpy(o->step + q * m * p, eom_analysis_step(an) + (size_t)at * m * p,
               sizeof(double) * m * p);
        unscale(m * p, o->step + q * m * p, ge);
    }
    eom_analysis_free(an);
}

/* trace(Ad), Cd Bd, Cd Ad Bd and Dd of the discrete system: its transfer
 * function is that of the unit system's, times g (time scaled with dt). */
static void markov(const eom_ss *d, int ge, double *out)
{
    int n = 0, m = 0, p = 0, r;
    const double *A = eom_ss_matrix(d, EOM_A, &n, &r), *B = eom_ss_matrix(d, EOM_B, &r, &m);
    const double *C = eom_ss_matrix(d, EOM_C, &p, &r), *D = eom_ss_matrix(d, EOM_D, &r, &r);
    out[0] = 0.0;
    for (int i = 0; i < n; i++)
        out[0] += A[i + i * n];
    for (int j = 0; j < m; j++)
        for (int i = 0; i < p; i++) {
            double cb = 0.0, cab = 0.0;
            for (int l = 0; l < n; l++) {
                double ab = 0.0;
                for (int q = 0; q < n; q++)
                    ab += A[l + q * n] * B[q + j * n];
                cb += C[i + l * p] * B[l + j * n];
                cab += C[i + l * p] * ab;
            }
            out[1 + i + j * p] = ldexp(cb, -ge);
            out[1 + 4 + i + j * p] = ldexp(cab, -ge);
            if (!isfinite(cb) || !isfinite(cab)) /* g beyond the range: B C in it */
                out[1 + i + j * p] = out[1 + 4 + i + j * p] = NAN;
            out[1 + 8 + i + j * p] = ldexp(D[i + j * p], -ge);
        }
}

static void measure_calls(const sys_case *c, const eom_ss *ss, measured *o)
{
    int re = rho_exp(c), ge = gain_exp(c), m = c->m, p = c->p;
    char err[256];
    eom_ss *out = NULL;
    int st = eom_ss_minimal(ss, 0.0, &out);
    if (st == EOM_OK)
        CHECK_MSG(eoma_ss_finite(out), "%s: eom_ss_minimal not finite", case_name);
    eom_ss_free(out);
    out = NULL;
    if (eom_ss_explicit(ss, 0.0, &out) == EOM_OK)
        CHECK_MSG(eoma_ss_finite(out), "%s: eom_ss_explicit not finite", case_name);
    eom_ss_free(out);
    double w[NW];
    for (int k = 0; k < NW; k++)
        w[k] = ldexp(w0[k], re);
    o->st_fr = eom_ss_freqresp(ss, NW, w, o->fr, err, sizeof err);
    if (o->st_fr == EOM_OK) {
        CHECK_MSG(la_all_finite(2 * (size_t)p * m * NW, o->fr), "%s: G(jw)", case_name);
        unscale(2 * p * m * NW, o->fr, ge);
    }
    double t[NSIM], u[2 * NSIM], x[NMAX * NSIM];
    for (int k = 0; k < NSIM; k++)
        t[k] = ldexp(t0[k], -re);
    for (int k = 0; k < 2 * NSIM; k++)
        u[k] = 1.0;
    o->st_sim = isfinite(t[NSIM - 1]) && t[1] > 0.0
                    ? eom_ss_simulate(ss, NSIM, t, m ? u : NULL, NULL, o->y, x, err, sizeof err)
                    : EOM_ERR_ARGUMENT;
    if (o->st_sim == EOM_OK) {
        CHECK_MSG(la_all_finite((size_t)p * NSIM, o->y) && la_all_finite((size_t)c->n * NSIM, x),
                  "%s: simulated y", case_name);
        unscale(p * NSIM, o->y, ge);
    }
    double dt = ldexp(0.25, -re);
    for (int meth = 0; meth < 2; meth++) {
        out = NULL;
        o->st_disc[meth] = isfinite(dt) && dt > 0.0
                               ? eom_ss_discretise(ss, dt, meth, &out, err, sizeof err)
                               : EOM_ERR_ARGUMENT;
        if (o->st_disc[meth] == EOM_OK) {
            CHECK_MSG(eoma_ss_finite(out), "%s: discrete system %d not finite", case_name, meth);
            markov(out, ge, o->disc[meth]);
        }
        eom_ss_free(out);
    }
}

/* |x - ref| within rtol of ref's size plus the subnormal floor at the
 * scale 2^e of x */
static void check_same(const char *what, int len, const double *x, const double *ref, int e,
                       double rtol)
{
    double big = 0.0;
    for (int i = 0; i < len; i++)
        big = fmax(big, fabs(ref[i]));
    for (int i = 0; i < len; i++)
        CHECK_MSG(fabs(x[i] - ref[i]) <= rtol * big + ldexp(16 * DBL_TRUE_MIN, -e),
                  "%s: %s[%d] = %.17g, at unit scale %.17g", case_name, what, i, x[i], ref[i]);
}

static void compare(const sys_case *c, const measured *o, const measured *ref)
{
    int re = rho_exp(c), ge = gain_exp(c), pm = c->p * c->m;
    /* representable: the time scale, the gain and their product (B C of
     * a realisation) inside 2^-1000 .. 2^1000 */
    int fits = abs(re) <= 1000 && abs(ge) <= 1000 && abs(re + ge) <= 1000;
    if (fits) {
        CHECK_MSG(o->st_min == EOM_OK, "%s: minimal %d", case_name, o->st_min);
        CHECK_MSG(o->st_fr == EOM_OK, "%s: eom_ss_freqresp %d", case_name, o->st_fr);
        CHECK_MSG(o->st_sim == EOM_OK, "%s: eom_ss_simulate %d", case_name, o->st_sim);
        CHECK_MSG(o->st_disc[0] == EOM_OK && o->st_disc[1] == EOM_OK,
                  "%s: eom_ss_discretise %d %d", case_name, o->st_disc[0], o->st_disc[1]);
        CHECK_MSG(o->st_gain == EOM_OK, "%s: gain %d", case_name, o->st_gain);
        CHECK_MSG(o->st_zero == EOM_OK, "%s: zeros %d", case_name, o->st_zero);
        CHECK_MSG(o->st_time == EOM_OK, "%s: time responses %d", case_name, o->st_time);
        CHECK_MSG(o->st_hsv == EOM_OK, "%s: hsv %d", case_name, o->st_hsv);
    }
    if (o->st_zero == EOM_OK && ref->st_zero == EOM_OK) {
        CHECK_MSG(o->nz == ref->nz, "%s: %d zeros, %d at unit scale", case_name, o->nz, ref->nz);
        if (o->nz == ref->nz)
            check_same("zero", 2 * o->nz, o->z, ref->z, re, 1e-9);
    }
    /* the gain comes from the minimal realisation, whose A holds 2^re A0
     * on the subnormal grid below 2^-1022: relative spacing 2^(-1074-re) */
    if (o->st_gain == EOM_OK)
        check_same("gain", pm, o->gain, ref->gain, ge, fmax(1e-9, ldexp(64.0, -1074 - re)));
    /* the stable part's boundary follows the time scale (-sqrt(eps) of
     * the power of 2 nearest ||A||_1): compared at every rho */
    if (o->st_hsv == EOM_OK && abs(re) <= 1000 && abs(ge) <= 1000) {
        CHECK_MSG(o->nhsv == ref->nhsv, "%s: %d hsv", case_name, o->nhsv);
        if (o->nhsv == ref->nhsv)
            check_same("hsv", o->nhsv, o->hsv, ref->hsv, ge, 1e-9);
    }
    if (o->st_time == EOM_OK) {
        check_same("time", 3, o->t, ref->t, -re, 1e-12);
        check_same("step", 3 * pm, o->step, ref->step, ge, 1e-9);
    }
    if (o->st_fr == EOM_OK)
        check_same("G(j rho w)", 2 * pm * NW, o->fr, ref->fr, ge, 1e-9);
    if (o->st_sim == EOM_OK)
        check_same("y(t / rho)", c->p * NSIM, o->y, ref->y, ge, 1e-9);
    for (int meth = 0; meth < 2; meth++)
        if (o->st_disc[meth] == EOM_OK && !isnan(o->disc[meth][1])) {
            check_same("trace Ad", 1, o->disc[meth], ref->disc[meth], 0, 1e-9);
            check_same("Markov", 12, o->disc[meth] + 1, ref->disc[meth] + 1, ge, 1e-9);
        }
}

static void run_case(const sys_case *c, const measured *ref, measured *o)
{
    double A[NMAX * NMAX], B[2 * NMAX], C[2 * NMAX], D[4], E[NMAX * NMAX];
    snprintf(case_name, sizeof case_name, "n %d m %d p %d %s, A 2^%d B 2^%d C 2^%d E 2^%d", c->n,
             c->m, c->p, c->desc ? "descriptor" : "explicit", c->ea, c->eb, c->ec, c->ee);
    memset(o, 0, sizeof *o);
    if (!build(c, A, B, C, D, E))
        return; /* an entry itself beyond the double range */
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(c->n, c->m, c->p, A, B, C, D, c->desc ? E : NULL, 0, NULL,
                                      &ss),
                 EOM_OK);
    if (!ss)
        return;
    measure_analysis(c, ss, o);
    measure_calls(c, ss, o);
    if (ref)
        compare(c, o, ref);
    eom_ss_free(ss);
}

static void sweep(void)
{
    static const int dims[][3] = {{1, 1, 1}, {2, 1, 1}, {2, 0, 2}, {2, 2, 0}, {4, 2, 2}, {8, 1, 2}};
    static const int es[] = {-1070, -1030, -1000, -600, 0, 600, 1000};
    for (size_t d = 0; d < sizeof dims / sizeof dims[0]; d++)
        for (int desc = 0; desc < 2; desc++) {
            sys_case unit = {dims[d][0], dims[d][1], dims[d][2], desc, 0, 0, 0, 0};
            measured ref, o;
            run_case(&unit, NULL, &ref);
            for (size_t i = 0; i < sizeof es / sizeof es[0]; i++) {
                int e = es[i];
                sys_case uniform = unit, a_only = unit, io = unit, pencil = unit;
                uniform.ea = uniform.eb = e; /* G(s) = G0(s / 2^e) */
                a_only.ea = e;               /* and g = 2^-e */
                io.eb = e;                   /* B tiny, C huge, or the reverse */
                io.ec = -e;
                pencil.ea = pencil.ee = e; /* A and E of one scale: g = 2^-e */
                run_case(&uniform, &ref, &o);
                run_case(&a_only, &ref, &o);
                run_case(&io, &ref, &o);
                if (desc)
                    run_case(&pencil, &ref, &o);
            }
        }
}

/* ss (3 states, one input and output) analysed with the status st: its
 * n eigenvalues real and equal to exact (sorted) to rtol, every part and
 * call finite; ss is freed. */
static void check_real_roots(eom_ss *ss, int st, int n, const double *exact, double rtol)
{
    eom_analysis_options opt;
    eom_analysis_options_init(&opt);
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse(ss, &opt, &an), st);
    CHECK_MSG(eom_analysis_eigen_count(an) == n, "%s: %d eigenvalues", case_name,
              eom_analysis_eigen_count(an));
    const double *l = eom_analysis_eigenvalues(an);
    for (int i = 0; eom_analysis_eigen_count(an) == n && i < n; i++)
        CHECK_MSG(fabs(l[2 * i] - exact[i]) <= rtol * fabs(exact[i]) && l[2 * i + 1] == 0.0,
                  "%s: eigenvalue %d = %.17g, exact %.17g", case_name, i, l[2 * i], exact[i]);
    if (an)
        check_finite_parts(an);
    measured o;
    sys_case c = {3, 1, 1, !eom_ss_is_explicit(ss), 0, 0, 0, 0};
    measure_calls(&c, ss, &o);
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* A pencil of index 2 (no explicit form: eigenvalues from DGGEV): E =
 * diag(1, N) with N nilpotent, A = diag(-1, I) scaled by 2^ea, E by
 * 2^ee: its one finite eigenvalue is -2^(ea - ee); beyond the double
 * range (2^1070) the analysis fails with EOM_ERR_NUMERICAL. */
static void index_two_pencil(void)
{
    static const int es[][2] = {{-1070, 0}, {-1030, 0}, {-600, 0}, {0, 0},    {600, 0},
                                {1000, 0},  {0, -1000}, {0, -1070}, {0, 1000}, {-1000, -1000}};
    for (size_t t = 0; t < sizeof es / sizeof es[0]; t++) {
        int ea = es[t][0], ee = es[t][1];
        double A[9] = {-1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0}, E[9] = {1.0, 0, 0, 0, 0, 0, 0, 1.0, 0};
        double B[3] = {1.0, 0.5, 1.0}, C[3] = {1.0, 1.0, 0.5}, D[1] = {0.0};
        for (int i = 0; i < 9; i++) {
            A[i] = ldexp(A[i], ea);
            E[i] = ldexp(E[i], ee);
        }
        snprintf(case_name, sizeof case_name, "index 2, A 2^%d E 2^%d", ea, ee);
        eom_ss *ss = NULL;
        CHECK_STATUS(eom_ss_from_matrices(3, 1, 1, A, B, C, D, E, 0, NULL, &ss), EOM_OK);
        int beyond = ea - ee > DBL_MAX_EXP;
        double exact = -ldexp(1.0, ea - ee);
        if (ss)
            check_real_roots(ss, beyond ? EOM_ERR_NUMERICAL : EOM_OK, !beyond, &exact, 1e-14);
    }
}

/* Entries 2^-1000 next to 2^1000 in one matrix: the eigenvalues of the
 * triangular A are its diagonal; every output finite. */
static void mixed_entries(void)
{
    double A[9] = {-ldexp(1.0, -1000), 0.0, 0.0, 1.0, -1.0, 0.0, ldexp(1.0, 1000), 1.0,
                   -ldexp(1.0, 1000)};
    double B[3] = {1.0, ldexp(1.0, -1000), ldexp(1.0, 1000)}, C[3] = {1.0, 1.0, ldexp(1.0, -1000)};
    double exact[3] = {-ldexp(1.0, -1000), -1.0, -ldexp(1.0, 1000)}; /* by modulus */
    snprintf(case_name, sizeof case_name, "mixed 2^-1000 .. 2^1000");
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(3, 1, 1, A, B, C, NULL, NULL, 0, NULL, &ss), EOM_OK);
    if (ss)
        check_real_roots(ss, EOM_OK, 3, exact, 1e-12);
}

/* A one-state unstable root of subnormal size: -1 / Re l is -Inf (the
 * documented sign of the time constant), not +Inf. */
static void unstable_subnormal_root(void)
{
    double a = 1e-320, b = 1.0, c = 1.0;
    eom_ss *ss = NULL;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, &a, &b, &c, NULL, NULL, 0, NULL, &ss), EOM_OK);
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0; /* the eigenvalues alone */
    CHECK_STATUS(eom_analyse(ss, &o, &an), EOM_OK);
    if (an && eom_analysis_eigen_count(an) == 1) {
        const double *tc = eom_analysis_eigen_property(an, EOM_TIME_CONSTANT);
        CHECK_MSG(eom_analysis_eigenvalues(an)[0] == a && tc[0] == -INFINITY,
                  "unstable root %g: time constant %g", eom_analysis_eigenvalues(an)[0], tc[0]);
    }
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* Zero-order hold of x' = a x + b u with a = -1e-320 (not a power of 2)
 * at an ordinary step: Bd = (e^(a dt) - 1) / a b = dt b (1 + a dt / 2 ..)
 * and Ad = 1 to round-off.  MB05ND's rescaling must keep dt 2^k normal
 * (a subnormal step kept a few bits; below dt = 5e-4 it was 0). */
static void zoh_subnormal_a(double dt)
{
    double a = -1e-320, b = 3.0, c = 1.0;
    eom_ss *ss = NULL, *d = NULL;
    char err[256] = "";
    CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, &a, &b, &c, NULL, NULL, 0, NULL, &ss), EOM_OK);
    int st = ss ? eom_ss_discretise(ss, dt, EOM_DISCRETE_ZOH, &d, err, sizeof err) : -1;
    CHECK_MSG(st == EOM_OK, "ZOH of a = %g, dt = %g: %d (%s)", a, dt, st, err);
    if (d) {
        int r, k;
        const double *Ad = eom_ss_matrix(d, EOM_A, &r, &k), *Bd = eom_ss_matrix(d, EOM_B, &r, &k);
        CHECK_MSG(fabs(Bd[0] - dt * b) <= 1e-12 * dt * b && fabs(Ad[0] - 1.0) <= 1e-15,
                  "ZOH of a = %g, dt = %g: Ad = %.17g, Bd = %.17g, dt b = %.17g", a, dt, Ad[0],
                  Bd[0], dt * b);
    }
    eom_ss_free(d);
    eom_ss_free(ss);
}

/* A nonsingular A whose entries are near DBL_MAX (its 1-norm overflows):
 * x1' = -x x1 + x u, x2' = x x1 - x x2 / 2, y = x2 has the gain 2 at
 * rest (x1 = u, x2 = 2 x1; closed form), not +Inf (the condition test
 * on an infinite norm) nor 0 (the minimal realisation found no state). */
static void gain_near_dbl_max(void)
{
    double x = 0.75 * DBL_MAX;
    double A[4] = {-x, x, 0.0, -0.5 * x}, B[2] = {x, 0.0}, C[2] = {0.0, 1.0}, D[1] = {0.0};
    eom_ss *ss = NULL;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_ss_from_matrices(2, 1, 1, A, B, C, D, NULL, 0, NULL, &ss), EOM_OK);
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = EOM_ANALYSE_MINIMAL | EOM_ANALYSE_GAIN;
    CHECK_STATUS(eom_analyse(ss, &o, &an), EOM_OK);
    if (an) {
        int r = 0, k = 0;
        const double *g = eom_analysis_gain(an, &r, &k);
        int st = eom_analysis_status(an, EOM_ANALYSE_GAIN);
        CHECK_MSG(st == EOM_OK && r == 1 && k == 1 && g && fabs(g[0] - 2.0) <= 1e-12,
                  "gain near DBL_MAX: status %d, %g", st, g && r == 1 && k == 1 ? g[0] : NAN);
    }
    eom_analysis_free(an);
    eom_ss_free(ss);
}

/* G(j w) of 2^1000 / (j w 2^990 + 2^1000) = 1 / (1 + j w / 1024) at
 * w = 3e-15: the pencil is solved at 2^-1000 times its size, where
 * w 2^-1000 alone is subnormal (26 bits); (w E) 2^-1000 is exact. */
static void freq_small_w_large_pencil(void)
{
    double A = -ldexp(1.0, 1000), E = ldexp(1.0, 990), B = ldexp(1.0, 1000), C = 1.0;
    double w = 3e-15, G[2], r = w / 1024.0;
    char err[256] = "";
    eom_ss *ss = NULL;
    CHECK_STATUS(eom_ss_from_matrices(1, 1, 1, &A, &B, &C, NULL, &E, 0, NULL, &ss), EOM_OK);
    CHECK_STATUS(ss ? eom_ss_freqresp(ss, 1, &w, G, err, sizeof err) : -1, EOM_OK);
    CHECK_MSG(fabs(G[0] - 1.0 / (1.0 + r * r)) <= 1e-15 &&
                  fabs(G[1] + r / (1.0 + r * r)) <= 1e-12 * r,
              "G(j w) = %.17g %+.17gj, closed form %.17g", G[0], G[1], -r / (1.0 + r * r));
    eom_ss_free(ss);
}

int main(void)
{
    alarm(120); /* a hang is a failure, not a stalled suite */
    one_state(-1e-320);
    one_state(-DBL_TRUE_MIN);
    one_state(-1e-300);
    one_state(-1e300);
    two_poles_one_zero(1.0);
    two_poles_one_zero(ldexp(1.0, -1065));
    two_poles_one_zero(ldexp(1.0, 600));
    tb01id_refuses_nan();
    inverse_range();
    wrappers_refuse_nonfinite();
    sweep();
    mixed_entries();
    index_two_pencil();
    unstable_subnormal_root();
    zoh_subnormal_a(0.01);
    zoh_subnormal_a(1e-4);
    gain_near_dbl_max();
    freq_small_w_large_pencil();
    return test_summary("analysis_extremes");
}
