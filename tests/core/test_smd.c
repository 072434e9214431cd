/* Spring-mass-damper (the model of tests/data/smd.json built with the C
 * builder API): eigenvalues and frequency responses against the analytic
 * single-degree-of-freedom values; rate gain; models without actuators or
 * without sensors.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "phys_util.h"

typedef struct smd_opts {
    double m, k, c, rategain;
    int actuator, sensors;
} smd_opts;

static eom_system *smd_build(const smd_opts *o)
{
    eom_system *s = eom_system_create("Spring Mass Damper");
    p_body(s, "block", o->m, 0, 0, 1, 0, 0, 0);
    p_rigid(s, "slider", "block", "ground", 0, 0, 1, 2, 3, 0, 0, 1);
    eom_flex_point_desc f;
    eom_flex_point_init(&f);
    f.name = "spring";
    f.body1 = "block";
    f.body2 = "ground";
    pv3(f.location, 0, 0, 0.5);
    f.forces = 1;
    f.moments = 0;
    pv3(f.axis, 0, 0, 1);
    f.stiffness[0] = o->k;
    f.stiffness[1] = 0;
    f.damping[0] = o->c;
    f.damping[1] = 0;
    eom_add_flex_point(s, &f);
    if (o->actuator) {
        eom_actuator_desc a;
        eom_actuator_init(&a);
        a.name = "f";
        a.body1 = "block";
        a.body2 = "ground";
        pv3(a.location1, 0, 0, 1);
        pv3(a.location2, 0, 0, 0);
        a.rategain = o->rategain;
        a.units = "N";
        eom_add_actuator(s, &a);
    }
    if (o->sensors) {
        eom_sensor_desc d;
        eom_sensor_init(&d);
        d.body1 = "block";
        d.body2 = "ground";
        pv3(d.location1, 0, 0, 1);
        pv3(d.location2, 0, 0, 0);
        d.name = "z";
        d.units = "m";
        eom_add_sensor(s, &d);
        d.name = "z dot";
        d.order = 2;
        d.units = "m/s";
        eom_add_sensor(s, &d);
        d.name = "spring force";
        d.order = 1;
        d.gain = o->k;
        d.units = "N";
        eom_add_sensor(s, &d);
    }
    return s;
}

static void check_smd(double m, double k, double c, double rategain)
{
    smd_opts o = {m, k, c, rategain, 1, 1};
    eom_system *s = smd_build(&o);
    eom_result *r = p_linearised(s, "m=%g k=%g c=%g", m, k, c);
    if (!r)
        return;
    CHECK(eom_result_dimension(r, EOM_DIM_INPUTS) == 1);
    CHECK(eom_result_dimension(r, EOM_DIM_OUTPUTS) == 3);
    CHECK(eom_result_dimension(r, EOM_DIM_DOF) == 1);

    /* eigenvalues: -zeta w +- j w sqrt(1 - zeta^2) */
    double wn = sqrt(k / m), zeta = c / (2 * sqrt(k * m));
    test_eig ev;
    test_eigenvalues(r, 0, &ev);
    CHECK_MSG(ev.n == 2, "%d finite eigenvalues", ev.n);
    double re = -zeta * wn, im = wn * sqrt(1 - zeta * zeta);
    CHECK_EIG(&ev, re, im, 1e-12, 0);
    CHECK_EIG(&ev, re, -im, 1e-12, 0);

    /* Frequency responses.  The actuator's line runs from the block
     * (location1) down to the ground point, u = (0,0,-1); a positive input
     * pushes the ends apart, i.e. the block up (+z) with force
     * u + rategain du/dt.  The sensors' line is the same; their output is
     * -gain J = the rate at which the ends move apart, which for the block
     * is +z.  So z/u = (1 + jw r) / (k - m w^2 + jw c), z dot = jw z and the
     * spring-force sensor (gain k) reads k z, all with a plus sign. */
    const double ws[] = {0.01, 0.3, 1.0, wn * 0.97, wn, wn * 1.05, 7.0, 50.0};
    for (size_t i = 0; i < sizeof ws / sizeof ws[0]; i++) {
        double w = ws[i];
        double complex G[3];
        CHECK(p_freq_response(r, w, G) == 0);
        double complex gz = (1 + I * w * rategain) / (k - m * w * w + I * w * c);
        CHECK_CCLOSE(G[0], gz, 1e-10);
        CHECK_CCLOSE(G[1], I * w * gz, 1e-10);
        CHECK_CCLOSE(G[2], k * gz, 1e-10);
    }
    /* names and units pass through */
    CHECK(strcmp(eom_result_input_name(r, 0), "f") == 0);
    CHECK(strcmp(eom_result_output_name(r, 1), "z dot") == 0);
    CHECK(strcmp(eom_result_output_units(r, 2), "N") == 0);
    eom_result_free(r);
    eom_system_free(s);
}

/* The smd without its actuator (actuator 0) and/or sensors (sensors 0):
 * the missing dimensions are 0 with matrices of matching shapes, and the
 * eigenvalues are unchanged. */
static void check_io(const char *what, int actuator, int sensors)
{
    smd_opts o = {1, 10, 0.1, 0, actuator, sensors};
    eom_system *s = smd_build(&o);
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    CHECK_MSG(st == EOM_OK, "%s: %s", what, eom_errmsg(s));
    if (!st) {
        int nu = actuator ? 1 : 0, ny = sensors ? 3 : 0, rows, cols;
        CHECK(eom_result_dimension(r, EOM_DIM_INPUTS) == nu);
        CHECK(eom_result_dimension(r, EOM_DIM_OUTPUTS) == ny);
        CHECK(eom_result_dimension(r, EOM_DIM_STATES) == 2 + nu);
        eom_result_matrix(r, EOM_B, &rows, &cols);
        CHECK(cols == nu);
        eom_result_matrix(r, EOM_C, &rows, &cols);
        CHECK(rows == ny);
        eom_result_matrix(r, EOM_D, &rows, &cols);
        CHECK(rows == ny && cols == nu);
        test_eig ev;
        test_eigenvalues(r, 0, &ev);
        CHECK(ev.n == 2);
        CHECK_EIG(&ev, -0.05, sqrt(10 - 0.0025), 1e-12, 0);
    }
    eom_result_free(r);
    eom_system_free(s);
}

int main(void)
{
    check_smd(1.0, 10.0, 0.1, 0);   /* tests/data/smd.json */
    check_smd(2.5, 40.0, 3.0, 0);   /* heavier damping */
    check_smd(0.7, 3.0, 2.2, 0);    /* zeta = 0.76 */
    check_smd(1.0, 10.0, 0.1, 0.2); /* actuator with a rate gain */
    check_smd(3.0, 5.0, 0.4, -0.5);

    /* no actuator, no sensor, neither: dimensions 0, eigenvalues still right */
    check_io("no actuator", 0, 1);
    check_io("no sensor", 1, 0);
    check_io("no inputs or outputs", 0, 0);
    return test_summary("smd");
}
