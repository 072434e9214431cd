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
#include <stdint.h>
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

static int printf_digits(char *buf, size_t size, double x, int digits)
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

/* The rule itself, for the numbers exact_shortest cannot decide: the
 * first of %.15g, %.16g that reads back, else %.17g. */
static int shortest_by_printf(char *buf, size_t size, double x)
{
    char tmp[EOMB_NUMBER_MAX];
    for (int digits = 15; digits < 17; digits++) {
        int n = printf_digits(tmp, sizeof tmp, x, digits);
        if (n > 0 && (size_t)n < sizeof tmp && eomb_strtod(tmp, NULL) == x)
            return eomb_snprintf(buf, size, "%s", tmp);
    }
    return printf_digits(buf, size, x, 17);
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

/* ---- exact decimal rounding without printf --------------------------------
 *
 * A normal double is x = m 2^e2 (m < 2^53), so x 10^k = m 5^k 2^(e2 + k)
 * is, for 0 <= k <= 54, an integer (m 5^k < 2^179) divided by a power of
 * two: its integer part and remainder are exact in 192-bit arithmetic.
 * That rounds x to p digits exactly as printf does (the correctly rounded
 * decimal), and tells exactly whether those digits read back as x (the
 * distance to x against half the gap to x's neighbours, which is what a
 * correctly rounding strtod decides), so most numbers need neither printf
 * nor strtod (they were most of `eom run`'s time).  An exact tie between
 * two p-digit decimals, and x outside 10^(p-55) <= x < 10^p, go to
 * printf: the callers fall back whenever exact_round says no.  The
 * 192-bit numbers are three 64-bit limbs (wide). */

/* a b = *hi 2^64 + the value returned: the one operation wider than 64
 * bits.  Compilers with __int128 (64-bit targets) do it in one
 * instruction; elsewhere (32-bit targets) it is made of four 32 x 32-bit
 * products, the same number exactly, so both give the same text
 * (tests/base: base_text_portable builds this file without __int128). */
static uint64_t mul64(uint64_t a, uint64_t b, uint64_t *hi)
{
#ifdef __SIZEOF_INT128__
    __extension__ typedef unsigned __int128 u128; /* not ISO C: said so */
    u128 p = (u128)a * b;
    *hi = (uint64_t)(p >> 64);
    return (uint64_t)p;
#else
    const uint64_t low32 = 0xffffffffu;
    uint64_t a0 = a & low32, a1 = a >> 32, b0 = b & low32, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0;
    uint64_t mid = (p00 >> 32) + (p01 & low32) + (p10 & low32); /* < 2^34 */
    *hi = a1 * b1 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    return mid << 32 | (p00 & low32);
#endif
}

/* w[0] + w[1] 2^64 + w[2] 2^128 */
typedef struct wide {
    uint64_t w[3];
} wide;

/* x = m 2^e2, and the rounding of x 10^k to an integer. */
typedef struct exact_round {
    uint64_t m;
    int e2;
    int k, s;      /* x 10^k = N / 2^s */
    wide rem;      /* N mod 2^s */
    uint64_t d;    /* x 10^k rounded to nearest: p digits, or 10^p after a carry */
    int up;        /* d = floor + 1 */
} exact_round;

static const uint64_t pow5_u64[28] = {
    1u, 5u, 25u, 125u, 625u, 3125u, 15625u, 78125u, 390625u, 1953125u, 9765625u, 48828125u,
    244140625u, 1220703125u, 6103515625u, 30517578125u, 152587890625u, 762939453125u,
    3814697265625u, 19073486328125u, 95367431640625u, 476837158203125u, 2384185791015625u,
    11920928955078125u, 59604644775390625u, 298023223876953125u, 1490116119384765625u,
    7450580596923828125u};

/* 5^k, 0 <= k <= 54 (below 2^126): 5^27 is the last power below 2^64 */
static wide pow5(int k)
{
    wide w = {{0, 0, 0}};
    if (k <= 27)
        w.w[0] = pow5_u64[k];
    else
        w.w[0] = mul64(pow5_u64[27], pow5_u64[k - 27], &w.w[1]);
    return w;
}

/* m 5^k (m < 2^53, k <= 54: below 2^179) as (m 5^(k-b)) 5^b, each
 * factor below 2^64 */
static wide times_pow5(uint64_t m, int k)
{
    int b = k > 27 ? k - 27 : 0;
    wide w = {{0, 0, 0}};
    w.w[0] = mul64(m, pow5_u64[k - b], &w.w[1]); /* below 2^117 */
    if (b) {
        uint64_t carry, top, low = mul64(w.w[1], pow5_u64[b], &top);
        w.w[0] = mul64(w.w[0], pow5_u64[b], &carry);
        w.w[1] = low + carry;
        w.w[2] = top + (w.w[1] < low); /* top <= 2^64 - 2: no overflow */
    }
    return w;
}

/* 2^s, 0 <= s < 192 */
static wide power_of_two(int s)
{
    uint64_t one = UINT64_C(1) << (s % 64);
    wide h = {{s < 64 ? one : 0, s >= 64 && s < 128 ? one : 0, s >= 128 ? one : 0}};
    return h;
}

static int wide_is_zero(wide a)
{
    return (a.w[0] | a.w[1] | a.w[2]) == 0;
}

static int wide_cmp(wide a, wide b)
{
    for (int i = 2; i >= 0; i--)
        if (a.w[i] != b.w[i])
            return a.w[i] < b.w[i] ? -1 : 1;
    return 0;
}

/* a - b, a >= b */
static wide wide_sub(wide a, wide b)
{
    wide d;
    uint64_t borrow = 0;
    for (int i = 0; i < 3; i++) {
        d.w[i] = a.w[i] - b.w[i] - borrow;
        borrow = a.w[i] < b.w[i] || (a.w[i] == b.w[i] && borrow);
    }
    return d;
}

/* n mod 2^s and floor(n / 2^s) (0 < s < 192); 0 when the quotient has
 * 64 bits or more.  By the limb s falls in (constant indices keep the
 * limbs in registers). */
static int split_at(wide n, int s, wide *rem, uint64_t *q)
{
    int bit = s % 64;
    uint64_t low = (UINT64_C(1) << bit) - 1; /* the bits below s in its limb */
    wide r = n;
    if (s >= 128) {
        *q = n.w[2] >> bit;
        r.w[2] &= low;
    } else if (s >= 64) {
        if (n.w[2] >> bit)
            return 0;
        *q = n.w[1] >> bit | (bit ? n.w[2] << (64 - bit) : 0);
        r.w[1] &= low;
        r.w[2] = 0;
    } else {
        if (n.w[2] || n.w[1] >> bit) /* 0 < bit = s < 64 */
            return 0;
        *q = n.w[0] >> bit | n.w[1] << (64 - bit);
        r.w[0] &= low;
        r.w[1] = r.w[2] = 0;
    }
    *rem = r;
    return 1;
}

static const uint64_t pow10_u64[19] = {
    1u, 10u, 100u, 1000u, 10000u, 100000u, 1000000u, 10000000u, 100000000u,
    1000000000u, 10000000000u, 100000000000u, 1000000000000u, 10000000000000u,
    100000000000000u, 1000000000000000u, 10000000000000000u, 100000000000000000u,
    1000000000000000000u};

/* floor(x 10^k) and the remainder into r; 0 when out of the exact range. */
static int scaled_floor(exact_round *r, int k, uint64_t *q)
{
    if (k < 0 || k > 54)
        return 0;
    wide n = times_pow5(r->m, k);
    int t = r->e2 + k;
    if (t >= 0) {
        /* x 10^k >= m >= 2^52: only small k and t give fewer than 19
         * digits; and the shift must not overflow 64 bits */
        if (t > 10 || n.w[1] || n.w[2] || (t && n.w[0] >> (64 - t)))
            return 0;
        *q = n.w[0] << t;
        r->s = 0;
        r->rem = (wide){{0, 0, 0}};
    } else {
        if (-t >= 192 || !split_at(n, -t, &r->rem, q))
            return 0;
        r->s = -t;
    }
    if (*q >= pow10_u64[18])
        return 0;
    r->k = k;
    return 1;
}

/* rem (< 2^s, 0 < s < 192) against half a unit, 2^(s-1): -1, 0 or 1,
 * as wide_cmp(*rem, power_of_two(s - 1)) says it.  The limb that holds
 * bit s - 1 decides, or when it equals that bit alone, the limbs below.
 * Measured (callgrind, eom run --time-response, x86-64 gcc 12 -O3):
 * the one-liner made round_exact 7% more instructions (bicycle 1.64 M
 * -> 1.75 M, full_car 2.38 M -> 2.54 M). */
static int against_half(const wide *rem, int s)
{
    int limb = (s - 1) / 64;
    uint64_t half = UINT64_C(1) << ((s - 1) % 64);
    uint64_t top = limb == 0 ? rem->w[0] : limb == 1 ? rem->w[1] : rem->w[2];
    if (top != half)
        return top < half ? -1 : 1;
    return ((limb > 0 ? rem->w[0] : 0) | (limb > 1 ? rem->w[1] : 0)) != 0;
}

/* x (> 0, finite) rounded to p (1 to 17) significant digits: r->d, with
 * the decimal exponent of x rounded in *e.  0: printf must decide. */
static int round_exact(exact_round *r, double x, int p, int *e)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    int be = (int)(bits >> 52 & 0x7ff);
    if (be == 0 || be == 0x7ff)
        return 0; /* subnormal (far out of range anyway), inf, nan */
    r->m = (bits & ((UINT64_C(1) << 52) - 1)) | UINT64_C(1) << 52;
    r->e2 = be - 1075;
    /* floor(log10 x) is E0 or E0 + 1 (x lies in [2^(e2+52), 2^(e2+53))) */
    int E = (int)floor((r->e2 + 52) * 0.30102999566398120);
    uint64_t q;
    if (!scaled_floor(r, p - 1 - E, &q))
        return 0;
    if (q >= pow10_u64[p]) {
        E++;
        if (!scaled_floor(r, p - 1 - E, &q))
            return 0;
    }
    r->up = 0;
    if (r->s > 0) {
        int c = against_half(&r->rem, r->s);
        if (c == 0)
            return 0; /* a tie: printf's rounding mode decides */
        r->up = c > 0;
    }
    r->d = q + (uint64_t)r->up;
    *e = E;
    return 1;
}

/* Does the decimal r->d / 10^k read back as x?  Its distance to x against
 * half the gap to the neighbour on its side (the gap below a power of two
 * is half the one above), in units of 2^-s of x 10^k.  The gap is odd
 * there and twice the distance even, so no decimal lies exactly halfway
 * (where strtod would round half to even). */
static int reads_back(const exact_round *r)
{
    if (r->s == 0 || (wide_is_zero(r->rem) && !r->up))
        return 1; /* the decimal is x itself */
    wide dist = r->up ? wide_sub(power_of_two(r->s), r->rem) : r->rem;
    wide gap = pow5(r->k); /* 2^e2 10^k = 5^k 2^(e2 + k), and e2 + k = -s */
    if (dist.w[2] || dist.w[1] >> 62)
        return 0; /* twice the distance >= 2^127 > 5^54 */
    /* twice (four times below a power of two) the distance: < 2^128 */
    int times = !r->up && r->m == UINT64_C(1) << 52 ? 2 : 1;
    wide twice = {{dist.w[0] << times, dist.w[1] << times | dist.w[0] >> (64 - times), 0}};
    return wide_cmp(twice, gap) < 0;
}

/* %.*g of sign, the p digits of d and exponent e (d = 10^p: a carry). */
static int format_rounded(char *out, int neg, uint64_t d, int p, int e)
{
    char dig[18];
    if (d == pow10_u64[p]) {
        d = pow10_u64[p - 1];
        e++;
    }
    for (int i = p - 1; i >= 0; i--) {
        dig[i] = (char)('0' + d % 10);
        d /= 10;
    }
    return format_g(out, neg, dig, p, e);
}

/* %.*g of x with p (1 to 17) digits, exactly; -1: printf must. */
static int exact_digits(char *out, double x, int p)
{
    exact_round r;
    int e;
    if (!round_exact(&r, fabs(x), p, &e))
        return -1;
    return format_rounded(out, signbit(x) != 0, r.d, p, e);
}

/* The first of 15, 16, 17 digits that reads back, exactly; -1: printf
 * must. */
static int exact_shortest(char *out, double x)
{
    for (int p = 15; p <= 17; p++) {
        exact_round r;
        int e;
        if (!round_exact(&r, fabs(x), p, &e))
            return -1;
        if (p == 17 || reads_back(&r))
            return format_rounded(out, signbit(x) != 0, r.d, p, e);
    }
    return -1;
}

int eomb_fmt_double(char *buf, size_t size, double x, int digits)
{
    char out[EOMB_NUMBER_MAX];
    int n = -1;
    if (digits >= 1 && digits <= 17 && isfinite(x) && x != 0.0)
        n = exact_digits(out, x, digits);
    return n >= 0 ? copy_out(buf, size, out, n) : printf_digits(buf, size, x, digits);
}

/* Exact integer rounding (exact_shortest) for most numbers; the rest
 * (exact ties, subnormals, |x| outside 10^(p-55) <= |x| < 10^p) by the
 * rule itself, shortest_by_printf (tests/base/test_text_file.c compares
 * with the rule by printf on 1.4 10^6 numbers, with and without
 * __int128: mul64). */
int eomb_fmt_shortest(char *buf, size_t size, double x)
{
    const char *word = NULL; /* copied, not printed: zeros fill the tables */
    if (!isfinite(x))
        word = isnan(x) ? "nan" : x > 0 ? "inf" : "-inf";
    else if (x == 0.0) /* "0", and "-0" would read back as -0.0: keep its sign */
        word = signbit(x) ? "-0" : "0";
    if (word)
        return copy_out(buf, size, word, (int)strlen(word));
    char out[EOMB_NUMBER_MAX];
    int n = exact_shortest(out, x);
    return n >= 0 ? copy_out(buf, size, out, n) : shortest_by_printf(buf, size, x);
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
