# The bicycle sweep v = 0:0.2:10 through eom.sweep: the weave and capsize
# boundaries, identical for jobs = 1 and 2; errors in the sweep.
# SPDX-License-Identifier: GPL-2.0-or-later
import unittest
import warnings

from eomtest import eom, np, data, same_array_bits

WEAVE, CAPSIZE = 4.29238253634111, 6.02426201538837


class Sweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.values = eom.sweep_values(0, 0.2, 10)
        cls.one = eom.sweep(data("bicycle.json"), "v", cls.values, jobs=1)

    def test_values(self):
        self.assertEqual(self.values.size, 51)
        self.assertEqual(self.values[-1], 10.0)
        self.assertEqual(self.values[7], 0 + 7 * 0.2)

    def test_boundaries(self):
        b = self.one.boundaries
        self.assertEqual(len(b), 2, b)
        self.assertAlmostEqual(b[0].value, WEAVE, delta=1e-8)
        self.assertAlmostEqual(b[1].value, CAPSIZE, delta=1e-8)
        self.assertEqual(b[0].kind, "complex")
        self.assertEqual(b[0].direction, -1)  # weave becomes stable
        self.assertEqual(b[1].kind, "real")
        self.assertEqual(b[1].direction, 1)   # capsize becomes unstable
        self.assertGreater(b[0].eigenvalue.imag, 0)

    def test_points(self):
        self.assertEqual(len(self.one.points), 51)
        np.testing.assert_array_equal(self.one.values, self.values)
        stable = [p.stable for p in self.one.points]
        v = self.values
        self.assertEqual(stable, [bool(WEAVE < x < CAPSIZE) for x in v])
        # The benchmark's unstable roots: the weave pair (or two real
        # roots) below the weave speed, the capsize root above its speed.
        expect = [2 if x < WEAVE else 1 if x > CAPSIZE else 0 for x in v]
        self.assertEqual([p.unstable_roots for p in self.one.points], expect)
        self.assertEqual([p.marginal_roots for p in self.one.points], [0] * len(v))
        # A point equals a single analysis at that speed (same eigenvalues).
        single = eom.load(data("bicycle.json"), v=v[25]).linearise().analyse()
        self.assertTrue(same_array_bits(single.eigenvalues, self.one.points[25].eigenvalues))

    def test_jobs_identical(self):
        progress = []
        two = eom.sweep(data("bicycle.json"), "v", self.values, jobs=2,
                        progress=lambda done, total: progress.append((done, total)))
        self.assertEqual(len(progress), 51)
        self.assertEqual(max(progress), (51, 51))
        self.assertEqual(two.boundaries, self.one.boundaries)
        for a, b in zip(self.one.points, two.points):
            self.assertTrue(same_array_bits(a.eigenvalues, b.eigenvalues))
            self.assertTrue(same_array_bits(a.hankel_singular_values, b.hankel_singular_values))

    def test_fixed_parameters(self):
        # Another g moves the boundaries; g = -9.81 as a keyword changes nothing.
        same = eom.sweep(data("bicycle.json"), "v", self.values, flags=0, g=-9.81)
        self.assertEqual(same.boundaries, self.one.boundaries)
        moon = eom.sweep(data("bicycle.json"), "v", self.values, flags=0, g=-1.62)
        self.assertNotAlmostEqual(moon.boundaries[0].value, WEAVE, delta=0.1)

    def test_errors(self):
        with self.assertRaises(eom.EomError) as cm:
            eom.sweep(data("bicycle.json"), "speed", [1.0, 2.0])
        self.assertEqual(cm.exception.status, eom.Status.ERR_UNKNOWN_PARAMETER)
        with self.assertRaises(ZeroDivisionError):
            eom.sweep(data("bicycle.json"), "v", [1.0, 2.0], progress=lambda d, t: 1 / 0)

    def test_smd_no_boundaries(self):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            r = eom.sweep(data("smd.json"), "k", np.linspace(1, 100, 5), jobs=3)
        self.assertEqual(r.boundaries, [])
        self.assertTrue(all(p.stable for p in r.points))

    def test_model_and_options(self):
        """A Model instead of a path (left open, usable after), and the
        analysis options of analyse(); a System is refused with a hint."""
        with eom.Model(data("smd.json")) as model:
            r = eom.sweep(model, "k", [10.0, 40.0], options={"nfreq": 7}, m="2")
            self.assertFalse(model.closed)
            self.assertEqual(model.parameters["m"], 2.0)
            for p, k in zip(r.points, (10.0, 40.0)):
                self.assertEqual(p.frequency_response.frequencies.size, 7)
                # undamped-ish natural frequency sqrt(k/m) / 2 pi, independently
                self.assertAlmostEqual(p.natural_frequencies[0],
                                       np.sqrt(k / 2.0) / (2 * np.pi), delta=1e-3)
        with self.assertRaisesRegex(TypeError, "pass the eom.Model"):
            eom.sweep(eom.load(data("smd.json")), "k", [1.0])
        with self.assertRaisesRegex(TypeError, "nfrq"):
            eom.sweep(data("smd.json"), "k", [1.0], options={"nfrq": 3})


if __name__ == "__main__":
    unittest.main()
