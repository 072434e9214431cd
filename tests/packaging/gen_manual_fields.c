/* Prints the Markdown tables of every item type's fields (docs/manual.md,
 * between the "BEGIN ITEM FIELDS" and "END ITEM FIELDS" markers) from the
 * library's own field table, eom_item_field(), which eom_items.h generates.
 * check_manual.cmake compares the output with the manual, or rewrites it.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <eom/eom.h>

#include <math.h>
#include <stdio.h>

static const char *kind_name(eom_field_kind k)
{
    switch (k) {
    case EOM_FIELD_STRING: return "string";
    case EOM_FIELD_BODY: return "body name";
    case EOM_FIELD_REAL: return "number";
    case EOM_FIELD_INT: return "integer";
    case EOM_FIELD_VEC2: return "2 numbers";
    case EOM_FIELD_VEC3: return "vec3";
    }
    return "?";
}

static void print_default(const eom_field_info *f)
{
    if (f->kind == EOM_FIELD_STRING || f->kind == EOM_FIELD_BODY) {
        if (f->default_string)
            printf("`\"%s\"`", f->default_string);
        else
            printf("none");
        return;
    }
    if (isnan(f->default_number)) {
        printf("unset");
        return;
    }
    int n = f->kind == EOM_FIELD_VEC3 ? 3 : f->kind == EOM_FIELD_VEC2 ? 2 : 1;
    printf(n > 1 ? "`[" : "`");
    for (int i = 0; i < n; i++)
        printf(i ? ", %.10g" : "%.10g", f->default_number);
    printf(n > 1 ? "]`" : "`");
}

int main(void)
{
    printf("<!-- Generated from include/eom/eom_items.h by tests/packaging/gen_manual_fields.c;\n"
           "     update with: cmake --build BUILD --target update-manual -->\n");
    for (int t = 0; t < EOM_ITEM_TYPE_COUNT; t++) {
        printf("\n#### `%s` (`eom_%s_desc`, %d fields)\n\n", eom_item_type_name(t),
               eom_item_type_name(t), eom_item_field_count(t));
        printf("| field | type | default | required | meaning |\n");
        printf("|---|---|---|---|---|\n");
        for (int i = 0; i < eom_item_field_count(t); i++) {
            const eom_field_info *f = eom_item_field(t, i);
            printf("| `%s` | %s | ", f->name, kind_name(f->kind));
            print_default(f);
            printf(" | %s | %s |\n", (f->flags & EOM_FIELD_REQUIRED) ? "yes" : "",
                   f->doc ? f->doc : "");
        }
    }
    return 0;
}
