# StateSpace.discretise, simulate, freqresp and to_mat, and `eom linearise
# --format mat`, against scipy (python3-scipy: cont2discrete, lsim,
# loadmat) and Octave when installed.  Skipped (77) without scipy.
# SPDX-License-Identifier: GPL-2.0-or-later
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import eomtest
from eomtest import np, eom, data, cli_json, assert_same_numbers

try:
    import scipy.io
    import scipy.signal
except ImportError:
    print("skipped: scipy is not installed for %s (Debian: python3-scipy)" % sys.executable)
    sys.exit(eomtest.SKIP)

TOL = 1e-9
MODELS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples",
                      "models")


def close(tc, got, want, what):
    """Every entry within TOL of the largest of want."""
    got, want = np.asarray(got), np.asarray(want)
    tc.assertEqual(got.shape, want.shape, what + ": shape")
    scale = max(np.abs(want).max(initial=0.0), 1e-300)
    err = np.abs(got - want).max(initial=0.0)
    tc.assertLessEqual(err, TOL * scale, "%s: error %g of %g" % (what, err, scale))


class Control(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bike = eom.load(os.path.join(MODELS, "bicycle.json"), v=4.0).linearise()
        cls.smd = eom.load(data("smd.json")).linearise()

    def scipy_ss(self, ss):
        ex = ss.explicit()
        return ex.A, ex.B, ex.C, ex.D

    def test_discretise_equals_cont2discrete(self):
        for ss in (self.bike, self.smd):
            for method, sp in (("zoh", "zoh"), ("tustin", "bilinear")):
                d = ss.discretise(0.013, method)
                want = scipy.signal.cont2discrete(self.scipy_ss(ss), 0.013, method=sp)
                for k, name in enumerate("ABCD"):
                    close(self, getattr(d, name), want[k], "%s %s %s" % (ss.name, method, name))
                self.assertEqual(d.dt, 0.013)

    def test_simulate_equals_lsim(self):
        t = np.linspace(0.0, 3.0, 301)
        for ss in (self.bike, self.smd):
            n = ss.explicit().A.shape[0]
            u = np.column_stack([np.sin(3 * t + k) for k in range(ss.inputs)])
            x0 = np.linspace(0.01, 0.02, n)
            y, x = ss.simulate(t, u, x0)
            _, ys, xs = scipy.signal.lsim(self.scipy_ss(ss), u, t, X0=x0, interp=True)
            self.assertEqual(y.shape, np.shape(ys))
            self.assertEqual(x.shape, np.shape(xs))
            close(self, y, ys, ss.name + " y")
            close(self, x, xs, ss.name + " x")

    def test_freqresp(self):
        # the bicycle has poles at 0 (free heading): G(0) is not defined
        for ss, w in ((self.bike, np.array([0.7, -3.0, 25.0])),
                      (self.smd, np.array([0.0, 0.7, -3.0, 25.0]))):
            G = ss.freqresp(w)
            A, B, C, D = ss.A, ss.B, ss.C, ss.D
            for k, wk in enumerate(w):
                want = C @ np.linalg.solve(1j * wk * ss.E - A, B) + D
                close(self, G[k], want, "%s G(%g j)" % (ss.name, wk))

    def test_arguments(self):
        ss, t = self.smd, np.linspace(0, 1, 5)
        for bad, exc in ((0.0, ValueError), (-1, ValueError), (float("nan"), ValueError),
                         ("1", TypeError)):
            with self.assertRaises(exc):
                ss.discretise(bad)
        with self.assertRaises(ValueError):
            ss.discretise(0.1, "foh")
        with self.assertRaises(TypeError):
            ss.discretise(0.1, 1)
        with self.assertRaises(ValueError):
            ss.simulate(t[::-1], np.zeros(5))
        with self.assertRaises(ValueError):
            ss.simulate(t, np.zeros(4))
        with self.assertRaises(TypeError):
            ss.simulate(t, "u")
        with self.assertRaises(ValueError):
            ss.simulate(t, np.zeros(5), x0=[0.0])
        with self.assertRaises(ValueError):
            ss.simulate(t, [0, 0, float("inf"), 0, 0])
        with self.assertRaises(ValueError):
            ss.freqresp([float("nan")])
        with self.assertRaises(TypeError):
            ss.freqresp("w")
        with self.assertRaises(TypeError):
            ss.to_mat(3.5)

    def check_mat(self, vars_, model, *options):
        """MAT variables equal bit for bit to the JSON of eom linearise
        (with the same options)."""
        js = cli_json("linearise", model, *options)
        for name in "ABCDE":
            assert_same_numbers(self, [v for row in js[name] for v in row],
                                np.asarray(vars_[name]), name)
            self.assertEqual(np.shape(vars_[name]), (len(js[name]), len(js[name][0])), name)
        for key in ("input_names", "output_names", "state_names"):
            self.assertEqual([str(np.ravel(c)[0]) if np.size(c) else "" for c in
                              np.ravel(vars_[key])], js[key], key)
        self.assertEqual(len(js["state_names"]), int(js["states"]))

    def test_cli_mat(self):
        with tempfile.TemporaryDirectory() as d, tempfile.TemporaryDirectory() as scratch:
            # the explicit form too: the smd's input state is eliminated
            for model, options in ((os.path.join(MODELS, "bicycle.json"), ()),
                                   (data("smd.json"), ()), (data("smd.json"), ("--explicit",))):
                out = os.path.join(d, "ss.mat")
                run = subprocess.run([eomtest.CLI, "linearise", model, "--format", "mat",
                                      "--output", out] + list(options), stderr=subprocess.PIPE)
                if run.returncode == 1 and b"built without libmatio" in run.stderr:
                    self.skipTest("eom is built without libmatio (cli_no_matio checks it)")
                self.assertEqual(run.returncode, 0, run.stderr)
                self.assertEqual(sorted(os.listdir(d)), ["ss.mat"])  # no temporary left
                self.check_mat(scipy.io.loadmat(out), model, *options)
                if options:
                    full = cli_json("linearise", model)
                    self.assertLess(len(scipy.io.loadmat(out)["A"]), len(full["A"]))
                if shutil.which("octave"):
                    self.check_octave(out, model, scratch, *options)
            bad = subprocess.run([eomtest.CLI, "linearise", data("smd.json"), "--format", "mat"],
                                 stderr=subprocess.PIPE)
            self.assertEqual(bad.returncode, 2)
            self.assertIn(b"--output", bad.stderr)

    def check_octave(self, mat, model, folder, *options):
        """Octave's load, written back as %.17g text: the same numbers."""
        txt = os.path.join(folder, "octave.txt")
        script = ("load('%s'); f = fopen('%s', 'w'); for v = {A, B, C, D, E}, "
                  "fprintf(f, '%%.17g\\n', v{1}(:)); end; "
                  "fprintf(f, '%%s\\n', input_names{:}, output_names{:}, state_names{:}); "
                  "fclose(f);" % (mat, txt))
        subprocess.run(["octave", "--no-gui", "--no-window-system", "-q", "--eval", script],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        lines = open(txt, encoding="utf-8").read().splitlines()
        js = cli_json("linearise", model, *options)
        k = 0
        for name in "ABCDE":
            col_major = np.asarray(js[name], dtype=float).T.ravel() if js[name] else []
            for v in col_major:
                self.assertEqual(float(lines[k]), v, "octave %s" % name)
                k += 1
        names = js["input_names"] + js["output_names"] + js["state_names"]
        self.assertEqual(lines[k:], names)

    def test_to_mat(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "py.mat")
            eom.load(os.path.join(MODELS, "bicycle.json")).linearise().to_mat(out)
            self.assertEqual(os.listdir(d), ["py.mat"])
            self.check_mat(scipy.io.loadmat(out), os.path.join(MODELS, "bicycle.json"))


if __name__ == "__main__":
    unittest.main()
