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

/* The whole file as a NUL-terminated string (malloc'd), or NULL. */
#include <stdlib.h>
static inline char *test_read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s)
        s[fread(s, 1, (size_t)n, f)] = 0;
    fclose(f);
    return s;
}

#endif
