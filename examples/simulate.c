/* libeom inside another simulator: a user's own fixed-step time loop.
 *
 * libeom builds the linear model; the simulator owns time.  The program
 * builds the spring-mass-damper, takes the explicit state space
 * x' = A x + B u, y = C x + D u (eom_ss_explicit: the descriptor form of
 * eom_linearise reduced to ordinary differential equations), and steps it
 * with classical fourth-order Runge-Kutta under a step force of 1 N from
 * rest.  The sensed position is checked against the analytic step response
 *
 *   z(t) = (1/k) [1 - exp(-zeta wn t) (cos wd t + zeta/sqrt(1-zeta^2) sin wd t)]
 *
 * and the final value against 1/k.  Exit status 0 when they agree.
 *
 *   cc simulate.c $(pkg-config --cflags --libs eom) -lm -o simulate
 *
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <eom/eom.h>
#include <eom/eom_analysis.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void set3(double v[3], double x, double y, double z)
{
    v[0] = x;
    v[1] = y;
    v[2] = z;
}

static eom_system *smd(double m, double k, double c)
{
    eom_system *s = eom_system_create("Spring Mass Damper");
    if (!s)
        return NULL;
    eom_body_desc b;
    eom_body_init(&b);
    b.name = "block";
    b.mass = m;
    set3(b.location, 0, 0, 1);
    eom_add_body(s, &b);

    eom_rigid_point_desc slider;
    eom_rigid_point_init(&slider);
    slider.body1 = "block";
    slider.body2 = "ground";
    set3(slider.location, 0, 0, 1);
    slider.forces = 2;
    slider.moments = 3;
    set3(slider.axis, 0, 0, 1);
    eom_add_rigid_point(s, &slider);

    eom_spring_desc spring; /* a spring along a line this time */
    eom_spring_init(&spring);
    spring.name = "spring";
    spring.body1 = "block";
    spring.body2 = "ground";
    set3(spring.location1, 0, 0, 1);
    set3(spring.location2, 0, 0, 0);
    spring.stiffness = k;
    spring.damping = c;
    eom_add_spring(s, &spring);

    eom_actuator_desc f; /* positive: pushes block and ground apart (up) */
    eom_actuator_init(&f);
    f.name = "f";
    f.body1 = "block";
    f.body2 = "ground";
    set3(f.location1, 0, 0, 1);
    set3(f.location2, 0, 0, 0);
    eom_add_actuator(s, &f);

    eom_sensor_desc z; /* stretch of the line: upward motion positive */
    eom_sensor_init(&z);
    z.name = "z";
    z.body1 = "block";
    z.body2 = "ground";
    set3(z.location1, 0, 0, 1);
    set3(z.location2, 0, 0, 0);
    eom_add_sensor(s, &z);
    return s;
}

/* The model as the simulator sees it: plain arrays. */
typedef struct model {
    int n, m, p;
    const double *A, *B, *C, *D; /* column-major, borrowed from the eom_ss */
} model;

/* xdot = A x + B u */
static void deriv(const model *md, const double *x, const double *u, double *xdot)
{
    for (int i = 0; i < md->n; i++) {
        double s = 0;
        for (int j = 0; j < md->n; j++)
            s += md->A[i + j * md->n] * x[j];
        for (int j = 0; j < md->m; j++)
            s += md->B[i + j * md->n] * u[j];
        xdot[i] = s;
    }
}

/* One RK4 step of length h with the input held over the step. */
static void rk4_step(const model *md, double *x, const double *u, double h, double *work)
{
    int n = md->n;
    double *k1 = work, *k2 = k1 + n, *k3 = k2 + n, *k4 = k3 + n, *xt = k4 + n;
    deriv(md, x, u, k1);
    for (int i = 0; i < n; i++)
        xt[i] = x[i] + 0.5 * h * k1[i];
    deriv(md, xt, u, k2);
    for (int i = 0; i < n; i++)
        xt[i] = x[i] + 0.5 * h * k2[i];
    deriv(md, xt, u, k3);
    for (int i = 0; i < n; i++)
        xt[i] = x[i] + h * k3[i];
    deriv(md, xt, u, k4);
    for (int i = 0; i < n; i++)
        x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* y_0 = C x + D u, first output */
static double output0(const model *md, const double *x, const double *u)
{
    double y = 0;
    for (int j = 0; j < md->n; j++)
        y += md->C[0 + j * md->p] * x[j];
    for (int j = 0; j < md->m; j++)
        y += md->D ? md->D[0 + j * md->p] * u[j] : 0;
    return y;
}

int main(void)
{
    const double m = 1, k = 10, c = 2;
    const double wn = sqrt(k / m), zeta = c / (2 * sqrt(k * m)), wd = wn * sqrt(1 - zeta * zeta);
    int status = 1;

    eom_system *sys = smd(m, k, c);
    eom_result *res = NULL;
    eom_ss *ss = NULL, *ex = NULL;
    double *x = NULL, *work = NULL;
    if (!sys)
        return 1;
    int st = eom_linearise(sys, &res);
    if (st != EOM_OK) {
        fprintf(stderr, "simulate: %s\n", eom_errmsg(sys));
        goto done;
    }
    /* Descriptor state space -> explicit ODE (the actuator's input state is
     * algebraic and is eliminated). */
    if ((st = eom_ss_from_result(res, &ss)) != EOM_OK ||
        (st = eom_ss_explicit(ss, 0, &ex)) != EOM_OK) {
        fprintf(stderr, "simulate: explicit form: %s\n", eom_strerror(st));
        goto done;
    }

    model md;
    md.n = eom_ss_dimension(ex, EOM_DIM_STATES);
    md.m = eom_ss_dimension(ex, EOM_DIM_INPUTS);
    md.p = eom_ss_dimension(ex, EOM_DIM_OUTPUTS);
    md.A = eom_ss_matrix(ex, EOM_A, NULL, NULL);
    md.B = eom_ss_matrix(ex, EOM_B, NULL, NULL);
    md.C = eom_ss_matrix(ex, EOM_C, NULL, NULL);
    md.D = eom_ss_matrix(ex, EOM_D, NULL, NULL);
    printf("explicit model: %d states, %d input, %d output (descriptor: %d states)\n", md.n,
           md.m, md.p, eom_result_dimension(res, EOM_DIM_STATES));
    if (md.n < 1 || md.m != 1 || md.p != 1) {
        fprintf(stderr, "simulate: unexpected dimensions\n");
        goto done;
    }

    x = calloc((size_t)md.n, sizeof *x);
    work = calloc(5 * (size_t)md.n, sizeof *work);
    if (!x || !work)
        goto done;

    /* The simulator's loop: fixed step, input from the simulator. */
    const double h = 1e-3, tend = 20;
    const double u[1] = {1.0}; /* step force, N */
    const int steps = (int)(tend / h + 0.5);
    double maxerr = 0, z = 0;
    printf("      t         z (libeom + RK4)   z (analytic)\n");
    for (int i = 0; i <= steps; i++) {
        double t = i * h;
        z = output0(&md, x, u);
        double exact = (1 - exp(-zeta * wn * t) *
                                (cos(wd * t) + zeta / sqrt(1 - zeta * zeta) * sin(wd * t))) / k;
        if (fabs(z - exact) > maxerr)
            maxerr = fabs(z - exact);
        if (i % 2000 == 0)
            printf("  %6.2f   %16.12f   %16.12f\n", t, z, exact);
        if (i < steps)
            rk4_step(&md, x, u, h, work);
    }
    printf("largest error %.3g m; final value %.9f (1/k = %.9f)\n", maxerr, z, 1 / k);
    if (maxerr < 1e-9 && fabs(z - 1 / k) < 1e-4)
        status = 0;
    else
        fprintf(stderr, "simulate: the simulated response differs from the analytic one\n");

done:
    free(work);
    free(x);
    eom_ss_free(ex);
    eom_ss_free(ss);
    eom_result_free(res);
    eom_system_free(sys);
    return status;
}
