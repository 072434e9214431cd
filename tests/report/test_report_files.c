/* libeom-report without LaTeX: what issue 14 asks of its files.
 * - an analysis of another result is EOM_ERR_ARGUMENT (it was read past
 *   the end of its arrays: run under ASan);
 * - the files are byte-identical under de_DE.UTF-8 and under C (the
 *   locale is checked to be in force, so the test cannot pass vacuously);
 * - a write that fails (a file size limit: EFBIG, whoever runs the test)
 *   is EOM_ERR_IO naming the path and the reason, and leaves neither
 *   report.tex nor a temporary file.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "report_util.h"

#include <dirent.h>
#include <locale.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

static int write_report(const char *dir, const point *p, const eom_analysis *an, char *err,
                        size_t errsize)
{
    eom_report_options o;
    eom_report_options_init(&o);
    o.date = "1 January 2026";
    mkdir(dir, 0777);
    return eom_report_write(dir, p->sys, p->res, an, &o, err, errsize);
}

/* The smd with the bicycle's analysis (other inputs, outputs and bodies),
 * and the other way round. */
static void test_mismatch(const point *smd, const point *bike)
{
    char err[256] = "";
    CHECK_STATUS(write_report(REPORT_WORK "/mismatch", smd, bike->an, err, sizeof err),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "does not belong to the result");
    CHECK_STATUS(write_report(REPORT_WORK "/mismatch", bike, smd->an, err, sizeof err),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "does not belong to the result");
    /* an analysis of the result's own state space is accepted */
    CHECK_STATUS(write_report(REPORT_WORK "/mismatch", smd, smd->an, err, sizeof err), EOM_OK);
}

/* Every file of dir a is in dir b with the same bytes (why: what a's
 * files are); returns how many. */
static int compare_dirs(const char *a, const char *b, const char *why)
{
    DIR *d = opendir(a);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        char pa[1024], pb[1024];
        snprintf(pa, sizeof pa, "%s/%s", a, e->d_name);
        snprintf(pb, sizeof pb, "%s/%s", b, e->d_name);
        char *ta = test_read_file(pa, NULL), *tb = test_read_file(pb, NULL);
        CHECK_MSG(ta && tb && strcmp(ta, tb) == 0, "%s/%s (%s) differs from %s", a, e->d_name,
                  why, pb);
        free(ta);
        free(tb);
        n++;
    }
    if (d)
        closedir(d);
    return n;
}

static void test_locale(const point *bike)
{
    char err[256] = "", buf[64];
    CHECK_STATUS(write_report(REPORT_WORK "/locale_c", bike, bike->an, err, sizeof err), EOM_OK);
    const char *loc = setlocale(LC_ALL, "de_DE.UTF-8");
    CHECK_MSG(loc != NULL, "the de_DE.UTF-8 locale is missing (tools/install-deps.sh generates it)");
    snprintf(buf, sizeof buf, "%.1f", 0.1);
    CHECK_MSG(strcmp(buf, "0,1") == 0, "the locale is not in force: printf wrote %s", buf);
    CHECK_STATUS(write_report(REPORT_WORK "/locale_de", bike, bike->an, err, sizeof err), EOM_OK);
    eom_report_format_number(0.1, 6, buf, sizeof buf);
    CHECK_MSG(strcmp(buf, "0.1") == 0, "eom_report_format_number wrote %s", buf);
    setlocale(LC_ALL, "C");
    int n = compare_dirs(REPORT_WORK "/locale_de", REPORT_WORK "/locale_c", "de_DE.UTF-8");
    CHECK_MSG(n >= 3, "only %d files compared", n); /* report.tex, eigenvalues, a Bode table */
}

/* Names of dir's files holding part, or of report.tex, into found. */
static int leftovers(const char *dir, char *found, size_t size)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    found[0] = '\0';
    while (d && (e = readdir(d)))
        if (strstr(e->d_name, ".part-") || strcmp(e->d_name, "report.tex") == 0) {
            size_t k = strlen(found);
            snprintf(found + k, size - k, " %s", e->d_name);
            n++;
        }
    if (d)
        closedir(d);
    return n;
}

/* In a child limited to 2000-byte files (test_locale wrote the same report
 * unlimited): the first Bode table cannot be
 * written.  Exit status: 0 when the failure is reported as it must be. */
static int write_limited(const point *p, const char *dir)
{
    struct rlimit rl = {2000, 2000};
    signal(SIGXFSZ, SIG_IGN); /* EFBIG from write() instead of the signal */
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
        return 3;
    char err[512] = "", expect[128];
    int st = write_report(dir, p, p->an, err, sizeof err);
    snprintf(expect, sizeof expect, "cannot write %s/", dir);
    int bad = st != EOM_ERR_IO || !strstr(err, expect) || !strstr(err, "File too large");
    if (bad)
        fprintf(stderr, "status %d, message '%s'\n", st, err);
    return bad;
}

static void test_write_error(const point *bike)
{
    const char *dir = REPORT_WORK "/fsize";
    char cmd[256], found[1024];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK(system(cmd) == 0);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0)
        _exit(write_limited(bike, dir));
    int ws = 0;
    CHECK(pid > 0 && waitpid(pid, &ws, 0) == pid);
    CHECK_MSG(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "the failed write was not reported "
              "(status %d)", ws);
    CHECK_MSG(leftovers(dir, found, sizeof found) == 0, "left behind:%s", found);
    /* what was written before the failure is complete */
    compare_dirs(dir, REPORT_WORK "/locale_c", "written before the failure");
}

int main(void)
{
    mkdir(REPORT_WORK, 0777);
    point smd, bike;
    memset(&smd, 0, sizeof smd);
    memset(&bike, 0, sizeof bike);
    int st = load_point(EOM_TEST_DATA "/smd.json", NULL, 0.0, &smd);
    st = st ? st : load_point(EOM_TEST_DATA "/bicycle.json", "v", 5.0, &bike);
    if (st == EOM_OK) {
        test_mismatch(&smd, &bike);
        test_locale(&bike);
        test_write_error(&bike);
    }
    point_free(&bike);
    point_free(&smd);
    return test_summary("report_files");
}
