/* Spring-mass-damper with the libeom builder API.
 *
 * A block of mass m on a vertical slider, held by a spring k and a damper c
 * to the ground, pushed by a force f and watched by a position sensor.  The
 * program builds the system, linearises it, prints the state space and the
 * eigenvalues, and checks them against the analytic roots
 * -c/2m +- i sqrt(k/m - (c/2m)^2).  Exit status 0 when they agree.
 *
 *   cc smd.c $(pkg-config --cflags --libs eom) -lm -o smd && ./smd
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <eom/eom.h>
#include <eom/eom_analysis.h>

#include <math.h>
#include <stdio.h>

static void set3(double v[3], double x, double y, double z)
{
    v[0] = x;
    v[1] = y;
    v[2] = z;
}

/* Prints an r-by-c column-major matrix. */
static void print_matrix(const char *name, const double *M, int r, int c)
{
    printf("%s (%d x %d)\n", name, r, c);
    for (int i = 0; i < r; i++) {
        for (int j = 0; j < c; j++)
            printf(" %12.6g", M[i + (size_t)j * r]);
        printf("\n");
    }
}

int main(void)
{
    const double m = 1.0, k = 10.0, c = 0.1;
    int status = 1;

    eom_system *sys = eom_system_create("Spring Mass Damper");
    if (!sys)
        return 1;

    eom_body_desc body;
    eom_body_init(&body); /* defaults first, always: it sets struct_size */
    body.name = "block";
    body.mass = m;
    set3(body.location, 0, 0, 1);
    eom_add_body(sys, &body);

    /* A slider: carries 2 forces (normal to the axis) and 3 moments, so the
     * block can only move along z. */
    eom_rigid_point_desc slider;
    eom_rigid_point_init(&slider);
    slider.name = "slider";
    slider.body1 = "block";
    slider.body2 = "ground";
    set3(slider.location, 0, 0, 1);
    slider.forces = 2;
    slider.moments = 3;
    set3(slider.axis, 0, 0, 1);
    eom_add_rigid_point(sys, &slider);

    /* Spring and damper in one flexible point acting along z. */
    eom_flex_point_desc spring;
    eom_flex_point_init(&spring);
    spring.name = "spring";
    spring.body1 = "block";
    spring.body2 = "ground";
    set3(spring.location, 0, 0, 0.5);
    spring.forces = 1;
    spring.moments = 0;
    set3(spring.axis, 0, 0, 1);
    spring.stiffness[0] = k;
    spring.damping[0] = c;
    eom_add_flex_point(sys, &spring);

    eom_actuator_desc force;
    eom_actuator_init(&force);
    force.name = "f";
    force.body1 = "block";
    force.body2 = "ground";
    set3(force.location1, 0, 0, 1);
    set3(force.location2, 0, 0, 0);
    force.units = "N";
    eom_add_actuator(sys, &force);

    eom_sensor_desc z;
    eom_sensor_init(&z);
    z.name = "z";
    z.body1 = "block";
    z.body2 = "ground";
    set3(z.location1, 0, 0, 1);
    set3(z.location2, 0, 0, 0);
    z.units = "m";
    /* eom_add_* report argument errors only; the physics is checked by
     * eom_linearise, which names the item at fault. */
    if (eom_add_sensor(sys, &z) != EOM_OK) {
        fprintf(stderr, "smd: %s\n", eom_errmsg(sys));
        eom_system_free(sys);
        return 1;
    }

    eom_result *res = NULL;
    int st = eom_linearise(sys, &res);
    if (st != EOM_OK) {
        fprintf(stderr, "smd: %s (%s)\n", eom_errmsg(sys), eom_strerror(st));
        eom_system_free(sys);
        return 1;
    }
    for (int i = 0; i < eom_result_warning_count(res); i++)
        fprintf(stderr, "smd: warning: %s\n", eom_result_warning(res, i));

    int n = eom_result_dimension(res, EOM_DIM_STATES);
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS);
    int no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    printf("%s: %d states, %d inputs, %d outputs\n", eom_result_name(res), n, ni, no);
    static const char *const names[] = {"A", "B", "C", "D", "E"};
    for (int w = EOM_A; w <= EOM_E; w++) {
        int r, cols;
        const double *M = eom_result_matrix(res, (eom_matrix)w, &r, &cols);
        if (M)
            print_matrix(names[w], M, r, cols);
    }

    eom_analysis_options opts;
    eom_analysis_options_init(&opts);
    opts.flags = 0; /* eigenvalues only */
    eom_analysis *an = NULL;
    st = eom_analyse_result(res, &opts, &an);
    if (st != EOM_OK) {
        fprintf(stderr, "smd: analysis failed: %s\n", eom_strerror(st));
        goto done;
    }

    const double sigma = -c / (2 * m), wd = sqrt(k / m - sigma * sigma);
    int count = eom_analysis_eigen_count(an);
    const double *ev = eom_analysis_eigenvalues(an);
    const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
    const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
    printf("eigenvalues (analytic %.9f +- %.9f i)\n", sigma, wd);
    int matched = 0;
    for (int i = 0; i < count; i++) {
        double re = ev[2 * i], im = ev[2 * i + 1];
        printf("  %+.9f %+.9f i   %.6f Hz  zeta %.6f\n", re, im, fn[i], zeta[i]);
        if (fabs(re - sigma) < 1e-9 && fabs(fabs(im) - wd) < 1e-9)
            matched++;
    }
    if (count == 2 && matched == 2)
        status = 0;
    else
        fprintf(stderr, "smd: eigenvalues differ from the analytic ones\n");

done:
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
    return status;
}
