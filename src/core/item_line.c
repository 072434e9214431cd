/* libeom core: two-point items: spring, link, actuator, sensor, beam.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * All join location1 on body1 to location2 on body2 along u = (l2 - l1)/L.
 * With twist 0 they carry one force along u, with twist 1 one moment
 * about u.  A beam carries the two shear forces and bending moments normal
 * to u, reduced to four deformations (method.md section 3).
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "core/model.h"

int eomi_line_geometry(eomi_model *m, citem *ci, const char *b1, const char *b2,
                       const double l1[3], const double l2[3])
{
    int st = eomi_find_body(m, ci, "body1", b1, &ci->body[0]);
    if (!st)
        st = eomi_find_body(m, ci, "body2", b2, &ci->body[1]);
    if (st)
        return st;
    if (ci->body[0] == ci->body[1])
        return eomi_field_error(m, ci, EOM_ERR_SELF_JOINED, "body2",
                                "the item joins body '%s' to itself", b1);
    ci->nb = 2;
    double d[3];
    v3_sub(l2, l1, d);
    ci->len = v3_norm(d);
    double size = fmax(v3_norm(l1), v3_norm(l2));
    if (!(ci->len > 1e-12 * size) || ci->len == 0.0)
        return eomi_field_error(m, ci, EOM_ERR_ZERO_LENGTH, "location2",
                                "location2 coincides with location1 (zero length)");
    for (int i = 0; i < 3; i++)
        ci->u[i] = d[i] / ci->len;
    normal_basis(ci->u, ci->nu);
    memcpy(ci->loc[0], l1, sizeof ci->loc[0]);
    memcpy(ci->loc[1], l2, sizeof ci->loc[1]);
    for (int b = 0; b < 2; b++) {
        const double *c = ci->body[b] < m->nbody ? m->bodies[ci->body[b]].loc : (double[3]){0, 0, 0};
        v3_sub(ci->loc[b], c, ci->r[b]);
    }
    return EOM_OK;
}

/* One force along u (twist 0) or one moment about u (twist 1). */
static int line_rows(eomi_model *m, citem *ci, int twist)
{
    if (twist != 0 && twist != 1)
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "twist", "must be 0 or 1, not %d",
                                twist);
    ci->nf = twist ? 0 : 1;
    ci->nm = twist ? 1 : 0;
    selection_rows(ci->nf, ci->u, ci->nu, ci->sf);
    selection_rows(ci->nm, ci->u, ci->nu, ci->sm);
    point_line_rows(ci, -1.0);
    return EOM_OK;
}

#define SAME_PREFIX(T, U)                                                      \
    (offsetof(T, body1) == offsetof(U, body1) && offsetof(T, body2) == offsetof(U, body2) &&  \
     offsetof(T, location1) == offsetof(U, location1) &&                       \
     offsetof(T, location2) == offsetof(U, location2))
_Static_assert(SAME_PREFIX(eom_spring_desc, eom_link_desc) &&
                   SAME_PREFIX(eom_actuator_desc, eom_link_desc) &&
                   SAME_PREFIX(eom_coordinate_desc, eom_link_desc),
               "line items share their leading fields");

/* Springs, links, actuators and coordinates: their descriptors all begin
 * with body1, body2, location1, location2 (eom_items.h), read through the
 * link's layout; each type passes its own twist. */
int eomi_compile_line(eomi_model *m, citem *ci, int twist)
{
    const eom_link_desc *d = ci->desc;
    int st = eomi_line_geometry(m, ci, d->body1, d->body2, d->location1, d->location2);
    return st ? st : line_rows(m, ci, twist);
}

static int compile_spring(eomi_model *m, citem *ci)
{
    return eomi_compile_line(m, ci, ((const eom_spring_desc *)ci->desc)->twist);
}

static int compile_link(eomi_model *m, citem *ci)
{
    return eomi_compile_line(m, ci, ((const eom_link_desc *)ci->desc)->twist);
}

static int compile_actuator(eomi_model *m, citem *ci)
{
    return eomi_compile_line(m, ci, ((const eom_actuator_desc *)ci->desc)->twist);
}

static int compile_sensor(eomi_model *m, citem *ci)
{
    const eom_sensor_desc *d = ci->desc;
    int st = eomi_line_geometry(m, ci, d->body1, d->body2, d->location1, d->location2);
    if (st)
        return st;
    if (d->order < 1 || d->order > 3)
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "order",
                                "must be 1 (position), 2 (velocity) or 3 (acceleration), not %d",
                                d->order);
    if (d->frame != 0 && d->frame != 1)
        return eomi_field_error(m, ci, EOM_ERR_INVALID_VALUE, "frame",
                                "must be 1 (global) or 0 (local), not %d", d->frame);
    if (d->order == 1 && d->frame == 0)
        return eomi_field_error(m, ci, EOM_ERR_UNDEFINED_OUTPUT, "frame",
                                "a position in the local frame (order 1, frame 0) is not defined");
    return line_rows(m, ci, d->twist);
}

/* The 4 beam deformations from the 8 end motions (columns t1a t1b p1a p1b
 * t2a t2b p2a p2b: translations along nu1, nu2 and rotations about them). */
static void beam_deformation(double l, double D[4][8])
{
    const double d[4][8] = {{0, 0, 0, -1, 0, 0, 0, 1},
                            {2 / l, 0, 0, 1, -2 / l, 0, 0, 1},
                            {0, 0, -1, 0, 0, 0, 1, 0},
                            {0, 2 / l, -1, 0, 0, -2 / l, -1, 0}};
    memcpy(D, d, sizeof d);
}

/* Beam: 8 end motions (translations along nu1, nu2, then rotations about
 * nu1, nu2 at each end), reduced to the 4 deformations whose stiffness is
 * diag(k, 3k, k, 3k): the exact Euler-Bernoulli stiffness, diagonalised. */
static int compile_beam(eomi_model *m, citem *ci)
{
    const eom_beam_desc *d = ci->desc;
    int st = eomi_line_geometry(m, ci, d->body1, d->body2, d->location1, d->location2);
    if (st)
        return st;
    ci->nf = ci->nm = 2;
    selection_rows(2, ci->u, ci->nu, ci->sf);
    selection_rows(2, ci->u, ci->nu, ci->sm);
    point_line_rows(ci, 1.0); /* end motions of both bodies, both positive */
    double e[2][4][6];
    for (int b = 0; b < 2; b++)
        memcpy(e[b], ci->G[b], sizeof e[b]);
    double D[4][8];
    beam_deformation(ci->len, D);
    memset(ci->G, 0, sizeof ci->G);
    for (int b = 0; b < 2; b++)
        for (int i = 0; i < 4; i++)
            for (int c = 0; c < 6; c++) {
                double s = 0;
                for (int k = 0; k < 4; k++)
                    s += D[i][4 * b + k] * e[b][k][c];
                ci->G[b][i][c] = s;
            }
    ci->nrows = 4;
    return EOM_OK;
}

static void spring_elastic(const citem *ci, double *Ks, double *Cs, double *Is, int ld)
{
    const eom_spring_desc *d = ci->desc;
    (void)ld;
    Ks[0] = d->stiffness;
    Cs[0] = d->damping;
    Is[0] = d->inertia;
}

static void beam_elastic(const citem *ci, double *Ks, double *Cs, double *Is, int ld)
{
    const eom_beam_desc *d = ci->desc;
    const double f[4] = {1, 3, 1, 3};
    (void)Cs;
    (void)Is;
    for (int k = 0; k < 4; k++)
        Ks[(size_t)k * (ld + 1)] = f[k] * d->stiffness;
}

/* Springs and links: the tension (the moment, with twist). */
int eomi_tension_preload(const citem *ci, const double *lam, double *out, eom_preload_kind *kind)
{
    (void)ci;
    out[0] = lam[0];
    *kind = EOM_PRELOAD_TENSION;
    return 1;
}

/* Beams: the end loads D^T lambda in (t1a t1b p1a p1b t2a t2b p2a p2b),
 * then as vectors: shear force and bending moment at each end. */
static int beam_preload(const citem *ci, const double *lam, double *out, eom_preload_kind *kind)
{
    double D[4][8];
    beam_deformation(ci->len, D);
    double end[8];
    for (int j = 0; j < 8; j++) {
        end[j] = 0;
        for (int i = 0; i < 4; i++)
            end[j] += D[i][j] * lam[i];
    }
    for (int v = 0; v < 4; v++)
        for (int c = 0; c < 3; c++)
            out[3 * v + c] = end[2 * v] * ci->nu[0][c] + end[2 * v + 1] * ci->nu[1][c];
    *kind = EOM_PRELOAD_BEAM;
    return 12;
}

/* A spring's preload may be given (unset: computed). */
static int spring_given_preload(const citem *ci, double *value, double *stiffness)
{
    const eom_spring_desc *d = ci->desc;
    *value = d->preload;
    *stiffness = d->stiffness;
    return !isnan(d->preload);
}

const item_rules eomi_spring_rules = {.set = ROWS_DEFLECTION, .shape = EOM_SHAPE_LINE,
                                      .row_order = 0,
                                      .compile = compile_spring,
                                      .elastic = spring_elastic,
                                      .preload = eomi_tension_preload,
                                      .tangent = eomi_line_tangent,
                                      .given_preload = spring_given_preload};
const item_rules eomi_link_rules = {.set = ROWS_CONSTRAINT, .shape = EOM_SHAPE_LINE,
                                    .row_order = 0,
                                    .compile = compile_link,
                                    .preload = eomi_tension_preload,
                                    .tangent = eomi_line_tangent};
const item_rules eomi_actuator_rules = {.set = ROWS_ACTUATOR, .shape = EOM_SHAPE_LINE, .compile = compile_actuator};
const item_rules eomi_sensor_rules = {.set = ROWS_SENSOR, .shape = EOM_SHAPE_MEASUREMENT, .compile = compile_sensor};
/* A beam's shear forces and bending moments give no tangent stiffness in
 * the method (method.md section 6 covers lines and points only). */
const item_rules eomi_beam_rules = {.set = ROWS_DEFLECTION, .shape = EOM_SHAPE_LINE,
                                    .row_order = 2,
                                    .compile = compile_beam,
                                    .elastic = beam_elastic,
                                    .preload = beam_preload,
                                    .tangent = eomi_no_tangent};
