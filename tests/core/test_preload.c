/* Preloads and static deflections (method.md section 5) against statics:
 * a body hanging on a spring (tension m g, deflection m g / k down) or
 * standing on one (compression); two parallel springs (indeterminate:
 * shares k_i / (k1 + k2)); a spring of given preload; loads that cannot be
 * balanced.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "phys_util.h"

static const double g0 = 9.81;

/* A block of mass m at (0,0,0) on a vertical slider (x, y and all rotations
 * held), weight along -z. */
static eom_system *block_on_slider(double m)
{
    eom_system *s = eom_system_create("block");
    p_body(s, "block", m, 0, 0, 0, 0.1, 0.2, 0.3);
    p_weight(s, "block", 0, 0, -g0);
    p_rigid(s, "slider", "block", "ground", 0, 0, 0, 2, 3, 0, 0, 1);
    return s;
}

static int count_warnings_with(const eom_result *r, const char *text)
{
    int n = 0;
    for (int i = 0; i < eom_result_warning_count(r); i++)
        if (strstr(eom_result_warning(r, i), text))
            n++;
    return n;
}

/* The static deflection of the block: (0, 0, dz, 0, 0, 0). */
static void check_deflection(const eom_result *r, double dz, double scale)
{
    const double *d = eom_result_deflection(r, 0);
    CHECK(d != NULL);
    if (!d)
        return;
    CHECK_CLOSE(d[2], dz, 1e-10, 0);
    for (int i = 0; i < 6; i++)
        if (i != 2)
            CHECK_MSG(fabs(d[i]) <= 1e-12 * scale, "deflection[%d] = %g", i, d[i]);
}

/* One spring: above the block (hanging, tension +m g) or below it
 * (standing, compression: -m g).  Both deflect the block by m g / k down. */
static void single_spring(double m, double k, int above)
{
    eom_system *s = block_on_slider(m);
    const double l1[3] = {0, 0, 0}, l2[3] = {0, 0, above ? 1.0 : -1.0};
    p_spring(s, "spring", "block", l1, "ground", l2, k, 0, 0);
    eom_result *r = p_linearised(s, "single spring");
    if (!r)
        return;
    const eom_preload *p = p_preload(r, "spring");
    CHECK(p && p->kind == EOM_PRELOAD_TENSION && p->count == 1);
    /* a positive preload is tension: the hanging spring pulls the block up
     * towards its ground end; the standing one pushes it up, compression */
    if (p)
        CHECK_CLOSE(p->values[0], above ? m * g0 : -m * g0, 1e-12, 0);
    check_deflection(r, -m * g0 / k, m * g0 / k);
    /* the slider carries nothing */
    const eom_preload *q = p_preload(r, "slider");
    CHECK(q && q->kind == EOM_PRELOAD_POINT && q->count == 6);
    if (q)
        for (int i = 0; i < 6; i++)
            CHECK(fabs(q->values[i]) <= 1e-12 * m * g0);
    test_eig ev;
    test_eigenvalues(r, 0, &ev);
    CHECK(ev.n == 2);
    CHECK_EIG(&ev, 0, sqrt(k / m), 1e-10, 0);
    CHECK_MSG(eom_result_warning_count(r) == 0, "unexpected warning %s", eom_result_warning(r, 0));
    eom_result_free(r);
    eom_system_free(s);
}

/* Two springs above the block at different places (rotations are held):
 * statically indeterminate, shared by stiffness. */
static void parallel_springs(double m, double k1, double k2)
{
    eom_system *s = block_on_slider(m);
    const double a1[3] = {-0.2, 0, 0}, a2[3] = {-0.2, 0, 1};
    const double b1[3] = {0.3, 0.1, 0}, b2[3] = {0.3, 0.1, 0.8};
    p_spring(s, "left", "block", a1, "ground", a2, k1, 0, 0);
    p_spring(s, "right", "block", b1, "ground", b2, k2, 0, 0);
    eom_result *r = p_linearised(s, "parallel springs");
    if (!r)
        return;
    const eom_preload *p1 = p_preload(r, "left"), *p2 = p_preload(r, "right");
    CHECK(p1 && p2);
    if (p1 && p2) {
        CHECK_CLOSE(p1->values[0], k1 / (k1 + k2) * m * g0, 1e-12, 0);
        CHECK_CLOSE(p2->values[0], k2 / (k1 + k2) * m * g0, 1e-12, 0);
    }
    check_deflection(r, -m * g0 / (k1 + k2), m * g0 / (k1 + k2));
    test_eig ev;
    test_eigenvalues(r, 0, &ev);
    CHECK_EIG(&ev, 0, sqrt((k1 + k2) / m), 1e-10, 0);
    /* method.md 5: the augmented system is regular here (the springs fix
     * the only free motion), so the preloads are not a best guess and no
     * best-guess warning may be raised.  (method.md asks for no other
     * warning either; the engine adds one saying that the flexible items
     * are statically indeterminate, which is true and names both: allowed,
     * but then it must name both springs.) */
    CHECK(count_warnings_with(r, "best guess") == 0);
    for (int i = 0; i < eom_result_warning_count(r); i++) {
        const char *w = eom_result_warning(r, i);
        CHECK_CONTAINS(w, "item 'left' (spring)");
        CHECK_CONTAINS(w, "item 'right' (spring)");
    }
    printf("parallel springs: %d warning(s)%s%s\n", eom_result_warning_count(r),
           eom_result_warning_count(r) ? ": " : "",
           eom_result_warning_count(r) ? eom_result_warning(r, 0) : "");
    eom_result_free(r);
    eom_system_free(s);
}

/* A spring above of given preload P0 and one below (unknown): equilibrium
 * P0 - T_below - m g = 0 fixes T_below = P0 - m g; without the given value
 * the pair would be indeterminate.  The block sinks by (m g - P0) / k2
 * (the given spring's own deflection takes up the rest). */
static void given_preload(double m, double k1, double k2, double P0, double k3)
{
    eom_system *s = block_on_slider(m);
    eom_spring_desc d;
    eom_spring_init(&d);
    d.name = "given";
    d.body1 = "block";
    d.body2 = "ground";
    pv3(d.location1, 0, 0, 0);
    pv3(d.location2, 0, 0, 1);
    d.stiffness = k1;
    d.preload = P0;
    eom_add_spring(s, &d);
    const double l1[3] = {0.1, 0, 0}, l2[3] = {0.1, 0, -0.5};
    p_spring(s, "below", "block", l1, "ground", l2, k2, 0, 0);
    if (k3 > 0) {
        /* a third spring below, beside the other: now the two below share
         * T_below = P0 - m g by stiffness (the indeterminate branch) */
        const double l3[3] = {-0.1, 0.2, 0}, l4[3] = {-0.1, 0.2, -0.7};
        p_spring(s, "below 2", "block", l3, "ground", l4, k3, 0, 0);
    }
    eom_result *r = p_linearised(s, "given preload");
    if (!r)
        return;
    const eom_preload *p1 = p_preload(r, "given"), *p2 = p_preload(r, "below");
    CHECK(p1 && p2);
    if (p1 && p2) {
        CHECK_MSG(p1->values[0] == P0, "given preload %.17g reported as %.17g (diff %g)", P0,
                  p1->values[0], p1->values[0] - P0);
        /* method.md 5: springs of known preload "report exactly the given
         * value" */
        CHECK_CLOSE(p2->values[0], (P0 - m * g0) * k2 / (k2 + k3), 1e-12, 0);
    }
    if (k3 > 0) {
        const eom_preload *p3 = p_preload(r, "below 2");
        CHECK(p3 != NULL);
        if (p3)
            CHECK_CLOSE(p3->values[0], (P0 - m * g0) * k3 / (k2 + k3), 1e-12, 0);
    }
    check_deflection(r, -(m * g0 - P0) / (k2 + k3), m * g0 / k2);
    CHECK(count_warnings_with(r, "best guess") == 0);
    eom_result_free(r);
    eom_system_free(s);
}

/* Only a spring of given preload that does not balance the weight. */
static void given_preload_unbalanced(void)
{
    eom_system *s = block_on_slider(2.0);
    eom_spring_desc d;
    eom_spring_init(&d);
    d.name = "given";
    d.body1 = "block";
    d.body2 = "ground";
    pv3(d.location1, 0, 0, 0);
    pv3(d.location2, 0, 0, 1);
    d.stiffness = 100;
    d.preload = 0.5 * 2.0 * g0;
    eom_add_spring(s, &d);
    eom_result *r = NULL;
    CHECK_STATUS(eom_linearise(s, &r), EOM_ERR_NOT_EQUILIBRIUM);
    CHECK(r == NULL);
    CHECK_CONTAINS(eom_errmsg(s), "body 'block'");
    eom_result_free(r);
    eom_system_free(s);
}

static void unbalanced(void)
{
    /* a free body under gravity */
    {
        eom_system *s = eom_system_create("falling");
        p_body(s, "floater", 1.5, 0.2, 0.3, 0.4, 0.1, 0.1, 0.1);
        p_weight(s, "floater", 0, 0, -g0);
        eom_result *r = NULL;
        CHECK_STATUS(eom_linearise(s, &r), EOM_ERR_NOT_EQUILIBRIUM);
        CHECK(r == NULL);
        CHECK_CONTAINS(eom_errmsg(s), "body 'floater'");
        eom_system_free(s);
    }
    /* a block on a vertical slider with nothing holding it up */
    {
        eom_system *s = block_on_slider(1.0);
        eom_result *r = NULL;
        CHECK_STATUS(eom_linearise(s, &r), EOM_ERR_NOT_EQUILIBRIUM);
        CHECK_CONTAINS(eom_errmsg(s), "body 'block'");
        eom_system_free(s);
    }
    /* two free bodies: the heavier one has the largest residual and is
     * named first */
    {
        eom_system *s = eom_system_create("two");
        p_body(s, "light", 1.0, 0, 0, 0, 0.1, 0.1, 0.1);
        p_weight(s, "light", 0, 0, -g0);
        p_body(s, "heavy", 5.0, 1, 0, 0, 0.1, 0.1, 0.1);
        p_weight(s, "heavy", 0, 0, -g0);
        eom_result *r = NULL;
        CHECK_STATUS(eom_linearise(s, &r), EOM_ERR_NOT_EQUILIBRIUM);
        const char *msg = eom_errmsg(s);
        const char *h = strstr(msg, "body 'heavy'"), *l = strstr(msg, "body 'light'");
        CHECK_MSG(h != NULL, "%s", msg);
        CHECK_MSG(!l || (h && h < l), "heavy not named first: %s", msg);
        eom_system_free(s);
    }
    /* one body balanced (on a spring), one not: only the free one named */
    {
        eom_system *s = block_on_slider(1.0);
        const double l1[3] = {0, 0, 0}, l2[3] = {0, 0, 1};
        p_spring(s, "spring", "block", l1, "ground", l2, 100, 0, 0);
        p_body(s, "loose", 0.5, 3, 0, 0, 0.1, 0.1, 0.1);
        eom_load_desc ld;
        eom_load_init(&ld);
        ld.body = "loose";
        pv3(ld.location, 3, 0, 0);
        pv3(ld.force, 2, 0, 0);
        eom_add_load(s, &ld);
        eom_result *r = NULL;
        CHECK_STATUS(eom_linearise(s, &r), EOM_ERR_NOT_EQUILIBRIUM);
        const char *msg = eom_errmsg(s);
        CHECK_CONTAINS(msg, "body 'loose'");
        CHECK_MSG(!strstr(msg, "body 'block'"), "%s", msg);
        eom_system_free(s);
    }
}

int main(void)
{
    single_spring(2.0, 400.0, 1);
    single_spring(2.0, 400.0, 0);
    single_spring(0.3, 7.0, 1);
    parallel_springs(2.0, 100.0, 300.0);
    parallel_springs(1.0, 5.0, 5.0);
    given_preload(2.0, 100.0, 300.0, 0.3 * 2.0 * g0, 0);
    given_preload(1.0, 50.0, 80.0, 25.0, 0);
    given_preload(2.0, 100.0, 300.0, 0.3 * 2.0 * g0, 150.0);
    given_preload(1.0, 50.0, 80.0, 25.0, 20.0);
    given_preload_unbalanced();
    unbalanced();
    return test_summary("preload");
}
