/* Test helper: one-to-one matching of two lists of complex numbers.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#ifndef EOM_TEST_MATCH_UTIL_H
#define EOM_TEST_MATCH_UTIL_H

#include <math.h>
#include <stdlib.h>

/* For each a[i] in order (n values, re/im interleaved), the nearest b[j]
 * not taken by an earlier i; its distance into dist[i] and, when match is
 * not NULL, j into match[i] (-1: none).  Returns 0, or -1 when out of
 * memory. */
static inline int test_match_nearest(int n, const double *a, const double *b, double *dist,
                                     int *match)
{
    char *used = calloc((size_t)n + 1, 1);
    if (!used)
        return -1;
    for (int i = 0; i < n; i++) {
        int best = -1;
        double dbest = INFINITY;
        for (int j = 0; j < n; j++) {
            double d = hypot(a[2 * i] - b[2 * j], a[2 * i + 1] - b[2 * j + 1]);
            if (!used[j] && d < dbest) {
                dbest = d;
                best = j;
            }
        }
        if (best >= 0)
            used[best] = 1;
        dist[i] = dbest;
        if (match)
            match[i] = best;
    }
    free(used);
    return 0;
}

#endif
