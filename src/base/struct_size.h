/* libeom base layer: the one rule for the struct_size of a caller's struct.
 * SPDX-License-Identifier: GPL-2.0-or-later
 *
 * Every struct a caller fills and passes in (item descriptors, analysis,
 * sweep, report and VRML options) starts with size_t struct_size: the
 * sizeof of the layout the caller was compiled with.  Fields are only
 * appended, so the library and the caller agree on the common prefix and
 * the rule is (docs/api.md, "Struct sizes"):
 *   - init (eomi_struct_init) writes only the caller's bytes;
 *   - read (eomi_struct_read): a smaller struct gets the defaults for the
 *     tail it lacks; a larger one is accepted only when every byte past
 *     the library's layout is zero (fields this library does not know,
 *     left unset), else EOM_ERR_ARGUMENT naming the struct; a struct_size
 *     below the smallest layout (struct_size and the first field) is
 *     EOM_ERR_ARGUMENT: the struct was never initialised.
 * This file is compiled into libeom and into each module library (report,
 * VRML), which see only libeom's public symbols.
 */
#ifndef EOM_BASE_STRUCT_SIZE_H
#define EOM_BASE_STRUCT_SIZE_H

#include <stddef.h>

/* sizeof(T) as it was when member was its last field: a struct ends at the
 * end of its last member rounded up to its alignment (which appending
 * fields of the kinds used, size_t, pointers, double and int, does not
 * change). */
#define EOMI_SIZE_THROUGH(T, member)                                           \
    ((offsetof(T, member) + sizeof(((T *)0)->member) + _Alignof(T) - 1) /    \
     _Alignof(T) * _Alignof(T))

/* Fills the caller's struct dst, of size bytes, from the library's
 * defaults (own bytes): the first min(size, own) bytes, zero past own, and
 * struct_size = size.  EOM_ERR_ARGUMENT, writing nothing, when dst or
 * defaults is NULL or size < min (the smallest layout). */
int eomi_struct_init(void *dst, size_t size, const void *defaults, size_t own, size_t min);

/* Reads the caller's struct src into dst (the library's layout, own
 * bytes, holding the defaults): copies min(src's struct_size, own) bytes
 * and sets dst's struct_size to own.  EOM_ERR_ARGUMENT when struct_size
 * is below min (dst untouched) or above own with a non-zero byte past own
 * (dst then holds the known part).  On failure msg (msgsize bytes) says
 * why, naming what; no struct read here carries a message buffer of its
 * own (docs/api.md: the caller's handle or per-call errbuf takes it). */
int eomi_struct_read(void *dst, size_t own, const void *src, size_t min, const char *what,
                     char *msg, size_t msgsize);

/* The exported init pair of an options struct T whose fields after
 * struct_size start with first and (in the layout of the last header that
 * declared prefix##_init as a plain function) end with last; needs
 * static void prefix##_defaults(T *) filling a whole T.  prefix##_init_size
 * is what the header's prefix##_init macro calls with the caller's sizeof;
 * the function prefix##_init stays for programs compiled before the macro,
 * whose struct has that older layout. */
#define EOMI_DEFINE_OPTIONS_INIT(T, prefix, first, last)                       \
    int prefix##_init_size(T *opts, size_t size)                               \
    {                                                                          \
        T defaults_;                                                           \
        prefix##_defaults(&defaults_);                                         \
        return eomi_struct_init(opts, size, &defaults_, sizeof defaults_,      \
                                EOMI_SIZE_THROUGH(T, first));                  \
    }                                                                          \
    void (prefix##_init)(T *opts)                                              \
    {                                                                          \
        (void)prefix##_init_size(opts, EOMI_SIZE_THROUGH(T, last));            \
    }

#endif
