/* libeom base layer: the one rule for the struct_size of a caller's struct
 * (struct_size.h).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "base/struct_size.h"

#include <stdio.h>
#include <string.h>

#include "eom/eom.h"

int eomi_struct_init(void *dst, size_t size, const void *defaults, size_t own, size_t min)
{
    if (!dst || !defaults || size < min || size < sizeof(size_t))
        return EOM_ERR_ARGUMENT;
    size_t known = size < own ? size : own;
    memcpy(dst, defaults, known);
    if (size > own)
        memset((char *)dst + own, 0, size - own);
    memcpy(dst, &size, sizeof size);
    return EOM_OK;
}

/* Offset of the first non-zero byte of p[from..to), or to when none. */
static size_t first_nonzero(const unsigned char *p, size_t from, size_t to)
{
    while (from < to && p[from] == 0)
        from++;
    return from;
}

int eomi_struct_read(void *dst, size_t own, const void *src, size_t min, const char *what,
                     char *msg, size_t msgsize)
{
    size_t given;
    memcpy(&given, src, sizeof given);
    if (given < min || given < sizeof(size_t)) {
        snprintf(msg, msgsize,
                 "%s: struct_size %zu is smaller than any layout of it (%zu bytes at least): "
                 "fill it with its init function first",
                 what, given, min);
        return EOM_ERR_ARGUMENT;
    }
    memcpy(dst, src, given < own ? given : own);
    memcpy(dst, &own, sizeof own);
    if (given <= own)
        return EOM_OK;
    size_t bad = first_nonzero(src, own, given);
    if (bad == given)
        return EOM_OK;
    snprintf(msg, msgsize,
             "%s: struct_size %zu is larger than this library's %zu and byte %zu is not "
             "zero: a field of a newer libeom than this one (%s) is set",
             what, given, own, bad, EOM_VERSION_STRING);
    return EOM_ERR_ARGUMENT;
}
