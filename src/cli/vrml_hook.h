/* eom run: the VRML animations of a run (libeom-vrml).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_CLI_VRML_HOOK_H
#define EOM_CLI_VRML_HOOK_H

#include "eom/eom_analysis.h"
#include "eom/eom_json.h"

/* Writes dir/vrml/system.wrl and dir/vrml/mode_NN.wrl (docs/vrml.md) for
 * point `point` of the run: model is rebuilt at values[point] when
 * sweep_name is not NULL (its parameter is left there), drawn with that
 * point's result and analysis, and "NAME = VALUE UNITS" is in every
 * title.  Messages go to stderr; returns 0 or
 * EOMCLI_FAILED. */
int eomcli_write_vrml(const char *dir, eom_json_model *model, const char *sweep_name,
                      const double *values, const eom_sweep *sw, int point);

#endif
