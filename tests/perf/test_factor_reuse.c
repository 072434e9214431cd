/* The constraint factorisation kept by a result for eom_linearise_into
 * (equations.h, eomi_factor_cache): a sweep of the benchmark bicycle
 * (examples/models/bicycle.json) over its speed v and over gravity g, one
 * fresh system per point as eom_sweep_run builds them, into one result,
 * takes the kept factorisation at every point after the first; a change
 * of the rake (the steering head's geometry: J changes) is detected and
 * factored afresh, and so is a change back.  Every result is bit for bit
 * that of eom_linearise on a fresh system.  The structured path (chain of
 * 30 bodies) keeps nothing and reuses nothing.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <string.h>

#include "chain_model.h"
#include "core/result.h"
#include "eom/eom.h"
#include "eom/eom_json.h"
#include "test_util.h"

static const char *bicycle_path = EOM_EXAMPLE_MODELS "/bicycle.json";

/* 1 when every matrix, deflection and preload of a and b has the same bits. */
static int same_numbers(const eom_result *a, const eom_result *b)
{
    for (int k = EOM_A; k <= EOM_PHI; k++) {
        int ra, ca, rb, cb;
        const double *x = eom_result_matrix(a, k, &ra, &ca), *y = eom_result_matrix(b, k, &rb, &cb);
        if (ra != rb || ca != cb || memcmp(x, y, (size_t)ra * ca * sizeof *x) != 0)
            return 0;
    }
    int nb = eom_result_dimension(a, EOM_DIM_BODIES);
    if (nb != eom_result_dimension(b, EOM_DIM_BODIES) ||
        eom_result_preload_count(a) != eom_result_preload_count(b) ||
        eom_result_warning_count(a) != eom_result_warning_count(b))
        return 0;
    for (int i = 0; i < nb; i++)
        if (memcmp(eom_result_deflection(a, i), eom_result_deflection(b, i), 6 * sizeof(double)))
            return 0;
    for (int i = 0; i < eom_result_preload_count(a); i++) {
        const eom_preload *p = eom_result_preload(a, i), *q = eom_result_preload(b, i);
        if (p->count != q->count ||
            memcmp(p->values, q->values, (size_t)p->count * sizeof *p->values))
            return 0;
    }
    return 1;
}

static eom_system *bicycle_at(eom_json_model *model, const char *name, double value)
{
    eom_system *sys = NULL;
    CHECK_STATUS(eom_json_model_set_parameter(model, name, value), EOM_OK);
    CHECK_STATUS(eom_json_model_build(model, &sys), EOM_OK);
    return sys;
}

/* One point: eom_linearise_into res on a fresh system at name = value,
 * against eom_linearise on another; returns how many reuses it added. */
static long point(eom_json_model *model, const char *name, double value, eom_result *res)
{
    long before = eomi_result_factor_reuses(res);
    eom_system *sys = bicycle_at(model, name, value), *other = bicycle_at(model, name, value);
    eom_result *fresh = NULL;
    CHECK_STATUS(eom_linearise_into(sys, res), EOM_OK);
    CHECK_STATUS(eom_linearise(other, &fresh), EOM_OK);
    CHECK_MSG(fresh && same_numbers(res, fresh),
              "%s = %g: eom_linearise_into differs from a fresh eom_linearise", name, value);
    eom_result_free(fresh);
    eom_system_free(sys);
    eom_system_free(other);
    return eomi_result_factor_reuses(res) - before;
}

static void bicycle_sweeps(void)
{
    eom_json_model *model = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_file(model, bicycle_path, 0), EOM_OK);
    eom_system *sys = bicycle_at(model, "v", 0.0);
    eom_result *res = NULL;
    CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    eom_system_free(sys);
    CHECK(eomi_result_factor_reuses(res) == 0);
    /* the first eom_linearise_into factors (nothing kept yet), the rest reuse */
    CHECK(point(model, "v", 0.2, res) == 0);
    for (int i = 2; i <= 50; i++)
        CHECK_MSG(point(model, "v", 0.2 * i, res) == 1, "v = %g: not reused", 0.2 * i);
    CHECK(eomi_result_factor_reuses(res) == 49);
    CHECK(point(model, "g", -9.7, res) == 1); /* loads, not geometry */
    CHECK(point(model, "g", -9.81, res) == 1);
    /* the rake moves the head joint and tilts its axis: J differs */
    CHECK(point(model, "rake", 0.3, res) == 0);
    CHECK(point(model, "rake", 0.3, res) == 1);
    CHECK(point(model, "rake", 0.3 + 1e-15, res) == 0);
    CHECK(point(model, "rake", 3.14159265358979323846 / 10, res) == 0);
    CHECK(point(model, "v", 5.0, res) == 1);
    eom_result_free(res);
    eom_json_model_free(model);
}

/* The structured path (24 bodies and more) keeps no dense factorisation. */
static void structured_path_keeps_nothing(void)
{
    eom_system *sys = chain_build(30, 0.5, 1.0, 1000.0);
    eom_result *res = NULL;
    CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    for (int i = 0; i < 3; i++)
        CHECK_STATUS(eom_linearise_into(sys, res), EOM_OK);
    CHECK(eomi_result_factor_reuses(res) == 0);
    eom_result_free(res);
    eom_system_free(sys);
}

int main(void)
{
    bicycle_sweeps();
    structured_path_keeps_nothing();
    return test_summary("perf_factor_reuse");
}
