/* libeom-report: the system's item tables, preloads, deflections and the
 * size of the equations.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include "report_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the system ---------------------------------------------------------- */

static void bodies_table(rep *r)
{
    const eom_system *sys = r->sys;
    int n = eom_system_item_count(sys), type, moving = 0;
    rep_table_begin(r, "@{}l r rrr rrr rrr@{}", "Bodies: mass, mass centre and inertia",
                "& & \\multicolumn{3}{c}{Mass centre (m)} & "
                "\\multicolumn{6}{c}{Inertia (kg\\,m$^2$)}\\\\\n"
                "\\cmidrule(lr){3-5}\\cmidrule(l){6-11}\n"
                "Body & Mass (kg) & $x$ & $y$ & $z$ & $I_{xx}$ & $I_{yy}$ & $I_{zz}$ & "
                "$I_{xy}$ & $I_{yz}$ & $I_{zx}$");
    for (int i = 0; i < n; i++) {
        const eom_body_desc *d = eom_system_item(sys, i, &type);
        if (!d || type != EOM_ITEM_BODY)
            continue;
        rep_item_name(r, d->name, i);
        T(" & ");
        NUM(d->mass);
        rep_cols(r, d->location, 3);
        rep_cols(r, d->momentsofinertia, 3);
        rep_cols(r, d->productsofinertia, 3);
        T("\\\\\n");
        for (int k = 0; k < 3; k++)
            moving |= d->velocity[k] != 0.0 || d->angular_velocity[k] != 0.0;
    }
    rep_table_end(r);
    if (!moving)
        return;
    rep_table_begin(r, "@{}l rrr rrr@{}", "Reference velocities",
                "& \\multicolumn{3}{c}{Velocity (m/s)} & "
                "\\multicolumn{3}{c}{Angular velocity (rad/s)}\\\\\n"
                "\\cmidrule(lr){2-4}\\cmidrule(l){5-7}\n"
                "Body & $v_x$ & $v_y$ & $v_z$ & $\\omega_x$ & $\\omega_y$ & $\\omega_z$");
    for (int i = 0; i < n; i++) {
        const eom_body_desc *d = eom_system_item(sys, i, &type);
        if (!d || type != EOM_ITEM_BODY)
            continue;
        rep_item_name(r, d->name, i);
        rep_cols(r, d->velocity, 3);
        rep_cols(r, d->angular_velocity, 3);
        T("\\\\\n");
    }
    rep_table_end(r);
}

/* Starts the table of the items of shape class c; returns the mask of
 * their types, or 0 (nothing written) when the system has none. */
static unsigned class_table(rep *r, eom_shape_class c, const char *spec, const char *caption,
                            const char *head)
{
    unsigned mask = rep_class_mask(c, c);
    if (!rep_count_type(r->sys, mask))
        return 0;
    rep_table_begin(r, spec, caption, head);
    return mask;
}

static const char *point_label(int type)
{
    switch (type) {
    case EOM_ITEM_RIGID_POINT: return "rigid";
    case EOM_ITEM_FLEX_POINT: return "flexible";
    case EOM_ITEM_NH_POINT: return "nonholonomic";
    case EOM_ITEM_TYRE: return "tyre";
    default: return "point";
    }
}

static void points_table(rep *r)
{
    const eom_system *sys = r->sys;
    unsigned mask = rep_class_mask(EOM_SHAPE_POINT, EOM_SHAPE_POINT);
    if (!rep_count_type(sys, mask))
        return;
    T("Point connections carry $F$ forces and $M$ moments (the column $F$/$M$); the "
      "axis is their direction.\n\n");
    rep_table_begin(r, "@{}l l l l rrr c l@{}", "Point connections",
                "& & & & \\multicolumn{3}{c}{Location (m)} & & \\\\\n"
                "\\cmidrule(lr){5-7}\n"
                "Name & Point & Body 1 & Body 2 & $x$ & $y$ & $z$ & $F$/$M$ & Axis");
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const void *d = rep_item_in(sys, i, mask, &type);
        if (!d)
            continue;
        /* through the fields the point class promises: a tyre has no
         * forces/moments fields (one lateral force along its axis) */
        const int *forces = eomb_item_field(d, type, "forces", EOM_FIELD_INT);
        const int *moments = eomb_item_field(d, type, "moments", EOM_FIELD_INT);
        const double *loc = eomb_item_field(d, type, "location", EOM_FIELD_VEC3);
        const double *axis = eomb_item_field(d, type, "axis", EOM_FIELD_VEC3);
        rep_item_name(r, eomb_item_text(d, type, "name"), i);
        T(" & ");
        T(point_label(type));
        T(" & ");
        ESC(eomb_item_text(d, type, "body1"));
        T(" & ");
        ESC(eomb_item_text(d, type, "body2"));
        if (loc)
            rep_cols(r, loc, 3);
        else
            T(" & & & ");
        tb_printf(&r->tex, " & %d/%d & ", forces ? *forces : 1, moments ? *moments : 0);
        if (!axis || isnan(axis[0]))
            T("--");
        else
            rep_tuple(r, axis, 3, 4);
        T("\\\\\n");
    }
    rep_table_end(r);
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
    if (!rep_count_type(sys, rep_class_mask(EOM_SHAPE_LINE, EOM_SHAPE_MEASUREMENT)))
        return;
    rep_table_begin(r, "@{}l l l l rrr rrr@{}", "Line items: springs, links, beams, actuators, sensors",
                "& & & & \\multicolumn{3}{c}{End 1 (m)} & \\multicolumn{3}{c}{End 2 (m)}\\\\\n"
                "\\cmidrule(lr){5-7}\\cmidrule(l){8-10}\n"
                "Name & Type & Body 1 & Body 2 & $x$ & $y$ & $z$ & $x$ & $y$ & $z$");
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const void *d = eom_system_item(sys, i, &type);
        line_ends e;
        if (!d || !line_item(d, type, &e))
            continue;
        rep_item_name(r, e.name, i);
        T(" & ");
        T(rep_type_label(type, eomb_item_twist(d, type)));
        T(" & ");
        ESC(e.body1);
        T(" & ");
        ESC(e.body2);
        rep_cols(r, e.l1, 3);
        rep_cols(r, e.l2, 3);
        T("\\\\\n");
    }
    rep_table_end(r);
}

static void triangles_table(rep *r)
{
    const eom_system *sys = r->sys;
    unsigned mask = class_table(r, EOM_SHAPE_TRIANGLE, "@{}l l l l l@{}",
                                "Triangular plate elements",
                                "Name & Type & Corner 1 (m) & Corner 2 (m) & Corner 3 (m)");
    if (!mask)
        return;
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const eom_triangle_3_desc *d = rep_item_in(sys, i, mask, &type);
        if (!d)
            continue;
        rep_item_name(r, d->name, i);
        T(" & ");
        T(rep_type_label(type, 0));
        const char *b[3] = {d->body1, d->body2, d->body3};
        const double *l[3] = {d->location1, d->location2, d->location3};
        for (int k = 0; k < 3; k++) {
            T(" & ");
            ESC(b[k]);
            T(" ");
            rep_vec(r, l[k], 3);
        }
        T("\\\\\n");
    }
    rep_table_end(r);
}

/* One row of the stiffness table after the name cell: " & type & k & units
 * & c & units \\" (no damping column when c is NaN). */
static void stiffness_row(rep *r, const char *type, double k, const char *ku, double c,
                          const char *cu)
{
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

/* A further row of the same item (empty name cell): " & \quad what & x &
 * units & & \\". */
static void stiffness_subrow(rep *r, const char *what, double x, const char *units)
{
    T(" & \\quad ");
    T(what);
    T(" & ");
    NUM(x);
    T(" & ");
    T(units);
    T(" & & \\\\\n");
}

/* The rows of item d after its name cell. */
static void stiffness_cells(rep *r, const void *d, int type)
{
    if (type == EOM_ITEM_SPRING) {
        const eom_spring_desc *s = d;
        stiffness_row(r, rep_type_label(type, s->twist), s->stiffness,
                      s->twist ? "N\\,m/rad" : "N/m", s->damping,
                      s->twist ? "N\\,m\\,s/rad" : "N\\,s/m");
        if (s->inertia != 0.0)
            stiffness_subrow(r, "inertance", s->inertia, s->twist ? "kg\\,m$^2$" : "kg");
    } else if (type == EOM_ITEM_FLEX_POINT) {
        const eom_flex_point_desc *f = d;
        int tors = f->stiffness[1] != 0.0 || f->damping[1] != 0.0;
        int trans = f->stiffness[0] != 0.0 || f->damping[0] != 0.0 || !tors;
        if (trans)
            stiffness_row(r, "flexible point", f->stiffness[0], "N/m", f->damping[0],
                          "N\\,s/m");
        if (tors) {
            if (trans)
                T(" "); /* the name cell of a second row: empty */
            stiffness_row(r, trans ? "\\quad torsional" : "flexible point (torsional)",
                          f->stiffness[1], "N\\,m/rad", f->damping[1], "N\\,m\\,s/rad");
        }
    } else if (type == EOM_ITEM_BEAM) {
        const eom_beam_desc *b = d;
        stiffness_row(r, "beam ($EI/L$)", b->stiffness, "N\\,m", NAN, "");
    } else if (type == EOM_ITEM_TYRE) {
        const eom_tyre_desc *t = d;
        stiffness_row(r, "tyre (cornering)", t->cornering_stiffness, "N/rad", NAN, "");
        stiffness_subrow(r, "relaxation length", t->relaxation_length, "m");
    } else {
        const eom_triangle_3_desc *t = d;
        stiffness_row(r, "triangle (modulus)", t->modulus, "Pa", NAN, "");
        stiffness_subrow(r, "thickness", t->thickness, "m");
        stiffness_subrow(r, "Poisson's ratio", t->psn_ratio, "");
    }
}

/* A run of items whose rows are identical, written as one: the first
 * item's name, or "first -- last (n items)". */
typedef struct row_group {
    int first, last, count;
    texbuf cells;
} row_group;

static void group_flush(rep *r, row_group *g)
{
    if (g->count == 0)
        return;
    int type;
    const void *d1 = eom_system_item(r->sys, g->first, &type);
    rep_item_name(r, eomb_item_text(d1, type, "name"), g->first);
    if (g->count > 1) {
        const void *d2 = eom_system_item(r->sys, g->last, &type);
        T(" -- ");
        rep_item_name(r, eomb_item_text(d2, type, "name"), g->last);
        tb_printf(&r->tex, " (%d items)", g->count);
    }
    tb_putn(&r->tex, g->cells.p ? g->cells.p : "", g->cells.n);
    r->tex.oom |= g->cells.oom;
    g->count = 0;
}

static void stiffness_table(rep *r)
{
    const eom_system *sys = r->sys;
    unsigned mask = BIT(EOM_ITEM_SPRING) | BIT(EOM_ITEM_FLEX_POINT) | BIT(EOM_ITEM_BEAM) |
                    BIT(EOM_ITEM_TRIANGLE_3) | BIT(EOM_ITEM_TRIANGLE_5) | BIT(EOM_ITEM_TYRE);
    if (!rep_count_type(sys, mask))
        return;
    T("Consecutive items with identical rows (the elements of a mesh) are listed once, "
      "with the first and last name and their count.\n\n");
    rep_table_begin(r, "@{}l l r l r l@{}", "Stiffness and damping",
                    "Name & Type & Stiffness & Units & Damping & Units");
    row_group g = {0, 0, 0, {0}};
    tb_init(&g.cells);
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const void *d = rep_item_in(sys, i, mask, &type);
        if (!d)
            continue;
        /* the rows are written to a buffer of their own, to compare */
        texbuf doc = r->tex;
        tb_init(&r->tex);
        stiffness_cells(r, d, type);
        texbuf cells = r->tex;
        r->tex = doc;
        if (g.count && cells.n == g.cells.n && !cells.oom &&
            memcmp(cells.p, g.cells.p, cells.n) == 0) {
            g.last = i;
            g.count++;
            tb_free(&cells);
            continue;
        }
        group_flush(r, &g);
        tb_free(&g.cells);
        g.cells = cells;
        g.first = g.last = i;
        g.count = 1;
    }
    group_flush(r, &g);
    tb_free(&g.cells);
    rep_table_end(r);
}

static void loads_table(rep *r)
{
    const eom_system *sys = r->sys;
    unsigned mask = class_table(r, EOM_SHAPE_LOAD, "@{}l l l l l l@{}", "Loads and weights",
                                "Name & Type & Body & Point (m) & Force (N) or gravity "
                                "(m/s$^2$) & Moment (N\\,m)");
    if (!mask)
        return;
    int type;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        const void *d = rep_item_in(sys, i, mask, &type);
        if (!d)
            continue;
        if (type == EOM_ITEM_LOAD) {
            const eom_load_desc *l = d;
            rep_item_name(r, l->name, i);
            T(" & load & ");
            ESC(l->body);
            T(" & ");
            rep_vec(r, l->location, 3);
            T(" & ");
            rep_vec(r, l->force, 3);
            T(" & ");
            rep_vec(r, l->moment, 3);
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
            rep_vec(r, g, 3);
            T(" & ");
        }
        T("\\\\\n");
    }
    rep_table_end(r);
}

/* The k-th item of type in sys, or NULL. */
static const void *nth_item(const eom_system *sys, int want, int k)
{
    int type;
    for (int i = 0; sys && i < eom_system_item_count(sys); i++) {
        const void *d = eom_system_item(sys, i, &type);
        if (d && type == want && k-- == 0)
            return d;
    }
    return NULL;
}

/* "# & name & body1 -- body2": the start of an input or output row. */
static void io_row_start(rep *r, int index, const char *name, const char *b1, const char *b2)
{
    tb_printf(&r->tex, "%d & ", index + 1);
    ESC(name);
    T(" & ");
    if (b1) {
        ESC(b1);
        T(" -- ");
        ESC(b2);
    }
}

static void io_tables(rep *r, const eom_result *res)
{
    int ni = eom_result_dimension(res, EOM_DIM_INPUTS);
    int no = eom_result_dimension(res, EOM_DIM_OUTPUTS);
    /* the item details only when the items match the result's inputs and
     * outputs one to one */
    int use_items = r->sys && rep_count_type(r->sys, BIT(EOM_ITEM_ACTUATOR)) == ni &&
                    rep_count_type(r->sys, BIT(EOM_ITEM_SENSOR)) == no;
    if (ni > 0) {
        rep_table_begin(r, "@{}r l l l r r l@{}", "Inputs (actuators)",
                    "\\# & Name & Bodies & Kind & Gain & Rate gain & Units");
        for (int j = 0; j < ni; j++) {
            const eom_actuator_desc *a = use_items ? nth_item(r->sys, EOM_ITEM_ACTUATOR, j) : NULL;
            io_row_start(r, j, eom_result_input_name(res, j), a ? a->body1 : NULL,
                         a ? a->body2 : NULL);
            if (a) {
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
        rep_table_end(r);
    }
    if (no > 0) {
        static const char *const order[] = {"", "position", "velocity", "acceleration"};
        rep_table_begin(r, "@{}r l l l r l@{}", "Outputs (sensors)",
                    "\\# & Name & Bodies & Measures & Gain & Units");
        for (int i = 0; i < no; i++) {
            const eom_sensor_desc *s = use_items ? nth_item(r->sys, EOM_ITEM_SENSOR, i) : NULL;
            io_row_start(r, i, eom_result_output_name(res, i), s ? s->body1 : NULL,
                         s ? s->body2 : NULL);
            if (s) {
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
        rep_table_end(r);
    }
}

void rep_system_section(rep *r, const eom_result *res)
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

void rep_preload_section(rep *r, const eom_result *res)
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
        rep_table_begin(r, "@{}l l rrr rrr@{}", "Preloads of points and beams",
                    "& & \\multicolumn{3}{c}{Force (N)} & \\multicolumn{3}{c}{Moment (N\\,m)}\\\\\n"
                    "\\cmidrule(lr){3-5}\\cmidrule(l){6-8}\n"
                    "Item & Type & $x$ & $y$ & $z$ & $x$ & $y$ & $z$");
        for (int i = 0; i < np; i++) {
            const eom_preload *p = eom_result_preload(res, i);
            if (p->kind == EOM_PRELOAD_POINT && p->count >= 6) {
                rep_item_name(r, p->name, p->item);
                T(" & ");
                T(rep_type_label(p->type, 0));
                rep_cols_snap(r, p->values, 3, fscale);
                rep_cols_snap(r, p->values + 3, 3, mscale);
                T("\\\\\n");
            } else if (p->kind == EOM_PRELOAD_BEAM && p->count >= 12) {
                for (int e = 0; e < 2; e++) {
                    if (e == 0)
                        rep_item_name(r, p->name, p->item);
                    T(e ? " & beam, end 2" : " & beam, end 1");
                    rep_cols_snap(r, p->values + 6 * e, 3, fscale);
                    rep_cols_snap(r, p->values + 6 * e + 3, 3, mscale);
                    T("\\\\\n");
                }
            }
        }
        rep_table_end(r);
    }
    if (nt) {
        rep_table_begin(r, "@{}l l r l@{}", "Tensions of springs and links",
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
            rep_item_name(r, p->name, p->item);
            T(" & ");
            T(rep_type_label(p->type, twist));
            T(" & ");
            NUM(fabs(p->values[0]) <= 1e-9 * tscale ? 0.0 : p->values[0]);
            T(twist ? " & N\\,m\\\\\n" : " & N\\\\\n");
        }
        rep_table_end(r);
    }
    if (ns) {
        rep_table_begin(r, "@{}l l r r r@{}", "In-plane stresses of triangles (Pa)",
                    "Item & Type & $\\sigma_x$ & $\\sigma_y$ & $\\tau$");
        for (int i = 0; i < np; i++) {
            const eom_preload *p = eom_result_preload(res, i);
            if (p->kind != EOM_PRELOAD_STRESS || p->count < 3)
                continue;
            rep_item_name(r, p->name, p->item);
            T(" & ");
            T(rep_type_label(p->type, 0));
            rep_cols_snap(r, p->values, 3, sscale);
            T("\\\\\n");
        }
        rep_table_end(r);
    }
    int nb = eom_result_dimension(res, EOM_DIM_BODIES);
    if (nb > 0) {
        rep_table_begin(r, "@{}l rrr rrr@{}", "Static deflections of the bodies under the loads",
                    "& \\multicolumn{3}{c}{Mass centre (m)} & \\multicolumn{3}{c}{Rotation (rad)}\\\\\n"
                    "\\cmidrule(lr){2-4}\\cmidrule(l){5-7}\n"
                    "Body & $x$ & $y$ & $z$ & $\\theta_x$ & $\\theta_y$ & $\\theta_z$");
        double ts = 0.0, rs = 0.0;
        for (int b = 0; b < nb; b++) {
            ts = rep_max_abs(eom_result_deflection(res, b), 3, ts);
            rs = rep_max_abs(eom_result_deflection(res, b) + 3, 3, rs);
        }
        for (int b = 0; b < nb; b++) {
            ESC(eom_result_body_name(res, b));
            rep_cols_snap(r, eom_result_deflection(res, b), 3, ts);
            rep_cols_snap(r, eom_result_deflection(res, b) + 3, 3, rs);
            T("\\\\\n");
        }
        rep_table_end(r);
    }
}

static void size_row(rep *r, const char *what, int n)
{
    T(what);
    tb_printf(&r->tex, " & %d\\\\\n", n);
}

void rep_size_table(rep *r, const eom_result *res, const eom_analysis *an)
{
    /* a longtable like the others: a float just before a longtable can
     * overfill the page */
    rep_table_begin(r, "@{}l r@{}", "Size of the equations of motion", "Quantity & Number");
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
    rep_table_end(r);
}
