/* libeom core: the structured storage of the pipeline (storage.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * J, J_nh, H, K_s and the n6 x n6 matrices M, K_e, K, C, V in compressed
 * columns (equations.c), one sparse QR of J^T (SuiteSparseQR; of the
 * weighted (S J D)^T when the model's length L is not 1: "N1's weights"
 * below) whose Q is applied in Householder form, and the preload systems
 * factored whole
 * (docs/performance.md).  What it cannot do (rank J < q, EoM's
 * minimum-norm best guess, a rank-deficient deflection system, an
 * inconsistent W) returns EOMI_FALLBACK.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "core/storage.h"
#include "linalg/la.h"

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

/* ---- constraints and rows ---- */

/* The rows of a set, stored. */
static const la_sp *sparse_rows(const eomi_eqs *e, row_set set)
{
    return set == ROWS_CONSTRAINT ? &e->sJ : set == ROWS_NH ? &e->sJnh : &e->sH;
}

static void sparse_mul_rows(const eomi_eqs *e, row_set set, double alpha, int ncols,
                            const double *X, int ldx, double beta, double *Y, int ldy)
{
    la_sp_mul('N', alpha, sparse_rows(e, set), ncols, X, ldx, beta, Y, ldy);
}

static double sparse_max_abs_rows(const eomi_eqs *e, row_set set)
{
    const la_sp *A = sparse_rows(e, set);
    double big = 0;
    for (la_index k = 0; k < A->p[A->n]; k++)
        big = fmax(big, fabs(A->x[k]));
    return big;
}

static void sparse_copy_rows(const eomi_eqs *e, row_set set, const int *pos, int count,
                             double *out)
{
    const la_sp *A = sparse_rows(e, set);
    for (int c = 0; c < A->n; c++)
        for (la_index p = A->p[c]; p < A->p[c + 1]; p++)
            if (pos[A->i[p]] >= 0)
                out[pos[A->i[p]] + (size_t)c * count] = A->x[p];
}

static int sparse_dependent_set(const eomi_allocator *al, const eomi_eqs *e, row_set set,
                                int *dep, int *ndep)
{
    return sparse_dependent_rows(al, sparse_rows(e, set), dep, ndep);
}

static int sparse_near_rows(const eomi_allocator *al, const eomi_eqs *e, double rtol, int *dep)
{
    return la_sqr_near_dependent_cols(al, &e->qJ, rtol, dep);
}

/* N1's storage, with room for Phi = [N1 0] (k2 <= k1 columns of N2, one
 * per input), which takes it over: pages not touched cost nothing, and
 * fresh ones (n1_zeroed) need no clearing. */
static int alloc_n1(const eomi_allocator *al, eomi_eqs *e)
{
    e->n1_cols = 2 * e->k1 + e->nrow[ROWS_ACTUATOR];
    e->N1own = la_lazy(al, (size_t)e->n6 * e->n1_cols, &e->n1_zeroed);
    e->N1 = e->N1own;
    return e->N1own ? EOM_OK : EOM_ERR_NOMEM;
}

/* The structured path: one sparse QR of J^T, A E = Q R, gives
 * N1 = Q [0; I] (formed by applying Q to the last k1 unit vectors);
 * null(J_nh N1) comes from a dense QR of the small (J_nh N1)^T, and
 * N2 = Q [0; null(J_nh N1)].  Redundant rows of J fall back to the dense
 * path: the preload solves here need J of full row rank.  Redundant rows
 * of J_nh only lower the rank of the small dense factor (k2 = k1 - its
 * rank), as on the dense path, which names them the same way. */
/* The largest 2-norm of the rows of A D (D the weights of len); work
 * holds A->m doubles. */
static double sparse_row_sums(const la_sp *A, double len, double scale, double *work)
{
    memset(work, 0, (size_t)A->m * sizeof *work);
    for (int c = 0; c < A->n; c++)
        for (la_index k = A->p[c]; k < A->p[c + 1]; k++) {
            double x = A->x[k] * eomi_null_weight(len, c) / scale;
            work[A->i[k]] += x * x;
        }
    double big = 0;
    for (int i = 0; i < A->m; i++)
        big = fmax(big, work[i]);
    return scale * sqrt(big);
}

/* The plain sums, or where they overflowed or underflowed (la_norm_plain)
 * the sums of the entries over the largest modulus. */
static double sparse_row_size(const la_sp *A, double len, double *work)
{
    double size = sparse_row_sums(A, len, 1.0, work), top = 0;
    if (la_norm_plain(size))
        return size;
    for (int c = 0; c < A->n; c++)
        for (la_index k = A->p[c]; k < A->p[c + 1]; k++)
            top = fmax(top, fabs(A->x[k] * eomi_null_weight(len, c)));
    return top > 0 && top <= DBL_MAX ? sparse_row_sums(A, len, top, work) : size;
}

/* ---- N1's weights (docs/method.md "Weighted null space") ----
 *
 * With the model's length L not 1 the factor is of (S J D)^T, D and S
 * constraints.c's weights (exact: powers of 2, and the pattern of J^T),
 * whose null space N1w = Q [0; I] is orthonormal; N1 = D N1w / L (the
 * rotation rows of N1w divided by L, the translation rows as they are:
 * exact) spans null(J) exactly, with entries of at most 1.  Every product
 * with N1 stays one through Q: N1^T X = [0 I] Q^T (D X / L), and the
 * kinematic rows take N1's left inverse N1w^T L D^-1, so that they stay
 * [I 0] exactly.  With L = 1, D = S = I and nothing here runs. */

/* The row weights: of D (WEIGH_D), of D / L (WEIGH_N1, N1's rows) or of
 * L D^-1 (WEIGH_N1_INV), for the coordinates j % 6 = 0 .. 5. */
enum { WEIGH_D, WEIGH_N1, WEIGH_N1_INV };

static void row_weights(double len, int kind, double w[6])
{
    for (int j = 0; j < 6; j++) {
        double d = eomi_null_weight(len, j);
        w[j] = kind == WEIGH_D ? d : kind == WEIGH_N1 ? d / len : len / d;
    }
}

/* X's rows (n6 x ncols) times the weights of kind. */
static void weigh_rows(const eomi_eqs *e, int kind, int ncols, double *X, int ldx)
{
    if (e->null_len == 1.0)
        return;
    double w[6];
    row_weights(e->null_len, kind, w);
    for (int j = 0; j < ncols; j++)
        for (int r = 0; r < e->n6; r++)
            X[r + (size_t)j * ldx] *= w[r % 6];
}

/* The rows of rows[0 .. nrows) that D / L weighs (rotations: the others
 * have the weight 1 in D / L and L D^-1), into out; their count. */
static int rotation_rows(const eomi_eqs *e, const int *rows, int nrows, int *out)
{
    double w[6];
    row_weights(e->null_len, WEIGH_N1, w);
    int n = 0;
    for (int t = 0; t < nrows; t++)
        if (w[rows[t] % 6] != 1.0)
            out[n++] = rows[t];
    return n;
}

/* The rows rot[0 .. nrot) of X (ncols columns) times w. */
static void weigh_listed(const int *rot, int nrot, double w, int ncols, double *X, int ldx)
{
    for (int j = 0; j < ncols; j++) {
        double *col = X + (size_t)j * ldx;
        for (int t = 0; t < nrot; t++)
            col[rot[t]] *= w;
    }
}

/* Whether S is I (below a length of 2^10: eomi_row_length's rule), so
 * that nothing is scaled, copied or allocated for it. */
static int rows_unscaled(const eomi_eqs *e) { return eomi_row_length(e->null_len) == 1.0; }

/* S's diagonal (q, allocated), or NULL out of memory. */
static double *force_rows(const eomi_allocator *al, const eomi_eqs *e)
{
    double *s = eomi_dalloc(al, (size_t)e->nrow[ROWS_CONSTRAINT] + 1);
    if (s)
        eomi_force_rows_weights(eomi_row_length(e->null_len), &e->sJ, s);
    return s;
}

/* X (q x ncols) := S X. */
static int scale_force_rows(const eomi_allocator *al, const eomi_eqs *e, int ncols, double *X,
                            int ldx)
{
    if (rows_unscaled(e))
        return EOM_OK;
    double *s = force_rows(al, e);
    if (!s)
        return EOM_ERR_NOMEM;
    for (int j = 0; j < ncols; j++)
        for (int i = 0; i < e->nrow[ROWS_CONSTRAINT]; i++)
            X[i + (size_t)j * ldx] *= s[i];
    eomi_free(al, s);
    return EOM_OK;
}

/* (S J D)^T in At, J's transpose weighted. */
static int weighted_transpose(const eomi_allocator *al, const eomi_eqs *e, la_sp *At)
{
    int st = la_sp_transpose(al, &e->sJ, At);
    if (st || e->null_len == 1.0)
        return st;
    double *s = rows_unscaled(e) ? NULL : force_rows(al, e), w[6];
    if (!rows_unscaled(e) && !s)
        return EOM_ERR_NOMEM;
    row_weights(e->null_len, WEIGH_D, w);
    for (int c = 0; c < At->n; c++) /* column c of J^T: row c of J */
        for (la_index k = At->p[c]; k < At->p[c + 1]; k++)
            At->x[k] *= w[At->i[k] % 6] * (s ? s[c] : 1.0);
    eomi_free(al, s);
    return EOM_OK;
}

/* The QR of (J_nh N1)^T (JN, t x k1), its pivots against the floor of
 * J_nh D's rows: JN = (J_nh D) N1w / L, the matrix the dense path decides
 * the rank on (storage_dense.c's factor_nh) divided by L, so the floor is
 * too (exact). */
static int factor_nh(const eomi_allocator *al, eomi_eqs *e, const double *JN, double floor)
{
    int t = e->nrow[ROWS_NH], k1 = e->k1;
    return la_qr_factor_floor(al, t, k1, JN, t, floor / e->null_len, &e->fN);
}

static int factor_afresh(const eomi_model *m, eomi_eqs *e)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    la_sp At;
    int st = weighted_transpose(al, e, &At);
    if (st)
        return st;
    st = la_sqr_factor(al, &At, &e->qJ);
    la_sp_free(al, &At);
    if (st)
        return st;
    e->rankJ = e->qJ.rank;
    if (e->rankJ < q)
        return EOMI_FALLBACK;
    int k1 = e->k1 = n6 - q;
    if (alloc_n1(al, e))
        return EOM_ERR_NOMEM;
    if (!e->n1_zeroed)
        memset(e->N1own, 0, (size_t)n6 * k1 * sizeof *e->N1own);
    if (la_sqr_reach_null(&e->qJ))
        return EOM_ERR_NOMEM;
    if ((st = la_sqr_q_unit(&e->qJ, q, k1, e->N1own, n6, e->qJ.reach, e->qJ.nreach,
                            &e->n1_finite)))
        return st;
    if (e->null_len != 1.0) {
        /* N1 = D N1w / L (its rows outside qJ's reach are zeros); finite
         * stays: the entries only shrink */
        int *rot = eomi_alloc(al, ((size_t)e->qJ.nreach + 1) * sizeof *rot);
        if (!rot)
            return EOM_ERR_NOMEM;
        int nrot = rotation_rows(e, e->qJ.reach, e->qJ.nreach, rot);
        weigh_listed(rot, nrot, 1.0 / e->null_len, k1, e->N1own, n6);
        eomi_free(al, rot);
    }
    if (t == 0) {
        e->k2 = k1;
        e->N2 = e->N1own;
        e->n2_alias = 1;
        return EOM_OK;
    }
    /* room for the row sizes too (t more) */
    double *JN = eomi_dalloc(al, (size_t)t * (k1 + 1) + 1);
    if (!JN)
        return EOM_ERR_NOMEM;
    /* J_nh N1 = (J_nh D) N1w / L: the floor is of J_nh D's rows */
    double size = sparse_row_size(&e->sJnh, e->null_len, JN + (size_t)t * k1);
    la_sp_mul('N', 1.0, &e->sJnh, k1, e->N1, n6, 0.0, JN, t);
    double floor = eomi_nh_rank_floor(q, n6, la_sqr_diag_cond(&e->qJ), size);
    st = factor_nh(al, e, JN, floor);
    eomi_free(al, JN);
    if (st)
        return st;
    int k2 = e->k2 = k1 - e->fN.rank;
    if (!(e->N2 = eomi_dalloc(al, (size_t)n6 * k2 + 1)))
        return EOM_ERR_NOMEM;
    la_copy(k1, k2, la_qr_null(&e->fN), k1, e->N2 + q, n6);
    st = la_sqr_qmult(&e->qJ, 'N', k2, e->N2, n6); /* N2 = D Q [0; null(J_nh N1)] / L */
    weigh_rows(e, WEIGH_N1, k2, e->N2, n6);
    return st;
}

/* ---- the factorisation kept for eom_linearise_into (eomi_factor_cache) ----
 *
 * It depends on n6, J and J_nh only (their patterns and bits).  A kept one
 * is lent to the call (qJ is only read) rather than copied; N1, fN and N2
 * are copied, since the call changes or hands them over (N1 becomes Phi). */

static int cache_fits(const eomi_factor_cache *c, const eomi_eqs *e)
{
    return c->sparse && c->n6 == e->n6 && c->q == e->nrow[ROWS_CONSTRAINT] &&
           c->t == e->nrow[ROWS_NH] && c->null_len == e->null_len && la_sp_same(&c->sJ, &e->sJ) &&
           la_sp_same(&c->sJnh, &e->sJnh);
}

static int take_cached(const eomi_allocator *al, eomi_factor_cache *c, eomi_eqs *e)
{
    int n6 = e->n6;
    if (c->fallback) { /* rank J < q for this J: the dense path's (make_cache) */
        c->reuses++;
        return EOMI_FALLBACK;
    }
    e->qJ = c->qJ;
    e->qJ.al = al;
    e->qJ_borrowed = 1;
    e->rankJ = c->qJ.rank;
    e->k1 = c->k1;
    e->k2 = c->k2;
    if (alloc_n1(al, e))
        return EOM_ERR_NOMEM;
    memcpy(e->N1own, c->N1, (size_t)n6 * c->k1 * sizeof *c->N1);
    e->n1_finite = c->n1_finite;
    if (c->t == 0) {
        e->N2 = e->N1own;
        e->n2_alias = 1;
    } else if (la_qr_copy(al, &c->fN, &e->fN) ||
               !(e->N2 = la_dup(al, c->N2, (size_t)n6 * c->k2 + 1)))
        return EOM_ERR_NOMEM;
    c->reuses++;
    return EOM_OK;
}

/* A new cache of e's factors in blocks of al, or NULL (out of memory).
 * When J has rank below q (factor_afresh fell back) it holds J and J_nh
 * only, so that the same inputs fall back without the sparse QR. */
static eomi_factor_cache *make_cache(const eomi_allocator *al, const eomi_eqs *e)
{
    int n6 = e->n6, t = e->nrow[ROWS_NH];
    eomi_factor_cache *c = eomi_alloc(al, sizeof *c);
    if (!c)
        return NULL;
    c->al = *al;
    c->sparse = 1;
    c->n6 = n6;
    c->q = e->nrow[ROWS_CONSTRAINT];
    c->t = t;
    c->null_len = e->null_len;
    if (e->rankJ < c->q) {
        c->fallback = 1;
        if (la_sp_copy(al, &e->sJ, &c->sJ) || la_sp_copy(al, &e->sJnh, &c->sJnh)) {
            eomi_factor_cache_free(c);
            return NULL;
        }
        return c;
    }
    c->k1 = e->k1;
    c->k2 = e->k2;
    c->N1 = la_dup(al, e->N1, (size_t)n6 * e->k1);
    if (!c->N1 || la_sp_copy(al, &e->sJ, &c->sJ) || la_sp_copy(al, &e->sJnh, &c->sJnh) ||
        la_sqr_copy(al, &e->qJ, &c->qJ) ||
        (t && (la_qr_copy(al, &e->fN, &c->fN) ||
               !(c->N2 = la_dup(al, e->N2, (size_t)n6 * e->k2 + 1))))) {
        eomi_factor_cache_free(c);
        return NULL;
    }
    c->qJ.al = NULL; /* each call lends it its own workspace allocator (take_cached) */
    c->n1_finite = e->n1_finite; /* checked where N1 was formed, for every reuse */
    return c;
}

static int sparse_factor_constraints(const eomi_model *m, eomi_eqs *e)
{
    static const eomi_factor_ops ops = {cache_fits, take_cached, factor_afresh, make_cache};
    e->null_len = eomi_null_length(m);
    return eomi_factor_kept(m, e, &ops);
}

/* ---- preloads ----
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
 * over.  J has full row rank here (sparse_factor_constraints). */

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

/* Factors the matrix of the triplets t and, when it has full column rank
 * (*full), sets x (t->n) to its least-squares solution for rhs (t->m);
 * *cond (may be NULL) gets the spread of R's diagonal. */
static int solve_trip(const eomi_allocator *al, const la_trip *t, const double *rhs, double *x,
                      int *full, double *cond)
{
    la_sp A;
    la_sqr f;
    memset(&f, 0, sizeof f);
    *full = 0;
    int st = la_sp_from_trips(al, t, 1, &A);
    if (st)
        return st;
    st = la_sqr_factor(al, &A, &f);
    *full = !st && f.rank == A.n;
    la_sp_free(al, &A);
    if (*full && cond)
        *cond = la_sqr_diag_cond(&f);
    if (*full)
        st = la_sqr_lstsq(al, &f, 1, rhs, t->m, x, t->n);
    la_sqr_free(al, &f);
    return st;
}

/* The blocks of [J 0; K_e H^T S^T P; P S H P] at column c0 (the deflection
 * system, and the last columns of the augmented matrix). */
static int trip_stiffness(const eomi_allocator *al, la_trip *t, const eomi_eqs *e,
                          const given_preloads *g, int c0)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT];
    if (trip_sparse(al, t, &e->sJ, 0, 0, c0, 1.0) || trip_sparse(al, t, &e->sKe, 0, q, c0, 1.0) ||
        trip_given(al, t, e, g, 1, q, c0 + n6) || trip_given(al, t, e, g, 0, q + n6, c0))
        return EOM_ERR_NOMEM;
    for (int k = 0; k < g->p; k++)
        if (la_trip_add(al, t, q + n6 + k, c0 + n6 + k, g->k[k]))
            return EOM_ERR_NOMEM;
    return EOM_OK;
}

/* rhs[r0 + i] = -F[i] (n6), then the given preloads (p). */
static void loads_and_given(const eomi_eqs *e, const given_preloads *g, int r0, double *rhs)
{
    for (int i = 0; i < e->n6; i++)
        rhs[r0 + i] = -e->F[i];
    for (int k = 0; k < g->p; k++)
        rhs[r0 + e->n6 + k] = g->value[k];
}

/* The deflection of a determinate system, lambda_J known. */
static int sparse_deflection(const eomi_model *m, eomi_eqs *e, const given_preloads *g)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], p = g->p, rows = q + n6 + p;
    la_trip t;
    la_trip_init(&t, rows, n6 + p);
    double *rhs = eomi_dalloc(al, (size_t)rows), *x = eomi_dalloc(al, (size_t)(n6 + p) + 1);
    int st = EOM_ERR_NOMEM, full = 0;
    if (!rhs || !x || trip_stiffness(al, &t, e, g, 0))
        goto done;
    loads_and_given(e, g, q, rhs);
    la_sp_mul('T', -1.0, &e->sJ, 1, e->lambda, q, 1.0, rhs + q, n6);
    if ((st = solve_trip(al, &t, rhs, x, &full, NULL)))
        goto done;
    if (!full)
        st = EOMI_FALLBACK;
    for (int i = 0; full && i < n6; i++)
        e->defl[i] = -x[i];
done:
    la_trip_free(al, &t);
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
    la_trip_init(&t, n6 + p, q + s);
    double *rhs = eomi_dalloc(al, (size_t)(n6 + p)), cond = 1.0;
    int st = EOM_ERR_NOMEM;
    if (!rhs || trip_sparse(al, &t, &e->sJ, 1, 0, 0, 1.0) ||
        trip_sparse(al, &t, &e->sH, 1, 0, q, 1.0))
        goto done;
    for (int k = 0; k < p; k++)
        if (la_trip_add(al, &t, n6 + k, q + g->row[k], 1.0))
            goto done;
    loads_and_given(e, g, 0, rhs);
    st = solve_trip(al, &t, rhs, e->lambda, determinate, &cond);
    if (!st && *determinate)
        eomi_note_preload_cond(e, cond);
done:
    la_trip_free(al, &t);
    eomi_free(al, rhs);
    return st;
}

/* The augmented system, solved by sparse QR when regular (*regular 1). */
static int sparse_augmented(const eomi_model *m, eomi_eqs *e, const given_preloads *g,
                            int *regular)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION], p = g->p;
    int N = q + n6 + p;
    la_trip t;
    la_trip_init(&t, N, N);
    double *rhs = eomi_dalloc(al, (size_t)N), *sol = eomi_dalloc(al, (size_t)N);
    double *Hx = eomi_dalloc(al, (size_t)s + 1);
    int st = EOM_ERR_NOMEM;
    if (!rhs || !sol || !Hx || trip_sparse(al, &t, &e->sJ, 1, q, 0, 1.0) ||
        trip_stiffness(al, &t, e, g, q))
        goto done;
    loads_and_given(e, g, q, rhs);
    if ((st = solve_trip(al, &t, rhs, sol, regular, NULL)) || !*regular)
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
    eomi_free(al, rhs);
    eomi_free(al, sol);
    eomi_free(al, Hx);
    return st;
}

/* Rigid: J^T lambda_J = -F, J of full row rank. */
static int sparse_rigid(const eomi_model *m, eomi_eqs *e)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT];
    double *c = eomi_dalloc(m->al, (size_t)n6 + 1);
    if (!c)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < n6; i++)
        c[i] = -e->F[i];
    /* qJ factors (S J D)^T: (S J D)^T mu = D c and lambda = S mu */
    weigh_rows(e, WEIGH_D, 1, c, n6);
    int st = la_sqr_lstsq(m->al, &e->qJ, 1, c, n6, e->lambda, q);
    eomi_free(m->al, c);
    if (!st && e->null_len != 1.0)
        st = scale_force_rows(m->al, e, 1, e->lambda, q);
    return st;
}

/* Determinate: lambda from [J^T H^T; 0 S], then the deflection. */
static int sparse_determinate_solve(const eomi_model *m, eomi_eqs *e, const given_preloads *g,
                                    int *determinate)
{
    int st = sparse_determinate(m, e, g, determinate);
    return st || !*determinate ? st : sparse_deflection(m, e, g);
}

/* EoM's minimum-norm best guess needs a complete orthogonal factorisation
 * of the singular augmented matrix, which SuiteSparseQR does not give. */
static int sparse_best_guess(const eomi_model *m, eomi_eqs *e, const given_preloads *g, int *guess)
{
    (void)m;
    (void)e;
    (void)g;
    *guess = 1;
    return EOMI_FALLBACK;
}

/* r and a of the equilibrium check: the sums over the stored entries of
 * column i of J and H. */
static void sparse_equilibrium_terms(const eomi_eqs *e, double *r, double *a)
{
    int q = e->nrow[ROWS_CONSTRAINT];
    for (int i = 0; i < e->n6; i++) {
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
}

/* ---- elimination ----
 *
 * N1 and N2 are never multiplied as dense matrices from the left: N1^T X
 * is the last k1 rows of Q^T X (Q of the sparse QR of J^T, applied in
 * Householder form), N2^T X the last k2 rows of Qn^T N1^T X (Qn of the
 * small dense QR of (J_nh N1)^T).  The products with M, K, C, V are sparse
 * times dense, and the columns are treated in blocks of PROJECT_BLOCK. */

#define PROJECT_BLOCK 32

/* What the projections of one assembly share.  N1^T X is rows [q, n6) of
 * Q^T X, which depend on the rows `only` of X alone (a third of them on a
 * chain: the rows Q's reflectors touch, and those; qJ's reach, formed
 * with N1 and kept with the factorisation).  Without nonholonomic
 * rows every projection is such a one, and the products M Rw, K Rq, ...
 * are formed on those rows only, through the transposes (rows_only). */
typedef struct projector {
    const int *only; /* qJ's */
    int nonly;
    int *rot, nrot; /* the rows of only that N1's weights change (L != 1) */
    /* the transposes the products read (rows_only): e's, or with L != 1
     * their columns (A's rows) weighted by D / L, so that the projections
     * of M, K and C get their rows of X weighted already (weighted) */
    const la_sp *Kt, *Ct, *Mt;
    la_sp Kw, Cw, Mw;
    int weighted;
    int rows_only;
    int finite; /* every entry written to A and E so far is finite */
    la_sp Vt; /* V's transpose (rows_only); K's, C's and M's are e's (sKt, ...) */
} projector;

static void projector_free(const eomi_allocator *al, projector *pr)
{
    eomi_free(al, pr->rot);
    la_sp_free(al, &pr->Kw);
    la_sp_free(al, &pr->Cw);
    la_sp_free(al, &pr->Mw);
    la_sp_free(al, &pr->Vt);
}

static int sp_zero(const la_sp *A)
{
    return A->p[A->n] == 0;
}

/* B = At with its columns r (the rows of A) times D / L's weights. */
static int weighted_columns(const eomi_allocator *al, const eomi_eqs *e, const la_sp *At, la_sp *B)
{
    double w[6];
    row_weights(e->null_len, WEIGH_N1, w);
    int st = la_sp_copy(al, At, B);
    for (int r = 0; !st && r < B->n; r++)
        for (la_index k = B->p[r]; k < B->p[r + 1]; k++)
            B->x[k] *= w[r % 6];
    return st;
}

/* K's, C's and M's transposes go to e (freed with it): coordinates_sparse.c
 * reads them again (unweighted). */
static int projector_init(const eomi_allocator *al, eomi_eqs *e, projector *pr)
{
    memset(pr, 0, sizeof *pr);
    pr->finite = 1;
    pr->only = e->qJ.reach; /* la_sqr_reach_null's, formed with N1 (factor_afresh) */
    pr->nonly = e->qJ.nreach;
    pr->rows_only = e->n2_alias;
    if (e->null_len != 1.0) {
        if (!(pr->rot = eomi_alloc(al, ((size_t)pr->nonly + 1) * sizeof *pr->rot)))
            return EOM_ERR_NOMEM;
        pr->nrot = rotation_rows(e, pr->only, pr->nonly, pr->rot);
    }
    if (pr->rows_only &&
        /* every transpose, an empty one too (O(rows)): a product may still
         * be asked of an empty K or C beside a nonzero term */
        (la_sp_transpose(al, &e->sV, &pr->Vt) || la_sp_transpose(al, &e->sK, &e->sKt) ||
         la_sp_transpose(al, &e->sC, &e->sCt) || la_sp_transpose(al, &e->sM, &e->sMt)))
        return EOM_ERR_NOMEM;
    pr->Kt = &e->sKt;
    pr->Ct = &e->sCt;
    pr->Mt = &e->sMt;
    if (!pr->rows_only || e->null_len == 1.0)
        return EOM_OK;
    if (weighted_columns(al, e, &e->sKt, &pr->Kw) || weighted_columns(al, e, &e->sCt, &pr->Cw) ||
        weighted_columns(al, e, &e->sMt, &pr->Mw))
        return EOM_ERR_NOMEM;
    pr->Kt = &pr->Kw;
    pr->Ct = &pr->Cw;
    pr->Mt = &pr->Mw;
    pr->weighted = 1;
    return EOM_OK;
}

/* Y (n6 x nc) = A X + beta Y, on the rows the projection reads. */
static void product(const eomi_eqs *e, const projector *pr, const la_sp *A, const la_sp *At,
                    int nc, const double *X, double beta, double *Y)
{
    if (pr->rows_only)
        la_sp_mul_rows(At, 1.0, nc, X, e->n6, beta, Y, e->n6, pr->only, pr->nonly);
    else
        la_sp_mul('N', 1.0, A, nc, X, e->n6, beta, Y, e->n6);
}

/* dst (ld) = alpha B^T X for the left basis B = N1 (level 1) or N2
 * (level 2); X (n6 x ncols) may be overwritten, and comes with its rows
 * weighted already when ready (pr->weighted's products).  Where B is N1
 * the rows of Q^T X are written to dst straight from the reflection. */
static int left_project(const eomi_allocator *al, const eomi_eqs *e, projector *pr, int level,
                        int ncols, double *X, int ready, double alpha, double *dst, int ld)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], off = q, rows = e->k1;
    /* N1^T X = N1w^T (D X / L), or for the kinematic rows N1w^T (L D^-1 X) */
    int kind = level == 1 ? WEIGH_N1_INV : WEIGH_N1;
    if (level == 1 || e->n2_alias) {
        if (!ready)
            weigh_listed(pr->rot, pr->nrot, kind == WEIGH_N1 ? 1.0 / e->null_len : e->null_len,
                         ncols, X, n6);
        return la_sqr_qt_rows(&e->qJ, ncols, X, n6, q, e->k1, alpha, dst, ld, pr->only,
                              pr->nonly, &pr->finite);
    }
    if (!ready)
        weigh_rows(e, kind, ncols, X, n6);
    int st = la_sqr_qmult(&e->qJ, 'T', ncols, X, n6);
    if (!st && level == 2 && !e->n2_alias) {
        st = la_qr_apply_qt(al, &e->fN, ncols, X + q, n6);
        off = q + e->fN.rank;
        rows = e->k2;
    }
    if (st)
        return st;
    for (int j = 0; j < ncols; j++) {
        for (int i = 0; i < rows; i++)
            dst[i + (size_t)j * ld] = alpha * X[off + i + (size_t)j * n6];
        pr->finite &= la_all_finite((size_t)rows, dst + (size_t)j * ld); /* still in cache */
    }
    return EOM_OK;
}

/* Rw = [W N2] is kept in its parts; without reference motion (V = 0) W
 * is exactly zero and stays NULL. */
static int sparse_init_bases(const eomi_allocator *al, const eomi_eqs *e, bases *b, double **W)
{
    *W = NULL;
    if (sp_zero(&e->sV))
        return EOM_OK;
    *W = b->W = la_scratch(al, (size_t)e->n6 * e->k1);
    return b->W ? EOM_OK : EOM_ERR_NOMEM;
}

static void sparse_mul_V(const eomi_eqs *e, int ncols, const double *X, double *Y)
{
    la_sp_mul('N', 1.0, &e->sV, ncols, X, e->n6, 0.0, Y, e->n6);
}

/* W = D Z, Z the minimum-norm solution of (S J D) Z = S B: a solution of
 * J W = B, the minimum-norm one in the metric |D^-1 x|, in which N1 is
 * orthonormal up to the factor L (with L = 1 the plain minimum-norm one). */
static int sparse_minnorm_J(const eomi_allocator *al, const eomi_eqs *e, int ncols,
                            const double *B, int ldb, double *W, int ldw)
{
    int q = e->nrow[ROWS_CONSTRAINT];
    if (rows_unscaled(e)) {
        int st = la_sqr_minnorm_t(&e->qJ, ncols, B, ldb, W, ldw);
        weigh_rows(e, WEIGH_D, ncols, W, ldw); /* nothing where L = 1 */
        return st;
    }
    double *SB = la_scratch(al, (size_t)q * ncols + 1);
    if (!SB)
        return EOM_ERR_NOMEM;
    la_copy(q, ncols, B, ldb, SB, q);
    int st = scale_force_rows(al, e, ncols, SB, q);
    if (!st)
        st = la_sqr_minnorm_t(&e->qJ, ncols, SB, q, W, ldw);
    eomi_free(al, SB);
    weigh_rows(e, WEIGH_D, ncols, W, ldw);
    return st;
}

/* W += N1 beta with N1 beta = Q [0; beta] (weighted: D Q [0; beta] / L). */
static int sparse_add_n1_nh(const eomi_allocator *al, const eomi_eqs *e, int ncols,
                            const double *B, int ldb, double *W, int ldw)
{
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT];
    double *beta = eomi_dalloc(al, (size_t)n6 * ncols + 1);
    if (!beta)
        return EOM_ERR_NOMEM;
    int st = la_qr_solve(al, &e->fN, ncols, B, ldb, beta + q, n6);
    if (!st) { /* N1 beta = D Q [0; beta] / L */
        st = la_sqr_qmult(&e->qJ, 'N', ncols, beta, n6);
        weigh_rows(e, WEIGH_N1, ncols, beta, n6);
    }
    for (int j = 0; !st && j < ncols; j++)
        for (int i = 0; i < n6; i++)
            W[i + (size_t)j * ldw] += beta[i + (size_t)j * n6];
    eomi_free(al, beta);
    return st;
}

/* The null space of the whole J_r is not formed on this storage. */
static int sparse_inconsistent_w(const eomi_allocator *al, const eomi_eqs *e, bases *b)
{
    (void)al;
    (void)e;
    (void)b;
    return EOMI_FALLBACK;
}

/* The column blocks of [Rq; Rw] = [N1 0; W N2] that are projected:
 * kind 0: V Rq - Rw (first k1 columns only), 1: K Rq + C Rw, 2: M Rw,
 * for the columns [j0, j0 + nc), all within the first k1 or the last k2. */
enum { COLS_V, COLS_KC, COLS_M };

/* Blocks that are exactly zero (V, C or W zero) are not formed: they
 * would only project to zeros. */
static int zero_columns(const eomi_eqs *e, const bases *b, int kind, int part)
{
    int w0 = part == 0 && !b->W; /* this part of Rw is zero */
    if (kind == COLS_V)
        return w0 && sp_zero(&e->sV);
    if (kind == COLS_KC)
        return (w0 || sp_zero(&e->sC)) && (part == 1 || sp_zero(&e->sK));
    return w0 || sp_zero(&e->sM);
}

/* Whether the block of kind over the columns of part (0: Rq's first k1,
 * 1: the k2 after) is formed, and where it goes: rows [*r0, *r0 + *rows)
 * of A (*in_e 0) or E (1).  project_blocks writes by it and
 * clear_unwritten clears the rest by it. */
static int block_place(const eomi_eqs *e, const bases *b, int kind, int part, int *in_e, int *r0,
                       int *rows)
{
    *in_e = kind == COLS_M;
    *r0 = kind == COLS_V ? 0 : b->k1;
    *rows = kind == COLS_V ? b->k1 : b->k2;
    return !(kind == COLS_V && part == 1) && !zero_columns(e, b, kind, part);
}

/* The block of columns [j0, j0 + nc) of kind (X is n6 x nc), on the rows
 * the projection reads.  Where Rw is zero, K Rq is formed with beta 0: the
 * same bits as adding it to zeros. */
static void block_columns(const eomi_eqs *e, const projector *pr, const bases *b, int kind,
                          int j0, int nc, double *X)
{
    int n6 = e->n6, k1 = b->k1, part0 = j0 < k1;
    size_t len = (size_t)n6 * nc;
    const double *N1 = b->N1 + (size_t)j0 * n6;
    const double *Rw = !part0 ? b->N2 + (size_t)(j0 - k1) * n6
                       : b->W ? b->W + (size_t)j0 * n6 : NULL;
    if (kind == COLS_V) {
        product(e, pr, &e->sV, &pr->Vt, nc, N1, 0.0, X);
        for (int j = 0; Rw && j < nc; j++)
            for (int r = 0; r < (pr->rows_only ? pr->nonly : n6); r++) {
                size_t i = (size_t)(pr->rows_only ? pr->only[r] : r) + (size_t)j * n6;
                X[i] -= Rw[i];
            }
        return;
    }
    if (Rw)
        product(e, pr, kind == COLS_KC ? &e->sC : &e->sM, kind == COLS_KC ? pr->Ct : pr->Mt,
                nc, Rw, 0.0, X);
    else if (!(kind == COLS_KC && part0))
        memset(X, 0, len * sizeof *X);
    if (kind == COLS_KC && part0)
        product(e, pr, &e->sK, pr->Kt, nc, N1, Rw ? 1.0 : 0.0, X);
}

/* Phi = [N1 0] (n6 x ns) in N1's own storage, which has room for it
 * (sparse_factor_constraints): the largest dense matrix of the path is neither
 * copied nor zeroed a second time.  e->N1 (and N2 when it is N1) then
 * point into Phi. */
static int phi_from_n1(const eomi_allocator *al, eomi_eqs *e, int ns, eomi_ss *ss)
{
    int n6 = e->n6, k1 = e->k1;
    double *Phi = e->N1own;
    /* the columns from zero0 on are not known to be zero */
    int zero0 = e->n1_zeroed ? (ns > e->n1_cols ? e->n1_cols : ns) : k1;
    if (ns > e->n1_cols && !(Phi = eomi_realloc(al, Phi, (size_t)n6 * ns * sizeof *Phi)))
        return EOM_ERR_NOMEM;
    e->N1own = NULL;
    e->N1 = Phi;
    if (e->n2_alias)
        e->N2 = Phi;
    memset(Phi + (size_t)n6 * zero0, 0, (size_t)n6 * (ns - zero0) * sizeof *Phi);
    ss->Phi = Phi;
    ss->phi_finite = e->n1_finite; /* a kept N1's copy, and zeros */
    return EOM_OK;
}

/* Zeroes the entries of column col (nl) outside [lo, hi). */
static void clear_outside(double *col, int nl, int lo, int hi)
{
    memset(col, 0, (size_t)lo * sizeof *col);
    memset(col + hi, 0, (size_t)(nl - hi) * sizeof *col);
}

/* Clears what assemble_sparse does not overwrite of A and E (nl x ns,
 * those of them that did not come zeroed: clear[0] for A, clear[1] for E),
 * so that they end as in a zeroed allocation.  Of a column of Rq's, the
 * blocks project_blocks forms (block_place) write one range of rows
 * ([0, k1) and [k1, k1 + k2) meet); of an input column, rows [k1, k1 + k2)
 * of both are written.  The rest is cleared (a third to a half of these
 * two largest matrices on a chain). */
static void clear_unwritten(const eomi_eqs *e, const bases *b, eomi_ss *ss, const int clear[2])
{
    int k1 = b->k1, mid = b->k1 + b->k2, nr = b->nr, nl = ss->nl;
    for (int part = 0; part < 3; part++) { /* Rq's first k1 columns, the k2 after, inputs */
        int c0 = part == 0 ? 0 : part == 1 ? k1 : nr, c1 = part == 0 ? k1 : part == 1 ? nr : ss->nr;
        int lo[2] = {k1, k1}, hi[2] = {k1, k1}; /* written rows of A, E: none yet */
        for (int kind = COLS_V; part < 2 && kind <= COLS_M; kind++) {
            int in_e, r0, rows;
            if (!block_place(e, b, kind, part, &in_e, &r0, &rows))
                continue;
            lo[in_e] = r0 < lo[in_e] ? r0 : lo[in_e];
            hi[in_e] = r0 + rows > hi[in_e] ? r0 + rows : hi[in_e];
        }
        for (int m = 0; m < 2; m++) {
            if (part == 2)
                hi[m] = mid;
            for (int c = c0; clear[m] && c < c1; c++)
                clear_outside((m ? ss->E : ss->A) + (size_t)c * nl, nl, lo[m], hi[m]);
        }
    }
}

/* E = [N1^T Rq, 0; N2^T M Rw, -N2^T F_r; 0, 0] with N1^T Rq = [I 0];
 * A = -[N1^T (V Rq - Rw), 0; N2^T (K Rq + C Rw), -N2^T F_u; 0, I]. */
static int project_blocks(const eomi_allocator *al, const eomi_eqs *e, projector *pr,
                          const bases *b, eomi_ss *ss, double *X)
{
    int k1 = b->k1, nr = b->nr, nl = ss->nl;
    pr->finite &= eomi_kinematic_rows(e, ss);
    for (int kind = COLS_V; kind <= COLS_M; kind++)
        for (int part = 0; part < 2; part++) {
            int in_e, r0, rows;
            if (!block_place(e, b, kind, part, &in_e, &r0, &rows))
                continue;
            int lo = part ? k1 : 0, hi = part ? nr : k1;
            double *dst = (in_e ? ss->E : ss->A) + r0; /* left_project writes rows of them */
            for (int j0 = lo; j0 < hi; j0 += PROJECT_BLOCK) {
                int nc = hi - j0 < PROJECT_BLOCK ? hi - j0 : PROJECT_BLOCK;
                block_columns(e, pr, b, kind, j0, nc, X);
                int st = left_project(al, e, pr, kind == COLS_V ? 1 : 2, nc, X,
                                      kind != COLS_V && pr->weighted,
                                      kind == COLS_M ? 1.0 : -1.0, dst + (size_t)j0 * nl, nl);
                if (st)
                    return st;
            }
        }
    return EOM_OK;
}

static int assemble_sparse(const eomi_allocator *al, eomi_eqs *e, bases *b, const double *Fu,
                           const double *Fr, int nin, int nx, eomi_ss *ss)
{
    int n6 = e->n6, k1 = b->k1, k2 = b->k2, nr = b->nr;
    eomi_ss_set_sizes(b, nin, nx, ss);
    int nl = ss->nl, ns = ss->nr;
    int e_zeroed, a_zeroed; /* else cleared by clear_unwritten */
    ss->E = la_lazy(al, (size_t)nl * ns, &e_zeroed);
    ss->A = la_lazy(al, (size_t)nl * ns, &a_zeroed);
    ss->B = eomi_dalloc(al, (size_t)nl * nin);
    double *X = la_scratch(al, (size_t)n6 * PROJECT_BLOCK);
    projector pr;
    memset(&pr, 0, sizeof pr);
    int st = EOM_ERR_NOMEM;
    if (!ss->E || !ss->A || !ss->B || !X || phi_from_n1(al, e, ns, ss))
        goto done;
    b->N1 = e->N1;
    b->N2 = e->N2;
    b->Rq = ss->Phi;
    b->rq_borrowed = 1;
    clear_unwritten(e, b, ss, (const int[2]){!a_zeroed, !e_zeroed});
    if ((st = projector_init(al, e, &pr)) || (st = project_blocks(al, e, &pr, b, ss, X)))
        goto done;
    for (int i = 0; i < nin + nx; i++) {
        memcpy(X, Fr + (size_t)i * n6, (size_t)n6 * sizeof(double));
        memcpy(X + n6, Fu + (size_t)i * n6, (size_t)n6 * sizeof(double));
        if ((st = left_project(al, e, &pr, 2, 1, X, 0, -1.0, ss->E + k1 + (size_t)(nr + i) * nl,
                               nl)) ||
            (st = left_project(al, e, &pr, 2, 1, X + n6, 0, 1.0,
                               ss->A + k1 + (size_t)(nr + i) * nl, nl)))
            goto done;
        if (i >= nin)
            continue;
        ss->A[k1 + k2 + i + (size_t)(nr + i) * nl] = -1.0;
        ss->B[k1 + k2 + i + (size_t)i * nl] = 1.0;
    }
    /* every entry of A and E is now a zero, a one or one checked as it
     * was written; the item states' rows come after (state_equations) */
    ss->ae_finite = pr.finite && nx == 0;
    st = EOM_OK;
done:
    projector_free(al, &pr);
    eomi_free(al, X);
    return st;
}

const eomi_storage eomi_storage_sparse = {
    .name = "structured",
    .factor_constraints = sparse_factor_constraints,
    .redundant_rows = NULL, /* rank J < q falls back first */
    .near_dependent_rows = sparse_near_rows,
    .copy_rows = sparse_copy_rows,
    .mul_rows = sparse_mul_rows,
    .max_abs_rows = sparse_max_abs_rows,
    .dependent_rows = sparse_dependent_set,
    .rigid_forces = sparse_rigid,
    .determinate = sparse_determinate_solve,
    .regular = sparse_augmented,
    .best_guess = sparse_best_guess,
    .equilibrium_terms = sparse_equilibrium_terms,
    .mul_V = sparse_mul_V,
    .minnorm_J = sparse_minnorm_J,
    .add_n1_nh = sparse_add_n1_nh,
    .init_bases = sparse_init_bases,
    .inconsistent_w = sparse_inconsistent_w,
    .assemble = assemble_sparse,
};
