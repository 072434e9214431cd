/* Variants of a model file that must have its eigenvalues: the status and
 * the eigenvalues of a model text, and their comparison with the file's
 * (test_item_order.c, test_split_body.c).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_VARIANT_COMPARE_H
#define EOM_TEST_VARIANT_COMPARE_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/match_util.h"
#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "test_util.h"

/* What a model text gives: the status of loading, building, linearising
 * and analysing it, its eigenvalues (malloc'd, n of them) and whether the
 * system warned that a warning text began with warned_prefix (NULL: not
 * asked). */
typedef struct variant_eigs {
    int status, n, warned;
    double *lambda;
} variant_eigs;

static inline int variant_warned(const eom_system *s, const char *prefix)
{
    for (int i = 0; prefix && i < eom_warning_count(s); i++)
        if (strncmp(eom_warning(s, i), prefix, strlen(prefix)) == 0)
            return 1;
    return 0;
}

/* The same for a system (kept: the caller frees it). */
static inline variant_eigs variant_system_eigenvalues(eom_system *s, int coordinates,
                                                      const char *warned_prefix)
{
    variant_eigs v = {0, 0, 0, NULL};
    eom_result *r = NULL;
    eom_analysis *a = NULL;
    v.status = eom_system_set_coordinates(s, coordinates);
    if (!v.status)
        v.status = eom_linearise(s, &r);
    if (!v.status)
        v.status = eom_analyse_result(r, NULL, &a);
    v.warned = variant_warned(s, warned_prefix);
    size_t bytes = 2 * sizeof *v.lambda * ((size_t)(a ? eom_analysis_eigen_count(a) : 0) + 1);
    if (!v.status && (v.lambda = malloc(bytes))) {
        v.n = eom_analysis_eigen_count(a);
        memcpy(v.lambda, eom_analysis_eigenvalues(a), 2 * sizeof *v.lambda * (size_t)v.n);
    }
    eom_analysis_free(a);
    eom_result_free(r);
    return v;
}

static inline variant_eigs variant_eigenvalues(const char *text, const char *name,
                                               int coordinates, const char *warned_prefix)
{
    variant_eigs v = {0, 0, 0, NULL};
    eom_json_model *model = eom_json_model_create();
    eom_system *s = NULL;
    v.status = eom_json_model_load_string(model, text, name, 0);
    if (!v.status)
        v.status = eom_json_model_build(model, &s);
    if (!v.status)
        v = variant_system_eigenvalues(s, coordinates, warned_prefix);
    eom_system_free(s);
    eom_json_model_free(model);
    return v;
}

/* CHECKs that variant has ref's status and eigenvalues, each within tol
 * of the largest of ref's (an infinite tol: the status and the count
 * only); the largest distance, relative. */
static inline double variant_compare(const char *name, const variant_eigs *ref,
                                     const variant_eigs *variant, double tol)
{
    double *dist = NULL, big = 0, worst = 0;
    CHECK_MSG(variant->status == ref->status, "%s: status %d, %d as written", name,
              variant->status, ref->status);
    CHECK_MSG(variant->n == ref->n, "%s: %d eigenvalues, %d as written", name, variant->n,
              ref->n);
    for (int i = 0; i < ref->n; i++)
        big = fmax(big, hypot(ref->lambda[2 * i], ref->lambda[2 * i + 1]));
    int n = ref->n;
    if (variant->n == n && n > 0 && !isinf(tol) && (dist = malloc((size_t)n * sizeof *dist)) &&
        test_match_nearest(n, ref->lambda, variant->lambda, dist, NULL) == 0)
        for (int i = 0; i < n; i++) {
            worst = fmax(worst, dist[i] / big);
            CHECK_MSG(dist[i] <= tol * big,
                      "%s: eigenvalue %.15g%+.15gi off by %.3g of the largest", name,
                      ref->lambda[2 * i], ref->lambda[2 * i + 1], dist[i] / big);
        }
    free(dist);
    return worst;
}

#endif
