/* libeom analysis: discretisation (zero-order hold, Tustin), simulation
 * with a first-order-hold input, and the frequency response at given
 * angular frequencies (eom_analysis.h; docs/analysis.md, "Discretisation
 * and simulation").
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <string.h>

#include <cblas.h>
#include <lapacke.h>

#include "analysis/internal.h"
#include "analysis/slicot.h"
#include "base/text.h"
#include "linalg/la.h"

/* The message of a failure into errbuf (when given); returns status. */
static int fail(char *errbuf, size_t errsize, int status, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int fail(char *errbuf, size_t errsize, int status, const char *fmt, ...)
{
    if (errbuf && errsize > 0) {
        va_list ap;
        va_start(ap, fmt);
        eomb_vsnprintf(errbuf, errsize, fmt, ap);
        va_end(ap);
    }
    return status;
}

/* An owned explicit copy of ss (with its names and PHI): the matrices of
 * the result are overwritten by the callers. */
static int explicit_copy(const eom_ss *ss, const char *fn, eom_ss **ex, char *errbuf,
                         size_t errsize)
{
    int status = eom_ss_explicit(ss, 0.0, ex);
    if (status == EOM_ERR_UNSUPPORTED)
        return fail(errbuf, errsize, status,
                    "%s: ss has no explicit form (E singular and the algebraic states not "
                    "determined: index above 1)", fn);
    if (status)
        return fail(errbuf, errsize, status, "%s: the explicit form of ss failed (%s)", fn,
                    eom_strerror(status));
    return EOM_OK;
}

/* ---- discretisation ------------------------------------------------------ */

/* Ad = exp(A dt), Bd = int_0^dt exp(A s) ds B. */
static int zoh(eom_ss *d, double dt)
{
    const eomi_allocator *al = &d->alloc;
    int n = d->n, m = d->m;
    size_t nn = (size_t)n * n;
    double *w = eomi_dalloc(al, 2 * nn + 1);
    if (!w)
        return EOM_ERR_NOMEM;
    double *F = w, *H = w + nn;
    int status = eoma_mb05nd(al, n, dt, d->A, F, H);
    if (!status) {
        memcpy(d->A, F, nn * sizeof *F);
        if (n > 0 && m > 0)
            la_copy(n, m, d->B, n, w, n); /* B into the room of F */
        if (n > 0 && m > 0)
            la_gemm('N', 'N', n, m, n, 1.0, H, n, w, n, 0.0, d->B, n);
    }
    eomi_free(al, w);
    return status;
}

/* The bilinear rule with scipy.signal.cont2discrete's convention
 * (alpha = 1/2): with M = I - A dt/2, Ad = M^-1 (I + A dt/2),
 * Bd = M^-1 B dt, Cd = C M^-1, Dd = D + C Bd / 2.  M is singular when
 * 2/dt is an eigenvalue of A. */
static int tustin(eom_ss *d, double dt)
{
    const eomi_allocator *al = &d->alloc;
    int n = d->n, m = d->m, p = d->p;
    if (n == 0)
        return EOM_OK;
    size_t nn = (size_t)n * n;
    double *M = eomi_dalloc(al, nn + (size_t)p * n);
    lapack_int *piv = eomi_alloc(al, (size_t)n * sizeof *piv);
    if (!M || !piv) {
        eomi_free(al, M);
        eomi_free(al, piv);
        return EOM_ERR_NOMEM;
    }
    double *Ct = M + nn;
    for (size_t i = 0; i < nn; i++) {
        M[i] = -0.5 * dt * d->A[i];
        d->A[i] *= 0.5 * dt;
    }
    for (int i = 0; i < n; i++) {
        M[i + (size_t)i * n] += 1.0;
        d->A[i + (size_t)i * n] += 1.0;
    }
    for (size_t i = 0; i < (size_t)n * m; i++)
        d->B[i] *= dt;
    for (int i = 0; i < p; i++) /* C^T, n x p */
        for (int j = 0; j < n; j++)
            Ct[j + (size_t)i * n] = d->C[i + (size_t)j * p];
    int status = EOM_ERR_NUMERICAL;
    if (LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, M, n, piv) == 0 &&
        LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, n, M, n, piv, d->A, n) == 0 &&
        (m == 0 || LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, m, M, n, piv, d->B, n) == 0)) {
        if (p > 0 && m > 0) /* with the C of the continuous system */
            la_gemm('N', 'N', p, m, n, 0.5, d->C, p, d->B, n, 1.0, d->D, p);
        if (p == 0 || LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'T', n, p, M, n, piv, Ct, n) == 0)
            status = EOM_OK;
        for (int i = 0; i < p && !status; i++)
            for (int j = 0; j < n; j++)
                d->C[i + (size_t)j * p] = Ct[j + (size_t)i * n];
    }
    eomi_free(al, M);
    eomi_free(al, piv);
    return status;
}

int eom_ss_discretise(const eom_ss *ss, double dt, eom_discretisation method, eom_ss **out,
                      char *errbuf, size_t errsize)
{
    static const char fn[] = "eom_ss_discretise";
    if (out)
        *out = NULL;
    if (!ss || !out)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: %s is NULL", fn, ss ? "out" : "ss");
    if (!(isfinite(dt) && dt > 0.0))
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: dt = %g is not a positive finite "
                    "number", fn, dt);
    if (method != EOM_DISCRETE_ZOH && method != EOM_DISCRETE_TUSTIN)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: method %d is neither "
                    "EOM_DISCRETE_ZOH nor EOM_DISCRETE_TUSTIN", fn, (int)method);
    eom_ss *d = NULL;
    int status = explicit_copy(ss, fn, &d, errbuf, errsize);
    if (status)
        return status;
    status = method == EOM_DISCRETE_ZOH ? zoh(d, dt) : tustin(d, dt);
    if (!status && !eoma_ss_finite(d)) {
        eom_ss_free(d);
        return fail(errbuf, errsize, EOM_ERR_NUMERICAL, "%s: the discrete system (dt = %g) "
                    "leaves the double range", fn, dt);
    }
    if (status) {
        eom_ss_free(d);
        if (status == EOM_ERR_NOMEM)
            return fail(errbuf, errsize, status, "%s: out of memory", fn);
        return fail(errbuf, errsize, status, method == EOM_DISCRETE_ZOH
                    ? "%s: the matrix exponential of A dt failed (dt = %g too large for A)"
                    : "%s: I - A dt/2 is singular (2/dt, dt = %g, is an eigenvalue of A)",
                    fn, dt);
    }
    *out = d;
    return EOM_OK;
}

/* ---- simulation ---------------------------------------------------------- */

/* The first-order-hold step of length h: exp of the augmented matrix
 * [A B 0; 0 0 I/h; 0 0 0] h, as scipy.signal.lsim builds it.  From it,
 * x(t + h) = P x + (G1 - G2) u0 + G2 u1 with P its n x n leading block
 * and G1, G2 its blocks at columns n and n + m of the first n rows. */
typedef struct foh_step {
    int n, m, na;     /* na = n + 2 m */
    double h;         /* the step these matrices are for (0: none yet) */
    double *Ma, *Fa;  /* na x na */
} foh_step;

static int foh_build(const eomi_allocator *al, const eom_ss *ex, foh_step *s, double h)
{
    int n = s->n, m = s->m, na = s->na;
    memset(s->Ma, 0, (size_t)na * na * sizeof *s->Ma);
    la_copy(n, n, ex->A, n, s->Ma, na);
    /* B 2^-j when B h dwarfs A h (eoma_input_block_exponent); G1 and G2
     * come back 2^-j times theirs */
    int jb = eoma_input_block_exponent(la_maxabs(n, n, ex->A, n) * h,
                                       la_maxabs(n, m, ex->B, n) * h);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++)
            s->Ma[i + (size_t)(n + j) * na] = ldexp(ex->B[i + (size_t)j * n], -jb);
    for (int i = 0; i < m; i++)
        s->Ma[(n + i) + (size_t)(n + m + i) * na] = 1.0 / h;
    s->h = h;
    int status = eoma_mb05nd(al, na, h, s->Ma, s->Fa, NULL);
    if (!status)
        la_ldexp(n, na - n, s->Fa + (size_t)n * na, na, jb);
    return status;
}

/* x1 = P x0 + (G1 - G2) u0 + G2 u1 */
static void foh_apply(const foh_step *s, const double *x0, const double *u0, const double *u1,
                      double *x1)
{
    int n = s->n, m = s->m, na = s->na;
    const double *G1 = s->Fa + (size_t)n * na, *G2 = s->Fa + (size_t)(n + m) * na;
    cblas_dgemv(CblasColMajor, CblasNoTrans, n, n, 1.0, s->Fa, na, x0, 1, 0.0, x1, 1);
    if (m == 0)
        return;
    cblas_dgemv(CblasColMajor, CblasNoTrans, n, m, 1.0, G1, na, u0, 1, 1.0, x1, 1);
    cblas_dgemv(CblasColMajor, CblasNoTrans, n, m, -1.0, G2, na, u0, 1, 1.0, x1, 1);
    cblas_dgemv(CblasColMajor, CblasNoTrans, n, m, 1.0, G2, na, u1, 1, 1.0, x1, 1);
}

/* y = C x + D u */
static void output(const eom_ss *ex, const double *xk, const double *uk, double *yk)
{
    int n = ex->n, m = ex->m, p = ex->p;
    if (p == 0)
        return;
    memset(yk, 0, (size_t)p * sizeof *yk);
    if (n > 0)
        cblas_dgemv(CblasColMajor, CblasNoTrans, p, n, 1.0, ex->C, p, xk, 1, 0.0, yk, 1);
    if (m > 0)
        cblas_dgemv(CblasColMajor, CblasNoTrans, p, m, 1.0, ex->D, p, uk, 1, 1.0, yk, 1);
}

/* Steps within round-off of t of the last one reuse its exponential: a
 * uniform grid t0 + k h gives differences that vary in their last bits,
 * and the difference of two times is only known to eps |t|. */
static int same_step(double h, double hprev, double ta, double tb)
{
    double scale = fmax(fabs(ta), fabs(tb));
    return hprev > 0.0 && fabs(h - hprev) <= 4.0 * DBL_EPSILON * scale;
}

static int check_times(int nt, const double *t, char *errbuf, size_t errsize)
{
    static const char fn[] = "eom_ss_simulate";
    if (nt < 1)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: nt = %d (at least 1 time)", fn, nt);
    if (!t)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: t is NULL", fn);
    for (int k = 0; k < nt; k++) {
        if (!isfinite(t[k]))
            return fail(errbuf, errsize, EOM_ERR_NOT_FINITE, "%s: t[%d] is not finite", fn, k);
        if (k > 0 && !(t[k] > t[k - 1]))
            return fail(errbuf, errsize, EOM_ERR_ARGUMENT,
                        "%s: t[%d] = %.17g is not after t[%d] = %.17g (times must increase)",
                        fn, k, t[k], k - 1, t[k - 1]);
    }
    return EOM_OK;
}

static int check_samples(const char *what, int rows, int nt, const double *v, int required,
                         char *errbuf, size_t errsize)
{
    static const char fn[] = "eom_ss_simulate";
    size_t count = (size_t)rows * nt;
    if (!v && count > 0 && required)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: %s is NULL (%d x %d values needed)",
                    fn, what, rows, nt);
    for (size_t i = 0; v && i < count; i++)
        if (!isfinite(v[i]))
            return fail(errbuf, errsize, EOM_ERR_NOT_FINITE,
                        "%s: %s[%zu] (row %d, sample %d) is not finite", fn, what, i,
                        (int)(i % (size_t)rows), (int)(i / (size_t)rows));
    return EOM_OK;
}

static int simulate(const eom_ss *ex, int nt, const double *t, const double *u, double *xs,
                    double *y)
{
    const eomi_allocator *al = &ex->alloc;
    int n = ex->n, m = ex->m, p = ex->p;
    foh_step s = {n, m, n + 2 * m, 0.0, NULL, NULL};
    size_t na2 = (size_t)s.na * s.na;
    s.Ma = eomi_dalloc(al, 2 * na2 + 1);
    if (!s.Ma)
        return EOM_ERR_NOMEM;
    s.Fa = s.Ma + na2;
    int status = EOM_OK;
    output(ex, xs, u, y);
    for (int k = 0; k + 1 < nt && !status; k++) {
        double h = t[k + 1] - t[k];
        if (!same_step(h, s.h, t[k], t[k + 1]))
            status = foh_build(al, ex, &s, h);
        if (status)
            break;
        const double *u0 = u ? u + (size_t)k * m : NULL, *u1 = u ? u0 + m : NULL;
        double *x0 = xs + (size_t)k * n, *x1 = x0 + n;
        if (n > 0)
            foh_apply(&s, x0, u0, u1, x1);
        output(ex, x1, u1, y + (size_t)(k + 1) * p);
    }
    eomi_free(al, s.Ma);
    return status;
}

int eom_ss_simulate(const eom_ss *ss, int nt, const double *t, const double *u,
                    const double *x0, double *y, double *x, char *errbuf, size_t errsize)
{
    static const char fn[] = "eom_ss_simulate";
    if (!ss)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: ss is NULL", fn);
    int status = check_times(nt, t, errbuf, errsize);
    if (!status)
        status = check_samples("u", ss->m, nt, u, 1, errbuf, errsize);
    if (status)
        return status;
    if (!y && ss->p > 0)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: y is NULL (%d x %d values)", fn,
                    ss->p, nt);
    eom_ss *ex = NULL;
    if ((status = explicit_copy(ss, fn, &ex, errbuf, errsize)))
        return status;
    int n = ex->n;
    status = check_samples("x0", n, 1, x0, 0, errbuf, errsize);
    /* the states go into x, or into room of our own when x is NULL */
    double *xs = x ? x : eomi_dalloc(&ex->alloc, (size_t)n * nt + 1);
    if (!status && !xs)
        status = fail(errbuf, errsize, EOM_ERR_NOMEM, "%s: out of memory", fn);
    if (!status) {
        if (x0)
            memcpy(xs, x0, (size_t)n * sizeof *xs);
        else
            memset(xs, 0, (size_t)n * sizeof *xs);
        status = simulate(ex, nt, t, u, xs, y);
        if (!status && !(la_all_finite((size_t)n * nt, xs) &&
                         la_all_finite((size_t)ex->p * nt, y)))
            status = fail(errbuf, errsize, EOM_ERR_NUMERICAL, "%s: the response leaves the "
                          "double range", fn);
        else if (status)
            fail(errbuf, errsize, status, status == EOM_ERR_NOMEM ? "%s: out of memory"
                 : "%s: the matrix exponential of a step failed (a step too large for A)", fn);
    }
    if (!x)
        eomi_free(&ex->alloc, xs);
    eom_ss_free(ex);
    return status;
}

/* ---- frequency response -------------------------------------------------- */

/* X = (j w E - A)^-1 B by ZGESV, G = C X + D; NaN (both parts) where
 * the pencil is exactly singular; EOM_ERR_NUMERICAL when G overflows.
 * Shared with the analysis's frequency response of a system without an
 * explicit form (analysis.c). */
int eoma_freq_point(const eom_ss *ss, double w, lapack_complex_double *M,
                    lapack_complex_double *X, lapack_int *piv, double *G)
{
    int n = ss->n, m = ss->m, p = ss->p;
    /* j w E - A far from unit size (w E can overflow where G does not) is
     * solved as 2^-k (j w E - A) X = 2^-k B: exact, the range rule */
    double e = la_maxabs(n, n, ss->E, n), we = fabs(w) * e, a = la_maxabs(n, n, ss->A, n);
    double small = eoma_min_nonzero(n, m, ss->B, n, eoma_min_nonzero(n, n, ss->A, n, INFINITY));
    if (w != 0.0)
        small = fmin(small, fabs(w) * eoma_min_nonzero(n, n, ss->E, n, INFINITY));
    /* w E itself overflowing: its exponent (small entries may then flush) */
    int s = isinf(we) ? ilogb(w) + ilogb(e) : eoma_range_exponent(we > a ? we : a, small);
    /* (w E) 2^-s where w E is finite: w 2^-s times E underflowed to 0 for
     * a large s (the same bits at s = 0) */
    double ws = ldexp(w, -s);
    for (size_t i = 0; i < (size_t)n * n; i++) {
        double wei = w * ss->E[i];
        M[i] = lapack_make_complex_double(-ldexp(ss->A[i], -s),
                                          isfinite(wei) ? ldexp(wei, -s) : ws * ss->E[i]);
    }
    for (size_t i = 0; i < (size_t)n * m; i++)
        X[i] = lapack_make_complex_double(ldexp(ss->B[i], -s), 0.0);
    int singular = n > 0 && LAPACKE_zgesv_work(LAPACK_COL_MAJOR, n, m, M, n, piv, X, n) != 0;
    for (int j = 0; j < m; j++)
        for (int i = 0; i < p; i++) {
            double complex g = ss->D[i + (size_t)j * p];
            for (int k = 0; k < n && !singular; k++)
                g += ss->C[i + (size_t)k * p] * X[k + (size_t)j * n];
            G[2 * (i + (size_t)j * p)] = singular ? NAN : creal(g);
            G[2 * (i + (size_t)j * p) + 1] = singular ? NAN : cimag(g);
        }
    /* NaN throughout marks the singular pencil; any other value that is
     * not finite overflowed */
    return singular || la_all_finite(2 * (size_t)p * m, G) ? EOM_OK : EOM_ERR_NUMERICAL;
}

int eom_ss_freqresp(const eom_ss *ss, int nw, const double *w, double *G, char *errbuf,
                    size_t errsize)
{
    static const char fn[] = "eom_ss_freqresp";
    if (!ss)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: ss is NULL", fn);
    if (nw < 0)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: nw = %d is negative", fn, nw);
    if (nw > 0 && !w)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: w is NULL", fn);
    for (int k = 0; k < nw; k++)
        if (!isfinite(w[k]))
            return fail(errbuf, errsize, EOM_ERR_NOT_FINITE, "%s: w[%d] is not finite", fn, k);
    int n = ss->n, m = ss->m, p = ss->p;
    if (!G && nw > 0 && p > 0 && m > 0)
        return fail(errbuf, errsize, EOM_ERR_ARGUMENT, "%s: G is NULL", fn);
    const eomi_allocator *al = &ss->alloc;
    lapack_complex_double *M = eomi_alloc(al, ((size_t)n * n + (size_t)n * m + 1) * sizeof *M);
    lapack_int *piv = eomi_alloc(al, ((size_t)n + 1) * sizeof *piv);
    int status = EOM_OK;
    if (!M || !piv)
        status = fail(errbuf, errsize, EOM_ERR_NOMEM, "%s: out of memory", fn);
    for (int k = 0; k < nw && !status && p > 0 && m > 0; k++) {
        double *g = G + 2 * (size_t)k * p * m;
        if (eoma_freq_point(ss, w[k], M, M + (size_t)n * n, piv, g))
            status = fail(errbuf, errsize, EOM_ERR_NUMERICAL, "%s: G(j w[%d]), w[%d] = %g, "
                          "leaves the double range", fn, k, k, w[k]);
    }
    eomi_free(al, M);
    eomi_free(al, piv);
    return status;
}
