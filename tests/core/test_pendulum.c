/* Pendulums: a compound pendulum on a hinge, w^2 = m g l / (I + m l^2)
 * (and the inverted one, real roots +-w); a point mass on a link with its
 * other motions held, w^2 = g / l; a hinge given twice (redundant
 * constraints: a warning naming both, and the same frequency).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "phys_util.h"

/* A body of mass m and inertia Ih about the hinge axis (through its
 * centre) hinged at distance l above (inverted: below) its centre, which
 * sits at c.  axis 1: hinge along y, 0: along x. */
static void compound(double m, double Ih, double l, double g, const double c[3], int axis_y,
                     int inverted, int twice)
{
    eom_system *s = eom_system_create("pendulum");
    double ix = axis_y ? 0.3 : Ih, iy = axis_y ? Ih : 0.3;
    p_body(s, "bob", m, c[0], c[1], c[2], ix, iy, 0.2);
    p_weight(s, "bob", 0, 0, -g);
    double hz = c[2] + (inverted ? -l : l);
    double ax = axis_y ? 0 : 1, ay = axis_y ? 1 : 0;
    p_rigid(s, "hinge a", "bob", "ground", c[0], c[1], hz, 3, 2, ax, ay, 0);
    if (twice)
        p_rigid(s, "hinge b", "bob", "ground", c[0], c[1], hz, 3, 2, ax, ay, 0);
    eom_result *r = p_linearised(s, "compound pendulum");
    if (!r)
        return;
    CHECK(eom_result_dimension(r, EOM_DIM_DOF) == 1);
    double w2 = m * g * l / (Ih + m * l * l);
    test_eig ev;
    test_eigenvalues(r, 0, &ev);
    CHECK_MSG(ev.n == 2, "%d eigenvalues", ev.n);
    if (!inverted) {
        CHECK_EIG(&ev, 0, sqrt(w2), 1e-10, 0);
        CHECK_EIG(&ev, 0, -sqrt(w2), 1e-10, 0);
    } else {
        CHECK_EIG(&ev, sqrt(w2), 0, 1e-10, 0);
        CHECK_EIG(&ev, -sqrt(w2), 0, 1e-10, 0);
    }
    /* the hinge carries the weight.  The reported force f = S_f^T lambda is
     * the force the item applies to body1 (J^T lambda = -F, and a positive
     * lambda pulls body1 towards body2), so for the bob it is +m g z,
     * hanging or inverted; two hinges share it (the sum is checked). */
    double fz = 0;
    for (int i = 0; i < eom_result_preload_count(r); i++) {
        const eom_preload *p = eom_result_preload(r, i);
        if (p->type == EOM_ITEM_RIGID_POINT) {
            CHECK(p->kind == EOM_PRELOAD_POINT && p->count == 6);
            fz += p->values[2];
            CHECK(fabs(p->values[0]) < 1e-12 * m * g && fabs(p->values[1]) < 1e-12 * m * g);
            for (int k = 3; k < 6; k++)
                CHECK(fabs(p->values[k]) < 1e-12 * m * g * (1 + l));
        }
    }
    CHECK_CLOSE(fz, m * g, 1e-12, 0);
    if (twice) {
        int found = 0;
        for (int i = 0; i < eom_result_warning_count(r); i++) {
            const char *w = eom_result_warning(r, i);
            if (strstr(w, "item 'hinge a' (rigid_point)") && strstr(w, "item 'hinge b' (rigid_point)"))
                found = 1;
        }
        CHECK_MSG(found, "no warning names both hinges (%d warnings%s%s)",
                  eom_result_warning_count(r), eom_result_warning_count(r) ? ": " : "",
                  eom_result_warning_count(r) ? eom_result_warning(r, 0) : "");
    } else {
        CHECK_MSG(eom_result_warning_count(r) == 0, "unexpected warning: %s",
                  eom_result_warning(r, 0));
    }
    eom_result_free(r);
    eom_system_free(s);
}

/* A point-like bob on a rigid link of length l from a ground point above;
 * a rigid point at the bob holds its lateral (y) motion and all its
 * rotations, so only the x swing is left: w^2 = g / l. */
static void link_pendulum(double m, double l, double g)
{
    eom_system *s = eom_system_create("link pendulum");
    const double c[3] = {0.3, -0.2, 0.5};
    p_body(s, "bob", m, c[0], c[1], c[2], 1e-3, 2e-3, 3e-3);
    p_weight(s, "bob", 0, 0, -g);
    eom_link_desc k;
    eom_link_init(&k);
    k.name = "rod";
    k.body1 = "bob";
    k.body2 = "ground";
    pv3(k.location1, c[0], c[1], c[2]);
    pv3(k.location2, c[0], c[1], c[2] + l);
    eom_add_link(s, &k);
    p_rigid(s, "guide", "bob", "ground", c[0], c[1], c[2], 1, 3, 0, 1, 0);
    eom_result *r = p_linearised(s, "link pendulum");
    if (!r)
        return;
    test_eig ev;
    test_eigenvalues(r, 0, &ev);
    CHECK_MSG(ev.n == 2, "%d eigenvalues", ev.n);
    CHECK_EIG(&ev, 0, sqrt(g / l), 1e-10, 0);
    CHECK_EIG(&ev, 0, -sqrt(g / l), 1e-10, 0);
    /* the link above the bob is in tension m g */
    const eom_preload *p = p_preload(r, "rod");
    CHECK(p && p->kind == EOM_PRELOAD_TENSION && p->count == 1);
    if (p)
        CHECK_CLOSE(p->values[0], m * g, 1e-12, 0);
    eom_result_free(r);
    eom_system_free(s);
}

int main(void)
{
    const double o[3] = {0, 0, 0}, c[3] = {1.5, -0.7, 2.0};
    compound(2.0, 0.1, 0.5, 9.81, o, 1, 0, 0);
    compound(3.5, 0.02, 1.2, 9.81, c, 1, 0, 0);
    compound(1.0, 0.4, 0.25, 1.62, c, 0, 0, 0); /* hinge along x, lunar g */
    compound(2.0, 0.1, 0.5, 9.81, c, 1, 1, 0);  /* inverted */
    compound(2.0, 0.1, 0.5, 9.81, c, 1, 0, 1);  /* the hinge given twice */
    link_pendulum(1.0, 1.0, 9.81);
    link_pendulum(0.25, 2.5, 9.81);
    return test_summary("pendulum");
}
