/* The analysis layer on every example model, against the eigenvalues of the
 * original EoM stored in tests/data/eom_reference (docs/eom-reference.md):
 * the non-zero eigenvalues to 1e-7 relative (as tests/reference), the
 * zero roots (within 1e-4 max(1, max |lambda|), as there) all structural,
 * and the stability verdict honest: a non-zero root has a positive real
 * part only where the reference has one clearly above its round-off (1e-9 of the
 * largest |lambda|; the reference's round-off is below 1e-13 of it, its
 * smallest genuine growth rate 4e-2 of it).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dir_files.h"
#include "eom/eom_analysis.h"
#include "eom/eom_json.h"
#include "test_util.h"

static double ref_part(const cJSON *ref, int i, int k)
{
    return cJSON_GetArrayItem(cJSON_GetArrayItem(ref, i), k)->valuedouble;
}

static void compare(const char *name, const eom_analysis *an, const cJSON *ref)
{
    int nref = cJSON_GetArraySize(ref), n = eom_analysis_eigen_count(an);
    const double *e = eom_analysis_eigenvalues(an);
    double scale = 1.0;
    for (int i = 0; i < nref; i++)
        scale = fmax(scale, hypot(ref_part(ref, i, 0), ref_part(ref, i, 1)));
    CHECK_MSG(n == nref, "%s: %d eigenvalues, EoM has %d", name, n, nref);
    int zeros_ref = 0, growing_ref = 0, growing = 0;
    char used[1024] = {0};
    for (int i = 0; i < n; i++)
        growing += e[2 * i] > 0.0;
    for (int i = 0; i < nref; i++) {
        double re = ref_part(ref, i, 0), im = ref_part(ref, i, 1), mag = hypot(re, im);
        if (mag <= 1e-4 * scale) {
            zeros_ref++;
            continue;
        }
        growing_ref += re > 1e-9 * scale;
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < n && j < 1024; j++) {
            double d = hypot(e[2 * j] - re, e[2 * j + 1] - im);
            if (!used[j] && d < bd) {
                bd = d;
                best = j;
            }
        }
        CHECK_MSG(best >= 0 && bd <= 1e-7 * mag, "%s: EoM %.12g%+.12gi not found", name, re, im);
        if (best >= 0)
            used[best] = 1;
    }
    CHECK_MSG(eom_analysis_structural_zeros(an) == zeros_ref, "%s: %d structural zeros, EoM has %d",
              name, eom_analysis_structural_zeros(an), zeros_ref);
    CHECK_MSG(growing == growing_ref, "%s: %d roots with Re > 0, EoM has %d above round-off",
              name, growing, growing_ref);
}

static int check_file(const char *data, const char *file)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/eom_reference/%s", data, file);
    char *text = test_read_text(path);
    cJSON *ref = text ? cJSON_Parse(text) : NULL;
    free(text);
    CHECK_MSG(ref != NULL, "cannot read %s", path);
    if (!ref)
        return 0;
    snprintf(path, sizeof path, "%s/models/%s", data,
             cJSON_GetStringValue(cJSON_GetObjectItem(ref, "model")));
    eom_json_model *model = eom_json_model_create();
    int st = eom_json_model_load_file(model, path, 0);
    CHECK_MSG(st == EOM_OK, "%s: %s", file, eom_json_errmsg(model));
    const cJSON *point, *par;
    cJSON_ArrayForEach(point, cJSON_GetObjectItem(ref, "points"))
    {
        if (st)
            break;
        cJSON_ArrayForEach(par, cJSON_GetObjectItem(point, "parameters"))
            eom_json_model_set_parameter(model, par->string, par->valuedouble);
        eom_system *sys = NULL;
        eom_result *res = NULL;
        eom_analysis *an = NULL;
        if (eom_json_model_build(model, &sys) == EOM_OK && eom_linearise(sys, &res) == EOM_OK &&
            eom_analyse_result(res, NULL, &an) == EOM_OK)
            compare(file, an, cJSON_GetObjectItem(point, "eigenvalues"));
        else
            CHECK_MSG(0, "%s: build, linearise or analyse failed", file);
        eom_analysis_free(an);
        eom_result_free(res);
        eom_system_free(sys);
    }
    eom_json_model_free(model);
    cJSON_Delete(ref);
    return 1;
}

int main(void)
{
    const char *data = getenv("EOM_TEST_DATA") ? getenv("EOM_TEST_DATA") : EOM_TEST_DATA;
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/eom_reference", data);
    char *names[256];
    int nn = test_dir_files(dir, ".json", names, 256);
    CHECK_MSG(nn >= 0, "cannot list %s", dir);
    int files = 0;
    for (int i = 0; i < nn; i++)
        files += check_file(data, names[i]);
    test_dir_files_free(names, nn);
    CHECK_MSG(files >= 36, "only %d reference files", files);
    return test_summary("analysis_reference");
}
