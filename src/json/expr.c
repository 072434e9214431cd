/* libeom JSON layer: compiling and evaluating arithmetic expressions.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "json/expr.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/text.h"
#include "eom/eom.h"

/* C11 does not define M_PI. */
#define EOMJ_PI 3.14159265358979323846

enum opcode {
    OP_CONST,
    OP_PARAM,
    OP_NEG,
    OP_ADD,
    OP_SUB,
    OP_MUL,
    OP_DIV,
    OP_POW,
    OP_FN1,
    OP_ATAN2
};

typedef struct op {
    int code;
    int index;    /* OP_PARAM: parameter; OP_FN1: entry of functions[] */
    double value; /* OP_CONST */
} op;

struct eomj_expr {
    char *text;
    op *ops;
    int nops;
    int nparams; /* OP_PARAM ops; 0: the value never changes */
    const eomi_allocator *al; /* the model's, which outlives it */
};

typedef struct function {
    const char *name;
    int nargs;
    double (*fn)(double); /* NULL for atan2 */
} function;

static const function functions[] = {
    {"sin", 1, sin},   {"cos", 1, cos},   {"tan", 1, tan},    {"asin", 1, asin},
    {"acos", 1, acos}, {"atan", 1, atan}, {"atan2", 2, NULL}, {"sqrt", 1, sqrt},
    {"exp", 1, exp},   {"log", 1, log},   {"abs", 1, fabs},
};
#define NFUNCTIONS ((int)(sizeof functions / sizeof functions[0]))

/* ---- the parser ---- */

typedef struct parser {
    const char *text, *p;
    const char *const *names;
    int nnames, nknown;
    op *ops;
    int nops, cap;
    int depth;
    int sp, maxsp; /* stack height the program reaches, to bound evaluation */
    int nparams;
    int status; /* first error, EOM_OK while none */
    const eomi_allocator *al;
    char *err;
    size_t errsize;
} parser;

/* Quotes at most this much of the text in messages. */
#define QUOTE_MAX 80

/* Sets the first error only: later ones are consequences of it. */
static void fail(parser *ps, int status, const char *what, int with_position)
{
    if (ps->status)
        return;
    ps->status = status;
    size_t len = strlen(ps->text);
    const char *dots = len > QUOTE_MAX ? "..." : "";
    int shown = len > QUOTE_MAX ? QUOTE_MAX : (int)len;
    if (with_position)
        snprintf(ps->err, ps->errsize, "%s at character %d of expression '%.*s%s'", what,
                 (int)(ps->p - ps->text) + 1, shown, ps->text, dots);
    else
        snprintf(ps->err, ps->errsize, "%s in expression '%.*s%s'", what, shown, ps->text, dots);
}

static void emit(parser *ps, int code, int index, double value)
{
    if (ps->status)
        return;
    if (ps->nops == ps->cap) {
        int cap = ps->cap ? 2 * ps->cap : 16;
        op *ops = eomi_realloc(ps->al, ps->ops, (size_t)cap * sizeof *ops);
        if (!ops) {
            ps->status = EOM_ERR_NOMEM;
            snprintf(ps->err, ps->errsize, "out of memory compiling an expression");
            return;
        }
        ps->ops = ops;
        ps->cap = cap;
    }
    ps->ops[ps->nops++] = (op){code, index, value};
    if (code == OP_CONST || code == OP_PARAM)
        ps->sp++;
    else if (code != OP_NEG && code != OP_FN1)
        ps->sp--; /* binary operators and atan2 take two, leave one */
    if (ps->sp > ps->maxsp)
        ps->maxsp = ps->sp;
    if (code == OP_PARAM)
        ps->nparams++;
}

static void skip_space(parser *ps)
{
    while (*ps->p == ' ' || *ps->p == '\t' || *ps->p == '\n' || *ps->p == '\r')
        ps->p++;
}

static int is_digit(char c) { return c >= '0' && c <= '9'; }
static int is_name_start(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
static int is_name_char(char c) { return is_name_start(c) || is_digit(c); }

/* Scans digits [. digits] [e [+-] digits] ourselves (strtod alone would also
 * take "inf", "nan" and hex), then converts in the "C" locale (whatever
 * the process's locale, '.' is the decimal point). */
static void parse_number(parser *ps)
{
    const char *s = ps->p, *q = s;
    while (is_digit(*q))
        q++;
    if (*q == '.') {
        q++;
        while (is_digit(*q))
            q++;
    }
    if (q - s == 1 && *s == '.') {
        fail(ps, EOM_ERR_EXPRESSION, "malformed number", 1);
        return;
    }
    if (*q == 'e' || *q == 'E') {
        const char *e = q + 1;
        if (*e == '+' || *e == '-')
            e++;
        if (!is_digit(*e)) {
            ps->p = q;
            fail(ps, EOM_ERR_EXPRESSION, "malformed exponent", 1);
            return;
        }
        while (is_digit(*e))
            e++;
        q = e;
    }
    char buf[128];
    size_t n = (size_t)(q - s);
    if (n >= sizeof buf) {
        fail(ps, EOM_ERR_EXPRESSION, "number too long", 1);
        return;
    }
    memcpy(buf, s, n);
    buf[n] = '\0';
    emit(ps, OP_CONST, 0, eomb_strtod(buf, NULL));
    ps->p = q;
}

static void parse_expr(parser *ps);
static void parse_unary(parser *ps);

static int find_function(const char *name, size_t len)
{
    for (int i = 0; i < NFUNCTIONS; i++)
        if (strlen(functions[i].name) == len && memcmp(functions[i].name, name, len) == 0)
            return i;
    return -1;
}

static int find_name(const parser *ps, const char *name, size_t len)
{
    for (int i = 0; i < ps->nnames; i++)
        if (strlen(ps->names[i]) == len && memcmp(ps->names[i], name, len) == 0)
            return i;
    return -1;
}

/* A call: the name has been read, ps->p is at '('. */
static void parse_call(parser *ps, const char *name, size_t len)
{
    char what[160];
    int f = find_function(name, len);
    if (f < 0) {
        snprintf(what, sizeof what, "unknown function '%.*s'", (int)(len > 40 ? 40 : len), name);
        fail(ps, EOM_ERR_EXPRESSION, what, 0);
        return;
    }
    ps->p++; /* '(' */
    int nargs = 0;
    for (;;) {
        parse_expr(ps);
        if (ps->status)
            return;
        nargs++;
        skip_space(ps);
        if (*ps->p == ',') {
            ps->p++;
            continue;
        }
        if (*ps->p != ')') {
            fail(ps, EOM_ERR_EXPRESSION, "expected ',' or ')'", 1);
            return;
        }
        ps->p++;
        break;
    }
    if (nargs != functions[f].nargs) {
        snprintf(what, sizeof what, "function '%s' takes %d argument%s, not %d", functions[f].name,
                 functions[f].nargs, functions[f].nargs == 1 ? "" : "s", nargs);
        fail(ps, EOM_ERR_EXPRESSION, what, 0);
        return;
    }
    emit(ps, functions[f].fn ? OP_FN1 : OP_ATAN2, f, 0);
}

/* A name: a function call, pi, or a parameter. */
static void parse_name(parser *ps)
{
    const char *name = ps->p;
    while (is_name_char(*ps->p))
        ps->p++;
    size_t len = (size_t)(ps->p - name);
    int shown = (int)(len > 40 ? 40 : len);
    char what[160];
    skip_space(ps);
    if (*ps->p == '(') {
        if (find_function(name, len) < 0 && find_name(ps, name, len) >= 0) {
            snprintf(what, sizeof what, "'%.*s' is a parameter, not a function", shown, name);
            fail(ps, EOM_ERR_EXPRESSION, what, 0);
            return;
        }
        parse_call(ps, name, len);
        return;
    }
    if (len == 2 && memcmp(name, "pi", 2) == 0) {
        emit(ps, OP_CONST, 0, EOMJ_PI);
        return;
    }
    int i = find_name(ps, name, len);
    if (i >= 0 && i < ps->nknown) {
        emit(ps, OP_PARAM, i, 0);
        return;
    }
    int status = EOM_ERR_UNKNOWN_PARAMETER;
    if (i >= 0) {
        snprintf(what, sizeof what, "parameter '%.*s' used before it is defined", shown, name);
    } else if (find_function(name, len) >= 0) {
        snprintf(what, sizeof what, "function '%.*s' used without arguments", shown, name);
        status = EOM_ERR_EXPRESSION;
    } else {
        snprintf(what, sizeof what, "unknown name '%.*s'", shown, name);
    }
    fail(ps, status, what, 0);
}

static void parse_primary(parser *ps)
{
    skip_space(ps);
    char c = *ps->p;
    if (is_digit(c) || c == '.') {
        parse_number(ps);
    } else if (is_name_start(c)) {
        parse_name(ps);
    } else if (c == '(') {
        ps->p++;
        parse_expr(ps);
        skip_space(ps);
        if (*ps->p != ')')
            fail(ps, EOM_ERR_EXPRESSION, "expected ')'", 1);
        else
            ps->p++;
    } else if (c == '\0') {
        fail(ps, EOM_ERR_EXPRESSION, "unexpected end", 1);
    } else {
        fail(ps, EOM_ERR_EXPRESSION, "expected a number, a name or '('", 1);
    }
}

static void parse_power(parser *ps)
{
    parse_primary(ps);
    skip_space(ps);
    if (!ps->status && *ps->p == '^') {
        ps->p++;
        parse_unary(ps); /* right-associative, and 2^-1 is allowed */
        emit(ps, OP_POW, 0, 0);
    }
}

/* Every level of nesting passes through here, so the depth is bounded
 * here. */
static void parse_unary(parser *ps)
{
    if (++ps->depth > EOMJ_EXPR_MAX_DEPTH) {
        char what[80];
        snprintf(what, sizeof what, "nested more than %d levels deep", EOMJ_EXPR_MAX_DEPTH);
        fail(ps, EOM_ERR_EXPRESSION, what, 1);
        return;
    }
    skip_space(ps);
    if (*ps->p == '-' || *ps->p == '+') {
        int negate = *ps->p == '-';
        ps->p++;
        parse_unary(ps);
        if (negate)
            emit(ps, OP_NEG, 0, 0);
    } else {
        parse_power(ps);
    }
    ps->depth--;
}

static void parse_term(parser *ps)
{
    parse_unary(ps);
    for (;;) {
        skip_space(ps);
        char c = *ps->p;
        if (ps->status || (c != '*' && c != '/'))
            return;
        ps->p++;
        parse_unary(ps);
        emit(ps, c == '*' ? OP_MUL : OP_DIV, 0, 0);
    }
}

static void parse_expr(parser *ps)
{
    parse_term(ps);
    for (;;) {
        skip_space(ps);
        char c = *ps->p;
        if (ps->status || (c != '+' && c != '-'))
            return;
        ps->p++;
        parse_term(ps);
        emit(ps, c == '+' ? OP_ADD : OP_SUB, 0, 0);
    }
}

/* ---- evaluation ---- */

static double binary(int code, double a, double b)
{
    switch (code) {
    case OP_ADD: return a + b;
    case OP_SUB: return a - b;
    case OP_MUL: return a * b;
    case OP_DIV: return a / b;
    case OP_POW: return pow(a, b);
    default: return atan2(a, b); /* OP_ATAN2 */
    }
}

static double run(const op *ops, int nops, const double *values)
{
    double stack[EOMJ_EXPR_MAX_STACK];
    int sp = 0;
    for (int i = 0; i < nops; i++) {
        const op *o = &ops[i];
        switch (o->code) {
        case OP_CONST: stack[sp++] = o->value; break;
        case OP_PARAM: stack[sp++] = values[o->index]; break;
        case OP_NEG: stack[sp - 1] = -stack[sp - 1]; break;
        case OP_FN1: stack[sp - 1] = functions[o->index].fn(stack[sp - 1]); break;
        default:
            sp--;
            stack[sp - 1] = binary(o->code, stack[sp - 1], stack[sp]);
            break;
        }
    }
    return sp == 1 ? stack[0] : NAN;
}

double eomj_expr_eval(const eomj_expr *e, const double *values)
{
    return run(e->ops, e->nops, values);
}

int eomj_expr_is_constant(const eomj_expr *e) { return e->nparams == 0; }

const char *eomj_expr_text(const eomj_expr *e) { return e->text; }

void eomj_expr_free(eomj_expr *e)
{
    if (!e)
        return;
    const eomi_allocator *al = e->al;
    eomi_free(al, e->text);
    eomi_free(al, e->ops);
    eomi_free(al, e);
}

/* ---- compiling ---- */

static int check_text(const char *text, char *err, size_t errsize)
{
    size_t len = strlen(text);
    if (len > EOMJ_EXPR_MAX_LENGTH) {
        snprintf(err, errsize, "expression of %zu characters (more than %d) refused: '%.40s...'",
                 len, EOMJ_EXPR_MAX_LENGTH, text);
        return EOM_ERR_EXPRESSION;
    }
    for (const char *p = text; *p; p++)
        if (*p != ' ' && *p != '\t' && *p != '\n' && *p != '\r')
            return EOM_OK;
    snprintf(err, errsize, "empty expression '%.*s'", QUOTE_MAX, text);
    return EOM_ERR_EXPRESSION;
}

int eomj_expr_compile(const eomi_allocator *al, const char *text, const char *const *names, int nnames, int nknown,
                      eomj_expr **out, char *err, size_t errsize)
{
    *out = NULL;
    int status = check_text(text, err, errsize);
    if (status)
        return status;
    parser ps = {.al = al,
                 .text = text,
                 .p = text,
                 .names = names,
                 .nnames = nnames,
                 .nknown = nknown,
                 .err = err,
                 .errsize = errsize};
    parse_expr(&ps);
    skip_space(&ps);
    if (!ps.status && *ps.p != '\0')
        fail(&ps, EOM_ERR_EXPRESSION, *ps.p == ')' ? "unbalanced ')'" : "unexpected text", 1);
    if (!ps.status && ps.maxsp > EOMJ_EXPR_MAX_STACK)
        fail(&ps, EOM_ERR_EXPRESSION, "too complex", 0);
    eomj_expr *e = NULL;
    if (!ps.status) {
        e = eomi_alloc(al, sizeof *e);
        if (e) {
            e->al = al;
            e->text = eomi_alloc(al, strlen(text) + 1);
        }
        if (!e || !e->text) {
            ps.status = EOM_ERR_NOMEM;
            snprintf(err, errsize, "out of memory compiling an expression");
        }
    }
    if (ps.status) {
        eomi_free(al, ps.ops);
        if (e)
            eomi_free(al, e->text);
        eomi_free(al, e);
        return ps.status;
    }
    strcpy(e->text, text);
    e->nparams = ps.nparams;
    e->ops = ps.ops;
    e->nops = ps.nops;
    /* A constant expression is folded to one number: it is evaluated once
     * here rather than at every build. */
    if (e->nparams == 0 && e->nops > 1) {
        e->ops[0] = (op){OP_CONST, 0, run(e->ops, e->nops, NULL)};
        e->nops = 1;
    }
    *out = e;
    return EOM_OK;
}
