/* Cook's membrane with triangle_3 and triangle_5 (cook_model.h): the
 * vertical deflection of the middle of the loaded edge, (48, 52).
 * - triangle_3 equals an independent constant-strain solution assembled
 *   here (isoparametric shape-function derivatives, 2 dof per node, LAPACK
 *   Cholesky solve) to 1e-10 relative;
 * - both element types converge towards the published 23.96 as the mesh is
 *   refined (N = 2, 4, 8, 16), triangle_5 faster than triangle_3.
 * The table is printed (docs/triangles.md shows it).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <lapacke.h>
#include <stdlib.h>

#include "cook_model.h"
#include "phys_util.h"
#include "test_util.h"

/* Plain CST: k_e = t A B^T D B with B from the derivatives of the linear
 * shape functions N1 = 1 - s - r, N2 = s, N3 = r through the inverse
 * Jacobian of the map (s, r) -> (x, y).  Returns the vertical deflection of
 * the tip node. */
static double cst_reference(const membrane_opts *o)
{
    int nn = (o->nx + 1) * (o->ny + 1), nd = 2 * nn;
    double(*xy)[2] = malloc(sizeof *xy * (size_t)nn);
    for (int j = 0; j <= o->ny; j++)
        for (int i = 0; i <= o->nx; i++)
            membrane_node_xy(o, i, j, xy[membrane_node(o, i, j)]);
    double *K = calloc((size_t)nd * nd, sizeof *K), *f = calloc((size_t)nd, sizeof *f);
    double e = o->E / (1 - o->nu * o->nu);
    double D[3][3] = {{e, e * o->nu, 0}, {e * o->nu, e, 0}, {0, 0, e * (1 - o->nu) / 2}};
    for (int j = 0; j < o->ny; j++)
        for (int i = 0; i < o->nx; i++)
            for (int w = 0; w < 2; w++) {
                int c[3];
                membrane_triangle(o, i, j, w, c);
                /* Jacobian J = [dx/ds dx/dr; dy/ds dy/dr] */
                double J[2][2] = {{xy[c[1]][0] - xy[c[0]][0], xy[c[2]][0] - xy[c[0]][0]},
                                  {xy[c[1]][1] - xy[c[0]][1], xy[c[2]][1] - xy[c[0]][1]}};
                double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
                double Ji[2][2] = {{J[1][1] / det, -J[0][1] / det}, {-J[1][0] / det, J[0][0] / det}};
                /* dN/ds, dN/dr */
                const double dn[3][2] = {{-1, -1}, {1, 0}, {0, 1}};
                double dx[3], dy[3];
                for (int a = 0; a < 3; a++) {
                    /* [dN/dx dN/dy] = [dN/ds dN/dr] J^{-1} */
                    dx[a] = dn[a][0] * Ji[0][0] + dn[a][1] * Ji[1][0];
                    dy[a] = dn[a][0] * Ji[0][1] + dn[a][1] * Ji[1][1];
                }
                double B[3][6] = {{0}};
                for (int a = 0; a < 3; a++) {
                    B[0][2 * a] = dx[a];
                    B[1][2 * a + 1] = dy[a];
                    B[2][2 * a] = dy[a];
                    B[2][2 * a + 1] = dx[a];
                }
                double area = det / 2;
                for (int p = 0; p < 6; p++)
                    for (int q = 0; q < 6; q++) {
                        double s = 0;
                        for (int r = 0; r < 3; r++)
                            for (int t = 0; t < 3; t++)
                                s += B[r][p] * D[r][t] * B[t][q];
                        int gp = 2 * c[p / 2] + p % 2, gq = 2 * c[q / 2] + q % 2;
                        K[gp + (size_t)gq * nd] += o->t * area * s;
                    }
            }
    /* consistent load: uniform traction on the right edge */
    double len = 0;
    for (int j = 0; j < o->ny; j++) {
        const double *a = xy[membrane_node(o, o->nx, j)], *b = xy[membrane_node(o, o->nx, j + 1)];
        len += hypot(b[0] - a[0], b[1] - a[1]);
    }
    for (int j = 0; j < o->ny; j++) {
        int na = membrane_node(o, o->nx, j), nb = membrane_node(o, o->nx, j + 1);
        double l = hypot(xy[nb][0] - xy[na][0], xy[nb][1] - xy[na][1]);
        for (int k = 0; k < 2; k++) {
            f[2 * na + k] += o->load_right[k] * l / len / 2;
            f[2 * nb + k] += o->load_right[k] * l / len / 2;
        }
    }
    /* keep the free dofs (nodes with i > 0) */
    int *map = malloc(sizeof *map * (size_t)nd), nf = 0;
    for (int d = 0; d < nd; d++)
        map[d] = (d / 2) % (o->nx + 1) == 0 ? -1 : nf++;
    double *Kf = calloc((size_t)nf * nf, sizeof *Kf), *ff = calloc((size_t)nf, sizeof *ff);
    for (int p = 0; p < nd; p++) {
        if (map[p] < 0)
            continue;
        ff[map[p]] = f[p];
        for (int q = 0; q < nd; q++)
            if (map[q] >= 0)
                Kf[map[p] + (size_t)map[q] * nf] = K[p + (size_t)q * nd];
    }
    int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'L', nf, 1, Kf, nf, ff, nf);
    CHECK(info == 0);
    double v = ff[map[2 * cook_tip(o->nx) + 1]];
    free(xy);
    free(K);
    free(f);
    free(map);
    free(Kf);
    free(ff);
    return v;
}

static double eom_tip(int n, int type, double *ux)
{
    eom_system *s = cook_build(n, type);
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    CHECK_MSG(st == EOM_OK, "N=%d type %d: %s", n, type, eom_errmsg(s));
    double v = NAN;
    if (!st) {
        const double *d = eom_result_deflection(r, cook_tip(n));
        v = d[1];
        if (ux)
            *ux = d[0];
        CHECK_MSG(p_bad_warnings(r) == 0, "N=%d type %d", n, type);
        /* the tip body: out-of-plane motions are held */
        CHECK(fabs(d[2]) < 1e-12 && fabs(d[3]) < 1e-12 && fabs(d[4]) < 1e-12);
    }
    eom_result_free(r);
    eom_system_free(s);
    return v;
}

int main(void)
{
    const int sizes[] = {2, 4, 8, 16};
    const int ns = (int)(sizeof sizes / sizeof sizes[0]);
    const double ref = 23.96;
    double v3[4], v5[4], vc[4];
    printf("Cook's membrane, vertical deflection at (48, 52) (reference 23.96)\n");
    printf("%4s %18s %18s %18s\n", "N", "triangle_3", "CST (independent)", "triangle_5");
    for (int k = 0; k < ns; k++) {
        int n = sizes[k];
        membrane_opts o = cook_opts(n, 3);
        vc[k] = cst_reference(&o);
        v3[k] = eom_tip(n, 3, NULL);
        v5[k] = eom_tip(n, 5, NULL);
        printf("%4d %18.12f %18.12f %18.12f\n", n, v3[k], vc[k], v5[k]);
        CHECK_CLOSE(v3[k], vc[k], 1e-10, 0);
        fflush(stdout);
    }
    for (int k = 1; k < ns; k++) {
        /* monotone convergence from below (both elements are too stiff) */
        CHECK_MSG(v3[k] > v3[k - 1] && v3[k] < ref, "triangle_3 N=%d: %g", sizes[k], v3[k]);
        CHECK_MSG(v5[k] > v5[k - 1] && v5[k] < ref, "triangle_5 N=%d: %g", sizes[k], v5[k]);
        /* the error falls with each refinement, at the rate of a
         * second-order method once N >= 8 (triangle_3 is slow to get
         * there: bending locks it on coarse meshes) */
        double r3 = (ref - v3[k]) / (ref - v3[k - 1]), r5 = (ref - v5[k]) / (ref - v5[k - 1]);
        CHECK_MSG(r3 < (sizes[k] >= 16 ? 0.4 : 0.8), "triangle_3 N=%d: error ratio %g", sizes[k], r3);
        CHECK_MSG(r5 < 0.4, "triangle_5 N=%d: error ratio %g", sizes[k], r5);
        /* the drilling element is the better one */
        CHECK(v5[k] > v3[k]);
    }
    /* the finest meshes: within 10 % (triangle_3) and 1 % (triangle_5) */
    CHECK(ref - v3[ns - 1] < 0.1 * ref);
    CHECK(ref - v5[ns - 1] < 0.01 * ref);
    return test_summary("core_triangle_cook");
}
