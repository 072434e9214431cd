/* libeom-report: text buffer, LaTeX escaping, number formats.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Every number is formatted in the C locale (base/text.h): a program that
 * set a decimal-comma locale still gets "0.1", which pgfplots and LaTeX
 * read.
 */
#include "texbuf.h"

#include "base/text.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void tb_init(texbuf *b)
{
    memset(b, 0, sizeof *b);
}

void tb_free(texbuf *b)
{
    free(b->p);
    memset(b, 0, sizeof *b);
}

static int tb_reserve(texbuf *b, size_t extra)
{
    if (b->oom)
        return -1;
    if (b->n + extra + 1 <= b->cap)
        return 0;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->n + extra + 1)
        cap *= 2;
    char *p = realloc(b->p, cap);
    if (!p) {
        b->oom = 1;
        return -1;
    }
    b->p = p;
    b->cap = cap;
    return 0;
}

void tb_putn(texbuf *b, const char *s, size_t n)
{
    if (tb_reserve(b, n))
        return;
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = '\0';
}

void tb_puts(texbuf *b, const char *s)
{
    tb_putn(b, s, strlen(s));
}

void tb_putc(texbuf *b, char c)
{
    tb_putn(b, &c, 1);
}

void tb_printf(texbuf *b, const char *fmt, ...)
{
    char small[256];
    va_list ap;
    va_start(ap, fmt);
    int n = eomb_vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->oom = 1; /* the C locale could not be had: out of memory */
        return;
    }
    if ((size_t)n < sizeof small) {
        tb_putn(b, small, (size_t)n);
        return;
    }
    if (tb_reserve(b, (size_t)n))
        return;
    va_start(ap, fmt);
    eomb_vsnprintf(b->p + b->n, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->n += (size_t)n;
}

/* ---- math: an allow-list ------------------------------------------------
 *
 * Text between a pair of '$' reaches pdflatex as TeX only when it parses
 * completely as this small grammar, which can typeset but cannot define,
 * read, write, change catcodes or loop (no \def, \input, \openout,
 * \csname, \catcode, ^^ escapes, active characters such as ~):
 *
 *   list   := item*                      (up to the closing '}' or the end)
 *   item   := ' ' | '\,' | atom primes scripts
 *   atom   := letter | digit | one of + - = ( ) [ ] , . ; : ! ? / * < > |
 *           | '{' list '}' | \GREEK | \SYMBOL | \ACCENT arg | \TEXT text
 *   primes := "'"*
 *   scripts:= at most one '_' arg and one '^' arg, in either order
 *   arg    := letter | digit | '{' list '}' | \GREEK | \SYMBOL | \TEXT text
 *   text   := ' '* (letter | digit | '{' plain '}')
 *   plain  := letters, digits, spaces and . , ; : - + = ( ) / ! ? * '
 *
 * Anything else, including unbalanced braces and groups nested deeper than
 * MATH_DEPTH, fails the whole formula, which is then escaped as text. */

#define MATH_DEPTH 16

typedef struct mscan {
    const char *s;
    size_t i, n;
} mscan;

static int is_alpha(int c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

static int is_alnum(int c)
{
    return is_alpha(c) || (c >= '0' && c <= '9');
}

static int peek(const mscan *m)
{
    return m->i < m->n ? (unsigned char)m->s[m->i] : -1;
}

/* Is the control word s[0..len) one of names (a NULL-terminated list)? */
static int word_in(const char *s, size_t len, const char *const *names)
{
    for (; *names; names++)
        if (strlen(*names) == len && memcmp(*names, s, len) == 0)
            return 1;
    return 0;
}

enum { CW_NONE, CW_SYMBOL, CW_ACCENT, CW_TEXT };

/* The kind of the control word s[0..len). */
static int control_word(const char *s, size_t len)
{
    static const char *const symbols[] = {
        "alpha", "beta", "gamma", "delta", "epsilon", "varepsilon", "zeta", "eta", "theta",
        "vartheta", "iota", "kappa", "lambda", "mu", "nu", "xi", "pi", "varpi", "rho",
        "varrho", "sigma", "varsigma", "tau", "upsilon", "phi", "varphi", "chi", "psi",
        "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi",
        "Psi", "Omega", "prime", "cdot", "times", "pm", "mp", "infty", "partial", "ell",
        "circ", NULL};
    static const char *const accents[] = {"dot", "ddot", "hat", "bar", "tilde", "vec", NULL};
    static const char *const texts[] = {"text", "mathrm", "textrm", NULL};
    if (word_in(s, len, symbols))
        return CW_SYMBOL;
    if (word_in(s, len, accents))
        return CW_ACCENT;
    if (word_in(s, len, texts))
        return CW_TEXT;
    return CW_NONE;
}

/* Reads a control word after '\' (m->i at the backslash); its kind, or
 * CW_NONE (m->i then undefined: the formula fails). */
static int read_control_word(mscan *m)
{
    size_t start = ++m->i;
    while (m->i < m->n && is_alpha((unsigned char)m->s[m->i]))
        m->i++;
    return m->i > start ? control_word(m->s + start, m->i - start) : CW_NONE;
}

static int math_list(mscan *m, int depth);
static int math_arg(mscan *m, int depth);

/* '{' list '}' at m->i. */
static int math_group(mscan *m, int depth)
{
    if (peek(m) != '{' || depth >= MATH_DEPTH)
        return 0;
    m->i++;
    if (!math_list(m, depth + 1) || peek(m) != '}')
        return 0;
    m->i++;
    return 1;
}

/* The argument of \text, \mathrm, \textrm. */
static int math_text(mscan *m)
{
    while (peek(m) == ' ')
        m->i++;
    int c = peek(m);
    if (c >= 0 && is_alnum(c)) {
        m->i++;
        return 1;
    }
    if (c != '{')
        return 0;
    for (m->i++; m->i < m->n; m->i++) {
        c = (unsigned char)m->s[m->i];
        if (c == '}') {
            m->i++;
            return 1;
        }
        if (!is_alnum(c) && !strchr(" .,;:-+=()/!?*'", c))
            return 0;
    }
    return 0;
}

/* A control word standing for one symbol: \GREEK, \SYMBOL or \TEXT text. */
static int math_word_atom(mscan *m, int depth, int allow_accent)
{
    int kind = read_control_word(m);
    if (kind == CW_SYMBOL)
        return 1;
    if (kind == CW_TEXT)
        return math_text(m);
    if (kind == CW_ACCENT && allow_accent) {
        while (peek(m) == ' ')
            m->i++;
        return math_arg(m, depth);
    }
    return 0;
}

/* The argument of '_', '^' or an accent. */
static int math_arg(mscan *m, int depth)
{
    int c = peek(m);
    if (c >= 0 && is_alnum(c)) {
        m->i++;
        return 1;
    }
    if (c == '{')
        return math_group(m, depth);
    return c == '\\' && math_word_atom(m, depth, 0);
}

static int math_item(mscan *m, int depth)
{
    int c = peek(m);
    if (c == ' ') {
        m->i++;
        return 1;
    }
    if (c == '\\' && m->i + 1 < m->n && m->s[m->i + 1] == ',') {
        m->i += 2;
        return 1;
    }
    if (c == '{') {
        if (!math_group(m, depth))
            return 0;
    } else if (c == '\\') {
        if (!math_word_atom(m, depth, 1))
            return 0;
    } else if (c >= 0 && (is_alnum(c) || strchr("+-=()[],.;:!?/*<>|", c))) {
        m->i++;
    } else {
        return 0;
    }
    while (peek(m) == '\'')
        m->i++;
    int sub = 0, sup = 0;
    for (c = peek(m); (c == '_' && !sub) || (c == '^' && !sup); c = peek(m)) {
        if (c == '_')
            sub = 1;
        else
            sup = 1;
        m->i++;
        if (!math_arg(m, depth))
            return 0;
    }
    return 1;
}

static int math_list(mscan *m, int depth)
{
    while (m->i < m->n && m->s[m->i] != '}')
        if (!math_item(m, depth))
            return 0;
    return 1;
}

/* Is s[0..n) a formula of the allow-list (and not blank)? */
static int math_ok(const char *s, size_t n)
{
    if (n == 0 || strspn(s, " ") >= n)
        return 0; /* "$ $" is no formula */
    mscan m = {s, 0, n};
    return math_list(&m, 0) && m.i == n;
}

/* Greek letters (U+0391..U+03C9) as math, for names and units in UTF-8. */
static const char *greek(unsigned cp)
{
    static const char *const lower[] = {
        "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota",
        "kappa", "lambda", "mu", "nu", "xi", "o", "pi", "rho", "varsigma", "sigma",
        "tau", "upsilon", "phi", "chi", "psi", "omega"};
    static const char *const upper[] = {
        "A", "B", "\\Gamma", "\\Delta", "E", "Z", "H", "\\Theta", "I", "K", "\\Lambda",
        "M", "N", "\\Xi", "O", "\\Pi", "P", NULL, "\\Sigma", "T", "\\Upsilon", "\\Phi",
        "X", "\\Psi", "\\Omega"};
    if (cp >= 0x3b1 && cp <= 0x3c9)
        return lower[cp - 0x3b1];
    if (cp >= 0x391 && cp <= 0x3a9)
        return upper[cp - 0x391];
    return NULL;
}

/* Decodes one UTF-8 sequence at s; returns its length (0: invalid). */
static size_t utf8_decode(const unsigned char *s, unsigned *cp)
{
    if (s[0] < 0x80) {
        *cp = s[0];
        return 1;
    }
    size_t len = s[0] >= 0xf0 && s[0] < 0xf5 ? 4 : s[0] >= 0xe0 ? 3 : s[0] >= 0xc2 ? 2 : 0;
    if (!len || (len == 3 && s[0] >= 0xf0))
        return 0;
    unsigned v = s[0] & (0x7f >> len);
    for (size_t i = 1; i < len; i++) {
        if ((s[i] & 0xc0) != 0x80)
            return 0;
        v = (v << 6) | (s[i] & 0x3f);
    }
    *cp = v;
    return len;
}

/* One non-ASCII character (UTF-8) at s as LaTeX text; returns the bytes
 * it took. */
static size_t escape_utf8(texbuf *b, const unsigned char *s)
{
    unsigned cp = 0;
    size_t len = utf8_decode(s, &cp);
    const char *g = len ? greek(cp) : NULL;
    if (!len) {
        tb_putc(b, '?');
        return 1;
    }
    if (g)
        tb_printf(b, "\\ensuremath{%s%s}", g[0] == '\\' || g[1] == '\0' ? "" : "\\", g);
    else if (cp == 0xb0)
        tb_puts(b, "\\textdegree{}");
    else if (cp == 0xb5)
        tb_puts(b, "\\ensuremath{\\mu}");
    else if (cp == 0xb2 || cp == 0xb3)
        tb_printf(b, "\\textsuperscript{%c}", cp == 0xb2 ? '2' : '3');
    else if (cp == 0xb7 || cp == 0x22c5)
        tb_puts(b, "\\ensuremath{\\cdot}");
    else if (cp == 0xd7)
        tb_puts(b, "\\ensuremath{\\times}");
    else if ((cp >= 0xc0 && cp <= 0xff && cp != 0xf7) || (cp >= 0x100 && cp <= 0x17f))
        tb_putn(b, (const char *)s, len); /* Latin letters: T1 and utf8 have them */
    else
        tb_putc(b, '?');
    return len;
}

/* One ASCII character as LaTeX text: every character that means something
 * to TeX becomes a command that prints it. */
static void escape_ascii(texbuf *b, unsigned char c)
{
    switch (c) {
    case '\\': tb_puts(b, "\\textbackslash{}"); break;
    case '{': tb_puts(b, "\\{"); break;
    case '}': tb_puts(b, "\\}"); break;
    case '$': tb_puts(b, "\\$"); break;
    case '_': tb_puts(b, "\\_"); break;
    case '%': tb_puts(b, "\\%"); break;
    case '&': tb_puts(b, "\\&"); break;
    case '#': tb_puts(b, "\\#"); break;
    case '~': tb_puts(b, "\\textasciitilde{}"); break;
    case '^': tb_puts(b, "\\textasciicircum{}"); break;
    /* these four are defined in the preamble for either font encoding */
    case '<': tb_puts(b, "\\eomlt{}"); break;
    case '>': tb_puts(b, "\\eomgt{}"); break;
    case '|': tb_puts(b, "\\eombar{}"); break;
    case '"': tb_puts(b, "\\eomquote{}"); break;
    /* a straight quote, not TeX's closing one (a rate state: "x'") */
    case '\'': tb_puts(b, "\\textquotesingle{}"); break;
    case '-': tb_puts(b, "-{}"); break; /* no -- or --- ligatures */
    default:
        tb_putc(b, c < 0x20 || c == 0x7f ? ' ' : (char)c); /* no \par, no tabs */
    }
}

/* s[0..n) as LaTeX text. */
static void escape_text(texbuf *b, const unsigned char *s, size_t n)
{
    for (size_t i = 0; i < n;)
        if (s[i] >= 0x80)
            i += escape_utf8(b, s + i);
        else
            escape_ascii(b, s[i++]);
}

void tb_escape(texbuf *b, const char *text)
{
    if (!text)
        return;
    const unsigned char *s = (const unsigned char *)text;
    size_t n = strlen(text);
    for (size_t i = 0; i < n;) {
        const unsigned char *dollar = memchr(s + i, '$', n - i);
        const unsigned char *close = dollar ? memchr(dollar + 1, '$', n - (size_t)(dollar + 1 - s)) : NULL;
        if (!close) {
            escape_text(b, s + i, n - i);
            return;
        }
        escape_text(b, s + i, (size_t)(dollar - s) - i);
        size_t len = (size_t)(close - dollar) + 1;
        if (math_ok((const char *)dollar + 1, len - 2))
            tb_putn(b, (const char *)dollar, len);
        else
            escape_text(b, dollar, len); /* the whole pair, as it was written */
        i = (size_t)(close - s) + 1;
    }
}

void tb_plain(texbuf *b, const char *text)
{
    if (!text)
        return;
    for (const char *p = text; *p; p++) {
        char c = *p;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
            strchr(" -.,:;()/+=*", c))
            tb_putc(b, c);
    }
}

int rep_format_plain(double x, int digits, char *buf, size_t size)
{
    if (digits < 1)
        digits = 1;
    if (digits > 17)
        digits = 17;
    if (isnan(x))
        return snprintf(buf, size, "nan");
    if (isinf(x))
        return snprintf(buf, size, x > 0 ? "inf" : "-inf");
    if (x == 0.0)
        x = 0.0; /* no "-0" */
    int n = eomb_fmt_double(buf, size, x, digits);
    if (size > 0 && strcmp(buf, "-0") == 0)
        n = snprintf(buf, size, "0");
    return n;
}

void tb_number(texbuf *b, double x, int digits)
{
    char s[64];
    if (isnan(x)) {
        tb_puts(b, "--");
        return;
    }
    if (isinf(x)) {
        tb_puts(b, x > 0 ? "$\\infty$" : "$-\\infty$");
        return;
    }
    rep_format_plain(x, digits, s, sizeof s);
    char *e = strchr(s, 'e');
    if (!e) {
        tb_printf(b, s[0] == '-' ? "$%s$" : "%s", s);
        return;
    }
    *e = '\0';
    int ex = atoi(e + 1);
    tb_printf(b, "$%s\\times10^{%d}$", s, ex);
}

void tb_datum(texbuf *b, double x)
{
    char s[EOMB_NUMBER_MAX];
    if (isnan(x))
        tb_puts(b, "nan");
    else if (isinf(x))
        tb_puts(b, x > 0 ? "inf" : "-inf");
    else if (eomb_fmt_double(s, sizeof s, x == 0.0 ? 0.0 : x, 10) > 0)
        tb_puts(b, s);
    else
        b->oom = 1; /* no C locale: no memory for it */
}
