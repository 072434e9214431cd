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
    a.location1[0] = a.location2[0] = (n - 1) * L_LINK;
    a.location1[1] = a.location1[2] = a.location2[2] = 0;
    a.location2[1] = 0.1 * L_LINK;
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
    CHECK(eom_linearise(s, &r) == EOM_OK);
    CHECK(eom_linearise(s, &again) == EOM_OK);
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
        for (int io = 0; io < 2; io++)
            check_chain(chains[i], io);
    return test_summary("perf_partition");
}
