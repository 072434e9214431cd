/* The benchmark bicycle (Meijaard, Papadopoulos, Ruina and Schwab 2007)
 * with the libeom builder API.
 *
 * Four rigid bodies (rear frame with rider, front fork and handlebar, two
 * knife-edge wheels) joined by hinges and rolling without slip on flat
 * ground, at forward speed v.  z points down (gravity +9.81 along z), x
 * forward.  The program prints the eigenvalues for v = 0 .. 10 m/s, checks
 * those at 5 m/s against the published table, and finds the weave and
 * capsize speeds (the self-stable range) with a parameter sweep.
 * Exit status 0 when everything agrees with the benchmark.
 *
 *   cc bicycle.c $(pkg-config --cflags --libs eom) -lm -o bicycle && ./bicycle
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <eom/eom.h>
#include <eom/eom_analysis.h>

#include <math.h>
#include <stdio.h>

static const double PI = 3.14159265358979323846;

static void set3(double v[3], double x, double y, double z)
{
    v[0] = x;
    v[1] = y;
    v[2] = z;
}

/* A body in the x-z plane moving forward at v, spinning about y at spin,
 * with its weight. */
static void add_body(eom_system *s, const char *name, double m, double x, double z, double ixx,
                     double iyy, double izz, double izx, double v, double spin)
{
    eom_body_desc b;
    eom_body_init(&b);
    b.name = name;
    b.mass = m;
    set3(b.location, x, 0, z);
    set3(b.momentsofinertia, ixx, iyy, izz);
    set3(b.productsofinertia, 0, 0, izx);
    set3(b.velocity, v, 0, 0);
    set3(b.angular_velocity, 0, spin, 0);
    eom_add_body(s, &b);

    eom_weight_desc w;
    eom_weight_init(&w);
    w.body = name;
    set3(w.g, 0, 0, 9.81); /* z down */
    eom_add_weight(s, &w);
}

/* A point joint carrying `forces` forces and `moments` moments; nh: a
 * nonholonomic (velocity) constraint instead of a holonomic one. */
static void add_point(eom_system *s, int nh, const char *name, const char *b1, const char *b2,
                      double x, double z, int forces, int moments, double ax, double ay,
                      double az)
{
    if (nh) {
        eom_nh_point_desc q;
        eom_nh_point_init(&q);
        q.name = name;
        q.body1 = b1;
        q.body2 = b2;
        set3(q.location, x, 0, z);
        q.forces = forces;
        q.moments = moments;
        set3(q.axis, ax, ay, az);
        eom_add_nh_point(s, &q);
    } else {
        eom_rigid_point_desc p;
        eom_rigid_point_init(&p);
        p.name = name;
        p.body1 = b1;
        p.body2 = b2;
        set3(p.location, x, 0, z);
        p.forces = forces;
        p.moments = moments;
        set3(p.axis, ax, ay, az);
        eom_add_rigid_point(s, &p);
    }
}

/* Builds the bicycle at speed v (m/s); NULL when memory runs out. */
static eom_system *bicycle(double v)
{
    const double lambda = PI / 10; /* steer axis tilt */
    const double hx = 1.1 - 0.8 * sin(lambda), hz = -0.8 * cos(lambda); /* on the steer axis */
    const double sx = 1.1 - 0.55 * sin(lambda), sz = -0.55 * cos(lambda);
    eom_system *s = eom_system_create("Benchmark bicycle");
    if (!s)
        return NULL;
    add_body(s, "frame", 85, 0.3, -0.9, 9.2, 11, 2.8, -2.4, v, 0);
    add_body(s, "fork", 4, 0.9, -0.7, 0.05892, 0.06, 0.00708, 0.00756, v, 0);
    add_body(s, "front wheel", 3, 1.02, -0.35, 0.1405, 0.28, 0.1405, 0, v, -v / 0.35);
    add_body(s, "rear wheel", 2, 0, -0.3, 0.0603, 0.12, 0.0603, 0, v, -v / 0.3);
    add_point(s, 0, "head", "frame", "fork", hx, hz, 3, 2, sin(lambda), 0, cos(lambda));
    add_point(s, 0, "rear axle", "frame", "rear wheel", 0, -0.3, 3, 2, 0, 1, 0);
    add_point(s, 0, "front axle", "fork", "front wheel", 1.02, -0.35, 3, 2, 0, 1, 0);
    /* Wheels touch the ground (vertical and lateral position) ... */
    add_point(s, 0, "rear road", "rear wheel", "ground", 0, 0, 2, 0, 0, 1, 0);
    add_point(s, 0, "front road", "front wheel", "ground", 1.02, 0, 2, 0, 0, 1, 0);
    /* ... and roll without slip (forward velocity of the contact point). */
    add_point(s, 1, "front tire", "front wheel", "ground", 1.02, 0, 1, 0, 0, 1, 0);
    add_point(s, 1, "rear tire", "rear wheel", "ground", 0, 0, 1, 0, 0, 1, 0);
    /* The forward speed is held constant. */
    add_point(s, 0, "speed", "frame", "ground", 0.3, -0.9, 1, 0, 1, 0, 0);

    eom_actuator_desc a;
    eom_actuator_init(&a);
    a.name = "steer torque";
    a.body1 = "frame";
    a.body2 = "fork";
    a.twist = 1; /* a torque about the line from location1 to location2 */
    set3(a.location1, hx, 0, hz);
    set3(a.location2, sx, 0, sz);
    a.units = "N m";
    eom_add_actuator(s, &a);

    eom_sensor_desc r;
    eom_sensor_init(&r);
    r.name = "roll angle";
    r.body1 = "frame";
    r.body2 = "ground";
    r.twist = 1;
    set3(r.location1, 0.3, 0, -0.9);
    set3(r.location2, 0.1, 0, -0.9);
    r.units = "rad";
    eom_add_sensor(s, &r);
    r.name = "steer angle";
    r.body2 = "fork";
    set3(r.location1, hx, 0, hz);
    set3(r.location2, sx, 0, sz);
    if (eom_add_sensor(s, &r) != EOM_OK) {
        eom_system_free(s);
        return NULL;
    }
    return s;
}

/* For eom_sweep_run: called from worker threads; the system goes to the
 * sweep. */
static int build(void *user, double v, eom_system **out)
{
    (void)user;
    *out = bicycle(v);
    return *out ? EOM_OK : EOM_ERR_NOMEM;
}

/* Published eigenvalues at v = 5 m/s (the non-zero ones). */
static const double published5[4][2] = {
    {-14.078389692798, 0},
    {-0.775341882196, 4.464867713788},
    {-0.775341882196, -4.464867713788},
    {-0.322866429004, 0},
};

int main(void)
{
    int failures = 0;

    printf("   v   eigenvalues (1/s; the structural zeros not shown)\n");
    for (int iv = 0; iv <= 10; iv++) {
        double v = iv;
        eom_system *s = bicycle(v);
        eom_result *res = NULL;
        eom_analysis *an = NULL;
        eom_analysis_options opts;
        eom_analysis_options_init(&opts);
        opts.flags = 0; /* eigenvalues only */
        int st = s ? eom_linearise(s, &res) : EOM_ERR_NOMEM;
        if (st == EOM_OK)
            st = eom_analyse_result(res, &opts, &an);
        if (st != EOM_OK) {
            fprintf(stderr, "bicycle: v = %g: %s\n", v, s ? eom_errmsg(s) : eom_strerror(st));
            failures++;
        } else {
            int n = eom_analysis_eigen_count(an);
            const double *ev = eom_analysis_eigenvalues(an);
            printf("%4.1f ", v);
            for (int i = 0; i < n; i++)
                if (ev[2 * i] != 0 || ev[2 * i + 1] != 0)
                    printf(" %+9.5f%+9.5fi", ev[2 * i], ev[2 * i + 1]);
            printf("\n");
            if (iv == 5) {
                for (int j = 0; j < 4; j++) {
                    int found = 0;
                    for (int i = 0; i < n; i++)
                        found |= hypot(ev[2 * i] - published5[j][0],
                                       ev[2 * i + 1] - published5[j][1]) < 1e-9;
                    if (!found) {
                        fprintf(stderr, "bicycle: %.12f%+.12fi not found at 5 m/s\n",
                                published5[j][0], published5[j][1]);
                        failures++;
                    }
                }
            }
        }
        eom_analysis_free(an);
        eom_result_free(res);
        eom_system_free(s);
    }

    /* The self-stable speed range from a sweep: stability boundaries are
     * located to boundary_tol by bisection between the grid points. */
    double speeds[51];
    for (int i = 0; i <= 50; i++)
        speeds[i] = 0.2 * i;
    eom_analysis_options aopts;
    eom_analysis_options_init(&aopts);
    aopts.flags = 0;
    eom_sweep_options sopts;
    eom_sweep_options_init(&sopts);
    sopts.jobs = 2;
    sopts.analysis = &aopts;
    eom_sweep *sw = NULL;
    int st = eom_sweep_run(build, NULL, 51, speeds, &sopts, &sw);
    if (st != EOM_OK) {
        fprintf(stderr, "bicycle: sweep failed: %s\n", eom_sweep_errmsg(sw));
        eom_sweep_free(sw);
        return 1;
    }
    double weave = NAN, capsize = NAN;
    for (int i = 0; i < eom_sweep_boundary_count(sw); i++) {
        const eom_boundary *b = eom_sweep_boundary(sw, i);
        printf("boundary at v = %.12f m/s: %s root %+.3g%+.3gi becomes %s\n", b->value,
               b->kind == EOM_BOUNDARY_REAL ? "real" : "complex", b->re, b->im,
               b->direction > 0 ? "unstable" : "stable");
        if (b->kind == EOM_BOUNDARY_COMPLEX && b->direction < 0)
            weave = b->value;
        if (b->kind == EOM_BOUNDARY_REAL && b->direction > 0)
            capsize = b->value;
    }
    eom_sweep_free(sw);
    printf("self-stable from %.9f to %.9f m/s (published 4.292382536, 6.024262015)\n", weave,
           capsize);
    if (!(fabs(weave - 4.29238253634111) < 1e-6 && fabs(capsize - 6.02426201538837) < 1e-6)) {
        fprintf(stderr, "bicycle: weave or capsize speed differs from the benchmark\n");
        failures++;
    }
    return failures ? 1 : 0;
}
