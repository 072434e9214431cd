/* eom run without libeom-report (built with EOM_DISABLE_MODULES=report):
 * the run goes on without a report, and says so in one line; --pdf, which
 * asks for the report, fails.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>

#include "cli.h"
#include "report_hook.h"

int eomcli_write_report(const char *dir, eom_json_model *model, const char *sweep_name,
                        const double *values, const eom_sweep *sw, int animated,
                        int require_pdf)
{
    (void)dir, (void)model, (void)sweep_name, (void)values, (void)sw, (void)animated;
    fprintf(stderr, "eom run: %s: this eom was built without libeom-report "
                    "(EOM_DISABLE_MODULES)\n", require_pdf ? "error: no report" : "no report");
    return require_pdf ? EOMCLI_FAILED : EOMCLI_OK;
}
