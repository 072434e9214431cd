/* libeom analysis: transmission zeros of the minimal realisation.
 *
 * The system is scaled first so that every decision below is invariant to
 * the units of the states, the inputs, the outputs and of time:
 *   1. TB01ID balances (A, B, C) by a diagonal state similarity;
 *   2. time: s = w0 s~ with w0 = 4^k nearest ||A||_1, so that A/w0,
 *      B/2^k, C/2^k have the zeros z/w0 (C (sI - A)^-1 B = C~ (s~I - A~)^-1 B~);
 *   3. every input column of [B; D] and every output row of [C D] to
 *      norm about 1 (the invariant zeros do not depend on either).
 * All factors are powers of 2: the scaling itself adds no round-off.
 * AB08ND then reduces the system pencil with rank decisions at round-off
 * (relative tolerance sqrt((n + p)(n + m)) eps), and the zeros are the
 * generalised eigenvalues of the regular pencil left (DGGEVX, with their
 * reciprocal condition numbers s).  A zero is kept only when it can be
 * told from an infinite one at the relative accuracy tol of the data (the
 * minimal realisation's tolerance): its chordal error bound
 * tol ||(Af, Bf)||_F / s is below its chordal distance to infinity
 * |beta| / |(alpha, beta)|.  A system whose C B is round-off (a position
 * sensor, a force input) otherwise shows a pair near sqrt(CA^2B / CB),
 * far beyond every pole.  docs/analysis.md,
 * "Transmission zeros".
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "analysis/internal.h"
#include "analysis/slicot.h"
#include "linalg/la.h"

/* The scaled copy of the system that AB08ND sees. */
typedef struct zsys {
    int n, m, p;
    double *A, *B, *C, *D; /* lda = ldb = n, ldc = ldd = max(1, p) */
    int k2;                /* time scale: the zeros are 2^k2 times those of the copy */
} zsys;

static int imax(int a, int b) { return a > b ? a : b; }

/* e with 2^e nearest 1/x in the logarithm (0 for 0 or a non-finite x):
 * an exponent, not a factor, since 1/x of a subnormal x can overflow. */
static int pow2_inverse_exponent(double x)
{
    if (!(x > 0.0) || !isfinite(x))
        return 0;
    return -(int)lround(log2(x));
}

/* A / 4^k, B / 2^k, C / 2^k with 4^k nearest ||A||_1; returns k.  A
 * norm that overflows (entries near DBL_MAX) is taken on A 2^-64 (exact):
 * left unscaled, such an A made TB01PD find no state at all. */
static int scale_time(int n, int m, int p, double *A, double *B, double *C, int ldc)
{
    double l2 = eoma_norm1_log2(n, A);
    int k = isfinite(l2) ? (int)lround(l2 / 2.0) : 0;
    /* entry by entry (la_ldexp): 4^-k of a subnormal ||A||_1 overflows */
    la_ldexp(n, n, A, n, -2 * k);
    la_ldexp(p, n, C, ldc, -k);
    la_ldexp(n, m, B, n, -k);
    return k;
}

/* Input columns of [B; D] and output rows of [C D] to norm about 1; the
 * exponents of the factors applied add to ein (m) and eout (p). */
static void scale_inputs_outputs(int n, int m, int p, double *B, double *C, int ldc, double *D,
                                 double *ein, double *eout)
{
    for (int j = 0; j < m; j++) {
        double *d = D ? D + (size_t)j * p : NULL;
        int e = pow2_inverse_exponent(la_norm_pair(n, B + (size_t)j * n, 1, p, d, 1));
        la_ldexp(n, 1, B + (size_t)j * n, n, e);
        la_ldexp(p, 1, d, p, e);
        ein[j] += e;
    }
    for (int i = 0; i < p; i++) {
        double *d = D ? D + i : NULL;
        int e = pow2_inverse_exponent(la_norm_pair(n, C + i, (size_t)ldc, m, d, (size_t)p));
        la_ldexp(1, n, C + i, ldc, e);
        la_ldexp(1, m, d, p, e);
        eout[i] += e;
    }
}

int eoma_scale_unitless(const eomi_allocator *al, int n, int m, int p, double *A, double *B,
                        double *C, int ldc, double *D, double *ein, double *eout, int *k)
{
    for (int j = 0; j < m; j++)
        ein[j] = 0.0;
    for (int i = 0; i < p; i++)
        eout[i] = 0.0;
    *k = 0;
    if (n == 0)
        return EOM_OK;
    double *dscale = eomi_dalloc(al, (size_t)n);
    if (!dscale)
        return EOM_ERR_NOMEM;
    /* A alone first: the norms of B and C still carry the units of the
     * inputs and outputs, which must not steer the state scaling */
    int st = eoma_tb01id("N", n, m, p, A, B, C, ldc, dscale);
    if (!st) {
        *k = scale_time(n, m, p, A, B, C, ldc);
        scale_inputs_outputs(n, m, p, B, C, ldc, D, ein, eout);
        /* B and C 2^-k can leave the double range when their scales and
         * A's span more than it (the check of eoma_tb01id refuses that) */
        st = eoma_tb01id("A", n, m, p, A, B, C, ldc, dscale);
    }
    if (!st)
        scale_inputs_outputs(n, m, p, B, C, ldc, D, ein, eout);
    eomi_free(al, dscale);
    return st;
}

/* Scaled copy of mn into buf (n n + n m + p n + p m doubles); fio gets
 * the m + p exponents of the factors (not needed after). */
static int scale_system(const eomi_allocator *al, const eom_ss *mn, double *buf, double *fio,
                        zsys *s)
{
    int n = mn->n, m = mn->m, p = mn->p, k = 0;
    *s = (zsys){n, m, p, buf, buf + (size_t)n * n, NULL, NULL, 0};
    s->C = s->B + (size_t)n * m;
    s->D = s->C + (size_t)p * n;
    memcpy(s->A, mn->A, (size_t)n * n * sizeof *s->A);
    memcpy(s->B, mn->B, (size_t)n * m * sizeof *s->B);
    memcpy(s->C, mn->C, (size_t)p * n * sizeof *s->C);
    memcpy(s->D, mn->D, (size_t)p * m * sizeof *s->D);
    int st = eoma_scale_unitless(al, n, m, p, s->A, s->B, s->C, p, s->D, fio, fio + m, &k);
    s->k2 = 2 * k;
    return st;
}

/* DGGEVX of the nu x nu pencil (af, bf): eigenvalues (ar, ai, be) and
 * their reciprocal condition numbers rc; workspace from al. */
static int pencil_eigen(const eomi_allocator *al, int nu, double *af, int ldaf, double *bf,
                        int ldbf, double *ar, double *ai, double *be, double *rc, double *norm)
{
    size_t nn = (size_t)nu * nu;
    double *w = eomi_dalloc(al, 2 * nn + 3 * (size_t)nu);
    lapack_int *iwork = eomi_alloc(al, (size_t)(nu + 6) * sizeof *iwork);
    lapack_logical *bwork = eomi_alloc(al, (size_t)nu * sizeof *bwork);
    double *work = NULL, query = 0.0, abnrm = 0.0, bbnrm = 0.0;
    lapack_int ilo, ihi, lw;
    int status = EOM_ERR_NOMEM;
    if (!w || !iwork || !bwork)
        goto done;
    double *vl = w, *vr = vl + nn, *ls = vr + nn, *rs = ls + nu, *rv = rs + nu;
    status = EOM_ERR_NUMERICAL;
    if (LAPACKE_dggevx_work(LAPACK_COL_MAJOR, 'N', 'V', 'V', 'E', nu, af, ldaf, bf, ldbf, ar, ai,
                            be, vl, nu, vr, nu, &ilo, &ihi, ls, rs, &abnrm, &bbnrm, rc, rv,
                            &query, -1, iwork, bwork) != 0)
        goto done;
    work = eoma_work(al, query, &lw);
    status = EOM_ERR_NOMEM;
    if (!work)
        goto done;
    status = LAPACKE_dggevx_work(LAPACK_COL_MAJOR, 'N', 'V', 'V', 'E', nu, af, ldaf, bf, ldbf, ar,
                                 ai, be, vl, nu, vr, nu, &ilo, &ihi, ls, rs, &abnrm, &bbnrm, rc,
                                 rv, work, lw, iwork, bwork)
                 ? EOM_ERR_NUMERICAL
                 : EOM_OK;
    *norm = hypot(abnrm, bbnrm);
done:
    eomi_free(al, w);
    eomi_free(al, iwork);
    eomi_free(al, bwork);
    eomi_free(al, work);
    return status;
}

/* Can eigenvalue i (alpha / beta) be told from infinity, with the chordal
 * error bound tol norm / rc? */
static int well_determined(double ar, double ai, double be, double rc, double tol, double norm)
{
    double chord_inf = fabs(be) / hypot(hypot(ar, ai), be);
    return rc > 0.0 && isfinite(chord_inf) && tol * norm < chord_inf * rc;
}

/* The kept zeros of the reduced pencil into z (unscaled by 2^k2), complex
 * pairs exactly conjugate and kept or dropped together. */
static int select_zeros(int nu, const double *ar, const double *ai, const double *be,
                        const double *rc, double tol, double norm, int k2, double *z)
{
    int k = 0;
    for (int i = 0; i < nu; i++) {
        int pair = ai[i] > 0.0 && i + 1 < nu;
        int ok = well_determined(ar[i], ai[i], be[i], rc[i], tol, norm);
        if (pair)
            ok = ok && well_determined(ar[i + 1], ai[i + 1], be[i + 1], rc[i + 1], tol, norm);
        if (ok) {
            z[2 * k] = ldexp(ar[i] / be[i], k2);
            z[2 * k + 1] = ldexp(ai[i] / be[i], k2);
            k++;
            if (pair) {
                z[2 * k] = z[2 * k - 2];
                z[2 * k + 1] = -z[2 * k - 1];
                k++;
            }
        }
        i += pair;
    }
    return k;
}

int eoma_zeros(const eomi_allocator *al, const eom_ss *mn, double tol, double **z, int *nz,
               int *ninf, int *ndropped)
{
    int n = mn->n, m = mn->m, p = mn->p;
    *z = NULL;
    *nz = *ninf = *ndropped = 0;
    if (m == 0 || p == 0 || n == 0) {
        *z = eomi_dalloc(al, 0);
        return *z ? EOM_OK : EOM_ERR_NOMEM;
    }
    int ldaf = n + m, ldbf = n + p, nu = 0;
    size_t nsys = (size_t)n * n + (size_t)n * m + (size_t)p * n + (size_t)p * m;
    size_t npen = (size_t)ldaf * (n + imax(m, p)) + (size_t)ldbf * (n + m);
    double *buf = eomi_dalloc(al, nsys + npen + 5 * (size_t)n + (size_t)(m + p) + 2);
    int status = EOM_ERR_NOMEM;
    if (!buf)
        goto done;
    double *af = buf + nsys, *bf = af + (size_t)ldaf * (n + imax(m, p));
    double *ar = bf + (size_t)ldbf * (n + m), *ai = ar + n, *be = ai + n, *rc = be + n;
    zsys s;
    double norm = 0.0;
    /* rank decisions at round-off (SLICOT's own default, stated): a larger
     * one would move the finite zeros by as much; what round-off leaves
     * finite but indistinguishable from infinity the test below drops */
    double rank_tol = sqrt((double)(n + p) * (n + m)) * DBL_EPSILON;
    status = scale_system(al, mn, buf, rc + n, &s);
    if (!status)
        status = eoma_ab08nd(al, n, m, p, s.A, s.B, s.C, s.D, rank_tol, af, bf,
                             &nu, ninf);
    if (!status && nu > 0)
        status = pencil_eigen(al, nu, af, ldaf, bf, ldbf, ar, ai, be, rc, &norm);
    if (status)
        goto done;
    status = EOM_ERR_NOMEM;
    *z = eomi_dalloc(al, 2 * (size_t)nu + 1);
    if (!*z)
        goto done;
    *nz = select_zeros(nu, ar, ai, be, rc, tol, norm, s.k2, *z);
    *ndropped = nu - *nz;
    eoma_sort_complex(*z, *nz);
    status = EOM_OK;
done:
    eomi_free(al, buf);
    if (status) {
        eomi_free(al, *z);
        *z = NULL;
        *nz = *ninf = *ndropped = 0;
    }
    return status;
}
