/* libeom linear algebra: picking independent rows in order.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "linalg/la.h"

double la_row_norm(int k, const double *r, int ld)
{
    return la_norm_pair(k, r, (size_t)ld, 0, NULL, 0);
}

int la_norm_plain(double norm) { return norm == 0.0 || (norm >= 0x1p-450 && norm <= DBL_MAX); }

void la_orthogonalise(int k, int np, const double *Q, double *v)
{
    for (int pass = 0; pass < 2; pass++)
        for (int c = 0; c < np; c++) {
            double d = 0;
            for (int j = 0; j < k; j++)
                d += Q[j + (size_t)c * k] * v[j];
            for (int j = 0; j < k; j++)
                v[j] -= d * Q[j + (size_t)c * k];
        }
}

void la_pick_rows(int n, int k, const double *R, int ld, const char *skip, double rtol, int need,
                  int *pick, int *np, int *dep, double *Q, double *v)
{
    for (int i = 0; i < n && *np < need; i++) {
        if (skip && skip[i])
            continue;
        for (int j = 0; j < k; j++)
            v[j] = R[i + (size_t)j * ld];
        double len = la_row_norm(k, v, 1);
        la_orthogonalise(k, *np, Q, v);
        double rest = la_row_norm(k, v, 1);
        if (!(rest > rtol * len)) {
            if (dep)
                dep[i] = 1;
            continue;
        }
        for (int j = 0; j < k; j++)
            Q[j + (size_t)*np * k] = v[j] / rest;
        pick[(*np)++] = i;
    }
}
