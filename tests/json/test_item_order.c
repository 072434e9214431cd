/* The order of a model's items does not matter: every model of
 * examples/models, with its items reversed and with them rotated by a
 * third, has the eigenvalues of the file as written, in both states, to
 * 1e-12 of the largest (measured: 1e-13 and below on all 39 by a shuffle
 * of the items), the same status when the file fails.  A rule that read
 * an item's neighbour, or numbered the bodies by the items' order, would
 * break it.  It found one (docs/reliability.md finding 17): ex_14
 * reversed, in physical states, whose pair +-2.19 came out 5.1e-11 of the
 * largest off (the explicit A's deflation, forced to the pencil's count,
 * dropped residuals of 5e-9).
 */
#include <cjson/cJSON.h>
#include <stdio.h>

#include "dir_files.h"
#include "test_util.h"
#include "variant_compare.h"

/* The model text with its items reordered: item i of the new list is item
 * (shift - i) mod n of the old when reverse, (i + shift) mod n else; NULL
 * when the text has no items array (cJSON_Print's, malloc'd). */
static char *reordered(const char *text, int reverse, int third)
{
    cJSON *root = cJSON_Parse(text), *items = cJSON_GetObjectItem(root, "items");
    char *out = NULL;
    int n = cJSON_IsArray(items) ? cJSON_GetArraySize(items) : 0;
    cJSON *list = n ? cJSON_CreateArray() : NULL;
    for (int i = 0; list && i < n; i++) {
        int from = reverse ? n - 1 - i : (i + (third ? n / 3 : 0)) % n;
        cJSON_AddItemToArray(list, cJSON_Duplicate(cJSON_GetArrayItem(items, from), 1));
    }
    if (list && cJSON_ReplaceItemInObject(root, "items", list))
        out = cJSON_PrintUnformatted(root);
    else
        cJSON_Delete(list);
    cJSON_Delete(root);
    return out;
}

static void compare(const char *name, const char *text, const char *moved, int coordinates)
{
    variant_eigs ref = variant_eigenvalues(text, name, coordinates, NULL);
    variant_eigs v = variant_eigenvalues(moved, name, coordinates, NULL);
    variant_compare(name, &ref, &v, 1e-12);
    free(ref.lambda);
    free(v.lambda);
}

int main(void)
{
    char *names[256], path[4096];
    int count = test_dir_files(EOM_EXAMPLE_MODELS, ".json", names, 256);
    CHECK_MSG(count >= 30, "%d example models", count);
    for (int f = 0; f < count; f++) {
        snprintf(path, sizeof path, "%s/%s", EOM_EXAMPLE_MODELS, names[f]);
        char *text = test_read_file(path, NULL);
        CHECK_MSG(text != NULL, "%s: cannot be read", path);
        for (int k = 0; text && k < 2; k++) {
            char *moved = reordered(text, k == 0, k == 1);
            CHECK_MSG(moved != NULL, "%s: no items to reorder", names[f]);
            for (int c = 0; moved && c < 2; c++) {
                char name[512];
                snprintf(name, sizeof name, "%s, items %s%s", names[f],
                         k ? "rotated by a third" : "reversed", c ? " (orthonormal)" : "");
                compare(name, text, moved,
                        c ? EOM_COORDINATES_ORTHONORMAL : EOM_COORDINATES_PHYSICAL);
            }
            free(moved);
        }
        free(text);
    }
    test_dir_files_free(names, count);
    return test_summary("json_item_order");
}
