/* Unit tests of the expression compiler (src/json/expr.c, compiled into
 * this program: its functions are internal to libeom).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "eom/eom.h"
#include "test_util.h"
#include "json/expr.h"

#define PI 3.14159265358979323846

static const char *const names[] = {"a", "b", "long_name2"};
static const double values[] = {2, 3, 10};

/* Compiles with every name known and evaluates; NaN on a compile error. */
static double ev(const char *text)
{
    char err[512];
    eomj_expr *e;
    int st = eomj_expr_compile(eomi_default_allocator(), text, names, 3, 3, &e, err, sizeof err);
    if (st) {
        fprintf(stderr, "'%s': %s\n", text, err);
        return NAN;
    }
    double x = eomj_expr_eval(e, values);
    eomj_expr_free(e);
    return x;
}

#define EV(text, expected) CHECK_CLOSE(ev(text), (expected), 1e-15, 1e-300)

/* Expects a compile error with status and a message containing needle. */
static void bad_at(int line, const char *text, int status, const char *needle, int nknown)
{
    char err[512] = "";
    eomj_expr *e = (eomj_expr *)1;
    int st = eomj_expr_compile(eomi_default_allocator(), text, names, 3, nknown, &e, err, sizeof err);
    test_checks++;
    if (st != status || e != NULL || !strstr(err, needle)) {
        test_failures++;
        fprintf(stderr, "line %d: '%.60s': status %d (expected %d), message '%s' (expected '%s')\n",
                line, text, st, status, err, needle);
    }
    if (st == EOM_OK)
        eomj_expr_free(e);
}
#define BAD(text, status, needle) bad_at(__LINE__, text, status, needle, 3)

static void test_precedence(void)
{
    EV("1+2*3", 7);
    EV("(1+2)*3", 9);
    EV("a-b-1", -2); /* left-associative */
    EV("8/2/2", 2);
    EV("2^3^2", 512); /* right-associative */
    EV("-2^2", -4);   /* ^ binds tighter than unary minus */
    EV("-a^2", -4);
    EV("2^-1", 0.5);
    EV("2^-a", 0.25);
    EV("a*b^2", 18);
    EV("-a", -2);
    EV("+a", 2);
    EV("--a", 2);
    EV("2*-a", -4);
    EV("2--a", 4);
    EV("a^b", 8);
    EV("((((a))))", 2);
    EV(" 1 +\t2 ", 3);
    EV("long_name2/4", 2.5);
    EV("1 - 2 + 3", 2);
}

static void test_numbers(void)
{
    EV("1e-3", 1e-3);
    EV("1.5E+2", 150);
    EV("2e3", 2000);
    EV(".5", 0.5);
    EV("5.", 5);
    EV("0.1", 0.1); /* correctly rounded, as strtod */
    EV("pi", PI);
    EV("2*pi", 2 * PI);
}

static void test_functions(void)
{
    EV("sin(pi/2)", 1);
    EV("cos(0)", 1);
    CHECK_CLOSE(ev("tan(pi/4)"), 1, 1e-15, 0);
    EV("asin(1)", PI / 2);
    EV("acos(1)", 0);
    EV("atan(1)", PI / 4);
    EV("atan2(1, -1)", 3 * PI / 4); /* atan2(y, x) */
    EV("atan2(-a, 0)", -PI / 2);
    EV("sqrt(16)", 4);
    EV("exp(1)", exp(1));
    EV("log(exp(2))", 2);
    EV("abs(-3)", 3);
    EV("abs(a-b)", 1);
    EV("sqrt(a*a+b*b)", sqrt(13));
    EV("1.1-0.8*sin(pi/10)", 1.1 - 0.8 * sin(PI / 10));
    EV("sin (0)", 0);             /* space before ( */
    CHECK(isnan(ev("sqrt(-1)"))); /* compiles; the loader refuses the value */
    CHECK(isinf(ev("1/0")));
}

static void test_errors(void)
{
    BAD("", EOM_ERR_EXPRESSION, "empty expression");
    BAD("   ", EOM_ERR_EXPRESSION, "empty expression");
    BAD("1+", EOM_ERR_EXPRESSION, "unexpected end at character 3 of expression '1+'");
    BAD("1+*2", EOM_ERR_EXPRESSION, "at character 3");
    BAD("(1", EOM_ERR_EXPRESSION, "expected ')'");
    BAD("1)", EOM_ERR_EXPRESSION, "unbalanced ')'");
    BAD("1 2", EOM_ERR_EXPRESSION, "unexpected text at character 3");
    BAD("a b", EOM_ERR_EXPRESSION, "unexpected text");
    BAD("2a", EOM_ERR_EXPRESSION, "unexpected text");
    BAD("1..2", EOM_ERR_EXPRESSION, "unexpected text");
    BAD(".", EOM_ERR_EXPRESSION, "malformed number");
    BAD("1e", EOM_ERR_EXPRESSION, "malformed exponent");
    BAD("1e+", EOM_ERR_EXPRESSION, "malformed exponent");
    BAD("#", EOM_ERR_EXPRESSION, "expected a number, a name or '('");
    BAD("x", EOM_ERR_UNKNOWN_PARAMETER, "unknown name 'x' in expression 'x'");
    BAD("2*rake", EOM_ERR_UNKNOWN_PARAMETER, "unknown name 'rake'");
    BAD("foo(1)", EOM_ERR_EXPRESSION, "unknown function 'foo'");
    BAD("sin(1, 2)", EOM_ERR_EXPRESSION, "function 'sin' takes 1 argument, not 2");
    BAD("atan2(1)", EOM_ERR_EXPRESSION, "function 'atan2' takes 2 arguments, not 1");
    BAD("sin()", EOM_ERR_EXPRESSION, "");
    BAD("sin", EOM_ERR_EXPRESSION, "function 'sin' used without arguments");
    BAD("a(2)", EOM_ERR_EXPRESSION, "'a' is a parameter, not a function");
    BAD("sin(1", EOM_ERR_EXPRESSION, "expected ',' or ')'");
    BAD("inf", EOM_ERR_UNKNOWN_PARAMETER, "'inf'");
    BAD("nan", EOM_ERR_UNKNOWN_PARAMETER, "'nan'");
    BAD("0x10", EOM_ERR_EXPRESSION, "unexpected text");
    bad_at(__LINE__, "b+1", EOM_ERR_UNKNOWN_PARAMETER, "parameter 'b' used before it is defined",
           1);
}

static char *repeat(const char *head, const char *unit, int n, const char *tail)
{
    size_t hu = strlen(head), uu = strlen(unit), tu = strlen(tail);
    char *s = malloc(hu + (size_t)n * uu + tu + 1), *p = s;
    memcpy(p, head, hu);
    p += hu;
    for (int i = 0; i < n; i++, p += uu)
        memcpy(p, unit, uu);
    memcpy(p, tail, tu + 1);
    return s;
}

/* Deep or long input is refused with a message, not a crash. */
static void test_limits(void)
{
    char *s, *t;
    /* 150 nested parentheses are fine. */
    char *open = repeat("", "(", 150, "1");
    s = repeat(open, ")", 150, "");
    EV(s, 1);
    free(open);
    free(s);
    open = repeat("", "(", 250, "1");
    s = repeat(open, ")", 250, "");
    BAD(s, EOM_ERR_EXPRESSION, "nested more than 200 levels deep");
    free(open);
    free(s);
    s = repeat("", "-", 300, "1");
    BAD(s, EOM_ERR_EXPRESSION, "nested more than 200 levels deep");
    free(s);
    s = repeat("", "2^", 300, "1");
    BAD(s, EOM_ERR_EXPRESSION, "nested more than 200 levels deep");
    free(s);
    s = repeat("", "sin(", 300, "0");
    t = repeat(s, ")", 300, "");
    BAD(t, EOM_ERR_EXPRESSION, "nested");
    free(s);
    free(t);
    /* Long flat sums are fine up to the length limit, and refused beyond. */
    s = repeat("1", "+1", (EOMJ_EXPR_MAX_LENGTH - 1) / 2, "");
    CHECK(strlen(s) <= EOMJ_EXPR_MAX_LENGTH);
    EV(s, (EOMJ_EXPR_MAX_LENGTH - 1) / 2 + 1);
    free(s);
    s = repeat("1", "+1", EOMJ_EXPR_MAX_LENGTH, "");
    BAD(s, EOM_ERR_EXPRESSION, "characters");
    free(s);
    /* Right-nested sums within the depth bound need a deep stack: allowed. */
    open = repeat("", "1+(", 190, "1");
    s = repeat(open, ")", 190, "");
    EV(s, 191);
    free(open);
    free(s);
}

static void test_compiled_form(void)
{
    char err[256];
    eomj_expr *e;
    CHECK_STATUS(eomj_expr_compile(eomi_default_allocator(), "2*pi+sin(0)", names, 3, 3, &e, err, sizeof err), EOM_OK);
    CHECK(eomj_expr_is_constant(e));
    CHECK(strcmp(eomj_expr_text(e), "2*pi+sin(0)") == 0);
    CHECK_CLOSE(eomj_expr_eval(e, NULL), 2 * PI, 1e-15, 0); /* folded: needs no values */
    eomj_expr_free(e);
    CHECK_STATUS(eomj_expr_compile(eomi_default_allocator(), "a*b", names, 3, 3, &e, err, sizeof err), EOM_OK);
    CHECK(!eomj_expr_is_constant(e));
    double v[3] = {2, 3, 0};
    CHECK(eomj_expr_eval(e, v) == 6);
    v[1] = 5; /* evaluated again without parsing: follows the values */
    CHECK(eomj_expr_eval(e, v) == 10);
    eomj_expr_free(e);
    eomj_expr_free(NULL);
    /* A long text is quoted in part only. */
    char *s = malloc(400);
    memset(s, 'z', 399);
    s[399] = '\0';
    CHECK_STATUS(eomj_expr_compile(eomi_default_allocator(), s, names, 3, 3, &e, err, sizeof err), EOM_ERR_UNKNOWN_PARAMETER);
    CHECK(strlen(err) < 250);
    free(s);
}

int main(void)
{
    test_precedence();
    test_numbers();
    test_functions();
    test_errors();
    test_limits();
    test_compiled_form();
    return test_summary("json_expr");
}
