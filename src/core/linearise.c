/* libeom core: eom_linearise, the pipeline of method.md sections 1-8.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/coordinates.h"
#include "core/result.h"
#include "base/pool.h"
#include "linalg/la.h"

/* Sensors name their paired actuator; inputs are numbered in item order. */
static int pair_sensors(eomi_model *m)
{
    for (int i = 0; i < m->nitems; i++) {
        citem *ci = &m->items[i];
        if (ci->type != EOM_ITEM_SENSOR)
            continue;
        const char *want = ((const eom_sensor_desc *)ci->desc)->actuator;
        if (!want || !*want)
            continue;
        int found = -1, count = 0;
        for (int j = 0; j < m->nitems; j++) {
            const citem *cj = &m->items[j];
            if (cj->type != EOM_ITEM_ACTUATOR)
                continue;
            const char *name = ((const eom_actuator_desc *)cj->desc)->name;
            if (name && strcmp(name, want) == 0) {
                found = cj->row0;
                count++;
            }
        }
        if (found < 0)
            return eomi_field_error(m, ci, EOM_ERR_UNKNOWN_ACTUATOR, "actuator",
                                    "no actuator named '%s'", want);
        if (count > 1)
            return eomi_field_error(m, ci, EOM_ERR_DUPLICATE_NAME, "actuator",
                                    "%d actuators are named '%s'", count, want);
        ci->actuator = found;
    }
    return EOM_OK;
}

static char *dup_or_empty(const eomi_allocator *al, const char *s)
{
    return eomi_strdup(al, s ? s : "");
}

/* Item name, or "#INDEX" for unnamed items. */
static char *item_key(const eomi_allocator *al, const eom_system *sys, const citem *ci)
{
    const char *name = *(const char *const *)((const char *)ci->desc + sizeof(size_t));
    if (name && *name)
        return eomi_strdup(al, name);
    char buf[32];
    snprintf(buf, sizeof buf, "#%d", ci->item);
    (void)sys;
    return eomi_strdup(al, buf);
}

static int fill_names(const eomi_model *m, eom_result *r)
{
    const eomi_allocator *al = m->al;
    int ni = r->dims[EOM_DIM_INPUTS], no = r->dims[EOM_DIM_OUTPUTS], nb = m->nbody;
    r->input_names = eomi_alloc(al, (size_t)(ni + 1) * sizeof(char *));
    r->input_units = eomi_alloc(al, (size_t)(ni + 1) * sizeof(char *));
    r->output_names = eomi_alloc(al, (size_t)(no + 1) * sizeof(char *));
    r->output_units = eomi_alloc(al, (size_t)(no + 1) * sizeof(char *));
    r->body_names = eomi_alloc(al, (size_t)(nb + 1) * sizeof(char *));
    if (!r->input_names || !r->input_units || !r->output_names || !r->output_units ||
        !r->body_names)
        return EOM_ERR_NOMEM;
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->set == ROWS_ACTUATOR) {
            const eom_actuator_desc *d = ci->desc;
            r->input_names[ci->row0] = item_key(al, m->sys, ci);
            r->input_units[ci->row0] = dup_or_empty(al, d->units);
            if (!r->input_names[ci->row0] || !r->input_units[ci->row0])
                return EOM_ERR_NOMEM;
        } else if (ci->set == ROWS_SENSOR) {
            const eom_sensor_desc *d = ci->desc;
            r->output_names[ci->row0] = item_key(al, m->sys, ci);
            r->output_units[ci->row0] = dup_or_empty(al, d->units);
            if (!r->output_names[ci->row0] || !r->output_units[ci->row0])
                return EOM_ERR_NOMEM;
        }
    }
    for (int b = 0; b < nb; b++)
        if (!(r->body_names[b] = eomi_strdup(al, m->bodies[b].name)))
            return EOM_ERR_NOMEM;
    return EOM_OK;
}

static int fill_preloads(const eomi_model *m, const eomi_eqs *e, eom_result *r)
{
    const eomi_allocator *al = m->al;
    int q = e->nrow[ROWS_CONSTRAINT], n = 0;
    double tmp[EOMI_MAX_PRELOAD];
    eom_preload_kind kind = EOM_PRELOAD_TENSION;
    for (int i = 0; i < m->nitems; i++)
        if (m->items[i].set == ROWS_CONSTRAINT || m->items[i].set == ROWS_DEFLECTION)
            n++;
    r->preload_slots = n;
    r->preloads = eomi_alloc(al, (size_t)(n + 1) * sizeof *r->preloads);
    r->preload_names = eomi_alloc(al, (size_t)(n + 1) * sizeof(char *));
    r->preload_values = eomi_dalloc(al, (size_t)EOMI_MAX_PRELOAD * n + 1);
    if (!r->preloads || !r->preload_names || !r->preload_values)
        return EOM_ERR_NOMEM;
    double *vals = r->preload_values;
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->set != ROWS_CONSTRAINT && ci->set != ROWS_DEFLECTION)
            continue;
        const double *lam = e->lambda + ci->row0 + (ci->set == ROWS_DEFLECTION ? q : 0);
        int count = eomi_rules(ci->type)->preload(ci, lam, tmp, &kind);
        char *name = eomi_strdup(al, *(const char *const *)((const char *)ci->desc + sizeof(size_t))
                                         ? *(const char *const *)((const char *)ci->desc + sizeof(size_t))
                                         : "");
        if (!name)
            return EOM_ERR_NOMEM;
        memcpy(vals, tmp, (size_t)count * sizeof(double));
        r->preload_names[r->npreloads] = name;
        r->preloads[r->npreloads] = (eom_preload){name, ci->item, ci->type, kind, count, vals};
        r->npreloads++;
        vals += count;
    }
    return EOM_OK;
}

static void take_matrix(const eom_system *sys, eom_result *r, eom_matrix which, double **p,
                        int rows, int cols)
{
    r->mat_bytes[which] = sys->pooling ? eomi_pool_size(sys->pool, *p) : 0;
    r->mat[which] = *p;
    *p = NULL;
    r->rows[which] = rows;
    r->cols[which] = cols;
}

/* Numerical honesty: no NaN or Inf leaves the library without an error.
 * A, E and Phi are skipped when the pipeline already knows them finite
 * (eomi_ss.ae_finite, phi_finite). */
static int result_is_finite(const eom_result *r, const eomi_ss *ss)
{
    for (int k = 0; k <= EOM_PHI; k++) {
        int known = k == EOM_PHI ? ss->phi_finite : (k == EOM_A || k == EOM_E) && ss->ae_finite;
        if (!known && !la_all_finite((size_t)r->rows[k] * r->cols[k], r->mat[k]))
            return 0;
    }
    if (!la_all_finite((size_t)6 * r->dims[EOM_DIM_BODIES], r->deflections))
        return 0;
    for (int p = 0; p < r->npreloads; p++)
        if (!la_all_finite((size_t)r->preloads[p].count, r->preloads[p].values))
            return 0;
    return 1;
}

/* The allocator results are freed with (eom_result_free). */
static const eomi_allocator *caller_allocator(const eom_system *sys)
{
    return sys->pooling ? eomi_pool_owner(sys->pool) : &sys->alloc;
}


static int fill_state_names(const eomi_model *m, const eomi_coords *co, eom_result *r)
{
    int ns = r->dims[EOM_DIM_STATES];
    r->state_names = eomi_alloc(m->al, (size_t)(ns + 1) * sizeof(char *));
    if (!r->state_names)
        return EOM_ERR_NOMEM;
    return eomi_state_names(m, co, m->al, r->state_names);
}

static int make_result(const eomi_model *m, const eomi_eqs *e, eomi_ss *ss,
                       const eomi_coords *co, eom_result **out)
{
    eom_system *sys = m->sys;
    eom_result *r = eomi_result_new(&sys->alloc, caller_allocator(sys));
    if (!r)
        return EOM_ERR_NOMEM;
    r->pooled = sys->pooling;
    int ns = ss->nr, ni = ss->nin, no = ss->nout;
    r->dims[EOM_DIM_STATES] = ns;
    r->dims[EOM_DIM_INPUTS] = ni;
    r->dims[EOM_DIM_OUTPUTS] = no;
    r->dims[EOM_DIM_BODIES] = m->nbody;
    r->dims[EOM_DIM_COORDINATES] = e->n6;
    r->dims[EOM_DIM_CONSTRAINTS] = e->nrow[ROWS_CONSTRAINT];
    r->dims[EOM_DIM_NH_CONSTRAINTS] = e->nrow[ROWS_NH];
    r->dims[EOM_DIM_DOF] = ss->dof;
    r->partitioned = ss->partitioned;
    r->dims[EOM_DIM_ITEMS] = sys->item_count;
    take_matrix(sys, r, EOM_A, &ss->A, ns, ns);
    take_matrix(sys, r, EOM_B, &ss->B, ns, ni);
    take_matrix(sys, r, EOM_C, &ss->C, no, ns);
    take_matrix(sys, r, EOM_D, &ss->D, no, ni);
    take_matrix(sys, r, EOM_E, &ss->E, ns, ns);
    take_matrix(sys, r, EOM_PHI, &ss->Phi, e->n6, ns);
    int st = EOM_ERR_NOMEM;
    r->name = eomi_strdup(&sys->alloc, sys->name);
    r->deflections = eomi_dalloc(&sys->alloc, (size_t)e->n6 + 1);
    if (!r->name || !r->deflections)
        goto fail;
    memcpy(r->deflections, e->defl, (size_t)e->n6 * sizeof(double));
    if (fill_names(m, r) || fill_preloads(m, e, r) || fill_state_names(m, co, r))
        goto fail;
    if (!result_is_finite(r, ss)) {
        st = eomi_error(sys, EOM_ERR_NUMERICAL,
                        "the linearised equations contain a number that is not finite "
                        "(overflow in the model's magnitudes?)");
        goto fail;
    }
    for (int i = 0; i < sys->pending.count; i++)
        if (eomi_strlist_push(&sys->alloc, &r->warnings, sys->pending.items[i]))
            goto fail;
    *out = r;
    return EOM_OK;
fail:
    eomi_result_free_with(r, &sys->alloc);
    return st;
}

/* The pipeline on one storage; EOMI_FALLBACK (nothing reported yet) when
 * the structured path meets a case it leaves to the dense one. */
static int run_pipeline(eomi_model *m, int sparse, eom_result **out)
{
    eom_system *sys = m->sys;
    eomi_eqs e;
    eomi_ss ss;
    eomi_coords co;
    memset(&ss, 0, sizeof ss);
    memset(&co, 0, sizeof co);
    int st = sparse ? eomi_eqs_build_sparse(m, &e) : eomi_eqs_build(m, &e);
    if (st == EOM_ERR_NOMEM)
        eomi_error(sys, st, "out of memory building the equations");
    if (!st)
        st = eomi_constraints(m, &e);
    if (!st)
        st = eomi_preload(m, &e);
    if (!st)
        st = eomi_tangent(m, &e);
    if (!st)
        st = eomi_check_massless_accuracy(m, &e);
    if (!st)
        st = eomi_eliminate(m, &e, &ss);
    if (!st)
        st = eomi_coordinates(m, &e, &ss, &co);
    if (!st && (st = make_result(m, &e, &ss, &co, out)) == EOM_ERR_NOMEM)
        eomi_error(sys, st, "out of memory storing the result");
    eomi_coords_free(&sys->alloc, &co);
    eomi_ss_free(&sys->alloc, &ss);
    eomi_eqs_free(&sys->alloc, &e);
    return st;
}

int eomi_linearise_path(eom_system *sys, eomi_path path, eom_result **out)
{
    return eomi_linearise_used(sys, path, out, NULL);
}

/* From here to pool_end, sys->alloc is the system's pool (created at the
 * first call). */
static int pool_begin(eom_system *sys)
{
    if (!sys->pool && !(sys->pool = eomi_pool_create(&sys->alloc)))
        return eomi_error(sys, EOM_ERR_NOMEM, "out of memory (the system's memory pool)");
    eomi_pool_begin(sys->pool, &sys->alloc);
    sys->pooling = 1;
    return EOM_OK;
}

static void pool_end(eom_system *sys)
{
    if (!sys->pooling)
        return;
    sys->alloc = *eomi_pool_owner(sys->pool);
    sys->pooling = 0;
    eomi_pool_end(sys->pool);
}

static void adopt_block(void *pool, void *block, size_t size)
{
    eomi_pool_adopt(pool, block, size);
}

static void free_block(void *al, void *block, size_t size)
{
    (void)size;
    eomi_free(al, block);
}

static int same_allocator(const eomi_allocator *a, const eomi_allocator *b)
{
    return a->realloc_fn == b->realloc_fn && a->free_fn == b->free_fn && a->user == b->user;
}

static void count_block(void *count, void *block, size_t size)
{
    (void)block;
    (void)size;
    ++*(size_t *)count;
}

/* Empties res for eom_linearise_into: its blocks go into the pool when
 * their sizes are known and the pool draws on the allocator that made
 * them, else back to that allocator.  EOM_ERR_NOMEM when the pool cannot
 * make room for them (res is emptied all the same). */
static int recycle_result(eom_system *sys, eom_result *res)
{
    eomi_allocator owner = res->alloc;
    size_t blocks = 0;
    int st = EOM_OK, adopt = sys->pooling && res->pooled &&
                              same_allocator(&owner, eomi_pool_owner(sys->pool));
    if (adopt) {
        eomi_result_release(res, count_block, &blocks);
        if ((st = eomi_pool_reserve(sys->pool, blocks)))
            adopt = 0;
    }
    if (adopt)
        eomi_result_release(res, adopt_block, sys->pool);
    else
        eomi_result_release(res, free_block, &owner);
    memset(res, 0, sizeof *res);
    res->alloc = owner;
    return st;
}

/* The linearisation; with reuse, the result is written into *reuse (whose
 * blocks are recycled first) instead of a new one in *out. */
static int linearise(eom_system *sys, eomi_path path, eom_result **out, int *used,
                     eom_result *reuse)
{
    if (used)
        *used = 0;
    if (out)
        *out = NULL;
    if (!sys || (!out && !reuse))
        return eomi_error(sys, EOM_ERR_ARGUMENT, "eom_linearise: NULL argument");
    sys->errmsg[0] = 0;
    /* the kept factorisation stays aside while res is emptied */
    struct eomi_factor_cache *factors = reuse ? reuse->factors : NULL;
    if (reuse)
        reuse->factors = NULL;
    int st = pool_begin(sys);
    if (reuse && recycle_result(sys, reuse) && !st)
        st = eomi_error(sys, EOM_ERR_NOMEM, "out of memory (the system's memory pool)");
    if (st) {
        if (reuse)
            reuse->factors = factors;
        pool_end(sys);
        return st;
    }
    eom_result *fresh = NULL;
    eomi_warnings_begin(sys);
    eomi_model m;
    st = eomi_model_compile(sys, &m);
    m.factors = reuse ? &factors : NULL;
    m.factors_al = caller_allocator(sys);
    if (!st)
        st = pair_sensors(&m);
    if (!st)
        st = eomi_check_reference_motion(&m);
    if (!st) {
        int sparse = path == EOMI_PATH_SPARSE ||
                     (path == EOMI_PATH_AUTO && m.nbody >= EOMI_SPARSE_MIN_BODIES);
        int before = sys->pending.count;
        st = run_pipeline(&m, sparse, &fresh);
        if (st == EOMI_FALLBACK) {
            /* the structured attempt's warnings go with it */
            eomi_warnings_rewind(sys, before);
            sparse = 0;
            st = run_pipeline(&m, 0, &fresh);
        }
        if (used)
            *used = sparse && !st;
    }
    eomi_model_free(&m);
    /* the attempt that decided the outcome commits its warnings, on
     * failure too (a warning may explain the error) */
    int wst = eomi_warnings_commit(sys);
    if (wst && !st) {
        eomi_result_free_with(fresh, &sys->alloc);
        fresh = NULL;
        st = wst;
    }
    if (fresh && reuse) {
        *reuse = *fresh; /* its allocator too: the blocks are this system's */
        eomi_free(&sys->alloc, fresh); /* the shell only */
    } else if (out) {
        *out = fresh;
    }
    if (reuse)
        reuse->factors = factors;
    pool_end(sys);
    return st;
}

int eomi_linearise_used(eom_system *sys, eomi_path path, eom_result **out, int *used)
{
    return linearise(sys, path, out, used, NULL);
}

int eom_linearise(eom_system *sys, eom_result **out)
{
    return eomi_linearise_path(sys, EOMI_PATH_AUTO, out);
}

int eom_linearise_into(eom_system *sys, eom_result *res)
{
    if (!res)
        return eomi_error(sys, EOM_ERR_ARGUMENT, "eom_linearise_into: NULL result");
    return linearise(sys, EOMI_PATH_AUTO, NULL, NULL, res);
}
