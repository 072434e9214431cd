/* libeom-report: the LaTeX report of one point or of a sweep.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * The document is built in memory (texbuf) and written at the end; the data
 * tables that pgfplots reads are written as they are made.  Nothing here
 * runs a program: compiling is the caller's job.
 */
#define _POSIX_C_SOURCE 200809L

#include "eom/eom_report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/struct_size.h"
#include "base/file.h"
#include "base/item_field.h"
#include "base/text.h"
#include "texbuf.h"

#define PI 3.14159265358979323846

typedef struct rep {
    const char *dir;
    const eom_system *sys;
    eom_report_options o;
    texbuf tex;
    int status;
    int nfiles; /* data files written, for unique names */
} rep;

/* ---- errors and files ---------------------------------------------------- */

static void fail(rep *r, int status, const char *fmt, const char *a, const char *b)
{
    if (r->status)
        return;
    r->status = status;
    if (r->o.errbuf && r->o.errsize) {
        snprintf(r->o.errbuf, r->o.errsize, fmt, a ? a : "", b ? b : "");
    }
}

/* EOM_ERR_IO naming path and the system's reason. */
static void fail_io(rep *r, const char *path, int err)
{
    char msg[128];
    eomb_strerror(err, msg, sizeof msg);
    fail(r, EOM_ERR_IO, "cannot write %s: %s", path, msg);
}

/* Writes b to dir/name atomically (base/file.h): the file appears under
 * its name complete, or not at all. */
static int write_file(rep *r, const char *name, const texbuf *b)
{
    if (r->status)
        return r->status;
    if (b->oom) {
        fail(r, EOM_ERR_NOMEM, "out of memory writing %s%s", name, NULL);
        return r->status;
    }
    size_t dn = strlen(r->dir), nn = strlen(name);
    char *path = malloc(dn + nn + 2);
    if (!path) {
        fail(r, EOM_ERR_NOMEM, "out of memory writing %s%s", name, NULL);
        return r->status;
    }
    memcpy(path, r->dir, dn);
    path[dn] = '/';
    memcpy(path + dn + 1, name, nn + 1);
    eomb_afile f;
    int e = eomb_afile_open(&f, path);
    if (!e) {
        errno = 0;
        if (fwrite(b->p ? b->p : "", 1, b->n, f.fp) != b->n)
            e = errno; /* the reason of a short write (commit then fails too) */
        int ec = eomb_afile_commit(&f);
        e = e ? e : ec;
    }
    if (e == ENOMEM)
        fail(r, EOM_ERR_NOMEM, "out of memory writing %s%s", path, NULL);
    else if (e)
        fail_io(r, path, e);
    free(path);
    return r->status;
}

/* ---- small writers ------------------------------------------------------- */

#define T(s) tb_puts(&r->tex, s)
#define ESC(s) tb_escape(&r->tex, s)
#define NUM(x) tb_number(&r->tex, x, r->o.digits)

static void vec(rep *r, const double *v, int n)
{
    T("(");
    for (int i = 0; i < n; i++) {
        if (i)
            T(", ");
        NUM(v[i]);
    }
    T(")");
}

/* A short tuple for prose: digits significant digits, and entries below
 * 1e-9 of the largest shown as 0 (round-off of a zero). */
static void tuple(rep *r, const double *v, int n, int digits)
{
    double big = 0.0;
    for (int i = 0; i < n; i++)
        big = fmax(big, fabs(v[i]));
    T("(");
    for (int i = 0; i < n; i++) {
        if (i)
            T(", ");
        tb_number(&r->tex, fabs(v[i]) <= 1e-9 * big ? 0.0 : v[i], digits);
    }
    T(")");
}

static void cols(rep *r, const double *v, int n)
{
    for (int i = 0; i < n; i++) {
        T(" & ");
        NUM(v[i]);
    }
}

/* Table columns whose round-off (at most 1e-9 of scale, the largest
 * magnitude of the table) is shown as 0. */
static void cols_snap(rep *r, const double *v, int n, double scale)
{
    for (int i = 0; i < n; i++) {
        T(" & ");
        NUM(fabs(v[i]) <= 1e-9 * scale ? 0.0 : v[i]);
    }
}

static double max_abs(const double *v, int n, double m)
{
    for (int i = 0; i < n; i++)
        if (isfinite(v[i]))
            m = fmax(m, fabs(v[i]));
    return m;
}

static void item_name(rep *r, const char *name, int index)
{
    if (name && name[0])
        ESC(name);
    else
        tb_printf(&r->tex, "(item %d)", index + 1);
}

/* Units of a ratio out/in, escaped: "rad/(N m)". */
static void ratio_units(rep *r, const char *out, const char *in)
{
    int has_out = out && out[0], has_in = in && in[0];
    if (!has_out && !has_in)
        return;
    if (has_out)
        ESC(out);
    else
        T("1");
    if (has_in) {
        int paren = strpbrk(in, " /*") != NULL;
        T(paren ? "/(" : "/");
        ESC(in);
        if (paren)
            T(")");
    }
}

/* A longtable with booktabs rules; head is the header row(s), without the
 * rules. */
static void table_begin(rep *r, const char *spec, const char *caption, const char *head)
{
    tb_printf(&r->tex, "{\\footnotesize\\setlength{\\tabcolsep}{3pt}\n"
              "\\begin{longtable}{%s}\n\\caption{", spec);
    T(caption);
    T("}\\\\\n\\toprule\n");
    T(head);
    T("\\\\\n\\midrule\n\\endfirsthead\n\\toprule\n");
    T(head);
    T("\\\\\n\\midrule\n\\endhead\n\\bottomrule\n\\endfoot\n");
}

static void table_end(rep *r)
{
    T("\\end{longtable}}\n\n");
}

static const char *type_label(int type, int twist)
{
    switch (type) {
    case EOM_ITEM_BODY: return "body";
    case EOM_ITEM_LOAD: return "load";
    case EOM_ITEM_WEIGHT: return "weight";
    case EOM_ITEM_SPRING: return twist ? "torsion spring" : "spring";
    case EOM_ITEM_LINK: return twist ? "torsion link" : "link";
    case EOM_ITEM_RIGID_POINT: return "rigid point";
    case EOM_ITEM_FLEX_POINT: return "flexible point";
    case EOM_ITEM_NH_POINT: return "nonholonomic point";
    case EOM_ITEM_BEAM: return "beam";
    case EOM_ITEM_TRIANGLE_3: return "triangle (3 dof)";
    case EOM_ITEM_TRIANGLE_5: return "triangle (5 dof)";
    case EOM_ITEM_ACTUATOR: return twist ? "torque actuator" : "force actuator";
    case EOM_ITEM_SENSOR: return twist ? "angle sensor" : "distance sensor";
    default: return "item";
    }
}

static int count_type(const eom_system *sys, unsigned mask)
{
    int n = 0, type;
    for (int i = 0; i < eom_system_item_count(sys); i++)
        if (eom_system_item(sys, i, &type) && (mask >> type & 1u))
            n++;
    return n;
}

/* The types of shape classes a and b, as a mask for count_type. */
static unsigned class_mask(eom_shape_class a, eom_shape_class b)
{
    unsigned mask = 0;
    for (int t = 0; t < EOM_ITEM_TYPE_COUNT; t++)
        if (eom_item_class(t) == a || eom_item_class(t) == b)
            mask |= 1u << t;
    return mask;
}

#define BIT(t) (1u << (t))

/* ---- title page and preamble --------------------------------------------- */

static void preamble(rep *r, const char *name, const char *subtitle)
{
    T("% Written by libeom-report ");
    T(eom_version_string());
    T(". Compile with pdflatex (twice, for the contents).\n"
      "\\documentclass[11pt,a4paper]{article}\n"
      "\\usepackage[a4paper,margin=22mm,headheight=14pt]{geometry}\n"
      "\\IfFileExists{lmodern.sty}{\\usepackage{lmodern}\\usepackage[T1]{fontenc}%\n"
      "  \\newcommand{\\eomlt}{\\textless}\\newcommand{\\eomgt}{\\textgreater}%\n"
      "  \\newcommand{\\eombar}{\\textbar}\\newcommand{\\eomquote}{\\textquotedbl}}%\n"
      " {\\newcommand{\\eomlt}{\\ensuremath{<}}\\newcommand{\\eomgt}{\\ensuremath{>}}%\n"
      "  \\newcommand{\\eombar}{\\ensuremath{|}}\\newcommand{\\eomquote}{''}}\n"
      "\\usepackage{textcomp}\n"
      "\\usepackage{amsmath}\n"
      "\\usepackage{array}\n"
      "\\usepackage{booktabs}\n"
      "\\usepackage{longtable}\n"
      "\\usepackage{xcolor}\n"
      "\\usepackage{fancyhdr}\n"
      "\\usepackage{pgfplots}\n"
      "\\pgfplotsset{compat=1.16}\n"
      "\\usepackage[hidelinks]{hyperref}\n"

      "\\renewcommand{\\arraystretch}{1.1}\n"
      "\\setlength{\\parindent}{0pt}\n"
      "\\setlength{\\parskip}{0.5\\baselineskip}\n"
      "\\definecolor{eomblue}{RGB}{31,84,153}\n"
      "\\definecolor{eomred}{RGB}{192,57,43}\n"
      "\\definecolor{eomgrey}{RGB}{110,110,110}\n"
      "\\pgfplotsset{eom/.style={width=0.95\\linewidth, height=0.42\\linewidth, grid=major,\n"
      "  grid style={gray!25}, tick label style={font=\\footnotesize},\n"
      "  label style={font=\\small}, legend style={font=\\footnotesize},\n"
      "  unbounded coords=jump, scaled ticks=false,\n"
      "  y tick label style={/pgf/number format/fixed}},\n"
      "  eomline/.style={eomblue, thick, mark=none},\n"
      "  eommarks/.style={only marks, mark=*, mark size=1.2pt, eomblue}}\n"
      "\\hypersetup{pdftitle={");
    tb_plain(&r->tex, name);
    T("}, pdfcreator={libeom-report}}\n"
      "\\pagestyle{fancy}\n\\fancyhf{}\n\\fancyhead[L]{\\small\\scshape ");
    ESC(name);
    T("}\n\\fancyhead[R]{\\small\\thepage}\n"
      "\\fancyfoot[L]{\\footnotesize\\color{eomgrey}Linearised equations of motion}\n"
      "\\fancyfoot[R]{\\footnotesize\\color{eomgrey}libeom ");
    T(eom_version_string());
    T("}\n\\renewcommand{\\headrulewidth}{0.4pt}\n\n\\begin{document}\n\n"
      "\\begin{titlepage}\n\\centering\n\\vspace*{0.22\\textheight}\n"
      "{\\Huge\\bfseries ");
    if (r->o.title)
        ESC(r->o.title);
    else
        ESC(name);
    T("\\par}\n\\vspace{1.2em}\n{\\color{eomblue}\\rule{0.6\\textwidth}{1pt}\\par}\n"
      "\\vspace{1.2em}\n{\\Large ");
    T(subtitle);
    T("\\par}\n\\vspace{3em}\n");
    if (r->o.author) {
        T("{\\large ");
        ESC(r->o.author);
        T("\\par}\n\\vspace{1em}\n");
    }
    T("{\\large ");
    T(r->o.date ? r->o.date : "\\today");
    T("\\par}\n\\vfill\n{\\small\\color{eomgrey} Generated by libeom ");
    T(eom_version_string());
    T(", a rebuild of the EoM software (University of Windsor)\\par}\n"
      "\\end{titlepage}\n\n\\tableofcontents\n\\clearpage\n\n");
}

/* ---- the system ---------------------------------------------------------- */

static void bodies_table(rep *r)
{
    const eom_system *sys = r->sys;
    int n = eom_system_item_count(sys), type, moving = 0;
    table_begin(r, "@{}l r rrr rrr rrr@{}", "Bodies: mass, mass centre and inertia",
                "& & \\multicolumn{3}{c}{Mass centre (m)} & "
                "\\multicolumn{6}{c}{Inertia (kg\\,m$^2$)}\\\\\n"
                "\\cmidrule(lr){3-5}\\cmidrule(l){6-11}\n"
                "Body & Mass (kg) & $x$ & $y$ & $z$ & $I_{xx}$ & $I_{yy}$ & $I_{zz}$ & "
                "$I_{xy}$ & $I_{yz}$ & $I_{zx}$");
    for (int i = 0; i < n; i++) {
        const eom_body_desc *d = eom_system_item(sys, i, &type);
        if (!d || type != EOM_ITEM_BODY)
            continue;
        item_name(r, d->name, i);
        T(" & ");
        NUM(d->mass);
        cols(r, d->location, 3);
        cols(r, d->momentsofinertia, 3);
        cols(r, d->productsofinertia, 3);
        T("\\\\\n");
        for (int k = 0; k < 3; k++)
            moving |= d->velocity[k] != 0.0 || d->angular_velocity[k] != 0.0;
    }
    table_end(r);
    if (!moving)
        return;
    table_begin(r, "@{}l rrr rrr@{}", "Reference velocities",
                "& \\multicolumn{3}{c}{Velocity (m/s)} & "
                "\\multicolumn{3}{c}{Angular velocity (rad/s)}\\\\\n"
                "\\cmidrule(lr){2-4}\\cmidrule(l){5-7}\n"
                "Body & $v_x$ & $v_y$ & $v_z$ & $\\omega_x$ & $\\omega_y$ & $\\omega_z$");
    for (int i = 0; i < n; i++) {
        const eom_body_desc *d = eom_system_item(sys, i, &type);
        if (!d || type != EOM_ITEM_BODY)
            continue;
        item_name(r, d->name, i);
        cols(r, d->velocity, 3);
        cols(r, d->angular_velocity, 3);
        T("\\\\\n");
    }
    table_end(r);
}

static void points_table(rep *r)
{
    const eom_system *sys = r->sys;
    unsigned mask = class_mask(EOM_SHAPE_POINT, EOM_SHAPE_POINT);
    if (!count_type(sys, mask))
        return;
    T("Point connections carry $F$ forces and $M$ moments (the column $F$/$M$); the "
      "axis is their direction.\n\n");
    table_begin(r, "@{}l l l l rrr c l@{}", "Point connections",
                "& & & & \\multicolumn{3}{c}{Location (m)} & & \\\\\n"
                "\\cmidrule(lr){5-7}\n"
                "Name & Point & Body 1 & Body 2 & $x$ & $y$ & $z$ & $F$/$M$ & Axis");
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const void *d = eom_system_item(sys, i, &type);
        if (!d || !(mask >> type & 1u))
            continue;
        /* the three point descriptors share their leading fields */
        const eom_nh_point_desc *p = d;
        item_name(r, p->name, i);
        T(" & ");
        T(type == EOM_ITEM_RIGID_POINT ? "rigid" : type == EOM_ITEM_FLEX_POINT ? "flexible"
                                                                        : "nonholonomic");
        T(" & ");
        ESC(p->body1);
        T(" & ");
        ESC(p->body2);
        cols(r, p->location, 3);
        tb_printf(&r->tex, " & %d/%d & ", p->forces, p->moments);
        if (isnan(p->axis[0]))
            T("--");
        else
            tuple(r, p->axis, 3, 4);
        T("\\\\\n");
    }
    table_end(r);
}

typedef struct line_ends {
    const char *name, *body1, *body2;
    const double *l1, *l2;
} line_ends;

/* The ends of a line or measurement item (eom_item_class), found through
 * the fields its class promises; 0 for any other item. */
static int line_item(const void *d, int type, line_ends *e)
{
    eom_shape_class c = eom_item_class(type);
    if (c != EOM_SHAPE_LINE && c != EOM_SHAPE_MEASUREMENT)
        return 0;
    e->name = eomb_item_text(d, type, "name");
    e->body1 = eomb_item_text(d, type, "body1");
    e->body2 = eomb_item_text(d, type, "body2");
    e->l1 = eomb_item_field(d, type, "location1", EOM_FIELD_VEC3);
    e->l2 = eomb_item_field(d, type, "location2", EOM_FIELD_VEC3);
    return e->body1 && e->body2 && e->l1 && e->l2;
}

static void lines_table(rep *r)
{
    const eom_system *sys = r->sys;
    if (!count_type(sys, class_mask(EOM_SHAPE_LINE, EOM_SHAPE_MEASUREMENT)))
        return;
    table_begin(r, "@{}l l l l rrr rrr@{}", "Line items: springs, links, beams, actuators, sensors",
                "& & & & \\multicolumn{3}{c}{End 1 (m)} & \\multicolumn{3}{c}{End 2 (m)}\\\\\n"
                "\\cmidrule(lr){5-7}\\cmidrule(l){8-10}\n"
                "Name & Type & Body 1 & Body 2 & $x$ & $y$ & $z$ & $x$ & $y$ & $z$");
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const void *d = eom_system_item(sys, i, &type);
        line_ends e;
        if (!d || !line_item(d, type, &e))
            continue;
        item_name(r, e.name, i);
        T(" & ");
        T(type_label(type, eomb_item_twist(d, type)));
        T(" & ");
        ESC(e.body1);
        T(" & ");
        ESC(e.body2);
        cols(r, e.l1, 3);
        cols(r, e.l2, 3);
        T("\\\\\n");
    }
    table_end(r);
}

static void triangles_table(rep *r)
{
    const eom_system *sys = r->sys;
    unsigned mask = class_mask(EOM_SHAPE_TRIANGLE, EOM_SHAPE_TRIANGLE);
    if (!count_type(sys, mask))
        return;
    table_begin(r, "@{}l l l l l@{}", "Triangular plate elements",
                "Name & Type & Corner 1 (m) & Corner 2 (m) & Corner 3 (m)");
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const eom_triangle_3_desc *d = eom_system_item(sys, i, &type);
        if (!d || !(mask >> type & 1u))
            continue;
        item_name(r, d->name, i);
        T(" & ");
        T(type_label(type, 0));
        const char *b[3] = {d->body1, d->body2, d->body3};
        const double *l[3] = {d->location1, d->location2, d->location3};
        for (int k = 0; k < 3; k++) {
            T(" & ");
            ESC(b[k]);
            T(" ");
            vec(r, l[k], 3);
        }
        T("\\\\\n");
    }
    table_end(r);
}

static void stiffness_row(rep *r, const char *name, int index, const char *type, double k,
                          const char *ku, double c, const char *cu)
{
    item_name(r, name, index);
    T(" & ");
    T(type);
    T(" & ");
    NUM(k);
    T(" & ");
    T(ku);
    T(" & ");
    if (isnan(c))
        T(" & ");
    else {
        NUM(c);
        T(" & ");
        T(cu);
    }
    T("\\\\\n");
}

static void stiffness_table(rep *r)
{
    const eom_system *sys = r->sys;
    unsigned mask = BIT(EOM_ITEM_SPRING) | BIT(EOM_ITEM_FLEX_POINT) | BIT(EOM_ITEM_BEAM) |
                    BIT(EOM_ITEM_TRIANGLE_3) | BIT(EOM_ITEM_TRIANGLE_5);
    if (!count_type(sys, mask))
        return;
    table_begin(r, "@{}l l r l r l@{}", "Stiffness and damping",
                "Name & Type & Stiffness & Units & Damping & Units");
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const void *d = eom_system_item(sys, i, &type);
        if (!d || !(mask >> type & 1u))
            continue;
        if (type == EOM_ITEM_SPRING) {
            const eom_spring_desc *s = d;
            stiffness_row(r, s->name, i, type_label(type, s->twist), s->stiffness,
                          s->twist ? "N\\,m/rad" : "N/m", s->damping,
                          s->twist ? "N\\,m\\,s/rad" : "N\\,s/m");
            if (s->inertia != 0.0) {
                T(" & \\quad inertance & ");
                NUM(s->inertia);
                T(s->twist ? " & kg\\,m$^2$ & & \\\\\n" : " & kg & & \\\\\n");
            }
        } else if (type == EOM_ITEM_FLEX_POINT) {
            const eom_flex_point_desc *f = d;
            int tors = f->stiffness[1] != 0.0 || f->damping[1] != 0.0;
            int trans = f->stiffness[0] != 0.0 || f->damping[0] != 0.0 || !tors;
            if (trans)
                stiffness_row(r, f->name, i, "flexible point", f->stiffness[0], "N/m",
                              f->damping[0], "N\\,s/m");
            if (tors)
                stiffness_row(r, trans ? NULL : f->name, i,
                              trans ? "\\quad torsional" : "flexible point (torsional)",
                              f->stiffness[1], "N\\,m/rad", f->damping[1], "N\\,m\\,s/rad");
        } else if (type == EOM_ITEM_BEAM) {
            const eom_beam_desc *b = d;
            stiffness_row(r, b->name, i, "beam ($EI/L$)", b->stiffness, "N\\,m", NAN, "");
        } else {
            const eom_triangle_3_desc *t = d;
            stiffness_row(r, t->name, i, "triangle (modulus)", t->modulus, "Pa", NAN, "");
            T(" & \\quad thickness & ");
            NUM(t->thickness);
            T(" & m & & \\\\\n & \\quad Poisson's ratio & ");
            NUM(t->psn_ratio);
            T(" & & & \\\\\n");
        }
    }
    table_end(r);
}

static void loads_table(rep *r)
{
    const eom_system *sys = r->sys;
    unsigned mask = class_mask(EOM_SHAPE_LOAD, EOM_SHAPE_LOAD);
    if (!count_type(sys, mask))
        return;
    table_begin(r, "@{}l l l l l l@{}", "Loads and weights",
                "Name & Type & Body & Point (m) & Force (N) or gravity (m/s$^2$) & Moment (N\\,m)");
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const void *d = eom_system_item(sys, i, &type);
        if (!d || !(mask >> type & 1u))
            continue;
        if (type == EOM_ITEM_LOAD) {
            const eom_load_desc *l = d;
            item_name(r, l->name, i);
            T(" & load & ");
            ESC(l->body);
            T(" & ");
            vec(r, l->location, 3);
            T(" & ");
            vec(r, l->force, 3);
            T(" & ");
            vec(r, l->moment, 3);
        } else {
            const eom_weight_desc *w = d;
            double g[3] = {0, 0, -9.81};
            if (!isnan(w->g[0]))
                memcpy(g, w->g, sizeof g);
            if (w->name && w->name[0]) {
                ESC(w->name);
            } else { /* the model format's name of an unnamed weight */
                ESC(w->body);
                T(" weight");
            }
            T(" & weight & ");
            ESC(w->body);
            T(" & mass centre & ");
            vec(r, g, 3);
            T(" & ");
        }
        T("\\\\\n");
    }
    table_end(r);
}

static const eom_sensor_desc *nth_sensor(const eom_system *sys, int k)
{
    int type;
    for (int i = 0; sys && i < eom_system_item_count(sys); i++) {
        const void *d = eom_system_item(sys, i, &type);
        if (d && type == EOM_ITEM_SENSOR && k-- == 0)
            return d;
    }
    return NULL;
}

static const eom_actuator_desc *nth_actuator(const eom_system *sys, int k)
{
    int type;
    for (int i = 0; sys && i < eom_system_item_count(sys); i++) {
        const void *d = eom_system_item(sys, i, &type);
        if (d && type == EOM_ITEM_ACTUATOR && k-- == 0)
            return d;
    }
    return NULL;
}

static void io_tables(rep *r, const eom_result *res)
{
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS);
    int no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    /* the item details only when the items match the result's inputs and
     * outputs one to one */
    int use_items = r->sys && count_type(r->sys, BIT(EOM_ITEM_ACTUATOR)) == ni &&
                    count_type(r->sys, BIT(EOM_ITEM_SENSOR)) == no;
    if (ni > 0) {
        table_begin(r, "@{}r l l l r r l@{}", "Inputs (actuators)",
                    "\\# & Name & Bodies & Kind & Gain & Rate gain & Units");
        for (int j = 0; j < ni; j++) {
            const eom_actuator_desc *a = use_items ? nth_actuator(r->sys, j) : NULL;
            tb_printf(&r->tex, "%d & ", j + 1);
            ESC(eom_result_input_name(res, j));
            T(" & ");
            if (a) {
                ESC(a->body1);
                T(" -- ");
                ESC(a->body2);
                T(a->twist ? " & moment & " : " & force & ");
                NUM(a->gain);
                T(" & ");
                NUM(a->rategain);
            } else {
                T(" & & & ");
            }
            T(" & ");
            ESC(eom_result_input_units(res, j));
            T("\\\\\n");
        }
        table_end(r);
    }
    if (no > 0) {
        static const char *const order[] = {"", "position", "velocity", "acceleration"};
        table_begin(r, "@{}r l l l r l@{}", "Outputs (sensors)",
                    "\\# & Name & Bodies & Measures & Gain & Units");
        for (int i = 0; i < no; i++) {
            const eom_sensor_desc *s = use_items ? nth_sensor(r->sys, i) : NULL;
            tb_printf(&r->tex, "%d & ", i + 1);
            ESC(eom_result_output_name(res, i));
            T(" & ");
            if (s) {
                ESC(s->body1);
                T(" -- ");
                ESC(s->body2);
                T(" & ");
                T(s->twist ? "angle" : "distance");
                if (s->order >= 1 && s->order <= 3) {
                    T(", ");
                    T(order[s->order]);
                }
                if (!s->frame)
                    T(", body frame");
                if (s->actuator && s->actuator[0]) {
                    T(", with ");
                    ESC(s->actuator);
                }
                T(" & ");
                NUM(s->gain);
            } else {
                T(" & & ");
            }
            T(" & ");
            ESC(eom_result_output_units(res, i));
            T("\\\\\n");
        }
        table_end(r);
    }
}

static void system_section(rep *r, const eom_result *res)
{
    T("\\section{The system}\n\n");
    if (r->sys) {
        tb_printf(&r->tex, "The model has %d items. Lengths are in metres, angles in radians; "
                  "the numbers are those of the model as linearised.\n\n",
                  eom_system_item_count(r->sys));
        bodies_table(r);
        points_table(r);
        lines_table(r);
        triangles_table(r);
        stiffness_table(r);
        loads_table(r);
    }
    if (res)
        io_tables(r, res);
}

/* ---- preloads, deflections, size ----------------------------------------- */

static void preload_section(rep *r, const eom_result *res)
{
    int np = eom_result_preload_count(res), nt = 0, nf = 0, ns = 0;
    for (int i = 0; i < np; i++) {
        const eom_preload *p = eom_result_preload(res, i);
        nt += p->kind == EOM_PRELOAD_TENSION;
        nf += p->kind == EOM_PRELOAD_POINT || p->kind == EOM_PRELOAD_BEAM;
        ns += p->kind == EOM_PRELOAD_STRESS;
    }
    T("\\section{Static preloads and deflections}\n\n"
      "Preloads are the forces that hold the system in equilibrium in its reference "
      "state. Point forces and moments are global vectors acting on body 1; a positive "
      "tension pulls the ends together.\n\n");
    if (np == 0)
        T("No item carries a preload.\n\n");
    double fscale = 0.0, mscale = 0.0, tscale = 0.0, sscale = 0.0;
    for (int i = 0; i < np; i++) {
        const eom_preload *p = eom_result_preload(res, i);
        for (int k = 0; k < p->count; k++) {
            double x = isfinite(p->values[k]) ? fabs(p->values[k]) : 0.0;
            if (p->kind == EOM_PRELOAD_TENSION)
                tscale = fmax(tscale, x);
            else if (p->kind == EOM_PRELOAD_STRESS)
                sscale = fmax(sscale, x);
            else if (k % 6 < 3)
                fscale = fmax(fscale, x);
            else
                mscale = fmax(mscale, x);
        }
    }
    if (nf) {
        table_begin(r, "@{}l l rrr rrr@{}", "Preloads of points and beams",
                    "& & \\multicolumn{3}{c}{Force (N)} & \\multicolumn{3}{c}{Moment (N\\,m)}\\\\\n"
                    "\\cmidrule(lr){3-5}\\cmidrule(l){6-8}\n"
                    "Item & Type & $x$ & $y$ & $z$ & $x$ & $y$ & $z$");
        for (int i = 0; i < np; i++) {
            const eom_preload *p = eom_result_preload(res, i);
            if (p->kind == EOM_PRELOAD_POINT && p->count >= 6) {
                item_name(r, p->name, p->item);
                T(" & ");
                T(type_label(p->type, 0));
                cols_snap(r, p->values, 3, fscale);
                cols_snap(r, p->values + 3, 3, mscale);
                T("\\\\\n");
            } else if (p->kind == EOM_PRELOAD_BEAM && p->count >= 12) {
                for (int e = 0; e < 2; e++) {
                    if (e == 0)
                        item_name(r, p->name, p->item);
                    T(e ? " & beam, end 2" : " & beam, end 1");
                    cols_snap(r, p->values + 6 * e, 3, fscale);
                    cols_snap(r, p->values + 6 * e + 3, 3, mscale);
                    T("\\\\\n");
                }
            }
        }
        table_end(r);
    }
    if (nt) {
        table_begin(r, "@{}l l r l@{}", "Tensions of springs and links",
                    "Item & Type & Tension & Units");
        for (int i = 0; i < np; i++) {
            const eom_preload *p = eom_result_preload(res, i);
            if (p->kind != EOM_PRELOAD_TENSION || p->count < 1)
                continue;
            int twist = 0, type;
            if (r->sys) {
                const void *d = eom_system_item(r->sys, p->item, &type);
                if (d && type == p->type)
                    twist = eomb_item_twist(d, type);
            }
            item_name(r, p->name, p->item);
            T(" & ");
            T(type_label(p->type, twist));
            T(" & ");
            NUM(fabs(p->values[0]) <= 1e-9 * tscale ? 0.0 : p->values[0]);
            T(twist ? " & N\\,m\\\\\n" : " & N\\\\\n");
        }
        table_end(r);
    }
    if (ns) {
        table_begin(r, "@{}l l r r r@{}", "In-plane stresses of triangles (Pa)",
                    "Item & Type & $\\sigma_x$ & $\\sigma_y$ & $\\tau$");
        for (int i = 0; i < np; i++) {
            const eom_preload *p = eom_result_preload(res, i);
            if (p->kind != EOM_PRELOAD_STRESS || p->count < 3)
                continue;
            item_name(r, p->name, p->item);
            T(" & ");
            T(type_label(p->type, 0));
            cols_snap(r, p->values, 3, sscale);
            T("\\\\\n");
        }
        table_end(r);
    }
    int nb = eom_result_dimension(res, EOM_DIM_BODIES);
    if (nb > 0) {
        table_begin(r, "@{}l rrr rrr@{}", "Static deflections of the bodies under the loads",
                    "& \\multicolumn{3}{c}{Mass centre (m)} & \\multicolumn{3}{c}{Rotation (rad)}\\\\\n"
                    "\\cmidrule(lr){2-4}\\cmidrule(l){5-7}\n"
                    "Body & $x$ & $y$ & $z$ & $\\theta_x$ & $\\theta_y$ & $\\theta_z$");
        double ts = 0.0, rs = 0.0;
        for (int b = 0; b < nb; b++) {
            ts = max_abs(eom_result_deflection(res, b), 3, ts);
            rs = max_abs(eom_result_deflection(res, b) + 3, 3, rs);
        }
        for (int b = 0; b < nb; b++) {
            ESC(eom_result_body_name(res, b));
            cols_snap(r, eom_result_deflection(res, b), 3, ts);
            cols_snap(r, eom_result_deflection(res, b) + 3, 3, rs);
            T("\\\\\n");
        }
        table_end(r);
    }
}

static void size_row(rep *r, const char *what, int n)
{
    T(what);
    tb_printf(&r->tex, " & %d\\\\\n", n);
}

static void size_table(rep *r, const eom_result *res, const eom_analysis *an)
{
    /* a longtable like the others: a float just before a longtable can
     * overfill the page */
    table_begin(r, "@{}l r@{}", "Size of the equations of motion", "Quantity & Number");
    if (res) {
        size_row(r, "Bodies (ground excluded)", eom_result_dimension(res, EOM_DIM_BODIES));
        size_row(r, "Coordinates (6 per body)", eom_result_dimension(res, EOM_DIM_COORDINATES));
        size_row(r, "Holonomic constraints", eom_result_dimension(res, EOM_DIM_CONSTRAINTS));
        size_row(r, "Nonholonomic constraints", eom_result_dimension(res, EOM_DIM_NH_CONSTRAINTS));
        size_row(r, "Degrees of freedom", eom_result_dimension(res, EOM_DIM_DOF));
        size_row(r, "States of the descriptor system", eom_result_dimension(res, EOM_DIM_STATES));
    }
    const eom_ss *ex = an ? eom_analysis_explicit(an) : NULL;
    const eom_ss *mi = an ? eom_analysis_minimal(an) : NULL;
    if (ex)
        size_row(r, "States of the explicit system", eom_ss_dimension(ex, EOM_DIM_STATES));
    if (mi)
        size_row(r, "States of the minimal realisation", eom_ss_dimension(mi, EOM_DIM_STATES));
    if (res) {
        size_row(r, "Inputs", eom_result_dimension(res, EOM_DIM_INPUTS));
        size_row(r, "Outputs", eom_result_dimension(res, EOM_DIM_OUTPUTS));
    }
    if (an)
        size_row(r, "Structural zero eigenvalues", eom_analysis_structural_zeros(an));
    table_end(r);
}

/* ---- eigenvalues and modes ----------------------------------------------- */

/* Is eigenvalue k the second member (Im < 0) of a conjugate pair? */
static int is_conjugate(const double *e, int k)
{
    return k > 0 && e[2 * k + 1] < 0.0 && e[2 * k - 2] == e[2 * k] && e[2 * k - 1] == -e[2 * k + 1];
}

/* The number of eigenvalue k, as the VRML files, the terminal and
 * results.json count them (k + 1, the position in the eigenvalue list);
 * "3, 4" for a pair listed once. */
static void mode_label(rep *r, const double *e, int n, int k)
{
    if (k + 1 < n && is_conjugate(e, k + 1))
        tb_printf(&r->tex, "%d,\\,%d", k + 1, k + 2);
    else
        tb_printf(&r->tex, "%d", k + 1);
}

static void eigen_number(rep *r, const double *e, int k)
{
    NUM(e[2 * k]);
    if (e[2 * k + 1] != 0.0) {
        T(" $\\pm$ ");
        NUM(fabs(e[2 * k + 1]));
        T("\\,$i$");
    }
}

static void eigen_table(rep *r, const eom_analysis *an)
{
    int n = eom_analysis_eigen_count(an), unstable = 0;
    const double *e = eom_analysis_eigenvalues(an);
    const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
    const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
    const double *tau = eom_analysis_eigen_property(an, EOM_TIME_CONSTANT);
    const double *lam = eom_analysis_eigen_property(an, EOM_WAVELENGTH);
    int nstruct = eom_analysis_structural_zeros(an), marginal = 0;
    for (int k = 0; k < n; k++) {
        unstable += e[2 * k] > 0.0;
        /* real part 0: within round-off of zero (docs/analysis.md) */
        marginal += k >= nstruct && e[2 * k] == 0.0;
    }
    tb_printf(&r->tex, "The system has %d finite eigenvalues", n);
    if (eom_analysis_structural_zeros(an))
        tb_printf(&r->tex, ", of which %d are structural zeros (free rigid-body motions, "
                  "removed exactly)", eom_analysis_structural_zeros(an));
    if (unstable)
        tb_printf(&r->tex, "; %d %s a positive real part: the system is \\textbf{unstable}.\n\n",
                  unstable, unstable == 1 ? "has" : "have");
    else if (marginal)
        tb_printf(&r->tex, "; none has a positive real part, %d %s a zero real part "
                  "(undamped, within round-off): the system is marginally stable.\n\n",
                  marginal, marginal == 1 ? "has" : "have");
    else
        T("; none has a positive real part.\n\n");
    T("Complex pairs are listed once, as $\\sigma \\pm \\omega i$. Natural frequency "
      "$f_n = |\\lambda|/2\\pi$, damping ratio $\\zeta = -\\sigma/|\\lambda|$, time "
      "constant $\\tau = -1/\\sigma$ (negative when unstable) and wavelength (period) "
      "$2\\pi/\\omega$.\n\n");
    if (n == 0)
        return;
    table_begin(r, "@{}r r r r r r r@{}", "Eigenvalues",
                "\\# & Real (1/s) & Imaginary (rad/s) & $f_n$ (Hz) & $\\zeta$ & $\\tau$ (s) & "
                "Wavelength (s)");
    for (int k = 0; k < n; k++) {
        if (is_conjugate(e, k))
            continue;
        mode_label(r, e, n, k);
        T(" & ");
        NUM(e[2 * k]);
        T(" & ");
        if (e[2 * k + 1] != 0.0) {
            T("$\\pm$");
            NUM(fabs(e[2 * k + 1]));
        } else {
            T("0");
        }
        T(" & ");
        if (e[2 * k + 1] != 0.0)
            NUM(fn[k]);
        else
            T("--"); /* a real root has no frequency */
        T(" & ");
        NUM(zeta[k]);
        T(" & ");
        NUM(tau[k]);
        T(" & ");
        NUM(lam[k]);
        T("\\\\\n");
    }
    table_end(r);
}

/* Eigenvalues in the complex plane, one point per eigenvalue. */
static void eigen_plot(rep *r, const eom_analysis *an)
{
    int n = eom_analysis_eigen_count(an);
    const double *e = eom_analysis_eigenvalues(an);
    if (n == 0)
        return;
    texbuf d;
    tb_init(&d);
    tb_puts(&d, "re im\n");
    for (int k = 0; k < n; k++) {
        tb_datum(&d, e[2 * k]);
        tb_putc(&d, ' ');
        tb_datum(&d, e[2 * k + 1]);
        tb_putc(&d, '\n');
    }
    write_file(r, "report_eigenvalues.dat", &d);
    tb_free(&d);
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n"
      "\\begin{axis}[eom, width=0.75\\linewidth, height=0.5\\linewidth,\n"
      "  xlabel={Real part (1/s)}, ylabel={Imaginary part (rad/s)},\n"
      "  enlargelimits=0.15, extra x ticks={0}, extra x tick labels={},\n"
      "  extra x tick style={grid=major, grid style={black!60}}]\n"
      "\\addplot[only marks, mark=x, mark size=3pt, thick, eomblue] table[x=re, y=im]"
      " {report_eigenvalues.dat};\n"
      "\\end{axis}\n\\end{tikzpicture}\n"
      "\\caption{Eigenvalues in the complex plane}\n\\end{figure}\n\n");
}

static const char *const coord_name[6] = {"$x$", "$y$", "$z$", "$\\theta_x$", "$\\theta_y$",
                                          "$\\theta_z$"};

static void modes_section(rep *r, const eom_result *res, const eom_analysis *an)
{
    int n = eom_analysis_eigen_count(an);
    int nb = res ? eom_result_dimension(res, EOM_DIM_BODIES) : 0;
    if (!n || !nb || !eom_analysis_mode(an, 0))
        return;
    const double *e = eom_analysis_eigenvalues(an);
    const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
    const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
    T("\\subsection{Modes}\n\n"
      "For each mode: the largest body motions of its shape (normalised so that the "
      "largest entry is 1; translations in m, rotations in rad, with their phase), and "
      "the instantaneous centre of rotation of the body that rotates most: the point "
      "of the screw axis nearest to its mass centre, and the direction of the axis.\n\n"
      "\\begin{description}\\setlength{\\itemsep}{2pt}\n");
    /* structural zeros are free rigid-body motions, not modes: no paragraph */
    for (int k = eom_analysis_structural_zeros(an); k < n; k++) {
        if (is_conjugate(e, k))
            continue;
        const double *md = eom_analysis_mode(an, k);
        if (!md)
            continue;
        T("\\item[Mode ");
        mode_label(r, e, n, k);
        T("] $\\lambda = $ ");
        eigen_number(r, e, k);
        if (e[2 * k] == 0.0 && e[2 * k + 1] == 0.0) {
            T(" (zero root)");
        } else if (e[2 * k + 1] != 0.0) {
            T(" (");
            NUM(fn[k]);
            T("~Hz, $\\zeta = $ ");
            NUM(zeta[k]);
            T(")");
        } else { /* a real root has no frequency */
            T(e[2 * k] > 0 ? " (real, divergent)" : " (real, decaying)");
        }
        T(".\\\\\nLargest motions: ");
        /* the four largest entries of at least 5 % of the largest */
        int used[4] = {-1, -1, -1, -1};
        for (int q = 0; q < 4; q++) {
            double best = 0.05;
            for (int c = 0; c < 6 * nb; c++) {
                int taken = 0;
                for (int u = 0; u < q; u++)
                    taken |= used[u] == c;
                double m = hypot(md[2 * c], md[2 * c + 1]);
                if (!taken && m > best) {
                    best = m;
                    used[q] = c;
                }
            }
            if (used[q] < 0)
                break;
            int c = used[q];
            if (q)
                T("; ");
            ESC(eom_result_body_name(res, c / 6));
            T(" ");
            T(coord_name[c % 6]);
            T(" ");
            tb_number(&r->tex, hypot(md[2 * c], md[2 * c + 1]), 3);
            if (e[2 * k + 1] != 0.0) {
                double ph = atan2(md[2 * c + 1], md[2 * c]) * 180.0 / PI;
                T(" $\\angle$ ");
                tb_number(&r->tex, fabs(ph) < 0.05 ? 0.0 : ph, 3);
                T("\\textdegree");
            }
        }
        if (used[0] < 0)
            T("none");
        T(".");
        /* the body with the largest rotation */
        int bmax = -1;
        double rmax = 0.0;
        for (int b = 0; b < nb; b++) {
            double rot = 0.0;
            for (int c = 3; c < 6; c++)
                rot += md[12 * b + 2 * c] * md[12 * b + 2 * c] +
                       md[12 * b + 2 * c + 1] * md[12 * b + 2 * c + 1];
            if (rot > rmax) {
                rmax = rot;
                bmax = b;
            }
        }
        const double *cn = bmax >= 0 ? eom_analysis_centre(an, k, bmax) : NULL;
        if (cn && !isnan(cn[0])) {
            T("\\\\\nCentre of rotation of ");
            ESC(eom_result_body_name(res, bmax));
            const eom_body_desc *bd = NULL;
            int type, count = 0;
            for (int i = 0; r->sys && i < eom_system_item_count(r->sys); i++) {
                const void *d = eom_system_item(r->sys, i, &type);
                if (d && type == EOM_ITEM_BODY && count++ == bmax)
                    bd = d;
            }
            double pnt[3];
            for (int c = 0; c < 3; c++)
                pnt[c] = (bd ? bd->location[c] : 0.0) + cn[c];
            T(bd ? ": point " : ": offset from its mass centre ");
            tuple(r, pnt, 3, 4);
            T("~m, axis ");
            tuple(r, cn + 3, 3, 3);
            T(".");
        } else if (nb > 0) {
            T(" No body rotates: a pure translation.");
        }
        T("\n");
    }
    T("\\end{description}\n\n");
}

/* ---- frequency response, gains, zeros, HSV ------------------------------- */

static void bode_section(rep *r, const eom_result *res, const eom_analysis *an)
{
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS), no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    int nf = eom_analysis_freq_count(an);
    const double *f = eom_analysis_frequencies(an), *G = eom_analysis_freq_response(an);
    if (ni <= 0 || no <= 0 || nf <= 0 || !f || !G)
        return;
    T("\\clearpage\n\\section{Frequency response}\n\n"
      "Bode plots of every output for every input: magnitude $20\\log_{10}|G(j\\omega)|$ "
      "in dB (units of the output per unit of the input) and phase in degrees, against "
      "the frequency in Hz.\n\n");
    size_t pm = (size_t)ni * no;
    int plotted = 0;
    for (int j = 0; j < ni; j++) {
        for (int i = 0; i < no; i++) {
            if (r->o.max_bode > 0 && plotted >= r->o.max_bode)
                goto done;
            size_t q = (size_t)i + (size_t)j * no;
            texbuf d;
            tb_init(&d);
            tb_puts(&d, "f mag phase\n");
            int finite = 0;
            double prev = NAN, offset = 0.0;
            for (int k = 0; k < nf; k++) {
                double re = G[2 * (q + pm * k)], im = G[2 * (q + pm * k) + 1];
                double mag = hypot(re, im), db = mag > 0.0 ? 20.0 * log10(mag) : -INFINITY;
                double ph = mag > 0.0 ? atan2(im, re) * 180.0 / PI : NAN;
                if (isfinite(ph)) {
                    /* unwrap: keep the phase continuous along the grid */
                    if (isfinite(prev)) {
                        while (ph + offset - prev > 180.0)
                            offset -= 360.0;
                        while (ph + offset - prev < -180.0)
                            offset += 360.0;
                    }
                    ph += offset;
                    prev = ph;
                }
                finite += isfinite(db);
                tb_datum(&d, f[k]);
                tb_putc(&d, ' ');
                tb_datum(&d, db);
                tb_putc(&d, ' ');
                tb_datum(&d, ph);
                tb_putc(&d, '\n');
            }
            char name[64];
            snprintf(name, sizeof name, "report_bode_%d_%d.dat", j + 1, i + 1);
            if (finite)
                write_file(r, name, &d);
            tb_free(&d);
            T("\\begin{figure}[htbp]\n\\centering\n");
            if (!finite) {
                T("\\fbox{\\parbox{0.8\\linewidth}{\\centering The output does not respond "
                  "to this input ($G = 0$).}}\n");
            } else {
                tb_printf(&r->tex,
                          "\\begin{tikzpicture}\n"
                          "\\begin{semilogxaxis}[eom, name=mag, width=0.95\\linewidth, height=0.36\\linewidth, enlarge x limits=false,\n"
                          "  xticklabels={}, ylabel={Magnitude (dB)}]\n"
                          "\\addplot[eomline] table[x=f, y=mag] {%s};\n"
                          "\\end{semilogxaxis}\n"
                          "\\begin{semilogxaxis}[eom, at={(mag.below south west)}, "
                          "anchor=above north west,\n  yshift=-4pt, width=0.95\\linewidth, height=0.36\\linewidth, enlarge x limits=false, "
                          "xlabel={Frequency (Hz)}, ylabel={Phase (deg)}]\n"
                          "\\addplot[eomline, eomred] table[x=f, y=phase] {%s};\n"
                          "\\end{semilogxaxis}\n\\end{tikzpicture}\n",
                          name, name);
            }
            T("\\caption{Frequency response of ");
            ESC(eom_result_output_name(res, i));
            if (eom_result_output_units(res, i)[0]) {
                T(" (");
                ESC(eom_result_output_units(res, i));
                T(")");
            }
            T(" to ");
            ESC(eom_result_input_name(res, j));
            if (eom_result_input_units(res, j)[0]) {
                T(" (");
                ESC(eom_result_input_units(res, j));
                T(")");
            }
            T("}\n\\end{figure}\n\n");
            plotted++;
            if (plotted % 2 == 0)
                T("\\clearpage\n");
        }
    }
done:
    if (plotted < (int)pm)
        tb_printf(&r->tex, "Only the first %d of the %d input/output pairs are plotted.\n\n",
                  plotted, (int)pm);
    T("\\clearpage\n");
}

static void gains_section(rep *r, const eom_result *res, const eom_analysis *an)
{
    int rows = 0, ncols = 0;
    const double *g = eom_analysis_gain(an, &rows, &ncols);
    T("\\subsection{Steady-state gains}\n\n");
    if (!g || rows <= 0 || ncols <= 0) {
        T(rows <= 0 || ncols <= 0 ? "The system has no inputs or no outputs.\n\n"
                                  : "The steady-state gains could not be computed for this "
                                    "system.\n\n");
        return;
    }
    T("The response $G(0)$ to a constant input, from the minimal realisation; $\\infty$ "
      "marks an output that grows without bound (an integrator).\n\n");
    table_begin(r, "@{}l l r l@{}", "Steady-state gains",
                "Output & Input & Gain & Units");
    for (int j = 0; j < ncols; j++)
        for (int i = 0; i < rows; i++) {
            ESC(eom_result_output_name(res, i));
            T(" & ");
            ESC(eom_result_input_name(res, j));
            T(" & ");
            NUM(g[i + j * rows]);
            T(" & ");
            ratio_units(r, eom_result_output_units(res, i), eom_result_input_units(res, j));
            T("\\\\\n");
        }
    table_end(r);
}

static void zeros_section(rep *r, const eom_analysis *an)
{
    T("\\subsection{Transmission zeros}\n\n");
    if (eom_analysis_status(an, EOM_ANALYSE_ZEROS) != EOM_OK) {
        T("The transmission zeros were not computed for this system.\n\n");
        return;
    }
    int n = eom_analysis_zero_count(an);
    const double *z = eom_analysis_zeros(an);
    if (n == 0) {
        T("The system has no finite transmission zeros.\n\n");
        return;
    }
    int infinite = 0, dropped = eom_analysis_zeros_dropped(an, &infinite);
    T("The finite invariant zeros of the minimal realisation");
    if (infinite + dropped) /* their sum is what does not depend on round-off */
        tb_printf(&r->tex, "; %d more %s infinite or cannot be told from infinite ones at the "
                  "accuracy of the minimal realisation, and %s left out",
                  infinite + dropped, infinite + dropped == 1 ? "is" : "are",
                  infinite + dropped == 1 ? "is" : "are");
    T(".\n\n");
    table_begin(r, "@{}r r r r r@{}", "Transmission zeros",
                "\\# & Real (1/s) & Imaginary (rad/s) & $f_n$ (Hz) & $\\zeta$");
    int row = 0;
    for (int k = 0; k < n; k++) {
        if (is_conjugate(z, k))
            continue;
        double m = hypot(z[2 * k], z[2 * k + 1]);
        tb_printf(&r->tex, "%d & ", ++row);
        NUM(z[2 * k]);
        T(" & ");
        if (z[2 * k + 1] != 0.0) {
            T("$\\pm$");
            NUM(fabs(z[2 * k + 1]));
        } else {
            T("0");
        }
        T(" & ");
        NUM(m / (2.0 * PI));
        T(" & ");
        NUM(m > 0.0 ? -z[2 * k] / m : NAN);
        T("\\\\\n");
    }
    table_end(r);
}

static void hsv_section(rep *r, const eom_analysis *an)
{
    T("\\subsection{Hankel singular values}\n\n");
    int n = eom_analysis_hsv_count(an);
    const double *h = eom_analysis_hsv(an);
    if (eom_analysis_status(an, EOM_ANALYSE_HSV) != EOM_OK || !h) {
        T("The Hankel singular values were not computed for this system (they need a "
          "minimal realisation whose stable part can be separated).\n\n");
        return;
    }
    if (n == 0) {
        T("The minimal realisation has no stable part: no Hankel singular values.\n\n");
        return;
    }
    T("Hankel singular values of the stable part of the minimal realisation, in "
      "decreasing order: the energy each state transfers from the inputs to the "
      "outputs.\n\n");
    table_begin(r, "@{}r r r@{}", "Hankel singular values", "\\# & $\\sigma_i$ & "
                "$\\sigma_i/\\sigma_1$");
    for (int k = 0; k < n; k++) {
        tb_printf(&r->tex, "%d & ", k + 1);
        NUM(h[k]);
        T(" & ");
        NUM(h[0] > 0.0 ? h[k] / h[0] : NAN);
        T("\\\\\n");
    }
    table_end(r);
}

static void warnings_section(rep *r, const eom_result *res)
{
    int n = res ? eom_result_warning_count(res) : 0;
    if (!n)
        return;
    T("\\section{Warnings}\n\n\\begin{itemize}\n");
    for (int i = 0; i < n; i++) {
        T("\\item ");
        ESC(eom_result_warning(res, i));
        T("\n");
    }
    T("\\end{itemize}\n\n");
}

/* ---- entry points --------------------------------------------------------- */

static void eom_report_options_defaults(eom_report_options *opts)
{
    memset(opts, 0, sizeof *opts);
    opts->struct_size = sizeof *opts;
    opts->sections = EOM_REPORT_ALL;
    opts->digits = 6;
}

EOMI_DEFINE_OPTIONS_INIT(eom_report_options, eom_report_options, sections, errsize)

static int start(rep *r, const char *dir, const eom_system *sys, const eom_report_options *opts)
{
    memset(r, 0, sizeof *r);
    eom_report_options_defaults(&r->o);
    char why[256];
    if (opts && eomi_struct_read(&r->o, sizeof r->o, opts,
                                 EOMI_SIZE_THROUGH(eom_report_options, sections),
                                 "eom_report_options", why, sizeof why)) {
        fail(r, EOM_ERR_ARGUMENT, "%s%s", why, NULL); /* an errbuf the caller's struct has */
        return r->status;
    }
    if (r->o.errbuf && r->o.errsize)
        r->o.errbuf[0] = '\0';
    if (r->o.digits < 1 || r->o.digits > 17)
        r->o.digits = 6;
    r->dir = dir;
    r->sys = sys;
    tb_init(&r->tex);
    if (!dir || !dir[0]) {
        fail(r, EOM_ERR_ARGUMENT, "no output folder given%s%s", NULL, NULL);
        return r->status;
    }
    return EOM_OK;
}

static int finish(rep *r)
{
    T("\\end{document}\n");
    write_file(r, "report.tex", &r->tex);
    tb_free(&r->tex);
    return r->status;
}

/* The sections index the analysis's arrays (frequency response, modes,
 * gains) by the result's sizes: an must be an analysis of res (of its
 * state space, or of a reduced form with the same inputs, outputs and
 * coordinates).  Fails r otherwise. */
static int check_analysis_of(rep *r, const eom_result *res, const eom_analysis *an)
{
    static const eom_dimension dims[3] = {EOM_DIM_INPUTS, EOM_DIM_OUTPUTS, EOM_DIM_COORDINATES};
    static const char *const what[3] = {"inputs", "outputs", "body coordinates"};
    for (int k = 0; k < 3; k++) {
        int na = eom_analysis_dimension(an, dims[k]), nr = eom_result_dimension(res, dims[k]);
        if (na == nr || (dims[k] == EOM_DIM_COORDINATES && na == 0))
            continue; /* no coordinates: no mode shapes to index */
        char msg[160];
        eomb_snprintf(msg, sizeof msg, "the analysis does not belong to the result (%d %s, "
                      "not %d)", na, what[k], nr);
        fail(r, EOM_ERR_ARGUMENT, "%s%s", msg, NULL);
        return r->status;
    }
    return EOM_OK;
}

int eom_report_write(const char *dir, const eom_system *sys, const eom_result *res,
                     const eom_analysis *an, const eom_report_options *opts)
{
    rep r;
    int st = start(&r, dir, sys, opts);
    if (st) {
        tb_free(&r.tex);
        return st;
    }
    if (!res || !an) {
        fail(&r, EOM_ERR_ARGUMENT, "no %s given%s", !res ? "result" : "analysis", NULL);
        tb_free(&r.tex);
        return r.status;
    }
    if (check_analysis_of(&r, res, an)) {
        tb_free(&r.tex);
        return r.status;
    }
    unsigned s = r.o.sections;
    const char *name = eom_result_name(res);
    preamble(&r, name, "Linearised equations of motion and their analysis");
    if (s & EOM_REPORT_SYSTEM)
        system_section(&r, res);
    if (s & EOM_REPORT_PRELOADS)
        preload_section(&r, res);
    if (s & (EOM_REPORT_EIGEN | EOM_REPORT_MODES)) {
        tb_puts(&r.tex, "\\section{Equations of motion and eigenvalues}\n\n");
        size_table(&r, res, an);
    }
    if (s & EOM_REPORT_EIGEN) {
        eigen_table(&r, an);
        eigen_plot(&r, an);
    }
    if (s & EOM_REPORT_MODES)
        modes_section(&r, res, an);
    if (s & (EOM_REPORT_GAINS | EOM_REPORT_ZEROS | EOM_REPORT_HSV))
        tb_puts(&r.tex, "\\section{Input--output properties}\n\n");
    if (s & EOM_REPORT_GAINS)
        gains_section(&r, res, an);
    if (s & EOM_REPORT_ZEROS)
        zeros_section(&r, an);
    if (s & EOM_REPORT_HSV)
        hsv_section(&r, an);
    if (s & EOM_REPORT_FREQUENCY)
        bode_section(&r, res, an);
    warnings_section(&r, res);
    return finish(&r);
}

/* ---- sweeps --------------------------------------------------------------- */

/* Robust plotting limits: the 2nd to 98th percentile of the finite values,
 * widened; returns 0 when there are none. */
static int robust_limits(const double *v, int n, double *lo, double *hi)
{
    double *s = malloc((size_t)(n > 0 ? n : 1) * sizeof *s);
    int m = 0;
    if (!s)
        return 0;
    for (int i = 0; i < n; i++)
        if (isfinite(v[i]))
            s[m++] = v[i];
    if (m == 0) {
        free(s);
        return 0;
    }
    for (int i = 1; i < m; i++) { /* insertion sort: sweeps are short */
        double x = s[i];
        int k = i - 1;
        while (k >= 0 && s[k] > x) {
            s[k + 1] = s[k];
            k--;
        }
        s[k + 1] = x;
    }
    double a = s[(int)(0.02 * (m - 1))], b = s[(int)ceil(0.98 * (m - 1))];
    double mn = s[0], mx = s[m - 1];
    free(s);
    double w = b - a;
    if (!(w > 0.0))
        w = fabs(a) > 0.0 ? fabs(a) : 1.0;
    *lo = fmax(mn, a - 0.5 * w);
    *hi = fmin(mx, b + 0.5 * w);
    if (!(*hi > *lo)) {
        *lo -= 0.5 * w;
        *hi += 0.5 * w;
    }
    return 1;
}

static void param_label(rep *r)
{
    ESC(r->o.parameter ? r->o.parameter : "parameter");
    if (r->o.parameter_units && r->o.parameter_units[0]) {
        T(" (");
        ESC(r->o.parameter_units);
        T(")");
    }
}

static void sweep_axis(rep *r, const char *ylabel, const char *extra)
{
    T("\\begin{axis}[eom, eomsweep, xlabel={");
    param_label(r);
    T("}, ylabel={");
    T(ylabel);
    T("}");
    if (extra)
        T(extra);
    T("]\n");
}

static void boundary_lines(rep *r, const eom_sweep *sw)
{
    for (int b = 0; b < eom_sweep_boundary_count(sw); b++) {
        T("\\draw[eomred, dashed, thin] ({axis cs:");
        tb_datum(&r->tex, eom_sweep_boundary(sw, b)->value);
        T(",0}|-{rel axis cs:0,0}) -- ({axis cs:");
        tb_datum(&r->tex, eom_sweep_boundary(sw, b)->value);
        T(",0}|-{rel axis cs:0,1});\n");
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The number of roots of point i with a positive real part (structural
 * zeros left out). */
static int unstable_roots(const eom_sweep *sw, int i)
{
    const eom_analysis *an = eom_sweep_analysis(sw, i);
    const double *e = eom_analysis_eigenvalues(an);
    int u = 0;
    for (int k = eom_analysis_structural_zeros(an); k < eom_analysis_eigen_count(an); k++)
        u += e[2 * k] > 0.0;
    return u;
}

/* One window "lo < p < hi" of the sentence; an end of the sweep is
 * included (<=), a boundary is not. */
static void window_text(rep *r, double lo, int lo_end, double hi, int hi_end)
{
    NUM(lo);
    T(lo_end ? " $\\le$ " : " $<$ ");
    ESC(r->o.parameter ? r->o.parameter : "the parameter");
    T(hi_end ? " $\\le$ " : " $<$ ");
    NUM(hi);
    if (r->o.parameter_units && r->o.parameter_units[0]) {
        T("~");
        ESC(r->o.parameter_units);
    }
}

/* The stable windows in words ("stable for 4.29238 < v < 6.02426 m/s"):
 * the count of unstable roots at the lowest value, changed by each
 * boundary's direction (two roots for a pair) in the order of the values. */
static void stable_windows(rep *r, const eom_sweep *sw)
{
    int n = eom_sweep_count(sw), nb = eom_sweep_boundary_count(sw), lowest = 0;
    for (int i = 1; i < n; i++)
        if (eom_sweep_value(sw, i) < eom_sweep_value(sw, lowest))
            lowest = i;
    double lo = eom_sweep_value(sw, lowest), hi = lo;
    for (int i = 0; i < n; i++)
        hi = fmax(hi, eom_sweep_value(sw, i));
    int u = unstable_roots(sw, lowest), windows = 0, lo_end = 1;
    double start = lo, prev = -INFINITY;
    T("The system is ");
    for (int b = 0; b <= nb; b++) {
        /* the next boundary above prev (the list need not be sorted) */
        const eom_boundary *next = NULL;
        for (int q = 0; q < nb; q++) {
            const eom_boundary *c = eom_sweep_boundary(sw, q);
            if (c->value > prev && (!next || c->value < next->value))
                next = c;
        }
        double end = next ? next->value : hi;
        if (u == 0 && end > start) {
            T(windows++ ? " and for " : "stable for ");
            window_text(r, start, lo_end, end, !next);
        }
        if (!next)
            break;
        /* a pair crosses with both its roots */
        u += (next->direction > 0 ? 1 : -1) * (next->kind == EOM_BOUNDARY_COMPLEX ? 2 : 1);
        start = prev = next->value;
        lo_end = 0;
    }
    if (!windows)
        T("unstable over the whole range");
    T(".\n\n");
}

/* The real parts again, zoomed on the band around zero where the
 * stability is decided: ymin/ymax at twice the median |Re| of the plotted
 * roots (fast decaying roots, a castering -25, would squash it). */
static void zoomed_real_parts(rep *r, const eom_sweep *sw)
{
    size_t cnt = 0, cap = 0;
    double *a = NULL;
    for (int i = 0; i < eom_sweep_count(sw); i++) {
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        const double *e = eom_analysis_eigenvalues(an);
        for (int k = eom_analysis_structural_zeros(an); k < eom_analysis_eigen_count(an); k++) {
            if (cnt == cap) {
                double *g = realloc(a, (cap = 2 * cap + 16) * sizeof *a);
                if (!g) {
                    free(a);
                    return; /* the zoom is a convenience: left out */
                }
                a = g;
            }
            a[cnt++] = fabs(e[2 * k]);
        }
    }
    qsort(a, cnt, sizeof *a, cmp_double);
    double band = cnt ? 2.0 * a[cnt / 2] : 0.0;
    free(a);
    if (!(band > 0) || !isfinite(band))
        return;
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    texbuf x;
    tb_init(&x);
    tb_puts(&x, ", ymin=");
    tb_datum(&x, -band);
    tb_puts(&x, ", ymax=");
    tb_datum(&x, band);
    tb_puts(&x, ", restrict y to domain=");
    tb_datum(&x, -4 * band);
    tb_puts(&x, ":");
    tb_datum(&x, 4 * band);
    sweep_axis(r, "Real part (1/s)", x.p && !x.oom ? x.p : NULL);
    tb_free(&x);
    T("\\addplot[eommarks] table[x=p, y=re] {report_sweep_eigenvalues.dat};\n"
      "\\draw[black!60] ({rel axis cs:0,0}|-{axis cs:0,0}) -- ({rel axis cs:1,0}|-{axis cs:0,0});\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Real parts near zero, where the "
      "stability is decided}\n\\end{figure}\n\n");
}

static void sweep_section(rep *r, const eom_sweep *sw)
{
    int n = eom_sweep_count(sw);
    double v0 = eom_sweep_value(sw, 0), v1 = eom_sweep_value(sw, n - 1);
    T("\\section{Parameter sweep}\n\n");
    tb_printf(&r->tex, "The model was linearised and analysed at %d values of ", n);
    ESC(r->o.parameter ? r->o.parameter : "the parameter");
    T(", from ");
    NUM(v0);
    T(" to ");
    NUM(v1);
    if (r->o.parameter_units && r->o.parameter_units[0]) {
        T("~");
        ESC(r->o.parameter_units);
    }
    T(". Structural zero eigenvalues (free rigid-body motions) are left out of the "
      "plots.");
    if (r->o.animated && r->o.animated[0]) {
        T(" The VRML animations (vrml/mode\\_NN.wrl) show the point ");
        ESC(r->o.animated);
        T(".");
    }
    T("\n\n");

    /* the data: one row per eigenvalue per point */
    texbuf d;
    tb_init(&d);
    tb_puts(&d, "p re im fn zeta\n");
    int rows = 0;
    for (int i = 0; i < n; i++) {
        const eom_analysis *an = eom_sweep_analysis(sw, i);
        int ne = eom_analysis_eigen_count(an), nz = eom_analysis_structural_zeros(an);
        const double *e = eom_analysis_eigenvalues(an);
        const double *fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ);
        const double *zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO);
        /* the structural zeros are exact zeros, first in the order */
        for (int k = nz < ne ? nz : ne; k < ne; k++) {
            tb_datum(&d, eom_sweep_value(sw, i));
            tb_putc(&d, ' ');
            tb_datum(&d, e[2 * k]);
            tb_putc(&d, ' ');
            tb_datum(&d, e[2 * k + 1]);
            tb_putc(&d, ' ');
            /* a real root has no frequency: nan leaves it off those plots */
            tb_datum(&d, e[2 * k + 1] != 0.0 ? fn[k] : NAN);
            tb_putc(&d, ' ');
            tb_datum(&d, e[2 * k + 1] != 0.0 ? zeta[k] : NAN);
            tb_putc(&d, '\n');
            rows++;
        }
    }
    if (rows)
        write_file(r, "report_sweep_eigenvalues.dat", &d);
    tb_free(&d);

    /* stability boundaries */
    int nb = eom_sweep_boundary_count(sw);
    T("\\subsection{Stability boundaries}\n\n");
    if (nb == 0) {
        T("No eigenvalue crosses the imaginary axis in this range: no stability "
          "boundaries.\n\n");
    } else {
        tb_printf(&r->tex, "%d eigenvalue%s cross%s the imaginary axis in this range. "
                  "Each crossing was refined to the parameter tolerance.\n\n",
                  nb, nb == 1 ? "" : "s", nb == 1 ? "es" : "");
        texbuf h;
        tb_init(&h);
        tb_puts(&h, "\\# & ");
        tb_escape(&h, r->o.parameter ? r->o.parameter : "Value");
        if (r->o.parameter_units && r->o.parameter_units[0]) {
            tb_puts(&h, " (");
            tb_escape(&h, r->o.parameter_units);
            tb_puts(&h, ")");
        }
        tb_puts(&h, " & Kind & Direction & Eigenvalue there");
        table_begin(r, "@{}r r l l l@{}", "Stability boundaries", h.p && !h.oom ? h.p : "");
        tb_free(&h);
        for (int b = 0; b < nb; b++) {
            const eom_boundary *bd = eom_sweep_boundary(sw, b);
            tb_printf(&r->tex, "%d & ", b + 1);
            NUM(bd->value);
            T(bd->kind == EOM_BOUNDARY_COMPLEX ? " & complex pair (oscillatory)" :
                                                 " & real root (divergent)");
            T(bd->direction > 0 ? " & becomes unstable" : " & becomes stable");
            T(" & ");
            double ev[2] = {bd->re, bd->im};
            double re0 = fabs(ev[0]) < 1e-9 * (1.0 + fabs(ev[1])) ? 0.0 : ev[0];
            ev[0] = re0;
            T("$\\lambda = $ ");
            eigen_number(r, ev, 0);
            T("\\\\\n");
        }
        table_end(r);
    }
    stable_windows(r, sw);
    if (!rows) {
        T("No eigenvalues to plot.\n\n");
        return;
    }

    T("\\pgfplotsset{eomsweep/.style={xmin=");
    tb_datum(&r->tex, fmin(v0, v1));
    T(", xmax=");
    tb_datum(&r->tex, fmax(v0, v1) > fmin(v0, v1) ? fmax(v0, v1) : fmin(v0, v1) + 1.0);
    T("}}\n");
    T("\\subsection{Eigenvalues}\n\n"
      "The real parts (growth rates) and imaginary parts (angular frequencies) of the "
      "eigenvalues against the parameter. Dashed lines mark the stability "
      "boundaries.\n\n");
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    sweep_axis(r, "Real part (1/s)", NULL);
    T("\\addplot[eommarks] table[x=p, y=re] {report_sweep_eigenvalues.dat};\n"
      "\\draw[black!60] ({rel axis cs:0,0}|-{axis cs:0,0}) -- ({rel axis cs:1,0}|-{axis cs:0,0});\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Real parts of the eigenvalues}\n"
      "\\end{figure}\n\n");
    zoomed_real_parts(r, sw);
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    sweep_axis(r, "Imaginary part (rad/s)", NULL);
    T("\\addplot[eommarks] table[x=p, y=im] {report_sweep_eigenvalues.dat};\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Imaginary parts of the eigenvalues}\n"
      "\\end{figure}\n\n\\clearpage\n");
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    sweep_axis(r, "Natural frequency (Hz)", NULL);
    T("\\addplot[eommarks] table[x=p, y=fn] {report_sweep_eigenvalues.dat};\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Natural frequencies of the oscillatory roots}\n\\end{figure}\n\n");
    T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
    sweep_axis(r, "Damping ratio", ", ymin=-1.05, ymax=1.05");
    T("\\addplot[eommarks] table[x=p, y=zeta] {report_sweep_eigenvalues.dat};\n");
    boundary_lines(r, sw);
    T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Damping ratios of the oscillatory "
      "roots}\n\\end{figure}\n\n\\clearpage\n");
    T("\\subsection{Root locus}\n\n"
      "The eigenvalues in the complex plane, coloured by the parameter value.\n\n"
      "\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n"
      "\\begin{axis}[eom, width=0.82\\linewidth, height=0.7\\linewidth, xlabel={Real part (1/s)}, "
      "ylabel={Imaginary part (rad/s)},\n  colorbar, colormap/viridis, "
      "colorbar style={ylabel={");
    param_label(r);
    T("}, ylabel style={font=\\small}}]\n"
      "\\addplot[scatter, only marks, mark=*, mark size=1.2pt, point meta=\\thisrow{p}]"
      " table[x=re, y=im] {report_sweep_eigenvalues.dat};\n"
      "\\draw[black!60] ({axis cs:0,0}|-{rel axis cs:0,0}) -- ({axis cs:0,0}|-{rel axis cs:0,1});\n"
      "\\end{axis}\n\\end{tikzpicture}\n\\caption{Root locus}\n\\end{figure}\n\n");

    /* steady-state gains against the parameter */
    const eom_analysis *a0 = eom_sweep_analysis(sw, 0);
    int gr = 0, gc = 0;
    eom_analysis_gain(a0, &gr, &gc);
    const eom_result *res0 = eom_sweep_result(sw, 0);
    if (!(r->o.sections & EOM_REPORT_GAINS) || gr <= 0 || gc <= 0)
        return;
    size_t pm = (size_t)gr * gc;
    double *col = malloc((size_t)n * sizeof *col);
    if (!col) {
        fail(r, EOM_ERR_NOMEM, "out of memory%s%s", NULL, NULL);
        return;
    }
    texbuf g;
    tb_init(&g);
    tb_puts(&g, "p");
    for (size_t q = 0; q < pm; q++)
        tb_printf(&g, " g%zu", q + 1);
    tb_putc(&g, '\n');
    for (int i = 0; i < n; i++) {
        int rr = 0, cc = 0;
        const double *gi = eom_analysis_gain(eom_sweep_analysis(sw, i), &rr, &cc);
        tb_datum(&g, eom_sweep_value(sw, i));
        for (size_t q = 0; q < pm; q++) {
            tb_putc(&g, ' ');
            tb_datum(&g, gi && (size_t)rr * cc == pm ? gi[q] : NAN);
        }
        tb_putc(&g, '\n');
        /* a real root crossing zero is a pole of the gain: no line across it */
        for (int b = 0; i + 1 < n && b < eom_sweep_boundary_count(sw); b++) {
            const eom_boundary *bd = eom_sweep_boundary(sw, b);
            double a = eom_sweep_value(sw, i), c = eom_sweep_value(sw, i + 1);
            if (bd->kind == EOM_BOUNDARY_REAL && bd->value > fmin(a, c) && bd->value < fmax(a, c)) {
                tb_puts(&g, "nan");
                for (size_t q = 0; q < pm; q++)
                    tb_puts(&g, " nan");
                tb_putc(&g, '\n');
                break;
            }
        }
    }
    write_file(r, "report_sweep_gains.dat", &g);
    tb_free(&g);
    T("\\subsection{Steady-state gains}\n\n"
      "The steady-state gain of every output for every input against the parameter. "
      "Points where the gain is infinite (a root at the origin) are left out; the "
      "vertical range is chosen to show the typical values.\n\n");
    for (size_t q = 0; q < pm; q++) {
        int i = (int)(q % gr), j = (int)(q / gr);
        for (int p = 0; p < n; p++) {
            int rr = 0, cc = 0;
            const double *gi = eom_analysis_gain(eom_sweep_analysis(sw, p), &rr, &cc);
            col[p] = gi && (size_t)rr * cc == pm ? gi[q] : NAN;
        }
        double lo, hi;
        if (!robust_limits(col, n, &lo, &hi))
            continue;
        T("\\begin{figure}[htbp]\n\\centering\n\\begin{tikzpicture}\n");
        T("\\begin{axis}[eom, eomsweep, xlabel={");
        param_label(r);
        T("}, ylabel={Gain");
        if (res0 && (eom_result_output_units(res0, i)[0] || eom_result_input_units(res0, j)[0])) {
            T(" (");
            ratio_units(r, eom_result_output_units(res0, i), eom_result_input_units(res0, j));
            T(")");
        }
        T("}, ymin=");
        tb_datum(&r->tex, lo);
        T(", ymax=");
        tb_datum(&r->tex, hi);
        T(", restrict y to domain=");
        tb_datum(&r->tex, lo - 10.0 * (hi - lo));
        T(":");
        tb_datum(&r->tex, hi + 10.0 * (hi - lo));
        T(", y tick label style={/pgf/number format/.cd, fixed, precision=3}]\n");
        tb_printf(&r->tex, "\\addplot[eomline, mark=*, mark size=1pt] table[x=p, y=g%zu] "
                  "{report_sweep_gains.dat};\n", q + 1);
        boundary_lines(r, sw);
        T("\\end{axis}\n\\end{tikzpicture}\n\\caption{Steady-state gain");
        if (res0) {
            T(" of ");
            ESC(eom_result_output_name(res0, i));
            T(" for ");
            ESC(eom_result_input_name(res0, j));
        }
        T("}\n\\end{figure}\n\n");
    }
    free(col);
}

int eom_report_write_sweep(const char *dir, const eom_system *sys, const eom_sweep *sw,
                           const eom_report_options *opts)
{
    rep r;
    int st = start(&r, dir, sys, opts);
    if (st) {
        tb_free(&r.tex);
        return st;
    }
    if (!sw || eom_sweep_count(sw) < 1) {
        fail(&r, EOM_ERR_ARGUMENT, "no sweep given%s%s", NULL, NULL);
        tb_free(&r.tex);
        return r.status;
    }
    const eom_result *res0 = eom_sweep_result(sw, 0);
    const char *name = res0 ? eom_result_name(res0) : sys ? eom_system_name(sys) : "Sweep";
    texbuf sub;
    tb_init(&sub);
    tb_puts(&sub, "Parameter sweep of ");
    tb_escape(&sub, r.o.parameter ? r.o.parameter : "a parameter");
    tb_puts(&sub, " from ");
    tb_number(&sub, eom_sweep_value(sw, 0), r.o.digits);
    tb_puts(&sub, " to ");
    tb_number(&sub, eom_sweep_value(sw, eom_sweep_count(sw) - 1), r.o.digits);
    if (r.o.parameter_units && r.o.parameter_units[0]) {
        tb_puts(&sub, "~");
        tb_escape(&sub, r.o.parameter_units);
    }
    if (sub.oom) {
        tb_free(&sub);
        fail(&r, EOM_ERR_NOMEM, "out of memory%s%s", NULL, NULL);
        tb_free(&r.tex);
        return r.status;
    }
    preamble(&r, name, sub.p);
    tb_free(&sub);
    unsigned s = r.o.sections;
    if (s & EOM_REPORT_SYSTEM)
        system_section(&r, res0);
    if (res0 && (s & EOM_REPORT_PRELOADS)) {
        tb_puts(&r.tex, "\\emph{The preloads and deflections below are those of the first "
                        "value of the sweep.}\n\n");
        preload_section(&r, res0);
    }
    if (s & EOM_REPORT_EIGEN) {
        tb_puts(&r.tex, "\\section{Equations of motion}\n\n"
                        "The size of the equations at the first value of the sweep.\n\n");
        size_table(&r, res0, eom_sweep_analysis(sw, 0));
    }
    if (s & EOM_REPORT_SWEEP)
        sweep_section(&r, sw);
    if (res0)
        warnings_section(&r, res0);
    return finish(&r);
}

/* ---- helpers exported for callers and tests ------------------------------- */

int eom_report_format_number(double x, int digits, char *buf, size_t size)
{
    char tmp[64];
    int n = rep_format_plain(x, digits, tmp, sizeof tmp);
    if (buf && size)
        snprintf(buf, size, "%s", tmp);
    return n;
}

size_t eom_report_escape(const char *text, char *buf, size_t size)
{
    texbuf b;
    tb_init(&b);
    tb_escape(&b, text ? text : "");
    size_t n = b.n;
    if (buf && size) {
        size_t k = n < size - 1 ? n : size - 1;
        if (k)
            memcpy(buf, b.p, k);
        buf[k] = '\0';
    }
    tb_free(&b);
    return n;
}
