/* libeom core: planar elastic triangles (triangle_3, triangle_5).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A triangle is a massless plane-stress membrane with one corner on each of
 * three bodies (method.md section 3, docs/triangles.md).
 *
 * Geometry: normal u by Newell's method (about the centroid, which is the
 * same sum), in-plane axes nu (the element axes, right-handed with u: see
 * triangle_axes), local corner coordinates (x_i, y_i) = nu^T (l_i - c)
 * about the centroid c, signed area A > 0 for that normal.  Corner i moves in plane by
 * (u_i, v_i) = nu^T (x - [r_i]x theta) of its body; triangle_5 also uses the
 * drilling rotation omega_i = u^T theta.
 *
 * triangle_3 (constant strain): rows sqrt(A t) (eps_x, eps_y, gamma),
 * stiffness block D (plane stress).
 * triangle_5 (Ellis, drilling rotations): rows sqrt(A t) (a_1 .. a_5) of the
 * linear strain field eps_x = a1 + a2 y, eps_y = a3 + a4 x,
 * gamma = a5 - a2 x - a4 y; stiffness block the mean over the three points
 * p = 2/3 p_j + 1/6 (p_k + p_l) of B_p^T D B_p (exact for the quadratic
 * strain energy density).
 *
 * Sign: the rows are the strains themselves, so the engine's lambda_H
 * (= K_s H x with x = minus the deflection) is minus sqrt(A t) times the
 * stress resultants; the preload report undoes that and gives the stresses
 * (sigma_x, sigma_y, tau) in the element axes, positive in tension: for
 * triangle_3 the constant stress, for triangle_5 the stress at the centroid.
 */
#include <math.h>
#include <string.h>

#include "core/model.h"

/* Relative size below which 2A / (longest edge)^2 counts as degenerate. */
#define TRI_DEGENERATE_RTOL 1e-10

typedef struct tri_fields {
    const char *body[3];
    const double *loc[3];
    double modulus, thickness, psn_ratio;
} tri_fields;

/* Both descriptors come from EOM_TRIANGLE_FIELDS; read either. */
#define TRI_READ(T, desc, f)                                                   \
    do {                                                                       \
        const T *d_ = (desc);                                                  \
        (f)->body[0] = d_->body1;                                              \
        (f)->body[1] = d_->body2;                                              \
        (f)->body[2] = d_->body3;                                              \
        (f)->loc[0] = d_->location1;                                           \
        (f)->loc[1] = d_->location2;                                           \
        (f)->loc[2] = d_->location3;                                           \
        (f)->modulus = d_->modulus;                                            \
        (f)->thickness = d_->thickness;                                        \
        (f)->psn_ratio = d_->psn_ratio;                                        \
    } while (0)

static void read_fields(const citem *ci, tri_fields *f)
{
    if (ci->type == EOM_ITEM_TRIANGLE_5)
        TRI_READ(eom_triangle_5_desc, ci->desc, f);
    else
        TRI_READ(eom_triangle_3_desc, ci->desc, f);
}

/* The element axes: nu1 is the projection of the global x axis on the
 * plane (of the global y axis when the normal is within about 26 degrees
 * of x), nu2 = u x nu1, so that u . (nu1 x nu2) = +1.  A triangle in the
 * xy-plane with its corners counter-clockwise seen from +z has the global
 * x and y axes as element axes. */
static void triangle_axes(const double u[3], double nu[2][3])
{
    double e[3] = {1, 0, 0};
    if (fabs(u[0]) > 0.9) {
        e[0] = 0;
        e[1] = 1;
    }
    double ue = v3_dot(u, e), t[3];
    for (int i = 0; i < 3; i++)
        t[i] = e[i] - ue * u[i];
    double n = v3_norm(t);
    for (int i = 0; i < 3; i++)
        nu[0][i] = t[i] / n;
    v3_cross(u, nu[0], nu[1]);
}

/* Local geometry from the compiled item: corner coordinates, b_i, c_i, 2A. */
typedef struct tri_local {
    double x[3], y[3], b[3], c[3], area2;
} tri_local;

/* The corners are taken about their centroid: triangle_5's strain field
 * and drilling terms hold x and y themselves, not only their differences,
 * and about a far origin its stiffness lost digits as the square of the
 * distance (docs/reliability.md, "a mesh far from the origin"). */
static void local_geometry(const citem *ci, tri_local *g)
{
    double cen[3], d[3];
    for (int k = 0; k < 3; k++)
        cen[k] = (ci->loc[0][k] + ci->loc[1][k] + ci->loc[2][k]) / 3;
    for (int i = 0; i < 3; i++) {
        v3_sub(ci->loc[i], cen, d);
        g->x[i] = v3_dot(ci->nu[0], d);
        g->y[i] = v3_dot(ci->nu[1], d);
    }
    g->area2 = 0;
    for (int i = 0; i < 3; i++) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        g->b[i] = g->y[j] - g->y[k];
        g->c[i] = g->x[k] - g->x[j];
    }
    /* 2A = sum x_i b_i, computed from differences for accuracy */
    g->area2 = (g->x[1] - g->x[0]) * (g->y[2] - g->y[0]) - (g->x[2] - g->x[0]) * (g->y[1] - g->y[0]);
}

/* Plane-stress D, row-major 3x3. */
static void plane_stress(double E, double nu, double D[3][3])
{
    double f = E / (1 - nu * nu);
    memset(D, 0, 9 * sizeof(double));
    D[0][0] = D[1][1] = f;
    D[0][1] = D[1][0] = f * nu;
    D[2][2] = f * (1 - nu) / 2;
}

static int check_values(eomi_model *m, const citem *ci, const tri_fields *f)
{
    if (!(f->modulus > 0))
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "modulus",
                                "Young's modulus must be positive, not %g", f->modulus);
    if (!(f->thickness > 0))
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "thickness",
                                "the thickness must be positive, not %g", f->thickness);
    /* -1 < nu <= 0.5: D is finite and positive definite there, 0.5 (the
     * manual's default) included (1 - nu^2 = 0.75 in plane stress). */
    if (!(f->psn_ratio > -1 && f->psn_ratio <= 0.5))
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "psn_ratio",
                                "Poisson's ratio must be in (-1, 0.5], not %g", f->psn_ratio);
    return EOM_OK;
}

/* Corner i's in-plane motion rows P (2 x 6) and drilling row W (1 x 6). */
static void corner_rows(const citem *ci, int i, double P[2][6], double W[6])
{
    double R[9];
    skew3(ci->r[i], R);
    for (int a = 0; a < 2; a++)
        for (int c = 0; c < 3; c++) {
            P[a][c] = ci->nu[a][c];
            /* (-nu_a^T [r]x)_c = -sum_k nu_a[k] R[k + 3c] */
            double s = 0;
            for (int k = 0; k < 3; k++)
                s += ci->nu[a][k] * R[k + 3 * c];
            P[a][3 + c] = -s;
        }
    for (int c = 0; c < 3; c++) {
        W[c] = 0;
        W[3 + c] = ci->u[c];
    }
}

static int compile_triangle(eomi_model *m, citem *ci)
{
    static const char *const body_field[3] = {"body1", "body2", "body3"};
    static const char *const loc_field[3] = {"location1", "location2", "location3"};
    tri_fields f;
    read_fields(ci, &f);
    for (int i = 0; i < 3; i++) {
        int st = eomi_find_body(m, ci, body_field[i], f.body[i], &ci->body[i]);
        if (st)
            return st;
    }
    for (int i = 1; i < 3; i++)
        for (int j = 0; j < i; j++)
            if (ci->body[i] == ci->body[j])
                return eomi_field_error(m, ci, EOM_ERR_SELF_JOINED, body_field[i],
                                        "corners %d and %d are both on body '%s' (each corner "
                                        "needs its own body)",
                                        j + 1, i + 1, f.body[i]);
    ci->nb = 3;
    int st = check_values(m, ci, &f);
    if (st)
        return st;

    /* Newell's normal about the centroid: sum of (l_i - c) x (l_{i+1} - c). */
    double cen[3] = {0, 0, 0}, d[3][3], n[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            cen[k] += f.loc[i][k] / 3;
    for (int i = 0; i < 3; i++)
        v3_sub(f.loc[i], cen, d[i]);
    for (int i = 0; i < 3; i++) {
        double t[3];
        v3_cross(d[i], d[(i + 1) % 3], t);
        for (int k = 0; k < 3; k++)
            n[k] += t[k];
    }
    double lmax = 0;
    int worst = 0;
    for (int i = 0; i < 3; i++) {
        double e[3];
        v3_sub(f.loc[(i + 1) % 3], f.loc[i], e);
        double l = v3_norm(e);
        if (l > lmax) {
            lmax = l;
            worst = i;
        }
    }
    double area2 = v3_norm(n);
    if (!(lmax > 0) || !(area2 > TRI_DEGENERATE_RTOL * lmax * lmax)) {
        /* name the corner opposite the longest edge: it lies on that edge's
         * line (all coincide: location2) */
        int bad = lmax > 0 ? (worst + 2) % 3 : 1;
        return eomi_field_error(m, ci, EOM_ERR_DEGENERATE, loc_field[bad],
                                "the corners are collinear or coincide (area %g, longest edge %g): "
                                "the triangle is degenerate",
                                area2 / 2, lmax);
    }
    for (int k = 0; k < 3; k++)
        ci->u[k] = n[k] / area2;
    triangle_axes(ci->u, ci->nu);
    for (int i = 0; i < 3; i++) {
        memcpy(ci->loc[i], f.loc[i], sizeof ci->loc[i]);
        const double *c = ci->body[i] < m->nbody ? m->bodies[ci->body[i]].loc : (double[3]){0, 0, 0};
        v3_sub(ci->loc[i], c, ci->r[i]);
    }
    tri_local g;
    local_geometry(ci, &g);
    double s = sqrt(g.area2 / 2 * f.thickness) / g.area2; /* sqrt(A t) / 2A */
    int five = ci->type == EOM_ITEM_TRIANGLE_5;
    ci->nrows = five ? 5 : 3;
    memset(ci->G, 0, sizeof ci->G);
    for (int i = 0; i < 3; i++) {
        double P[2][6], W[6];
        corner_rows(ci, i, P, W);
        double (*G)[6] = ci->G[i];
        double b = g.b[i], c = g.c[i], x = g.x[i], y = g.y[i];
        for (int col = 0; col < 6; col++) {
            if (!five) {
                G[0][col] = s * b * P[0][col];
                G[1][col] = s * c * P[1][col];
                G[2][col] = s * (c * P[0][col] + b * P[1][col]);
            } else {
                G[0][col] = s * (b * P[0][col] + 0.5 * b * y * W[col]);
                G[1][col] = s * (-0.5 * b * W[col]);
                G[2][col] = s * (c * P[1][col] - 0.5 * c * x * W[col]);
                G[3][col] = s * (0.5 * c * W[col]);
                G[4][col] = s * (c * P[0][col] + b * P[1][col] + 0.5 * (y * c - x * b) * W[col]);
            }
        }
    }
    return EOM_OK;
}

/* B_p(x, y) of triangle_5, row-major 3x5. */
static void strain_b5(double x, double y, double B[3][5])
{
    const double b[3][5] = {{1, y, 0, 0, 0}, {0, 0, 1, x, 0}, {0, -x, 0, -y, 1}};
    memcpy(B, b, sizeof b);
}

/* The 5x5 stiffness block of triangle_5 (row-major), and the centroid. */
static void stiffness5(const citem *ci, const tri_fields *f, double K[5][5], double cen[2])
{
    tri_local g;
    local_geometry(ci, &g);
    double D[3][3];
    plane_stress(f->modulus, f->psn_ratio, D);
    memset(K, 0, 25 * sizeof(double));
    for (int j = 0; j < 3; j++) {
        int k = (j + 1) % 3, l = (j + 2) % 3;
        double px = 2.0 / 3 * g.x[j] + (g.x[k] + g.x[l]) / 6;
        double py = 2.0 / 3 * g.y[j] + (g.y[k] + g.y[l]) / 6;
        double B[3][5], DB[3][5];
        strain_b5(px, py, B);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 5; c++)
                DB[r][c] = D[r][0] * B[0][c] + D[r][1] * B[1][c] + D[r][2] * B[2][c];
        for (int r = 0; r < 5; r++)
            for (int c = 0; c < 5; c++)
                K[r][c] += (B[0][r] * DB[0][c] + B[1][r] * DB[1][c] + B[2][r] * DB[2][c]) / 3;
    }
    cen[0] = (g.x[0] + g.x[1] + g.x[2]) / 3;
    cen[1] = (g.y[0] + g.y[1] + g.y[2]) / 3;
}

static void triangle_elastic(const citem *ci, double *Ks, double *Cs, double *Is, int ld)
{
    tri_fields f;
    read_fields(ci, &f);
    (void)Cs;
    (void)Is;
    if (ci->type == EOM_ITEM_TRIANGLE_5) {
        double K[5][5], cen[2];
        stiffness5(ci, &f, K, cen);
        for (int r = 0; r < 5; r++)
            for (int c = 0; c < 5; c++)
                Ks[r + (size_t)c * ld] = K[r][c];
    } else {
        double D[3][3];
        plane_stress(f.modulus, f.psn_ratio, D);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                Ks[r + (size_t)c * ld] = D[r][c];
    }
}

/* Solves the n x n system K z = rhs (row-major K, copied) by Gaussian
 * elimination with partial pivoting; n <= 5. */
static void solve_small(int n, const double K[5][5], const double *rhs, double *z)
{
    double a[5][6];
    for (int r = 0; r < n; r++) {
        for (int c = 0; c < n; c++)
            a[r][c] = K[r][c];
        a[r][n] = rhs[r];
    }
    for (int p = 0; p < n; p++) {
        int best = p;
        for (int r = p + 1; r < n; r++)
            if (fabs(a[r][p]) > fabs(a[best][p]))
                best = r;
        if (best != p)
            for (int c = 0; c <= n; c++) {
                double t = a[p][c];
                a[p][c] = a[best][c];
                a[best][c] = t;
            }
        for (int r = p + 1; r < n; r++) {
            double fct = a[r][p] / a[p][p];
            for (int c = p; c <= n; c++)
                a[r][c] -= fct * a[p][c];
        }
    }
    for (int r = n - 1; r >= 0; r--) {
        double s = a[r][n];
        for (int c = r + 1; c < n; c++)
            s -= a[r][c] * z[c];
        z[r] = s / a[r][r];
    }
}

/* The stresses (sigma_x, sigma_y, tau) in the element axes: lambda is
 * minus sqrt(A t) times the stiffness block times the scaled strain
 * parameters, so for triangle_3 sigma = -lambda / sqrt(A t); for triangle_5
 * the parameters a = -K5^{-1} lambda / sqrt(A t) give the stress
 * D B(centroid) a at the centroid. */
static int triangle_preload(const citem *ci, const double *lam, double *out,
                            eom_preload_kind *kind)
{
    tri_fields f;
    read_fields(ci, &f);
    tri_local g;
    local_geometry(ci, &g);
    double sq = sqrt(g.area2 / 2 * f.thickness);
    *kind = EOM_PRELOAD_STRESS;
    if (ci->type != EOM_ITEM_TRIANGLE_5) {
        for (int k = 0; k < 3; k++)
            out[k] = -lam[k] / sq;
        return 3;
    }
    double K[5][5], cen[2], a[5], B[3][5], D[3][3];
    stiffness5(ci, &f, K, cen);
    solve_small(5, K, lam, a);
    strain_b5(cen[0], cen[1], B);
    plane_stress(f.modulus, f.psn_ratio, D);
    double eps[3];
    for (int r = 0; r < 3; r++) {
        eps[r] = 0;
        for (int c = 0; c < 5; c++)
            eps[r] -= B[r][c] * a[c] / sq;
    }
    for (int r = 0; r < 3; r++)
        out[r] = D[r][0] * eps[0] + D[r][1] * eps[1] + D[r][2] * eps[2];
    return 3;
}

/* Membrane stresses give no tangent stiffness in the method (method.md
 * section 6 covers lines and points only). */
const item_rules eomi_triangle_3_rules = {.set = ROWS_DEFLECTION, .shape = EOM_SHAPE_TRIANGLE,
                                          .row_order = 3,
                                          .compile = compile_triangle,
                                          .elastic = triangle_elastic,
                                          .preload = triangle_preload,
                                          .tangent = eomi_no_tangent};
const item_rules eomi_triangle_5_rules = {.set = ROWS_DEFLECTION, .shape = EOM_SHAPE_TRIANGLE,
                                          .row_order = 4,
                                          .compile = compile_triangle,
                                          .elastic = triangle_elastic,
                                          .preload = triangle_preload,
                                          .tangent = eomi_no_tangent};
