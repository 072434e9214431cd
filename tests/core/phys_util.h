/* Test helpers for the physics tests of the core engine: small builders,
 * the frequency response computed here (not by libeom's analysis layer)
 * and eigenvalue summaries.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_PHYS_UTIL_H
#define EOM_TEST_PHYS_UTIL_H

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eig_util.h"
#include "eom/eom.h"
#include "test_util.h"

/* eom_linearise(s) with its status checked: the result, or NULL when it
 * failed (a failed check, said with what, printf-style, and eom_errmsg)
 * and then s is freed, so that the caller only returns. */
__attribute__((format(printf, 2, 3))) static inline eom_result *p_linearised(eom_system *s,
                                                                            const char *what, ...)
{
    eom_result *r = NULL;
    int st = eom_linearise(s, &r);
    char where[256] = "";
    if (st != EOM_OK) {
        va_list ap;
        va_start(ap, what);
        vsnprintf(where, sizeof where, what, ap);
        va_end(ap);
    }
    CHECK_MSG(st == EOM_OK, "%s: %s", where, eom_errmsg(s));
    if (st != EOM_OK)
        eom_system_free(s);
    return st == EOM_OK ? r : NULL;
}

static inline void pv3(double d[3], double x, double y, double z)
{
    d[0] = x;
    d[1] = y;
    d[2] = z;
}

static inline int p_body(eom_system *s, const char *name, double m, double x, double y, double z,
                         double ixx, double iyy, double izz)
{
    eom_body_desc b;
    eom_body_init(&b);
    b.name = name;
    b.mass = m;
    pv3(b.location, x, y, z);
    pv3(b.momentsofinertia, ixx, iyy, izz);
    return eom_add_body(s, &b);
}

static inline int p_weight(eom_system *s, const char *body, double gx, double gy, double gz)
{
    eom_weight_desc w;
    eom_weight_init(&w);
    w.body = body;
    pv3(w.g, gx, gy, gz);
    return eom_add_weight(s, &w);
}

static inline int p_spring(eom_system *s, const char *name, const char *b1, const double l1[3],
                           const char *b2, const double l2[3], double k, double c, int twist)
{
    eom_spring_desc d;
    eom_spring_init(&d);
    d.name = name;
    d.body1 = b1;
    d.body2 = b2;
    memcpy(d.location1, l1, sizeof d.location1);
    memcpy(d.location2, l2, sizeof d.location2);
    d.stiffness = k;
    d.damping = c;
    d.twist = twist;
    return eom_add_spring(s, &d);
}

static inline int p_rigid(eom_system *s, const char *name, const char *b1, const char *b2,
                          double x, double y, double z, int forces, int moments, double ax,
                          double ay, double az)
{
    eom_rigid_point_desc d;
    eom_rigid_point_init(&d);
    d.name = name;
    d.body1 = b1;
    d.body2 = b2;
    pv3(d.location, x, y, z);
    d.forces = forces;
    d.moments = moments;
    if (ax != 0 || ay != 0 || az != 0)
        pv3(d.axis, ax, ay, az);
    return eom_add_rigid_point(s, &d);
}

/* Bodies "b0" ... "b<nb-1>" of unit mass and moments of inertia inertia,
 * one metre apart along x, each welded to the one before by a rigid joint
 * halfway. */
static inline void p_welded_chain(eom_system *s, int nb, double inertia)
{
    char name[2][16];
    for (int i = 0; i < nb; i++) {
        snprintf(name[0], sizeof name[0], "b%d", i);
        p_body(s, name[0], 1, i, 0, 0, inertia, inertia, inertia);
        if (i > 0) {
            snprintf(name[1], sizeof name[1], "b%d", i - 1);
            p_rigid(s, NULL, name[0], name[1], i - 0.5, 0, 0, 3, 3, 0, 0, 0);
        }
    }
}

/* The preload of the item called name (NULL if none). */
static inline const eom_preload *p_preload(const eom_result *r, const char *name)
{
    for (int i = 0; i < eom_result_preload_count(r); i++) {
        const eom_preload *p = eom_result_preload(r, i);
        if (p && p->name && strcmp(p->name, name) == 0)
            return p;
    }
    return NULL;
}

/* Warnings that would mean a wrong model: a best-guess preload (singular
 * static problem) or redundant constraints.  (That the membrane's
 * preloads follow from its stiffness - statically indeterminate - is
 * expected and only informative.) */
static inline int p_bad_warnings(const eom_result *r)
{
    int n = 0;
    for (int i = 0; i < eom_result_warning_count(r); i++) {
        const char *w = eom_result_warning(r, i);
        if (strstr(w, "best guess") || strstr(w, "redundant")) {
            fprintf(stderr, "warning: %s\n", w);
            n++;
        }
    }
    return n;
}

/* G(jw) = C (jw E - A)^{-1} B + D, ny x nu column-major into G; returns 0
 * on success.  The solve equilibrates and refines (zgesvx): a plain LU of
 * the full car's jw E - A near 1.7 times its largest root was 1e-10 off
 * (against the same solve in 30 digits), the level at which
 * test_coordinates compares two linearisations.  rcond (or NULL): the
 * solve's reciprocal condition number of the equilibrated jw E - A, for a
 * comparison where the solve itself is only about eps / rcond accurate. */
static inline int p_freq_response_cond(const eom_result *r, double w, double complex *G,
                                       double *rcond_out)
{
    int n, nu, ny;
    const double *A = eom_result_matrix(r, EOM_A, &n, NULL);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    const double *B = eom_result_matrix(r, EOM_B, NULL, &nu);
    const double *C = eom_result_matrix(r, EOM_C, &ny, NULL);
    const double *D = eom_result_matrix(r, EOM_D, NULL, NULL);
    if (n <= 0 || nu <= 0 || ny <= 0)
        return -1;
    size_t nn = (size_t)n * n;
    lapack_complex_double *M = malloc(sizeof *M * (2 * nn + 2 * (size_t)n * nu));
    lapack_complex_double *F = M + nn, *Bc = F + nn, *X = Bc + (size_t)n * nu;
    double *rs = malloc(sizeof *rs * (2 * (size_t)n + 2 * (size_t)nu)), *cs = rs + n;
    double *ferr = cs + n, *berr = ferr + nu, rcond, growth;
    lapack_int *piv = malloc(sizeof *piv * (size_t)n);
    char equed = 'N';
    for (size_t i = 0; i < nn; i++)
        M[i] = I * w * E[i] - A[i];
    for (int i = 0; i < n * nu; i++)
        Bc[i] = B[i];
    int info = LAPACKE_zgesvx(LAPACK_COL_MAJOR, 'E', 'N', n, nu, M, n, F, n, piv, &equed, rs, cs,
                              Bc, n, X, n, &rcond, ferr, berr, &growth);
    if (info == n + 1)
        info = 0; /* rcond below eps: the solution is still computed */
    if (info == 0)
        for (int j = 0; j < nu; j++)
            for (int i = 0; i < ny; i++) {
                double complex g = D[i + j * ny];
                for (int k = 0; k < n; k++)
                    g += C[i + k * ny] * X[k + j * n];
                G[i + j * ny] = g;
            }
    if (rcond_out)
        *rcond_out = rcond;
    free(M);
    free(rs);
    free(piv);
    return info;
}

static inline int p_freq_response(const eom_result *r, double w, double complex *G)
{
    return p_freq_response_cond(r, w, G, NULL);
}

/* Largest real part of the finite eigenvalues of the result after exact
 * zero eigenvalues are deflated (number of remaining eigenvalues in *n). */
static inline double p_max_real(const eom_result *r, test_eig *ev)
{
    int removed;
    test_eigenvalues_deflated(r, 0, 1e-13, ev, &removed);
    double m = -INFINITY;
    for (int i = 0; i < ev->n; i++)
        m = fmax(m, ev->re[i]);
    return m;
}

/* Checks that the expected eigenvalue (re, im) is among ev to rtol of its
 * modulus (plus atol). */
#define CHECK_EIG(ev, re_, im_, rtol, atol)                                    \
    do {                                                                       \
        double er_ = (re_), ei_ = (im_);                                       \
        int j_ = test_nearest((ev), er_, ei_);                                 \
        double d_ = j_ < 0 ? INFINITY : hypot((ev)->re[j_] - er_, (ev)->im[j_] - ei_); \
        CHECK_MSG(d_ <= (rtol) * hypot(er_, ei_) + (atol),                     \
                  "expected eigenvalue %.15g%+.15gi, nearest %.15g%+.15gi", er_, ei_, \
                  j_ < 0 ? NAN : (ev)->re[j_], j_ < 0 ? NAN : (ev)->im[j_]); \
    } while (0)

/* Complex values agree to rtol of |b|. */
#define CHECK_CCLOSE(a, b, rtol)                                               \
    do {                                                                       \
        double complex ca_ = (a), cb_ = (b);                                   \
        CHECK_MSG(cabs(ca_ - cb_) <= (rtol) * cabs(cb_),                       \
                  "%s = %.15g%+.15gi, expected %.15g%+.15gi", #a, creal(ca_), cimag(ca_), \
                  creal(cb_), cimag(cb_));                                     \
    } while (0)

#endif
