/* libeom core: the tyre, a lateral force with cornering stiffness and
 * relaxation length.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * With v_lat the velocity of body1's contact point relative to body2 along
 * the axis (fixed in body1, so the body-frame velocities w of method.md
 * section 7) and V the magnitude of its reference velocity, the lateral
 * force F on body1 obeys (sigma/V) dF/dt + F = -C v_lat / V.  Its one row
 * G (a flex_point with one force along the axis) reads v_lat = G w and
 * applies F as G^T F.  sigma = 0: the damper C/V on that row, no state;
 * sigma > 0: the item owns the state F (docs/method.md).
 */
#include <math.h>
#include <string.h>

#include "core/model.h"

/* The reference velocity of the contact point on body b of ci. */
static void point_velocity(const eomi_model *m, const citem *ci, int b, double out[3])
{
    memset(out, 0, 3 * sizeof *out);
    if (ci->body[b] >= m->nbody)
        return;
    const cbody *B = &m->bodies[ci->body[b]];
    v3_cross(B->w, ci->r[b], out);
    for (int i = 0; i < 3; i++)
        out[i] += B->v[i];
}

/* V = |v1 - v2| at the contact point; zero (relative to the speeds that
 * make it up, so round-off of a cancellation counts as zero) is an error:
 * the slip angle v_lat / V is undefined. */
static int contact_speed(eomi_model *m, citem *ci)
{
    double v1[3], v2[3], dv[3];
    point_velocity(m, ci, 0, v1);
    point_velocity(m, ci, 1, v2);
    v3_sub(v1, v2, dv);
    ci->speed = v3_norm(dv);
    if (ci->speed <= 1e-12 * (v3_norm(v1) + v3_norm(v2)) || ci->speed == 0.0)
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "location",
                                "the contact point does not move relative to body2 in the "
                                "reference motion (V = 0), so the tyre's slip angle is "
                                "undefined; give the bodies their reference velocities");
    return EOM_OK;
}

static int tyre_fields(eomi_model *m, citem *ci, const eom_tyre_desc *d)
{
    if (!(d->cornering_stiffness > 0))
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "cornering_stiffness",
                                "must be positive, not %g", d->cornering_stiffness);
    if (!(d->relaxation_length >= 0))
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "relaxation_length",
                                "must not be negative (%g)", d->relaxation_length);
    int st = eomi_unit_axis(m, ci, "axis", d->axis, ci->u); /* required: never NaN */
    if (!st)
        normal_basis(ci->u, ci->nu);
    return st;
}

static int compile_tyre(eomi_model *m, citem *ci)
{
    const eom_tyre_desc *d = ci->desc;
    int st = eomi_find_body(m, ci, "body1", d->body1, &ci->body[0]);
    if (!st)
        st = eomi_find_body(m, ci, "body2", d->body2, &ci->body[1]);
    if (!st && ci->body[0] == ci->body[1])
        st = eomi_field_error(m, ci, EOM_ERR_SELF_JOINED, "body2",
                              "the item joins body '%s' to itself", d->body1);
    if (!st)
        st = tyre_fields(m, ci, d);
    if (st)
        return st;
    ci->nb = 2;
    eomi_point_radii(m, ci, d->location);
    ci->nf = 1;
    ci->nm = 0;
    selection_rows(1, ci->u, ci->nu, ci->sf);
    point_line_rows(ci, -1.0);
    return contact_speed(m, ci);
}

/* sigma = 0: the damper C/V on the tyre's row. */
static void tyre_damping(const citem *ci, double *Ks, double *Cs, double *Is, int ld)
{
    const eom_tyre_desc *d = ci->desc;
    (void)Ks, (void)Is, (void)ld;
    if (d->relaxation_length == 0)
        Cs[0] = d->cornering_stiffness / ci->speed;
}

/* sigma > 0: the state F, (sigma/V) dF/dt = -F - (C/V) v_lat. */
static int tyre_states(const citem *ci, eomi_state_law *law)
{
    const eom_tyre_desc *d = ci->desc;
    if (d->relaxation_length == 0)
        return 0;
    law[0] = (eomi_state_law){.rate = d->relaxation_length / ci->speed,
                              .self = -1.0,
                              .gain = -d->cornering_stiffness / ci->speed};
    return 1;
}

/* No rows in J, J_nh or H, so no preload and no tangent stiffness. */
const item_rules eomi_tyre_rules = {.set = ROWS_NONE,
                                    .shape = EOM_SHAPE_POINT, /* a contact point */
                                    .compile = compile_tyre,
                                    .elastic = tyre_damping,
                                    .states = tyre_states};
