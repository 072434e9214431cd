/* Reports of one point: the spring-mass-damper, the bicycle at 5 m/s and a
 * model whose names hold every LaTeX special character.  Each report is
 * compiled with pdflatex once; its text must show the system name, the
 * bodies and the eigenvalues as the analysis gives them, and a Bode plot
 * page must be drawn.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "report_util.h"

#include <ctype.h>

/* Writes, compiles and reads the report of p in dir (the sections given,
 * 0: all); returns its text. */
static char *report_sections(const point *p, const char *dir, unsigned sections)
{
    make_dir(dir);
    char err[256] = "";
    eom_report_options o;
    eom_report_options_init(&o);
    o.date = "1 January 2026";
    if (sections)
        o.sections = sections;
    int st = eom_report_write(dir, p->sys, p->res, p->an, &o, err, sizeof err);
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

static char *report_of(const point *p, const char *dir)
{
    return report_sections(p, dir, 0);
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

/* The output labels that the Bode legend of input 1 shows: its page holds
 * "name (units)" of every output. */
static void check_bode_legend(const char *text, const eom_result *res)
{
    for (int i = 0; i < eom_result_dimension(res, EOM_DIM_OUTPUTS); i++) {
        char label[128];
        snprintf(label, sizeof label, "%s (%s)", eom_result_output_name(res, i),
                 eom_result_output_units(res, i));
        CHECK_MSG(page_has(text, NULL, ": Frequency response to", label),
                  "Bode legend: no entry '%s'", label);
    }
}

/* Does the text from anchor to the next table caption hold the word
 * needle (between white space)? */
static int table_has(const char *text, const char *anchor, const char *needle)
{
    const char *a = strstr(text, anchor);
    if (!a)
        return 0;
    a += strlen(anchor);
    const char *end = strstr(a, "Table ");
    size_t k = strlen(needle);
    for (const char *hit = strstr(a, needle); hit && (!end || hit < end);
         hit = strstr(hit + 1, needle))
        if (isspace((unsigned char)hit[-1]) && (!hit[k] || isspace((unsigned char)hit[k])))
            return 1;
    return 0;
}

/* The table captioned caption in tex (report.tex): its header row (the
 * text between \toprule and the first \midrule) and its body (between
 * \endfoot and \end{longtable}) must be head and body exactly, so that
 * every entry is checked at its row and column. */
static void check_tex_table(const char *tex, const char *caption, const char *head,
                            const char *body)
{
    const char *c = tex ? strstr(tex, caption) : NULL;
    CHECK_MSG(c != NULL, "report.tex: no table '%s'", caption);
    if (!c)
        return;
    const char *h = strstr(c, "\\toprule\n"), *hm = h ? strstr(h, "\\midrule") : NULL;
    const char *b = strstr(c, "\\endfoot\n"), *be = b ? strstr(b, "\\end{longtable}") : NULL;
    CHECK_MSG(h && hm && b && be, "report.tex: table '%s' not laid out as expected", caption);
    if (!h || !hm || !b || !be)
        return;
    h += strlen("\\toprule\n");
    b += strlen("\\endfoot\n");
    CHECK_MSG(strlen(head) == (size_t)(hm - h) && memcmp(h, head, strlen(head)) == 0,
              "'%s': header '%.*s', not '%s'", caption, (int)(hm - h), h, head);
    CHECK_MSG(strlen(body) == (size_t)(be - b) && memcmp(b, body, strlen(body)) == 0,
              "'%s': rows '%.*s', not '%s'", caption, (int)(be - b), b, body);
}

/* The smd's second-order matrices in the appendix: m = 1, c = 0.1 and
 * k = 10 (the model's parameters, not the library's matrices), rows by
 * the velocity state w, columns by w (M, C) and by the coordinate q (K). */
static void check_smd_matrices(const char *dir, const point *p)
{
    char path[1200], head[160], row[3][160];
    snprintf(path, sizeof path, "%s/report.tex", dir);
    char *tex = test_read_text(path);
    const char *qn = eom_result_state_name(p->res, 0), *wn = eom_result_state_name(p->res, 1);
    CHECK(qn && wn); /* one coordinate: q then w (then the actuator state) */
    char q[64], w[64]; /* as the report writes them (block.z' has a quote) */
    if (qn && wn)
        CHECK(eom_report_escape(qn, q, sizeof q) < sizeof q &&
              eom_report_escape(wn, w, sizeof w) < sizeof w);
    if (qn && wn) {
        const char *value[3] = {"1", "0.1", "10"};
        for (int i = 0; i < 3; i++)
            snprintf(row[i], sizeof row[i], "%s & %s\\\\\n", w, value[i]);
        snprintf(head, sizeof head, " & %s\\\\\n", w);
        check_tex_table(tex, "\\caption{Mass matrix $M$}", head, row[0]);
        check_tex_table(tex, "\\caption{Damping matrix $C$}", head, row[1]);
        snprintf(head, sizeof head, " & %s\\\\\n", q);
        check_tex_table(tex, "\\caption{Stiffness matrix $K$}", head, row[2]);
    }
    free(tex);
}

/* The smd's layout: lists of figures and tables, the Bode legend, the
 * complex plane's ticks, and the appendix with its matrices. */
static void check_smd_layout(const char *t, const point *p)
{
    CHECK_CONTAINS(t, "List of Figures");
    CHECK_CONTAINS(t, "List of Tables");
    CHECK_CONTAINS(t, "Frequency response to f (N)");
    check_bode_legend(t, p->res);
    /* Re = 0 is on the real axis with a short label; the smd's roots at
     * -0.05 give ticks 0.01 apart */
    CHECK_MSG(page_has(t, NULL, ": Eigenvalues in the complex plane", "0.00") &&
              page_has(t, NULL, ": Eigenvalues in the complex plane", "-0.05"),
              "complex plane: no ticks 0.00 and -0.05 on its page");
    CHECK_CONTAINS(t, "Matrices of the equations");
    /* M, C, K: check_smd_matrices, on report.tex, entry by entry */
    CHECK_CONTAINS(t, ": Stiffness matrix K"); /* the last of the three, typeset */
    /* the states are labelled by their names (eom_result_state_name) */
    for (int i = 0; i < eom_result_dimension(p->res, EOM_DIM_STATES); i++)
        CHECK_MSG(table_has(t, ": Matrix A", eom_result_state_name(p->res, i)),
                  "appendix: state %d not labelled '%s'", i, eom_result_state_name(p->res, i));
    /* every entry of A as the appendix prints it (4 digits) */
    int n = 0;
    const double *A = eom_result_matrix(p->res, EOM_A, &n, NULL);
    for (int k = 0; A && k < n * n; k++) {
        char s[64];
        eom_report_format_number(A[k], 4, s, sizeof s);
        CHECK_MSG(table_has(t, ": Matrix A", s),
                  "appendix: A entry %d (%s) missing", k, s);
    }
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
            check_smd_layout(t, &p);
            check_smd_matrices(REPORT_WORK "/smd", &p);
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

/* p: the example model name analysed; 0 (p freed) when it fails. */
static int load_example(const char *name, point *p)
{
    char path[512];
    snprintf(path, sizeof path, "%s/models/%s", EOM_TEST_DATA, name);
    if (load_point(path, NULL, 0, p) == EOM_OK)
        return 1;
    point_free(p);
    return 0;
}

/* The Cook membrane: its identical triangles are one stiffness row with
 * their count. */
static void test_mesh(void)
{
    point p;
    if (!load_example("cook.json", &p))
        return;
    int type, count = 0, same = 1;
    const eom_triangle_3_desc *first = NULL;
    for (int i = 0; i < eom_system_item_count(p.sys); i++) {
        const eom_triangle_3_desc *t = eom_system_item(p.sys, i, &type);
        if (type != EOM_ITEM_TRIANGLE_3 && type != EOM_ITEM_TRIANGLE_5)
            continue;
        first = first ? first : t;
        same &= t->modulus == first->modulus && t->thickness == first->thickness &&
                t->psn_ratio == first->psn_ratio;
        count++;
    }
    CHECK_MSG(count > 10 && same, "cook: %d triangles, identical %d", count, same);
    char *t = report_sections(&p, REPORT_WORK "/cook", EOM_REPORT_SYSTEM);
    if (t) {
        char grouped[64];
        snprintf(grouped, sizeof grouped, "(%d items)", count);
        CHECK_MSG(table_has(t, ": Stiffness and damping", grouped),
                  "cook: no grouped row '%s'", grouped);
            CHECK_MSG(page_has(t, NULL, ": Stiffness and damping", "Poisson"), "cook: no Poisson row");
        free(t);
    }
    point_free(&p);
}

/* A tyre is listed with its cornering stiffness and relaxation length. */
static void test_tyre(void)
{
    point p;
    if (!load_example("yaw_plane_tyre.json", &p))
        return;
    const eom_tyre_desc *tyre = NULL;
    int type;
    for (int i = 0; i < eom_system_item_count(p.sys) && !tyre; i++) {
        const void *d = eom_system_item(p.sys, i, &type);
        if (type == EOM_ITEM_TYRE)
            tyre = d;
    }
    CHECK(tyre != NULL);
    char *t = tyre ? report_sections(&p, REPORT_WORK "/tyre", EOM_REPORT_SYSTEM) : NULL;
    if (t) {
        CHECK_MSG(table_has(t, ": Point connections", "tyre"), "no tyre point row");
        CHECK_CONTAINS(t, "tyre (cornering)");
        CHECK_CONTAINS(t, "relaxation length");
        CHECK_CONTAINS(t, tyre->name);
        CHECK_MSG(has_number(t, tyre->cornering_stiffness, 6), "cornering stiffness %g missing",
                  tyre->cornering_stiffness);
        CHECK_MSG(has_number(t, tyre->relaxation_length, 6), "relaxation length %g missing",
                  tyre->relaxation_length);
        free(t);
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
    test_mesh();
    test_tyre();
    return test_summary("report_point");
}
