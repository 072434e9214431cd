/* libeom JSON layer: from JSON text to the parsed model (model.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Item fields are looked up in the core's field table (eom_item_field), so
 * a field added to eom_items.h is read from files with no change here.
 */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "base/text.h"
#include "json/model.h"
#include "json/suggest.h"
#include "json/syntax.h"

typedef struct loader {
    eom_json_model *m;
    int strict;
    int nul_marks; /* the text parsed has its "\u0000" marked (syntax.h) */
    char err[EOMJ_ERRMSG_SIZE]; /* messages of the expression compiler */
} loader;

#define AL (&ld->m->alloc)

/* printf into a new string, or NULL. */
static char *format_alloc(const eomi_allocator *al, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static char *format_alloc(const eomi_allocator *al, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = eomb_vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0)
        return NULL;
    char *s = eomi_alloc(al, (size_t)n + 1);
    if (!s)
        return NULL;
    va_start(ap, fmt);
    eomb_vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return s;
}

static int nomem(loader *ld) { return eomj_fail(ld->m, EOM_ERR_NOMEM, "out of memory"); }

/* Something the format does not know: an error, or with EOM_JSON_LENIENT
 * a warning.  what is "<context>: ..." without the file name; hint (a
 * suggestion, or "") follows it. */
static int unknown(loader *ld, const char *what, const char *hint)
{
    if (ld->strict)
        return eomj_fail(ld->m, EOM_ERR_UNKNOWN_FIELD, "%s%s", what, hint);
    eom_json_model *m = ld->m;
    if (m->nwarnings == m->warnings_cap) { /* doubling: 10^5 unknown fields stay cheap */
        int cap = m->warnings_cap ? 2 * m->warnings_cap : 8;
        char **list = eomi_realloc(AL, m->warnings, (size_t)cap * sizeof *list);
        if (!list)
            return nomem(ld);
        m->warnings = list;
        m->warnings_cap = cap;
    }
    char **list = m->warnings;
    list[m->nwarnings] = format_alloc(AL, "%s: %s, ignored%s", m->source, what, hint);
    if (!list[m->nwarnings])
        return nomem(ld);
    m->nwarnings++;
    return EOM_OK;
}

/* Candidate names for the suggestions (suggest.h). */
static const char *field_name_of(int i, const void *type)
{
    return i == 0 ? "type" : eom_item_field(*(const int *)type, i - 1)->name;
}

static const char *type_name_of(int i, const void *unused)
{
    (void)unused;
    return eom_item_type_name(i);
}

static const char *const top_keys[] = {"name", "parameters", "items"};
#define NTOP_KEYS ((int)(sizeof top_keys / sizeof top_keys[0]))

static const char *top_key_of(int i, const void *unused)
{
    (void)unused;
    return top_keys[i];
}

typedef struct keyed {
    const cJSON *member;
    int pos; /* in the object */
} keyed;

static int compare_keys(const void *a, const void *b)
{
    const keyed *x = a, *y = b;
    int c = strcmp(x->member->string, y->member->string);
    return c ? c : (x->pos > y->pos) - (x->pos < y->pos);
}

/* cJSON keeps every copy of a repeated key; a silent choice between them
 * would hide a mistake.  Sets *rep to the first member (in file order) that
 * repeats an earlier key, or NULL.  Small objects are compared pairwise;
 * large ones (a file may hold a million parameters) are sorted, so that the
 * check stays O(n log n). */
static int repeated_key(loader *ld, const cJSON *obj, const cJSON **rep)
{
    *rep = NULL;
    int n = 0;
    for (const cJSON *a = obj->child; a; a = a->next)
        n++;
    if (n <= 32) {
        for (const cJSON *a = obj->child; a && !*rep; a = a->next)
            for (const cJSON *b = obj->child; b != a; b = b->next)
                if (strcmp(a->string, b->string) == 0) {
                    *rep = a;
                    break;
                }
        return EOM_OK;
    }
    keyed *keys = eomi_alloc(AL, (size_t)n * sizeof *keys);
    if (!keys)
        return nomem(ld);
    int k = 0;
    for (const cJSON *a = obj->child; a; a = a->next, k++)
        keys[k] = (keyed){a, k};
    qsort(keys, (size_t)n, sizeof *keys, compare_keys);
    int best = -1;
    for (int i = 1; i < n; i++)
        if (strcmp(keys[i - 1].member->string, keys[i].member->string) == 0 &&
            keys[i - 1].pos < keys[i].pos && (i < 2 || strcmp(keys[i - 2].member->string,
                                                               keys[i].member->string) != 0))
            if (best < 0 || keys[i].pos < keys[best].pos)
                best = i; /* the second copy of its key */
    if (best >= 0)
        *rep = keys[best].member;
    eomi_free(AL, keys);
    return EOM_OK;
}

/* ---- syntax errors ---- */

/* Appends the line holding at, and under it a caret at at's column, as
 * compilers do: "\n    LINE\n    ^".  A long line is cut to a window of
 * SHOWN_LINE characters around the column; a tab is kept in the caret
 * line so that the caret stays under its character. */
#define SHOWN_LINE 72
static void show_line(char *msg, size_t size, const char *line_start, const char *at)
{
    const char *from = at - line_start > SHOWN_LINE / 2 ? at - SHOWN_LINE / 2 : line_start;
    int len = 0;
    while (len < SHOWN_LINE && from[len] && from[len] != '\n' && from[len] != '\r')
        len++;
    if (len == 0)
        return;
    size_t n = strlen(msg);
    snprintf(msg + n, size - n, "\n    %s%.*s\n    %s", from > line_start ? "..." : "", len, from,
             from > line_start ? "   " : "");
    for (const char *p = from; p < at && (n = strlen(msg)) + 2 < size; p++) {
        msg[n] = *p == '\t' ? '\t' : ' ';
        msg[n + 1] = '\0';
    }
    n = strlen(msg);
    snprintf(msg + n, size - n, "^");
}

static int syntax_error(loader *ld, const char *json, const char *at)
{
    int line = 1;
    const char *line_start = json;
    for (const char *p = json; p < at; p++)
        if (*p == '\n') {
            line++;
            line_start = p + 1;
        }
    int col = (int)(at - line_start) + 1;
    int shown = 0;
    while (shown < 20 && at[shown] && at[shown] != '\n' && at[shown] != '\r')
        shown++;
    if (*at == '\0')
        snprintf(ld->m->errmsg, sizeof ld->m->errmsg,
                 "%s:%d:%d: malformed JSON: unexpected end of input", ld->m->source, line, col);
    else
        snprintf(ld->m->errmsg, sizeof ld->m->errmsg, "%s:%d:%d: malformed JSON near '%.*s'",
                 ld->m->source, line, col, shown, at);
    show_line(ld->m->errmsg, sizeof ld->m->errmsg, line_start, at);
    return EOM_ERR_PARSE;
}

/* ---- parameters ---- */

/* An optional string member key of parameter i's object form into *out. */
static int parameter_text(loader *ld, const cJSON *obj, int i, const char *key, char **out)
{
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!t)
        return EOM_OK;
    if (!cJSON_IsString(t))
        return eomj_fail(ld->m, EOM_ERR_TYPE, "parameter '%s': key '%s': expected a string",
                         ld->m->params.names[i], key);
    *out = eomi_strdup(AL, t->valuestring);
    return *out ? EOM_OK : nomem(ld);
}

/* The object form {"value": V, "units": "m/s", "description": "..."}:
 * the units and description are kept, V is read as the plain form. */
static int parameter_object(loader *ld, const cJSON **v, int i)
{
    eomj_params *p = &ld->m->params;
    const cJSON *obj = *v;
    for (const cJSON *c = obj->child; c; c = c->next)
        if (strcmp(c->string, "value") && strcmp(c->string, "units") &&
            strcmp(c->string, "description")) {
            char what[300];
            snprintf(what, sizeof what, "parameter '%.100s': unknown key '%.100s'", p->names[i],
                     c->string);
            int status = unknown(ld, what, "; the keys are 'value', 'units' and 'description'");
            if (status)
                return status;
        }
    int status = parameter_text(ld, obj, i, "units", &p->units[i]);
    if (!status)
        status = parameter_text(ld, obj, i, "description", &p->descriptions[i]);
    *v = cJSON_GetObjectItemCaseSensitive(obj, "value");
    if (!status && !*v)
        status = eomj_fail(ld->m, EOM_ERR_MISSING_FIELD, "parameter '%s': key 'value' is missing",
                           p->names[i]);
    return status;
}

static int parameter_value(loader *ld, const cJSON *v, int i)
{
    eomj_params *p = &ld->m->params;
    const char *name = p->names[i];
    if (cJSON_IsObject(v)) {
        int status = parameter_object(ld, &v, i);
        if (status)
            return status;
    }
    if (cJSON_IsNumber(v)) {
        p->values[i] = v->valuedouble;
    } else if (cJSON_IsString(v)) {
        eomj_expr *e;
        int status = eomj_expr_compile(AL, v->valuestring, (const char *const *)p->names, p->count, i,
                                       &e, ld->err, sizeof ld->err);
        if (status)
            return eomj_fail(ld->m, status, "parameter '%s': %s", name, ld->err);
        p->values[i] = eomj_expr_eval(e, p->values);
        if (eomj_expr_is_constant(e))
            eomj_expr_free(e);
        else
            p->exprs[i] = e;
    } else {
        return eomj_fail(ld->m, EOM_ERR_TYPE,
                         "parameter '%s': expected a number, an expression string or "
                         "{\"value\": ..., \"units\": ..., \"description\": ...}", name);
    }
    if (!isfinite(p->values[i]))
        return eomj_fail(ld->m, EOM_ERR_NOT_FINITE, "parameter '%s': value %s%s%sis not finite",
                         name, cJSON_IsString(v) ? "'" : "",
                         cJSON_IsString(v) ? v->valuestring : "", cJSON_IsString(v) ? "' " : "");
    return EOM_OK;
}

static int parse_parameters(loader *ld, const cJSON *obj)
{
    if (!cJSON_IsObject(obj))
        return eomj_fail(ld->m, EOM_ERR_TYPE,
                         "key 'parameters': expected an object of name: value");
    const cJSON *rep;
    int status = repeated_key(ld, obj, &rep);
    if (status)
        return status;
    if (rep)
        return eomj_fail(ld->m, EOM_ERR_DUPLICATE_NAME, "parameter '%s' defined twice",
                         rep->string);
    eomj_params *p = &ld->m->params;
    int n = cJSON_GetArraySize(obj);
    if (n == 0)
        return EOM_OK;
    p->names = eomi_alloc(AL, (size_t)n * sizeof *p->names);
    p->values = eomi_alloc(AL, (size_t)n * sizeof *p->values);
    p->exprs = eomi_alloc(AL, (size_t)n * sizeof *p->exprs);
    p->overridden = eomi_alloc(AL, (size_t)n);
    p->units = eomi_alloc(AL, (size_t)n * sizeof *p->units);
    p->descriptions = eomi_alloc(AL, (size_t)n * sizeof *p->descriptions);
    if (!p->names || !p->values || !p->exprs || !p->overridden || !p->units || !p->descriptions)
        return nomem(ld);
    /* All names first, so that a forward reference can be reported as
     * such rather than as an unknown name. */
    const cJSON *v = obj->child;
    for (int i = 0; i < n; i++, v = v->next) {
        p->names[i] = eomi_strdup(AL, v->string);
        p->count = i + 1;
        if (!p->names[i])
            return nomem(ld);
        if (strcmp(v->string, "pi") == 0)
            return eomj_fail(ld->m, EOM_ERR_DUPLICATE_NAME,
                             "parameter 'pi': the name is reserved for the constant pi");
    }
    v = obj->child;
    for (int i = 0; i < n; i++, v = v->next) {
        status = parameter_value(ld, v, i);
        if (status)
            return status;
    }
    return EOM_OK;
}

/* ---- items ---- */

/* One number of a field: a JSON number or an expression string. */
static int parse_number(loader *ld, const eomj_item *it, eomj_field *f, const cJSON *v, int comp,
                        const char *where)
{
    const char *field = f->info->name;
    if (cJSON_IsNumber(v)) {
        f->v[comp].number = v->valuedouble;
        return EOM_OK;
    }
    if (!cJSON_IsString(v))
        return eomj_fail(ld->m, EOM_ERR_TYPE,
                         "%s: field '%s'%s: expected a number or an expression string", it->label,
                         field, where);
    eomj_params *p = &ld->m->params;
    eomj_expr *e;
    int status = eomj_expr_compile(AL, v->valuestring, (const char *const *)p->names, p->count,
                                   p->count, &e, ld->err, sizeof ld->err);
    if (status)
        return eomj_fail(ld->m, status, "%s: field '%s'%s: %s", it->label, field, where, ld->err);
    if (eomj_expr_is_constant(e)) {
        /* Checked here, while its text is at hand for the message. */
        double x = eomj_expr_eval(e, NULL);
        eomj_expr_free(e);
        if (!isfinite(x))
            return eomj_fail(ld->m, EOM_ERR_NOT_FINITE,
                             "%s: field '%s'%s: expression '%s' is not finite (%g)", it->label,
                             field, where, v->valuestring, x);
        f->v[comp].number = x;
    } else {
        f->v[comp].expr = e;
    }
    return EOM_OK;
}

static int parse_vector(loader *ld, const eomj_item *it, eomj_field *f, const cJSON *v, int n)
{
    /* weight.g alone may be a scalar: the magnitude along -z. */
    int scalar_ok = it->type == EOM_ITEM_WEIGHT && strcmp(f->info->name, "g") == 0;
    if (scalar_ok && (cJSON_IsNumber(v) || cJSON_IsString(v))) {
        f->scalar_g = 1;
        return parse_number(ld, it, f, v, 0, "");
    }
    if (!cJSON_IsArray(v))
        return eomj_fail(ld->m, EOM_ERR_TYPE, "%s: field '%s': expected %san array of %d numbers",
                         it->label, f->info->name, scalar_ok ? "a number or " : "", n);
    int got = cJSON_GetArraySize(v);
    if (got != n)
        return eomj_fail(ld->m, EOM_ERR_TYPE,
                         "%s: field '%s': expected an array of %d numbers, got %d", it->label,
                         f->info->name, n, got);
    const cJSON *e = v->child;
    for (int k = 0; k < n; k++, e = e->next) {
        char where[32];
        snprintf(where, sizeof where, ", element %d", k);
        int status = parse_number(ld, it, f, e, k, where);
        if (status)
            return status;
    }
    return EOM_OK;
}

static int parse_field(loader *ld, eomj_item *it, const eom_field_info *info, const cJSON *v)
{
    eomj_field *f = &it->fields[it->nfields++];
    f->info = info;
    switch (info->kind) {
    case EOM_FIELD_STRING:
    case EOM_FIELD_BODY:
        if (!cJSON_IsString(v))
            return eomj_fail(ld->m, EOM_ERR_TYPE, "%s: field '%s': expected a string%s", it->label,
                             info->name, info->kind == EOM_FIELD_BODY ? " naming a body" : "");
        f->string = eomi_strdup(AL, v->valuestring);
        return f->string ? EOM_OK : nomem(ld);
    case EOM_FIELD_REAL:
    case EOM_FIELD_INT: return parse_number(ld, it, f, v, 0, "");
    case EOM_FIELD_VEC2: return parse_vector(ld, it, f, v, 2);
    case EOM_FIELD_VEC3: return parse_vector(ld, it, f, v, 3);
    }
    return EOM_OK;
}

static const eom_field_info *find_field(int type, const char *name)
{
    int n = eom_item_field_count(type);
    for (int i = 0; i < n; i++) {
        const eom_field_info *f = eom_item_field(type, i);
        if (strcmp(f->name, name) == 0)
            return f;
    }
    return NULL;
}

/* An item type that is not in the table: an error naming the nearest
 * types and listing all of them; with EOM_JSON_LENIENT a warning, and the
 * item is left out (SKIP_ITEM). */
#define SKIP_ITEM (-1000)
static int unknown_type(loader *ld, const char *who, const char *type)
{
    char hint[EOMJ_ERRMSG_SIZE] = "";
    eomj_suggest(hint, sizeof hint, type, EOM_ITEM_TYPE_COUNT, type_name_of, NULL);
    eomj_list_candidates(hint, sizeof hint, " (valid types: ", EOM_ITEM_TYPE_COUNT,
                         type_name_of, NULL);
    if (ld->strict)
        return eomj_fail(ld->m, EOM_ERR_UNKNOWN_TYPE, "%s: field 'type': unknown item type '%s'%s",
                         who, type, hint);
    char what[EOMJ_ERRMSG_SIZE];
    snprintf(what, sizeof what, "%s: field 'type': unknown item type '%s', the item", who, type);
    int status = unknown(ld, what, hint);
    return status ? status : SKIP_ITEM;
}

/* Reads name and type, and sets the label every later message uses. */
static int parse_item_head(loader *ld, eomj_item *it, const cJSON *obj, int index)
{
    if (!cJSON_IsObject(obj))
        return eomj_fail(ld->m, EOM_ERR_TYPE, "item #%d: expected a JSON object", index);
    const cJSON *name = cJSON_GetObjectItemCaseSensitive(obj, "name");
    if (name && !cJSON_IsString(name))
        return eomj_fail(ld->m, EOM_ERR_TYPE, "item #%d: field 'name': expected a string", index);
    char who[300];
    if (name && name->valuestring[0])
        snprintf(who, sizeof who, "item '%s'", name->valuestring);
    else
        snprintf(who, sizeof who, "item #%d", index);
    const cJSON *type = cJSON_GetObjectItemCaseSensitive(obj, "type");
    if (!type)
        return eomj_fail(ld->m, EOM_ERR_MISSING_FIELD,
                         "%s: field 'type': missing (every item needs one)", who);
    if (!cJSON_IsString(type))
        return eomj_fail(ld->m, EOM_ERR_TYPE, "%s: field 'type': expected a string", who);
    it->type = eom_item_type_from_name(type->valuestring);
    if (it->type < 0)
        return unknown_type(ld, who, type->valuestring);
    it->label = format_alloc(AL, "%s (%s)", who, type->valuestring);
    return it->label ? EOM_OK : nomem(ld);
}

static int parse_item(loader *ld, eomj_item *it, const cJSON *obj, int index)
{
    int status = parse_item_head(ld, it, obj, index);
    if (status)
        return status;
    const cJSON *rep;
    if ((status = repeated_key(ld, obj, &rep)))
        return status;
    if (rep)
        return eomj_fail(ld->m, EOM_ERR_DUPLICATE_NAME, "%s: field '%s' given twice", it->label,
                         rep->string);
    it->fields = eomi_alloc(AL, (size_t)cJSON_GetArraySize(obj) * sizeof *it->fields);
    if (!it->fields)
        return nomem(ld);
    for (const cJSON *v = obj->child; v; v = v->next) {
        if (strcmp(v->string, "type") == 0)
            continue;
        const eom_field_info *info = find_field(it->type, v->string);
        if (info) {
            status = parse_field(ld, it, info, v);
        } else {
            char what[EOMJ_ERRMSG_SIZE], hint[EOMJ_ERRMSG_SIZE] = "";
            snprintf(what, sizeof what, "%s: field '%s': unknown field", it->label, v->string);
            eomj_suggest(hint, sizeof hint, v->string, eom_item_field_count(it->type) + 1,
                         field_name_of, &it->type);
            status = unknown(ld, what, hint);
        }
        if (status)
            return status;
    }
    return EOM_OK;
}

static int parse_items(loader *ld, const cJSON *arr)
{
    if (!cJSON_IsArray(arr))
        return eomj_fail(ld->m, EOM_ERR_TYPE, "key 'items': expected an array of items");
    int n = cJSON_GetArraySize(arr);
    if (n == 0)
        return EOM_OK;
    ld->m->items = eomi_alloc(AL, (size_t)n * sizeof *ld->m->items);
    if (!ld->m->items)
        return nomem(ld);
    const cJSON *obj = arr->child;
    int kept = 0;
    for (int i = 0; i < n; i++, obj = obj->next) {
        ld->m->nitems = kept + 1; /* counted first, so that clearing frees it */
        eomj_item *it = &ld->m->items[kept];
        memset(it, 0, sizeof *it);
        int status = parse_item(ld, it, obj, i);
        if (status == SKIP_ITEM) /* nothing of it was allocated */
            continue;
        if (status)
            return status;
        kept++;
    }
    ld->m->nitems = kept;
    return EOM_OK;
}

/* Evaluates every item once with the file's parameter values, so that a
 * non-finite or non-integral value is reported at load time. */
static int check_values(loader *ld)
{
    size_t size = 0;
    for (int t = 0; t < EOM_ITEM_TYPE_COUNT; t++)
        if (eom_item_desc_size(t) > size)
            size = eom_item_desc_size(t);
    void *desc = eomi_alloc(AL, size);
    if (!desc)
        return nomem(ld);
    int status = EOM_OK;
    for (int i = 0; i < ld->m->nitems && !status; i++)
        status = eomj_fill_desc(ld->m, i, desc);
    eomi_free(AL, desc);
    return status;
}

/* ---- the top level ---- */

static int check_top_keys(loader *ld, const cJSON *root)
{
    const cJSON *rep;
    int status = repeated_key(ld, root, &rep);
    if (status)
        return status;
    if (rep)
        return eomj_fail(ld->m, EOM_ERR_DUPLICATE_NAME, "key '%s' given twice", rep->string);
    for (const cJSON *v = root->child; v; v = v->next) {
        int known = 0;
        for (int k = 0; k < NTOP_KEYS; k++)
            known |= strcmp(v->string, top_keys[k]) == 0;
        if (known)
            continue;
        char what[EOMJ_ERRMSG_SIZE], hint[EOMJ_ERRMSG_SIZE] = "";
        snprintf(what, sizeof what, "unknown top-level key '%s'", v->string);
        eomj_suggest(hint, sizeof hint, v->string, NTOP_KEYS, top_key_of, NULL);
        status = unknown(ld, what, hint);
        if (status)
            return status;
    }
    return EOM_OK;
}

static int parse_root(loader *ld, const cJSON *root)
{
    if (!cJSON_IsObject(root))
        return eomj_fail(ld->m, EOM_ERR_TYPE, "the model must be a JSON object");
    int status = check_top_keys(ld, root);
    if (status)
        return status;
    const cJSON *name = cJSON_GetObjectItemCaseSensitive(root, "name");
    if (name) {
        if (!cJSON_IsString(name))
            return eomj_fail(ld->m, EOM_ERR_TYPE, "key 'name': expected a string");
        ld->m->name = eomi_strdup(AL, name->valuestring);
        if (!ld->m->name)
            return nomem(ld);
    }
    const cJSON *params = cJSON_GetObjectItemCaseSensitive(root, "parameters");
    if (params && (status = parse_parameters(ld, params)))
        return status;
    const cJSON *items = cJSON_GetObjectItemCaseSensitive(root, "items");
    if (!items)
        return eomj_fail(ld->m, EOM_ERR_MISSING_FIELD, "key 'items': missing");
    if ((status = parse_items(ld, items)))
        return status;
    return check_values(ld);
}

/* ---- strings: UTF-8, and no NUL inside ---- */

/* Checks the string s (a key or a value) found at where; what says which
 * ("field name", "value"). */
static int check_string(loader *ld, const char *s, const char *where, const char *what)
{
    const unsigned char *u = (const unsigned char *)s;
    size_t n = strlen(s);
    for (size_t i = 0; i < n;) {
        int len = eomb_utf8_char(u + i, n - i);
        if (len) {
            i += (size_t)len;
            continue;
        }
        if (ld->nul_marks && u[i] == EOMJ_NUL_MARK && strncmp(s + i + 1, "u0000", 5) == 0)
            return eomj_fail(ld->m, EOM_ERR_INVALID_VALUE,
                             "%s: %s holds \\u0000 (a NUL character) after %zu bytes: a name "
                             "or text cannot hold one",
                             where, what, i);
        return eomj_fail(ld->m, EOM_ERR_INVALID_VALUE,
                         "%s: %s is not valid UTF-8 (byte 0x%02x after %zu bytes)", where, what,
                         u[i], i);
    }
    return EOM_OK;
}

/* Every key and string value in the tree under v (where names v). */
static int check_tree(loader *ld, const cJSON *v, const char *where)
{
    if (cJSON_IsString(v))
        return check_string(ld, v->valuestring, where, "the string");
    for (const cJSON *c = v->child; c; c = c->next) {
        int status = c->string ? check_string(ld, c->string, where, "a key") : EOM_OK;
        if (!status)
            status = check_tree(ld, c, where);
        if (status)
            return status;
    }
    return EOM_OK;
}

/* The members of obj: each key (a `what` of owner), then its value, at
 * "<where_prefix>'KEY'". */
static int check_members(loader *ld, const cJSON *obj, const char *owner, const char *what,
                         const char *where_prefix)
{
    for (const cJSON *c = obj->child; c; c = c->next) {
        int status = check_string(ld, c->string, owner, what);
        if (status)
            return status;
        char where[300];
        snprintf(where, sizeof where, "%s'%.200s'", where_prefix, c->string);
        if ((status = check_tree(ld, c, where)))
            return status;
    }
    return EOM_OK;
}

/* Before anything is read from the tree, so that every message after it
 * may quote the model's strings.  Items are named by their index: their
 * name may be the string at fault. */
static int check_strings(loader *ld, const cJSON *root)
{
    if (!cJSON_IsObject(root))
        return EOM_OK;
    for (const cJSON *c = root->child; c; c = c->next) {
        int status = check_string(ld, c->string, "the model", "a top-level key");
        if (status)
            return status;
        if (strcmp(c->string, "parameters") == 0 && cJSON_IsObject(c)) {
            status = check_members(ld, c, "key 'parameters'", "a parameter name", "parameter ");
        } else if (strcmp(c->string, "items") == 0 && cJSON_IsArray(c)) {
            int i = 0;
            for (const cJSON *it = c->child; it && !status; it = it->next, i++) {
                char owner[32], prefix[48];
                snprintf(owner, sizeof owner, "item #%d", i);
                snprintf(prefix, sizeof prefix, "item #%d: field ", i);
                status = cJSON_IsObject(it) ? check_members(ld, it, owner, "a field name", prefix)
                                            : check_tree(ld, it, owner);
            }
        } else {
            char where[300];
            snprintf(where, sizeof where, "key '%.200s'", c->string);
            status = check_tree(ld, c, where);
        }
        if (status)
            return status;
    }
    return EOM_OK;
}

/* ---- parsing ---- */

/* cJSON_ParseWithLengthOpts writes a process-global error variable on
 * every call (cJSON 1.7.15), so that two threads parsing at once race:
 * libeom's parses take turns under this lock.  It is the one piece of
 * global state of the loader, initialised statically (docs/api.md). */
static pthread_mutex_t cjson_lock = PTHREAD_MUTEX_INITIALIZER;

static cJSON *parse_locked(const char *json, size_t len, const char **end)
{
    pthread_mutex_lock(&cjson_lock);
    /* len + 1 takes in the NUL, which require_null_terminated looks for:
     * text after the top-level value is an error. */
    cJSON *root = cJSON_ParseWithLengthOpts(json, len + 1, end, 1);
    pthread_mutex_unlock(&cjson_lock);
    return root;
}

/* "\u0000" cannot be kept in a C string: the copy that cJSON parses has
 * them marked (syntax.h), and check_strings reports them.  A \u escape
 * that is not four hex digits, which cJSON would read as U+0000, is a
 * syntax error. */
static int prepare_text(loader *ld, const char *json, size_t len, char **copy)
{
    size_t nuls, bad;
    *copy = NULL;
    if (eomj_scan_escapes(json, len, &nuls, &bad) != 0) {
        syntax_error(ld, json, json + bad);
        size_t n = strlen(ld->m->errmsg);
        snprintf(ld->m->errmsg + n, sizeof ld->m->errmsg - n, " (\\u takes four hex digits)");
        return EOM_ERR_PARSE;
    }
    if (nuls == 0)
        return EOM_OK;
    *copy = eomi_alloc(AL, len + 1);
    if (!*copy)
        return nomem(ld);
    memcpy(*copy, json, len + 1);
    eomj_mark_nul_escapes(*copy, len);
    ld->nul_marks = 1;
    return EOM_OK;
}

int eomj_parse(eom_json_model *model, const char *json, size_t len, int flags)
{
    loader ld = {model, (flags & EOM_JSON_LENIENT) == 0, 0, ""};
    if (strlen(json) != len)
        return eomj_fail(model, EOM_ERR_PARSE, "malformed JSON: NUL byte at offset %zu",
                         strlen(json));
    char *copy;
    int status = prepare_text(&ld, json, len, &copy);
    if (status)
        return status;
    const char *text = copy ? copy : json, *end = NULL;
    cJSON *root = parse_locked(text, len, &end);
    if (!root) {
        /* cJSON says NULL both for bad text and for a failed allocation */
        status = end && !eomj_json_valid(text, len) ? syntax_error(&ld, text, end) : nomem(&ld);
    } else {
        status = check_strings(&ld, root);
        if (!status)
            status = parse_root(&ld, root);
        cJSON_Delete(root);
    }
    eomi_free(&model->alloc, copy);
    return status;
}
