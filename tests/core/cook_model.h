/* Structured meshes of planar triangles (triangle_3 or triangle_5) over a
 * quadrilateral in the xy-plane, each node a body; Cook's membrane.  Used by
 * the triangle tests and by eom-bench (needs only libeom).
 *
 * The quadrilateral P1 P2 P3 P4 (counter-clockwise) is mapped bilinearly
 * from the unit square, so node rows are evenly spaced along every edge:
 * node (i, j), i = 0..nx along P1 -> P2 (and P4 -> P3), j = 0..ny along
 * P1 -> P4 (and P2 -> P3), is body number j (nx + 1) + i, named "n<i>_<j>".
 * Each cell (i, j) is split along its diagonal (i, j)-(i+1, j+1) into the
 * triangles [(i,j), (i+1,j), (i+1,j+1)] and [(i,j), (i+1,j+1), (i,j+1)],
 * counter-clockwise, so their normal is +z and their element axes are the
 * global x and y axes.
 *
 * Supports: the nodes of edge i = 0 (P1-P4) are clamped to the ground
 * (rigid points, 3 forces and 3 moments); every other node has its
 * out-of-plane motions held by a rigid point to the ground: the force along
 * z and the moments about x and y, and for triangle_3 also the moment about
 * z (triangle_3 does not stiffen the drilling rotation; triangle_5 does).
 * The static problem of the remaining in-plane motions is then regular.
 *
 * Masses: density rho, lumped: each node gets rho t A / 3 of each triangle
 * at it (A the triangle's area), i.e. m = rho t a with a its lumped area;
 * its moments of inertia are m a / 6 about all three axes (the polar moment
 * of a square patch of area a), so that every free coordinate has mass and
 * E is regular.
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_COOK_MODEL_H
#define EOM_TEST_COOK_MODEL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eom/eom.h"

typedef struct membrane_opts {
    double P[4][2];       /* corners, counter-clockwise */
    int nx, ny;           /* cells along P1->P2 and along P1->P4 */
    int type;             /* 3: triangle_3, 5: triangle_5 */
    double E, nu, t, rho; /* modulus, Poisson's ratio, thickness, density */
    int clamp_left;       /* clamp the nodes of edge P1-P4 */
    double load_right[2]; /* total force on edge P2-P3, distributed consistently
                             (uniform traction): by length to the segment ends */
} membrane_opts;

static inline int membrane_node(const membrane_opts *o, int i, int j) { return j * (o->nx + 1) + i; }

static inline void membrane_node_xy(const membrane_opts *o, int i, int j, double xy[2])
{
    double s = (double)i / o->nx, r = (double)j / o->ny;
    for (int k = 0; k < 2; k++)
        xy[k] = (1 - s) * (1 - r) * o->P[0][k] + s * (1 - r) * o->P[1][k] + s * r * o->P[2][k] +
                (1 - s) * r * o->P[3][k];
}

/* Node numbers of triangle which (0 or 1) of cell (i, j), counter-clockwise. */
static inline void membrane_triangle(const membrane_opts *o, int i, int j, int which, int c[3])
{
    c[0] = membrane_node(o, i, j);
    c[1] = which ? membrane_node(o, i + 1, j + 1) : membrane_node(o, i + 1, j);
    c[2] = which ? membrane_node(o, i, j + 1) : membrane_node(o, i + 1, j + 1);
}

static inline double membrane_tri_area(const double a[2], const double b[2], const double c[2])
{
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
}

static inline void membrane_name(const membrane_opts *o, int node, char *buf, size_t size)
{
    snprintf(buf, size, "n%d_%d", node % (o->nx + 1), node / (o->nx + 1));
}

static inline eom_system *membrane_build(const membrane_opts *o)
{
    if (o->nx < 1 || o->ny < 1)
        return NULL;
    eom_system *s = eom_system_create("membrane");
    if (!s)
        return NULL;
    int nn = (o->nx + 1) * (o->ny + 1);
    double(*xy)[2] = malloc(sizeof *xy * (size_t)nn);
    double *lump = calloc((size_t)nn, sizeof *lump);
    if (!xy || !lump) {
        free(xy);
        free(lump);
        eom_system_free(s);
        return NULL;
    }
    for (int j = 0; j <= o->ny; j++)
        for (int i = 0; i <= o->nx; i++)
            membrane_node_xy(o, i, j, xy[membrane_node(o, i, j)]);
    for (int j = 0; j < o->ny; j++)
        for (int i = 0; i < o->nx; i++)
            for (int w = 0; w < 2; w++) {
                int c[3];
                membrane_triangle(o, i, j, w, c);
                double a = membrane_tri_area(xy[c[0]], xy[c[1]], xy[c[2]]);
                for (int k = 0; k < 3; k++)
                    lump[c[k]] += a / 3;
            }
    char name[32], n2[32], n3[32];
    for (int k = 0; k < nn; k++) {
        eom_body_desc b;
        eom_body_init(&b);
        membrane_name(o, k, name, sizeof name);
        b.name = name;
        b.mass = o->rho * o->t * lump[k];
        b.location[0] = xy[k][0];
        b.location[1] = xy[k][1];
        b.location[2] = 0;
        for (int a = 0; a < 3; a++)
            b.momentsofinertia[a] = b.mass * lump[k] / 6;
        eom_add_body(s, &b);
    }
    for (int j = 0; j < o->ny; j++)
        for (int i = 0; i < o->nx; i++)
            for (int w = 0; w < 2; w++) {
                int c[3];
                membrane_triangle(o, i, j, w, c);
                char tname[48];
                snprintf(tname, sizeof tname, "t%d_%d%c", i, j, w ? 'b' : 'a');
                membrane_name(o, c[0], name, sizeof name);
                membrane_name(o, c[1], n2, sizeof n2);
                membrane_name(o, c[2], n3, sizeof n3);
                eom_triangle_3_desc d3;
                eom_triangle_5_desc d5;
                eom_triangle_3_init(&d3);
                eom_triangle_5_init(&d5);
#define MEMBRANE_FILL_(d)                                                      \
    do {                                                                       \
        d.name = tname;                                                        \
        d.body1 = name;                                                        \
        d.body2 = n2;                                                          \
        d.body3 = n3;                                                          \
        for (int a = 0; a < 2; a++) {                                          \
            d.location1[a] = xy[c[0]][a];                                      \
            d.location2[a] = xy[c[1]][a];                                      \
            d.location3[a] = xy[c[2]][a];                                      \
        }                                                                      \
        d.location1[2] = d.location2[2] = d.location3[2] = 0;                  \
        d.modulus = o->E;                                                      \
        d.psn_ratio = o->nu;                                                   \
        d.thickness = o->t;                                                    \
    } while (0)
                if (o->type == 5) {
                    MEMBRANE_FILL_(d5);
                    eom_add_triangle_5(s, &d5);
                } else {
                    MEMBRANE_FILL_(d3);
                    eom_add_triangle_3(s, &d3);
                }
#undef MEMBRANE_FILL_
            }
    for (int k = 0; k < nn; k++) {
        int i = k % (o->nx + 1);
        eom_rigid_point_desc r;
        eom_rigid_point_init(&r);
        membrane_name(o, k, name, sizeof name);
        char rname[40];
        r.body1 = name;
        r.body2 = "ground";
        r.location[0] = xy[k][0];
        r.location[1] = xy[k][1];
        r.location[2] = 0;
        if (i == 0 && o->clamp_left) {
            snprintf(rname, sizeof rname, "clamp_%s", name);
            r.forces = 3;
            r.moments = 3;
        } else {
            snprintf(rname, sizeof rname, "plane_%s", name);
            r.forces = 1;
            r.moments = o->type == 5 ? 2 : 3;
            r.axis[0] = 0;
            r.axis[1] = 0;
            r.axis[2] = 1;
        }
        r.name = rname;
        eom_add_rigid_point(s, &r);
    }
    if (o->load_right[0] != 0 || o->load_right[1] != 0) {
        /* ny >= 1 (checked above), but the compiler cannot see it
         * through the calls since: a size it can bound */
        size_t nshare = (size_t)(o->ny > 0 ? o->ny : 0) + 1;
        double len = 0, *share = calloc(nshare, sizeof *share);
        if (share) {
            for (int j = 0; j < o->ny; j++) {
                const double *a = xy[membrane_node(o, o->nx, j)], *b = xy[membrane_node(o, o->nx, j + 1)];
                double l = hypot(b[0] - a[0], b[1] - a[1]);
                share[j] += l / 2;
                share[j + 1] += l / 2;
                len += l;
            }
            for (int j = 0; j <= o->ny; j++) {
                int k = membrane_node(o, o->nx, j);
                eom_load_desc l;
                eom_load_init(&l);
                membrane_name(o, k, name, sizeof name);
                char lname[40];
                snprintf(lname, sizeof lname, "load_%s", name);
                l.name = lname;
                l.body = name;
                l.location[0] = xy[k][0];
                l.location[1] = xy[k][1];
                l.location[2] = 0;
                l.force[0] = o->load_right[0] * share[j] / len;
                l.force[1] = o->load_right[1] * share[j] / len;
                l.force[2] = 0;
                eom_add_load(s, &l);
            }
            free(share);
        }
    }
    free(xy);
    free(lump);
    return s;
}

/* Cook's membrane: corners (0,0), (48,44), (48,60), (0,44), n x n cells,
 * left edge clamped, unit total vertical shear on the right edge, E = 1,
 * nu = 1/3, thickness 1, density 1.  The tip point (48, 52) is node
 * (n, n/2) (n even): body cook_tip(n). */
static inline membrane_opts cook_opts(int n, int type)
{
    membrane_opts o = {{{0, 0}, {48, 44}, {48, 60}, {0, 44}}, n, n, type, 1.0, 1.0 / 3, 1.0, 1.0,
                       1, {0, 1}};
    return o;
}

static inline int cook_tip(int n) { return (n / 2) * (n + 1) + n; }

static inline eom_system *cook_build(int n, int type /* 3 or 5 */)
{
    membrane_opts o = cook_opts(n, type);
    return membrane_build(&o);
}

#endif
