/* src/base: numbers are written and read with a '.' under a decimal-comma
 * locale; the shortest form reads back exactly; sweep and grid values are
 * parsed alike for eom run and eom study; atomic files appear only when
 * complete, whether written as a stream or by name.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <dirent.h>

#include "base/file.h"
#include "base/text.h"
#include "test_util.h"

/* The process runs under de_DE.UTF-8, as a user's program may: the
 * C library's own printf then writes "0,1" (checked, so this test cannot
 * pass by running in the C locale). */
static void test_locale(void)
{
    const char *loc = setlocale(LC_ALL, "de_DE.UTF-8");
    CHECK_MSG(loc != NULL, "the de_DE.UTF-8 locale is missing (tools/install-deps.sh generates it)");
    char buf[EOMB_NUMBER_MAX];
    snprintf(buf, sizeof buf, "%.1f", 0.1);
    CHECK_MSG(strcmp(buf, "0,1") == 0, "the locale is not in force: printf wrote %s", buf);
    eomb_fmt_double(buf, sizeof buf, 31.84, 4);
    CHECK_MSG(strcmp(buf, "31.84") == 0, "%s", buf);
    eomb_snprintf(buf, sizeof buf, "%.3f", 2.5);
    CHECK_MSG(strcmp(buf, "2.500") == 0, "%s", buf);
    char *end;
    CHECK(eomb_strtod("0.25", &end) == 0.25 && *end == '\0');
    FILE *fp = tmpfile();
    CHECK(fp != NULL);
    if (fp) {
        eomb_fprintf(fp, "%g", 1.5);
        rewind(fp);
        char line[16] = "";
        CHECK(fgets(line, sizeof line, fp) && strcmp(line, "1.5") == 0);
        fclose(fp);
    }
    /* the process locale is left as it was */
    snprintf(buf, sizeof buf, "%.1f", 0.1);
    CHECK(strcmp(buf, "0,1") == 0);
    setlocale(LC_ALL, "C");
}

static void check_shortest(double x, const char *expected)
{
    char buf[EOMB_NUMBER_MAX];
    eomb_fmt_shortest(buf, sizeof buf, x);
    CHECK_MSG(strcmp(buf, expected) == 0, "%.17g gave %s, expected %s", x, buf, expected);
}

static void test_shortest(void)
{
    check_shortest(0.1, "0.1");
    check_shortest(0.6000000000000001, "0.6000000000000001");
    check_shortest(1.0 / 3.0, "0.3333333333333333");
    check_shortest(0.0, "0");
    check_shortest(-0.0, "-0");
    check_shortest(1e300, "1e+300");
    check_shortest(5e-324, "4.94065645841247e-324"); /* any 15 digits read back */
    check_shortest(-INFINITY, "-inf");
    /* every form reads back exactly, and none is longer than 17 digits */
    uint64_t s = 88172645463325252u;
    int bad = 0;
    for (int i = 0; i < 20000; i++) {
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        double x;
        memcpy(&x, &s, sizeof x);
        if (!isfinite(x))
            continue;
        char buf[EOMB_NUMBER_MAX];
        eomb_fmt_shortest(buf, sizeof buf, x);
        bad += eomb_strtod(buf, NULL) != x;
    }
    CHECK_MSG(bad == 0, "%d numbers did not read back", bad);
}

/* FIRST:STEP:LAST and lists, checked against the values written out; a
 * decimal-comma locale changes nothing (study.c read with strtod). */
static void check_values(const char *spec, int n_want, const double *want)
{
    double *v = NULL;
    int n = -1;
    int e = eomb_parse_values(spec, 1e6, &v, &n);
    CHECK_MSG(e == 0 && n == n_want, "%s: status %d, %d values", spec, e, n);
    for (int k = 0; e == 0 && k < n && k < n_want; k++)
        CHECK_MSG(v[k] == want[k], "%s: value %d is %.17g, not %.17g", spec, k, v[k], want[k]);
    free(v);
}

static void test_values(void)
{
    static const double tenths[4] = {0, 0.1, 0.2, 0.30000000000000004};
    static const double down[3] = {2, 1.5, 1};
    static const double list[3] = {1, 2.5, -3e-3};
    CHECK_MSG(setlocale(LC_ALL, "de_DE.UTF-8") != NULL, "the de_DE.UTF-8 locale is missing");
    check_values("0:0.1:0.3", 4, tenths); /* 0.3 is reached despite 3 * 0.1 > 0.3 */
    check_values("2:-0.5:1", 3, down);
    check_values("1,2.5,-3e-3", 3, list);
    static const double seven[1] = {7};
    check_values("7", 1, seven);
    static const char *const bad[] = {"1:0:2", "2:1:1", "1:2", "1,x", "1,,2", "", "0,5:1:2",
                                      "0:1e-9:1", "1:1:inf"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        double *v = NULL;
        int n = -1;
        CHECK_MSG(eomb_parse_values(bad[i], 1e6, &v, &n) == EINVAL && v == NULL,
                  "'%s' was accepted", bad[i]);
    }
    double x;
    const char *s = "12.5e1xyz";
    CHECK(eomb_parse_number(s, s + 6, &x) == 0 && x == 125);
    CHECK(eomb_parse_number(s, s + 7, &x) == -1);
    setlocale(LC_ALL, "C");
}

/* The rule itself, independently: the first of %.15g, %.16g that reads
 * back exactly (C locale), else %.17g. */
static void shortest_reference(char *out, size_t size, double x)
{
    for (int digits = 15; digits < 17; digits++) {
        snprintf(out, size, "%.*g", digits, x);
        if (strtod(out, NULL) == x)
            return;
    }
    snprintf(out, size, "%.17g", x);
}

static int differs_from_reference(double x)
{
    char got[EOMB_NUMBER_MAX], want[64];
    if (!isfinite(x) || x == 0.0)
        return 0;
    eomb_fmt_shortest(got, sizeof got, x);
    shortest_reference(want, sizeof want, x);
    if (strcmp(got, want) == 0)
        return 0;
    fprintf(stderr, "%a: %s, expected %s\n", x, got, want);
    return 1;
}

/* eomb_fmt_shortest rounds exactly where it can and applies the rule by
 * printf elsewhere: the same bytes as the rule on random bit patterns,
 * short decimals, integers, carries (9.99...), digits cut off at exactly
 * 5 and 50, subnormals, the range ends, and truncation into a short
 * buffer. */
static void test_shortest_same_bytes(void)
{
    uint64_t s = 0x9E3779B97F4A7C15u;
    int bad = 0, tried = 0;
    for (int i = 0; i < 300000; i++, tried++) {
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        double x;
        memcpy(&x, &s, sizeof x);
        bad += differs_from_reference(x);
        /* numbers of a few digits and of 15-17, at any scale */
        double scale = pow(10.0, (int)(s % 40) - 20);
        bad += differs_from_reference((double)(s % 100000) * scale);
        bad += differs_from_reference((double)(s >> 11) * scale);
        bad += differs_from_reference((double)(s % 1000003) / 7.0);
        tried += 3;
    }
    const char *edge[] = {"9.9999999999999995", "9.99999999999999999", "0.99999999999999995",
                          "1.0000000000000005", "1.00000000000000050", "1.23456789012345650",
                          "1.2345678901234565", "123456789012345650", "1.5e-5", "1e-5",
                          "0.0001", "0.00012345678901234567", "1e15", "1e16", "1e17",
                          "123456789012345678", "9007199254740993", "2.2250738585072014e-308",
                          "4.9406564584124654e-324", "1.7976931348623157e308", "0.3", "2.5",
                          "1e22", "1e23", "5e-324", "1e100", "9.5367431640625e-07"};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; i++, tried += 3) {
        double x = strtod(edge[i], NULL);
        bad += differs_from_reference(x) + differs_from_reference(-x);
        bad += differs_from_reference(nextafter(x, 2 * x));
    }
    /* 10^-41 .. 10^-14 (round-off in tables): past 128 bits, m 5^k needs 192 */
    for (int i = 0; i < 100000; i++, tried += 2) {
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        double x = (double)(s >> 11) * pow(10.0, -30 - (int)(s % 27));
        bad += differs_from_reference(x) + differs_from_reference(nextafter(x, 0));
    }
    /* powers of two: the gap below is half the gap above */
    for (int e = -140; e <= 70; e++, tried += 3) {
        double x = ldexp(1.0, e);
        bad += differs_from_reference(x) + differs_from_reference(nextafter(x, 0)) +
               differs_from_reference(3.0 * x);
    }
    /* every 17-digit neighbour of numbers whose 16th or 15th digit ends a
     * tie: the fallback and both roundings around it */
    for (int k = 0; k < 2000; k++, tried += 3) {
        char t[40];
        snprintf(t, sizeof t, "%d.%015d5", 1 + k % 9, k * 7919 % 1000000);
        double x = strtod(t, NULL);
        bad += differs_from_reference(x) + differs_from_reference(nextafter(x, 0)) +
               differs_from_reference(nextafter(x, 10));
    }
    CHECK_MSG(bad == 0, "%d of %d numbers formatted differently from the rule", bad, tried);
    char small[6];
    CHECK(eomb_fmt_shortest(small, sizeof small, 0.6000000000000001) == 18);
    CHECK(strcmp(small, "0.600") == 0);
    CHECK(eomb_fmt_shortest(NULL, 0, 1.0 / 3.0) == 18);
}

/* The base layer's printf calls: the tests link with --wrap=vsnprintf
 * (text.c's printf is vsnprintf; the test's own snprintf is not
 * counted). */
static long printf_calls;
int __real_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap);
int __wrap_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap);
int __wrap_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap)
{
    printf_calls++;
    return __real_vsnprintf(buf, size, fmt, ap);
}

/* The exact route is the one in force, also without __int128
 * (base_text_portable): numbers inside its range are formatted without a
 * single printf.  (A build where it declines passes the comparisons with
 * the rule all the same, by printf.) */
static void test_exact_route(void)
{
    char buf[EOMB_NUMBER_MAX];
    long before = printf_calls;
    eomb_fmt_shortest(buf, sizeof buf, 5e-324); /* subnormal: printf's */
    CHECK_MSG(printf_calls > before, "the printf calls are not counted");
    uint64_t s = 0x2545F4914F6CDD1Du;
    before = printf_calls;
    for (int i = 0; i < 20000; i++) {
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        /* 53 random bits at 10^-21 .. 10^5: inside the range of 6 digits
         * too (x < 10^6), and no exact ties */
        double x = ldexp((double)(s >> 11), -53) * pow(10.0, (int)(s % 26) - 20);
        eomb_fmt_shortest(buf, sizeof buf, (s & 1) ? -x : x);
        eomb_fmt_double(buf, sizeof buf, x, 6);
        eomb_fmt_double(buf, sizeof buf, x, 17);
    }
    CHECK_MSG(printf_calls == before, "%ld printf calls for 60000 numbers of the exact range",
              printf_calls - before);
}

/* eomb_fmt_double rounds exactly, without printf, where it can: the same
 * bytes as printf's %.*g for every digit count on random bit patterns,
 * numbers of a few digits at any scale, the ends of the exact range
 * (10^(p-33) and 10^p), powers of two (the gap below is half the gap
 * above) and ties of the last digit kept (which go to printf). */
static int digits_differ(double x, int digits)
{
    char got[EOMB_NUMBER_MAX], want[64];
    eomb_fmt_double(got, sizeof got, x, digits);
    snprintf(want, sizeof want, "%.*g", digits, x);
    if (strcmp(got, want) == 0)
        return 0;
    fprintf(stderr, "%a, %d digits: %s, expected %s\n", x, digits, got, want);
    return 1;
}

static void test_digits_same_bytes(void)
{
    uint64_t s = 0x2545F4914F6CDD1Du;
    int bad = 0, tried = 0;
    for (int i = 0; i < 100000; i++) {
        s ^= s << 13, s ^= s >> 7, s ^= s << 17;
        int digits = 1 + (int)(s % 17);
        double x;
        memcpy(&x, &s, sizeof x);
        double scale = pow(10.0, (int)(s % 50) - 30);
        double y[4] = {x, (double)(s % 100000) * scale, (double)(s >> 11) * scale,
                       ldexp(1.0, (int)(s % 200) - 100)};
        for (int j = 0; j < 4; j++, tried += 2)
            bad += digits_differ(y[j], digits) + digits_differ(-y[j], digits);
    }
    for (int p = 1; p <= 17; p++)
        for (int e = -40; e <= 20; e++, tried += 4) {
            double x = pow(10.0, e);
            bad += digits_differ(x, p) + digits_differ(nextafter(x, 0), p) +
                   digits_differ(nextafter(x, 2 * x), p) + digits_differ(2.5 * x, p);
        }
    CHECK_MSG(bad == 0, "%d of %d numbers formatted differently from printf", bad, tried);
    char small[4];
    CHECK(eomb_fmt_double(small, sizeof small, 3.14159, 5) == 6 && strcmp(small, "3.1") == 0);
}

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        n += e->d_name[0] != '.';
    if (d)
        closedir(d);
    return n;
}

static void test_afile(const char *top)
{
    char dir[4096], path[4200];
    snprintf(dir, sizeof dir, "%s/afile_XXXXXX", top);
    CHECK(mkdtemp(dir) != NULL);
    snprintf(path, sizeof path, "%s/out.txt", dir);

    eomb_afile f;
    CHECK(eomb_afile_open(&f, path) == 0);
    eomb_fprintf(f.fp, "%s\n", "half");
    struct stat st;
    CHECK_MSG(stat(path, &st) != 0, "the final name exists before the commit");
    CHECK(eomb_afile_commit(&f) == 0);
    CHECK(stat(path, &st) == 0 && st.st_size == 5);
    CHECK(count_entries(dir) == 1);

    /* abort: the old file stays as it was, nothing else is left */
    CHECK(eomb_afile_open(&f, path) == 0);
    fputs("replacement that is never finished\n", f.fp);
    eomb_afile_abort(&f);
    CHECK(stat(path, &st) == 0 && st.st_size == 5);
    CHECK(count_entries(dir) == 1);

    /* a write error (the descriptor is gone) fails the commit and renames nothing */
    CHECK(eomb_afile_open(&f, path) == 0);
    fputs("lost\n", f.fp);
    close(fileno(f.fp));
    CHECK(eomb_afile_commit(&f) != 0);
    CHECK(stat(path, &st) == 0 && st.st_size == 5);
    CHECK(count_entries(dir) == 1);

    /* a device or a link is never replaced by the rename */
    CHECK(eomb_afile_open(&f, "/dev/null") == EEXIST);
    CHECK(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode));
    char link[4300];
    snprintf(link, sizeof link, "%s/link", dir);
    CHECK(symlink("/dev/null", link) == 0);
    CHECK(eomb_afile_open(&f, link) == ELOOP); /* a link: refused as a link */
    CHECK(unlink(link) == 0);
    CHECK(symlink(path, link) == 0); /* also to a regular file */
    CHECK(eomb_afile_open(&f, link) == ELOOP);
    CHECK(unlink(link) == 0);
    CHECK(eomb_afile_open(&f, dir) == EISDIR);
    /* the refusals in words, the rest as strerror */
    char why[160];
    eomb_file_strerror(ELOOP, why, sizeof why);
    CHECK(strstr(why, "symbolic link") != NULL);
    eomb_file_strerror(EEXIST, why, sizeof why);
    CHECK(strstr(why, "not a regular file") != NULL);
    eomb_file_strerror(EISDIR, why, sizeof why);
    CHECK(strstr(why, "folder") != NULL);
    char plain[160];
    eomb_file_strerror(ENOENT, why, sizeof why);
    eomb_strerror(ENOENT, plain, sizeof plain);
    CHECK(why[0] && strcmp(why, plain) == 0);

    /* a folder that does not exist is an errno, not a crash */
    char missing[4300];
    snprintf(missing, sizeof missing, "%s/no/such/file", dir);
    CHECK(eomb_afile_open(&f, missing) == ENOENT);
    unlink(path);
    rmdir(dir);
}

/* By name (libmatio, HDF5): the reserved file exists, empty, under the
 * temporary name only; a library may write it by that name; commit
 * renames it over the old file, abort leaves the old one. */
static void test_tmpname(const char *top)
{
    char dir[4096], path[4200];
    snprintf(dir, sizeof dir, "%s/tmpname_XXXXXX", top);
    CHECK(mkdtemp(dir) != NULL);
    snprintf(path, sizeof path, "%s/out.h5", dir);
    struct stat st;
    eomb_tmpname t;
    CHECK(eomb_tmpname_reserve(&t, path, NULL) == 0);
    CHECK(stat(t.tmp, &st) == 0 && st.st_size == 0);
    CHECK(stat(path, &st) != 0);
    CHECK(strncmp(t.tmp, path, strlen(path)) == 0 && strstr(t.tmp, ".part-") != NULL);
    FILE *fp = fopen(t.tmp, "w"); /* as a library writing by name */
    CHECK(fp && fputs("written\n", fp) >= 0 && fclose(fp) == 0);
    CHECK(eomb_tmpname_commit(&t) == 0 && t.tmp == NULL && t.path == NULL);
    CHECK(stat(path, &st) == 0 && st.st_size == 8);
    CHECK(count_entries(dir) == 1);

    int fd = -1;
    CHECK(eomb_tmpname_reserve(&t, path, &fd) == 0 && fd >= 0);
    CHECK(write(fd, "x", 1) == 1 && close(fd) == 0);
    eomb_tmpname_abort(&t);
    CHECK(stat(path, &st) == 0 && st.st_size == 8);
    CHECK(count_entries(dir) == 1);

    /* the name was taken by another file meanwhile: the commit fails, no
     * temporary file is left, the final name is as it was */
    CHECK(eomb_tmpname_reserve(&t, path, NULL) == 0);
    CHECK(unlink(t.tmp) == 0 && mkdir(t.tmp, 0777) == 0);
    char sub[4400];
    snprintf(sub, sizeof sub, "%s/f", t.tmp);
    fp = fopen(sub, "w");
    CHECK(fp && fclose(fp) == 0);
    char tmp_copy[4400];
    snprintf(tmp_copy, sizeof tmp_copy, "%s", t.tmp);
    CHECK(eomb_tmpname_commit(&t) != 0);
    CHECK(stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size == 8);
    unlink(sub);
    rmdir(tmp_copy);
    CHECK(count_entries(dir) == 1);

    CHECK(eomb_tmpname_reserve(&t, "/dev/null", NULL) == EEXIST && t.tmp == NULL);
    CHECK(eomb_tmpname_reserve(&t, dir, NULL) == EISDIR);
    eomb_tmpname_abort(&t); /* an empty one is fine */
    unlink(path);
    rmdir(dir);
}

static void test_strerror(void)
{
    char buf[64];
    eomb_strerror(ENOENT, buf, sizeof buf);
    CHECK(strlen(buf) > 0 && strlen(buf) < sizeof buf);
    eomb_strerror(ENOENT, buf, 4);
    CHECK(strlen(buf) <= 3);
}

int main(int argc, char **argv)
{
    test_locale();
    test_shortest();
    test_values();
    test_shortest_same_bytes();
    test_digits_same_bytes();
    test_exact_route();
    test_afile(argc > 1 ? argv[1] : ".");
    test_tmpname(argc > 1 ? argv[1] : ".");
    test_strerror();
    return test_summary("base_text_file");
}
