/* The report of the bicycle sweep v = 0:0.2:10: compiles, names the system
 * and bodies, shows both stability boundaries (weave 4.29238, capsize
 * 6.02426 m/s) and draws its plots.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "report_util.h"

#include <math.h>
#include <pthread.h>

#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "bicycle_sweep.h"

/* The branches of report_sweep_eigenvalues.dat (p re im fn zeta branch):
 * along every branch the root moves by at most a tenth of the largest
 * |lambda| of the sweep between neighbouring points (a branch that jumps
 * from one root to another jumps by the distance between them), and a
 * conjugate pair shares its branch. */
static void check_branches(const char *dir, const eom_sweep *sw)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/report_sweep_eigenvalues.dat", dir);
    FILE *fp = fopen(path, "r");
    CHECK_MSG(fp != NULL, "no %s", path);
    if (!fp)
        return;
    enum { MAXB = 64 };
    double last_p[MAXB], last_re[MAXB], last_im[MAXB], big = 0.0, worst = 0.0;
    for (int b = 0; b < MAXB; b++)
        last_p[b] = NAN;
    char line[512];
    int rows = 0, nb = 0, pair_ok = 1;
    double prev_re = NAN, prev_im = NAN;
    int prev_b = -1;
    CHECK(fgets(line, sizeof line, fp) && strstr(line, "branch"));
    double step = eom_sweep_value(sw, 1) - eom_sweep_value(sw, 0);
    while (fgets(line, sizeof line, fp)) {
        double p, re, im;
        int b;
        if (sscanf(line, "%lf %lf %lf %*s %*s %d", &p, &re, &im, &b) != 4 || b < 1 || b > MAXB)
            continue;
        rows++;
        nb = b > nb ? b : nb;
        if (im < 0.0) { /* the lower member follows its partner, same branch */
            pair_ok &= b == prev_b && re == prev_re && im == -prev_im;
            continue;
        }
        big = fmax(big, hypot(re, im));
        b--;
        if (fabs(p - last_p[b] - step) < 1e-9 * step)
            worst = fmax(worst, hypot(re - last_re[b], im - last_im[b]));
        last_p[b] = p, last_re[b] = re, last_im[b] = im;
        prev_re = re, prev_im = im, prev_b = b + 1;
    }
    fclose(fp);
    CHECK_MSG(rows > 100, "%d eigenvalue rows", rows);
    CHECK_MSG(pair_ok, "a conjugate pair split over two branches");
    CHECK_MSG(worst <= 0.1 * big, "a branch jumps by %g (largest |lambda| %g)", worst, big);
    CHECK_MSG(nb >= 4 && nb <= 16, "%d branches", nb);
    printf("branches: %d, largest step %g of |lambda| up to %g\n", nb, worst, big);
}

int main(void)
{
    if (report_tools_missing())
        return REPORT_SKIP;
    bicycle_sweep b;
    b.model = eom_json_model_create();
    pthread_mutex_init(&b.lock, NULL);
    int st = eom_json_model_load_file(b.model, EOM_TEST_DATA "/bicycle.json", 0);
    CHECK_MSG(st == EOM_OK, "%s", eom_json_errmsg(b.model));
    double values[51];
    for (int i = 0; i <= 50; i++)
        values[i] = 0.2 * i;
    eom_sweep *sw = NULL;
    eom_system *sys = NULL;
    char err[512] = "";
    if (!st) {
        eom_sweep_options so;
        eom_sweep_options_init(&so);
        so.jobs = 2;
        st = eom_sweep_run(bicycle_sweep_build, &b, 51, values, &so, &sw);
        CHECK_MSG(st == EOM_OK, "sweep: %s", eom_sweep_errmsg(sw));
    }
    if (!st)
        st = bicycle_sweep_build(&b, values[0], &sys);
    if (!st) {
        CHECK(eom_sweep_boundary_count(sw) == 2);
        const char *dir = REPORT_WORK "/sweep";
        make_dir(dir);
        eom_report_options o;
        eom_report_options_init(&o);
        o.parameter = "v";
        o.parameter_units = "m/s";
        st = eom_report_write_sweep(dir, sys, sw, &o, err, sizeof err);
        CHECK_MSG(st == EOM_OK, "eom_report_write_sweep: %s", err);
        if (!st)
            st = compile_report(dir);
        CHECK_MSG(st == 0, "pdflatex failed for the sweep");
        char *t = st ? NULL : report_text(dir);
        if (t) {
            CHECK_CONTAINS(t, "Rigid Rider Bicycle");
            CHECK_CONTAINS(t, "frame");
            CHECK_CONTAINS(t, "rear-wheel");
            CHECK_CONTAINS(t, "Stability boundaries");
            for (int i = 0; i < eom_sweep_boundary_count(sw); i++)
                CHECK_MSG(has_number(t, eom_sweep_boundary(sw, i)->value, 6),
                          "boundary %d missing", i);
            CHECK_CONTAINS(t, "4.29238");
            CHECK_CONTAINS(t, "6.02426");
            CHECK_CONTAINS(t, "complex pair");
            CHECK_CONTAINS(t, "real root");
            CHECK_CONTAINS(t, "Root locus");
            CHECK_CONTAINS(t, "List of Figures");
            /* a gain map per pair, Hankel singular values across the sweep */
            CHECK_CONTAINS(t, "Frequency response across the sweep");
            CHECK_CONTAINS(t, "Gain map of roll angle for steer torque");
            CHECK_CONTAINS(t, "Hankel singular values across the sweep");
            check_branches(dir, sw);
            int page = page_with(t, ": Real parts of the eigenvalues");
            CHECK(page > 0);
            long dark = 0, blue = 0;
            if (page > 0) {
                CHECK(page_pixels(dir, page, &dark, &blue) == 0);
                CHECK_MSG(dark > 3000, "page %d nearly blank (%ld)", page, dark);
                CHECK_MSG(blue > 100, "page %d has no marks (%ld)", page, blue);
            }
            free(t);
        }
    }
    eom_system_free(sys);
    eom_sweep_free(sw);
    eom_json_model_free(b.model);
    pthread_mutex_destroy(&b.lock);
    return test_summary("report_sweep");
}
