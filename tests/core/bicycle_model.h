/* The benchmark bicycle (Meijaard et al. 2007) built with the C builder
 * API, the same model as tests/data/bicycle.json.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_BICYCLE_MODEL_H
#define EOM_TEST_BICYCLE_MODEL_H

#include <math.h>

#include "eom/eom.h"

static inline void set3(double d[3], double x, double y, double z)
{
    d[0] = x;
    d[1] = y;
    d[2] = z;
}

/* Lengths are given in metres and multiplied by the length unit L (a model
 * in units of L metres reads them times L), masses by mu: velocities and
 * g scale by L, moments of inertia by mu L^2, spins not (the eigenvalues
 * do not change with the units).  L = mu = 1 is the benchmark itself,
 * bit for bit. */
typedef struct {
    double L, mu;
} bicycle_units;

static inline void bicycle_body(eom_system *s, bicycle_units u, const char *name, double m,
                                double x, double z, double ixx, double iyy, double izz,
                                double izx, double v, double spin)
{
    double inertia = u.mu * u.L * u.L;
    eom_body_desc b;
    eom_body_init(&b);
    b.name = name;
    b.mass = m * u.mu;
    set3(b.location, x * u.L, 0, z * u.L);
    set3(b.momentsofinertia, ixx * inertia, iyy * inertia, izz * inertia);
    set3(b.productsofinertia, 0, 0, izx * inertia);
    set3(b.velocity, v * u.L, 0, 0);
    set3(b.angular_velocity, 0, spin, 0);
    eom_add_body(s, &b);
    eom_weight_desc w;
    eom_weight_init(&w);
    w.body = name;
    set3(w.g, 0, 0, 9.81 * u.L);
    eom_add_weight(s, &w);
}

static inline void bicycle_point(eom_system *s, bicycle_units u, int nh, const char *name,
                                 const char *b1, const char *b2, double x, double z, int f,
                                 int mo, double ax, double ay, double az)
{
    x *= u.L;
    z *= u.L;
    eom_rigid_point_desc p;
    eom_rigid_point_init(&p);
    p.name = name;
    p.body1 = b1;
    p.body2 = b2;
    set3(p.location, x, 0, z);
    p.forces = f;
    p.moments = mo;
    set3(p.axis, ax, ay, az);
    if (nh) {
        eom_nh_point_desc q;
        eom_nh_point_init(&q);
        q.name = name; q.body1 = b1; q.body2 = b2;
        set3(q.location, x, 0, z);
        q.forces = f; q.moments = mo;
        set3(q.axis, ax, ay, az);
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
    double hx = 1.1 - 0.8 * sin(rake), hz = -0.8 * cos(rake), L = u.L;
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
    set3(a.location1, hx * L, 0, hz * L);
    set3(a.location2, (1.1 - 0.55 * sin(rake)) * L, 0, -0.55 * cos(rake) * L);
    a.units = "N m";
    eom_add_actuator(s, &a);
    eom_sensor_desc r;
    eom_sensor_init(&r);
    r.name = "roll angle"; r.body1 = "frame"; r.body2 = "ground"; r.twist = 1;
    set3(r.location1, 0.3 * L, 0, -0.9 * L);
    set3(r.location2, 0.1 * L, 0, -0.9 * L);
    r.units = "rad";
    eom_add_sensor(s, &r);
    r.name = "steer angle"; r.body2 = "fork";
    set3(r.location1, hx * L, 0, hz * L);
    set3(r.location2, (1.1 - 0.55 * sin(rake)) * L, 0, -0.55 * cos(rake) * L);
    eom_add_sensor(s, &r);
    return s;
}

static inline eom_system *bicycle_build(double v)
{
    return bicycle_build_units(v, (bicycle_units){1.0, 1.0});
}

#endif
