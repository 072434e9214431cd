/* Gyroscopic systems against classical results:
 * - a uniform disk rolling upright on the ground (radius r, I_axle = m r^2/2,
 *   I_diam = m r^2/4): linearising about straight rolling at speed v, the
 *   lean phi and heading psi obey
 *     (A + m r^2) phi'' - m g r phi + (C + m r^2) W psi' = 0,
 *     A psi'' - C W phi' = 0            (W = v / r, A = I_diam, C = I_axle)
 *   (signs up to the orientation of the axes), so besides zero roots the
 *   eigenvalues are +-s with s^2 = [m g r - (C + m r^2) C W^2 / A] / (A + m r^2)
 *   = 4 (g r - 3 v^2) / (5 r^2): stable (imaginary) iff v > sqrt(g r / 3).
 * - a symmetric top on a ball joint (axial Ia, transverse It about the
 *   centre, centre at height l, spin w): with J = It + m l^2 and the tilt
 *   written as one complex number, J s^2 - j Ia w s - m g l = 0, so
 *   s = [j Ia w +- sqrt(4 J m g l - Ia^2 w^2)] / (2 J) and conjugates:
 *   stable iff Ia^2 w^2 > 4 J m g l.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "phys_util.h"

static const double g0 = 9.81;

/* The disk; z_up: ground plane z = 0, centre at (0,0,r), g along -z, and
 * rolling forward (+x) needs a spin of +v/r about +y (the contact point
 * (0,0,-r) from the centre must have zero velocity: v + w x (0,0,-r) = 0);
 * otherwise the bicycle's axes (z down, centre at (0,0,-r), spin -v/r).
 * variant 1: the road contact has a rolling_axis (the axle): the contact
 * point moves round the rim as the disk rolls.  variant 0 (how
 * bicycle_model.h models its wheels): no rolling axis, and a rigid point
 * 'speed' at the centre holds the forward motion, as the bicycle's frame
 * is held; without either (variant 2) the holonomic longitudinal
 * constraint makes the contact a pivot fixed on the rim, and the disk falls
 * forward about it like an inverted pendulum,
 * s^2 = m g r / (I_axle + m r^2) = 2 g / (3 r), besides the lean pair. */
static eom_system *disk_build_motion(double m, double r, double v, int z_up, int variant,
                                     double spin, double v_lat);

static eom_system *disk_build(double m, double r, double v, int z_up, int variant)
{
    return disk_build_motion(m, r, v, z_up, variant, 1.0, 0.0);
}

/* spin: the factor on the rolling spin v / r; v_lat: a sideways velocity. */
static eom_system *disk_build_motion(double m, double r, double v, int z_up, int variant,
                                     double spin, double v_lat)
{
    int rolling = variant == 1;
    eom_system *s = eom_system_create("rolling disk");
    double zs = z_up ? 1.0 : -1.0;
    eom_body_desc b;
    eom_body_init(&b);
    b.name = "disk";
    b.mass = m;
    pv3(b.location, 0, 0, zs * r);
    pv3(b.momentsofinertia, m * r * r / 4, m * r * r / 2, m * r * r / 4);
    pv3(b.velocity, v, v_lat, 0);
    pv3(b.angular_velocity, 0, spin * zs * v / r, 0);
    eom_add_body(s, &b);
    p_weight(s, "disk", 0, 0, -zs * g0);
    eom_rigid_point_desc p;
    eom_rigid_point_init(&p);
    p.name = "road";
    p.body1 = "disk";
    p.body2 = "ground";
    pv3(p.location, 0, 0, 0);
    p.forces = 2; /* vertical and longitudinal: normal to the axle */
    p.moments = 0;
    pv3(p.axis, 0, 1, 0);
    if (rolling)
        pv3(p.rolling_axis, 0, 1, 0);
    eom_add_rigid_point(s, &p);
    eom_nh_point_desc t;
    eom_nh_point_init(&t);
    t.name = "tire";
    t.body1 = "disk";
    t.body2 = "ground";
    pv3(t.location, 0, 0, 0);
    t.forces = 1; /* lateral */
    t.moments = 0;
    pv3(t.axis, 0, 1, 0);
    eom_add_nh_point(s, &t);
    if (variant == 0)
        p_rigid(s, "speed", "disk", "ground", 0, 0, zs * r, 1, 0, 1, 0, 0);
    return s;
}

/* Largest real part of the non-zero eigenvalues (exact zeros deflated);
 * the non-zero eigenvalues in ev. */
static int disk_eigs(double m, double r, double v, int z_up, int rolling, test_eig *ev,
                     double *maxre)
{
    eom_system *s = disk_build(m, r, v, z_up, rolling);
    eom_result *res = NULL;
    int st = eom_linearise(s, &res);
    CHECK_MSG(st == EOM_OK, "disk v=%g: %s", v, eom_errmsg(s));
    if (!st)
        *maxre = p_max_real(res, ev);
    eom_result_free(res);
    eom_system_free(s);
    return st;
}

static void disk_case(double m, double r, int z_up, int rolling)
{
    double vc = sqrt(g0 * r / 3), scale = sqrt(g0 / r);
    static const char *names[3] = {"speed held", "rolling axis", "pinned contact"};
    char tag[64];
    snprintf(tag, sizeof tag, "%s, %s", z_up ? "z up" : "z down", names[rolling]);
    int extra = rolling == 2 ? 2 : 0;
    double sp = sqrt(2 * g0 / (3 * r)); /* the pinned contact's pitch root */
    /* eigenvalues at a few speeds against +-s */
    const double f[] = {0, 0.5, 0.8, 1.2, 2.0, 4.0};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        double v = f[i] * vc, maxre;
        test_eig ev;
        if (disk_eigs(m, r, v, z_up, rolling, &ev, &maxre))
            return;
        double s2 = 4 * (g0 * r - 3 * v * v) / (5 * r * r);
        CHECK_MSG(ev.n == 2 + extra, "%s v=%g: %d non-zero eigenvalues", tag, v, ev.n);
        if (extra) {
            CHECK_EIG(&ev, sp, 0, 1e-9, 0);
            CHECK_EIG(&ev, -sp, 0, 1e-9, 0);
        }
        if (s2 > 0) {
            CHECK_EIG(&ev, sqrt(s2), 0, 1e-9, 0);
            CHECK_EIG(&ev, -sqrt(s2), 0, 1e-9, 0);
            CHECK_MSG(maxre > 1e-3 * scale, "%s v=%g: max re %g", tag, v, maxre);
        } else {
            CHECK_EIG(&ev, 0, sqrt(-s2), 1e-9, 1e-12 * scale);
            CHECK_EIG(&ev, 0, -sqrt(-s2), 1e-9, 1e-12 * scale);
            if (!extra)
                CHECK_MSG(maxre < 1e-9 * scale, "%s v=%g: max re %g", tag, v, maxre);
        }
    }
    if (extra)
        return; /* always unstable */
    /* the critical speed by bisection on "has a root with positive real
     * part" */
    double lo = 0.5 * vc, hi = 2 * vc;
    for (int it = 0; it < 40; it++) {
        double mid = 0.5 * (lo + hi), maxre;
        test_eig ev;
        if (disk_eigs(m, r, mid, z_up, rolling, &ev, &maxre))
            return;
        if (maxre > 1e-7 * scale)
            lo = mid;
        else
            hi = mid;
    }
    double vcrit = 0.5 * (lo + hi);
    CHECK_MSG(fabs(vcrit - vc) <= 1e-6 * vc, "%s: critical speed %.12g, expected %.12g", tag,
              vcrit, vc);
    printf("%s: critical speed %.12g (sqrt(g r / 3) = %.12g)\n", tag, vcrit, vc);
}

/* The top: mass m, centre at (0,0,l) above a ball joint at the origin. */
static void top_case(double m, double Ia, double It, double l, double w)
{
    eom_system *s = eom_system_create("top");
    eom_body_desc b;
    eom_body_init(&b);
    b.name = "top";
    b.mass = m;
    pv3(b.location, 0, 0, l);
    pv3(b.momentsofinertia, It, It, Ia);
    pv3(b.angular_velocity, 0, 0, w);
    eom_add_body(s, &b);
    p_weight(s, "top", 0, 0, -g0);
    p_rigid(s, "pivot", "top", "ground", 0, 0, 0, 3, 0, 0, 0, 0);
    eom_result *r = p_linearised(s, "top w=%g", w);
    if (!r)
        return;
    test_eig ev;
    double maxre = p_max_real(r, &ev);
    double J = It + m * l * l, disc = Ia * Ia * w * w - 4 * J * m * g0 * l;
    double scale = fabs(Ia * w) / (2 * J) + sqrt(m * g0 * l / J);
    CHECK_MSG(ev.n == 4, "top w=%g: %d non-zero eigenvalues", w, ev.n);
    for (int sg = -1; sg <= 1; sg += 2)
        for (int cj = -1; cj <= 1; cj += 2) {
            double re, im;
            if (disc >= 0) {
                re = 0;
                im = cj * (Ia * w + sg * sqrt(disc)) / (2 * J);
            } else {
                re = sg * sqrt(-disc) / (2 * J);
                im = cj * Ia * w / (2 * J);
            }
            CHECK_EIG(&ev, re, im, 1e-9, 1e-12 * scale);
        }
    if (disc > 0)
        CHECK_MSG(maxre < 1e-9 * scale, "top w=%g (stable): max re %g", w, maxre);
    else
        CHECK_MSG(maxre > 1e-3 * scale, "top w=%g (unstable): max re %g", w, maxre);
    eom_result_free(r);
    eom_system_free(s);
}

/* A reference motion that breaks a constraint is refused, naming the item
 * and both bodies: the spin of the wrong sign (or size) slides the road
 * contact, a sideways velocity slides the tire.  A spin right to 1e-9 is
 * accepted, and the 'speed' point (at the mass centre, holding the forward
 * speed) is not a violation. */
static void motion_case(int z_up, int variant, double spin, double v_lat, const char *item)
{
    double r = 0.3, v = 2.0;
    eom_system *s = disk_build_motion(2.0, r, v, z_up, variant, spin, v_lat);
    eom_result *res = NULL;
    int st = eom_linearise(s, &res);
    if (!item) {
        CHECK_MSG(st == EOM_OK, "spin %g, v_lat %g: %s", spin, v_lat, eom_errmsg(s));
    } else {
        CHECK_MSG(st == EOM_ERR_INVALID_VALUE, "spin %g v_lat %g variant %d: status %d", spin,
                  v_lat, variant, st);
        CHECK_CONTAINS(eom_errmsg(s), item);
        CHECK_CONTAINS(eom_errmsg(s), "'disk'");
        CHECK_CONTAINS(eom_errmsg(s), "'ground'");
        CHECK(res == NULL);
    }
    eom_result_free(res);
    eom_system_free(s);
}

static void reference_motion_cases(void)
{
    for (int z_up = 0; z_up <= 1; z_up++)
        for (int variant = 0; variant <= 2; variant++) {
            motion_case(z_up, variant, 1.0, 0.0, NULL);
            motion_case(z_up, variant, 1.0 + 1e-9, 0.0, NULL);
            motion_case(z_up, variant, -1.0, 0.0, "'road'");
            motion_case(z_up, variant, 1.01, 0.0, "'road'");
            motion_case(z_up, variant, 0.0, 0.0, "'road'");
            motion_case(z_up, variant, 1.0, 0.1, "'tire'");
        }
}

/* A steady motion keeps every v and w: a rotor spinning at w about z on
 * a bearing, with a second body welded to it (or hinged about z) at
 * offset d, is steady only when d lies on the spin axis.  Off it, the
 * second body's centre would move on a circle; the relative velocity at
 * the weld is zero (its velocity given as w x d), but the points would
 * accelerate apart by w^2 |d| and the linearisation was wrong with EOM_OK
 * (a rotor cut into welded halves off its axis: roots 6 % off). */
static void steady_case(double w, double dx, double dz, int moments, int steady)
{
    /* a third body, 1 m away, on its own bearing, gives the model its size */
    eom_system *s = eom_system_create("rotor");
    eom_body_desc b;
    eom_body_init(&b);
    b.name = "rotor";
    b.mass = 2;
    pv3(b.momentsofinertia, 0.1, 0.1, 0.2);
    pv3(b.angular_velocity, 0, 0, w);
    eom_add_body(s, &b);
    b.name = "blade";
    b.mass = 0.5;
    pv3(b.location, dx, 0, dz);
    pv3(b.velocity, 0, w * dx, 0); /* w x d */
    eom_add_body(s, &b);
    p_body(s, "idler", 1, 1, 0, 0, 0.1, 0.1, 0.2);
    p_rigid(s, "bearing", "rotor", "ground", 0, 0, 0, 3, 2, 0, 0, 1);
    p_rigid(s, "root", "blade", "rotor", 0, 0, dz, 3, moments, 0, 0, 1);
    p_rigid(s, "idler bearing", "idler", "ground", 1, 0, 0, 3, 3, 0, 0, 1);
    eom_result *res = NULL;
    int st = eom_linearise(s, &res);
    if (steady) {
        CHECK_MSG(st == EOM_OK, "w %g, d = (%g, 0, %g): %s", w, dx, dz, eom_errmsg(s));
    } else {
        CHECK_MSG(st == EOM_ERR_INVALID_VALUE, "w %g, d = (%g, 0, %g), %d moments: status %d", w,
                  dx, dz, moments, st);
        CHECK_CONTAINS(eom_errmsg(s), "'root'");
        CHECK_CONTAINS(eom_errmsg(s), "is not steady");
        CHECK(res == NULL);
    }
    eom_result_free(res);
    eom_system_free(s);
}

static void steady_cases(void)
{
    steady_case(30, 0.0, 0.2, 3, 1);  /* on the axis: steady */
    steady_case(30, 0.0, 0.2, 2, 1);
    steady_case(30, 0.2, 0.0, 3, 0);  /* welded off the axis */
    steady_case(30, 0.2, 0.1, 2, 0);  /* hinged about z off the axis */
    steady_case(30, 1e-3, 0.0, 3, 0); /* 1e-3 of the model's size */
    steady_case(30, 1e-9, 0.0, 3, 1); /* the axis missing by 1e-9 of it: no violation */
    /* spins whose squares leave the range: judged in units of the spin */
    steady_case(1e200, 0.0, 0.2, 3, 1);
    steady_case(1e200, 0.2, 0.0, 3, 0);
}

int main(void)
{
    steady_cases();
    reference_motion_cases();
    for (int z_up = 0; z_up <= 1; z_up++)
        for (int rolling = 0; rolling <= 2; rolling++) {
            disk_case(2.0, 0.3, z_up, rolling);
            disk_case(0.5, 0.05, z_up, rolling);
        }
    /* top: threshold w_c = 2 sqrt(J m g l) / Ia */
    double m = 0.5, Ia = 2e-4, It = 1.5e-4, l = 0.04;
    double wc = 2 * sqrt((It + m * l * l) * m * g0 * l) / Ia;
    const double f[] = {0.5, 0.9, 0.99, 1.01, 1.1, 2.0, 5.0};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        top_case(m, Ia, It, l, f[i] * wc);
        top_case(m, Ia, It, l, -f[i] * wc);
    }
    top_case(3.0, 0.05, 0.02, 0.2, 0.8 * 2 * sqrt((0.02 + 3.0 * 0.04) * 3.0 * g0 * 0.2) / 0.05);
    top_case(3.0, 0.05, 0.02, 0.2, 1.2 * 2 * sqrt((0.02 + 3.0 * 0.04) * 3.0 * g0 * 0.2) / 0.05);
    return test_summary("rolling");
}
