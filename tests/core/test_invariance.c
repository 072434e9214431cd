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
 * - The bicycle on both sides of the weights' rule (lengths of 2^9 and
 *   2^10 length units: the Householder Q and S = I below, X R^-1 and S
 *   from 2^10), both states, within 1e-13 of metres.
 * - A compound pendulum on a hinge at lengths of 1, 1e12, 1e15 and 1e100
 *   (masses 1e-30), both states: the closed form's +-i sqrt(m g l / (I +
 *   m l^2)); refused from 1e15 on the old code (the rank of J D).
 * - A block on a spring, lengths of 1e155 and 1e300 (orthonormal states):
 *   the spring's length was infinite (its ends' sum of squares
 *   overflowed), and so "zero", an error (at 1e-155 and 1e-300 the sum
 *   underflowed to 0: zero again); now its roots are the closed form's
 *   +-i sqrt(k/m) (and in physical states for lengths from 1e-300 to
 *   1e300: from 1e10 on either way the old picks cut the translation or
 *   the rotations, docs/reliability.md finding 19).
 * - The block beside a pendulum (its bob's translation through a lever
 *   arm, unlike the block's): physical states at 1 and 1e+-10 against the
 *   closed form (1e-10 was refused by the old picks), refused at 1e-50,
 *   where the change of states empties the bob's equation (EOM_OK with
 *   the pendulum's roots at 0 once the picks were fixed).
 * - The block with a body welded to it off its centre: physical states
 *   against orthonormal ones from 1e-5 to 1e12 (1e12 was refused), and
 *   refused at 1e-10, where the picks' QR meets a pivot of 1e-10 of its
 *   own length.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "bicycle_model.h"
#include "chain_model.h"
#include "core/equations.h"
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

/* The bicycle in units of 1/L metres against ref, its nref eigenvalues in
 * metres: each within tol of the largest (what names the check). */
static void bicycle_against_metres(double L, int coordinates, const char *what, int nref,
                                   const double *ref, double tol)
{
    char name[80];
    snprintf(name, sizeof name, "bicycle, lengths times %g%s%s", L, what,
             coordinates == EOM_COORDINATES_ORTHONORMAL ? " (orthonormal)" : "");
    int n = 0;
    eom_system *s = bicycle_build_units(5.0, (bicycle_units){L, 1.0, NULL});
    eom_system_set_coordinates(s, coordinates);
    double *lambda = eigenvalues(s, name, &n);
    if (lambda)
        compare_roots(name, n, lambda, nref, ref, tol, 0.0);
    free(lambda);
    eom_system_free(s);
}

/* The bicycle's eigenvalues in metres (*nref of them, malloc'd), or NULL. */
static double *bicycle_in_metres(int coordinates, int *nref)
{
    eom_system *s = bicycle_build_units(5.0, (bicycle_units){1.0, 1.0, NULL});
    eom_system_set_coordinates(s, coordinates);
    double *ref = eigenvalues(s, "bicycle in metres", nref);
    eom_system_free(s);
    return ref;
}

static void bicycle_units_sweep(int coordinates)
{
    int nref = 0;
    double *ref = bicycle_in_metres(coordinates, &nref);
    const double L[] = {1e-5, 1e-3, 1e3, 1e6, 1e7, 1e8, 1e10, 1e12, 1e13, 1e15, 1e100};
    for (int k = 0; ref && k < (int)(sizeof L / sizeof *L); k++)
        bicycle_against_metres(L[k], coordinates, "", nref, ref,
                               units_tolerance(L[k], coordinates));
    free(ref);
}

/* The two sides of the weights' rule (eomi_null_full, docs/method.md
 * "Weighted null space"): the bicycle's model length is 0.763 of its
 * length unit, so at L = 1300 it rounds to 2^9 (D and the Householder Q
 * of D null(J D), S = I) and at 1400 to 2^10 (S and N1 = X R^-1).  Both
 * states, the zero pair included, within 1e-13 of the largest root in
 * metres on either side (measured 8.6e-15 and 3.2e-14 physical, 7.9e-15
 * and 1.1e-14 orthonormal), so that the cheaper orthonormalisation below
 * 2^10 costs no digits there (its error bound, eps L, is 1.1e-13 at 2^9). */
static void bicycle_rule_sides(int coordinates)
{
    int nref = 0;
    double *ref = bicycle_in_metres(coordinates, &nref);
    for (int k = 0; ref && k < 2; k++)
        bicycle_against_metres(k ? 1400.0 : 1300.0, coordinates, " (weights' rule)", nref, ref,
                               1e-13);
    free(ref);
}

/* The block of block_units: mass 2, inertia 1, spring 50 (the closed
 * form's m and k), lengths in units of 1/L metres. */
static void add_block(eom_system *s, double L)
{
    p_body(s, "block", 2.0, 0, 0, L, 1, 1, 1);
    p_rigid(s, "guide", "block", "ground", 0, 0, L, 2, 0, 0, 0, 1);
    const double l1[3] = {0, 0, L}, l2[3] = {0, 0, 0};
    p_spring(s, "spring", "block", l1, "ground", l2, 50.0, 0, 0);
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
    add_block(s, L);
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

/* The block of block_units beside a pendulum: a bob of mass 1 and
 * inertia 0.1 (1/L)^2 hanging 2 (1/L) below a hinge about y, under g =
 * 9.81 m/s^2 (9.81 L in the model's unit).  Closed form: the block's +-i
 * sqrt(k/m) and the pendulum's +-i sqrt(m_b g d / (I + m_b d^2)), d the
 * hinge's distance (in metres both are independent of L). */
static eom_system *pendulum_build(double L)
{
    eom_system *s = eom_system_create("block and pendulum");
    add_block(s, L);
    p_body(s, "bob", 1.0, 0, 0.5 * L, L, 0.1 * L * L, 0.1 * L * L, 0.1 * L * L);
    p_rigid(s, "hinge", "bob", "ground", 0, 0.5 * L, 3 * L, 3, 2, 0, 1, 0);
    p_weight(s, "bob", 0, 0, -9.81 * L);
    return s;
}

/* In physical states: at 1e-10 the old picks kept 2 of the 5 positions
 * (the block's translation, weighted up by 1e10, outweighed the rest);
 * the bob's translation is judged against the bob's own. */
static void pendulum_units(double L)
{
    const double w[2] = {5.0, sqrt(9.81 * 2 / (0.1 + 4.0))};
    char name[64];
    snprintf(name, sizeof name, "block and pendulum, lengths times %g", L);
    eom_system *s = pendulum_build(L);
    int n = 0;
    double *lambda = eigenvalues(s, name, &n);
    for (int f = 0; f < 2; f++) {
        int pairs = 0;
        for (int i = 0; lambda && i < n; i++)
            pairs += fabs(lambda[2 * i]) <= 1e-10 * w[f] &&
                     fabs(fabs(lambda[2 * i + 1]) - w[f]) <= 1e-10 * w[f];
        CHECK_MSG(lambda && pairs == 2, "%s: %d of the roots +-%.6g i among %d", name, pairs, w[f],
                  n);
    }
    free(lambda);
    eom_system_free(s);
}

/* s (freed) refused in physical states with a message holding what and
 * pointing to the orthonormal coordinates. */
static void refused(eom_system *s, const char *what)
{
    eom_result *r = NULL;
    CHECK_STATUS(eom_linearise(s, &r), EOM_ERR_NUMERICAL);
    CHECK_CONTAINS(eom_errmsg(s), what);
    CHECK_CONTAINS(eom_errmsg(s), "EOM_COORDINATES_ORTHONORMAL");
    eom_result_free(r);
    eom_system_free(s);
}

/* The block of block_units with a second body welded to it off its
 * centre (axes turned): the weld's translations follow the block's
 * rotations through lever arms of the model's size. */
static eom_system *welded_build(double L)
{
    eom_system *s = eom_system_create("welded block");
    add_block(s, L);
    p_body(s, "w", 1.0, 0.3 * L, 0.2 * L, 0.5 * L, 1, 1, 1);
    p_rigid(s, "weld", "w", "block", 0.1 * L, 0.05 * L, 0.4 * L, 3, 3, 0.3, 0.5, 0.7);
    return s;
}

/* Physical states against orthonormal ones (which need no picks), to
 * 1e-10 of the largest root: at 1e12 the old picks were refused. */
static void welded_units(double L)
{
    char name[64];
    snprintf(name, sizeof name, "welded block, lengths times %g", L);
    eom_system *s = welded_build(L);
    int nref = 0, n = 0;
    eom_system_set_coordinates(s, EOM_COORDINATES_ORTHONORMAL);
    double *ref = eigenvalues(s, name, &nref);
    eom_system_set_coordinates(s, EOM_COORDINATES_PHYSICAL);
    double *lambda = eigenvalues(s, name, &n);
    if (ref && lambda)
        compare_roots(name, n, lambda, nref, ref, 1e-10, 0.0);
    free(ref);
    free(lambda);
    eom_system_free(s);
}

/* ---- the structured storage (docs/reliability.md finding 23) ---- */

/* The eigenvalues (*n of them, malloc'd) of s linearised on the
 * structured path (forced, and checked to be the path that made it), or
 * NULL; *nstates gets the result's states. */
static double *structured_eigenvalues(eom_system *s, const char *name, int *n, int *nstates)
{
    eom_result *r = NULL;
    eom_analysis *a = NULL;
    double *lambda = NULL;
    int sparse = 0;
    *n = *nstates = 0;
    int st = eomi_linearise_used(s, EOMI_PATH_SPARSE, &r, &sparse);
    CHECK_MSG(st == EOM_OK && sparse, "%s: %s (structured path %d)", name,
              st ? eom_errmsg(s) : "", sparse);
    if (!st) {
        *nstates = eom_result_dimension(r, EOM_DIM_STATES);
        CHECK_STATUS(eom_analyse_result(r, NULL, &a), EOM_OK);
    }
    size_t count = a ? (size_t)eom_analysis_eigen_count(a) : 0;
    if (a && (lambda = malloc(2 * sizeof *lambda * (count + 1)))) {
        *n = (int)count;
        memcpy(lambda, eom_analysis_eigenvalues(a), 2 * sizeof *lambda * count);
    }
    eom_analysis_free(a);
    eom_result_free(r);
    return lambda;
}

/* The bicycle in units of 1/L metres forced onto the structured path,
 * against the dense path in metres: 7 states, every root (the double
 * zero too) within structured_tolerance of the largest.  On the old code
 * (unweighted N1 there) the zero pair was 2.4e-6 of the largest off at 1e3
 * in physical states, 1.1e-5 at 1e5 (2.7e-13 and 6.2e-11 in orthonormal
 * ones), 1e8 and 1e15 fell back on the dense path (rank J < q) and 1e12
 * was refused ("not in equilibrium").  Measured with the
 * weights: at most 1.2e-14 (physical) and 4.8e-15 (orthonormal) from 1e3
 * to 1e15, and 3.1e-12 at 1e-3 in
 * physical states (D = I there: the weights are not taken below 1; in
 * orthonormal states the zero pair is 1.1e-7 off at 1e-3, not tested:
 * docs/reliability.md, "Observed, not fixed"). */
static double structured_tolerance(double L)
{
    return L >= 1.0 ? 1e-13 : 1e-11;
}

static void bicycle_structured_units(int coordinates)
{
    int nref = 0;
    eom_system *s = bicycle_build_units(5.0, (bicycle_units){1.0, 1.0, NULL});
    eom_system_set_coordinates(s, coordinates);
    double *ref = eigenvalues(s, "bicycle in metres (dense)", &nref);
    eom_system_free(s);
    const double L[] = {1e-3, 1.0, 1e3, 1e5, 1e8, 1e12, 1e15};
    for (int k = coordinates == EOM_COORDINATES_ORTHONORMAL; ref && k < (int)(sizeof L / sizeof *L);
         k++) {
        char name[80];
        snprintf(name, sizeof name, "structured bicycle, lengths times %g%s", L[k],
                 coordinates == EOM_COORDINATES_ORTHONORMAL ? " (orthonormal)" : "");
        int n = 0, states = 0;
        s = bicycle_build_units(5.0, (bicycle_units){L[k], 1.0, NULL});
        eom_system_set_coordinates(s, coordinates);
        double *lambda = structured_eigenvalues(s, name, &n, &states);
        CHECK_MSG(!lambda || states == 7, "%s: %d states, 7 in metres", name, states);
        if (lambda)
            compare_roots(name, n, lambda, nref, ref, structured_tolerance(L[k]), 0.0);
        free(lambda);
        eom_system_free(s);
    }
    free(ref);
}

/* A chain of 30 links (it takes the structured path by itself) in mm
 * against the same chain in metres, both on the structured path: lengths
 * times 1e3, the hinge springs' stiffness (a moment per radian) times 1e6
 * and g times 1e3 (chain_build_units); every root within 2e-13 of the
 * largest (measured 1.5e-14 in physical states, 7.6e-14 in orthonormal
 * ones; on the old code 2.1e-14 and 2.9e-12). */
static void chain_structured_mm(int coordinates)
{
    const int links = 30;
    int nref = 0, n = 0, states = 0, ref_states = 0;
    eom_system *s = chain_build_units(links, 0.5, 1.0, 1000.0, 1.0);
    eom_system_set_coordinates(s, coordinates);
    double *ref = structured_eigenvalues(s, "chain_30 in metres", &nref, &ref_states);
    eom_system_free(s);
    s = chain_build_units(links, 0.5, 1.0, 1000.0, 1e3);
    eom_system_set_coordinates(s, coordinates);
    double *lambda = structured_eigenvalues(s, "chain_30 in mm", &n, &states);
    eom_system_free(s);
    CHECK_MSG(states == ref_states && states == 2 * links, "chain_30 in mm: %d states, %d in m",
              states, ref_states);
    if (ref && lambda && n == nref) {
        double big = 0, dist[2 * 30 + 1];
        for (int i = 0; i < nref; i++)
            big = fmax(big, hypot(ref[2 * i], ref[2 * i + 1]));
        CHECK(n <= 2 * links && !test_match_nearest(n, ref, lambda, dist, NULL));
        for (int i = 0; i < n && n <= 2 * links; i++)
            CHECK_MSG(dist[i] <= 2e-13 * big,
                      "chain_30 in mm%s: root %.15g%+.15gi off by %.3g of the largest",
                      coordinates == EOM_COORDINATES_ORTHONORMAL ? " (orthonormal)" : "",
                      ref[2 * i], ref[2 * i + 1], dist[i] / big);
    }
    free(ref);
    free(lambda);
}

int main(void)
{
    bicycle_turned();
    bicycle_units_sweep(EOM_COORDINATES_PHYSICAL);
    bicycle_units_sweep(EOM_COORDINATES_ORTHONORMAL);
    bicycle_rule_sides(EOM_COORDINATES_PHYSICAL);
    bicycle_rule_sides(EOM_COORDINATES_ORTHONORMAL);
    for (int c = 0; c < 2; c++) {
        bicycle_structured_units(c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL);
        chain_structured_mm(c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL);
    }
    /* physical states: from 1e10 on in either direction the old picks
     * cut the block's translation (docs/reliability.md finding 19) */
    const double L[] = {1.0, 1e6, 1e8, 1e-6, 1e-8, 1e10, 1e-10, 1e12, 1e-12, 1e100, 1e-100,
                        1e155, 1e-155, 1e300, 1e-300},
                 far[] = {1e155, 1e-155, 1e300, 1e-300};
    for (int k = 0; k < (int)(sizeof L / sizeof *L); k++)
        block_units(L[k], EOM_COORDINATES_PHYSICAL);
    for (int k = 0; k < (int)(sizeof far / sizeof *far); k++)
        block_units(far[k], EOM_COORDINATES_ORTHONORMAL);
    pendulum_units(1.0);
    pendulum_units(1e10);
    pendulum_units(1e-10);
    /* at 1e-50 the change of states loses the bob's equation (every
     * entry below the round-off bounds of the products): refused, naming
     * the velocity (refused by the old picks, "1 of the 5"; with the picks
     * fixed and no check, EOM_OK with the pendulum's roots at 0) */
    refused(pendulum_build(1e-50), "the equation of the velocity bob.x' lost every entry");
    const double weld[] = {1.0, 1e5, 1e10, 1e12, 1e-5};
    for (int k = 0; k < (int)(sizeof weld / sizeof *weld); k++)
        welded_units(weld[k]);
    /* at 1e-10 the QR on the weighted lengths takes w.z after block.z,
     * whose part normal to it is 1e-10 of its length: below
     * EOMI_PICK_RTOL, refused (with max(m, n) eps as the bound it was
     * taken, and the result, EOM_OK, lost the mode at 4.08 rad/s) */
    refused(welded_build(1e-10), "the physical coordinates could not be chosen");
    const double hinge[][2] = {{1.0, 1.0}, {1e12, 1.0}, {1e15, 1.0}, {1e100, 1e-30}};
    for (int k = 0; k < (int)(sizeof hinge / sizeof *hinge); k++)
        for (int c = 0; c < 2; c++)
            hinge_units(hinge[k][0], hinge[k][1],
                        c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL);
    return test_summary("core_invariance");
}
