/* libeom JSON layer: the parsed form of a model file.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Loading (load.c) turns the JSON tree into this form once: every value is
 * either a number or a compiled expression, every field is resolved to its
 * entry of the core's field table.  Building (model.c) then only evaluates
 * and copies, which is what a sweep repeats.
 */
#ifndef EOM_JSON_MODEL_H
#define EOM_JSON_MODEL_H

#include "eom/eom_json.h"
#include "json/expr.h"

#define EOMJ_ERRMSG_SIZE 1024

/* A number, or an expression when expr is not NULL. */
typedef struct eomj_value {
    double number;
    eomj_expr *expr;
} eomj_value;

typedef struct eomj_field {
    const eom_field_info *info;
    int scalar_g;    /* weight.g given as a scalar g: the vector (0, 0, -g) */
    char *string;    /* STRING and BODY */
    eomj_value v[3]; /* REAL and INT use v[0]; VEC2 v[0..1]; VEC3 v[0..2] */
} eomj_field;

typedef struct eomj_item {
    int type;
    char *label; /* "item 'NAME' (TYPE)" or "item #INDEX (TYPE)" */
    eomj_field *fields;
    int nfields;
} eomj_item;

/* Parameters as parallel arrays: values is what expressions index. */
typedef struct eomj_params {
    int count;
    char **names;
    double *values;
    eomj_expr **exprs; /* NULL for a number */
    unsigned char *overridden;
    char **units, **descriptions; /* of the object form, else NULL */
} eomj_params;

struct eom_json_model {
    eomi_allocator alloc; /* everything below, and the systems built */
    char *source; /* file name or "<string>", starts every message */
    char *name;
    eomj_params params;
    eomj_item *items;
    int nitems;
    char **warnings;
    int nwarnings, warnings_cap;
    char errmsg[EOMJ_ERRMSG_SIZE];
    int coordinates; /* eom_coordinates of the systems built (not the file's) */
};

/* Sets model->errmsg to "SOURCE: " followed by the formatted text; returns
 * status. */
int eomj_fail(eom_json_model *model, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Frees what the model holds (not the handle); leaves it empty. */
void eomj_model_clear(eom_json_model *model);

/* Evaluates item index's fields into desc (a full-size descriptor of its
 * type): the one routine used both to check a model at load time and to
 * build it. */
int eomj_fill_desc(eom_json_model *model, int index, void *desc);

/* Parses json (NUL-terminated, len bytes before the NUL) into model, which
 * must be empty and have its source set. */
int eomj_parse(eom_json_model *model, const char *json, size_t len, int flags);

#endif
