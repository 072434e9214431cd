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
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/coordinates.h"

/* A row (a coordinate item's, or a body motion's pivot of the QR) counts
 * as independent of the rows picked before it when its part normal to
 * them is above this fraction of its own length (each row is measured in
 * its own units, so the test does not depend on them): below it, the
 * transformation would lose more than half the digits.  Body motions
 * whose row is below EOMI_MOTION_RTOL of the longest of its group (the
 * same body's translations, or its rotations: one unit each, so that the
 * cut does not depend on the units) are constrained ones (round-off) and
 * never picked (docs/method.md "Physical coordinates"). */
#define EOMI_PICK_RTOL 1.5e-8
#define EOMI_MOTION_RTOL 1e-10

/* norm[i] = the 2-norm of row i of X (m x n, ld): la_row_norm's sums,
 * formed column by column (contiguous). */
void eomi_row_norms(int m, int n, const double *X, int ld, double *norm)
{
    for (int i = 0; i < m; i++)
        norm[i] = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++)
            norm[i] += X[i + (size_t)j * ld] * X[i + (size_t)j * ld];
    for (int i = 0; i < m; i++)
        if (!la_norm_plain(norm[i] = sqrt(norm[i])))
            norm[i] = la_row_norm(n, X + i, ld);
}

/* norm[j] = the 2-norm of column j of X (m x n, ld), la_row_norm's sum
 * for each (the same bits), four columns at a time: four independent
 * chains of adds instead of one, whose latency bounds the loop. */
void eomi_column_norms(int m, int n, const double *X, int ld, double *norm)
{
    int j = 0;
    for (; j + 4 <= n; j += 4) {
        const double *x0 = X + (size_t)j * ld, *x1 = x0 + ld, *x2 = x1 + ld, *x3 = x2 + ld;
        double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
        for (int i = 0; i < m; i++) {
            s0 += x0[i] * x0[i];
            s1 += x1[i] * x1[i];
            s2 += x2[i] * x2[i];
            s3 += x3[i] * x3[i];
        }
        double s[4] = {s0, s1, s2, s3};
        for (int c = 0; c < 4; c++)
            if (!la_norm_plain(norm[j + c] = sqrt(s[c])))
                norm[j + c] = la_row_norm(m, X + (size_t)(j + c) * ld, 1);
    }
    for (; j < n; j++)
        norm[j] = la_row_norm(m, X + (size_t)j * ld, 1);
}

typedef struct picker {
    int n, k;        /* candidate rows (n, each k long) */
    const double *R; /* the first nfirst of them (ld) */
    int ld;
    const double *rest; /* the others (ld_rest) */
    int ld_rest;
    int nfirst;      /* rows taken in order, unless dependent */
    int need;
    int *pick, np;   /* the rows picked */
    int *dep;        /* dep[i] = 1: row i < nfirst depends on those before */
    double *Q;       /* k x need: orthonormal basis of the picked rows */
    const double *weight; /* rows nfirst..: scale of each (unit invariance) */
    const int *motion; /* rows nfirst..: the body motion of each (NULL: row i - nfirst) */
    int ngroup;        /* the bodies' groups of motions (motion_group): 2 per body */
    int all;         /* the QR of all candidates, without the length cut (tests) */
} picker;

/* The rest: column-pivoted QR (through la_qr_factor) of the other rows'
 * parts normal to the rows picked, each scaled by its weight: body
 * translations by 1 / (the model's length), rotations by 1, so that the
 * choice does not depend on the units (lengths in m or mm).  Rows below
 * EOMI_MOTION_RTOL are zero columns of the QR, which it never pivots on;
 * above EOMI_PICK_FULL_QR candidates' length k (most rows are then fixed
 * by the constraints) they are left out, which changes only how exact
 * ties are broken (docs/method.md "Physical coordinates"). */
#define EOMI_PICK_FULL_QR LA_QRP_MAX

/* B (n x m, ld ldb) := A^T (A m x n, ld lda), in tiles that stay in the
 * cache. */
static void transpose(int m, int n, const double *A, int lda, double *B, int ldb)
{
    enum { TILE = 16 };
    for (int j0 = 0; j0 < n; j0 += TILE)
        for (int i0 = 0; i0 < m; i0 += TILE)
            for (int j = j0; j < n && j < j0 + TILE; j++)
                for (int i = i0; i < m && i < i0 + TILE; i++)
                    B[j + (size_t)i * ldb] = A[i + (size_t)j * lda];
}

/* The column-pivoted QR of the nx candidates (k long, the columns of M,
 * k x nx) as la_qr_factor gives it (the same routine on the same
 * layout), the pivots into perm (nx) and R's first `want` diagonal
 * entries into rd. */
static int pivoted_qr(const eomi_allocator *al, int nx, int k, double *M, int want, int *perm,
                      double *rd)
{
    size_t kmin = (size_t)(k < nx ? k : nx);
    double *tau = la_scratch(al, kmin + (size_t)3 * nx + 1); /* and la_qrp's work */
    int st = tau ? la_qr_pivots(al, k, nx, M, perm, tau, tau + kmin) : EOM_ERR_NOMEM;
    for (int j = 0; j < want && !st; j++)
        rd[j] = M[j + (size_t)j * k];
    eomi_free(al, tau);
    return st;
}

/* The group of the picker's candidate i (of the rows nfirst..): its
 * body's translations (2 b) or rotations (2 b + 1). */
static int motion_group(const picker *p, int i)
{
    return (p->motion ? p->motion[i] : i) / 3;
}

/* The longest weighted length of each group (big, p->ngroup) of the nc
 * candidates. */
static void longest_of_group(const picker *p, int nc, const double *len, double *big)
{
    for (int g = 0; g < p->ngroup; g++)
        big[g] = 0;
    for (int i = 0; i < nc; i++)
        big[motion_group(p, i)] = fmax(big[motion_group(p, i)], len[i]);
}

/* The candidates the QR runs on, in order, into row (their count): those
 * whose weighted length len is above EOMI_MOTION_RTOL of the longest of
 * their group big[], and up to EOMI_PICK_FULL_QR the shorter ones as zero
 * columns (-1 - i); with cut > 0, only those of length at least cut. */
static int candidate_rows(const picker *p, int nc, const double *len, const double *big,
                          double cut, int *row)
{
    int nx = 0;
    for (int i = 0; i < nc; i++) {
        if (len[i] > EOMI_MOTION_RTOL * big[motion_group(p, i)] && len[i] >= cut)
            row[nx++] = i;
        else if (p->k <= EOMI_PICK_FULL_QR && cut == 0)
            row[nx++] = -1 - i;
    }
    return nx;
}

/* Candidate i is M's column i (k x nx): the weighted rows read column by
 * column (contiguous), then their parts normal to the rows picked. */
static void candidate_columns(const picker *p, const int *row, int nx, double *M, double *v)
{
    int k = p->k;
    const double *R = p->rest;
    for (int j = 0; j < k; j++)
        for (int i = 0; i < nx; i++)
            M[j + (size_t)i * k] =
                row[i] >= 0 ? p->weight[row[i]] * R[row[i] + (size_t)j * p->ld_rest] : 0.0;
    for (int i = 0; i < nx && p->np; i++) {
        if (row[i] < 0)
            continue;
        for (int j = 0; j < k; j++)
            v[j] = M[j + (size_t)i * k];
        la_orthogonalise(k, p->np, p->Q, v);
        for (int j = 0; j < k; j++)
            M[j + (size_t)i * k] = v[j];
    }
}

static int descending(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

/* Above EOMI_PICK_FULL_QR, the length of the want-th longest candidate
 * (the QR first runs on those at least that long: the cut) and into
 * *next the longest one below it; 0 (no cut) when there are not more
 * than want candidates or out of memory (the QR of all, as before). */
static double length_cut(const eomi_allocator *al, const double *len, const int *row, int nx,
                         int want, double *next)
{
    *next = 0;
    if (want >= nx || want <= 0)
        return 0;
    double *sorted = la_scratch(al, (size_t)nx);
    if (!sorted)
        return 0;
    for (int i = 0; i < nx; i++)
        sorted[i] = len[row[i]];
    qsort(sorted, (size_t)nx, sizeof *sorted, descending);
    double cut = sorted[want - 1];
    for (int i = want; i < nx && *next == 0; i++)
        if (sorted[i] < cut)
            *next = sorted[i];
    eomi_free(al, sorted);
    return *next > 0 ? cut : 0;
}

/* Whether no candidate left out by the cut can be a pivot of the QR of
 * all: the part of a candidate normal to the pivots before is never
 * longer than the candidate, and each pivot was the longest such part
 * when taken (its R diagonal entry rd); the factor 2 covers the
 * round-off of the lengths and of dgeqp3's downdated norms, which are
 * relative errors far below 1/2. */
static int cut_holds(double next, const double *rd, int want)
{
    double least = INFINITY;
    for (int j = 0; j < want; j++)
        least = fmin(least, fabs(rd[j]));
    return 2 * next < least;
}

static int pick_pivoted(const eomi_allocator *al, picker *p, double *v)
{
    int nc = p->n - p->nfirst, k = p->k, want = p->need - p->np;
    if (want <= 0)
        return EOM_OK;
    int *row = eomi_alloc(al, (size_t)2 * (nc + 1) * sizeof *row); /* -1 - i: a zero column */
    if (!row)
        return EOM_ERR_NOMEM;
    int *perm = row + nc + 1;
    /* the candidates' weighted lengths, and R's diagonal after them */
    double *len = la_scratch(al, (size_t)nc + want + p->ngroup + 1), *rd = len + nc,
           *big = rd + want;
    if (!len) {
        eomi_free(al, row);
        return EOM_ERR_NOMEM;
    }
    eomi_row_norms(nc, k, p->rest, p->ld_rest, len);
    for (int i = 0; i < nc; i++)
        len[i] *= p->weight[i];
    longest_of_group(p, nc, len, big);
    int nx = candidate_rows(p, nc, len, big, 0, row), nall = nx, *all = NULL;
    double next = 0, cut = k > EOMI_PICK_FULL_QR && !p->all
                               ? length_cut(al, len, row, nx, want, &next)
                               : 0;
    /* the cut's list overwrites row: the list of all is kept aside */
    if (cut > 0 && (all = eomi_alloc(al, (size_t)nall * sizeof *all)) != NULL) {
        memcpy(all, row, (size_t)nall * sizeof *row);
        nx = candidate_rows(p, nc, len, big, cut, row);
    }
    int st = nx < want ? EOM_ERR_NUMERICAL : EOM_OK;
    /* above EOMI_PICK_FULL_QR the QR of the longest candidates first
     * (docs/method.md "Physical coordinates"): the same picks, when
     * cut_holds, from a smaller QR; else the QR of all */
    for (int pass = all ? 0 : 1; pass < 2 && !st; pass++) {
        if (pass == 1 && all) {
            nx = nall;
            memcpy(row, all, (size_t)nall * sizeof *row);
        }
        double *M = la_scratch(al, (size_t)nx * k);
        if (!M) {
            st = EOM_ERR_NOMEM;
            break;
        }
        candidate_columns(p, row, nx, M, v);
        st = pivoted_qr(al, nx, k, M, want, perm, rd);
        eomi_free(al, M);
        if (!st && pass == 0 && cut_holds(next, rd, want))
            break;
    }
    /* each pivot wanted is independent by the coordinate items' rule,
     * EOMI_PICK_RTOL of its own candidate's weighted length (its part
     * normal to the rows before, relative to itself, does not depend on
     * the units; la.c's rank rule, max(m, n) eps |R11|, is against the
     * longest candidate's, and a translation of 1e-15 in the weights
     * beside rotations of 1 is not round-off) */
    for (int j = 0; j < want && !st; j++) {
        int r = row[perm[j]]; /* a zero column (r < 0) is never independent */
        if (r >= 0 && fabs(rd[j]) > EOMI_PICK_RTOL * len[r])
            p->pick[p->np++] = p->nfirst + r;
        else
            st = EOM_ERR_NUMERICAL;
    }
    eomi_free(al, all);
    eomi_free(al, len);
    eomi_free(al, row);
    return st;
}

static int pick_rows(const eomi_allocator *al, picker *p)
{
    p->np = 0;
    p->Q = la_scratch(al, (size_t)p->k * p->need + 1); /* columns written as picked */
    double *v = la_scratch(al, (size_t)p->k + 1);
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
    double *cand; /* ng x k1: the coordinate rows S_g N1 (N1's rows are Phi's) */
    double *T;    /* k1 x k1 */
    double *Gi, *G, *L; /* nr x nr */
    double *weight;     /* n6: 1 / length for translations, 1 for rotations */
    double *vweight;    /* k1: the completed positions' weights */
    int *which, *dep, *pick;
    int *vmotion; /* k1: the completed positions' body motions */
    int unit; /* k1 = k2 and a' = b (X = 0, Y = I): Lb = P T */
    eomi_kept_picks *kept;     /* beside the kept factorisation N1 came from, or NULL */
    const eomi_allocator *kept_al; /* the kept factorisation's */
    int kept_pos;              /* kept->pos are this call's positions */
    int kept_inv;              /* the inverses were taken from kept */
    eomi_partition part;       /* the coordinate partitioning's route, when active */
    int shift; /* the dynamic rows are worked on times 2^-shift (dynamic_shift) */
} work;

/* The matrices of w in one block and its index lists in another (zeroed:
 * dep is marked, not written whole), for n coordinate items: on the
 * small models the calls of the allocator cost more than the arithmetic
 * they serve. */
static int alloc_work(const eomi_allocator *al, int n, work *w)
{
    int nc = n + w->n6, k1 = w->k1, nr = w->nr;
    size_t sq = (size_t)nr * nr, nd = (size_t)(n + k1) * k1 + 3 * sq + w->n6 + k1;
    double *d = la_scratch(al, nd + 1);
    int *ints = eomi_alloc(al, ((size_t)n + 2 * (size_t)nc + k1 + 4) * sizeof *ints);
    if (!d || !ints) {
        eomi_free(al, d);
        eomi_free(al, ints);
        return EOM_ERR_NOMEM;
    }
    w->cand = d;
    w->T = w->cand + (size_t)n * k1;
    w->Gi = w->T + (size_t)k1 * k1;
    w->G = w->Gi + sq;
    w->L = w->G + sq;
    w->weight = w->L + sq;
    w->vweight = w->weight + w->n6;
    w->which = ints;
    w->dep = w->which + n + 1;
    w->pick = w->dep + nc + 1;
    w->vmotion = w->pick + nc + 1;
    return EOM_OK;
}

static void free_work(const eomi_allocator *al, work *w)
{
    eomi_free(al, w->cand);
    eomi_free(al, w->which);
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

/* ---- the picks kept beside a kept factorisation (equations.h) ----
 * The positions are a function of the candidates [S_g N1; N1] and the
 * weights: N1 has the kept factorisation's bits, so the key is the rows
 * S_g N1 and the translations' weight.  The velocities are a function of
 * T Y and the completed positions' weights (the positions' own, then).
 * Picks that cannot be kept (out of memory) are not: they are optional. */

/* 1 when the kept positions were picked from candidates with w's bits. */
static int positions_fit(const work *w)
{
    const eomi_kept_picks *kp = w->kept;
    int ng = w->ng;
    if (!kp || !kp->valid || kp->ng != ng || memcmp(&kp->weight, w->weight, sizeof *w->weight))
        return 0;
    return !memcmp(w->cand, kp->rows, (size_t)ng * w->k1 * sizeof *w->cand);
}

/* Keeps w's positions and their key (the velocities' part follows). */
static void keep_positions(work *w)
{
    eomi_kept_picks *kp = w->kept;
    int ng = w->ng, k1 = w->k1;
    if (!kp || !kp->block || ng > kp->ng_room)
        return;
    kp->valid = kp->inv_valid = kp->npd_valid = 0;
    kp->ng = ng;
    kp->weight = w->weight[0];
    memcpy(kp->rows, w->cand, (size_t)ng * k1 * sizeof *w->cand);
    memcpy(kp->pos, w->pick, (size_t)k1 * sizeof *w->pick);
    w->kept_pos = 1;
}

/* 1 when the kept velocities were picked from T Y (R, k1 x k2) with the
 * same bits, for the kept positions. */
static int velocities_fit(const work *w, const double *R)
{
    const eomi_kept_picks *kp = w->kept;
    if (!w->kept_pos || !kp->valid || kp->unit != w->unit)
        return 0;
    return w->unit || !memcmp(kp->ty, R, (size_t)w->k1 * w->k2 * sizeof *R);
}

/* Room for T Y and Lb^-1 beside the kept picks, made once for the
 * factorisation's sizes by the first call without unit kinematic rows
 * (with them neither is kept, so a model that never needs them never
 * reserves them).  Unlike the copy of the factorisation (constraints.c),
 * whose failures leave the call successful, this one is an out-of-memory
 * error of the call: an allocation failure that lets the call go on is
 * the copy's alone (tests/reliability/test_reuse.c). */
static int velocity_room(const work *w)
{
    eomi_kept_picks *kp = w->kept;
    if (w->unit || kp->vblock)
        return EOM_OK;
    size_t nty = (size_t)w->k1 * w->k2;
    double *d = eomi_alloc(w->kept_al, (nty + (size_t)w->k2 * w->k2 + 1) * sizeof *d);
    if (!d)
        return EOM_ERR_NOMEM;
    kp->vblock = d;
    kp->ty = d;
    kp->lbinv = d + nty;
    return EOM_OK;
}

static int keep_velocities(work *w, const double *R)
{
    eomi_kept_picks *kp = w->kept;
    if (!w->kept_pos)
        return EOM_OK;
    if (velocity_room(w))
        return EOM_ERR_NOMEM;
    if (!w->unit)
        memcpy(kp->ty, R, (size_t)w->k1 * w->k2 * sizeof *R);
    kp->unit = w->unit;
    memcpy(kp->vel, w->pick, (size_t)w->k2 * sizeof *w->pick);
    kp->valid = 1;
    kp->inv_valid = kp->npd_valid = 0; /* new picks: their inverses, N_P(D, :) follow */
    return EOM_OK;
}

/* The candidate rows S_g N1 (cand) and, unless the kept positions fit,
 * the picks from them and N1's rows. */
static int pick_positions(const eomi_model *m, const eomi_ss *ss, work *w)
{
    int n6 = w->n6, k1 = w->k1, ng = w->ng, nc = ng + n6;
    double *row = la_scratch(m->al, (size_t)n6 + 1); /* coordinate_row writes it whole */
    if (!row)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < ng; i++) {
        coordinate_row(m, &m->items[w->which[i]], row, 1);
        la_gemm('N', 'N', 1, k1, n6, 1.0, row, 1, ss->Phi, n6, 0.0, w->cand + i, ng);
    }
    eomi_free(m->al, row);
    if (positions_fit(w)) {
        memcpy(w->pick, w->kept->pos, (size_t)k1 * sizeof *w->pick);
        memset(w->dep, 0, (size_t)ng * sizeof *w->dep);
        w->kept_pos = 1;
        return EOM_OK;
    }
    /* the body motions' rows are read from Phi (= [N1 0]), not copied */
    picker p = {.n = nc, .k = k1, .R = w->cand, .ld = ng > 0 ? ng : 1, .rest = ss->Phi,
                .ld_rest = n6, .nfirst = ng, .need = k1, .pick = w->pick, .dep = w->dep,
                .weight = w->weight, .ngroup = n6 / 3, .all = m->sys->pick_all};
    int st = pick_rows(m->al, &p);
    for (int i = 0; i < ng && !st; i++)
        if (w->dep[i])
            return dependent(m, w->which, w->dep, ng);
    if (!st)
        keep_positions(w);
    if (st == EOM_ERR_NUMERICAL) /* the picks' rank rule or length cut */
        return eomi_error(m->sys, st,
                          "the physical coordinates could not be chosen: %d of the %d independent "
                          "positions stand out from round-off among the bodies' translations and "
                          "rotations (lengths very far from 1 in the model's unit, against "
                          "rotations in radians?); the orthonormal coordinates "
                          "(EOM_COORDINATES_ORTHONORMAL, --coordinates orthonormal) do not "
                          "need them",
                          p.np, k1);
    return st;
}

/* Positions: the coordinate items, completed from the body motions. */
static int choose_positions(const eomi_model *m, const eomi_ss *ss, work *w, eomi_coords *co)
{
    int n6 = w->n6, k1 = w->k1, ng = w->ng;
    int st = pick_positions(m, ss, w);
    if (st)
        return st;
    for (int i = 0; i < k1; i++) {
        int r = w->pick[i];
        co->pos[i] = r < ng ? w->which[r] : -1 - (r - ng);
    }
    for (int j = 0; j < k1; j++) /* column by column; N1's rows from Phi */
        for (int i = 0; i < k1; i++) {
            int r = w->pick[i];
            w->T[i + (size_t)j * k1] =
                r < ng ? w->cand[r + (size_t)j * ng] : ss->Phi[r - ng + (size_t)j * n6];
        }
    return EOM_OK;
}

/* Entries of a product that are not above the round-off of their dot
 * product are zero: |(X Y)_ij| <= ROUNDOFF(k) |X(i,:)| |Y(:,j)| (2-norms,
 * the Cauchy-Schwarz bound; k the inner dimension, doubled for the error
 * X and Y carry already).  Such an entry has no correct digit; zeroing it
 * keeps the exact zeros of the model (columns of ignorable coordinates,
 * decoupled blocks) exact, so that the analysis finds the same structural
 * zeros in either form (docs/analysis.md). */
#define ROUNDOFF(k) (2.0 * ((k) + 2) * DBL_EPSILON)

/* Zeroes the entries of P (m x n, ld) that are not above the round-off of
 * their dot product over k terms: rn (m) and cn (n) the norms of the
 * factors' rows and columns. */
/* |p| <= tol rn cn, also where tol rn cn overflows (norms of 1e200 whose
 * product's entries are 1e300): then taken as |p| / rn <= tol cn (the
 * product's own bits wherever it is finite). */
static int below_roundoff(double p, double tol, double rn, double cn)
{
    double bound = tol * rn * cn;
    if (bound <= DBL_MAX)
        return fabs(p) <= bound;
    return fabs(p) / rn <= tol * cn;
}

void eomi_clean_roundoff(int m, int n, int k, double *P, int ld, const double *rn,
                         const double *cn)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++)
            if (below_roundoff(P[i + (size_t)j * ld], ROUNDOFF(k), rn[i], cn[j]))
                P[i + (size_t)j * ld] = 0.0;
}

/* The change of states acts on the first nr states in two parts, the
 * positions 0:k1 and the velocities k1:nr.  Many blocks of the products
 * are exact zeros: G and L are block lower triangular (block diagonal
 * without a reference motion), the kinematic rows of E and A and the
 * velocity columns of Phi are zero.  A product forms, for each group of
 * rows (columns) of M with the same zero parts, only the terms whose two
 * factors are not exactly zero: a dropped term adds exact zeros, so each
 * entry is the full product's sum (docs/performance.md "Physical states
 * on large models"), and the round-off test is the full product's. */
typedef struct parts {
    int k1, nr;
    int zero[2][2]; /* block (row part, column part) of G or L is all zero */
    const double *norm; /* apply: the norms of G's columns or L's rows */
    const double *part[2]; /* the same over the positions 0:k1 and the velocities k1:nr */
} parts;

/* pt: X's zero blocks and its norms (side 'R': of the columns, whole
 * and over the rows 0:k1 and k1:nr, into norm (3 nr); 'L': of the rows,
 * whole, into norm (nr)), formed once for all the products with X.  A
 * column's norm over one part where the other part's block is exactly
 * zero is the whole one (the same sums, plus exact zeros): copied. */
static void find_parts(char side, const double *X, int nr, int k1, double *norm, parts *pt)
{
    int size[2] = {k1, nr - k1}, at[2] = {0, k1};
    pt->k1 = k1;
    pt->nr = nr;
    pt->norm = norm;
    pt->part[0] = pt->part[1] = NULL;
    for (int r = 0; r < 2; r++)
        for (int c = 0; c < 2; c++)
            pt->zero[r][c] = la_is_zero(size[r], size[c], X + at[r] + (size_t)at[c] * nr, nr);
    if (side == 'L') {
        eomi_row_norms(nr, nr, X, nr, norm);
        return;
    }
    double *part[2] = {norm + nr, norm + 2 * (size_t)nr};
    eomi_column_norms(nr, nr, X, nr, norm);
    for (int r = 0; r < 2; r++) {
        for (int c = 0; c < 2; c++)
            if (pt->zero[1 - r][c])
                memcpy(part[r] + at[c], norm + at[c], (size_t)size[c] * sizeof *norm);
            else
                eomi_column_norms(size[r], size[c], X + at[r] + (size_t)at[c] * nr, nr,
                                  part[r] + at[c]);
        pt->part[r] = part[r];
    }
}

/* P (m x n, ldp) = the sum over the parts kb with use[kb] of
 * X(:, kb) Y(kb, :) (X m x nr, Y nr x n); with both parts, one product
 * over all nr terms, as the full product sums them. */
static void part_product(const parts *pt, int m, int n, const int use[2], const double *X,
                         int ldx, const double *Y, int ldy, double *P, int ldp)
{
    int k1 = pt->k1, nr = pt->nr;
    if (use[0] && use[1])
        la_gemm('N', 'N', m, n, nr, 1.0, X, ldx, Y, ldy, 0.0, P, ldp);
    else if (use[1])
        la_gemm('N', 'N', m, n, nr - k1, 1.0, X + (size_t)k1 * ldx, ldx, Y + k1, ldy, 0.0, P,
                ldp);
    else
        la_gemm('N', 'N', m, n, use[0] ? k1 : 0, 1.0, X, ldx, Y, ldy, 0.0, P, ldp);
}

/* P (m x n, ldp) = alpha op(X) Y (op(X) m x k), written as exact zeros
 * without a product when a factor is all zero (without a reference
 * motion the blocks X of the kinematic rows, P T X and Z are). */
static void product(char tx, int m, int n, int k, double alpha, const double *X, int ldx,
                    const double *Y, int ldy, double *P, int ldp)
{
    int zero = tx == 'T' ? la_is_zero(k, m, X, ldx) : la_is_zero(m, k, X, ldx);
    zero = zero || la_is_zero(k, n, Y, ldy);
    la_gemm(tx, 'N', m, n, zero ? 0 : k, alpha, X, ldx, Y, ldy, 0.0, P, ldp);
}

/* The m x n block at X (ld) := 0 (G, Gi and L are not zeroed when made). */
static void zero_block(int m, int n, double *X, int ld)
{
    for (int j = 0; j < n; j++)
        memset(X + (size_t)j * ld, 0, (size_t)m * sizeof *X);
}

/* 1 when the n x n block at X (ld) is exactly the identity. */
static int is_identity(int n, const double *X, int ld)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            if (X[i + (size_t)j * ld] != (i == j))
                return 0;
    return 1;
}

/* Velocities: the rates c' = T (X a + Y b) of the first positions whose
 * velocity parts T Y are independent, then the best conditioned; fills
 * Gi = [T 0; P T X, P T Y]. */
static int choose_velocities(const eomi_model *m, const eomi_ss *ss, work *w, eomi_coords *co)
{
    int k1 = w->k1, k2 = w->k2, nr = w->nr, nl = ss->nl;
    double *R = la_scratch(m->al, (size_t)k1 * nr + 1); /* written whole */
    int st = EOM_ERR_NOMEM;
    if (!R)
        return st;
    product('N', k1, k1, k1, 1.0, w->T, k1, ss->A, nl, R, k1);
    w->unit = k1 == k2 && la_is_zero(k1, k1, ss->A, nl) &&
              is_identity(k1, ss->A + (size_t)k1 * nl, nl);
    if (w->unit) /* T Y = T, as the product gives it */
        la_copy(k1, k1, w->T, k1, R + (size_t)k1 * k1, k1);
    else
        product('N', k1, k2, k1, 1.0, w->T, k1, ss->A + (size_t)k1 * nl, nl, R + (size_t)k1 * k1,
                k1);
    memset(w->dep, 0, (size_t)(k1 + 1) * sizeof *w->dep);
    double *weight = w->vweight; /* the completed positions' */
    for (int i = w->ng; i < k1; i++) {
        w->vmotion[i - w->ng] = -1 - co->pos[i];
        weight[i - w->ng] = w->weight[-1 - co->pos[i]];
    }
    const double *ty = R + (size_t)k1 * k1;
    picker p = {.n = k1, .k = k2, .R = ty, .ld = k1, .rest = ty + w->ng, .ld_rest = k1,
                .nfirst = w->ng, .need = k2, .pick = w->pick, .dep = w->dep, .weight = weight,
                .motion = w->vmotion, .ngroup = w->n6 / 3, .all = m->sys->pick_all};
    st = EOM_OK;
    int fit = velocities_fit(w, p.R);
    if (fit)
        memcpy(w->pick, w->kept->vel, (size_t)k2 * sizeof *w->pick);
    else if (w->unit) /* T Y = T: the picks would be the positions' own, in order */
        for (int j = 0; j < k2; j++)
            w->pick[j] = j;
    else {
        if (w->kept_pos) /* new velocities for the kept positions */
            w->kept->valid = 0;
        if ((st = pick_rows(m->al, &p)))
            goto done;
    }
    if (fit)
        w->kept->reuses++;
    else if ((st = keep_velocities(w, p.R)))
        goto done;
    la_copy(k1, k1, w->T, k1, w->Gi, nr);
    zero_block(k1, k2, w->Gi + (size_t)k1 * nr, nr);
    for (int j = 0; j < k2; j++)
        co->vel[j] = w->pick[j];
    for (int c = 0; c < nr; c++) /* column by column: contiguous writes */
        for (int j = 0; j < k2; j++)
            w->Gi[k1 + j + (size_t)c * nr] = R[w->pick[j] + (size_t)c * k1];
done:
    eomi_free(m->al, R);
    return st;
}

/* T^-1 and Lb^-1 (G's blocks at Ti and Lbi, ld nr) from the kept picks'
 * when they are this call's picks (their inverses then have the same
 * bits); 0 when none are kept. */
static int inverses_kept(const work *w, double *Ti, double *Lbi)
{
    const eomi_kept_picks *kp = w->kept;
    if (!w->kept_pos || !kp->valid || !kp->inv_valid)
        return 0;
    la_copy(w->k1, w->k1, kp->tinv, w->k1, Ti, w->nr);
    if (!w->unit)
        la_copy(w->k2, w->k2, kp->lbinv, w->k2, Lbi, w->nr);
    return 1;
}

static void keep_inverses(const work *w, const double *Ti, const double *Lbi)
{
    eomi_kept_picks *kp = w->kept;
    if (!w->kept_pos || !kp->valid)
        return;
    la_copy(w->k1, w->k1, Ti, w->nr, kp->tinv, w->k1);
    if (!w->unit)
        la_copy(w->k2, w->k2, Lbi, w->nr, kp->lbinv, w->k2);
    kp->inv_valid = 1;
    kp->npd_valid = 0; /* N_P(D, :) = N1(D, :) T^-1 follows them */
}

/* G = Gi^-1 = [T^-1 0; -Lb^-1 (P T X) T^-1, Lb^-1] (its zero block exact);
 * L = [T 0; -Lb^-T Z T, Lb^-T] with Z = E(k1:nr, 0:nr) G(:, 0:k1). */
static int combination(const eomi_model *m, const eomi_ss *ss, work *w)
{
    int k1 = w->k1, k2 = w->k2, nr = w->nr, nl = ss->nl;
    double *Z = la_scratch(m->al, (size_t)k2 * k1 + 1); /* written whole */
    double *ZT = la_scratch(m->al, (size_t)k2 * k1 + 1);
    int st = EOM_ERR_NOMEM;
    if (!Z || !ZT)
        goto done;
    double *Ti = w->G, *Lbi = w->G + k1 + (size_t)k1 * nr; /* T^-1, Lb^-1 (ld nr) */
    int kept = w->kept_inv = inverses_kept(w, Ti, Lbi);
    if (!kept && ((st = la_inverse_scaled(m->al, k1, w->Gi, nr, Ti, nr)) ||
                  (!w->unit && (st = la_inverse_scaled(m->al, k2, w->Gi + k1 + (size_t)k1 * nr, nr,
                                                       Lbi, nr)))))
        goto done;
    if (!kept)
        keep_inverses(w, Ti, Lbi);
    if (w->unit) /* Lb = P T: Lb^-1 = T^-1 P^T */
        for (int j = 0; j < k2; j++)
            memcpy(Lbi + (size_t)j * nr, Ti + (size_t)w->pick[j] * nr, (size_t)k1 * sizeof *Ti);
    zero_block(k1, k2, w->G + (size_t)k1 * nr, nr);
    zero_block(k1, k2, w->L + (size_t)k1 * nr, nr);
    product('N', k2, k1, k1, 1.0, w->Gi + k1, nr, Ti, nr, Z, k2);
    product('N', k2, k1, k2, -1.0, Lbi, nr, Z, k2, w->G + k1, nr);
    parts pt = {.k1 = k1, .nr = nr};
    int use[2] = {!la_is_zero(k2, k1, ss->E + k1, nl),
                  !la_is_zero(k2, k2, ss->E + k1 + (size_t)k1 * nl, nl) &&
                      !la_is_zero(k2, k1, w->G + k1, nr)};
    part_product(&pt, k2, k1, use, ss->E + k1, nl, w->G, nr, Z, k2);
    product('N', k2, k1, k1, 1.0, Z, k2, w->T, k1, ZT, k2);
    la_copy(k1, k1, w->T, k1, w->L, nr);
    product('T', k2, k1, k2, -1.0, Lbi, nr, ZT, k2, w->L + k1, nr);
    transpose(k2, k2, Lbi, nr, w->L + k1 + (size_t)k1 * nr, nr);
    st = EOM_OK;
done:
    eomi_free(m->al, Z);
    eomi_free(m->al, ZT);
    return st;
}

/* What a product forms of M: all of it; of E (FORM_E) what exact_form
 * leaves of E' = L E G: rows nr.. of E G, and rows k1:nr, columns k1.. of
 * L (E G); of A with unit kinematic rows (FORM_KINEMATIC) all but the
 * rows 0:k1 of A G, which unit_rows writes, and all but the rows 0:k1,
 * columns 0:nr of L (A G), which kinematic_form writes; of Phi = [N1 0]
 * as the elimination writes it (FORM_STANDARD: its velocity columns are
 * zeros, +0, and so stay those of Phi G, G's block right of T^-1 being
 * zero) the position columns of Phi G only, from its position part. */
enum { FORM_ALL, FORM_E, FORM_KINEMATIC, FORM_STANDARD };
static int wanted(char side, int form, int index, const parts *pt)
{
    if (form == FORM_STANDARD)
        return 1;
    if (form == FORM_E)
        return side == 'R' ? index < pt->nr ? 2 : 3 : index < pt->k1 ? 0 : 2;
    if (form == FORM_KINEMATIC)
        return side == 'L' ? index < pt->nr ? 2 : 3 : index < pt->k1 ? 0 : 3;
    return 3;
}

/* The key of each row ('R') or column ('L') of M (rows x cols, ld) over
 * the nr states: bit 0 its position part is not all zero, bit 1 its
 * velocity part; bits 2, 3 which parts of the result are wanted. */
static void part_keys(char side, int form, const parts *pt, int count, const double *M, int ld,
                      int *key)
{
    for (int i = 0; i < count; i++)
        key[i] = wanted(side, form, i, pt) << 2;
    if (side == 'R') { /* column by column, in memory order */
        for (int c = 0; c < (form == FORM_STANDARD ? pt->k1 : pt->nr); c++) {
            const double *col = M + (size_t)c * ld;
            int bit = c < pt->k1 ? 1 : 2;
            for (int i = 0; i < count; i++)
                key[i] |= col[i] != 0 ? bit : 0;
        }
        return;
    }
    for (int i = 0; i < count; i++) {
        const double *col = M + (size_t)i * ld;
        for (int c = 0; c < pt->nr && key[i]; c++) /* unwanted columns are not read */
            if (col[c] != 0) {
                key[i] |= c < pt->k1 ? 1 : 2;
                c = c < pt->k1 ? pt->k1 - 1 : pt->nr; /* on to the next part */
            }
    }
}

typedef struct group {
    int n, *index; /* the rows ('R') or columns ('L') of M in the group */
    double *X, *P, *norm;
    double *part; /* norm over the positions or over the velocities */
} group;

/* Beyond this factor between the round-off bound of whole rows and
 * columns and the bound over the part that enters (below), the part's
 * decides. */
#define EOMI_PARTS_RANGE 0x1p30

/* eomi_clean_roundoff's test of the product P (m x n, ld) over k terms,
 * with the norms of the whole rows rn and columns cn, unless that bound
 * is more than EOMI_PARTS_RANGE times the bound over the one part of the
 * terms that enters, tol rp cp (rp, cp the rows' and columns' norms over
 * it: never above the whole one): then the part's bound decides.
 * right_group uses it where one part of M enters
 * (always the velocity columns of M G, G's block right of T^-1 being
 * zero): a row of A whose stiffness part is 1e17 and damping part 1e3
 * otherwise passes its damping's products for round-off of the
 * stiffness, which they do not contain (the elimination forms those
 * column blocks of E and A by products of their own, so the damping
 * carries its own round-off only).  Within the range the whole bound
 * decides, as before (the same bits).  Not on the left products nor
 * where both parts enter: there the factors carry round-off of the
 * other part (example 14 and 15 kept residues of 1e-16 where they had
 * exact zeros; docs/method.md "Physical coordinates"). */
static void clean_parts(int m, int n, int k, double *P, int ld, const double *rn,
                        const double *cn, const double *rp, const double *cp)
{
    double tol = ROUNDOFF(k);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++) {
            double *p = &P[i + (size_t)j * ld];
            double whole = tol * rn[i] * cn[j], part = tol * rp[i] * cp[j];
            if (whole > EOMI_PARTS_RANGE * part ? fabs(*p) <= part
                                                : below_roundoff(*p, tol, rn[i], cn[j]))
                *p = 0.0;
        }
}

/* use[b][kb]: the part b of the result (columns for 'R', rows for 'L')
 * takes the term kb: it is wanted, M's part kb is not all zero, nor is
 * the block of G or L; 0 when no part takes any term. */
static int uses(char side, const parts *pt, int key, int use[2][2])
{
    int any = 0;
    for (int b = 0; b < 2; b++)
        for (int kb = 0; kb < 2; kb++) {
            int zero = side == 'R' ? pt->zero[kb][b] : pt->zero[b][kb];
            use[b][kb] = key >> 2 & 1 << b && key & 1 << kb && !zero;
            any |= use[b][kb];
        }
    return any;
}

/* The norms of the group's rows (in g->X) over the part kb: the whole
 * rows' when their other part is exactly zero (key), else formed into
 * g->part. */
static const double *row_part(const parts *pt, int key, group *g, int kb)
{
    if (!(key & 1 << (1 - kb)))
        return g->norm;
    int k1 = pt->k1, at = kb ? k1 : 0, size = kb ? pt->nr - k1 : k1;
    eomi_row_norms(g->n, size, g->X + (size_t)at * g->n, g->n, g->part);
    return g->part;
}

/* One group of rows: M(rows, 0:nr) := M(rows, 0:nr) G, part by part. */
static void right_group(const parts *pt, int key, group *g, double *M, int ld, const double *G,
                        const double *cn)
{
    int nr = pt->nr, at[2] = {0, pt->k1}, size[2] = {pt->k1, nr - pt->k1}, use[2][2];
    int any = uses('R', pt, key, use);
    if (any) {
        for (int c = 0; c < nr; c++)
            for (int i = 0; i < g->n; i++)
                g->X[i + (size_t)c * g->n] = M[g->index[i] + (size_t)c * ld];
        eomi_row_norms(g->n, nr, g->X, g->n, g->norm);
    }
    for (int cb = 0; cb < 2; cb++) {
        if (!(key >> 2 & 1 << cb))
            continue;
        double *out = M + (size_t)at[cb] * ld;
        if (!use[cb][0] && !use[cb][1]) { /* exact zeros, as the full product's */
            for (int c = 0; c < size[cb]; c++)
                for (int i = 0; i < g->n; i++)
                    out[g->index[i] + (size_t)c * ld] = 0.0;
            continue;
        }
        part_product(pt, g->n, size[cb], use[cb], g->X, g->n, G + (size_t)at[cb] * nr, nr,
                     g->P, g->n);
        if (use[cb][0] && use[cb][1])
            eomi_clean_roundoff(g->n, size[cb], nr, g->P, g->n, g->norm, cn + at[cb]);
        else
            clean_parts(g->n, size[cb], nr, g->P, g->n, g->norm, cn + at[cb],
                        row_part(pt, key, g, use[cb][1]), pt->part[use[cb][1]] + at[cb]);
        for (int c = 0; c < size[cb]; c++)
            for (int i = 0; i < g->n; i++)
                out[g->index[i] + (size_t)c * ld] = g->P[i + (size_t)c * g->n];
    }
}

/* One group of columns: M(0:nr, cols) := L M(0:nr, cols), part by part. */
static void left_group(const parts *pt, int key, group *g, double *M, int ld, const double *L,
                       const double *rn)
{
    int nr = pt->nr, at[2] = {0, pt->k1}, size[2] = {pt->k1, nr - pt->k1}, use[2][2];
    int any = uses('L', pt, key, use);
    for (int j = 0; j < g->n && any; j++)
        memcpy(g->X + (size_t)j * nr, M + (size_t)g->index[j] * ld, (size_t)nr * sizeof *M);
    if (any)
        eomi_column_norms(nr, g->n, g->X, nr, g->norm);
    for (int rb = 0; rb < 2; rb++) {
        if (!(key >> 2 & 1 << rb))
            continue;
        if (!use[rb][0] && !use[rb][1]) { /* exact zeros, as the full product's */
            for (int j = 0; j < g->n; j++)
                memset(M + at[rb] + (size_t)g->index[j] * ld, 0, (size_t)size[rb] * sizeof *M);
            continue;
        }
        part_product(pt, size[rb], g->n, use[rb], L + at[rb], nr, g->X, nr, g->P, size[rb]);
        eomi_clean_roundoff(size[rb], g->n, nr, g->P, size[rb], rn + at[rb], g->norm);
        for (int j = 0; j < g->n; j++)
            memcpy(M + at[rb] + (size_t)g->index[j] * ld, g->P + (size_t)j * size[rb],
                   (size_t)size[rb] * sizeof *M);
    }
}

/* The scratch the products of one change of states share (the keys and
 * the groups' blocks), grown when a product needs more: one or two
 * allocations a change of states instead of two a product. */
typedef struct room {
    const eomi_allocator *al;
    void *key, *t;
    size_t key_bytes, t_bytes;
} room;

/* *p has at least bytes (its contents are not kept). */
static int grow(const eomi_allocator *al, void **p, size_t *have, size_t bytes)
{
    if (bytes <= *have)
        return EOM_OK;
    eomi_free(al, *p);
    *have = 0;
    if (!(*p = la_scratch(al, bytes / sizeof(double) + 1)))
        return EOM_ERR_NOMEM;
    *have = bytes;
    return EOM_OK;
}

/* The first nr columns (side 'R': := themselves times X) or rows ('L':
 * := X times them) of M (rows x cols, ld), X nr x nr, group by group;
 * form: what of M is formed (FORM_*). */
static int apply(room *r, char side, int rows, int cols, double *M, int ld, const double *X,
                 const parts *pt, int form)
{
    int nr = pt->nr, count = side == 'R' ? rows : cols, size[16] = {0}, most = 0, use[2][2];
    if (rows == 0 || cols == 0 || nr == 0)
        return EOM_OK;
    if (grow(r->al, &r->key, &r->key_bytes, (size_t)2 * count * sizeof(int)))
        return EOM_ERR_NOMEM;
    int *key = r->key;
    part_keys(side, form, pt, count, M, ld, key);
    for (int i = 0; i < count; i++)
        size[key[i]]++;
    for (int k = 4; k < 16; k++) /* room for the largest group that multiplies */
        if (size[k] > most && uses(side, pt, k, use))
            most = size[k];
    if (grow(r->al, &r->t, &r->t_bytes, ((size_t)2 * most * nr + 2 * (size_t)most + 1) *
                                            sizeof(double)))
        return EOM_ERR_NOMEM;
    double *t = r->t;
    const double *xn = pt->norm; /* of X's columns ('R') or rows */
    for (int k = 4; k < 16; k++) {
        double *norm = t + (size_t)2 * most * nr;
        group g = {.n = 0, .index = key + count, .X = t, .norm = norm, .part = norm + most};
        for (int i = 0; i < count && size[k]; i++)
            if (key[i] == k)
                g.index[g.n++] = i;
        if (!g.n)
            continue;
        g.P = t + (size_t)(g.n <= most ? g.n : 0) * nr; /* larger: a group of zeros */
        if (side == 'R')
            right_group(pt, k, &g, M, ld, X, xn);
        else
            left_group(pt, k, &g, M, ld, X, xn);
    }
    return EOM_OK;
}

/* E' = [I 0; 0 M'] on the motion states holds exactly in exact
 * arithmetic; its round-off (of the size of eps times the entries) is
 * dropped, and M' made exactly symmetric. */
static void exact_form(eomi_ss *ss, int k1, int nr)
{
    int nl = ss->nl, ns = ss->nr;
    double *E = ss->E;
    for (int c = 0; c < ns; c++)
        for (int r = 0; r < k1; r++)
            E[r + (size_t)c * nl] = r == c;
    for (int c = 0; c < k1; c++)
        for (int r = k1; r < nr; r++)
            E[r + (size_t)c * nl] = 0;
    for (int c = k1; c < nr; c++)
        for (int r = k1; r < c; r++) {
            double *a = &E[r + (size_t)c * nl], *b = &E[c + (size_t)r * nl];
            *a = *b = 0.5 * (*a + *b);
        }
}

/* With unit kinematic rows (a' = b) the kinematic rows of A' = L A G
 * are T Y Lb^-1 = T T^-1 P^T = [0 P^T] exactly: c' is the velocity state
 * of each coordinate. */
static void kinematic_form(eomi_ss *ss, const work *w)
{
    for (int c = 0; c < w->nr; c++)
        memset(ss->A + (size_t)c * ss->nl, 0, (size_t)w->k1 * sizeof *ss->A);
    for (int j = 0; j < w->k2; j++)
        ss->A[w->pick[j] + (size_t)(w->k1 + j) * ss->nl] = 1.0;
}

/* With unit kinematic rows the rows 0:k1 of A G are [0 I] G = [0 Lb^-1]
 * (G's block below T^-1 is exactly zero): written as the product gives
 * them, each entry a sum of one term and exact zeros, with its round-off
 * test (the row norms are 1, g->norm the columns'). */
static void unit_rows(eomi_ss *ss, const work *w, const parts *g)
{
    int k1 = w->k1, nr = w->nr, nl = ss->nl;
    const double *Lbi = w->G + k1 + (size_t)k1 * nr;
    for (int c = 0; c < k1; c++)
        memset(ss->A + (size_t)c * nl, 0, (size_t)k1 * sizeof *ss->A);
    for (int c = k1; c < nr; c++) {
        double *to = ss->A + (size_t)c * nl, bound = ROUNDOFF(nr) * g->norm[c];
        const double *from = Lbi + (size_t)(c - k1) * nr;
        for (int r = 0; r < k1; r++)
            to[r] = fabs(from[r]) <= bound ? 0.0 : from[r];
    }
}

/* Matrices of up to this many entries (32 kB, in the first-level cache)
 * are scanned whole. */
#define FINITE_WHOLE 4096

/* 1 when the entries of A and E that exact_form and kinematic_form (with
 * kinematic) did not write are finite: those wrote zeros, ones and M''s
 * symmetric mean, which is scanned.  The result's finiteness scan
 * (linearise.c) then skips A and E: it read the whole of both, out of the
 * cache, where this reads a half (A) and a quarter (E) on the chains. */
static int formed_finite(const eomi_ss *ss, int k1, int nr, int kinematic)
{
    int nl = ss->nl, ns = ss->nr;
    size_t all = (size_t)nl * ns;
    if (all <= FINITE_WHOLE) /* a loop a column costs more than it skips */
        return la_all_finite(all, ss->A) && la_all_finite(all, ss->E);
    uint64_t bad = 0;
    for (int c = 0; c < ns; c++) {
        const double *a = ss->A + (size_t)c * nl, *e = ss->E + (size_t)c * nl;
        int a0 = kinematic && c < nr ? k1 : 0, e0 = c < k1 ? nr : k1;
        for (int r = a0; r < nl; r++)
            bad |= la_nonfinite_bits(a[r]);
        for (int r = e0; r < nl; r++)
            bad |= la_nonfinite_bits(e[r]);
    }
    return !(bad >> 63);
}

/* The largest |diagonal entry| of the n x n block at X (ld). */
static double max_diagonal(int n, const double *X, int ld)
{
    double big = 0;
    for (int i = 0; i < n; i++)
        big = fmax(big, fabs(X[i + (size_t)i * ld]));
    return big;
}

/* The dynamic rows k1:nr of E, A and B far from the size of the
 * kinematic rows 0:k1 (masses of 1e13 or 1e-13 in the model's units)
 * unbalance L's rows [-Lb^-T Z T, Lb^-T] (Z is of the masses' size, Lb of
 * the kinematics'), whose norms then mix the two sizes and let the
 * round-off tests clear entries that are not round-off.  Those rows are
 * therefore worked on times 2^-shift, an exact left equivalence: shift is
 * the difference of the binary exponents of the dynamic and the
 * kinematic rows' sizes when it is outside [-EOMI_ROWS_RANGE,
 * EOMI_ROWS_RANGE], else 0 (so that models of ordinary sizes keep their
 * bits).  The sizes are the largest diagonal entries of E's mass block
 * M (the largest entry of a positive semidefinite matrix is on its
 * diagonal) and of its kinematic block (1): k1 + k2 reads, where the
 * whole rows cost 0.7 M instructions on chain_160. */
#define EOMI_ROWS_RANGE 30
static int dynamic_shift(const eomi_ss *ss, const work *w)
{
    double kin = max_diagonal(w->k1, ss->E, ss->nl);
    double dyn = max_diagonal(w->k2, ss->E + w->k1 + (size_t)w->k1 * ss->nl, ss->nl);
    if (!(kin > 0 && dyn > 0 && isfinite(kin) && isfinite(dyn))) /* the result's scan */
        return 0;
    int shift = ilogb(dyn) - ilogb(kin);
    return abs(shift) > EOMI_ROWS_RANGE ? shift : 0;
}

/* The dynamic rows of E, A and B times 2^shift, exactly (entry by entry,
 * la_ldexp). */
static void scale_dynamic(eomi_ss *ss, const work *w, int shift)
{
    la_ldexp(w->k2, ss->nr, ss->E + w->k1, ss->nl, shift);
    la_ldexp(w->k2, ss->nr, ss->A + w->k1, ss->nl, shift);
    la_ldexp(w->k2, ss->nin, ss->B + w->k1, ss->nl, shift);
}

/* The change of states proper, on the rows scaled_stage scales (which
 * writes the exact forms after it); *unit is 1 when the kinematic rows are
 * to be written exactly (kinematic_form). */
static int transform(const eomi_model *m, const eomi_eqs *e, eomi_ss *ss, const work *w,
                     int *unit)
{
    const eomi_allocator *al = m->al;
    int nl = ss->nl, ns = ss->nr;
    double *norm = la_scratch(al, (size_t)4 * w->nr + 1);
    if (!norm)
        return EOM_ERR_NOMEM;
    parts g, l;
    find_parts('R', w->G, w->nr, w->k1, norm, &g);
    find_parts('L', w->L, w->nr, w->k1, norm + (size_t)3 * w->nr, &l);
    /* unit_rows' shortcut needs G's block below T^-1 to be exactly zero:
     * it is with unit kinematic rows (X = 0); tested, not assumed */
    int kinematic = w->unit && g.zero[1][0] ? FORM_KINEMATIC : FORM_ALL;
    /* the partitioning's route (G and L block diagonal: tested, not
     * assumed) forms Phi and the motion blocks at the end
     * (coordinates_sparse.c), on the latter cleared now */
    int part = w->part.active && g.zero[1][0] && l.zero[1][0];
    if (part)
        eomi_partition_clear(ss, w->k1, w->k2);
    room r = {.al = al};
    int st = apply(&r, 'R', nl, ns, ss->E, nl, w->G, &g, FORM_E);
    if (!st)
        st = apply(&r, 'R', nl, ns, ss->A, nl, w->G, &g, kinematic);
    if (!st && kinematic == FORM_KINEMATIC)
        unit_rows(ss, w, &g);
    if (!st)
        st = apply(&r, 'R', ss->nout, ns, ss->C, ss->nout, w->G, &g, FORM_ALL);
    if (!st && !part)
        st = apply(&r, 'R', e->n6, ns, ss->Phi, e->n6, w->G, &g,
                   ss->phi_n1 ? FORM_STANDARD : FORM_ALL);
    /* new numbers: the result's scan checks them, unless formed_finite
     * (A, E) or the partitioning (Phi) finds the formed entries finite */
    ss->phi_finite = ss->ae_finite = 0;
    if (!st)
        st = apply(&r, 'L', nl, ns, ss->E, nl, w->L, &l, FORM_E);
    if (!st)
        st = apply(&r, 'L', nl, ns, ss->A, nl, w->L, &l, kinematic);
    if (!st)
        st = apply(&r, 'L', nl, ss->nin, ss->B, nl, w->L, &l, FORM_ALL);
    if (!st && part) {
        st = eomi_partition_end(al, e, ss, w->k1, w->G, w->nr, g.norm, &w->part);
        ss->partitioned = !st;
    }
    *unit = kinematic == FORM_KINEMATIC;
    eomi_free(al, r.key);
    eomi_free(al, r.t);
    eomi_free(al, norm);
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

/* The kept picks' N_P(D, :) for the partitioning's route of kind
 * (eomi_partition's), when picks are kept (and, kind 1, their inverses,
 * taken or just kept): it is this call's when marked with that kind (kind
 * 1: and the inverses were taken, not formed: N_P = N1 T^-1 has their
 * bits). */
static void keep_partition(work *w, int kind)
{
    eomi_kept_picks *kp = w->kept;
    eomi_partition *pp = &w->part;
    pp->kept = NULL;
    pp->reuse = 0;
    pp->kind = kind;
    if (!pp->active || !w->kept_pos || !kp->valid || (kind == 1 && !kp->inv_valid))
        return;
    pp->kept = kp;
    pp->kept_al = w->kept_al;
    pp->reuse = kp->npd_valid == kind && (kind == 2 || w->kept_inv);
}

/* The partitioning's route with nothing beside the motion states (no
 * input or item states, no outputs): every block of A, E and Phi is the
 * route's or an exact form, so T^-1 is not formed; T's regularity is
 * la_inverse_scaled's verdict by LAPACK's estimate (la_regular_scaled),
 * taken once for kept picks (their N_P(D, :) was kept after it).  *done
 * stays 0 (EOM_OK, nothing written but the cleared motion blocks, which
 * transform clears too) when J_D's QR cannot serve. */
static int bare_transform(const eomi_model *m, const eomi_eqs *e, eomi_ss *ss, work *w, int *done)
{
    keep_partition(w, 2);
    int st = w->part.reuse ? EOM_OK : la_regular_scaled(m->al, w->k1, w->Gi, w->nr);
    if (st)
        return st;
    ss->phi_finite = ss->ae_finite = 0;
    eomi_partition_clear(ss, w->k1, w->k2);
    st = eomi_partition_end(m->al, e, ss, w->k1, NULL, w->nr, NULL, &w->part);
    if (st)
        return st == EOMI_FALLBACK ? EOM_OK : st;
    ss->partitioned = *done = 1;
    return EOM_OK;
}

static int bare_shape(const eomi_ss *ss, const work *w)
{
    return ss->nr == w->nr && ss->nl == w->nr && ss->nout == 0;
}

/* The combination and the transformation on the dynamic rows scaled by
 * 2^-shift (dynamic_shift), scaled back on every exit once scaled, before
 * the finiteness of the formed entries is judged (the scaled-back entries
 * are the ones returned).  The rows are scaled before Z is formed
 * (combination); the partitioning's route forms its blocks from the
 * unscaled M, K, C, so it is not taken when shift is not 0 (its own
 * products' tests are per factor: it does not need the scaling). */
static int scaled_stage(const eomi_model *m, const eomi_eqs *e, eomi_ss *ss,
                        const eomi_coords *co, work *w)
{
    int unit = 1, done = 0;
    w->shift = dynamic_shift(ss, w);
    scale_dynamic(ss, w, -w->shift);
    int st = w->shift ? EOM_OK : eomi_partition_begin(m->al, e, ss, co, w->ng, w->unit, &w->part);
    if (!st && w->part.active && bare_shape(ss, w))
        st = bare_transform(m, e, ss, w, &done);
    if (!st && !done) {
        st = combination(m, ss, w);
        if (!st)
            keep_partition(w, 1);
        if (!st)
            st = transform(m, e, ss, w, &unit);
    }
    if (!st) /* the exact forms of either route */
        exact_form(ss, w->k1, w->nr);
    if (!st && unit)
        kinematic_form(ss, w);
    scale_dynamic(ss, w, w->shift); /* back to the model's size */
    if (!st)
        ss->ae_finite = formed_finite(ss, w->k1, w->nr, unit);
    return st;
}

/* The first dynamic row (k1:nr) whose entries in E and A are all exact
 * zeros, -1 when none: only rows of E's zero diagonal entries are read
 * whole (models with massless bodies), so the scan costs k2 reads. */
static int empty_row(const eomi_ss *ss, int k1, int nr)
{
    int nl = ss->nl;
    for (int r = k1; r < nr; r++) {
        if (ss->E[r + (size_t)r * nl] != 0)
            continue;
        int c = 0;
        while (c < ss->nr && ss->E[r + (size_t)c * nl] == 0 && ss->A[r + (size_t)c * nl] == 0)
            c++;
        if (c == ss->nr)
            return r;
    }
    return -1;
}

static void position_name(const eomi_model *m, const eomi_coords *co, int i, char *buf,
                          size_t size);

/* A dynamic row that the change of states left empty (none was before):
 * the pencil sE - A would be singular where the orthonormal one was not,
 * which L and G (regular) cannot do in exact arithmetic: every entry of
 * the row fell below the round-off tests of the products (lengths of
 * very different sizes in one model, docs/reliability.md finding 19). */
static int lost_row(const eomi_model *m, eomi_coords *co, int row)
{
    char name[512];
    co->physical = 1; /* the physical name of the state, for the message */
    position_name(m, co, co->vel[row - co->k1], name, sizeof name);
    co->physical = 0;
    return eomi_error(m->sys, EOM_ERR_NUMERICAL,
                      "the physical coordinates could not be formed: the equation of the "
                      "velocity %s' lost every entry to round-off in the change of states "
                      "(lengths of very different sizes in the model's unit?); the "
                      "orthonormal coordinates (EOM_COORDINATES_ORTHONORMAL, --coordinates "
                      "orthonormal) do not need it",
                      name);
}

static int physical(const eomi_model *m, const eomi_eqs *e, eomi_ss *ss, eomi_coords *co)
{
    const eomi_allocator *al = m->al;
    /* the kept picks are keyed on N1's bits: they apply while Phi is N1's
     * (not the basis of the whole J_r an inconsistent W falls back on,
     * which depends on V, in no key) */
    work w = {.n6 = e->n6, .k1 = co->k1, .k2 = co->k2, .nr = co->k1 + co->k2,
              .kept = e->kept && ss->phi_n1 ? &e->kept->picks : NULL,
              .kept_al = e->kept ? &e->kept->al : NULL};
    int n = 0, k1 = w.k1;
    for (int i = 0; i < m->nitems; i++)
        n += m->items[i].type == EOM_ITEM_COORDINATE;
    int st = alloc_work(al, n, &w);
    if (st)
        return st;
    motion_weights(m, w.weight);
    w.ng = coordinate_items(m, w.which);
    if (w.ng > k1) {
        st = too_many(m, w.which, w.ng, k1);
        goto done;
    }
    if ((st = choose_positions(m, ss, &w, co)) || (st = choose_velocities(m, ss, &w, co)))
        goto done;
    int was_empty = empty_row(ss, k1, w.nr) >= 0, lost = -1; /* before the change */
    st = scaled_stage(m, e, ss, co, &w);
    if (!st && !was_empty && (lost = empty_row(ss, k1, w.nr)) >= 0)
        st = lost_row(m, co, lost);
done:
    eomi_partition_free(al, &w.part);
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
    /* Phi is N1's (phi_n1) in that form by construction (storage_dense.c
     * and storage_sparse.c write its velocity columns as zeros): only the
     * fallback's basis is scanned */
    if (!ss->phi_n1 && !standard_form(e, ss, co->k1, co->k1 + co->k2))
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
