/* libeom core: assembling the matrices of the unconstrained system.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <string.h>

#include "core/equations.h"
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

/* Scatters every item's G blocks into its dense row matrix. */
static void scatter_rows(const eomi_model *m, eomi_eqs *e)
{
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->set == ROWS_NONE)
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

/* X += H^T S H for the s x s block-diagonal S. */
static int congruence(const eomi_allocator *al, int s, int n6, const double *H, const double *S,
                      double *X)
{
    if (s == 0)
        return EOM_OK;
    double *SH = eomi_dalloc(al, (size_t)s * n6);
    if (!SH)
        return EOM_ERR_NOMEM;
    la_gemm('N', 'N', s, n6, s, 1.0, S, s, H, s, 0.0, SH, s);
    la_gemm('T', 'N', n6, n6, s, 1.0, H, s, SH, s, 1.0, X, n6);
    eomi_free(al, SH);
    return EOM_OK;
}

static void mass_and_motion(const eomi_model *m, eomi_eqs *e)
{
    int n6 = e->n6;
    for (int b = 0; b < m->nbody; b++) {
        const cbody *B = &m->bodies[b];
        double mI[9] = {B->mass, 0, 0, 0, B->mass, 0, 0, 0, B->mass};
        eomi_add_block(e->M, n6, m->nbody, b, 0, b, 0, mI, 1.0);
        eomi_add_block(e->M, n6, m->nbody, b, 3, b, 3, B->inertia, 1.0);
        double S[9], h[3], mv[3];
        skew3(B->v, S);
        eomi_add_block(e->V, n6, m->nbody, b, 0, b, 3, S, 1.0);
        for (int i = 0; i < 3; i++) {
            h[i] = B->inertia[i] * B->w[0] + B->inertia[i + 3] * B->w[1] + B->inertia[i + 6] * B->w[2];
            mv[i] = B->mass * B->v[i];
        }
        skew3(h, S);
        eomi_add_block(e->C, n6, m->nbody, b, 3, b, 3, S, -1.0);
        skew3(mv, S);
        eomi_add_block(e->C, n6, m->nbody, b, 0, b, 3, S, -1.0);
    }
}

/* Generalised loads and their stiffness: a load fixed in the axes of body
 * c, seen from body b rotated by theta_b, changes by [f]x (theta_b - theta_c). */
static void loads(const eomi_model *m, eomi_eqs *e)
{
    int n6 = e->n6, nb = m->nbody;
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
        eomi_add_block(e->K, n6, nb, b, 0, b, 3, Fx, -1.0);
        eomi_add_block(e->K, n6, nb, b, 0, c, 3, Fx, 1.0);
        /* [r]x [f]x + [tau]x */
        skew3(ci->moment, T);
        for (int jj = 0; jj < 3; jj++)
            for (int ii = 0; ii < 3; ii++)
                for (int k = 0; k < 3; k++)
                    T[ii + 3 * jj] += Rx[ii + 3 * k] * Fx[k + 3 * jj];
        eomi_add_block(e->K, n6, nb, b, 3, b, 3, T, -1.0);
        eomi_add_block(e->K, n6, nb, b, 3, c, 3, T, 1.0);
    }
}

int eomi_eqs_build(const eomi_model *m, eomi_eqs *e)
{
    const eomi_allocator *al = m->al;
    memset(e, 0, sizeof *e);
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
    mass_and_motion(m, e);
    loads(m, e);
    const double *H = e->rows[ROWS_DEFLECTION];
    if (congruence(al, s, n6, H, e->Ks, e->Ke) || congruence(al, s, n6, H, e->Cs, e->C) ||
        congruence(al, s, n6, H, e->Is, e->M))
        return EOM_ERR_NOMEM;
    return EOM_OK;
}

void eomi_eqs_free(const eomi_allocator *al, eomi_eqs *e)
{
    for (int s = 0; s < ROW_SET_COUNT; s++)
        eomi_free(al, e->rows[s]);
    double *all[] = {e->Ks, e->Cs, e->Is, e->M, e->K, e->Ke, e->C, e->V, e->F, e->lambda, e->defl};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        eomi_free(al, all[i]);
    la_qr_free(al, &e->fJ);
    la_qr_free(al, &e->fN);
    eomi_free(al, e->N2);
    memset(e, 0, sizeof *e);
}
