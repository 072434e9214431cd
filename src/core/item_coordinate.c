/* libeom core: the coordinate, a named physical position state.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A coordinate has the geometry of a line item and the one row a position
 * sensor with the same fields reads (with the sign changed, as for every
 * line item).  It adds nothing to the equations: coordinates.c turns the
 * reduced state space into these coordinates after the elimination.
 */
#include "core/model.h"

static const char *coordinate_name(const citem *ci)
{
    return ((const eom_coordinate_desc *)ci->desc)->name;
}

/* The name is required and unique among the coordinates: it names a
 * state. */
static int check_name(eomi_model *m, const citem *ci)
{
    const char *name = coordinate_name(ci);
    if (!name || !*name)
        return eomi_field_error(m, ci, EOM_ERR_MISSING_FIELD, "name",
                                "a coordinate needs a name (it names a state)");
    return eomi_unique_name(m, ci, m->nitems, name, coordinate_name, "coordinate");
}

static int compile_coordinate(eomi_model *m, citem *ci)
{
    int st = check_name(m, ci);
    return st ? st : eomi_compile_line(m, ci, ((const eom_coordinate_desc *)ci->desc)->twist);
}

/* No rows in any matrix of the equations (ROWS_NONE without an elastic
 * hook): its row ci->G serves coordinates.c alone. */
const item_rules eomi_coordinate_rules = {.set = ROWS_NONE, .shape = EOM_SHAPE_MEASUREMENT,
                                          .compile = compile_coordinate};
