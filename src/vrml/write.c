/* libeom-vrml: the VRML97 text of a scene at rest and of a mode.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "base/file.h"
#include "base/text.h"
#include "internal.h"

/* ---- Sizes, relative to the diagonal D of the bounding box -------------- */

#define R_SPRING 0.006
#define R_LINK 0.005
#define R_BEAM 0.008
#define R_ACTUATOR 0.0075
#define R_SENSOR 0.0035
#define R_POINT 0.012
#define L_AXIS 0.12
#define R_AXIS 0.0025
#define CONE_H 0.025
#define CONE_R 0.007
#define TYRE_LENGTH 0.06 /* the tyre's contact patch */
#define TYRE_WIDTH 0.035
#define TYRE_THICKNESS 0.006
#define WHEEL_WIDTH 0.2   /* a wheel disc's thickness, of its radius */
#define WHEEL_STRIPE 0.12 /* the stripe across it, of the radius */
#define TEXT_NAME 0.035
#define TEXT_TITLE 0.035
#define MAX_NAMED_BODIES 20

static const double BACKGROUND[3] = {0.96, 0.965, 0.975};

static const double PALETTE[][3] = {
    {0.26, 0.45, 0.78}, {0.85, 0.45, 0.15}, {0.30, 0.65, 0.35}, {0.70, 0.30, 0.60},
    {0.80, 0.70, 0.20}, {0.25, 0.65, 0.70}, {0.60, 0.40, 0.30}, {0.55, 0.55, 0.60},
};

/* ---- The animation of one mode ------------------------------------------ */

typedef struct vr_anim {
    int K;
    double *mot; /* (K + 1) x nb x 6: displacement, rotation vector */
    double s;    /* the scale applied to the mode shape */
    int index;   /* 0-based mode index */
    double re, im, fn, zeta;
} vr_anim;

static const double *motion(const vr_anim *a, int nb, int k, int b)
{
    return a->mot + ((size_t)k * (size_t)nb + (size_t)b) * 6;
}

/* Where point p, fixed to body b (or ground), is at key k. */
static void moved(const vr_scene *sc, const vr_anim *a, int k, int b, const double p[3],
                  double out[3])
{
    if (!a || b == VR_GROUND) {
        memcpy(out, p, 3 * sizeof *out);
        return;
    }
    const double *m = motion(a, sc->nb, k, b), *c = sc->bodies[b].c;
    double R[9], r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    vr_rotvec_matrix(m + 3, R);
    for (int i = 0; i < 3; i++)
        out[i] = c[i] + m[i] + R[3 * i] * r[0] + R[3 * i + 1] * r[1] + R[3 * i + 2] * r[2];
}

/* ---- Writer state ------------------------------------------------------- */

enum {
    N_CYL,
    N_SPH,
    N_CONE,
    N_A_CONN,                       /* + VR_CONN_KINDS */
    N_A_POINT = N_A_CONN + VR_CONN_KINDS, /* + POINT_STYLES */
    N_A_AXIS = N_A_POINT + 4,
    N_A_STRIPE,
    N_A_TEXT,
    N_F_NAME,
    N_COUNT
};

typedef struct vr_ctx {
    vr_out out;
    const vr_scene *sc;
    const vr_anim *an;
    char defined[N_COUNT];
} vr_ctx;

static const double CONN_COLOUR[VR_CONN_KINDS][3] = {
    {0.15, 0.60, 0.20}, /* spring */
    {0.30, 0.30, 0.33}, /* link */
    {0.90, 0.55, 0.10}, /* beam */
    {0.85, 0.15, 0.15}, /* actuator */
    {0.15, 0.35, 0.90}, /* sensor */
};
static const double CONN_RADIUS[VR_CONN_KINDS] = {R_SPRING, R_LINK, R_BEAM, R_ACTUATOR,
                                                  R_SENSOR};
static const char *const CONN_NAME[VR_CONN_KINDS] = {"spring", "link", "beam", "actuator",
                                                     "sensor"};
/* How each point item type looks (a new point type is drawn as the
 * first). */
typedef struct point_style {
    int type;
    const char *comment, *look;
    double colour[3];
} point_style;
#define POINT_STYLES 4
static const point_style POINT_STYLE[POINT_STYLES] = {
    {EOM_ITEM_RIGID_POINT, "rigid_point", "RigidPointLook", {0.95, 0.80, 0.10}},
    {EOM_ITEM_FLEX_POINT, "flex_point", "FlexPointLook", {0.20, 0.75, 0.30}},
    {EOM_ITEM_NH_POINT, "nh_point", "NhPointLook", {0.80, 0.20, 0.70}},
    {EOM_ITEM_TYRE, "tyre", "TyreLook", {0.13, 0.13, 0.15}}, /* rubber */
};
_Static_assert(N_A_AXIS - N_A_POINT == POINT_STYLES, "a look per point style");

static void P(vr_ctx *c, const char *s)
{
    vr_printf(&c->out, "%s", s);
}

static void num(vr_ctx *c, double x)
{
    vr_num(&c->out, x);
}

static void vec(vr_ctx *c, const double v[3])
{
    vr_vec(&c->out, v);
}

static void rot(vr_ctx *c, const double r[4])
{
    vec(c, r);
    P(c, " ");
    num(c, r[3]);
}

static void material(vr_ctx *c, const double col[3], double transparency, int emissive)
{
    P(c, "Appearance { material Material { diffuseColor ");
    vec(c, col);
    if (emissive) {
        P(c, " emissiveColor ");
        vec(c, col);
    } else {
        P(c, " specularColor 0.35 0.35 0.35 shininess 0.25");
    }
    if (transparency > 0) {
        P(c, " transparency ");
        num(c, transparency);
    }
    P(c, " } }");
}

/* "USE name" after the first time, "DEF name <node>" the first time. */
static int use(vr_ctx *c, int id, const char *name)
{
    if (c->defined[id]) {
        vr_printf(&c->out, "USE %s", name);
        return 1;
    }
    c->defined[id] = 1;
    vr_printf(&c->out, "DEF %s ", name);
    return 0;
}

static void unit_cylinder(vr_ctx *c)
{
    if (!use(c, N_CYL, "UnitCylinder"))
        P(c, "Cylinder { radius 1 height 1 }");
}

static void unit_sphere(vr_ctx *c)
{
    if (!use(c, N_SPH, "UnitSphere"))
        P(c, "Sphere { radius 1 }");
}

static void unit_cone(vr_ctx *c)
{
    if (!use(c, N_CONE, "UnitCone"))
        P(c, "Cone { bottomRadius 1 height 1 }");
}

static void text_appearance(vr_ctx *c)
{
    static const double ink[3] = {0.1, 0.1, 0.12};
    if (!use(c, N_A_TEXT, "TextInk"))
        material(c, ink, 0, 1);
}

/* A Billboard Text at p (model frame) facing the viewer. */
static void label(vr_ctx *c, const double p[3], const char *const *lines, int n, double size,
                  int font_id)
{
    P(c, "Transform { translation ");
    vec(c, p);
    P(c, " children Billboard { axisOfRotation 0 0 0 children Shape {\n  appearance ");
    text_appearance(c);
    P(c, "\n  geometry Text { string [");
    for (int i = 0; i < n; i++) {
        P(c, " ");
        vr_string(&c->out, lines[i]);
    }
    P(c, " ] fontStyle ");
    if (font_id < 0 || !use(c, font_id, "NameFont")) {
        P(c, "FontStyle { family \"SANS\" size ");
        num(c, size);
        P(c, " justify [ \"MIDDLE\" \"MIDDLE\" ] }");
    }
    P(c, " } } } }\n");
}

/* ---- Scene parts -------------------------------------------------------- */

/* What a viewpoint must show: spheres, or screen-aligned text boxes
 * (model frame). */
typedef struct vr_fit {
    int n;
    double (*p)[5]; /* centre, half width, half height (across the screen) */
} vr_fit;

/* Camera basis (world frame) of azimuth az and elevation el: the rotation
 * Ry(az) Rx(-el), whose columns are the camera's right, up and back. */
static void camera(double az, double el, double R[9])
{
    double ca = cos(az), sa = sin(az), ce = cos(el), se = sin(el);
    double Ry[9] = {ca, 0, sa, 0, 1, 0, -sa, 0, ca};
    double Rx[9] = {1, 0, 0, 0, ce, se, 0, -se, ce};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = Ry[3 * i] * Rx[j] + Ry[3 * i + 1] * Rx[3 + j] + Ry[3 * i + 2] * Rx[6 + j];
}

/* A viewpoint looking at the middle of what must be shown, from as close
 * as lets all of it into the field of view (0.785398 rad across the
 * smaller side of the window, taken as 4:3 landscape, 8 % margin). */
static void viewpoint(vr_ctx *c, const char *desc, double az, double el, const vr_fit *fit)
{
    const vr_scene *sc = c->sc;
    double R[9], aa[4];
    camera(az, el, R);
    double xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY;
    for (int i = 0; i < fit->n; i++) {
        double w[3], x = 0, y = 0;
        for (int k = 0; k < 3; k++)
            w[k] = vr_dot(sc->W + 3 * k, fit->p[i]);
        for (int k = 0; k < 3; k++)
            x += R[3 * k] * w[k], y += R[3 * k + 1] * w[k];
        xl = fmin(xl, x - fit->p[i][3]), xh = fmax(xh, x + fit->p[i][3]);
        yl = fmin(yl, y - fit->p[i][4]), yh = fmax(yh, y + fit->p[i][4]);
    }
    double xm = 0.5 * (xl + xh), ym = 0.5 * (yl + yh), zm = 0;
    double t = 0.92 * tan(0.5 * 0.785398), dist = 0;
    for (int i = 0; i < fit->n; i++) {
        double w[3], x = 0, y = 0, z = 0;
        for (int k = 0; k < 3; k++)
            w[k] = vr_dot(sc->W + 3 * k, fit->p[i]);
        for (int k = 0; k < 3; k++)
            x += R[3 * k] * w[k], y += R[3 * k + 1] * w[k], z += R[3 * k + 2] * w[k];
        (void)x, (void)y;
        zm += z / fit->n;
    }
    for (int i = 0; i < fit->n; i++) {
        double w[3], x = 0, y = 0, z = 0, rx = fit->p[i][3], ry = fit->p[i][4];
        for (int k = 0; k < 3; k++)
            w[k] = vr_dot(sc->W + 3 * k, fit->p[i]);
        for (int k = 0; k < 3; k++)
            x += R[3 * k] * w[k], y += R[3 * k + 1] * w[k], z += R[3 * k + 2] * w[k];
        x -= xm, y -= ym, z -= zm;
        double rz = fmax(rx, ry);
        double need = fmax(z + rz + (fabs(x) + rx) / (t * 4.0 / 3.0), z + rz + (fabs(y) + ry) / t);
        dist = fmax(dist, need);
    }
    if (!(dist > 0))
        dist = sc->diag;
    double eye[3];
    for (int k = 0; k < 3; k++)
        eye[k] = xm * R[3 * k] + ym * R[3 * k + 1] + (zm + dist) * R[3 * k + 2];
    vr_matrix_axis_angle(R, aa);
    /* DEF names the viewpoint for browsers that select one by name
     * (view3dscene --viewpoint Front); desc is one word */
    vr_printf(&c->out, "DEF %s Viewpoint { description ", desc);
    vr_string(&c->out, desc);
    P(c, " position ");
    vec(c, eye);
    P(c, " orientation ");
    rot(c, aa);
    P(c, " fieldOfView 0.785398 }\n");
}

/* The overview's azimuth and elevation: a three-quarter view, from higher
 * up for a flat system (a membrane, a planar mechanism lying down). */
static void overview_angles(const vr_scene *sc, double *az, double *el)
{
    double hmin = INFINITY, hmax = -INFINITY, wmax = 0;
    for (int k = 0; k < 8; k++) {
        double p[3] = {(k & 1) ? sc->hi[0] : sc->lo[0], (k & 2) ? sc->hi[1] : sc->lo[1],
                       (k & 4) ? sc->hi[2] : sc->lo[2]};
        double h = vr_dot(p, sc->up);
        hmin = h < hmin ? h : hmin;
        hmax = h > hmax ? h : hmax;
        for (int m = 0; m < 8; m++) {
            double q[3] = {(m & 1) ? sc->hi[0] : sc->lo[0], (m & 2) ? sc->hi[1] : sc->lo[1],
                           (m & 4) ? sc->hi[2] : sc->lo[2]};
            double d[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
            double dh = vr_dot(d, sc->up);
            double w = sqrt(fmax(0, vr_dot(d, d) - dh * dh));
            wmax = w > wmax ? w : wmax;
        }
    }
    double flat = wmax > 0 ? (hmax - hmin) / wmax : 1;
    *az = 0.6;
    *el = flat < 0.2 ? 0.35 + 0.6 * (1 - flat / 0.2) : 0.35;
}

static void header(vr_ctx *c, const char *title, const char *const *info, int ninfo,
                   const vr_fit *fit)
{
    const vr_scene *sc = c->sc;
    double D = sc->diag;
    P(c, "#VRML V2.0 utf8\n# Written by libeom-vrml " EOM_VERSION_STRING
         ".  Units: metres and seconds.\n\nWorldInfo {\n  title ");
    vr_string(&c->out, title);
    P(c, "\n  info [");
    for (int i = 0; i < ninfo; i++) {
        P(c, "\n    ");
        vr_string(&c->out, info[i]);
    }
    P(c, " ]\n}\nNavigationInfo { type [ \"EXAMINE\" \"ANY\" ] headlight TRUE speed ");
    num(c, 0.5 * D);
    P(c, " avatarSize [ ");
    num(c, 0.01 * D);
    P(c, " ");
    num(c, 0.016 * D);
    P(c, " ");
    num(c, 0.0075 * D);
    P(c, " ] }\nBackground { skyColor [ ");
    vec(c, BACKGROUND);
    P(c, " ] }\n");
    double az, el;
    overview_angles(sc, &az, &el);
    viewpoint(c, "Overview", az, el, fit);
    if (sc->o.flags & EOM_VRML_VIEWPOINTS) {
        viewpoint(c, "Side", 0, 0, fit);
        viewpoint(c, "Front", 0.5 * VR_PI, 0, fit);
        viewpoint(c, "Top", 0, 0.5 * VR_PI, fit);
    }
}

/* The ends of the ground's lines at a = i sp along `along` (i from i0 to
 * i1), each from b = lo to hi along `across`, on the floor: points n on. */
static void grid_lines(vr_ctx *c, const double along[3], const double across[3], int i0,
                       int i1, double sp, double lo, double hi, int *n)
{
    const vr_scene *sc = c->sc;
    const double *up = sc->W + 3;
    for (int i = i0; i <= i1; i++)
        for (int e = 0; e < 2; e++) {
            double a = i * sp, b = e ? hi : lo, p[3];
            for (int k = 0; k < 3; k++)
                p[k] = a * along[k] + b * across[k] + sc->floor * up[k];
            P(c, *n % 4 ? ", " : "\n    ");
            vec(c, p);
            ++*n;
        }
}

static void grid(vr_ctx *c)
{
    const vr_scene *sc = c->sc;
    const double *e1 = sc->W, *e3 = sc->W + 6;
    double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    for (int k = 0; k < 8; k++) {
        double p[3] = {(k & 1) ? sc->hi[0] : sc->lo[0], (k & 2) ? sc->hi[1] : sc->lo[1],
                       (k & 4) ? sc->hi[2] : sc->lo[2]};
        double u = vr_dot(p, e1), v = vr_dot(p, e3);
        umin = fmin(umin, u), umax = fmax(umax, u);
        vmin = fmin(vmin, v), vmax = fmax(vmax, v);
    }
    /* Square around the system, a fifth of its size beyond it. */
    double half = 0.5 * fmax(umax - umin, vmax - vmin) + 0.2 * sc->diag;
    double um = 0.5 * (umin + umax), vm = 0.5 * (vmin + vmax);
    umin = um - half, umax = um + half, vmin = vm - half, vmax = vm + half;
    double span = fmax(umax - umin, vmax - vmin);
    /* A round spacing giving about 12 lines across. */
    double raw = span / 12, p10 = pow(10, floor(log10(raw))), sp = p10;
    if (raw > 5 * p10)
        sp = 10 * p10;
    else if (raw > 2 * p10)
        sp = 5 * p10;
    else if (raw > p10)
        sp = 2 * p10;
    int i0 = (int)ceil(umin / sp), i1 = (int)floor(umax / sp);
    int j0 = (int)ceil(vmin / sp), j1 = (int)floor(vmax / sp);
    umin = i0 * sp, umax = i1 * sp, vmin = j0 * sp, vmax = j1 * sp;
    P(c, "# The ground: a grid of ");
    num(c, sp);
    P(c, " m squares.\nShape {\n  appearance ");
    static const double grey[3] = {0.62, 0.64, 0.68};
    material(c, grey, 0, 1);
    P(c, "\n  geometry IndexedLineSet { coord Coordinate { point [");
    int n = 0;
    grid_lines(c, e1, e3, i0, i1, sp, vmin, vmax, &n);
    grid_lines(c, e3, e1, j0, j1, sp, umin, umax, &n);
    P(c, " ] }\n    coordIndex [");
    for (int i = 0; i < n; i += 2)
        vr_printf(&c->out, "%s%d %d -1", i % 16 ? " " : "\n     ", i, i + 1);
    P(c, " ]\n  }\n}\n");
}

static void axes(vr_ctx *c)
{
    const vr_scene *sc = c->sc;
    double D = sc->diag;
    if (vr_norm(sc->centre) > D)
        return; /* the origin is far from the system */
    static const double col[3][3] = {{0.8, 0.1, 0.1}, {0.1, 0.6, 0.1}, {0.1, 0.2, 0.85}};
    static const char *const nm[3] = {"x", "y", "z"};
    double len = 0.1 * D, y[3] = {0, 1, 0};
    P(c, "# The model's axes at its origin.\n");
    for (int a = 0; a < 3; a++) {
        double dir[3] = {0, 0, 0}, aa[4], mid[3] = {0, 0, 0}, tip[3] = {0, 0, 0};
        dir[a] = 1;
        mid[a] = 0.5 * len;
        tip[a] = len + 0.5 * CONE_H * D;
        vr_align(y, dir, aa);
        P(c, "Transform { translation ");
        vec(c, mid);
        P(c, " rotation ");
        rot(c, aa);
        P(c, " children [\n  Transform { scale ");
        double s1[3] = {R_AXIS * D, len, R_AXIS * D};
        vec(c, s1);
        P(c, " children Shape { appearance ");
        material(c, col[a], 0, 0);
        P(c, " geometry ");
        unit_cylinder(c);
        P(c, " } }\n  Transform { translation 0 ");
        num(c, 0.5 * len + 0.5 * CONE_H * D);
        P(c, " 0 scale ");
        double s2[3] = {CONE_R * D, CONE_H * D, CONE_R * D};
        vec(c, s2);
        P(c, " children Shape { appearance ");
        material(c, col[a], 0, 0);
        P(c, " geometry ");
        unit_cone(c);
        P(c, " } }\n] }\n");
        tip[a] += 0.04 * D;
        const char *line[1] = {nm[a]};
        label(c, tip, line, 1, TEXT_NAME * D, N_F_NAME);
    }
}

static const point_style *style_of(int type)
{
    for (int t = 0; t < POINT_STYLES; t++)
        if (POINT_STYLE[t].type == type)
            return &POINT_STYLE[t];
    return &POINT_STYLE[0];
}

/* The appearance of a point style, defined once per file. */
static void point_look(vr_ctx *c, const point_style *st)
{
    if (!use(c, N_A_POINT + (int)(st - POINT_STYLE), st->look))
        material(c, st->colour, 0, 0);
}

/* The rotation (axis, angle) whose matrix has the columns x, y, z. */
static void frame_rotation(const double x[3], const double y[3], const double z[3], double aa[4])
{
    double R[9];
    for (int i = 0; i < 3; i++)
        R[3 * i] = x[i], R[3 * i + 1] = y[i], R[3 * i + 2] = z[i];
    vr_matrix_axis_angle(R, aa);
}

/* A tyre's contact patch: a flat box at the contact point, its width along
 * the tyre's axis (the lateral force), its length along the rolling
 * direction, thin along the normal (up made normal to the axis). */
static void tyre_patch(vr_ctx *c, const vr_point *p)
{
    const vr_scene *sc = c->sc;
    double D = sc->diag, n[3], l[3], aa[4];
    double u = vr_dot(sc->up, p->axis);
    for (int j = 0; j < 3; j++)
        n[j] = sc->up[j] - u * p->axis[j];
    if (!(vr_norm(n) > 1e-6)) /* the axis is vertical: any normal */
        memcpy(n, sc->W, sizeof n);
    double nn = vr_norm(n);
    for (int j = 0; j < 3; j++)
        n[j] /= nn;
    vr_cross(n, p->axis, l);
    frame_rotation(l, n, p->axis, aa);
    P(c, "  Transform { rotation ");
    rot(c, aa);
    P(c, " children Shape { appearance ");
    point_look(c, style_of(p->type));
    P(c, " geometry Box { size ");
    double size[3] = {TYRE_LENGTH * D, TYRE_THICKNESS * D, TYRE_WIDTH * D};
    vec(c, size);
    P(c, " } } }\n");
}

static void point_marker(vr_ctx *c, const vr_point *p)
{
    double D = c->sc->diag;
    const point_style *st = style_of(p->type);
    P(c, "  Transform { scale ");
    double s[3] = {R_POINT * D, R_POINT * D, R_POINT * D};
    vec(c, s);
    P(c, " children Shape { appearance ");
    point_look(c, st);
    P(c, " geometry ");
    unit_sphere(c);
    P(c, " } }\n");
}

static void point_axis(vr_ctx *c, const vr_point *p)
{
    double D = c->sc->diag, y[3] = {0, 1, 0}, aa[4];
    static const double ink[3] = {0.25, 0.25, 0.28};
    vr_align(y, p->axis, aa);
    P(c, "  Transform { rotation ");
    rot(c, aa);
    P(c, " children [\n    Transform { scale ");
    double s1[3] = {R_AXIS * D, L_AXIS * D, R_AXIS * D};
    vec(c, s1);
    P(c, " children Shape { appearance ");
    if (!use(c, N_A_AXIS, "AxisLook"))
        material(c, ink, 0, 0);
    P(c, " geometry ");
    unit_cylinder(c);
    P(c, " } }\n    Transform { translation 0 ");
    num(c, 0.5 * (L_AXIS + CONE_H) * D);
    P(c, " 0 scale ");
    double s2[3] = {CONE_R * D, CONE_H * D, CONE_R * D};
    vec(c, s2);
    P(c, " children Shape { appearance USE AxisLook geometry ");
    unit_cone(c);
    P(c, " } }\n  ] }\n");
}

/* A point item: a small sphere (a tyre: its contact patch) with its axis
 * as an arrow. */
static void point_item(vr_ctx *c, const vr_point *p)
{
    vr_printf(&c->out, "# %s ", style_of(p->type)->comment);
    vr_string(&c->out, p->name ? p->name : "");
    P(c, "\nTransform { translation ");
    vec(c, p->p);
    P(c, " children [\n");
    if (p->type == EOM_ITEM_TYRE && p->has_axis)
        tyre_patch(c, p);
    else
        point_marker(c, p);
    if (p->has_axis)
        point_axis(c, p);
    P(c, "] }\n");
}

/* A wheel: a disc of its radius about its axle (the Cylinder's axis),
 * with a stripe across it so that its turning shows. */
static void wheel_disc(vr_ctx *c, const vr_body *b, const double colour[3])
{
    static const double stripe[3] = {0.97, 0.97, 0.95};
    double y[3] = {0, 1, 0}, aa[4], R = b->radius;
    vr_align(y, b->wheel_axis, aa);
    P(c, "# wheel: radius ");
    num(c, R);
    P(c, ", axle ");
    vec(c, b->wheel_axis);
    P(c, "\nTransform { translation ");
    vec(c, b->c);
    P(c, " rotation ");
    rot(c, aa);
    P(c, " children [\n  Shape { appearance ");
    material(c, colour, 0.25, 0);
    P(c, " geometry Cylinder { radius ");
    num(c, R);
    P(c, " height ");
    num(c, WHEEL_WIDTH * R);
    P(c, " } }\n  Shape { appearance ");
    if (!use(c, N_A_STRIPE, "StripeLook"))
        material(c, stripe, 0, 0);
    /* through the axle, out of both faces, its corners inside the rim */
    P(c, " geometry Box { size ");
    double size[3] = {1.96 * R, 1.1 * WHEEL_WIDTH * R, WHEEL_STRIPE * R};
    vec(c, size);
    P(c, " } }\n] }\n");
}

static void body(vr_ctx *c, int i)
{
    const vr_scene *sc = c->sc;
    const vr_body *b = &sc->bodies[i];
    double D = sc->diag, aa[4];
    vr_printf(&c->out, "\n# body %d: ", i + 1);
    vr_string(&c->out, b->name);
    vr_printf(&c->out, "\nDEF B%d Transform { center ", i + 1);
    vec(c, b->c);
    P(c, " children [\n");
    const double *colour = PALETTE[i % (int)(sizeof PALETTE / sizeof PALETTE[0])];
    if (b->wheel) {
        wheel_disc(c, b, colour);
    } else {
        P(c, "Transform { translation ");
        vec(c, b->c);
        vr_matrix_axis_angle(b->axes, aa);
        /* axes is column-major in the sense "column j = axis j", which is
         * the row-major rotation matrix taking local axes to the model
         * frame. */
        P(c, " rotation ");
        rot(c, aa);
        P(c, " scale ");
        vec(c, b->semi);
        P(c, " children Shape { appearance ");
        material(c, colour, 0.25, 0);
        P(c, " geometry ");
        unit_sphere(c);
        P(c, " } }\n");
    }
    for (int k = 0; k < sc->np; k++)
        if (sc->points[k].body == i)
            point_item(c, &sc->points[k]);
    if ((sc->o.flags & EOM_VRML_NAMES) && sc->nb <= MAX_NAMED_BODIES) {
        double p[3];
        for (int k = 0; k < 3; k++)
            p[k] = b->c[k] + (b->radius + 0.6 * TEXT_NAME * D) * sc->up[k];
        const char *line[1] = {b->name};
        label(c, p, line, 1, TEXT_NAME * D, N_F_NAME);
    }
    P(c, "] }\n");
}

/* Midpoint, unit direction and length of connector q at key k. */
static void conn_at(const vr_ctx *c, const vr_conn *q, int k, double mid[3], double dir[3],
                    double *len)
{
    double a[3], b[3];
    moved(c->sc, c->an, k, q->b1, q->p1, a);
    moved(c->sc, c->an, k, q->b2, q->p2, b);
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    *len = vr_norm(d);
    for (int j = 0; j < 3; j++) {
        mid[j] = 0.5 * (a[j] + b[j]);
        dir[j] = *len > 0 ? d[j] / *len : (j == 1);
    }
}

static void connector(vr_ctx *c, int i)
{
    const vr_scene *sc = c->sc;
    const vr_conn *q = &sc->conns[i];
    static const char *const look[VR_CONN_KINDS] = {"SpringLook", "LinkLook", "BeamLook",
                                                    "ActuatorLook", "SensorLook"};
    double mid[3], dir[3], len, y[3] = {0, 1, 0}, aa[4];
    conn_at(c, q, 0, mid, dir, &len);
    if (c->an) /* the rest state, not key 0, sets the fixed orientation */
        conn_at(&(vr_ctx){.sc = sc, .an = NULL}, q, 0, mid, dir, &len);
    double r = CONN_RADIUS[q->kind] * sc->diag;
    vr_printf(&c->out, "# %s%s ", CONN_NAME[q->kind], q->twist ? " (twist)" : "");
    vr_string(&c->out, q->name ? q->name : "");
    vr_printf(&c->out, "\nDEF C%d Transform { translation ", i + 1);
    vec(c, mid);
    vr_align(y, dir, aa);
    P(c, " children Transform { rotation ");
    rot(c, aa);
    vr_printf(&c->out, " children DEF C%d_len Transform { scale ", i + 1);
    double s[3] = {r, len, r};
    vec(c, s);
    P(c, " children Shape { appearance ");
    if (!use(c, N_A_CONN + (int)q->kind, look[q->kind]))
        material(c, CONN_COLOUR[q->kind], q->kind == VR_SENSOR ? 0.3 : 0, 0);
    P(c, " geometry ");
    unit_cylinder(c);
    P(c, " } } } }\n");
}

static void triangles(vr_ctx *c)
{
    const vr_scene *sc = c->sc;
    if (sc->nt == 0)
        return;
    static const double face[3] = {0.55, 0.70, 0.88}, edge[3] = {0.12, 0.2, 0.35};
    vr_printf(&c->out, "# %d triangles\nShape {\n  appearance ", sc->nt);
    material(c, face, 0.15, 0);
    P(c, "\n  geometry IndexedFaceSet { solid FALSE creaseAngle 0\n    coord DEF TriCorners "
         "Coordinate { point [");
    for (int t = 0; t < sc->nt; t++)
        for (int k = 0; k < 3; k++) {
            P(c, (3 * t + k) % 4 ? ", " : "\n      ");
            vec(c, sc->tris[t].p[k]);
        }
    P(c, " ] }\n    coordIndex [");
    for (int t = 0; t < sc->nt; t++)
        vr_printf(&c->out, "%s%d %d %d -1", t % 8 ? " " : "\n      ", 3 * t, 3 * t + 1,
                  3 * t + 2);
    P(c, " ]\n  }\n}\nShape {\n  appearance ");
    material(c, edge, 0, 1);
    P(c, "\n  geometry IndexedLineSet { coord USE TriCorners coordIndex [");
    for (int t = 0; t < sc->nt; t++)
        vr_printf(&c->out, "%s%d %d %d %d -1", t % 8 ? " " : "\n      ", 3 * t, 3 * t + 1,
                  3 * t + 2, 3 * t);
    P(c, " ]\n  }\n}\n");
}

/* ---- Interpolators ------------------------------------------------------ */

static void keys(vr_ctx *c)
{
    int K = c->an->K;
    P(c, "  key [");
    for (int k = 0; k <= K; k++) {
        P(c, k % 12 ? " " : "\n    ");
        num(c, (double)k / K);
    }
    P(c, " ]\n");
}

static void interpolators(vr_ctx *c)
{
    const vr_scene *sc = c->sc;
    const vr_anim *a = c->an;
    int K = a->K;
    P(c, "\n# The animation: body b's mass centre moves by B<b>_move (displacements "
         "from rest)\n# and the body turns about it by B<b>_turn (axis and angle of the "
         "rotation vector).\nDEF Clock TimeSensor { cycleInterval ");
    num(c, sc->o.period);
    P(c, " loop TRUE }\n");
    for (int b = 0; b < sc->nb; b++) {
        vr_printf(&c->out, "DEF B%d_move PositionInterpolator {\n", b + 1);
        keys(c);
        P(c, "  keyValue [");
        for (int k = 0; k <= K; k++) {
            P(c, k % 4 ? ", " : "\n    ");
            vec(c, motion(a, sc->nb, k, b));
        }
        vr_printf(&c->out, " ]\n}\nDEF B%d_turn OrientationInterpolator {\n", b + 1);
        keys(c);
        P(c, "  keyValue [");
        for (int k = 0; k <= K; k++) {
            const double *r = motion(a, sc->nb, k, b) + 3;
            double th = vr_norm(r), aa[4] = {0, 0, 1, 0};
            if (th > 0)
                aa[0] = r[0] / th, aa[1] = r[1] / th, aa[2] = r[2] / th, aa[3] = th;
            P(c, k % 4 ? ", " : "\n    ");
            rot(c, aa);
        }
        P(c, " ]\n}\n");
        vr_printf(&c->out,
                  "ROUTE Clock.fraction_changed TO B%d_move.set_fraction\n"
                  "ROUTE Clock.fraction_changed TO B%d_turn.set_fraction\n"
                  "ROUTE B%d_move.value_changed TO B%d.set_translation\n"
                  "ROUTE B%d_turn.value_changed TO B%d.set_rotation\n",
                  b + 1, b + 1, b + 1, b + 1, b + 1, b + 1);
    }
    vr_ctx rest = {.sc = sc, .an = NULL};
    for (int i = 0; i < sc->nc; i++) {
        const vr_conn *q = &sc->conns[i];
        if (q->b1 == VR_GROUND && q->b2 == VR_GROUND)
            continue;
        double mid0[3], dir0[3], len0, r = CONN_RADIUS[q->kind] * sc->diag;
        conn_at(&rest, q, 0, mid0, dir0, &len0);
        vr_printf(&c->out, "DEF C%d_move PositionInterpolator {\n", i + 1);
        keys(c);
        P(c, "  keyValue [");
        for (int k = 0; k <= K; k++) {
            double mid[3], dir[3], len;
            conn_at(c, q, k, mid, dir, &len);
            P(c, k % 4 ? ", " : "\n    ");
            vec(c, mid);
        }
        vr_printf(&c->out, " ]\n}\nDEF C%d_turn OrientationInterpolator {\n", i + 1);
        keys(c);
        P(c, "  keyValue [");
        for (int k = 0; k <= K; k++) {
            double mid[3], dir[3], len, aa[4];
            conn_at(c, q, k, mid, dir, &len);
            vr_align(dir0, dir, aa); /* small: from the rest direction */
            P(c, k % 4 ? ", " : "\n    ");
            rot(c, aa);
        }
        vr_printf(&c->out, " ]\n}\nDEF C%d_stretch PositionInterpolator {\n", i + 1);
        keys(c);
        P(c, "  keyValue [");
        for (int k = 0; k <= K; k++) {
            double mid[3], dir[3], len;
            conn_at(c, q, k, mid, dir, &len);
            double s[3] = {r, len, r};
            P(c, k % 4 ? ", " : "\n    ");
            vec(c, s);
        }
        P(c, " ]\n}\n");
        vr_printf(&c->out,
                  "ROUTE Clock.fraction_changed TO C%d_move.set_fraction\n"
                  "ROUTE Clock.fraction_changed TO C%d_turn.set_fraction\n"
                  "ROUTE Clock.fraction_changed TO C%d_stretch.set_fraction\n"
                  "ROUTE C%d_move.value_changed TO C%d.set_translation\n"
                  "ROUTE C%d_turn.value_changed TO C%d.set_rotation\n"
                  "ROUTE C%d_stretch.value_changed TO C%d_len.set_scale\n",
                  i + 1, i + 1, i + 1, i + 1, i + 1, i + 1, i + 1, i + 1, i + 1);
    }
    if (sc->nt > 0) {
        P(c, "DEF TriMove CoordinateInterpolator {\n");
        keys(c);
        P(c, "  keyValue [");
        int n = 0;
        for (int k = 0; k <= K; k++)
            for (int t = 0; t < sc->nt; t++)
                for (int j = 0; j < 3; j++) {
                    double p[3];
                    moved(sc, a, k, sc->tris[t].b[j], sc->tris[t].p[j], p);
                    P(c, n++ % 4 ? ", " : "\n    ");
                    vec(c, p);
                }
        P(c, " ]\n}\nROUTE Clock.fraction_changed TO TriMove.set_fraction\n"
             "ROUTE TriMove.value_changed TO TriCorners.set_point\n");
    }
}

/* ---- The scale of a mode ------------------------------------------------ */

/* The motion at key k is s (Re v cr + Im v ci): Re(v e^(i phi)) for an
 * oscillatory mode, Re(v) sin(phi / 2) for a real one, phi = 2 pi k / K. */
static void key_phase(int osc, int k, int K, double *cr, double *ci)
{
    double phi = 2 * VR_PI * k / K;
    *cr = osc ? cos(phi) : sin(0.5 * phi);
    *ci = osc ? -sin(phi) : 0;
}

/* The largest length over the keys of the motion of the complex vector
 * (wr, wi): what the browser shows, as it interpolates between keys. */
static double key_peak(int osc, int K, const double wr[3], const double wi[3])
{
    double peak = 0;
    for (int k = 0; k <= K; k++) {
        double cr, ci, d[3];
        key_phase(osc, k, K, &cr, &ci);
        for (int j = 0; j < 3; j++)
            d[j] = wr[j] * cr + wi[j] * ci;
        peak = fmax(peak, vr_norm(d));
    }
    return peak;
}

/* Part `part` (0 translation, 3 rotation) of body b in the mode shape v:
 * real and imaginary 3-vectors. */
static void shape_part(const double *v, int b, int part, double re[3], double im[3])
{
    for (int j = 0; j < 3; j++) {
        re[j] = v[2 * (6 * b + part + j)];
        im[j] = v[2 * (6 * b + part + j) + 1];
    }
}

/* The scales of mode shape v (docs/vrml.md, "The law"): s for every
 * translation, so that the largest displacement over the keys of a body
 * point (a mass centre, or an anchor moved by t + theta x r) is amplitude
 * times D, and rot[b] for body b's rotation: s, or less where s would
 * turn the body by more than max_rotation.  Returns how many bodies are
 * capped so. */
static int mode_scales(const vr_scene *sc, const double *v, int osc, int K, double *s_out,
                       double *rot)
{
    double peak = 0, turn = 0, tr[3], ti[3], qr[3], qi[3];
    for (int b = 0; b < sc->nb; b++) {
        shape_part(v, b, 0, tr, ti);
        shape_part(v, b, 3, qr, qi);
        peak = fmax(peak, key_peak(osc, K, tr, ti));
        rot[b] = key_peak(osc, K, qr, qi); /* the body's turn, for now */
        turn = fmax(turn, rot[b]);
    }
    for (int i = 0; i < sc->na; i++) {
        const vr_anchor *an = &sc->anchors[i];
        double dr[3], di[3];
        shape_part(v, an->body, 0, tr, ti);
        shape_part(v, an->body, 3, qr, qi);
        vr_cross(qr, an->r, dr);
        vr_cross(qi, an->r, di);
        for (int j = 0; j < 3; j++)
            dr[j] += tr[j], di[j] += ti[j];
        peak = fmax(peak, key_peak(osc, K, dr, di));
    }
    /* Translations a billion times smaller than the turns across the
     * system are round-off: a pure rotation is scaled by its turn. */
    if (peak <= 1e-9 * turn * sc->diag)
        peak = 0;
    double s = peak > 0 ? sc->o.amplitude * sc->diag / peak
                        : turn > 0 ? sc->o.max_rotation / turn : 0;
    int capped = 0;
    for (int b = 0; b < sc->nb; b++) {
        double t = rot[b];
        rot[b] = s;
        if (t * s > sc->o.max_rotation) {
            rot[b] = sc->o.max_rotation / t;
            capped++;
        }
    }
    *s_out = s;
    return capped;
}

/* ---- Whole files -------------------------------------------------------- */

/* The output file: written under a temporary name and renamed when
 * complete (base/file.h), except an existing device or FIFO named by its
 * own path (/dev/full, not the link /dev/stdout), which cannot be replaced
 * and is written in place.  A symbolic link is refused as base/file.h
 * refuses it (ELOOP), whatever it points to. */
typedef struct vr_file {
    eomb_afile af;
    FILE *direct;
} vr_file;

static int vr_file_open(vr_file *f, const char *path)
{
    struct stat sb;
    memset(f, 0, sizeof *f);
    if (lstat(path, &sb) == 0 && !S_ISREG(sb.st_mode) && !S_ISLNK(sb.st_mode) &&
        !S_ISDIR(sb.st_mode)) {
        /* O_NOFOLLOW: a link put there since the lstat is refused too */
        int fd = open(path, O_WRONLY | O_TRUNC | O_NOFOLLOW | O_CLOEXEC);
        f->direct = fd >= 0 ? fdopen(fd, "w") : NULL;
        if (!f->direct && fd >= 0)
            close(fd);
        return f->direct ? 0 : errno;
    }
    return eomb_afile_open(&f->af, path); /* ELOOP, EISDIR for a link, folder */
}

static FILE *vr_file_stream(const vr_file *f)
{
    return f->direct ? f->direct : f->af.fp;
}

/* Closes f; returns 0 or the errno value of the first failure (err: a
 * failure already seen while writing), the temporary file then removed. */
static int vr_file_close(vr_file *f, int err)
{
    if (f->direct) {
        errno = 0;
        if ((fflush(f->direct) != 0 || ferror(f->direct)) && !err)
            err = errno ? errno : EIO;
        if (fclose(f->direct) != 0 && !err)
            err = errno ? errno : EIO;
        return err;
    }
    if (err) {
        eomb_afile_abort(&f->af);
        return err;
    }
    return eomb_afile_commit(&f->af);
}

static int fail_io(const vr_scene *sc, const char *path, int err)
{
    char msg[128];
    eomb_file_strerror(err, msg, sizeof msg);
    return vr_fail(&sc->msg, EOM_ERR_IO, "vrml: cannot write '%s': %s", path, msg);
}

static int write_scene(const vr_scene *sc, const vr_anim *an, const char *path,
                       const char *title, const char *const *info, int ninfo,
                       const char *const *banner, int nbanner)
{
    vr_file file;
    int e = vr_file_open(&file, path);
    if (e)
        return e == ENOMEM ? vr_fail(&sc->msg, EOM_ERR_NOMEM, "vrml: out of memory")
                           : fail_io(sc, path, e);
    vr_ctx c;
    memset(&c, 0, sizeof c);
    c.out.f = vr_file_stream(&file);
    c.sc = sc;
    c.an = an;

    double D = sc->diag, bpos[3], amp = an ? sc->o.amplitude * D : 0;
    vr_fit fit;
    fit.n = 0;
    fit.p = malloc((size_t)(sc->nb + 10) * sizeof *fit.p);
    if (!fit.p) {
        vr_file_close(&file, ENOMEM);
        return vr_fail(&sc->msg, EOM_ERR_NOMEM, "vrml: out of memory");
    }
    for (int k = 0; k < 8; k++) {
        double *p = fit.p[fit.n++];
        p[0] = (k & 1) ? sc->hi[0] : sc->lo[0];
        p[1] = (k & 2) ? sc->hi[1] : sc->lo[1];
        p[2] = (k & 4) ? sc->hi[2] : sc->lo[2];
        p[3] = p[4] = 0.02 * D + 0.5 * amp;
    }
    for (int i = 0; i < sc->nb; i++) {
        double *p = fit.p[fit.n++];
        memcpy(p, sc->bodies[i].c, 3 * sizeof *p);
        p[3] = sc->bodies[i].radius + amp;
        p[4] = p[3] + ((sc->o.flags & EOM_VRML_NAMES) ? 1.2 * TEXT_NAME * D : 0);
    }
    if (nbanner) {
        /* Above the system and beyond it, as seen from the overview, so
         * that it stays clear of the bodies from above too. */
        double az, el, R[9], back[3], top = -INFINITY, depth = -INFINITY;
        overview_angles(sc, &az, &el);
        camera(az, el, R);
        for (int k = 0; k < 3; k++) /* the camera's back, horizontal, in the model */
            back[k] = -(sc->W[k] * R[2] + sc->W[6 + k] * R[8]);
        double nb = vr_norm(back);
        for (int k = 0; k < 3; k++)
            back[k] /= nb;
        for (int i = 0; i < fit.n; i++) {
            double d[3] = {fit.p[i][0] - sc->centre[0], fit.p[i][1] - sc->centre[1],
                           fit.p[i][2] - sc->centre[2]};
            top = fmax(top, vr_dot(d, sc->up) + fit.p[i][4]);
            depth = fmax(depth, vr_dot(d, back));
        }
        size_t wmax = 0;
        for (int i = 0; i < nbanner; i++)
            wmax = strlen(banner[i]) > wmax ? strlen(banner[i]) : wmax;
        for (int k = 0; k < 3; k++)
            bpos[k] = sc->centre[k] + (top + 0.5 * nbanner * TEXT_TITLE * D) * sc->up[k] +
                      depth * back[k];
        double *p = fit.p[fit.n++];
        memcpy(p, bpos, sizeof bpos);
        p[3] = 0.27 * TEXT_TITLE * D * (double)wmax;
        p[4] = 0.6 * TEXT_TITLE * D * nbanner;
    }
    if ((sc->o.flags & EOM_VRML_AXES) && vr_norm(sc->centre) <= D) {
        double *p = fit.p[fit.n++];
        p[0] = p[1] = p[2] = 0;
        p[3] = p[4] = 0.15 * D;
    }
    header(&c, title, info, ninfo, &fit);
    free(fit.p);

    double aa[4];
    vr_matrix_axis_angle(sc->W, aa);
    P(&c, "\n# The model frame; this rotation turns its up direction (");
    vec(&c, sc->up);
    P(&c, ") to the viewer's +y.\nTransform { rotation ");
    rot(&c, aa);
    P(&c, " children [\nDirectionalLight { direction ");
    double ld[3];
    for (int k = 0; k < 3; k++)
        ld[k] = -sc->up[k] + 0.3 * sc->W[k] - 0.2 * sc->W[6 + k];
    vec(&c, ld);
    P(&c, " intensity 0.45 }\n");
    if (sc->o.flags & EOM_VRML_GRID)
        grid(&c);
    if (sc->o.flags & EOM_VRML_AXES)
        axes(&c);
    for (int i = 0; i < sc->np; i++)
        if (sc->points[i].body == VR_GROUND)
            point_item(&c, &sc->points[i]);
    for (int i = 0; i < sc->nb; i++)
        body(&c, i);
    P(&c, "\n");
    for (int i = 0; i < sc->nc; i++)
        connector(&c, i);
    triangles(&c);
    if (nbanner)
        label(&c, bpos, banner, nbanner, TEXT_TITLE * D, -1);
    P(&c, "] }\n");
    if (an)
        interpolators(&c);
    e = vr_file_close(&file, c.out.err); /* no half-written scene left behind */
    if (e == ENOMEM)
        return vr_fail(&sc->msg, EOM_ERR_NOMEM, "vrml: out of memory");
    return e ? fail_io(sc, path, e) : EOM_OK;
}

/* The scene of a writer whose options o are read. */
static int begin(const eom_system *sys, const eom_result *res, const char *path,
                 const eom_vrml_options *o, const vr_msg *m, vr_scene *sc)
{
    if (!sys || !res || !path)
        return vr_fail(m, EOM_ERR_ARGUMENT, "vrml: NULL %s",
                       !sys ? "system" : !res ? "result" : "path");
    return vr_scene_build(sys, res, o, m, sc);
}

int eom_vrml_write_system(const eom_system *sys, const eom_result *res, const char *path,
                          const eom_vrml_options *opts, char *errbuf, size_t errsize)
{
    eom_vrml_options o;
    vr_msg msg;
    vr_scene sc;
    int st = vr_options(opts, &o, errbuf, errsize, &msg);
    if (st == EOM_OK)
        st = begin(sys, res, path, &o, &msg, &sc);
    if (st != EOM_OK)
        return st;
    char line[3][200];
    const char *info[3] = {line[0], line[1], line[2]};
    snprintf(line[0], sizeof line[0], "%s at rest, drawn by libeom-vrml.", sc.title);
    snprintf(line[1], sizeof line[1],
             "%d bodies (inertia ellipsoids), %d connectors, %d points, %d triangles.", sc.nb,
             sc.nc, sc.np, sc.nt);
    char u[3][32];
    for (int i = 0; i < 3; i++)
        eomb_fmt_double(u[i], sizeof u[i], sc.up[i], 3);
    snprintf(line[2], sizeof line[2], "Up is the model's (%s, %s, %s).", u[0], u[1], u[2]);
    st = write_scene(&sc, NULL, path, sc.title, info, 3, NULL, 0);
    vr_scene_free(&sc);
    return st;
}

int eom_vrml_mode_is_drawn(const eom_analysis *an, int k)
{
    if (!an || k < 0 || k >= eom_analysis_eigen_count(an))
        return 0;
    const double *ev = eom_analysis_eigenvalues(an);
    if (ev[2 * k + 1] < 0 || k < eom_analysis_structural_zeros(an))
        return 0;
    const double *v = eom_analysis_mode(an, k);
    const eom_ss *ex = eom_analysis_explicit(an);
    int nc = ex ? eom_ss_dimension(ex, EOM_DIM_COORDINATES) : 0;
    if (!v || nc <= 0)
        return 0;
    for (int i = 0; i < 2 * nc; i++)
        if (v[i] != 0)
            return 1;
    return 0;
}

int eom_vrml_write_mode(const eom_system *sys, const eom_result *res, const eom_analysis *an,
                        int k, const char *path, const eom_vrml_options *opts, char *errbuf,
                        size_t errsize)
{
    eom_vrml_options o;
    vr_msg msg;
    vr_scene sc;
    int st = vr_options(opts, &o, errbuf, errsize, &msg);
    if (st != EOM_OK)
        return st;
    if (!an)
        return vr_fail(&msg, EOM_ERR_ARGUMENT, "vrml: NULL analysis");
    if (k < 0 || k >= eom_analysis_eigen_count(an))
        return vr_fail(&msg, EOM_ERR_ARGUMENT, "vrml: mode %d out of range (%d modes)", k,
                       eom_analysis_eigen_count(an));
    const double *v = eom_analysis_mode(an, k);
    if (!v)
        return vr_fail(&msg, EOM_ERR_UNSUPPORTED,
                       "vrml: the analysis has no mode shapes (EOM_ANALYSE_MODES, body motions)");
    st = begin(sys, res, path, &o, &msg, &sc);
    if (st != EOM_OK)
        return st;
    int ncoord = eom_analysis_dimension(an, EOM_DIM_COORDINATES);
    if (ncoord != 6 * sc.nb) {
        /* the message before the scene is freed (it reads sc.nb) */
        st = vr_fail(&msg, EOM_ERR_ARGUMENT,
                     "vrml: the analysis does not belong to the result (%d body coordinates, "
                     "not %d)", ncoord, 6 * sc.nb);
        vr_scene_free(&sc);
        return st;
    }

    vr_anim a;
    memset(&a, 0, sizeof a);
    a.K = o.keys;
    a.index = k;
    a.re = eom_analysis_eigenvalues(an)[2 * k];
    a.im = eom_analysis_eigenvalues(an)[2 * k + 1];
    a.fn = eom_analysis_eigen_property(an, EOM_NATURAL_FREQUENCY_HZ)[k];
    a.zeta = eom_analysis_eigen_property(an, EOM_DAMPING_RATIO)[k];
    a.mot = malloc((size_t)(a.K + 1) * (size_t)sc.nb * 6 * sizeof *a.mot);
    if (!a.mot) {
        vr_scene_free(&sc);
        return vr_fail(&msg, EOM_ERR_NOMEM, "vrml: out of memory");
    }
    double *rot = malloc((size_t)sc.nb * sizeof *rot);
    if (!rot) {
        free(a.mot);
        vr_scene_free(&sc);
        return vr_fail(&msg, EOM_ERR_NOMEM, "vrml: out of memory");
    }
    int osc = a.im != 0;
    double s;
    int capped = mode_scales(&sc, v, osc, a.K, &s, rot);
    a.s = s;
    for (int kk = 0; kk <= a.K; kk++) {
        double cr, ci;
        key_phase(osc, kk, a.K, &cr, &ci);
        for (int b = 0; b < sc.nb; b++) {
            double *m = a.mot + ((size_t)kk * (size_t)sc.nb + (size_t)b) * 6;
            for (int j = 0; j < 6; j++)
                m[j] = (j < 3 ? s : rot[b]) * (v[2 * (6 * b + j)] * cr + v[2 * (6 * b + j) + 1] * ci);
        }
    }
    free(rot);

    /* Round-off dust (a real part of 1e-17 beside an imaginary part of 0.1)
     * is not worth printing. */
    double mag = hypot(a.re, a.im), re = fabs(a.re) <= 1e-10 * mag ? 0 : a.re;
    double zeta = osc && fabs(a.zeta) <= 1e-10 ? 0 : a.zeta;
    char line[5][240], ban[3][200], nb1[32], nb2[32], nb3[32];
    int nban = 3;
    eomb_fmt_double(nb1, sizeof nb1, re, 6);
    eomb_fmt_double(nb2, sizeof nb2, fabs(a.im), 6);
    eomb_fmt_double(nb3, sizeof nb3, o.period, 3);
    if (osc) {
        snprintf(ban[1], sizeof ban[1], "lambda = %s +/- %si 1/s", nb1, nb2);
        snprintf(line[1], sizeof line[1], "Eigenvalue %s", ban[1]);
        eomb_fmt_double(nb1, sizeof nb1, a.fn, 4);
        eomb_fmt_double(nb2, sizeof nb2, zeta, 4);
        snprintf(ban[0], sizeof ban[0], "Mode %d: %s Hz, damping ratio %s", k + 1, nb1, nb2);
        snprintf(line[2], sizeof line[2], "Natural frequency %s Hz, damping ratio %s.", nb1, nb2);
        snprintf(line[3], sizeof line[3],
                 "Oscillatory: one cycle of the mode every %s s whatever its frequency; the "
                 "motion at phase phi is Re(shape e^(i phi)); the decay is not shown.",
                 nb3);
        nban = 2;
    } else {
        snprintf(ban[0], sizeof ban[0], "Mode %d: real root", k + 1);
        snprintf(ban[1], sizeof ban[1], "lambda = %s 1/s", nb1);
        snprintf(line[1], sizeof line[1], "Eigenvalue %s (real)", ban[1]);
        if (re != 0) {
            eomb_fmt_double(nb1, sizeof nb1, 1 / fabs(re), 4);
            snprintf(ban[2], sizeof ban[2], "%s, time constant %s s",
                     re < 0 ? "stable" : "unstable", nb1);
        } else {
            snprintf(ban[2], sizeof ban[2], "zero root: a free or neutral motion");
        }
        snprintf(line[2], sizeof line[2], "%s.", ban[2]);
        snprintf(line[3], sizeof line[3],
                 "Real: the bodies move out along the shape and back once every %s s "
                 "(sin(phi / 2) law).",
                 nb3);
    }
    snprintf(line[0], sizeof line[0], "Mode %d of %.120s, drawn by libeom-vrml.", k + 1,
             sc.title);
    eomb_fmt_double(nb1, sizeof nb1, s, 6);
    eomb_fmt_double(nb2, sizeof nb2, sc.diag, 4);
    eomb_fmt_double(nb3, sizeof nb3, o.max_rotation, 4);
    snprintf(line[4], sizeof line[4],
             "Mode shape (largest entry 1) scaled by %s; system size (box diagonal) %s m; "
             "rotations of %d bodies capped at %s rad.", nb1, nb2, capped, nb3);
    char title[260];
    if (osc) {
        eomb_fmt_double(nb1, sizeof nb1, a.fn, 4);
        eomb_fmt_double(nb2, sizeof nb2, zeta, 3);
        snprintf(title, sizeof title, "%.120s: mode %d, %s Hz, damping %s", sc.title, k + 1, nb1,
                 nb2);
    } else {
        eomb_fmt_double(nb1, sizeof nb1, re, 4);
        snprintf(title, sizeof title, "%.120s: mode %d, real root %s 1/s", sc.title, k + 1, nb1);
    }
    const char *info[5] = {line[0], line[1], line[2], line[3], line[4]};
    const char *banner[3] = {ban[0], ban[1], ban[2]};
    st = write_scene(&sc, &a, path, title, info, 5, banner, nban);
    free(a.mot);
    vr_scene_free(&sc);
    return st;
}

static char *join(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *p = malloc(n);
    if (p)
        snprintf(p, n, "%s/%s", dir, name);
    return p;
}

/* dir/mode_NN.wrl for mode k of n, NN = k + 1 padded with zeros to the
 * digits of n, two at least (so that the names sort in mode order).  NULL
 * when out of memory. */
static char *mode_path(const char *dir, int n, int k)
{
    char name[32]; /* "mode_", at most 10 digits of an int, ".wrl" */
    int width = snprintf(name, sizeof name, "%d", n);
    int len = snprintf(name, sizeof name, "mode_%0*d.wrl", width < 2 ? 2 : width, k + 1);
    return len > 0 && (size_t)len < sizeof name ? join(dir, name) : NULL;
}

int eom_vrml_write_all(const eom_system *sys, const eom_result *res, const eom_analysis *an,
                       const char *dir, const eom_vrml_options *opts, int *written,
                       char *errbuf, size_t errsize)
{
    eom_vrml_options o;
    vr_msg msg;
    if (written)
        *written = 0;
    int st = vr_options(opts, &o, errbuf, errsize, &msg);
    if (st != EOM_OK)
        return st;
    if (!dir)
        return vr_fail(&msg, EOM_ERR_ARGUMENT, "vrml: NULL folder");
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    {
        char why[128];
        eomb_file_strerror(errno, why, sizeof why);
        return vr_fail(&msg, EOM_ERR_IO, "vrml: cannot create the folder '%s': %s", dir, why);
    }
    struct stat sb;
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return vr_fail(&msg, EOM_ERR_IO, "vrml: '%s' is not a folder", dir);
    char *path = join(dir, "system.wrl");
    if (!path)
        return vr_fail(&msg, EOM_ERR_NOMEM, "vrml: out of memory");
    st = eom_vrml_write_system(sys, res, path, opts, errbuf, errsize);
    free(path);
    if (st != EOM_OK)
        return st;
    if (written)
        (*written)++;
    if (!an)
        return EOM_OK;
    int n = eom_analysis_eigen_count(an);
    for (int k = 0; k < n; k++) {
        if (!eom_vrml_mode_is_drawn(an, k))
            continue;
        path = mode_path(dir, n, k);
        if (!path)
            return vr_fail(&msg, EOM_ERR_NOMEM, "vrml: out of memory");
        st = eom_vrml_write_mode(sys, res, an, k, path, opts, errbuf, errsize);
        free(path);
        if (st != EOM_OK)
            return st;
        if (written)
            (*written)++;
    }
    return EOM_OK;
}
