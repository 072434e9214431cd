/* libeom JSON layer: "did you mean ...?" for misspelt names.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOMJ_SUGGEST_H
#define EOMJ_SUGGEST_H

#include <stddef.h>

/* The candidates come from a callback so that the item table, the
 * top-level keys and the item types share one search: name(i, user) is
 * the i-th of count candidates. */
typedef const char *(*eomj_candidate_fn)(int i, const void *user);

/* Appends to out (size outsize, NUL-terminated, truncated if need be)
 * "; did you mean 'a'?" or "; did you mean 'a' or 'b'?", naming every
 * candidate at the smallest edit distance from word when that distance
 * is small for its length (see suggest.c); appends nothing otherwise. */
void eomj_suggest(char *out, size_t outsize, const char *word, int count,
                  eomj_candidate_fn name, const void *user);

/* Appends " (valid: a, b, c)" listing every candidate. */
void eomj_list_candidates(char *out, size_t outsize, const char *prefix, int count,
                          eomj_candidate_fn name, const void *user);

/* The optimal-string-alignment distance (insertions, deletions,
 * substitutions and swaps of neighbours each cost 1); words longer than
 * EOMJ_SUGGEST_MAX_LEN give a large number. */
#define EOMJ_SUGGEST_MAX_LEN 64
int eomj_edit_distance(const char *a, const char *b);

#endif
