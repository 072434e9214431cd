/* libeom core: point items: rigid_point, flex_point, nh_point.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * A point item joins body1 and body2 at one location and carries 0..3
 * forces and 0..3 moments: all three, the two normal to its axis, or the
 * one along it.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "core/model.h"

static int compile_point(eomi_model *m, citem *ci, const eom_rigid_point_desc *d, int has_rolling)
{
    int st = eomi_find_body(m, ci, "body1", d->body1, &ci->body[0]);
    if (!st)
        st = eomi_find_body(m, ci, "body2", d->body2, &ci->body[1]);
    if (st)
        return st;
    if (ci->body[0] == ci->body[1])
        return eomi_field_error(m, ci, EOM_ERR_SELF_JOINED, "body2",
                                "the item joins body '%s' to itself", d->body1);
    ci->nb = 2;
    if (d->forces < 0 || d->forces > 3)
        return eomi_field_error(m, ci, EOM_ERR_COUNT, "forces", "must be 0..3, not %d",
                                d->forces);
    if (d->moments < 0 || d->moments > 3)
        return eomi_field_error(m, ci, EOM_ERR_COUNT, "moments", "must be 0..3, not %d",
                                d->moments);
    ci->nf = d->forces;
    ci->nm = d->moments;
    int needs_axis = ci->nf == 1 || ci->nf == 2 || ci->nm == 1 || ci->nm == 2;
    if (needs_axis) {
        st = eomi_unit_axis(m, ci, "axis", d->axis, ci->u);
        if (st)
            return st;
        normal_basis(ci->u, ci->nu);
    } else if (!isnan(d->axis[0]) && v3_norm(d->axis) > 0) {
        /* not needed, but keep it for drawing */
        double n = v3_norm(d->axis);
        for (int i = 0; i < 3; i++)
            ci->u[i] = d->axis[i] / n;
        normal_basis(ci->u, ci->nu);
    }
    if (has_rolling && !isnan(d->rolling_axis[0])) {
        st = eomi_unit_axis(m, ci, "rolling_axis", d->rolling_axis, ci->ur);
        if (st)
            return st;
        ci->rolling = 1;
    }
    eomi_point_radii(m, ci, d->location);
    selection_rows(ci->nf, ci->u, ci->nu, ci->sf);
    selection_rows(ci->nm, ci->u, ci->nu, ci->sm);
    point_line_rows(ci, -1.0);
    return EOM_OK;
}

_Static_assert(offsetof(eom_flex_point_desc, rolling_axis) ==
                       offsetof(eom_rigid_point_desc, rolling_axis) &&
                   offsetof(eom_nh_point_desc, axis) == offsetof(eom_rigid_point_desc, axis),
               "point items share their leading fields");

/* The three descriptors share their leading fields (EOM_POINT_FIELDS), so
 * one reading serves all; only flex and rigid points have rolling_axis. */
static int compile_rigid(eomi_model *m, citem *ci) { return compile_point(m, ci, ci->desc, 1); }
static int compile_flex(eomi_model *m, citem *ci) { return compile_point(m, ci, ci->desc, 1); }
static int compile_nh(eomi_model *m, citem *ci) { return compile_point(m, ci, ci->desc, 0); }

/* Translational stiffness and damping on the force rows, torsional on the
 * moment rows. */
static void flex_elastic(const citem *ci, double *Ks, double *Cs, double *Is, int ld)
{
    const eom_flex_point_desc *d = ci->desc;
    (void)Is;
    for (int k = 0; k < ci->nrows; k++) {
        int t = k < ci->nf ? 0 : 1;
        Ks[(size_t)k * (ld + 1)] = d->stiffness[t];
        Cs[(size_t)k * (ld + 1)] = d->damping[t];
    }
}

/* The carried force f = S_f^T lambda_f and moment mu = S_m^T lambda_m as
 * global vectors. */
int eomi_point_preload(const citem *ci, const double *lam, double *out, eom_preload_kind *kind)
{
    memset(out, 0, 6 * sizeof(double));
    for (int i = 0; i < ci->nf; i++)
        for (int c = 0; c < 3; c++)
            out[c] += ci->sf[i][c] * lam[i];
    for (int i = 0; i < ci->nm; i++)
        for (int c = 0; c < 3; c++)
            out[3 + c] += ci->sm[i][c] * lam[ci->nf + i];
    *kind = EOM_PRELOAD_POINT;
    return 6;
}

const item_rules eomi_rigid_point_rules = {.set = ROWS_CONSTRAINT, .shape = EOM_SHAPE_POINT,
                                           .row_order = 1,
                                           .compile = compile_rigid,
                                           .preload = eomi_point_preload,
                                           .tangent = eomi_point_tangent};
const item_rules eomi_flex_point_rules = {.set = ROWS_DEFLECTION, .shape = EOM_SHAPE_POINT,
                                          .row_order = 1,
                                          .compile = compile_flex,
                                          .elastic = flex_elastic,
                                          .preload = eomi_point_preload,
                                          .tangent = eomi_point_tangent};
/* Nonholonomic rows carry no preload, ever (method.md section 3). */
const item_rules eomi_nh_point_rules = {.set = ROWS_NH, .shape = EOM_SHAPE_POINT, .compile = compile_nh};
