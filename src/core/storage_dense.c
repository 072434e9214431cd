/* libeom core: the dense storage of the pipeline (storage.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * All matrices dense, column-major, over the n6 = 6 * nbody body
 * coordinates (ground's columns dropped); LAPACK's pivoted QR of J^T and of
 * (J_nh N1)^T (constraints), the preload systems reduced to the free
 * directions N1 (method.md 5), and the products of the elimination as
 * dense matrix products.  This storage handles every model.
 */
#include <math.h>
#include <string.h>

#include "core/storage.h"
#include "linalg/la.h"

/* ---- preload solves (method.md 5) ---- */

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
 * NULL), exact when J has full row rank; otherwise the least-squares one
 * in the weighted norm |D r| (forces times L: moments, like the rotation
 * rows), the basic solution of fJ's pivots on redundant rows. */
static int constraint_forces(const eomi_model *m, eomi_eqs *e, const double *extra)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT];
    double *c = eomi_dalloc(m->al, (size_t)n6 + 1);
    if (!c)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < n6; i++)
        c[i] = -e->F[i] - (extra ? extra[i] : 0.0);
    /* fJ factors (S J D)^T: (S J D)^T mu = D c and lambda_J = S mu (exact:
     * S and D are powers of 2) */
    eomi_null_scale_rows(e->null_len, n6, 1, c, n6);
    int st = la_qr_solve_transpose(m->al, &e->fJ, 1, c, n6, e->lambda, q);
    eomi_free(m->al, c);
    if (!st)
        eomi_force_rows_scale(eomi_row_length(e->null_len), q, n6, e->rows[ROWS_CONSTRAINT], q, 1,
                              e->lambda, q);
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
    eomi_note_preload_cond(e, cond);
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

/* ---- constraints ---- */

/* The QR of (S J D)^T (D = eomi_null_scale_*'s weights: J's columns of
 * like size in any units; S = eomi_force_rows_scale's: its rows of like
 * size too, method.md "Weighted null space"), and from it N1 =
 * orthonormalise(D null(S J D)).  S and D are powers of 2, so S J D is
 * exact and the pivoted QR decides the rank, the dependences and their
 * pivots relative to the weighted rows and columns; the multipliers and W
 * are solved through the same factor (constraint_forces, dense_minnorm_J).
 * With D = I (the model's length 1) N1 is the factor's null space as it
 * is; below a length of 2^10 S = I and the orthonormalisation is the
 * Householder Q's (eomi_null_full: its eps L error is small there). */
static int factor_j(const eomi_allocator *al, eomi_eqs *e)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], weighted = e->null_len != 1.0;
    const double *J = e->rows[ROWS_CONSTRAINT];
    double *JD = NULL;
    if (weighted) {
        if (!(JD = la_scratch(al, (size_t)q * n6 + 1)))
            return EOM_ERR_NOMEM;
        la_copy(q, n6, J, q, JD, q);
        eomi_null_scale_cols(e->null_len, q, n6, JD, q);
        eomi_force_rows_scale(eomi_row_length(e->null_len), q, n6, J, q, n6, JD, q);
    }
    int st = la_qr_factor(al, q, n6, weighted ? JD : J, q, &e->fJ);
    eomi_free(al, JD);
    if (st)
        return st;
    e->rankJ = e->fJ.rank;
    int k1 = e->k1 = n6 - e->fJ.rank;
    if (!(e->N1 = e->N1own = eomi_dalloc(al, (size_t)n6 * k1 + 1)))
        return EOM_ERR_NOMEM;
    la_copy(n6, k1, la_qr_null(&e->fJ), n6, e->N1own, n6);
    if (!weighted)
        return EOM_OK;
    eomi_null_scale_rows(e->null_len, n6, k1, e->N1own, n6);
    return la_orthonormalise(al, n6, k1, e->N1own, n6,
                             eomi_null_full(e->null_len) ? LA_ORTH_ROWS : LA_ORTH_HOUSEHOLDER);
}

/* The QR of (J_nh N1)^T, its rank decided where that is invariant to
 * units.  N1 = orthonormalise(D N1w) = D N1w R^-1 (factor_j; N1w the
 * weighted factor's null space, R regular), so J_nh N1 has the rank of
 * (J_nh D) N1w, whose rows, like J D's columns, are of like size in any
 * units and whose round-off eomi_nh_rank_floor bounds from the weighted
 * factor: the rank is decided there, against that floor, and JN is
 * factored with it.  J_nh N1 itself is not comparable with the floor:
 * R^-1 shrinks its rows by up to the weight (the bicycle with lengths in
 * units of 1e-8 m had both nonholonomic rows under the floor).  Without
 * weights the two matrices are one. */
static int factor_nh(const eomi_allocator *al, eomi_eqs *e, const double *JN)
{
    int n6 = e->n6, t = e->nrow[ROWS_NH], k1 = e->k1;
    const double *Jnh = e->rows[ROWS_NH];
    double floor = eomi_nh_rank_floor(e->nrow[ROWS_CONSTRAINT], n6, la_qr_diag_cond(&e->fJ),
                                      eomi_weighted_row_size(e->null_len, t, n6, Jnh, t));
    if (e->null_len == 1.0 || t == 0)
        return la_qr_factor_floor(al, t, k1, JN, t, floor, &e->fN);
    double *JD = la_scratch(al, (size_t)t * (n6 + k1) + 1), *JNw = JD + (size_t)t * n6;
    if (!JD)
        return EOM_ERR_NOMEM;
    la_copy(t, n6, Jnh, t, JD, t);
    eomi_null_scale_cols(e->null_len, t, n6, JD, t);
    la_gemm('N', 'N', t, k1, n6, 1.0, JD, t, la_qr_null(&e->fJ), n6, 0.0, JNw, t);
    int rank = 0, st = la_rank_floor(al, t, k1, JNw, t, floor, &rank);
    eomi_free(al, JD);
    return st ? st : la_qr_factor_rank(al, t, k1, JN, t, rank, &e->fN);
}

/* QR of (S J D)^T (its rank, the multipliers, the dependences), N1 (above),
 * the QR of (J_nh N1)^T, and N2 = N1 null(J_nh N1). */
static int factor_afresh(const eomi_model *m, eomi_eqs *e)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, t = e->nrow[ROWS_NH];
    int st = factor_j(al, e);
    if (st)
        return st;
    double *JN = eomi_dalloc(al, (size_t)t * e->k1 + 1);
    if (!JN)
        return EOM_ERR_NOMEM;
    la_gemm('N', 'N', t, e->k1, n6, 1.0, e->rows[ROWS_NH], t, e->N1, n6, 0.0, JN, t);
    st = factor_nh(al, e, JN);
    eomi_free(al, JN);
    if (st)
        return st;
    e->k2 = e->k1 - e->fN.rank;
    e->N2 = eomi_dalloc(al, (size_t)n6 * e->k2 + 1);
    if (!e->N2)
        return EOM_ERR_NOMEM;
    la_gemm('N', 'N', n6, e->k2, e->k1, 1.0, e->N1, n6, la_qr_null(&e->fN), e->k1, 0.0, e->N2, n6);
    return EOM_OK;
}

/* ---- the factorisation kept for eom_linearise_into (eomi_factor_cache,
 * kept or made by constraints.c's eomi_factor_kept) ---- */

/* The factorisation depends on n6, J, J_nh and N1's weights only: equal
 * bits, equal factors.  (Bits, not values: -0 and 0, or two NaN, are not
 * taken as the same.)  The model's length is compared too: a load moved
 * far can change it and leave J as it was. */
static int cache_fits(const eomi_factor_cache *c, const eomi_eqs *e)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    return !c->sparse && c->n6 == n6 && c->q == q && c->t == t && c->null_len == e->null_len &&
           memcmp(c->J, e->rows[ROWS_CONSTRAINT], (size_t)q * n6 * sizeof(double)) == 0 &&
           memcmp(c->Jnh, e->rows[ROWS_NH], (size_t)t * n6 * sizeof(double)) == 0;
}

/* e's factors lent from c: they are only read (the call's N1 is never
 * written on the dense path), and c outlives e (the cache is replaced only
 * by the factorisation of a later attempt, after e is freed), so nothing
 * is copied; factors_borrowed keeps eomi_eqs_free off them. */
static int take_cached(const eomi_allocator *al, eomi_factor_cache *c, eomi_eqs *e)
{
    (void)al;
    e->fJ = c->fJ;
    e->fN = c->fN;
    e->N2 = c->N2;
    e->N1 = c->N1;
    e->N1own = NULL;
    e->factors_borrowed = 1;
    e->rankJ = e->fJ.rank;
    e->k1 = c->k1;
    e->k2 = c->k2;
    c->reuses++;
    return EOM_OK;
}

/* A new cache of e's factors in blocks of al, or NULL (out of memory). */
static eomi_factor_cache *make_cache(const eomi_allocator *al, const eomi_eqs *e)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    eomi_factor_cache *c = eomi_alloc(al, sizeof *c);
    if (!c)
        return NULL;
    c->al = *al;
    c->n6 = n6;
    c->q = q;
    c->t = t;
    c->k1 = e->k1;
    c->k2 = e->k2;
    c->null_len = e->null_len;
    c->J = la_dup(al, e->rows[ROWS_CONSTRAINT], (size_t)q * n6);
    c->Jnh = la_dup(al, e->rows[ROWS_NH], (size_t)t * n6);
    c->N2 = la_dup(al, e->N2, (size_t)n6 * e->k2 + 1);
    c->N1 = la_dup(al, e->N1, (size_t)n6 * e->k1 + 1);
    if (!c->J || !c->Jnh || !c->N2 || !c->N1 || la_qr_copy(al, &e->fJ, &c->fJ) ||
        la_qr_copy(al, &e->fN, &c->fN)) {
        eomi_factor_cache_free(c);
        return NULL;
    }
    return c;
}

static int dense_factor_constraints(const eomi_model *m, eomi_eqs *e)
{
    static const eomi_factor_ops ops = {cache_fits, take_cached, factor_afresh, make_cache};
    e->null_len = eomi_null_length(m);
    return eomi_factor_kept(m, e, &ops);
}

static int dense_redundant_rows(const eomi_allocator *al, const eomi_eqs *e, int *dep)
{
    return la_qr_dependent_rows(al, &e->fJ, dep);
}

/* Pivots of the pivoted QR of J^T: the largest is |R_00|. */
static int dense_near_rows(const eomi_allocator *al, const eomi_eqs *e, double rtol, int *dep)
{
    double ratio;
    return la_qr_near_dependent_rows(al, &e->fJ, rtol, dep, &ratio);
}

static void dense_copy_rows(const eomi_eqs *e, row_set set, const int *pos, int count,
                            double *out)
{
    int nrow = e->nrow[set];
    const double *R = e->rows[set];
    for (int c = 0; c < e->n6; c++)
        for (int i = 0; i < nrow; i++)
            if (pos[i] >= 0)
                out[pos[i] + (size_t)c * count] = R[i + (size_t)c * nrow];
}

static void dense_mul_rows(const eomi_eqs *e, row_set set, double alpha, int ncols,
                           const double *X, int ldx, double beta, double *Y, int ldy)
{
    int nrow = e->nrow[set];
    la_gemm('N', 'N', nrow, ncols, e->n6, alpha, e->rows[set], nrow, X, ldx, beta, Y, ldy);
}

static double dense_max_abs_rows(const eomi_eqs *e, row_set set)
{
    return la_maxabs(e->nrow[set], e->n6, e->rows[set], e->nrow[set]);
}

static int dense_dependent_rows(const eomi_allocator *al, const eomi_eqs *e, row_set set,
                                int *dep, int *ndep)
{
    int nrow = e->nrow[set];
    return la_dependent_rows(al, nrow, e->n6, e->rows[set], nrow, dep, ndep);
}

/* ---- preload branches ---- */

static int dense_rigid(const eomi_model *m, eomi_eqs *e)
{
    return constraint_forces(m, e, NULL);
}

/* Determinate when [N1^T H^T; S] has full column rank. */
static int dense_determinate(const eomi_model *m, eomi_eqs *e, const given_preloads *g,
                             int *determinate)
{
    int s = e->nrow[ROWS_DEFLECTION], gr = e->k1 + g->p, rank = 0;
    double *G = NULL, *rhs = NULL;
    int st = free_equilibrium(m, e, g, &G, &rhs);
    if (!st)
        st = la_rank(m->al, gr, s, G, gr, &rank);
    *determinate = !st && rank == s;
    if (*determinate)
        st = solve_determinate(m, e, g, G, gr, rhs);
    eomi_free(m->al, G);
    eomi_free(m->al, rhs);
    return st;
}

/* r and a of the equilibrium check over the dense rows of J and H. */
static void dense_equilibrium_terms(const eomi_eqs *e, double *r, double *a)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION];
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
}

/* ---- elimination ---- */

/* The null space of J_r = [J 0; -JV J; 0 J_nh], split into q and w rows. */
static int dense_inconsistent_w(const eomi_allocator *al, const eomi_eqs *e, bases *b)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    int rows = 2 * q + t, cols = 2 * n6;
    const double *J = e->rows[ROWS_CONSTRAINT], *Jnh = e->rows[ROWS_NH];
    double *Jr = eomi_dalloc(al, (size_t)rows * cols);
    double *JV = eomi_dalloc(al, (size_t)q * n6);
    if (!Jr || !JV) {
        eomi_free(al, Jr);
        eomi_free(al, JV);
        return EOM_ERR_NOMEM;
    }
    la_gemm('N', 'N', q, n6, n6, 1.0, J, q, e->V, n6, 0.0, JV, q);
    for (int c = 0; c < n6; c++) {
        for (int r = 0; r < q; r++) {
            Jr[r + (size_t)c * rows] = J[r + (size_t)c * q];
            Jr[q + r + (size_t)c * rows] = -JV[r + (size_t)c * q];
            Jr[q + r + (size_t)(n6 + c) * rows] = J[r + (size_t)c * q];
        }
        for (int r = 0; r < t; r++)
            Jr[2 * q + r + (size_t)(n6 + c) * rows] = Jnh[r + (size_t)c * t];
    }
    eomi_free(al, JV);
    double *R = NULL;
    int k;
    int st = la_null(al, rows, cols, Jr, rows, &R, &k, NULL);
    eomi_free(al, Jr);
    if (st)
        return st;
    eomi_free(al, b->Rq);
    eomi_free(al, b->Rw);
    b->Rq = eomi_dalloc(al, (size_t)n6 * k);
    b->Rw = eomi_dalloc(al, (size_t)n6 * k);
    if (!b->Rq || !b->Rw) {
        eomi_free(al, R);
        return EOM_ERR_NOMEM;
    }
    la_copy(n6, k, R, cols, b->Rq, n6);
    la_copy(n6, k, R + n6, cols, b->Rw, n6);
    b->nr = k;
    eomi_free(al, R);
    return EOM_OK;
}

/* Fu and Fr have nin + nx columns: the inputs', then the item states'
 * forces (Fr zero there). */
static int dense_assemble(const eomi_allocator *al, eomi_eqs *e, bases *b, const double *Fu,
                          const double *Fr, int nin, int nx, eomi_ss *ss)
{
    int n6 = e->n6, k1 = b->k1, k2 = b->k2, nr = b->nr, nf = nin + nx;
    eomi_ss_set_sizes(b, nin, nx, ss);
    int nl = ss->nl, ns = ss->nr;
    ss->E = eomi_dalloc(al, (size_t)nl * ns);
    ss->A = eomi_dalloc(al, (size_t)nl * ns);
    ss->B = eomi_dalloc(al, (size_t)nl * nin);
    ss->Phi = eomi_dalloc(al, (size_t)n6 * ns);
    /* T1 and T2 are written whole before they are read */
    double *T1 = la_scratch(al, (size_t)n6 * nr);
    double *T2 = la_scratch(al, (size_t)n6 * nr);
    int st = EOM_ERR_NOMEM;
    if (!ss->E || !ss->A || !ss->B || !ss->Phi || !T1 || !T2)
        goto done;
    /* On N1's bases the first k1 rows of E and A's last k2 columns of
     * them are known exactly (eomi_kinematic_rows); on inconsistent_w's
     * they are products. */
    int kin = b->from_n1, cols = kin ? k1 : nr; /* the columns of V Rq - Rw formed */
    /* E = [N1^T Rq, 0; N2^T M Rw, -N2^T F_r; 0, 0] */
    if (kin)
        eomi_kinematic_rows(e, ss); /* finite or not, A and E are scanned whole after */
    else
        la_gemm('T', 'N', k1, nr, n6, 1.0, b->N1, n6, b->Rq, n6, 0.0, ss->E, nl);
    la_gemm('N', 'N', n6, nr, n6, 1.0, e->M, n6, b->Rw, n6, 0.0, T1, n6);
    la_gemm('T', 'N', k2, nr, n6, 1.0, b->N2, n6, T1, n6, 0.0, ss->E + k1, nl);
    la_gemm('T', 'N', k2, nf, n6, -1.0, b->N2, n6, Fr, n6, 0.0, ss->E + k1 + (size_t)nr * nl, nl);
    /* A = -[N1^T (V Rq - Rw), 0; N2^T (K Rq + C Rw), -N2^T F_u; 0, I] */
    /* V and C are often exactly zero (no reference motion, no dampers):
     * their products are then skipped, V Rq - Rw is -Rw, and on N1's
     * bases (W = 0) A's first k1 columns of the first k1 rows stay zero. */
    if (!(kin && b->v_zero)) {
        la_copy(n6, cols, b->Rw, n6, T1, n6);
        if (b->v_zero)
            la_negate(n6, cols, T1, n6);
        else
            la_gemm('N', 'N', n6, cols, n6, 1.0, e->V, n6, b->Rq, n6, -1.0, T1, n6);
        la_gemm('T', 'N', k1, cols, n6, -1.0, b->N1, n6, T1, n6, 0.0, ss->A, nl);
    }
    la_gemm('N', 'N', n6, nr, n6, 1.0, e->K, n6, b->Rq, n6, 0.0, T2, n6);
    if (!la_is_zero(n6, n6, e->C, n6))
        la_gemm('N', 'N', n6, nr, n6, 1.0, e->C, n6, b->Rw, n6, 1.0, T2, n6);
    la_gemm('T', 'N', k2, nr, n6, -1.0, b->N2, n6, T2, n6, 0.0, ss->A + k1, nl);
    la_gemm('T', 'N', k2, nf, n6, 1.0, b->N2, n6, Fu, n6, 0.0, ss->A + k1 + (size_t)nr * nl, nl);
    for (int i = 0; i < nin; i++) {
        ss->A[k1 + k2 + i + (size_t)(nr + i) * nl] = -1.0;
        ss->B[k1 + k2 + i + (size_t)i * nl] = 1.0;
    }
    la_copy(n6, nr, b->Rq, n6, ss->Phi, n6);
    st = EOM_OK;
done:
    eomi_free(al, T1);
    eomi_free(al, T2);
    return st;
}

static void dense_mul_V(const eomi_eqs *e, int ncols, const double *X, double *Y)
{
    la_gemm('N', 'N', e->n6, ncols, e->n6, 1.0, e->V, e->n6, X, e->n6, 0.0, Y, e->n6);
}

/* The minimum-norm solution W of J W = B through fJ, the factor of
 * (S J D)^T: D Z, Z the minimum-norm solution of (S J D) Z = S B, solves
 * J W = B; its part along null(J), N1 N1^T D Z, is then removed (N1
 * orthonormal), so that W is the same solution as without weights (the
 * raw matrices of orthonormal states stay those of an unweighted
 * factor). */
static int dense_minnorm_J(const eomi_allocator *al, const eomi_eqs *e, int ncols,
                           const double *B, int ldb, double *W, int ldw)
{
    int n6 = e->n6, k1 = e->k1, q = e->nrow[ROWS_CONSTRAINT];
    double srow = eomi_row_length(e->null_len);
    if (srow == 1.0) { /* S = I: no copy of B to scale */
        int st = la_qr_solve(al, &e->fJ, ncols, B, ldb, W, ldw);
        if (st || e->null_len == 1.0)
            return st;
    } else {
        double *SB = la_scratch(al, (size_t)q * ncols + 1); /* (S J D) Z = S B */
        if (!SB)
            return EOM_ERR_NOMEM;
        la_copy(q, ncols, B, ldb, SB, q);
        eomi_force_rows_scale(srow, q, n6, e->rows[ROWS_CONSTRAINT], q, ncols, SB, q);
        int st = la_qr_solve(al, &e->fJ, ncols, SB, q, W, ldw);
        eomi_free(al, SB);
        if (st)
            return st;
    }
    eomi_null_scale_rows(e->null_len, n6, ncols, W, ldw);
    if (k1 == 0) /* null(J) = {0}: D Z is the only solution */
        return EOM_OK;
    double *T = la_scratch(al, (size_t)k1 * ncols + 1);
    if (!T)
        return EOM_ERR_NOMEM;
    la_gemm('T', 'N', k1, ncols, n6, 1.0, e->N1, n6, W, ldw, 0.0, T, k1);
    la_gemm('N', 'N', n6, ncols, k1, -1.0, e->N1, n6, T, k1, 1.0, W, ldw);
    eomi_free(al, T);
    return EOM_OK;
}

static int dense_add_n1_nh(const eomi_allocator *al, const eomi_eqs *e, int ncols,
                           const double *B, int ldb, double *W, int ldw)
{
    int n6 = e->n6, k1 = e->k1;
    double *beta = eomi_dalloc(al, (size_t)k1 * ncols + 1);
    if (!beta)
        return EOM_ERR_NOMEM;
    int st = la_qr_solve(al, &e->fN, ncols, B, ldb, beta, k1);
    if (!st)
        la_gemm('N', 'N', n6, ncols, k1, 1.0, e->N1, n6, beta, k1, 1.0, W, ldw);
    eomi_free(al, beta);
    return st;
}

/* [Rq; Rw] = [N1 0; W N2] formed whole; W is Rw's first k1 columns.
 * Without reference motion (V = 0) W is exactly zero (the minimum-norm
 * solution of J W = 0) and is not solved for: *W stays NULL and Rw's
 * first k1 columns keep the allocator's zeros. */
static int dense_init_bases(const eomi_allocator *al, const eomi_eqs *e, bases *b, double **W)
{
    int n6 = e->n6, k1 = b->k1, nr = b->nr;
    b->Rq = eomi_dalloc(al, (size_t)n6 * nr + 1);
    b->Rw = eomi_dalloc(al, (size_t)n6 * nr + 1);
    b->v_zero = la_is_zero(n6, n6, e->V, n6);
    *W = b->v_zero ? NULL : b->Rw;
    if (!b->Rq || !b->Rw)
        return EOM_ERR_NOMEM;
    la_copy(n6, k1, e->N1, n6, b->Rq, n6);
    la_copy(n6, b->k2, e->N2, n6, b->Rw + (size_t)k1 * n6, n6);
    return EOM_OK;
}

const eomi_storage eomi_storage_dense = {
    .name = "dense",
    .factor_constraints = dense_factor_constraints,
    .redundant_rows = dense_redundant_rows,
    .near_dependent_rows = dense_near_rows,
    .copy_rows = dense_copy_rows,
    .mul_rows = dense_mul_rows,
    .max_abs_rows = dense_max_abs_rows,
    .dependent_rows = dense_dependent_rows,
    .rigid_forces = dense_rigid,
    .determinate = dense_determinate,
    .regular = solve_reduced,
    .best_guess = solve_indeterminate,
    .equilibrium_terms = dense_equilibrium_terms,
    .mul_V = dense_mul_V,
    .minnorm_J = dense_minnorm_J,
    .add_n1_nh = dense_add_n1_nh,
    .init_bases = dense_init_bases,
    .inconsistent_w = dense_inconsistent_w,
    .assemble = dense_assemble,
};
