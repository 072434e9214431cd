/* libeom core: checking the items of a system and compiling them.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Checks common to all types (required fields, finite numbers, body names)
 * are driven by the field tables of eom_items.h, so they live here once;
 * each type's own rules are in its item_*.c file.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/model.h"

const char *eomi_citem_label(const eomi_model *m, const citem *ci, char *buf, size_t size)
{
    return eomi_item_label(m->sys, ci->item, buf, size);
}

int eomi_field_error(eomi_model *m, const citem *ci, int status, const char *field,
                     const char *fmt, ...)
{
    char label[EOMI_LABEL_SIZE], what[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return eomi_error(m->sys, status, "%s: field '%s': %s",
                      eomi_item_label(m->sys, ci->item, label, sizeof label), field, what);
}

/* Lists the items of set whose rows are marked in dep, appending to list
 * (at most EOMI_LIST_MAX named, then "and N more"). */
void eomi_list_items(const eomi_model *m, row_set set, const int *dep, char *list, size_t size,
                     size_t *used)
{
    int named = 0, more = 0;
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->set != set)
            continue;
        int involved = 0;
        for (int r = 0; r < ci->nrows; r++)
            involved |= dep[ci->row0 + r];
        if (!involved)
            continue;
        if (named == EOMI_LIST_MAX || *used + EOMI_LABEL_SIZE + 32 >= size) {
            more++;
            continue;
        }
        char label[EOMI_LABEL_SIZE];
        int w = snprintf(list + *used, size - *used, "%s%s", *used ? ", " : "",
                         eomi_citem_label(m, ci, label, sizeof label));
        if (w > 0)
            *used += (size_t)w;
        named++;
    }
    if (more) {
        int w = snprintf(list + *used, size - *used, " and %d more", more);
        if (w > 0 && *used + (size_t)w < size)
            *used += (size_t)w;
    }
}

/* Checks that every number is finite or, where the field may be unset, all
 * NaN; required fields must be given. */
static int check_fields(eomi_model *m, const citem *ci)
{
    int n;
    const eom_field_info *f = eomi_fields(ci->type, &n);
    for (int i = 0; i < n; i++) {
        const char *p = (const char *)ci->desc + f[i].offset;
        int len = f[i].kind == EOM_FIELD_VEC3 ? 3 : f[i].kind == EOM_FIELD_VEC2 ? 2 : 1;
        int required = f[i].flags & EOM_FIELD_REQUIRED;
        if (f[i].kind == EOM_FIELD_STRING || f[i].kind == EOM_FIELD_BODY) {
            if (required && !*(const char *const *)p)
                return eomi_field_error(m, ci, EOM_ERR_MISSING_FIELD, f[i].name,
                                        "required field not given");
            continue;
        }
        if (f[i].kind == EOM_FIELD_INT)
            continue;
        const double *x = (const double *)p;
        int nans = 0, bad = 0;
        for (int k = 0; k < len; k++) {
            nans += isnan(x[k]) != 0;
            bad += !isfinite(x[k]);
        }
        int may_be_unset = isnan(f[i].default_number);
        if (may_be_unset && nans == len) {
            if (required)
                return eomi_field_error(m, ci, EOM_ERR_MISSING_FIELD, f[i].name,
                                        "required field not given");
            continue;
        }
        if (bad)
            return eomi_field_error(m, ci, EOM_ERR_NOT_FINITE, f[i].name,
                                    "not a finite number");
    }
    return EOM_OK;
}

/* An inertia matrix must be positive semi-definite.  The triangle
 * inequalities of real mass distributions (I1 + I2 >= I3) are not
 * enforced: planar models routinely give only the one moment that
 * matters, e.g. (0, 0, Izz), and EoM accepts them. */
static int check_inertia(eomi_model *m, const citem *ci, const double I[9])
{
    double ev[3];
    sym3_eigenvalues(I, ev);
    double tol = 1e-9 * (fabs(ev[0]) + fabs(ev[1]) + fabs(ev[2]));
    if (ev[0] < -tol)
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "momentsofinertia",
                                "the inertia matrix has a negative principal moment (%g): no "
                                "mass distribution has it",
                                ev[0]);
    return EOM_OK;
}

static const char *body_name_of(const eomi_model *m, int i) { return m->bodies[i].name; }


int eomi_find_body(eomi_model *m, const citem *ci, const char *field, const char *name, int *index)
{
    if (!name)
        return eomi_field_error(m, ci, EOM_ERR_MISSING_FIELD, field, "required field not given");
    if (strcmp(name, "ground") == 0) {
        *index = m->nbody;
        return EOM_OK;
    }
    int lo = 0, hi = m->nbody - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        int c = strcmp(name, body_name_of(m, m->by_name[mid]));
        if (c == 0) {
            *index = m->by_name[mid];
            return EOM_OK;
        }
        if (c < 0)
            hi = mid - 1;
        else
            lo = mid + 1;
    }
    return eomi_field_error(m, ci, EOM_ERR_UNKNOWN_BODY, field, "no body named '%s'", name);
}

static int compile_body(eomi_model *m, int item, cbody *b)
{
    const eom_body_desc *d = m->sys->items[item].desc;
    citem tmp = {.item = item, .type = EOM_ITEM_BODY, .desc = d};
    int st = check_fields(m, &tmp);
    if (st)
        return st;
    if (!d->name || !*d->name)
        return eomi_field_error(m, &tmp, EOM_ERR_MISSING_FIELD, "name", "a body needs a name");
    if (strcmp(d->name, "ground") == 0)
        return eomi_field_error(m, &tmp, EOM_ERR_GROUND_REDEFINED, "name",
                                "'ground' exists already and may not be defined");
    if (d->mass < 0)
        return eomi_field_error(m, &tmp, EOM_ERR_INVALID_VALUE, "mass", "negative mass %g",
                                d->mass);
    b->item = item;
    b->name = d->name;
    b->mass = d->mass;
    memcpy(b->loc, d->location, sizeof b->loc);
    memcpy(b->v, d->velocity, sizeof b->v);
    memcpy(b->w, d->angular_velocity, sizeof b->w);
    const double *mi = d->momentsofinertia, *pi = d->productsofinertia;
    double I[9] = {mi[0], -pi[0], -pi[2], -pi[0], mi[1], -pi[1], -pi[2], -pi[1], mi[2]};
    if ((st = check_inertia(m, &tmp, I)))
        return st;
    memcpy(b->inertia, I, sizeof I);
    /* A spinning body must spin about a principal axis: I w parallel to w. */
    double h[3], c[3];
    for (int i = 0; i < 3; i++)
        h[i] = I[i] * b->w[0] + I[i + 3] * b->w[1] + I[i + 6] * b->w[2];
    v3_cross(b->w, h, c);
    if (v3_norm(c) > 1e-9 * v3_norm(b->w) * v3_norm(h))
        return eomi_field_error(m, &tmp, EOM_ERR_OFF_AXIS_SPIN, "angular_velocity",
                                "the body spins about a non-principal axis (|w x Iw| = %g)",
                                v3_norm(c));
    return EOM_OK;
}

/* Sorting body indices by name needs the model in the comparison; qsort
 * takes no context, so sort (index, name) pairs instead. */
typedef struct name_key {
    const char *name;
    int index;
} name_key;

static int cmp_key(const void *a, const void *b)
{
    const name_key *x = a, *y = b;
    int c = strcmp(x->name, y->name);
    return c ? c : (x->index > y->index) - (x->index < y->index);
}

static int index_bodies(eomi_model *m)
{
    name_key *keys = eomi_alloc(m->al, (size_t)(m->nbody + 1) * sizeof *keys);
    m->by_name = eomi_alloc(m->al, (size_t)(m->nbody + 1) * sizeof *m->by_name);
    if (!keys || !m->by_name) {
        eomi_free(m->al, keys);
        return eomi_error(m->sys, EOM_ERR_NOMEM, "out of memory indexing the bodies");
    }
    for (int i = 0; i < m->nbody; i++)
        keys[i] = (name_key){m->bodies[i].name, i};
    qsort(keys, (size_t)m->nbody, sizeof *keys, cmp_key);
    int st = EOM_OK;
    for (int i = 0; i < m->nbody; i++) {
        m->by_name[i] = keys[i].index;
        if (i > 0 && strcmp(keys[i].name, keys[i - 1].name) == 0 && !st) {
            citem tmp = {.item = m->bodies[keys[i].index].item, .type = EOM_ITEM_BODY};
            char other[EOMI_LABEL_SIZE];
            eomi_item_label(m->sys, m->bodies[keys[i - 1].index].item, other, sizeof other);
            st = eomi_field_error(m, &tmp, EOM_ERR_DUPLICATE_NAME, "name",
                                  "the name '%s' is used by %s already", keys[i].name, other);
        }
    }
    eomi_free(m->al, keys);
    return st;
}

int eomi_unique_name(eomi_model *m, const citem *ci, int n, const char *name,
                     const char *(*name_of)(const citem *), const char *what)
{
    for (int j = 0; j < n; j++) {
        const citem *other = &m->items[j];
        const char *other_name = other->type == ci->type ? name_of(other) : NULL;
        if (other_name && strcmp(name, other_name) == 0)
            return eomi_field_error(m, ci, EOM_ERR_DUPLICATE_NAME, "name",
                                    "the %s name '%s' is used already by item #%d", what, name,
                                    other->item);
    }
    return EOM_OK;
}

static const char *actuator_name(const citem *ci)
{
    return ((const eom_actuator_desc *)ci->desc)->name;
}

/* Inputs are known by their actuators' names (results, sensor pairing):
 * two actuators may not share one. */
static int check_actuator_names(eomi_model *m)
{
    for (int i = 0; i < m->nitems; i++) {
        const citem *a = &m->items[i];
        const char *name = a->type == EOM_ITEM_ACTUATOR ? actuator_name(a) : NULL;
        int st = name && *name ? eomi_unique_name(m, a, i, name, actuator_name, "actuator") : 0;
        if (st)
            return st;
    }
    return EOM_OK;
}

/* Bodies are compiled here (compile_body: they are indexed before any item
 * refers to them); their entry in the table has no hooks. */
const item_rules eomi_body_rules = {.set = ROWS_NONE, .shape = EOM_SHAPE_BODY};

/* The rules table: one entry per type of EOM_ITEM_TYPES, in its order. */
#define RULES_ENTRY(E, lower, LIST) [EOM_ITEM_##E] = &eomi_##lower##_rules,
static const item_rules *const rules_table[EOM_ITEM_TYPE_COUNT] = {EOM_ITEM_TYPES(RULES_ENTRY)};

const item_rules *eomi_rules(int type)
{
    return type >= 0 && type < EOM_ITEM_TYPE_COUNT ? rules_table[type] : NULL;
}

const char *eomi_rules_missing(int type)
{
    return eomi_rules_lack(eomi_rules(type), type == EOM_ITEM_BODY);
}

eom_shape_class eom_item_class(int type)
{
    const item_rules *r = eomi_rules(type);
    return r ? r->shape : EOM_SHAPE_NONE;
}

const char *eomi_rules_lack(const item_rules *r, int is_body)
{
    if (!r)
        return "rules";
    if (!is_body && !r->compile)
        return "compile";
    int loaded = r->set == ROWS_CONSTRAINT || r->set == ROWS_DEFLECTION;
    if (loaded && !r->preload)
        return "preload";
    if (loaded && !r->tangent)
        return "tangent";
    if (r->set == ROWS_DEFLECTION && !r->elastic)
        return "elastic";
    if (r->shape == EOM_SHAPE_NONE)
        return "shape";
    return NULL;
}

static void assign_rows(eomi_model *m)
{
    int last = 0;
    for (int t = 0; t < EOM_ITEM_TYPE_COUNT; t++)
        last = rules_table[t]->row_order > last ? rules_table[t]->row_order : last;
    for (int s = 0; s < ROW_SET_COUNT; s++)
        m->rows[s] = 0;
    for (int order = 0; order <= last; order++)
        for (int i = 0; i < m->nitems; i++) {
            citem *ci = &m->items[i];
            if (ci->set == ROWS_NONE || eomi_rules(ci->type)->row_order != order)
                continue;
            ci->row0 = m->rows[ci->set];
            m->rows[ci->set] += ci->nrows;
        }
}

int eomi_model_compile(eom_system *sys, eomi_model *m)
{
    memset(m, 0, sizeof *m);
    m->sys = sys;
    m->al = &sys->alloc;
    int nb = 0;
    for (int i = 0; i < sys->item_count; i++)
        nb += sys->items[i].type == EOM_ITEM_BODY;
    m->bodies = eomi_alloc(m->al, (size_t)(nb + 1) * sizeof *m->bodies);
    m->items = eomi_alloc(m->al, (size_t)(sys->item_count - nb + 1) * sizeof *m->items);
    if (!m->bodies || !m->items)
        return eomi_error(sys, EOM_ERR_NOMEM, "out of memory compiling the system");
    for (int i = 0; i < sys->item_count; i++)
        if (sys->items[i].type == EOM_ITEM_BODY) {
            int st = compile_body(m, i, &m->bodies[m->nbody]);
            if (st)
                return st;
            m->nbody++;
        }
    if (m->nbody == 0)
        return eomi_error(sys, EOM_ERR_EMPTY, "the system has no bodies (only ground)");
    int st = index_bodies(m);
    if (st)
        return st;
    for (int i = 0; i < sys->item_count; i++) {
        if (sys->items[i].type == EOM_ITEM_BODY)
            continue;
        citem *ci = &m->items[m->nitems];
        memset(ci, 0, sizeof *ci);
        ci->item = i;
        ci->type = sys->items[i].type;
        ci->desc = sys->items[i].desc;
        ci->actuator = -1;
        const item_rules *rules = eomi_rules(ci->type);
        st = check_fields(m, ci);
        if (!st)
            st = rules->compile(m, ci);
        if (st)
            return st;
        ci->set = rules->set;
        m->nitems++;
    }
    assign_rows(m);
    return check_actuator_names(m);
}

void eomi_model_free(eomi_model *m)
{
    if (!m->al)
        return;
    eomi_free(m->al, m->bodies);
    eomi_free(m->al, m->items);
    eomi_free(m->al, m->by_name);
    memset(m, 0, sizeof *m);
}
