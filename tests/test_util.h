/* Minimal test helpers: each CHECK counts, failures print where and why;
 * a test program returns test_summary() from main.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_UTIL_H
#define EOM_TEST_UTIL_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int test_checks, test_failures;

#define CHECK(cond)                                                            \
    do {                                                                       \
        test_checks++;                                                         \
        if (!(cond)) {                                                         \
            test_failures++;                                                   \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                      \
    } while (0)

#define CHECK_MSG(cond, ...)                                                   \
    do {                                                                       \
        test_checks++;                                                         \
        if (!(cond)) {                                                         \
            test_failures++;                                                   \
            fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                      \
            fputc('\n', stderr);                                               \
        }                                                                      \
    } while (0)

/* |a - b| <= rtol * max(|a|, |b|) + atol */
#define CHECK_CLOSE(a, b, rtol, atol)                                          \
    do {                                                                       \
        double ca_ = (a), cb_ = (b);                                           \
        double sc_ = fabs(ca_) > fabs(cb_) ? fabs(ca_) : fabs(cb_);            \
        test_checks++;                                                         \
        if (!(fabs(ca_ - cb_) <= (rtol) * sc_ + (atol))) {                     \
            test_failures++;                                                   \
            fprintf(stderr, "%s:%d: CHECK_CLOSE failed: %s = %.17g, %s = %.17g\n", __FILE__, \
                    __LINE__, #a, ca_, #b, cb_);                               \
        }                                                                      \
    } while (0)

#define CHECK_STATUS(call, expected)                                           \
    do {                                                                       \
        int st_ = (call);                                                      \
        test_checks++;                                                         \
        if (st_ != (expected)) {                                               \
            test_failures++;                                                   \
            fprintf(stderr, "%s:%d: %s returned %d, expected %d\n", __FILE__, __LINE__, #call, \
                    st_, (int)(expected));                                     \
        }                                                                      \
    } while (0)

#define CHECK_CONTAINS(haystack, needle)                                       \
    do {                                                                       \
        const char *h_ = (haystack);                                           \
        test_checks++;                                                         \
        if (!h_ || !strstr(h_, (needle))) {                                    \
            test_failures++;                                                   \
            fprintf(stderr, "%s:%d: '%s' does not contain '%s'\n", __FILE__, __LINE__, \
                    h_ ? h_ : "(null)", (needle));                             \
        }                                                                      \
    } while (0)

static inline int test_summary(const char *name)
{
    printf("%s: %d checks, %d failed\n", name, test_checks, test_failures);
    return test_failures ? 1 : 0;
}

/* The whole file as a NUL-terminated string (malloc'd), its length without
 * the NUL in *len (len may be NULL); NULL when it cannot be opened or
 * memory runs out.  Read to its end, so a file that is not seekable (a
 * FIFO, /dev/stdin) reads too.  The one reader of the tests. */
#include <stdlib.h>
static inline char *test_read_file(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    size_t cap = 1 << 16, n = 0, k;
    char *p = malloc(cap + 1);
    while (p && (k = fread(p + n, 1, cap - n, fp)) > 0) {
        n += k;
        if (n == cap) {
            char *q = realloc(p, 2 * cap + 1);
            if (!q)
                free(p);
            p = q;
            cap *= 2;
        }
    }
    fclose(fp);
    if (p) {
        p[n] = '\0';
        if (len)
            *len = n;
    }
    return p;
}

static inline char *test_read_text(const char *path)
{
    return test_read_file(path, NULL);
}

#endif
