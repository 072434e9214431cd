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
 * E = [I 0; 0 M'], A = [0 I; -K' 0].  Each within 1e-13 of the matrix's
 * largest entry, fresh and after two eom_linearise_into (the kept
 * picks), the reused results bit-identical to the fresh ones.  The dense
 * products T^-T (N1^T K N1) T^-1 this route replaced left K' 1.1e-12 of
 * its largest entry off on chain_100 and 2.2e-12 on chain_160.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chain_model.h"
#include "eom/eom.h"
#include "test_util.h"

#define L_LINK 0.5
#define MASS 1.0
#define STIFF 1000.0
#define RTOL 1e-13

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

/* The largest |X - closed form| of A, E, Phi, relative to each one's
 * largest entry, into err[3]. */
static void errors(const eom_result *r, int n, const int *link, double err[3])
{
    int ns, n6;
    const double *A = eom_result_matrix(r, EOM_A, &ns, NULL);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    const double *Phi = eom_result_matrix(r, EOM_PHI, &n6, NULL);
    double dA = 0, dE = 0, dP = 0;
    for (int c = 0; c < ns; c++)
        for (int i = 0; i < ns; i++) {
            double a = 0, e = i == c && i < n;
            if (i < n && c == n + i)
                a = 1;
            if (i >= n && c < n) {
                int li = link[i - n], lc = link[c];
                a = li == lc ? -(li == n - 1 ? 1 : 2) * STIFF : abs(li - lc) == 1 ? STIFF : 0;
            }
            if (i >= n && c >= n) {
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
    err[0] = dA / max_abs(ns, ns, A);
    err[1] = dE / max_abs(ns, ns, E);
    err[2] = dP / max_abs(n6, ns, Phi);
}

static int same(const eom_result *a, const eom_result *b, eom_matrix which)
{
    int m, n;
    const double *x = eom_result_matrix(a, which, &m, &n), *y = eom_result_matrix(b, which, NULL,
                                                                                   NULL);
    return memcmp(x, y, sizeof *x * (size_t)m * n) == 0;
}

static void check_chain(int n)
{
    eom_system *s = chain_build(n, L_LINK, MASS, STIFF);
    eom_result *r = NULL, *again = NULL;
    CHECK(eom_linearise(s, &r) == EOM_OK);
    CHECK(eom_linearise(s, &again) == EOM_OK);
    int *link = malloc(sizeof *link * (size_t)n);
    CHECK_MSG(r && eom_result_dimension(r, EOM_DIM_STATES) == 2 * n && links(r, n, link),
              "chain_%d: the states are not the link rotations and their rates", n);
    double err[3];
    errors(r, n, link, err);
    printf("chain_%d: |A - closed form| %.2g, |E - ...| %.2g, |Phi - ...| %.2g of their largest\n",
           n, err[0], err[1], err[2]);
    CHECK_MSG(err[0] <= RTOL && err[1] <= RTOL && err[2] <= RTOL,
              "chain_%d: A %.3g, E %.3g, Phi %.3g above %g", n, err[0], err[1], err[2], RTOL);
    /* the kept factorisation and picks: the same bits */
    CHECK(eom_linearise_into(s, again) == EOM_OK && eom_linearise_into(s, again) == EOM_OK);
    CHECK_MSG(same(r, again, EOM_A) && same(r, again, EOM_E) && same(r, again, EOM_PHI) &&
                  same(r, again, EOM_C),
              "chain_%d: the reused result differs from the fresh one", n);
    free(link);
    eom_result_free(r);
    eom_result_free(again);
    eom_system_free(s);
}

int main(void)
{
    /* 24 bodies and more take the structured path (EOMI_SPARSE_MIN_BODIES) */
    const int chains[] = {24, 30, 100, 160};
    for (int i = 0; i < 4; i++)
        check_chain(chains[i]);
    return test_summary("perf_partition");
}
