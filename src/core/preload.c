/* libeom core: preloads and static deflection (method.md section 5).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Unknowns: lambda_J (forces of links and rigid points, one per row of J)
 * and lambda_H (forces of elastic items, one per row of H), with
 * J^T lambda_J + H^T lambda_H = -F.  Statically determinate systems are
 * solved from equilibrium alone; otherwise the item stiffnesses are used
 * too, and a singular system gets EoM's minimum-norm best guess.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/equations.h"
#include "linalg/la.h"

/* Records the condition estimate of the equilibrium solve of a determinate
 * system (the preloads from equilibrium alone: [N1^T H^T; S] on the dense
 * path, [J^T H^T; 0 S] on the structured one, both pure geometry).  The
 * deflection and indeterminate solves mix stiffnesses with geometry in one
 * matrix, whose pivot ratio says nothing about accuracy, so they are not
 * estimated (docs/method.md). */
static void note_cond(eomi_eqs *e, double cond)
{
    e->preload_cond = fmax(e->preload_cond, cond);
}


/* Elastic items whose preload is given (their rules' given_preload): their
 * H row, stiffness and value. */
typedef struct given_preloads {
    int p;
    int *row;
    double *k, *value;
} given_preloads;

/* 1 when ci is an elastic item with a given preload (one row). */
static int given_preload(const citem *ci, double *value, double *stiffness)
{
    const item_rules *r = eomi_rules(ci->type);
    return ci->set == ROWS_DEFLECTION && r->given_preload && r->given_preload(ci, value, stiffness);
}

static int collect_given(const eomi_model *m, given_preloads *g)
{
    memset(g, 0, sizeof *g);
    int n = 0;
    double value, k;
    for (int i = 0; i < m->nitems; i++)
        n += given_preload(&m->items[i], &value, &k);
    g->row = eomi_alloc(m->al, (size_t)(n + 1) * sizeof *g->row);
    g->k = eomi_dalloc(m->al, (size_t)n + 1);
    g->value = eomi_dalloc(m->al, (size_t)n + 1);
    if (!g->row || !g->k || !g->value)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (!given_preload(ci, &g->value[g->p], &g->k[g->p]))
            continue;
        g->row[g->p] = ci->row0;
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
 * the size of the model.  Relative tolerance 1e-7 (docs/method.md). */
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
    for (int i = 0; i < n6 && !e->sparse; i++) {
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
    /* the same sums over the stored entries (column i of J and H) */
    for (int i = 0; i < n6 && e->sparse; i++) {
        double ri = e->F[i], ai = fabs(e->F[i]);
        const la_sp *S[2] = {&e->sJ, &e->sH};
        const double *lam[2] = {e->lambda, e->lambda + q};
        for (int k = 0; k < 2; k++)
            for (la_index p = S[k]->p[i]; p < S[k]->p[i + 1]; p++) {
                double t = S[k]->x[p] * lam[k][S[k]->i[p]];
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
    /* Forces and moments are compared in one currency: a force row whose
     * own terms are all round-off is judged against the moments too. */
    if (size == 0)
        size = 1;
    double sf0 = sf;
    sf = fmax(sf, sm / size);
    sm = fmax(sm, sf0 * size);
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

/* H^T S^T P (n6 x p): column k is k_k times the H row of given spring k. */
static void given_columns(const eomi_eqs *e, const given_preloads *g, double *HSP)
{
    int n6 = e->n6, s = e->nrow[ROWS_DEFLECTION];
    const double *H = e->rows[ROWS_DEFLECTION];
    for (int k = 0; k < g->p; k++)
        for (int c = 0; c < n6; c++)
            HSP[c + (size_t)k * n6] = g->k[k] * H[g->row[k] + (size_t)c * s];
}

/* lambda_J = the solution of J^T lambda_J = -F - extra (extra n6, may be
 * NULL), exact when J has full row rank. */
static int constraint_forces(const eomi_model *m, eomi_eqs *e, const double *extra)
{
    int n6 = e->n6;
    double *c = eomi_dalloc(m->al, (size_t)n6 + 1);
    if (!c)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < n6; i++)
        c[i] = -e->F[i] - (extra ? extra[i] : 0.0);
    int st = la_qr_solve_transpose(m->al, &e->fJ, 1, c, n6, e->lambda, e->fJ.m);
    eomi_free(m->al, c);
    return st;
}

/* The reduced unknowns: with q = N1 xi the constraint rows of the systems of
 * method.md 5 are met, and what remains is small (k1 + p unknowns).
 * Forms [K_e N1, H^T S^T P; P S H N1, P] ((n6 + p) x (k1 + p)) when
 * project is 0, or N1^T times its first block row when project is 1. */
static int reduced_matrix(const eomi_model *m, const eomi_eqs *e, const given_preloads *g,
                          int project, double **out, int *rows)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, k1 = e->k1, p = g->p;
    int top = project ? k1 : n6, nr = top + p, nc = k1 + p;
    double *Z = eomi_dalloc(al, (size_t)nr * nc + 1);
    double *KN = eomi_dalloc(al, (size_t)n6 * k1 + 1);
    double *HSP = eomi_dalloc(al, (size_t)n6 * p + 1);
    if (!Z || !KN || !HSP) {
        eomi_free(al, Z);
        eomi_free(al, KN);
        eomi_free(al, HSP);
        return EOM_ERR_NOMEM;
    }
    la_gemm('N', 'N', n6, k1, n6, 1.0, e->Ke, n6, e->N1, n6, 0.0, KN, n6);
    given_columns(e, g, HSP);
    if (project) {
        la_gemm('T', 'N', k1, k1, n6, 1.0, e->N1, n6, KN, n6, 0.0, Z, nr);
        la_gemm('T', 'N', k1, p, n6, 1.0, e->N1, n6, HSP, n6, 0.0, Z + (size_t)k1 * nr, nr);
    } else {
        la_copy(n6, k1, KN, n6, Z, nr);
        la_copy(n6, p, HSP, n6, Z + (size_t)k1 * nr, nr);
    }
    /* P S H N1 = (N1^T H^T S^T P)^T, and P */
    for (int k = 0; k < p; k++) {
        for (int j = 0; j < k1; j++) {
            double v = 0;
            for (int c = 0; c < n6; c++)
                v += HSP[c + (size_t)k * n6] * e->N1[c + (size_t)j * n6];
            Z[top + k + (size_t)j * nr] = v;
        }
        Z[top + k + (size_t)(k1 + k) * nr] = g->k[k];
    }
    eomi_free(al, KN);
    eomi_free(al, HSP);
    *out = Z;
    *rows = nr;
    return EOM_OK;
}

/* From the reduced solution (xi, d): x = N1 xi, the deflection -x, and
 * lambda_H = K_s H x + S^T P d. */
static int expand_reduced(const eomi_model *m, eomi_eqs *e, const given_preloads *g,
                          const double *xd, double *x)
{
    int n6 = e->n6, k1 = e->k1, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION];
    la_gemm('N', 'N', n6, 1, k1, 1.0, e->N1, n6, xd, k1, 0.0, x, n6);
    for (int i = 0; i < n6; i++)
        e->defl[i] = -x[i];
    double *Hx = eomi_dalloc(m->al, (size_t)s + 1);
    if (!Hx)
        return EOM_ERR_NOMEM;
    la_gemm('N', 'N', s, 1, n6, 1.0, e->rows[ROWS_DEFLECTION], s, x, n6, 0.0, Hx, s);
    la_gemm('N', 'N', s, 1, s, 1.0, e->Ks, s, Hx, s, 0.0, e->lambda + q, s);
    for (int k = 0; k < g->p; k++)
        e->lambda[q + g->row[k]] += g->k[k] * xd[k1 + k];
    eomi_free(m->al, Hx);
    return EOM_OK;
}

/* Statically determinate (J of full row rank, [N1^T H^T; S] of full column
 * rank): lambda_H from the equilibrium across the free directions, lambda_J
 * from the rest; then the deflection, the minimum-norm solution of
 * [J 0; K_e H^T S^T P; P S H P][x; d] = [0; -F - J^T lambda_J; f_p] which,
 * with x = N1 xi, is the minimum-norm solution in (xi, d). */
static int solve_determinate(const eomi_model *m, eomi_eqs *e, const given_preloads *g,
                             const double *G, int gr, const double *grhs)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION], p = g->p;
    int k1 = e->k1;
    double *HtL = eomi_dalloc(al, (size_t)n6 + 1);
    double *rhs = eomi_dalloc(al, (size_t)(n6 + p) + 1);
    double *xd = eomi_dalloc(al, (size_t)(k1 + p) + 1);
    double *x = eomi_dalloc(al, (size_t)n6 + 1);
    double *Z = NULL;
    int st = EOM_ERR_NOMEM, zr;
    if (!HtL || !rhs || !xd || !x)
        goto done;
    double cond = 1.0;
    if ((st = la_lstsq_cond(al, gr, s, 1, G, gr, grhs, gr, e->lambda + q, NULL, &cond)))
        goto done;
    note_cond(e, cond);
    la_gemm('T', 'N', n6, 1, s, 1.0, e->rows[ROWS_DEFLECTION], s, e->lambda + q, s, 0.0, HtL, n6);
    if ((st = constraint_forces(m, e, HtL)))
        goto done;
    /* r2 = -F - J^T lambda_J */
    for (int i = 0; i < n6; i++)
        rhs[i] = -e->F[i];
    la_gemm('T', 'N', n6, 1, q, -1.0, e->rows[ROWS_CONSTRAINT], q, e->lambda, q, 1.0, rhs, n6);
    for (int k = 0; k < p; k++)
        rhs[n6 + k] = g->value[k];
    if ((st = reduced_matrix(m, e, g, 0, &Z, &zr)))
        goto done;
    if ((st = la_lstsq(al, zr, k1 + p, 1, Z, zr, rhs, zr, xd, NULL)))
        goto done;
    la_gemm('N', 'N', n6, 1, k1, 1.0, e->N1, n6, xd, k1, 0.0, x, n6);
    for (int i = 0; i < n6; i++)
        e->defl[i] = -x[i];
done:
    eomi_free(al, HtL);
    eomi_free(al, rhs);
    eomi_free(al, xd);
    eomi_free(al, x);
    eomi_free(al, Z);
    return st;
}

/* Indeterminate with J of full row rank: the augmented system reduced to
 * the free directions, N1^T (K_e N1 xi + H^T S^T P d) = -N1^T F,
 * P S H N1 xi + P d = f_p.  Sets *regular to 0, changing nothing, when it
 * is singular (the caller then takes EoM's joint minimum-norm guess). */
static int solve_reduced(const eomi_model *m, eomi_eqs *e, const given_preloads *g, int *regular)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, k1 = e->k1, p = g->p;
    int N = k1 + p, zr, rank;
    double *Z = NULL;
    double *rhs = eomi_dalloc(al, (size_t)N + 1), *xd = eomi_dalloc(al, (size_t)N + 1);
    double *x = eomi_dalloc(al, (size_t)n6 + 1), *extra = eomi_dalloc(al, (size_t)n6 + 1);
    int st = EOM_ERR_NOMEM;
    if (!rhs || !xd || !x || !extra)
        goto done;
    la_gemm('T', 'N', k1, 1, n6, -1.0, e->N1, n6, e->F, n6, 0.0, rhs, N);
    for (int k = 0; k < p; k++)
        rhs[k1 + k] = g->value[k];
    if ((st = reduced_matrix(m, e, g, 1, &Z, &zr)))
        goto done;
    if ((st = la_lstsq(al, N, N, 1, Z, zr, rhs, N, xd, &rank)))
        goto done;
    *regular = rank == N;
    if (!*regular)
        goto done;
    if ((st = expand_reduced(m, e, g, xd, x)))
        goto done;
    /* J^T lambda_J = -F - K_e x - H^T S^T P d */
    la_gemm('N', 'N', n6, 1, n6, 1.0, e->Ke, n6, x, n6, 0.0, extra, n6);
    const double *H = e->rows[ROWS_DEFLECTION];
    int s = e->nrow[ROWS_DEFLECTION];
    for (int k = 0; k < p; k++)
        for (int c = 0; c < n6; c++)
            extra[c] += g->k[k] * H[g->row[k] + (size_t)c * s] * xd[k1 + k];
    st = constraint_forces(m, e, extra);
done:
    eomi_free(al, Z);
    eomi_free(al, rhs);
    eomi_free(al, xd);
    eomi_free(al, x);
    eomi_free(al, extra);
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

/* [N1^T H^T; S] and [-N1^T F; f_p]: equilibrium across the free directions. */
static int free_equilibrium(const eomi_model *m, const eomi_eqs *e, const given_preloads *g,
                            double **G, double **rhs)
{
    int n6 = e->n6, k1 = e->k1, s = e->nrow[ROWS_DEFLECTION], p = g->p, gr = k1 + p;
    *G = eomi_dalloc(m->al, (size_t)gr * s + 1);
    *rhs = eomi_dalloc(m->al, (size_t)gr + 1);
    if (!*G || !*rhs)
        return EOM_ERR_NOMEM;
    la_gemm('T', 'T', k1, s, n6, 1.0, e->N1, n6, e->rows[ROWS_DEFLECTION], s, 0.0, *G, gr);
    for (int k = 0; k < p; k++)
        (*G)[k1 + k + (size_t)g->row[k] * gr] = 1.0;
    la_gemm('T', 'N', k1, 1, n6, -1.0, e->N1, n6, e->F, n6, 0.0, *rhs, gr);
    for (int k = 0; k < p; k++)
        (*rhs)[k1 + k] = g->value[k];
    return EOM_OK;
}

/* la_dependent_rows for a sparse A (m x n): the left null space of A is
 * Q(:, r:) of A E = Q R (the same rank rule as la_null on A^T). */
static int sparse_dependent_rows(const eomi_allocator *al, const la_sp *A, int *dep, int *ndep)
{
    int m = A->m;
    memset(dep, 0, (size_t)m * sizeof *dep);
    *ndep = 0;
    if (m == 0)
        return EOM_OK;
    la_sqr f;
    int st = la_sqr_factor(al, A, &f);
    if (!st)
        st = la_sqr_null_rows(&f, 1e-8, dep);
    *ndep = m - f.rank;
    la_sqr_free(al, &f);
    return st;
}

/* When stiffness is needed to share the loads and the elastic rows are
 * themselves dependent (rank H < s), say which items share them. */
static int warn_indeterminate(const eomi_model *m, const eomi_eqs *e)
{
    int n6 = e->n6, s = e->nrow[ROWS_DEFLECTION];
    if (s == 0)
        return EOM_OK;
    int *dep = eomi_alloc(m->al, (size_t)s * sizeof *dep);
    if (!dep)
        return EOM_ERR_NOMEM;
    int ndep = 0;
    int st = e->sparse ? sparse_dependent_rows(m->al, &e->sH, dep, &ndep)
                       : la_dependent_rows(m->al, s, n6, e->rows[ROWS_DEFLECTION], s, dep, &ndep);
    if (!st && ndep > 0) {
        char list[800];
        size_t used = 0;
        list[0] = 0;
        eomi_list_items(m, ROWS_DEFLECTION, dep, list, sizeof list, &used);
        st = eomi_warn(m->sys, "the flexible items are statically indeterminate (their preloads "
                               "follow from their stiffnesses): %s", list);
    }
    eomi_free(m->al, dep);
    return st;
}

/* Which branch of method.md 5 applies, and its solution.  The rank of
 * [J^T H^T; 0 S] is full exactly when J has full row rank and
 * [N1^T H^T; S] full column rank. */
static int solve_branch(const eomi_model *m, eomi_eqs *e, const given_preloads *g)
{
    int q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION];
    int full_J = e->fJ.rank == q, st = EOM_OK, guess = 0;
    if (q + s == 0)
        return EOM_OK;
    if (full_J && s == 0)
        return constraint_forces(m, e, NULL); /* rigid: nothing deflects */
    if (full_J) {
        double *G = NULL, *rhs = NULL;
        int rank = 0;
        st = free_equilibrium(m, e, g, &G, &rhs);
        if (!st)
            st = la_rank(m->al, e->k1 + g->p, s, G, e->k1 + g->p, &rank);
        if (!st && rank == s)
            st = solve_determinate(m, e, g, G, e->k1 + g->p, rhs);
        eomi_free(m->al, G);
        eomi_free(m->al, rhs);
        if (st || rank == s)
            return st;
        if ((st = warn_indeterminate(m, e)))
            return st;
        int regular = 0;
        st = solve_reduced(m, e, g, &regular);
        if (st || regular)
            return st;
    }
    st = solve_indeterminate(m, e, g, &guess);
    if (!st && guess)
        st = eomi_warn(m->sys, "some preloads cannot be found uniquely: the preloads are a "
                               "minimum-norm best guess");
    return st;
}

/* ---- the structured path ----
 *
 * The same branches, decided and solved with sparse QR factorisations of
 * the full (not reduced) systems, which are sparse:
 *   determinate:   [J^T H^T; 0 S] of full column rank, lambda its
 *                  least-squares solution; the deflection from
 *                  [J 0; K_e H^T S^T P; P S H P] when it has full column rank
 *                  (then its solution is the minimum-norm one);
 *   indeterminate: the augmented matrix of method.md 5 when regular.
 * A rank-deficient deflection system or a singular augmented one (EoM's
 * minimum-norm best guess) returns EOMI_FALLBACK: the dense path takes
 * over.  J has full row rank here (constraints_sparse). */

/* Triplets of J (transposed or not) at (r0, c0). */
static int trip_sparse(const eomi_allocator *al, la_trip *t, const la_sp *A, int trans, int r0,
                       int c0, double s)
{
    for (int c = 0; c < A->n; c++)
        for (la_index k = A->p[c]; k < A->p[c + 1]; k++) {
            int i = (int)A->i[k];
            if (la_trip_add(al, t, trans ? r0 + c : r0 + i, trans ? c0 + i : c0 + c, s * A->x[k]))
                return EOM_ERR_NOMEM;
        }
    return EOM_OK;
}

/* Rows of H that belong to given springs: k_k times H row g->row[k], as
 * triplets of H^T S^T P at (r0, c0) (trans 1: n6 x p) or P S H (trans 0). */
static int trip_given(const eomi_allocator *al, la_trip *t, const eomi_eqs *e,
                      const given_preloads *g, int trans, int r0, int c0)
{
    const la_sp *H = &e->sH;
    for (int k = 0; k < g->p; k++)
        for (int c = 0; c < H->n; c++)
            for (la_index p = H->p[c]; p < H->p[c + 1]; p++)
                if (H->i[p] == g->row[k] &&
                    la_trip_add(al, t, trans ? r0 + c : r0 + k, trans ? c0 + k : c0 + c,
                                g->k[k] * H->x[p]))
                    return EOM_ERR_NOMEM;
    return EOM_OK;
}

/* Factors the matrix of the triplets; *full = rank equals its columns. */
static int factor_trip(const eomi_allocator *al, const la_trip *t, la_sqr *f, int *full)
{
    la_sp A;
    int st = la_sp_from_trips(al, t, 1, &A);
    if (st)
        return st;
    st = la_sqr_factor(al, &A, f);
    *full = !st && f->rank == A.n;
    la_sp_free(al, &A);
    return st;
}

/* The deflection of a determinate system, lambda_J known. */
static int sparse_deflection(const eomi_model *m, eomi_eqs *e, const given_preloads *g)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], p = g->p, rows = q + n6 + p;
    la_trip t;
    la_sqr f;
    memset(&f, 0, sizeof f);
    la_trip_init(&t, rows, n6 + p);
    double *rhs = eomi_dalloc(al, (size_t)rows), *x = eomi_dalloc(al, (size_t)(n6 + p) + 1);
    int st = EOM_ERR_NOMEM, full = 0;
    if (!rhs || !x || trip_sparse(al, &t, &e->sJ, 0, 0, 0, 1.0) ||
        trip_sparse(al, &t, &e->sKe, 0, q, 0, 1.0) || trip_given(al, &t, e, g, 1, q, n6) ||
        trip_given(al, &t, e, g, 0, q + n6, 0))
        goto done;
    for (int k = 0; k < p; k++)
        if (la_trip_add(al, &t, q + n6 + k, n6 + k, g->k[k]))
            goto done;
    if ((st = factor_trip(al, &t, &f, &full)))
        goto done;
    if (!full) {
        st = EOMI_FALLBACK;
        goto done;
    }
    for (int i = 0; i < n6; i++)
        rhs[q + i] = -e->F[i];
    la_sp_mul('T', -1.0, &e->sJ, 1, e->lambda, q, 1.0, rhs + q, n6);
    for (int k = 0; k < p; k++)
        rhs[q + n6 + k] = g->value[k];
    if ((st = la_sqr_lstsq(al, &f, 1, rhs, rows, x, n6 + p)))
        goto done;
    for (int i = 0; i < n6; i++)
        e->defl[i] = -x[i];
done:
    la_trip_free(al, &t);
    la_sqr_free(al, &f);
    eomi_free(al, rhs);
    eomi_free(al, x);
    return st;
}

/* Determinate when [J^T H^T; 0 S] has full column rank. */
static int sparse_determinate(const eomi_model *m, eomi_eqs *e, const given_preloads *g,
                              int *determinate)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION], p = g->p;
    la_trip t;
    la_sqr f;
    memset(&f, 0, sizeof f);
    la_trip_init(&t, n6 + p, q + s);
    double *rhs = eomi_dalloc(al, (size_t)(n6 + p));
    int st = EOM_ERR_NOMEM;
    if (!rhs || trip_sparse(al, &t, &e->sJ, 1, 0, 0, 1.0) ||
        trip_sparse(al, &t, &e->sH, 1, 0, q, 1.0))
        goto done;
    for (int k = 0; k < p; k++)
        if (la_trip_add(al, &t, n6 + k, q + g->row[k], 1.0))
            goto done;
    if ((st = factor_trip(al, &t, &f, determinate)) || !*determinate)
        goto done;
    note_cond(e, la_sqr_diag_cond(&f));
    for (int i = 0; i < n6; i++)
        rhs[i] = -e->F[i];
    for (int k = 0; k < p; k++)
        rhs[n6 + k] = g->value[k];
    st = la_sqr_lstsq(al, &f, 1, rhs, n6 + p, e->lambda, q + s);
done:
    la_trip_free(al, &t);
    la_sqr_free(al, &f);
    eomi_free(al, rhs);
    return st;
}

/* The regular augmented system, solved by sparse QR. */
static int sparse_augmented(const eomi_model *m, eomi_eqs *e, const given_preloads *g)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION], p = g->p;
    int N = q + n6 + p;
    la_trip t;
    la_sqr f;
    memset(&f, 0, sizeof f);
    la_trip_init(&t, N, N);
    double *rhs = eomi_dalloc(al, (size_t)N), *sol = eomi_dalloc(al, (size_t)N);
    double *Hx = eomi_dalloc(al, (size_t)s + 1);
    int st = EOM_ERR_NOMEM, full = 0;
    if (!rhs || !sol || !Hx || trip_sparse(al, &t, &e->sJ, 0, 0, q, 1.0) ||
        trip_sparse(al, &t, &e->sJ, 1, q, 0, 1.0) || trip_sparse(al, &t, &e->sKe, 0, q, q, 1.0) ||
        trip_given(al, &t, e, g, 1, q, q + n6) || trip_given(al, &t, e, g, 0, q + n6, q))
        goto done;
    for (int k = 0; k < p; k++)
        if (la_trip_add(al, &t, q + n6 + k, q + n6 + k, g->k[k]))
            goto done;
    if ((st = factor_trip(al, &t, &f, &full)))
        goto done;
    if (!full) {
        st = EOMI_FALLBACK;
        goto done;
    }
    if ((st = warn_indeterminate(m, e)))
        goto done;
    for (int i = 0; i < n6; i++)
        rhs[q + i] = -e->F[i];
    for (int k = 0; k < p; k++)
        rhs[q + n6 + k] = g->value[k];
    if ((st = la_sqr_lstsq(al, &f, 1, rhs, N, sol, N)))
        goto done;
    memcpy(e->lambda, sol, (size_t)q * sizeof(double));
    const double *x = sol + q, *d = sol + q + n6;
    /* lambda_H = K_s H x + S^T P d */
    la_sp_mul('N', 1.0, &e->sH, 1, x, n6, 0.0, Hx, s);
    la_sp_mul('N', 1.0, &e->sKs, 1, Hx, s, 0.0, e->lambda + q, s);
    for (int k = 0; k < p; k++)
        e->lambda[q + g->row[k]] += g->k[k] * d[k];
    for (int i = 0; i < n6; i++)
        e->defl[i] = -x[i];
done:
    la_trip_free(al, &t);
    la_sqr_free(al, &f);
    eomi_free(al, rhs);
    eomi_free(al, sol);
    eomi_free(al, Hx);
    return st;
}

static int solve_branch_sparse(const eomi_model *m, eomi_eqs *e, const given_preloads *g)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION];
    if (q + s == 0)
        return EOM_OK;
    if (s == 0) {
        /* rigid: J^T lambda_J = -F, J of full row rank */
        double *c = eomi_dalloc(m->al, (size_t)n6 + 1);
        if (!c)
            return EOM_ERR_NOMEM;
        for (int i = 0; i < n6; i++)
            c[i] = -e->F[i];
        int st = la_sqr_lstsq(m->al, &e->qJ, 1, c, n6, e->lambda, q);
        eomi_free(m->al, c);
        return st;
    }
    int determinate = 0;
    int st = sparse_determinate(m, e, g, &determinate);
    if (st)
        return st;
    if (determinate)
        return sparse_deflection(m, e, g);
    return sparse_augmented(m, e, g);
}

/* Springs of known preload report exactly the given value (the solution
 * reproduces it only to round-off). */
static int solve_preloads(const eomi_model *m, eomi_eqs *e, const given_preloads *g)
{
    int st = e->sparse ? solve_branch_sparse(m, e, g) : solve_branch(m, e, g);
    for (int k = 0; !st && k < g->p; k++)
        e->lambda[e->nrow[ROWS_CONSTRAINT] + g->row[k]] = g->value[k];
    return st;
}

/* The preloads come from a system of condition about e->preload_cond:
 * warn when eps times it exceeds the accuracy bound, naming the items that
 * carry preloads. */
static int warn_preload_accuracy(const eomi_model *m, const eomi_eqs *e)
{
    double err = DBL_EPSILON * e->preload_cond;
    if (!(err > EOMI_ACCURACY_RTOL))
        return EOM_OK;
    int q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION];
    int *all = eomi_alloc(m->al, (size_t)(q + s + 1) * sizeof *all);
    if (!all)
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory");
    for (int i = 0; i < q + s; i++)
        all[i] = 1;
    char list[800];
    size_t used = 0;
    list[0] = 0;
    eomi_list_items(m, ROWS_CONSTRAINT, all, list, sizeof list, &used);
    eomi_list_items(m, ROWS_DEFLECTION, all, list, sizeof list, &used);
    eomi_free(m->al, all);
    return eomi_warn(m->sys,
                     "accuracy lost finding the preloads: the equilibrium they solve has a "
                     "condition number of about %.1e, so they have a relative error of about "
                     "%.1e (nearly parallel load paths?); among: %s",
                     e->preload_cond, err, list);
}

int eomi_preload(const eomi_model *m, eomi_eqs *e)
{
    given_preloads g;
    int st = collect_given(m, &g);
    if (!st)
        st = solve_preloads(m, e, &g);
    free_given(m->al, &g);
    if (st == EOM_ERR_NOMEM)
        return eomi_error(m->sys, st, "out of memory finding the preloads");
    if (st == EOM_ERR_NUMERICAL)
        return eomi_error(m->sys, st, "a linear-algebra routine failed finding the preloads");
    if (st)
        return st; /* including EOMI_FALLBACK */
    st = check_equilibrium(m, e);
    return st ? st : warn_preload_accuracy(m, e);
}
