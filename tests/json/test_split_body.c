/* A body cut in two and welded back is the same body: every body of every
 * model of examples/models (up to six a model) replaced by two halves, each
 * with half its mass and half its inertia at its mass centre, moving as it
 * moves, welded by a rigid_point of three forces and three moments at that
 * centre (the body's weights doubled onto both halves), gives the model's
 * eigenvalues, in both states.  Twice: with every item kept on the first
 * half, and with every other reference to the body moved to the second, so
 * that the weld carries the loads between them.  A tangent-stiffness term
 * of a preloaded constraint with the wrong sign or missing, an inertia not
 * summed as the mass matrix sums it, or a weld's reactions entering a
 * verdict would show here: the weld's preload is the internal force of the
 * body cut, and its geometric stiffness has to cancel exactly what the cut
 * adds.  Measured on all 39 models: within 2.2e-14 of the largest (the
 * check: 1e-12).  A model whose preloads are indeterminate (the warning
 * "some preloads cannot be found uniquely": ex_9b's four parallel links,
 * ex_20, full_car) has a minimum-norm best guess that the weld's
 * reactions take part in, so its second variant is not the same problem:
 * only its status and eigenvalue count are compared (ex_9b's roots move
 * by 0.1).  It found docs/reliability.md finding 20: freqdamp's massless
 * body split, in orthonormal states, had the eigenvalues 0, 0 and
 * -4.5e14 in place of -47.9 and -2.04 +- 10.0i.
 */
#include <cjson/cJSON.h>
#include <stdio.h>

#include "dir_files.h"
#include "test_util.h"
#include "variant_compare.h"

#define INDETERMINATE "some preloads cannot be found uniquely"

/* v / 2 for a number (exact) or an expression string. */
static cJSON *halved(const cJSON *v)
{
    if (cJSON_IsNumber(v))
        return cJSON_CreateNumber(v->valuedouble / 2);
    if (cJSON_IsString(v)) {
        size_t len = strlen(v->valuestring) + 8;
        char *e = malloc(len);
        cJSON *out = NULL;
        if (e) {
            snprintf(e, len, "(%s)/2", v->valuestring);
            out = cJSON_CreateString(e);
            free(e);
        }
        return out;
    }
    return cJSON_Duplicate(v, 1);
}

/* Field key of item (a scalar or a vector) halved in place. */
static void halve_field(cJSON *item, const char *key)
{
    cJSON *v = cJSON_GetObjectItem(item, key);
    if (!v)
        return;
    if (!cJSON_IsArray(v)) {
        cJSON_ReplaceItemInObject(item, key, halved(v));
        return;
    }
    cJSON *out = cJSON_CreateArray();
    for (cJSON *e = v->child; out && e; e = e->next)
        cJSON_AddItemToArray(out, halved(e));
    cJSON_ReplaceItemInObject(item, key, out);
}

static int names_body(const cJSON *item, const char *key, const char *body)
{
    const cJSON *v = cJSON_GetObjectItem(item, key);
    return cJSON_IsString(v) && strcmp(v->valuestring, body) == 0;
}

static int has_type(const cJSON *item, const char *type)
{
    return names_body(item, "type", type);
}

/* The weld of body (named name) and its twin at the body's location. */
static cJSON *weld(const cJSON *body, const char *name, const char *twin)
{
    cJSON *w = cJSON_CreateObject();
    char wname[300];
    snprintf(wname, sizeof wname, "%s weld", name);
    cJSON_AddStringToObject(w, "type", "rigid_point");
    cJSON_AddStringToObject(w, "name", wname);
    cJSON_AddStringToObject(w, "body1", name);
    cJSON_AddStringToObject(w, "body2", twin);
    const cJSON *loc = cJSON_GetObjectItem(body, "location");
    if (loc)
        cJSON_AddItemToObject(w, "location", cJSON_Duplicate(loc, 1));
    else {
        const double zero[3] = {0, 0, 0};
        cJSON_AddItemToObject(w, "location", cJSON_CreateDoubleArray(zero, 3));
    }
    cJSON_AddNumberToObject(w, "forces", 3);
    cJSON_AddNumberToObject(w, "moments", 3);
    return w;
}

/* A weight item of body given to the twin as well (its name, if any,
 * made unique). */
static cJSON *twin_weight(const cJSON *weight, const char *twin)
{
    cJSON *w = cJSON_Duplicate(weight, 1);
    cJSON_ReplaceItemInObject(w, "body", cJSON_CreateString(twin));
    const cJSON *n = cJSON_GetObjectItem(w, "name");
    if (cJSON_IsString(n)) {
        char wname[640];
        snprintf(wname, sizeof wname, "%s (%s)", n->valuestring, twin);
        cJSON_ReplaceItemInObject(w, "name", cJSON_CreateString(wname));
    }
    return w;
}

/* Every other reference to body among the items (body, body1 .. body3 of
 * items that are neither bodies nor weights nor the weld) moved to twin. */
static void move_references(cJSON *items, const char *body, const char *twin, const cJSON *w)
{
    static const char *keys[] = {"body", "body1", "body2", "body3"};
    int count = 0;
    for (cJSON *it = items->child; it; it = it->next) {
        if (it == w || has_type(it, "body") || has_type(it, "weight"))
            continue;
        for (int k = 0; k < 4; k++)
            if (names_body(it, keys[k], body) && count++ % 2 == 1)
                cJSON_ReplaceItemInObject(it, keys[k], cJSON_CreateString(twin));
    }
}

/* The model text with body number b split (NULL when it has fewer bodies;
 * cJSON_Print's, malloc'd). */
static char *split(const char *text, int b, int move)
{
    cJSON *root = cJSON_Parse(text), *items = cJSON_GetObjectItem(root, "items"), *body = NULL;
    char *out = NULL;
    int seen = 0;
    for (cJSON *it = items ? items->child : NULL; it && !body; it = it->next)
        if (has_type(it, "body") && seen++ == b)
            body = it;
    const cJSON *bn = body ? cJSON_GetObjectItem(body, "name") : NULL;
    if (cJSON_IsString(bn)) {
        char name[256], twin[300];
        snprintf(name, sizeof name, "%s", bn->valuestring);
        snprintf(twin, sizeof twin, "%s twin", name);
        halve_field(body, "mass");
        halve_field(body, "momentsofinertia");
        halve_field(body, "productsofinertia");
        cJSON *copy = cJSON_Duplicate(body, 1), *w = weld(body, name, twin);
        cJSON_ReplaceItemInObject(copy, "name", cJSON_CreateString(twin));
        for (cJSON *it = items->child; it; it = it->next)
            if (has_type(it, "weight") && names_body(it, "body", name))
                cJSON_AddItemToArray(items, twin_weight(it, twin));
        cJSON_AddItemToArray(items, copy);
        cJSON_AddItemToArray(items, w);
        if (move)
            move_references(items, name, twin, w);
        out = cJSON_PrintUnformatted(root);
    }
    cJSON_Delete(root);
    return out;
}

int main(void)
{
    char *names[256], path[4096];
    int count = test_dir_files(EOM_EXAMPLE_MODELS, ".json", names, 256), skipped = 0, splits = 0;
    double worst = 0;
    CHECK_MSG(count >= 30, "%d example models", count);
    for (int f = 0; f < count; f++) {
        snprintf(path, sizeof path, "%s/%s", EOM_EXAMPLE_MODELS, names[f]);
        char *text = test_read_file(path, NULL);
        CHECK_MSG(text != NULL, "%s: cannot be read", path);
        for (int c = 0; text && c < 2; c++) {
            int coords = c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL;
            variant_eigs ref = variant_eigenvalues(text, names[f], coords, INDETERMINATE);
            for (int b = 0; b < 6; b++)
                for (int move = 0; move < 2; move++) {
                    char *variant = split(text, b, move), name[512];
                    if (!variant)
                        break;
                    snprintf(name, sizeof name, "%s, body %d split%s%s", names[f], b,
                             move ? ", references moved" : "", c ? " (orthonormal)" : "");
                    /* indeterminate: the status and the count only */
                    int loose = move && ref.warned;
                    variant_eigs v = variant_eigenvalues(variant, name, coords, NULL);
                    double d = variant_compare(name, &ref, &v, loose ? INFINITY : 1e-12);
                    worst = loose ? worst : fmax(worst, d);
                    free(v.lambda);
                    loose ? skipped++ : splits++;
                    free(variant);
                }
            free(ref.lambda);
        }
        free(text);
    }
    test_dir_files_free(names, count);
    printf("%d splits compared, %d by status and count only (indeterminate preloads); worst "
           "%.3g of the largest\n", splits, skipped, worst);
    CHECK_MSG(splits >= 300, "only %d splits compared", splits);
    /* ex_9b, ex_20 and full_car warn: 18 variants */
    CHECK_MSG(skipped <= 18, "%d variants compared by status and count only", skipped);
    return test_summary("json_split_body");
}
