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

/* The text of errno value err (thread-safe, always NUL-terminated). */
void eomb_strerror(int err, char *buf, size_t size);

#endif
