/* eom run: the VRML hook (see vrml_hook.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "vrml_hook.h"

#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "eom/eom_vrml.h"

int eomcli_write_vrml(const char *dir, eom_json_model *model, const char *sweep_name,
                      const double *values, const eom_sweep *sw, int point)
{
    const eom_result *res = eom_sweep_result(sw, point);
    const eom_analysis *an = eom_sweep_analysis(sw, point);
    if (!res || !an)
        return 0; /* nothing to draw */
    if (sweep_name) {
        int st = eom_json_model_set_parameter(model, sweep_name, values[point]);
        if (st != EOM_OK) {
            fprintf(stderr, "eom run: animation: %s\n", eom_json_errmsg(model));
            return EOMCLI_FAILED;
        }
    }
    /* The sweep keeps no systems: the geometry comes from a new build of
     * the same point. */
    eom_system *sys = NULL;
    int st = eom_json_model_build(model, &sys);
    if (st != EOM_OK) {
        fprintf(stderr, "eom run: animation: %s\n", eom_json_errmsg(model));
        return EOMCLI_FAILED;
    }
    char path[4200], err[1024] = "", caption[256];
    eomcli_point_caption(model, sweep_name, sweep_name ? values[point] : 0.0, caption,
                         sizeof caption);
    snprintf(path, sizeof path, "%s/vrml", dir);
    eom_vrml_options o;
    eom_vrml_options_init(&o);
    o.caption = caption;
    st = eom_vrml_write_all(sys, res, an, path, &o, NULL, err, sizeof err);
    eom_system_free(sys);
    if (st != EOM_OK) {
        fprintf(stderr, "eom run: animation: %s\n", err[0] ? err : eom_strerror(st));
        return EOMCLI_FAILED;
    }
    return 0;
}
