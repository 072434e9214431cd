/* Structural zeros decided invariantly (issue 13, item 1):
 * - unit scaling: one model built in SI and in mm/g/ms (lengths x 1e3,
 *   masses x 1e3, times x 1e3, every derived quantity converted with
 *   them) has the same eigenvalues after conversion (lambda_SI =
 *   1e3 lambda_mm), to 1e-10 of the largest modulus, for a stiff
 *   oscillator, a compound pendulum and the benchmark bicycle (with the
 *   same number of structural zeros), the bicycle also in m/g/ks; and
 *   the bicycle in 27 unit systems against its closed form (Meijaard et
 *   al.'s M, C1, K0, K2 from their formulas, computed in the test);
 * - a chain of 640 hinged bodies keeps its lowest pair (no structural
 *   zero: it is a cantilever), equal to the smallest finite generalised
 *   eigenvalue of its own (A, E) by LAPACKE_dggevx in the test, within
 *   that solver's own error bound;
 * - each in the physical and in the orthonormal coordinates (issue 15),
 *   with the same number of structural zeros in both.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/chain_model.h"
#include "eom/eom_analysis.h"
#include "test_util.h"

/* Factors from SI to the scaled units: length, mass, time. */
typedef struct units {
    double l, m, t;
} units;

static double inertia(const units *u) { return u->m * u->l * u->l; }
static double accel(const units *u) { return u->l / (u->t * u->t); }
static double force_per_length(const units *u) { return u->m / (u->t * u->t); }
static double torque_per_rad(const units *u) { return inertia(u) / (u->t * u->t); }

static void set3(double d[3], double x, double y, double z)
{
    d[0] = x;
    d[1] = y;
    d[2] = z;
}

/* Body of mass m at (x, 0, z) (SI), principal inertias and the izx
 * product, forward speed v, spin about y; with its weight. */
static void body(eom_system *s, const units *u, const char *name, double m, double x, double z,
                 const double in[4], double v, double spin)
{
    eom_body_desc b;
    eom_body_init(&b);
    b.name = name;
    b.mass = m * u->m;
    set3(b.location, x * u->l, 0, z * u->l);
    double f = inertia(u);
    set3(b.momentsofinertia, in[0] * f, in[1] * f, in[2] * f);
    set3(b.productsofinertia, 0, 0, in[3] * f);
    set3(b.velocity, v * u->l / u->t, 0, 0);
    set3(b.angular_velocity, 0, spin / u->t, 0);
    CHECK_STATUS(eom_add_body(s, &b), EOM_OK);
    eom_weight_desc w;
    eom_weight_init(&w);
    w.body = name;
    set3(w.g, 0, 0, 9.81 * accel(u));
    CHECK_STATUS(eom_add_weight(s, &w), EOM_OK);
}

/* The fields common to eom_rigid_point_desc and eom_nh_point_desc (two
 * types with the same members). */
#define FILL_POINT(d, u, name_, b1, b2, x, z, f, mo, ax)                                       \
    do {                                                                                       \
        (d).name = (name_);                                                                    \
        (d).body1 = (b1);                                                                      \
        (d).body2 = (b2);                                                                      \
        set3((d).location, (x) * (u)->l, 0, (z) * (u)->l);                                     \
        (d).forces = (f);                                                                      \
        (d).moments = (mo);                                                                    \
        set3((d).axis, (ax)[0], (ax)[1], (ax)[2]);                                             \
    } while (0)

static void point(eom_system *s, const units *u, int nh, const char *name, const char *b1,
                  const char *b2, double x, double z, int f, int mo, const double ax[3])
{
    if (nh) {
        eom_nh_point_desc q;
        eom_nh_point_init(&q);
        FILL_POINT(q, u, name, b1, b2, x, z, f, mo, ax);
        CHECK_STATUS(eom_add_nh_point(s, &q), EOM_OK);
    } else {
        eom_rigid_point_desc p;
        eom_rigid_point_init(&p);
        FILL_POINT(p, u, name, b1, b2, x, z, f, mo, ax);
        CHECK_STATUS(eom_add_rigid_point(s, &p), EOM_OK);
    }
}

static const double Y[3] = {0, 1, 0}, Z[3] = {0, 0, 1}, X[3] = {1, 0, 0};

/* 10 g on a 2e9 N/m spring along z (71 kHz). */
static eom_system *stiff_oscillator(const units *u)
{
    eom_system *s = eom_system_create("stiff");
    const double in[4] = {1e-6, 1e-6, 1e-6, 0};
    body(s, u, "mass", 0.01, 0, 0, in, 0, 0);
    point(s, u, 0, "slider", "mass", "ground", 0, 0, 2, 3, Z);
    eom_flex_point_desc f;
    eom_flex_point_init(&f);
    f.name = "spring";
    f.body1 = "mass";
    f.body2 = "ground";
    f.forces = 1;
    set3(f.location, 0, 0, 0);
    set3(f.axis, 0, 0, 1);
    f.stiffness[0] = 2e9 * force_per_length(u);
    CHECK_STATUS(eom_add_flex_point(s, &f), EOM_OK);
    return s;
}

/* A 1.2 m bar hinged 0.2 m from one end, hanging under gravity. */
static eom_system *compound_pendulum(const units *u)
{
    eom_system *s = eom_system_create("pendulum");
    const double in[4] = {0.4, 0.3, 0.01, 0};
    body(s, u, "bar", 2.5, 0, 0.4, in, 0, 0); /* z down: below the hinge */
    point(s, u, 0, "hinge", "bar", "ground", 0, 0, 3, 2, Y);
    return s;
}

/* The benchmark bicycle at 4 m/s (tests/core/bicycle_model.h in units u),
 * with a steer torsion spring so that a torque-per-angle quantity is
 * scaled too. */
static eom_system *bicycle(const units *u)
{
    const double rake = 3.14159265358979323846 / 10, v = 4.0;
    const double head[3] = {sin(rake), 0, cos(rake)};
    eom_system *s = eom_system_create("bicycle");
    const double frame[4] = {9.2, 11, 2.8, -2.4}, fork[4] = {0.05892, 0.06, 0.00708, 0.00756};
    const double fw[4] = {0.1405, 0.28, 0.1405, 0}, rw[4] = {0.0603, 0.12, 0.0603, 0};
    body(s, u, "frame", 85, 0.3, -0.9, frame, v, 0);
    body(s, u, "fork", 4, 0.9, -0.7, fork, v, 0);
    body(s, u, "front-wheel", 3, 1.02, -0.35, fw, v, -v / 0.35);
    body(s, u, "rear-wheel", 2, 0, -0.3, rw, v, -v / 0.3);
    double hx = 1.1 - 0.8 * sin(rake), hz = -0.8 * cos(rake);
    point(s, u, 0, "head", "frame", "fork", hx, hz, 3, 2, head);
    point(s, u, 0, "rear axle", "frame", "rear-wheel", 0, -0.3, 3, 2, Y);
    point(s, u, 0, "front axle", "fork", "front-wheel", 1.02, -0.35, 3, 2, Y);
    point(s, u, 0, "rear road", "rear-wheel", "ground", 0, 0, 2, 0, Y);
    point(s, u, 0, "front road", "front-wheel", "ground", 1.02, 0, 2, 0, Y);
    point(s, u, 1, "front tire", "front-wheel", "ground", 1.02, 0, 1, 0, Y);
    point(s, u, 1, "rear tire", "rear-wheel", "ground", 0, 0, 1, 0, Y);
    point(s, u, 0, "speed", "frame", "ground", 0.3, -0.9, 1, 0, X);
    eom_spring_desc t;
    eom_spring_init(&t);
    t.name = "steer spring";
    t.body1 = "frame";
    t.body2 = "fork";
    t.twist = 1;
    t.stiffness = 5.0 * torque_per_rad(u);
    set3(t.location1, hx * u->l, 0, hz * u->l);
    set3(t.location2, (1.1 - 0.55 * sin(rake)) * u->l, 0, -0.55 * cos(rake) * u->l);
    CHECK_STATUS(eom_add_spring(s, &t), EOM_OK);
    return s;
}

/* The states of every run (eom_system_set_coordinates): the checks hold
 * in both. */
static const int coordinates[2] = {EOM_COORDINATES_PHYSICAL, EOM_COORDINATES_ORTHONORMAL};
static const char *const coordinates_name[2] = {"physical", "orthonormal"};

static eom_analysis *analyse(eom_system *s, int which)
{
    eom_result *res = NULL;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_system_set_coordinates(s, which), EOM_OK);
    int st = eom_linearise(s, &res);
    CHECK_MSG(st == EOM_OK, "eom_linearise: %s", eom_errmsg(s));
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0;
    if (!st)
        CHECK_STATUS(eom_analyse_result(res, &o, &an), EOM_OK);
    eom_result_free(res);
    eom_system_free(s);
    return an;
}

/* The model in SI and in the units mm (mm/g/ms, for instance), states
 * chosen by which: the same eigenvalues after conversion, to rtol of the
 * largest modulus.  Returns the number of structural zeros (-1 on
 * failure). */
static int check_scaling_in(const char *name, eom_system *(*build)(const units *), const units *to,
                            double rtol, int which)
{
    int nstruct = -1;
    const units si = {1, 1, 1}, mm = *to;
    eom_analysis *a = analyse(build(&si), which), *b = analyse(build(&mm), which);
    CHECK(a && b);
    if (!a || !b)
        goto done;
    int n = eom_analysis_eigen_count(a);
    CHECK_MSG(n == eom_analysis_eigen_count(b) && n > 0, "%s: %d vs %d eigenvalues", name, n,
              eom_analysis_eigen_count(b));
    CHECK_MSG(eom_analysis_structural_zeros(a) == eom_analysis_structural_zeros(b),
              "%s: %d vs %d structural zeros", name, eom_analysis_structural_zeros(a),
              eom_analysis_structural_zeros(b));
    const double *la = eom_analysis_eigenvalues(a), *lb = eom_analysis_eigenvalues(b);
    double big = 0.0, worst = 0.0;
    for (int i = 0; i < n; i++)
        big = fmax(big, hypot(la[2 * i], la[2 * i + 1]));
    /* each converted root against its nearest SI root (the order of a
     * pair of equal modulus may differ) */
    for (int i = 0; n == eom_analysis_eigen_count(b) && i < n; i++) {
        double near = INFINITY;
        for (int j = 0; j < n; j++)
            near = fmin(near, hypot(la[2 * j] - mm.t * lb[2 * i], la[2 * j + 1] - mm.t * lb[2 * i + 1]));
        worst = fmax(worst, near);
    }
    CHECK_MSG(big > 0.0 && worst <= rtol * big,
              "%s in units (%g, %g, %g): eigenvalues differ by %.3g of %.3g", name, mm.l, mm.m,
              mm.t, worst, big);
    nstruct = eom_analysis_structural_zeros(a);
done:
    eom_analysis_free(a);
    eom_analysis_free(b);
    return nstruct;
}

/* check_scaling_in in both coordinates, with the same structural zeros. */
static void check_scaling(const char *name, eom_system *(*build)(const units *), const units *to,
                          double rtol)
{
    int nstruct[2];
    for (int c = 0; c < 2; c++) {
        char label[128];
        snprintf(label, sizeof label, "%s (%s)", name, coordinates_name[c]);
        nstruct[c] = check_scaling_in(label, build, to, rtol, coordinates[c]);
    }
    CHECK_MSG(nstruct[0] == nstruct[1] && nstruct[0] >= 0, "%s: %d structural zeros (physical), "
              "%d (orthonormal)", name, nstruct[0], nstruct[1]);
}

/* The bicycle's four roots in closed form (SI): the linearised Whipple
 * model M q'' + v C1 q' + (g K0 + v^2 K2 + diag(0, k)) q = 0 in roll and
 * steer, its matrices from the benchmark's formulas (Meijaard et al.
 * 2007, appendix A) for the parameters of bicycle() above, k the steer
 * spring; the 4 x 4 first-order matrix by LAPACKE_dgeev into re, im. */
static void bicycle_closed_form(double v, double k, double re[4], double im[4])
{
    const double w = 1.02, c = 0.08, lam = 3.14159265358979323846 / 10, g = 9.81;
    const double rR = 0.3, mR = 2, IRxx = 0.0603, IRyy = 0.12, rF = 0.35, mF = 3,
                 IFxx = 0.1405, IFyy = 0.28;
    const double xB = 0.3, zB = -0.9, mB = 85, IBxx = 9.2, IBzz = 2.8, IBxz = 2.4;
    const double xH = 0.9, zH = -0.7, mH = 4, IHxx = 0.05892, IHzz = 0.00708, IHxz = -0.00756;
    double sl = sin(lam), cl = cos(lam), mT = mR + mB + mH + mF;
    double xT = (xB * mB + xH * mH + w * mF) / mT;
    double zT = (-rR * mR + zB * mB + zH * mH - rF * mF) / mT;
    double ITxx = IRxx + IBxx + IHxx + IFxx + mR * rR * rR + mB * zB * zB + mH * zH * zH +
                  mF * rF * rF;
    double ITxz = IBxz + IHxz - mB * xB * zB - mH * xH * zH + mF * w * rF;
    double ITzz = IRxx + IBzz + IHzz + IFxx + mB * xB * xB + mH * xH * xH + mF * w * w;
    double mA = mH + mF, xA = (xH * mH + w * mF) / mA, zA = (zH * mH - rF * mF) / mA;
    double IAxx = IHxx + IFxx + mH * (zH - zA) * (zH - zA) + mF * (rF + zA) * (rF + zA);
    double IAxz = IHxz - mH * (xH - xA) * (zH - zA) + mF * (w - xA) * (rF + zA);
    double IAzz = IHzz + IFxx + mH * (xH - xA) * (xH - xA) + mF * (w - xA) * (w - xA);
    double uA = (xA - w - c) * cl - zA * sl, mu = c / w * cl;
    double IAll = mA * uA * uA + IAxx * sl * sl + 2 * IAxz * sl * cl + IAzz * cl * cl;
    double IAlx = -mA * uA * zA + IAxx * sl + IAxz * cl;
    double IAlz = mA * uA * xA + IAxz * sl + IAzz * cl;
    double SF = IFyy / rF, ST = IRyy / rR + SF, SA = mA * uA + mu * mT * xT;
    double M[2][2] = {{ITxx, IAlx + mu * ITxz},
                      {IAlx + mu * ITxz, IAll + 2 * mu * IAlz + mu * mu * ITzz}};
    double K[2][2] = {{g * mT * zT, -g * SA + v * v * (ST - mT * zT) * cl / w},
                      {-g * SA, -g * SA * sl + v * v * (SA + SF * sl) * cl / w + k}};
    double C[2][2] = {{0, v * (mu * ST + SF * cl + ITxz * cl / w - mu * mT * zT)},
                      {-v * (mu * ST + SF * cl), v * (IAlz * cl / w + mu * (SA + ITzz * cl / w))}};
    double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    double Mi[2][2] = {{M[1][1] / det, -M[0][1] / det}, {-M[1][0] / det, M[0][0] / det}};
    double S[16] = {0}; /* column-major [[0, I], [-Mi K, -Mi C]] */
    S[0 + 2 * 4] = S[1 + 3 * 4] = 1.0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            for (int l = 0; l < 2; l++) {
                S[2 + i + j * 4] -= Mi[i][l] * K[l][j];
                S[2 + i + (2 + j) * 4] -= Mi[i][l] * C[l][j];
            }
    CHECK(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', 4, S, 4, re, im, NULL, 1, NULL, 1) == 0);
}

/* The bicycle in units u, states chosen by which, against its closed
 * form: each closed-form root (converted) has an analysed root within rtol
 * of the largest modulus. */
static void check_bicycle_closed_form(const units *u, double rtol, int which)
{
    double re[4], im[4], big = 0.0, worst = 0.0;
    bicycle_closed_form(4.0, 5.0, re, im);
    eom_analysis *an = analyse(bicycle(u), which);
    int n = eom_analysis_eigen_count(an);
    const double *l = eom_analysis_eigenvalues(an);
    CHECK(an && n == 6);
    for (int i = 0; i < 4; i++)
        big = fmax(big, hypot(re[i], im[i]));
    for (int i = 0; i < 4 && l; i++) {
        double near = INFINITY;
        for (int j = 0; j < n; j++)
            near = fmin(near, hypot(u->t * l[2 * j] - re[i], u->t * l[2 * j + 1] - im[i]));
        worst = fmax(worst, near);
    }
    CHECK_MSG(worst <= rtol * big,
              "bicycle in units (%g, %g, %g), %s: %.3g of %.3g from the closed form", u->l,
              u->m, u->t, which == EOM_COORDINATES_PHYSICAL ? "physical" : "orthonormal", worst,
              big);
    eom_analysis_free(an);
}

/* Smallest-modulus finite generalised eigenvalue of (A, E) by dggevx (no
 * balancing), its |Im| in *im and LAPACK's error bound of it,
 * eps ||(A, E)||_F / rconde, in *bound. */
static double lowest_pencil_root(const eom_result *res, double *im, double *bound)
{
    int n;
    const double *A = eom_result_matrix(res, EOM_A, &n, NULL);
    const double *E = eom_result_matrix(res, EOM_E, NULL, NULL);
    size_t nn = (size_t)n * n;
    double *a = malloc(sizeof *a * (4 * nn + 8 * (size_t)n)), *e = a + nn, *vl = e + nn;
    double *vr = vl + nn, *ar = vr + nn, *ai = ar + n, *be = ai + n, *ls = be + n, *rs = ls + n;
    double *rce = rs + n, *rcv = rce + n, best = INFINITY, abn, bbn;
    lapack_int ilo, ihi;
    memcpy(a, A, sizeof *a * nn);
    memcpy(e, E, sizeof *e * nn);
    CHECK(LAPACKE_dggevx(LAPACK_COL_MAJOR, 'N', 'V', 'V', 'E', n, a, n, e, n, ar, ai, be, vl, n,
                         vr, n, &ilo, &ihi, ls, rs, &abn, &bbn, rce, rcv) == 0);
    for (int i = 0; i < n; i++) {
        double r = hypot(ar[i], ai[i]) / fabs(be[i]);
        if (be[i] != 0.0 && r < best) {
            best = r;
            *im = fabs(ai[i] / be[i]);
            *bound = DBL_EPSILON * hypot(abn, bbn) / rce[i];
        }
    }
    free(a);
    return best;
}

/* The chain's lowest natural frequency from its closed form (tests/perf/
 * test_partition.c's: M' = m Jz^T Jz + (m l^2 / 12) I, K' = k tridiag(-1,
 * 2, -1) with its last diagonal entry k, in the link rotations): the
 * largest mu of M' v = mu K' v (K' well conditioned: dsygv's Cholesky is
 * of it), omega = 1 / sqrt(mu). */
static double chain_lowest_omega(int n, double l, double m, double k)
{
    double *M = calloc((size_t)n * n, sizeof *M), *K = calloc((size_t)n * n, sizeof *K);
    double *w = malloc(sizeof *w * (size_t)n), omega = NAN;
    for (int i = 0; M && K && w && i < n; i++) {
        for (int j = 0; j < n; j++) { /* (Jz^T Jz)_ij = sum_r Jz_ri Jz_rj */
            double s = 0;
            for (int r = i > j ? i : j; r < n; r++)
                s += (r == i ? l / 2 : l) * (r == j ? l / 2 : l);
            M[i + (size_t)j * n] = m * s + (i == j ? m * l * l / 12 : 0.0);
        }
        K[i + (size_t)i * n] = i == n - 1 ? k : 2 * k;
        if (i > 0)
            K[i + (size_t)(i - 1) * n] = K[i - 1 + (size_t)i * n] = -k;
    }
    if (M && K && w && LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', n, M, n, K, n, w) == 0)
        omega = 1.0 / sqrt(w[n - 1]);
    free(M);
    free(K);
    free(w);
    return omega;
}

static void test_chain(int which)
{
    eom_system *s = chain_build(640, 0.5, 1.0, 1000.0);
    eom_result *res = NULL;
    CHECK_STATUS(eom_system_set_coordinates(s, which), EOM_OK);
    CHECK_STATUS(eom_linearise(s, &res), EOM_OK);
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0;
    eom_analysis *an = NULL;
    if (res)
        CHECK_STATUS(eom_analyse_result(res, &o, &an), EOM_OK);
    if (an) {
        double im = 0.0, bound = 0.0, r = lowest_pencil_root(res, &im, &bound);
        const double *l = eom_analysis_eigenvalues(an);
        CHECK_MSG(eom_analysis_structural_zeros(an) == 0, "chain: %d structural zeros",
                  eom_analysis_structural_zeros(an));
        /* the lowest pair (Im > 0 first) within 4 times dggevx's own
         * error bound of its root (orthonormal: 1.8e-9, 3.3e-6 relative:
         * the pencil is that ill-conditioned; measured difference 2.1e-9).
         * In physical coordinates (absolute angles) the pencil is well
         * conditioned (bound 7.6e-12) but the mass matrix is not, and the
         * explicit A's round-off is the larger: its own bound (5e-7) is
         * added (docs/analysis.md, known limit). */
        /* Since docs/reliability.md finding 23 the structured path's N1 is
         * weighted (chain_640's length 128), and the orthonormal pencil is
         * well conditioned too (dggevx's bound 1.95e-12, its root the
         * closed form's to 1e-11): the explicit A's bound is added in both
         * states, and the closed form below bounds the analysis' own
         * error. */
        double tol = 4.0 * bound + 4.0 * eom_analysis_eigen_property(an, EOM_EIGEN_ERROR_BOUND)[0];
        CHECK_MSG(fabs(hypot(l[0], l[1]) - r) <= tol && fabs(l[1] - im) <= tol,
                  "chain: lowest root %.10g%+.10gi, dggevx %.10g (bound %.3g)", l[0], l[1], r,
                  bound);
        CHECK_CLOSE(l[1], 5.42e-4, 1e-3, 0.0);
        /* the closed form: 5.42054211123e-4; measured 9.5e-6 relative off
         * in orthonormal states and 2.0e-6 in physical ones (unweighted:
         * 1.0e-5 and 4.7e-5) */
        double omega = chain_lowest_omega(640, 0.5, 1.0, 1000.0);
        CHECK_MSG(fabs(hypot(l[0], l[1]) - omega) <= 2e-5 * omega,
                  "chain: lowest root %.12g%+.12gi, the closed form's %.12g (%.3g relative)", l[0],
                  l[1], omega, fabs(hypot(l[0], l[1]) - omega) / omega);
    }
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(s);
}

int main(void)
{
    const units mm_g_ms = {1e3, 1e3, 1e3}, m_g_ks = {1, 1e3, 1e-3};
    check_scaling("stiff oscillator", stiff_oscillator, &mm_g_ms, 1e-10);
    check_scaling("compound pendulum", compound_pendulum, &mm_g_ms, 1e-10);
    /* measured 2e-12 (1.6e-10 before the explicit form equilibrated its
     * pencil, docs/analysis.md); in m/g/ks the explicit form lost a
     * state before (roots wrong by 3.5, 0.34 of the largest) */
    check_scaling("bicycle", bicycle, &mm_g_ms, 1e-10);
    check_scaling("bicycle", bicycle, &m_g_ks, 1e-10);
    /* and against its closed form with each of length, mass and time in
     * units of 1e-3, 1 or 1e3 of SI: measured at most 1.3e-13 of the
     * largest root in metres, 3.6e-12 in km (6.3e-12 before the explicit
     * form's spread trigger, docs/reliability.md finding 15), 6.1e-13 in
     * mm (8.9e-14 before finding 18's row weights); before the weighted null space
     * (method.md, constraint elimination) up to 4.1e-10 in mm, physical;
     * before the equilibration 1.6e-10 in mm/g/ms and up to 0.35 */
    const double f[3] = {1e-3, 1, 1e3};
    for (int i = 0; i < 27; i++) {
        const units u = {f[i / 9], f[i / 3 % 3], f[i % 3]};
        check_bicycle_closed_form(&u, 1e-10, EOM_COORDINATES_ORTHONORMAL);
        check_bicycle_closed_form(&u, 1e-10, EOM_COORDINATES_PHYSICAL);
    }
    for (int c = 0; c < 2; c++)
        test_chain(coordinates[c]);
    return test_summary("analysis_scaling");
}
