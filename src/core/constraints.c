/* libeom core: the bases of the constraint set (method.md section 8).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * q = N1 a with N1 = null(J); velocities also satisfy J_nh w = 0, so their
 * free directions are N2 = N1 null(J_nh N1) = null([J; J_nh]).  The two QR
 * factorisations behind them are kept: the preloads solve with J^T through
 * the first, and the dependences they reveal name the redundant items.
 */
#include <stdio.h>
#include <string.h>

#include "core/equations.h"

/* Redundant rows of J, and rows of J_nh that repeat constraints already
 * imposed: a warning naming the items involved. */
static int warn_redundant(const eomi_model *m, const eomi_eqs *e)
{
    int q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    int nq = q - e->rankJ, nt = t - e->fN.rank;
    if (nq == 0 && nt == 0)
        return EOM_OK;
    int *dep = eomi_alloc(m->al, (size_t)(q + t + 1) * sizeof *dep);
    if (!dep)
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory");
    char list[800];
    size_t used = 0;
    list[0] = 0;
    int st = EOM_OK;
    if (nq > 0 && (st = la_qr_dependent_rows(m->al, &e->fJ, dep)) >= 0) {
        eomi_list_items(m, ROWS_CONSTRAINT, dep, list, sizeof list, &used);
        st = EOM_OK;
    }
    if (!st && nt > 0 && (st = la_qr_dependent_rows(m->al, &e->fN, dep)) >= 0) {
        eomi_list_items(m, ROWS_NH, dep, list, sizeof list, &used);
        st = EOM_OK;
    }
    eomi_free(m->al, dep);
    if (st)
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory");
    return eomi_warn(m->sys,
                     "redundant constraints: %d constraint row%s repeat%s others, among: %s",
                     nq + nt, nq + nt == 1 ? "" : "s", nq + nt == 1 ? "s" : "", list);
}

/* Constraint rows that are independent, but only just (pivot ratio below
 * 1e-8: the reactions they share are then ill determined): a warning
 * naming the items involved.  On the dense path; the structured one hands
 * such models over (nearly_dependent). */
static int warn_ill_conditioned(const eomi_model *m, const eomi_eqs *e)
{
    int q = e->nrow[ROWS_CONSTRAINT];
    if (q < 2)
        return EOM_OK;
    int *dep = eomi_alloc(m->al, (size_t)q * sizeof *dep);
    if (!dep)
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory");
    double ratio;
    int n = la_qr_near_dependent_rows(m->al, &e->fJ, 1e-8, dep, &ratio);
    int st = n < 0 ? eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory") : EOM_OK;
    if (n > 0) {
        char list[800];
        size_t used = 0;
        list[0] = 0;
        eomi_list_items(m, ROWS_CONSTRAINT, dep, list, sizeof list, &used);
        st = eomi_warn(m->sys,
                       "nearly redundant constraints (pivot ratio %.1e: their shared reactions "
                       "are ill determined) among: %s",
                       ratio, list);
    }
    eomi_free(m->al, dep);
    return st;
}

/* Near dependence seen on the structured factor: R's diagonal spreads by
 * more than EOMI_NEAR_SPREAD.  The spread max|R_kk| / min|R_kk| is a lower
 * bound of the condition number of J^T whatever the column order, and the
 * dense path warns at a pivot ratio of 1e-8; handing the model over from a
 * spread of 1e6 on leaves the dense path to decide and to name the items,
 * so both paths give the same warnings (docs/performance.md). */
#define EOMI_NEAR_SPREAD 1e6
static int nearly_dependent(const la_sqr *f)
{
    return f->rank > 1 && la_sqr_diag_cond(f) > EOMI_NEAR_SPREAD;
}

/* The structured path: one sparse QR of J^T, A E = Q R, gives
 * N1 = Q [0; I] (formed by applying Q to the last k1 unit vectors);
 * null(J_nh N1) comes from a dense QR of the small (J_nh N1)^T, and
 * N2 = Q [0; null(J_nh N1)].  Redundant rows of either kind fall back to
 * the dense path, which names the items involved. */
static int constraints_sparse(const eomi_model *m, eomi_eqs *e)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    la_sp At;
    int st = la_sp_transpose(al, &e->sJ, &At);
    if (st)
        return st;
    st = la_sqr_factor(al, &At, &e->qJ);
    la_sp_free(al, &At);
    if (st)
        return st;
    e->rankJ = e->qJ.rank;
    if (e->rankJ < q || nearly_dependent(&e->qJ))
        return EOMI_FALLBACK;
    int k1 = e->k1 = n6 - q;
    /* room for Phi = [N1 0] (k2 <= k1 columns of N2, one per input), which
     * takes this storage over: pages not touched cost nothing */
    e->n1_cols = 2 * k1 + e->nrow[ROWS_ACTUATOR];
    if (!(e->N1own = la_scratch(al, (size_t)n6 * e->n1_cols)))
        return EOM_ERR_NOMEM;
    memset(e->N1own, 0, (size_t)n6 * k1 * sizeof *e->N1own);
    for (int j = 0; j < k1; j++)
        e->N1own[q + j + (size_t)j * n6] = 1.0;
    if ((st = la_sqr_qmult(&e->qJ, 'N', k1, e->N1own, n6)))
        return st;
    e->N1 = e->N1own;
    if (t == 0) {
        e->k2 = k1;
        e->N2 = e->N1own;
        e->n2_alias = 1;
        return EOM_OK;
    }
    double *JN = eomi_dalloc(al, (size_t)t * k1 + 1);
    if (!JN)
        return EOM_ERR_NOMEM;
    la_sp_mul('N', 1.0, &e->sJnh, k1, e->N1, n6, 0.0, JN, t);
    st = la_qr_factor(al, t, k1, JN, t, &e->fN);
    eomi_free(al, JN);
    if (st)
        return st;
    if (e->fN.rank < t)
        return EOMI_FALLBACK;
    int k2 = e->k2 = k1 - e->fN.rank;
    if (!(e->N2 = eomi_dalloc(al, (size_t)n6 * k2 + 1)))
        return EOM_ERR_NOMEM;
    la_copy(k1, k2, la_qr_null(&e->fN), k1, e->N2 + q, n6);
    return la_sqr_qmult(&e->qJ, 'N', k2, e->N2, n6);
}

int eomi_constraints(const eomi_model *m, eomi_eqs *e)
{
    const eomi_allocator *al = m->al;
    int n6 = e->n6, q = e->nrow[ROWS_CONSTRAINT], t = e->nrow[ROWS_NH];
    int st;
    if (e->sparse) {
        st = constraints_sparse(m, e);
        if (st <= 0 && st != EOM_OK)
            goto fail;
        return st;
    }
    st = la_qr_factor(al, q, n6, e->rows[ROWS_CONSTRAINT], q, &e->fJ);
    if (st)
        goto fail;
    e->rankJ = e->fJ.rank;
    e->k1 = n6 - e->fJ.rank;
    e->N1 = la_qr_null(&e->fJ);
    double *JN = eomi_dalloc(al, (size_t)t * e->k1 + 1);
    if (!JN) {
        st = EOM_ERR_NOMEM;
        goto fail;
    }
    la_gemm('N', 'N', t, e->k1, n6, 1.0, e->rows[ROWS_NH], t, e->N1, n6, 0.0, JN, t);
    st = la_qr_factor(al, t, e->k1, JN, t, &e->fN);
    eomi_free(al, JN);
    if (st)
        goto fail;
    e->k2 = e->k1 - e->fN.rank;
    e->N2 = eomi_dalloc(al, (size_t)n6 * e->k2 + 1);
    if (!e->N2) {
        st = EOM_ERR_NOMEM;
        goto fail;
    }
    la_gemm('N', 'N', n6, e->k2, e->k1, 1.0, e->N1, n6, la_qr_null(&e->fN), e->k1, 0.0, e->N2, n6);
    st = warn_redundant(m, e);
    return st ? st : warn_ill_conditioned(m, e);
fail:
    if (st == EOM_ERR_NOMEM)
        return eomi_error(m->sys, st, "out of memory factoring the constraints");
    return eomi_error(m->sys, st, "a linear-algebra routine failed factoring the constraints");
}
