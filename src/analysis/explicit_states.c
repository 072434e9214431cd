/* libeom analysis: the explicit form in the descriptor's own states.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * eom_ss_explicit reduces E orthogonally (TG01FD) after equilibrating the
 * pencil: its states x1 mix the descriptor's, x = D T x1 + U u, D the
 * (power-of-2) column scaling.  When r of the descriptor's states that
 * do not depend on u (U's row zero) determine x1 (T's rows independent),
 * they become the states: x_s = Ds Ts x1 with Ts those rows of T, so
 * A_s = Ds Ts Ae Ts^-1 Ds^-1, B_s = Ds Ts Be, C_s = Ce Ts^-1 Ds^-1,
 * PHI_s = PHIe Ts^-1 Ds^-1, and they keep their names (docs/analysis.md
 * "Explicit form").  Ts is inverted without D: D Ts is as ill-conditioned
 * as the units are far apart, Ts is not, and D is applied exactly.
 */
#include <float.h>
#include <string.h>

#include "analysis/internal.h"
#include "linalg/la.h"

/* A row of T counts when its part normal to the rows picked is above this
 * fraction of its length; a row of U is zero below this fraction of U's
 * largest entry (round-off of the reduction). */
#define KEEP_RTOL 1.5e-8
#define INPUT_RTOL(n) (1e3 * (double)(n) * DBL_EPSILON)

/* The states of ss that do not depend on u, picked in order. */
static int pick_states(const eomi_allocator *al, const eom_ss *ss, int r, const double *T,
                       const double *U, int *pick)
{
    int n = ss->n, m = ss->m, np = 0;
    char *skip = eomi_alloc(al, (size_t)n + 1);
    double *Q = eomi_dalloc(al, (size_t)n * r + 1), *v = eomi_dalloc(al, (size_t)r + 1);
    if (!skip || !Q || !v) {
        np = -1;
        goto done;
    }
    double umax = la_maxabs(n, m, U, n > 0 ? n : 1);
    for (int i = 0; i < n && m > 0; i++)
        skip[i] = la_maxabs(1, m, U + i, n) > INPUT_RTOL(n) * umax;
    la_pick_rows(n, r, T, n, skip, KEEP_RTOL, r, pick, &np, NULL, Q, v);
done:
    eomi_free(al, skip);
    eomi_free(al, Q);
    eomi_free(al, v);
    return np;
}

/* Y (rows x r, ld rows) := Y Ts^-1, through Ts^T Y^T = ... (LAPACK dgesv). */
static int right_solve(const eomi_allocator *al, int r, const double *Ts, int rows, double *Y)
{
    double *F = eomi_dalloc(al, (size_t)r * r + 1), *Yt = eomi_dalloc(al, (size_t)r * rows + 1);
    lapack_int *piv = eomi_alloc(al, ((size_t)r + 1) * sizeof *piv);
    int st = EOM_ERR_NOMEM;
    if (F && Yt && piv) {
        for (int i = 0; i < r; i++)
            for (int j = 0; j < r; j++)
                F[j + (size_t)i * r] = Ts[i + (size_t)j * r];
        for (int i = 0; i < rows; i++)
            for (int j = 0; j < r; j++)
                Yt[j + (size_t)i * r] = Y[i + (size_t)j * rows];
        st = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, r, rows, F, r, piv, Yt, r) ? EOM_ERR_NUMERICAL
                                                                              : EOM_OK;
        for (int i = 0; i < rows && !st; i++)
            for (int j = 0; j < r; j++)
                Y[i + (size_t)j * rows] = Yt[j + (size_t)i * r];
    }
    eomi_free(al, F);
    eomi_free(al, Yt);
    eomi_free(al, piv);
    return st;
}

/* x_s = Ds x~_s: A_s = Ds A~ Ds^-1, B_s = Ds B~, C_s = C~ Ds^-1 and
 * PHI_s = PHI~ Ds^-1, exact (Ds holds powers of 2). */
static void unscale_states(eom_ss *ex, const double *D, const int *pick)
{
    int r = ex->n, m = ex->m, p = ex->p, nc = ex->PHI ? ex->ncoord : 0;
    for (int j = 0; j < r; j++) {
        double dj = D[pick[j]];
        for (int i = 0; i < r; i++)
            ex->A[i + (size_t)j * r] *= D[pick[i]] / dj;
        for (int i = 0; i < p; i++)
            ex->C[i + (size_t)j * p] /= dj;
        for (int i = 0; i < nc; i++)
            ex->PHI[i + (size_t)j * nc] /= dj;
        for (int k = 0; k < m; k++)
            ex->B[j + (size_t)k * r] *= dj;
    }
}

/* Ts = rows pick of T; ex's matrices into the picked states. */
static int change_states(const eomi_allocator *al, eom_ss *ex, int n, const double *T,
                         const double *D, const int *pick)
{
    int r = ex->n, m = ex->m, p = ex->p, nc = ex->PHI ? ex->ncoord : 0, rows = r + p + nc;
    double *Ts = eomi_dalloc(al, (size_t)r * r + 1), *Y = eomi_dalloc(al, (size_t)rows * r + 1);
    double *B = eomi_dalloc(al, (size_t)r * m + 1);
    int st = EOM_ERR_NOMEM;
    if (!Ts || !Y || !B)
        goto done;
    for (int i = 0; i < r; i++)
        for (int j = 0; j < r; j++)
            Ts[i + (size_t)j * r] = T[pick[i] + (size_t)j * n];
    /* Y = [Ts Ae; Ce; PHIe], then Y Ts^-1 */
    la_gemm('N', 'N', r, r, r, 1.0, Ts, r, ex->A, r, 0.0, Y, rows);
    la_copy(p, r, ex->C, p > 0 ? p : 1, Y + r, rows);
    if (nc)
        la_copy(nc, r, ex->PHI, nc, Y + r + p, rows);
    if ((st = right_solve(al, r, Ts, rows, Y)))
        goto done;
    la_copy(r, r, Y, rows, ex->A, r);
    la_copy(p, r, Y + r, rows, ex->C, p > 0 ? p : 1);
    if (nc)
        la_copy(nc, r, Y + r + p, rows, ex->PHI, nc);
    if (m > 0) {
        la_gemm('N', 'N', r, m, r, 1.0, Ts, r, ex->B, r, 0.0, B, r);
        la_copy(r, m, B, r, ex->B, r);
    }
    unscale_states(ex, D, pick);
done:
    eomi_free(al, Ts);
    eomi_free(al, Y);
    eomi_free(al, B);
    return st;
}

int eoma_keep_states(const eom_ss *ss, eom_ss *ex, const double *T, const double *D,
                     const double *U)
{
    const eomi_allocator *al = &ex->alloc;
    int r = ex->n;
    if (!ss->state_names || r == 0)
        return EOM_OK;
    int *pick = eomi_alloc(al, ((size_t)r + 1) * sizeof *pick);
    if (!pick)
        return EOM_ERR_NOMEM;
    int np = pick_states(al, ss, r, T, U, pick), st = np < 0 ? EOM_ERR_NOMEM : EOM_OK;
    if (np == r && (st = change_states(al, ex, ss->n, T, D, pick)) == EOM_ERR_NUMERICAL) {
        st = EOM_OK; /* Ts singular after all: the reduction's states stay */
        np = 0;
    }
    if (!st && np == r && !(ex->state_names = eomi_alloc(al, (size_t)r * sizeof(char *))))
        st = EOM_ERR_NOMEM;
    for (int i = 0; !st && np == r && i < r; i++)
        if (!(ex->state_names[i] = eomi_strdup(al, ss->state_names[pick[i]])))
            st = EOM_ERR_NOMEM;
    eomi_free(al, pick);
    return st;
}
