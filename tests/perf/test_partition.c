/* Physical states by coordinate partitioning on the structured path
 * (src/core/coordinates_sparse.c; docs/performance.md "Physical states by
 * coordinate partitioning (issue 20, round eight)") against the closed
 * form of the chain (tests/core/chain_model.h): links of length l and
 * mass m along x, hinged about y to each other and to the ground, torsion
 * springs k at the hinges.  The positions are the N link rotations
 * th_i = LINK.ry, the velocities their rates in the same order, and
 *   z_i = -(l sum_{j<i} th_j + l/2 th_i)      (the link's centre),
 *   M'  = m J_z^T J_z + (m l^2 / 12) I         (J_z = dz / dth),
 *   K'  = k tridiag(-1, 2, -1), its last diagonal entry k
 * (the weight adds no stiffness: its line of action moves to second
 * order along x only).  Phi' = [N_P 0] with N_P's rows z_i and ry_i = th_i,
 * E = [I 0; 0 M'], A = [0 I; -K' 0].  With a torque actuator on the last
 * link (its input state after the motion states) and two sensors, the
 * last link's centre z and the middle link's centre z rate, the blocks the
 * partitioning leaves to the products of coordinates.c: A's input column
 * -e (the last link's rotation row), C's rows -dz/dth on the positions
 * and on the velocities.  Each within 1e-13 of the matrix's largest entry,
 * fresh and after two eom_linearise_into (the kept picks), the reused
 * results bit-identical to the fresh ones.  The dense
 * products T^-T (N1^T K N1) T^-1 this route replaced left K' 1.1e-12 of
 * its largest entry off on chain_100 and 2.2e-12 on chain_160.
 * Each chain must take the route (the structured path, and the route
 * itself: eomi_result_partitioned).  Beyond the chain (whose M is diagonal
 * on the translations D, K has no live rows there and C is zero), three
 * variants against the dense path (EOMI_PATH_DENSE, the products of
 * coordinates.c alone) to 1e-12 of each matrix's largest entry, with the
 * same state names: an inertance between two links (M couples D to D and
 * to P: the dgemm branch of M'), vertical springs with dampers at some
 * links' centres (K and C with live rows, 0 < nl < nd), both on the route,
 * and a coordinate item, a link's rotation (off the route: its position is
 * not one of the bodies' own motions).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _GNU_SOURCE /* RTLD_DEFAULT */
#include <dlfcn.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chain_model.h"
#include "core/equations.h"
#include "core/internal.h"
#include "core/result.h"
#include "linalg/la.h"
#include "eom/eom.h"
#include "test_util.h"

#define L_LINK 0.5
#define MASS 1.0
#define STIFF 1000.0
#define RTOL 1e-13
#define EXACT (4 * DBL_EPSILON)

/* The link of each position state (LINK.ry), -1 when not such a name;
 * the velocities must be their rates in the same order. */
static int links(const eom_result *r, int n, int *link)
{
    for (int i = 0; i < n; i++) {
        char want[64];
        if (sscanf(eom_result_state_name(r, i), "link%d.ry", &link[i]) != 1)
            return 0;
        snprintf(want, sizeof want, "link%d.ry'", link[i]);
        if (strcmp(eom_result_state_name(r, n + i), want) != 0)
            return 0;
    }
    return 1;
}

static double max_abs(int m, int n, const double *X)
{
    double big = 0;
    for (size_t i = 0; i < (size_t)m * n; i++)
        big = fmax(big, fabs(X[i]));
    return big;
}

/* dz_i / dth_j of the chain. */
static double dz(int i, int j)
{
    return j < i ? -L_LINK : j == i ? -0.5 * L_LINK : 0.0;
}

/* The largest |X - closed form| of A, E, Phi and C (with the actuator
 * and sensors: io), relative to each one's largest entry, into err[4]. */
static void errors(const eom_result *r, int n, const int *link, int io, double err[4])
{
    int ns, n6, nout = 0;
    const double *A = eom_result_matrix(r, EOM_A, &ns, NULL);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    const double *Phi = eom_result_matrix(r, EOM_PHI, &n6, NULL);
    const double *C = eom_result_matrix(r, EOM_C, &nout, NULL);
    double dA = 0, dE = 0, dP = 0, dC = 0;
    for (int c = 0; c < ns; c++)
        for (int i = 0; i < ns; i++) {
            double a = 0, e = i == c && i < n;
            if (i < n && c == n + i)
                a = 1;
            if (i >= n && i < 2 * n && c == 2 * n) /* the torque on the last link */
                a = link[i - n] == n - 1 ? -1 : 0;
            if (i == 2 * n && c == 2 * n) /* the input state's row: 0 = u - x_u */
                a = -1;
            if (i >= n && i < 2 * n && c < n) {
                int li = link[i - n], lc = link[c];
                a = li == lc ? -(li == n - 1 ? 1 : 2) * STIFF : abs(li - lc) == 1 ? STIFF : 0;
            }
            if (i >= n && i < 2 * n && c >= n && c < 2 * n) {
                int li = link[i - n], lc = link[c - n];
                for (int b = 0; b < n; b++)
                    e += MASS * dz(b, li) * dz(b, lc);
                e += li == lc ? MASS * L_LINK * L_LINK / 12 : 0;
            }
            dA = fmax(dA, fabs(A[i + (size_t)c * ns] - a));
            dE = fmax(dE, fabs(E[i + (size_t)c * ns] - e));
        }
    for (int c = 0; c < ns; c++)
        for (int row = 0; row < n6; row++) {
            int b = row / 6, axis = row % 6;
            double p = c >= n ? 0 : axis == 2 ? dz(b, link[c]) : axis == 4 ? b == link[c] : 0;
            dP = fmax(dP, fabs(Phi[row + (size_t)c * n6] - p));
        }
    for (int c = 0; io && c < ns; c++) {
        double tip = c < n ? -dz(n - 1, link[c]) : 0;
        double rate = c >= n && c < 2 * n ? -dz(n / 2, link[c - n]) : 0;
        dC = fmax(dC, fmax(fabs(C[(size_t)c * nout] - tip), fabs(C[1 + (size_t)c * nout] - rate)));
    }
    err[0] = dA / max_abs(ns, ns, A);
    err[1] = dE / max_abs(ns, ns, E);
    err[2] = dP / max_abs(n6, ns, Phi);
    err[3] = io ? dC / max_abs(nout, ns, C) : 0;
}

/* An item's ends: (x, 0, 0) and (x, 0.1 l, 0), a line along y. */
static void y_line(double x, double *location1, double *location2)
{
    location1[0] = location2[0] = x;
    location1[1] = location1[2] = location2[2] = 0;
    location2[1] = 0.1 * L_LINK;
}

/* The torque on the last link (twist about y against the ground) and the
 * two sensors (z of a link's centre against the ground). */
static void add_io(eom_system *s, int n)
{
    char last[32], mid[32];
    snprintf(last, sizeof last, "link%d", n - 1);
    snprintf(mid, sizeof mid, "link%d", n / 2);
    eom_actuator_desc a;
    eom_actuator_init(&a);
    a.name = "torque";
    a.body1 = last;
    a.body2 = "ground";
    a.twist = 1;
    y_line((n - 1) * L_LINK, a.location1, a.location2);
    CHECK(eom_add_actuator(s, &a) == EOM_OK);
    const char *body[2] = {last, mid};
    int link[2] = {n - 1, n / 2};
    for (int k = 0; k < 2; k++) {
        eom_sensor_desc z;
        eom_sensor_init(&z);
        z.name = k ? "rate" : "tip";
        z.body1 = body[k];
        z.body2 = "ground";
        z.order = k ? 2 : 1;
        z.location1[0] = z.location2[0] = (link[k] + 0.5) * L_LINK;
        z.location1[1] = z.location2[1] = z.location1[2] = 0;
        z.location2[2] = 0.1 * L_LINK;
        CHECK(eom_add_sensor(s, &z) == EOM_OK);
    }
}

static int same(const eom_result *a, const eom_result *b, eom_matrix which)
{
    int m, n;
    const double *x = eom_result_matrix(a, which, &m, &n), *y = eom_result_matrix(b, which, NULL,
                                                                                   NULL);
    return memcmp(x, y, sizeof *x * (size_t)m * n) == 0;
}

static void check_chain(int n, int io)
{
    eom_system *s = chain_build(n, L_LINK, MASS, STIFF);
    if (io)
        add_io(s, n);
    eom_result *r = NULL, *again = NULL;
    int used = 0;
    CHECK(eomi_linearise_used(s, EOMI_PATH_AUTO, &r, &used) == EOM_OK);
    CHECK(eom_linearise(s, &again) == EOM_OK);
    CHECK_MSG(used && eomi_result_partitioned(r), "chain_%d: not on the partitioning's route", n);
    int *link = malloc(sizeof *link * (size_t)n);
    CHECK_MSG(r && eom_result_dimension(r, EOM_DIM_STATES) == 2 * n + io && links(r, n, link),
              "chain_%d: the states are not the link rotations and their rates", n);
    double err[4];
    errors(r, n, link, io, err);
    printf("chain_%d%s: |A - closed form| %.2g, |E - ...| %.2g, |Phi - ...| %.2g, |C - ...| %.2g "
           "of their largest\n",
           n, io ? " with I/O" : "", err[0], err[1], err[2], err[3]);
    CHECK_MSG(err[0] <= RTOL && err[1] <= RTOL && err[2] <= RTOL && err[3] <= RTOL,
              "chain_%d: A %.3g, E %.3g, Phi %.3g, C %.3g above %g", n, err[0], err[1], err[2],
              err[3], RTOL);
    /* N_P(D, :) by the sparse QR of J_D (the coordinate partitioning of J
     * proper): on this chain J's entries are 1 and l / 2 = 1/4, the solve
     * is exact, and so are Phi' and M' (4 eps of their largest entry
     * covers the order of the sums of m l^2 / 12 here and there); the
     * product N1(D, :) T^-1 of before left 2.6e-15 (chain_24) to 1.4e-14
     * (chain_160) of E's largest entry and 1.8e-15 to 8.6e-15 of Phi's */
    CHECK_MSG(err[1] <= EXACT && err[2] <= EXACT, "chain_%d: E %.3g, Phi %.3g above %g", n,
              err[1], err[2], EXACT);
    /* the kept factorisation and picks: the same bits */
    CHECK(eom_linearise_into(s, again) == EOM_OK && eom_linearise_into(s, again) == EOM_OK);
    CHECK_MSG(same(r, again, EOM_A) && same(r, again, EOM_E) && same(r, again, EOM_PHI) &&
                  same(r, again, EOM_C) && eomi_result_partitioned(again),
              "chain_%d: the reused result differs from the fresh one", n);
    free(link);
    eom_result_free(r);
    eom_result_free(again);
    eom_system_free(s);
}

/* A spring from (x, 0, 0) on body1 to (x, 0, dz) on body2 (along z). */
static void add_spring(eom_system *s, const char *name, int link1, int link2, double x, double dz,
                       double stiff, double damp, double inertia)
{
    char b1[32], b2[32];
    snprintf(b1, sizeof b1, "link%d", link1);
    snprintf(b2, sizeof b2, link2 < 0 ? "ground" : "link%d", link2);
    eom_spring_desc d;
    eom_spring_init(&d);
    d.name = name;
    d.body1 = b1;
    d.body2 = b2;
    d.location1[0] = d.location2[0] = x;
    d.location1[1] = d.location1[2] = d.location2[1] = 0;
    d.location2[2] = dz;
    d.stiffness = stiff;
    d.damping = damp;
    d.inertia = inertia;
    CHECK(eom_add_spring(s, &d) == EOM_OK);
}

/* perm[i] (ns) = the state of b named as a's state i; 1 when b's states
 * are a's in some order.  The structured storage's N1 is weighted when the
 * model's length is not 1 (docs/method.md "Weighted null space"), not
 * orthonormal as the dense one's, and the physical picks' QR on its rows
 * may take the same motions in another order (docs/reliability.md finding
 * 23): the change of states is then the same up to that permutation, of
 * A's and E's rows and columns and of Phi's columns. */
static int state_perm(const eom_result *a, const eom_result *b, int *perm)
{
    int ns = eom_result_dimension(a, EOM_DIM_STATES);
    if (ns != eom_result_dimension(b, EOM_DIM_STATES))
        return 0;
    for (int i = 0; i < ns; i++) {
        perm[i] = -1;
        for (int j = 0; j < ns && perm[i] < 0; j++)
            if (strcmp(eom_result_state_name(a, i), eom_result_state_name(b, j)) == 0)
                perm[i] = j;
        if (perm[i] < 0)
            return 0;
    }
    return 1;
}

/* Row or column i of a state-space matrix of a's in b's order: the states
 * by perm, the rows after them (if any) as they are. */
static int permuted(const int *perm, int ns, int i)
{
    return i < ns ? perm[i] : i;
}

/* The largest |X - Y P| over X's largest entry, P the states' permutation
 * perm from b to a (Phi: its columns only). */
static double rel_diff(const eom_result *a, const eom_result *b, eom_matrix which,
                       const int *perm)
{
    int m, n, mb, nb, ns = eom_result_dimension(a, EOM_DIM_STATES);
    const double *x = eom_result_matrix(a, which, &m, &n);
    const double *y = eom_result_matrix(b, which, &mb, &nb);
    if (m != mb || n != nb)
        return INFINITY;
    double d = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++) {
            int pi = which == EOM_PHI ? i : permuted(perm, ns, i);
            d = fmax(d, fabs(x[pi + (size_t)permuted(perm, ns, j) * m] - y[i + (size_t)j * m]));
        }
    return d / max_abs(m, n, x);
}

/* s on the structured path (taking the partitioning's route or not, as
 * route says) against the dense path: the same state names (in an order
 * of their own: state_perm), A, E and Phi to 1e-12 of each one's largest
 * entry. */
static void against_dense(eom_system *s, const char *what, int route)
{
    eom_result *sp = NULL, *de = NULL;
    int used = 0;
    CHECK(eomi_linearise_used(s, EOMI_PATH_SPARSE, &sp, &used) == EOM_OK && used);
    CHECK(eomi_linearise_path(s, EOMI_PATH_DENSE, &de) == EOM_OK);
    if (!sp || !de)
        return;
    CHECK_MSG(eomi_result_partitioned(sp) == route, "%s: the route %s", what,
              route ? "not taken" : "taken");
    int ns = eom_result_dimension(sp, EOM_DIM_STATES), ordered = 1;
    int *perm = malloc(sizeof *perm * ((size_t)ns + 1)), names = perm && state_perm(sp, de, perm);
    for (int i = 0; i < ns && names; i++)
        ordered &= perm[i] == i;
    double dA = names ? rel_diff(de, sp, EOM_A, perm) : INFINITY,
           dE = names ? rel_diff(de, sp, EOM_E, perm) : INFINITY,
           dP = names ? rel_diff(de, sp, EOM_PHI, perm) : INFINITY;
    free(perm);
    printf("%s: against the dense path |A| %.2g, |E| %.2g, |Phi| %.2g of their largest (states "
           "%s)\n",
           what, dA, dE, dP, ordered ? "in the same order" : "in another order");
    CHECK_MSG(names && dA <= 1e-12 && dE <= 1e-12 && dP <= 1e-12,
              "%s: names %d, A %.3g, E %.3g, Phi %.3g", what, names, dA, dE, dP);
    eom_result_free(sp);
    eom_result_free(de);
}

static void variants(int n)
{
    eom_system *s = chain_build(n, L_LINK, MASS, STIFF);
    /* on link 3 at 3.5 l (its centre) to a point of link 4 (0.5 l from
     * its centre): M couples z_3, z_4 and ry_4 */
    add_spring(s, "inerter", 3, 4, 3.5 * L_LINK, 0.1 * L_LINK, 0, 0, 0.3 * MASS);
    against_dense(s, "inertance", 1);
    eom_system_free(s);
    s = chain_build(n, L_LINK, MASS, STIFF);
    for (int i = 2; i < n; i += 7) { /* at link centres: K and C live on a few z rows */
        char name[32];
        snprintf(name, sizeof name, "support%d", i);
        add_spring(s, name, i, -1, (i + 0.5) * L_LINK, 0.1 * L_LINK, 50 * STIFF, 3.0, 0);
    }
    against_dense(s, "springs and dampers", 1);
    eom_system_free(s);
    s = chain_build(n, L_LINK, MASS, STIFF);
    char mid[32];
    snprintf(mid, sizeof mid, "link%d", n / 2);
    eom_coordinate_desc c;
    eom_coordinate_init(&c);
    c.name = "th_mid";
    c.body1 = mid;
    c.body2 = "ground";
    y_line((n / 2 + 0.5) * L_LINK, c.location1, c.location2);
    c.twist = 1; /* the link's rotation: a pick without ties (a vertical stretch
                  * leaves a tie between links that the two paths break apart) */
    CHECK(eom_add_coordinate(s, &c) == EOM_OK);
    against_dense(s, "coordinate item", 0);
    eom_system_free(s);
}

/* The result's finiteness scan skips A, E and Phi when the change of
 * states found the entries it formed finite (coordinates.c formed_finite,
 * coordinates_sparse.c basis; docs/performance.md "chain_160's fresh
 * physical call (issue 20, round nine)").  Masses of 1e304 with springs of
 * 1e300 on chain_30 leave 1800 entries of A not finite after the change
 * of states (the assembly's A and E were finite): the call must fail,
 * fresh and into a result (it returned them when formed_finite did not
 * look, tried). */
static void overflow(int n)
{
    eom_system *s = chain_build(n, L_LINK, 1e304, 1e300), *ok = chain_build(n, L_LINK, MASS, STIFF);
    eom_result *r = NULL, *into = NULL;
    int st = eom_linearise(s, &r);
    CHECK(eom_linearise(ok, &into) == EOM_OK);
    int st_into = eom_linearise_into(s, into);
    CHECK_MSG(st == EOM_ERR_NUMERICAL && !r && st_into == EOM_ERR_NUMERICAL,
              "chain_%d, masses 1e304: %d, %d where A overflows", n, st, st_into);
    eom_result_free(r);
    eom_result_free(into);
    eom_system_free(ok);
    eom_system_free(s);
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* 1 when a and b name their states alike (order too when ordered), else 0. */
static int same_states(const eom_result *a, const eom_result *b, int ordered)
{
    int n = eom_result_dimension(a, EOM_DIM_STATES), same = 1;
    if (n != eom_result_dimension(b, EOM_DIM_STATES))
        return 0;
    const char **na = malloc(sizeof *na * (size_t)n), **nb = malloc(sizeof *nb * (size_t)n);
    for (int i = 0; i < n; i++) {
        na[i] = eom_result_state_name(a, i);
        nb[i] = eom_result_state_name(b, i);
    }
    if (!ordered) {
        qsort(na, (size_t)n, sizeof *na, by_name);
        qsort(nb, (size_t)n, sizeof *nb, by_name);
    }
    for (int i = 0; i < n && same; i++)
        same = strcmp(na[i], nb[i]) == 0;
    free(na);
    free(nb);
    return same;
}

/* Above 128 degrees of freedom the picks' QR runs on the candidates at
 * least as long as the k-th longest, when none left out can be a pivot
 * (coordinates.c pick_pivoted; docs/method.md "Physical coordinates"):
 * against the QR of all candidates (pick_all, the code before), the same
 * states on chain_160, chain_200 and chain_300.  Their order breaks exact
 * ties (mirror pairs of link rotations) by round-off: with one OpenBLAS
 * thread (set here through dlsym, as src/cli/common.c does) chain_160 and
 * chain_200 keep the order and every bit of A, E, Phi, C; chain_300's
 * order differs (before this QR it already differed between one and two
 * threads). */
static void cut_against_all(void)
{
    void (*threads)(int) = (void (*)(int))dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (threads)
        threads(1);
    /* the last: mass centres at 0.3 of the links' middles, so that the
     * translations weigh more (the model's length is 0.3 of the chain's)
     * and the 160th longest candidate and the next are within a factor 2:
     * the QR of all decides (the cut's QR alone picks other states: this
     * check fails when its picks are kept regardless) */
    const int chains[] = {160, 200, 300, 160};
    for (int i = 0; i < 4; i++) {
        int n = chains[i];
        eom_system *s = chain_build_centres(n, L_LINK, MASS, STIFF, i < 3 ? 1.0 : 0.3);
        eom_result *cut = NULL, *all = NULL;
        CHECK(eom_linearise(s, &cut) == EOM_OK);
        s->pick_all = 1;
        CHECK(eom_linearise(s, &all) == EOM_OK);
        CHECK_MSG(cut && all && same_states(cut, all, 0), "chain_%d: the cut QR picks other states",
                  n);
        if (cut && all && threads && (n <= 200 || i == 3))
            CHECK_MSG(same_states(cut, all, 1) && same(cut, all, EOM_A) && same(cut, all, EOM_E) &&
                          same(cut, all, EOM_PHI) && same(cut, all, EOM_C),
                      "chain_%d: the cut QR's order or bits differ from the QR of all's", n);
        if (cut && all)
            printf("chain_%d%s: the picks' QR on the longest candidates: the same states as the "
                   "QR of all, %s order\n",
                   n, i == 3 ? " (centres at 0.3)" : "",
                   same_states(cut, all, 1) ? "in the same" : "in another");
        eom_result_free(cut);
        eom_result_free(all);
        eom_system_free(s);
    }
}

/* Masses and springs of 1e155 (and 1e-155): the round-off tests of the
 * change of states compare each product's entries with the norms of its
 * factors' rows and columns, which as plain sums of squares overflowed
 * past 1e154 (underflowed below 1e-154): every entry then passed for
 * round-off, and M' and K' came out as zeros with EOM_OK, on both paths.
 * Scaling M and K by s scales the dynamic rows of E and A (n .. 2n - 1)
 * by s and leaves the rest and Phi: against the unit chain to 1e-13 of
 * each matrix's largest entry, with the same states. */
static void scaled(int n, double s, eomi_path path)
{
    eom_system *big = chain_build(n, L_LINK, s * MASS, s * STIFF);
    eom_system *unit = chain_build(n, L_LINK, MASS, STIFF);
    eom_result *rb = NULL, *ru = NULL;
    CHECK(eomi_linearise_path(big, path, &rb) == EOM_OK);
    CHECK(eomi_linearise_path(unit, path, &ru) == EOM_OK);
    /* the same states, in an order of their own (state_perm: the big
     * chain's preload solve falls back on the dense path) */
    int ns = rb ? eom_result_dimension(rb, EOM_DIM_STATES) : 0;
    int *perm = malloc(sizeof *perm * ((size_t)ns + 1)), names = perm && ru && state_perm(rb, ru, perm);
    double err[3] = {0, 0, 0};
    const eom_matrix which[3] = {EOM_A, EOM_E, EOM_PHI};
    for (int w = 0; w < 3 && names; w++) {
        int m, c;
        const double *x = eom_result_matrix(rb, which[w], &m, &c);
        const double *y = eom_result_matrix(ru, which[w], NULL, NULL);
        double d = 0;
        for (int j = 0; j < c; j++)
            for (int i = 0; i < m; i++) {
                double f = which[w] != EOM_PHI && i >= n && i < 2 * n ? s : 1.0;
                int pi = which[w] == EOM_PHI ? i : permuted(perm, ns, i);
                d = fmax(d, fabs(x[i + (size_t)j * m] / f - y[pi + (size_t)permuted(perm, ns, j) * m]));
            }
        err[w] = d / max_abs(m, c, y);
    }
    CHECK_MSG(names && err[0] <= RTOL && err[1] <= RTOL && err[2] <= RTOL,
              "chain_%d, masses and springs %g (%s path): names %d, A %.3g, E %.3g, Phi %.3g", n,
              s, path == EOMI_PATH_DENSE ? "dense" : "structured", names, err[0], err[1], err[2]);
    free(perm);
    eom_result_free(rb);
    eom_result_free(ru);
    eom_system_free(big);
    eom_system_free(unit);
}

/* la_regular_scaled (the verdict of the route without T^-1) against
 * la_inverse_scaled's on Hilbert matrices (1-norm condition about 3.4e10
 * at 8, 3.5e13 at 10, 4e18 at 13, against 1 / (n eps) = 5.6e14 .. 3.5e14),
 * their rows scaled by 3 * 2^600 and 2^-600 (the verdict is the unit
 * one's), and a singular matrix. */
static void regular_verdict(void)
{
    const eomi_allocator *al = eomi_default_allocator();
    const int sizes[] = {8, 10, 13};
    const int want[] = {EOM_OK, EOM_OK, EOM_ERR_NUMERICAL};
    double H[13 * 13], inv[13 * 13];
    for (int k = 0; k < 3; k++)
        for (int scaled = 0; scaled < 2; scaled++) {
            int n = sizes[k];
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++)
                    H[i + j * n] = (scaled ? (i % 2 ? 3 * 0x1p600 : 0x1p-600) : 1.0) / (i + j + 1);
            int got = la_regular_scaled(al, n, H, n);
            CHECK_MSG(got == want[k] && got == la_inverse_scaled(al, n, H, n, inv, n),
                      "Hilbert %d%s: la_regular_scaled %d, la_inverse_scaled's verdict differs or "
                      "is not %d",
                      n, scaled ? " (rows scaled)" : "", got, want[k]);
        }
    double singular[4] = {1.0, 2.0, 2.0, 4.0};
    CHECK(la_regular_scaled(al, 2, singular, 2) == EOM_ERR_NUMERICAL);
}

/* One result refilled by a chain without inputs and outputs (no T^-1:
 * the kept N_P(D, :) of kind 2) and by the same chain with a torque and
 * sensors (the full route, kind 1), in turn: the same J, so the kept
 * factorisation and picks serve both, and each refill must give the bits
 * of that system's fresh result. */
static void alternating_routes(int n)
{
    eom_system *s[2] = {chain_build(n, L_LINK, MASS, STIFF), chain_build(n, L_LINK, MASS, STIFF)};
    add_io(s[1], n);
    eom_result *fresh[2] = {NULL, NULL}, *r = NULL;
    for (int k = 0; k < 2; k++)
        CHECK(eom_linearise(s[k], &fresh[k]) == EOM_OK);
    CHECK(eom_linearise(s[0], &r) == EOM_OK);
    for (int call = 0; call < 6 && r && fresh[0] && fresh[1]; call++) {
        int k = call == 0 || call == 3 || call == 4; /* with I/O, then without twice, ... */
        CHECK(eom_linearise_into(s[k], r) == EOM_OK);
        CHECK_MSG(same(r, fresh[k], EOM_A) && same(r, fresh[k], EOM_E) &&
                      same(r, fresh[k], EOM_PHI) && same(r, fresh[k], EOM_C) &&
                      eomi_result_partitioned(r),
                  "chain_%d, call %d (%s): the refilled result differs from the fresh one", n,
                  call, k ? "with I/O" : "without");
    }
    for (int k = 0; k < 2; k++) {
        eom_result_free(fresh[k]);
        eom_system_free(s[k]);
    }
    eom_result_free(r);
}

int main(void)
{
    regular_verdict();
    for (int p = 0; p < 2; p++) {
        scaled(30, 1e155, p ? EOMI_PATH_DENSE : EOMI_PATH_AUTO);
        scaled(30, 1e-155, p ? EOMI_PATH_DENSE : EOMI_PATH_AUTO);
        scaled(30, 1e300, p ? EOMI_PATH_DENSE : EOMI_PATH_AUTO);
    }
    /* 24 bodies and more take the structured path (EOMI_SPARSE_MIN_BODIES) */
    const int chains[] = {24, 30, 100, 160};
    for (int i = 0; i < 4; i++)
        for (int io = 0; io < 2; io++)
            check_chain(chains[i], io);
    alternating_routes(30);
    variants(30);
    overflow(30);
    cut_against_all();
    return test_summary("perf_partition");
}
