/* libeom analysis: eigenvalues with exact deflation of structural zeros,
 * mode shapes in body coordinates and instantaneous centres of rotation.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "analysis/internal.h"
#include "linalg/la.h"

static const double two_pi = 6.283185307179586476925286766559;

static int alloc_eigen(eom_analysis *an, int neig, int ncoord)
{
    const eomi_allocator *al = &an->alloc;
    an->neig = neig;
    an->eig = eomi_dalloc(al, 2 * (size_t)neig);
    for (int i = 0; i < 4; i++)
        an->prop[i] = eomi_dalloc(al, (size_t)neig);
    if (!an->eig || !an->prop[0] || !an->prop[1] || !an->prop[2] || !an->prop[3])
        return EOM_ERR_NOMEM;
    if (ncoord > 0) {
        an->ncoord = ncoord;
        an->nbody = ncoord / 6;
        an->modes = eomi_dalloc(al, 2 * (size_t)ncoord * neig);
        an->centres = eomi_dalloc(al, 6 * (size_t)an->nbody * neig);
        if (!an->modes || !an->centres)
            return EOM_ERR_NOMEM;
    }
    return EOM_OK;
}

static void properties(eom_analysis *an)
{
    for (int i = 0; i < an->neig; i++) {
        double re = an->eig[2 * i], im = an->eig[2 * i + 1], r = hypot(re, im);
        an->prop[EOM_NATURAL_FREQUENCY_HZ][i] = r / two_pi;
        an->prop[EOM_DAMPING_RATIO][i] = r > 0.0 ? -re / r : NAN;
        an->prop[EOM_TIME_CONSTANT][i] = re != 0.0 ? -1.0 / re : INFINITY;
        an->prop[EOM_WAVELENGTH][i] = im != 0.0 ? two_pi / fabs(im) : INFINITY;
    }
}

/* Normalise mode k (complex, ncoord) and compute its centres. */
static void finish_mode(eom_analysis *an, int k)
{
    int nc = an->ncoord;
    double complex *v = (double complex *)(an->modes + 2 * (size_t)nc * k);
    int imax = 0;
    double vmax = 0.0;
    for (int i = 0; i < nc; i++) {
        double a = cabs(v[i]);
        if (a > vmax) {
            vmax = a;
            imax = i;
        }
    }
    if (vmax > 0.0) {
        double complex s = v[imax];
        for (int i = 0; i < nc; i++)
            v[i] /= s;
        v[imax] = 1.0;
    }
    for (int b = 0; b < an->nbody; b++) {
        double *c = an->centres + 6 * ((size_t)an->nbody * k + b);
        const double complex *mt = v + 6 * b;
        int l = 3;
        for (int i = 4; i < 6; i++)
            if (cabs(mt[i]) > cabs(mt[l]))
                l = i;
        double complex ph = cabs(mt[l]) > 0.0 ? conj(mt[l]) / cabs(mt[l]) : 1.0;
        double x[3], th[3];
        for (int i = 0; i < 3; i++) {
            x[i] = creal(mt[i] * ph);
            th[i] = creal(mt[3 + i] * ph);
        }
        double t2 = th[0] * th[0] + th[1] * th[1] + th[2] * th[2];
        if (!(t2 > 1e-24)) {
            c[0] = c[1] = c[2] = NAN;
            c[3] = c[4] = c[5] = 0.0;
            continue;
        }
        double tn = sqrt(t2);
        c[0] = (th[1] * x[2] - th[2] * x[1]) / t2;
        c[1] = (th[2] * x[0] - th[0] * x[2]) / t2;
        c[2] = (th[0] * x[1] - th[1] * x[0]) / t2;
        c[3] = th[0] / tn;
        c[4] = th[1] / tn;
        c[5] = th[2] / tn;
    }
}

int eoma_eigen(eom_analysis *an, const eom_ss *ex, const eom_analysis_options *o)
{
    const eomi_allocator *al = &an->alloc;
    int r = ex->n;
    int want_modes = (o->flags & EOM_ANALYSE_MODES) && ex->PHI && ex->ncoord > 0;
    size_t rr = (size_t)r * r;
    int status = EOM_ERR_NOMEM;
    double *w = eomi_dalloc(al, 6 * rr + 6 * (size_t)r + 2);
    int *idx = eomi_alloc(al, (size_t)(r + 1) * sizeof *idx);
    double complex *cv = eomi_alloc(al, 2 * (size_t)(r + 1) * sizeof *cv);
    if (!w || !idx || !cv)
        goto done;
    double *M = w, *U = M + rr, *S = U + rr, *VT = S + rr, *P = VT + rr, *T = P + rr;
    double *sv = T + rr, *wr = sv + r, *wi = wr + r, *sup = wi + r;
    memcpy(M, ex->A, rr * sizeof *M);
    memset(U, 0, rr * sizeof *U);
    for (int i = 0; i < r; i++)
        U[i + (size_t)i * r] = 1.0;

    /* Deflate the exact null space of A repeatedly: in orthonormal
     * coordinates [N Q], A = [0 N'AQ; 0 Q'AQ]; go on with Q'AQ. */
    double tol = o->deflation_tol > 0.0 ? o->deflation_tol : 1e-11;
    int budget = o->max_structural >= 0 ? o->max_structural : r;
    int off = 0;
    double smax = -1.0;
    while (off < r && budget > 0) {
        int md = r - off;
        la_copy(md, md, M + off + (size_t)off * r, r, S, md);
        status = EOM_ERR_NUMERICAL;
        if (LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', md, md, S, md, sv, NULL, 1, VT, md,
                           sup) != 0)
            goto done;
        if (smax < 0.0)
            smax = sv[0];
        int d = 0;
        while (d < md && sv[md - 1 - d] <= tol * smax)
            d++;
        if (d > budget)
            d = budget;
        if (d == 0)
            break;
        /* P = [V(:, md-d:md), V(:, 0:md-d)], V = VT' */
        for (int j = 0; j < md; j++) {
            int src = j < d ? md - d + j : j - d;
            for (int i = 0; i < md; i++)
                P[i + (size_t)j * md] = VT[src + (size_t)i * md];
        }
        la_gemm('N', 'N', r, md, md, 1.0, M + (size_t)off * r, r, P, md, 0.0, T, r);
        la_copy(r, md, T, r, M + (size_t)off * r, r);
        la_gemm('T', 'N', md, r, md, 1.0, P, md, M + off, r, 0.0, T, md);
        la_copy(md, r, T, md, M + off, r);
        la_gemm('N', 'N', r, md, md, 1.0, U + (size_t)off * r, r, P, md, 0.0, T, r);
        la_copy(r, md, T, r, U + (size_t)off * r, r);
        for (int j = off; j < off + d; j++)
            for (int i = off; i < r; i++)
                M[i + (size_t)j * r] = 0.0;
        off += d;
        budget -= d;
    }
    int k = off, q = r - k;
    an->nstruct = k;

    /* Eigenvalues of the deflated block. */
    double *Ar = S, *VR = VT;
    la_copy(q, q, M + k + (size_t)k * r, r, Ar, q > 0 ? q : 1);
    status = EOM_ERR_NUMERICAL;
    if (q > 0 && LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', want_modes ? 'V' : 'N', q, Ar, q, wr, wi,
                               NULL, 1, VR, q) != 0)
        goto done;
    status = alloc_eigen(an, r, want_modes ? ex->ncoord : 0);
    if (status)
        goto done;
    status = EOM_ERR_NOMEM;
    an->ntrack = q;
    an->track = eomi_dalloc(al, 2 * (size_t)q);
    if (!an->track)
        goto done;
    for (int i = 0; i < q; i++) {
        an->track[2 * i] = wr[i];
        an->track[2 * i + 1] = wi[i];
    }
    for (int i = 0; i < k; i++) {
        an->eig[2 * i] = an->eig[2 * i + 1] = 0.0;
        idx[i] = -1 - i;
    }
    for (int i = 0; i < q; i++) {
        an->eig[2 * (k + i)] = wr[i];
        an->eig[2 * (k + i) + 1] = wi[i];
        idx[k + i] = i;
    }
    eoma_sort_complex_idx(an->eig, idx, r);
    properties(an);

    if (want_modes) {
        int nc = ex->ncoord;
        double complex *xi = cv, *xe = cv + r; /* deflated and explicit coordinates */
        for (int e = 0; e < r; e++) {
            memset(xi, 0, (size_t)r * sizeof *xi);
            if (idx[e] < 0) {
                xi[-1 - idx[e]] = 1.0;
            } else {
                int i = idx[e];
                double complex lam = wr[i] + I * wi[i];
                for (int j = 0; j < q; j++) {
                    double complex v;
                    if (wi[i] > 0.0)
                        v = VR[j + (size_t)i * q] + I * VR[j + (size_t)(i + 1) * q];
                    else if (wi[i] < 0.0)
                        v = VR[j + (size_t)(i - 1) * q] - I * VR[j + (size_t)i * q];
                    else
                        v = VR[j + (size_t)i * q];
                    xi[k + j] = v;
                }
                /* (lam I - N11) a = N12 w, N11 strictly upper triangular */
                for (int a = k - 1; a >= 0; a--) {
                    double complex s = 0.0;
                    for (int j = a + 1; j < r; j++)
                        s += M[a + (size_t)j * r] * xi[j];
                    xi[a] = lam != 0.0 ? s / lam : 0.0;
                }
            }
            for (int a = 0; a < r; a++) {
                double complex s = 0.0;
                for (int j = 0; j < r; j++)
                    s += U[a + (size_t)j * r] * xi[j];
                xe[a] = s;
            }
            double complex *mode = (double complex *)(an->modes + 2 * (size_t)nc * e);
            for (int c = 0; c < nc; c++) {
                double complex s = 0.0;
                for (int j = 0; j < r; j++)
                    s += ex->PHI[c + (size_t)j * nc] * xe[j];
                mode[c] = s;
            }
            finish_mode(an, e);
        }
    }
    status = EOM_OK;
done:
    eomi_free(al, w);
    eomi_free(al, idx);
    eomi_free(al, cv);
    return status;
}

int eoma_eigen_pencil(eom_analysis *an, const eom_ss *ss, const eom_analysis_options *o)
{
    const eomi_allocator *al = &an->alloc;
    int n = ss->n;
    int want_modes = (o->flags & EOM_ANALYSE_MODES) && ss->PHI && ss->ncoord > 0;
    size_t nn = (size_t)n * n;
    int status = EOM_ERR_NOMEM;
    double *w = eomi_dalloc(al, 3 * nn + 3 * (size_t)n + 1);
    int *idx = eomi_alloc(al, (size_t)(n + 1) * sizeof *idx);
    if (!w || !idx)
        goto done;
    double *A = w, *E = A + nn, *VR = E + nn, *ar = VR + nn, *ai = ar + n, *be = ai + n;
    memcpy(A, ss->A, nn * sizeof *A);
    memcpy(E, ss->E, nn * sizeof *E);
    double na = LAPACKE_dlange(LAPACK_COL_MAJOR, 'F', n, n, A, n);
    double ne = LAPACKE_dlange(LAPACK_COL_MAJOR, 'F', n, n, E, n);
    status = EOM_ERR_NUMERICAL;
    if (n > 0 && LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', want_modes ? 'V' : 'N', n, A, n, E, n, ar,
                               ai, be, NULL, 1, VR, n) != 0)
        goto done;
    int cnt = 0;
    for (int i = 0; i < n; i++)
        if (eoma_finite_pair(ar[i], ai[i], be[i], na, ne, n))
            cnt++;
    /* a conjugate pair is kept or dropped together (same beta) */
    status = alloc_eigen(an, cnt, want_modes ? ss->ncoord : 0);
    if (status)
        goto done;
    status = EOM_ERR_NOMEM;
    an->ntrack = cnt;
    an->track = eomi_dalloc(al, 2 * (size_t)cnt);
    if (!an->track)
        goto done;
    int c = 0;
    for (int i = 0; i < n; i++)
        if (eoma_finite_pair(ar[i], ai[i], be[i], na, ne, n)) {
            an->eig[2 * c] = an->track[2 * c] = ar[i] / be[i];
            an->eig[2 * c + 1] = an->track[2 * c + 1] = ai[i] / be[i];
            idx[c++] = i;
        }
    eoma_sort_complex_idx(an->eig, idx, cnt);
    properties(an);
    if (want_modes) {
        int nc = ss->ncoord;
        for (int e = 0; e < cnt; e++) {
            int i = idx[e];
            double complex *mode = (double complex *)(an->modes + 2 * (size_t)nc * e);
            for (int r = 0; r < nc; r++) {
                double complex s = 0.0;
                for (int j = 0; j < n; j++) {
                    double complex v;
                    if (ai[i] > 0.0)
                        v = VR[j + (size_t)i * n] + I * VR[j + (size_t)(i + 1) * n];
                    else if (ai[i] < 0.0)
                        v = VR[j + (size_t)(i - 1) * n] - I * VR[j + (size_t)i * n];
                    else
                        v = VR[j + (size_t)i * n];
                    s += ss->PHI[r + (size_t)j * nc] * v;
                }
                mode[r] = s;
            }
            finish_mode(an, e);
        }
    }
    status = EOM_OK;
done:
    eomi_free(al, w);
    eomi_free(al, idx);
    return status;
}
