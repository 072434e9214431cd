/* libeom base layer: an item's fields by name, through the generic field
 * access of eom.h (eom_item_field), for the writers (report, VRML) that
 * find bodies and locations by an item's shape class (eom_item_class)
 * instead of casting to every descriptor type.  Compiled into the modules,
 * never exported.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_BASE_ITEM_FIELD_H
#define EOM_BASE_ITEM_FIELD_H

#include "eom/eom.h"

/* Field name of kind in descriptor d of type, or NULL when the type has
 * no such field. */
const void *eomb_item_field(const void *d, int type, const char *name, eom_field_kind kind);
/* The text of string field "name" or body field name, or NULL. */
const char *eomb_item_text(const void *d, int type, const char *name);
/* Field "twist" (0 when the type has none). */
int eomb_item_twist(const void *d, int type);

#endif
