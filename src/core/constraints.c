/* libeom core: the bases of the constraint set (method.md section 8).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * q = N1 a with N1 = null(J); velocities also satisfy J_nh w = 0, so their
 * free directions are N2 = N1 null(J_nh N1) = null([J; J_nh]).  The two QR
 * factorisations behind them are made by the storage (storage.h) and kept:
 * the preloads solve with J^T through the first, and the dependences they
 * reveal name the redundant items.  The warnings are raised here, once for
 * both storages.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/storage.h"

/* The model's length L: the largest distance of a mass centre or an
 * attachment point from the mass centres' centroid (1 when all coincide),
 * rounded down to a power of 2 so that weighting by it is exact.  It
 * scales with the length unit, so J D (translation columns times L, the
 * rotation columns' lever arms unchanged) has columns of like size in any
 * units, and the null space computed from it loses no digits to them. */
static double model_length(const eomi_model *m)
{
    double len = eomi_model_extent(m);
    if (!(len > 0) || !isfinite(len))
        return 1.0;
    int ex;
    (void)frexp(len, &ex); /* len = f 2^ex, 1/2 <= f < 1 */
    return ldexp(1.0, ex - 1);
}

double eomi_null_length(const eomi_model *m)
{
    /* translations are weighted up only: weighting them down (lengths in
     * km) measured the bicycle's roots 7.4e-11 off, against 2e-12
     * unweighted; and below the unit the weighted null space, exact to eps
     * in the weighted coordinates, is off by eps / L in the raw ones along
     * a body's pure translations: tried, a block beside a pendulum at
     * 1e-10 lost the pendulum with EOM_OK (docs/reliability.md, "Observed,
     * not fixed": lengths below the unit) */
    return fmax(model_length(m), 1.0);
}

/* Where the rest of the weights apply (docs/method.md "Weighted null
 * space"; the one rule for every caller): from a length of 2^10 on.
 * Below it N1 is the Householder Q of D null(J D), in error by eps L (at
 * most 2.3e-13 there) and cheaper than X R^-1's two passes, and S = I. */
#define EOMI_ROWS_FROM_LENGTH 1024.0 /* 2^10 */

int eomi_null_full(double len) { return len >= EOMI_ROWS_FROM_LENGTH; }

double eomi_row_length(double len) { return eomi_null_full(len) ? len : 1.0; }

/* A body's coordinates are x, y, z, then three rotations: D weights the
 * first three by len. */
static int is_translation(int j) { return j % 6 < 3; }

void eomi_null_scale_rows(double len, int n6, int ncols, double *X, int ldx)
{
    for (int j = 0; len != 1.0 && j < ncols; j++)
        for (int i = 0; i < n6; i++)
            if (is_translation(i))
                X[i + (size_t)j * ldx] *= len;
}

void eomi_null_scale_cols(double len, int m, int n6, double *X, int ldx)
{
    for (int j = 0; len != 1.0 && j < n6; j++)
        for (int i = 0; is_translation(j) && i < m; i++)
            X[i + (size_t)j * ldx] *= len;
}

/* A force row of J moves a translation, a moment row only rotations: in
 * J D the force rows are of size L (the translations' weight and the lever
 * arms), the moment rows of size 1. */
static int is_force_row(int i, int n6, const double *J, int ldj)
{
    for (int j = 0; j < n6; j++)
        if (is_translation(j) && J[i + (size_t)j * ldj] != 0)
            return 1;
    return 0;
}

void eomi_force_rows_scale(double len, int m, int n6, const double *J, int ldj, int ncols,
                           double *X, int ldx)
{
    for (int i = 0; len != 1.0 && i < m; i++)
        if (is_force_row(i, n6, J, ldj))
            for (int j = 0; j < ncols; j++)
                X[i + (size_t)j * ldx] /= len;
}

/* The structured storage's forms of the same weights (storage_sparse.c),
 * with J in compressed columns. */
double eomi_null_weight(double len, int j)
{
    return is_translation(j) ? len : 1.0;
}

void eomi_force_rows_weights(double len, const la_sp *J, double *s)
{
    for (int i = 0; i < J->m; i++)
        s[i] = 1.0;
    for (int j = 0; len != 1.0 && j < J->n; j++)
        for (la_index k = J->p[j]; is_translation(j) && k < J->p[j + 1]; k++)
            if (J->x[k] != 0)
                s[J->i[k]] = 1.0 / len;
}

/* Row i of X D's 2-norm by sums scaled by its largest modulus, for rows
 * whose plain sum overflowed or underflowed (la_norm_plain). */
static double weighted_row_scaled(double len, int i, int n6, const double *X, int ldx)
{
    double top = 0, ss = 0;
    for (int j = 0; j < n6; j++)
        top = fmax(top, fabs(X[i + (size_t)j * ldx] * (is_translation(j) ? len : 1.0)));
    for (int j = 0; top > 0 && top <= DBL_MAX && j < n6; j++) {
        double x = X[i + (size_t)j * ldx] * (is_translation(j) ? len : 1.0) / top;
        ss += x * x;
    }
    return top * sqrt(ss);
}

double eomi_weighted_row_size(double len, int m, int n6, const double *X, int ldx)
{
    double big = 0;
    for (int i = 0; i < m; i++) {
        double ss = 0;
        for (int j = 0; j < n6; j++) {
            double x = X[i + (size_t)j * ldx] * (is_translation(j) ? len : 1.0);
            ss += x * x;
        }
        double size = sqrt(ss);
        big = fmax(big, la_norm_plain(size) ? size : weighted_row_scaled(len, i, n6, X, ldx));
    }
    return big;
}

/* The rank rule of the small factor of (J_nh N1)^T alone, max(t, k1) eps
 * of its largest pivot, judges J_nh N1 as if its entries were exact; they
 * carry N1's error, which grows with cond(J), whereas the product's size
 * shrinks when J_nh repeats J.  The bound is first order: N1 spans the
 * null space of J + dJ, |dJ| <= max(q, n6) eps |J|, so a row c^T J of J_nh
 * gives c^T dJ N1 on N1, |c| <= |row| / sigma_min(J). */
double eomi_nh_rank_floor(int q, int n6, double cond_j, double nh_row)
{
    if (q == 0)
        return 0.0; /* N1 = I, exact */
    return (q > n6 ? q : n6) * DBL_EPSILON * cond_j * nh_row;
}

/* ---- the factorisation kept for eom_linearise_into, either storage's ---- */

void eomi_factor_cache_free(eomi_factor_cache *c)
{
    if (!c)
        return;
    eomi_factor_cache_free(c->other);
    eomi_allocator al = c->al;
    eomi_free(&al, c->J);
    eomi_free(&al, c->Jnh);
    la_qr_free(&al, &c->fJ);
    la_qr_free(&al, &c->fN);
    eomi_free(&al, c->N2);
    la_sp_free(&al, &c->sJ);
    la_sp_free(&al, &c->sJnh);
    la_sqr_free(&al, &c->qJ);
    eomi_free(&al, c->N1);
    eomi_free(&al, c->picks.block);
    eomi_free(&al, c->picks.vblock);
    eomi_free(&al, c->picks.pblock);
    la_sqr_free(&al, &c->picks.jd);
    eomi_free(&al, c);
}

/* made in place of the cache of its path in *keep (whose count of reuses
 * it carries on), beside the other path's. */
static void keep_cache(eomi_factor_cache **keep, eomi_factor_cache *made)
{
    eomi_factor_cache *same = NULL, *other = NULL;
    for (eomi_factor_cache *c = *keep; c; c = c->other) {
        if (c->sparse == made->sparse)
            same = c;
        else
            other = c;
    }
    if (same) {
        made->reuses = same->reuses;
        made->picks.reuses = same->picks.reuses;
        same->other = NULL;
        eomi_factor_cache_free(same);
    }
    if (other)
        other->other = NULL;
    made->other = other;
    *keep = made;
}

/* Room beside a new cache for the physical coordinates' picks made with
 * its N1 (coordinates.c fills it), allocated right after the copy: it is
 * as optional (out of memory, the picks are not kept) and its failures
 * come with the copy's.  T Y and Lb^-1, kept only without unit kinematic
 * rows, get their room from coordinates.c when first kept (vblock). */
static void pick_room(const eomi_model *m, eomi_factor_cache *c)
{
    eomi_kept_picks *kp = &c->picks;
    int ng = 0, k1 = c->k1, k2 = c->k2;
    if (c->fallback || m->sys->coordinates == EOM_COORDINATES_ORTHONORMAL)
        return;
    for (int i = 0; i < m->nitems; i++)
        ng += m->items[i].type == EOM_ITEM_COORDINATE;
    size_t nd = (size_t)(ng + k1) * k1, ni = (size_t)k1 + k2;
    double *d = eomi_alloc(&c->al, nd * sizeof *d + ni * sizeof(int) + 1);
    if (!d)
        return;
    kp->block = d;
    kp->ng_room = ng;
    kp->rows = d;
    kp->tinv = d + (size_t)ng * k1;
    kp->pos = (int *)(d + nd);
    kp->vel = kp->pos + k1;
}

int eomi_factor_kept(const eomi_model *m, eomi_eqs *e, const eomi_factor_ops *ops)
{
    eomi_factor_cache **keep = m->factors;
    for (eomi_factor_cache *c = keep ? *keep : NULL; c; c = c->other)
        if (ops->fits(c, e)) {
            int st = ops->take(m->al, c, e);
            e->kept = st ? NULL : c;
            return st;
        }
    int st = ops->afresh(m, e);
    if (!keep || (st && st != EOMI_FALLBACK))
        return st;
    eomi_factor_cache *made = ops->make(m->factors_al, e);
    if (made) { /* else the call goes on without keeping it: it is optional */
        pick_room(m, made);
        keep_cache(keep, made);
    }
    e->kept = st ? NULL : made;
    return st;
}

/* Redundant rows of J, and rows of J_nh that repeat constraints already
 * imposed: a warning naming the items involved.  (The structured storage
 * hands rank J < q over to the dense one, so redundant_rows is asked only
 * where it exists.) */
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
    if (nq > 0 && (st = e->store->redundant_rows(m->al, e, dep)) >= 0) {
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

/* Near dependence of the rows of J (docs/method.md, "Constraint null
 * space").  Each storage screens its own factor of J^T: a pivot |R_kk|
 * below EOMI_NEAR_SCREEN of the largest marks its row and the rows it
 * combines with.  Whatever the column order, sigma_min <= |R_kk| <=
 * sigma_max, so a small pivot always means a near dependence; the smallest
 * pivot of a nearly dependent set is close to sigma_min in either order,
 * not equal to it, and the factor 100 between the screen and the warning
 * level absorbs the difference between the two storages' orders.  The
 * marked rows are then judged once, storage-independently: a pivoted QR of
 * those rows alone, whose pivots below EOMI_NEAR_RTOL of its largest
 * confirm the dependence, and a second one of the confirmed rows, whose
 * smallest pivot ratio the warning prints.  Both storages thus name the
 * same items with the same number. */
#define EOMI_NEAR_SCREEN 1e-6
#define EOMI_NEAR_RTOL 1e-8

/* Replaces the marked rows of J (dep) by those of them that a pivoted QR
 * of the marked rows alone finds nearly dependent; the count of small
 * pivots, or a negative status. */
static int judge_rows(const eomi_model *m, const eomi_eqs *e, int *dep, double *ratio)
{
    int q = e->nrow[ROWS_CONSTRAINT], n6 = e->n6, count = 0;
    int *pos = eomi_alloc(m->al, (size_t)q * sizeof *pos);
    if (!pos)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < q; i++)
        pos[i] = dep[i] ? count++ : -1;
    double *rows = eomi_dalloc(m->al, (size_t)count * n6 + 1);
    int *sub = eomi_alloc(m->al, (size_t)(count + 1) * sizeof *sub);
    la_qr f;
    memset(&f, 0, sizeof f);
    int n = EOM_ERR_NOMEM;
    if (rows && sub) {
        e->store->copy_rows(e, ROWS_CONSTRAINT, pos, count, rows);
        n = la_qr_factor(m->al, count, n6, rows, count, &f);
    }
    if (n == EOM_OK)
        n = la_qr_near_dependent_rows(m->al, &f, EOMI_NEAR_RTOL, sub, ratio);
    for (int i = 0; n >= 0 && i < q; i++)
        if (pos[i] >= 0)
            dep[i] = sub[pos[i]];
    la_qr_free(m->al, &f);
    eomi_free(m->al, pos);
    eomi_free(m->al, rows);
    eomi_free(m->al, sub);
    return n;
}

/* The screen, then the judgement twice (the second on the confirmed rows
 * only, so that the number printed belongs to the items named). */
static int near_dependent(const eomi_model *m, const eomi_eqs *e, int *dep, double *ratio)
{
    int n = e->store->near_dependent_rows(m->al, e, EOMI_NEAR_SCREEN, dep);
    for (int pass = 0; pass < 2 && n > 0; pass++)
        n = judge_rows(m, e, dep, ratio);
    return n;
}

/* Constraint rows that are independent, but only just (the reactions they
 * share are then ill determined): a warning naming the items involved. */
static int warn_ill_conditioned(const eomi_model *m, const eomi_eqs *e)
{
    int q = e->nrow[ROWS_CONSTRAINT];
    if (q < 2)
        return EOM_OK;
    int *dep = eomi_alloc(m->al, (size_t)q * sizeof *dep);
    if (!dep)
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory");
    double ratio = 1.0;
    int n = near_dependent(m, e, dep, &ratio);
    int st = n == EOM_ERR_NOMEM ? eomi_error(m->sys, n, "out of memory")
             : n < 0 ? eomi_error(m->sys, n, "a linear-algebra routine failed while judging "
                                  "nearly redundant constraints")
                     : EOM_OK;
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

int eomi_constraints(const eomi_model *m, eomi_eqs *e)
{
    int st = e->store->factor_constraints(m, e);
    if (st == EOM_ERR_NOMEM)
        return eomi_error(m->sys, st, "out of memory factoring the constraints");
    if (st < 0)
        return eomi_error(m->sys, st, "a linear-algebra routine failed factoring the constraints");
    if (st)
        return st; /* EOMI_FALLBACK */
    st = warn_redundant(m, e);
    return st ? st : warn_ill_conditioned(m, e);
}
