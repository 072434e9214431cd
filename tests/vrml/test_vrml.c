/* libeom-vrml: the files written for the test models, parsed back.  Every
 * interpolator has as many key values as keys; the motion of every body in
 * a mode file is the analysis's mode shape (to one scale, within the
 * documented limits); connectors and triangles follow their bodies; the
 * API's errors; the output does not depend on the locale.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _POSIX_C_SOURCE 200809L

#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_util.h"
#include "vrml_models.h"

static const double PI = 3.14159265358979323846;

/* Numbers of the array that starts after "field [" at or after p (before
 * the end of the node); *n of them, malloc'd. */
static double *array_after(const char *p, const char *field, int *n)
{
    char pat[64];
    snprintf(pat, sizeof pat, "%s [", field);
    const char *q = strstr(p, pat);
    *n = 0;
    if (!q)
        return NULL;
    q += strlen(pat);
    const char *end = strchr(q, ']');
    int cap = 64;
    double *v = malloc(cap * sizeof *v);
    while (q < end) {
        while (q < end && (*q == ' ' || *q == ',' || *q == '\n'))
            q++;
        if (q >= end)
            break;
        char *e;
        double x = strtod(q, &e);
        if (e == q)
            break;
        if (*n == cap)
            v = realloc(v, (cap *= 2) * sizeof *v);
        v[(*n)++] = x;
        q = e;
    }
    return v;
}

/* The node "DEF name " (NULL when absent). */
static const char *def(const char *text, const char *name)
{
    char pat[64];
    snprintf(pat, sizeof pat, "DEF %s ", name);
    return strstr(text, pat);
}


/* Every interpolator: keys from 0 to 1, increasing, as many key values as
 * keys (3 numbers each for positions, 4 for orientations, 3 per corner for
 * coordinates). */
static int check_interpolators(const char *path, const char *text, int *count)
{
    int ncorner = 0, nk0 = -1, ok = 1;
    const char *tc = def(text, "TriCorners");
    if (tc) {
        int n;
        double *v = array_after(tc, "point", &n);
        ncorner = n / 3;
        free(v);
    }
    *count = 0;
    static const char *const kinds[] = {"PositionInterpolator", "OrientationInterpolator",
                                        "CoordinateInterpolator"};
    for (int t = 0; t < 3; t++) {
        for (const char *p = strstr(text, kinds[t]); p; p = strstr(p + 1, kinds[t])) {
            int nk, nv, width = t == 1 ? 4 : t == 0 ? 3 : 3 * ncorner;
            double *k = array_after(p, "key", &nk), *v = array_after(p, "keyValue", &nv);
            (*count)++;
            CHECK_MSG(nk >= 3 && nv == width * nk, "%s: %s with %d keys and %d values", path,
                      kinds[t], nk, nv);
            if (nk0 < 0)
                nk0 = nk;
            CHECK(nk == nk0);
            for (int i = 1; i < nk; i++)
                CHECK(k[i] > k[i - 1]);
            CHECK(nk > 0 && k[0] == 0 && k[nk - 1] == 1);
            if (nv != width * nk)
                ok = 0;
            free(k);
            free(v);
        }
    }
    return ok;
}

/* Generic item access through the field table. */
static const void *field(int type, const void *desc, const char *name)
{
    for (int i = 0; i < eom_item_field_count(type); i++) {
        const eom_field_info *f = eom_item_field(type, i);
        if (strcmp(f->name, name) == 0)
            return (const char *)desc + f->offset;
    }
    return NULL;
}

static int body_of(const eom_result *res, const char *name)
{
    if (!name || strcmp(name, "ground") == 0)
        return -1;
    for (int i = 0; i < eom_result_dimension(res, EOM_DIM_BODIES); i++)
        if (strcmp(eom_result_body_name(res, i), name) == 0)
            return i;
    return -2;
}

/* Diagonal of the box around the mass centres and every location field. */
static double system_diagonal(const eom_system *sys)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        int type;
        const void *d = eom_system_item(sys, i, &type);
        for (int f = 0; f < eom_item_field_count(type); f++) {
            const eom_field_info *fi = eom_item_field(type, f);
            if (fi->kind != EOM_FIELD_VEC3 || strncmp(fi->name, "location", 8) != 0)
                continue;
            if (type == EOM_ITEM_LOAD)
                continue;
            const double *p = (const double *)((const char *)d + fi->offset);
            if (!isfinite(p[0]))
                continue;
            for (int j = 0; j < 3; j++)
                lo[j] = fmin(lo[j], p[j]), hi[j] = fmax(hi[j], p[j]);
        }
    }
    double e[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    return sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

static void rotate(const double r[3], const double v[3], double out[3])
{
    double th = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (th == 0) {
        memcpy(out, v, 3 * sizeof *v);
        return;
    }
    double k[3] = {r[0] / th, r[1] / th, r[2] / th}, c = cos(th), s = sin(th);
    double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    double kx[3] = {k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2],
                    k[0] * v[1] - k[1] * v[0]};
    for (int j = 0; j < 3; j++)
        out[j] = v[j] * c + kx[j] * s + k[j] * kv * (1 - c);
}

/* The law's limits (the default options). */
#define AMPLITUDE 0.1
#define MAX_ROTATION 0.35

/* Mass centre of the b-th body item. */
static const double *centre_of(const eom_system *sys, int b)
{
    int seen = 0;
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        int type;
        const void *d = eom_system_item(sys, i, &type);
        if (type == EOM_ITEM_BODY && seen++ == b)
            return ((const eom_body_desc *)d)->location;
    }
    return NULL;
}

static double norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* The largest linear displacement t + theta x (p - c) over the keys of x
 * (nk x nb x 6) of every mass centre and of every location of a line,
 * measurement, point or triangle item, as a point of each of its bodies. */
static double largest_point_motion(const eom_system *sys, const eom_result *res, const double *x,
                                   int nk)
{
    static const char *const bf[3] = {"body1", "body2", "body3"};
    static const char *const lf[3] = {"location1", "location2", "location3"};
    int nb = eom_result_dimension(res, EOM_DIM_BODIES);
    double peak = 0;
    for (int k = 0; k < nk; k++)
        for (int b = 0; b < nb; b++)
            peak = fmax(peak, norm3(x + ((size_t)k * nb + b) * 6));
    for (int i = 0; i < eom_system_item_count(sys); i++) {
        int type, ends = 0, cls;
        const void *d = eom_system_item(sys, i, &type);
        cls = eom_item_class(type);
        ends = cls == EOM_SHAPE_TRIANGLE ? 3 : cls == EOM_SHAPE_LINE || cls == EOM_SHAPE_POINT ||
                                                       cls == EOM_SHAPE_MEASUREMENT ? 2 : 0;
        for (int e = 0; e < ends; e++) {
            int b = body_of(res, *(const char *const *)field(type, d, bf[e]));
            const double *p = field(type, d, cls == EOM_SHAPE_POINT ? "location" : lf[e]);
            if (b < 0)
                continue;
            const double *c = centre_of(sys, b);
            double r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
            for (int k = 0; k < nk; k++) {
                const double *t = x + ((size_t)k * nb + b) * 6, *q = t + 3;
                double dsp[3] = {t[0] + q[1] * r[2] - q[2] * r[1], t[1] + q[2] * r[0] - q[0] * r[2],
                                 t[2] + q[0] * r[1] - q[1] * r[0]};
                peak = fmax(peak, norm3(dsp));
            }
        }
    }
    return peak;
}

/* Body b's largest rotation over the keys of x. */
static double largest_turn(const double *x, int nk, int nb, int b)
{
    double turn = 0;
    for (int k = 0; k < nk; k++)
        turn = fmax(turn, norm3(x + ((size_t)k * nb + b) * 6 + 3));
    return turn;
}

typedef struct motion {
    int nb, nk;
    double *d; /* nk x nb x 6: displacement, rotation vector, parsed */
} motion;

static void moved(const eom_system *sys, const eom_result *res, const motion *m, int k, int b,
                  const double p[3], double out[3])
{
    if (b < 0) {
        memcpy(out, p, 3 * sizeof *p);
        return;
    }
    const double *c = centre_of(sys, b);
    (void)res;
    const double *x = m->d + ((size_t)k * m->nb + b) * 6;
    double r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]}, rr[3];
    rotate(x + 3, r, rr);
    for (int j = 0; j < 3; j++)
        out[j] = c[j] + x[j] + rr[j];
}

/* The mode law and the scale; connectors and triangles follow. */
static void check_mode_file(const vm_model *m, int mode, const char *path, const char *text,
                            int *capped_modes)
{
    int nb = eom_result_dimension(m->res, EOM_DIM_BODIES);
    const double *v = eom_analysis_mode(m->an, mode);
    const double *ev = eom_analysis_eigenvalues(m->an);
    int osc = ev[2 * mode + 1] != 0;
    motion mo = {nb, 0, NULL};
    for (int b = 0; b < nb; b++) {
        char name[32];
        int nk, nv, nk2, nv2;
        snprintf(name, sizeof name, "B%d_move", b + 1);
        const char *p = def(text, name);
        snprintf(name, sizeof name, "B%d_turn", b + 1);
        const char *q = def(text, name);
        CHECK_MSG(p && q, "%s: no interpolators of body %d", path, b + 1);
        if (!p || !q)
            return;
        double *key = array_after(p, "key", &nk), *pv = array_after(p, "keyValue", &nv);
        double *key2 = array_after(q, "key", &nk2), *qv = array_after(q, "keyValue", &nv2);
        CHECK(nk2 == nk && nv == 3 * nk && nv2 == 4 * nk);
        if (!mo.d) {
            mo.nk = nk;
            mo.d = calloc((size_t)nk * nb * 6, sizeof *mo.d);
        }
        for (int k = 0; k < nk && k < mo.nk && nv == 3 * nk && nv2 == 4 * nk; k++) {
            double *x = mo.d + ((size_t)k * nb + b) * 6;
            CHECK_CLOSE(key[k], (double)k / (nk - 1), 1e-12, 1e-12);
            for (int j = 0; j < 3; j++) {
                x[j] = pv[3 * k + j];
                x[3 + j] = qv[4 * k + j] * qv[4 * k + 3];
            }
        }
        free(key), free(pv), free(key2), free(qv);
    }
    /* The shape at unit scale at key k (the law's phase). */
    int K = mo.nk - 1;
    double *ex = malloc((size_t)mo.nk * nb * 6 * sizeof *ex);
    for (int k = 0; k <= K; k++) {
        double phi = 2 * PI * k / K;
        for (int b = 0; b < nb; b++)
            for (int j = 0; j < 6; j++) {
                double re = v[2 * (6 * b + j)], im = v[2 * (6 * b + j) + 1];
                ex[((size_t)k * nb + b) * 6 + j] =
                    osc ? re * cos(phi) - im * sin(phi) : re * sin(0.5 * phi);
            }
    }
    /* The scales the law prescribes: s for translations, from the largest
     * body-point displacement of the unit shape; each body's rotation at
     * s unless that turns it beyond the cap. */
    double D = system_diagonal(m->sys), turn = 0;
    double *turn_b = malloc((size_t)nb * sizeof *turn_b);
    for (int b = 0; b < nb; b++) {
        turn_b[b] = largest_turn(ex, mo.nk, nb, b);
        turn = fmax(turn, turn_b[b]);
    }
    double peak = largest_point_motion(m->sys, m->res, ex, mo.nk);
    double s = peak > 1e-9 * turn * D ? AMPLITUDE * D / peak : MAX_ROTATION / turn;
    int capped = 0;
    double worst = 0, mm = 0;
    for (int b = 0; b < nb; b++) {
        int cap = turn_b[b] * s > MAX_ROTATION;
        double sr = cap ? MAX_ROTATION / turn_b[b] : s;
        capped += cap;
        for (int k = 0; k <= K; k++)
            for (int j = 0; j < 6; j++) {
                double x = mo.d[((size_t)k * nb + b) * 6 + j];
                worst = fmax(worst, fabs(x - (j < 3 ? s : sr) * ex[((size_t)k * nb + b) * 6 + j]));
                mm = fmax(mm, fabs(x));
            }
        if (cap) /* the capped body turns by the cap exactly */
            CHECK_CLOSE(largest_turn(mo.d, mo.nk, nb, b), MAX_ROTATION, 1e-7, 0);
    }
    CHECK_MSG(mm > 0 && worst <= 1e-7 * mm,
              "%s: body motion differs from the law's by %g (of %g)", path, worst, mm);
    /* What the file shows: the largest displacement of a body point is
     * the stated fraction of D (less only where rotations are capped). */
    double shown = largest_point_motion(m->sys, m->res, mo.d, mo.nk);
    if (capped == 0)
        CHECK_MSG(fabs(shown - AMPLITUDE * D) <= 1e-7 * D,
                  "%s: largest body-point displacement %.9g, not %g of D = %g", path, shown,
                  AMPLITUDE, D);
    else {
        /* The translations keep the law's scale, above the one the cap
         * alone would give (MAX_ROTATION / turn): measured on the file's
         * keys (largest mass-centre translation over the unit shape's)
         * and as its text states it ("scaled by S", 6 digits). */
        double tf = 0, tu = 0;
        for (size_t i = 0; i < (size_t)mo.nk * nb; i++)
            for (int j = 0; j < 3; j++) {
                tf = fmax(tf, fabs(mo.d[6 * i + j]));
                tu = fmax(tu, fabs(ex[6 * i + j]));
            }
        const char *at = strstr(text, "scaled by ");
        double s_file = tu > 0 ? tf / tu : 0, s_text = at ? strtod(at + 10, NULL) : 0;
        CHECK_MSG(shown <= AMPLITUDE * D * (1 + 1e-7) && s_file > MAX_ROTATION / turn * (1 + 1e-6) &&
                      fabs(s_text - s_file) <= 1e-5 * s_file,
                  "%s: displacement %g (D %g), scale %g in the keys, %g in the text, the cap's "
                  "%g: translations flattened by the cap",
                  path, shown, D, s_file, s_text, MAX_ROTATION / turn);
    }
    char want[64];
    snprintf(want, sizeof want, "rotations of %d bodies capped", capped);
    CHECK_CONTAINS(text, want);
    if (capped_modes)
        *capped_modes += capped > 0;
    free(ex);
    free(turn_b);

    /* Connectors: midpoint and length follow the ends on their bodies. */
    int ci = 0;
    for (int i = 0; i < eom_system_item_count(m->sys); i++) {
        int type;
        const void *d = eom_system_item(m->sys, i, &type);
        if (type != EOM_ITEM_SPRING && type != EOM_ITEM_LINK && type != EOM_ITEM_BEAM &&
            type != EOM_ITEM_ACTUATOR && type != EOM_ITEM_SENSOR)
            continue;
        const double *l1 = field(type, d, "location1"), *l2 = field(type, d, "location2");
        if (l1[0] == l2[0] && l1[1] == l2[1] && l1[2] == l2[2])
            continue;
        ci++;
        int b1 = body_of(m->res, *(const char *const *)field(type, d, "body1"));
        int b2 = body_of(m->res, *(const char *const *)field(type, d, "body2"));
        char name[32];
        int nm, ns;
        snprintf(name, sizeof name, "C%d_move", ci);
        const char *p = def(text, name);
        snprintf(name, sizeof name, "C%d_stretch", ci);
        const char *q = def(text, name);
        CHECK_MSG(p && q, "%s: connector %d not animated", path, ci);
        if (!p || !q)
            continue;
        double *mv = array_after(p, "keyValue", &nm), *sv = array_after(q, "keyValue", &ns);
        CHECK(nm == 3 * mo.nk && ns == 3 * mo.nk);
        for (int k = 0; k <= K && nm == 3 * mo.nk && ns == 3 * mo.nk; k++) {
            double a[3], b[3];
            moved(m->sys, m->res, &mo, k, b1, l1, a);
            moved(m->sys, m->res, &mo, k, b2, l2, b);
            double L = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                            (a[2] - b[2]) * (a[2] - b[2]));
            for (int j = 0; j < 3; j++)
                CHECK_CLOSE(mv[3 * k + j], 0.5 * (a[j] + b[j]), 0, 1e-6 * D);
            CHECK_CLOSE(sv[3 * k + 1], L, 0, 1e-6 * D);
        }
        free(mv), free(sv);
    }
    /* Triangles: every corner on its body. */
    const char *tm = def(text, "TriMove");
    int nt = 0;
    for (int i = 0; i < eom_system_item_count(m->sys); i++) {
        int type;
        eom_system_item(m->sys, i, &type);
        nt += type == EOM_ITEM_TRIANGLE_3 || type == EOM_ITEM_TRIANGLE_5;
    }
    CHECK((tm != NULL) == (nt > 0));
    if (tm) {
        int n;
        double *tv = array_after(tm, "keyValue", &n);
        CHECK(n == 9 * nt * mo.nk);
        for (int k = 0; k <= K && n == 9 * nt * mo.nk; k++) {
            int t = 0;
            for (int i = 0; i < eom_system_item_count(m->sys); i++) {
                int type;
                const void *d = eom_system_item(m->sys, i, &type);
                if (type != EOM_ITEM_TRIANGLE_3 && type != EOM_ITEM_TRIANGLE_5)
                    continue;
                for (int c = 0; c < 3; c++) {
                    char ln[16], bn[16];
                    snprintf(ln, sizeof ln, "location%d", c + 1);
                    snprintf(bn, sizeof bn, "body%d", c + 1);
                    double p[3];
                    moved(m->sys, m->res, &mo, k,
                          body_of(m->res, *(const char *const *)field(type, d, bn)),
                          field(type, d, ln), p);
                    for (int j = 0; j < 3; j++)
                        CHECK_CLOSE(tv[((size_t)k * nt + t) * 9 + 3 * c + j], p[j], 0, 1e-6 * D);
                }
                t++;
            }
        }
        free(tv);
    }
    free(mo.d);
}

/* Returns how many modes have a body whose rotation is capped. */
static int check_model(vm_model *m, const char *outdir)
{
    char dir[1024], path[1200], err[512] = "";
    snprintf(dir, sizeof dir, "%s/%s", outdir, m->tag);
    eom_vrml_options o;
    eom_vrml_options_init(&o);
    int written = -1;
    CHECK_STATUS(eom_vrml_write_all(m->sys, m->res, m->an, dir, &o, &written, err, sizeof err),
                 EOM_OK);
    CHECK_MSG(err[0] == 0, "%s", err);
    int n = eom_analysis_eigen_count(m->an), drawn = 0, capped_modes = 0;
    for (int k = 0; k < n; k++)
        drawn += eom_vrml_mode_is_drawn(m->an, k);
    CHECK_MSG(written == 1 + drawn, "%s: %d files for %d modes", m->tag, written, drawn);
    CHECK_MSG(drawn > 0, "%s: no mode drawn", m->tag);

    for (int k = -1; k < n; k++) {
        if (k >= 0 && !eom_vrml_mode_is_drawn(m->an, k)) {
            snprintf(path, sizeof path, "%s/mode_%02d.wrl", dir, k + 1);
            struct stat sb;
            CHECK_MSG(stat(path, &sb) != 0, "%s written for a mode not drawn", path);
            continue;
        }
        if (k < 0)
            snprintf(path, sizeof path, "%s/system.wrl", dir);
        else
            snprintf(path, sizeof path, "%s/mode_%02d.wrl", dir, k + 1);
        char *text = test_read_text(path);
        CHECK_MSG(text != NULL, "%s not written", path);
        if (!text)
            continue;
        CHECK(strncmp(text, "#VRML V2.0 utf8\n", 16) == 0);
        CHECK(strstr(text, "Viewpoint {") != NULL);
        int ninterp;
        check_interpolators(path, text, &ninterp);
        if (k < 0) {
            CHECK_MSG(ninterp == 0, "%s: %d interpolators at rest", path, ninterp);
        } else {
            CHECK(ninterp >= 2 * eom_result_dimension(m->res, EOM_DIM_BODIES));
            CHECK(strstr(text, "TimeSensor { cycleInterval 2 loop TRUE }") != NULL);
            /* Frequency and damping are in the scene. */
            char want[64];
            const double *fn = eom_analysis_eigen_property(m->an, EOM_NATURAL_FREQUENCY_HZ);
            snprintf(want, sizeof want, "Mode %d: ", k + 1);
            CHECK_CONTAINS(text, want);
            if (eom_analysis_eigenvalues(m->an)[2 * k + 1] != 0) {
                snprintf(want, sizeof want, "%.4g Hz, damping ratio", fn[k]);
                CHECK_CONTAINS(text, want);
            }
            check_mode_file(m, k, path, text, &capped_modes);
        }
        free(text);
    }
    return capped_modes;
}

/* The rotation (axis, angle) after "rotation " at p, applied to v. */
static int rotation_after(const char *p, const double v[3], double out[3])
{
    double r[4];
    const char *q = strstr(p, "rotation ");
    if (!q || sscanf(q, "rotation %lf %lf %lf %lf", &r[0], &r[1], &r[2], &r[3]) != 4)
        return -1;
    double axis[3] = {r[0] * r[3], r[1] * r[3], r[2] * r[3]};
    rotate(axis, v, out);
    return 0;
}

/* Between "# body b:" and the next body, or the end. */
static char *body_block(const char *text, int b)
{
    char pat[32];
    snprintf(pat, sizeof pat, "# body %d: ", b + 1);
    const char *p = strstr(text, pat);
    if (!p)
        return NULL;
    snprintf(pat, sizeof pat, "# body %d: ", b + 2);
    const char *e = strstr(p, pat);
    size_t n = e ? (size_t)(e - p) : strlen(p);
    char *blk = malloc(n + 1);
    memcpy(blk, p, n);
    blk[n] = 0;
    return blk;
}

/* Rolling wheels are discs: the body1 of each nh_point (the lateral
 * no-slip axis as the axle: the bicycle) or rigid_point with a
 * rolling_axis (ex_16's wheel on a platform) whose contact lies off its
 * mass centre has, in its Transform, a Cylinder whose radius is the distance from the
 * centre to the contact and whose axis (y, turned by the Transform's
 * rotation) is the axle; every other body has none.  `wheels_want` of
 * them. */
static void check_wheels(const vm_model *m, const char *outdir, int wheels_want)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s/system.wrl", outdir, m->tag);
    char *text = test_read_text(path);
    CHECK_MSG(text != NULL, "%s not written", path);
    if (!text)
        return;
    int nb = eom_result_dimension(m->res, EOM_DIM_BODIES), wheels = 0;
    for (int b = 0; b < nb; b++) {
        double R = 0, axle[3] = {0, 0, 0};
        for (int i = 0; i < eom_system_item_count(m->sys); i++) {
            int type;
            const void *d = eom_system_item(m->sys, i, &type);
            if (type != EOM_ITEM_NH_POINT && type != EOM_ITEM_RIGID_POINT)
                continue;
            const double *roll = type == EOM_ITEM_RIGID_POINT
                                     ? ((const eom_rigid_point_desc *)d)->rolling_axis
                                     : ((const eom_nh_point_desc *)d)->axis;
            const double *loc = field(type, d, "location"), *c = centre_of(m->sys, b);
            double r[3] = {loc[0] - c[0], loc[1] - c[1], loc[2] - c[2]};
            if (body_of(m->res, *(const char *const *)field(type, d, "body1")) == b && R == 0 &&
                norm3(r) > 0 && isfinite(roll[0])) {
                R = norm3(r);
                memcpy(axle, roll, sizeof axle);
            }
        }
        char *blk = body_block(text, b);
        CHECK_MSG(blk != NULL, "%s: body %d not drawn", path, b + 1);
        if (!blk)
            continue;
        const char *cyl = strstr(blk, "geometry Cylinder { radius ");
        CHECK_MSG((cyl != NULL) == (R > 0), "%s: body %d %s a disc", path, b + 1,
                  R > 0 ? "is not" : "is");
        if (cyl && R > 0) {
            wheels++;
            double radius = 0, y[3] = {0, 1, 0}, got[3] = {0, 0, 0};
            CHECK(sscanf(cyl, "geometry Cylinder { radius %lf", &radius) == 1);
            CHECK_CLOSE(radius, R, 1e-8, 0);
            /* the Transform that holds the disc: the last rotation before it */
            const char *tr = NULL;
            for (const char *q = strstr(blk, "Transform { translation "); q && q < cyl;
                 q = strstr(q + 1, "Transform { translation "))
                tr = q;
            CHECK(tr && rotation_after(tr, y, got) == 0);
            double dot = got[0] * axle[0] + got[1] * axle[1] + got[2] * axle[2];
            CHECK_MSG(fabs(fabs(dot) - norm3(axle)) <= 1e-7 * norm3(axle),
                      "%s: body %d's disc axis (%g %g %g) is not its axle", path, b + 1, got[0],
                      got[1], got[2]);
            CHECK_MSG(strstr(cyl, "Box { size ") != NULL, "%s: body %d's disc has no stripe",
                      path, b + 1);
        }
        free(blk);
    }
    CHECK_MSG(wheels == wheels_want, "%s: %d wheels drawn as discs", path, wheels);
    free(text);
}

/* Each tyre is drawn as its contact patch: after "# tyre NAME", a flat
 * Box (0.06 D long, 0.006 D thick, 0.035 D wide) at the contact point
 * whose width (its z, turned by the rotation) lies along the tyre's axis. */
static void check_tyres(const vm_model *m, const char *outdir)
{
    char path[1200], pat[160];
    snprintf(path, sizeof path, "%s/%s/system.wrl", outdir, m->tag);
    char *text = test_read_text(path);
    CHECK_MSG(text != NULL, "%s not written", path);
    if (!text)
        return;
    double D = system_diagonal(m->sys);
    int tyres = 0;
    for (int i = 0; i < eom_system_item_count(m->sys); i++) {
        int type;
        const eom_tyre_desc *d = eom_system_item(m->sys, i, &type);
        if (type != EOM_ITEM_TYRE)
            continue;
        tyres++;
        snprintf(pat, sizeof pat, "# tyre \"%s\"\nTransform { translation ", d->name);
        const char *p = strstr(text, pat);
        CHECK_MSG(p != NULL, "%s: no drawing of tyre '%s'", path, d->name);
        if (!p)
            continue;
        double at[3] = {0, 0, 0}, size[3] = {0, 0, 0}, z[3] = {0, 0, 1}, got[3] = {0, 0, 0};
        CHECK(sscanf(p + strlen(pat), "%lf %lf %lf", &at[0], &at[1], &at[2]) == 3);
        for (int j = 0; j < 3; j++)
            CHECK_CLOSE(at[j], d->location[j], 0, 1e-9 * D);
        const char *box = strstr(p, "geometry Box { size ");
        CHECK(box && sscanf(box, "geometry Box { size %lf %lf %lf", &size[0], &size[1],
                            &size[2]) == 3);
        CHECK_CLOSE(size[0], 0.06 * D, 1e-7, 0);
        CHECK_CLOSE(size[1], 0.006 * D, 1e-7, 0);
        CHECK_CLOSE(size[2], 0.035 * D, 1e-7, 0);
        CHECK(rotation_after(p + strlen(pat), z, got) == 0);
        double dot = got[0] * d->axis[0] + got[1] * d->axis[1] + got[2] * d->axis[2];
        CHECK_CLOSE(dot, norm3(d->axis), 1e-7, 0);
    }
    CHECK_MSG(tyres == 2, "%s: %d tyres", path, tyres);
    free(text);
}

/* A symbolic link is refused as base/file.h refuses it, whatever it
 * points to (a regular file, a device, nothing): EOM_ERR_IO naming the
 * path and saying why; the link and its target stay as they were. */
static void check_links(vm_model *a, const char *outdir)
{
    char target[1100], link[1100], err[512], got[1100];
    snprintf(target, sizeof target, "%s/link_target.wrl", outdir);
    snprintf(link, sizeof link, "%s/link.wrl", outdir);
    FILE *fp = fopen(target, "w");
    CHECK(fp != NULL);
    if (!fp)
        return;
    fputs("untouched\n", fp);
    fclose(fp);
    const char *to[3] = {target, "/dev/null", "no_such_target"};
    for (int i = 0; i < 3; i++) {
        unlink(link);
        CHECK(symlink(to[i], link) == 0);
        err[0] = 0;
        CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, link, NULL, err, sizeof err),
                     EOM_ERR_IO);
        CHECK_CONTAINS(err, link);
        CHECK_CONTAINS(err, "symbolic link");
        ssize_t n = readlink(link, got, sizeof got - 1);
        CHECK_MSG(n > 0 && (size_t)n == strlen(to[i]) && memcmp(got, to[i], (size_t)n) == 0,
                  "the link to %s was replaced", to[i]);
    }
    char *text = test_read_text(target);
    CHECK_MSG(text && strcmp(text, "untouched\n") == 0, "the link's target was written");
    free(text);
    unlink(link);
    unlink(target);
}

static void check_errors(vm_model *a, vm_model *b, const char *outdir)
{
    char err[256], path[1100];
    eom_vrml_options o;
    eom_vrml_options_init(&o);
    CHECK(o.struct_size == sizeof o && o.keys == 32 && o.period == 2 && o.amplitude == 0.1);
    CHECK(o.flags == EOM_VRML_DEFAULT_FLAGS && isnan(o.up[0]));
    snprintf(path, sizeof path, "%s/err.wrl", outdir);

    CHECK_STATUS(eom_vrml_write_system(NULL, a->res, path, &o, err, sizeof err), EOM_ERR_ARGUMENT);
    CHECK_STATUS(eom_vrml_write_system(a->sys, NULL, path, &o, err, sizeof err), EOM_ERR_ARGUMENT);
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, NULL, &o, err, sizeof err), EOM_ERR_ARGUMENT);
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, path, NULL, NULL, 0), EOM_OK);
    /* A result of another system. */
    err[0] = 0;
    CHECK_STATUS(eom_vrml_write_system(a->sys, b->res, path, &o, err, sizeof err), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "does not belong");
    err[0] = 0;
    CHECK_STATUS(eom_vrml_write_mode(a->sys, a->res, b->an, 0, path, &o, err, sizeof err), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "does not belong");
    /* the message counts the scene's coordinates (it read them after the
     * scene was freed, and said "not 0") */
    char expect[64];
    snprintf(expect, sizeof expect, "not %d)", 6 * eom_result_dimension(a->res, EOM_DIM_BODIES));
    CHECK_CONTAINS(err, expect);
    /* Bad options. */
    eom_vrml_options bad = o;
    bad.keys = 1;
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, path, &bad, err, sizeof err), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "keys");
    bad = o;
    bad.period = -1;
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, path, &bad, err, sizeof err), EOM_ERR_ARGUMENT);
    /* a bad struct_size has its message in the per-call buffer */
    bad = o;
    bad.struct_size = 0;
    err[0] = 0;
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, path, &bad, err, sizeof err), EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "eom_vrml_options");
    err[0] = 0;
    CHECK_STATUS(eom_vrml_write_all(a->sys, a->res, a->an, outdir, &bad, NULL, err, sizeof err),
                 EOM_ERR_ARGUMENT);
    CHECK_CONTAINS(err, "eom_vrml_options");
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, path, &bad, NULL, 0), EOM_ERR_ARGUMENT);
    /* the reserved fields (the old errbuf, errsize) are ignored; success
     * empties the buffer */
    char old[8] = "stale";
    bad = o;
    bad.reserved_ptr = old;
    bad.reserved_size = sizeof old;
    strcpy(err, "stale");
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, path, &bad, err, sizeof err), EOM_OK);
    CHECK(err[0] == 0 && strcmp(old, "stale") == 0);
    /* An older, shorter struct: the fields it lacks take their defaults. */
    bad = o;
    bad.struct_size = offsetof(eom_vrml_options, keys) + sizeof bad.keys;
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, path, &bad, NULL, 0), EOM_OK);
    /* Mode index, missing modes, unwritable path. */
    CHECK_STATUS(eom_vrml_write_mode(a->sys, a->res, a->an, -1, path, &o, err, sizeof err), EOM_ERR_ARGUMENT);
    CHECK_STATUS(eom_vrml_write_mode(a->sys, a->res, a->an, eom_analysis_eigen_count(a->an),
                                     path, &o, err, sizeof err),
                 EOM_ERR_ARGUMENT);
    CHECK_STATUS(eom_vrml_write_mode(a->sys, a->res, NULL, 0, path, &o, err, sizeof err), EOM_ERR_ARGUMENT);
    eom_analysis_options ao;
    eom_analysis_options_init(&ao);
    ao.flags = 0;
    eom_analysis *plain;
    CHECK_STATUS(eom_analyse_result(a->res, &ao, &plain), EOM_OK);
    err[0] = 0;
    CHECK_STATUS(eom_vrml_write_mode(a->sys, a->res, plain, 0, path, &o, err, sizeof err), EOM_ERR_UNSUPPORTED);
    CHECK_CONTAINS(err, "mode shapes");
    CHECK(!eom_vrml_mode_is_drawn(plain, 0));
    eom_analysis_free(plain);
    CHECK(!eom_vrml_mode_is_drawn(NULL, 0));
    CHECK(!eom_vrml_mode_is_drawn(a->an, -1));
    err[0] = 0;
    snprintf(path, sizeof path, "%s/no/such/folder/x.wrl", outdir);
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, path, &o, err, sizeof err), EOM_ERR_IO);
    CHECK_CONTAINS(err, "no/such/folder");
    CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, path, &o, NULL, 0), EOM_ERR_IO);
    CHECK_STATUS(eom_vrml_write_mode(a->sys, a->res, a->an, 0, path, NULL, NULL, 0), EOM_ERR_IO);
    /* A device that fills up: the failure is seen, and the device stays. */
    struct stat sb;
    if (stat("/dev/full", &sb) == 0) {
        err[0] = 0;
        CHECK_STATUS(eom_vrml_write_system(a->sys, a->res, "/dev/full", &o, err, sizeof err), EOM_ERR_IO);
        CHECK_CONTAINS(err, "/dev/full");
        CHECK(stat("/dev/full", &sb) == 0);
    }
    check_links(a, outdir);
    int written = -1;
    snprintf(path, sizeof path, "%s/no/such", outdir);
    CHECK_STATUS(eom_vrml_write_all(a->sys, a->res, a->an, path, &o, &written, err, sizeof err), EOM_ERR_IO);
    CHECK(written == 0);
    /* Without an analysis, only the system. */
    snprintf(path, sizeof path, "%s/only_system", outdir);
    CHECK_STATUS(eom_vrml_write_all(a->sys, a->res, NULL, path, &o, &written, err, sizeof err), EOM_OK);
    CHECK(written == 1);
    /* The conjugate of a drawn pair is not drawn. */
    const double *ev = eom_analysis_eigenvalues(a->an);
    for (int k = 0; k < eom_analysis_eigen_count(a->an); k++)
        if (ev[2 * k + 1] < 0)
            CHECK(!eom_vrml_mode_is_drawn(a->an, k));
}

/* A decimal-comma locale must not change a byte; the locale is checked to
 * be in force (tools/install-deps.sh generates de_DE.UTF-8), so that the
 * check cannot pass in the C locale. */
static void check_locale(vm_model *m, const char *outdir)
{
    char p1[1100], p2[1100], num[16];
    snprintf(p1, sizeof p1, "%s/locale_c.wrl", outdir);
    snprintf(p2, sizeof p2, "%s/locale_comma.wrl", outdir);
    CHECK_STATUS(eom_vrml_write_mode(m->sys, m->res, m->an, 0, p1, NULL, NULL, 0), EOM_OK);
    CHECK_MSG(setlocale(LC_ALL, "de_DE.UTF-8") != NULL, "the de_DE.UTF-8 locale is missing");
    snprintf(num, sizeof num, "%.1f", 0.5);
    CHECK_MSG(strcmp(num, "0,5") == 0, "the locale is not in force: printf wrote %s", num);
    CHECK_STATUS(eom_vrml_write_mode(m->sys, m->res, m->an, 0, p2, NULL, NULL, 0), EOM_OK);
    setlocale(LC_ALL, "C");
    char *a = test_read_text(p1), *b = test_read_text(p2);
    CHECK_MSG(a && b && strcmp(a, b) == 0, "output differs in de_DE.UTF-8");
    free(a), free(b);
}

/* In a child limited to 2000-byte files: EOM_ERR_IO with the path and the
 * reason, and neither the file nor its temporary name is left.  Exit
 * status 0 when so. */
static int write_limited(vm_model *m, const char *path)
{
    struct rlimit rl = {2000, 2000};
    signal(SIGXFSZ, SIG_IGN); /* EFBIG from write() instead of the signal */
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
        return 3;
    char err[512] = "";
    eom_vrml_options o;
    eom_vrml_options_init(&o);
    int st = eom_vrml_write_mode(m->sys, m->res, m->an, 0, path, &o, err, sizeof err);
    if (st != EOM_ERR_IO || !strstr(err, path) || !strstr(err, "File too large")) {
        fprintf(stderr, "status %d, message '%s'\n", st, err);
        return 1;
    }
    return 0;
}

static void check_write_error(vm_model *m, const char *outdir)
{
    char path[1100], cmd[2400];
    snprintf(path, sizeof path, "%s/fsize.wrl", outdir);
    snprintf(cmd, sizeof cmd, "rm -f '%s' '%s'.part-*", path, path);
    CHECK(system(cmd) == 0);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0)
        _exit(write_limited(m, path));
    int ws = 0;
    CHECK(pid > 0 && waitpid(pid, &ws, 0) == pid);
    CHECK_MSG(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "the failed write was not reported");
    snprintf(cmd, sizeof cmd, "ls '%s' '%s'.part-* >/dev/null 2>&1", path, path);
    CHECK_MSG(system(cmd) != 0, "%s or a temporary file of it was left behind", path);
}

/* A model of 100 modes or more (cook_2: 120 states): the names carry
 * three digits, mode_001.wrl .. (so that they sort in mode order), one
 * for each mode drawn and no other, and no two-digit name is written. */
static void check_wide_names(const char *outdir)
{
    vm_model m;
    if (vm_load(&m, "cook_2", "models/cook_2.json", NULL, 0) != 0 || !m.an) {
        CHECK_MSG(0, "%s", "cook_2 did not load");
        vm_free(&m);
        return;
    }
    char dir[1100], path[1200];
    snprintf(dir, sizeof dir, "%s/%s", outdir, m.tag);
    snprintf(path, sizeof path, "rm -rf '%s'", dir); /* nothing of an earlier run */
    CHECK(system(path) == 0);
    int n = eom_analysis_eigen_count(m.an), written = -1, drawn = 0;
    CHECK_MSG(n >= 100, "cook_2 has %d modes, not 100 or more", n);
    CHECK_STATUS(eom_vrml_write_all(m.sys, m.res, m.an, dir, NULL, &written, NULL, 0), EOM_OK);
    struct stat sb;
    for (int k = 0; k < n; k++) {
        int want = eom_vrml_mode_is_drawn(m.an, k);
        drawn += want;
        snprintf(path, sizeof path, "%s/mode_%03d.wrl", dir, k + 1);
        CHECK_MSG((stat(path, &sb) == 0) == want, "%s: %s", path, want ? "missing" : "not drawn");
        snprintf(path, sizeof path, "%s/mode_%02d.wrl", dir, k + 1);
        CHECK_MSG(k + 1 >= 100 || stat(path, &sb) != 0, "%s written", path);
    }
    CHECK_MSG(drawn > 0 && written == 1 + drawn, "cook_2: %d files for %d modes", written, drawn);
    vm_free(&m);
}

int main(void)
{
    const char *outdir = VRML_OUT;
    mkdir(outdir, 0777);
    vm_model m[VM_COUNT];
    int capped[VM_COUNT] = {0};
    for (int i = 0; i < VM_COUNT; i++) {
        int st = vm_get(&m[i], i);
        CHECK_MSG(st == 0, "model %d did not load", i);
        if (st == 0)
            capped[i] = check_model(&m[i], outdir);
    }
    /* The full car's wheel arms turn far more than anything moves: its
     * rotations are capped, translations not (check_mode_file); nothing
     * turns in the spring-mass-damper. */
    CHECK_MSG(capped[VM_FULL_CAR] > 0, "no full-car mode has a capped rotation");
    CHECK(capped[VM_SMD] == 0);
    if (m[VM_BICYCLE].an)
        check_wheels(&m[VM_BICYCLE], outdir, 2);
    vm_model platform;
    if (vm_load(&platform, "platform_wheel", "models/ex_16.json", NULL, 0) == 0) {
        char dir[1100];
        snprintf(dir, sizeof dir, "%s/%s", outdir, platform.tag);
        CHECK_STATUS(eom_vrml_write_all(platform.sys, platform.res, NULL, dir, NULL, NULL, NULL, 0),
                     EOM_OK);
        check_wheels(&platform, outdir, 1);
    } else {
        CHECK_MSG(0, "%s", "ex_16 did not load");
    }
    vm_free(&platform);
    check_wide_names(outdir);
    if (m[VM_TYRES].an)
        check_tyres(&m[VM_TYRES], outdir);
    if (m[0].an && m[1].an) {
        check_errors(&m[0], &m[1], outdir);
        check_locale(&m[1], outdir);
        check_write_error(&m[1], outdir);
    }
    for (int i = 0; i < VM_COUNT; i++)
        vm_free(&m[i]);
    return test_summary("vrml_write");
}
