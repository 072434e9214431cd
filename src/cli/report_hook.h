/* eom run: the LaTeX report of a run (libeom-report) and its PDF.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_CLI_REPORT_HOOK_H
#define EOM_CLI_REPORT_HOOK_H

#include "eom/eom_analysis.h"
#include "eom/eom_json.h"

/* Writes dir/report.tex (and its data) for the run: the report of one point
 * when sweep_name is NULL, else of the sweep over sweep_name.  model is
 * rebuilt at the first value for the item tables (its parameter is left
 * there).  Then runs pdflatex twice in dir when it is on the PATH.
 * require_pdf: a missing or failing pdflatex is an error (the first "! "
 * line of report.log is shown).  Messages go to stderr; returns 0 or
 * EOMCLI_FAILED. */
int eomcli_write_report(const char *dir, eom_json_model *model, const char *sweep_name,
                        const double *values, const eom_sweep *sw, int require_pdf);

#endif
