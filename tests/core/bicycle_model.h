/* The benchmark bicycle (Meijaard et al. 2007) built with the C builder
 * API, the same model as tests/data/bicycle.json.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_BICYCLE_MODEL_H
#define EOM_TEST_BICYCLE_MODEL_H

#include <math.h>
#include <string.h>

#include "eom/eom.h"

static inline void set3(double d[3], double x, double y, double z)
{
    d[0] = x;
    d[1] = y;
    d[2] = z;
}

/* The bicycle in other units and another frame: lengths are given in
 * metres and multiplied by the length unit L (a model in units of 1/L
 * metres reads them times L), masses by mu: velocities and g scale by L,
 * moments of inertia by mu L^2, spins not; and every position, direction
 * and the inertia tensor turned by R (column-major 3 x 3, a rotation; NULL
 * for none).  The eigenvalues change with neither.  L = mu = 1 and R =
 * NULL is the benchmark itself, bit for bit. */
typedef struct {
    double L, mu;
    const double *R;
} bicycle_units;

/* d = R (x, y, z) scale (without R: each times scale). */
static inline void bicycle_vec(bicycle_units u, double d[3], double x, double y, double z,
                               double scale)
{
    const double *R = u.R;
    if (!R) {
        set3(d, x * scale, y * scale, z * scale);
        return;
    }
    for (int i = 0; i < 3; i++)
        d[i] = (R[i] * x + R[i + 3] * y + R[i + 6] * z) * scale;
}

/* The inertia of principal-frame moments ixx, iyy, izz and the zx product
 * (the positive integral: -I_zx) times scale, turned by R into the body's
 * moments and products. */
static inline void bicycle_inertia(bicycle_units u, eom_body_desc *b, double ixx, double iyy,
                                   double izz, double izx, double scale)
{
    if (!u.R) {
        set3(b->momentsofinertia, ixx * scale, iyy * scale, izz * scale);
        set3(b->productsofinertia, 0, 0, izx * scale);
        return;
    }
    const double I[9] = {ixx, 0, -izx, 0, iyy, 0, -izx, 0, izz}, *R = u.R;
    double Ir[9]; /* R I R^T */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double sum = 0;
            for (int k = 0; k < 3; k++)
                for (int l = 0; l < 3; l++)
                    sum += R[i + 3 * k] * I[k + 3 * l] * R[j + 3 * l];
            Ir[i + 3 * j] = sum * scale;
        }
    set3(b->momentsofinertia, Ir[0], Ir[4], Ir[8]);
    set3(b->productsofinertia, -Ir[3], -Ir[7], -Ir[2]); /* xy, yz, zx */
}

static inline void bicycle_body(eom_system *s, bicycle_units u, const char *name, double m,
                                double x, double z, double ixx, double iyy, double izz,
                                double izx, double v, double spin)
{
    eom_body_desc b;
    eom_body_init(&b);
    b.name = name;
    b.mass = m * u.mu;
    bicycle_vec(u, b.location, x, 0, z, u.L);
    bicycle_inertia(u, &b, ixx, iyy, izz, izx, u.mu * u.L * u.L);
    bicycle_vec(u, b.velocity, v, 0, 0, u.L);
    bicycle_vec(u, b.angular_velocity, 0, spin, 0, 1.0);
    eom_add_body(s, &b);
    eom_weight_desc w;
    eom_weight_init(&w);
    w.body = name;
    bicycle_vec(u, w.g, 0, 0, 9.81, u.L);
    eom_add_weight(s, &w);
}

static inline void bicycle_point(eom_system *s, bicycle_units u, int nh, const char *name,
                                 const char *b1, const char *b2, double x, double z, int f,
                                 int mo, double ax, double ay, double az)
{
    eom_rigid_point_desc p;
    eom_rigid_point_init(&p);
    p.name = name;
    p.body1 = b1;
    p.body2 = b2;
    bicycle_vec(u, p.location, x, 0, z, u.L);
    p.forces = f;
    p.moments = mo;
    bicycle_vec(u, p.axis, ax, ay, az, 1.0);
    if (nh) {
        eom_nh_point_desc q;
        eom_nh_point_init(&q);
        q.name = name; q.body1 = b1; q.body2 = b2;
        memcpy(q.location, p.location, sizeof q.location);
        q.forces = f; q.moments = mo;
        memcpy(q.axis, p.axis, sizeof q.axis);
        eom_add_nh_point(s, &q);
    } else {
        eom_add_rigid_point(s, &p);
    }
}

static inline eom_system *bicycle_build_units(double v, bicycle_units u)
{
    const double rake = 3.14159265358979323846 / 10;
    eom_system *s = eom_system_create("Rigid Rider Bicycle");
    bicycle_body(s, u, "frame", 85, 0.3, -0.9, 9.2, 11, 2.8, -2.4, v, 0);
    bicycle_body(s, u, "fork", 4, 0.9, -0.7, 0.05892, 0.06, 0.00708, 0.00756, v, 0);
    bicycle_body(s, u, "front-wheel", 3, 1.02, -0.35, 0.1405, 0.28, 0.1405, 0, v, -v / 0.35);
    bicycle_body(s, u, "rear-wheel", 2, 0, -0.3, 0.0603, 0.12, 0.0603, 0, v, -v / 0.3);
    double hx = 1.1 - 0.8 * sin(rake), hz = -0.8 * cos(rake);
    double sx = 1.1 - 0.55 * sin(rake), sz = -0.55 * cos(rake); /* on the steer axis */
    bicycle_point(s, u, 0, "head", "frame", "fork", hx, hz, 3, 2, sin(rake), 0,
                  cos(rake));
    bicycle_point(s, u, 0, "rear axle", "frame", "rear-wheel", 0, -0.3, 3, 2, 0, 1, 0);
    bicycle_point(s, u, 0, "front axle", "fork", "front-wheel", 1.02, -0.35, 3, 2, 0, 1, 0);
    bicycle_point(s, u, 0, "rear road", "rear-wheel", "ground", 0, 0, 2, 0, 0, 1, 0);
    bicycle_point(s, u, 0, "front road", "front-wheel", "ground", 1.02, 0, 2, 0, 0, 1, 0);
    bicycle_point(s, u, 1, "front tire", "front-wheel", "ground", 1.02, 0, 1, 0, 0, 1, 0);
    bicycle_point(s, u, 1, "rear tire", "rear-wheel", "ground", 0, 0, 1, 0, 0, 1, 0);
    bicycle_point(s, u, 0, "speed", "frame", "ground", 0.3, -0.9, 1, 0, 1, 0, 0);
    eom_actuator_desc a;
    eom_actuator_init(&a);
    a.name = "steer torque"; a.body1 = "frame"; a.body2 = "fork"; a.twist = 1;
    bicycle_vec(u, a.location1, hx, 0, hz, u.L);
    bicycle_vec(u, a.location2, sx, 0, sz, u.L);
    a.units = "N m";
    eom_add_actuator(s, &a);
    eom_sensor_desc r;
    eom_sensor_init(&r);
    r.name = "roll angle"; r.body1 = "frame"; r.body2 = "ground"; r.twist = 1;
    bicycle_vec(u, r.location1, 0.3, 0, -0.9, u.L);
    bicycle_vec(u, r.location2, 0.1, 0, -0.9, u.L);
    r.units = "rad";
    eom_add_sensor(s, &r);
    r.name = "steer angle"; r.body2 = "fork";
    bicycle_vec(u, r.location1, hx, 0, hz, u.L);
    bicycle_vec(u, r.location2, sx, 0, sz, u.L);
    eom_add_sensor(s, &r);
    return s;
}

static inline eom_system *bicycle_build(double v)
{
    return bicycle_build_units(v, (bicycle_units){1.0, 1.0, NULL});
}

#endif
