# Errors and warnings: EomError with the library's message and status,
# TypeError for unknown keywords, EomWarning for the library's warnings;
# the status table and the version against include/eom/eom.h.
# SPDX-License-Identifier: GPL-2.0-or-later
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
import warnings

from eomtest import eom, data, np

HEADER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "include", "eom",
                      "eom.h")


class Errors(unittest.TestCase):
    def test_unknown_body(self):
        s = eom.System()
        s.add_body(name="block", mass=1, location=[0, 0, 1])
        s.add_spring(name="coil", body1="block", body2="nowhere", location1=[0, 0, 1],
                     location2=[0, 0, 0], stiffness=10)
        with self.assertRaises(eom.EomError) as cm:
            s.linearise()
        e = cm.exception
        self.assertIsInstance(e, Exception)
        self.assertEqual(e.status, eom.Status.ERR_UNKNOWN_BODY)
        self.assertEqual(e.status, -3)
        self.assertEqual(e.status_name, "EOM_ERR_UNKNOWN_BODY")
        self.assertIn("coil", str(e))
        self.assertIn("body2", str(e))
        self.assertIn("nowhere", str(e))

    def test_unknown_keyword(self):
        s = eom.System()
        with self.assertRaisesRegex(TypeError, "add_body.*'masss'"):
            s.add_body(name="b", masss=1)
        with self.assertRaisesRegex(ValueError, "unknown item type 'bodyy'"):
            s.add("bodyy", name="b")
        self.assertEqual(len(s), 0)

    def test_json_errors(self):
        with self.assertRaises(eom.EomError) as cm:
            eom.loads('{"items": [{"type": "body", "name": "b", "mass": "2*("}]}')
        self.assertEqual(cm.exception.status, eom.Status.ERR_EXPRESSION)
        self.assertIn("mass", str(cm.exception))
        with self.assertRaises(eom.EomError) as cm:
            eom.loads('{"items": [')
        self.assertEqual(cm.exception.status, eom.Status.ERR_PARSE)
        with self.assertRaises(eom.EomError) as cm:
            eom.load(data("smd.json"), kk=3)
        self.assertEqual(cm.exception.status, eom.Status.ERR_UNKNOWN_PARAMETER)
        self.assertIn("kk", str(cm.exception))
        with self.assertRaises(eom.EomError) as cm:
            eom.load(data("no such model.json"))
        self.assertEqual(cm.exception.status, eom.Status.ERR_IO)

    def test_unknown_field_warns(self):
        model = ('{"name": "w", "items": [{"type": "body", "name": "b", "mass": 1, '
                 '"colour": "red"}]}')
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            s = eom.loads(model, strict=False)
        ws = [w for w in caught if issubclass(w.category, eom.EomWarning)]
        self.assertEqual(len(ws), 1, [str(w.message) for w in caught])
        self.assertIn("colour", str(ws[0].message))
        self.assertEqual(ws[0].filename, __file__)  # points at the caller
        self.assertEqual(len(s.warnings), 1)
        with self.assertRaises(eom.EomError) as cm:
            eom.loads(model)  # strict is the default
        self.assertEqual(cm.exception.status, eom.Status.ERR_UNKNOWN_FIELD)
        with self.assertRaisesRegex(eom.EomError, "field 'mas': unknown field; did you mean 'mass'"):
            eom.loads(model.replace('"mass"', '"mas"'))
        # Warnings as errors: the exception is raised, nothing leaks.
        with warnings.catch_warnings():
            warnings.simplefilter("error", eom.EomWarning)
            with self.assertRaises(eom.EomWarning):
                eom.loads(model, strict=False)

    def test_first_hour(self):
        """Issue 18: dir(eom) is the API; a missing file is FileNotFoundError
        (and EomError); overrides take expressions; G in python-control's
        layout."""
        self.assertEqual(dir(eom), sorted(eom.__all__))
        self.assertNotIn("_lib", dir(eom))
        self.assertNotIn("np", dir(eom))
        with self.assertRaises(FileNotFoundError) as cm:
            eom.load(data("no such model.json"))
        self.assertIsInstance(cm.exception, eom.EomError)
        self.assertEqual(cm.exception.filename, data("no such model.json"))
        self.assertIn("cannot open", str(cm.exception))
        with eom.Model(data("smd.json")) as m:
            m.set(k="2*pi")
            self.assertEqual(m.parameters["k"], 2 * math.pi)
            m.set_parameter("c", "m/4 + k*0")
            self.assertEqual(m.parameters["c"], 0.25)
            with self.assertRaisesRegex(eom.EomError, "parameter 'k':.*'1x'"):
                m.set(k="1x")
        ss = eom.load(data("smd.json"), k="3*m").linearise()
        an = ss.analyse(freq_hz=[0.1, 0.7])
        fr = an.frequency_response
        self.assertEqual(fr.G_oik.shape, (ss.outputs, ss.inputs, 2))
        A, B, C, D, E = ss.A, ss.B, ss.C, ss.D, ss.E
        for k, f in enumerate(fr.frequencies):
            s = 2j * math.pi * f
            G = C @ np.linalg.solve(s * E - A, B) + D  # independent of the library's solve
            np.testing.assert_allclose(fr.G_oik[:, :, k], G, rtol=1e-10, atol=1e-14)
        self.assertIn("drops", eom.StateSpace.to_scipy.__doc__)

    def test_linearise_warning(self):
        # A second rigid point repeating the first one's rows: eom_linearise
        # warns about the redundant constraints, naming the items.
        s = eom.System("w")
        s.add_body(name="b", mass=1, location=[0, 0, 1])
        s.add_weight(body="b", g=9.81)
        s.add_rigid_point(name="p", body1="b", body2="ground", location=[0, 0, 1], forces=2,
                          moments=3, axis=[0, 0, 1])
        s.add_spring(name="s1", body1="b", body2="ground", location1=[0, 0, 1],
                     location2=[0, 0, 0], stiffness=1)
        s.add_rigid_point(name="r", body1="b", body2="ground", location=[0, 0, 1], forces=3)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ss = s.linearise()
        msgs = [str(w.message) for w in caught if issubclass(w.category, eom.EomWarning)]
        self.assertGreaterEqual(len(msgs), 1)
        self.assertEqual(msgs, ss.warnings)
        self.assertTrue(any("redundant" in m and "'r'" in m for m in msgs), msgs)
        self.assertTrue(all(w.filename == __file__ for w in caught))
        # A second linearisation warns again (new warnings only, once each).
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ss2 = s.linearise()
        self.assertEqual([str(w.message) for w in caught], ss2.warnings)
        self.assertEqual(len(s.warnings), 2 * len(msgs))

    def test_status_table_matches_header(self):
        with open(HEADER) as f:
            text = f.read()
        enum = re.search(r"typedef enum eom_status \{(.*?)\} eom_status;", text, re.S).group(1)
        pairs = re.findall(r"EOM_(\w+)\s*=\s*(-?\d+)", enum)
        self.assertGreater(len(pairs), 20)
        self.assertEqual({n: int(v) for n, v in pairs}, {s.name: s.value for s in eom.Status})
        for s in eom.Status:
            self.assertNotEqual(eom._lib.text(eom._lib.lib.eom_strerror(s)), "unknown status")

    def test_version(self):
        with open(HEADER) as f:
            v = re.search(r'#define EOM_VERSION_STRING "([^"]*)"', f.read()).group(1)
        self.assertEqual(eom.__version__, v)
        self.assertEqual(eom.library_version, v)

    def test_version_mismatch(self):
        # A copy of the package claiming another minor version refuses the library.
        pkg = os.path.dirname(eom.__file__)
        with tempfile.TemporaryDirectory() as tmp:
            shutil.copytree(pkg, os.path.join(tmp, "eom"),
                            ignore=shutil.ignore_patterns("__pycache__"))
            vf = os.path.join(tmp, "eom", "_version.py")
            with open(vf) as f:
                src = f.read()
            with open(vf, "w") as f:
                f.write(re.sub(r"VERSION_MINOR = \d+", "VERSION_MINOR = 99", src))
            env = dict(os.environ, PYTHONPATH=tmp)
            r = subprocess.run([sys.executable, "-c", "import eom"], env=env,
                               stderr=subprocess.PIPE, stdout=subprocess.PIPE)
            self.assertNotEqual(r.returncode, 0)
            err = r.stderr.decode()
            self.assertIn("ImportError", err)
            self.assertRegex(err, r"libeom %s .*needs libeom 0\.99\.x" % re.escape(eom.library_version))
            env["EOM_LIBRARY"] = os.path.join(tmp, "libnothing.so")
            r = subprocess.run([sys.executable, "-c", "import eom"], env=env,
                               stderr=subprocess.PIPE, stdout=subprocess.PIPE)
            self.assertIn("cannot load EOM_LIBRARY", r.stderr.decode())


if __name__ == "__main__":
    unittest.main()
