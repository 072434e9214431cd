/* The benchmark bicycle: every non-zero eigenvalue at v = 0..10 m/s equals
 * the published table (Meijaard et al. 2007) to 1e-9 relative.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include "bicycle_model.h"
#include "eig_util.h"
#include "test_util.h"

/* whipple-benchmark.md, sorted by (re, im) */
static const double table[11][4][2] = {
    {{-5.530943717654, 0}, {-3.131643247907, 0}, {3.131643247907, 0}, {5.530943717654, 0}},
    {{-7.110080146374, 0}, {-3.134231250666, 0}, {3.526961709901, -0.807740275199}, {3.526961709901, 0.807740275199}},
    {{-8.673879848317, 0}, {-3.071586456415, 0}, {2.682345175127, -1.680662965907}, {2.682345175127, 1.680662965907}},
    {{-10.351014672459, 0}, {-2.633661372537, 0}, {1.706756056640, -2.315824473843}, {1.706756056640, 2.315824473843}},
    {{-12.158614265764, 0}, {-1.429444273613, 0}, {0.413253315211, -3.079108186032}, {0.413253315211, 3.079108186032}},
    {{-14.078389692798, 0}, {-0.775341882196, -4.464867713788}, {-0.775341882196, 4.464867713788}, {-0.322866429004, 0}},
    {{-16.085371230980, 0}, {-1.526444865841, -5.876730605987}, {-1.526444865841, 5.876730605987}, {-0.004066900770, 0}},
    {{-18.157884661252, 0}, {-2.138756442584, -7.195259133298}, {-2.138756442584, 7.195259133298}, {0.102681705748, 0}},
    {{-20.279408943945, 0}, {-2.693486835811, -8.460379713969}, {-2.693486835811, 8.460379713969}, {0.143278797657, 0}},
    {{-22.437885590408, 0}, {-3.216754022525, -9.693773515318}, {-3.216754022525, 9.693773515318}, {0.157901840309, 0}},
    {{-24.624596350174, 0}, {-3.720168404373, -10.906811394763}, {-3.720168404373, 10.906811394763}, {0.161053386532, 0}},
};

int main(void)
{
    for (int v = 0; v <= 10; v++) {
        eom_system *s = bicycle_build(v);
        eom_result *r = NULL;
        int st = eom_linearise(s, &r);
        CHECK_MSG(st == EOM_OK, "v=%d: %s", v, eom_errmsg(s));
        if (st) {
            eom_system_free(s);
            continue;
        }
        /* yaw and lateral position: a (defective) double zero, deflated
         * exactly; at v = 0 four zeros (the two pairs decouple) */
        test_eig ev;
        int removed;
        test_eigenvalues_deflated(r, 0, 1e-13, &ev, &removed);
        CHECK_MSG(removed == 2, "v=%d: %d zero eigenvalues removed", v, removed);
        CHECK_MSG(ev.n == 4, "v=%d: %d non-zero eigenvalues", v, ev.n);
        for (int i = 0; i < 4; i++) {
            int j = test_nearest(&ev, table[v][i][0], table[v][i][1]);
            CHECK(j >= 0);
            if (j < 0)
                continue;
            double d = hypot(ev.re[j] - table[v][i][0], ev.im[j] - table[v][i][1]);
            double mag = hypot(table[v][i][0], table[v][i][1]);
            CHECK_MSG(d <= 1e-9 * mag, "v=%d eig %d: %.15g%+.15gi vs %.15g%+.15gi", v, i,
                      ev.re[j], ev.im[j], table[v][i][0], table[v][i][1]);
        }
        eom_result_free(r);
        eom_system_free(s);
    }
    return test_summary("bicycle");
}
