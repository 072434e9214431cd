/* Physical coordinates (issue 15, docs/method.md "Coordinates"): the
 * compound pendulum in its hinge angle (E = [1 0; 0 I_pivot], A(1,0) =
 * -m g L in closed form), a sensor repeating a coordinate (a unit C row),
 * dependent and excess coordinate sets (an error naming them), names;
 * every example model: eigenvalues and G(jw) the same with physical and
 * orthonormal coordinates; the benchmark bicycle in roll and steer equal
 * to Meijaard et al.'s matrices; a 160-link chain in its link rotations.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <float.h>

#include "chain_model.h"
#include "dir_files.h"
#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "match_util.h"
#include "phys_util.h"

/* A coordinate on the line l1 -> l2 between b1 and b2. */
static int add_coord(eom_system *s, const char *name, const char *b1, const char *b2,
                     const double l1[3], const double l2[3], int twist)
{
    eom_coordinate_desc d;
    eom_coordinate_init(&d);
    d.name = name;
    d.body1 = b1;
    d.body2 = b2;
    memcpy(d.location1, l1, sizeof d.location1);
    memcpy(d.location2, l2, sizeof d.location2);
    d.twist = twist;
    return eom_add_coordinate(s, &d);
}

static int add_sensor(eom_system *s, const char *name, const double l1[3], const double l2[3],
                      int twist, int order)
{
    eom_sensor_desc d;
    eom_sensor_init(&d);
    d.name = name;
    d.body1 = "bob";
    d.body2 = "ground";
    memcpy(d.location1, l1, sizeof d.location1);
    memcpy(d.location2, l2, sizeof d.location2);
    d.twist = twist;
    d.order = order;
    return eom_add_sensor(s, &d);
}

static const double ORIGIN[3] = {0, 0, 0}, Y_AXIS[3] = {0, 1, 0}, X_AXIS[3] = {1, 0, 0};

/* A bob of mass m, inertia Ic about its centre (0, 0, -L), hinged about
 * the y axis at the origin; weight g. */
static eom_system *pendulum(double m, double Ic, double L, double g)
{
    eom_system *s = eom_system_create("pendulum");
    CHECK(eom_system_coordinates(s) == EOM_COORDINATES_DEFAULT);
    CHECK_STATUS(eom_system_set_coordinates(s, EOM_COORDINATES_PHYSICAL), EOM_OK);
    p_body(s, "bob", m, 0, 0, -L, 0.3, Ic, 0.2);
    p_weight(s, "bob", 0, 0, -g);
    p_rigid(s, "hinge", "bob", "ground", 0, 0, 0, 3, 2, 0, 1, 0);
    return s;
}

#define M_AT(M, n, i, j) ((M)[(i) + (size_t)(j) * (n)])

/* theta: E = [1 0; 0 Ic + m L^2], A = [0 1; -m g L 0], the sensor that
 * repeats theta reads C = [1 0], its rate sensor [0 1]; names. */
static void pendulum_closed_form(double m, double Ic, double L, double g)
{
    eom_system *s = pendulum(m, Ic, L, g);
    CHECK_STATUS(add_coord(s, "theta", "bob", "ground", ORIGIN, Y_AXIS, 1), EOM_OK);
    CHECK_STATUS(add_sensor(s, "angle", ORIGIN, Y_AXIS, 1, 1), EOM_OK);
    CHECK_STATUS(add_sensor(s, "rate", ORIGIN, Y_AXIS, 1, 2), EOM_OK);
    eom_result *r = NULL;
    CHECK_STATUS(eom_linearise(s, &r), EOM_OK);
    if (!r) {
        fprintf(stderr, "%s\n", eom_errmsg(s));
        eom_system_free(s);
        return;
    }
    int n = eom_result_dimension(r, EOM_DIM_STATES);
    CHECK(n == 2);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    const double *A = eom_result_matrix(r, EOM_A, NULL, NULL);
    const double *C = eom_result_matrix(r, EOM_C, NULL, NULL);
    double ip = Ic + m * L * L, scale = m * g * L;
    CHECK(M_AT(E, n, 0, 0) == 1.0 && M_AT(E, n, 0, 1) == 0.0 && M_AT(E, n, 1, 0) == 0.0);
    CHECK_CLOSE(M_AT(E, n, 1, 1), ip, 1e-12, 0);
    CHECK_CLOSE(M_AT(A, n, 1, 0), -m * g * L, 1e-12, 0);
    CHECK_CLOSE(M_AT(A, n, 0, 1), 1.0, 1e-12, 0);
    CHECK(fabs(M_AT(A, n, 0, 0)) <= 1e-12 && fabs(M_AT(A, n, 1, 1)) <= 1e-12 * scale);
    /* E^-1 A gives -g/L for a point mass (Ic = 0) */
    double w2 = -M_AT(A, n, 1, 0) / M_AT(E, n, 1, 1);
    CHECK_CLOSE(w2, m * g * L / ip, 1e-12, 0);
    CHECK_CLOSE(M_AT(C, 2, 0, 0), 1.0, 1e-12, 0);
    CHECK(fabs(M_AT(C, 2, 0, 1)) <= 1e-12);
    CHECK(fabs(M_AT(C, 2, 1, 0)) <= 1e-12);
    CHECK_CLOSE(M_AT(C, 2, 1, 1), 1.0, 1e-12, 0);
    CHECK(strcmp(eom_result_state_name(r, 0), "theta") == 0);
    CHECK(strcmp(eom_result_state_name(r, 1), "theta'") == 0);
    CHECK(eom_result_state_name(r, 2) == NULL && eom_result_state_name(r, -1) == NULL);
    /* Phi maps theta to the bob's motion: x = -L theta... up to the sign
     * of the coordinate, ry = +-1 and x = L ry (rotation about y at the
     * origin of a point at z = -L moves it by ry x r = (-L ry, 0, 0)... ) */
    const double *Phi = eom_result_matrix(r, EOM_PHI, NULL, NULL);
    CHECK_CLOSE(fabs(Phi[4]), 1.0, 1e-12, 0);
    CHECK_CLOSE(Phi[0], -L * Phi[4], 1e-12, 0);
    eom_result_free(r);
    eom_system_free(s);
}

/* Without coordinates the library picks one of the bob's own motions. */
static void pendulum_completed(void)
{
    eom_system *s = pendulum(2, 0.1, 0.5, 9.81);
    eom_result *r = NULL;
    CHECK_STATUS(eom_linearise(s, &r), EOM_OK);
    const char *name = eom_result_state_name(r, 0);
    CHECK_MSG(name && (strcmp(name, "bob.x") == 0 || strcmp(name, "bob.ry") == 0), "state 0: %s",
              name ? name : "(null)");
    char rate[64];
    snprintf(rate, sizeof rate, "%s'", name ? name : "");
    CHECK(strcmp(eom_result_state_name(r, 1), rate) == 0);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    CHECK(E[0] == 1.0 && E[1] == 0.0 && E[2] == 0.0);
    eom_result_free(r);
    /* the orthonormal option keeps EoM's states and names them q1, w1 */
    CHECK_STATUS(eom_system_set_coordinates(s, EOM_COORDINATES_ORTHONORMAL), EOM_OK);
    CHECK(eom_system_coordinates(s) == EOM_COORDINATES_ORTHONORMAL);
    CHECK_STATUS(eom_system_set_coordinates(s, 7), EOM_ERR_ARGUMENT);
    CHECK_STATUS(eom_linearise(s, &r), EOM_OK);
    CHECK(strcmp(eom_result_state_name(r, 0), "q1") == 0);
    CHECK(strcmp(eom_result_state_name(r, 1), "w1") == 0);
    eom_result_free(r);
    eom_system_free(s);
}

static void expect_error(eom_system *s, int status, const char *const *names)
{
    eom_result *r = NULL;
    CHECK_STATUS(eom_linearise(s, &r), status);
    CHECK(r == NULL);
    for (int i = 0; names[i]; i++)
        CHECK_CONTAINS(eom_errmsg(s), names[i]);
    eom_result_free(r);
    eom_system_free(s);
}

/* A bob on a ball joint that carries the moment about z: it swings about
 * x and y (2 degrees of freedom). */
static eom_system *spherical(void)
{
    eom_system *s = eom_system_create("spherical pendulum");
    CHECK_STATUS(eom_system_set_coordinates(s, EOM_COORDINATES_PHYSICAL), EOM_OK);
    p_body(s, "bob", 2, 0, 0, -0.5, 0.1, 0.1, 0.2);
    p_weight(s, "bob", 0, 0, -9.81);
    p_rigid(s, "joint", "bob", "ground", 0, 0, 0, 3, 1, 0, 0, 1);
    return s;
}

/* The same rotation twice, a rotation the joint holds, more coordinates
 * than degrees of freedom, no name, a name used twice. */
static void bad_sets(void)
{
    eom_system *s = spherical();
    add_coord(s, "theta", "bob", "ground", ORIGIN, Y_AXIS, 1);
    add_coord(s, "again", "bob", "ground", Y_AXIS, ORIGIN, 1);
    expect_error(s, EOM_ERR_DEGENERATE, (const char *const[]){"'again'", "not independent", NULL});

    s = spherical();
    add_coord(s, "spin", "bob", "ground", ORIGIN, (double[3]){0, 0, 1}, 1);
    add_coord(s, "theta", "bob", "ground", ORIGIN, Y_AXIS, 1);
    expect_error(s, EOM_ERR_DEGENERATE, (const char *const[]){"'spin'", "not independent", NULL});

    /* a valid pair on the same joint: no error */
    s = spherical();
    add_coord(s, "theta", "bob", "ground", ORIGIN, Y_AXIS, 1);
    add_coord(s, "phi", "bob", "ground", ORIGIN, X_AXIS, 1);
    eom_result *r = NULL;
    CHECK_STATUS(eom_linearise(s, &r), EOM_OK);
    CHECK(r && strcmp(eom_result_state_name(r, 1), "phi") == 0);
    CHECK(r && strcmp(eom_result_state_name(r, 3), "phi'") == 0);
    eom_result_free(r);
    eom_system_free(s);

    s = pendulum(2, 0.1, 0.5, 9.81);
    add_coord(s, "theta", "bob", "ground", ORIGIN, Y_AXIS, 1);
    add_coord(s, "swing", "bob", "ground", (double[3]){0, 0, -0.5}, (double[3]){1, 0, -0.5}, 0);
    expect_error(s, EOM_ERR_DEGENERATE,
                 (const char *const[]){"'theta'", "'swing'", "1 degrees", NULL});

    s = pendulum(2, 0.1, 0.5, 9.81);
    add_coord(s, NULL, "bob", "ground", ORIGIN, Y_AXIS, 1);
    expect_error(s, EOM_ERR_MISSING_FIELD, (const char *const[]){"'name'", NULL});

    s = spherical();
    add_coord(s, "theta", "bob", "ground", ORIGIN, Y_AXIS, 1);
    add_coord(s, "theta", "bob", "ground", ORIGIN, X_AXIS, 1);
    expect_error(s, EOM_ERR_DUPLICATE_NAME, (const char *const[]){"'theta'", NULL});
}

/* ---- every example model: physical and orthonormal agree ---- */

/* path's model linearised in coords, with its parameter param set to
 * value unless param is NULL. */
static eom_result *linearise_set(const char *path, int coords, const char *param, double value)
{
    eom_json_model *model = eom_json_model_create();
    eom_system *s = NULL;
    eom_result *r = NULL;
    int st = eom_json_model_load_file(model, path, 0);
    if (!st)
        st = eom_json_model_set_coordinates(model, coords);
    if (!st && param)
        st = eom_json_model_set_parameter(model, param, value);
    if (!st)
        st = eom_json_model_build(model, &s);
    if (!st)
        st = eom_linearise(s, &r);
    CHECK_MSG(st == EOM_OK, "%s (%s = %g): %s", path, param ? param : "-", value,
              s ? eom_errmsg(s) : eom_json_errmsg(model));
    eom_system_free(s);
    eom_json_model_free(model);
    return r;
}

static eom_result *linearise_model(const char *path, int coords)
{
    return linearise_set(path, coords, NULL, 0);
}

static eom_result *linearise_scaled(const char *path, int coords, double scale)
{
    return linearise_set(path, coords, "s", scale);
}

/* The eigenvalues of the analysis (structural zeros deflated exactly,
 * docs/analysis.md): the same number of structural zeros, and the others
 * one to one to 1e-10 of the largest modulus.  Returns that modulus. */
static double compare_eigenvalues(const char *name, const eom_result *p, const eom_result *o)
{
    eom_analysis *ap = NULL, *ao = NULL;
    CHECK_STATUS(eom_analyse_result(p, NULL, &ap), EOM_OK);
    CHECK_STATUS(eom_analyse_result(o, NULL, &ao), EOM_OK);
    int np = eom_analysis_eigen_count(ap), no = eom_analysis_eigen_count(ao);
    const double *ep = eom_analysis_eigenvalues(ap), *eo = eom_analysis_eigenvalues(ao);
    CHECK_MSG(np == no, "%s: %d eigenvalues, orthonormal %d", name, np, no);
    CHECK_MSG(eom_analysis_structural_zeros(ap) == eom_analysis_structural_zeros(ao),
              "%s: %d structural zeros, orthonormal %d", name, eom_analysis_structural_zeros(ap),
              eom_analysis_structural_zeros(ao));
    double big = 0;
    for (int i = 0; i < no; i++)
        big = fmax(big, hypot(eo[2 * i], eo[2 * i + 1]));
    double *dist = malloc(((size_t)no + 1) * sizeof *dist);
    int *best = malloc(((size_t)no + 1) * sizeof *best);
    CHECK(dist && best && (np != no || test_match_nearest(no, eo, ep, dist, best) == 0));
    for (int i = 0; dist && best && i < no && np == no; i++)
        CHECK_MSG(dist[i] <= 1e-10 * big, "%s: eigenvalue %.15g%+.15gi, physical %.15g%+.15gi",
                  name, eo[2 * i], eo[2 * i + 1], best[i] >= 0 ? ep[2 * best[i]] : NAN,
                  best[i] >= 0 ? ep[2 * best[i] + 1] : NAN);
    free(dist);
    free(best);
    eom_analysis_free(ap);
    eom_analysis_free(ao);
    return big;
}

/* G(jw) at three frequencies spanning the spectrum: every entry to 1e-10
 * of the largest entry at that frequency, or to 10 eps / rcond of it where
 * jw E - A is so ill conditioned that the solves themselves are no better
 * (ex_14 at the lowest frequency: rcond 8e-8, the two linearisations
 * 1.9e-10 apart, which round-off alone moves; everywhere else 1e-10). */
static void compare_responses(const char *name, const eom_result *p, const eom_result *o,
                              double big)
{
    int ni = eom_result_dimension(o, EOM_DIM_INPUTS), no = eom_result_dimension(o, EOM_DIM_OUTPUTS);
    if (ni == 0 || no == 0)
        return;
    size_t ng = (size_t)ni * no;
    double complex *Gp = malloc(sizeof *Gp * ng * 2), *Go = Gp + ng;
    const double f[3] = {0.0123, 0.31, 1.7};
    for (int k = 0; k < 3; k++) {
        double w = f[k] * (big > 0 ? big : 1), rp = 0, ro = 0;
        CHECK(p_freq_response_cond(p, w, Gp, &rp) == 0 && p_freq_response_cond(o, w, Go, &ro) == 0);
        double gmax = 0, rel = fmax(1e-10, 10 * DBL_EPSILON / fmin(rp, ro));
        /* a solve too ill conditioned to compare fails, rather than
         * widening the bound until nothing can fail (3.5e-8 at most now) */
        CHECK_MSG(rel <= 1e-6, "%s: G(%gj): rcond %g, %g", name, w, ro, rp);
        for (size_t i = 0; i < ng; i++)
            gmax = fmax(gmax, cabs(Go[i]));
        for (size_t i = 0; i < ng; i++)
            CHECK_MSG(cabs(Gp[i] - Go[i]) <= rel * gmax,
                      "%s: G(%gj)[%zu] %g%+gi, physical %g%+gi (rcond %g, %g)", name, w, i,
                      creal(Go[i]), cimag(Go[i]), creal(Gp[i]), cimag(Gp[i]), ro, rp);
    }
    free(Gp);
}

static void example_models(void)
{
    char *names[256];
    int nn = test_dir_files(EOM_EXAMPLE_MODELS, ".json", names, 256);
    CHECK_MSG(nn >= 0, "cannot list %s", EOM_EXAMPLE_MODELS);
    int files = 0;
    char path[2048];
    for (int i = 0; i < nn; i++) {
        snprintf(path, sizeof path, "%s/%s", EOM_EXAMPLE_MODELS, names[i]);
        eom_result *p = linearise_model(path, EOM_COORDINATES_PHYSICAL);
        eom_result *o = linearise_model(path, EOM_COORDINATES_ORTHONORMAL);
        if (p && o) {
            double big = compare_eigenvalues(names[i], p, o);
            compare_responses(names[i], p, o, big);
            files++;
        }
        eom_result_free(p);
        eom_result_free(o);
    }
    test_dir_files_free(names, nn);
    CHECK_MSG(files >= 30, "only %d example models", files);
}

/* ---- the benchmark bicycle in roll and steer (issue 15, item 4) ----
 *
 * Meijaard, Papadopoulos, Ruina, Schwab, Proc. R. Soc. A 463 (2007):
 * M q'' + v C1 q' + (g K0 + v^2 K2) q = f, q = (roll, steer). */
static const double BM_M[2][2] = {{80.81722, 2.31941332208709}, {2.31941332208709, 0.29784188199686}};
static const double BM_C1[2][2] = {{0, 33.86641391492494}, {-0.85035641456978, 1.68540397397560}};
static const double BM_K0[2][2] = {{-80.95, -2.59951685249872}, {-2.59951685249872, -0.80329488458618}};
static const double BM_K2[2][2] = {{0, 76.59734589573222}, {0, 2.65431523794604}};

/* The 4 x 4 reference [[0, I], [-M^-1 (g K0 + v^2 K2), -v M^-1 C1]]. */
static void benchmark_block(double v, double g, double ref[4][4])
{
    double det = BM_M[0][0] * BM_M[1][1] - BM_M[0][1] * BM_M[1][0];
    double Mi[2][2] = {{BM_M[1][1] / det, -BM_M[0][1] / det}, {-BM_M[1][0] / det, BM_M[0][0] / det}};
    memset(ref, 0, 16 * sizeof(double));
    ref[0][2] = ref[1][3] = 1.0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            for (int k = 0; k < 2; k++) {
                ref[2 + i][j] -= Mi[i][k] * (g * BM_K0[k][j] + v * v * BM_K2[k][j]);
                ref[2 + i][2 + j] -= v * Mi[i][k] * BM_C1[k][j];
            }
}

static int state_index(const eom_result *r, const char *name)
{
    for (int i = 0; i < eom_result_dimension(r, EOM_DIM_STATES); i++)
        if (strcmp(eom_result_state_name(r, i), name) == 0)
            return i;
    return -1;
}

/* Rows roll', steer', roll'', steer'' of E^-1 A over the motion states
 * (E is [I 0; 0 M] there and zero in the input column, so the rows are
 * x' = E_mm^-1 A_m x): the benchmark block on (roll, steer, roll',
 * steer'), zeros elsewhere.  A coordinate of the opposite sign flips the
 * entries coupling it to the other one (s = the sign of the mass
 * coupling, M(0,1) > 0 in the benchmark). */
static void bicycle_point(const eom_result *r, double v)
{
    int n = eom_result_dimension(r, EOM_DIM_STATES), nm = n - eom_result_dimension(r, EOM_DIM_INPUTS);
    const double *A = eom_result_matrix(r, EOM_A, NULL, NULL);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    int at[4] = {state_index(r, "roll"), state_index(r, "steer"), state_index(r, "roll'"),
                 state_index(r, "steer'")};
    CHECK_MSG(at[0] == 0 && at[1] == 1 && at[2] >= 2 && at[3] == at[2] + 1,
              "states roll %d, steer %d, roll' %d, steer' %d", at[0], at[1], at[2], at[3]);
    if (at[0] < 0 || at[1] < 0 || at[2] < 0 || at[3] < 0)
        return;
    double *X = malloc(sizeof *X * (size_t)nm * nm), *Em = malloc(sizeof *Em * (size_t)nm * nm);
    lapack_int *piv = malloc(sizeof *piv * (size_t)nm);
    for (int j = 0; j < nm; j++)
        for (int i = 0; i < nm; i++) {
            X[i + (size_t)j * nm] = A[i + (size_t)j * n];
            Em[i + (size_t)j * nm] = E[i + (size_t)j * n];
        }
    for (int i = 0; i < nm; i++)
        CHECK(E[i + (size_t)(n - 1) * n] == 0.0);
    CHECK(LAPACKE_dgesv(LAPACK_COL_MAJOR, nm, nm, Em, nm, piv, X, nm) == 0);
    double ref[4][4];
    benchmark_block(v, 9.81, ref);
    double s = E[at[2] + (size_t)at[3] * n] > 0 ? 1.0 : -1.0;
    for (int a = 0; a < 4; a++) {
        double scale = 0;
        for (int b = 0; b < 4; b++)
            scale = fmax(scale, fabs(ref[a][b]));
        for (int c = 0; c < nm; c++) {
            double got = X[at[a] + (size_t)c * nm], want = 0;
            for (int b = 0; b < 4; b++)
                if (at[b] == c)
                    want = ((a % 2) == (b % 2) ? 1.0 : s) * ref[a][b];
            CHECK_MSG(fabs(got - want) <= 1e-9 * scale,
                      "v = %g: row %s, column %s: %.15g, benchmark %.15g", v,
                      eom_result_state_name(r, at[a]), eom_result_state_name(r, c), got, want);
        }
    }
    free(X);
    free(Em);
    free(piv);
}

static void benchmark_bicycle(void)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/bicycle_benchmark.json", EOM_EXAMPLE_MODELS);
    eom_json_model *model = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_file(model, path, 0), EOM_OK);
    CHECK_STATUS(eom_json_model_set_coordinates(model, EOM_COORDINATES_PHYSICAL), EOM_OK);
    for (int v = 0; v <= 10; v++) {
        eom_system *s = NULL;
        eom_result *r = NULL;
        CHECK_STATUS(eom_json_model_set_parameter(model, "v", v), EOM_OK);
        CHECK_STATUS(eom_json_model_build(model, &s), EOM_OK);
        CHECK_STATUS(eom_linearise(s, &r), EOM_OK);
        if (r)
            bicycle_point(r, v);
        eom_result_free(r);
        eom_system_free(s);
    }
    eom_json_model_free(model);
}

/* ---- a long chain (docs/performance.md "Physical states on large
 * models") ----
 *
 * chain_build(160): more than 128 degrees of freedom (the positions' QR
 * without the rows the constraints fix), holonomic without a reference
 * motion (unit kinematic rows).  The positions are the 160 link rotations
 * link*.ry, each once, the velocities their rates in the same order; the
 * kinematic rows are exactly [0 I] (the full products left 1 +- 1 ulp);
 * E = [I 0; 0 M'] with M' symmetric; Phi is the chain's kinematics in
 * absolute angles, from the geometry alone: link b's centre, (b + 1/2) l
 * along x, moves along z by -l (theta_0 + .. + theta_{b-1}) - l/2
 * theta_b and turns about y by theta_b. */
static double chain_motion(int row, int link, double l)
{
    int b = row / 6, axis = row % 6;
    if (axis == 2)
        return link < b ? -l : link == b ? -0.5 * l : 0.0;
    return axis == 4 && link == b ? 1.0 : 0.0;
}

static void long_chain(void)
{
    const int n = 160;
    const double l = 0.5;
    eom_system *s = chain_build(n, l, 1.0, 1000.0);
    eom_result *r = NULL;
    CHECK_STATUS(eom_linearise(s, &r), EOM_OK);
    int ns = r ? eom_result_dimension(r, EOM_DIM_STATES) : 0, rows = 0;
    CHECK_MSG(ns == 2 * n, "chain: %d states", ns);
    const double *A = r ? eom_result_matrix(r, EOM_A, NULL, NULL) : NULL;
    const double *E = r ? eom_result_matrix(r, EOM_E, NULL, NULL) : NULL;
    const double *Phi = r ? eom_result_matrix(r, EOM_PHI, &rows, NULL) : NULL;
    int link[160], seen[160] = {0}, kinematic = 1, form = 1, far = 0;
    for (int i = 0; i < n && ns == 2 * n; i++) {
        const char *name = eom_result_state_name(r, i);
        char rate[64];
        int ok = sscanf(name, "link%d.ry", &link[i]) == 1 && link[i] >= 0 && link[i] < n;
        CHECK_MSG(ok && !seen[link[i]]++, "chain: position %d is '%s'", i, name);
        link[i] = ok ? link[i] : 0;
        snprintf(rate, sizeof rate, "%s'", name);
        CHECK_MSG(strcmp(eom_result_state_name(r, n + i), rate) == 0,
                  "chain: velocity %d is '%s', not '%s'", i, eom_result_state_name(r, n + i), rate);
        for (int j = 0; j < ns; j++) {
            kinematic &= M_AT(A, ns, i, j) == (j == n + i);
            form &= M_AT(E, ns, i, j) == (i == j) && M_AT(E, ns, j, i) == (i == j);
            form &= j < n || M_AT(E, ns, n + i, j) == M_AT(E, ns, j, n + i);
        }
        for (int row = 0; row < rows; row++)
            far += fabs(M_AT(Phi, rows, row, i) - chain_motion(row, link[i], l)) > 1e-12 ||
                   M_AT(Phi, rows, row, n + i) != 0;
    }
    CHECK_MSG(kinematic, "chain: the kinematic rows of A are not exactly [0 I]");
    CHECK_MSG(form, "chain: E is not [I 0; 0 M'] with M' symmetric");
    CHECK_MSG(rows == 6 * n && far == 0, "chain: %d entries of Phi off the chain's kinematics",
              far);
    eom_result_free(r);
    eom_system_free(s);
}

/* ---- masses far from unit size ----
 *
 * tests/data/bicycle_mass_scale.json: the benchmark bicycle with every
 * mass and moment of inertia times s (the weights too, so the eigenvalues
 * do not depend on s), and a steer torque actuator whose torque is not
 * scaled.  Neither the physical nor the orthonormal states depend on the
 * masses (the bases come from the constraints alone), so the result at s
 * is the one at 1 with the dynamic rows (k1:nr) times s on the motion
 * columns (0:nr), the actuator's column and every other row as they are:
 * each entry to 1e-12 of its row's largest at s = 1 (old code: at 1e13
 * the physical stage's round-off tests cleared entries of M' and of the
 * kinematic rows, at 1e155 and 1e-155 all of M', docs/reliability.md
 * finding 11). */
static void compare_scaled(const char *name, const eom_result *r, const eom_result *unit,
                           double scale)
{
    int ns = eom_result_dimension(unit, EOM_DIM_STATES), k1 = eom_result_dimension(unit, EOM_DIM_DOF);
    int nr = ns - 1, far = 0; /* the last state is the actuator's */
    CHECK_MSG(eom_result_dimension(r, EOM_DIM_STATES) == ns, "%s: %d states, %d at s = 1", name,
              eom_result_dimension(r, EOM_DIM_STATES), ns);
    for (int k = 0; k < 2 && eom_result_dimension(r, EOM_DIM_STATES) == ns; k++) {
        const double *X = eom_result_matrix(r, k ? EOM_A : EOM_E, NULL, NULL);
        const double *X1 = eom_result_matrix(unit, k ? EOM_A : EOM_E, NULL, NULL);
        for (int i = 0; i < ns; i++) {
            double big = 0;
            for (int j = 0; j < ns; j++)
                big = fmax(big, fabs(M_AT(X1, ns, i, j)));
            for (int j = 0; j < ns; j++) {
                double f = i >= k1 && i < nr && j < nr ? scale : 1.0;
                double d = fabs(M_AT(X, ns, i, j) / f - M_AT(X1, ns, i, j));
                if (!(d <= 1e-12 * big) && far++ < 4)
                    CHECK_MSG(0, "%s: %s(%d,%d) = %.17g, %.17g times the scale at 1", name,
                              k ? "A" : "E", i, j, M_AT(X, ns, i, j), M_AT(X1, ns, i, j));
            }
        }
    }
    CHECK_MSG(far == 0, "%s: %d entries of E and A off the ones at s = 1", name, far);
}

/* And the eigenvalues of the analysis against s = 1 at every s (old code:
 * at s = 1e-13 in orthonormal states and at 1e-155 and 1e-300 in both,
 * the actuator's column of size 1 next to mass rows of size s left the
 * explicit form's jointly equilibrated E with rank 5 or 4, 5 or 4 of the
 * 6 eigenvalues, docs/reliability.md finding 13), with the same count of
 * structural zeros (old code: 0 instead of 2 in orthonormal states at
 * 1e-155 and 1e-300, the same fixed point holding the count's pencil,
 * finding 16). */
/* The count is a property of the pencil (finding 16): the state space at
 * s = 1 with its rows times 2^a_i and its columns times 2^b_j (an
 * equivalence; B's rows and C's columns with them) keeps its structural
 * zeros and eigenvalues (1e-10 of the largest), for the exponents of the
 * mass scaling (the mass rows k1 .. nr - 1 and the actuator's row times
 * 2^-e, its column times 2^e: e = 60, 200, 500, 1000) and for exponents
 * that vary from line to line in -40 .. 40 (old code: 0 structural zeros
 * in orthonormal states at every e, 4 of these checks failing). */
static void count_invariance(const char *label, const eom_result *unit)
{
    eom_ss *ss = NULL;
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0;
    CHECK_STATUS(eom_ss_from_result(unit, &ss), EOM_OK);
    int n = eom_ss_dimension(ss, EOM_DIM_STATES), k1 = eom_result_dimension(unit, EOM_DIM_DOF);
    int m = eom_ss_dimension(ss, EOM_DIM_INPUTS), p = eom_ss_dimension(ss, EOM_DIM_OUTPUTS);
    const double *X[5] = {eom_ss_matrix(ss, EOM_A, NULL, NULL), eom_ss_matrix(ss, EOM_E, NULL, NULL),
                          eom_ss_matrix(ss, EOM_B, NULL, NULL), eom_ss_matrix(ss, EOM_C, NULL, NULL),
                          eom_ss_matrix(ss, EOM_D, NULL, NULL)};
    size_t nn = (size_t)n * n;
    double *w = malloc((2 * nn + (size_t)n * (m + p) + 1) * sizeof *w);
    int *a = malloc(2 * ((size_t)n + 1) * sizeof *a), *b = a + n + 1;
    eom_analysis *a1 = NULL;
    CHECK_STATUS(eom_analyse(ss, &o, &a1), EOM_OK);
    for (int q = 0; w && a && a1 && q < 6; q++) {
        const int e[4] = {60, 200, 500, 1000};
        for (int i = 0; i < n; i++) {
            int mass = i >= k1 && i < n - 1;
            a[i] = q < 4 ? (mass || i == n - 1 ? -e[q] : 0) : (i * 37 + q * 11) % 81 - 40;
            b[i] = q < 4 ? (i == n - 1 ? e[q] : 0) : (i * 53 + q * 7) % 81 - 40;
        }
        double *A = w, *E = A + nn, *B = E + nn, *C = B + (size_t)n * m;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                A[i + j * n] = ldexp(X[0][i + j * n], a[i] + b[j]);
                E[i + j * n] = ldexp(X[1][i + j * n], a[i] + b[j]);
            }
        for (int j = 0; j < m; j++)
            for (int i = 0; i < n; i++)
                B[i + j * n] = ldexp(X[2][i + j * n], a[i]);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < p; i++)
                C[i + j * p] = ldexp(X[3][i + j * p], b[j]);
        eom_ss *sc = NULL;
        eom_analysis *an = NULL;
        CHECK_STATUS(eom_ss_from_matrices(n, m, p, A, B, C, X[4], E, 0, NULL, &sc), EOM_OK);
        CHECK_STATUS(sc ? eom_analyse(sc, &o, &an) : EOM_ERR_ARGUMENT, EOM_OK);
        int ne = an ? eom_analysis_eigen_count(an) : -1, n1 = eom_analysis_eigen_count(a1);
        CHECK_MSG(ne == n1 && eom_analysis_structural_zeros(an) == eom_analysis_structural_zeros(a1),
                  "%s, lines scaled (pattern %d): %d eigenvalues, %d structural zeros; %d, %d "
                  "unscaled", label, q, ne, an ? eom_analysis_structural_zeros(an) : -1, n1,
                  eom_analysis_structural_zeros(a1));
        const double *l = an ? eom_analysis_eigenvalues(an) : NULL, *l1 = eom_analysis_eigenvalues(a1);
        double big = 0.0, dist[16];
        for (int i = 0; i < n1; i++)
            big = fmax(big, hypot(l1[2 * i], l1[2 * i + 1]));
        CHECK(ne != n1 || n1 > 16 || test_match_nearest(n1, l1, l, dist, NULL) == 0);
        for (int i = 0; ne == n1 && n1 <= 16 && i < n1; i++)
            CHECK_MSG(dist[i] <= 1e-10 * big, "%s, lines scaled (pattern %d): eigenvalue "
                      "%.15g%+.15gi off by %g", label, q, l1[2 * i], l1[2 * i + 1], dist[i]);
        eom_analysis_free(an);
        eom_ss_free(sc);
    }
    eom_analysis_free(a1);
    eom_ss_free(ss);
    free(w);
    free(a);
}

static void mass_scale(void)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/bicycle_mass_scale.json", EOM_TEST_DATA);
    const double scales[] = {1e12, 1e-12, 1e6, 1e-6, 1e13, 1e-13, 1e155, 1e-155, 1e300, 1e-300};
    int nscales = (int)(sizeof scales / sizeof *scales);
    for (int c = 0; c < 2; c++) {
        int coords = c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL;
        eom_result *unit = linearise_scaled(path, coords, 1.0);
        if (unit)
            count_invariance(c ? "bicycle (orthonormal)" : "bicycle", unit);
        for (int k = 0; k < nscales && unit; k++) {
            char name[64];
            snprintf(name, sizeof name, "bicycle, masses times %g%s", scales[k],
                     c ? " (orthonormal)" : "");
            eom_result *r = linearise_scaled(path, coords, scales[k]);
            if (r)
                compare_scaled(name, r, unit, scales[k]);
            if (r)
                compare_eigenvalues(name, r, unit);
            eom_result_free(r);
        }
        eom_result_free(unit);
    }
}

/* ---- stiffnesses far from the dampings ----
 *
 * tests/data/full_car_stiffness_scale.json: the full car with every
 * stiffness times F and every damping divided by G.  With lambda = sqrt(f)
 * mu, det(lambda^2 M + lambda C + f K) = f det(mu^2 M + mu C / sqrt(f) +
 * K): the model at F = f, G = 1 is the one at F = 1, G = sqrt(f) (of
 * ordinary sizes) with time in units of 1/sqrt(f).  In physical states
 * (the same names) its A has the mass rows' position columns times f and
 * velocity columns times sqrt(f), everything else the same: each entry to
 * 1e-12 of its row's largest in that block (old code, f >= 1e8: the
 * round-off test of A G, over the whole rows, cleared the dampings beside
 * stiffnesses 1e9 and more times larger, all of them from f = 1e12: the
 * weakly damped modes came out undamped, docs/reliability.md finding
 * 12).  And the analysis' eigenvalues to 1e-13 of the largest at every f
 * (measured at most 6.0e-15; old code 9.3e-12 at 1e8, 6.8e-10 at 1e12,
 * 4.0e-8 at 1e14: the explicit form's TG01FD mixed the kinematic rows with
 * the stiffnesses' rows on a pencil whose E's rows the joint
 * equilibration left 2^26 to 2^40 apart, docs/reliability.md finding
 * 15); and the pencil's roots (pencil_roots: the state space with a block
 * of index 2 added) to the same 1e-13 (old code, DGGEV on the raw pencil:
 * 5.1e-4 at 1e8, wrong from 1e12). */
/* The analysis of r's state space with two states of index 2 added (E =
 * [0 1; 0 0], A = I beside it: no explicit form), whose eigenvalues come
 * from the pencil (DGGEV); the caller frees it. */
static eom_analysis *pencil_analysis(const eom_result *r)
{
    int n = eom_result_dimension(r, EOM_DIM_STATES), m = eom_result_dimension(r, EOM_DIM_INPUTS);
    int p = eom_result_dimension(r, EOM_DIM_OUTPUTS), N = n + 2;
    const double *X[4] = {eom_result_matrix(r, EOM_A, NULL, NULL),
                          eom_result_matrix(r, EOM_E, NULL, NULL),
                          eom_result_matrix(r, EOM_B, NULL, NULL),
                          eom_result_matrix(r, EOM_C, NULL, NULL)};
    double *w = calloc(2 * (size_t)N * N + (size_t)N * (m + p) + 1, sizeof *w);
    double *A = w, *E = A + (size_t)N * N, *B = E + (size_t)N * N, *C = B + (size_t)N * m;
    eom_ss *ss = NULL;
    eom_analysis *an = NULL;
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0;
    for (int j = 0; w && j < n; j++) {
        for (int i = 0; i < n; i++) {
            A[i + j * N] = X[0][i + j * n];
            E[i + j * N] = X[1][i + j * n];
        }
        for (int i = 0; i < p; i++)
            C[i + j * p] = X[3][i + j * p];
    }
    for (int j = 0; w && j < m; j++)
        for (int i = 0; i < n; i++)
            B[i + j * N] = X[2][i + j * n];
    if (w) {
        E[n + (n + 1) * N] = 1.0;
        A[n + n * N] = A[n + 1 + (n + 1) * N] = 1.0;
    }
    CHECK_STATUS(w ? eom_ss_from_matrices(N, m, p, A, B, C, eom_result_matrix(r, EOM_D, NULL, NULL),
                                          E, 0, NULL, &ss)
                   : EOM_ERR_NOMEM,
                 EOM_OK);
    CHECK_STATUS(ss ? eom_analyse(ss, &o, &an) : EOM_ERR_ARGUMENT, EOM_OK);
    eom_ss_free(ss);
    free(w);
    return an;
}

/* Each nonzero root of mu (n) has one of the pencil's analysis of r within
 * tol of big (the pencil's structural zeros are not deflated: they come
 * out as round-off roots). */
static void pencil_roots(const char *name, const eom_result *r, int n, const double *mu,
                         double tol, double big)
{
    eom_analysis *an = pencil_analysis(r);
    int np = an ? eom_analysis_eigen_count(an) : 0;
    const double *l = an ? eom_analysis_eigenvalues(an) : NULL;
    CHECK_MSG(np == n, "%s (pencil): %d eigenvalues, %d well scaled", name, np, n);
    for (int i = 0; l && i < n; i++) {
        int zero = mu[2 * i] == 0.0 && mu[2 * i + 1] == 0.0;
        double d = INFINITY;
        for (int j = 0; !zero && j < np; j++)
            d = fmin(d, hypot(l[2 * j] - mu[2 * i], l[2 * j + 1] - mu[2 * i + 1]));
        CHECK_MSG(zero || d <= tol * big, "%s (pencil): eigenvalue %.15g%+.15gi off by %g", name,
                  mu[2 * i], mu[2 * i + 1], d);
    }
    eom_analysis_free(an);
}

static void stiff_car(void)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/full_car_stiffness_scale.json", EOM_TEST_DATA);
    const double factor[] = {1e8, 1e12, 1e14}, root[] = {1e4, 1e6, 1e7};
    const double tol = 1e-13;
    for (int k = 0; k < 3; k++) {
        char name[64];
        snprintf(name, sizeof name, "full car, stiffnesses times %g", factor[k]);
        eom_result *r = NULL, *ref = NULL;
        eom_json_model *model = eom_json_model_create();
        eom_system *s = NULL, *sref = NULL;
        CHECK_STATUS(eom_json_model_load_file(model, path, 0), EOM_OK);
        CHECK_STATUS(eom_json_model_set_parameter(model, "F", factor[k]), EOM_OK);
        CHECK_STATUS(eom_json_model_build(model, &s), EOM_OK);
        CHECK_STATUS(eom_json_model_set_parameter(model, "F", 1.0), EOM_OK);
        CHECK_STATUS(eom_json_model_set_parameter(model, "G", root[k]), EOM_OK);
        CHECK_STATUS(eom_json_model_build(model, &sref), EOM_OK);
        CHECK_STATUS(s ? eom_linearise(s, &r) : EOM_ERR_ARGUMENT, EOM_OK);
        CHECK_STATUS(sref ? eom_linearise(sref, &ref) : EOM_ERR_ARGUMENT, EOM_OK);
        int ns = r ? eom_result_dimension(r, EOM_DIM_STATES) : 0;
        int k1 = r ? eom_result_dimension(r, EOM_DIM_DOF) : 0, nr = 2 * k1, far = 0;
        CHECK_MSG(ref && ns == eom_result_dimension(ref, EOM_DIM_STATES) && ns > nr,
                  "%s: %d states", name, ns);
        for (int i = 0; i < ns && ref && ns == eom_result_dimension(ref, EOM_DIM_STATES); i++)
            CHECK_MSG(strcmp(eom_result_state_name(r, i), eom_result_state_name(ref, i)) == 0,
                      "%s: state %d is '%s', '%s' well scaled", name, i,
                      eom_result_state_name(r, i), eom_result_state_name(ref, i));
        const double *A = r ? eom_result_matrix(r, EOM_A, NULL, NULL) : NULL;
        const double *A1 = ref ? eom_result_matrix(ref, EOM_A, NULL, NULL) : NULL;
        for (int i = 0; A && A1 && ns > nr && i < ns; i++)
            for (int b = 0; b < 3; b++) { /* positions, velocities, the rest */
                int j0 = b ? b == 1 ? k1 : nr : 0, j1 = b ? b == 1 ? nr : ns : k1;
                double f = i >= k1 && i < nr && b < 2 ? b ? root[k] : factor[k] : 1.0, big = 0;
                for (int j = j0; j < j1; j++)
                    big = fmax(big, fabs(M_AT(A1, ns, i, j)));
                for (int j = j0; j < j1; j++)
                    if (!(fabs(M_AT(A, ns, i, j) / f - M_AT(A1, ns, i, j)) <= 1e-12 * big) &&
                        far++ < 4)
                        CHECK_MSG(0, "%s: A(%d,%d) = %.17g, %.17g times %g well scaled", name, i,
                                  j, M_AT(A, ns, i, j), M_AT(A1, ns, i, j), f);
            }
        CHECK_MSG(far == 0, "%s: %d entries of A off the well-scaled model's", name, far);
        eom_analysis *an = NULL, *a1 = NULL;
        if (r && ref) {
            CHECK_STATUS(eom_analyse_result(r, NULL, &an), EOM_OK);
            CHECK_STATUS(eom_analyse_result(ref, NULL, &a1), EOM_OK);
        }
        int n = an ? eom_analysis_eigen_count(an) : 0;
        CHECK_MSG(!an || (a1 && n == eom_analysis_eigen_count(a1)), "%s: %d eigenvalues", name, n);
        double *mu = malloc((2 * (size_t)n + 1) * sizeof *mu), *dist = malloc((n + 1) * sizeof *dist);
        double big = 0;
        for (int i = 0; an && a1 && mu && i < 2 * n; i++)
            big = fmax(big, fabs(mu[i] = eom_analysis_eigenvalues(a1)[i] * root[k]));
        CHECK(!an || (mu && dist && test_match_nearest(n, mu, eom_analysis_eigenvalues(an), dist,
                                                        NULL) == 0));
        for (int i = 0; an && mu && dist && i < n; i++)
            CHECK_MSG(dist[i] <= tol * big, "%s: eigenvalue %.15g%+.15gi off by %g", name,
                      mu[2 * i], mu[2 * i + 1], dist[i]);
        if (an && mu)
            pencil_roots(name, r, n, mu, tol, big);
        free(mu);
        free(dist);
        eom_analysis_free(an);
        eom_analysis_free(a1);
        eom_result_free(r);
        eom_result_free(ref);
        eom_system_free(s);
        eom_system_free(sref);
        eom_json_model_free(model);
    }
}

int main(void)
{
    mass_scale();
    stiff_car();
    pendulum_closed_form(2.0, 0.0, 1.0, 9.81);
    pendulum_closed_form(3.5, 0.07, 0.4, 9.81);
    pendulum_closed_form(3.5e3, 0.07e7, 400, 9.81e-3); /* other units */
    pendulum_completed();
    bad_sets();
    example_models();
    benchmark_bicycle();
    long_chain();
    return test_summary("coordinates");
}
