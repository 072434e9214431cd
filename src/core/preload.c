/* libeom core: preloads and static deflection (method.md section 5).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Unknowns: lambda_J (forces of links and rigid points, one per row of J)
 * and lambda_H (forces of elastic items, one per row of H), with
 * J^T lambda_J + H^T lambda_H = -F.  Statically determinate systems are
 * solved from equilibrium alone; otherwise the item stiffnesses are used
 * too, and a singular system gets EoM's minimum-norm best guess.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/equations.h"
#include "linalg/la.h"

/* Springs whose preload is given: their H row, stiffness and value. */
typedef struct given_preloads {
    int p;
    int *row;
    double *k, *value;
} given_preloads;

static int collect_given(const eomi_model *m, given_preloads *g)
{
    memset(g, 0, sizeof *g);
    int n = 0;
    for (int i = 0; i < m->nitems; i++)
        if (m->items[i].type == EOM_ITEM_SPRING &&
            !isnan(((const eom_spring_desc *)m->items[i].desc)->preload))
            n++;
    g->row = eomi_alloc(m->al, (size_t)(n + 1) * sizeof *g->row);
    g->k = eomi_dalloc(m->al, (size_t)n + 1);
    g->value = eomi_dalloc(m->al, (size_t)n + 1);
    if (!g->row || !g->k || !g->value)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->type != EOM_ITEM_SPRING)
            continue;
        const eom_spring_desc *d = ci->desc;
        if (isnan(d->preload))
            continue;
        g->row[g->p] = ci->row0;
        g->k[g->p] = d->stiffness;
        g->value[g->p] = d->preload;
        g->p++;
    }
    return EOM_OK;
}

static void free_given(const eomi_allocator *al, given_preloads *g)
{
    eomi_free(al, g->row);
    eomi_free(al, g->k);
    eomi_free(al, g->value);
}

/* T = [J^T H^T; 0 S], (n6 + p) x (q + s). */
static void equilibrium_matrix(const eomi_eqs *e, const given_preloads *g, double *T)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION];
    int ld = n6 + g->p;
    const double *J = e->rows[ROWS_CONSTRAINT], *H = e->rows[ROWS_DEFLECTION];
    for (int j = 0; j < q; j++)
        for (int i = 0; i < n6; i++)
            T[i + (size_t)j * ld] = J[j + (size_t)i * q];
    for (int j = 0; j < s; j++)
        for (int i = 0; i < n6; i++)
            T[i + (size_t)(q + j) * ld] = H[j + (size_t)i * s];
    for (int k = 0; k < g->p; k++)
        T[n6 + k + (size_t)(q + g->row[k]) * ld] = 1.0;
}

/* The augmented matrix with columns (lambda_J, x, d) of method.md 5:
 *   [ 0    J        0     ]
 *   [ J^T  K_e   H^T S^T P ]
 *   [ 0   P S H     P     ]   size N = q + n6 + p. */
static void augmented_matrix(const eomi_eqs *e, const given_preloads *g, double *W)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION], p = g->p;
    int N = q + n6 + p;
    const double *J = e->rows[ROWS_CONSTRAINT], *H = e->rows[ROWS_DEFLECTION];
    for (int c = 0; c < n6; c++)
        for (int r = 0; r < q; r++) {
            double v = J[r + (size_t)c * q];
            W[r + (size_t)(q + c) * N] = v;      /* J in block (1,2) */
            W[q + c + (size_t)r * N] = v;        /* J^T in block (2,1) */
        }
    for (int c = 0; c < n6; c++)
        for (int r = 0; r < n6; r++)
            W[q + r + (size_t)(q + c) * N] = e->Ke[r + (size_t)c * n6];
    for (int k = 0; k < p; k++) {
        for (int c = 0; c < n6; c++) {
            double v = g->k[k] * H[g->row[k] + (size_t)c * s];
            W[q + n6 + k + (size_t)(q + c) * N] = v; /* P S H */
            W[q + c + (size_t)(q + n6 + k) * N] = v; /* H^T S^T P */
        }
        W[q + n6 + k + (size_t)(q + n6 + k) * N] = g->k[k];
    }
}

/* Largest residual rows, per body, for the message. */
static void describe_residual(const eomi_model *m, const double *r, int n6, char *buf,
                              size_t size)
{
    int used = 0, shown = 0;
    buf[0] = 0;
    int done[3] = {-1, -1, -1};
    for (shown = 0; shown < 3; shown++) {
        int best = -1;
        double bv = 0;
        for (int b = 0; b < n6 / 6; b++) {
            if (b == done[0] || b == done[1])
                continue;
            double v = 0;
            for (int k = 0; k < 6; k++)
                v = fmax(v, fabs(r[6 * b + k]));
            if (v > bv) {
                bv = v;
                best = b;
            }
        }
        if (best < 0)
            break;
        done[shown] = best;
        const double *x = r + 6 * best;
        int w = snprintf(buf + used, size - (size_t)used,
                         "%sbody '%s' (force %.6g %.6g %.6g, moment %.6g %.6g %.6g)",
                         shown ? "; " : "", m->bodies[best].name, x[0], x[1], x[2], x[3], x[4],
                         x[5]);
        if (w < 0 || (size_t)(used + w) >= size)
            break;
        used += w;
    }
}

/* Residual r = J^T lambda_J + H^T lambda_H + F, judged against the size of
 * the terms that make it up: force rows against the largest force term,
 * moment rows against the largest moment term or the largest force times
 * the size of the model.  Relative tolerance 1e-7 (docs/method-notes.md). */
static int check_equilibrium(const eomi_model *m, const eomi_eqs *e)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION];
    const eomi_allocator *al = m->al;
    double *r = eomi_dalloc(al, (size_t)n6);
    double *a = eomi_dalloc(al, (size_t)n6);
    if (!r || !a) {
        eomi_free(al, r);
        eomi_free(al, a);
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory checking equilibrium");
    }
    const double *J = e->rows[ROWS_CONSTRAINT], *H = e->rows[ROWS_DEFLECTION];
    for (int i = 0; i < n6; i++) {
        double ri = e->F[i], ai = fabs(e->F[i]);
        for (int j = 0; j < q; j++) {
            double t = J[j + (size_t)i * q] * e->lambda[j];
            ri += t;
            ai += fabs(t);
        }
        for (int j = 0; j < s; j++) {
            double t = H[j + (size_t)i * s] * e->lambda[q + j];
            ri += t;
            ai += fabs(t);
        }
        r[i] = ri;
        a[i] = ai;
    }
    double sf = 0, sm = 0, size = 0;
    for (int i = 0; i < n6; i++) {
        if (i % 6 < 3)
            sf = fmax(sf, a[i]);
        else
            sm = fmax(sm, a[i]);
    }
    for (int i = 0; i < m->nitems; i++)
        for (int b = 0; b < m->items[i].nb; b++)
            size = fmax(size, v3_norm(m->items[i].r[b]));
    sm = fmax(sm, sf * size);
    const double rtol = 1e-7;
    double worst = 0;
    int bad = 0;
    for (int i = 0; i < n6; i++) {
        double scale = i % 6 < 3 ? sf : sm;
        if (fabs(r[i]) > rtol * scale || !isfinite(r[i]))
            bad = 1;
        if (scale > 0)
            worst = fmax(worst, fabs(r[i]) / scale);
    }
    int st = EOM_OK;
    if (bad) {
        char where[600];
        describe_residual(m, r, n6, where, sizeof where);
        st = eomi_error(m->sys, EOM_ERR_NOT_EQUILIBRIUM,
                        "the system is not in equilibrium: the loads cannot be balanced by the "
                        "constraints and elastic items (largest residual %.3g relative to the "
                        "loads); residual largest at %s",
                        worst, where);
    }
    eomi_free(al, r);
    eomi_free(al, a);
    return st;
}

/* Statically determinate: lambda from equilibrium, then the deflection as
 * the minimum-norm solution of [J 0; K_e H^T S^T P; P S H P][x; d] =
 * [0; -F - J^T lambda_J; f_p]. */
static int solve_determinate(const eomi_model *m, eomi_eqs *e, const given_preloads *g,
                             const double *T)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION], p = g->p;
    int st = EOM_ERR_NOMEM;
    double *rhs = eomi_dalloc(al, (size_t)(n6 + p));
    int N = q + n6 + p;
    double *W = eomi_dalloc(al, (size_t)N * N);
    double *rhs2 = eomi_dalloc(al, (size_t)N);
    double *xd = eomi_dalloc(al, (size_t)(n6 + p));
    if (!rhs || !W || !rhs2 || !xd)
        goto done;
    for (int i = 0; i < n6; i++)
        rhs[i] = -e->F[i];
    for (int k = 0; k < p; k++)
        rhs[n6 + k] = g->value[k];
    st = la_lstsq(al, n6 + p, q + s, 1, T, n6 + p, rhs, n6 + p, e->lambda, NULL);
    if (st)
        goto done;
    augmented_matrix(e, g, W);
    const double *J = e->rows[ROWS_CONSTRAINT];
    for (int i = 0; i < n6; i++) {
        double v = -e->F[i];
        for (int j = 0; j < q; j++)
            v -= J[j + (size_t)i * q] * e->lambda[j];
        rhs2[q + i] = v;
    }
    for (int k = 0; k < p; k++)
        rhs2[q + n6 + k] = g->value[k];
    /* columns (x, d) of the augmented matrix */
    st = la_lstsq(al, N, n6 + p, 1, W + (size_t)q * N, N, rhs2, N, xd, NULL);
    if (st)
        goto done;
    for (int i = 0; i < n6; i++)
        e->defl[i] = -xd[i];
done:
    eomi_free(al, rhs);
    eomi_free(al, W);
    eomi_free(al, rhs2);
    eomi_free(al, xd);
    return st;
}

/* Indeterminate: solve the augmented system (minimum norm when singular). */
static int solve_indeterminate(const eomi_model *m, eomi_eqs *e, const given_preloads *g,
                               int *best_guess)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION], p = g->p;
    int N = q + n6 + p;
    int st = EOM_ERR_NOMEM;
    double *W = eomi_dalloc(al, (size_t)N * N);
    double *rhs = eomi_dalloc(al, (size_t)N);
    double *sol = eomi_dalloc(al, (size_t)N);
    if (!W || !rhs || !sol)
        goto done;
    augmented_matrix(e, g, W);
    for (int i = 0; i < n6; i++)
        rhs[q + i] = -e->F[i];
    for (int k = 0; k < p; k++)
        rhs[q + n6 + k] = g->value[k];
    int rank;
    st = la_lstsq(al, N, N, 1, W, N, rhs, N, sol, &rank);
    if (st)
        goto done;
    *best_guess = rank < N;
    memcpy(e->lambda, sol, (size_t)q * sizeof(double));
    const double *x = sol + q, *d = sol + q + n6;
    const double *H = e->rows[ROWS_DEFLECTION];
    /* lambda_H = K_s H x + S^T P d */
    for (int r = 0; r < s; r++) {
        double hx = 0;
        for (int c = 0; c < n6; c++)
            hx += H[r + (size_t)c * s] * x[c];
        e->lambda[q + r] = hx; /* K_s applied below */
    }
    double *tmp = eomi_dalloc(al, (size_t)s + 1);
    if (!tmp) {
        st = EOM_ERR_NOMEM;
        goto done;
    }
    la_gemm('N', 'N', s, 1, s, 1.0, e->Ks, s, e->lambda + q, s, 0.0, tmp, s);
    memcpy(e->lambda + q, tmp, (size_t)s * sizeof(double));
    eomi_free(al, tmp);
    for (int k = 0; k < p; k++)
        e->lambda[q + g->row[k]] += g->k[k] * d[k];
    for (int i = 0; i < n6; i++)
        e->defl[i] = -x[i];
done:
    eomi_free(al, W);
    eomi_free(al, rhs);
    eomi_free(al, sol);
    return st;
}

int eomi_preload(const eomi_model *m, eomi_eqs *e)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION];
    given_preloads g;
    int st = collect_given(m, &g);
    double *T = NULL;
    if (st)
        goto nomem;
    if (q + s > 0) {
        T = eomi_dalloc(al, (size_t)(n6 + g.p) * (q + s));
        if (!T)
            goto nomem;
        equilibrium_matrix(e, &g, T);
        int rank;
        st = la_rank(al, n6 + g.p, q + s, T, n6 + g.p, &rank);
        if (st)
            goto fail;
        if (rank == q + s) {
            st = solve_determinate(m, e, &g, T);
        } else {
            int best_guess = 0;
            st = solve_indeterminate(m, e, &g, &best_guess);
            if (!st && best_guess)
                st = eomi_warn(m->sys, "some preloads cannot be found uniquely: the preloads "
                                       "are a minimum-norm best guess");
        }
        if (st)
            goto fail;
    }
    free_given(al, &g);
    eomi_free(al, T);
    return check_equilibrium(m, e);
nomem:
    st = EOM_ERR_NOMEM;
fail:
    free_given(al, &g);
    eomi_free(al, T);
    if (st == EOM_ERR_NOMEM)
        return eomi_error(m->sys, st, "out of memory finding the preloads");
    if (st == EOM_ERR_NUMERICAL)
        return eomi_error(m->sys, st, "a linear-algebra routine failed finding the preloads");
    return st;
}
