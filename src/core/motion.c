/* libeom core: the reference motion against the constraints.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The linearisation is about a steady reference motion (body velocities v
 * and angular velocities w).  A constraint row G (method.md section 3)
 * applied to those velocities gives the relative velocity, in the carried
 * directions, of the point of body1 at the item's location with respect to
 * the point of body2 there: it must vanish, or the constraint slides while
 * it claims to hold (a rolling wheel spinning the wrong way).
 *
 * One kind of item is exempt from the force rows' test: a "speed holder",
 * whose force rows have no rotation columns for any moving body (the
 * item sits on the mass centre, or on the line through it along each
 * force).  Its rows relate only the translations of mass centres, so they
 * hold the perturbation of a steady relative speed -- the EoM idiom for
 * "ride at constant speed" (the bicycle's and the yaw-plane model's
 * 'speed' points).  Its moment rows are still checked.  Every other row
 * must be met to the relative tolerance (docs/method.md).
 *
 * Steady means more than a zero relative velocity now: with every v and w
 * constant, the points a constraint joins must stay joined, so their
 * relative acceleration in the held directions must vanish too.  A body
 * spinning about an axis away from its mass centre fails it (its centre
 * would move on a circle, its velocity would not be constant): two halves
 * of a spinning rotor welded off its axis linearised with EOM_OK and roots
 * 6 % off.  That second test covers the force rows of links and of rigid
 * points that do not slide (docs/method.md).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "core/model.h"
#include "linalg/la.h"

/* Relative size of a violation, against the velocity terms of the rows. */
#define MOTION_RTOL 1e-6

/* Relative size below which a force row has no rotation columns. */
#define HOLDER_RTOL 1e-9

static void body_motion(const eomi_model *m, int b, const double **v, const double **w)
{
    static const double zero[3] = {0, 0, 0};
    *v = b < m->nbody ? m->bodies[b].v : zero;
    *w = b < m->nbody ? m->bodies[b].w : zero;
}

/* The force rows of ci carry no rotation of a moving body: for each body
 * b off the ground, every force direction s has s x r_b = 0. */
static int speed_holder(const eomi_model *m, const citem *ci)
{
    for (int b = 0; b < ci->nb; b++) {
        if (ci->body[b] >= m->nbody)
            continue;
        double size = fmax(v3_norm(ci->loc[b]), v3_norm(m->bodies[ci->body[b]].loc));
        for (int r = 0; r < ci->nf; r++) {
            double sr[3];
            v3_cross(ci->sf[r], ci->r[b], sr);
            if (v3_norm(sr) > HOLDER_RTOL * size)
                return 0;
        }
    }
    return 1;
}

/* The relative velocity G [v; w] that the rows of ci forbid, as norms over
 * the force rows and over the moment rows (the selection rows are
 * orthonormal, so the norms do not depend on the basis chosen normal to
 * the axis), and the sizes of the velocity terms they are judged by. */
static void forbidden_motion(const eomi_model *m, const citem *ci, double size[2],
                             double scale[2])
{
    double row[MAX_ITEM_ROWS] = {0};
    scale[0] = scale[1] = 0;
    for (int b = 0; b < ci->nb; b++) {
        const double *v, *w;
        body_motion(m, ci->body[b], &v, &w);
        double wr[3];
        v3_cross(w, ci->r[b], wr);
        scale[0] += v3_norm(v) + v3_norm(wr);
        scale[1] += v3_norm(w);
        for (int r = 0; r < ci->nrows; r++)
            for (int c = 0; c < 3; c++)
                row[r] += ci->G[b][r][c] * v[c] + ci->G[b][r][3 + c] * w[c];
    }
    size[0] = size[1] = 0;
    for (int r = 0; r < ci->nrows; r++)
        size[r >= ci->nf] += row[r] * row[r];
    /* scaled sums where the plain ones leave the range: velocities of
     * 1e300 made both the violation and its scale infinite, and so no
     * violation */
    size[0] = la_norm_plain(sqrt(size[0])) ? sqrt(size[0]) : la_row_norm(ci->nf, row, 1);
    size[1] = la_norm_plain(sqrt(size[1])) ? sqrt(size[1])
                                           : la_row_norm(ci->nrows - ci->nf, row + ci->nf, 1);
}

/* 1 when the reference motion breaks ci; *rel the violation relative to
 * the velocity terms. */
static int violates(const eomi_model *m, const citem *ci, double size[2], double *rel)
{
    double scale[2];
    forbidden_motion(m, ci, size, scale);
    if (speed_holder(m, ci))
        size[0] = 0;
    *rel = 0;
    int bad = 0;
    for (int k = 0; k < 2; k++) {
        bad |= size[k] > MOTION_RTOL * scale[k];
        if (scale[k] > 0)
            *rel = fmax(*rel, size[k] / scale[k]);
    }
    return bad;
}

/* |a| without v3_norm's range care: the steadiness test's sums out of
 * the range end as no verdict (forbidden_acceleration), and it runs on
 * every hinge of every linearisation. */
static double plain_norm(const double a[3]) { return sqrt(v3_dot(a, a)); }

/* The acceleration of the point of body b at arm r when v and w stay
 * constant, w x (w x r), with w taken as unit w (so that spins far out of
 * the range give no overflow: both sides of the test scale by unit^2);
 * its size, |w|^2 times the arm or the model's size (extent), whichever
 * is larger, added to *scale: an axis that misses a mass centre by the
 * round-off of the coordinates typed is no violation (relative to the arm
 * alone, any miss would be one). */
static void point_acceleration(const eomi_model *m, int b, const double r[3], double unit,
                               double extent, double a[3], double *scale)
{
    const double *v, *w;
    body_motion(m, b, &v, &w);
    double wu[3] = {w[0] * unit, w[1] * unit, w[2] * unit}, wr[3], wn = plain_norm(wu);
    v3_cross(wu, r, wr);
    v3_cross(wu, wr, a);
    *scale += wn * wn * fmax(plain_norm(r), extent);
}

/* The relative velocity of the points of ci's two bodies at their
 * locations (all three directions), and the size of its terms. */
static void point_velocity(const eomi_model *m, const citem *ci, double dv[3], double *scale)
{
    dv[0] = dv[1] = dv[2] = 0;
    *scale = 0;
    for (int b = 0; b < 2; b++) {
        const double *v, *w;
        body_motion(m, ci->body[b], &v, &w);
        double wr[3];
        v3_cross(w, ci->r[b], wr);
        for (int c = 0; c < 3; c++)
            dv[c] += (b ? -1 : 1) * (v[c] + wr[c]);
        *scale += plain_norm(v) + plain_norm(wr);
    }
}

/* The relative acceleration, in ci's force rows, of the points it joins
 * when every body keeps its v and w (norm over the rows), relative to the
 * terms that make it up; 0 where the test does not apply: rows of a
 * rolling contact (its point is not a material one), of a speed holder,
 * moment rows (with w constant, a hinge's axis only turns where its
 * body's w does, not tested), and a point that slides (its point on body2
 * changes).  A link's length has the extra term |dv normal to the line|^2
 * / length of its turning line.  Computed in units of the larger spin. */
static double forbidden_acceleration(const eomi_model *m, const citem *ci, double extent)
{
    int line = ci->len > 0;
    if (ci->set != ROWS_CONSTRAINT || ci->rolling || ci->nb != 2 || ci->nf == 0 ||
        (!line && ci->nm == 0) || speed_holder(m, ci))
        return 0;
    double dv[3], vscale, a[2][3], scale = 0, top = 0;
    point_velocity(m, ci, dv, &vscale);
    if (!line && plain_norm(dv) > MOTION_RTOL * vscale)
        return 0;
    for (int b = 0; b < 2; b++) {
        const double *v, *w;
        body_motion(m, ci->body[b], &v, &w);
        top = fmax(top, v3_norm(w)); /* in range: it sets the unit */
    }
    double unit = top > 0 && top <= DBL_MAX ? 1 / top : 1;
    for (int b = 0; b < 2; b++)
        point_acceleration(m, ci->body[b], ci->r[b], unit, extent, a[b], &scale);
    double turn = 0;
    if (line) {
        double along = v3_dot(dv, ci->u), normal[3];
        for (int c = 0; c < 3; c++)
            normal[c] = (dv[c] - along * ci->u[c]) * unit;
        turn = v3_dot(normal, normal) / ci->len;
        scale += turn;
    }
    double sum = 0;
    for (int r = 0; r < ci->nf; r++) {
        /* a link's u runs from body1's end to body2's: its length's second
         * derivative is turn + u . (a2 - a1) */
        double acc = line ? turn : 0;
        for (int b = 0; b < 2; b++)
            acc += (b ? 1 : -1) * v3_dot(ci->sf[r], a[b]);
        sum += acc * acc;
    }
    /* out of range (or NaN): no verdict from it */
    double rel = scale > 0 ? sqrt(sum) / scale : 0;
    return isfinite(rel) ? rel : 0;
}

static const char *body_label(const eomi_model *m, int b)
{
    return b < m->nbody ? m->bodies[b].name : "ground";
}

int eomi_check_reference_motion(const eomi_model *m)
{
    double extent = -1; /* the model's size, found when first needed */
    for (int i = 0; i < m->nitems; i++) {
        const citem *ci = &m->items[i];
        if (ci->set != ROWS_CONSTRAINT && ci->set != ROWS_NH)
            continue;
        double size[2], rel;
        char label[EOMI_LABEL_SIZE];
        if (!violates(m, ci, size, &rel)) {
            /* judged against the arms first: the size only enlarges the
             * scale, so a motion steady against its arms is steady */
            double acc = forbidden_acceleration(m, ci, 0);
            if (acc > MOTION_RTOL && extent < 0)
                extent = eomi_model_extent(m);
            if (acc > MOTION_RTOL)
                acc = forbidden_acceleration(m, ci, extent);
            if (acc <= MOTION_RTOL)
                continue;
            return eomi_error(m->sys, EOM_ERR_INVALID_VALUE,
                              "%s: the reference motion of bodies '%s' and '%s' is not steady at "
                              "this constraint: with their velocity and angular_velocity kept, "
                              "its points would accelerate apart in the directions it holds "
                              "(%.2g of the acceleration terms involved): a body can spin "
                              "steadily only about an axis through its mass centre",
                              eomi_citem_label(m, ci, label, sizeof label),
                              body_label(m, ci->body[0]), body_label(m, ci->body[1]), acc);
        }
        return eomi_error(m->sys, EOM_ERR_INVALID_VALUE,
                          "%s: the reference motion of bodies '%s' and '%s' violates this "
                          "constraint: their points at its location move apart in the directions "
                          "it holds (relative velocity %.6g, relative angular velocity %.6g; %.2g of the velocities "
                          "involved): check the signs and sizes of their velocity and "
                          "angular_velocity",
                          eomi_citem_label(m, ci, label, sizeof label),
                          body_label(m, ci->body[0]), body_label(m, ci->body[1]), size[0], size[1],
                          rel);
    }
    return EOM_OK;
}
