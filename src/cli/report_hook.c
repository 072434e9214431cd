/* eom run: the report hook (see report_hook.h).  pdflatex is run directly
 * (fork and execve, no shell) in the run's report/ folder, sandboxed.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The model's text is escaped by libeom-report (an allow-list of math);
 * the sandbox is the second layer, for whatever TeX gets through all the
 * same: kpathsea's paranoid mode (openin_any=p, openout_any=p: no dot
 * files, no "..", no absolute paths outside TEXMFOUTPUT, which is removed
 * from the environment) keeps reads and writes below the report folder and
 * the TeX installation, shell_escape=f and -no-shell-escape keep programs
 * out, and the time limit with the process group stops a document that
 * loops.
 */
#define _POSIX_C_SOURCE 200809L

#include "report_hook.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "base/text.h"
#include "cli.h"
#include "eom/eom_report.h"

extern char **environ;

/* The process group of the running pdflatex (0: none), for
 * eomcli_report_kill_pdflatex in a signal handler. */
static volatile sig_atomic_t pdflatex_group;

void eomcli_report_kill_pdflatex(void)
{
    pid_t g = (pid_t)pdflatex_group;
    if (g > 0)
        kill(-g, SIGKILL);
}

/* A relative file name in buf made absolute (the folder prepended);
 * 0 when it does not fit. */
static int make_absolute(char *buf, size_t size)
{
    char cwd[4096];
    if (buf[0] == '/')
        return 1;
    size_t n = strlen(buf);
    if (!getcwd(cwd, sizeof cwd) || strlen(cwd) + n + 2 > size)
        return 0;
    memmove(buf + strlen(cwd) + 1, buf, n + 1);
    memcpy(buf, cwd, strlen(cwd));
    buf[strlen(cwd)] = '/';
    return 1;
}

/* The full name of program name in a folder of $PATH into buf, made
 * absolute (pdflatex is started after a chdir); 0 when it is not there. */
static int find_program(const char *name, char *buf, size_t size)
{
    const char *path = getenv("PATH");
    while (path && *path) {
        const char *end = strchr(path, ':');
        size_t n = end ? (size_t)(end - path) : strlen(path);
        if (n > 0 && n + strlen(name) + 2 <= size) {
            memcpy(buf, path, n);
            buf[n] = '/';
            strcpy(buf + n + 1, name);
            if (access(buf, X_OK) == 0)
                return make_absolute(buf, size);
        }
        path += n + (end != NULL);
    }
    return 0;
}

/* Is environment entry e one of the variables the sandbox sets? */
static int sandbox_variable(const char *e)
{
    static const char *const names[] = {"openin_any=", "openout_any=", "shell_escape=",
                                        "shell_escape_commands=", "TEXMFOUTPUT=", NULL};
    for (const char *const *n = names; *n; n++)
        if (strncmp(e, *n, strlen(*n)) == 0)
            return 1;
    return 0;
}

/* The caller's environment with the sandbox's settings (malloc'd array of
 * borrowed strings), or NULL. */
static char **sandbox_environment(void)
{
    static char *const settings[] = {"openin_any=p", "openout_any=p", "shell_escape=f"};
    size_t n = 0;
    while (environ && environ[n])
        n++;
    char **env = malloc((n + 4) * sizeof *env);
    if (!env)
        return NULL;
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (!sandbox_variable(environ[i]))
            env[k++] = environ[i];
    for (size_t i = 0; i < 3; i++)
        env[k++] = settings[i];
    env[k] = NULL;
    return env;
}

/* In the child, between fork and execve (async-signal-safe calls only):
 * a process group of its own, killed with eom, limited, quiet, in dir. */
static void exec_sandboxed(const char *program, const char *dir, char **env,
                           const sigset_t *mask, pid_t parent, double timeout)
{
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent)
        _exit(127); /* eom died before the line above */
    /* backstops of the time limit: CPU seconds, and no file past 1 GiB */
    struct rlimit cpu = {(rlim_t)ceil(timeout) + 1, (rlim_t)ceil(timeout) + 2};
    struct rlimit fsize = {(rlim_t)1 << 30, (rlim_t)1 << 30};
    setrlimit(RLIMIT_CPU, &cpu);
    setrlimit(RLIMIT_FSIZE, &fsize);
    int fd = open("/dev/null", O_RDWR);
    if (fd >= 0) {
        dup2(fd, 0);
        dup2(fd, 1);
        dup2(fd, 2);
    }
    if (chdir(dir) != 0)
        _exit(127);
    sigprocmask(SIG_SETMASK, mask, NULL);
    char *argv[] = {"pdflatex", "-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error",
                    "report.tex", NULL};
    execve(program, argv, env);
    _exit(127);
}

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* How a pass ended. */
enum { PASS_OK, PASS_FAILED, PASS_NOT_RUN, PASS_TIMEOUT, PASS_SIGNAL };

/* Waits for child pid until the deadline or a held signal (in set);
 * SIGCHLD wakes it when the child ends.  *sig: the signal caught. */
static int wait_child(pid_t pid, const sigset_t *set, double deadline, int *sig)
{
    for (;;) {
        int ws;
        pid_t r = waitpid(pid, &ws, WNOHANG);
        if (r == pid)
            return WIFEXITED(ws) && WEXITSTATUS(ws) == 0 ? PASS_OK : PASS_FAILED;
        if (r < 0 && errno != EINTR)
            return PASS_FAILED;
        double left = deadline - now_seconds();
        if (left <= 0)
            return PASS_TIMEOUT;
        if (left > 0.5)
            left = 0.5; /* waitpid again now and then, whatever the signals do */
        struct timespec ts = {(time_t)left, (long)((left - floor(left)) * 1e9)};
        int s = sigtimedwait(set, NULL, &ts);
        if (s > 0 && s != SIGCHLD) {
            *sig = s;
            return PASS_SIGNAL;
        }
    }
}

/* One pass of pdflatex on report.tex in dir.  *sig: a signal that
 * interrupted it (already raised again). */
static int run_pdflatex(const char *program, const char *dir, char **env, double timeout,
                        int *sig)
{
    sigset_t held, old;
    sigemptyset(&held);
    sigaddset(&held, SIGINT);
    sigaddset(&held, SIGTERM);
    sigaddset(&held, SIGHUP);
    sigaddset(&held, SIGCHLD);
    sigprocmask(SIG_BLOCK, &held, &old);
    fflush(NULL);
    pid_t parent = getpid(), pid = fork();
    if (pid == 0)
        exec_sandboxed(program, dir, env, &old, parent, timeout);
    int how = PASS_NOT_RUN;
    *sig = 0;
    if (pid > 0) {
        setpgid(pid, pid); /* as the child does: whichever runs first */
        pdflatex_group = pid;
        how = wait_child(pid, &held, now_seconds() + timeout, sig);
        if (how == PASS_TIMEOUT || how == PASS_SIGNAL) {
            kill(-pid, SIGKILL);
            while (waitpid(pid, NULL, 0) < 0 && errno == EINTR)
                ;
        }
        kill(-pid, SIGKILL); /* anything it left in its group */
        pdflatex_group = 0;
    }
    if (*sig)
        raise(*sig); /* delivered when the mask is restored */
    sigprocmask(SIG_SETMASK, &old, NULL);
    return how;
}

/* The first "! ..." line of dir/report.log into msg ("" when none). */
static void first_error(const char *dir, char *msg, size_t size)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/report.log", dir);
    msg[0] = '\0';
    FILE *fp = fopen(path, "r");
    if (!fp)
        return;
    char line[1024];
    while (fgets(line, sizeof line, fp))
        if (line[0] == '!' && line[1] == ' ') {
            line[strcspn(line, "\n")] = '\0';
            snprintf(msg, size, ": %.1000s", line);
            break;
        }
    fclose(fp);
}

/* The time limit of a pass: $EOM_PDFLATEX_TIMEOUT, else the default. */
static double pdflatex_timeout(void)
{
    const char *s = getenv(EOMCLI_PDFLATEX_TIMEOUT_ENV);
    if (!s || !*s)
        return EOMCLI_PDFLATEX_TIMEOUT;
    char *end;
    double t = eomb_strtod(s, &end);
    if (*end || !(t > 0) || !isfinite(t) || t > 1e6) {
        fprintf(stderr, "eom run: warning: %s=%s is not a number of seconds; using %g\n",
                EOMCLI_PDFLATEX_TIMEOUT_ENV, s, EOMCLI_PDFLATEX_TIMEOUT);
        return EOMCLI_PDFLATEX_TIMEOUT;
    }
    return t;
}

/* pdflatex's cross-reference files are rebuilt by any later compilation of
 * report.tex, so a finished report keeps only its source, data and log. */
static void remove_byproducts(const char *texdir)
{
    static const char *const ext[] = {"aux", "out", "toc", "lof", "lot"};
    char path[4400];
    for (size_t i = 0; i < sizeof ext / sizeof ext[0]; i++) {
        snprintf(path, sizeof path, "%s/report.%s", texdir, ext[i]);
        unlink(path); /* absent is fine */
    }
}

/* Runs both passes in texdir and moves report.pdf up into dir.  Returns 0
 * or EOMCLI_FAILED (reported; only a warning without require_pdf). */
static int compile_report(const char *dir, const char *texdir, int require_pdf)
{
    char program[4096], pdf[4400], final[4400];
    if (!find_program("pdflatex", program, sizeof program)) {
        if (!require_pdf) {
            /* one line: the report was wanted, and a .tex is not what was hoped for */
            fputs("eom run: no report.pdf: pdflatex is not on the PATH (report/report.tex "
                  "written; install pdflatex, or pass --no-report)\n", stderr);
            return EOMCLI_OK;
        }
        fprintf(stderr, "eom run: --pdf: pdflatex is not on the PATH (%s/report.tex was "
                "written)\n", texdir);
        return EOMCLI_FAILED;
    }
    char **env = sandbox_environment();
    if (!env) {
        fprintf(stderr, "eom run: out of memory\n");
        return EOMCLI_FAILED;
    }
    double timeout = pdflatex_timeout();
    int sig = 0;
    /* twice: the second pass fills in the table of contents */
    int how = run_pdflatex(program, texdir, env, timeout, &sig);
    if (how == PASS_OK)
        how = run_pdflatex(program, texdir, env, timeout, &sig);
    free(env);
    snprintf(pdf, sizeof pdf, "%s/report.pdf", texdir);
    snprintf(final, sizeof final, "%s/report.pdf", dir);
    if (how == PASS_OK && rename(pdf, final) == 0) {
        remove_byproducts(texdir);
        return EOMCLI_OK;
    }
    const char *kind = require_pdf ? "error" : "warning";
    if (how == PASS_OK) {
        char msg[128];
        eomb_strerror(errno, msg, sizeof msg);
        fprintf(stderr, "eom run: %s: cannot move %s to %s: %s\n", kind, pdf, final, msg);
    } else if (how == PASS_TIMEOUT) {
        fprintf(stderr, "eom run: %s: pdflatex was stopped after %g s on %s/report.tex "
                "(the limit is set by %s)\n", kind, timeout, texdir, EOMCLI_PDFLATEX_TIMEOUT_ENV);
    } else if (how == PASS_SIGNAL) {
        fprintf(stderr, "eom run: interrupted while pdflatex ran on %s/report.tex\n", texdir);
    } else {
        char msg[1024];
        first_error(texdir, msg, sizeof msg);
        fprintf(stderr, "eom run: %s: pdflatex failed on %s/report.tex%s\n", kind, texdir, msg);
    }
    unlink(pdf); /* a partial PDF of a stopped pass */
    return require_pdf || how == PASS_SIGNAL ? EOMCLI_FAILED : EOMCLI_OK;
}

/* Builds the model at the first value for the item tables. */
static int build_first(eom_json_model *model, const char *sweep_name, const double *values,
                       eom_system **sys)
{
    int st = sweep_name ? eom_json_model_set_parameter(model, sweep_name, values[0]) : EOM_OK;
    if (st == EOM_OK)
        st = eom_json_model_build(model, sys);
    if (st != EOM_OK)
        fprintf(stderr, "eom run: the report could not be written: %s\n",
                eom_json_errmsg(model)[0] ? eom_json_errmsg(model) : eom_strerror(st));
    return st;
}

int eomcli_write_report(const char *dir, eom_json_model *model, const char *sweep_name,
                        const double *values, const eom_sweep *sw, int animated,
                        int require_pdf)
{
    char texdir[4200];
    snprintf(texdir, sizeof texdir, "%s/%s", dir, EOMCLI_REPORT_SUBDIR);
    if (mkdir(texdir, 0777) != 0 && errno != EEXIST) {
        char msg[128];
        eomb_strerror(errno, msg, sizeof msg);
        fprintf(stderr, "eom run: cannot make %s: %s\n", texdir, msg);
        return EOMCLI_FAILED;
    }
    eom_system *sys = NULL;
    if (build_first(model, sweep_name, values, &sys) != EOM_OK)
        return EOMCLI_FAILED;
    char err[1024] = "";
    eom_report_options o;
    eom_report_options_init(&o);
    o.parameter = sweep_name;
    o.parameter_units = eom_json_model_parameter_units(
        model, eom_json_model_parameter_index(model, sweep_name));
    char shown[300];
    eomcli_point_caption(model, sweep_name, animated >= 0 ? values[animated] : 0.0, shown,
                         sizeof shown);
    o.animated = animated >= 0 ? shown : NULL;
    int st = sweep_name ? eom_report_write_sweep(texdir, sys, sw, &o, err, sizeof err)
                        : eom_report_write(texdir, sys, eom_sweep_result(sw, 0),
                                           eom_sweep_analysis(sw, 0), &o, err, sizeof err);
    eom_system_free(sys);
    if (st) {
        fprintf(stderr, "eom run: the report could not be written: %s\n",
                err[0] ? err : eom_strerror(st));
        return EOMCLI_FAILED;
    }
    return compile_report(dir, texdir, require_pdf);
}
