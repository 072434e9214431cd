/* libeom JSON layer: the model handle, its parameters, and building
 * systems from it.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/text.h"
#include "json/model.h"

/* Model files beyond this are refused rather than read into memory. */
#define EOMJ_MAX_FILE_SIZE ((size_t)256 << 20)


int eomj_fail(eom_json_model *model, int status, const char *fmt, ...)
{
    int n = snprintf(model->errmsg, sizeof model->errmsg,
                     "%s: ", model->source ? model->source : "<string>");
    if (n < 0 || (size_t)n >= sizeof model->errmsg)
        return status;
    va_list ap;
    va_start(ap, fmt);
    /* numbers in messages do not follow the locale either */
    eomb_vsnprintf(model->errmsg + n, sizeof model->errmsg - (size_t)n, fmt, ap);
    va_end(ap);
    return status;
}

/* ---- the handle ---- */

eom_json_model *eom_json_model_create(void)
{
    return eom_json_model_create_with_allocator(NULL, NULL, NULL);
}

eom_json_model *eom_json_model_create_with_allocator(eom_realloc_fn realloc_fn,
                                                     eom_free_fn free_fn, void *user)
{
    eomi_allocator a;
    if (eomi_allocator_choose(realloc_fn, free_fn, user, &a))
        return NULL;
    eom_json_model *model = eomi_alloc(&a, sizeof *model);
    if (model) {
        model->alloc = a;
        model->coordinates = EOM_COORDINATES_DEFAULT;
    }
    return model;
}

static void free_item(const eomi_allocator *al, eomj_item *it)
{
    for (int i = 0; i < it->nfields; i++) {
        eomi_free(al, it->fields[i].string);
        for (int k = 0; k < 3; k++)
            eomj_expr_free(it->fields[i].v[k].expr);
    }
    eomi_free(al, it->fields);
    eomi_free(al, it->label);
}

void eomj_model_clear(eom_json_model *model)
{
    const eomi_allocator *al = &model->alloc;
    eomj_params *p = &model->params;
    for (int i = 0; i < p->count; i++) {
        if (p->names)
            eomi_free(al, p->names[i]);
        if (p->exprs)
            eomj_expr_free(p->exprs[i]);
        if (p->units)
            eomi_free(al, p->units[i]);
        if (p->descriptions)
            eomi_free(al, p->descriptions[i]);
    }
    eomi_free(al, p->units);
    eomi_free(al, p->descriptions);
    eomi_free(al, p->names);
    eomi_free(al, p->values);
    eomi_free(al, p->exprs);
    eomi_free(al, p->overridden);
    memset(p, 0, sizeof *p);
    for (int i = 0; i < model->nitems; i++)
        free_item(al, &model->items[i]);
    eomi_free(al, model->items);
    model->items = NULL;
    model->nitems = 0;
    for (int i = 0; i < model->nwarnings; i++)
        eomi_free(al, model->warnings[i]);
    eomi_free(al, model->warnings);
    model->warnings = NULL;
    model->nwarnings = model->warnings_cap = 0;
    eomi_free(al, model->name);
    model->name = NULL;
}

void eom_json_model_free(eom_json_model *model)
{
    if (!model)
        return;
    eomi_allocator al = model->alloc;
    eomj_model_clear(model);
    eomi_free(&al, model->source);
    eomi_free(&al, model);
}

const char *eom_json_errmsg(const eom_json_model *model)
{
    return model ? model->errmsg : "no model (NULL handle)";
}

const char *eom_json_model_name(const eom_json_model *model)
{
    return model && model->name ? model->name : "Unnamed System";
}

/* ---- loading ---- */

static int set_source(eom_json_model *model, const char *source)
{
    char *s = eomi_strdup(&model->alloc, source ? source : "<string>");
    if (!s) {
        snprintf(model->errmsg, sizeof model->errmsg, "out of memory");
        return EOM_ERR_NOMEM;
    }
    eomi_free(&model->alloc, model->source);
    model->source = s;
    return EOM_OK;
}

/* A failed load leaves the model empty, so that nothing stale can be built
 * from it by mistake. */
static int load(eom_json_model *model, const char *json, size_t len, const char *source, int flags)
{
    eomj_model_clear(model);
    model->errmsg[0] = '\0';
    int status = set_source(model, source);
    if (status)
        return status;
    if (flags & ~(EOM_JSON_STRICT | EOM_JSON_LENIENT))
        return eomj_fail(model, EOM_ERR_ARGUMENT, "unknown flags 0x%x", (unsigned)flags);
    if ((flags & EOM_JSON_STRICT) && (flags & EOM_JSON_LENIENT))
        return eomj_fail(model, EOM_ERR_ARGUMENT, "EOM_JSON_STRICT and EOM_JSON_LENIENT together");
    status = eomj_parse(model, json, len, flags);
    if (status)
        eomj_model_clear(model);
    return status;
}

int eom_json_model_load_string(eom_json_model *model, const char *json, const char *source,
                               int flags)
{
    if (!model)
        return EOM_ERR_ARGUMENT;
    if (!json) {
        eomj_model_clear(model);
        snprintf(model->errmsg, sizeof model->errmsg, "eom_json_model_load_string: NULL text");
        return EOM_ERR_ARGUMENT;
    }
    return load(model, json, strlen(json), source, flags);
}

static int io_error(eom_json_model *model, const char *what, int err)
{
    return eomj_fail(model, EOM_ERR_IO, "%s: %s", what, EOMB_ERRNO_TEXT(err));
}

/* Reads the whole file into a NUL-terminated buffer (*len excludes the
 * NUL).  The model's source must already name the file. */
static int read_file(eom_json_model *model, const char *path, char **out, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return io_error(model, "cannot open", errno);
    size_t cap = 4096, n = 0;
    char *buf = eomi_alloc(&model->alloc, cap);
    int status = buf ? EOM_OK : eomj_fail(model, EOM_ERR_NOMEM, "out of memory reading the file");
    while (!status) {
        if (cap - n < 2) {
            if (cap >= EOMJ_MAX_FILE_SIZE) {
                status =
                    eomj_fail(model, EOM_ERR_IO, "file larger than %zu bytes", EOMJ_MAX_FILE_SIZE);
                break;
            }
            char *bigger = eomi_realloc(&model->alloc, buf, 2 * cap);
            if (!bigger) {
                status = eomj_fail(model, EOM_ERR_NOMEM, "out of memory reading the file");
                break;
            }
            buf = bigger;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n - 1, fp);
        n += got;
        if (got == 0) {
            if (ferror(fp))
                status = io_error(model, "cannot read", errno);
            break;
        }
    }
    fclose(fp);
    if (status) {
        eomi_free(&model->alloc, buf);
        return status;
    }
    buf[n] = '\0';
    *out = buf;
    *len = n;
    return EOM_OK;
}

int eom_json_model_load_file(eom_json_model *model, const char *path, int flags)
{
    if (!model)
        return EOM_ERR_ARGUMENT;
    eomj_model_clear(model);
    if (!path) {
        snprintf(model->errmsg, sizeof model->errmsg, "eom_json_model_load_file: NULL path");
        return EOM_ERR_ARGUMENT;
    }
    int status = set_source(model, path);
    if (status)
        return status;
    char *json = NULL;
    size_t len = 0;
    status = read_file(model, path, &json, &len);
    if (status)
        return status;
    status = load(model, json, len, path, flags);
    eomi_free(&model->alloc, json);
    return status;
}

/* ---- parameters ---- */

int eom_json_model_parameter_count(const eom_json_model *model)
{
    return model ? model->params.count : 0;
}

const char *eom_json_model_parameter_name(const eom_json_model *model, int index)
{
    if (!model || index < 0 || index >= model->params.count)
        return NULL;
    return model->params.names[index];
}

double eom_json_model_parameter_value(const eom_json_model *model, int index)
{
    if (!model || index < 0 || index >= model->params.count)
        return NAN;
    return model->params.values[index];
}

const char *eom_json_model_parameter_units(const eom_json_model *model, int index)
{
    if (!model || index < 0 || index >= model->params.count || !model->params.units)
        return NULL;
    return model->params.units[index];
}

const char *eom_json_model_parameter_description(const eom_json_model *model, int index)
{
    if (!model || index < 0 || index >= model->params.count || !model->params.descriptions)
        return NULL;
    return model->params.descriptions[index];
}

int eom_json_model_parameter_index(const eom_json_model *model, const char *name)
{
    for (int i = 0; model && name && i < model->params.count; i++)
        if (strcmp(model->params.names[i], name) == 0)
            return i;
    return -1;
}

/* "a, b, c" (truncated), to help whoever misspelt a name. */
static void list_names(const eomj_params *p, char *buf, size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < p->count && used + 1 < size; i++) {
        int n = snprintf(buf + used, size - used, "%s%s", i ? ", " : "", p->names[i]);
        if (n < 0)
            break;
        used += (size_t)n;
    }
    if (p->count == 0)
        snprintf(buf, size, "none");
}

int eom_json_model_set_parameter(eom_json_model *model, const char *name, double value)
{
    if (!model)
        return EOM_ERR_ARGUMENT;
    if (!name)
        return eomj_fail(model, EOM_ERR_ARGUMENT, "eom_json_model_set_parameter: NULL name");
    eomj_params *p = &model->params;
    int index = -1;
    for (int i = 0; i < p->count && index < 0; i++)
        if (strcmp(p->names[i], name) == 0)
            index = i;
    if (index < 0) {
        char known[400];
        list_names(p, known, sizeof known);
        return eomj_fail(model, EOM_ERR_UNKNOWN_PARAMETER,
                         "unknown parameter '%s' (the model declares: %s)", name, known);
    }
    if (!isfinite(value))
        return eomj_fail(model, EOM_ERR_NOT_FINITE, "parameter '%s': value %g is not finite", name,
                         value);
    /* Recompute into a copy, so that a failure leaves the model as it was.
     * Parameters only refer to earlier ones: one pass in order suffices. */
    double *v = eomi_alloc(&model->alloc, (size_t)p->count * sizeof *v);
    if (!v)
        return eomj_fail(model, EOM_ERR_NOMEM, "out of memory");
    memcpy(v, p->values, (size_t)p->count * sizeof *v);
    v[index] = value;
    for (int i = 0; i < p->count; i++) {
        if (i == index || p->overridden[i] || !p->exprs[i])
            continue;
        v[i] = eomj_expr_eval(p->exprs[i], v);
        if (!isfinite(v[i])) {
            int status = eomj_fail(model, EOM_ERR_NOT_FINITE,
                                   "parameter '%s': expression '%s' is not finite (%g) when "
                                   "%s = %.17g",
                                   p->names[i], eomj_expr_text(p->exprs[i]), v[i], name, value);
            eomi_free(&model->alloc, v);
            return status;
        }
    }
    memcpy(p->values, v, (size_t)p->count * sizeof *v);
    eomi_free(&model->alloc, v);
    p->overridden[index] = 1;
    return EOM_OK;
}

/* ---- building ---- */

/* The value of component comp of f, checked. */
static int field_number(eom_json_model *model, const eomj_item *it, const eomj_field *f, int comp,
                        double *out)
{
    const eomj_value *v = &f->v[comp];
    double x = v->expr ? eomj_expr_eval(v->expr, model->params.values) : v->number;
    char where[32] = "";
    if (f->info->kind == EOM_FIELD_VEC2 || f->info->kind == EOM_FIELD_VEC3)
        if (!f->scalar_g)
            snprintf(where, sizeof where, ", element %d", comp);
    if (!isfinite(x)) {
        if (v->expr)
            return eomj_fail(model, EOM_ERR_NOT_FINITE,
                             "%s: field '%s'%s: expression '%s' is not finite (%g)", it->label,
                             f->info->name, where, eomj_expr_text(v->expr), x);
        return eomj_fail(model, EOM_ERR_NOT_FINITE, "%s: field '%s'%s: number is not finite",
                         it->label, f->info->name, where);
    }
    if (f->info->kind == EOM_FIELD_INT && (x != floor(x) || fabs(x) > INT_MAX))
        return eomj_fail(model, EOM_ERR_TYPE,
                         "%s: field '%s': expected an integer, not %.17g%s%s%s", it->label,
                         f->info->name, x, v->expr ? " (expression '" : "",
                         v->expr ? eomj_expr_text(v->expr) : "", v->expr ? "')" : "");
    *out = x;
    return EOM_OK;
}

static int fill_field(eom_json_model *model, const eomj_item *it, const eomj_field *f, void *desc)
{
    char *p = (char *)desc + f->info->offset;
    double x[3];
    int n = 1;
    if (f->info->kind == EOM_FIELD_VEC2)
        n = 2;
    else if (f->info->kind == EOM_FIELD_VEC3 && !f->scalar_g)
        n = 3;
    for (int k = 0; k < n && f->info->kind != EOM_FIELD_STRING && f->info->kind != EOM_FIELD_BODY;
         k++) {
        int status = field_number(model, it, f, k, &x[k]);
        if (status)
            return status;
    }
    switch (f->info->kind) {
    case EOM_FIELD_STRING:
    case EOM_FIELD_BODY: *(const char **)p = f->string; break;
    case EOM_FIELD_REAL: *(double *)p = x[0]; break;
    case EOM_FIELD_INT: *(int *)p = (int)x[0]; break;
    case EOM_FIELD_VEC2: memcpy(p, x, 2 * sizeof(double)); break;
    case EOM_FIELD_VEC3:
        if (f->scalar_g) {
            /* A scalar g is the weight along -z; 0.0 - g keeps g = 0 from
             * giving -0. */
            x[2] = 0.0 - x[0];
            x[0] = x[1] = 0.0;
        }
        memcpy(p, x, 3 * sizeof(double));
        break;
    }
    return EOM_OK;
}

int eomj_fill_desc(eom_json_model *model, int index, void *desc)
{
    const eomj_item *it = &model->items[index];
    eom_item_init(it->type, desc);
    for (int i = 0; i < it->nfields; i++) {
        int status = fill_field(model, it, &it->fields[i], desc);
        if (status)
            return status;
    }
    return EOM_OK;
}

static size_t max_desc_size(void)
{
    size_t size = 0;
    for (int t = 0; t < EOM_ITEM_TYPE_COUNT; t++)
        if (eom_item_desc_size(t) > size)
            size = eom_item_desc_size(t);
    return size;
}

static int add_items(eom_json_model *model, eom_system *sys)
{
    void *desc = eomi_alloc(&model->alloc, max_desc_size());
    if (!desc)
        return eomj_fail(model, EOM_ERR_NOMEM, "out of memory");
    int status = EOM_OK;
    for (int i = 0; i < model->nitems && !status; i++) {
        status = eomj_fill_desc(model, i, desc);
        if (!status) {
            status = eom_add_item(sys, model->items[i].type, desc);
            if (status)
                eomj_fail(model, status, "%s: %s", model->items[i].label, eom_errmsg(sys));
        }
    }
    eomi_free(&model->alloc, desc);
    return status;
}

/* The expression is evaluated once, with the values the parameters have
 * now: an override is a number, as on the command line, and a later
 * override of a parameter it names does not change it. */
int eom_json_model_set_parameter_text(eom_json_model *model, const char *name, const char *text)
{
    if (!model)
        return EOM_ERR_ARGUMENT;
    if (!name || !text)
        return eomj_fail(model, EOM_ERR_ARGUMENT, "eom_json_model_set_parameter_text: NULL %s",
                         name ? "text" : "name");
    eomj_params *p = &model->params;
    eomj_expr *e;
    char err[EOMJ_ERRMSG_SIZE / 2];
    int status = eomj_expr_compile(&model->alloc, text, (const char *const *)p->names, p->count,
                                   p->count, &e, err, sizeof err);
    if (status)
        return eomj_fail(model, status, "parameter '%s': %s", name, err);
    double value = eomj_expr_eval(e, p->values);
    eomj_expr_free(e);
    if (!isfinite(value))
        return eomj_fail(model, EOM_ERR_NOT_FINITE, "parameter '%s': expression '%s' is not "
                         "finite (%g)", name, text, value);
    return eom_json_model_set_parameter(model, name, value);
}

int eom_json_model_set_coordinates(eom_json_model *model, int which)
{
    if (!model)
        return EOM_ERR_ARGUMENT;
    if (which != EOM_COORDINATES_PHYSICAL && which != EOM_COORDINATES_ORTHONORMAL)
        return eomj_fail(model, EOM_ERR_ARGUMENT,
                         "eom_json_model_set_coordinates: unknown coordinates %d", which);
    model->coordinates = which;
    return EOM_OK;
}

int eom_json_model_build(eom_json_model *model, eom_system **out)
{
    if (out)
        *out = NULL;
    if (!model)
        return EOM_ERR_ARGUMENT;
    if (!out)
        return eomj_fail(model, EOM_ERR_ARGUMENT, "eom_json_model_build: NULL out");
    const eomi_allocator *al = &model->alloc;
    eom_system *sys = eom_system_create_with_allocator(eom_json_model_name(model), al->realloc_fn,
                                                       al->free_fn, al->user);
    if (!sys)
        return eomj_fail(model, EOM_ERR_NOMEM, "out of memory");
    int status = eom_system_set_coordinates(sys, model->coordinates);
    if (!status)
        status = add_items(model, sys);
    for (int i = 0; i < model->nwarnings && !status; i++)
        if (eom_add_warning(sys, model->warnings[i]))
            status = eomj_fail(model, EOM_ERR_NOMEM, "out of memory");
    if (status) {
        eom_system_free(sys);
        return status;
    }
    *out = sys;
    return EOM_OK;
}

/* ---- the convenience loader ---- */

static void copy_message(char *errbuf, size_t errsize, const char *msg)
{
    if (errbuf && errsize > 0)
        snprintf(errbuf, errsize, "%s", msg);
}

int eom_json_load_file(const char *path, int flags, int nset, const char *const *names,
                       const double *values, eom_system **out, char *errbuf, size_t errsize)
{
    if (out)
        *out = NULL;
    if (!out || nset < 0 || (nset > 0 && (!names || !values))) {
        copy_message(errbuf, errsize, "eom_json_load_file: invalid argument");
        return EOM_ERR_ARGUMENT;
    }
    eom_json_model *model = eom_json_model_create();
    if (!model) {
        copy_message(errbuf, errsize, "out of memory");
        return EOM_ERR_NOMEM;
    }
    int status = eom_json_model_load_file(model, path, flags);
    for (int i = 0; i < nset && !status; i++)
        status = eom_json_model_set_parameter(model, names[i], values[i]);
    if (!status)
        status = eom_json_model_build(model, out);
    if (status)
        copy_message(errbuf, errsize, eom_json_errmsg(model));
    eom_json_model_free(model);
    return status;
}
