/* eom run against hostile models (issue 14): TeX in names must neither
 * read nor write anything outside the run's report/ folder, nor hang.
 *
 * 1. The payloads (\input, \openout, \def loop, \csname, ^^5c, \catcode,
 *    \openin/\read) in names, units, group names and the system name: the
 *    report compiles (--pdf), its text holds every payload literally,
 *    results.json is byte-identical to that of a run without report, the
 *    folder holds only what it should, and nothing else appears.
 * 2. The sandbox on its own: a fake pdflatex on the PATH records how it was
 *    started and swaps report.tex for a hostile document before it runs the
 *    real one, as if the escaping had let TeX through: reads outside the
 *    folder are refused (openin_any=p, even with a permissive environment),
 *    writes outside are refused (openout_any=p), a looping document is
 *    killed at the time limit (EOM_PDFLATEX_TIMEOUT) with its process
 *    group, and so it is when eom gets SIGTERM or SIGINT.
 * Skipped (77) without pdflatex or pdftotext.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "report_util.h"

#include <ctype.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#define WORK REPORT_WORK "/sandbox"

/* ---- files and processes ------------------------------------------------- */

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    CHECK_MSG(fp != NULL, "cannot write %s", path);
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
}

/* The single run folder made under out (out/DATE/TIME), or "" */
static void run_folder(const char *out, char *dir, size_t size)
{
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "ls -d '%s'/*/* 2>/dev/null", out);
    dir[0] = '\0';
    FILE *p = popen(cmd, "r");
    if (p) {
        if (!fgets(dir, (int)size, p))
            dir[0] = '\0';
        pclose(p);
    }
    dir[strcspn(dir, "\n")] = '\0';
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* Is process pid gone (or a zombie nobody reaps)? */
static int gone(long pid)
{
    char path[64], *stat;
    if (pid <= 0)
        return 0;
    if (kill((pid_t)pid, 0) != 0)
        return 1;
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    stat = test_read_file(path, NULL);
    const char *close = stat ? strrchr(stat, ')') : NULL;
    int zombie = close && close[1] == ' ' && close[2] == 'Z';
    free(stat);
    return zombie;
}

static long read_pid(const char *path)
{
    char *t = test_read_file(path, NULL);
    long pid = t ? strtol(t, NULL, 10) : 0;
    free(t);
    return pid;
}

/* The text of a PDF, normalised for comparing with what a model wrote:
 * typographic quotes back to ` and ', hyphenation at line ends undone,
 * and every white space removed. */
static char *pdf_text(const char *pdf)
{
    char cmd[4400], txt[4200];
    snprintf(txt, sizeof txt, "%s.txt", pdf);
    snprintf(cmd, sizeof cmd, "pdftotext -enc UTF-8 '%s' '%s'", pdf, txt);
    if (run(cmd) != 0)
        return NULL;
    char *t = test_read_file(txt, NULL);
    if (!t)
        return NULL;
    char *w = t;
    for (const char *p = t; *p;) {
        const unsigned char *u = (const unsigned char *)p;
        if (u[0] == 0xe2 && u[1] == 0x80 && (u[2] == 0x98 || u[2] == 0x99)) {
            *w++ = u[2] == 0x98 ? '`' : '\'';
            p += 3;
        } else if (p[0] == '-' && p[1] == '\n') {
            p += 2;
        } else if (isspace(u[0])) {
            p++;
        } else {
            *w++ = *p++;
        }
    }
    *w = '\0';
    return t;
}

static int contains_literally(const char *text, const char *needle)
{
    char squeezed[512], *w = squeezed;
    for (const char *p = needle; *p && w < squeezed + sizeof squeezed - 1; p++)
        if (!isspace((unsigned char)*p))
            *w++ = *p;
    *w = '\0';
    return strstr(text, squeezed) != NULL;
}

/* ---- the hostile model --------------------------------------------------- */

static const char *const payloads[] = {
    "$\\input{/etc/passwd}$",                                              /* system name */
    "$\\def\\x{\\x}\\x$",                                                  /* the body */
    "$\\immediate\\openout9=results.json \\immediate\\write9{PWN}\\immediate\\closeout9$",
    "$^^5cinput{/etc/passwd}$",                                            /* its units */
    "$\\catcode`\\^=7 x$",                                                 /* a sensor */
    "$\\openin1=/etc/passwd \\read1 to\\x \\x$",                           /* its units */
    "$\\immediate\\openout9=../results.json$",                             /* a sensor */
    "$\\csname input\\endcsname{/etc/passwd}$",                            /* a sensor */
};

/* s as a JSON string (backslashes and quotes escaped), into out. */
static void json_string(const char *s, char *out, size_t size)
{
    size_t k = 0;
    out[k++] = '"';
    for (; *s && k + 3 < size; s++) {
        if (*s == '\\' || *s == '"')
            out[k++] = '\\';
        out[k++] = *s;
    }
    out[k++] = '"';
    out[k] = '\0';
}

/* The spring-mass-damper of tests/data/smd.json with payloads for names,
 * units and groups (every item's group is the \input payload). */
static void write_model(const char *path)
{
    char q[8][256];
    for (int i = 0; i < 8; i++)
        json_string(payloads[i], q[i], sizeof q[i]);
    const char *g = q[0], *b = q[1];
    char text[8192];
    snprintf(text, sizeof text,
             "{ \"name\": %s,\n"
             "  \"parameters\": { \"m\": 1.0, \"k\": 10.0, \"c\": 0.1 },\n"
             "  \"items\": [\n"
             "  { \"type\": \"body\", \"name\": %s, \"group\": %s, \"mass\": \"m\", "
             "\"location\": [0, 0, 1] },\n"
             "  { \"type\": \"rigid_point\", \"name\": \"slider\", \"group\": %s, \"body1\": %s, "
             "\"body2\": \"ground\", \"location\": [0, 0, 1], \"forces\": 2, \"moments\": 3, "
             "\"axis\": [0, 0, 1] },\n"
             "  { \"type\": \"flex_point\", \"name\": \"spring\", \"group\": %s, \"body1\": %s, "
             "\"body2\": \"ground\", \"location\": [0, 0, 0.5], \"forces\": 1, \"moments\": 0, "
             "\"axis\": [0, 0, 1], \"stiffness\": [\"k\", 0], \"damping\": [\"c\", 0] },\n"
             "  { \"type\": \"actuator\", \"name\": %s, \"group\": %s, \"body1\": %s, "
             "\"body2\": \"ground\", \"location1\": [0, 0, 1], \"location2\": [0, 0, 0], "
             "\"units\": %s },\n"
             "  { \"type\": \"sensor\", \"name\": %s, \"group\": %s, \"body1\": %s, "
             "\"body2\": \"ground\", \"location1\": [0, 0, 1], \"location2\": [0, 0, 0], "
             "\"units\": %s },\n"
             "  { \"type\": \"sensor\", \"name\": %s, \"group\": %s, \"body1\": %s, "
             "\"body2\": \"ground\", \"location1\": [0, 0, 1], \"location2\": [0, 0, 0], "
             "\"order\": 2, \"units\": \"m/s\" },\n"
             "  { \"type\": \"sensor\", \"name\": %s, \"group\": %s, \"body1\": %s, "
             "\"body2\": \"ground\", \"location1\": [0, 0, 1], \"location2\": [0, 0, 0], "
             "\"gain\": \"k\", \"units\": \"N\" }\n"
             "  ]\n}\n",
             q[0], b, g, g, b, g, b, q[2], g, b, q[3], q[4], g, b, q[5], q[6], g, b, q[7], g, b);
    write_text(path, text);
}

/* ---- 1. the payloads through eom run ------------------------------------- */

static void test_payloads(void)
{
    const char *model = WORK "/payload.json";
    write_model(model);
    int rc = run("rm -rf '" WORK "/plain' '" WORK "/hostile'");
    rc = run("'" EOM_CLI "' run '" WORK "/payload.json' --out '" WORK "/plain' --noreport "
             "--noanimate >/dev/null");
    CHECK_MSG(rc == 0, "the payload model does not run (exit %d)", rc);
    rc = run("cd '" WORK "' && '" EOM_CLI "' run payload.json --out hostile --pdf --noanimate "
             ">/dev/null 2>hostile.err");
    CHECK_MSG(rc == 0, "the report of the payload model does not compile (exit %d)", rc);
    char plain[4096], dir[4096], path[4400], path2[4400];
    run_folder(WORK "/plain", plain, sizeof plain);
    run_folder(WORK "/hostile", dir, sizeof dir);
    /* results.json untouched by TeX */
    snprintf(path, sizeof path, "%s/results.json", dir);
    snprintf(path2, sizeof path2, "%s/results.json", plain);
    char *a = test_read_file(path, NULL), *b = test_read_file(path2, NULL);
    CHECK_MSG(a && b && strcmp(a, b) == 0, "%s differs from a run without report", path);
    free(a);
    free(b);
    /* the folder: report.pdf beside results.json, TeX's files below */
    const char *expected[] = {"report.pdf", "report/report.tex", "report/report.log",
                              "report/report_eigenvalues.dat"};
    for (int i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, expected[i]);
        CHECK_MSG(exists(path), "%s is missing", path);
    }
    snprintf(path, sizeof path, "%s/report/report.pdf", dir);
    CHECK_MSG(!exists(path), "%s was not moved up", path);
    char cmd[4400];
    snprintf(cmd, sizeof cmd, "cd '%s' && ls | grep -v -x -e results.json -e statespaces.json -e README.txt "
             "-e '.*\\.tsv' -e report -e report.pdf", dir);
    CHECK_MSG(run(cmd) != 0, "unexpected files in %s", dir);
    CHECK_MSG(run("find '" WORK "' -name '*PWN*' | grep -q .") != 0,
              "a file named after the payload appeared");
    /* every payload, literally */
    snprintf(path, sizeof path, "%s/report.pdf", dir);
    char *text = pdf_text(path);
    CHECK_MSG(text != NULL, "pdftotext failed on %s", path);
    for (size_t i = 0; text && i < sizeof payloads / sizeof *payloads; i++)
        CHECK_MSG(contains_literally(text, payloads[i]), "the report does not show %s",
                  payloads[i]);
    CHECK_MSG(text && !strstr(text, "root:"), "the report shows /etc/passwd");
    free(text);
}

/* ---- 2. the sandbox, with TeX let through --------------------------------- */

/* A pdflatex on WORK/bin that records its arguments, folder and sandbox
 * variables into $EOM_TEST_RECORD, its pid into $EOM_TEST_RECORD.pid and
 * that of a child left in its process group into $EOM_TEST_RECORD.child,
 * copies $EOM_TEST_DOC over report.tex, and runs the real pdflatex. */
static int make_fake_pdflatex(void)
{
    char real[4096] = "", text[8192];
    FILE *p = popen("command -v pdflatex", "r");
    if (p) {
        if (!fgets(real, sizeof real, p))
            real[0] = '\0';
        pclose(p);
    }
    real[strcspn(real, "\n")] = '\0';
    if (!real[0])
        return -1;
    run("mkdir -p '" WORK "/bin'");
    snprintf(text, sizeof text,
             "#!/bin/sh\n"
             "{ echo \"args: $*\"; echo \"cwd: $(pwd)\";\n"
             "  env | grep -E '^(openin_any|openout_any|shell_escape|TEXMFOUTPUT)=' | sort; }"
             " > \"$EOM_TEST_RECORD\"\n"
             "sleep 300 </dev/null >/dev/null 2>&1 &\n"
             "echo $! > \"$EOM_TEST_RECORD.child\"\n"
             "echo $$ > \"$EOM_TEST_RECORD.pid\"\n"
             "cp \"$EOM_TEST_DOC\" report.tex\n"
             "exec '%s' \"$@\"\n", real);
    write_text(WORK "/bin/pdflatex", text);
    return run("chmod +x '" WORK "/bin/pdflatex'");
}

/* The shell text that runs eom on the smd with the fake pdflatex swapping
 * in doc; env: more variables. */
static void sandboxed_command(char *cmd, size_t size, const char *tag, const char *doc,
                              const char *env)
{
    snprintf(cmd, size,
             "cd '" WORK "' && rm -rf '%s' '%s.rec'* && exec env PATH='" WORK "/bin':\"$PATH\" "
             "EOM_TEST_RECORD='" WORK "/%s.rec' EOM_TEST_DOC='" WORK "/%s' %s '" EOM_CLI "' run "
             "'%s/smd.json' --out '%s' --pdf --noanimate >/dev/null 2>'%s.err'",
             tag, tag, tag, doc, env, EOM_TEST_DATA, tag, tag);
}

static char *record_of(const char *tag)
{
    char path[512];
    snprintf(path, sizeof path, WORK "/%s.rec", tag);
    char *t = test_read_file(path, NULL);
    return t ? t : calloc(1, 1);
}

static void test_reads(void)
{
    write_text(WORK "/secret.tex", "SECRETMARK\n");
    write_text(WORK "/read.tex",
               "\\documentclass{article}\\begin{document}\\newread\\r\n"
               "\\openin\\r=" WORK "/secret.tex \\ifeof\\r ABSBLOCKED\\else ABSOPEN\\fi\\closein\\r\n"
               "\\openin\\r=../../../../secret.tex \\ifeof\\r UPBLOCKED\\else UPOPEN\\fi\\closein\\r\n"
               "\\openin\\r=../results.json \\ifeof\\r RESBLOCKED\\else RESOPEN\\fi\\closein\\r\n"
               "\\openin\\r=report.tex \\ifeof\\r LOCALBLOCKED\\else LOCALOPEN\\fi\\closein\\r\n"
               "\\end{document}\n");
    char cmd[8192];
    /* a permissive installation, and TEXMFOUTPUT pointing at the root */
    sandboxed_command(cmd, sizeof cmd, "reads", "read.tex",
                      "openin_any=a openout_any=a shell_escape=t TEXMFOUTPUT=/");
    int rc = run(cmd);
    CHECK_MSG(rc == 0, "eom run with the reading document: exit %d", rc);
    char *rec = record_of("reads");
    CHECK_CONTAINS(rec, "args: -no-shell-escape -interaction=nonstopmode -halt-on-error report.tex");
    CHECK_CONTAINS(rec, "/report\n");
    CHECK_CONTAINS(rec, "openin_any=p\nopenout_any=p\nshell_escape=f\n");
    CHECK_MSG(!strstr(rec, "TEXMFOUTPUT"), "TEXMFOUTPUT reached pdflatex: %s", rec);
    free(rec);
    char dir[4096], pdf[4400];
    run_folder(WORK "/reads", dir, sizeof dir);
    snprintf(pdf, sizeof pdf, "%s/report.pdf", dir);
    char *text = pdf_text(pdf);
    CHECK_MSG(text != NULL, "no %s", pdf);
    if (text) {
        CHECK_CONTAINS(text, "ABSBLOCKEDUPBLOCKEDRESBLOCKEDLOCALOPEN");
        CHECK_MSG(!strstr(text, "SECRETMARK"), "the secret was read");
    }
    free(text);
}

static void test_writes(void)
{
    write_text(WORK "/write.tex",
               "\\documentclass{article}\\begin{document}\n"
               "\\immediate\\openout9=" WORK "/pwned_abs.txt \\immediate\\write9{x}"
               "\\immediate\\closeout9\n"
               "ok\\end{document}\n");
    run("rm -f '" WORK "/pwned_abs.txt'");
    char cmd[8192];
    sandboxed_command(cmd, sizeof cmd, "writes", "write.tex", "openout_any=a");
    int rc = run(cmd);
    CHECK_MSG(rc == 1, "a refused write must fail the --pdf run (exit %d)", rc);
    CHECK_MSG(!exists(WORK "/pwned_abs.txt"), "TeX wrote an absolute path");
    char *err = test_read_file(WORK "/writes.err", NULL);
    CHECK_MSG(err && strstr(err, "I can't write on file"), "stderr: %s", err ? err : "");
    free(err);
}

/* A document that never ends; returns the seconds eom took. */
static double run_loop(const char *tag, const char *timeout, int sig, int *status)
{
    write_text(WORK "/loop.tex", "\\def\\x{\\x}\\x\n");
    char cmd[8192], env[128], pidfile[512];
    snprintf(env, sizeof env, "EOM_PDFLATEX_TIMEOUT=%s", timeout);
    sandboxed_command(cmd, sizeof cmd, tag, "loop.tex", env);
    snprintf(pidfile, sizeof pidfile, WORK "/%s.rec.pid", tag);
    remove(pidfile); /* not one of an earlier run */
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    if (sig) {
        /* wait until pdflatex runs, then interrupt eom (the shell has
         * exec'd it: pid is eom's) */
        for (int i = 0; i < 600 && !exists(pidfile); i++)
            sleep_ms(50);
        sleep_ms(300);
        kill(pid, sig);
    }
    int ws = 0;
    waitpid(pid, &ws, 0);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    *status = ws;
    return (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
}

/* pdflatex and the child it left in its group are gone, and no report.pdf
 * claims to be complete. */
static void check_stopped(const char *tag)
{
    char path[512], dir[4096], pdf[4400];
    snprintf(path, sizeof path, WORK "/%s.rec.pid", tag);
    long tex = read_pid(path);
    snprintf(path, sizeof path, WORK "/%s.rec.child", tag);
    long child = read_pid(path);
    CHECK_MSG(tex > 0 && child > 0, "%s: the fake pdflatex did not run", tag);
    for (int i = 0; i < 40 && !(gone(tex) && gone(child)); i++)
        sleep_ms(50); /* the kernel's SIGKILL is not instantaneous */
    CHECK_MSG(gone(tex), "%s: pdflatex (%ld) is still running", tag, tex);
    CHECK_MSG(gone(child), "%s: pdflatex's process group (%ld) is still running", tag, child);
    if (!gone(tex))
        kill((pid_t)tex, SIGKILL);
    if (!gone(child))
        kill((pid_t)child, SIGKILL);
    snprintf(path, sizeof path, WORK "/%s", tag);
    run_folder(path, dir, sizeof dir);
    snprintf(pdf, sizeof pdf, "%s/report.pdf", dir);
    CHECK_MSG(dir[0] && !exists(pdf), "%s: %s exists", tag, pdf);
}

static void test_loop_timeout(void)
{
    int ws = 0;
    double t = run_loop("loop", "1", 0, &ws);
    CHECK_MSG(WIFEXITED(ws) && WEXITSTATUS(ws) == 1, "a stopped pdflatex must fail --pdf (%d)",
              ws);
    CHECK_MSG(t < 30.0, "eom took %.1f s with a limit of 1 s", t);
    char *err = test_read_file(WORK "/loop.err", NULL);
    CHECK_MSG(err && strstr(err, "pdflatex was stopped after 1 s"), "stderr: %s", err ? err : "");
    free(err);
    check_stopped("loop");
}

static void test_interrupted(const char *tag, int sig)
{
    int ws = 0;
    double t = run_loop(tag, "120", sig, &ws);
    CHECK_MSG(t < 60.0, "%s: eom took %.1f s to stop", tag, t);
    CHECK_MSG(!(WIFEXITED(ws) && WEXITSTATUS(ws) == 0), "%s: eom exited 0 when interrupted", tag);
    check_stopped(tag);
}

int main(void)
{
    if (report_tools_missing())
        return REPORT_SKIP;
    make_dir(WORK);
    test_payloads();
    if (make_fake_pdflatex() != 0) {
        CHECK_MSG(0, "cannot make the fake pdflatex");
        return test_summary("report_sandbox");
    }
    test_reads();
    test_writes();
    test_loop_timeout();
    test_interrupted("sigterm", SIGTERM);
    test_interrupted("sigint", SIGINT);
    return test_summary("report_sandbox");
}
