/* libeom core: physical coordinates (method.md "Coordinates").
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The elimination leaves positions a (q = N1 a) and velocities b
 * (w = W a + N2 b), with the kinematic rows a' = X a + Y b.  The
 * coordinate rows S (coordinate items, completed with body motions) give
 * the positions c = T a, T = S N1; the velocities are the rates of k2 of
 * them, v = P c' = P T (X a + Y b).  With x = G x_new (G the inverse of
 * [T 0; P T X, P T Y], the other states unchanged) and the rows combined by
 * L = [T 0; -Lb^-T Z T, Lb^-T] (Lb = P T Y, Z the block of E G that couples
 * the dynamic rows to c'), E becomes [I 0; 0 M'] with M' = Lb^-T N2^T M
 * N2 Lb^-1, the mass matrix in the new velocities: E' = L E G,
 * A' = L A G, B' = L B, C' = C G, Phi' = Phi G.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/coordinates.h"

/* A row counts as independent of the rows picked before it when its part
 * normal to them is above this fraction of its own length (each row is
 * measured in its own units, so the test does not depend on them): below
 * it, the transformation would lose more than half the digits.  Body
 * motions whose row is below EOMI_MOTION_RTOL of the largest are
 * constrained ones (round-off) and never picked. */
#define EOMI_PICK_RTOL 1.5e-8
#define EOMI_MOTION_RTOL 1e-10

typedef struct picker {
    int n, k;        /* candidate rows of R (n x k, ld) */
    const double *R;
    int ld;
    int nfirst;      /* rows taken in order, unless dependent */
    int need;
    int *pick, np;   /* the rows picked */
    int *dep;        /* dep[i] = 1: row i < nfirst depends on those before */
    double *Q;       /* k x need: orthonormal basis of the picked rows */
    const double *weight; /* rows nfirst..: scale of each (unit invariance) */
} picker;

/* The rest: column-pivoted QR (through la_qr_factor) of the other rows'
 * parts normal to the rows picked, each scaled by its weight: body
 * translations by 1 / (the model's length), rotations by 1, so that the
 * choice does not depend on the units (lengths in m or mm). */
static int pick_pivoted(const eomi_allocator *al, picker *p, double *v)
{
    int nc = p->n - p->nfirst, k = p->k, want = p->need - p->np;
    if (want <= 0)
        return EOM_OK;
    double *X = eomi_dalloc(al, (size_t)nc * k + 1), big = 0;
    if (!X)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < nc; i++)
        big = fmax(big, p->weight[i] * la_row_norm(k, p->R + p->nfirst + i, p->ld));
    for (int i = 0; i < nc; i++) {
        const double *r = p->R + p->nfirst + i;
        double len = p->weight[i] * la_row_norm(k, r, p->ld);
        if (!(len > EOMI_MOTION_RTOL * big))
            continue;
        for (int j = 0; j < k; j++)
            v[j] = p->weight[i] * r[(size_t)j * p->ld];
        la_orthogonalise(k, p->np, p->Q, v);
        for (int j = 0; j < k; j++)
            X[i + (size_t)j * nc] = v[j];
    }
    la_qr f;
    int st = la_qr_factor(al, nc, k, X, nc, &f);
    eomi_free(al, X);
    if (st)
        return st;
    if (f.rank < want)
        st = EOM_ERR_NUMERICAL;
    for (int j = 0; j < want && !st; j++)
        p->pick[p->np++] = p->nfirst + f.perm[j];
    la_qr_free(al, &f);
    return st;
}

static int pick_rows(const eomi_allocator *al, picker *p)
{
    p->np = 0;
    p->Q = eomi_dalloc(al, (size_t)p->k * p->need + 1);
    double *v = eomi_dalloc(al, (size_t)p->k + 1);
    int st = EOM_ERR_NOMEM;
    if (p->Q && v) {
        la_pick_rows(p->nfirst, p->k, p->R, p->ld, NULL, EOMI_PICK_RTOL, p->need, p->pick,
                     &p->np, p->dep, p->Q, v);
        st = pick_pivoted(al, p, v);
    }
    eomi_free(al, p->Q);
    eomi_free(al, v);
    p->Q = NULL;
    return st;
}

/* The coordinate items of m, in order (their indices in m->items). */
static int coordinate_items(const eomi_model *m, int *which)
{
    int n = 0;
    for (int i = 0; i < m->nitems; i++)
        if (m->items[i].type == EOM_ITEM_COORDINATE)
            which[n++] = i;
    return n;
}

/* Row (n6, ld) of the coordinate: what a position sensor with gain 1
 * reads, -G (the sensor's row in eliminate.c). */
static void coordinate_row(const eomi_model *m, const citem *ci, double *row, int ld)
{
    for (int c = 0; c < 6 * m->nbody; c++)
        row[(size_t)c * ld] = 0;
    for (int b = 0; b < ci->nb; b++)
        if (ci->body[b] < m->nbody)
            for (int c = 0; c < 6; c++)
                row[(size_t)(6 * ci->body[b] + c) * ld] -= ci->G[b][0][c];
}

/* "'a', 'b'" of the coordinates marked in dep (at most EOMI_LIST_MAX). */
static void list_coordinates(const eomi_model *m, const int *which, const int *dep, int n,
                             char *buf, size_t size)
{
    size_t used = 0;
    int listed = 0, more = 0;
    buf[0] = 0;
    for (int i = 0; i < n; i++) {
        if (!dep[i])
            continue;
        if (listed == EOMI_LIST_MAX) {
            more++;
            continue;
        }
        const char *name = ((const eom_coordinate_desc *)m->items[which[i]].desc)->name;
        int w = snprintf(buf + used, size - used, "%s'%s'", listed ? ", " : "", name);
        used = w > 0 && used + (size_t)w < size ? used + (size_t)w : used;
        listed++;
    }
    if (more)
        snprintf(buf + used, size - used, " and %d more", more);
}

static int too_many(const eomi_model *m, const int *which, int ng, int k1)
{
    char list[512];
    int *all = eomi_alloc(m->al, (size_t)ng * sizeof *all);
    if (!all)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < ng; i++)
        all[i] = 1;
    list_coordinates(m, which, all, ng, list, sizeof list);
    eomi_free(m->al, all);
    return eomi_error(m->sys, EOM_ERR_DEGENERATE,
                      "coordinates %s: %d coordinates are given but the system has %d "
                      "degrees of freedom",
                      list, ng, k1);
}

static int dependent(const eomi_model *m, const int *which, const int *dep, int ng)
{
    char list[512];
    list_coordinates(m, which, dep, ng, list, sizeof list);
    return eomi_error(m->sys, EOM_ERR_DEGENERATE,
                      "coordinates %s: not independent: each is a combination of the "
                      "coordinates before it (or fixed by the constraints), so the set "
                      "cannot serve as positions",
                      list);
}

/* The stage's working matrices. */
typedef struct work {
    int n6, k1, k2, nr, ng;
    double *cand; /* (ng + n6) x k1: coordinate rows S_g N1, then N1's rows */
    double *T;    /* k1 x k1 */
    double *Gi, *G, *L; /* nr x nr */
    double *weight;     /* n6: 1 / length for translations, 1 for rotations */
    int *which, *dep, *pick;
} work;

static void free_work(const eomi_allocator *al, work *w)
{
    void *all[] = {w->cand, w->T, w->Gi, w->G, w->L, w->weight, w->which, w->dep, w->pick};
    for (size_t i = 0; i < sizeof all / sizeof *all; i++)
        eomi_free(al, all[i]);
}

/* The weights of the body motions: a translation divided by the model's
 * length (the largest distance of a mass centre from their centroid, else
 * from the origin, else 1). */
static void motion_weights(const eomi_model *m, double *weight)
{
    double c[3] = {0, 0, 0}, len = 0, far = 0;
    for (int b = 0; b < m->nbody; b++)
        for (int i = 0; i < 3; i++)
            c[i] += m->bodies[b].loc[i] / m->nbody;
    for (int b = 0; b < m->nbody; b++) {
        double d[3];
        v3_sub(m->bodies[b].loc, c, d);
        len = fmax(len, v3_norm(d));
        far = fmax(far, v3_norm(m->bodies[b].loc));
    }
    len = len > 0 ? len : far > 0 ? far : 1.0;
    for (int j = 0; j < 6 * m->nbody; j++)
        weight[j] = j % 6 < 3 ? 1.0 / len : 1.0;
}

/* Positions: the coordinate items, completed from the body motions. */
static int choose_positions(const eomi_model *m, const eomi_ss *ss, work *w, eomi_coords *co)
{
    int n6 = w->n6, k1 = w->k1, ng = w->ng, nc = ng + n6;
    double *row = eomi_dalloc(m->al, (size_t)n6 + 1);
    if (!row)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < ng; i++) {
        coordinate_row(m, &m->items[w->which[i]], row, 1);
        la_gemm('N', 'N', 1, k1, n6, 1.0, row, 1, ss->Phi, n6, 0.0, w->cand + i, nc);
    }
    eomi_free(m->al, row);
    la_copy(n6, k1, ss->Phi, n6, w->cand + ng, nc);
    picker p = {.n = nc, .k = k1, .R = w->cand, .ld = nc, .nfirst = ng, .need = k1,
                .pick = w->pick, .dep = w->dep, .weight = w->weight};
    int st = pick_rows(m->al, &p);
    if (st)
        return st;
    for (int i = 0; i < ng; i++)
        if (w->dep[i])
            return dependent(m, w->which, w->dep, ng);
    for (int i = 0; i < k1; i++) {
        int r = w->pick[i];
        co->pos[i] = r < ng ? w->which[r] : -1 - (r - ng);
        for (int j = 0; j < k1; j++)
            w->T[i + (size_t)j * k1] = w->cand[r + (size_t)j * nc];
    }
    return EOM_OK;
}

/* Velocities: the rates c' = T (X a + Y b) of the first positions whose
 * velocity parts T Y are independent, then the best conditioned; fills
 * Gi = [T 0; P T X, P T Y]. */
static int choose_velocities(const eomi_model *m, const eomi_ss *ss, work *w, eomi_coords *co)
{
    int k1 = w->k1, k2 = w->k2, nr = w->nr, nl = ss->nl;
    double *R = eomi_dalloc(m->al, (size_t)k1 * nr + 1);
    int st = EOM_ERR_NOMEM;
    if (!R)
        return st;
    la_gemm('N', 'N', k1, nr, k1, 1.0, w->T, k1, ss->A, nl, 0.0, R, k1);
    memset(w->dep, 0, (size_t)(k1 + 1) * sizeof *w->dep);
    double *weight = w->cand; /* free now: the weights of the completed positions */
    for (int i = w->ng; i < k1; i++)
        weight[i - w->ng] = w->weight[-1 - co->pos[i]];
    picker p = {.n = k1, .k = k2, .R = R + (size_t)k1 * k1, .ld = k1, .nfirst = w->ng,
                .need = k2, .pick = w->pick, .dep = w->dep, .weight = weight};
    if ((st = pick_rows(m->al, &p)))
        goto done;
    la_copy(k1, k1, w->T, k1, w->Gi, nr);
    for (int j = 0; j < k2; j++) {
        co->vel[j] = w->pick[j];
        for (int c = 0; c < nr; c++)
            w->Gi[k1 + j + (size_t)c * nr] = R[w->pick[j] + (size_t)c * k1];
    }
done:
    eomi_free(m->al, R);
    return st;
}

/* inv (n x n, ld) = X^-1 for X n x n (ldx); EOM_ERR_NUMERICAL when X is
 * singular (the picks make it well conditioned). */
static int inverse(const eomi_allocator *al, int n, const double *X, int ldx, double *inv, int ld)
{
    double *I = eomi_dalloc(al, (size_t)n * n + 1), *Xc = eomi_dalloc(al, (size_t)n * n + 1);
    double *out = eomi_dalloc(al, (size_t)n * n + 1);
    int rank = 0, st = EOM_ERR_NOMEM;
    if (I && Xc && out) {
        for (int i = 0; i < n; i++)
            I[i + (size_t)i * n] = 1.0;
        la_copy(n, n, X, ldx, Xc, n);
        st = la_lstsq(al, n, n, n, Xc, n, I, n, out, &rank);
        if (!st && rank < n)
            st = EOM_ERR_NUMERICAL;
        if (!st)
            la_copy(n, n, out, n, inv, ld);
    }
    eomi_free(al, I);
    eomi_free(al, Xc);
    eomi_free(al, out);
    return st;
}

/* G = Gi^-1 = [T^-1 0; -Lb^-1 (P T X) T^-1, Lb^-1] (its zero block exact);
 * L = [T 0; -Lb^-T Z T, Lb^-T] with Z = E(k1:nr, 0:nr) G(:, 0:k1). */
static int combination(const eomi_model *m, const eomi_ss *ss, work *w)
{
    int k1 = w->k1, k2 = w->k2, nr = w->nr, nl = ss->nl;
    double *Z = eomi_dalloc(m->al, (size_t)k2 * k1 + 1);
    double *ZT = eomi_dalloc(m->al, (size_t)k2 * k1 + 1);
    int st = EOM_ERR_NOMEM;
    if (!Z || !ZT)
        goto done;
    double *Ti = w->G, *Lbi = w->G + k1 + (size_t)k1 * nr; /* T^-1, Lb^-1 (ld nr) */
    if ((st = inverse(m->al, k1, w->Gi, nr, Ti, nr)) ||
        (st = inverse(m->al, k2, w->Gi + k1 + (size_t)k1 * nr, nr, Lbi, nr)))
        goto done;
    la_gemm('N', 'N', k2, k1, k1, 1.0, w->Gi + k1, nr, Ti, nr, 0.0, Z, k2);
    la_gemm('N', 'N', k2, k1, k2, -1.0, Lbi, nr, Z, k2, 0.0, w->G + k1, nr);
    la_gemm('N', 'N', k2, k1, nr, 1.0, ss->E + k1, nl, w->G, nr, 0.0, Z, k2);
    la_gemm('N', 'N', k2, k1, k1, 1.0, Z, k2, w->T, k1, 0.0, ZT, k2);
    la_copy(k1, k1, w->T, k1, w->L, nr);
    la_gemm('T', 'N', k2, k1, k2, -1.0, Lbi, nr, ZT, k2, 0.0, w->L + k1, nr);
    for (int i = 0; i < k2; i++)
        for (int j = 0; j < k2; j++)
            w->L[k1 + i + (size_t)(k1 + j) * nr] = Lbi[j + (size_t)i * nr];
    st = EOM_OK;
done:
    eomi_free(m->al, Z);
    eomi_free(m->al, ZT);
    return st;
}

/* Entries of a product that are not above the round-off of their dot
 * product are zero: |(X Y)_ij| <= ROUNDOFF(k) |X(i,:)| |Y(:,j)| (2-norms,
 * the Cauchy-Schwarz bound; k the inner dimension, doubled for the error
 * X and Y carry already).  Such an entry has no correct digit; zeroing it
 * keeps the exact zeros of the model (columns of ignorable coordinates,
 * decoupled blocks) exact, so that the analysis finds the same structural
 * zeros in either form (docs/analysis.md). */
#define ROUNDOFF(k) (2.0 * ((k) + 2) * DBL_EPSILON)

/* P (m x n, ld) = X Y with X m x k (ldx), Y k x n (ldy), its round-off
 * zeroed; rn (m) and cn (n): room for the norms. */
static void clean_product(int m, int n, int k, const double *X, int ldx, const double *Y,
                          int ldy, double *P, int ld, double *rn, double *cn)
{
    la_gemm('N', 'N', m, n, k, 1.0, X, ldx, Y, ldy, 0.0, P, ld);
    for (int i = 0; i < m; i++)
        rn[i] = la_row_norm(k, X + i, ldx);
    for (int j = 0; j < n; j++)
        cn[j] = la_row_norm(k, Y + (size_t)j * ldy, 1);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++)
            if (fabs(P[i + (size_t)j * ld]) <= ROUNDOFF(k) * rn[i] * cn[j])
                P[i + (size_t)j * ld] = 0.0;
}

/* The first nr columns (side 'R': := themselves times X) or rows ('L':
 * := X times them) of M (rows x cols, ld), X nr x nr. */
static int apply(const eomi_allocator *al, char side, int rows, int cols, double *M, int ld,
                 const double *X, int nr)
{
    int m = side == 'R' ? rows : nr, n = side == 'R' ? nr : cols;
    if (m == 0 || n == 0 || nr == 0)
        return EOM_OK;
    double *t = eomi_dalloc(al, (size_t)m * n + m + n);
    if (!t)
        return EOM_ERR_NOMEM;
    double *rn = t + (size_t)m * n, *cn = rn + m;
    la_copy(m, n, M, ld, t, m);
    if (side == 'R')
        clean_product(m, n, nr, t, m, X, nr, M, ld, rn, cn);
    else
        clean_product(m, n, nr, X, nr, t, m, M, ld, rn, cn);
    eomi_free(al, t);
    return EOM_OK;
}

/* E' = [I 0; 0 M'] on the motion states holds exactly in exact
 * arithmetic; its round-off (of the size of eps times the entries) is
 * dropped, and M' made exactly symmetric. */
static void exact_form(eomi_ss *ss, int k1, int nr)
{
    int nl = ss->nl, ns = ss->nr;
    for (int c = 0; c < ns; c++)
        for (int r = 0; r < k1; r++)
            ss->E[r + (size_t)c * nl] = r == c;
    for (int c = 0; c < k1; c++)
        for (int r = k1; r < nr; r++)
            ss->E[r + (size_t)c * nl] = 0;
    for (int c = k1; c < nr; c++)
        for (int r = k1; r < c; r++) {
            double *a = &ss->E[r + (size_t)c * nl], *b = &ss->E[c + (size_t)r * nl];
            *a = *b = 0.5 * (*a + *b);
        }
}

static int transform(const eomi_model *m, const eomi_eqs *e, eomi_ss *ss, const work *w)
{
    const eomi_allocator *al = m->al;
    int nr = w->nr, nl = ss->nl, ns = ss->nr;
    int st = apply(al, 'R', nl, ns, ss->E, nl, w->G, nr);
    if (!st)
        st = apply(al, 'R', nl, ns, ss->A, nl, w->G, nr);
    if (!st)
        st = apply(al, 'R', ss->nout, ns, ss->C, ss->nout, w->G, nr);
    if (!st)
        st = apply(al, 'R', e->n6, ns, ss->Phi, e->n6, w->G, nr);
    ss->phi_finite = ss->ae_finite = 0; /* new numbers: the result's scan checks them */
    if (!st)
        st = apply(al, 'L', nl, ns, ss->E, nl, w->L, nr);
    if (!st)
        st = apply(al, 'L', nl, ns, ss->A, nl, w->L, nr);
    if (!st)
        st = apply(al, 'L', nl, ss->nin, ss->B, nl, w->L, nr);
    if (!st)
        exact_form(ss, w->k1, nr);
    return st;
}

/* Phi = [N1 0 ...] on the motion states, the structure the elimination
 * gives unless it needed the null space of the whole J_r (eliminate.c). */
static int standard_form(const eomi_eqs *e, const eomi_ss *ss, int k1, int nr)
{
    for (size_t i = (size_t)e->n6 * k1; i < (size_t)e->n6 * nr; i++)
        if (ss->Phi[i] != 0)
            return 0;
    return 1;
}

static int physical(const eomi_model *m, const eomi_eqs *e, eomi_ss *ss, eomi_coords *co)
{
    const eomi_allocator *al = m->al;
    work w = {.n6 = e->n6, .k1 = co->k1, .k2 = co->k2, .nr = co->k1 + co->k2};
    int n = 0, k1 = w.k1, nr = w.nr, nc;
    for (int i = 0; i < m->nitems; i++)
        n += m->items[i].type == EOM_ITEM_COORDINATE;
    nc = n + w.n6;
    w.which = eomi_alloc(al, (size_t)(n + 1) * sizeof *w.which);
    w.dep = eomi_alloc(al, (size_t)(nc + 1) * sizeof *w.dep);
    w.pick = eomi_alloc(al, (size_t)(nc + 1) * sizeof *w.pick);
    w.cand = eomi_dalloc(al, (size_t)nc * k1 + 1);
    w.T = eomi_dalloc(al, (size_t)k1 * k1 + 1);
    w.Gi = eomi_dalloc(al, (size_t)nr * nr + 1);
    w.G = eomi_dalloc(al, (size_t)nr * nr + 1);
    w.L = eomi_dalloc(al, (size_t)nr * nr + 1);
    w.weight = eomi_dalloc(al, (size_t)w.n6 + 1);
    int st = EOM_ERR_NOMEM;
    if (!w.which || !w.dep || !w.pick || !w.cand || !w.T || !w.Gi || !w.G || !w.L || !w.weight)
        goto done;
    motion_weights(m, w.weight);
    w.ng = coordinate_items(m, w.which);
    if (w.ng > k1) {
        st = too_many(m, w.which, w.ng, k1);
        goto done;
    }
    if ((st = choose_positions(m, ss, &w, co)) || (st = choose_velocities(m, ss, &w, co)) ||
        (st = combination(m, ss, &w)))
        goto done;
    st = transform(m, e, ss, &w);
done:
    free_work(al, &w);
    return st;
}

int eomi_coordinates(const eomi_model *m, const eomi_eqs *e, eomi_ss *ss, eomi_coords *co)
{
    const eomi_allocator *al = m->al;
    memset(co, 0, sizeof *co);
    co->k1 = ss->dof;
    co->k2 = ss->nr - ss->nin - ss->nx - ss->dof;
    co->pos = eomi_alloc(al, (size_t)(co->k1 + 1) * sizeof *co->pos);
    co->vel = eomi_alloc(al, (size_t)(co->k2 + 1) * sizeof *co->vel);
    if (!co->pos || !co->vel)
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory choosing the coordinates");
    if (m->sys->coordinates == EOM_COORDINATES_ORTHONORMAL)
        return EOM_OK;
    if (!standard_form(e, ss, co->k1, co->k1 + co->k2))
        return eomi_warn(m->sys, "the constraints needed the null space of the whole "
                                 "velocity constraint set (nonholonomic rows that repeat "
                                 "holonomic ones while the reference state moves): the "
                                 "states stay the orthonormal ones (q1 .., w1 ..)");
    int st = co->k1 + co->k2 > 0 ? physical(m, e, ss, co) : EOM_OK;
    if (st == EOM_ERR_NOMEM)
        return eomi_error(m->sys, st, "out of memory choosing the coordinates");
    if (st == EOM_ERR_NUMERICAL && !m->sys->errmsg[0])
        return eomi_error(m->sys, st, "a linear-algebra routine failed choosing the coordinates");
    co->physical = !st;
    return st;
}

void eomi_coords_free(const eomi_allocator *al, eomi_coords *co)
{
    eomi_free(al, co->pos);
    eomi_free(al, co->vel);
    memset(co, 0, sizeof *co);
}

/* ---- state names ---- */

static const char *item_name(const citem *ci)
{
    return *(const char *const *)((const char *)ci->desc + sizeof(size_t));
}

/* The name of position i into buf. */
static void position_name(const eomi_model *m, const eomi_coords *co, int i, char *buf,
                          size_t size)
{
    static const char *const axis[6] = {"x", "y", "z", "rx", "ry", "rz"};
    if (!co->physical)
        snprintf(buf, size, "q%d", i + 1);
    else if (co->pos[i] >= 0)
        snprintf(buf, size, "%s", item_name(&m->items[co->pos[i]]));
    else {
        int j = -1 - co->pos[i];
        snprintf(buf, size, "%s.%s", m->bodies[j / 6].name, axis[j % 6]);
    }
}

/* The name of an item's state k of n (unnamed items: "#INDEX"). */
static void owned_name(const citem *ci, int k, int n, char *buf, size_t size)
{
    const char *name = item_name(ci);
    char key[32];
    if (!name || !*name) {
        snprintf(key, sizeof key, "#%d", ci->item);
        name = key;
    }
    if (n == 1)
        snprintf(buf, size, "%s", name);
    else
        snprintf(buf, size, "%s.%d", name, k + 1);
}

/* Inputs, then the items' own states, in the order eliminate.c gives them. */
static int other_names(const eomi_model *m, int first, const eomi_allocator *al, char **names)
{
    char buf[512];
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->set != ROWS_ACTUATOR)
            continue;
        owned_name(ci, 0, 1, buf, sizeof buf);
        if (!(names[first + ci->row0] = eomi_strdup(al, buf)))
            return EOM_ERR_NOMEM;
    }
    int next = first + m->rows[ROWS_ACTUATOR];
    for (int i = 0; i < m->nitems; i++) {
        eomi_state_law law[MAX_ITEM_ROWS];
        int n = eomi_item_states(&m->items[i], law);
        for (int k = 0; k < n; k++) {
            owned_name(&m->items[i], k, n, buf, sizeof buf);
            if (!(names[next++] = eomi_strdup(al, buf)))
                return EOM_ERR_NOMEM;
        }
    }
    return EOM_OK;
}

int eomi_state_names(const eomi_model *m, const eomi_coords *co, const eomi_allocator *al,
                     char **names)
{
    char buf[512];
    for (int i = 0; i < co->k1; i++) {
        position_name(m, co, i, buf, sizeof buf);
        if (!(names[i] = eomi_strdup(al, buf)))
            return EOM_ERR_NOMEM;
    }
    for (int j = 0; j < co->k2; j++) {
        size_t len;
        if (co->physical) {
            position_name(m, co, co->vel[j], buf, sizeof buf - 1);
            len = strlen(buf);
            buf[len] = '\'';
            buf[len + 1] = 0;
        } else
            snprintf(buf, sizeof buf, "w%d", j + 1);
        if (!(names[co->k1 + j] = eomi_strdup(al, buf)))
            return EOM_ERR_NOMEM;
    }
    return other_names(m, co->k1 + co->k2, al, names);
}
