/* A nonholonomic row that repeats a holonomic one (docs/method.md
 * "Constraint elimination", docs/reliability.md finding 10): the fuzzer's
 * bicycle whose "rear road" holds the rear contact in x, y and z while
 * the "rear tire" also stops its lateral velocity.  Counted by hand: J has
 * 21 independent rows on 24 coordinates (k1 = 3: lean, steer, yaw), the
 * rear tire's row is the rear road's y row, so only the front tire's
 * counts on null(J) (k2 = 2).  At rest that is all: 3 + 2 motion states
 * and the actuator's input state.  Moving, the rear road's rate row
 * J w = J V q and the rear tire's J_nh w = 0 together fix the rear wheel's
 * heading (its y row of J V q = 0), so null(J_r) has 2 + 2 = 4 dimensions
 * against 5 equations: degenerate, whatever the speed.  The rear axle
 * joint sits at y = 17.25 on its own axis (the same joint as at y = 0),
 * where the rear tire's row came out of J_nh N1 at 1.6e-15 with OpenBLAS,
 * above the old rank tolerance of the small factor (3.8e-16): the old
 * code linearised the moving bicycle on that noise pivot and gave 5
 * states, not 6, at rest.  Both storages are asked.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <string.h>

#include "core/equations.h"
#include "eom/eom_json.h"
#include "test_util.h"

static const char *path_name(eomi_path path)
{
    return path == EOMI_PATH_DENSE ? "dense" : "sparse";
}

/* The model at speed v on the path asked: the status, the result in *r. */
static int linearise_at(const char *text, double v, eomi_path path, eom_system **sys,
                        eom_result **r)
{
    eom_json_model *model = eom_json_model_create();
    int st = eom_json_model_load_string(model, text, "degenerate/repeated_nh_bicycle.json", 0);
    CHECK_MSG(st == EOM_OK, "load: %s", eom_json_errmsg(model));
    if (!st)
        st = eom_json_model_set_parameter(model, "v", v);
    if (!st)
        st = eom_json_model_build(model, sys);
    CHECK_MSG(st == EOM_OK, "build: %s", eom_json_errmsg(model));
    int used = -1;
    if (!st)
        st = eomi_linearise_used(*sys, path, r, &used);
    eom_json_model_free(model);
    return st;
}

static void test_at_rest(const char *text, eomi_path path)
{
    eom_system *s = NULL;
    eom_result *r = NULL;
    int st = linearise_at(text, 0.0, path, &s, &r);
    CHECK_MSG(st == EOM_OK, "%s: %s", path_name(path), s ? eom_errmsg(s) : "");
    if (st == EOM_OK) {
        int n = eom_result_dimension(r, EOM_DIM_STATES);
        CHECK_MSG(n == 6, "%s: %d states, 6 by hand", path_name(path), n);
        int named = 0;
        for (int i = 0; i < eom_result_warning_count(r); i++)
            named += strstr(eom_result_warning(r, i), "redundant constraints") &&
                     strstr(eom_result_warning(r, i), "'rear tire'");
        CHECK_MSG(named == 1, "%s: the rear tire is not named redundant", path_name(path));
    }
    eom_result_free(r);
    eom_system_free(s);
}

static void test_moving(const char *text, double v, eomi_path path)
{
    eom_system *s = NULL;
    eom_result *r = NULL;
    int st = linearise_at(text, v, path, &s, &r);
    CHECK_MSG(st == EOM_ERR_NUMERICAL, "%s, v = %g: status %d", path_name(path), v, st);
    const char *msg = s ? eom_errmsg(s) : "";
    CHECK_CONTAINS(msg, "4 independent states but 5 independent equations");
    CHECK_CONTAINS(msg, "item 'rear tire' (nh_point) repeat holonomic ones");
    eom_result_free(r);
    eom_system_free(s);
}

int main(void)
{
    char *text = test_read_text(EOM_TEST_DATA "/degenerate/repeated_nh_bicycle.json");
    CHECK(text != NULL);
    if (!text)
        return test_summary("core_repeated_nh");
    eomi_path paths[] = {EOMI_PATH_DENSE, EOMI_PATH_SPARSE};
    for (int p = 0; p < 2; p++) {
        test_at_rest(text, paths[p]);
        test_moving(text, 5.0, paths[p]);
        test_moving(text, 0.5, paths[p]);
        test_moving(text, 1e-3, paths[p]);
    }
    free(text);
    return test_summary("core_repeated_nh");
}
