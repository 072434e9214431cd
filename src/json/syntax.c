/* libeom JSON layer: the JSON checks made without cJSON (see syntax.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "json/syntax.h"

#include <string.h>

/* cJSON's nesting limit (CJSON_NESTING_LIMIT).  Upstream 1.7.15 also
 * refuses numbers of more than 63 characters; Debian's (1.7.15-1+deb12u4)
 * takes any length, and so does this check (the test compares the two). */
#define NESTING_LIMIT 1000

typedef struct scan {
    const unsigned char *p, *end; /* end: the NUL after the text */
} scan;

static void skip_space(scan *s)
{
    while (s->p < s->end && *s->p <= 32)
        s->p++;
}

static int is_hex(unsigned char c)
{
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

static unsigned hex4(const unsigned char *p)
{
    unsigned v = 0;
    for (int k = 0; k < 4; k++) {
        unsigned char c = p[k];
        v = 16 * v + (c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10);
    }
    return v;
}

/* A \u escape at s->p (the backslash), with its low surrogate when it is a
 * high one, as cJSON decodes them. */
static int unicode_escape(scan *s)
{
    if (s->end - s->p < 6 || !is_hex(s->p[2]) || !is_hex(s->p[3]) || !is_hex(s->p[4]) ||
        !is_hex(s->p[5]))
        return 0;
    unsigned code = hex4(s->p + 2);
    s->p += 6;
    if (code >= 0xDC00 && code <= 0xDFFF)
        return 0;
    if (code < 0xD800 || code > 0xDBFF)
        return 1;
    if (s->end - s->p < 6 || s->p[0] != '\\' || s->p[1] != 'u' || !is_hex(s->p[2]) ||
        !is_hex(s->p[3]) || !is_hex(s->p[4]) || !is_hex(s->p[5]))
        return 0;
    code = hex4(s->p + 2);
    s->p += 6;
    return code >= 0xDC00 && code <= 0xDFFF;
}

static int string(scan *s)
{
    s->p++; /* the opening quote */
    while (s->p < s->end && *s->p != '"') {
        if (*s->p != '\\') {
            s->p++;
            continue;
        }
        if (s->end - s->p < 2)
            return 0;
        unsigned char c = s->p[1];
        if (c == 'u') {
            if (!unicode_escape(s))
                return 0;
        } else if (strchr("bfnrt\"\\/", c) && c) {
            s->p += 2;
        } else {
            return 0;
        }
    }
    if (s->p >= s->end)
        return 0;
    s->p++; /* the closing quote */
    return 1;
}

static int digits(scan *s)
{
    const unsigned char *start = s->p;
    while (s->p < s->end && *s->p >= '0' && *s->p <= '9')
        s->p++;
    return s->p > start;
}

/* What strtod takes from the start of cJSON's number: [-] (digits [.
 * digits] | . digits) [e [+-] digits]. */
static int number(scan *s)
{
    if (*s->p == '-')
        s->p++;
    int whole = digits(s), fraction = 0;
    if (s->p < s->end && *s->p == '.') {
        s->p++;
        fraction = digits(s);
    }
    if (!whole && !fraction)
        return 0;
    if (s->p < s->end && (*s->p == 'e' || *s->p == 'E')) {
        const unsigned char *mark = s->p;
        s->p++;
        if (s->p < s->end && (*s->p == '+' || *s->p == '-'))
            s->p++;
        if (!digits(s))
            s->p = mark; /* strtod stops before the 'e' */
    }
    return 1;
}

static int literal(scan *s, const char *word)
{
    size_t n = strlen(word);
    if ((size_t)(s->end - s->p) < n || memcmp(s->p, word, n) != 0)
        return 0;
    s->p += n;
    return 1;
}

static int value(scan *s, int depth);

/* An array or object at s->p; close is ']' or '}'. */
static int container(scan *s, int depth, unsigned char close)
{
    if (depth >= NESTING_LIMIT)
        return 0;
    s->p++;
    skip_space(s);
    if (s->p < s->end && *s->p == close) {
        s->p++;
        return 1;
    }
    for (;;) {
        if (close == '}') {
            if (s->p >= s->end || *s->p != '"' || !string(s))
                return 0;
            skip_space(s);
            if (s->p >= s->end || *s->p != ':')
                return 0;
            s->p++;
        }
        if (!value(s, depth + 1))
            return 0;
        if (s->p >= s->end)
            return 0;
        if (*s->p == close) {
            s->p++;
            return 1;
        }
        if (*s->p != ',')
            return 0;
        s->p++;
        skip_space(s);
    }
}

/* White space, one value, white space. */
static int value(scan *s, int depth)
{
    skip_space(s);
    if (s->p >= s->end)
        return 0;
    int ok;
    switch (*s->p) {
    case '{': ok = container(s, depth, '}'); break;
    case '[': ok = container(s, depth, ']'); break;
    case '"': ok = string(s); break;
    case 'n': ok = literal(s, "null"); break;
    case 't': ok = literal(s, "true"); break;
    case 'f': ok = literal(s, "false"); break;
    default: ok = (*s->p == '-' || (*s->p >= '0' && *s->p <= '9')) && number(s);
    }
    skip_space(s);
    return ok;
}

int eomj_json_valid(const char *text, size_t len)
{
    scan s = {(const unsigned char *)text, (const unsigned char *)text + len};
    if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0)
        s.p += 3; /* cJSON skips a UTF-8 byte order mark */
    return value(&s, 0) && s.p == s.end;
}

/* Calls found(at, user) for each \u escape inside a string, at its
 * backslash.  Stops when found returns non-zero and returns that. */
static int each_unicode_escape(const char *text, size_t len,
                               int (*found)(const char *at, size_t left, void *user), void *user)
{
    int in_string = 0;
    for (size_t i = 0; i < len; i++) {
        char c = text[i];
        if (!in_string) {
            in_string = c == '"';
        } else if (c == '"') {
            in_string = 0;
        } else if (c == '\\' && i + 1 < len) {
            int st = text[i + 1] == 'u' ? found(text + i, len - i, user) : 0;
            if (st)
                return st;
            i++; /* the escaped character */
        }
    }
    return 0;
}

typedef struct escapes {
    const char *text;
    size_t nuls, bad;
} escapes;

static int count_escape(const char *at, size_t left, void *user)
{
    escapes *e = user;
    const unsigned char *u = (const unsigned char *)at;
    if (left < 6 || !is_hex(u[2]) || !is_hex(u[3]) || !is_hex(u[4]) || !is_hex(u[5])) {
        e->bad = (size_t)(at - e->text);
        return -1;
    }
    e->nuls += hex4(u + 2) == 0;
    return 0;
}

int eomj_scan_escapes(const char *text, size_t len, size_t *nuls, size_t *bad)
{
    escapes e = {text, 0, 0};
    int st = each_unicode_escape(text, len, count_escape, &e);
    *nuls = e.nuls;
    *bad = e.bad;
    return st;
}

static int mark_escape(const char *at, size_t left, void *user)
{
    (void)user;
    if (left >= 6 && memcmp(at, "\\u0000", 6) == 0)
        *(char *)at = (char)EOMJ_NUL_MARK;
    return 0;
}

void eomj_mark_nul_escapes(char *text, size_t len)
{
    each_unicode_escape(text, len, mark_escape, NULL);
}
