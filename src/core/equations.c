/* libeom core: assembling the matrices of the unconstrained system.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <string.h>

#include "core/storage.h"
#include "linalg/la.h"

void eomi_add_block(double *K, int n6, int nbody, int rb, int ro, int cb, int co,
                    const double B[9], double s)
{
    if (rb >= nbody || cb >= nbody)
        return;
    double *p = K + (size_t)(6 * cb + co) * n6 + 6 * rb + ro;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++)
            p[i + (size_t)j * n6] += s * B[i + 3 * j];
}

void eomi_sink_block(eomi_sink *k, int rb, int ro, int cb, int co, const double B[9], double s)
{
    if (k->D) {
        eomi_add_block(k->D, k->n6, k->nbody, rb, ro, cb, co, B, s);
        return;
    }
    if (rb >= k->nbody || cb >= k->nbody)
        return;
    if (la_trip_block(k->al, k->T, 6 * rb + ro, 6 * cb + co, 3, 3, B, 3, s))
        k->err = 1;
}

static int row_free_damping(const eomi_model *m, la_trip *tC, double *C);

/* Scatters every item's G blocks into its dense row matrix (the sets with
 * dense storage only). */
static void scatter_rows(const eomi_model *m, eomi_eqs *e)
{
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->set == ROWS_NONE || !e->rows[ci->set])
            continue;
        int ld = e->nrow[ci->set];
        double *R = e->rows[ci->set];
        for (int b = 0; b < ci->nb; b++) {
            if (ci->body[b] >= m->nbody)
                continue;
            for (int r = 0; r < ci->nrows; r++)
                for (int c = 0; c < 6; c++)
                    R[ci->row0 + r + (size_t)(6 * ci->body[b] + c) * ld] += ci->G[b][r][c];
        }
    }
}

/* Stiffness, damping and inertance of each deflection row: one block per
 * item, from its own rules. */
static void elastic_blocks(const eomi_model *m, eomi_eqs *e)
{
    int s = e->nrow[ROWS_DEFLECTION];
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        const item_rules *rules = eomi_rules(ci->type);
        if (ci->set != ROWS_DEFLECTION || !rules->elastic)
            continue;
        size_t at = (size_t)ci->row0 * (s + 1);
        rules->elastic(ci, e->Ks + at, e->Cs + at, e->Is + at, s);
    }
}

/* X += H^T S H for the s x s block-diagonal S; nothing to add when S is
 * exactly zero (no dampers, no item inertia: common). */
static int congruence(const eomi_allocator *al, int s, int n6, const double *H, const double *S,
                      double *X)
{
    if (s == 0 || la_is_zero(s, s, S, s))
        return EOM_OK;
    double *SH = eomi_dalloc(al, (size_t)s * n6);
    if (!SH)
        return EOM_ERR_NOMEM;
    la_gemm('N', 'N', s, n6, s, 1.0, S, s, H, s, 0.0, SH, s);
    la_gemm('T', 'N', n6, n6, s, 1.0, H, s, SH, s, 1.0, X, n6);
    eomi_free(al, SH);
    return EOM_OK;
}

static void mass_and_motion(const eomi_model *m, eomi_sink *M, eomi_sink *V, eomi_sink *C)
{
    for (int b = 0; b < m->nbody; b++) {
        const cbody *B = &m->bodies[b];
        double mI[9] = {B->mass, 0, 0, 0, B->mass, 0, 0, 0, B->mass};
        eomi_sink_block(M, b, 0, b, 0, mI, 1.0);
        eomi_sink_block(M, b, 3, b, 3, B->inertia, 1.0);
        double S[9], h[3], mv[3];
        skew3(B->v, S);
        eomi_sink_block(V, b, 0, b, 3, S, 1.0);
        for (int i = 0; i < 3; i++) {
            h[i] = B->inertia[i] * B->w[0] + B->inertia[i + 3] * B->w[1] + B->inertia[i + 6] * B->w[2];
            mv[i] = B->mass * B->v[i];
        }
        skew3(h, S);
        eomi_sink_block(C, b, 3, b, 3, S, -1.0);
        skew3(mv, S);
        eomi_sink_block(C, b, 0, b, 3, S, -1.0);
    }
}

/* Generalised loads and their stiffness: a load fixed in the axes of body
 * c, seen from body b rotated by theta_b, changes by [f]x (theta_b - theta_c). */
static void loads(const eomi_model *m, eomi_eqs *e, eomi_sink *K)
{
    int nb = m->nbody;
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->type != EOM_ITEM_LOAD && ci->type != EOM_ITEM_WEIGHT)
            continue;
        int b = ci->body[0], c = ci->frame;
        if (b >= nb)
            continue;
        double rf[3];
        v3_cross(ci->r[0], ci->force, rf);
        for (int k = 0; k < 3; k++) {
            e->F[6 * b + k] += ci->force[k];
            e->F[6 * b + 3 + k] += ci->moment[k] + rf[k];
        }
        double Fx[9], Rx[9], T[9];
        skew3(ci->force, Fx);
        skew3(ci->r[0], Rx);
        eomi_sink_block(K, b, 0, b, 3, Fx, -1.0);
        eomi_sink_block(K, b, 0, c, 3, Fx, 1.0);
        /* [r]x [f]x + [tau]x */
        skew3(ci->moment, T);
        for (int jj = 0; jj < 3; jj++)
            for (int ii = 0; ii < 3; ii++)
                for (int k = 0; k < 3; k++)
                    T[ii + 3 * jj] += Rx[ii + 3 * k] * Fx[k + 3 * jj];
        eomi_sink_block(K, b, 3, b, 3, T, -1.0);
        eomi_sink_block(K, b, 3, c, 3, T, 1.0);
    }
}

int eomi_eqs_build(const eomi_model *m, eomi_eqs *e)
{
    const eomi_allocator *al = m->al;
    memset(e, 0, sizeof *e);
    e->store = &eomi_storage_dense;
    int n6 = e->n6 = 6 * m->nbody;
    for (int s = ROWS_CONSTRAINT; s < ROW_SET_COUNT; s++) {
        e->nrow[s] = m->rows[s];
        e->rows[s] = eomi_dalloc(al, (size_t)m->rows[s] * n6);
        if (!e->rows[s])
            return EOM_ERR_NOMEM;
    }
    int s = e->nrow[ROWS_DEFLECTION], q = e->nrow[ROWS_CONSTRAINT];
    size_t nn = (size_t)n6 * n6;
    e->Ks = eomi_dalloc(al, (size_t)s * s);
    e->Cs = eomi_dalloc(al, (size_t)s * s);
    e->Is = eomi_dalloc(al, (size_t)s * s);
    e->M = eomi_dalloc(al, nn);
    e->K = eomi_dalloc(al, nn);
    e->Ke = eomi_dalloc(al, nn);
    e->C = eomi_dalloc(al, nn);
    e->V = eomi_dalloc(al, nn);
    e->F = eomi_dalloc(al, (size_t)n6);
    e->lambda = eomi_dalloc(al, (size_t)(q + s));
    e->defl = eomi_dalloc(al, (size_t)n6);
    if (!e->Ks || !e->Cs || !e->Is || !e->M || !e->K || !e->Ke || !e->C || !e->V || !e->F || !e->lambda ||
        !e->defl)
        return EOM_ERR_NOMEM;
    scatter_rows(m, e);
    elastic_blocks(m, e);
    eomi_sink sM = {e->M, NULL, al, n6, m->nbody, 0}, sV = {e->V, NULL, al, n6, m->nbody, 0};
    eomi_sink sC = {e->C, NULL, al, n6, m->nbody, 0}, sK = {e->K, NULL, al, n6, m->nbody, 0};
    mass_and_motion(m, &sM, &sV, &sC);
    loads(m, e, &sK);
    const double *H = e->rows[ROWS_DEFLECTION];
    if (congruence(al, s, n6, H, e->Ks, e->Ke) || congruence(al, s, n6, H, e->Cs, e->C) ||
        congruence(al, s, n6, H, e->Is, e->M))
        return EOM_ERR_NOMEM;
    return row_free_damping(m, NULL, e->C);
}

/* ---- the structured storage ---- */

/* Triplets of the rows of set (nrow x n6) from the items' G blocks. */
static int sparse_rows(const eomi_model *m, row_set set, int nrow, int n6, la_sp *out)
{
    la_trip t;
    la_trip_init(&t, nrow, n6);
    int st = EOM_OK;
    for (int i = 0; i < m->nitems && !st; i++) {
        const citem *ci = &m->items[i];
        if (ci->set != set)
            continue;
        for (int b = 0; b < ci->nb && !st; b++)
            if (ci->body[b] < m->nbody)
                for (int r = 0; r < ci->nrows && !st; r++)
                    for (int c = 0; c < 6 && !st; c++)
                        st = la_trip_add(m->al, &t, ci->row0 + r, 6 * ci->body[b] + c,
                                         ci->G[b][r][c]);
    }
    if (!st)
        st = la_sp_from_trips(m->al, &t, 1, out);
    la_trip_free(m->al, &t);
    return st;
}

/* B (6 x 6) = G_b^T S G_c for the item's bodies b and c (S its nr x nr
 * block, ld nr). */
static void item_block(const citem *ci, const double *S, int nr, int b, int c, double B[36])
{
    double SG[MAX_ITEM_ROWS * 6]; /* S G_c, nr x 6 */
    for (int j = 0; j < 6; j++)
        for (int i = 0; i < nr; i++) {
            double v = 0;
            for (int k = 0; k < nr; k++)
                v += S[i + k * nr] * ci->G[c][k][j];
            SG[i + j * nr] = v;
        }
    for (int j = 0; j < 6; j++)
        for (int i = 0; i < 6; i++) {
            double v = 0;
            for (int k = 0; k < nr; k++)
                v += ci->G[b][k][i] * SG[k + j * nr];
            B[i + 6 * j] = v;
        }
}

/* The item's share of H^T S H, every pair of its bodies (the ground's
 * blocks dropped), into triplets t or, when t is NULL, the dense D. */
static int item_congruence(const eomi_model *m, const citem *ci, const double *S, int nr,
                           la_trip *t, double *D)
{
    int n6 = 6 * m->nbody;
    for (int b = 0; b < ci->nb; b++) {
        if (ci->body[b] >= m->nbody)
            continue;
        for (int c = 0; c < ci->nb; c++) {
            if (ci->body[c] >= m->nbody)
                continue;
            double B[36];
            item_block(ci, S, nr, b, c, B);
            int r0 = 6 * ci->body[b], c0 = 6 * ci->body[c];
            if (!t)
                for (int j = 0; j < 6; j++)
                    for (int i = 0; i < 6; i++)
                        D[r0 + i + (size_t)(c0 + j) * n6] += B[i + 6 * j];
            else if (la_trip_block(m->al, t, r0, c0, 6, 6, B, 6, 1.0))
                return EOM_ERR_NOMEM;
        }
    }
    return EOM_OK;
}

/* Row-free items with damping on their own rows (the tyre without
 * relaxation length): G^T C_s G into C, triplets tC or the dense C. */
static int row_free_damping(const eomi_model *m, la_trip *tC, double *C)
{
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        const item_rules *rules = eomi_rules(ci->type);
        if (ci->set != ROWS_NONE || !rules->elastic || ci->nrows == 0)
            continue;
        int nr = ci->nrows;
        double Ks[MAX_ITEM_ROWS * MAX_ITEM_ROWS] = {0}, Cs[MAX_ITEM_ROWS * MAX_ITEM_ROWS] = {0},
               Is[MAX_ITEM_ROWS * MAX_ITEM_ROWS] = {0};
        rules->elastic(ci, Ks, Cs, Is, nr);
        if (item_congruence(m, ci, Cs, nr, tC, C))
            return EOM_ERR_NOMEM;
    }
    return EOM_OK;
}

int eomi_eqs_build_sparse(const eomi_model *m, eomi_eqs *e)
{
    const eomi_allocator *al = m->al;
    memset(e, 0, sizeof *e);
    e->sparse = 1;
    e->store = &eomi_storage_sparse;
    int n6 = e->n6 = 6 * m->nbody, nb = m->nbody;
    for (int s = ROWS_CONSTRAINT; s < ROW_SET_COUNT; s++)
        e->nrow[s] = m->rows[s];
    for (int s = ROWS_ACTUATOR; s <= ROWS_SENSOR; s++)
        if (!(e->rows[s] = eomi_dalloc(al, (size_t)m->rows[s] * n6)))
            return EOM_ERR_NOMEM;
    int s = e->nrow[ROWS_DEFLECTION], q = e->nrow[ROWS_CONSTRAINT];
    e->F = eomi_dalloc(al, (size_t)n6 + 1);
    e->lambda = eomi_dalloc(al, (size_t)(q + s) + 1);
    e->defl = eomi_dalloc(al, (size_t)n6 + 1);
    if (!e->F || !e->lambda || !e->defl)
        return EOM_ERR_NOMEM;
    scatter_rows(m, e);
    if (sparse_rows(m, ROWS_CONSTRAINT, q, n6, &e->sJ) ||
        sparse_rows(m, ROWS_NH, e->nrow[ROWS_NH], n6, &e->sJnh) ||
        sparse_rows(m, ROWS_DEFLECTION, s, n6, &e->sH))
        return EOM_ERR_NOMEM;
    la_trip tKs, tM, tV, tC;
    la_trip_init(&tKs, s, s);
    la_trip_init(&tM, n6, n6);
    la_trip_init(&tV, n6, n6);
    la_trip_init(&tC, n6, n6);
    la_trip_init(&e->tKe, n6, n6);
    la_trip_init(&e->tK, n6, n6);
    int st = EOM_OK;
    for (int i = 0; i < m->nitems && !st; i++) {
        const citem *ci = &m->items[i];
        const item_rules *rules = eomi_rules(ci->type);
        if (ci->set != ROWS_DEFLECTION || !rules->elastic)
            continue;
        int nr = ci->nrows;
        double Ks[MAX_ITEM_ROWS * MAX_ITEM_ROWS] = {0}, Cs[MAX_ITEM_ROWS * MAX_ITEM_ROWS] = {0},
               Is[MAX_ITEM_ROWS * MAX_ITEM_ROWS] = {0};
        rules->elastic(ci, Ks, Cs, Is, nr);
        st = la_trip_block(al, &tKs, ci->row0, ci->row0, nr, nr, Ks, nr, 1.0);
        if (!st)
            st = item_congruence(m, ci, Ks, nr, &e->tKe, NULL);
        if (!st)
            st = item_congruence(m, ci, Cs, nr, &tC, NULL);
        if (!st)
            st = item_congruence(m, ci, Is, nr, &tM, NULL);
    }
    if (!st)
        st = row_free_damping(m, &tC, NULL);
    eomi_sink sM = {NULL, &tM, al, n6, nb, 0}, sV = {NULL, &tV, al, n6, nb, 0};
    eomi_sink sC = {NULL, &tC, al, n6, nb, 0}, sK = {NULL, &e->tK, al, n6, nb, 0};
    if (!st) {
        mass_and_motion(m, &sM, &sV, &sC);
        loads(m, e, &sK);
        if (sM.err || sV.err || sC.err || sK.err)
            st = EOM_ERR_NOMEM;
    }
    if (!st && (la_sp_from_trips(al, &tKs, 1, &e->sKs) || la_sp_from_trips(al, &tM, 1, &e->sM) ||
                la_sp_from_trips(al, &tV, 1, &e->sV) || la_sp_from_trips(al, &tC, 1, &e->sC) ||
                la_sp_from_trips(al, &e->tKe, 1, &e->sKe)))
        st = EOM_ERR_NOMEM;
    la_trip_free(al, &tKs);
    la_trip_free(al, &tM);
    la_trip_free(al, &tV);
    la_trip_free(al, &tC);
    return st;
}

void eomi_eqs_free(const eomi_allocator *al, eomi_eqs *e)
{
    la_sp *sp[] = {&e->sJ, &e->sJnh, &e->sH, &e->sKs, &e->sM, &e->sKe, &e->sK, &e->sC, &e->sV,
                  &e->sMt, &e->sKt, &e->sCt};
    for (size_t i = 0; i < sizeof sp / sizeof sp[0]; i++)
        la_sp_free(al, sp[i]);
    la_trip_free(al, &e->tKe);
    la_trip_free(al, &e->tK);
    if (!e->qJ_borrowed)
        la_sqr_free(al, &e->qJ);
    eomi_free(al, e->N1own);
    if (e->n2_alias)
        e->N2 = NULL;
    for (int s = 0; s < ROW_SET_COUNT; s++)
        eomi_free(al, e->rows[s]);
    double *all[] = {e->Ks, e->Cs, e->Is, e->M, e->K, e->Ke, e->C, e->V, e->F, e->lambda, e->defl};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        eomi_free(al, all[i]);
    if (!e->factors_borrowed) {
        la_qr_free(al, &e->fJ);
        la_qr_free(al, &e->fN);
        eomi_free(al, e->N2);
    }
    memset(e, 0, sizeof *e);
}
