/* eom run: the report hook (see report_hook.h).  pdflatex is run directly
 * (fork and execvp, no shell), in the output folder.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include "report_hook.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "eom/eom_report.h"

/* Is name an executable file in a folder of $PATH? */
static int on_path(const char *name)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    while (*path) {
        const char *end = strchr(path, ':');
        size_t n = end ? (size_t)(end - path) : strlen(path);
        char buf[4096];
        if (n > 0 && n + strlen(name) + 2 < sizeof buf) {
            memcpy(buf, path, n);
            buf[n] = '/';
            strcpy(buf + n + 1, name);
            if (access(buf, X_OK) == 0)
                return 1;
        }
        path += n + (end != NULL);
    }
    return 0;
}

/* Runs pdflatex on report.tex in dir, its output to /dev/null (the log is
 * report.log).  Returns its exit status, or -1 when it could not run. */
static int run_pdflatex(const char *dir)
{
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        int fd = open("/dev/null", O_RDWR);
        if (fd >= 0) {
            dup2(fd, 0);
            dup2(fd, 1);
            dup2(fd, 2);
        }
        if (chdir(dir) != 0)
            _exit(127);
        char *argv[] = {"pdflatex", "-interaction=nonstopmode", "-halt-on-error", "report.tex",
                        NULL};
        execvp(argv[0], argv);
        _exit(127);
    }
    int ws;
    while (waitpid(pid, &ws, 0) < 0)
        if (errno != EINTR)
            return -1;
    return WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
}

/* The first "! ..." line of dir/report.log into msg ("" when none). */
static void first_error(const char *dir, char *msg, size_t size)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/report.log", dir);
    msg[0] = '\0';
    FILE *fp = fopen(path, "r");
    if (!fp)
        return;
    char line[1024];
    while (fgets(line, sizeof line, fp))
        if (line[0] == '!' && line[1] == ' ') {
            line[strcspn(line, "\n")] = '\0';
            snprintf(msg, size, "%s", line);
            break;
        }
    fclose(fp);
}

int eomcli_write_report(const char *dir, eom_json_model *model, const char *sweep_name,
                        const double *values, const eom_sweep *sw, int require_pdf)
{
    char err[1024] = "";
    eom_report_options o;
    eom_report_options_init(&o);
    o.errbuf = err;
    o.errsize = sizeof err;
    o.parameter = sweep_name;
    eom_system *sys = NULL;
    if (sweep_name)
        eom_json_model_set_parameter(model, sweep_name, values[0]);
    /* Without the system the report would lack its item tables: a report
     * that looks complete and is not.  A failed build fails the run. */
    int built = eom_json_model_build(model, &sys);
    if (built != EOM_OK) {
        const char *why = eom_json_errmsg(model);
        fprintf(stderr, "eom run: the report could not be written: %s\n",
                why[0] ? why : eom_strerror(built));
        return EOMCLI_FAILED;
    }
    int st = sweep_name ? eom_report_write_sweep(dir, sys, sw, &o)
                        : eom_report_write(dir, sys, eom_sweep_result(sw, 0),
                                           eom_sweep_analysis(sw, 0), &o);
    eom_system_free(sys);
    if (st) {
        fprintf(stderr, "eom run: the report could not be written: %s\n",
                err[0] ? err : eom_strerror(st));
        return EOMCLI_FAILED;
    }
    if (!on_path("pdflatex")) {
        if (require_pdf) {
            fprintf(stderr, "eom run: --pdf: pdflatex is not on the PATH (%s/report.tex "
                    "was written)\n", dir);
            return EOMCLI_FAILED;
        }
        return EOMCLI_OK;
    }
    /* twice: the second run fills in the table of contents */
    int rc = run_pdflatex(dir);
    if (rc == 0)
        rc = run_pdflatex(dir);
    if (rc != 0) {
        char msg[1024];
        first_error(dir, msg, sizeof msg);
        fprintf(stderr, "eom run: %s: pdflatex failed on %s/report.tex%s%s\n",
                require_pdf ? "error" : "warning", dir, msg[0] ? ": " : "", msg);
        return require_pdf ? EOMCLI_FAILED : EOMCLI_OK;
    }
    return EOMCLI_OK;
}
