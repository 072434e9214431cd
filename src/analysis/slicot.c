/* libeom analysis: C wrappers of SLICOT (Fortran 77, gfortran conventions:
 * every argument by reference, hidden lengths of CHARACTER arguments
 * appended as size_t).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "analysis/internal.h"
#include "analysis/slicot.h"
#include "linalg/la.h"

typedef int f_int; /* Fortran INTEGER of the Debian SLICOT build */

extern void tg01fd_(const char *compq, const char *compz, const char *joba, const f_int *l,
                    const f_int *n, const f_int *m, const f_int *p, double *a,
                    const f_int *lda, double *e, const f_int *lde, double *b, const f_int *ldb,
                    double *c, const f_int *ldc, double *q, const f_int *ldq, double *z,
                    const f_int *ldz, f_int *ranke, f_int *rnka22, const double *tol,
                    f_int *iwork, double *dwork, const f_int *ldwork, f_int *info, size_t,
                    size_t, size_t);
extern void tb01pd_(const char *job, const char *equil, const f_int *n, const f_int *m,
                    const f_int *p, double *a, const f_int *lda, double *b, const f_int *ldb,
                    double *c, const f_int *ldc, f_int *nr, const double *tol, f_int *iwork,
                    double *dwork, const f_int *ldwork, f_int *info, size_t, size_t);
extern void ab08nd_(const char *equil, const f_int *n, const f_int *m, const f_int *p,
                    const double *a, const f_int *lda, const double *b, const f_int *ldb,
                    const double *c, const f_int *ldc, const double *d, const f_int *ldd,
                    f_int *nu, f_int *rank, f_int *dinfz, f_int *nkror, f_int *nkrol,
                    f_int *infz, f_int *kronr, f_int *kronl, double *af, const f_int *ldaf,
                    double *bf, const f_int *ldbf, const double *tol, f_int *iwork,
                    double *dwork, const f_int *ldwork, f_int *info, size_t);
extern void tb01id_(const char *job, const f_int *n, const f_int *m, const f_int *p,
                    double *maxred, double *a, const f_int *lda, double *b, const f_int *ldb,
                    double *c, const f_int *ldc, double *scale, f_int *info, size_t);
extern double ab13ax_(const char *dico, const f_int *n, const f_int *m, const f_int *p,
                      const double *a, const f_int *lda, const double *b, const f_int *ldb,
                      const double *c, const f_int *ldc, double *hsv, double *dwork,
                      const f_int *ldwork, f_int *info, size_t);

/* no CHARACTER argument */
extern void mb05nd_(const f_int *n, const double *delta, const double *a, const f_int *lda,
                    double *ex, const f_int *ldex, double *exint, const f_int *ldexin,
                    const double *tol, f_int *iwork, double *dwork, const f_int *ldwork,
                    f_int *info);

static int imax(int a, int b) { return a > b ? a : b; }
static int imin(int a, int b) { return a < b ? a : b; }

int eoma_tg01fd(const eomi_allocator *al, int n, int m, int p, double *A, double *E,
                double *B, double *C, double *Z, double tol, int *ranke, int *rnka22)
{
    *ranke = *rnka22 = 0;
    if (n == 0)
        return EOM_OK;
    if (!eoma_finite_system(n, m, p, A, E, B, C, p, NULL))
        return EOM_ERR_NUMERICAL;
    f_int l = n, nn = n, mm = m, pp = p, lda = n, lde = n, ldb = imax(1, n), ldc = imax(1, p);
    f_int ldq = 1, ldz = n, rk = 0, rk22 = 0, info = 0;
    f_int ldwork = imax(imax(1, n + p), n + imax(imax(3 * n - 1, m), n)) + 64 * n;
    double dummyq = 0.0, dummyb = 0.0, dummyc = 0.0;
    double t = tol > 0.0 && tol < 1.0 ? tol : 0.0;
    f_int *iwork = eomi_alloc(al, (size_t)(n + 1) * sizeof *iwork);
    double *dwork = eomi_dalloc(al, (size_t)ldwork);
    if (!iwork || !dwork) {
        eomi_free(al, iwork);
        eomi_free(al, dwork);
        return EOM_ERR_NOMEM;
    }
    tg01fd_("N", "I", "R", &l, &nn, &mm, &pp, A, &lda, E, &lde, m > 0 ? B : &dummyb, &ldb,
            p > 0 ? C : &dummyc, &ldc, &dummyq, &ldq, Z, &ldz, &rk, &rk22, &t, iwork, dwork,
            &ldwork, &info, 1, 1, 1);
    eomi_free(al, iwork);
    eomi_free(al, dwork);
    if (info != 0)
        return EOM_ERR_NUMERICAL;
    *ranke = rk;
    *rnka22 = rk22;
    return EOM_OK;
}

int eoma_tb01pd(const eomi_allocator *al, int n, int m, int p, double *A, double *B, int ldb,
                double *C, int ldc, double tol, int *nr)
{
    *nr = 0;
    if (n == 0)
        return EOM_OK;
    int mp = imax(m, p);
    if (ldb < imax(1, n) || ldc < imax(1, mp))
        return EOM_ERR_ARGUMENT;
    if (!eoma_finite_system(n, m, p, A, NULL, B, C, ldc, NULL))
        return EOM_ERR_NUMERICAL;
    f_int nn = n, mm = m, pp = p, lda = n, lb = ldb, lc = ldc, r = 0, info = 0;
    f_int ldwork = imax(1, n + imax(n, 3 * mp)) + 64 * n;
    double t = tol > 0.0 ? tol : 0.0;
    f_int *iwork = eomi_alloc(al, (size_t)(n + mp + 1) * sizeof *iwork);
    double *dwork = eomi_dalloc(al, (size_t)ldwork);
    if (!iwork || !dwork) {
        eomi_free(al, iwork);
        eomi_free(al, dwork);
        return EOM_ERR_NOMEM;
    }
    tb01pd_("M", "S", &nn, &mm, &pp, A, &lda, B, &lb, C, &lc, &r, &t, iwork, dwork, &ldwork,
            &info, 1, 1);
    eomi_free(al, iwork);
    eomi_free(al, dwork);
    if (info != 0)
        return EOM_ERR_NUMERICAL;
    *nr = r;
    return EOM_OK;
}

int eoma_tb01id(const char *job, int n, int m, int p, double *A, double *B, double *C, int ldc,
                double *scale)
{
    if (n == 0)
        return EOM_OK;
    if (!eoma_finite_system(n, m, p, A, NULL, B, C, ldc, NULL))
        return EOM_ERR_NUMERICAL;
    f_int nn = n, mm = m, pp = p, lda = n, ldb = n, lc = imax(1, ldc), info = 0;
    double maxred = 0.0, dummyb = 0.0, dummyc = 0.0; /* 0: SLICOT's default bound 10 */
    tb01id_(job, &nn, &mm, &pp, &maxred, A, &lda, m > 0 ? B : &dummyb, &ldb,
            p > 0 ? C : &dummyc, &lc, scale, &info, 1);
    return info != 0 ? EOM_ERR_NUMERICAL : EOM_OK;
}

int eoma_ab08nd(const eomi_allocator *al, int n, int m, int p, const double *A, const double *B,
                const double *C, const double *D, double tol, double *af, double *bf, int *nu,
                int *ninf)
{
    int s = imax(m, p);
    f_int nn = n, mm = m, pp = p, lda = imax(1, n), ldb = imax(1, n), ldc = imax(1, p);
    f_int ldd = imax(1, p), ldaf = imax(1, n + m), ldbf = imax(1, n + p);
    f_int nuf = 0, rank = 0, dinfz = 0, nkror = 0, nkrol = 0, info = 0;
    f_int ldwork = imax(1, imax(s, n) + imax(3 * s - 1, n + s)) + 64 * (n + s);
    size_t ni = (size_t)(n + 1) + (size_t)(imax(n, m) + 2) + (size_t)(imax(n, p) + 2) +
                (size_t)(s + 1);
    *nu = *ninf = 0;
    if (!eoma_finite_system(n, m, p, A, NULL, B, C, p, D))
        return EOM_ERR_NUMERICAL;
    f_int *ibuf = eomi_alloc(al, ni * sizeof *ibuf);
    double *dwork = eomi_dalloc(al, (size_t)ldwork);
    if (!ibuf || !dwork) {
        eomi_free(al, ibuf);
        eomi_free(al, dwork);
        return EOM_ERR_NOMEM;
    }
    f_int *infz = ibuf, *kronr = infz + n + 1, *kronl = kronr + imax(n, m) + 2;
    f_int *iwork = kronl + imax(n, p) + 2;
    ab08nd_("N", &nn, &mm, &pp, A, &lda, B, &ldb, C, &ldc, D, &ldd, &nuf, &rank, &dinfz,
            &nkror, &nkrol, infz, kronr, kronl, af, &ldaf, bf, &ldbf, &tol, iwork, dwork,
            &ldwork, &info, 1);
    /* INFZ(i) infinite elementary divisors of degree i: i infinite zeros each */
    int inf = 0;
    for (int i = 0; info == 0 && i < dinfz; i++)
        inf += (i + 1) * infz[i];
    eomi_free(al, ibuf);
    eomi_free(al, dwork);
    if (info != 0)
        return EOM_ERR_NUMERICAL;
    *nu = nuf;
    *ninf = inf;
    return EOM_OK;
}

/* AB13AX on the stable part S (ns x ns, ld lds), b (ns x mc, ld ns) and c
 * (pc x ns, ld pc), S already at the system's time scale (eoma_ab13ad),
 * under the range rule (internal.h) for b and c: (S, 2^-kb b, 2^-kc c)
 * has 2^-(kb + kc) times the values (AB13AX's Gramians overflow for b and
 * c of 2^535).  EOM_ERR_NUMERICAL when they leave the range. */
static int hankel_values(int ns, int mc, int pc, double *S, int lds, double *b, double *c,
                         double *hsv, double *dwork, int ldwork, int *info)
{
    int kb = eoma_range_exponent(la_maxabs(ns, mc, b, ns), eoma_min_nonzero(ns, mc, b, ns, INFINITY));
    int kc = eoma_range_exponent(la_maxabs(pc, ns, c, pc), eoma_min_nonzero(pc, ns, c, pc, INFINITY));
    la_ldexp(ns, mc, b, ns, -kb);
    la_ldexp(pc, ns, c, pc, -kc);
    f_int nsf = ns, mm = mc, pp = pc, lda = lds, ldb = ns, ldc = pc, inf = 0, lw = ldwork;
    (void)ab13ax_("C", &nsf, &mm, &pp, S, &lda, b, &ldb, c, &ldc, hsv, dwork, &lw, &inf, 1);
    *info = inf;
    if (inf != 0)
        return EOM_ERR_NUMERICAL;
    la_ldexp(ns, 1, hsv, ns, kb + kc);
    return la_all_finite((size_t)ns, hsv) ? EOM_OK : EOM_ERR_NUMERICAL;
}

/* Eigenvalues left of -sqrt(eps) of the Schur form of A 4^-j (time_scale):
 * the stable part.  dgees' callback has no context, so the scale is put
 * into the matrix rather than into the boundary. */
static lapack_logical stable_root(const double *re, const double *im)
{
    (void)im;
    return *re < -1.4901161193847656e-08;
}

/* The exponent j of the system's time scale 4^j, the power of 4 nearest
 * ||A||_1 (capped so that the smallest nonzero entries of A 4^-j and of B
 * and C 2^-j stay normal).  (A 4^-j, B 2^-j, C 2^-j) has the same
 * Gramians as (A, B, C), so the same Hankel singular values, and its
 * stable part's boundary -sqrt(eps) is -sqrt(eps) 4^j on A: round-off of
 * eps ||A|| splits a double zero root (a free body's position and
 * velocity) into +-sqrt(eps) ||A||, so a root that near zero is not told
 * from a zero one, and the reordering and the Sylvester equation that
 * separate the parts lose their accuracy there (docs/analysis.md). */
static int time_scale(int n, int m, int p, const double *A, const double *B, const double *C)
{
    int j = (int)lround(eoma_norm1_log2(n, A) / 2.0);
    j = eoma_cap_exponent(2 * j, eoma_min_nonzero(n, n, A, n, INFINITY)) / 2;
    return eoma_cap_exponent(j, eoma_min_nonzero(n, m, B, n, eoma_min_nonzero(p, n, C, p, INFINITY)));
}

int eoma_ab13ad(const eomi_allocator *al, int n, int m, int p, const double *A,
                const double *B, const double *C, double alpha, double *hsv, int *ns_out,
                int *info_out)
{
    /* The stable part is separated here (ordered real Schur form, then a
     * Sylvester equation decouples it) and its Hankel singular values come
     * from AB13AX.  SLICOT's AB13AD does the same, but its SB03OU copies
     * between overlapping arrays (undefined behaviour) when there are more
     * outputs than stable states; the Gramians depend only on B B' and C'C,
     * so B' and C are compressed to triangular factors first. */
    (void)alpha;
    *ns_out = 0;
    if (info_out)
        *info_out = 0;
    if (n == 0 || m == 0 || p == 0)
        return EOM_OK;
    if (!eoma_finite_system(n, m, p, A, NULL, B, C, p, NULL))
        return EOM_ERR_NUMERICAL;
    size_t nn = (size_t)n * n;
    int mp = imax(m, p);
    f_int ldwork = n * (imax(n, mp) + 5) + n * (n + 1) / 2 + 64 * n;
    double *w = eomi_dalloc(al, 2 * nn + (size_t)n * m + (size_t)p * n + 2 * (size_t)n * mp +
                                    (size_t)ldwork + 3 * (size_t)n + 2);
    if (!w)
        return EOM_ERR_NOMEM;
    double *S = w, *U = S + nn, *Bt = U + nn, *Ct = Bt + (size_t)n * m, *b = Ct + (size_t)p * n,
           *c = b + (size_t)n * mp, *dwork = c + (size_t)n * mp, *wr = dwork + ldwork,
           *wi = wr + n, *tau = wi + n;
    int status = EOM_ERR_NUMERICAL;
    lapack_int sdim = 0;
    memcpy(S, A, nn * sizeof *S);
    if (la_maxabs(n, n, A, n) == 0.0) {
        status = EOM_OK; /* integrators only: no stable part */
        goto done;
    }
    /* _work variants: dwork (at least 64 n) is their workspace */
    lapack_logical *bwork = eomi_alloc(al, (size_t)n * sizeof *bwork);
    if (!bwork) {
        status = EOM_ERR_NOMEM;
        goto done;
    }
    /* everything from here at the system's time scale */
    int tj = time_scale(n, m, p, A, B, C);
    la_ldexp(n, n, S, n, -2 * tj);
    lapack_int info_gees = LAPACKE_dgees_work(LAPACK_COL_MAJOR, 'V', 'S', stable_root, n, S, n,
                                              &sdim, wr, wi, U, n, dwork, ldwork, bwork);
    eomi_free(al, bwork);
    if (info_gees)
        goto done;
    int ns = sdim, nu = n - ns;
    if (ns == 0) {
        status = EOM_OK;
        goto done;
    }
    /* Bt = U' B, Ct = C U */
    la_gemm('T', 'N', n, m, n, 1.0, U, n, B, n, 0.0, Bt, n);
    la_gemm('N', 'N', p, n, n, 1.0, C, p, U, n, 0.0, Ct, p);
    la_ldexp(n, m, Bt, n, -tj);
    la_ldexp(p, n, Ct, p, -tj);
    if (nu > 0) {
        /* S11 X - X S22 = -S12; then B1 <- B1 - X B2 (T = [I X; 0 I]) */
        double *X = U; /* U is no longer needed: X is ns x nu, ld ns */
        for (int j = 0; j < nu; j++)
            for (int i = 0; i < ns; i++)
                X[i + (size_t)j * ns] = -S[i + (size_t)(ns + j) * n];
        double scale = 1.0;
        if (LAPACKE_dtrsyl_work(LAPACK_COL_MAJOR, 'N', 'N', -1, ns, nu, S, n,
                                S + ns + (size_t)ns * n, n, X, ns, &scale) < 0)
            goto done;
        if (scale != 1.0 && scale > 0.0)
            for (size_t i = 0; i < (size_t)ns * nu; i++)
                X[i] /= scale;
        la_gemm('N', 'N', ns, m, nu, -1.0, X, ns, Bt + ns, n, 1.0, Bt, n);
    }
    int mc = imin(m, ns), pc = imin(p, ns);
    if (m > ns) {
        /* B1' = Q R: B1 B1' = R'R, B1 -> R' */
        for (int i = 0; i < ns; i++)
            for (int j = 0; j < m; j++)
                c[j + (size_t)i * m] = Bt[i + (size_t)j * n];
        if (LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, m, ns, c, m, tau, dwork, ldwork) != 0)
            goto done;
        for (int j = 0; j < ns; j++)
            for (int i = 0; i < ns; i++)
                b[i + (size_t)j * ns] = i >= j ? c[j + (size_t)i * m] : 0.0;
    } else {
        la_copy(ns, m, Bt, n, b, ns);
    }
    if (p > ns) {
        la_copy(p, ns, Ct, p, c, p);
        if (LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, p, ns, c, p, tau, dwork, ldwork) != 0)
            goto done;
        for (int j = 0; j < ns; j++)
            for (int i = 0; i < ns; i++)
                Ct[i + (size_t)j * ns] = i <= j ? c[i + (size_t)j * p] : 0.0;
    }
    int info = 0;
    status = hankel_values(ns, mc, pc, S, n, b, Ct, hsv, dwork, ldwork, &info);
    if (info_out)
        *info_out = info;
    if (status)
        goto done;
    *ns_out = ns;
done:
    eomi_free(al, w);
    return status;
}

/* ||A delta||_1 up to which short_step takes the place of MB05ND: there
 * MB05ND's integral has a relative error near eps / ||A delta|| (64 eps
 * at the bound, 1e-9 at 1e-8, all of it below eps: ZOH at small steps
 * was silently off), and the series needs at most 8 products. */
#define SHORT_STEP_NORM 0x1p-6

/* ||A delta||_1 <= SHORT_STEP_NORM, also where ||A||_1 overflows (A near
 * DBL_MAX at a tiny step): then on A 2^-64 and delta 2^64 (exact). */
static int short_enough(int n, const double *A, double delta)
{
    double na = eoma_norm1_pow2(n, A, 0);
    if (isfinite(na))
        return na * fabs(delta) <= SHORT_STEP_NORM;
    return eoma_norm1_pow2(n, A, 64) * ldexp(fabs(delta), 64) <= SHORT_STEP_NORM;
}

/* exp(X) = sum_k X^k / k! and int_0^delta exp(A s) ds = delta sum_k
 * X^k / (k + 1)! for X = A delta with ||X||_1 <= SHORT_STEP_NORM, the
 * terms summed until they fall below eps / 4 of the leading I (the term
 * k is at most 2^-6k / k!): exact to round-off, for any size of A and
 * delta (A 1e-320 at delta 0.01 too). */
static int short_step(const eomi_allocator *al, int n, double delta, const double *A, double *F,
                      double *H)
{
    size_t nn = (size_t)n * n;
    double *block = eomi_dalloc(al, 3 * nn); /* the term X^k / k!, X, the next term */
    if (!block)
        return EOM_ERR_NOMEM;
    double *T = block, *X = T + nn, *next = X + nn;
    for (size_t i = 0; i < nn; i++)
        X[i] = A[i] * delta;
    memset(T, 0, nn * sizeof *T);
    memset(F, 0, nn * sizeof *F);
    if (H)
        memset(H, 0, nn * sizeof *H);
    for (int i = 0; i < n; i++)
        T[i + (size_t)i * n] = 1.0;
    for (int k = 0; k < 30; k++) {
        for (size_t i = 0; i < nn; i++) {
            F[i] += T[i];
            if (H)
                H[i] += T[i] / (k + 1);
        }
        if (eoma_norm1_pow2(n, T, 0) <= 0.25 * DBL_EPSILON)
            break;
        la_gemm('N', 'N', n, n, n, 1.0 / (k + 1), T, n, X, n, 0.0, next, n);
        double *swap = T;
        T = next;
        next = swap;
    }
    for (size_t i = 0; H && i < nn; i++)
        H[i] *= delta;
    eomi_free(al, block);
    return EOM_OK;
}

int eoma_mb05nd(const eomi_allocator *al, int n, double delta, const double *A, double *F,
                double *H)
{
    if (n <= 0)
        return n == 0 ? EOM_OK : EOM_ERR_ARGUMENT;
    if (!isfinite(delta) || !eoma_finite_system(n, 0, 0, A, NULL, NULL, NULL, 0, NULL))
        return EOM_ERR_NUMERICAL;
    if (short_enough(n, A, delta))
        return short_step(al, n, delta, A, F, H);
    /* exp(A delta) depends on the product alone: far from unit size (A
     * subnormal, or near overflow) MB05ND gets A 2^-k and delta 2^k
     * (exact), and its H = int_0^(delta 2^k) exp(A 2^-k s) ds is 2^k H */
    int k = eoma_range_exponent(la_maxabs(n, n, A, n), eoma_min_nonzero(n, n, A, n, INFINITY));
    double dk = ldexp(delta, k);
    if (!isfinite(dk) || (dk == 0.0) != (delta == 0.0))
        return EOM_ERR_NUMERICAL;
    f_int nn = n, ld = n, info = 0;
    f_int ldwork = imax(1, n * (n + 1));
    /* TOL is the relative accuracy aimed at for the Pade approximant: eps,
     * so that the result is exact to round-off */
    double tol = DBL_EPSILON;
    f_int *iwork = eomi_alloc(al, (size_t)n * sizeof *iwork);
    double *dwork = eomi_dalloc(al, (size_t)ldwork);
    double *Hw = H ? H : eomi_dalloc(al, (size_t)n * n);
    double *As = k ? eomi_dalloc(al, (size_t)n * n) : NULL;
    int status = EOM_ERR_NOMEM;
    if (iwork && dwork && Hw && (As || !k)) {
        if (As) {
            memcpy(As, A, (size_t)n * n * sizeof *As);
            la_ldexp(n, n, As, n, -k);
        }
        mb05nd_(&nn, &dk, As ? As : A, &ld, F, &ld, Hw, &ld, &tol, iwork, dwork, &ldwork, &info);
        status = info == 0 ? EOM_OK : EOM_ERR_NUMERICAL;
        if (!status)
            la_ldexp(n, n, Hw, n, -k);
        /* exp(A delta) beyond the double range */
        if (!status && !eoma_finite_system(n, 0, 0, F, Hw, NULL, NULL, 0, NULL))
            status = EOM_ERR_NUMERICAL;
    }
    eomi_free(al, As);
    if (!H)
        eomi_free(al, Hw);
    eomi_free(al, iwork);
    eomi_free(al, dwork);
    return status;
}
