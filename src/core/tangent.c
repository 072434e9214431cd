/* libeom core: tangent stiffness of the preloads (method.md section 6).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * K q = -(change of the generalised forces), the forces being seen in the
 * axes of the body they act on.
 */
#include <string.h>

#include "core/equations.h"

typedef eomi_sink kctx;

static void add3(const kctx *k, int rb, int ro, int cb, int co, const double B[9], double s)
{
    eomi_sink_block((kctx *)k, rb, ro, cb, co, B, s);
}

static void mul3(const double A[9], const double B[9], double C[9])
{
    double T[9];
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++)
            T[i + 3 * j] = A[i] * B[3 * j] + A[i + 3] * B[1 + 3 * j] + A[i + 6] * B[2 + 3 * j];
    memcpy(C, T, sizeof T);
}

static void transpose3(const double A[9], double T[9])
{
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++)
            T[j + 3 * i] = A[i + 3 * j];
}

/* t_b = [T0, T1] (3x6) of one end of a line item: the direction change of
 * u caused by the motion of that end is -[u]x t q / L. */
typedef struct tblock {
    double T[2][9]; /* translation part, rotation part */
} tblock;

static void line_t(const citem *ci, tblock t[2])
{
    double U[9], R[9];
    skew3(ci->u, U);
    for (int b = 0; b < 2; b++) {
        double s = b == 0 ? -1.0 : 1.0;
        skew3(ci->r[b], R);
        double UR[9];
        mul3(U, R, UR);
        for (int i = 0; i < 9; i++) {
            t[b].T[0][i] = s * U[i];
            t[b].T[1][i] = -s * UR[i];
        }
    }
}

/* A link or spring in tension P: (P/L) t^T t, and -P t_b^T in the
 * rotation columns of body b. */
static void line_tension(const kctx *k, const citem *ci, double P)
{
    tblock t[2];
    line_t(ci, t);
    double At[9], B[9];
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++)
            for (int ia = 0; ia < 2; ia++)
                for (int ib = 0; ib < 2; ib++) {
                    transpose3(t[a].T[ia], At);
                    mul3(At, t[b].T[ib], B);
                    add3(k, ci->body[a], 3 * ia, ci->body[b], 3 * ib, B, P / ci->len);
                }
    for (int b = 0; b < 2; b++)
        for (int ib = 0; ib < 2; ib++) {
            transpose3(t[b].T[ib], At);
            add3(k, ci->body[b], 3 * ib, ci->body[b], 3, At, -P);
        }
}

/* A twisted link or spring carrying the moment M about u: the moment M u
 * on body1 (-M u on body2) turns with the item's axis, du = -[u]x t q / L,
 * and is seen from axes that turn with each body.  This is not EoM's term
 * (EoM applies the tension formula with P = M); docs/method.md. */
static void line_twist(const kctx *k, const citem *ci, double M)
{
    tblock t[2];
    line_t(ci, t);
    double U[9], B[9];
    skew3(ci->u, U);
    for (int b = 0; b < 2; b++)
        for (int ib = 0; ib < 2; ib++) {
            mul3(U, t[b].T[ib], B);
            add3(k, ci->body[0], 3, ci->body[b], 3 * ib, B, M / ci->len);
            add3(k, ci->body[1], 3, ci->body[b], 3 * ib, B, -M / ci->len);
        }
    add3(k, ci->body[0], 3, ci->body[0], 3, U, -M);
    add3(k, ci->body[1], 3, ci->body[1], 3, U, M);
}

/* Links and springs: the tension, or with twist the moment about u. */
void eomi_line_tangent(kctx *k, const citem *ci, const double *lam)
{
    if (ci->nf)
        line_tension(k, ci, lam[0]);
    else
        line_twist(k, ci, lam[0]);
}

void eomi_no_tangent(kctx *k, const citem *ci, const double *lam)
{
    (void)k;
    (void)ci;
    (void)lam;
}

/* A rigid or flex point carrying the force f = S_f^T lambda_f and moment
 * mu = S_m^T lambda_m. */
void eomi_point_tangent(kctx *k, const citem *ci, const double *lam)
{
    double fm[6];
    eom_preload_kind kind;
    eomi_point_preload(ci, lam, fm, &kind);
    const double *f = fm, *mu = fm + 3;
    int b1 = ci->body[0], b2 = ci->body[1];
    /* A slider's normal (forces 1 or 2, no rolling axis) is fixed in body2,
     * whatever its moments: the force keeps its direction in body2 as body2
     * turns.  EoM takes it fixed in ground for 2 or 3 moments, which loses
     * the coupling of a preloaded slider on a moving body
     * (docs/method.md, tests/core/test_slider.c). */
    int slider = (ci->nf == 1 || ci->nf == 2) && !ci->rolling;
    int c = slider ? b2 : k->nbody;
    double F[9], R1[9], R2[9], Rx[9], R1t[9], R2t[9];
    skew3(f, F);
    skew3(ci->r[0], Rx);
    mul3(Rx, F, R1);
    skew3(ci->r[1], Rx);
    mul3(Rx, F, R2);
    transpose3(R1, R1t);
    transpose3(R2, R2t);
    add3(k, b1, 0, b1, 3, F, -1);
    add3(k, b1, 0, c, 3, F, 1);
    add3(k, b2, 0, b2, 3, F, 1);
    add3(k, b2, 0, c, 3, F, -1);
    add3(k, b1, 3, b1, 3, R1, -1);
    add3(k, b1, 3, c, 3, R1, 1);
    add3(k, b2, 3, b2, 3, R2, 1);
    add3(k, b2, 3, c, 3, R2, -1);
    /* the contact point slides on body2 */
    add3(k, b2, 3, b1, 0, F, -1);
    add3(k, b2, 3, b2, 0, F, 1);
    add3(k, b2, 3, b1, 3, R1t, 1);
    add3(k, b2, 3, b2, 3, R2t, -1);
    double Q[9], Mx[9], P[9];
    if (ci->rolling) {
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 3; i++)
                P[i + 3 * j] = ci->ur[i] * ci->ur[j];
        mul3(R1t, P, Q);
        for (int i = 0; i < 9; i++)
            Q[i] = -Q[i];
        add3(k, b1, 3, b1, 3, Q, -1);
        add3(k, b1, 3, b2, 3, Q, 1);
        add3(k, b2, 3, b2, 3, Q, -1);
        add3(k, b2, 3, b1, 3, Q, 1);
    } else if (ci->nm == 2) {
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < 3; i++)
                P[i + 3 * j] = ci->u[i] * ci->u[j];
        skew3(mu, Mx);
        mul3(Mx, P, Q);
        add3(k, b1, 3, b1, 3, Q, -1);
        add3(k, b2, 3, b2, 3, Q, 1);
    } else if (ci->nm == 1) {
        skew3(mu, Q);
        add3(k, b1, 3, b1, 3, Q, -0.5);
        add3(k, b1, 3, b2, 3, Q, 0.5);
        add3(k, b2, 3, b2, 3, Q, 0.5);
        add3(k, b2, 3, b1, 3, Q, -0.5);
    }
}

int eomi_tangent(const eomi_model *m, eomi_eqs *e)
{
    kctx k = {e->sparse ? NULL : e->K, e->sparse ? &e->tK : NULL, m->al, e->n6, m->nbody, 0};
    int q = e->nrow[ROWS_CONSTRAINT];
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->set == ROWS_CONSTRAINT)
            eomi_rules(ci->type)->tangent(&k, ci, e->lambda + ci->row0);
        else if (ci->set == ROWS_DEFLECTION)
            eomi_rules(ci->type)->tangent(&k, ci, e->lambda + q + ci->row0);
    }
    if (e->sparse) {
        /* K = K_e + the load and tangent stiffness */
        la_trip both[2] = {e->tKe, e->tK};
        int st = k.err ? EOM_ERR_NOMEM : la_sp_from_trips(m->al, both, 2, &e->sK);
        la_trip_free(m->al, &e->tKe);
        la_trip_free(m->al, &e->tK);
        return st ? eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory forming the stiffness") : EOM_OK;
    }
    size_t nn = (size_t)e->n6 * e->n6;
    for (size_t i = 0; i < nn; i++)
        e->K[i] += e->Ke[i];
    return EOM_OK;
}
