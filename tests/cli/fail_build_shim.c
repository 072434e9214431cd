/* LD_PRELOAD shim for tests/cli/test_cli_integrity.py: call number
 * $EOM_TEST_FAIL_BUILD_AT of eom_json_model_build fails with
 * EOM_ERR_NOMEM (as when memory runs out), the others go to libeom.
 * `eom run` builds the model to check it (1), for each point of the sweep
 * (2, ...), then for the report: a single point's report build is call 3.
 * With $EOM_TEST_FAIL_HESSENBERG set, LAPACKE_dgehrd_work (used by the
 * analysis for the frequency response only) reports an illegal argument,
 * so that that one part fails.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#define _GNU_SOURCE /* RTLD_NEXT */
#include <dlfcn.h>
#include <stdatomic.h>
#include <stdlib.h>

#include "eom/eom_json.h"

typedef int (*build_fn)(eom_json_model *, eom_system **);
typedef int (*gehrd_fn)(int, int, int, int, double *, int, double *, double *, int);

/* lapack_int is int in the LAPACKE this project builds with */
__attribute__((visibility("default"))) int LAPACKE_dgehrd_work(int layout, int n, int ilo,
                                                               int ihi, double *a, int lda,
                                                               double *tau, double *work,
                                                               int lwork)
{
    if (getenv("EOM_TEST_FAIL_HESSENBERG"))
        return -1;
    gehrd_fn real = (gehrd_fn)dlsym(RTLD_NEXT, "LAPACKE_dgehrd_work");
    return real(layout, n, ilo, ihi, a, lda, tau, work, lwork);
}

__attribute__((visibility("default"))) int eom_json_model_build(eom_json_model *model,
                                                                eom_system **out)
{
    static atomic_int calls;
    build_fn real = (build_fn)dlsym(RTLD_NEXT, "eom_json_model_build");
    const char *at = getenv("EOM_TEST_FAIL_BUILD_AT");
    if (at && atomic_fetch_add(&calls, 1) + 1 == atoi(at)) {
        *out = NULL;
        return EOM_ERR_NOMEM;
    }
    return real(model, out);
}
