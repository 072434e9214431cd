/* Quarter car with the libeom builder API (examples/models/quarter_car.json
 * in C).
 *
 * An unsprung mass (wheel) on a tyre spring, a sprung mass (body) on the
 * suspension spring and damper, both on vertical sliders, under gravity
 * (z up).  The road displacement z0 enters as a force kt z0 on the wheel.
 * The program prints the preloads (for these point items: the force and
 * moment each exerts on its body1, global axes, so the tyre pushes the wheel
 * up with the weight of both masses), the modes (body bounce near 1 Hz,
 * wheel hop near 10 Hz), the steady-state gains and a few points of the
 * frequency response of the body motion to the road, and checks that the
 * body follows a steady road displacement one to one.
 *
 *   cc quarter_car.c $(pkg-config --cflags --libs eom) -lm -o quarter_car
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

static void add_mass(eom_system *s, const char *name, double m, double z)
{
    eom_body_desc b;
    eom_body_init(&b);
    b.name = name;
    b.mass = m;
    set3(b.location, 0, 0, z);
    eom_add_body(s, &b);

    eom_weight_desc w; /* g unset: (0, 0, -9.81), z up */
    eom_weight_init(&w);
    w.body = name;
    eom_add_weight(s, &w);

    eom_rigid_point_desc slider; /* vertical motion only */
    eom_rigid_point_init(&slider);
    slider.body1 = name;
    slider.body2 = "ground";
    set3(slider.location, 0, 0, z);
    slider.forces = 2;
    slider.moments = 3;
    set3(slider.axis, 0, 0, 1);
    eom_add_rigid_point(s, &slider);
}

static void add_vertical_spring(eom_system *s, const char *name, const char *b1, const char *b2,
                                double z, double k, double c)
{
    eom_flex_point_desc f;
    eom_flex_point_init(&f);
    f.name = name;
    f.body1 = b1;
    f.body2 = b2;
    set3(f.location, 0, 0, z);
    f.forces = 1;
    f.moments = 0;
    set3(f.axis, 0, 0, 1);
    f.stiffness[0] = k;
    f.damping[0] = c;
    eom_add_flex_point(s, &f);
}

int main(void)
{
    const double mu = 50, ms = 500, ks = 18000, kt = 180000, cs = 1500;
    int status = 0;

    eom_system *s = eom_system_create("Quarter Car Model");
    if (!s)
        return 1;
    add_mass(s, "unsprung", mu, 0.3);
    add_mass(s, "sprung", ms, 0.6);
    add_vertical_spring(s, "tire", "unsprung", "ground", 0.15, kt, 0);
    add_vertical_spring(s, "susp", "sprung", "unsprung", 0.45, ks, cs);

    eom_actuator_desc road;
    eom_actuator_init(&road);
    road.name = "z0";
    road.body1 = "unsprung";
    road.body2 = "ground";
    set3(road.location1, 0.05, 0, 0.3);
    set3(road.location2, 0.05, 0, 0);
    road.gain = kt; /* force per metre of road displacement */
    road.units = "m";
    eom_add_actuator(s, &road);

    eom_sensor_desc y;
    eom_sensor_init(&y);
    y.name = "z1"; /* body displacement */
    y.body1 = "sprung";
    y.body2 = "ground";
    set3(y.location1, 0, 0.05, 0.6);
    set3(y.location2, 0, 0.05, 0);
    y.units = "m";
    eom_add_sensor(s, &y);
    y.name = "z2-z1"; /* suspension travel (stretch: extension positive) */
    y.body1 = "unsprung";
    y.body2 = "sprung";
    set3(y.location1, 0.1, 0, 0.3);
    set3(y.location2, 0.1, 0, 0.6);
    eom_add_sensor(s, &y);

    eom_result *res = NULL;
    int st = eom_linearise(s, &res);
    if (st != EOM_OK) {
        fprintf(stderr, "quarter_car: %s\n", eom_errmsg(s));
        eom_system_free(s);
        return 1;
    }

    printf("preloads (force and moment on body1, global axes)\n");
    for (int i = 0; i < eom_result_preload_count(res); i++) {
        const eom_preload *p = eom_result_preload(res, i);
        printf("  %-10s %-11s", p->name[0] ? p->name : "(unnamed)", eom_item_type_name(p->type));
        for (int j = 0; j < p->count; j++)
            printf(" %10.4g", p->values[j]);
        printf("\n");
    }

    eom_analysis_options opts;
    eom_analysis_options_init(&opts);
    opts.flags = EOM_ANALYSE_MINIMAL | EOM_ANALYSE_GAIN | EOM_ANALYSE_FREQUENCY;
    const double freq[] = {0.1, 1.0, 10.0, 100.0};
    opts.nfreq = 4;
    opts.freq_hz = freq;
    eom_analysis *an = NULL;
    st = eom_analyse_result(res, &opts, &an);
    if (st != EOM_OK) {
        fprintf(stderr, "quarter_car: analysis: %s\n", eom_strerror(st));
        eom_result_free(res);
        eom_system_free(s);
        return 1;
    }

    int n = eom_analysis_eigen_count(an);
    const double *ev = eom_analysis_eigenvalues(an);
    const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
    const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
    printf("eigenvalues\n");
    for (int i = 0; i < n; i++)
        printf("  %+10.5f %+10.5f i  %8.4f Hz  zeta %.4f\n", ev[2 * i], ev[2 * i + 1], fn[i],
               zeta[i]);

    int p = eom_result_dimension(res, EOM_DIM_OUTPUTS), m = eom_result_dimension(res, EOM_DIM_INPUTS);
    int gr, gc;
    const double *G = eom_analysis_gain(an, &gr, &gc);
    if (!G || gr != p || gc != m) {
        fprintf(stderr, "quarter_car: no steady-state gain\n");
        status = 1;
    } else {
        for (int i = 0; i < p; i++)
            printf("gain %s / %s = %.9g\n", eom_result_output_name(res, i),
                   eom_result_input_name(res, 0), G[i]);
        /* A steady road displacement lifts the body as much: z1/z0 = 1, and
         * leaves the suspension travel unchanged. */
        if (fabs(G[0] - 1) > 1e-8 || fabs(G[1]) > 1e-8) {
            fprintf(stderr, "quarter_car: unexpected steady-state gains\n");
            status = 1;
        }
    }

    const double *H = eom_analysis_freq_response(an);
    printf("|z1/z0| at");
    for (int k = 0; k < eom_analysis_freq_count(an); k++) {
        const double *h = H + 2 * (0 + 0 * p + k * p * m);
        printf(" %g Hz: %.4f;", eom_analysis_frequencies(an)[k], hypot(h[0], h[1]));
    }
    printf("\n");

    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(s);
    return status;
}
