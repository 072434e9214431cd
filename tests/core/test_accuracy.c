/* Accuracy warnings (issue 13.6): springs in series through a massless
 * body.  A body of mass m is joined by k1 to a massless body, which k2
 * joins to the ground, both free only along x: one mode,
 *   omega^2 = k1 k2 / ((k1 + k2) m).
 * Eliminating the massless body forms k1 - k1^2 / (k1 + k2), which loses
 * the digits of k1 / k2: from 1e12 on the result is warned about, naming
 * the massless body and both springs; at 1e3 it is exact to 1e-9 and not
 * warned about.  With the stiff spring on the ground side (k2 >> k1)
 * nothing cancels, the result stays exact and there is no warning.  Both storages (dense, structured) must
 * agree, including the warning.
 *
 * The preload solve: a body of weight W hung from two springs to anchors
 * at (+-1, 0, h), free in x and z only.  The tensions follow from
 * equilibrium alone, T = W / (2 sin theta) with tan theta = h, from a
 * system of condition cot theta: at theta = 1e-3 exact and not warned
 * about, at 1e-11 warned about, naming both springs.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "core/equations.h"
#include "phys_util.h"

static const double mass = 2.0, soft = 1000.0;

static eom_system *series_build(double k1, double k2)
{
    eom_system *s = eom_system_create("springs in series");
    p_body(s, "mass", mass, 0, 0, 0, 0.1, 0.1, 0.1);
    p_body(s, "link", 0, 1, 0, 0, 0, 0, 0);
    p_spring(s, "k1", "mass", (double[3]){0, 0, 0}, "link", (double[3]){1, 0, 0}, k1, 0, 0);
    p_spring(s, "k2", "link", (double[3]){1, 0, 0}, "ground", (double[3]){2, 0, 0}, k2, 0, 0);
    /* all but x held: 2 forces normal to x, 3 moments */
    p_rigid(s, "guide mass", "mass", "ground", 0, 0, 0, 2, 3, 1, 0, 0);
    p_rigid(s, "guide link", "link", "ground", 1, 0, 0, 2, 3, 1, 0, 0);
    return s;
}

static int has_accuracy_warning(const eom_result *r)
{
    int found = 0;
    for (int i = 0; i < eom_result_warning_count(r); i++)
        found += strstr(eom_result_warning(r, i), "accuracy lost") != NULL;
    return found;
}

static void series_case(double k1, double k2, int expect_warning)
{
    for (int path = EOMI_PATH_DENSE; path <= EOMI_PATH_SPARSE; path++) {
        eom_system *s = series_build(k1, k2);
        eom_result *r = NULL;
        int st = eomi_linearise_path(s, (eomi_path)path, &r);
        CHECK_MSG(st == EOM_OK, "k1 %g k2 %g: %s", k1, k2, eom_errmsg(s));
        if (st) {
            eom_system_free(s);
            continue;
        }
        int warned = has_accuracy_warning(r);
        CHECK_MSG(warned == expect_warning, "k1 %g k2 %g path %d: %d accuracy warnings", k1, k2,
                  path, warned);
        for (int i = 0; warned && i < eom_result_warning_count(r); i++) {
            const char *w = eom_result_warning(r, i);
            CHECK_CONTAINS(w, "'link'");
            CHECK_CONTAINS(w, "'k1'");
            CHECK_CONTAINS(w, "'k2'");
            CHECK(strstr(w, "'mass'") == NULL);
        }
        CHECK(eom_warning_count(s) == eom_result_warning_count(r));
        if (!expect_warning) {
            test_eig ev;
            p_max_real(r, &ev);
            double w = sqrt(k1 * k2 / ((k1 + k2) * mass));
            CHECK_MSG(ev.n == 2, "k1 %g k2 %g: %d eigenvalues", k1, k2, ev.n);
            CHECK_EIG(&ev, 0, w, 1e-9, 0);
            CHECK_EIG(&ev, 0, -w, 1e-9, 0);
        }
        eom_result_free(r);
        eom_system_free(s);
    }
}

static void vee_case(double h, int expect_warning)
{
    const double W = 9.81 * mass;
    for (int path = EOMI_PATH_DENSE; path <= EOMI_PATH_SPARSE; path++) {
        eom_system *s = eom_system_create("flat vee");
        p_body(s, "apex", mass, 0, 0, 0, 0.1, 0.1, 0.1);
        p_weight(s, "apex", 0, 0, -9.81);
        p_spring(s, "left", "apex", (double[3]){0, 0, 0}, "ground", (double[3]){-1, 0, h}, soft,
                 0, 0);
        p_spring(s, "right", "apex", (double[3]){0, 0, 0}, "ground", (double[3]){1, 0, h}, soft,
                 0, 0);
        p_rigid(s, "plane", "apex", "ground", 0, 0, 0, 1, 3, 0, 1, 0);
        eom_result *r = NULL;
        int st = eomi_linearise_path(s, (eomi_path)path, &r);
        CHECK_MSG(st == EOM_OK, "h %g: %s", h, eom_errmsg(s));
        if (!st) {
            int warned = has_accuracy_warning(r);
            CHECK_MSG(warned == expect_warning, "h %g path %d: %d accuracy warnings", h, path,
                      warned);
            for (int i = 0; warned && i < eom_result_warning_count(r); i++) {
                CHECK_CONTAINS(eom_result_warning(r, i), "preloads");
                CHECK_CONTAINS(eom_result_warning(r, i), "'left'");
                CHECK_CONTAINS(eom_result_warning(r, i), "'right'");
            }
            const eom_preload *pl = p_preload(r, "left");
            double T = W / (2 * sin(atan(h)));
            CHECK(pl != NULL);
            if (pl && !expect_warning)
                CHECK_CLOSE(pl->values[0], T, 1e-9, 0);
        }
        eom_result_free(r);
        eom_system_free(s);
    }
}

int main(void)
{
    vee_case(1e-3, 0);
    vee_case(1e-11, 1);
    const double ratios[] = {1e3, 1e12, 1e15, 1e18};
    for (size_t i = 0; i < sizeof ratios / sizeof ratios[0]; i++) {
        series_case(ratios[i] * soft, soft, ratios[i] > 1e9); /* the stiff spring on the mass */
        series_case(soft, ratios[i] * soft, 0);                /* on the ground: exact */
    }
    series_case(soft, soft, 0);
    return test_summary("accuracy");
}
