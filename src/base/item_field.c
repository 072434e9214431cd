/* libeom base layer: an item's fields by name (see item_field.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "item_field.h"

#include <string.h>

const void *eomb_item_field(const void *d, int type, const char *name, eom_field_kind kind)
{
    for (int i = 0; d && i < eom_item_field_count(type); i++) {
        const eom_field_info *f = eom_item_field(type, i);
        if (f->kind == kind && strcmp(f->name, name) == 0)
            return (const char *)d + f->offset;
    }
    return NULL;
}

const char *eomb_item_text(const void *d, int type, const char *name)
{
    const void *p = eomb_item_field(d, type, name,
                                    strcmp(name, "name") ? EOM_FIELD_BODY : EOM_FIELD_STRING);
    return p ? *(const char *const *)p : NULL;
}

int eomb_item_twist(const void *d, int type)
{
    const int *t = eomb_item_field(d, type, "twist", EOM_FIELD_INT);
    return t ? *t : 0;
}
