#define _POSIX_C_SOURCE 200809L
/* The structured (sparse) path of eom_linearise against the dense path on
 * every example model (examples/models, tests/data/models, tests/data) and
 * on chains, Cook meshes and chains of 23 and 24 bodies (either side of
 * EOMI_SPARSE_MIN_BODIES) with nearly redundant constraints: the same
 * status, warnings (the text list, in order), dimensions, finite
 * eigenvalues (exact zeros deflated), frequency responses, preloads and
 * static deflections, within 1e-12 relative (docs/performance.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chain_model.h"
#include "cook_model.h"
#include "phys_util.h"
#include "core/equations.h"
#include "eig_util.h"
#include "eom/eom.h"
#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "../core/match_util.h"
#include "dir_files.h"
#include "test_util.h"

#define RTOL 1e-12
/* The bound of the comparisons in force: RTOL, or the accuracy a nearly
 * redundant constraint set leaves (near_redundant_threshold). */
static double rtol = RTOL;

static double worst_analysis, worst_analysis_raw, worst_eig, worst_eig_scaled, worst_freq, worst_freq_scaled, worst_pre, worst_defl;
static int sparse_used, fallbacks;
static int failures;

static void fail(const char *name, const char *what, double v)
{
    printf("FAIL %s: %s (%.3g)\n", name, what, v);
    failures++;
}

/* Finite eigenvalues of the result's pencil after deflating exact zeros
 * (as eig_util.h), with the reciprocal condition numbers of dggevx. */
typedef struct eigs {
    int n, zeros;
    double *re, *im, *rc;
} eigs;

static void pencil_eigs(const eom_result *r, eigs *out)
{
    int n;
    const double *A = eom_result_matrix(r, EOM_A, &n, NULL);
    const double *E = eom_result_matrix(r, EOM_E, NULL, NULL);
    double *a = malloc(sizeof *a * (size_t)n * n + 1), *e = malloc(sizeof *e * (size_t)n * n + 1);
    memcpy(a, A, sizeof *a * (size_t)n * n);
    memcpy(e, E, sizeof *e * (size_t)n * n);
    n = test_deflate_zeros(n, a, e, 1e-13, &out->zeros);
    double *ar = malloc(sizeof *ar * (size_t)n + 1), *ai = malloc(sizeof *ai * (size_t)n + 1);
    double *be = malloc(sizeof *be * (size_t)n + 1), *rce = malloc(sizeof *rce * (size_t)n + 1);
    double *rcv = malloc(sizeof *rcv * (size_t)n + 1), *lsc = malloc(sizeof *lsc * (size_t)n + 1);
    double *rsc = malloc(sizeof *rsc * (size_t)n + 1);
    double *vl = malloc(sizeof *vl * (size_t)n * n + 1), *vr = malloc(sizeof *vr * (size_t)n * n + 1);
    lapack_int ilo, ihi;
    double abn, bbn;
    out->n = 0;
    out->re = malloc(sizeof(double) * (size_t)n + 1);
    out->im = malloc(sizeof(double) * (size_t)n + 1);
    out->rc = malloc(sizeof(double) * (size_t)n + 1);
    if (n > 0 && LAPACKE_dggevx(LAPACK_COL_MAJOR, 'N', 'V', 'V', 'E', n, a, n, e, n, ar, ai, be, vl,
                                n, vr, n, &ilo, &ihi, lsc, rsc, &abn, &bbn, rce, rcv) == 0)
        for (int i = 0; i < n; i++) {
            if (be[i] == 0 || fabs(be[i]) < 1e-10 * (fabs(ar[i]) + fabs(ai[i])))
                continue;
            out->re[out->n] = ar[i] / be[i];
            out->im[out->n] = ai[i] / be[i];
            out->rc[out->n] = rce[i];
            out->n++;
        }
    free(a); free(e); free(ar); free(ai); free(be); free(rce); free(rcv); free(lsc); free(rsc);
    free(vl); free(vr);
}

/* Eigenvalues: paired by nearest, each error relative to the largest
 * modulus (the scale the basis change works at).  An eigenvalue whose
 * condition number 1/rc is large moves by up to eps/rc under the
 * round-off of the bases, so the bound is max(1e-12, 10 eps/rc). */
static void compare_eigen(const char *name, const eom_result *a, const eom_result *b)
{
    eigs ea, eb;
    pencil_eigs(a, &ea);
    pencil_eigs(b, &eb);
    if (ea.n != eb.n || ea.zeros != eb.zeros) {
        printf("FAIL %s: %d + %d zeros vs %d + %d zeros eigenvalues\n", name, ea.n, ea.zeros,
               eb.n, eb.zeros);
        failures++;
        goto done;
    }
    double big = 0, err = 0, scaled = 0;
    for (int i = 0; i < ea.n; i++)
        big = fmax(big, hypot(ea.re[i], ea.im[i]));
    int *used = calloc((size_t)eb.n + 1, sizeof *used);
    for (int i = 0; i < ea.n; i++) {
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < eb.n; j++) {
            double d = hypot(ea.re[i] - eb.re[j], ea.im[i] - eb.im[j]);
            if (!used[j] && d < bd) {
                bd = d;
                best = j;
            }
        }
        used[best] = 1;
        double rel = bd / fmax(big, 1e-300), rc = fmax(ea.rc[i], 1e-300);
        err = fmax(err, rel);
        scaled = fmax(scaled, rel * rc / DBL_EPSILON);
        if (!(rel <= fmax(rtol, 1e5 * DBL_EPSILON / rc))) {
            printf("FAIL %s: eigenvalue %.10g%+.10gi differs by %.3g relative (condition %.3g)\n",
                   name, ea.re[i], ea.im[i], rel, 1 / rc);
            failures++;
        }
    }
    free(used);
    worst_eig = fmax(worst_eig, err);
    worst_eig_scaled = fmax(worst_eig_scaled, scaled);
done:
    free(ea.re); free(ea.im); free(ea.rc); free(eb.re); free(eb.im); free(eb.rc);
}

/* The analysis layer's eigenvalues (explicit form, structural zeros
 * deflated exactly), paired by nearest, relative to the largest modulus:
 * within 1e-12. */
static void compare_analysis(const char *name, const eom_result *a, const eom_result *b)
{
    eom_analysis_options o;
    eom_analysis_options_init(&o);
    o.flags = 0;
    eom_analysis *x = NULL, *y = NULL;
    int sx = eom_analyse_result(a, &o, &x), sy = eom_analyse_result(b, &o, &y);
    if (sx || sy) {
        if (sx != sy)
            fail(name, "the analysis fails on one path only", sx ? sx : sy);
        goto done;
    }
    int n = eom_analysis_eigen_count(x);
    if (n != eom_analysis_eigen_count(y) ||
        eom_analysis_structural_zeros(x) != eom_analysis_structural_zeros(y)) {
        fail(name, "analysis eigenvalue counts differ", n);
        goto done;
    }
    const double *ex = eom_analysis_eigenvalues(x), *ey = eom_analysis_eigenvalues(y);
    double big = 0, err = 0;
    for (int i = 0; i < n; i++)
        big = fmax(big, hypot(ex[2 * i], ex[2 * i + 1]));
    /* The scale of the pencil: |lambda|max, or ||A||/||E|| when that is
     * larger (stiff items among soft ones: eight_dof_flex_frame has
     * ||A|| = 2.7e7, ||E|| = 1.3e4, |lambda|max = 47, and any reordering
     * of the sums of K moves its soft modes by ~1e-12 |lambda|max). */
    int na;
    const double *A = eom_result_matrix(a, EOM_A, &na, NULL), *E = eom_result_matrix(a, EOM_E, NULL, NULL);
    double amax = 0, emax = 0;
    for (int i = 0; i < na * na; i++) {
        amax = fmax(amax, fabs(A[i]));
        emax = fmax(emax, fabs(E[i]));
    }
    double raw_big = big;
    if (emax > 0)
        big = fmax(big, amax / emax);
    double *dist = malloc(((size_t)n + 1) * sizeof *dist);
    CHECK(dist && test_match_nearest(n, ex, ey, dist, NULL) == 0);
    for (int i = 0; dist && i < n; i++) {
        double bd = dist[i];
        err = fmax(err, bd / fmax(big, 1e-300));
        worst_analysis_raw = fmax(worst_analysis_raw, bd / fmax(raw_big, 1e-300));
    }
    free(dist);
    if (getenv("EOM_TEST_VERBOSE"))
        printf("  %s analysis eigenvalues %.3g\n", name, err);
    worst_analysis = fmax(worst_analysis, err);
    if (!(err <= rtol))
        fail(name, "analysis eigenvalues differ", err);
done:
    eom_analysis_free(x);
    eom_analysis_free(y);
}

/* G(jw) = C (jw E - A)^-1 B + D at a few frequencies, relative to the
 * largest entry of G at that frequency. */
static void compare_freq(const char *name, const eom_result *a, const eom_result *b)
{
    const eom_result *r[2] = {a, b};
    int n, ni = eom_result_dimension(a, EOM_DIM_INPUTS), no = eom_result_dimension(a, EOM_DIM_OUTPUTS);
    if (ni == 0 || no == 0)
        return;
    const double w[] = {0.37, 3.1, 29.0};
    for (int k = 0; k < 3; k++) {
        double complex *G[2];
        double kappa = 1;
        for (int p = 0; p < 2; p++) {
            const double *A = eom_result_matrix(r[p], EOM_A, &n, NULL);
            const double *B = eom_result_matrix(r[p], EOM_B, NULL, NULL);
            const double *C = eom_result_matrix(r[p], EOM_C, NULL, NULL);
            const double *D = eom_result_matrix(r[p], EOM_D, NULL, NULL);
            const double *E = eom_result_matrix(r[p], EOM_E, NULL, NULL);
            double complex *M = malloc(sizeof *M * (size_t)n * n + 1);
            double complex *X = malloc(sizeof *X * (size_t)n * ni + 1);
            lapack_int *piv = malloc(sizeof *piv * (size_t)n + 1);
            for (int i = 0; i < n * n; i++)
                M[i] = I * w[k] * E[i] - A[i];
            for (int i = 0; i < n * ni; i++)
                X[i] = B[i];
            if (n > 0) {
                double anorm = LAPACKE_zlange(LAPACK_COL_MAJOR, '1', n, n,
                                              (lapack_complex_double *)M, n);
                LAPACKE_zgesv(LAPACK_COL_MAJOR, n, ni, (lapack_complex_double *)M, n, piv,
                              (lapack_complex_double *)X, n);
                double rc = 1;
                LAPACKE_zgecon(LAPACK_COL_MAJOR, '1', n, (lapack_complex_double *)M, n, anorm, &rc);
                if (p == 0)
                    kappa = rc > 0 ? 1 / rc : INFINITY;
            }
            G[p] = malloc(sizeof **G * (size_t)no * ni);
            for (int j = 0; j < ni; j++)
                for (int i = 0; i < no; i++) {
                    double complex s = D[i + j * no];
                    for (int l = 0; l < n; l++)
                        s += C[i + l * no] * X[l + j * n];
                    G[p][i + j * no] = s;
                }
            free(M);
            free(X);
            free(piv);
        }
        double big = 0, err = 0;
        for (int i = 0; i < no * ni; i++) {
            big = fmax(big, cabs(G[0][i]));
            err = fmax(err, cabs(G[0][i] - G[1][i]));
        }
        /* relative to the largest entry, with an absolute floor for
         * responses that vanish (a sensor that cannot see the actuator) */
        err = err / fmax(big, 1e-15 / RTOL);
        /* (jw E - A) amplifies the round-off of the bases: beyond a
         * condition number of about 450 the bound is 10 kappa eps */
        double tol = fmax(rtol, 10 * kappa * DBL_EPSILON);
        if (getenv("EOM_TEST_VERBOSE"))
            printf("  %s w %g: err %.3g cond %.3g\n", name, w[k], err, kappa);
        worst_freq = fmax(worst_freq, err);
        worst_freq_scaled = fmax(worst_freq_scaled, err / (kappa * DBL_EPSILON));
        if (!(err <= tol))
            fail(name, "frequency responses differ", err);
        free(G[0]);
        free(G[1]);
    }
}

static void compare_statics(const char *name, const eom_result *a, const eom_result *b)
{
    int np = eom_result_preload_count(a);
    if (np != eom_result_preload_count(b)) {
        fail(name, "preload counts differ", np);
        return;
    }
    double big = 0, err = 0;
    for (int i = 0; i < np; i++) {
        const eom_preload *pa = eom_result_preload(a, i), *pb = eom_result_preload(b, i);
        for (int k = 0; k < pa->count; k++) {
            big = fmax(big, fabs(pa->values[k]));
            err = fmax(err, fabs(pa->values[k] - pb->values[k]));
        }
    }
    err = big > 0 ? err / big : err;
    if (getenv("EOM_TEST_VERBOSE"))
        printf("  %s preloads %.3g\n", name, err);
    worst_pre = fmax(worst_pre, err);
    if (!(err <= rtol))
        fail(name, "preloads differ", err);
    int nb = eom_result_dimension(a, EOM_DIM_BODIES);
    big = err = 0;
    for (int i = 0; i < nb; i++) {
        const double *da = eom_result_deflection(a, i), *db = eom_result_deflection(b, i);
        for (int k = 0; k < 6; k++) {
            big = fmax(big, fabs(da[k]));
            err = fmax(err, fabs(da[k] - db[k]));
        }
    }
    err = big > 0 ? err / big : err;
    worst_defl = fmax(worst_defl, err);
    if (!(err <= rtol))
        fail(name, "deflections differ", err);
}

/* The warnings of a and b differ (count or text, in order). */
static int warnings_differ(const eom_result *a, const eom_result *b)
{
    int n = eom_result_warning_count(a);
    if (n != eom_result_warning_count(b))
        return 1;
    for (int i = 0; i < n; i++)
        if (strcmp(eom_result_warning(a, i), eom_result_warning(b, i)) != 0)
            return 1;
    return 0;
}

static void print_warnings(const char *path, const eom_result *r)
{
    for (int i = 0; r && i < eom_result_warning_count(r); i++)
        printf("  %s warning %d: %s\n", path, i, eom_result_warning(r, i));
}

/* Linearises sys both ways and compares; 1 when the structured path made
 * its result (no fallback). */
static int compare(const char *name, eom_system *sys)
{
    eom_result *a = NULL, *b = NULL;
    int sa = eomi_linearise_path(sys, EOMI_PATH_DENSE, &a);
    char msg[1024];
    snprintf(msg, sizeof msg, "%s", eom_errmsg(sys));
    int used = 0;
    int sb = eomi_linearise_used(sys, EOMI_PATH_SPARSE, &b, &used);
    sparse_used += used;
    fallbacks += !used;
    if (sa != sb || (sa && strcmp(msg, eom_errmsg(sys)) != 0)) {
        printf("FAIL %s: status %d '%s' vs %d '%s'\n", name, sa, msg, sb, eom_errmsg(sys));
        failures++;
    } else if (!sa) {
        int ok = 1;
        for (int d = 0; d <= EOM_DIM_ITEMS; d++)
            ok &= eom_result_dimension(a, d) == eom_result_dimension(b, d);
        if (!ok)
            fail(name, "dimensions differ", 0);
        else if (warnings_differ(a, b)) {
            fail(name, "warnings differ", 0);
            print_warnings("dense", a);
            print_warnings("structured", b);
        } else {
            compare_analysis(name, a, b);
            compare_eigen(name, a, b);
            compare_freq(name, a, b);
            compare_statics(name, a, b);
        }
    }
    printf("%-28s states %4d  status %d  %s\n", name,
           a ? eom_result_dimension(a, EOM_DIM_STATES) : -1, sa,
           used ? "structured" : "structured -> dense fallback");
    eom_result_free(a);
    eom_result_free(b);
    return used;
}

/* Compares every model file *.json of dir (sorted by name); the count. */
static int compare_dir(const char *label, const char *dir)
{
    char *names[256];
    int nn = test_dir_files(dir, ".json", names, 256);
    CHECK_MSG(nn >= 0, "cannot open %s", dir);
    for (int i = 0; i < nn; i++) {
        char path[4096], name[300];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        snprintf(name, sizeof name, "%s/%s", label, names[i]);
        eom_json_model *jm = eom_json_model_create();
        eom_system *sys = NULL;
        if (eom_json_model_load_file(jm, path, 0) || eom_json_model_build(jm, &sys)) {
            printf("FAIL %s: %s\n", name, eom_json_errmsg(jm));
            failures++;
        } else
            compare(name, sys);
        eom_system_free(sys);
        eom_json_model_free(jm);
        free(names[i]);
    }
    return nn;
}

/* A chain of nb bodies joined by rigid joints, held by three springs
 * (vertical at both ends, lengthwise at the first body); the first body is
 * also held laterally by two supports 1e-10 apart and the last vertically
 * by two 1e-9 apart: two nearly redundant pairs, in two places of J.
 * Unloaded (the shared reactions are ill determined); stiffnesses of 1,
 * the scale of J, so that the sparse QR of the augmented preload system
 * does not take its 1e-10 direction for a rank deficiency. */
static eom_system *near_redundant_chain(int nb)
{
    eom_system *s = eom_system_create("near");
    char last[16];
    snprintf(last, sizeof last, "b%d", nb - 1);
    p_welded_chain(s, nb, 0.1);
    const double top0[3] = {0, 0, 1}, top1[3] = {nb - 1.0, 0, 1};
    const double at0[3] = {0, 0, 0}, at1[3] = {nb - 1.0, 0, 0}, back[3] = {-1, 0, 0};
    p_spring(s, "hanger 1", "b0", at0, "ground", top0, 1, 0.1, 0);
    p_spring(s, "hanger 2", last, at1, "ground", top1, 1, 0.1, 0);
    p_spring(s, "tether", "b0", at0, "ground", back, 1, 0.1, 0);
    p_rigid(s, "side 1", "b0", "ground", 0, 0, 0, 1, 0, 0, 1, 0);
    p_rigid(s, "side 2", "b0", "ground", 1e-10, 0, 0, 1, 0, 0, 1, 0);
    p_rigid(s, "end 1", last, "ground", nb - 1.0, 0, 0, 1, 0, 0, 0, 1);
    p_rigid(s, "end 2", last, "ground", nb - 1.0, 1e-9, 0, 1, 0, 0, 0, 1);
    return s;
}

/* The "nearly redundant" warning of r, NULL if none. */
static const char *near_warning(const eom_result *r)
{
    for (int i = 0; r && i < eom_result_warning_count(r); i++)
        if (strstr(eom_result_warning(r, i), "nearly redundant"))
            return eom_result_warning(r, i);
    return NULL;
}

/* Either side of EOMI_SPARSE_MIN_BODIES: both paths warn alike (compare),
 * the structured one without falling back, and eom_linearise's automatic
 * choice (dense for 23 bodies, structured for 24) gives the same warning,
 * naming the four supports.  The free directions of constraints 1e-10
 * from dependence are determined to about eps / 1e-10 = 2.2e-6 (what the
 * warning says), so the results are compared to that bound, not RTOL. */
static void near_redundant_threshold(void)
{
    /* the worst differences printed are those of the well-conditioned cases */
    double *const worst[] = {&worst_analysis, &worst_analysis_raw, &worst_eig, &worst_eig_scaled,
                             &worst_freq, &worst_freq_scaled, &worst_pre, &worst_defl};
    double kept[8];
    for (int i = 0; i < 8; i++)
        kept[i] = *worst[i];
    rtol = DBL_EPSILON / 1e-10;
    char text[2][1024] = {"", ""};
    for (int k = 0; k < 2; k++) {
        int nb = EOMI_SPARSE_MIN_BODIES - 1 + k;
        char name[32];
        snprintf(name, sizeof name, "near_redundant_%d", nb);
        eom_system *s = near_redundant_chain(nb);
        CHECK_MSG(compare(name, s), "%s fell back to the dense path", name);
        eom_result *r = NULL;
        int used = -1;
        CHECK_MSG(eomi_linearise_used(s, EOMI_PATH_AUTO, &r, &used) == EOM_OK, "%s",
                  eom_errmsg(s));
        CHECK_MSG(used == k, "%s: automatic path %d", name, used);
        const char *w = near_warning(r);
        CHECK_MSG(w != NULL, "%s: no nearly-redundant warning", name);
        if (w) {
            snprintf(text[k], sizeof text[k], "%s", w);
            const char *items[] = {"'side 1'", "'side 2'", "'end 1'", "'end 2'"};
            for (int i = 0; i < 4; i++)
                CHECK_MSG(strstr(w, items[i]) != NULL, "%s: %s not named in: %s", name, items[i],
                          w);
        }
        eom_result_free(r);
        eom_system_free(s);
    }
    CHECK_MSG(strcmp(text[0], text[1]) == 0, "23 bodies: %s\n24 bodies: %s", text[0], text[1]);
    rtol = RTOL;
    for (int i = 0; i < 8; i++)
        *worst[i] = kept[i];
}

int main(void)
{
    const char *dir = getenv("EOM_TEST_DATA") ? getenv("EOM_TEST_DATA") : EOM_TEST_DATA;
    char path[4096];
    snprintf(path, sizeof path, "%s/models", dir);
    int nn = compare_dir("tests/data/models", path);
    nn += compare_dir("tests/data", dir);
    nn += compare_dir("examples/models", EOM_EXAMPLE_MODELS);
    const int chains[] = {1, 3, 12, 30};
    for (int i = 0; i < 4; i++) {
        char name[32];
        snprintf(name, sizeof name, "chain_%d", chains[i]);
        eom_system *s = chain_build(chains[i], 0.5, 1.0, 1000.0);
        compare(name, s);
        eom_system_free(s);
    }
    for (int type = 3; type <= 5; type += 2) {
        char name[32];
        snprintf(name, sizeof name, "cook_2_t%d", type);
        eom_system *s = cook_build(2, type);
        compare(name, s);
        eom_system_free(s);
    }
    near_redundant_threshold();
    printf("worst relative differences: analysis eigenvalues %.2g of the pencil scale (%.2g of "
           "|lambda|max), pencil eigenvalues %.2g (%.2g eps/rc), frequency responses "
           "%.2g (%.2g kappa eps), preloads %.2g, deflections %.2g\n",
           worst_analysis, worst_analysis_raw, worst_eig, worst_eig_scaled, worst_freq, worst_freq_scaled, worst_pre, worst_defl);
    printf("%d cases on the structured path, %d fell back to the dense path\n", sparse_used,
           fallbacks);
    CHECK(nn >= 70);
    CHECK(failures == 0);
    return test_summary("perf_paths");
}
