/* Reports of one point: the spring-mass-damper, the bicycle at 5 m/s and a
 * model whose names hold every LaTeX special character.  Each report is
 * compiled with pdflatex once; its text must show the system name, the
 * bodies and the eigenvalues as the analysis gives them, and a Bode plot
 * page must be drawn.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "report_util.h"

/* Writes, compiles and reads the report of p in dir; returns its text. */
static char *report_of(const point *p, const char *dir)
{
    make_dir(dir);
    char err[256] = "";
    eom_report_options o;
    eom_report_options_init(&o);
    o.errbuf = err;
    o.errsize = sizeof err;
    o.date = "1 January 2026";
    int st = eom_report_write(dir, p->sys, p->res, p->an, &o);
    CHECK_MSG(st == EOM_OK, "eom_report_write: %s", err);
    if (st)
        return NULL;
    st = compile_report(dir);
    CHECK_MSG(st == 0, "pdflatex failed for %s", dir);
    if (st)
        return NULL;
    char *text = report_text(dir);
    CHECK_MSG(text != NULL, "pdftotext failed in %s", dir);
    return text;
}

/* Every eigenvalue of the analysis, as the table prints it. */
static void check_eigenvalues(const char *text, const eom_analysis *an, const char *what)
{
    const double *e = eom_analysis_eigenvalues(an);
    for (int k = 0; k < eom_analysis_eigen_count(an); k++) {
        char re[64], im[64];
        eom_report_format_number(e[2 * k], 6, re, sizeof re);
        eom_report_format_number(fabs(e[2 * k + 1]), 6, im, sizeof im);
        CHECK_MSG(has_number(text, e[2 * k], 6), "%s: eigenvalue %d: real part %s missing", what,
                  k, re);
        CHECK_MSG(has_number(text, fabs(e[2 * k + 1]), 6),
                  "%s: eigenvalue %d: imaginary part %s missing", what, k, im);
        const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
        /* a real root has no frequency (its |lambda| / 2 pi is not one) */
        if (e[2 * k + 1] != 0.0)
            CHECK_MSG(has_number(text, fn[k], 6), "%s: natural frequency %g missing", what, fn[k]);
    }
}

static void check_plot_page(const char *dir, const char *text, const char *needle)
{
    int page = page_with(text, needle);
    CHECK_MSG(page > 0, "%s: no page with '%s'", dir, needle);
    if (page <= 0)
        return;
    long dark = 0, blue = 0;
    CHECK_MSG(page_pixels(dir, page, &dark, &blue) == 0, "%s: pdftoppm page %d failed", dir, page);
    /* a 50 dpi A4 page has about 243 000 pixels; a plot's frame, grid, labels
     * and curve darken some thousands, the curve itself hundreds of blue ones */
    CHECK_MSG(dark > 3000, "%s: page %d nearly blank (%ld dark pixels)", dir, page, dark);
    CHECK_MSG(blue > 100, "%s: page %d shows no curve (%ld blue pixels)", dir, page, blue);
}

static void test_smd(void)
{
    point p;
    if (load_point(EOM_TEST_DATA "/smd.json", NULL, 0, &p) == EOM_OK) {
        char *t = report_of(&p, REPORT_WORK "/smd");
        if (t) {
            CHECK_CONTAINS(t, "Spring Mass Damper");
            CHECK_CONTAINS(t, "block");
            CHECK_CONTAINS(t, "spring force");
            CHECK_CONTAINS(t, "Eigenvalues");
            CHECK_CONTAINS(t, "Hankel singular values");
            CHECK_CONTAINS(t, "Steady-state gains");
            check_eigenvalues(t, p.an, "smd");
            /* the gain of z for f is 1/k = 0.1 m/N */
            CHECK_CONTAINS(t, "0.1");
            check_plot_page(REPORT_WORK "/smd", t, "Phase (deg)");
            free(t);
        }
    }
    point_free(&p);
}

static void test_bicycle(void)
{
    point p;
    if (load_point(EOM_TEST_DATA "/bicycle.json", "v", 5.0, &p) == EOM_OK) {
        char *t = report_of(&p, REPORT_WORK "/bicycle");
        if (t) {
            CHECK_CONTAINS(t, "Rigid Rider Bicycle");
            const char *bodies[] = {"frame", "fork", "front-wheel", "rear-wheel"};
            for (int i = 0; i < 4; i++)
                CHECK_CONTAINS(t, bodies[i]);
            CHECK_CONTAINS(t, "steer torque");
            CHECK_CONTAINS(t, "roll angle");
            check_eigenvalues(t, p.an, "bicycle");
            /* the published weave pair at 5 m/s */
            CHECK_CONTAINS(t, "-0.775342");
            CHECK_CONTAINS(t, "4.46487");
            check_plot_page(REPORT_WORK "/bicycle", t, "Phase (deg)");
            free(t);
        }
    }
    point_free(&p);
}

/* Names with every character LaTeX treats specially. */
static void test_names(void)
{
    eom_system *sys = eom_system_create("Odd_names 100% & #1 ${x}$ {braces} ~tilde^ \\back $5");
    eom_body_desc b;
    eom_body_init(&b);
    b.name = "m_1 %&#";
    b.mass = 2.0;
    b.location[2] = 1.0;
    eom_add_body(sys, &b);
    eom_body_init(&b);
    b.name = "{b}~^\\$";
    b.mass = 1.0;
    b.momentsofinertia[0] = b.momentsofinertia[1] = b.momentsofinertia[2] = 0.1;
    b.location[2] = 2.0;
    eom_add_body(sys, &b);
    eom_rigid_point_desc rp;
    eom_rigid_point_init(&rp);
    rp.name = "slide_1 #";
    rp.body1 = "m_1 %&#";
    rp.body2 = "ground";
    rp.location[0] = 0, rp.location[1] = 0, rp.location[2] = 1;
    rp.forces = 2;
    rp.moments = 3;
    rp.axis[0] = 0, rp.axis[1] = 0, rp.axis[2] = 1;
    eom_add_rigid_point(sys, &rp);
    rp.name = "slide_2 $\\alpha";
    rp.body1 = "{b}~^\\$";
    rp.body2 = "m_1 %&#";
    rp.location[2] = 2;
    eom_add_rigid_point(sys, &rp);
    eom_spring_desc s;
    eom_spring_init(&s);
    s.name = "k_{1} 50%";
    s.body1 = "m_1 %&#";
    s.body2 = "ground";
    s.location1[0] = 0, s.location1[1] = 0, s.location1[2] = 1;
    s.location2[0] = 0, s.location2[1] = 0, s.location2[2] = 0;
    s.stiffness = 100;
    s.damping = 1;
    eom_add_spring(sys, &s);
    s.name = "$k_2$";
    s.body1 = "{b}~^\\$";
    s.body2 = "m_1 %&#";
    s.location1[2] = 2;
    s.location2[2] = 1;
    s.stiffness = 50;
    s.damping = 0.5;
    eom_add_spring(sys, &s);
    eom_weight_desc w;
    eom_weight_init(&w);
    w.name = "g & #";
    w.body = "m_1 %&#";
    eom_add_weight(sys, &w);
    eom_actuator_desc a;
    eom_actuator_init(&a);
    a.name = "F_{in} ~^";
    a.body1 = "{b}~^\\$";
    a.body2 = "ground";
    a.location1[0] = 0, a.location1[1] = 0, a.location1[2] = 2;
    a.location2[0] = 0, a.location2[1] = 0, a.location2[2] = 0;
    a.units = "N_{}%";
    eom_add_actuator(sys, &a);
    eom_sensor_desc se;
    eom_sensor_init(&se);
    se.name = "$\\phi$";
    se.body1 = "m_1 %&#";
    se.body2 = "ground";
    se.location1[0] = 0, se.location1[1] = 0, se.location1[2] = 1;
    se.location2[0] = 0, se.location2[1] = 0, se.location2[2] = 0;
    se.units = "$\\mu$m & \\ {";
    eom_add_sensor(sys, &se);
    se.name = "x\"<>|` '--- $}$ $$ $a}{b$";
    se.body1 = "{b}~^\\$";
    se.location1[2] = 2;
    se.units = "rad ° μ α Ω 中";
    eom_add_sensor(sys, &se);
    point p;
    if (analyse(sys, &p) == EOM_OK) {
        char *t = report_of(&p, REPORT_WORK "/names");
        if (t) {
            CHECK_CONTAINS(t, "Odd_names 100% & #1");
            CHECK_CONTAINS(t, "{braces}");
            CHECK_CONTAINS(t, "m_1 %&#");
            CHECK_CONTAINS(t, "k_{1} 50%");
            CHECK_CONTAINS(t, "slide_1 #");
            CHECK_CONTAINS(t, "$5");
            /* $\phi$ typeset as math: pdftotext gives U+03D5 or U+03C6 */
            CHECK_MSG(strstr(t, "\xcf\x95") || strstr(t, "\xcf\x86"), "no phi in the names report");
            check_eigenvalues(t, p.an, "names");
            free(t);
        }
    } else {
        eom_system_free(sys);
        return;
    }
    point_free(&p);
}

int main(void)
{
    if (report_tools_missing())
        return REPORT_SKIP;
    test_smd();
    test_bicycle();
    test_names();
    return test_summary("report_point");
}
