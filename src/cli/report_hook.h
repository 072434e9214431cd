/* eom run: the LaTeX report of a run (libeom-report) and its PDF.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_CLI_REPORT_HOOK_H
#define EOM_CLI_REPORT_HOOK_H

#include "eom/eom_analysis.h"
#include "eom/eom_json.h"

/* The subfolder of the run folder that holds report.tex, its data tables
 * and pdflatex's own files (.aux, .log, .toc, .out): TeX runs there and
 * cannot reach results.json beside it.  report.pdf is moved up into the
 * run folder once both passes have succeeded. */
#define EOMCLI_REPORT_SUBDIR "report"

/* The environment variable holding pdflatex's time limit in seconds (a
 * positive number, default EOMCLI_PDFLATEX_TIMEOUT); a pass that takes
 * longer is killed with its process group. */
#define EOMCLI_PDFLATEX_TIMEOUT_ENV "EOM_PDFLATEX_TIMEOUT"
#define EOMCLI_PDFLATEX_TIMEOUT 300.0

/* Writes dir/report/report.tex (and its data) for the run: the report of
 * one point when sweep_name is NULL, else of the sweep over sweep_name.
 * model is rebuilt at the first value for the item tables (its parameter
 * is left there).  Then runs pdflatex twice in dir/report when it is on the
 * PATH, sandboxed: no shell escape, nonstop, halting on the first error,
 * reading and writing only below dir/report (openin_any=p, openout_any=p),
 * in a process group of its own, killed at the time limit.
 * require_pdf: a missing, failing or stopped pdflatex is an error (the
 * first "! " line of report.log is shown).  animated: the point the VRML
 * animations show (the report names it), or -1.  Messages go to stderr; returns
 * 0 or EOMCLI_FAILED.
 *
 * Signals: while pdflatex runs, SIGINT, SIGTERM and SIGHUP are held; one
 * that arrives kills pdflatex's process group and is then raised again,
 * so that eom run's own handling (or the default action) sees it as
 * usual.  A handler that runs in another thread meanwhile can call
 * eomcli_report_kill_pdflatex; if eom dies all the same, the kernel kills
 * pdflatex (PR_SET_PDEATHSIG). */
int eomcli_write_report(const char *dir, eom_json_model *model, const char *sweep_name,
                        const double *values, const eom_sweep *sw, int animated,
                        int require_pdf);

/* Kills the process group of a running pdflatex, if any.  Async-signal-
 * safe: for eom run's SIGINT/SIGTERM handler. */
void eomcli_report_kill_pdflatex(void);

#endif
