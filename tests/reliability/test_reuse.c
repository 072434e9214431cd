/* Repeated linearisation (docs/api.md, "Repeated linearisation"): on every
 * example model, eom_linearise_into of the same system asks the system's
 * allocator for nothing from the second call on (when the model gives no
 * warnings; one block per warning text and list otherwise, bounded
 * below), and every result is bit-identical to the first linearisation of
 * a fresh system.  A result of another shape (another model's) is
 * reused too and gives the same numbers; a failing call leaves an empty
 * result; an allocation failure inside eom_linearise_into (of the bicycle,
 * and of cook_2, on the structured path) gives EOM_ERR_NOMEM, except in
 * the optional copy of the kept factorisation, which is then not kept
 * (the result is the reference all the same); nothing leaks.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "test_util.h"

#define MAX_MODELS 128
#define REPEATS 4

static char paths[MAX_MODELS][REL_PATH_MAX];

static int same_string(const char *a, const char *b)
{
    return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

/* 1 when every number, name and warning of a and b is the same (bits). */
static int same_result(const eom_result *a, const eom_result *b)
{
    for (int d = 0; d <= EOM_DIM_ITEMS; d++)
        if (eom_result_dimension(a, d) != eom_result_dimension(b, d))
            return 0;
    for (int k = EOM_A; k <= EOM_PHI; k++) {
        int ra, ca, rb, cb;
        const double *x = eom_result_matrix(a, k, &ra, &ca), *y = eom_result_matrix(b, k, &rb, &cb);
        if (ra != rb || ca != cb || memcmp(x, y, (size_t)ra * ca * sizeof *x) != 0)
            return 0;
    }
    for (int i = 0; i < eom_result_dimension(a, EOM_DIM_INPUTS); i++)
        if (!same_string(eom_result_input_name(a, i), eom_result_input_name(b, i)) ||
            !same_string(eom_result_input_units(a, i), eom_result_input_units(b, i)))
            return 0;
    for (int i = 0; i < eom_result_dimension(a, EOM_DIM_OUTPUTS); i++)
        if (!same_string(eom_result_output_name(a, i), eom_result_output_name(b, i)) ||
            !same_string(eom_result_output_units(a, i), eom_result_output_units(b, i)))
            return 0;
    for (int i = 0; i < eom_result_dimension(a, EOM_DIM_BODIES); i++)
        if (!same_string(eom_result_body_name(a, i), eom_result_body_name(b, i)) ||
            memcmp(eom_result_deflection(a, i), eom_result_deflection(b, i), 6 * sizeof(double)))
            return 0;
    if (eom_result_preload_count(a) != eom_result_preload_count(b) ||
        eom_result_warning_count(a) != eom_result_warning_count(b) ||
        !same_string(eom_result_name(a), eom_result_name(b)))
        return 0;
    for (int i = 0; i < eom_result_preload_count(a); i++) {
        const eom_preload *p = eom_result_preload(a, i), *q = eom_result_preload(b, i);
        if (!same_string(p->name, q->name) || p->count != q->count || p->kind != q->kind ||
            memcmp(p->values, q->values, (size_t)p->count * sizeof *p->values))
            return 0;
    }
    for (int i = 0; i < eom_result_warning_count(a); i++)
        if (!same_string(eom_result_warning(a, i), eom_result_warning(b, i)))
            return 0;
    return 1;
}

typedef struct loaded {
    eom_json_model *model;
    eom_system *sys;
} loaded;

/* a == NULL: the C library's allocator. */
static int load(const char *path, rel_alloc *a, loaded *l)
{
    l->sys = NULL;
    l->model = a ? eom_json_model_create_with_allocator(rel_realloc, rel_free, a)
                 : eom_json_model_create();
    if (!l->model || eom_json_model_load_file(l->model, path, 0) ||
        eom_json_model_build(l->model, &l->sys))
        return 0;
    return 1;
}

static void unload(loaded *l)
{
    eom_system_free(l->sys);
    eom_json_model_free(l->model);
}

/* The first linearisation of a fresh system of the model (the reference). */
static eom_result *reference(const char *path)
{
    loaded l;
    eom_result *ref = NULL;
    if (load(path, NULL, &l))
        eom_linearise(l.sys, &ref);
    unload(&l);
    return ref;
}

/* Calls of the allocator that warnings may make in one call: the pending
 * text, its copy in the result and in the system's list, and the growth
 * of those lists. */
static long warning_allocations(const eom_result *res)
{
    int w = eom_result_warning_count(res);
    return w ? 3 * w + 6 : 0;
}

/* Repeated eom_linearise_into on one system of allocator a; *carry is
 * the last result of the previous model (another shape, the same
 * allocator), reused by the first call; the last result is left there. */
static void repeat_model(const char *path, const eom_result *ref, rel_alloc *a,
                         eom_result **carry)
{
    loaded l;
    CHECK_MSG(load(path, a, &l), "%s: cannot load", path);
    eom_result *res = *carry;
    if (!res)
        CHECK_STATUS(eom_linearise(l.sys, &res), EOM_OK);
    for (int rep = 0; rep < REPEATS && res; rep++) {
        long before = a->calls;
        int st = eom_linearise_into(l.sys, res);
        long calls = a->calls - before;
        CHECK_MSG(st == EOM_OK, "%s: call %d gave %s (%s)", path, rep, rel_status_name(st),
                  eom_errmsg(l.sys));
        CHECK_MSG(same_result(res, ref), "%s: call %d differs from a fresh linearisation", path,
                  rep);
        eom_clear_warnings(l.sys);
        if (rep > 0)
            CHECK_MSG(calls <= warning_allocations(res),
                      "%s: call %d of eom_linearise_into made %ld allocations (at most %ld)", path,
                      rep, calls, warning_allocations(res));
    }
    *carry = res;
    unload(&l);
}

/* A failing linearisation empties the reused result (any: path's). */
static void failing_call(const char *path, const eom_result *any)
{
    rel_alloc a = {0};
    loaded l;
    eom_result *res = NULL;
    CHECK(load(path, &a, &l));
    CHECK_STATUS(eom_linearise(l.sys, &res), EOM_OK);
    eom_system *empty = eom_system_create_with_allocator("empty", rel_realloc, rel_free, &a);
    CHECK(eom_linearise_into(empty, res) != EOM_OK);
    CHECK(eom_result_dimension(res, EOM_DIM_STATES) == 0);
    CHECK(eom_result_matrix(res, EOM_A, NULL, NULL) == NULL);
    CHECK(eom_result_warning_count(res) == 0);
    /* and is reused again after */
    CHECK_STATUS(eom_linearise_into(l.sys, res), EOM_OK);
    CHECK(eom_result_dimension(res, EOM_DIM_STATES) == eom_result_dimension(any, EOM_DIM_STATES));
    CHECK_STATUS(eom_linearise_into(NULL, res), EOM_ERR_ARGUMENT);
    CHECK_STATUS(eom_linearise_into(l.sys, NULL), EOM_ERR_ARGUMENT);
    eom_result_free(res);
    eom_system_free(empty);
    unload(&l);
    CHECK(a.live == 0);
}

/* The k-th allocation of an eom_linearise_into fails, for every k: the
 * result reused is of another shape (other's, so that the call has to
 * grow or shrink every part of it), EOM_ERR_NOMEM, then a retry gives the
 * reference.  At least one failure is walked, or the test proves
 * nothing. */
static void allocation_failures(const char *path, const eom_result *ref, const char *other)
{
    long k, optional = 0; /* harmless failures before the last allocation */
    long runs = 0;        /* ... in runs of consecutive k: one per kept copy */
    int was_optional = 0;
    for (k = 1; k < 100000; k++) {
        rel_alloc a = {0};
        loaded l, o;
        eom_result *res = NULL;
        CHECK(load(path, &a, &l));
        CHECK(load(other, &a, &o));
        CHECK_STATUS(eom_linearise(o.sys, &res), EOM_OK);
        unload(&o);
        CHECK(!same_result(res, ref));
        a.fail_at = a.calls + k;
        long fail_at = a.fail_at;
        int st = eom_linearise_into(l.sys, res);
        int failed = a.failed > 0;
        a.fail_at = 0;
        /* the allocations whose failure is harmless: the pool's room for
         * the next call after a change of shape (pool.c, eomi_pool_end),
         * the last of the call, and the copies of the kept constraint
         * factorisation (optional: not kept then; storage_dense.c,
         * eomi_factor_kept); the result is checked below all the same */
        int harmless = failed && st == EOM_OK;
        int is_optional = harmless && a.calls != fail_at;
        optional += is_optional;
        runs += is_optional && !was_optional;
        was_optional = is_optional;
        if (failed && !harmless) {
            CHECK_MSG(st == EOM_ERR_NOMEM, "k=%ld: %s", k, rel_status_name(st));
            CHECK(eom_result_dimension(res, EOM_DIM_STATES) == 0);
            CHECK_STATUS(eom_linearise_into(l.sys, res), EOM_OK);
        }
        CHECK_MSG(same_result(res, ref), "k=%ld: the result differs after a failure", k);
        eom_result_free(res);
        unload(&l);
        CHECK_MSG(a.live == 0, "k=%ld: %ld blocks leaked", k, a.live);
        if (!failed)
            break;
    }
    CHECK_MSG(k > 1, "%s: no allocation failure walked", path);
    /* the first eom_linearise_into keeps a factorisation, whose copy's
     * failures must leave the call successful */
    CHECK_MSG(optional > 0, "%s: no failure of the kept factorisation's copy walked", path);
    /* the copy's allocations follow one another: a harmless failure
     * anywhere else would be a swallowed out-of-memory error */
    CHECK_MSG(runs == 1, "%s: harmless failures in %ld separate runs, not the copy's one", path,
              runs);
    printf("%s (from a result of %s): %ld allocation failures in eom_linearise_into walked, "
           "%ld of them harmless (the kept factorisation), in %ld run\n",
           path, other, k - 1, optional, runs);
}

/* The first model whose result has another number of states than ref,
 * or NULL. */
static const char *other_shape(int n, const eom_result *ref)
{
    for (int i = 0; i < n; i++) {
        eom_result *r = reference(paths[i]);
        int states = r ? eom_result_dimension(r, EOM_DIM_STATES) : -1;
        eom_result_free(r);
        if (states >= 0 && states != eom_result_dimension(ref, EOM_DIM_STATES))
            return paths[i];
    }
    return NULL;
}

/* The allocation failures of the model file named file (and with
 * failing, the failing call), into a result of another model's shape.
 * The model is named, not taken from the list's order, so that what is
 * walked stays the same when a model file is added. */
static void walk_failures(int n, const char *file, int failing)
{
    const char *path = NULL;
    for (int i = 0; i < n && !path; i++) {
        const char *slash = strrchr(paths[i], '/');
        if (strcmp(slash ? slash + 1 : paths[i], file) == 0)
            path = paths[i];
    }
    CHECK_MSG(path != NULL, "%s is not among the models", file);
    eom_result *ref = path ? reference(path) : NULL;
    CHECK(ref != NULL);
    const char *other = ref ? other_shape(n, ref) : NULL;
    CHECK(other != NULL);
    if (ref && failing)
        failing_call(path, ref);
    if (ref && other)
        allocation_failures(path, ref, other);
    eom_result_free(ref);
}

int main(void)
{
    int n = rel_find_models(paths, MAX_MODELS);
    CHECK(n > 0);
    rel_alloc shared = {0};
    eom_result *carry = NULL;
    int checked = 0;
    for (int i = 0; i < n; i++) {
        eom_result *ref = reference(paths[i]);
        if (!ref)
            continue; /* models that do not linearise are the corpus's business */
        repeat_model(paths[i], ref, &shared, &carry);
        eom_result_free(ref);
        checked++;
    }
    eom_result_free(carry);
    CHECK_MSG(shared.live == 0, "%ld blocks leaked", shared.live);
    CHECK(checked > 10);
    /* the bicycle on the dense path, and cook_2 on the structured path,
     * whose first eom_linearise_into keeps the sparse factorisation
     * (storage_sparse.c, make_cache) */
    walk_failures(n, "bicycle.json", 1);
    walk_failures(n, "cook_2.json", 0);
    printf("%d models linearised repeatedly into one result\n", checked);
    return test_summary("reliability_reuse");
}
