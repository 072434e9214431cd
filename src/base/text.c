/* libeom base layer: locale-independent numbers and error texts.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The "C" locale object is made once per process (pthread_once) and never
 * changed afterwards; each call switches only its own thread to it with
 * uselocale, so other threads and the process locale are untouched.
 */
#define _GNU_SOURCE /* uselocale, newlocale, strtod_l; the XSI strerror_r below */

#include "base/text.h"

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

static pthread_once_t c_locale_once = PTHREAD_ONCE_INIT;
static locale_t c_locale_obj = (locale_t)0;

static void make_c_locale(void)
{
    c_locale_obj = newlocale(LC_ALL_MASK, "C", (locale_t)0);
}

static locale_t c_locale(void)
{
    pthread_once(&c_locale_once, make_c_locale);
    return c_locale_obj;
}

int eomb_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap)
{
    locale_t c = c_locale();
    if (c == (locale_t)0) {
        if (size)
            buf[0] = '\0';
        return -1;
    }
    locale_t old = uselocale(c);
    int n = vsnprintf(buf, size, fmt, ap);
    uselocale(old);
    return n;
}

int eomb_snprintf(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = eomb_vsnprintf(buf, size, fmt, ap);
    va_end(ap);
    return n;
}

int eomb_fprintf(FILE *fp, const char *fmt, ...)
{
    locale_t c = c_locale();
    if (c == (locale_t)0)
        return -1;
    locale_t old = uselocale(c);
    va_list ap;
    va_start(ap, fmt);
    int n = vfprintf(fp, fmt, ap);
    va_end(ap);
    uselocale(old);
    return n;
}

int eomb_fmt_double(char *buf, size_t size, double x, int digits)
{
    return eomb_snprintf(buf, size, "%.*g", digits, x);
}

double eomb_strtod(const char *s, char **end)
{
    locale_t c = c_locale();
    if (c == (locale_t)0)
        return strtod(s, end); /* no memory for the locale: the best we can */
    return strtod_l(s, end, c);
}

int eomb_parse_number(const char *s, const char *end, double *x)
{
    char buf[64];
    size_t n = (size_t)(end - s);
    if (n == 0 || n >= sizeof buf)
        return -1;
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *e;
    *x = eomb_strtod(buf, &e);
    return *e == '\0' && isfinite(*x) ? 0 : -1;
}

static int range_values(const char *spec, double max_steps, double **values, int *n)
{
    const char *c1 = strchr(spec, ':'), *c2 = strchr(c1 + 1, ':');
    double first, step, last;
    if (!c2 || eomb_parse_number(spec, c1, &first) || eomb_parse_number(c1 + 1, c2, &step) ||
        eomb_parse_number(c2 + 1, c2 + 1 + strlen(c2 + 1), &last) || step == 0.0 ||
        !((last - first) / step >= 0.0) || (last - first) / step > max_steps)
        return EINVAL;
    *n = (int)floor((last - first) / step * (1.0 + 1e-12) + 1e-9) + 1;
    if (!(*values = malloc((size_t)*n * sizeof **values)))
        return ENOMEM;
    for (int k = 0; k < *n; k++)
        (*values)[k] = first + k * step;
    return 0;
}

static int list_values(const char *spec, double **values, int *n)
{
    *n = 1;
    for (const char *p = spec; *p; p++)
        *n += *p == ',';
    if (!(*values = malloc((size_t)*n * sizeof **values)))
        return ENOMEM;
    for (int k = 0; k < *n; k++) {
        const char *e = strchr(spec, ',');
        if (!e)
            e = spec + strlen(spec);
        if (eomb_parse_number(spec, e, &(*values)[k])) {
            free(*values);
            *values = NULL;
            return EINVAL;
        }
        spec = e + 1;
    }
    return 0;
}

int eomb_parse_values(const char *spec, double max_steps, double **values, int *n)
{
    *values = NULL;
    *n = 0;
    return strchr(spec, ':') ? range_values(spec, max_steps, values, n)
                             : list_values(spec, values, n);
}

/* The old way, kept for the cases the digits of one %.17g cannot decide:
 * the first of %.15g, %.16g that reads back, else %.17g. */
static int shortest_by_printf(char *buf, size_t size, double x)
{
    char tmp[EOMB_NUMBER_MAX];
    for (int digits = 15; digits < 17; digits++) {
        int n = eomb_fmt_double(tmp, sizeof tmp, x, digits);
        if (n > 0 && (size_t)n < sizeof tmp && eomb_strtod(tmp, NULL) == x)
            return eomb_snprintf(buf, size, "%s", tmp);
    }
    return eomb_fmt_double(buf, size, x, 17);
}

/* Rounds the 17 significant digits d (value 0.d17 x 10^(*e + 1)) to p
 * digits in place, as %.*g rounds x itself.  Returns 0 when the digits
 * cut off are exactly half a unit: x may lie on either side of that
 * midpoint (d is x rounded), so only printf can say. */
static int round_digits(char *d, int p, int *e)
{
    int half = 1;
    for (int i = p; i < 17; i++)
        half = half && d[i] == (i == p ? '5' : '0');
    if (half)
        return 0;
    if (d[p] >= '5') { /* above the midpoint: up, carrying */
        int i = p - 1;
        while (i >= 0 && d[i] == '9')
            d[i--] = '0';
        if (i >= 0) {
            d[i]++;
        } else {
            d[0] = '1'; /* 99..9 -> 100..0 */
            ++*e;
        }
    }
    return 1;
}

/* %.*g of the p digits d (trailing zeros dropped), exponent e, into out. */
static int format_g(char *out, int neg, const char *d, int p, int e)
{
    int last = p; /* digits kept: without trailing zeros */
    while (last > 1 && d[last - 1] == '0')
        last--;
    char *o = out;
    if (neg)
        *o++ = '-';
    if (e < -4 || e >= p) {
        *o++ = d[0];
        if (last > 1) {
            *o++ = '.';
            memcpy(o, d + 1, (size_t)(last - 1));
            o += last - 1;
        }
        int ae = e < 0 ? -e : e;
        *o++ = 'e';
        *o++ = e < 0 ? '-' : '+';
        if (ae >= 100)
            *o++ = (char)('0' + ae / 100);
        *o++ = (char)('0' + ae / 10 % 10);
        *o++ = (char)('0' + ae % 10);
    } else if (e >= 0) {
        memcpy(o, d, (size_t)e + 1);
        o += e + 1;
        if (last > e + 1) {
            *o++ = '.';
            memcpy(o, d + e + 1, (size_t)(last - e - 1));
            o += last - e - 1;
        }
    } else {
        *o++ = '0';
        *o++ = '.';
        for (int i = 0; i < -e - 1; i++)
            *o++ = '0';
        memcpy(o, d, (size_t)last);
        o += last;
    }
    *o = '\0';
    return (int)(o - out);
}

static int copy_out(char *buf, size_t size, const char *s, int n)
{
    if (size) {
        size_t k = (size_t)n < size ? (size_t)n : size - 1;
        memcpy(buf, s, k);
        buf[k] = '\0';
    }
    return n;
}

/* One %.17g gives the digits %.15g and %.16g would round from: 1 printf
 * and at most 2 reads instead of 3 printfs (a third of `eom run`'s time
 * was here).  Rounding the 17 digits again gives x's own rounding except
 * when the digits cut off are exactly 5 or 50, which go to printf
 * (tests/base/test_text_file.c compares with shortest_by_printf on 10^6
 * numbers). */
int eomb_fmt_shortest(char *buf, size_t size, double x)
{
    if (!isfinite(x))
        return eomb_snprintf(buf, size, "%s", isnan(x) ? "nan" : x > 0 ? "inf" : "-inf");
    if (x == 0.0) /* "0", and "-0" would read back as -0.0: keep its sign */
        return eomb_snprintf(buf, size, "%s", signbit(x) ? "-0" : "0");
    char e17[EOMB_NUMBER_MAX], d17[18], d[18], out[EOMB_NUMBER_MAX];
    int neg = signbit(x) != 0;
    /* finite, nonzero, C locale: always "d.dddddddddddddddde[+-]XX[X]"
     * (22 or 23 characters), so no fallback is needed to read it */
    eomb_snprintf(e17, sizeof e17, "%.16e", fabs(x));
    d17[0] = e17[0];
    memcpy(d17 + 1, e17 + 2, 16);
    d17[17] = '\0';
    int e17x = atoi(e17 + 19);
    for (int p = 15; p <= 16; p++) {
        int e = e17x;
        memcpy(d, d17, sizeof d);
        if (!round_digits(d, p, &e))
            return shortest_by_printf(buf, size, x);
        int n = format_g(out, neg, d, p, e);
        if (eomb_strtod(out, NULL) == x)
            return copy_out(buf, size, out, n);
    }
    return copy_out(buf, size, out, format_g(out, neg, d17, 17, e17x));
}

void eomb_strerror(int err, char *buf, size_t size)
{
    if (!size)
        return;
    /* glibc's GNU strerror_r may return a static string instead of filling
     * buf; both forms are thread-safe. */
    const char *s = strerror_r(err, buf, size);
    if (s != buf)
        snprintf(buf, size, "%s", s ? s : "unknown error");
}

int eomb_utf8_char(const unsigned char *s, size_t n)
{
    if (n == 0)
        return 0;
    unsigned c = s[0];
    if (c < 0x80)
        return 1;
    /* the length, and the range the second byte must lie in (RFC 3629
     * table: it excludes overlong forms, surrogates and > U+10FFFF) */
    int len;
    unsigned lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF)
        len = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        if (c == 0xE0)
            lo = 0xA0;
        else if (c == 0xED)
            hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        if (c == 0xF0)
            lo = 0x90;
        else if (c == 0xF4)
            hi = 0x8F;
    } else {
        return 0;
    }
    if (n < (size_t)len || s[1] < lo || s[1] > hi)
        return 0;
    for (int k = 2; k < len; k++)
        if (s[k] < 0x80 || s[k] > 0xBF)
            return 0;
    return len;
}
