/* The constraint factorisation kept by a result for eom_linearise_into
 * (equations.h, eomi_factor_cache): a sweep of the benchmark bicycle
 * (examples/models/bicycle.json) over its speed v and over gravity g, one
 * fresh system per point as eom_sweep_run builds them, into one result,
 * takes the kept factorisation at every point after the first; a change
 * of the rake (the steering head's geometry: J changes) is detected and
 * factored afresh, and so is a change back.  Every result is bit for bit
 * that of eom_linearise on a fresh system.  The same on the structured
 * path (a chain of 30 bodies, with and without a nonholonomic row): the
 * springs and masses reuse, the link length and J_nh do not.  The
 * physical coordinates' picks kept beside the factorisation are taken with
 * it while the coordinate items' rows are the same, and picked afresh when
 * a coordinate moves to another body, when only the model's length (the
 * translations' weight) changes, and when the kinematic rows turn from
 * unit (a' = b) to not and back; T Y and Lb^-1 are reserved only by a
 * factorisation whose picks need them.  The picks are not taken when the
 * elimination's Phi is not N1's (an inconsistent W's fallback).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <string.h>

#include "chain_model.h"
#include "core/coordinates.h"
#include "core/equations.h"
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

/* eom_linearise_into res on sys against eom_linearise on other (the same
 * model built again; both freed); returns how many reuses it added and
 * sets *sparse (may be NULL) to whether the fresh result is the
 * structured path's. */
static long compare_into(eom_system *sys, eom_system *other, eom_result *res, const char *what,
                         int *sparse)
{
    long before = eomi_result_factor_reuses(res);
    eom_result *fresh = NULL;
    CHECK_STATUS(eom_linearise_into(sys, res), EOM_OK);
    CHECK_STATUS(eomi_linearise_used(other, EOMI_PATH_AUTO, &fresh, sparse), EOM_OK);
    CHECK_MSG(fresh && same_numbers(res, fresh),
              "%s: eom_linearise_into differs from a fresh eom_linearise", what);
    eom_result_free(fresh);
    eom_system_free(sys);
    eom_system_free(other);
    return eomi_result_factor_reuses(res) - before;
}

/* One point: a fresh system at name = value (twice). */
static long point(eom_json_model *model, const char *name, double value, eom_result *res)
{
    char what[64];
    snprintf(what, sizeof what, "%s = %g", name, value);
    return compare_into(bicycle_at(model, name, value), bicycle_at(model, name, value), res, what,
                        NULL);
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
    CHECK(eomi_result_pick_reuses(res) == 49); /* and the coordinates' picks */
    CHECK(point(model, "g", -9.7, res) == 1); /* loads, not geometry */
    CHECK(point(model, "g", -9.81, res) == 1);
    /* the rake moves the head joint and tilts its axis: J differs */
    CHECK(point(model, "rake", 0.3, res) == 0);
    CHECK(point(model, "rake", 0.3, res) == 1);
    CHECK(point(model, "rake", 0.3 + 1e-15, res) == 0);
    CHECK(point(model, "rake", 3.14159265358979323846 / 10, res) == 0);
    CHECK(point(model, "v", 5.0, res) == 1);
    CHECK(eomi_result_pick_reuses(res) == 49 + 4); /* g twice, rake 0.3 again, v 5 */
    eom_result_free(res);
    eom_json_model_free(model);
}

/* A chain on the structured path (24 bodies and more), with a
 * nonholonomic point at its tip when nh (vertical velocity held: one row
 * of J_nh, so fN and N2 are kept too). */
static eom_system *chain_at(int n, double l, double m, double k, int nh)
{
    eom_system *sys = chain_build(n, l, m, k);
    if (nh) {
        char tip[32];
        snprintf(tip, sizeof tip, "link%d", n - 1);
        eom_nh_point_desc d;
        eom_nh_point_init(&d);
        d.body1 = tip;
        d.body2 = "ground";
        d.location[0] = n * l;
        d.location[1] = d.location[2] = 0;
        d.forces = 1;
        d.axis[0] = d.axis[1] = 0;
        d.axis[2] = 1;
        CHECK_STATUS(eom_add_nh_point(sys, &d), EOM_OK);
    }
    return sys;
}

/* One structured point: as point() for the bicycle, and the fresh result
 * must come from the structured path (no fallback). */
static long chain_point(double l, double m, double k, int nh, eom_result *res)
{
    char what[96];
    int sparse = 0;
    snprintf(what, sizeof what, "chain (l %.17g, m %g, k %g, nh %d)", l, m, k, nh);
    long reuses = compare_into(chain_at(30, l, m, k, nh), chain_at(30, l, m, k, nh), res, what,
                               &sparse);
    CHECK_MSG(sparse, "%s: not on the structured path", what);
    CHECK(eom_result_dimension(res, EOM_DIM_NH_CONSTRAINTS) == nh);
    return reuses;
}

/* The structured path keeps its sparse QR of J^T, N1 (and fN, N2): a
 * change of the springs or the masses reuses it, a change of the link
 * length (J) or of the nonholonomic rows does not; a dense cache (the
 * bicycle's) is not taken for a structured model, nor the reverse, but
 * each is kept beside the other's (a result keeps one of each path). */
static void structured_sweeps(void)
{
    eom_json_model *model = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_file(model, bicycle_path, 0), EOM_OK);
    eom_result *res = NULL;
    eom_system *sys = chain_at(30, 0.5, 1.0, 1000.0, 0);
    CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    eom_system_free(sys);
    CHECK(point(model, "v", 1.0, res) == 0); /* the dense path: kept */
    CHECK(point(model, "v", 2.0, res) == 1);
    CHECK(chain_point(0.5, 1.0, 1000.0, 0, res) == 0); /* the dense cache does not fit */
    CHECK(chain_point(0.5, 1.0, 2000.0, 0, res) == 1);
    CHECK(chain_point(0.5, 3.0, 2000.0, 0, res) == 1);
    CHECK(chain_point(0.5 + 1e-15, 3.0, 2000.0, 0, res) == 0); /* J differs */
    CHECK(chain_point(0.5 + 1e-15, 1.0, 1000.0, 0, res) == 1);
    CHECK(chain_point(0.5 + 1e-15, 1.0, 1000.0, 1, res) == 0); /* J_nh differs */
    CHECK(chain_point(0.5 + 1e-15, 1.0, 500.0, 1, res) == 1);
    CHECK(chain_point(0.5 + 1e-15, 2.0, 500.0, 1, res) == 1);
    CHECK(chain_point(0.5, 2.0, 500.0, 1, res) == 0);
    CHECK(point(model, "v", 2.0, res) == 1); /* the dense cache, kept beside the structured */
    CHECK(chain_point(0.5, 2.0, 500.0, 1, res) == 1); /* and the structured beside it */
    CHECK(eomi_result_factor_reuses(res) == 8);
    eom_result_free(res);
    eom_json_model_free(model);
}

/* A rigid point holding body to the ground at (x, 0, 0): all three
 * forces, `moments` moments about axis `axis` (0 x .. 2 z). */
static void to_ground(eom_system *sys, const char *body, double x, int moments, int axis)
{
    eom_rigid_point_desc h;
    eom_rigid_point_init(&h);
    h.body1 = body;
    h.body2 = "ground";
    h.location[0] = x;
    h.location[1] = h.location[2] = 0;
    h.forces = 3;
    h.moments = moments;
    h.axis[0] = h.axis[1] = h.axis[2] = 0;
    h.axis[axis] = 1;
    CHECK_STATUS(eom_add_rigid_point(sys, &h), EOM_OK);
}

/* A chain of 30 links (the structured path's size) that falls back to the
 * dense path: with a second hinge at the root, rank J < q (before any
 * factorisation is kept); without stiffness, a rank-deficient deflection
 * system (after the sparse QR).  Reused, each call takes a kept cache of
 * both paths (the structured one, or its record of the fallback, and the
 * dense one): two reuses a call, and the numbers of a fresh eom_linearise. */
static eom_system *falling_back(int redundant)
{
    eom_system *sys = chain_build(30, 0.5, 1.0, redundant ? 1000.0 : 0.0);
    if (redundant)
        to_ground(sys, "link0", 0.0, 2, 1);
    return sys;
}

static void fallback_sweeps(void)
{
    for (int redundant = 0; redundant < 2; redundant++) {
        eom_result *res = NULL;
        eom_system *sys = falling_back(redundant);
        CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
        eom_system_free(sys);
        for (int i = 0; i < 4; i++) {
            int sparse = 1;
            char what[64];
            snprintf(what, sizeof what, "falling back (redundant %d), call %d", redundant, i);
            long reuses = compare_into(falling_back(redundant), falling_back(redundant), res, what,
                                       &sparse);
            CHECK_MSG(!sparse, "%s: did not fall back", what);
            CHECK_MSG(reuses == (i ? 2 : 0), "%s: %ld reuses", what, reuses);
        }
        eom_result_free(res);
    }
}

/* A chain of n links with a coordinate: the rotation about y of link
 * `on` at its hinge. */
static eom_system *coordinate_chain(int n, double k, int nh, int on)
{
    const double l = 0.5;
    eom_system *sys = chain_at(n, l, 1.0, k, nh);
    char body[32];
    snprintf(body, sizeof body, "link%d", on);
    eom_coordinate_desc d;
    eom_coordinate_init(&d);
    d.name = "turn";
    d.body1 = body;
    d.body2 = "ground";
    const double at[3] = {on * l, 0, 0}, along[3] = {on * l, 1, 0}; /* y */
    memcpy(d.location1, at, sizeof at);
    memcpy(d.location2, along, sizeof along);
    d.twist = 1;
    CHECK_STATUS(eom_add_coordinate(sys, &d), EOM_OK);
    return sys;
}

/* One call: as compare_into, and *picks the pick reuses it added. */
static long coordinate_point(int n, double k, int nh, int on, eom_result *res, long *picks)
{
    char what[96];
    snprintf(what, sizeof what, "chain %d (k %g, nh %d, coordinate on link %d)", n, k, nh, on);
    long before = eomi_result_pick_reuses(res);
    long reuses = compare_into(coordinate_chain(n, k, nh, on), coordinate_chain(n, k, nh, on), res,
                               what, NULL);
    *picks = eomi_result_pick_reuses(res) - before;
    CHECK_MSG(eom_result_state_name(res, 0) && !strcmp(eom_result_state_name(res, 0), "turn"),
              "%s: the first state is not the coordinate", what);
    return reuses;
}

/* Dense (10 links) and structured (30), with and without a nonholonomic
 * row (the velocity picks then come from T Y, not the positions' order):
 * a change of stiffness takes the kept picks; the coordinate on another
 * link (its row S_g differs, N1 does not) picks again. */
static void coordinate_sweeps(void)
{
    for (int c = 0; c < 4; c++) {
        int n = c & 1 ? 30 : 10, nh = c >> 1;
        long picks;
        eom_result *res = NULL;
        eom_system *sys = coordinate_chain(n, 1000.0, nh, 3);
        CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
        eom_system_free(sys);
        CHECK(coordinate_point(n, 1000.0, nh, 3, res, &picks) == 0 && picks == 0);
        CHECK(coordinate_point(n, 2000.0, nh, 3, res, &picks) == 1 && picks == 1);
        CHECK(coordinate_point(n, 500.0, nh, 3, res, &picks) == 1 && picks == 1);
        CHECK(coordinate_point(n, 500.0, nh, 5, res, &picks) == 1 && picks == 0); /* moved */
        CHECK(coordinate_point(n, 800.0, nh, 5, res, &picks) == 1 && picks == 1);
        CHECK(coordinate_point(n, 800.0, nh, 3, res, &picks) == 1 && picks == 0); /* back */
        CHECK(coordinate_point(n, 900.0, nh, 3, res, &picks) == 1 && picks == 1);
        CHECK_MSG(eomi_result_pick_reuses(res) == 4, "chain %d, nh %d: %ld pick reuses", n, nh,
                  eomi_result_pick_reuses(res));
        eom_result_free(res);
    }
}

/* A body on a frictionless plane (free x, y and yaw), held by springs,
 * gliding along x at v: J does not depend on v, the kinematic rows do
 * (a' = b at v = 0 only). */
static const char *glide_json =
    "{ \"name\": \"glide\", \"parameters\": { \"v\": 0 }, \"items\": ["
    "  { \"type\": \"body\", \"name\": \"sled\", \"mass\": 2,"
    "    \"momentsofinertia\": [0.1, 0.1, 0.2], \"location\": [0, 0, 0],"
    "    \"velocity\": [\"v\", 0, 0] },"
    "  { \"type\": \"rigid_point\", \"name\": \"plane\", \"body1\": \"sled\","
    "    \"body2\": \"ground\", \"location\": [0, 0, 0], \"forces\": 1, \"moments\": 2,"
    "    \"axis\": [0, 0, 1] },"
    "  { \"type\": \"flex_point\", \"name\": \"spring\", \"body1\": \"sled\","
    "    \"body2\": \"ground\", \"location\": [0, 0, 0], \"forces\": 2, \"moments\": 1,"
    "    \"axis\": [0, 0, 1], \"stiffness\": [100, 10], \"damping\": [1, 1] } ] }";

static const eomi_kept_picks *dense_picks(const eom_result *res)
{
    for (const eomi_factor_cache *c = res->factors; c; c = c->other)
        if (!c->sparse)
            return &c->picks;
    return NULL;
}

/* v = 0 (unit kinematic rows: the velocity picks are the positions'
 * order, nothing of T Y kept) and v != 0 (picked from T Y) in turn on one
 * result: the factorisation is taken at every call, the picks only when
 * the call before had the same kind of kinematic rows and T Y. */
static void unit_alternation(void)
{
    static const double v[] = {0, 0, 3, 0, 3, 3, 0, 0};
    static const long picked[] = {0, 1, 0, 0, 0, 1, 0, 1}; /* pick reuses */
    eom_json_model *model = eom_json_model_create();
    CHECK_STATUS(eom_json_model_load_string(model, glide_json, "glide", 0), EOM_OK);
    eom_system *sys = bicycle_at(model, "v", 0.0);
    eom_result *res = NULL;
    CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    eom_system_free(sys);
    for (int i = 0; i < (int)(sizeof v / sizeof *v); i++) {
        long picks = eomi_result_pick_reuses(res);
        CHECK_MSG(point(model, "v", v[i], res) == (i > 0), "glide call %d: factorisation", i);
        picks = eomi_result_pick_reuses(res) - picks;
        CHECK_MSG(picks == picked[i], "glide call %d (v = %g): %ld pick reuses", i, v[i], picks);
        const eomi_kept_picks *kp = dense_picks(res);
        CHECK_MSG(kp && kp->block && !kp->vblock == (i < 2),
                  "glide call %d: T Y's room %s", i, kp && kp->vblock ? "made" : "not made");
    }
    eom_result_free(res);
    eom_json_model_free(model);
}

/* The chain of 10 links (dense) with a body fixed to the ground at x:
 * its rows of J do not depend on x, nor does the weighted null space's
 * length (a power of 2), but the largest distance of a mass centre from
 * their centroid, the translations' weight in the picks, does. */
static eom_system *chain_and_far(double x)
{
    eom_system *sys = chain_build(10, 0.5, 1.0, 1000.0);
    eom_body_desc b;
    eom_body_init(&b);
    b.name = "far";
    b.mass = 1;
    b.location[0] = x;
    b.location[1] = b.location[2] = 0;
    b.momentsofinertia[0] = b.momentsofinertia[1] = b.momentsofinertia[2] = 0.1;
    CHECK_STATUS(eom_add_body(sys, &b), EOM_OK);
    to_ground(sys, "far", x, 3, 2);
    return sys;
}

static void length_key(void)
{
    static const double x[] = {3.0, 3.0, 3.1, 3.1, 3.0};
    static const long picked[] = {0, 1, 0, 1, 0};
    eom_result *res = NULL;
    eom_system *sys = chain_and_far(x[0]);
    CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    eom_system_free(sys);
    for (int i = 0; i < (int)(sizeof x / sizeof *x); i++) {
        char what[64];
        snprintf(what, sizeof what, "chain and a body fixed at x = %g", x[i]);
        long picks = eomi_result_pick_reuses(res);
        long reuses = compare_into(chain_and_far(x[i]), chain_and_far(x[i]), res, what, NULL);
        CHECK_MSG(reuses == (i > 0), "%s, call %d: %ld factorisation reuses", what, i, reuses);
        picks = eomi_result_pick_reuses(res) - picks;
        CHECK_MSG(picks == picked[i], "%s, call %d: %ld pick reuses", what, i, picks);
    }
    eom_result_free(res);
}

/* The stages of a linearisation of sys by hand, taking the factorisation
 * kept in res, with the elimination's phi_n1 replaced: the pick reuses
 * that eomi_coordinates then adds; -1 when a stage before it fails
 * (eomi_coordinates is not run on half-built state). */
static long coordinates_by_hand(eom_system *sys, eom_result *res, int phi_n1)
{
    eomi_model m;
    eomi_eqs e;
    eomi_ss ss;
    eomi_coords co;
    memset(&e, 0, sizeof e); /* freed whichever stage fails */
    memset(&ss, 0, sizeof ss);
    memset(&co, 0, sizeof co);
    int st = eomi_model_compile(sys, &m);
    m.factors = &res->factors;
    m.factors_al = &sys->alloc;
    /* Keep in step with run_pipeline (src/core/linearise.c), dense path. */
    if (!st)
        st = eomi_eqs_build(&m, &e);
    if (!st)
        st = eomi_constraints(&m, &e);
    if (!st)
        st = eomi_preload(&m, &e);
    if (!st)
        st = eomi_tangent(&m, &e);
    if (!st)
        st = eomi_check_massless_accuracy(&m, &e);
    if (!st)
        st = eomi_eliminate(&m, &e, &ss);
    CHECK_STATUS(st, EOM_OK);
    long taken = -1;
    if (st == EOM_OK) {
        CHECK(e.kept != NULL && ss.phi_n1); /* the kept factorisation, N1's Phi */
        long before = eomi_result_pick_reuses(res);
        ss.phi_n1 = phi_n1;
        CHECK_STATUS(eomi_coordinates(&m, &e, &ss, &co), EOM_OK);
        CHECK(co.physical);
        taken = eomi_result_pick_reuses(res) - before;
    }
    eomi_coords_free(&sys->alloc, &co);
    eomi_ss_free(&sys->alloc, &ss);
    eomi_eqs_free(&sys->alloc, &e);
    eomi_model_free(&m);
    return taken;
}

/* Phi from the null space of the whole J_r (an inconsistent W's fallback,
 * eliminate.c) depends on V, which no key holds: the kept picks are then
 * not taken (eomi_ss.phi_n1).  No model of examples/ or tests/ reaches
 * that fallback, so the flag is cleared by hand after the elimination. */
static void fallback_picks(void)
{
    eom_system *sys = chain_build(10, 0.5, 1.0, 1000.0);
    eom_result *res = NULL;
    CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    CHECK_STATUS(eom_linearise_into(sys, res), EOM_OK); /* keeps the picks */
    CHECK_MSG(coordinates_by_hand(sys, res, 1) == 1, "Phi = N1: the kept picks not taken");
    CHECK_MSG(coordinates_by_hand(sys, res, 0) == 0, "Phi not N1's: the kept picks taken");
    CHECK_MSG(coordinates_by_hand(sys, res, 1) == 1, "the picks were dropped");
    eom_result_free(res);
    eom_system_free(sys);
}

int main(void)
{
    bicycle_sweeps();
    structured_sweeps();
    fallback_sweeps();
    coordinate_sweeps();
    unit_alternation();
    length_key();
    fallback_picks();
    return test_summary("perf_factor_reuse");
}
