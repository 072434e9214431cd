/* The tyre item (issue 16.5): a lateral force F with cornering stiffness C
 * and relaxation length sigma, (sigma/V) dF/dt + F = -C v_lat / V.
 *  - sigma = 0 is the flex_point damper C/V: the yaw-plane model written
 *    with tyres equals the one written with flex points to 1e-9;
 *  - sigma > 0: the eigenvalues equal those of the same vehicle built with
 *    an actuator (force along the tyre axis at the contact point) and a
 *    body-frame lateral velocity sensor at that point, the loop closed here
 *    by the first-order lag;
 *  - the towed wheel (shimmy) against its characteristic equation, derived
 *    by hand below;
 *  - V = 0 and bad fields are errors naming the item and the field.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>

#include "eom/eom_json.h"
#include "phys_util.h"

/* The yaw-plane vehicle of examples/models/yaw_plane.json. */
#define U 20.0
#define A_F 1.189
#define B_R (2.885 - 1.189)
#define C_F 80000.0
#define C_R 60000.0
#define MASS (16975 / 9.81)
#define IZZ 3508.0

enum tyre_kind { AS_FLEX, AS_TYRE, AS_LOOP };

static const char *const tyre_names[2] = {"front tyre", "rear tyre"};

static void add_tyre_as(eom_system *s, enum tyre_kind kind, int i, double x, double c,
                        double sigma)
{
    if (kind == AS_FLEX) {
        eom_flex_point_desc d;
        eom_flex_point_init(&d);
        d.name = tyre_names[i];
        d.body1 = "chassis";
        d.body2 = "ground";
        pv3(d.location, x, 0, 0);
        d.forces = 1;
        pv3(d.axis, 0, 1, 0);
        d.damping[0] = c / U;
        CHECK(eom_add_flex_point(s, &d) == EOM_OK);
    } else if (kind == AS_TYRE) {
        eom_tyre_desc d;
        eom_tyre_init(&d);
        d.name = tyre_names[i];
        d.body1 = "chassis";
        pv3(d.location, x, 0, 0);
        pv3(d.axis, 0, 1, 0);
        d.cornering_stiffness = c;
        d.relaxation_length = sigma;
        CHECK(eom_add_tyre(s, &d) == EOM_OK);
    } else {
        /* input i pushes body1 along +y at the contact point (the ends
         * pushed apart, location2 behind the axis), output i reads the
         * body-frame velocity of that point along +y (the stretch rate of
         * the line from location2 to location1) */
        eom_actuator_desc a;
        eom_actuator_init(&a);
        a.name = tyre_names[i];
        a.body1 = "chassis";
        a.body2 = "ground";
        pv3(a.location1, x, 0, 0);
        pv3(a.location2, x, -0.1, 0);
        CHECK(eom_add_actuator(s, &a) == EOM_OK);
        eom_sensor_desc v;
        eom_sensor_init(&v);
        v.body1 = "chassis";
        v.body2 = "ground";
        pv3(v.location1, x, 0, 0);
        pv3(v.location2, x, -0.1, 0);
        v.order = 2;
        v.frame = 0;
        v.gain = 1;
        CHECK(eom_add_sensor(s, &v) == EOM_OK);
    }
}

static eom_system *vehicle(enum tyre_kind kind, double sigma, double speed)
{
    eom_system *s = eom_system_create("yaw plane");
    eom_body_desc b;
    eom_body_init(&b);
    b.name = "chassis";
    b.mass = MASS;
    pv3(b.momentsofinertia, 0, 0, IZZ);
    pv3(b.velocity, speed, 0, 0);
    CHECK(eom_add_body(s, &b) == EOM_OK);
    add_tyre_as(s, kind, 0, A_F, C_F, sigma);
    add_tyre_as(s, kind, 1, -B_R, C_R, sigma);
    p_rigid(s, "road", "chassis", "ground", 0, 0, 0, 1, 2, 0, 0, 1);
    eom_nh_point_desc n;
    eom_nh_point_init(&n);
    n.name = "speed";
    n.body1 = "chassis";
    n.body2 = "ground";
    n.forces = 1;
    pv3(n.location, 0, 0, 0);
    pv3(n.axis, 1, 0, 0);
    CHECK(eom_add_nh_point(s, &n) == EOM_OK);
    return s;
}

static eom_result *linearised(eom_system *s, const char *what)
{
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    CHECK_MSG(st == EOM_OK, "%s: %s", what, eom_errmsg(s));
    return r;
}

/* Every matrix of a equals b's to rtol of its largest entry. */
static void check_same_matrices(const eom_result *a, const eom_result *b, double rtol,
                                const char *what)
{
    for (int k = EOM_A; k <= EOM_E; k++) {
        int ra, ca, rb, cb;
        const double *x = eom_result_matrix(a, k, &ra, &ca), *y = eom_result_matrix(b, k, &rb, &cb);
        CHECK_MSG(ra == rb && ca == cb, "%s: matrix %d is %dx%d, not %dx%d", what, k, ra, ca, rb,
                  cb);
        if (ra != rb || ca != cb)
            continue;
        double big = 0, diff = 0;
        for (int i = 0; i < ra * ca; i++) {
            big = fmax(big, fabs(y[i]));
            diff = fmax(diff, fabs(x[i] - y[i]));
        }
        CHECK_MSG(diff <= rtol * big, "%s: matrix %d differs by %g (largest %g)", what, k, diff,
                  big);
    }
}

/* The two sets hold the same eigenvalues, each to rtol of its modulus. */
static void check_same_eigs(const test_eig *x, const test_eig *y, double rtol, const char *what)
{
    CHECK_MSG(x->n == y->n, "%s: %d eigenvalues, expected %d", what, x->n, y->n);
    for (int i = 0; i < y->n; i++)
        CHECK_EIG(x, y->re[i], y->im[i], rtol, 0);
}

static void test_no_lag_is_damper(void)
{
    eom_system *t = vehicle(AS_TYRE, 0, U), *f = vehicle(AS_FLEX, 0, U);
    eom_result *rt = linearised(t, "tyres"), *rf = linearised(f, "flex points");
    if (rt && rf) {
        CHECK(eom_result_dimension(rt, EOM_DIM_STATES) == eom_result_dimension(rf, EOM_DIM_STATES));
        check_same_matrices(rt, rf, 1e-9, "sigma = 0");
    }
    eom_result_free(rt);
    eom_result_free(rf);
    eom_system_free(t);
    /* sigma -> 0: the slow roots tend to the damper's (the lag adds one
     * fast root -V/sigma per tyre) */
    t = vehicle(AS_TYRE, 1e-7, U);
    rt = linearised(t, "short lag");
    rf = linearised(f, "flex points");
    if (rt && rf) {
        test_eig et, ef;
        int removed;
        test_eigenvalues_deflated(rt, 1e-8, 1e-12, &et, &removed);
        test_eigenvalues_deflated(rf, 1e-8, 1e-12, &ef, &removed);
        int slow = 0;
        for (int i = 0; i < et.n; i++)
            slow += hypot(et.re[i], et.im[i]) < 1e3;
        CHECK_MSG(slow == ef.n && et.n == ef.n + 2, "%d slow of %d roots, damper %d", slow, et.n,
                  ef.n);
        for (int i = 0; i < ef.n; i++)
            CHECK_EIG(&et, ef.re[i], ef.im[i], 1e-5, 0);
    }
    eom_result_free(rt);
    eom_result_free(rf);
    eom_system_free(t);
    eom_system_free(f);
}

/* The open loop (E, A, B, C, D) with inputs and outputs in tyre order,
 * closed by (sigma/V) F' = -F - (C/V) y, u = F. */
static void close_loop(const eom_result *r, const double *cs, double sigma, double **Ac,
                       double **Ec, int *nc)
{
    int n, ni, no;
    const double *A = eom_result_matrix(r, EOM_A, &n, NULL), *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    const double *B = eom_result_matrix(r, EOM_B, NULL, &ni), *C = eom_result_matrix(r, EOM_C, &no, NULL);
    const double *D = eom_result_matrix(r, EOM_D, NULL, NULL);
    int m = n + ni;
    double *a = calloc((size_t)m * m, sizeof *a), *e = calloc((size_t)m * m, sizeof *e);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            a[i + (size_t)j * m] = A[i + (size_t)j * n];
            e[i + (size_t)j * m] = E[i + (size_t)j * n];
        }
    for (int k = 0; k < ni; k++) {
        int row = n + k, col = n + k;
        for (int i = 0; i < n; i++)
            a[i + (size_t)col * m] = B[i + (size_t)k * n];
        for (int j = 0; j < n; j++)
            a[row + (size_t)j * m] = -cs[k] / U * C[k + (size_t)j * no];
        for (int l = 0; l < ni; l++)
            a[row + (size_t)(n + l) * m] = -cs[k] / U * D[k + (size_t)l * no];
        a[row + (size_t)col * m] -= 1.0;
        e[row + (size_t)col * m] = sigma / U;
    }
    *Ac = a;
    *Ec = e;
    *nc = m;
}

static void test_lag_is_closed_loop(double sigma)
{
    eom_system *t = vehicle(AS_TYRE, sigma, U), *l = vehicle(AS_LOOP, sigma, U);
    eom_result *rt = linearised(t, "tyres"), *rl = linearised(l, "actuators and sensors");
    if (rt && rl) {
        CHECK(eom_result_dimension(rt, EOM_DIM_STATES) ==
              eom_result_dimension(rl, EOM_DIM_STATES));
        const double cs[2] = {C_F, C_R};
        double *a, *e;
        int m, removed;
        close_loop(rl, cs, sigma, &a, &e, &m);
        test_eig et, el;
        test_eigenvalues_deflated(rt, 1e-8, 1e-12, &et, &removed);
        test_pencil_eigenvalues(m, a, e, 1e-8, 1e-12, &el, &removed);
        CHECK_MSG(et.n >= 4, "%d eigenvalues", et.n);
        check_same_eigs(&et, &el, 1e-10, "sigma > 0");
        free(a);
        free(e);
    }
    eom_result_free(rt);
    eom_result_free(rl);
    eom_system_free(t);
    eom_system_free(l);
}

/* ---- the towed wheel (examples/models/shimmy_tyre.json) ----
 *
 * A body (mass m, yaw inertia I) moves at V along x, held laterally by a
 * spring k at x = b and by a tyre (C, sigma) at x = -a.  With y the lateral
 * displacement, psi the yaw angle, v and r the body-frame lateral velocity
 * and yaw rate:
 *   y' = v + V psi,   psi' = r,
 *   m (v' + V r) = -k (y + b psi) + F,
 *   I r' = -k b (y + b psi) - a F,
 *   (sigma/V) F' + F = -(C/V) (v - a r).
 * In Laplace terms v = s Y - V Psi, r = s Psi, and the lateral equation
 * gives F = P Y + Q Psi with P = m s^2 + k, Q = k b (the m V r terms
 * cancel).  The yaw equation and the lag law then read
 *   (k b + a P) Y + (I s^2 + k b^2 + a Q) Psi = 0,
 *   ((tau s + 1) P + c s) Y + ((tau s + 1) Q - c (V + a s)) Psi = 0,
 * with tau = sigma/V and c = C/V, so the characteristic equation is
 *   (k b + a P) ((tau s + 1) Q - c (V + a s))
 *     - (I s^2 + k b^2 + a Q) ((tau s + 1) P + c s) = 0,
 * of degree 5 (4 when sigma = 0); x and its rate add two zero roots. */

typedef struct poly {
    int deg;
    double c[8]; /* c[i] s^i */
} poly;

static poly pmul(poly x, poly y)
{
    poly z = {x.deg + y.deg, {0}};
    for (int i = 0; i <= x.deg; i++)
        for (int j = 0; j <= y.deg; j++)
            z.c[i + j] += x.c[i] * y.c[j];
    return z;
}

static poly padd(poly x, poly y, double sy)
{
    poly z = {x.deg > y.deg ? x.deg : y.deg, {0}};
    for (int i = 0; i <= z.deg; i++)
        z.c[i] = (i <= x.deg ? x.c[i] : 0) + sy * (i <= y.deg ? y.c[i] : 0);
    while (z.deg > 0 && z.c[z.deg] == 0)
        z.deg--;
    return z;
}

/* Roots of p by the eigenvalues of its companion matrix. */
static void proots(poly p, test_eig *out)
{
    int n = p.deg;
    double Cm[64] = {0}, wr[8], wi[8];
    for (int i = 0; i < n; i++) {
        Cm[0 + i * n] = -p.c[n - 1 - i] / p.c[n];
        if (i + 1 < n)
            Cm[(i + 1) + i * n] = 1.0;
    }
    LAPACKE_dhseqr(LAPACK_COL_MAJOR, 'E', 'N', n, 1, n, Cm, n, wr, wi, NULL, 1);
    out->n = n;
    for (int i = 0; i < n; i++) {
        out->re[i] = wr[i];
        out->im[i] = wi[i];
    }
}

static void test_shimmy(double sigma)
{
    double m = 2, l = 3, Iz = 0.21 * m * l * l, a = 0.25 * l, b = l - a, V = l, k = 0.3 * m;
    double C = 20, tau = sigma / V, c = C / V;
    poly P = {2, {k, 0, m}}, Q = {0, {k * b}}, lag = {1, {1, tau}};
    poly kb_aP = padd((poly){0, {k * b}}, P, a);
    poly yaw = padd((poly){2, {k * b * b, 0, Iz}}, Q, a);
    poly lagQ = padd(pmul(lag, Q), (poly){1, {c * V, c * a}}, -1.0);
    poly lagP = padd(pmul(lag, P), (poly){1, {0, c}}, 1.0);
    poly chi = padd(pmul(kb_aP, lagQ), pmul(yaw, lagP), -1.0);
    CHECK(chi.deg == (sigma > 0 ? 5 : 4));
    test_eig hand;
    proots(chi, &hand);

    char *path = NULL;
    const char *data = getenv("EOM_TEST_DATA");
    eom_json_model *jm = eom_json_model_create();
    size_t len = strlen(data ? data : EOM_TEST_DATA) + 64;
    path = malloc(len);
    snprintf(path, len, "%s/models/shimmy_tyre.json", data ? data : EOM_TEST_DATA);
    eom_system *s = NULL;
    int st = eom_json_model_load_file(jm, path, 0);
    CHECK_MSG(st == EOM_OK, "%s: %s", path, eom_json_errmsg(jm));
    if (!st)
        st = eom_json_model_set_parameter(jm, "sigma", sigma);
    if (!st)
        st = eom_json_model_build(jm, &s);
    CHECK_MSG(st == EOM_OK, "shimmy_tyre: %s", eom_json_errmsg(jm));
    eom_result *r = s ? linearised(s, "shimmy") : NULL;
    if (r) {
        test_eig ev;
        int removed;
        test_eigenvalues_deflated(r, 1e-8, 1e-12, &ev, &removed);
        CHECK_MSG(removed == 2, "%d zero roots deflated, expected 2 (x and its rate)", removed);
        check_same_eigs(&ev, &hand, 1e-10, "shimmy");
    }
    eom_result_free(r);
    eom_system_free(s);
    eom_json_model_free(jm);
    free(path);
}

/* The yaw-plane example written with tyres, sigma = 0, equals the one
 * written with flex points (both files in tests/data/models). */
static void test_examples_agree(void)
{
    const char *data = getenv("EOM_TEST_DATA");
    char path[2][512];
    snprintf(path[0], sizeof path[0], "%s/models/yaw_plane_tyre.json", data ? data : EOM_TEST_DATA);
    snprintf(path[1], sizeof path[1], "%s/models/yaw_plane.json", data ? data : EOM_TEST_DATA);
    const char *names[1] = {"sigma"};
    double zero = 0;
    eom_system *s[2] = {NULL, NULL};
    char err[512];
    CHECK_MSG(eom_json_load_file(path[0], 0, 1, names, &zero, &s[0], err, sizeof err) == EOM_OK,
              "%s", err);
    CHECK_MSG(eom_json_load_file(path[1], 0, 0, NULL, NULL, &s[1], err, sizeof err) == EOM_OK,
              "%s", err);
    eom_result *r0 = s[0] ? linearised(s[0], "tyre example") : NULL;
    eom_result *r1 = s[1] ? linearised(s[1], "flex example") : NULL;
    if (r0 && r1)
        check_same_matrices(r0, r1, 1e-9, "yaw_plane_tyre (sigma = 0) and yaw_plane");
    eom_result_free(r0);
    eom_result_free(r1);
    eom_system_free(s[0]);
    eom_system_free(s[1]);
}

static void expect_error(eom_system *s, int status, const char *field)
{
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    CHECK_MSG(st == status, "status %d, expected %d (%s)", st, status, eom_errmsg(s));
    CHECK_CONTAINS(eom_errmsg(s), "front tyre");
    CHECK_CONTAINS(eom_errmsg(s), field);
    CHECK(r == NULL);
    eom_system_free(s);
}

static void test_errors(void)
{
    expect_error(vehicle(AS_TYRE, 0.5, 0), EOM_ERR_INVALID_VALUE, "V = 0");
    eom_system *s = vehicle(AS_TYRE, -0.1, U);
    expect_error(s, EOM_ERR_INVALID_VALUE, "'relaxation_length'");
    s = eom_system_create("bad stiffness");
    eom_body_desc b;
    eom_body_init(&b);
    b.name = "chassis";
    b.mass = 1;
    pv3(b.velocity, 1, 0, 0);
    CHECK(eom_add_body(s, &b) == EOM_OK);
    add_tyre_as(s, AS_TYRE, 0, 1, 0, 0);
    expect_error(s, EOM_ERR_INVALID_VALUE, "'cornering_stiffness'");
}

int main(void)
{
    test_no_lag_is_damper();
    test_lag_is_closed_loop(0.5);
    test_lag_is_closed_loop(3.0);
    test_shimmy(0.3);
    test_shimmy(0);
    test_examples_agree();
    test_errors();
    return test_summary("core_tyre");
}
