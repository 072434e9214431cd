/* libeom base layer: locale-independent numbers and error texts.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The "C" locale object is made once per process (pthread_once) and never
 * changed afterwards; each call switches only its own thread to it with
 * uselocale, so other threads and the process locale are untouched.
 */
#define _GNU_SOURCE /* uselocale, newlocale, strtod_l; the XSI strerror_r below */

#include "base/text.h"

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

int eomb_fmt_shortest(char *buf, size_t size, double x)
{
    if (!isfinite(x))
        return eomb_snprintf(buf, size, "%s", isnan(x) ? "nan" : x > 0 ? "inf" : "-inf");
    if (x == 0.0) /* "0", and "-0" would read back as -0.0: keep its sign */
        return eomb_snprintf(buf, size, "%s", signbit(x) ? "-0" : "0");
    char tmp[EOMB_NUMBER_MAX];
    for (int digits = 15; digits < 17; digits++) {
        int n = eomb_fmt_double(tmp, sizeof tmp, x, digits);
        if (n > 0 && (size_t)n < sizeof tmp && eomb_strtod(tmp, NULL) == x)
            return eomb_snprintf(buf, size, "%s", tmp);
    }
    return eomb_fmt_double(buf, size, x, 17);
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
