/* libeom-report: text buffer, LaTeX escaping, number formats.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "texbuf.h"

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
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0)
        return;
    if ((size_t)n < sizeof small) {
        tb_putn(b, small, (size_t)n);
        return;
    }
    if (tb_reserve(b, (size_t)n))
        return;
    va_start(ap, fmt);
    vsnprintf(b->p + b->n, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->n += (size_t)n;
}

/* Is s[0..n) safe to pass through as LaTeX math? */
static int math_ok(const char *s, size_t n)
{
    if (n == 0 || strspn(s, " ") >= n)
        return 0; /* "$ $" is no formula */
    int depth = 0;
    size_t slashes = 0;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c < 0x20 || c >= 0x7f || c == '%' || c == '#' || c == '&')
            return 0;
        if (c == '\\') {
            slashes++;
            continue;
        }
        if (slashes % 2 == 0) {
            if (c == '{')
                depth++;
            else if (c == '}' && --depth < 0)
                return 0;
        }
        slashes = 0;
    }
    return depth == 0 && slashes % 2 == 0;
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

void tb_escape(texbuf *b, const char *text)
{
    if (!text)
        return;
    const unsigned char *s = (const unsigned char *)text;
    for (size_t i = 0; s[i];) {
        unsigned char c = s[i];
        if (c == '$') {
            const char *close = strchr((const char *)s + i + 1, '$');
            if (close && math_ok((const char *)s + i + 1, (size_t)(close - (const char *)s) - i - 1)) {
                size_t len = (size_t)(close - (const char *)s) - i + 1;
                tb_putn(b, (const char *)s + i, len);
                i += len;
            } else {
                tb_puts(b, "\\$");
                i++;
            }
            continue;
        }
        if (c >= 0x80) {
            unsigned cp = 0;
            size_t len = utf8_decode(s + i, &cp);
            const char *g = len ? greek(cp) : NULL;
            if (!len) {
                tb_putc(b, '?');
                i++;
                continue;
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
                tb_putn(b, (const char *)s + i, len); /* Latin letters: T1 and utf8 have them */
            else
                tb_putc(b, '?');
            i += len;
            continue;
        }
        switch (c) {
        case '\\': tb_puts(b, "\\textbackslash{}"); break;
        case '{': tb_puts(b, "\\{"); break;
        case '}': tb_puts(b, "\\}"); break;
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
        case '-': tb_puts(b, "-{}"); break; /* no -- or --- ligatures */
        default:
            tb_putc(b, c < 0x20 || c == 0x7f ? ' ' : (char)c);
        }
        i++;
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
    int n = snprintf(buf, size, "%.*g", digits, x);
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
    if (isnan(x))
        tb_puts(b, "nan");
    else if (isinf(x))
        tb_puts(b, x > 0 ? "inf" : "-inf");
    else
        tb_printf(b, "%.10g", x == 0.0 ? 0.0 : x);
}
