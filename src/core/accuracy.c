/* libeom core: how much accuracy the massless elimination will cost.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * eom_linearise itself loses nothing to massless bodies: their coordinates
 * stay in the descriptor system (E singular).  But every use of the result
 * eliminates them (eom_ss_explicit, the eigenvalues of the pencil), and
 * that elimination forms the stiffness left on the bodies with mass as a
 * Schur complement, S = K_yy - K_yz K_zz^-1 K_zy over the configuration
 * directions y with mass and z without.  When its two terms nearly cancel,
 * S carries a relative error of about eps (||K_yy|| + ||K_yz K_zz^-1 K_zy||)
 * / ||S||: springs in series through a massless
 * body with stiffness ratio 1e12 leave k1 k2 / (k1 + k2) with four digits.
 * This estimate is made here, once, for both storages (the dense and the
 * structured one differ only in how K N1 is formed), and a warning naming
 * the massless bodies and the elastic items on them is raised when it
 * exceeds EOMI_ACCURACY_RTOL (docs/method.md).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/equations.h"
#include "linalg/la.h"

/* Whether column c of a matrix of the equations is exactly zero, in
 * either storage. */
static int column_zero(const eomi_eqs *e, const double *dense, const la_sp *sparse, int c)
{
    if (e->sparse) {
        for (la_index p = sparse->p[c]; p < sparse->p[c + 1]; p++)
            if (sparse->x[p] != 0.0)
                return 0;
        return 1;
    }
    for (int r = 0; r < e->n6; r++)
        if (dense[r + (size_t)c * e->n6] != 0.0)
            return 0;
    return 1;
}

/* Coordinates whose column of M is exactly zero (no mass, no inertia, no
 * inertance): mask[c] = 1.  Returns how many. */
static int massless_coordinates(const eomi_eqs *e, int *mask)
{
    int count = 0;
    for (int c = 0; c < e->n6; c++) {
        mask[c] = column_zero(e, e->M, &e->sM, c);
        count += mask[c];
    }
    return count;
}

/* Whether an item of a constraint set (links, rigid and nh points) joins
 * body b. */
static int constrained(const eomi_model *m, int b)
{
    for (int i = 0; i < m->nitems; i++)
        if (m->items[i].set == ROWS_CONSTRAINT || m->items[i].set == ROWS_NH)
            for (int k = 0; k < m->items[i].nb; k++)
                if (m->items[i].body[k] == b)
                    return 1;
    return 0;
}

/* A body with no mass, no inertia, no stiffness on any of its coordinates
 * and no constraint is free in a way the equations cannot determine (E and
 * A both have zero columns): most often a misspelt "mass" loaded with
 * EOM_JSON_LENIENT, or a body nothing was attached to.  A warning, not an
 * error: the result is still well defined as a descriptor system.  Exact
 * zeros are the test (a structural property, no tolerance). */
static int warn_free_massless(const eomi_model *m, const eomi_eqs *e, const int *mask)
{
    for (int b = 0; b < m->nbody; b++) {
        int free_body = 1;
        for (int c = 6 * b; c < 6 * b + 6 && free_body; c++)
            free_body = mask[c] && column_zero(e, e->K, &e->sK, c);
        if (!free_body || constrained(m, b))
            continue;
        char label[EOMI_LABEL_SIZE];
        int st = eomi_warn(m->sys,
                           "%s has no mass and no inertia, and no stiffness or constraint "
                           "holds it: its motion is undetermined (is 'mass' misspelt?)",
                           eomi_item_label(m->sys, m->bodies[b].item, label, sizeof label));
        if (st)
            return st;
    }
    return EOM_OK;
}

/* Y = K X (n6 x ncols), either storage. */
static void mul_K(const eomi_eqs *e, int ncols, const double *X, double *Y)
{
    if (e->sparse)
        la_sp_mul('N', 1.0, &e->sK, ncols, X, e->n6, 0.0, Y, e->n6);
    else
        la_gemm('N', 'N', e->n6, ncols, e->n6, 1.0, e->K, e->n6, X, e->n6, 0.0, Y, e->n6);
}

static double frobenius(int m, int n, const double *A, int lda)
{
    double s = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++)
            s += A[i + (size_t)j * lda] * A[i + (size_t)j * lda];
    return sqrt(s);
}

/* The work space of one estimate. */
typedef struct elim {
    int k1, nz, ny;
    double *Z, *Y;  /* massless and massive directions of a (k1 x nz, k1 x ny) */
    double *Ka;     /* N1^T K N1, k1 x k1 */
} elim;

static void elim_free(const eomi_allocator *al, elim *x)
{
    eomi_free(al, x->Z);
    eomi_free(al, x->Y);
    eomi_free(al, x->Ka);
}

/* The configuration directions a (q = N1 a) that move only massless
 * coordinates: the null space of N1's rows at the coordinates with mass;
 * Y its orthogonal complement. */
static int split_directions(const eomi_allocator *al, const eomi_eqs *e, const int *mask, elim *x)
{
    int n6 = e->n6, k1 = e->k1, nm = 0;
    double *N1m = eomi_dalloc(al, (size_t)n6 * k1 + 1);
    if (!N1m)
        return EOM_ERR_NOMEM;
    for (int c = 0; c < n6; c++)
        if (!mask[c]) {
            for (int j = 0; j < k1; j++)
                N1m[nm + (size_t)j * n6] = e->N1[c + (size_t)j * n6];
            nm++;
        }
    int st = la_null(al, nm, k1, N1m, n6, &x->Z, &x->nz, NULL);
    eomi_free(al, N1m);
    if (st || x->nz == 0 || x->nz == k1)
        return st;
    double *Zt = eomi_dalloc(al, (size_t)x->nz * k1);
    if (!Zt)
        return EOM_ERR_NOMEM;
    for (int j = 0; j < x->nz; j++)
        for (int i = 0; i < k1; i++)
            Zt[j + (size_t)i * x->nz] = x->Z[i + (size_t)j * k1];
    st = la_null(al, x->nz, k1, Zt, x->nz, &x->Y, &x->ny, NULL);
    eomi_free(al, Zt);
    return st;
}

/* Ka = N1^T K N1. */
static int reduced_stiffness(const eomi_allocator *al, const eomi_eqs *e, elim *x)
{
    int n6 = e->n6, k1 = e->k1;
    double *KN = eomi_dalloc(al, (size_t)n6 * k1);
    x->Ka = eomi_dalloc(al, (size_t)k1 * k1);
    if (!KN || !x->Ka) {
        eomi_free(al, KN);
        return EOM_ERR_NOMEM;
    }
    mul_K(e, k1, e->N1, KN);
    la_gemm('T', 'N', k1, k1, n6, 1.0, e->N1, n6, KN, n6, 0.0, x->Ka, k1);
    eomi_free(al, KN);
    return EOM_OK;
}

/* P^T Ka Q (rows of P, columns of Q: k1 x np, k1 x nq) into out (np x nq). */
static int project(const eomi_allocator *al, const elim *x, const double *P, int np,
                   const double *Q, int nq, double *out)
{
    double *KQ = eomi_dalloc(al, (size_t)x->k1 * nq + 1);
    if (!KQ)
        return EOM_ERR_NOMEM;
    la_gemm('N', 'N', x->k1, nq, x->k1, 1.0, x->Ka, x->k1, Q, x->k1, 0.0, KQ, x->k1);
    la_gemm('T', 'N', np, nq, x->k1, 1.0, P, x->k1, KQ, x->k1, 0.0, out, np);
    eomi_free(al, KQ);
    return EOM_OK;
}

/* kappa = (||K_yy|| + ||T||) / ||S||: the size of the terms that cancel in
 * the Schur complement S = K_yy - T, T = K_yz K_zz^-1 K_zy, over the size of
 * what is left (K_zz itself takes no part: a stiff spring to the ground
 * behind a massless body costs nothing, and is not warned about); 0 when the massless directions carry no stiffness of their
 * own (K_zz singular: held by damping or free, nothing is eliminated
 * through stiffness). */
static int schur_amplification(const eomi_allocator *al, const elim *x, double *kappa)
{
    int ny = x->ny, nz = x->nz, rank = 0;
    double *Kyy = eomi_dalloc(al, (size_t)ny * ny), *Kyz = eomi_dalloc(al, (size_t)ny * nz);
    double *Kzy = eomi_dalloc(al, (size_t)nz * ny), *Kzz = eomi_dalloc(al, (size_t)nz * nz);
    double *X = eomi_dalloc(al, (size_t)nz * ny), *T = eomi_dalloc(al, (size_t)ny * ny);
    int st = EOM_ERR_NOMEM;
    *kappa = 0;
    if (!Kyy || !Kyz || !Kzy || !Kzz || !X || !T)
        goto done;
    if (project(al, x, x->Y, ny, x->Y, ny, Kyy) || project(al, x, x->Y, ny, x->Z, nz, Kyz) ||
        project(al, x, x->Z, nz, x->Y, ny, Kzy) || project(al, x, x->Z, nz, x->Z, nz, Kzz))
        goto done;
    if ((st = la_lstsq(al, nz, nz, ny, Kzz, nz, Kzy, nz, X, &rank)) || rank < nz)
        goto done;
    /* T = K_yz K_zz^-1 K_zy, the term that cancels against K_yy */
    la_gemm('N', 'N', ny, ny, nz, 1.0, Kyz, ny, X, nz, 0.0, T, ny);
    double terms = frobenius(ny, ny, Kyy, ny) + frobenius(ny, ny, T, ny);
    for (size_t i = 0; i < (size_t)ny * ny; i++)
        Kyy[i] -= T[i];
    double left = frobenius(ny, ny, Kyy, ny);
    *kappa = left > 0 ? terms / left : terms > 0 ? INFINITY : 0;
done:
    eomi_free(al, Kyy);
    eomi_free(al, Kyz);
    eomi_free(al, Kzy);
    eomi_free(al, Kzz);
    eomi_free(al, X);
    eomi_free(al, T);
    return st;
}

/* mask[c] stays 1 only for the massless coordinates that the directions Z
 * move (N1 Z has an entry above 1e-8 of its largest in row c): a planar
 * body's inertia-free rotations, held by its joints, are not named. */
static int moved_coordinates(const eomi_allocator *al, const eomi_eqs *e, const elim *x,
                             int *mask)
{
    int n6 = e->n6;
    double *NZ = eomi_dalloc(al, (size_t)n6 * x->nz);
    if (!NZ)
        return EOM_ERR_NOMEM;
    la_gemm('N', 'N', n6, x->nz, x->k1, 1.0, e->N1, n6, x->Z, x->k1, 0.0, NZ, n6);
    double big = la_maxabs(n6, x->nz, NZ, n6);
    for (int c = 0; c < n6; c++)
        mask[c] = mask[c] && la_maxabs(1, x->nz, NZ + c, n6) > 1e-8 * big;
    eomi_free(al, NZ);
    return EOM_OK;
}

/* Massless bodies, then the elastic items on them. */
static void massless_items(const eomi_model *m, const int *mask, char *list, size_t size)
{
    size_t used = 0;
    int named = 0, more = 0;
    list[0] = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < (pass ? m->nitems : m->nbody); i++) {
            int on = 0, item = pass ? m->items[i].item : m->bodies[i].item;
            if (pass == 0) {
                for (int c = 0; c < 6; c++)
                    on |= mask[6 * i + c];
            } else if (m->items[i].set == ROWS_DEFLECTION) {
                for (int b = 0; b < m->items[i].nb; b++) {
                    int body = m->items[i].body[b];
                    for (int c = 0; body < m->nbody && c < 6; c++)
                        on |= mask[6 * body + c];
                }
            }
            if (!on)
                continue;
            if (named == EOMI_LIST_MAX || used + EOMI_LABEL_SIZE + 32 >= size) {
                more++;
                continue;
            }
            char label[EOMI_LABEL_SIZE];
            int w = snprintf(list + used, size - used, "%s%s", used ? ", " : "",
                             eomi_item_label(m->sys, item, label, sizeof label));
            if (w > 0)
                used += (size_t)w;
            named++;
        }
    if (more)
        snprintf(list + used, size - used, " and %d more", more);
}

int eomi_check_massless_accuracy(const eomi_model *m, const eomi_eqs *e)
{
    const eomi_allocator *al = m->al;
    int *mask = eomi_alloc(al, (size_t)(e->n6 + 1) * sizeof *mask);
    if (!mask)
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory estimating the accuracy");
    elim x;
    memset(&x, 0, sizeof x);
    x.k1 = e->k1;
    double kappa = 0;
    int st = EOM_OK;
    if (massless_coordinates(e, mask) > 0) {
        st = warn_free_massless(m, e, mask);
        if (!st && e->k1 > 0)
            st = split_directions(al, e, mask, &x);
    }
    if (!st && x.nz > 0 && x.ny > 0)
        st = reduced_stiffness(al, e, &x);
    if (!st && x.Ka)
        st = schur_amplification(al, &x, &kappa);
    if (!st && DBL_EPSILON * kappa > EOMI_ACCURACY_RTOL &&
        !(st = moved_coordinates(al, e, &x, mask))) {
        char list[800];
        massless_items(m, mask, list, sizeof list);
        st = eomi_warn(m->sys,
                       "accuracy lost eliminating the massless bodies: the stiffness left on the "
                       "bodies with mass is %.1e times smaller than the stiffnesses through the "
                       "massless ones, so it has a relative error of about %.1e (stiffness "
                       "ratios beyond 1e9 in series); among: %s",
                       kappa, DBL_EPSILON * kappa, list);
    }
    elim_free(al, &x);
    eomi_free(al, mask);
    if (st == EOM_ERR_NOMEM)
        return eomi_error(m->sys, st, "out of memory estimating the accuracy");
    if (st == EOM_ERR_NUMERICAL)
        return eomi_error(m->sys, st, "a linear-algebra routine failed estimating the accuracy");
    return st;
}
