# Memory: 10 000 linearisations (and analyses, sweeps, models) do not grow
# the process; close(), `with` and the finalisers free each handle once.
# SPDX-License-Identifier: GPL-2.0-or-later
import gc
import os
import unittest
import weakref

from eomtest import eom, np, data

PAGE = os.sysconf("SC_PAGE_SIZE")


def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE


class Memory(unittest.TestCase):
    def loop(self, body, n, slack):
        for _ in range(min(n, 2000)):  # warm-up: allocator pools, caches
            body()
        gc.collect()
        before = rss()
        for _ in range(n):
            body()
        gc.collect()
        grown = rss() - before
        self.assertLess(grown, slack, "grew by %d bytes over %d iterations" % (grown, n))
        return grown

    def test_linearise_10000(self):
        system = eom.load(data("smd.json"))

        def once():
            ss = system.linearise()
            assert ss.A.shape == (3, 3)

        # An eom_result leaked per iteration would be ~1 kB: 10 MB in all.
        self.loop(once, 10000, 1 << 20)

    def test_build_and_linearise_bicycle(self):
        def once():
            with eom.load(data("bicycle.json"), v=4.0) as s, s.linearise() as ss:
                ss.analyse(eom.ANALYSE_MODES)
        self.loop(once, 1000, 1 << 20)

    def test_add_items(self):
        def once():
            s = eom.System("x")
            s.add_body(name="block", mass=1.0, location=[0, 0, 1])
            s.add_sensor(name="z", body1="block", body2="ground", location1=[0, 0, 1],
                         location2=[0, 0, 0], units="m")
        self.loop(once, 10000, 1 << 20)

    def test_arrays_outlive_handles(self):
        ss = eom.load(data("smd.json")).linearise()
        an = ss.analyse()
        A, gain, ev = ss.A, an.steady_state_gain, an.eigenvalues
        ss.close()
        self.assertTrue(ss.closed)
        for _ in range(1000):  # reuse the freed memory
            eom.load(data("bicycle.json")).linearise()
        np.testing.assert_array_equal(A, [[0, 1, 0], [-10, -0.1, 1], [0, 0, -1]])
        np.testing.assert_array_equal(gain, [[0.1], [0], [1]])
        self.assertEqual(ev.size, 2)
        for arr in (A, gain, ev, ss.B, ss.phys, ss.preloads["spring"], ss.deflections["block"]):
            self.assertTrue(arr.flags.owndata or arr.base.flags.owndata)
            self.assertTrue(arr.flags.writeable)

    def test_free_once(self):
        freed = []
        s = eom.System("x")
        s._finalizer.detach()  # replace the finaliser by a counting one
        s._finalizer = weakref.finalize(s, lambda p: (freed.append(p), eom._lib.lib.eom_system_free(p)),
                                        s._ptr)
        with s:
            s.add_body(name="b", mass=1)
        self.assertEqual(len(freed), 1)
        s.close()
        s.close()
        del s
        gc.collect()
        self.assertEqual(len(freed), 1)
        # The finaliser alone (no close) frees too, once.
        freed.clear()
        s = eom.System("z")
        s._finalizer.detach()
        s._finalizer = weakref.finalize(s, lambda p: (freed.append(p), eom._lib.lib.eom_system_free(p)),
                                        s._ptr)
        del s
        gc.collect()
        self.assertEqual(len(freed), 1)

    def test_closed_use_raises(self):
        s = _closed_system()
        for call in (lambda: s.linearise(), lambda: s.add_body(name="b"), lambda: len(s),
                     lambda: s.name):
            with self.assertRaisesRegex(ValueError, "System is closed"):
                call()
        ss = eom.load(data("smd.json")).linearise()
        with ss:
            pass
        with self.assertRaisesRegex(ValueError, "StateSpace is closed"):
            ss.analyse()
        self.assertEqual(ss.A.shape, (3, 3))  # the copies stay


def _closed_system():
    s = eom.System("c")
    s.close()
    return s


if __name__ == "__main__":
    unittest.main()
