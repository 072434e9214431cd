/* libeom core: the system handle, its items, errors and warnings.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>
#include <string.h>

#include "base/pool.h"
#include "base/struct_size.h"
#include "core/internal.h"

/* ---- version and status text ---- */

int eom_version_number(void) { return EOM_VERSION_NUMBER; }
const char *eom_version_string(void) { return EOM_VERSION_STRING; }

const char *eom_strerror(int status)
{
    switch (status) {
    case EOM_OK: return "success";
    case EOM_ERR_NOMEM: return "out of memory";
    case EOM_ERR_ARGUMENT: return "invalid argument";
    case EOM_ERR_UNKNOWN_BODY: return "unknown body";
    case EOM_ERR_DUPLICATE_NAME: return "duplicate name";
    case EOM_ERR_GROUND_REDEFINED: return "ground redefined";
    case EOM_ERR_COUNT: return "forces or moments outside 0..3";
    case EOM_ERR_AXIS: return "missing or zero axis";
    case EOM_ERR_ZERO_LENGTH: return "zero-length item";
    case EOM_ERR_SELF_JOINED: return "item joins a body to itself";
    case EOM_ERR_MISSING_FIELD: return "missing required field";
    case EOM_ERR_NOT_FINITE: return "non-finite number";
    case EOM_ERR_OFF_AXIS_SPIN: return "body spins about a non-principal axis";
    case EOM_ERR_NOT_EQUILIBRIUM: return "system not in equilibrium";
    case EOM_ERR_UNDEFINED_OUTPUT: return "undefined sensor output";
    case EOM_ERR_UNKNOWN_ACTUATOR: return "unknown actuator";
    case EOM_ERR_INVALID_VALUE: return "invalid value";
    case EOM_ERR_NUMERICAL: return "numerical failure";
    case EOM_ERR_PARSE: return "malformed JSON";
    case EOM_ERR_TYPE: return "wrong JSON type";
    case EOM_ERR_UNKNOWN_TYPE: return "unknown item type";
    case EOM_ERR_UNKNOWN_FIELD: return "unknown field";
    case EOM_ERR_EXPRESSION: return "malformed expression";
    case EOM_ERR_UNKNOWN_PARAMETER: return "unknown parameter";
    case EOM_ERR_IO: return "input/output error";
    case EOM_ERR_DEGENERATE: return "degenerate geometry";
    case EOM_ERR_EMPTY: return "system has no bodies";
    case EOM_ERR_UNSUPPORTED: return "unsupported";
    default: return "unknown status";
    }
}

/* ---- errors and warnings ---- */

int eomi_error(eom_system *sys, int status, const char *fmt, ...)
{
    if (sys) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(sys->errmsg, sizeof sys->errmsg, fmt, ap);
        va_end(ap);
    }
    return status;
}

int eomi_warn(eom_system *sys, const char *fmt, ...)
{
    char buf[EOMI_ERRMSG_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (sys->collecting) {
        if (eomi_strlist_push(&sys->alloc, &sys->pending, buf))
            return eomi_error(sys, EOM_ERR_NOMEM, "out of memory while recording a warning");
        return EOM_OK;
    }
    if (sys->warn_fn)
        sys->warn_fn(sys->warn_user, buf);
    if (eomi_strlist_push(&sys->alloc, &sys->warnings, buf))
        return eomi_error(sys, EOM_ERR_NOMEM, "out of memory while recording a warning");
    return EOM_OK;
}

void eomi_warnings_begin(eom_system *sys)
{
    eomi_strlist_clear(&sys->alloc, &sys->pending);
    sys->collecting = 1;
}

void eomi_warnings_rewind(eom_system *sys, int count)
{
    while (sys->pending.count > count)
        eomi_free(&sys->alloc, sys->pending.items[--sys->pending.count]);
}

int eomi_warnings_commit(eom_system *sys)
{
    int st = EOM_OK;
    sys->collecting = 0;
    for (int i = 0; i < sys->pending.count && !st; i++)
        st = eomi_warn(sys, "%s", sys->pending.items[i]);
    eomi_strlist_clear(&sys->alloc, &sys->pending);
    return st;
}

const char *eom_errmsg(const eom_system *sys)
{
    return sys ? sys->errmsg : "no system (NULL handle)";
}

int eom_warning_count(const eom_system *sys) { return sys ? sys->warnings.count : 0; }

const char *eom_warning(const eom_system *sys, int index)
{
    if (!sys || index < 0 || index >= sys->warnings.count)
        return NULL;
    return sys->warnings.items[index];
}

void eom_clear_warnings(eom_system *sys)
{
    if (sys)
        eomi_strlist_clear(&sys->alloc, &sys->warnings);
}

int eom_add_warning(eom_system *sys, const char *message)
{
    if (!sys || !message)
        return EOM_ERR_ARGUMENT;
    return eomi_warn(sys, "%s", message);
}

void eom_set_warning_callback(eom_system *sys, eom_warning_fn fn, void *user)
{
    if (!sys)
        return;
    sys->warn_fn = fn;
    sys->warn_user = user;
}

/* ---- the handle ---- */

eom_system *eom_system_create(const char *name)
{
    return eom_system_create_with_allocator(name, NULL, NULL, NULL);
}

eom_system *eom_system_create_with_allocator(const char *name, eom_realloc_fn realloc_fn,
                                             eom_free_fn free_fn, void *user)
{
    eomi_allocator a;
    if (eomi_allocator_choose(realloc_fn, free_fn, user, &a))
        return NULL;
    eom_system *sys = eomi_alloc(&a, sizeof *sys);
    if (!sys)
        return NULL;
    sys->alloc = a;
    sys->coordinates = EOM_COORDINATES_DEFAULT;
    sys->name = eomi_strdup(&a, name ? name : "Unnamed System");
    if (!sys->name) {
        eomi_free(&a, sys);
        return NULL;
    }
    return sys;
}

static void free_item(eom_system *sys, eomi_item *it)
{
    int n;
    const eom_field_info *f = eomi_fields(it->type, &n);
    for (int i = 0; i < n; i++)
        if (f[i].kind == EOM_FIELD_STRING || f[i].kind == EOM_FIELD_BODY)
            eomi_free(&sys->alloc, *(char **)((char *)it->desc + f[i].offset));
    eomi_free(&sys->alloc, it->desc);
}

void eom_system_free(eom_system *sys)
{
    if (!sys)
        return;
    eomi_allocator a = sys->alloc;
    for (int i = 0; i < sys->item_count; i++)
        free_item(sys, &sys->items[i]);
    eomi_free(&a, sys->items);
    eomi_strlist_clear(&a, &sys->warnings);
    eomi_strlist_clear(&a, &sys->pending);
    eomi_pool_free(sys->pool);
    eomi_free(&a, sys->name);
    eomi_free(&a, sys);
}

int eom_system_set_coordinates(eom_system *sys, int which)
{
    if (!sys)
        return EOM_ERR_ARGUMENT;
    if (which != EOM_COORDINATES_PHYSICAL && which != EOM_COORDINATES_ORTHONORMAL)
        return eomi_error(sys, EOM_ERR_ARGUMENT,
                          "eom_system_set_coordinates: %d is neither EOM_COORDINATES_PHYSICAL "
                          "nor EOM_COORDINATES_ORTHONORMAL",
                          which);
    sys->coordinates = which;
    return EOM_OK;
}

int eom_system_coordinates(const eom_system *sys)
{
    return sys ? sys->coordinates : EOM_COORDINATES_DEFAULT;
}

const char *eom_system_name(const eom_system *sys) { return sys ? sys->name : NULL; }

int eom_system_set_name(eom_system *sys, const char *name)
{
    if (!sys || !name)
        return eomi_error(sys, EOM_ERR_ARGUMENT, "eom_system_set_name: NULL argument");
    char *copy = eomi_strdup(&sys->alloc, name);
    if (!copy)
        return eomi_error(sys, EOM_ERR_NOMEM, "out of memory");
    eomi_free(&sys->alloc, sys->name);
    sys->name = copy;
    return EOM_OK;
}

int eom_system_set_allocator(eom_system *sys, eom_realloc_fn realloc_fn, eom_free_fn free_fn,
                             void *user)
{
    if (!sys || !realloc_fn || !free_fn)
        return eomi_error(sys, EOM_ERR_ARGUMENT, "eom_system_set_allocator: NULL argument");
    if (sys->item_count > 0 || sys->warnings.count > 0)
        return eomi_error(sys, EOM_ERR_ARGUMENT,
                          "eom_system_set_allocator: the system already holds items");
    /* The name was allocated by the old allocator: move it to the new one. */
    eomi_allocator na = {realloc_fn, free_fn, user, NULL, NULL};
    char *name = eomi_strdup(&na, sys->name);
    if (!name)
        return eomi_error(sys, EOM_ERR_NOMEM, "out of memory");
    eomi_allocator old = sys->alloc;
    eomi_free(&old, sys->name);
    sys->name = name;
    /* The handle itself stays with the allocator that made it; the pool
     * drew on the old one. */
    eomi_pool_free(sys->pool);
    sys->pool = NULL;
    sys->alloc = na;
    return EOM_OK;
}

/* ---- field tables, generated from eom_items.h ---- */

#define NUM_STRING(d) NAN
#define NUM_BODY(d) NAN
#define NUM_REAL(d) (d)
#define NUM_INT(d) (d)
#define NUM_VEC2(d) (d)
#define NUM_VEC3(d) (d)
#define STR_STRING(d) (d)
#define STR_BODY(d) (d)
#define STR_REAL(d) NULL
#define STR_INT(d) NULL
#define STR_VEC2(d) NULL
#define STR_VEC3(d) NULL


/* One row-maker per descriptor type (the descriptor name enters offsetof). */
#define MAKE_ROW(kind, m, dflt, flags, doc, DESC)                              \
    {#m, EOM_FIELD_##kind, offsetof(DESC, m), flags, NUM_##kind(dflt), STR_##kind(dflt), doc},
#define TYPE_TABLE(E, lower, LIST)                                             \
    static const eom_field_info lower##_fields[] = {                           \
        EOM_COMMON_FIELDS(lower##_ROW) LIST(lower##_ROW)};

#define body_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_body_desc)
#define load_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_load_desc)
#define weight_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_weight_desc)
#define spring_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_spring_desc)
#define link_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_link_desc)
#define rigid_point_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_rigid_point_desc)
#define flex_point_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_flex_point_desc)
#define nh_point_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_nh_point_desc)
#define beam_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_beam_desc)
#define triangle_3_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_triangle_3_desc)
#define triangle_5_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_triangle_5_desc)
#define actuator_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_actuator_desc)
#define sensor_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_sensor_desc)
#define tyre_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_tyre_desc)
#define coordinate_ROW(k, m, d, f, doc) MAKE_ROW(k, m, d, f, doc, eom_coordinate_desc)
EOM_ITEM_TYPES(TYPE_TABLE)

typedef struct type_info {
    const char *name;
    size_t size;
    const eom_field_info *fields;
    int nfields;
} type_info;

#define TYPE_INFO(E, lower, LIST)                                              \
    {#lower, sizeof(eom_##lower##_desc), lower##_fields,                       \
     (int)(sizeof lower##_fields / sizeof lower##_fields[0])},
static const type_info types[EOM_ITEM_TYPE_COUNT] = {EOM_ITEM_TYPES(TYPE_INFO)};

const eom_field_info *eomi_fields(int type, int *count)
{
    *count = types[type].nfields;
    return types[type].fields;
}

const char *eom_item_type_name(int type)
{
    return (type >= 0 && type < EOM_ITEM_TYPE_COUNT) ? types[type].name : NULL;
}

int eom_item_type_from_name(const char *name)
{
    for (int t = 0; name && t < EOM_ITEM_TYPE_COUNT; t++)
        if (strcmp(types[t].name, name) == 0)
            return t;
    return -1;
}

size_t eom_item_desc_size(int type)
{
    return (type >= 0 && type < EOM_ITEM_TYPE_COUNT) ? types[type].size : 0;
}

int eom_item_field_count(int type)
{
    return (type >= 0 && type < EOM_ITEM_TYPE_COUNT) ? types[type].nfields : 0;
}

const eom_field_info *eom_item_field(int type, int index)
{
    if (type < 0 || type >= EOM_ITEM_TYPE_COUNT || index < 0 || index >= types[type].nfields)
        return NULL;
    return &types[type].fields[index];
}

/* Applies the defaults of the table to a full-size descriptor. */
static void apply_defaults(int type, void *desc)
{
    const type_info *ti = &types[type];
    memset(desc, 0, ti->size);
    *(size_t *)desc = ti->size;
    for (int i = 0; i < ti->nfields; i++) {
        const eom_field_info *f = &ti->fields[i];
        char *p = (char *)desc + f->offset;
        switch (f->kind) {
        case EOM_FIELD_STRING:
        case EOM_FIELD_BODY: *(const char **)p = f->default_string; break;
        case EOM_FIELD_REAL: *(double *)p = f->default_number; break;
        case EOM_FIELD_INT: *(int *)p = (int)f->default_number; break;
        case EOM_FIELD_VEC2:
            for (int k = 0; k < 2; k++)
                ((double *)p)[k] = f->default_number;
            break;
        case EOM_FIELD_VEC3:
            for (int k = 0; k < 3; k++)
                ((double *)p)[k] = f->default_number;
            break;
        }
    }
}

int eom_item_init(int type, void *desc)
{
    if (type < 0 || type >= EOM_ITEM_TYPE_COUNT || !desc)
        return EOM_ERR_ARGUMENT;
    apply_defaults(type, desc);
    return EOM_OK;
}

/* Room for the descriptor of any type. */
#define DESC_MEMBER(E, lower, LIST) eom_##lower##_desc lower;
typedef union any_desc {
    EOM_ITEM_TYPES(DESC_MEMBER)
} any_desc;

/* The smallest layout of any descriptor: struct_size and name. */
#define DESC_MIN EOMI_SIZE_THROUGH(eom_body_desc, name)

int eom_item_init_size(int type, void *desc, size_t size)
{
    if (type < 0 || type >= EOM_ITEM_TYPE_COUNT)
        return EOM_ERR_ARGUMENT;
    any_desc defaults;
    apply_defaults(type, &defaults);
    return eomi_struct_init(desc, size, &defaults, types[type].size, DESC_MIN);
}

/* What the functions eom_<type>_init fill: the layouts of the headers in
 * which they were plain functions (0.1.0), whose programs call them.
 * Appending a field to a type leaves its entry as it is. */
static const size_t legacy_size[EOM_ITEM_TYPE_COUNT] = {
    [EOM_ITEM_BODY] = EOMI_SIZE_THROUGH(eom_body_desc, angular_velocity),
    [EOM_ITEM_LOAD] = EOMI_SIZE_THROUGH(eom_load_desc, frame),
    [EOM_ITEM_WEIGHT] = EOMI_SIZE_THROUGH(eom_weight_desc, g),
    [EOM_ITEM_SPRING] = EOMI_SIZE_THROUGH(eom_spring_desc, twist),
    [EOM_ITEM_LINK] = EOMI_SIZE_THROUGH(eom_link_desc, twist),
    [EOM_ITEM_RIGID_POINT] = EOMI_SIZE_THROUGH(eom_rigid_point_desc, rolling_axis),
    [EOM_ITEM_FLEX_POINT] = EOMI_SIZE_THROUGH(eom_flex_point_desc, damping),
    [EOM_ITEM_NH_POINT] = EOMI_SIZE_THROUGH(eom_nh_point_desc, axis),
    [EOM_ITEM_BEAM] = EOMI_SIZE_THROUGH(eom_beam_desc, stiffness),
    [EOM_ITEM_TRIANGLE_3] = EOMI_SIZE_THROUGH(eom_triangle_3_desc, psn_ratio),
    [EOM_ITEM_TRIANGLE_5] = EOMI_SIZE_THROUGH(eom_triangle_5_desc, psn_ratio),
    [EOM_ITEM_ACTUATOR] = EOMI_SIZE_THROUGH(eom_actuator_desc, units),
    [EOM_ITEM_SENSOR] = EOMI_SIZE_THROUGH(eom_sensor_desc, units),
    /* types added after 0.1.0 have no entry: their whole layout */
};

int eom_add_item(eom_system *sys, int type, const void *desc)
{
    if (!sys)
        return EOM_ERR_ARGUMENT;
    if (type < 0 || type >= EOM_ITEM_TYPE_COUNT || !desc)
        return eomi_error(sys, EOM_ERR_ARGUMENT, "eom_add_item: invalid type or NULL descriptor");
    const type_info *ti = &types[type];
    /* Defaults first, then whatever part of the struct the caller knows. */
    any_desc given;
    apply_defaults(type, &given);
    char what[64], why[256];
    snprintf(what, sizeof what, "eom_add_%s: eom_%s_desc", ti->name, ti->name);
    if (eomi_struct_read(&given, ti->size, desc, DESC_MIN, what, why, sizeof why))
        return eomi_error(sys, EOM_ERR_ARGUMENT, "%s", why);
    if (sys->item_count == sys->item_cap) {
        int cap = sys->item_cap ? 2 * sys->item_cap : 16;
        eomi_item *items = eomi_realloc(&sys->alloc, sys->items, (size_t)cap * sizeof *items);
        if (!items)
            return eomi_error(sys, EOM_ERR_NOMEM, "out of memory adding a %s", ti->name);
        sys->items = items;
        sys->item_cap = cap;
    }
    void *copy = eomi_alloc(&sys->alloc, ti->size);
    if (!copy)
        return eomi_error(sys, EOM_ERR_NOMEM, "out of memory adding a %s", ti->name);
    memcpy(copy, &given, ti->size);
    int ok = 1;
    for (int i = 0; i < ti->nfields; i++) {
        const eom_field_info *f = &ti->fields[i];
        if (f->kind != EOM_FIELD_STRING && f->kind != EOM_FIELD_BODY)
            continue;
        char **slot = (char **)((char *)copy + f->offset);
        if (*slot) {
            *slot = eomi_strdup(&sys->alloc, *slot);
            ok = ok && *slot;
        }
    }
    eomi_item it = {type, copy};
    if (!ok) {
        free_item(sys, &it);
        return eomi_error(sys, EOM_ERR_NOMEM, "out of memory adding a %s", ti->name);
    }
    sys->items[sys->item_count++] = it;
    return EOM_OK;
}

#define TYPED_API(E, lower, LIST)                                              \
    int eom_##lower##_init_size(eom_##lower##_desc *d, size_t size)            \
    {                                                                          \
        return eom_item_init_size(EOM_ITEM_##E, d, size);                      \
    }                                                                          \
    void (eom_##lower##_init)(eom_##lower##_desc *d)                           \
    {                                                                          \
        size_t legacy = legacy_size[EOM_ITEM_##E];                             \
        (void)eom_item_init_size(EOM_ITEM_##E, d, legacy ? legacy : sizeof *d); \
    }                                                                          \
    int eom_add_##lower(eom_system *sys, const eom_##lower##_desc *d)          \
    {                                                                          \
        return eom_add_item(sys, EOM_ITEM_##E, d);                             \
    }
EOM_ITEM_TYPES(TYPED_API)

int eom_system_item_count(const eom_system *sys) { return sys ? sys->item_count : 0; }

const void *eom_system_item(const eom_system *sys, int index, int *type)
{
    if (!sys || index < 0 || index >= sys->item_count)
        return NULL;
    if (type)
        *type = sys->items[index].type;
    return sys->items[index].desc;
}

const char *eomi_item_label(const eom_system *sys, int index, char *buf, size_t size)
{
    const eomi_item *it = &sys->items[index];
    const char *name = *(const char *const *)((const char *)it->desc + sizeof(size_t));
    if (name && *name)
        snprintf(buf, size, "item '%s' (%s)", name, types[it->type].name);
    else
        snprintf(buf, size, "item #%d (%s)", index, types[it->type].name);
    return buf;
}
