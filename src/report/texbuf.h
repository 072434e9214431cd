/* libeom-report internals: a growing text buffer, LaTeX escaping and the
 * number formats of the report.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_REPORT_TEXBUF_H
#define EOM_REPORT_TEXBUF_H

#include <stdarg.h>
#include <stddef.h>

typedef struct texbuf {
    char *p;
    size_t n, cap;
    int oom; /* an allocation failed: further appends are dropped */
} texbuf;

void tb_init(texbuf *b);
void tb_free(texbuf *b);
void tb_putn(texbuf *b, const char *s, size_t n);
void tb_puts(texbuf *b, const char *s);
void tb_putc(texbuf *b, char c);
/* printf in the C locale ('.' decimals); libeom's own text only. */
void tb_printf(texbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Model text (names, units, group and system names, warnings) as LaTeX:
 * the one way any text that is not libeom's own reaches report.tex.
 * Escaped for text mode, except a pair $...$ whose content parses as the
 * math allow-list of texbuf.c (Greek letters, sub- and superscripts,
 * primes, accents, \text{plain}), which passes through as math; a pair
 * that does not is escaped as text, '$' signs included. */
void tb_escape(texbuf *b, const char *text);
/* text reduced to what a PDF string (bookmark, document title) takes:
 * ASCII letters, digits, spaces and -.,:;()/+=*, the rest dropped. */
void tb_plain(texbuf *b, const char *text);

/* The plain form of a number: %.*g, "inf", "-inf", "nan"; never "-0". */
int rep_format_plain(double x, int digits, char *buf, size_t size);
/* The LaTeX form: a minus sign, x\times10^{e}, \infty, a dash for NaN. */
void tb_number(texbuf *b, double x, int digits);
/* A number for a data table read by pgfplots. */
void tb_datum(texbuf *b, double x);

#endif
