# smd and bicycle through Python equal the C results bit for bit: the state
# spaces against `eom linearise`, the analyses against `eom run`.
# SPDX-License-Identifier: GPL-2.0-or-later
import glob
import json
import os
import subprocess
import tempfile
import unittest

import eomtest
from eomtest import eom, np, data, cli_json, assert_same_matrix, assert_same_numbers


class LineariseEqualsCli(unittest.TestCase):
    def check(self, model, **params):
        sets = []
        for k, v in params.items():
            sets += ["--set", "%s=%r" % (k, v)]
        c = cli_json("linearise", data(model), *sets)
        with eom.load(data(model), **params) as system, system.linearise() as ss:
            self.assertEqual(c["name"], ss.name)
            self.assertEqual(c["states"], ss.states)
            self.assertEqual(c["inputs"], ss.inputs)
            self.assertEqual(c["outputs"], ss.outputs)
            self.assertEqual(c["input_names"], ss.input_names)
            self.assertEqual(c["output_names"], ss.output_names)
            self.assertEqual(c["state_names"], ss.state_names)
            for key, m in (("A", ss.A), ("B", ss.B), ("C", ss.C), ("D", ss.D), ("E", ss.E),
                           ("phys", ss.phys)):
                assert_same_matrix(self, c[key], m, "%s %s" % (model, key))
            self.assertEqual(list(c["preloads"]), list(ss.preloads))
            for k, v in c["preloads"].items():
                assert_same_numbers(self, v, ss.preloads[k], "preload " + k)
            self.assertEqual(list(c["deflections"]), list(ss.deflections))
            for k, v in c["deflections"].items():
                assert_same_numbers(self, v, ss.deflections[k], "deflection " + k)
            self.assertEqual(c["warnings"], system.warnings)
            self.assertEqual(ss.phys.shape, (6 * ss.dimensions["bodies"], ss.states))
            self.assertEqual(ss.E.shape, (ss.states, ss.states))
            self.assertEqual(ss.B.shape, (ss.states, ss.inputs))
            self.assertEqual(ss.C.shape, (ss.outputs, ss.states))
            self.assertEqual(ss.D.shape, (ss.outputs, ss.inputs))
            for arr in (ss.A, ss.B, ss.phys):
                self.assertTrue(arr.flags.owndata or arr.base is not None and arr.base.flags.owndata)

    def test_smd(self):
        self.check("smd.json")

    def test_smd_parameters(self):
        self.check("smd.json", k=20.5, c=0.3)

    def test_bicycle(self):
        self.check("bicycle.json")

    def test_bicycle_speeds(self):
        for v in (0.0, 3.7, 10.0):
            self.check("bicycle.json", v=v)


class AnalyseEqualsCli(unittest.TestCase):
    """StateSpace.analyse() with the default options equals `eom run`."""

    def check(self, model):
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([eomtest.CLI, "run", data(model), "--out", out, "--quiet"], check=True)
            files = glob.glob(os.path.join(out, "*", "*", "results.json"))
            self.assertEqual(len(files), 1)
            with open(files[0]) as f:
                point = json.load(f, parse_int=float, parse_float=float)["points"][0]
        an = eom.load(data(model)).linearise().analyse()
        ev = [x for pair in point["eigenvalues"] for x in pair]
        pe = np.column_stack([an.eigenvalues.real, an.eigenvalues.imag])
        assert_same_numbers(self, ev, pe, "eigenvalues")
        assert_same_numbers(self, point["natural_frequency_hz"], an.natural_frequencies, "frequency")
        assert_same_numbers(self, point["damping_ratio"], an.damping_ratios, "damping")
        assert_same_numbers(self, point["time_constant_s"], an.time_constants, "time constant")
        assert_same_numbers(self, point["wavelength_s"], an.wavelengths, "wavelength")
        self.assertEqual(point["structural_zeros"], an.structural_zeros)
        self.assertEqual(point["unstable_roots"], an.unstable_roots)
        self.assertEqual(point["marginal_roots"], an.marginal_roots)
        self.assertEqual(an.unstable_roots + an.marginal_roots + an.stable_roots,
                         len(an.eigenvalues) - an.structural_zeros)
        self.assertEqual(point["minimal_states"], an.minimal_states)
        zs = [x for pair in point["zeros"] for x in pair]
        assert_same_numbers(self, zs, np.column_stack([an.zeros.real, an.zeros.imag]), "zeros")
        assert_same_numbers(self, point["hankel_singular_values"], an.hankel_singular_values, "hsv")
        if point["steady_state_gain"]:
            assert_same_matrix(self, point["steady_state_gain"], an.steady_state_gain, "gain")
        return an

    def test_smd(self):
        an = self.check("smd.json")
        self.assertEqual(an.eigenvalues.dtype, np.complex128)
        self.assertEqual(an.modes.shape, (2, 6))
        self.assertEqual(an.centres.shape, (2, 1, 6))
        f, G = an.frequency_response
        self.assertEqual(G.shape, (f.size, 3, 1))
        # G of z over f: 1 / (k - m w^2 + j c w), as the gain G(0) = 1/k.
        w = 2 * np.pi * f
        np.testing.assert_allclose(G[:, 0, 0], 1 / (10 - w ** 2 + 0.1j * w), rtol=1e-9)
        t, imp, step = an.time_response
        self.assertEqual(step.shape, (t.size, 3, 1))
        self.assertTrue(an.stable)

    def test_bicycle(self):
        self.check("bicycle.json")

    def test_options(self):
        ss = eom.load(data("smd.json")).linearise()
        an = ss.analyse(eom.ANALYSE_FREQUENCY, freq_hz=[0.1, 1.0, 10.0])
        np.testing.assert_array_equal(an.frequency_response.frequencies, [0.1, 1.0, 10.0])
        self.assertIsNone(an.modes)
        self.assertIsNone(an.steady_state_gain)
        self.assertEqual(an.status["modes"], 1)  # EOM_ANALYSIS_NOT_REQUESTED (eom_analysis.h)
        with self.assertRaisesRegex(TypeError, "nfrequ"):
            ss.analyse(nfrequ=3)


class PhysicalStates(unittest.TestCase):
    """Physical coordinates (the default): the spring-mass-damper's states
    are the block's height, its rate and the force (m z'' = -k z - c z' +
    f, closed form), named; the CLI gives the same; explicit() keeps the
    names; "orthonormal" gives EoM's q1, w1."""

    def test_smd(self):
        with eom.load(data("smd.json")) as system:
            ss = system.linearise(coordinates="physical")
            self.assertEqual(ss.state_names, ["block.z", "block.z'", "f"])
            np.testing.assert_array_equal(ss.A, [[0, 1, 0], [-10, -0.1, 1], [0, 0, -1]])
            np.testing.assert_array_equal(ss.C[0], [1, 0, 0])
            ex = ss.explicit()
            self.assertEqual(ex.state_names, ["block.z", "block.z'"])
            c = cli_json("linearise", data("smd.json"), "--coordinates", "physical")
            self.assertEqual(c["state_names"], ss.state_names)
            assert_same_matrix(self, c["A"], ss.A, "smd A")
            self.assertEqual(system.linearise().state_names, ss.state_names)
            assert_same_matrix(self, cli_json("linearise", data("smd.json"))["A"], ss.A,
                               "smd A in the default coordinates")
            self.assertEqual(system.linearise(coordinates="orthonormal").state_names,
                             ["q1", "w1", "f"])
            # whatever the default: orthonormal asked for, and the last one given wins
            for args in (["orthonormal"], ["physical", "--coordinates", "orthonormal"]):
                co = cli_json("linearise", data("smd.json"), "--coordinates", *args)
                self.assertEqual(co["state_names"], ["q1", "w1", "f"], args)
            ce = cli_json("linearise", data("smd.json"), "--coordinates", "physical", "--explicit")
            self.assertEqual(ce["state_names"], ["block.z", "block.z'"])
            self.assertEqual(ce["E"], [[1, 0], [0, 1]])
            assert_same_matrix(self, ce["A"], ex.A, "smd explicit A")
            with self.assertRaises(ValueError):
                system.linearise(coordinates="polar")


class Explicit(unittest.TestCase):
    def test_explicit_and_scipy(self):
        ss = eom.load(data("smd.json")).linearise()
        ex = ss.explicit()
        self.assertEqual(ex.A.shape, (2, 2))
        np.testing.assert_array_equal(ex.A, [[0, 1], [-10, -0.1]])
        try:
            import scipy.signal  # noqa: F401
        except ImportError:
            with self.assertRaisesRegex(ImportError, "needs scipy"):
                ss.to_scipy()
        else:
            s = ss.to_scipy()
            np.testing.assert_array_equal(s.A, ex.A)
            np.testing.assert_array_equal(s.D, ex.D)


if __name__ == "__main__":
    unittest.main()
