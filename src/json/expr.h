/* libeom JSON layer: the arithmetic expressions of the model format.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * An expression is compiled once (when a model is loaded) into a short
 * postfix program and evaluated many times (once per build, i.e. once per
 * point of a sweep) without parsing again.  Parameter names compile to
 * indices into the array of values given to eomj_expr_eval.
 *
 * Grammar (recursive descent, precedence from low to high):
 *   expr    := term (('+' | '-') term)*
 *   term    := unary (('*' | '/') unary)*
 *   unary   := ('-' | '+') unary | power
 *   power   := primary ('^' unary)?          right-associative; -2^2 = -4
 *   primary := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
 */
#ifndef EOM_JSON_EXPR_H
#define EOM_JSON_EXPR_H

#include <stddef.h>

#include "base/alloc.h"

/* Longer texts are refused (they are not hand-written arithmetic). */
#define EOMJ_EXPR_MAX_LENGTH 4096
/* Nesting bound, so that hostile input cannot exhaust the C stack. */
#define EOMJ_EXPR_MAX_DEPTH 200
/* Values an evaluation may hold at once; compile refuses programs that
 * would need more, so evaluation needs no allocation. */
#define EOMJ_EXPR_MAX_STACK 1024

typedef struct eomj_expr eomj_expr;

/* Compiles text.  names[0..nnames-1] are the names an expression may refer
 * to; only the first nknown of them are defined yet (a reference to a later
 * one is reported as such).  On success returns EOM_OK and a new *out.  On
 * failure *out is NULL, err receives a message quoting the text, and the
 * status is EOM_ERR_EXPRESSION (malformed, too long, too deep),
 * EOM_ERR_UNKNOWN_PARAMETER (unknown or not yet defined name) or
 * EOM_ERR_NOMEM. */
int eomj_expr_compile(const eomi_allocator *al, const char *text, const char *const *names, int nnames, int nknown,
                      eomj_expr **out, char *err, size_t errsize);

/* The value of e for the parameter values given (may be non-finite). */
double eomj_expr_eval(const eomj_expr *e, const double *values);

/* 1 if e refers to no parameter (its value never changes). */
int eomj_expr_is_constant(const eomj_expr *e);

/* The source text of e (borrowed). */
const char *eomj_expr_text(const eomj_expr *e);

void eomj_expr_free(eomj_expr *e);

#endif
