/* libeom base layer: numbers and error texts that do not depend on the
 * process's locale, and files written atomically.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Every layer that writes text (results.json, tables, report.tex, VRML,
 * the command line) formats numbers here, so that a program which has
 * called setlocale(LC_ALL, "") under a decimal-comma locale still writes
 * "0.1" and reads it back.  These files are compiled into each library
 * that uses them (libeom, libeom-report, libeom-vrml, eom) and never
 * exported.
 */
#ifndef EOM_BASE_TEXT_H
#define EOM_BASE_TEXT_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

/* The longest text eomb_fmt_* writes for one double, with its NUL. */
#define EOMB_NUMBER_MAX 32

/* vsnprintf / snprintf in the "C" locale (the decimal point is '.').
 * Returns what vsnprintf returns (the length needed), or -1 when the
 * C locale object cannot be had (out of memory). */
int eomb_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap);
int eomb_snprintf(char *buf, size_t size, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* fprintf in the "C" locale.  Returns what vfprintf returns (negative on a
 * write error, which the stream's error flag also records). */
int eomb_fprintf(FILE *fp, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* x with `digits` significant digits (%.*g).  Returns the length. */
int eomb_fmt_double(char *buf, size_t size, double x, int digits);

/* The shortest %.*g form of x (15, 16 or 17 digits) that reads back as
 * exactly x; "inf", "-inf" and "nan" for the non-finite.  Returns the
 * length; buf needs EOMB_NUMBER_MAX bytes. */
int eomb_fmt_shortest(char *buf, size_t size, double x);

/* strtod in the "C" locale. */
double eomb_strtod(const char *s, char **end);

/* The finite number that fills [s, end) exactly, in the "C" locale
 * (at most 63 characters): 0, or -1. */
int eomb_parse_number(const char *s, const char *end, double *x);

/* The values of a sweep or grid (eom run --sweep, eom study): spec is
 * FIRST:STEP:LAST, the values FIRST + k STEP (each computed from FIRST,
 * not accumulated) for k = 0 up to LAST (reached within 1e-9 of a step,
 * so that 0:0.1:0.3 ends at 0.3), STEP non-zero and towards LAST, at most
 * max_steps steps; or V1,V2,... (one value at least).  Returns 0 with
 * *values (malloc'ed, n of them), EINVAL when spec is neither, or
 * ENOMEM. */
int eomb_parse_values(const char *spec, double max_steps, double **values, int *n);

/* The length (1 to 4) of the well-formed UTF-8 character at s, of which
 * n bytes may be read; 0 when the bytes there are not one (a stray
 * continuation byte, an overlong form, a surrogate, beyond U+10FFFF, or a
 * character cut short). */
int eomb_utf8_char(const unsigned char *s, size_t n);

/* The text of errno value err (thread-safe, always NUL-terminated). */
void eomb_strerror(int err, char *buf, size_t size);

/* The same for a message's argument: returns buf.  EOMB_ERRNO_TEXT(err)
 * gives each use a buffer of its own (a compound literal, alive to the
 * end of the enclosing block), so that a message needs no array of its
 * own. */
static inline const char *eomb_errno_text(int err, char *buf, size_t size)
{
    eomb_strerror(err, buf, size);
    return buf;
}
#define EOMB_ERRNO_TEXT(err) eomb_errno_text((err), (char[128]){0}, 128)

#endif
