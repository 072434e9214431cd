/* libeom core: planar triangles (triangle_3, triangle_5).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "core/model.h"

static int compile_triangle(eomi_model *m, citem *ci)
{
    return eomi_field_error(m, ci, EOM_ERR_UNSUPPORTED, "type",
                            "triangles are not supported yet");
}

const item_rules eomi_triangle_3_rules = {ROWS_DEFLECTION, compile_triangle, NULL, NULL};
const item_rules eomi_triangle_5_rules = {ROWS_DEFLECTION, compile_triangle, NULL, NULL};
