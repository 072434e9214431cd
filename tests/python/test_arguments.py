# Every argument the binding passes to C is checked in Python: a value that
# C would truncate (a count beyond a C int), read past (nfreq longer than
# freq_hz) or misread (a string for a number, NaN for a tolerance) raises
# TypeError or ValueError naming the argument, before any C call.
# SPDX-License-Identifier: GPL-2.0-or-later
import math
import unittest

from eomtest import eom, np, data

BIG = 2**32 + 5  # cut to 5 by a C int
HUGE = np.broadcast_to(1.0, (2**31,))  # 2^31 values in no memory


class Analyse(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.ss = eom.load(data("smd.json")).linearise()

    def bad(self, error, pattern, *args, **kw):
        with self.assertRaisesRegex(error, pattern):
            self.ss.analyse(*args, **kw)

    def test_nfreq_and_freq_hz(self):
        # nfreq longer than freq_hz would make C read past the array.
        self.bad(ValueError, "nfreq=1000 but freq_hz has 1", freq_hz=[1.0], nfreq=1000)
        self.bad(ValueError, "nfreq", freq_hz=[1.0], nfreq=BIG)
        self.bad(ValueError, "nfreq", freq_hz=[1.0, 2.0], nfreq=1)
        an = self.ss.analyse(eom.ANALYSE_FREQUENCY, freq_hz=[1.0, 2.0], nfreq=2)
        np.testing.assert_array_equal(an.frequency_response.frequencies, [1.0, 2.0])

    def test_counts(self):
        for key in ("nfreq", "ntime", "max_structural"):
            self.bad(ValueError, key, **{key: BIG})
            self.bad(ValueError, key, **{key: 2**31})
            self.bad(ValueError, key, **{key: 2.5})
            self.bad(TypeError, key, **{key: "3"})
            self.bad(TypeError, key, **{key: [3]})
        self.bad(ValueError, "nfreq", nfreq=-1)
        self.bad(ValueError, "ntime", ntime=-1)
        self.bad(ValueError, "max_structural", max_structural=-2)
        an = self.ss.analyse(eom.ANALYSE_FREQUENCY, nfreq=7.0)  # an integral float is an int
        self.assertEqual(an.frequency_response.frequencies.size, 7)

    def test_numbers(self):
        for key in ("rank_tol", "minimal_tol", "deflation_tol", "fmin_hz", "fmax_hz", "tmax"):
            self.bad(TypeError, key, **{key: "1e-3"})
            self.bad(TypeError, key, **{key: [1.0]})
            self.bad(ValueError, key, **{key: math.nan})
            self.bad(ValueError, key, **{key: math.inf})
            self.bad(ValueError, key, **{key: -1.0})

    def test_freq_hz(self):
        self.bad(TypeError, "freq_hz", freq_hz="1")
        self.bad(TypeError, "freq_hz", freq_hz=["1", "2"])
        self.bad(ValueError, "freq_hz.*one-dimensional", freq_hz=[[1.0, 2.0]])
        self.bad(ValueError, "freq_hz.*finite", freq_hz=[1.0, math.nan])
        self.bad(ValueError, "freq_hz.*at least 0", freq_hz=[1.0, -2.0])
        self.bad(ValueError, "freq_hz is empty", freq_hz=[])
        self.bad(ValueError, "more than a C int", freq_hz=HUGE)

    def test_flags(self):
        self.bad(ValueError, "flags", BIG)
        self.bad(ValueError, "flags", -1)
        self.bad(ValueError, "flags", eom.ANALYSE_ALL + 1)
        self.bad(TypeError, "flags", "1")
        self.bad(TypeError, "flags", 1.5j)

    def test_explicit_tol(self):
        with self.assertRaisesRegex(ValueError, "tol"):
            self.ss.explicit(-1.0)
        with self.assertRaisesRegex(ValueError, "tol"):
            self.ss.explicit(math.nan)
        with self.assertRaisesRegex(TypeError, "tol"):
            self.ss.explicit("0")
        with self.assertRaisesRegex(ValueError, "tol"):
            self.ss.to_scipy(-1.0)


class Sweep(unittest.TestCase):
    def bad(self, error, pattern, values=(1.0, 2.0), **kw):
        with self.assertRaisesRegex(error, pattern):
            eom.sweep(data("smd.json"), "k", values, **kw)

    def test_values(self):
        self.bad(TypeError, "values", values="12")
        self.bad(TypeError, "values", values=["1", "2"])
        self.bad(ValueError, "values.*one-dimensional", values=[[1.0, 2.0]])
        self.bad(ValueError, "values.*finite", values=[1.0, math.inf])
        self.bad(ValueError, "more than a C int", values=HUGE)

    def test_jobs(self):
        self.bad(ValueError, "jobs", jobs=0)
        self.bad(ValueError, "jobs", jobs=BIG)
        self.bad(ValueError, "jobs", jobs=1.5)
        self.bad(TypeError, "jobs", jobs="2")

    def test_other_arguments(self):
        self.bad(ValueError, "boundary_tol", boundary_tol=0.0)
        self.bad(ValueError, "boundary_tol", boundary_tol=math.nan)
        self.bad(TypeError, "boundary_tol", boundary_tol="1e-9")
        self.bad(TypeError, "progress", progress=3)
        self.bad(ValueError, "flags", flags=BIG)
        r = eom.sweep(data("smd.json"), "k", np.array([1, 2]), jobs=2.0, flags=0)
        self.assertEqual(len(r.points), 2)


class Other(unittest.TestCase):
    def test_paths(self):
        with self.assertRaisesRegex(ValueError, "NUL"):
            eom.load(data("smd.json") + "\0.txt")
        with self.assertRaisesRegex(ValueError, "NUL"):
            eom.sweep(data("smd.json") + "\0", "k", [1.0])
        with self.assertRaises(TypeError):
            eom.load(3)

    def test_parameters(self):
        # a string is an expression of the model format (issue 18)
        self.assertEqual(eom.Model(data("smd.json")).set(k="20").parameters["k"], 20.0)
        with self.assertRaisesRegex(TypeError, "parameter 'k'"):
            eom.Model(data("smd.json")).set_parameter("k", [20])

    def test_item_index(self):
        s = eom.load(data("smd.json"))
        with self.assertRaises(TypeError):
            s.item("0")
        with self.assertRaises(ValueError):
            s.item(0.5)
        with self.assertRaises(IndexError):
            s.item(BIG)
        self.assertEqual(s.item(0.0)[1]["name"], s.item(0)[1]["name"])


if __name__ == "__main__":
    unittest.main()
