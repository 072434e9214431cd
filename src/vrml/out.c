/* libeom-vrml: options, messages, locale-proof number output, rotations.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/struct_size.h"
#include "base/text.h"
#include "internal.h"

static void eom_vrml_options_defaults(eom_vrml_options *opts)
{
    memset(opts, 0, sizeof *opts);
    opts->struct_size = sizeof *opts;
    opts->flags = EOM_VRML_DEFAULT_FLAGS;
    opts->period = 2.0;
    opts->keys = 32;
    opts->amplitude = 0.1;
    opts->max_rotation = 0.35;
    opts->up[0] = opts->up[1] = opts->up[2] = EOM_UNSET;
}

EOMI_DEFINE_OPTIONS_INIT(eom_vrml_options, eom_vrml_options, flags, reserved_size)

int vr_fail(const vr_msg *m, int status, const char *fmt, ...)
{
    if (m->buf && m->size > 0) {
        va_list ap;
        va_start(ap, fmt);
        eomb_vsnprintf(m->buf, m->size, fmt, ap);
        va_end(ap);
    }
    return status;
}

int vr_options(const eom_vrml_options *opts, eom_vrml_options *dst, char *errbuf, size_t errsize,
               vr_msg *m)
{
    m->buf = errbuf;
    m->size = errsize;
    if (errbuf && errsize)
        errbuf[0] = '\0';
    eom_vrml_options_defaults(dst);
    if (!opts)
        return EOM_OK;
    char why[256];
    if (eomi_struct_read(dst, sizeof *dst, opts, EOMI_SIZE_THROUGH(eom_vrml_options, flags),
                         "eom_vrml_options", why, sizeof why))
        return vr_fail(m, EOM_ERR_ARGUMENT, "vrml: %s", why);
    if (!(dst->period > 0) || !isfinite(dst->period))
        return vr_fail(m, EOM_ERR_ARGUMENT, "vrml: period must be positive (got %g)",
                       dst->period);
    if (dst->keys < 2 || dst->keys > 100000)
        return vr_fail(m, EOM_ERR_ARGUMENT, "vrml: keys must be 2..100000 (got %d)", dst->keys);
    if (!(dst->amplitude > 0) || !isfinite(dst->amplitude))
        return vr_fail(m, EOM_ERR_ARGUMENT, "vrml: amplitude must be positive (got %g)",
                       dst->amplitude);
    if (!(dst->max_rotation > 0) || !isfinite(dst->max_rotation))
        return vr_fail(m, EOM_ERR_ARGUMENT, "vrml: max_rotation must be positive (got %g)",
                       dst->max_rotation);
    return EOM_OK;
}

void vr_printf(vr_out *o, const char *fmt, ...)
{
    if (o->failed)
        return;
    char small[512], *text = small;
    va_list ap;
    va_start(ap, fmt);
    int n = eomb_vsnprintf(small, sizeof small, fmt, ap); /* '.' decimals in any locale */
    va_end(ap);
    if (n >= 0 && (size_t)n >= sizeof small) {
        text = malloc((size_t)n + 1);
        if (text) {
            va_start(ap, fmt);
            eomb_vsnprintf(text, (size_t)n + 1, fmt, ap);
            va_end(ap);
        }
    }
    errno = 0;
    if (n < 0 || !text) {
        o->failed = 1;
        o->err = ENOMEM; /* the C locale or the text could not be had */
    } else if (fwrite(text, 1, (size_t)n, o->f) != (size_t)n) {
        o->failed = 1;
        o->err = errno ? errno : EIO;
    }
    if (text != small)
        free(text);
}

void vr_num(vr_out *o, double x)
{
    char buf[EOMB_NUMBER_MAX];
    if (!isfinite(x))
        x = 0; /* never reached by the writers; keeps the file parseable */
    if (fabs(x) < 1e-12)
        x = 0; /* no -0 and no round-off dust */
    /* C locale: a decimal comma would split the number in two (a comma is
     * white space in VRML) */
    if (eomb_fmt_double(buf, sizeof buf, x, 9) < 0) {
        o->failed = 1;
        o->err = ENOMEM;
    } else {
        vr_printf(o, "%s", buf);
    }
}

void vr_vec(vr_out *o, const double v[3])
{
    vr_num(o, v[0]);
    vr_printf(o, " ");
    vr_num(o, v[1]);
    vr_printf(o, " ");
    vr_num(o, v[2]);
}

void vr_string(vr_out *o, const char *s)
{
    vr_printf(o, "\"");
    for (; s && *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            vr_printf(o, "\\%c", c);
        else if (c < 0x20)
            vr_printf(o, " ");
        else
            vr_printf(o, "%c", c);
    }
    vr_printf(o, "\"");
}

double vr_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double vr_norm(const double a[3])
{
    return sqrt(vr_dot(a, a));
}

void vr_cross(const double a[3], const double b[3], double out[3])
{
    double r[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                   a[0] * b[1] - a[1] * b[0]};
    memcpy(out, r, sizeof r);
}

void vr_rotvec_matrix(const double r[3], double R[9])
{
    double th = vr_norm(r);
    if (th < 1e-300) {
        static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        memcpy(R, I, sizeof I);
        return;
    }
    double k[3] = {r[0] / th, r[1] / th, r[2] / th};
    double c = cos(th), s = sin(th), v = 1 - c;
    R[0] = c + k[0] * k[0] * v;
    R[1] = k[0] * k[1] * v - k[2] * s;
    R[2] = k[0] * k[2] * v + k[1] * s;
    R[3] = k[1] * k[0] * v + k[2] * s;
    R[4] = c + k[1] * k[1] * v;
    R[5] = k[1] * k[2] * v - k[0] * s;
    R[6] = k[2] * k[0] * v - k[1] * s;
    R[7] = k[2] * k[1] * v + k[0] * s;
    R[8] = c + k[2] * k[2] * v;
}

void vr_matrix_axis_angle(const double R[9], double out[4])
{
    /* Through the quaternion (Shepperd's choice of the largest component),
     * which stays accurate near 0 and near pi. */
    double tr = R[0] + R[4] + R[8];
    double q[4]; /* w, x, y, z */
    if (tr >= R[0] && tr >= R[4] && tr >= R[8]) {
        double s = sqrt(1 + tr) * 2;
        q[0] = 0.25 * s;
        q[1] = (R[7] - R[5]) / s;
        q[2] = (R[2] - R[6]) / s;
        q[3] = (R[3] - R[1]) / s;
    } else if (R[0] >= R[4] && R[0] >= R[8]) {
        double s = sqrt(1 + R[0] - R[4] - R[8]) * 2;
        q[0] = (R[7] - R[5]) / s;
        q[1] = 0.25 * s;
        q[2] = (R[1] + R[3]) / s;
        q[3] = (R[2] + R[6]) / s;
    } else if (R[4] >= R[8]) {
        double s = sqrt(1 + R[4] - R[0] - R[8]) * 2;
        q[0] = (R[2] - R[6]) / s;
        q[1] = (R[1] + R[3]) / s;
        q[2] = 0.25 * s;
        q[3] = (R[5] + R[7]) / s;
    } else {
        double s = sqrt(1 + R[8] - R[0] - R[4]) * 2;
        q[0] = (R[3] - R[1]) / s;
        q[1] = (R[2] + R[6]) / s;
        q[2] = (R[5] + R[7]) / s;
        q[3] = 0.25 * s;
    }
    if (q[0] < 0)
        for (int i = 0; i < 4; i++)
            q[i] = -q[i];
    double sn = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (sn < 1e-15) {
        out[0] = 0, out[1] = 0, out[2] = 1, out[3] = 0;
        return;
    }
    out[0] = q[1] / sn;
    out[1] = q[2] / sn;
    out[2] = q[3] / sn;
    out[3] = 2 * atan2(sn, q[0]);
}

void vr_align(const double a[3], const double b[3], double out[4])
{
    double ax[3];
    vr_cross(a, b, ax);
    double s = vr_norm(ax), c = vr_dot(a, b);
    if (s < 1e-12) {
        if (c > 0) {
            out[0] = 0, out[1] = 0, out[2] = 1, out[3] = 0;
            return;
        }
        /* Opposite: half a turn about any axis normal to a. */
        double t[3] = {1, 0, 0};
        if (fabs(a[0]) > 0.9)
            t[0] = 0, t[1] = 1;
        vr_cross(a, t, ax);
        s = vr_norm(ax);
        out[0] = ax[0] / s, out[1] = ax[1] / s, out[2] = ax[2] / s, out[3] = VR_PI;
        return;
    }
    out[0] = ax[0] / s, out[1] = ax[1] / s, out[2] = ax[2] / s;
    out[3] = atan2(s, c);
}
