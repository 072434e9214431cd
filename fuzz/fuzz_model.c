/* libFuzzer target: a model file (any bytes) through the JSON loader, the
 * build, eom_linearise and -- for small systems -- eom_analyse.  A crash,
 * a sanitizer report, a leak, a NaN/Inf in a matrix returned without an
 * error, or a LAPACK call with an illegal argument (LAPACK would print) is
 * a finding (abort).  Built by fuzz/run.sh.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eom/eom.h"
#include "eom/eom_analysis.h"
#include "eom/eom_json.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Analysing is cheap below this many states. */
#define ANALYSE_MAX_STATES 60

/* Takes the place of LAPACK's xerbla_ (the program's symbol comes first):
 * an illegal argument, which LAPACK reports by printing, is a finding. */
void xerbla_(const char *name, const int *info, size_t len);
void xerbla_(const char *name, const int *info, size_t len)
{
    fprintf(stderr, "fuzz_model: LAPACK's %.*s called with argument %d illegal\n", (int)len,
            name, *info);
    abort();
}

static void require_finite(const eom_result *res, eom_matrix w)
{
    int r = 0, c = 0;
    const double *x = eom_result_matrix(res, w, &r, &c);
    if (r < 0 || c < 0 || (r > 0 && c > 0 && !x))
        abort();
    for (long i = 0; x && i < (long)r * c; i++)
        if (!isfinite(x[i])) {
            fprintf(stderr, "fuzz_model: matrix %d entry %ld is %g without an error\n", (int)w, i,
                    x[i]);
            abort();
        }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    eom_json_model *model = eom_json_model_create();
    eom_system *sys = NULL;
    eom_result *res = NULL;
    eom_analysis *an = NULL;
    int st = eom_json_model_load_string(model, text, "fuzz.json", 0);
    if (st == EOM_OK) {
        /* Overriding a parameter rebuilds from the same parsed model. */
        if (eom_json_model_parameter_count(model) > 0)
            eom_json_model_set_parameter(model, eom_json_model_parameter_name(model, 0), 0.5);
        st = eom_json_model_build(model, &sys);
    }
    if (st == EOM_OK)
        st = eom_linearise(sys, &res);
    if (st == EOM_OK) {
        for (int w = EOM_A; w <= EOM_PHI; w++)
            require_finite(res, (eom_matrix)w);
        if (eom_result_dimension(res, EOM_DIM_STATES) <= ANALYSE_MAX_STATES) {
            eom_analysis_options opts;
            eom_analysis_options_init(&opts);
            opts.flags = EOM_ANALYSE_MODES | EOM_ANALYSE_MINIMAL | EOM_ANALYSE_ZEROS |
                         EOM_ANALYSE_GAIN | EOM_ANALYSE_HSV;
            st = eom_analyse_result(res, &opts, &an);
            if (st == EOM_OK) {
                int k = eom_analysis_eigen_count(an);
                const double *ev = eom_analysis_eigenvalues(an);
                for (int i = 0; i < 2 * k; i++)
                    if (!isfinite(ev[i]))
                        abort();
            }
        }
    } else if (st > 0 || (sys && eom_errmsg(sys)[0] == '\0' && !eom_json_errmsg(model)[0])) {
        abort(); /* a failure must be negative and explained */
    }
    eom_analysis_free(an);
    eom_result_free(res);
    eom_system_free(sys);
    eom_json_model_free(model);
    free(text);
    return 0;
}
