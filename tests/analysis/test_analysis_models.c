/* Analysis layer on linearised models: built with the C builder API and
 * loaded from JSON (the benchmark bicycle).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "cook_model.h"
#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "bicycle_benchmark.h"
#include "bicycle_sweep.h"
#include "test_util.h"

static const double PI = 3.14159265358979323846;

static int find_eig(const eom_analysis *an, double re, double im, double tol)
{
    const double *e = eom_analysis_eigenvalues(an);
    for (int i = 0; i < eom_analysis_eigen_count(an); i++)
        if (hypot(e[2 * i] - re, e[2 * i + 1] - im) <= tol * hypot(re, im) + 1e-300)
            return i;
    return -1;
}

static void add_body(eom_system *s, const char *name, double m, double z)
{
    eom_body_desc b;
    eom_body_init(&b);
    b.name = name;
    b.mass = m;
    b.location[2] = z;
    CHECK_STATUS(eom_add_body(s, &b), EOM_OK);
}

static void add_slider(eom_system *s, const char *body, double z)
{
    eom_rigid_point_desc r;
    eom_rigid_point_init(&r);
    r.name = "slider";
    r.body1 = body;
    r.body2 = "ground";
    r.location[0] = r.location[1] = 0;
    r.location[2] = z;
    r.forces = 2;
    r.moments = 3;
    r.axis[0] = r.axis[1] = 0;
    r.axis[2] = 1;
    CHECK_STATUS(eom_add_rigid_point(s, &r), EOM_OK);
}

static void add_flex(eom_system *s, const char *b1, const char *b2, double z, double k, double c)
{
    eom_flex_point_desc f;
    eom_flex_point_init(&f);
    f.name = "flex";
    f.body1 = b1;
    f.body2 = b2;
    f.location[0] = f.location[1] = 0;
    f.location[2] = z;
    f.forces = 1;
    f.moments = 0;
    f.axis[0] = f.axis[1] = 0;
    f.axis[2] = 1;
    f.stiffness[0] = k;
    f.stiffness[1] = 0;
    f.damping[0] = c;
    f.damping[1] = 0;
    CHECK_STATUS(eom_add_flex_point(s, &f), EOM_OK);
}

static void add_io(eom_system *s, const char *body, double z)
{
    eom_actuator_desc a;
    eom_actuator_init(&a);
    a.name = "force";
    a.body1 = body;
    a.body2 = "ground";
    a.location1[0] = a.location1[1] = 0;
    a.location1[2] = z;
    a.location2[0] = a.location2[1] = a.location2[2] = 0;
    CHECK_STATUS(eom_add_actuator(s, &a), EOM_OK);
    eom_sensor_desc d;
    eom_sensor_init(&d);
    d.name = "position";
    d.body1 = body;
    d.body2 = "ground";
    d.location1[0] = d.location1[1] = 0;
    d.location1[2] = z;
    d.location2[0] = d.location2[1] = d.location2[2] = 0;
    CHECK_STATUS(eom_add_sensor(s, &d), EOM_OK);
}

static eom_analysis *linearise_and_analyse(eom_system *s)
{
    eom_result *res = NULL;
    int st = eom_linearise(s, &res);
    CHECK_MSG(st == EOM_OK, "eom_linearise: %s", eom_errmsg(s));
    if (st)
        return NULL;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_analyse_result(res, NULL, &an), EOM_OK);
    eom_result_free(res);
    return an;
}

/* eom_analysis_root_counts against counts known independently. */
static void check_counts(const char *what, const eom_analysis *an, int unstable, int marginal,
                         int stable)
{
    int u = -1, m = -1, s = -1;
    CHECK_STATUS(eom_analysis_root_counts(an, &u, &m, &s), EOM_OK);
    CHECK_MSG(u == unstable && m == marginal && s == stable,
              "%s: %d unstable, %d marginal, %d stable roots; expected %d, %d, %d", what, u, m, s,
              unstable, marginal, stable);
}

static void test_smd(void)
{
    double m = 2.0, k = 50.0, c = 0.8;
    eom_system *s = eom_system_create("smd");
    add_body(s, "block", m, 1.0);
    add_slider(s, "block", 1.0);
    add_flex(s, "block", "ground", 0.5, k, c);
    add_io(s, "block", 1.0);
    eom_analysis *an = linearise_and_analyse(s);
    eom_system_free(s);
    if (!an)
        return;
    double wn = sqrt(k / m), z = c / (2 * sqrt(k * m)), wd = wn * sqrt(1 - z * z);
    CHECK(eom_analysis_eigen_count(an) == 2);
    CHECK(find_eig(an, -z * wn, wd, 1e-12) >= 0);
    CHECK(find_eig(an, -z * wn, -wd, 1e-12) >= 0);
    CHECK(eom_ss_dimension(eom_analysis_explicit(an), EOM_DIM_STATES) == 2);
    CHECK_CLOSE(eom_analysis_gain(an, NULL, NULL)[0], 1 / k, 1e-12, 0);
    /* mode: the block moves along z only */
    const double *md = eom_analysis_mode(an, 0);
    CHECK(md != NULL);
    if (md) {
        CHECK(md[4] == 1.0 && md[5] == 0.0);
        double other = 0;
        for (int i = 0; i < 6; i++)
            if (i != 2)
                other = fmax(other, hypot(md[2 * i], md[2 * i + 1]));
        CHECK(other < 1e-12);
    }
    int nf = eom_analysis_freq_count(an);
    const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
    double maxerr = 0;
    for (int i = 0; i < nf; i++) {
        double w = 2 * PI * f[i];
        double complex ga = 1.0 / (k - m * w * w + I * c * w);
        maxerr = fmax(maxerr, cabs(G[2 * i] + I * G[2 * i + 1] - ga) / cabs(ga));
    }
    CHECK_MSG(maxerr < 1e-10, "G(jw) error %g", maxerr);
    int nt = eom_analysis_time_count(an);
    const double *t = eom_analysis_times(an), *h = eom_analysis_impulse(an);
    double ierr = 0;
    for (int i = 0; i < nt; i++)
        ierr = fmax(ierr, fabs(h[i] - exp(-z * wn * t[i]) * sin(wd * t[i]) / (m * wd)));
    CHECK_MSG(ierr < 1e-10 / (m * wd), "impulse error %g", ierr);
    check_counts("smd", an, 0, 0, 2); /* -zeta wn < 0 */
    eom_analysis_free(an);
}

/* Without damping every root is on the imaginary axis: all marginal,
 * whatever the round-off of the eigen solver (the undamped spring-mass and
 * Cook's membrane, an undamped finite-element model of 2 x 20 in-plane
 * coordinates); NULL pointers are fine. */
static void test_root_counts_undamped(void)
{
    eom_system *s = eom_system_create("smd, undamped");
    add_body(s, "block", 2.0, 1.0);
    add_slider(s, "block", 1.0);
    add_flex(s, "block", "ground", 0.5, 50.0, 0.0);
    add_io(s, "block", 1.0);
    eom_analysis *an = linearise_and_analyse(s);
    eom_system_free(s);
    if (an)
        check_counts("undamped smd", an, 0, 2, 0);
    int u = -1;
    CHECK_STATUS(eom_analysis_root_counts(an, &u, NULL, NULL), EOM_OK);
    CHECK(u == 0);
    eom_analysis_free(an);
    CHECK_STATUS(eom_analysis_root_counts(NULL, &u, NULL, NULL), EOM_ERR_ARGUMENT);
    CHECK(u == 0);

    s = cook_build(4, 3);
    an = linearise_and_analyse(s);
    eom_system_free(s);
    if (an) {
        /* 4 x 4 cells: 20 free nodes of 2 in-plane coordinates, 80 roots */
        int n = eom_analysis_eigen_count(an) - eom_analysis_structural_zeros(an);
        CHECK_MSG(n == 80, "Cook membrane: %d roots", n);
        check_counts("Cook membrane", an, 0, n, 0);
    }
    eom_analysis_free(an);
}

/* block -- damper -- massless node -- spring -- ground */
static void test_massless(void)
{
    double m = 3.0, k = 40.0, c = 2.5;
    eom_system *s = eom_system_create("series");
    add_body(s, "block", m, 1.0);
    add_body(s, "node", 0.0, 0.5);
    add_slider(s, "block", 1.0);
    add_slider(s, "node", 0.5);
    add_flex(s, "block", "node", 0.75, 0.0, c);
    add_flex(s, "node", "ground", 0.25, k, 0.0);
    add_io(s, "block", 1.0);
    eom_analysis *an = linearise_and_analyse(s);
    eom_system_free(s);
    if (!an)
        return;
    const eom_ss *ex = eom_analysis_explicit(an);
    CHECK_MSG(ex && eom_ss_dimension(ex, EOM_DIM_STATES) == 3, "explicit order %d",
              ex ? eom_ss_dimension(ex, EOM_DIM_STATES) : -1);
    CHECK(eom_ss_dimension(eom_analysis_minimal(an), EOM_DIM_STATES) == 3);
    int nf = eom_analysis_freq_count(an);
    const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
    double maxerr = 0;
    for (int i = 0; i < nf; i++) {
        double complex sj = I * 2 * PI * f[i];
        double complex ga = (c * sj + k) / (sj * (m * c * sj * sj + m * k * sj + k * c));
        maxerr = fmax(maxerr, cabs(G[2 * i] + I * G[2 * i + 1] - ga) / cabs(ga));
    }
    CHECK_MSG(maxerr < 1e-9, "G(jw) error %g", maxerr);
    CHECK(isinf(eom_analysis_gain(an, NULL, NULL)[0]));
    CHECK(eom_analysis_zero_count(an) == 1 && fabs(eom_analysis_zeros(an)[0] + k / c) < 1e-9 * k / c);
    eom_analysis_free(an);
}

/* ---- benchmark bicycle from tests/data/bicycle.json --------------------- */

static void test_bicycle(void)
{
    bicycle_sweep b;
    b.model = eom_json_model_create();
    pthread_mutex_init(&b.lock, NULL);
    int st = eom_json_model_load_file(b.model, EOM_TEST_DATA "/bicycle.json", 0);
    CHECK_MSG(st == EOM_OK, "%s", eom_json_errmsg(b.model));
    if (st) {
        eom_json_model_free(b.model);
        return;
    }
    double values[51];
    for (int i = 0; i <= 50; i++)
        values[i] = 0.2 * i;
    eom_sweep_options so;
    eom_sweep_options_init(&so);
    eom_sweep *s1 = NULL, *s2 = NULL;
    st = eom_sweep_run(bicycle_sweep_build, &b, 51, values, &so, &s1);
    CHECK_MSG(st == EOM_OK, "sweep: %s", eom_sweep_errmsg(s1));
    so.jobs = 2;
    st = eom_sweep_run(bicycle_sweep_build, &b, 51, values, &so, &s2);
    CHECK_MSG(st == EOM_OK, "sweep --jobs 2: %s", eom_sweep_errmsg(s2));
    if (eom_sweep_count(s1) == 51 && eom_sweep_count(s2) == 51) {
        for (int v = 0; v <= 10; v++) {
            const eom_analysis *an = eom_sweep_analysis(s1, 5 * v);
            int n = eom_analysis_eigen_count(an), ns = eom_analysis_structural_zeros(an);
            CHECK_MSG(n - ns == 4, "v=%d: %d eigenvalues, %d structural", v, n, ns);
            int unstable = 0;
            for (int j = 0; j < 4; j++) {
                double re = bicycle_benchmark[v][j][0], im = bicycle_benchmark[v][j][1];
                CHECK_MSG(find_eig(an, re, im, 1e-9) >= 0, "v=%d: %.12f%+.12fi not found", v,
                          re, im);
                unstable += re > 0;
            }
            /* the benchmark's own roots: 2 unstable below the weave speed
             * (4.29 m/s), none up to capsize (6.02 m/s), 1 above */
            char what[32];
            snprintf(what, sizeof what, "bicycle v=%d", v);
            check_counts(what, an, unstable, 0, 4 - unstable);
        }
        int nb = eom_sweep_boundary_count(s1);
        CHECK_MSG(nb == 2, "%d boundaries", nb);
        if (nb == 2) {
            const eom_boundary *w = eom_sweep_boundary(s1, 0), *c = eom_sweep_boundary(s1, 1);
            CHECK_CLOSE(w->value, 4.29238253634111, 0, 1e-8);
            CHECK(w->kind == EOM_BOUNDARY_COMPLEX);
            CHECK_CLOSE(c->value, 6.02426201538837, 0, 1e-8);
            CHECK(c->kind == EOM_BOUNDARY_REAL);
            printf("bicycle.json: weave %.15f (err %.2e), capsize %.15f (err %.2e)\n", w->value,
                   w->value - 4.29238253634111, c->value, c->value - 6.02426201538837);
        }
        CHECK(eom_sweep_boundary_count(s2) == nb);
        for (int i = 0; i < nb && i < eom_sweep_boundary_count(s2); i++)
            CHECK(memcmp(eom_sweep_boundary(s1, i), eom_sweep_boundary(s2, i),
                         sizeof(eom_boundary)) == 0);
        for (int i = 0; i < 51; i++) {
            const eom_analysis *a = eom_sweep_analysis(s1, i), *c = eom_sweep_analysis(s2, i);
            CHECK(eom_analysis_eigen_count(a) == eom_analysis_eigen_count(c));
            CHECK(memcmp(eom_analysis_eigenvalues(a), eom_analysis_eigenvalues(c),
                         2 * sizeof(double) * eom_analysis_eigen_count(a)) == 0);
        }
    }
    eom_sweep_free(s1);
    eom_sweep_free(s2);
    pthread_mutex_destroy(&b.lock);
    eom_json_model_free(b.model);
}

/* The pencil decides how many zeros are structural, the explicit A's
 * deflation only where (docs/analysis.md): with a deflation tolerance
 * that no singular value meets, the bicycle at 4 m/s still has its 2
 * structural zeros (lateral position and yaw) and the published roots. */
static void test_pencil_count(void)
{
    eom_json_model *m = eom_json_model_create();
    eom_system *s = NULL;
    int st = eom_json_model_load_file(m, EOM_TEST_DATA "/bicycle.json", 0);
    if (!st)
        st = eom_json_model_set_parameter(m, "v", 4.0);
    if (!st)
        st = eom_json_model_build(m, &s);
    CHECK_MSG(st == EOM_OK, "%s", eom_json_errmsg(m));
    eom_result *res = NULL;
    eom_analysis *an = NULL;
    if (s)
        CHECK_STATUS(eom_linearise(s, &res), EOM_OK);
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0;
    o.deflation_tol = 1e-300;
    if (res)
        CHECK_STATUS(eom_analyse_result(res, &o, &an), EOM_OK);
    if (an) {
        CHECK_MSG(eom_analysis_structural_zeros(an) == 2, "%d structural zeros",
                  eom_analysis_structural_zeros(an));
        CHECK(eom_analysis_eigen_count(an) == 6);
        for (int j = 0; j < 4; j++)
            CHECK_MSG(find_eig(an, bicycle_benchmark[4][j][0], bicycle_benchmark[4][j][1], 1e-9) >= 0,
                      "v=4: %.12f%+.12fi not found", bicycle_benchmark[4][j][0],
                      bicycle_benchmark[4][j][1]);
    }
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(s);
    eom_json_model_free(m);
}

int main(void)
{
    test_smd();
    test_root_counts_undamped();
    test_massless();
    test_bicycle();
    test_pencil_count();
    return test_summary("analysis_models");
}
