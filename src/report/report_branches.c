/* libeom-report: the branches of a sweep's roots, so that one branch keeps
 * one colour from point to point.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A branch follows one root, or one conjugate pair (both members get its
 * number), along the sweep.  At the first point the roots are numbered in
 * order of |lambda|; at every further point each root goes to the branch
 * whose predicted position is nearest (the position at the point before,
 * extrapolated linearly from the two before when the branch has both),
 * the pairs taken in order of distance, each branch and root at most once
 * (greedy nearest-neighbour assignment).  A root left over starts a new
 * branch: two real roots that merge into a pair end one branch.  (A model
 * with more than about 500 roots is numbered by |lambda| at every point,
 * TRACK_LIMIT.)  Distances
 * are in the complex plane, so the rule is invariant to the units of time.
 */
#define _POSIX_C_SOURCE 200809L

#include "report_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* At most this many root-to-branch distances per point (a model of some
 * 500 roots); beyond, roots are numbered by |lambda| at every point. */
#define TRACK_LIMIT ((size_t)1 << 18)

typedef struct candidate {
    double dist;
    int branch, root;
} candidate;

static int cmp_candidate(const void *a, const void *b)
{
    const candidate *x = a, *y = b;
    if (x->dist != y->dist)
        return (x->dist > y->dist) - (x->dist < y->dist);
    if (x->branch != y->branch) /* ties in a fixed order: reproducible */
        return x->branch - y->branch;
    return x->root - y->root;
}

/* A branch's last two positions (re, im), and at which points. */
typedef struct branch_pos {
    double re1, im1, re2, im2;
    int at1, at2; /* the points of position 1 (latest) and 2; -1: none */
} branch_pos;

static void predict(const branch_pos *b, int point, double *re, double *im)
{
    *re = b->re1;
    *im = b->im1;
    if (b->at2 >= 0 && b->at1 == point - 1 && b->at2 == point - 2) {
        *re = 2.0 * b->re1 - b->re2;
        *im = 2.0 * b->im1 - b->im2;
    }
}

static int cmp_modulus(const void *a, const void *b)
{
    const double *x = *(const double *const *)a, *y = *(const double *const *)b;
    double mx = hypot(x[0], x[1]), my = hypot(y[0], y[1]);
    return (mx > my) - (mx < my);
}

/* The roots of point i to be numbered: real roots and the upper member of
 * each pair (structural zeros left out), as pointers into the eigenvalue
 * array, into out; returns their count. */
static int representatives(const eom_analysis *an, const double **out)
{
    const double *e = eom_analysis_eigenvalues(an);
    int m = 0;
    for (int k = eom_analysis_structural_zeros(an); k < eom_analysis_eigen_count(an); k++)
        if (!rep_is_conjugate(e, k))
            out[m++] = e + 2 * k;
    return m;
}

/* Numbers the roots of point i: branch[k] for eigenvalue k (-1 for the
 * structural zeros; the lower member of a pair gets its partner's). */
static int assign_point(const eom_analysis *an, int i, branch_pos **pos, int *nb, int *cap,
                        const double **reps, int *branch)
{
    int m = representatives(an, reps);
    /* the first point, and a model too large for the m x branches
     * distances: numbered by |lambda| */
    int by_order = *nb == 0 || (size_t)*nb * (size_t)m > TRACK_LIMIT;
    if (by_order)
        qsort(reps, (size_t)m, sizeof *reps, cmp_modulus);
    int *taken = calloc((size_t)(*nb > 0 ? *nb : 1), sizeof *taken);
    int *root_branch = malloc((size_t)(m > 0 ? m : 1) * sizeof *root_branch);
    candidate *cand = malloc(((size_t)*nb * m + 1) * sizeof *cand);
    if (!taken || !root_branch || !cand) {
        free(taken);
        free(root_branch);
        free(cand);
        return EOM_ERR_NOMEM;
    }
    for (int q = 0; q < m; q++)
        root_branch[q] = by_order && q < *nb ? q : -1;
    size_t nc = 0;
    for (int b = 0; b < *nb && !by_order; b++) {
        double pr, pi;
        predict(&(*pos)[b], i, &pr, &pi);
        for (int q = 0; q < m; q++)
            cand[nc++] = (candidate){hypot(reps[q][0] - pr, reps[q][1] - pi), b, q};
    }
    qsort(cand, nc, sizeof *cand, cmp_candidate);
    for (size_t c = 0; c < nc; c++)
        if (!taken[cand[c].branch] && root_branch[cand[c].root] < 0) {
            taken[cand[c].branch] = 1;
            root_branch[cand[c].root] = cand[c].branch;
        }
    free(taken);
    free(cand);
    int st = EOM_OK;
    for (int q = 0; q < m && !st; q++) {
        if (root_branch[q] < 0) { /* a new branch */
            if (*nb == *cap) {
                int nc2 = 2 * *cap + 8;
                branch_pos *g = realloc(*pos, (size_t)nc2 * sizeof *g);
                if (!g) {
                    st = EOM_ERR_NOMEM;
                    break;
                }
                *pos = g;
                *cap = nc2;
            }
            (*pos)[*nb] = (branch_pos){0, 0, 0, 0, -1, -1};
            root_branch[q] = (*nb)++;
        }
        branch_pos *b = &(*pos)[root_branch[q]];
        *b = (branch_pos){reps[q][0], reps[q][1], b->re1, b->im1, i, b->at1};
    }
    const double *e = eom_analysis_eigenvalues(an);
    for (int k = 0; k < eom_analysis_eigen_count(an); k++)
        branch[k] = -1;
    for (int q = 0; q < m && !st; q++)
        branch[(reps[q] - e) / 2] = root_branch[q];
    for (int k = 1; k < eom_analysis_eigen_count(an); k++)
        if (k >= eom_analysis_structural_zeros(an) && rep_is_conjugate(e, k))
            branch[k] = branch[k - 1];
    free(root_branch);
    return st;
}

int *rep_track_branches(const eom_sweep *sw, int *nbranch)
{
    int n = eom_sweep_count(sw), total = 0, most = 0;
    for (int i = 0; i < n; i++) {
        int ne = eom_analysis_eigen_count(eom_sweep_analysis(sw, i));
        total += ne;
        most = ne > most ? ne : most;
    }
    int *branch = malloc((size_t)(total > 0 ? total : 1) * sizeof *branch);
    const double **reps = malloc((size_t)(most > 0 ? most : 1) * sizeof *reps);
    branch_pos *pos = NULL;
    int nb = 0, cap = 0, st = branch && reps ? EOM_OK : EOM_ERR_NOMEM;
    for (int i = 0, off = 0; i < n && !st; i++) {
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        st = assign_point(an, i, &pos, &nb, &cap, reps, branch + off);
        off += eom_analysis_eigen_count(an);
    }
    free(reps);
    free(pos);
    if (st) {
        free(branch);
        return NULL;
    }
    *nbranch = nb;
    return branch;
}
