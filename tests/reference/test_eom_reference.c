/* Every example model gives the eigenvalues of the original EoM (Octave),
 * stored once as data in tests/data/eom_reference (docs/eom-reference.md).
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Non-zero eigenvalues are matched one to one with the nearest computed
 * value, to 1e-7 relative (the original's are themselves perturbed near
 * its free rigid-body motions); eigenvalues that are zero to within
 * 1e-4 max(1, max |lambda|) are counted, since round-off scatters them.
 */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dir_files.h"
#include "eig_util.h"
#include "eom/eom_json.h"
#include "test_util.h"

static void check_point(const char *name, eom_json_model *model, const cJSON *point)
{
    const cJSON *par;
    cJSON_ArrayForEach(par, cJSON_GetObjectItem(point, "parameters"))
        CHECK_MSG(eom_json_model_set_parameter(model, par->string, par->valuedouble) == EOM_OK,
                  "%s: %s", name, eom_json_errmsg(model));
    eom_system *sys = NULL;
    eom_result *res = NULL;
    if (eom_json_model_build(model, &sys) != EOM_OK || eom_linearise(sys, &res) != EOM_OK) {
        CHECK_MSG(0, "%s: %s %s", name, eom_json_errmsg(model), sys ? eom_errmsg(sys) : "");
        eom_system_free(sys);
        return;
    }
    const cJSON *ref = cJSON_GetObjectItem(point, "eigenvalues");
    int nref = cJSON_GetArraySize(ref);
    double scale = 1.0;
    for (int i = 0; i < nref; i++) {
        const cJSON *z = cJSON_GetArrayItem(ref, i);
        scale = fmax(scale, hypot(cJSON_GetArrayItem(z, 0)->valuedouble,
                                  cJSON_GetArrayItem(z, 1)->valuedouble));
    }
    double ztol = 1e-4 * scale;
    test_eig ev;
    test_eigenvalues(res, 0, &ev);
    CHECK_MSG(ev.n == nref, "%s: %d finite eigenvalues, EoM has %d", name, ev.n, nref);
    int zeros_ref = 0, zeros = 0, used[512] = {0};
    for (int i = 0; i < ev.n; i++)
        zeros += hypot(ev.re[i], ev.im[i]) <= ztol;
    for (int i = 0; i < nref; i++) {
        const cJSON *z = cJSON_GetArrayItem(ref, i);
        double re = cJSON_GetArrayItem(z, 0)->valuedouble, im = cJSON_GetArrayItem(z, 1)->valuedouble;
        double mag = hypot(re, im);
        if (mag <= ztol) {
            zeros_ref++;
            continue;
        }
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < ev.n; j++) {
            double d = hypot(ev.re[j] - re, ev.im[j] - im);
            if (!used[j] && d < bd) {
                bd = d;
                best = j;
            }
        }
        CHECK_MSG(best >= 0 && bd <= 1e-7 * mag, "%s: EoM %.12g%+.12gi, nearest %.12g%+.12gi", name,
                  re, im, best >= 0 ? ev.re[best] : NAN, best >= 0 ? ev.im[best] : NAN);
        if (best >= 0)
            used[best] = 1;
    }
    CHECK_MSG(zeros == zeros_ref, "%s: %d zero eigenvalues, EoM has %d", name, zeros, zeros_ref);
    eom_result_free(res);
    eom_system_free(sys);
}

int main(void)
{
    const char *data = getenv("EOM_TEST_DATA") ? getenv("EOM_TEST_DATA") : EOM_TEST_DATA;
    char dir[1024], path[2048];
    snprintf(dir, sizeof dir, "%s/eom_reference", data);
    char *names[256];
    int nn = test_dir_files(dir, ".json", names, 256);
    CHECK_MSG(nn >= 0, "cannot open %s", dir);
    int files = 0;
    for (int i = 0; i < nn; i++) {
        const char *name = names[i];
        snprintf(path, sizeof path, "%s/%s", dir, name);
        char *text = test_read_text(path);
        cJSON *ref = cJSON_Parse(text);
        free(text);
        const char *model_name = cJSON_GetStringValue(cJSON_GetObjectItem(ref, "model"));
        snprintf(path, sizeof path, "%s/models/%s", data, model_name ? model_name : "?");
        eom_json_model *model = eom_json_model_create();
        if (eom_json_model_load_file(model, path, 0) != EOM_OK) {
            CHECK_MSG(0, "%s: %s", name, eom_json_errmsg(model));
        } else {
            const cJSON *point;
            cJSON_ArrayForEach(point, cJSON_GetObjectItem(ref, "points"))
                check_point(name, model, point);
        }
        files++;
        eom_json_model_free(model);
        cJSON_Delete(ref);
    }
    test_dir_files_free(names, nn);
    CHECK_MSG(files >= 30, "only %d reference files", files);
    return test_summary("eom_reference");
}
