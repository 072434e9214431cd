/* libeom core: physical states by coordinate partitioning on the
 * structured storage (docs/performance.md "Physical states by coordinate
 * partitioning (issue 20, round eight)").
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * With unit kinematic rows (holonomic constraints, no reference motion),
 * positions that are all body motions (rows P of N1, T = N1(P, :)) and
 * the velocities in the positions' order, the change of states is
 * G = [T^-1 0; 0 T^-1], L = [T 0; 0 T^-T], and T^-1 enters the motion
 * blocks only through N_P = N1 T^-1, the null-space basis of J that is the
 * identity on the picked coordinates (N_P(P, :) = I, the rest of the
 * coordinate partitioning of J):
 *   Phi' = [N_P 0], M' = N_P^T M N_P, and the motion rows of A' are
 *   -N_P^T [K C] N_P.
 * N_P is zero outside the rows N1 reaches (qJ's reach) and the identity
 * on P, so each of these products sums over the other reached rows D
 * alone, after the picked rows' own terms; M, K and C are the sparse
 * n6 x n6 matrices of the storage.  coordinates.c forms everything else
 * (the input and item-state columns and rows, B, C, the exact forms) as
 * before, on the motion blocks cleared here first. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "core/coordinates.h"
#include "core/equations.h"
#include "linalg/la.h"
#include "linalg/sparse.h"

/* The rows of N_P that products sum over: the picked ones in the
 * positions' order, then the other rows N1 reaches (ascending), and each
 * row's mark; EOMI_FALLBACK when a picked row is not one N1 reaches (the
 * route then does not apply), EOM_ERR_NOMEM. */
static int partition_rows(const eomi_allocator *al, const eomi_eqs *e, const eomi_coords *co,
                          eomi_partition *pp)
{
    int n6 = e->n6, k1 = co->k1, nreach = e->qJ.nreach;
    /* rows (nreach), mark (n6), live (nd <= nreach) */
    pp->rows = eomi_alloc(al, ((size_t)2 * nreach + n6 + 1) * sizeof *pp->rows);
    if (!pp->rows)
        return EOM_ERR_NOMEM;
    int *picked = pp->rows + nreach; /* per row of N1: its position, -2 in D, else -1 */
    pp->live = picked + n6;
    for (int r = 0; r < n6; r++)
        picked[r] = -1;
    for (int i = 0; i < k1; i++)
        picked[-1 - co->pos[i]] = i;
    int n = k1;
    pp->mark = picked;
    for (int t = 0; t < nreach; t++) {
        int r = e->qJ.reach[t];
        if (picked[r] >= 0)
            pp->rows[picked[r]] = r;
        else if (n == nreach) /* a pick outside the reach took a row's place */
            return EOMI_FALLBACK;
        else {
            pp->rows[n++] = r;
            picked[r] = -2;
        }
    }
    pp->nrows = n;
    pp->nd = n - k1;
    return n == nreach ? EOM_OK : EOMI_FALLBACK; /* a pick outside the reach: not N1's row */
}

/* Two conditions of the route hold by the others and are not tested: the
 * velocities are the positions' rates in their order (co->vel[j] = j:
 * choose_velocities picks so with unit kinematic rows), and E(k1:, 0:k1)
 * is zero (without reference motion, V = 0, W is exactly zero and that
 * block is not formed: storage_sparse.c's zero_columns). */
int eomi_partition_begin(const eomi_allocator *al, const eomi_eqs *e, const eomi_ss *ss,
                         const eomi_coords *co, int ng, int unit, eomi_partition *pp)
{
    memset(pp, 0, sizeof *pp);
    if (!unit || !e->sparse || !e->n2_alias || !e->sMt.p || !ss->phi_n1 || ng != 0 ||
        !e->qJ.reach || e->sV.p[e->sV.n] != 0)
        return EOM_OK;
    int st = partition_rows(al, e, co, pp);
    if (st)
        eomi_partition_free(al, pp);
    else
        pp->active = 1;
    return st == EOMI_FALLBACK ? EOM_OK : st;
}

/* J_D = J(rows, D) over J's rows with an entry in a column of D (the
 * rows without one do not bear on N_P(D, :)), factored by SuiteSparseQR,
 * with B = -J(rows, P) (m x k1): solved for N_P(D, :), then scratch for
 * the motion blocks' solves. */
typedef struct jd_qr {
    int ok;   /* qr is J_D's factor of full column rank */
    int m;    /* J_D's rows */
    int *row; /* per row of J: its row of J_D, -1 none */
    la_sp A;  /* J_D (not formed when the kept factor serves) */
    la_sqr f;
    const la_sqr *qr; /* f, or the kept picks' factor */
    double *B;
} jd_qr;

/* J's rows with an entry in a column of D, numbered in ascending order
 * into row (q; -1: none); their count. */
static int d_rows(const la_sp *J, const int *D, int nd, int *row)
{
    int m = 0;
    for (int r = 0; r < J->m; r++)
        row[r] = -1;
    for (int t = 0; t < nd; t++)
        for (la_index k = J->p[D[t]]; k < J->p[D[t] + 1]; k++)
            row[J->i[k]] = 0;
    for (int r = 0; r < J->m; r++)
        if (row[r] == 0)
            row[r] = m++;
    return m;
}

/* A = J(rows, D) (m x nd; the numbering keeps each column's rows sorted)
 * and B = -J(rows, P) (m x k1, zeroed on entry). */
static int d_system(const eomi_allocator *al, const la_sp *J, const eomi_partition *pp, int k1,
                    jd_qr *jd)
{
    const int *P = pp->rows, *D = pp->rows + k1, *row = jd->row;
    int nd = pp->nd, m = jd->m;
    la_sp *A = &jd->A;
    la_index nz = 0;
    for (int t = 0; t < nd; t++)
        nz += J->p[D[t] + 1] - J->p[D[t]];
    A->m = m;
    A->n = nd;
    A->p = eomi_alloc(al, ((size_t)nd + 1) * sizeof *A->p);
    A->i = eomi_alloc(al, ((size_t)nz + 1) * sizeof *A->i);
    A->x = eomi_alloc(al, ((size_t)nz + 1) * sizeof *A->x);
    if (!A->p || !A->i || !A->x)
        return EOM_ERR_NOMEM;
    nz = 0;
    for (int t = 0; t < nd; t++) {
        for (la_index k = J->p[D[t]]; k < J->p[D[t] + 1]; k++) {
            A->i[nz] = row[J->i[k]];
            A->x[nz++] = J->x[k];
        }
        A->p[t + 1] = nz;
    }
    for (int c = 0; c < k1; c++)
        for (la_index k = J->p[P[c]]; k < J->p[P[c] + 1]; k++)
            if (row[J->i[k]] >= 0)
                jd->B[row[J->i[k]] + (size_t)c * m] = -J->x[k];
    return EOM_OK;
}

/* The coordinate partitioning of J proper: N_P(D, :) = -J_D^+ J_P, J_D of
 * full column rank exactly when T is (N1 is zero outside the rows it
 * reaches, P and D).  jd->ok stays 0 (EOM_OK) when D is empty or the
 * QR's rank (la_sqr_factor's rule, relative to J_D's largest column) is
 * below nd: the products N1(D, :) T^-1 and NPd^T S N_P then decide.  The
 * kept picks' factor (pp->kept) goes with their N_P(D, :): taken when that
 * is this call's (pp->reuse), else dropped and replaced by this call's
 * when it is of full rank. */
static int jd_factor(const eomi_allocator *al, const la_sp *J, const eomi_partition *pp, int k1,
                     jd_qr *jd)
{
    int nd = pp->nd;
    memset(jd, 0, sizeof *jd);
    if (pp->kept && !pp->reuse) /* a new N_P(D, :): the factor kept with it follows */
        la_sqr_free(pp->kept_al, &pp->kept->jd);
    if (nd == 0)
        return EOM_OK;
    jd->row = eomi_alloc(al, ((size_t)J->m + 1) * sizeof *jd->row);
    if (!jd->row)
        return EOM_ERR_NOMEM;
    jd->m = d_rows(J, pp->rows + k1, nd, jd->row);
    if (jd->m < nd)
        return EOM_OK;
    const la_sqr *kept = pp->reuse && pp->kept->jd.R.p ? &pp->kept->jd : NULL;
    size_t nb = (size_t)jd->m * k1 + 1;
    /* B is -J_P (its entries only: zeroed) unless the kept factor serves:
     * then it is the solves' room, written whole */
    jd->B = kept ? la_scratch(al, nb) : eomi_dalloc(al, nb);
    if (!jd->B)
        return EOM_ERR_NOMEM;
    if (kept) { /* this call's N_P(D, :) is the kept one: so is J_D */
        jd->qr = kept;
        jd->ok = 1;
        return EOM_OK;
    }
    int st = d_system(al, J, pp, k1, jd);
    if (!st)
        st = la_sqr_factor(al, &jd->A, &jd->f);
    jd->ok = !st && jd->f.rank == nd;
    jd->qr = &jd->f;
    if (jd->ok && pp->kept && !pp->reuse)
        st = la_sqr_copy(pp->kept_al, &jd->f, &pp->kept->jd);
    return st;
}

static void jd_free(const eomi_allocator *al, jd_qr *jd)
{
    la_sqr_free(al, &jd->f);
    eomi_free(al, jd->A.p);
    eomi_free(al, jd->A.i);
    eomi_free(al, jd->A.x);
    eomi_free(al, jd->B);
    eomi_free(al, jd->row);
}

/* N_P(D, :) (NPd, nd x k1, packed for the products) by J_D's QR (Q^T
 * applied to B = -J_P, R's back-substitution), or where jd is not ok as
 * N1(D, :) T^-1 from Phi = [N1 0]; each entry with the round-off test of
 * Phi G either way (the rows' norms of N1(D, :), tn the norms of T^-1's
 * columns, over nr terms: an entry the product would carry no digit of is
 * zero on both routes).  ND and norm are scratch (nd x k1, nd). */
static int partition_basis(const eomi_eqs *e, const eomi_partition *pp, jd_qr *jd, int k1,
                           int nr, const double *Phi, const double *Ti, const double *tn,
                           double *ND, double *NPd, double *norm, double *tn_room)
{
    int nd = pp->nd, n6 = e->n6, st = EOM_OK;
    const int *D = pp->rows + k1;
    if (!Ti && !jd->ok && nd > 0) /* no T^-1 for the product */
        return EOMI_FALLBACK;
    for (int c = 0; c < k1; c++)
        for (int t = 0; t < nd; t++)
            ND[t + (size_t)c * nd] = Phi[D[t] + (size_t)c * n6];
    eomi_row_norms(nd, k1, ND, nd, norm);
    if (!jd->ok)
        la_gemm('N', 'N', nd, k1, k1, 1.0, ND, nd, Ti, nr, 0.0, NPd, nd);
    else if ((st = la_sqr_qmult(jd->qr, 'T', k1, jd->B, jd->m)) ||
             (st = la_sqr_solve_r(jd->qr, k1, jd->B, jd->m, NPd, nd)))
        return st;
    if (!tn) { /* |T^-1(:, c)| = |N_P(:, c)|, N_P(P, c) = e_c */
        eomi_column_norms(nd, k1, NPd, nd, tn_room);
        for (int c = 0; c < k1; c++)
            tn_room[c] = hypot(1.0, tn_room[c]);
        tn = tn_room;
    }
    eomi_clean_roundoff(nd, k1, nr, NPd, nd, norm, tn);
    return EOM_OK;
}

/* Phi' = [N_P 0]: NPd on D and N_P(P, :) = I exactly.  Returns 1 when
 * NPd is finite: every other entry of Phi' is then an exact 0 or 1 (N1's
 * rows outside its reach and Phi's columns from k1 on are zeros,
 * phi_from_n1 in storage_sparse.c), so the result's scan of all n6 x ns
 * entries is not needed. */
static int basis(const eomi_partition *pp, int n6, int k1, double *Phi, const double *NPd)
{
    int nd = pp->nd;
    const int *D = pp->rows + k1;
    uint64_t bad = 0;
    for (int c = 0; c < k1; c++) {
        double *col = Phi + (size_t)c * n6;
        for (int i = 0; i < k1; i++)
            col[pp->rows[i]] = i == c;
        for (int t = 0; t < nd; t++)
            bad |= la_nonfinite_bits(col[D[t]] = NPd[t + (size_t)c * nd]);
    }
    return !(bad >> 63);
}

/* The rows t of Y(k1:, :) (nd of them, ld n) that are not all zero into
 * live; their count.  A zero row of S N_P (a row of S without entries, as
 * K's and C's translation rows on a chain of hinges) adds only zeros. */
static int live_rows(int n, int k1, int nd, const double *Y, int *live)
{
    int nl = 0;
    for (int t = 0; t < nd; t++)
        live[t] = 0;
    for (int c = 0; c < k1; c++)
        for (int t = 0; t < nd; t++)
            live[t] |= Y[k1 + t + (size_t)c * n] != 0;
    for (int t = 0; t < nd; t++)
        if (live[t])
            live[nl++] = t;
    return nl;
}

/* 1 when S couples no row of D to another row of P or D and its D rows'
 * diagonal entries are not negative (a mass matrix whose D rows are the
 * translations of bodies located at their mass centres): then
 * N_P^T S N_P = S(P, P) + NPd^T diag(S(D, D)) NPd, a symmetric rank-k
 * update of the exact S(P, P).  S(P, P) is taken as symmetric (M is; only
 * the lower triangle is formed and mirrored, and exact_form symmetrises M'
 * afterwards).  St = S^T (its columns are S's rows). */
static int diagonal_on_d(const eomi_partition *pp, const la_sp *St)
{
    for (int t = 0; t < pp->nrows; t++) {
        int r = pp->rows[t], in_d = t >= pp->nrows - pp->nd;
        for (la_index k = St->p[r]; k < St->p[r + 1]; k++) {
            int c = (int)St->i[k], c_mark = pp->mark[c];
            if (St->x[k] == 0 || c_mark == -1) /* zero, or a row N_P is zero on */
                continue;
            if (in_d ? c != r || St->x[k] < 0 : c_mark == -2)
                return 0;
        }
    }
    return 1;
}

/* S's diagonal entry of row r (St = S^T), 0 when none is stored. */
static double diagonal(const la_sp *St, int r)
{
    for (la_index k = St->p[r]; k < St->p[r + 1]; k++)
        if (St->i[k] == r)
            return St->x[k];
    return 0;
}

/* out += alpha NPd^T Y(D, :) (Y: n x k1, its rows k1.. those of D) as
 * -alpha J_P^T Z, Z = J_D^+T Y(D, :) = Q [R^-T E^T Y(D, :); 0] (jd->B
 * its room, m x k1): NPd = -J_D^+ J_P, so NPd^T = -J_P^T J_D^+T, and the
 * sums run over J_P's entries (two a column on a chain) in place of a
 * product of nd terms an entry. */
static int solved_terms(const eomi_partition *pp, const jd_qr *jd, const la_sp *J, int k1,
                        double alpha, const double *Y, int n, double *out, int ld)
{
    int m = jd->m;
    const int *P = pp->rows;
    double *Z = jd->B;
    int st = la_sqr_minnorm_t(jd->qr, k1, Y + k1, n, Z, m);
    if (st)
        return st;
    for (int j = 0; j < k1; j++) {
        const double *z = Z + (size_t)j * m;
        for (int i = 0; i < k1; i++) {
            double sum = 0;
            for (la_index k = J->p[P[i]]; k < J->p[P[i] + 1]; k++)
                if (jd->row[J->i[k]] >= 0)
                    sum += J->x[k] * z[jd->row[J->i[k]]];
            out[i + (size_t)j * ld] -= alpha * sum;
        }
    }
    return EOM_OK;
}

/* out (k1 x k1, ld) = N_P^T S N_P (S = M: is_mass) or -N_P^T S N_P, given St = S^T (the assembly's,
 * eomi_eqs' sMt, sKt, sCt): Y = S N_P on the partition's rows
 * (packed), then the picked rows' terms Y(0:k1, :) and the other rows'
 * NPd^T Y(k1:, :) over the rows of Y that are not zero (gathered into
 * NPl and to the top of Y(k1:, :) when some are) -- or, where S is
 * diagonal on D (diagonal_on_d), the lower triangle of the rank-k update
 * of sqrt(S(r, r)) NPd(r, :) mirrored -- with the round-off test of the
 * whole product (over its nrows terms; pn the norms of N_P's columns). */
static int motion_block(const eomi_partition *pp, const jd_qr *jd, const la_sp *J, const la_sp *St,
                        int is_mass, int n6, int k1, const double *NP, const double *NPd,
                        const double *pn, double *Y, double *NPl, double *yn, double *out, int ld)
{
    int n = pp->nrows, nd = pp->nd, *live = pp->live;
    double alpha = is_mass ? 1.0 : -1.0;
    la_sp_mul_rows_packed(St, 1.0, k1, NP, n6, 0.0, Y, n, pp->rows, n);
    eomi_column_norms(n, k1, Y, n, yn);
    for (int c = 0; c < k1; c++)
        for (int i = 0; i < k1; i++)
            out[i + (size_t)c * ld] = alpha * Y[i + (size_t)c * n];
    int nl = live_rows(n, k1, nd, Y, live);
    if (nl > 0 && jd->ok) {
        int st = solved_terms(pp, jd, J, k1, alpha, Y, n, out, ld);
        eomi_clean_roundoff(k1, k1, n, out, ld, pn, yn);
        return st;
    }
    int sym = is_mass && diagonal_on_d(pp, St);
    const double *X = NPd;
    if (sym) { /* NPl = sqrt(S(r, r)) NPd(r, :) on the live rows */
        for (int u = 0; u < nl; u++)
            Y[u] = sqrt(diagonal(St, pp->rows[k1 + live[u]])); /* Y itself is not read again */
        for (int c = 0; c < k1; c++)
            for (int u = 0; u < nl; u++)
                NPl[u + (size_t)c * nl] = Y[u] * NPd[live[u] + (size_t)c * nd];
        X = NPl;
    } else if (nl < nd) { /* live[u] >= u: the rows move up in place */
        for (int c = 0; c < k1; c++)
            for (int u = 0; u < nl; u++) {
                Y[k1 + u + (size_t)c * n] = Y[k1 + live[u] + (size_t)c * n];
                NPl[u + (size_t)c * nl] = NPd[live[u] + (size_t)c * nd];
            }
        X = NPl;
    }
    if (nl > 0 && sym) {
        la_syrk_lower(k1, nl, alpha, X, nl, 1.0, out, ld);
        for (int c = 0; c < k1; c++) /* the upper triangle: the lower's mirror */
            for (int i = 0; i < c; i++)
                out[i + (size_t)c * ld] = out[c + (size_t)i * ld];
    } else if (nl > 0)
        la_gemm('T', 'N', k1, k1, nl, alpha, X, nl, Y + k1, n, 1.0, out, ld);
    eomi_clean_roundoff(k1, k1, n, out, ld, pn, yn);
    return EOM_OK;
}

void eomi_partition_clear(eomi_ss *ss, int k1, int k2)
{
    int nl = ss->nl;
    for (int c = 0; c < k1 + k2; c++) {
        memset(ss->A + k1 + (size_t)c * nl, 0, (size_t)k2 * sizeof *ss->A);
        if (c >= k1)
            memset(ss->E + k1 + (size_t)c * nl, 0, (size_t)k2 * sizeof *ss->E);
    }
}

/* Where N_P(D, :) goes: the kept picks' room (made on first use, nd x k1;
 * NULL when out of memory, an error of the call as the room of T Y,
 * coordinates.c's velocity_room) when picks are kept, else scratch. */
static double *npd_room(const eomi_partition *pp, int k1, double *scratch)
{
    struct eomi_kept_picks *kp = pp->kept;
    size_t need = (size_t)pp->nd * k1;
    if (!kp)
        return scratch;
    if (!kp->pblock || kp->npd_room < need) {
        eomi_free(pp->kept_al, kp->pblock);
        kp->npd_room = 0;
        kp->npd = kp->pblock = eomi_alloc(pp->kept_al, (need + 1) * sizeof *kp->npd);
        if (!kp->pblock)
            return NULL;
        kp->npd_room = need;
    }
    return kp->npd;
}

int eomi_partition_end(const eomi_allocator *al, const eomi_eqs *e, eomi_ss *ss, int k1,
                       const double *Ti, int nr, const double *tn, const eomi_partition *pp)
{
    int n6 = e->n6, nl = ss->nl, n = pp->nrows, nd = pp->nd;
    /* ND (nd x k1) and then Y (n x k1) share one block; NPd (unless the
     * kept picks hold it), NPl (the live rows of NPd, nd x k1 at most)
     * and the norms of ND's rows (nd), N_P's columns (pn, k1) and Y's (yn,
     * k1) another */
    double *Y = la_scratch(al, (size_t)n * k1);
    double *block = la_scratch(al, (size_t)2 * nd * k1 + nd + 2 * (size_t)k1);
    double *NPd = block ? npd_room(pp, k1, block) : NULL;
    if (!Y || !NPd) {
        eomi_free(al, Y);
        eomi_free(al, block);
        return EOM_ERR_NOMEM;
    }
    double *NPl = block + (size_t)nd * k1, *norm = NPl + (size_t)nd * k1;
    double *pn = norm + nd, *yn = pn + k1;
    jd_qr jd;
    int st = jd_factor(al, &e->sJ, pp, k1, &jd);
    if (!st && !pp->reuse) /* else the kept N_P(D, :) is this call's, bit for bit */
        st = partition_basis(e, pp, &jd, k1, nr, ss->Phi, Ti, tn, Y, NPd, norm, pn);
    if (pp->kept)
        pp->kept->npd_valid = st ? 0 : pp->kind;
    if (!st) {
        ss->phi_finite = basis(pp, n6, k1, ss->Phi, NPd);
        eomi_column_norms(nd, k1, NPd, nd, pn);
        for (int c = 0; c < k1; c++) /* with N_P(P, c) = e_c */
            pn[c] = hypot(1.0, pn[c]);
        const la_sp *St[3] = {&e->sMt, &e->sKt, &e->sCt};
        double *to[3] = {ss->E + k1 + (size_t)k1 * nl, ss->A + k1, ss->A + k1 + (size_t)k1 * nl};
        for (int b = 0; b < 3 && !st; b++)
            if (St[b]->p[St[b]->n] != 0) /* else the cleared zeros are exact */
                st = motion_block(pp, &jd, &e->sJ, St[b], b == 0, n6, k1, ss->Phi, NPd, pn, Y,
                                  NPl, yn, to[b], nl);
    }
    jd_free(al, &jd);
    eomi_free(al, Y);
    eomi_free(al, block);
    return st;
}

void eomi_partition_free(const eomi_allocator *al, eomi_partition *pp)
{
    eomi_free(al, pp->rows);
    pp->rows = pp->mark = pp->live = NULL;
    pp->active = 0;
}
