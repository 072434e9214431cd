/* libeom-report without LaTeX: escaping, number formats, arguments, files.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "eom/eom_report.h"
#include "test_util.h"

static void check_escape(const char *in, const char *out)
{
    char buf[512];
    size_t n = eom_report_escape(in, buf, sizeof buf);
    CHECK_MSG(strcmp(buf, out) == 0, "escape('%s') = '%s', expected '%s'", in, buf, out);
    CHECK(n == strlen(out));
}

static void test_escape(void)
{
    check_escape("plain", "plain");
    check_escape("a_b%c&d#e", "a\\_b\\%c\\&d\\#e");
    check_escape("{x}~^\\", "\\{x\\}\\textasciitilde{}\\textasciicircum{}\\textbackslash{}");
    check_escape("$\\phi$", "$\\phi$");
    check_escape("angle $\\phi$ (rad)", "angle $\\phi$ (rad)");
    check_escape("costs $5", "costs \\$5");
    check_escape("$}$", "\\$\\}\\$");
    check_escape("$$", "\\$\\$");
    check_escape("$a%b$", "\\$a\\%b\\$");
    check_escape("$a\\$", "\\$a\\textbackslash{}\\$");
    check_escape("$x^{2}$ and $y", "$x^{2}$ and \\$y");
    check_escape("a--b", "a-{}-{}b");
    check_escape("<|>", "\\eomlt{}\\eombar{}\\eomgt{}");
    check_escape("\xce\xb1", "\\ensuremath{\\alpha}");
    check_escape("\xc3\xa9t\xc3\xa9", "\xc3\xa9t\xc3\xa9");
    check_escape("\xe4\xb8\xad\xff", "??");
    /* the names of the example models pass through as math */
    const char *math[] = {"$\\delta_{\\text{f}}$", "$z_{\\textrm G}$", "$z_\\text{G}$",
                          "$(a+b)\\theta$", "$m_{\\delta}$", "$a_{\\text{lat}}$", "$z_2-z_0$",
                          "$\\dot x$", "$\\ddot{\\theta}'$", "$x'_1$", "$x_1^{2}$",
                          "$\\mathrm{d}x/\\mathrm{d}t$", "$\\Omega\\,\\mathrm{rad}$"};
    for (size_t i = 0; i < sizeof math / sizeof *math; i++)
        check_escape(math[i], math[i]);
    /* a formula off the allow-list is text, its '$' signs included */
    check_escape("$\\input{/etc/passwd}$", "\\$\\textbackslash{}input\\{/etc/passwd\\}\\$");
    check_escape("$\\input{a}$ and $\\phi$",
                 "\\$\\textbackslash{}input\\{a\\}\\$ and $\\phi$");
    check_escape("$x^^5c$", "\\$x\\textasciicircum{}\\textasciicircum{}5c\\$");
    check_escape("$x~y$", "\\$x\\textasciitilde{}y\\$");
    check_escape("$x_1_2$", "\\$x\\_1\\_2\\$"); /* a double subscript would stop LaTeX */
}

/* Every payload of issue 14 is escaped as text: no control word of its own
 * and no ^^ or ~ reaches the document. */
static void test_escape_payloads(void)
{
    const char *payload[] = {
        "$\\input{/etc/passwd}$",
        "$\\immediate\\openout9=results.json \\immediate\\write9{x}\\immediate\\closeout9$",
        "$\\def\\x{\\x}\\x$",
        "$\\csname input\\endcsname{/etc/passwd}$",
        "$^^5cinput{/etc/passwd}$",
        "$x^{^^5c}$",
        "$\\catcode`\\^=7 x$",
        "$\\openin1=/etc/passwd \\read1 to\\x \\x$",
        "$\\text{\\input{/etc/passwd}}$",
        "$\\mathrm{a}\\relax$",
        "$x_{\\def}$",
        "$\\dot{\\input{a}}$",
        "$\\let\\x\\input$",
        "$\\loop\\iftrue\\repeat$",
        "$~$",
        "$\\expandafter\\x$",
        "$\\\\$",
        "$\\phi}{$",
        "$\\text{a}{\\catcode$",
    };
    for (size_t i = 0; i < sizeof payload / sizeof *payload; i++) {
        char buf[1024];
        eom_report_escape(payload[i], buf, sizeof buf);
        CHECK_MSG(strncmp(buf, "\\$", 2) == 0, "escape('%s') = '%s' is not text", payload[i],
                  buf);
        const char *forbidden[] = {"\\input", "\\def", "\\csname", "\\catcode", "^^",
                                   "\\openin", "\\read", "\\openout", "\\write",
                                   "\\immediate", "\\relax", "\\let", "\\loop", "~",
                                   "\\expandafter", "\\\\"};
        for (size_t k = 0; k < sizeof forbidden / sizeof *forbidden; k++)
            CHECK_MSG(strstr(buf, forbidden[k]) == NULL, "escape('%s') = '%s' holds %s",
                      payload[i], buf, forbidden[k]);
    }
    /* groups nested deeper than the parser follows are text too */
    char deep[256] = "$x_", out[1024];
    for (int i = 0; i < 40; i++)
        strcat(deep, "{");
    strcat(deep, "y");
    for (int i = 0; i < 40; i++)
        strcat(deep, "}");
    strcat(deep, "$");
    eom_report_escape(deep, out, sizeof out);
    CHECK(strncmp(out, "\\$", 2) == 0);
}

static void test_escape_sizes(void)
{
    char small[4];
    CHECK(eom_report_escape("a_b", small, sizeof small) == 4);
    CHECK(strcmp(small, "a\\_") == 0);
}

static void test_numbers(void)
{
    char b[64];
    eom_report_format_number(-0.05, 6, b, sizeof b);
    CHECK(strcmp(b, "-0.05") == 0);
    eom_report_format_number(3.16188022, 6, b, sizeof b);
    CHECK(strcmp(b, "3.16188") == 0);
    eom_report_format_number(-0.0, 6, b, sizeof b);
    CHECK(strcmp(b, "0") == 0);
    eom_report_format_number(-1e-300 * 1e-300, 6, b, sizeof b);
    CHECK(strcmp(b, "0") == 0);
    eom_report_format_number(INFINITY, 6, b, sizeof b);
    CHECK(strcmp(b, "inf") == 0);
    eom_report_format_number(NAN, 6, b, sizeof b);
    CHECK(strcmp(b, "nan") == 0);
    CHECK(eom_report_format_number(1.0 / 3.0, 3, b, sizeof b) == 5 && strcmp(b, "0.333") == 0);
}

static void test_write(void)
{
    char err[256] = "x";
    eom_report_options o;
    eom_report_options_init(&o);
    CHECK(o.struct_size == sizeof o && o.sections == EOM_REPORT_ALL && o.digits == 6);
    eom_system *sys = NULL;
    char msg[256];
    int st = eom_json_load_file(EOM_TEST_DATA "/smd.json", 0, 0, NULL, NULL, &sys, msg, sizeof msg);
    CHECK_MSG(st == EOM_OK, "%s", msg);
    if (st)
        return;
    eom_result *res = NULL;
    eom_analysis *an = NULL;
    CHECK_STATUS(eom_linearise(sys, &res), EOM_OK);
    CHECK_STATUS(eom_analyse_result(res, NULL, &an), EOM_OK);
    /* every message reaches the per-call buffer */
    CHECK_STATUS(eom_report_write(NULL, sys, res, an, &o, err, sizeof err), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "no output folder");
    CHECK_STATUS(eom_report_write(REPORT_WORK, sys, NULL, an, &o, err, sizeof err),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "no result");
    CHECK_STATUS(eom_report_write(REPORT_WORK "/no/such/folder", sys, res, an, &o, err, sizeof err),
                 EOM_ERR_IO);
    CHECK_CONTAINS(err, "no/such/folder");
    /* truncated to errsize, NUL-terminated */
    char small[8];
    memset(small, 'x', sizeof small);
    CHECK_STATUS(eom_report_write(REPORT_WORK "/no/such/folder", sys, res, an, &o, small,
                                  sizeof small), EOM_ERR_IO);
    CHECK(strlen(small) == sizeof small - 1);
    /* a bad struct_size still has its message, naming the struct: a
     * never-initialised one (too small) and a newer one with a field this
     * library does not know set */
    eom_report_options bad = o;
    bad.struct_size = 3;
    err[0] = '\0';
    CHECK_STATUS(eom_report_write(REPORT_WORK, sys, res, an, &bad, err, sizeof err),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "eom_report_options");
    struct {
        eom_report_options o;
        double newer;
    } longer;
    memset(&longer, 0, sizeof longer);
    eom_report_options_init_size(&longer.o, sizeof longer);
    longer.newer = 1.0;
    err[0] = '\0';
    CHECK_STATUS(eom_report_write(REPORT_WORK, sys, res, an, &longer.o, err, sizeof err),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "eom_report_options");
    CHECK_STATUS(eom_report_write_sweep(REPORT_WORK, sys, NULL, &o, err, sizeof err),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "no sweep");
    /* a NULL buffer (or size 0) is fine: the status alone */
    CHECK_STATUS(eom_report_write(REPORT_WORK "/no/such/folder", sys, res, an, &o, NULL, 0),
                 EOM_ERR_IO);
    CHECK_STATUS(eom_report_write(REPORT_WORK "/no/such/folder", sys, res, an, &o, err, 0),
                 EOM_ERR_IO);
    CHECK_STATUS(eom_report_write(REPORT_WORK, sys, res, an, &bad, NULL, 0), EOM_ERR_ARGUMENT);
    /* the reserved fields (the old errbuf, errsize) are ignored */
    eom_report_options old = o;
    old.reserved_ptr = small;
    old.reserved_size = 1;

    mkdir(REPORT_WORK "/api", 0777);
    CHECK_STATUS(eom_report_write(REPORT_WORK "/api", sys, res, an, NULL, NULL, 0), EOM_OK);
    strcpy(err, "stale");
    CHECK_STATUS(eom_report_write(REPORT_WORK "/api", sys, res, an, &old, err, sizeof err),
                 EOM_OK);
    CHECK(err[0] == '\0'); /* "" on success */
    FILE *fp = fopen(REPORT_WORK "/api/report.tex", "r");
    CHECK(fp != NULL);
    if (fp) {
        char *tex = calloc(1, 1 << 20);
        size_t n = tex ? fread(tex, 1, (1 << 20) - 1, fp) : 0;
        fclose(fp);
        CHECK(n > 1000);
        if (tex) {
            CHECK_CONTAINS(tex, "\\documentclass");
            CHECK_CONTAINS(tex, "Spring Mass Damper");
            CHECK_CONTAINS(tex, "report_bode_1.dat");
            CHECK_CONTAINS(tex, "\\end{document}");
        }
        free(tex);
    }
    /* one table per input, magnitude and phase of each output (smd: 3) */
    fp = fopen(REPORT_WORK "/api/report_bode_1.dat", "r");
    CHECK(fp != NULL);
    if (fp) {
        char head[128] = "";
        CHECK(fgets(head, sizeof head, fp) != NULL);
        CHECK_CONTAINS(head, "f m1 p1 m2 p2 m3 p3");
        fclose(fp);
    }
    /* a report.tex that is a symbolic link is refused (base/file.h's
     * rule), naming the path; the link and its target stay */
    mkdir(REPORT_WORK "/link", 0777);
    fp = fopen(REPORT_WORK "/link/target.txt", "w");
    if (fp) {
        fputs("untouched\n", fp);
        fclose(fp);
    }
    unlink(REPORT_WORK "/link/report.tex");
    CHECK(symlink("target.txt", REPORT_WORK "/link/report.tex") == 0);
    o.sections = EOM_REPORT_EIGEN;
    err[0] = '\0';
    CHECK_STATUS(eom_report_write(REPORT_WORK "/link", sys, res, an, &o, err, sizeof err),
                 EOM_ERR_IO);
    CHECK_CONTAINS(err, REPORT_WORK "/link/report.tex");
    CHECK_CONTAINS(err, "symbolic link");
    struct stat lst;
    CHECK(lstat(REPORT_WORK "/link/report.tex", &lst) == 0 && S_ISLNK(lst.st_mode));
    char back[32] = "";
    fp = fopen(REPORT_WORK "/link/target.txt", "r");
    if (fp) {
        CHECK(fgets(back, sizeof back, fp) != NULL);
        fclose(fp);
    }
    CHECK(strcmp(back, "untouched\n") == 0);
    /* no system: the item tables are left out, the rest is written */
    o.sections = EOM_REPORT_ALL & ~EOM_REPORT_FREQUENCY;
    CHECK_STATUS(eom_report_write(REPORT_WORK "/api", NULL, res, an, &o, NULL, 0), EOM_OK);
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
}

int main(void)
{
    mkdir(REPORT_WORK, 0777);
    test_escape();
    test_escape_payloads();
    test_escape_sizes();
    test_numbers();
    test_write();
    return test_summary("report_api");
}
