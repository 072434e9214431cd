/* Acceleration sensors (order 3) read d/dt of the velocity they sense,
 * reactions included (method.md 7; EoM reads the unconstrained
 * acceleration instead): for every sensor, G_acc(jw) = (jw)^2 G_pos(jw) of
 * the same sensor; a point that the constraints hold reads nothing; a
 * massless motion has no acceleration (an error naming the sensor).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>

#include "eig_util.h"
#include "phys_util.h"
#include "test_util.h"

static void add_sensor(eom_system *s, const char *name, const char *body, const double l1[3],
                       const double l2[3], int order)
{
    eom_sensor_desc d;
    eom_sensor_init(&d);
    d.name = name;
    d.body1 = body;
    d.body2 = "ground";
    memcpy(d.location1, l1, sizeof d.location1);
    memcpy(d.location2, l2, sizeof d.location2);
    d.order = order;
    eom_add_sensor(s, &d);
}

/* Sensors come in (position, velocity, acceleration) triples: checks
 * G_v = jw G_p and G_a = -w^2 G_p for every triple and input. */
static void check_triples(const char *what, const eom_result *r, int triples)
{
    int ny = eom_result_dimension(r, EOM_DIM_OUTPUTS), nu = eom_result_dimension(r, EOM_DIM_INPUTS);
    CHECK(ny == 3 * triples);
    double complex G[64];
    const double w[] = {0.3, 1.7, 4.0, 13.0};
    for (int k = 0; k < 4; k++) {
        CHECK(p_freq_response(r, w[k], G) == 0);
        for (int j = 0; j < nu; j++)
            for (int t = 0; t < triples; t++) {
                double complex gp = G[3 * t + j * ny], gv = G[3 * t + 1 + j * ny],
                               ga = G[3 * t + 2 + j * ny];
                double scale = cabs(gp) * (1 + w[k] * w[k]) + 1e-300;
                CHECK_MSG(cabs(gv - I * w[k] * gp) <= 1e-10 * scale, "%s: velocity %d at w=%g",
                          what, t, w[k]);
                CHECK_MSG(cabs(ga + w[k] * w[k] * gp) <= 1e-10 * scale,
                          "%s: acceleration %d at w=%g: %g%+gi vs %g%+gi", what, t, w[k],
                          creal(ga), cimag(ga), creal(-w[k] * w[k] * gp),
                          cimag(-w[k] * w[k] * gp));
            }
    }
}

static void triple(eom_system *s, const char *name, const char *body, const double l1[3],
                   const double l2[3])
{
    char n[64];
    for (int order = 1; order <= 3; order++) {
        snprintf(n, sizeof n, "%s %d", name, order);
        add_sensor(s, n, body, l1, l2, order);
    }
}

/* A block of 2 kg on a vertical slider at z = 1 with a spring and damper
 * to ground, pushed along z by the actuator "f" (with rategain). */
static eom_system *pushed_block(const char *name, double rategain)
{
    eom_system *s = eom_system_create(name);
    p_body(s, "block", 2, 0, 0, 1, 1, 1, 1);
    p_rigid(s, "slider", "block", "ground", 0, 0, 1, 2, 3, 0, 0, 1);
    double a[3] = {0, 0, 1}, b[3] = {0, 0, 0};
    p_spring(s, "spring", "block", a, "ground", b, 50, 0.7, 0);
    eom_actuator_desc f;
    eom_actuator_init(&f);
    f.name = "f";
    f.body1 = "block";
    f.body2 = "ground";
    f.rategain = rategain;
    memcpy(f.location1, a, sizeof a);
    memcpy(f.location2, b, sizeof b);
    eom_add_actuator(s, &f);
    return s;
}

/* Spring-mass-damper on a slider, pushed by an actuator. */
static void smd(void)
{
    eom_system *s = pushed_block("smd", 0);
    double a[3] = {0, 0, 1}, b[3] = {0, 0, 0};
    triple(s, "z", "block", a, b);
    eom_result *r = NULL;
    CHECK_MSG(eom_linearise(s, &r) == EOM_OK, "smd: %s", eom_errmsg(s));
    if (r) {
        check_triples("smd", r, 1);
        /* the force reaches the acceleration directly (through the
         * algebraic input state): G_acc -> 1/m at high frequency */
        double complex G[3];
        CHECK(p_freq_response(r, 1e5, G) == 0);
        CHECK_CLOSE(creal(G[2]), 1.0 / 2, 1e-6, 0);
    }
    eom_result_free(r);
    eom_system_free(s);
}

/* A pendulum hinged at the origin about y, a bob below it, a torque at the
 * hinge.  The bob's point at the hinge cannot move: its accelerometer reads
 * exactly nothing (EoM's unconstrained acceleration would not). */
static void pendulum(void)
{
    eom_system *s = eom_system_create("pendulum");
    p_body(s, "bob", 3, 0, 0, -0.8, 0.05, 0.05, 0.05);
    p_weight(s, "bob", 0, 0, -9.81);
    p_rigid(s, "hinge", "bob", "ground", 0, 0, 0, 3, 2, 0, 1, 0);
    eom_actuator_desc t;
    eom_actuator_init(&t);
    t.name = "torque";
    t.body1 = "bob";
    t.body2 = "ground";
    t.twist = 1;
    pv3(t.location1, 0, 0, 0);
    pv3(t.location2, 0, 1, 0);
    eom_add_actuator(s, &t);
    double c[3] = {0, 0, -0.8}, cx[3] = {1, 0, -0.8}, o[3] = {0, 0, 0}, ox[3] = {1, 0, 0};
    triple(s, "centre x", "bob", c, cx);
    triple(s, "pivot x", "bob", o, ox);
    eom_result *r = NULL;
    CHECK_MSG(eom_linearise(s, &r) == EOM_OK, "pendulum: %s", eom_errmsg(s));
    if (r) {
        check_triples("pendulum", r, 2);
        int ny, n;
        const double *C = eom_result_matrix(r, EOM_C, &ny, &n);
        const double *D = eom_result_matrix(r, EOM_D, NULL, NULL);
        double big = 0, pivot = 0;
        for (int k = 0; k < n; k++) {
            big = fmax(big, fabs(C[2 + k * ny]));
            pivot = fmax(pivot, fabs(C[5 + k * ny]));
        }
        CHECK(big > 1e-3);
        CHECK_MSG(pivot <= 1e-12 * big, "the pivot's accelerometer reads %g", pivot);
        CHECK(fabs(D[5]) <= 1e-12 * (fabs(D[2]) + 1));
    }
    eom_result_free(r);
    eom_system_free(s);
}

/* A massless body between a spring and a damper: its velocity is set by
 * the forces, so its acceleration is not defined by the model. */
static void massless(void)
{
    eom_system *s = eom_system_create("massless");
    p_body(s, "node", 0, 0, 0, 1, 0, 0, 0);
    p_rigid(s, "slider", "node", "ground", 0, 0, 1, 2, 3, 0, 0, 1);
    double a[3] = {0, 0, 1}, b[3] = {0, 0, 0};
    p_spring(s, "damper", "node", a, "ground", b, 10, 1, 0);
    add_sensor(s, "acc", "node", a, b, 3);
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    CHECK_STATUS(st, EOM_ERR_UNDEFINED_OUTPUT);
    CHECK_CONTAINS(eom_errmsg(s), "item 'acc' (sensor)");
    CHECK_CONTAINS(eom_errmsg(s), "field 'order'");
    CHECK_CONTAINS(eom_errmsg(s), "massless");
    eom_result_free(r);
    eom_system_free(s);
}

/* A block pushed by an actuator with a rate gain: its acceleration holds
 * du/dt, which y = C x + D u cannot hold.  The refusal says so (not
 * "massless": the block has mass); without the rate gain it is read. */
static void rate_gain(double rategain)
{
    eom_system *s = pushed_block("rate gain", rategain);
    double a[3] = {0, 0, 1}, b[3] = {0, 0, 0};
    add_sensor(s, "acc", "block", a, b, 3);
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    if (rategain != 0) {
        CHECK_STATUS(st, EOM_ERR_UNDEFINED_OUTPUT);
        CHECK_CONTAINS(eom_errmsg(s), "item 'acc' (sensor)");
        CHECK_CONTAINS(eom_errmsg(s), "rategain");
        CHECK(strstr(eom_errmsg(s), "massless") == NULL);
    } else {
        CHECK_MSG(st == EOM_OK, "%s", eom_errmsg(s));
    }
    eom_result_free(r);
    eom_system_free(s);
}

int main(void)
{
    smd();
    pendulum();
    massless();
    rate_gain(0.5);
    rate_gain(0.0);
    return test_summary("accel");
}
