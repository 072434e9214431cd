/* libeom core: applied loads and the weight helper.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <string.h>

#include "core/model.h"

static int compile_load(eomi_model *m, citem *ci)
{
    const eom_load_desc *d = ci->desc;
    int st = eomi_find_body(m, ci, "body", d->body, &ci->body[0]);
    if (!st)
        st = eomi_find_body(m, ci, "frame", d->frame ? d->frame : "ground", &ci->frame);
    if (st)
        return st;
    ci->nb = 1;
    memcpy(ci->loc[0], d->location, sizeof ci->loc[0]);
    memcpy(ci->force, d->force, sizeof ci->force);
    memcpy(ci->moment, d->moment, sizeof ci->moment);
    const double *c = ci->body[0] < m->nbody ? m->bodies[ci->body[0]].loc : (double[3]){0, 0, 0};
    v3_sub(ci->loc[0], c, ci->r[0]);
    /* finite inputs can still overflow in the moment r x f + tau */
    double rf[3];
    v3_cross(ci->r[0], ci->force, rf);
    for (int i = 0; i < 3; i++)
        if (!isfinite(rf[i] + ci->moment[i]))
            return eomi_field_error(m, ci, EOM_ERR_NOT_FINITE, "force",
                                    "the moment of this force about the mass centre of '%s' "
                                    "overflows",
                                    d->body);
    return EOM_OK;
}

/* weight(body, g): a load of mass times g at the mass centre, fixed in the
 * ground's axes. */
static int compile_weight(eomi_model *m, citem *ci)
{
    const eom_weight_desc *d = ci->desc;
    int st = eomi_find_body(m, ci, "body", d->body, &ci->body[0]);
    if (st)
        return st;
    if (ci->body[0] == m->nbody)
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "body",
                                "the ground has no weight");
    const cbody *b = &m->bodies[ci->body[0]];
    const double g0[3] = {0, 0, -9.81};
    const double *g = isnan(d->g[0]) ? g0 : d->g;
    ci->nb = 1;
    ci->frame = m->nbody;
    memcpy(ci->loc[0], b->loc, sizeof ci->loc[0]);
    for (int i = 0; i < 3; i++) {
        ci->force[i] = b->mass * g[i];
        if (!isfinite(ci->force[i]))
            return eomi_field_error(m, ci, EOM_ERR_NOT_FINITE, "g",
                                    "the weight of '%s' (mass %g times g) overflows", b->name,
                                    b->mass);
    }
    return EOM_OK;
}

const item_rules eomi_load_rules = {.set = ROWS_NONE, .shape = EOM_SHAPE_LOAD, .compile = compile_load};
const item_rules eomi_weight_rules = {.set = ROWS_NONE, .shape = EOM_SHAPE_LOAD, .compile = compile_weight};
