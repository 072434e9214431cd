/* libeom core: small vector helpers and the geometry shared by item types.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "core/model.h"

void v3_sub(const double a[3], const double b[3], double out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = a[i] - b[i];
}

void v3_cross(const double a[3], const double b[3], double out[3])
{
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                   a[0] * b[1] - a[1] * b[0]};
    memcpy(out, c, sizeof c);
}

double v3_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* |a| by the sum over its largest modulus, for v3_norm. */
static double v3_norm_scaled(const double a[3], double plain)
{
    double top = fmax(fabs(a[0]), fmax(fabs(a[1]), fabs(a[2])));
    if (!(top >= DBL_MIN && top <= DBL_MAX))
        return plain; /* zero, subnormal (too few digits for a direction: an
                       * axis of 1e-320 stays "zero"), a NaN or an infinity */
    double b[3] = {a[0] / top, a[1] / top, a[2] / top};
    return top * sqrt(v3_dot(b, b));
}

/* The plain sum of squares, or where it overflowed or underflowed the sum
 * scaled by the largest modulus: lengths past 1e154 made every line
 * item's length infinite, and so "zero" (it was compared with its ends'
 * infinite norms), lengths below 1e-162 made it 0. */
double v3_norm(const double a[3])
{
    double ss = v3_dot(a, a);
    if (ss >= 0x1p-900 && ss <= DBL_MAX)
        return sqrt(ss);
    if (a[0] == 0.0 && a[1] == 0.0 && a[2] == 0.0)
        return 0.0; /* the common case out of the range: no scaling */
    return v3_norm_scaled(a, sqrt(ss));
}

void skew3(const double a[3], double S[9])
{
    /* column-major: S[i + 3j] */
    S[0] = 0;     S[3] = -a[2]; S[6] = a[1];
    S[1] = a[2];  S[4] = 0;     S[7] = -a[0];
    S[2] = -a[1]; S[5] = a[0];  S[8] = 0;
}

void sym3_eigenvalues(const double A[9], double ev[3])
{
    /* Cyclic Jacobi rotations: a handful of sweeps reach round-off. */
    double a[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            a[i][j] = 0.5 * (A[i + 3 * j] + A[j + 3 * i]);
    for (int sweep = 0; sweep < 50; sweep++) {
        double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
        if (off == 0.0)
            break;
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                /* negligible against the diagonal: zero it, or the sweeps
                 * run to the limit on round-off (10% of the bicycle's time) */
                if (fabs(a[p][q]) <= 1e-3 * DBL_EPSILON * (fabs(a[p][p]) + fabs(a[q][q])))
                    a[p][q] = a[q][p] = 0.0;
                if (a[p][q] == 0.0)
                    continue;
                double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 3; k++) {
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; k++) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                a[p][q] = a[q][p] = 0.0; /* what the rotation was chosen for */
            }
    }
    double d[3] = {a[0][0], a[1][1], a[2][2]};
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (d[j] < d[i]) {
                double t = d[i];
                d[i] = d[j];
                d[j] = t;
            }
    memcpy(ev, d, sizeof d);
}

void normal_basis(const double u[3], double nu[2][3])
{
    /* Start from the global axis least aligned with u, so the basis is
     * well conditioned and deterministic. */
    int k = 0;
    for (int i = 1; i < 3; i++)
        if (fabs(u[i]) < fabs(u[k]))
            k = i;
    double e[3] = {0, 0, 0};
    e[k] = 1.0;
    double t[3];
    v3_cross(u, e, t);
    double n = v3_norm(t);
    for (int i = 0; i < 3; i++)
        nu[0][i] = t[i] / n;
    v3_cross(u, nu[0], nu[1]); /* u . (nu1 x nu2) = +1 */
}

int selection_rows(int k, const double u[3], const double nu[2][3], double rows[3][3])
{
    memset(rows, 0, 9 * sizeof(double));
    switch (k) {
    case 3:
        for (int i = 0; i < 3; i++)
            rows[i][i] = 1.0;
        break;
    case 2:
        memcpy(rows[0], nu[0], sizeof rows[0]);
        memcpy(rows[1], nu[1], sizeof rows[1]);
        break;
    case 1: memcpy(rows[0], u, sizeof rows[0]); break;
    default: break;
    }
    return k;
}

/* G_j = [S_f, -S_f [r]x; 0, S_m] for one body, scaled by sign. */
static void body_rows(const citem *ci, const double r[3], double sign, double G[][6])
{
    double R[9];
    skew3(r, R);
    for (int i = 0; i < ci->nf; i++) {
        for (int c = 0; c < 3; c++) {
            G[i][c] = sign * ci->sf[i][c];
            /* (-S_f [r]x)_{ic} = -sum_k sf[i][k] R[k + 3c] */
            double s = 0;
            for (int k = 0; k < 3; k++)
                s += ci->sf[i][k] * R[k + 3 * c];
            G[i][3 + c] = -sign * s;
        }
    }
    for (int i = 0; i < ci->nm; i++)
        for (int c = 0; c < 3; c++) {
            G[ci->nf + i][c] = 0.0;
            G[ci->nf + i][3 + c] = sign * ci->sm[i][c];
        }
}

void point_line_rows(citem *ci, double sign2)
{
    ci->nrows = ci->nf + ci->nm;
    body_rows(ci, ci->r[0], 1.0, ci->G[0]);
    body_rows(ci, ci->r[1], sign2, ci->G[1]);
}

void eomi_point_radii(const eomi_model *m, citem *ci, const double loc[3])
{
    for (int b = 0; b < 2; b++) {
        memcpy(ci->loc[b], loc, sizeof ci->loc[b]);
        const double *c = ci->body[b] < m->nbody ? m->bodies[ci->body[b]].loc : (double[3]){0, 0, 0};
        v3_sub(ci->loc[b], c, ci->r[b]);
    }
}

/* Checks a direction field: given, finite (checked already), non-zero. */
int eomi_unit_axis(eomi_model *m, citem *ci, const char *field, const double a[3], double u[3])
{
    if (isnan(a[0]))
        return eomi_field_error(m, ci, EOM_ERR_AXIS, field,
                                "an axis is needed when forces or moments is 1 or 2");
    double n = v3_norm(a);
    if (n == 0.0)
        return eomi_field_error(m, ci, EOM_ERR_AXIS, field, "the axis has zero length");
    for (int i = 0; i < 3; i++)
        u[i] = a[i] / n;
    return EOM_OK;
}

double eomi_model_extent(const eomi_model *m)
{
    double c[3] = {0, 0, 0}, len = 0, d[3];
    for (int b = 0; b < m->nbody; b++)
        for (int i = 0; i < 3; i++)
            c[i] += m->bodies[b].loc[i] / m->nbody;
    for (int b = 0; b < m->nbody; b++) {
        v3_sub(m->bodies[b].loc, c, d);
        len = fmax(len, v3_norm(d));
    }
    for (int i = 0; i < m->nitems; i++)
        for (int b = 0; b < m->items[i].nb; b++) {
            v3_sub(m->items[i].loc[b], c, d);
            len = fmax(len, v3_norm(d));
        }
    return len;
}
