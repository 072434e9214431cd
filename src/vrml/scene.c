/* libeom-vrml: the geometric scene of a system (bodies, connectors, points,
 * triangles), its bounding box, body sizes and the "up" direction.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/item_field.h"
#include "internal.h"

static int by_name_order(const void *a, const void *b)
{
    return strcmp((*(const vr_body *const *)a)->name, (*(const vr_body *const *)b)->name);
}

static int name_vs_body(const void *key, const void *elem)
{
    return strcmp(key, (*(const vr_body *const *)elem)->name);
}

/* Sorts the bodies by name (their names are unique: the system
 * linearised), so that every item finds its bodies in log time and the
 * scene is built in O(items log bodies).  0, or -1 when out of memory. */
static int index_bodies(vr_scene *sc)
{
    sc->by_name = malloc((size_t)sc->nb * sizeof *sc->by_name);
    if (!sc->by_name)
        return -1;
    for (int i = 0; i < sc->nb; i++)
        sc->by_name[i] = &sc->bodies[i];
    qsort(sc->by_name, (size_t)sc->nb, sizeof *sc->by_name, by_name_order);
    return 0;
}

/* The index of the body called name, VR_GROUND for the ground (or no
 * name), -2 for none. */
static int body_index(const vr_scene *sc, const char *name)
{
    if (!name || strcmp(name, "ground") == 0)
        return VR_GROUND;
    const vr_body *const *hit =
        bsearch(name, sc->by_name, (size_t)sc->nb, sizeof *sc->by_name, name_vs_body);
    return hit ? (int)(*hit - sc->bodies) : -2;
}

static int finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static void grow_box(vr_scene *sc, const double p[3])
{
    if (!finite3(p))
        return;
    for (int j = 0; j < 3; j++) {
        if (p[j] < sc->lo[j])
            sc->lo[j] = p[j];
        if (p[j] > sc->hi[j])
            sc->hi[j] = p[j];
    }
}

/* Eigen-decomposition of a symmetric 3x3 matrix (row-major) by cyclic
 * Jacobi rotations: values in d, vectors as the columns of V. */
static void sym3_eigen(const double A_in[9], double d[3], double V[9])
{
    double A[9];
    memcpy(A, A_in, sizeof A);
    for (int i = 0; i < 9; i++)
        V[i] = (i % 4 == 0) ? 1 : 0;
    for (int sweep = 0; sweep < 50; sweep++) {
        double off = fabs(A[1]) + fabs(A[2]) + fabs(A[5]);
        double scale = fabs(A[0]) + fabs(A[4]) + fabs(A[8]);
        if (off <= 1e-15 * scale || off == 0)
            break;
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                double apq = A[3 * p + q];
                if (apq == 0)
                    continue;
                double theta = (A[3 * q + q] - A[3 * p + p]) / (2 * apq);
                double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 3; k++) { /* A = A G */
                    double akp = A[3 * k + p], akq = A[3 * k + q];
                    A[3 * k + p] = c * akp - s * akq;
                    A[3 * k + q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; k++) { /* A = G^T A */
                    double apk = A[3 * p + k], aqk = A[3 * q + k];
                    A[3 * p + k] = c * apk - s * aqk;
                    A[3 * q + k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 3; k++) {
                    double vkp = V[3 * k + p], vkq = V[3 * k + q];
                    V[3 * k + p] = c * vkp - s * vkq;
                    V[3 * k + q] = s * vkp + c * vkq;
                }
            }
    }
    d[0] = A[0], d[1] = A[4], d[2] = A[8];
    /* A proper rotation, so that it can be written as axis and angle. */
    double c0[3] = {V[0], V[3], V[6]}, c1[3] = {V[1], V[4], V[7]}, c2[3] = {V[2], V[5], V[8]};
    double x[3];
    vr_cross(c0, c1, x);
    if (vr_dot(x, c2) < 0)
        for (int k = 0; k < 3; k++)
            V[3 * k + 2] = -V[3 * k + 2];
}

/* Semi-axes of the uniform solid ellipsoid with the body's mass and
 * principal moments: I1 = m (b^2 + c^2) / 5 ... */
static void size_body(vr_body *b, const eom_body_desc *d)
{
    b->from_inertia = 0;
    b->radius = 0;
    for (int i = 0; i < 9; i++)
        b->axes[i] = (i % 4 == 0) ? 1 : 0;
    if (!(d->mass > 0) || !isfinite(d->mass) || !finite3(d->momentsofinertia) ||
        !finite3(d->productsofinertia))
        return;
    const double *I = d->momentsofinertia, *P = d->productsofinertia;
    /* Products are positive integrals (Ixy = int x y dm): the tensor has
     * -Ixy off the diagonal. */
    double J[9] = {I[0], -P[0], -P[2], -P[0], I[1], -P[1], -P[2], -P[1], I[2]};
    double lam[3], V[9];
    sym3_eigen(J, lam, V);
    double a2[3], amax2 = 0;
    for (int i = 0; i < 3; i++) {
        a2[i] = 2.5 / d->mass * (lam[(i + 1) % 3] + lam[(i + 2) % 3] - lam[i]);
        if (a2[i] > amax2)
            amax2 = a2[i];
    }
    if (!(amax2 > 0))
        return;
    double amax = sqrt(amax2);
    for (int i = 0; i < 3; i++) {
        double a = a2[i] > 0 ? sqrt(a2[i]) : 0;
        /* A thin disc (a wheel) stays visible edge-on. */
        b->semi[i] = a > 0.12 * amax ? a : 0.12 * amax;
    }
    memcpy(b->axes, V, sizeof V);
    b->radius = amax;
    b->from_inertia = 1;
}

static void *grow(void *p, int n, size_t size, int *cap)
{
    if (n < *cap)
        return p;
    int nc = *cap ? 2 * *cap : 8;
    void *q = realloc(p, (size_t)nc * size);
    if (q)
        *cap = nc;
    return q;
}

static void choose_frame(vr_scene *sc, const eom_system *sys)
{
    double up[3] = {0, 0, 0};
    if (finite3(sc->o.up) && vr_norm(sc->o.up) > 0) {
        memcpy(up, sc->o.up, sizeof up);
    } else {
        int n = eom_system_item_count(sys);
        for (int i = 0; i < n; i++) {
            int type;
            const void *it = eom_system_item(sys, i, &type);
            if (type != EOM_ITEM_WEIGHT)
                continue;
            const eom_weight_desc *w = it;
            double g[3] = {0, 0, -9.81};
            if (finite3(w->g))
                memcpy(g, w->g, sizeof g);
            for (int j = 0; j < 3; j++)
                up[j] -= g[j];
        }
        if (!(vr_norm(up) > 0))
            up[0] = 0, up[1] = 0, up[2] = 1;
    }
    double nu = vr_norm(up);
    for (int j = 0; j < 3; j++)
        sc->up[j] = up[j] / nu;
    /* World x: the first model axis (x, then y, then z) that is not close
     * to up, made horizontal; world y: up; world z = x cross y. */
    double e1[3] = {0, 0, 0};
    for (int a = 0; a < 3; a++) {
        double t[3] = {0, 0, 0};
        t[a] = 1;
        double u = vr_dot(t, sc->up);
        if (fabs(u) < 0.9) {
            for (int j = 0; j < 3; j++)
                e1[j] = t[j] - u * sc->up[j];
            break;
        }
    }
    double n1 = vr_norm(e1);
    for (int j = 0; j < 3; j++)
        e1[j] /= n1;
    double e3[3];
    vr_cross(e1, sc->up, e3);
    for (int j = 0; j < 3; j++) {
        sc->W[j] = e1[j];
        sc->W[3 + j] = sc->up[j];
        sc->W[6 + j] = e3[j];
    }
}

void vr_scene_free(vr_scene *sc)
{
    free(sc->bodies);
    free(sc->by_name);
    free(sc->anchors);
    free(sc->conns);
    free(sc->points);
    free(sc->tris);
    memset(sc, 0, sizeof *sc);
}

/* ---- Body points a mode moves ------------------------------------------ */

static int add_anchor(vr_scene *sc, const char *body, const double *p, int *cap)
{
    int b = body_index(sc, body);
    if (b < 0 || !p || !finite3(p))
        return 0; /* the ground does not move; bad names were reported */
    vr_anchor *as = grow(sc->anchors, sc->na, sizeof *as, cap);
    if (!as)
        return -1;
    sc->anchors = as;
    vr_anchor *a = &as[sc->na++];
    a->body = b;
    for (int j = 0; j < 3; j++)
        a->r[j] = p[j] - sc->bodies[b].c[j];
    return 0;
}

/* Every location of every drawn item, on each body it belongs to: the
 * ends of lines and measurements, a point on both its bodies, the corners
 * of triangles.  -1 when out of memory. */
static int collect_anchors(vr_scene *sc, const eom_system *sys)
{
    static const char *const body_field[3] = {"body1", "body2", "body3"};
    static const char *const numbered[3] = {"location1", "location2", "location3"};
    int cap = 0, n = eom_system_item_count(sys);
    for (int i = 0; i < n; i++) {
        int type, ends = 0, shared = 0;
        const void *it = eom_system_item(sys, i, &type);
        switch (eom_item_class(type)) {
        case EOM_SHAPE_LINE:
        case EOM_SHAPE_MEASUREMENT: ends = 2; break;
        case EOM_SHAPE_POINT: ends = 2, shared = 1; break;
        case EOM_SHAPE_TRIANGLE: ends = 3; break;
        default: break;
        }
        for (int e = 0; e < ends; e++) {
            const double *p = eomb_item_field(it, type, shared ? "location" : numbered[e],
                                              EOM_FIELD_VEC3);
            if (add_anchor(sc, eomb_item_text(it, type, body_field[e]), p, &cap))
                return -1;
        }
    }
    return 0;
}

/* ---- Wheels ------------------------------------------------------------- */


/* The unit vector of v into out; 0 when v is zero or not finite. */
static int unit(const double *v, double out[3])
{
    double n = v && finite3(v) ? vr_norm(v) : 0;
    if (!(n > 0))
        return 0;
    for (int j = 0; j < 3; j++)
        out[j] = v[j] / n;
    return 1;
}

/* The axle of the rolling contact item `it` on its body1 b: the item's
 * rolling_axis; for an nh_point (no slip) the body's reference angular
 * velocity, else the nh_point's axis, taken only when normal to the
 * radius r (a lateral no-slip direction).  0 when the item is no rolling
 * contact. */
static int contact_axle(const vr_body *b, const void *it, int type, const double r[3],
                        double axle[3])
{
    if (type == EOM_ITEM_RIGID_POINT || type == EOM_ITEM_FLEX_POINT)
        return unit(eomb_item_field(it, type, "rolling_axis", EOM_FIELD_VEC3), axle);
    if (type != EOM_ITEM_NH_POINT)
        return 0;
    if (!unit(b->desc->angular_velocity, axle) &&
        !unit(eomb_item_field(it, type, "axis", EOM_FIELD_VEC3), axle))
        return 0;
    return fabs(vr_dot(axle, r)) <= 1e-6 * vr_norm(r);
}

/* Bodies that roll are drawn as discs: body1 of a rolling contact (a
 * rigid or flex point with a rolling_axis, or an nh_point) whose contact
 * point lies at least WHEEL_MIN_RADIUS * D from the mass centre, normal
 * to the axle; the radius is that distance.  The first such item of a
 * body decides. */
#define WHEEL_MIN_RADIUS 0.01
static void find_wheels(vr_scene *sc, const eom_system *sys)
{
    int n = eom_system_item_count(sys);
    for (int i = 0; i < n; i++) {
        int type;
        const void *it = eom_system_item(sys, i, &type);
        const double *loc = eomb_item_field(it, type, "location", EOM_FIELD_VEC3);
        int b = body_index(sc, eomb_item_text(it, type, "body1"));
        if (eom_item_class(type) != EOM_SHAPE_POINT || b < 0 || sc->bodies[b].wheel || !loc ||
            !finite3(loc))
            continue;
        vr_body *w = &sc->bodies[b];
        double r[3] = {loc[0] - w->c[0], loc[1] - w->c[1], loc[2] - w->c[2]}, axle[3];
        if (!contact_axle(w, it, type, r, axle))
            continue;
        double along = vr_dot(r, axle), radial[3];
        for (int j = 0; j < 3; j++)
            radial[j] = r[j] - along * axle[j];
        double R = vr_norm(radial);
        if (!(R >= WHEEL_MIN_RADIUS * sc->diag))
            continue;
        w->wheel = 1;
        memcpy(w->wheel_axis, axle, sizeof axle);
        w->radius = R;
    }
}

#define NOMEM()                                                                \
    do {                                                                       \
        vr_scene_free(sc);                                                     \
        return vr_fail(m, EOM_ERR_NOMEM, "vrml: out of memory");               \
    } while (0)

static int bad_body(const vr_msg *m, int item, const char *name)
{
    return vr_fail(m, EOM_ERR_ARGUMENT,
                   "vrml: item %d names body '%s', which is not in the result", item + 1,
                   name ? name : "(null)");
}

/* How a line or measurement item is drawn. */
static vr_conn_kind conn_kind(int type)
{
    switch (type) {
    case EOM_ITEM_SPRING: return VR_SPRING;
    case EOM_ITEM_LINK: return VR_LINK;
    case EOM_ITEM_BEAM: return VR_BEAM;
    case EOM_ITEM_ACTUATOR: return VR_ACTUATOR;
    case EOM_ITEM_SENSOR: return VR_SENSOR;
    default: /* a new type: by its class */
        return eom_item_class(type) == EOM_SHAPE_MEASUREMENT ? VR_SENSOR : VR_LINK;
    }
}

/* "<name> (<caption>)", or the name alone. */
static void scene_title(vr_scene *sc, const char *name, const char *caption)
{
    if (caption && caption[0])
        snprintf(sc->title, sizeof sc->title, "%.100s (%.60s)", name ? name : "", caption);
    else
        snprintf(sc->title, sizeof sc->title, "%.160s", name ? name : "");
}

int vr_scene_build(const eom_system *sys, const eom_result *res, const eom_vrml_options *o,
                   const vr_msg *m, vr_scene *sc)
{
    memset(sc, 0, sizeof *sc);
    sc->o = *o;
    sc->msg = *m;
    scene_title(sc, eom_system_name(sys), o->caption);
    int nitems = eom_system_item_count(sys);
    int nres = eom_result_dimension(res, EOM_DIM_BODIES);
    int capb = 0, capc = 0, capp = 0, capt = 0;
    for (int j = 0; j < 3; j++)
        sc->lo[j] = INFINITY, sc->hi[j] = -INFINITY;

    /* Bodies first, in item order: the order of the result's bodies. */
    for (int i = 0; i < nitems; i++) {
        int type;
        const void *it = eom_system_item(sys, i, &type);
        if (type != EOM_ITEM_BODY)
            continue;
        const eom_body_desc *d = it;
        if (sc->nb >= nres || !d->name || !eom_result_body_name(res, sc->nb) ||
            strcmp(eom_result_body_name(res, sc->nb), d->name) != 0) {
            vr_scene_free(sc);
            return vr_fail(m, EOM_ERR_ARGUMENT,
                           "vrml: the result does not belong to the system (body %d '%s')",
                           sc->nb + 1, d->name ? d->name : "(null)");
        }
        vr_body *bodies = grow(sc->bodies, sc->nb, sizeof *bodies, &capb);
        if (!bodies)
            NOMEM();
        sc->bodies = bodies;
        vr_body *b = &bodies[sc->nb++];
        memset(b, 0, sizeof *b);
        b->name = d->name;
        b->desc = d;
        memcpy(b->c, d->location, sizeof b->c);
        if (!finite3(b->c))
            b->c[0] = b->c[1] = b->c[2] = 0;
        size_body(b, d);
        grow_box(sc, b->c);
    }
    if (sc->nb != nres) {
        vr_scene_free(sc);
        return vr_fail(m, EOM_ERR_ARGUMENT,
                       "vrml: the result does not belong to the system (%d bodies, not %d)",
                       nres, sc->nb);
    }
    if (sc->nb == 0) {
        vr_scene_free(sc);
        return vr_fail(m, EOM_ERR_EMPTY, "vrml: the system has no bodies");
    }
    if (index_bodies(sc))
        NOMEM();

    for (int i = 0; i < nitems; i++) {
        int type;
        const void *it = eom_system_item(sys, i, &type);
        const char *name = NULL;
        switch (eom_item_class(type)) {
        case EOM_SHAPE_LINE:
        case EOM_SHAPE_MEASUREMENT: {
            /* the fields the class promises (eom_item_class) */
            name = eomb_item_text(it, type, "name");
            const char *b1 = eomb_item_text(it, type, "body1"), *b2 = eomb_item_text(it, type, "body2");
            const double *l1 = eomb_item_field(it, type, "location1", EOM_FIELD_VEC3);
            const double *l2 = eomb_item_field(it, type, "location2", EOM_FIELD_VEC3);
            int twist = eomb_item_twist(it, type);
            vr_conn_kind kind = conn_kind(type);
            if (!finite3(l1) || !finite3(l2))
                break;
            vr_conn c;
            c.kind = kind;
            c.name = name;
            c.twist = twist;
            c.b1 = body_index(sc, b1);
            c.b2 = body_index(sc, b2);
            if (c.b1 == -2 || c.b2 == -2) {
                vr_scene_free(sc);
                return bad_body(m, i, c.b1 == -2 ? b1 : b2);
            }
            memcpy(c.p1, l1, sizeof c.p1);
            memcpy(c.p2, l2, sizeof c.p2);
            grow_box(sc, c.p1);
            grow_box(sc, c.p2);
            double dlt[3] = {c.p2[0] - c.p1[0], c.p2[1] - c.p1[1], c.p2[2] - c.p1[2]};
            if (!(vr_norm(dlt) > 0))
                break; /* nothing to draw between coincident ends */
            vr_conn *cs = grow(sc->conns, sc->nc, sizeof *cs, &capc);
            if (!cs)
                NOMEM();
            sc->conns = cs;
            cs[sc->nc++] = c;
            break;
        }
        case EOM_SHAPE_POINT: {
            name = eomb_item_text(it, type, "name");
            const char *b1 = eomb_item_text(it, type, "body1"), *b2 = eomb_item_text(it, type, "body2");
            const double *loc = eomb_item_field(it, type, "location", EOM_FIELD_VEC3);
            const double *axis = eomb_item_field(it, type, "axis", EOM_FIELD_VEC3);
            if (!finite3(loc))
                break;
            vr_point p;
            memset(&p, 0, sizeof p);
            p.type = type;
            p.name = name;
            int i1 = body_index(sc, b1), i2 = body_index(sc, b2);
            if (i1 == -2 || i2 == -2) {
                vr_scene_free(sc);
                return bad_body(m, i, i1 == -2 ? b1 : b2);
            }
            p.body = i1 != VR_GROUND ? i1 : i2;
            memcpy(p.p, loc, sizeof p.p);
            double na = finite3(axis) ? vr_norm(axis) : 0;
            if (na > 0) {
                p.has_axis = 1;
                for (int j = 0; j < 3; j++)
                    p.axis[j] = axis[j] / na;
            }
            grow_box(sc, p.p);
            vr_point *ps = grow(sc->points, sc->np, sizeof *ps, &capp);
            if (!ps)
                NOMEM();
            sc->points = ps;
            ps[sc->np++] = p;
            break;
        }
        case EOM_SHAPE_TRIANGLE: {
            static const char *const body_field[3] = {"body1", "body2", "body3"};
            static const char *const corner_field[3] = {"location1", "location2", "location3"};
            const char *bn[3];
            const double *l[3];
            name = eomb_item_text(it, type, "name");
            for (int c = 0; c < 3; c++) {
                bn[c] = eomb_item_text(it, type, body_field[c]);
                l[c] = eomb_item_field(it, type, corner_field[c], EOM_FIELD_VEC3);
            }
            vr_tri t;
            t.name = name;
            int ok = 1;
            for (int c = 0; c < 3; c++) {
                t.b[c] = body_index(sc, bn[c]);
                if (t.b[c] == -2) {
                    vr_scene_free(sc);
                    return bad_body(m, i, bn[c]);
                }
                if (!finite3(l[c]))
                    ok = 0;
                else
                    memcpy(t.p[c], l[c], sizeof t.p[c]);
            }
            if (!ok)
                break;
            for (int c = 0; c < 3; c++)
                grow_box(sc, t.p[c]);
            vr_tri *ts = grow(sc->tris, sc->nt, sizeof *ts, &capt);
            if (!ts)
                NOMEM();
            sc->tris = ts;
            ts[sc->nt++] = t;
            break;
        }
        default:
            break;
        }
    }

    double ext[3];
    for (int j = 0; j < 3; j++) {
        ext[j] = sc->hi[j] - sc->lo[j];
        sc->centre[j] = 0.5 * (sc->lo[j] + sc->hi[j]);
    }
    sc->diag = vr_norm(ext);
    /* One body alone: its own size sets the scale. */
    if (!(sc->diag > 0)) {
        double r = 0;
        for (int i = 0; i < sc->nb; i++)
            if (sc->bodies[i].radius > r)
                r = sc->bodies[i].radius;
        sc->diag = r > 0 ? 4 * r : 1;
    }
    double D = sc->diag;

    /* Body sizes: the inertia ellipsoids shrunk by one common factor so
     * that neighbours stay apart (the sum of two radii at most 0.7 times
     * the distance of their centres) and none exceeds a fifth of the
     * system; bodies without mass or inertia get a sphere. */
    double f = 1;
    for (int i = 0; i < sc->nb; i++) {
        const vr_body *a = &sc->bodies[i];
        if (!a->from_inertia)
            continue;
        if (a->radius * f > 0.2 * D)
            f = 0.2 * D / a->radius;
        for (int k = i + 1; k < sc->nb; k++) {
            const vr_body *b = &sc->bodies[k];
            if (!b->from_inertia)
                continue;
            double dc[3] = {a->c[0] - b->c[0], a->c[1] - b->c[1], a->c[2] - b->c[2]};
            double dist = vr_norm(dc);
            if (dist < 1e-9 * D)
                continue; /* coincident centres overlap whatever the size */
            double lim = 0.7 * dist / (a->radius + b->radius);
            if (lim < f)
                f = lim;
        }
    }
    for (int i = 0; i < sc->nb; i++) {
        vr_body *b = &sc->bodies[i];
        if (b->from_inertia) {
            for (int j = 0; j < 3; j++)
                b->semi[j] *= f;
            b->radius *= f;
            continue;
        }
        /* A tenth of the system, or less among close neighbours. */
        double r0 = 0.1 * D;
        for (int k = 0; k < sc->nb; k++) {
            double dc[3] = {b->c[0] - sc->bodies[k].c[0], b->c[1] - sc->bodies[k].c[1],
                            b->c[2] - sc->bodies[k].c[2]};
            double dist = vr_norm(dc);
            if (k != i && dist > 1e-9 * D && 0.3 * dist < r0)
                r0 = 0.3 * dist;
        }
        if (r0 < 0.02 * D)
            r0 = 0.02 * D;
        b->semi[0] = b->semi[1] = b->semi[2] = r0;
        b->radius = r0;
    }
    find_wheels(sc, sys);
    if (collect_anchors(sc, sys))
        NOMEM();

    choose_frame(sc, sys);
    double lowest = INFINITY;
    for (int i = 0; i < sc->nb; i++) {
        double h = vr_dot(sc->bodies[i].c, sc->up) - sc->bodies[i].radius;
        if (h < lowest)
            lowest = h;
    }
    /* The corners of the box below the lowest body bound the other items. */
    for (int c = 0; c < 8; c++) {
        double p[3] = {(c & 1) ? sc->hi[0] : sc->lo[0], (c & 2) ? sc->hi[1] : sc->lo[1],
                       (c & 4) ? sc->hi[2] : sc->lo[2]};
        double h = vr_dot(p, sc->up);
        if (h < lowest)
            lowest = h;
    }
    sc->floor = lowest - 0.002 * D;
    return EOM_OK;
}
