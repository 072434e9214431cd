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
extern double ab13ad_(const char *dico, const char *equil, const f_int *n, const f_int *m,
                      const f_int *p, const double *alpha, double *a, const f_int *lda,
                      double *b, const f_int *ldb, double *c, const f_int *ldc, f_int *ns,
                      double *hsv, double *dwork, const f_int *ldwork, f_int *info, size_t,
                      size_t);

static int imax(int a, int b) { return a > b ? a : b; }
static int imin(int a, int b) { return a < b ? a : b; }

int eoma_tg01fd(const eomi_allocator *al, int n, int m, int p, double *A, double *E,
                double *B, double *C, double *Z, double tol, int *ranke, int *rnka22)
{
    *ranke = *rnka22 = 0;
    if (n == 0)
        return EOM_OK;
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

int eoma_zeros(const eomi_allocator *al, int n, int m, int p, const double *A, const double *B,
               const double *C, const double *D, double **z, int *nz)
{
    *z = NULL;
    *nz = 0;
    if (m == 0 || p == 0 || n == 0) {
        *z = eomi_dalloc(al, 0);
        return *z ? EOM_OK : EOM_ERR_NOMEM;
    }
    int s = imax(m, p);
    f_int nn = n, mm = m, pp = p, lda = n, ldb = n, ldc = p, ldd = p;
    f_int ldaf = imax(1, n + m), ldbf = imax(1, n + p);
    f_int nu = 0, rank = 0, dinfz = 0, nkror = 0, nkrol = 0, info = 0;
    f_int ldwork = imax(1, imax(s, n) + imax(3 * s - 1, n + s)) + 64 * (n + s);
    double tol = 0.0;
    size_t ni = (size_t)(n + 1) + (size_t)(imax(n, m) + 2) + (size_t)(imax(n, p) + 2) +
                (size_t)(s + 1);
    f_int *ibuf = eomi_alloc(al, ni * sizeof *ibuf);
    double *af = eomi_dalloc(al, (size_t)ldaf * (n + imin(p, m)));
    double *bf = eomi_dalloc(al, (size_t)ldbf * (n + m));
    double *dwork = eomi_dalloc(al, (size_t)ldwork);
    double *ar = NULL;
    int status = EOM_ERR_NOMEM;
    if (!ibuf || !af || !bf || !dwork)
        goto done;
    f_int *infz = ibuf, *kronr = infz + n + 1, *kronl = kronr + imax(n, m) + 2;
    f_int *iwork = kronl + imax(n, p) + 2;
    ab08nd_("S", &nn, &mm, &pp, A, &lda, B, &ldb, C, &ldc, D, &ldd, &nu, &rank, &dinfz, &nkror,
            &nkrol, infz, kronr, kronl, af, &ldaf, bf, &ldbf, &tol, iwork, dwork, &ldwork,
            &info, 1);
    status = EOM_ERR_NUMERICAL;
    if (info != 0)
        goto done;
    status = EOM_ERR_NOMEM;
    ar = eomi_dalloc(al, 3 * (size_t)(nu + 1));
    *z = eomi_dalloc(al, 2 * (size_t)(nu + 1));
    if (!ar || !*z)
        goto done;
    if (nu > 0) {
        double na = LAPACKE_dlange(LAPACK_COL_MAJOR, 'F', nu, nu, af, ldaf);
        double nb = LAPACKE_dlange(LAPACK_COL_MAJOR, 'F', nu, nu, bf, ldbf);
        status = EOM_ERR_NUMERICAL;
        if (LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', nu, af, ldaf, bf, ldbf, ar, ar + nu,
                          ar + 2 * nu, NULL, 1, NULL, 1) != 0)
            goto done;
        int k = 0;
        for (int i = 0; i < nu; i++) {
            if (!eoma_finite_pair(ar[i], ar[nu + i], ar[2 * nu + i], na, nb, nu))
                continue;
            (*z)[2 * k] = ar[i] / ar[2 * nu + i];
            (*z)[2 * k + 1] = ar[nu + i] / ar[2 * nu + i];
            k++;
        }
        *nz = k;
        eoma_sort_complex(*z, k);
    }
    status = EOM_OK;
done:
    if (status) {
        eomi_free(al, *z);
        *z = NULL;
        *nz = 0;
    }
    eomi_free(al, ibuf);
    eomi_free(al, af);
    eomi_free(al, bf);
    eomi_free(al, dwork);
    eomi_free(al, ar);
    return status;
}

int eoma_ab13ad(const eomi_allocator *al, int n, int m, int p, const double *A,
                const double *B, const double *C, double alpha, double *hsv, int *ns,
                int *info_out)
{
    *ns = 0;
    if (info_out)
        *info_out = 0;
    if (n == 0 || m == 0 || p == 0)
        return EOM_OK;
    /* The Gramians depend on B B' and C'C only: with more outputs (inputs)
     * than states, C (B') is replaced by its triangular QR factor, n x n.
     * Besides saving work this keeps SLICOT 5.0's SB03OU from copying
     * between overlapping arrays (undefined behaviour) when p > n. */
    int mc = imin(m, n), pc = imin(p, n);
    int s = imax(n, imax(mc, pc));
    f_int nn = n, mm = mc, pp = pc, lda = n, ldb = n, ldc = pc, nsf = 0, info = 0;
    f_int ldwork = n * (s + 5) + n * (n + 1) / 2 + 64 * n;
    double al_ = alpha > 0.0 ? 0.0 : alpha;
    size_t extra = (size_t)imax(m, p) * n + (size_t)n;
    double *w = eomi_dalloc(al, (size_t)n * n + (size_t)n * mc + (size_t)pc * n +
                                    (size_t)ldwork + extra);
    if (!w)
        return EOM_ERR_NOMEM;
    double *a = w, *b = a + (size_t)n * n, *c = b + (size_t)n * mc, *dwork = c + (size_t)pc * n;
    double *q = dwork + ldwork, *tau = q + (size_t)imax(m, p) * n;
    memcpy(a, A, (size_t)n * n * sizeof *a);
    if (m > n) {
        /* B' = Q R (m x n): B B' = R' R, so B -> R' (n x n) */
        for (int i = 0; i < n; i++)
            for (int j = 0; j < m; j++)
                q[j + (size_t)i * m] = B[i + (size_t)j * n];
        if (LAPACKE_dgeqrf(LAPACK_COL_MAJOR, m, n, q, m, tau) != 0) {
            eomi_free(al, w);
            return EOM_ERR_NUMERICAL;
        }
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                b[i + (size_t)j * n] = i >= j ? q[j + (size_t)i * m] : 0.0;
    } else {
        memcpy(b, B, (size_t)n * m * sizeof *b);
    }
    if (p > n) {
        /* C = Q R (p x n): C'C = R'R, so C -> R */
        memcpy(q, C, (size_t)p * n * sizeof *q);
        if (LAPACKE_dgeqrf(LAPACK_COL_MAJOR, p, n, q, p, tau) != 0) {
            eomi_free(al, w);
            return EOM_ERR_NUMERICAL;
        }
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                c[i + (size_t)j * n] = i <= j ? q[i + (size_t)j * p] : 0.0;
    } else {
        memcpy(c, C, (size_t)p * n * sizeof *c);
    }
    (void)ab13ad_("C", "N", &nn, &mm, &pp, &al_, a, &lda, b, &ldb, c, &ldc, &nsf, hsv, dwork,
                  &ldwork, &info, 1, 1);
    eomi_free(al, w);
    if (info_out)
        *info_out = info;
    if (info != 0)
        return EOM_ERR_NUMERICAL;
    *ns = nsf;
    return EOM_OK;
}
