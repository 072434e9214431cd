/* libeom core: preloads and static deflection (method.md section 5).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Unknowns: lambda_J (forces of links and rigid points, one per row of J)
 * and lambda_H (forces of elastic items, one per row of H), with
 * J^T lambda_J + H^T lambda_H = -F.  Statically determinate systems are
 * solved from equilibrium alone; otherwise the item stiffnesses are used
 * too, and a singular system gets EoM's minimum-norm best guess.  The
 * branch decisions, the equilibrium check and the warnings are here; the
 * solves are the storage's (storage.h).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/storage.h"
#include "linalg/la.h"

/* Records the condition estimate of the equilibrium solve of a determinate
 * system (the preloads from equilibrium alone: [N1^T H^T; S] on the dense
 * path, [J^T H^T; 0 S] on the structured one, both pure geometry).  The
 * deflection and indeterminate solves mix stiffnesses with geometry in one
 * matrix, whose pivot ratio says nothing about accuracy, so they are not
 * estimated (docs/method.md). */
void eomi_note_preload_cond(eomi_eqs *e, double cond)
{
    e->preload_cond = fmax(e->preload_cond, cond);
}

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
    int n6 = e->n6;
    const eomi_allocator *al = m->al;
    double *r = eomi_dalloc(al, (size_t)n6);
    double *a = eomi_dalloc(al, (size_t)n6);
    if (!r || !a) {
        eomi_free(al, r);
        eomi_free(al, a);
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory checking equilibrium");
    }
    e->store->equilibrium_terms(e, r, a);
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

/* When stiffness is needed to share the loads and the elastic rows are
 * themselves dependent (rank H < s), say which items share them. */
static int warn_indeterminate(const eomi_model *m, const eomi_eqs *e)
{
    int s = e->nrow[ROWS_DEFLECTION];
    if (s == 0)
        return EOM_OK;
    int *dep = eomi_alloc(m->al, (size_t)s * sizeof *dep);
    if (!dep)
        return EOM_ERR_NOMEM;
    int ndep = 0;
    int st = e->store->dependent_rows(m->al, e, ROWS_DEFLECTION, dep, &ndep);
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

/* Which branch of method.md 5 applies, and its solution, on either
 * storage.  J of full row rank: rigid (no elastic rows), determinate,
 * indeterminate with a regular augmented system; otherwise (or with rank
 * J < q) EoM's minimum-norm best guess. */
static int solve_branch(const eomi_model *m, eomi_eqs *e, const given_preloads *g)
{
    const eomi_storage *store = e->store;
    int q = e->nrow[ROWS_CONSTRAINT], s = e->nrow[ROWS_DEFLECTION];
    int full_J = e->rankJ == q, st = EOM_OK, guess = 0;
    if (q + s == 0)
        return EOM_OK;
    if (full_J && s == 0)
        return store->rigid_forces(m, e); /* nothing deflects */
    if (full_J) {
        int determinate = 0, regular = 0;
        st = store->determinate(m, e, g, &determinate);
        if (st || determinate)
            return st;
        if ((st = warn_indeterminate(m, e)))
            return st;
        st = store->regular(m, e, g, &regular);
        if (st || regular)
            return st;
    }
    st = store->best_guess(m, e, g, &guess);
    if (!st && guess)
        st = eomi_warn(m->sys, "some preloads cannot be found uniquely: the preloads are a "
                               "minimum-norm best guess");
    return st;
}

/* Springs of known preload report exactly the given value (the solution
 * reproduces it only to round-off). */
static int solve_preloads(const eomi_model *m, eomi_eqs *e, const given_preloads *g)
{
    int st = solve_branch(m, e, g);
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
