/* Planar triangles (triangle_3, triangle_5):
 * - zero-stiffness modes of one triangle between three free bodies: their
 *   number (n - rank A) and that they are the rigid motions (plus, for
 *   triangle_5, the equal-rotation mode); in-plane counts with the
 *   out-of-plane motions held: 3 for triangle_3, 4 for triangle_5;
 * - patch tests: a general constant stress state imposed by consistent
 *   edge loads on a distorted patch with an interior node, in a tilted plane
 *   with mass centres off the corners: exact stresses (in the element axes)
 *   in every element and the exact linear displacement field;
 * - a uniform stretch with the transverse strain held: the exact
 *   plane-stress stresses (sigma_y = nu sigma_x) and deflection, nu = 0.5
 *   included;
 * - validation errors: status and a message naming the item and the field.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <lapacke.h>
#include <stdlib.h>

#include "eig_util.h"
#include "phys_util.h"

static eom_system *sys_new(void) { return eom_system_create("triangle test"); }

static void tri_add(eom_system *s, int type, const char *name, const char *b1, const char *b2,
                    const char *b3, const double l1[3], const double l2[3], const double l3[3],
                    double E, double nu, double t)
{
#define TRI_FILL_(d)                                                           \
    do {                                                                       \
        d.name = name;                                                         \
        d.body1 = b1;                                                          \
        d.body2 = b2;                                                          \
        d.body3 = b3;                                                          \
        memcpy(d.location1, l1, sizeof d.location1);                           \
        memcpy(d.location2, l2, sizeof d.location2);                           \
        memcpy(d.location3, l3, sizeof d.location3);                           \
        d.modulus = E;                                                         \
        d.psn_ratio = nu;                                                      \
        d.thickness = t;                                                       \
    } while (0)
    if (type == 5) {
        eom_triangle_5_desc d;
        eom_triangle_5_init(&d);
        TRI_FILL_(d);
        CHECK(eom_add_triangle_5(s, &d) == EOM_OK);
    } else {
        eom_triangle_3_desc d;
        eom_triangle_3_init(&d);
        TRI_FILL_(d);
        CHECK(eom_add_triangle_3(s, &d) == EOM_OK);
    }
#undef TRI_FILL_
}

static void load_add(eom_system *s, const char *body, const double at[3], const double f[3],
                     const double mo[3])
{
    eom_load_desc l;
    eom_load_init(&l);
    l.body = body;
    memcpy(l.location, at, sizeof l.location);
    memcpy(l.force, f, sizeof l.force);
    memcpy(l.moment, mo, sizeof l.moment);
    CHECK(eom_add_load(s, &l) == EOM_OK);
}

/* ---- small dense helpers ---- */

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Relative distance of v (length m) from the span of the k columns of X
 * (m x k), by an orthonormal basis from the SVD. */
static double span_residual(int m, int k, const double *X, const double *v)
{
    double *a = malloc(sizeof(double) * (size_t)m * (k ? k : 1)), *sv = malloc(sizeof(double) * (k + 1));
    double *u = malloc(sizeof(double) * (size_t)m * (k ? k : 1)), *sup = malloc(sizeof(double) * (k + 1));
    memcpy(a, X, sizeof(double) * (size_t)m * k);
    int r = 0;
    if (k > 0) {
        LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'S', 'N', m, k, a, m, sv, u, m, NULL, 1, sup);
        while (r < k && sv[r] > 1e-10 * sv[0])
            r++;
    }
    double nv = 0, res = 0;
    double *p = calloc((size_t)m, sizeof(double));
    for (int j = 0; j < r; j++) {
        double c = 0;
        for (int i = 0; i < m; i++)
            c += u[i + (size_t)j * m] * v[i];
        for (int i = 0; i < m; i++)
            p[i] += c * u[i + (size_t)j * m];
    }
    for (int i = 0; i < m; i++) {
        nv += v[i] * v[i];
        res += (v[i] - p[i]) * (v[i] - p[i]);
    }
    free(a); free(sv); free(u); free(sup); free(p);
    return sqrt(res / nv);
}

/* The zero-stiffness motions of a result: k = dim null(A) (= states - rank
 * A, the velocity part vanishes), and their body motions Phi N (6n x k) in
 * *Z (malloc'd). */
static int zero_modes(const eom_result *r, double **Z)
{
    int n, n6;
    const double *A = eom_result_matrix(r, EOM_A, &n, NULL);
    const double *Phi = eom_result_matrix(r, EOM_PHI, &n6, NULL);
    double *N = malloc(sizeof(double) * (size_t)n * n);
    int k = test_null(n, n, A, 1e-9, N);
    *Z = calloc((size_t)n6 * (k ? k : 1), sizeof(double));
    for (int j = 0; j < k; j++)
        for (int c = 0; c < n; c++)
            for (int i = 0; i < n6; i++)
                (*Z)[i + (size_t)j * n6] += Phi[i + (size_t)c * n6] * N[c + (size_t)j * n];
    free(N);
    return k;
}

/* Body motions of a rigid motion of the whole system: translation t and
 * small rotation w about the origin, for bodies at the mass centres mc. */
static void rigid_motion(int nb, const double mc[][3], const double t[3], const double w[3],
                         double *v)
{
    for (int b = 0; b < nb; b++) {
        double c[3];
        cross3(w, mc[b], c);
        for (int k = 0; k < 3; k++) {
            v[6 * b + k] = t[k] + c[k];
            v[6 * b + 3 + k] = w[k];
        }
    }
}

/* ---- 1. zero-stiffness modes of one triangle between three free bodies --- */

/* A tilted triangle, mass centres off the corners, no constraints at all:
 * 18 coordinates, the stiffness has rank 3 (triangle_3) or 5 (triangle_5);
 * its null space holds the 6 rigid motions and the motion in which every
 * body turns alike about the normal while the corners stay put. */
static void check_free_triangle(int type)
{
    eom_system *s = sys_new();
    const double corner[3][3] = {{0.3, -0.2, 0.1}, {1.4, 0.5, -0.3}, {0.2, 1.1, 0.6}};
    const double off[3][3] = {{0.1, 0.05, -0.2}, {-0.15, 0.1, 0.05}, {0.05, -0.1, 0.12}};
    double mc[3][3];
    const char *names[3] = {"A", "B", "C"};
    for (int b = 0; b < 3; b++) {
        for (int k = 0; k < 3; k++)
            mc[b][k] = corner[b][k] + off[b][k];
        p_body(s, names[b], 1.0 + 0.3 * b, mc[b][0], mc[b][1], mc[b][2], 0.5, 0.6 + 0.1 * b, 0.7);
    }
    tri_add(s, type, "tri", "A", "B", "C", corner[0], corner[1], corner[2], 2.0, 0.3, 0.5);
    eom_result *r = p_linearised(s, "free triangle_%d", type);
    if (!r)
        return;
    CHECK(eom_result_dimension(r, EOM_DIM_STATES) == 36);
    double *Z;
    int k = zero_modes(r, &Z);
    CHECK_MSG(k == (type == 5 ? 13 : 15), "triangle_%d: %d zero-stiffness modes of 18", type, k);
    double v[18];
    for (int dir = 0; dir < 6; dir++) {
        double t[3] = {0, 0, 0}, w[3] = {0, 0, 0};
        if (dir < 3)
            t[dir] = 1;
        else
            w[dir - 3] = 1;
        rigid_motion(3, mc, t, w, v);
        double res = span_residual(18, k, Z, v);
        CHECK_MSG(res < 1e-9, "triangle_%d rigid motion %d: residual %g", type, dir, res);
    }
    /* the equal-rotation mode about the normal, corners fixed */
    double e1[3], e2[3], n[3];
    for (int c = 0; c < 3; c++) {
        e1[c] = corner[1][c] - corner[0][c];
        e2[c] = corner[2][c] - corner[0][c];
    }
    cross3(e1, e2, n);
    double nn = sqrt(dot3(n, n));
    for (int c = 0; c < 3; c++)
        n[c] /= nn;
    for (int b = 0; b < 3; b++) {
        double rr[3], x[3];
        for (int c = 0; c < 3; c++)
            rr[c] = corner[b][c] - mc[b][c];
        cross3(n, rr, x); /* x + n x r = 0 at the corner */
        for (int c = 0; c < 3; c++) {
            v[6 * b + c] = -x[c];
            v[6 * b + 3 + c] = n[c];
        }
    }
    double res = span_residual(18, k, Z, v);
    CHECK_MSG(res < 1e-9, "triangle_%d equal-rotation mode: residual %g", type, res);
    /* an in-plane stretch is not free: corner 2 moving along edge 1-2 */
    memset(v, 0, sizeof v);
    for (int c = 0; c < 3; c++)
        v[6 + c] = e1[c];
    res = span_residual(18, k, Z, v);
    CHECK_MSG(res > 0.1, "triangle_%d: a stretch has no stiffness (residual %g)", type, res);
    /* the stiffened modes oscillate: purely imaginary pairs */
    test_eig ev;
    test_eigenvalues(r, 1e-4, &ev);
    CHECK_MSG(ev.n == 2 * (18 - k), "triangle_%d: %d finite nonzero eigenvalues", type, ev.n);
    for (int i = 0; i < ev.n; i++)
        CHECK_MSG(fabs(ev.re[i]) < 1e-8 * hypot(ev.re[i], ev.im[i]) && fabs(ev.im[i]) > 1e-3,
                  "triangle_%d eigenvalue %g%+gi", type, ev.re[i], ev.im[i]);
    free(Z);
    eom_result_free(r);
    eom_system_free(s);
}

/* In the xy-plane, bodies at the corners, out-of-plane motions held (force
 * z, moments x, y; for triangle_3 also the moment about z, which it does
 * not stiffen): the in-plane coordinates are the corner translations (and
 * drilling rotations for triangle_5): 6 coordinates with 3 zero-stiffness
 * modes (the in-plane rigid motions) for triangle_3, 9 with 4 (the rigid
 * motions and the equal-rotation mode) for triangle_5. */
static void check_inplane_count(int type)
{
    eom_system *s = sys_new();
    const double corner[3][3] = {{0.1, 0.2, 0}, {1.3, -0.1, 0}, {0.6, 0.9, 0}};
    const char *names[3] = {"A", "B", "C"};
    for (int b = 0; b < 3; b++) {
        p_body(s, names[b], 1.0, corner[b][0], corner[b][1], 0, 0.2, 0.2, 0.2);
        p_rigid(s, NULL, names[b], "ground", corner[b][0], corner[b][1], 0, 1, type == 5 ? 2 : 3,
                0, 0, 1);
    }
    tri_add(s, type, "tri", "A", "B", "C", corner[0], corner[1], corner[2], 1.0, 0.25, 1.0);
    eom_result *r = p_linearised(s, "in-plane triangle_%d", type);
    if (!r)
        return;
    int dof = eom_result_dimension(r, EOM_DIM_DOF);
    CHECK(dof == (type == 5 ? 9 : 6));
    double *Z;
    int k = zero_modes(r, &Z);
    CHECK_MSG(k == (type == 5 ? 4 : 3), "triangle_%d: %d in-plane zero-stiffness modes of %d", type,
              k, dof);
    double v[18];
    const double tx[3] = {1, 0, 0}, ty[3] = {0, 1, 0}, wz[3] = {0, 0, 1}, z[3] = {0, 0, 0};
    rigid_motion(3, corner, tx, z, v);
    CHECK(span_residual(18, k, Z, v) < 1e-9);
    rigid_motion(3, corner, ty, z, v);
    CHECK(span_residual(18, k, Z, v) < 1e-9);
    rigid_motion(3, corner, z, wz, v);
    if (type == 3)
        for (int b = 0; b < 3; b++)
            v[6 * b + 5] = 0; /* rotations held: the corners translate only */
    CHECK(span_residual(18, k, Z, v) < 1e-9);
    if (type == 5) {
        memset(v, 0, sizeof v);
        for (int b = 0; b < 3; b++)
            v[6 * b + 5] = 1;
        CHECK(span_residual(18, k, Z, v) < 1e-9);
    }
    free(Z);
    eom_result_free(r);
    eom_system_free(s);
}

/* ---- 2. patch test: a general constant stress state ---- */

/* Patch nodes in the plane coordinates (X, Y): a distorted quadrilateral
 * with one interior node, four triangles. */
static const double patch_xy[5][2] = {{0, 0}, {2.4, 0}, {2.0, 1.6}, {0.3, 1.2}, {1.1, 0.5}};
static const int patch_tri[4][3] = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};

/* Q (columns: the plane's X, Y axes and its normal, row-major Q[i][k] =
 * component i of axis k), origin o. */
static void plane_point(const double Q[3][3], const double o[3], double X, double Y, double p[3])
{
    for (int i = 0; i < 3; i++)
        p[i] = o[i] + Q[i][0] * X + Q[i][1] * Y;
}

/* The documented element axes of docs/triangles.md: nu1 the projection of
 * global x on the plane (of y when |u_x| > 0.9), nu2 = u x nu1. */
static void element_axes(const double u[3], double nu1[3], double nu2[3])
{
    double e[3] = {1, 0, 0};
    if (fabs(u[0]) > 0.9) {
        e[0] = 0;
        e[1] = 1;
    }
    double ue = dot3(u, e);
    for (int i = 0; i < 3; i++)
        nu1[i] = e[i] - ue * u[i];
    double n = sqrt(dot3(nu1, nu1));
    for (int i = 0; i < 3; i++)
        nu1[i] /= n;
    cross3(u, nu1, nu2);
}

static void check_patch(int type, const double Q[3][3], const double o[3], const double sig[3],
                        double E, double nu, double t, int offset)
{
    eom_system *s = sys_new();
    double ex[3], ey[3], en[3];
    for (int i = 0; i < 3; i++) {
        ex[i] = Q[i][0];
        ey[i] = Q[i][1];
        en[i] = Q[i][2];
    }
    double P[5][3], mc[5][3];
    char names[5][8];
    for (int k = 0; k < 5; k++) {
        plane_point(Q, o, patch_xy[k][0], patch_xy[k][1], P[k]);
        for (int i = 0; i < 3; i++)
            mc[k][i] = P[k][i] + (offset ? 0.1 * ((k + i) % 3 - 1) + 0.05 * i : 0);
        snprintf(names[k], sizeof names[k], "N%d", k);
        p_body(s, names[k], 1, mc[k][0], mc[k][1], mc[k][2], 0.1, 0.1, 0.1);
    }
    char tn[4][8];
    for (int e = 0; e < 4; e++) {
        snprintf(tn[e], sizeof tn[e], "T%d", e);
        const int *c = patch_tri[e];
        tri_add(s, type, tn[e], names[c[0]], names[c[1]], names[c[2]], P[c[0]], P[c[1]], P[c[2]],
                E, nu, t);
    }
    /* supports at the corners: out of plane everywhere (triangle_3: all
     * rotations), node 0 fixed, node 1 held along Y */
    for (int k = 0; k < 5; k++) {
        if (k == 0)
            p_rigid(s, "fix", names[k], "ground", P[k][0], P[k][1], P[k][2], 3, 3, 0, 0, 0);
        else
            p_rigid(s, NULL, names[k], "ground", P[k][0], P[k][1], P[k][2], 1, type == 5 ? 2 : 3,
                    en[0], en[1], en[2]);
    }
    p_rigid(s, "roller", names[1], "ground", P[1][0], P[1][1], P[1][2], 1, 0, ey[0], ey[1], ey[2]);
    /* consistent loads of the traction sigma n on each boundary edge: half
     * to each end; for triangle_5 also the drilling moments -/+ L^2/12 n.T
     * at the start and end (about the normal) */
    const double S[2][2] = {{sig[0], sig[2]}, {sig[2], sig[1]}};
    double f[5][2] = {{0}}, mz[5] = {0};
    for (int a = 0; a < 4; a++) {
        int b = (a + 1) % 4;
        double d[2] = {patch_xy[b][0] - patch_xy[a][0], patch_xy[b][1] - patch_xy[a][1]};
        double L = hypot(d[0], d[1]);
        double n[2] = {d[1] / L, -d[0] / L};
        double T[2] = {S[0][0] * n[0] + S[0][1] * n[1], S[1][0] * n[0] + S[1][1] * n[1]};
        for (int i = 0; i < 2; i++) {
            f[a][i] += 0.5 * T[i] * L * t;
            f[b][i] += 0.5 * T[i] * L * t;
        }
        double nt = n[0] * T[0] + n[1] * T[1];
        mz[a] -= L * L / 12 * nt * t;
        mz[b] += L * L / 12 * nt * t;
    }
    for (int k = 0; k < 4; k++) {
        double F[3], M[3];
        for (int i = 0; i < 3; i++) {
            F[i] = ex[i] * f[k][0] + ey[i] * f[k][1];
            M[i] = type == 5 ? en[i] * mz[k] : 0;
        }
        load_add(s, names[k], P[k], F, M);
    }
    eom_result *r = p_linearised(s, "patch, triangle_%d", type);
    if (!r)
        return;
    CHECK(p_bad_warnings(r) == 0);
    /* stresses in the element axes */
    double u[3], nu1[3], nu2[3];
    memcpy(u, en, sizeof u);
    element_axes(u, nu1, nu2);
    double c = dot3(nu1, ex), sn = dot3(nu1, ey);
    double want[3] = {sig[0] * c * c + sig[1] * sn * sn + 2 * sig[2] * sn * c,
                      sig[0] * sn * sn + sig[1] * c * c - 2 * sig[2] * sn * c,
                      (sig[1] - sig[0]) * sn * c + sig[2] * (c * c - sn * sn)};
    double smax = fmax(fabs(sig[0]), fmax(fabs(sig[1]), fabs(sig[2])));
    for (int e = 0; e < 4; e++) {
        const eom_preload *p = p_preload(r, tn[e]);
        CHECK(p && p->kind == EOM_PRELOAD_STRESS && p->count == 3);
        if (!p)
            continue;
        for (int i = 0; i < 3; i++)
            CHECK_MSG(fabs(p->values[i] - want[i]) < 1e-10 * smax,
                      "triangle_%d %s stress %d: %.15g, expected %.15g", type, tn[e], i,
                      p->values[i], want[i]);
    }
    /* the exact displacement: u = ex X + g Y, v = ey Y (node 0 fixed, node
     * 1 on the X axis held along Y), no rotations */
    double en1 = E / (1 - nu * nu);
    double D[3][3] = {{en1, en1 * nu, 0}, {en1 * nu, en1, 0}, {0, 0, en1 * (1 - nu) / 2}};
    double det = D[0][0] * D[1][1] - D[0][1] * D[1][0];
    double eps[3] = {(D[1][1] * sig[0] - D[0][1] * sig[1]) / det,
                     (D[0][0] * sig[1] - D[1][0] * sig[0]) / det, sig[2] / D[2][2]};
    double dmax = 0;
    for (int k = 0; k < 5; k++) {
        double X = patch_xy[k][0], Y = patch_xy[k][1];
        double du = eps[0] * X + eps[2] * Y, dv = eps[1] * Y;
        const double *d = eom_result_deflection(r, k);
        for (int i = 0; i < 3; i++) {
            double w = ex[i] * du + ey[i] * dv;
            dmax = fmax(dmax, fabs(d[i] - w));
            dmax = fmax(dmax, fabs(d[3 + i]));
        }
    }
    double scale = fmax(fabs(eps[0]), fmax(fabs(eps[1]), fabs(eps[2]))) * 2.4;
    CHECK_MSG(dmax < 1e-10 * scale, "triangle_%d patch: displacement error %g of %g", type, dmax,
              scale);
    /* the supports carry nothing: the loads balance */
    const eom_preload *fix = p_preload(r, "fix"), *roller = p_preload(r, "roller");
    CHECK(fix && roller);
    if (fix && roller) {
        double fm = 0;
        for (int i = 0; i < 6; i++)
            fm = fmax(fm, fabs(fix->values[i]));
        for (int i = 0; i < 6; i++)
            fm = fmax(fm, fabs(roller->values[i]));
        CHECK_MSG(fm < 1e-10 * smax * t, "triangle_%d: support reaction %g", type, fm);
    }
    eom_result_free(r);
    eom_system_free(s);
}

static void check_patches(void)
{
    const double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const double o0[3] = {0, 0, 0};
    /* a tilted plane: X, Y, n orthonormal and right-handed */
    double a = 0.6, b = 0.35;
    double X[3] = {cos(a), sin(a) * cos(b), sin(a) * sin(b)};
    double Y[3] = {-sin(a), cos(a) * cos(b), cos(a) * sin(b)};
    double Z[3];
    cross3(X, Y, Z);
    double Q[3][3];
    for (int i = 0; i < 3; i++) {
        Q[i][0] = X[i];
        Q[i][1] = Y[i];
        Q[i][2] = Z[i];
    }
    const double o[3] = {0.4, -0.7, 1.3};
    const double sig1[3] = {1, 0, 0}, sig2[3] = {0.8, -0.5, 0.3};
    for (int type = 3; type <= 5; type += 2) {
        check_patch(type, I3, o0, sig1, 1.0, 0.3, 1.0, 0);
        check_patch(type, I3, o0, sig2, 210e3, 0.25, 0.02, 1);
        check_patch(type, Q, o, sig2, 3.0, 0.4, 0.7, 1);
        check_patch(type, Q, o, sig1, 3.0, 0.5, 0.7, 0);
    }
}

/* ---- 3. uniform stretch with the transverse strain held ---- */

/* A rectangle 2 x 1 (interior node at (0.8, 0.4)); every node held in y;
 * the left nodes fixed in x; a total force P along x on the right edge.
 * The stretch is uniform: eps_x = P (1 - nu^2) / (E t h), eps_y = 0, and
 * the stresses are the plane-stress ones: sigma_x = P / (t h),
 * sigma_y = nu sigma_x, tau = 0.  For triangle_5 the drilling rotations of
 * the boundary nodes are held too (they would need the consistent edge
 * moments otherwise); the interior one is free. */
static void check_stretch(int type, double E, double nu, double t, double Pload, int reverse)
{
    eom_system *s = sys_new();
    const double xy[5][2] = {{0, 0}, {2, 0}, {2, 1}, {0, 1}, {0.8, 0.4}};
    char names[5][8];
    for (int k = 0; k < 5; k++) {
        snprintf(names[k], sizeof names[k], "N%d", k);
        p_body(s, names[k], 1, xy[k][0], xy[k][1], 0, 0.1, 0.1, 0.1);
    }
    char tn[4][8];
    for (int e = 0; e < 4; e++) {
        snprintf(tn[e], sizeof tn[e], "T%d", e);
        int a = e, b = (e + 1) % 4;
        double p1[3] = {xy[a][0], xy[a][1], 0}, p2[3] = {xy[b][0], xy[b][1], 0},
               p3[3] = {xy[4][0], xy[4][1], 0};
        if (reverse) /* clockwise seen from +z: normal -z, element axes x and -y */
            tri_add(s, type, tn[e], names[a], names[4], names[b], p1, p3, p2, E, nu, t);
        else
            tri_add(s, type, tn[e], names[a], names[b], names[4], p1, p2, p3, E, nu, t);
    }
    for (int k = 0; k < 5; k++) {
        int left = xy[k][0] == 0, interior = k == 4;
        /* translations: y and z (forces normal to x), or all three */
        p_rigid(s, NULL, names[k], "ground", xy[k][0], xy[k][1], 0, left ? 3 : 2, 0, 1, 0, 0);
        /* rotations */
        int mom = type == 3 || !interior ? 3 : 2;
        p_rigid(s, NULL, names[k], "ground", xy[k][0], xy[k][1], 0, 0, mom, 0, 0, 1);
    }
    for (int k = 1; k <= 2; k++) {
        double at[3] = {xy[k][0], xy[k][1], 0}, f[3] = {Pload / 2, 0, 0}, m[3] = {0, 0, 0};
        load_add(s, names[k], at, f, m);
    }
    eom_result *r = p_linearised(s, "stretch, triangle_%d", type);
    if (!r)
        return;
    CHECK(p_bad_warnings(r) == 0);
    double sx = Pload / t, ex = sx * (1 - nu * nu) / E;
    for (int e = 0; e < 4; e++) {
        const eom_preload *p = p_preload(r, tn[e]);
        CHECK(p && p->count == 3);
        if (!p)
            continue;
        CHECK_CLOSE(p->values[0], sx, 1e-11, 0);
        CHECK_CLOSE(p->values[1], nu * sx, 1e-11, 1e-13 * fabs(sx));
        CHECK_MSG(fabs(p->values[2]) < 1e-11 * fabs(sx), "triangle_%d tau %g", type, p->values[2]);
    }
    for (int k = 0; k < 5; k++) {
        const double *d = eom_result_deflection(r, k);
        CHECK_CLOSE(d[0], ex * xy[k][0], 1e-11, 1e-13 * fabs(ex));
        for (int i = 1; i < 6; i++)
            CHECK(fabs(d[i]) < 1e-12 * fabs(ex));
    }
    eom_result_free(r);
    eom_system_free(s);
}

/* ---- 4. validation ---- */

static void expect_error(int type, const char *what, int status, const char *field,
                         const double l[3][3], const char *b[3], double E, double nu, double t)
{
    eom_system *s = sys_new();
    p_body(s, "A", 1, 0, 0, 0, 1, 1, 1);
    p_body(s, "B", 1, 1, 0, 0, 1, 1, 1);
    p_body(s, "C", 1, 0, 1, 0, 1, 1, 1);
    tri_add(s, type, "web", b[0], b[1], b[2], l[0], l[1], l[2], E, nu, t);
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    CHECK_MSG(st == status, "triangle_%d %s: status %d, expected %d (%s)", type, what, st, status,
              eom_errmsg(s));
    if (status != EOM_OK) {
        char item[64], fld[64];
        snprintf(item, sizeof item, "item 'web' (triangle_%d)", type);
        snprintf(fld, sizeof fld, "field '%s'", field);
        CHECK_CONTAINS(eom_errmsg(s), item);
        CHECK_CONTAINS(eom_errmsg(s), fld);
    }
    eom_result_free(r);
    eom_system_free(s);
}

static void check_validation(int type)
{
    const double ok[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const double line[3][3] = {{0, 0, 0}, {1, 1, 1}, {3, 3, 3}};
    const double same[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 1, 0}};
    const double thin[3][3] = {{0, 0, 0}, {1, 0, 0}, {0.5, 1e-12, 0}};
    const double one[3][3] = {{2, 2, 2}, {2, 2, 2}, {2, 2, 2}};
    const char *abc[3] = {"A", "B", "C"}, *aac[3] = {"A", "A", "C"}, *abb[3] = {"A", "B", "B"},
               *cba[3] = {"C", "B", "A"}, *gbc[3] = {"ground", "B", "C"},
               *abg[3] = {"A", "B", "ground"}, *abx[3] = {"A", "B", "X"},
               *ggc[3] = {"ground", "ground", "C"};
    expect_error(type, "valid", EOM_OK, NULL, ok, abc, 1, 0.3, 1);
    expect_error(type, "ground corner", EOM_OK, NULL, ok, gbc, 1, 0.3, 1);
    expect_error(type, "clockwise", EOM_OK, NULL, ok, cba, 1, 0.3, 1);
    expect_error(type, "collinear", EOM_ERR_DEGENERATE, "location2", line, abc, 1, 0.3, 1);
    expect_error(type, "coincident", EOM_ERR_DEGENERATE, "location1", same, abc, 1, 0.3, 1);
    expect_error(type, "one point", EOM_ERR_DEGENERATE, "location2", one, abc, 1, 0.3, 1);
    expect_error(type, "sliver", EOM_ERR_DEGENERATE, "location3", thin, abc, 1, 0.3, 1);
    expect_error(type, "self joined 1-2", EOM_ERR_SELF_JOINED, "body2", ok, aac, 1, 0.3, 1);
    expect_error(type, "self joined 2-3", EOM_ERR_SELF_JOINED, "body3", ok, abb, 1, 0.3, 1);
    expect_error(type, "two corners on ground", EOM_ERR_SELF_JOINED, "body2", ok, ggc, 1, 0.3, 1);
    expect_error(type, "unknown body", EOM_ERR_UNKNOWN_BODY, "body3", ok, abx, 1, 0.3, 1);
    expect_error(type, "ground corner 3", EOM_OK, NULL, ok, abg, 1, 0.3, 1);
    /* Poisson's ratio: (-1, 0.5], the manual's default 0.5 included */
    expect_error(type, "nu = 0.5", EOM_OK, NULL, ok, abc, 1, 0.5, 1);
    expect_error(type, "nu = -0.99", EOM_OK, NULL, ok, abc, 1, -0.99, 1);
    expect_error(type, "nu = 0", EOM_OK, NULL, ok, abc, 1, 0, 1);
    expect_error(type, "nu > 0.5", EOM_ERR_INVALID_VALUE, "psn_ratio", ok, abc, 1, 0.5000001, 1);
    expect_error(type, "nu = -1", EOM_ERR_INVALID_VALUE, "psn_ratio", ok, abc, 1, -1, 1);
    expect_error(type, "nu = 2", EOM_ERR_INVALID_VALUE, "psn_ratio", ok, abc, 1, 2, 1);
    expect_error(type, "E = 0", EOM_ERR_INVALID_VALUE, "modulus", ok, abc, 0, 0.3, 1);
    expect_error(type, "E < 0", EOM_ERR_INVALID_VALUE, "modulus", ok, abc, -5, 0.3, 1);
    expect_error(type, "t = 0", EOM_ERR_INVALID_VALUE, "thickness", ok, abc, 1, 0.3, 0);
    expect_error(type, "t < 0", EOM_ERR_INVALID_VALUE, "thickness", ok, abc, 1, 0.3, -1);
    expect_error(type, "E NaN", EOM_ERR_NOT_FINITE, "modulus", ok, abc, NAN, 0.3, 1);
    /* the defaults: thickness 1, psn_ratio 0.5 */
    eom_triangle_3_desc d3;
    eom_triangle_3_init(&d3);
    CHECK(d3.thickness == 1 && d3.psn_ratio == 0.5);
    eom_triangle_5_desc d5;
    eom_triangle_5_init(&d5);
    CHECK(d5.thickness == 1 && d5.psn_ratio == 0.5);
    /* a missing corner location */
    eom_system *s = sys_new();
    p_body(s, "A", 1, 0, 0, 0, 1, 1, 1);
    p_body(s, "B", 1, 1, 0, 0, 1, 1, 1);
    p_body(s, "C", 1, 0, 1, 0, 1, 1, 1);
    if (type == 5) {
        d5.name = "web";
        d5.body1 = "A";
        d5.body2 = "B";
        d5.body3 = "C";
        d5.modulus = 1;
        pv3(d5.location1, 0, 0, 0);
        pv3(d5.location2, 1, 0, 0);
        eom_add_triangle_5(s, &d5);
    } else {
        d3.name = "web";
        d3.body1 = "A";
        d3.body2 = "B";
        d3.body3 = "C";
        d3.modulus = 1;
        pv3(d3.location1, 0, 0, 0);
        pv3(d3.location2, 1, 0, 0);
        eom_add_triangle_3(s, &d3);
    }
    eom_result *r = NULL;
    CHECK(eom_linearise(s, &r) == EOM_ERR_MISSING_FIELD);
    CHECK_CONTAINS(eom_errmsg(s), "field 'location3'");
    eom_system_free(s);
}

int main(void)
{
    for (int type = 3; type <= 5; type += 2) {
        check_free_triangle(type);
        check_inplane_count(type);
        check_stretch(type, 1.0, 0.3, 1.0, 1.0, 0);
        check_stretch(type, 1.0, 0.3, 1.0, 1.0, 1);
        check_stretch(type, 70e9, 0.5, 0.003, -2.5e4, 0);
        check_stretch(type, 2.0, -0.4, 0.1, 3.0, 1);
        check_validation(type);
    }
    check_patches();
    return test_summary("core_triangle");
}
