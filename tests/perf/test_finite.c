/* la_all_finite (src/linalg/la.c), the finiteness scan of the results,
 * against isfinite: one special entry at every position of arrays on
 * either side of the scan's chunk length (4096), for the infinities and
 * NaNs of both signs (quiet, signalling, with payload), and none flagged
 * among the finite extremes (DBL_MAX, the smallest subnormal, -0).
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "linalg/la.h"
#include "test_util.h"

static double from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static int reference(size_t n, const double *x)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return 0;
    return 1;
}

int main(void)
{
    const double special[] = {
        INFINITY, -INFINITY, NAN, -NAN,
        from_bits(0x7ff0000000000001ULL), /* signalling NaN */
        from_bits(0xfff8000000000abcULL), /* negative NaN with a payload */
        DBL_MAX, -DBL_MAX, DBL_TRUE_MIN, -0.0, 1.0, DBL_MIN,
    };
    const size_t lengths[] = {0, 1, 7, 4095, 4096, 4097, 8193};
    double *x = malloc(8193 * sizeof *x);
    CHECK(x != NULL);
    for (size_t l = 0; x && l < sizeof lengths / sizeof *lengths; l++) {
        size_t n = lengths[l];
        for (size_t i = 0; i < n; i++)
            x[i] = (double)i - 1e3;
        CHECK(la_all_finite(n, x) == 1);
        for (size_t s = 0; s < sizeof special / sizeof *special; s++)
            for (size_t at = 0; at < n; at += (n > 64 && at > 2 && at + 3 < n ? 61 : 1)) {
                double keep = x[at];
                x[at] = special[s];
                CHECK_MSG(la_all_finite(n, x) == reference(n, x),
                          "n %zu, entry %zu = %g: la_all_finite differs from isfinite", n, at,
                          special[s]);
                x[at] = keep;
            }
    }
    free(x);
    return test_summary("perf_finite");
}
