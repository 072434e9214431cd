/* Helpers of the report tests: compile a report with pdflatex, extract its
 * text with pdftotext, render a page with pdftoppm and count its pixels.
 * These programs are the test harness; the library never runs them.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_REPORT_TEST_UTIL_H
#define EOM_REPORT_TEST_UTIL_H

#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "eom/eom_report.h"
#include "test_util.h"

#define REPORT_SKIP 77

static inline int have_program(const char *name)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", name);
    int rc = system(cmd);
    return rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
}

/* 0 when pdflatex, pdftotext and pdftoppm are all there; prints why not. */
static inline int report_tools_missing(void)
{
    const char *tools[] = {"pdflatex", "pdftotext", "pdftoppm"};
    for (int i = 0; i < 3; i++)
        if (!have_program(tools[i])) {
            printf("SKIP: %s is not on the PATH (install texlive-latex-base, "
                   "texlive-latex-recommended, texlive-pictures and poppler-utils)\n",
                   tools[i]);
            return 1;
        }
    return 0;
}

static inline int run(const char *cmd)
{
    int rc = system(cmd);
    return rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* A fresh folder (files of an earlier run are overwritten, not removed). */
static inline void make_dir(const char *dir)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    run(cmd);
}

/* Compiles dir/report.tex once; on failure prints the first "! " line of the
 * log.  Returns 0 on success. */
static inline int compile_report(const char *dir)
{
    char cmd[4400];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && pdflatex -interaction=nonstopmode -halt-on-error report.tex "
             ">pdflatex.out 2>&1 </dev/null", dir);
    int rc = run(cmd);
    char path[4200];
    snprintf(path, sizeof path, "%s/report.log", dir);
    char *log = test_read_file(path, NULL);
    if (rc != 0) {
        const char *e = log ? strstr(log, "\n! ") : NULL;
        if (e) {
            const char *end = strchr(e + 1, '\n');
            const char *end2 = end ? strchr(end + 1, '\n') : NULL;
            fprintf(stderr, "pdflatex failed in %s: %.*s\n", dir,
                    (int)((end2 ? end2 : e + strlen(e)) - e - 1), e + 1);
        } else {
            fprintf(stderr, "pdflatex failed in %s (exit %d)\n", dir, rc);
        }
    }
    free(log);
    return rc;
}

/* The text of dir/report.pdf (pages separated by \f), with the minus sign
 * U+2212 turned into '-', or NULL. */
static inline char *report_text(const char *dir)
{
    char cmd[4400], path[4200];
    snprintf(cmd, sizeof cmd, "cd '%s' && pdftotext -enc UTF-8 report.pdf report.txt", dir);
    if (run(cmd) != 0)
        return NULL;
    snprintf(path, sizeof path, "%s/report.txt", dir);
    char *t = test_read_file(path, NULL);
    if (!t)
        return NULL;
    char *w = t;
    for (char *p = t; *p;) {
        if ((unsigned char)p[0] == 0xe2 && (unsigned char)p[1] == 0x88 &&
            (unsigned char)p[2] == 0x92) {
            *w++ = '-';
            p += 3;
        } else {
            *w++ = *p++;
        }
    }
    *w = '\0';
    return t;
}

/* 1-based page of text that contains needle, or 0. */
static inline int page_with(const char *text, const char *needle)
{
    const char *hit = strstr(text, needle);
    if (!hit)
        return 0;
    int page = 1;
    for (const char *p = text; p < hit; p++)
        page += *p == '\f';
    return page;
}

/* Does the page of text that holds anchor (its first occurrence after
 * from, a needle earlier in the text, or the start) also hold needle? */
static inline int page_has(const char *text, const char *from, const char *anchor,
                           const char *needle)
{
    const char *start = from ? strstr(text, from) : text;
    const char *hit = start ? strstr(start, anchor) : NULL;
    if (!hit)
        return 0;
    const char *a = hit, *b = hit;
    while (a > text && a[-1] != '\f')
        a--;
    while (*b && *b != '\f')
        b++;
    size_t n = (size_t)(b - a), k = strlen(needle);
    for (size_t i = 0; i + k <= n; i++)
        if (memcmp(a + i, needle, k) == 0)
            return 1;
    return 0;
}

/* Renders page of dir/report.pdf at 50 dpi to a PPM and counts its pixels:
 * *dark (not near-white) and *blue (the plot colour of the curves).
 * Returns 0 on success. */
static inline int page_pixels(const char *dir, int page, long *dark, long *blue)
{
    char cmd[4400], path[4200];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && pdftoppm -r 50 -f %d -l %d -singlefile report.pdf page", dir, page,
             page);
    if (run(cmd) != 0)
        return -1;
    snprintf(path, sizeof path, "%s/page.ppm", dir);
    size_t n = 0;
    char *img = test_read_file(path, &n);
    if (!img)
        return -1;
    /* P6 header: magic, width, height, maxval, each after whitespace */
    int w = 0, h = 0, maxv = 0, off = 0;
    if (sscanf(img, "P6 %d %d %d%n", &w, &h, &maxv, &off) != 3 || maxv != 255 ||
        (size_t)off + 1 + (size_t)w * h * 3 > n) {
        free(img);
        return -1;
    }
    const unsigned char *px = (const unsigned char *)img + off + 1;
    *dark = *blue = 0;
    for (long i = 0; i < (long)w * h; i++) {
        int rr = px[3 * i], gg = px[3 * i + 1], bb = px[3 * i + 2];
        if (rr < 200 || gg < 200 || bb < 200)
            (*dark)++;
        if (bb > rr + 40 && bb > 100)
            (*blue)++;
    }
    free(img);
    return 0;
}

/* Does text contain the plain form of x (as the tables print it)? */
static inline int has_number(const char *text, double x, int digits)
{
    char s[64];
    eom_report_format_number(x, digits, s, sizeof s);
    return strstr(text, s) != NULL;
}

/* A system, its linearisation and its analysis (default options). */
typedef struct point {
    eom_system *sys;
    eom_result *res;
    eom_analysis *an;
} point;

static inline int analyse(eom_system *sys, point *p)
{
    p->sys = sys;
    p->res = NULL;
    p->an = NULL;
    int st = eom_linearise(sys, &p->res);
    CHECK_MSG(st == EOM_OK, "linearise: %s", eom_errmsg(sys));
    if (st)
        return st;
    st = eom_analyse_result(p->res, NULL, &p->an);
    CHECK_STATUS(st, EOM_OK);
    return st;
}

static inline void point_free(point *p)
{
    eom_analysis_free(p->an);
    eom_result_free(p->res);
    eom_system_free(p->sys);
}

static inline int load_point(const char *file, const char *param, double value, point *p)
{
    *p = (point){0}; /* point_free is safe on a point that failed to load */
    const char *names[1] = {param};
    char err[512] = "";
    eom_system *sys = NULL;
    int st = eom_json_load_file(file, 0, param ? 1 : 0, names, &value, &sys, err, sizeof err);
    CHECK_MSG(st == EOM_OK, "%s: %s", file, err);
    if (st)
        return st;
    return analyse(sys, p);
}

#endif
