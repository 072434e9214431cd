/* One model in other length units and in another frame: the verdicts and
 * the numbers must depend on neither.
 * - The benchmark bicycle turned by a rotation R (every position,
 *   direction, velocity, g and the inertia tensors: R I R^T, with products
 *   of inertia), in both states: 6 eigenvalues within 1e-12 of the largest
 *   of those unturned (measured 3e-15 .. 1e-14), in metres and in mm, and
 *   in fm (1e15) within 1e-11 (measured 1.4e-12 in physical states, as the
 *   unturned bicycle's own distance from metres; refused on the old code,
 *   the rank of J D: docs/reliability.md finding 18).
 * - The benchmark bicycle with its lengths in units of 1/L metres
 *   (tests/core/bicycle_model.h: lengths, velocities and g times L,
 *   moments of inertia times L^2), on the dense path, in both states, has
 *   7 states and the eigenvalues of L = 1, to 1e-11 of the largest, for L
 *   from 1e-3 to 1e15 and at 1e100, the double zero too (at 1e-5 1e-9,
 *   and 1e-8 for the zero pair of orthonormal states: the weights are not
 *   taken below 1).  L = 1e8 and 1e10 were refused as degenerate
 *   (docs/reliability.md finding 14: the nonholonomic rank floor, bounded
 *   on the weighted constraint factor, was compared with J_nh N1, whose
 *   rows R^-1 shrinks by up to the weight); then from 1e8 on the roots
 *   were up to 3e-6 and the zero pair 2.7e-4 of the largest off (finding
 *   18: N1's orthonormalisation), and 1e15 and 1e100 were refused, "not in
 *   equilibrium" (finding 18: J D's force and moment rows in two units).
 * - A compound pendulum on a hinge at lengths of 1, 1e12, 1e15 and 1e100
 *   (masses 1e-30), both states: the closed form's +-i sqrt(m g l / (I +
 *   m l^2)); refused from 1e15 on the old code (the rank of J D).
 * - A block on a spring, lengths of 1e155 and 1e300 (orthonormal states):
 *   the spring's length was infinite (its ends' sum of squares
 *   overflowed), and so "zero", an error (at 1e-155 and 1e-300 the sum
 *   underflowed to 0: zero again); now its roots are the closed form's
 *   +-i sqrt(k/m) (and in physical states for lengths from 1e-8 to 1e8).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "bicycle_model.h"
#include "eom/eom_analysis.h"
#include "match_util.h"
#include "phys_util.h"

/* The eigenvalues (re, im pairs: *n of them, malloc'd) of s, or NULL. */
static double *eigenvalues(eom_system *s, const char *name, int *n)
{
    eom_result *r = NULL;
    eom_analysis *a = NULL;
    double *lambda = NULL;
    *n = 0;
    int st = eom_linearise(s, &r);
    CHECK_MSG(st == EOM_OK, "%s: %s", name, eom_errmsg(s));
    if (!st) {
        CHECK_MSG(eom_result_dimension(r, EOM_DIM_STATES) == 7 || !strstr(name, "bicycle"),
                  "%s: %d states, 7 in metres", name, eom_result_dimension(r, EOM_DIM_STATES));
        CHECK_STATUS(eom_analyse_result(r, NULL, &a), EOM_OK);
    }
    if (a && (lambda = malloc(2 * sizeof *lambda * ((size_t)eom_analysis_eigen_count(a) + 1)))) {
        *n = eom_analysis_eigen_count(a);
        memcpy(lambda, eom_analysis_eigenvalues(a), 2 * sizeof *lambda * (size_t)*n);
    }
    eom_analysis_free(a);
    eom_result_free(r);
    return lambda;
}

/* Each root of lambda (n) within tol of the largest of ref's nearest one,
 * skipping the roots of ref of modulus below skip_below of the largest. */
static void compare_roots(const char *name, int n, const double *lambda, int nref,
                          const double *ref, double tol, double skip_below)
{
    CHECK_MSG(n == nref, "%s: %d eigenvalues, %d in metres", name, n, nref);
    double big = 0, dist[16];
    for (int i = 0; i < nref; i++)
        big = fmax(big, hypot(ref[2 * i], ref[2 * i + 1]));
    if (n != nref || n > 16 || test_match_nearest(n, ref, lambda, dist, NULL))
        return;
    for (int i = 0; i < n; i++)
        if (hypot(ref[2 * i], ref[2 * i + 1]) >= skip_below * big)
            CHECK_MSG(dist[i] <= tol * big, "%s: root %.15g%+.15gi off by %.3g of the largest",
                      name, ref[2 * i], ref[2 * i + 1], dist[i] / big);
}

/* R = Rz(a) Ry(b) Rx(c), column-major. */
static void rotation(double a, double b, double c, double R[9])
{
    const double Rz[9] = {cos(a), sin(a), 0, -sin(a), cos(a), 0, 0, 0, 1};
    const double Ry[9] = {cos(b), 0, -sin(b), 0, 1, 0, sin(b), 0, cos(b)};
    const double Rx[9] = {1, 0, 0, 0, cos(c), sin(c), 0, -sin(c), cos(c)};
    double T[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            T[i + 3 * j] = R[i + 3 * j] = 0;
            for (int k = 0; k < 3; k++)
                T[i + 3 * j] += Rz[i + 3 * k] * Ry[k + 3 * j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                R[i + 3 * j] += T[i + 3 * k] * Rx[k + 3 * j];
}

static void bicycle_turned(void)
{
    const double angles[][3] = {{1.0, 0, 0}, {0.5, 0.3, 0.2}, {-2.0, 1.1, -0.7}};
    for (int c = 0; c < 2; c++)
        for (int u = 0; u < 3; u++) {
            double L = u == 2 ? 1e15 : u ? 1e3 : 1.0;
            int coords = c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL, nref = 0;
            eom_system *s = bicycle_build_units(5.0, (bicycle_units){L, 1.0, NULL});
            eom_system_set_coordinates(s, coords);
            double *ref = eigenvalues(s, "bicycle unturned", &nref);
            eom_system_free(s);
            for (int k = 0; ref && k < (int)(sizeof angles / sizeof *angles); k++) {
                double R[9];
                char name[96];
                rotation(angles[k][0], angles[k][1], angles[k][2], R);
                snprintf(name, sizeof name, "bicycle turned by (%g, %g, %g)%s%s", angles[k][0],
                         angles[k][1], angles[k][2], u == 2 ? " in fm" : u ? " in mm" : "",
                         c ? " (orthonormal)" : "");
                s = bicycle_build_units(5.0, (bicycle_units){L, 1.0, R});
                eom_system_set_coordinates(s, coords);
                int n = 0;
                double *lambda = eigenvalues(s, name, &n);
                if (lambda)
                    compare_roots(name, n, lambda, nref, ref, u == 2 ? 1e-11 : 1e-12, 0.0);
                free(lambda);
                eom_system_free(s);
            }
            free(ref);
        }
}

/* Tolerance of the bicycle's roots at length unit L, relative to the
 * largest: 1e-11 from 1e-3 on (measured up to 1.3e-12 in physical states,
 * at 1e15, and 3.3e-14 in orthonormal ones; on the old code 5.8e-10 at 1e8
 * and 1.3e-4 for the zero pair at 1e12: the Householder Q of N1's
 * orthonormalisation erred by eps in its rotation rows, 1/L of its
 * translation rows); at 1e-5 1e-9 (measured 3.5e-10),
 * and 1e-8 for the zero pair of orthonormal states (measured 8.1e-9): the
 * weights are not taken below 1. */
static double units_tolerance(double L, int coordinates)
{
    if (L >= 1e-3)
        return 1e-11;
    return coordinates == EOM_COORDINATES_ORTHONORMAL ? 1e-8 : 1e-9;
}

static void bicycle_units_sweep(int coordinates)
{
    int nref = 0;
    eom_system *s = bicycle_build_units(5.0, (bicycle_units){1.0, 1.0, NULL});
    eom_system_set_coordinates(s, coordinates);
    double *ref = eigenvalues(s, "bicycle in metres", &nref);
    eom_system_free(s);
    const double L[] = {1e-5, 1e-3, 1e3, 1e6, 1e7, 1e8, 1e10, 1e12, 1e13, 1e15, 1e100};
    for (int k = 0; ref && k < (int)(sizeof L / sizeof *L); k++) {
        char name[64];
        snprintf(name, sizeof name, "bicycle, lengths times %g%s", L[k],
                 coordinates == EOM_COORDINATES_ORTHONORMAL ? " (orthonormal)" : "");
        int n = 0;
        s = bicycle_build_units(5.0, (bicycle_units){L[k], 1.0, NULL});
        eom_system_set_coordinates(s, coordinates);
        double *lambda = eigenvalues(s, name, &n);
        if (lambda)
            compare_roots(name, n, lambda, nref, ref, units_tolerance(L[k], coordinates), 0.0);
        free(lambda);
        eom_system_free(s);
    }
    free(ref);
}

/* s (freed here) has the roots +-i omega, to 1e-12 of omega. */
static void check_pair(eom_system *s, const char *name, double omega)
{
    int n = 0;
    double *lambda = eigenvalues(s, name, &n);
    int pairs = 0;
    for (int i = 0; lambda && i < n; i++)
        pairs += fabs(lambda[2 * i]) <= 1e-12 * omega &&
                 fabs(fabs(lambda[2 * i + 1]) - omega) <= 1e-12 * omega;
    CHECK_MSG(lambda && pairs == 2, "%s: %d of the roots +-i %.17g among %d", name, pairs, omega,
              n);
    free(lambda);
    eom_system_free(s);
}

/* A block of mass m held in x and y at its mass centre (rotations free),
 * on a spring of stiffness k along z from the ground, lengths in units of
 * 1/L metres (the block at z = L, the spring from 0 to 2 L). */
static void block_units(double L, int coordinates)
{
    const double m = 2.0, k = 50.0;
    char name[64];
    snprintf(name, sizeof name, "block, lengths times %g%s", L,
             coordinates == EOM_COORDINATES_ORTHONORMAL ? " (orthonormal)" : "");
    eom_system *s = eom_system_create("block on a spring");
    eom_system_set_coordinates(s, coordinates);
    p_body(s, "block", m, 0, 0, L, 1, 1, 1);
    p_rigid(s, "guide", "block", "ground", 0, 0, L, 2, 0, 0, 0, 1);
    const double l1[3] = {0, 0, L}, l2[3] = {0, 0, 0};
    p_spring(s, "spring", "block", l1, "ground", l2, k, 0, 0);
    check_pair(s, name, sqrt(k / m));
}

/* A compound pendulum on a hinge (a rigid point at the origin: 3 forces,
 * 2 moments about y), its mass centre l below it, under gravity, in units
 * of 1/L metres and 1/mu kg: +-i sqrt(m g l / (I + m l^2)) in any units.
 * J's force rows hold entries of size L after the column weight, its
 * moment rows of size 1: at L = 1e15 J D's pivots were 14 near 1e15 and 6
 * near 1 against a rank tolerance of 5.5 ("not in equilibrium"). */
static void hinge_units(double L, double mu, int coordinates)
{
    const double m = 2.0, l = 0.5, iyy = 0.1, g = 9.81;
    char name[80];
    snprintf(name, sizeof name, "pendulum, lengths times %g, masses times %g%s", L, mu,
             coordinates == EOM_COORDINATES_ORTHONORMAL ? " (orthonormal)" : "");
    eom_system *s = eom_system_create("compound pendulum");
    eom_system_set_coordinates(s, coordinates);
    const double inertia = iyy * mu * L * L;
    p_body(s, "bob", m * mu, 0, 0, l * L, inertia, inertia, inertia);
    p_weight(s, "bob", 0, 0, g * L);
    p_rigid(s, "hinge", "bob", "ground", 0, 0, 0, 3, 2, 0, 1, 0);
    check_pair(s, name, sqrt(m * g * l / (iyy + m * l * l)));
}

/* Beyond 1e10 the picks do not see the block's translation: an error
 * that says what failed and what to do (it said "a linear-algebra routine
 * failed choosing the coordinates"). */
static void block_refused(double L)
{
    eom_system *s = eom_system_create("block on a spring");
    p_body(s, "block", 2.0, 0, 0, L, 1, 1, 1);
    p_rigid(s, "guide", "block", "ground", 0, 0, L, 2, 0, 0, 0, 1);
    const double l1[3] = {0, 0, L}, l2[3] = {0, 0, 0};
    p_spring(s, "spring", "block", l1, "ground", l2, 50.0, 0, 0);
    eom_result *r = NULL;
    CHECK_STATUS(eom_linearise(s, &r), EOM_ERR_NUMERICAL);
    CHECK_CONTAINS(eom_errmsg(s), "the physical coordinates could not be chosen: 3 of the 4");
    CHECK_CONTAINS(eom_errmsg(s), "EOM_COORDINATES_ORTHONORMAL");
    eom_result_free(r);
    eom_system_free(s);
}

int main(void)
{
    bicycle_turned();
    bicycle_units_sweep(EOM_COORDINATES_PHYSICAL);
    bicycle_units_sweep(EOM_COORDINATES_ORTHONORMAL);
    /* physical states: up to 1e8 (docs/reliability.md "Observed, not
     * fixed": the picks' weighted lengths of a free body's translation) */
    const double L[] = {1.0, 1e6, 1e8, 1e-6, 1e-8}, far[] = {1e155, 1e-155, 1e300, 1e-300};
    for (int k = 0; k < (int)(sizeof L / sizeof *L); k++)
        block_units(L[k], EOM_COORDINATES_PHYSICAL);
    for (int k = 0; k < (int)(sizeof far / sizeof *far); k++)
        block_units(far[k], EOM_COORDINATES_ORTHONORMAL);
    block_refused(1e12);
    const double hinge[][2] = {{1.0, 1.0}, {1e12, 1.0}, {1e15, 1.0}, {1e100, 1e-30}};
    for (int k = 0; k < (int)(sizeof hinge / sizeof *hinge); k++)
        for (int c = 0; c < 2; c++)
            hinge_units(hinge[k][0], hinge[k][1],
                        c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL);
    return test_summary("core_invariance");
}
