/* eom run without libeom-vrml (built with EOM_DISABLE_MODULES=vrml): the
 * run goes on without animations, and says so in one line.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <stdio.h>

#include "cli.h"
#include "vrml_hook.h"

int eomcli_write_vrml(const char *dir, eom_json_model *model, const char *sweep_name,
                      const double *values, const eom_sweep *sw, int point)
{
    (void)dir, (void)model, (void)sweep_name, (void)values, (void)sw, (void)point;
    fputs("eom run: no animations: this eom was built without libeom-vrml (EOM_DISABLE_MODULES)\n",
          stderr);
    return EOMCLI_OK;
}
