/* Modes of a triangulated cantilever plate (in-plane bending), triangle_3
 * and triangle_5, under mesh refinement (cook_model.h's mesh generator):
 * a plate L x h = 8 x 1, thickness 1, E = 1, nu = 0.3, density 1, left edge
 * clamped, lumped masses.  The lowest frequency falls monotonically
 * towards the converged plane-stress value as the mesh is refined, which
 * lies a little below Euler-Bernoulli's (shear and rotary inertia, about 2 %
 * at L/h = 8); triangle_5 is close on coarse meshes, triangle_3 (locking in
 * bending) converges slowly from above.  The table is printed
 * (docs/triangles.md shows it).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <lapacke.h>
#include <stdlib.h>

#include "cook_model.h"
#include "test_util.h"

/* All generalised eigenvalues of (A, E) (n x n), by LAPACK's dggev;
 * returns the number of finite ones, stored in re, im (malloc'd). */
static int all_eigenvalues(const eom_result *r, double **re, double **im)
{
    int n;
    const double *A = eom_result_matrix(r, EOM_A, &n, NULL);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    double *a = malloc(sizeof(double) * (size_t)n * n), *e = malloc(sizeof(double) * (size_t)n * n);
    double *ar = malloc(sizeof(double) * n), *ai = malloc(sizeof(double) * n),
           *be = malloc(sizeof(double) * n);
    memcpy(a, A, sizeof(double) * (size_t)n * n);
    memcpy(e, E, sizeof(double) * (size_t)n * n);
    *re = malloc(sizeof(double) * n);
    *im = malloc(sizeof(double) * n);
    int k = 0;
    if (LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', n, a, n, e, n, ar, ai, be, NULL, 1, NULL, 1) == 0)
        for (int i = 0; i < n; i++) {
            if (be[i] == 0 || fabs(be[i]) < 1e-12 * hypot(ar[i], ai[i]))
                continue;
            (*re)[k] = ar[i] / be[i];
            (*im)[k] = ai[i] / be[i];
            k++;
        }
    free(a); free(e); free(ar); free(ai); free(be);
    return k;
}

/* Lowest natural frequency (rad/s) and a check that every eigenvalue is
 * an undamped oscillation. */
static double lowest(int nx, int ny, int type, int *nmodes)
{
    membrane_opts o = {{{0, 0}, {8, 0}, {8, 1}, {0, 1}}, nx, ny, type, 1.0, 0.3, 1.0, 1.0, 1,
                       {0, 0}};
    eom_system *s = membrane_build(&o);
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    CHECK_MSG(st == EOM_OK, "%dx%d triangle_%d: %s", nx, ny, type, eom_errmsg(s));
    double w = NAN;
    *nmodes = 0;
    if (!st) {
        for (int i = 0; i < eom_result_warning_count(r); i++)
            CHECK_MSG(!strstr(eom_result_warning(r, i), "best guess") &&
                          !strstr(eom_result_warning(r, i), "redundant"),
                      "%s", eom_result_warning(r, i));
        int dof = eom_result_dimension(r, EOM_DIM_DOF);
        int free_nodes = nx * (ny + 1);
        CHECK(dof == (type == 5 ? 3 : 2) * free_nodes);
        double *re, *im;
        int ne = all_eigenvalues(r, &re, &im);
        CHECK_MSG(ne == 2 * dof, "%dx%d triangle_%d: %d eigenvalues, %d dof", nx, ny, type, ne, dof);
        w = INFINITY;
        int bad = 0;
        for (int i = 0; i < ne; i++) {
            double m = hypot(re[i], im[i]);
            if (!(fabs(re[i]) < 1e-7 * m) && bad++ < 3)
                CHECK_MSG(0, "%dx%d triangle_%d: eigenvalue %g%+gi", nx, ny, type, re[i], im[i]);
            w = fmin(w, m);
        }
        CHECK(bad == 0);
        *nmodes = ne / 2;
        free(re);
        free(im);
    }
    eom_result_free(r);
    eom_system_free(s);
    return w;
}

int main(void)
{
    const double L = 8, h = 1, E = 1, rho = 1;
    const double beta = 1.875104068711961; /* first root of cos b cosh b = -1 */
    const double w_eb = beta * beta * sqrt(E * h * h * h / 12 / (rho * h * L * L * L * L));
    const int nxs[] = {8, 16, 32}, nys[] = {1, 2, 4};
    const int nm = 3;
    double w3[3], w5[3];
    printf("Cantilever plate 8 x 1, lowest frequency / Euler-Bernoulli (%.10f rad/s)\n", w_eb);
    printf("%8s %16s %16s\n", "mesh", "triangle_3", "triangle_5");
    for (int k = 0; k < nm; k++) {
        int n3, n5;
        w3[k] = lowest(nxs[k], nys[k], 3, &n3);
        w5[k] = lowest(nxs[k], nys[k], 5, &n5);
        printf("%5dx%-2d %16.10f %16.10f\n", nxs[k], nys[k], w3[k] / w_eb, w5[k] / w_eb);
        fflush(stdout);
    }
    /* Richardson estimate of the converged value from triangle_5 (second
     * order: error ~ h^2) */
    double w_inf = w5[nm - 1] + (w5[nm - 1] - w5[nm - 2]) / 3;
    printf("triangle_5 extrapolated: %.10f of Euler-Bernoulli\n", w_inf / w_eb);
    for (int k = 1; k < nm; k++) {
        /* monotone from above */
        CHECK_MSG(w3[k] < w3[k - 1], "triangle_3 %dx%d: %g", nxs[k], nys[k], w3[k]);
        CHECK_MSG(w5[k] < w5[k - 1], "triangle_5 %dx%d: %g", nxs[k], nys[k], w5[k]);
        CHECK(w3[k] > w5[k]);
        /* the error with respect to the converged value at least halves */
        CHECK(w3[k] - w_inf < 0.5 * (w3[k - 1] - w_inf));
        CHECK(w5[k] - w_inf < 0.5 * (w5[k - 1] - w_inf));
    }
    CHECK(w3[nm - 1] > w_inf && w5[nm - 1] > w_inf);
    /* the converged plane-stress value: a little below Euler-Bernoulli */
    CHECK(w_inf < w_eb && w_inf > 0.95 * w_eb);
    /* the finest meshes */
    CHECK(w5[nm - 1] < 1.01 * w_inf);
    CHECK(w3[nm - 1] < 1.25 * w_inf);
    return test_summary("core_triangle_modes");
}
