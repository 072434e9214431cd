/* The benchmark bicycle: every non-zero eigenvalue at v = 0..10 m/s equals
 * the published table (Meijaard et al. 2007) to 1e-9 relative.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "bicycle_benchmark.h"
#include "bicycle_model.h"
#include "eig_util.h"
#include "phys_util.h"
#include "test_util.h"


int main(void)
{
    for (int v = 0; v <= 10; v++) {
        eom_system *s = bicycle_build(v);
        eom_result *r = p_linearised(s, "v=%d", v);
        if (!r)
            continue;
        /* yaw and lateral position: a (defective) double zero, deflated
         * exactly; at v = 0 four zeros (the two pairs decouple) */
        test_eig ev;
        int removed;
        test_eigenvalues_deflated(r, 0, 1e-13, &ev, &removed);
        CHECK_MSG(removed == 2, "v=%d: %d zero eigenvalues removed", v, removed);
        CHECK_MSG(ev.n == 4, "v=%d: %d non-zero eigenvalues", v, ev.n);
        for (int i = 0; i < 4; i++) {
            int j = test_nearest(&ev, bicycle_benchmark[v][i][0], bicycle_benchmark[v][i][1]);
            CHECK(j >= 0);
            if (j < 0)
                continue;
            double d = hypot(ev.re[j] - bicycle_benchmark[v][i][0], ev.im[j] - bicycle_benchmark[v][i][1]);
            double mag = hypot(bicycle_benchmark[v][i][0], bicycle_benchmark[v][i][1]);
            CHECK_MSG(d <= 1e-9 * mag, "v=%d eig %d: %.15g%+.15gi vs %.15g%+.15gi", v, i,
                      ev.re[j], ev.im[j], bicycle_benchmark[v][i][0], bicycle_benchmark[v][i][1]);
        }
        eom_result_free(r);
        eom_system_free(s);
    }
    return test_summary("bicycle");
}
