# The installed package (cmake --install, components runtime and python)
# finds the installed libeom by itself: no EOM_LIBRARY, no LD_LIBRARY_PATH.
# SPDX-License-Identifier: GPL-2.0-or-later
import glob
import os
import subprocess
import sys
import tempfile
import unittest

import eomtest  # noqa: F401  (skips without numpy / with sanitizers)


class Install(unittest.TestCase):
    def test_installed_package(self):
        cmake, build = os.environ["CMAKE_COMMAND"], os.environ["EOM_BUILD_DIR"]
        with tempfile.TemporaryDirectory() as prefix:
            for component in ("runtime", "python"):
                subprocess.run([cmake, "--install", build, "--prefix", prefix,
                                "--component", component], check=True, stdout=subprocess.DEVNULL)
            inits = glob.glob(os.path.join(prefix, "**", "eom", "__init__.py"), recursive=True)
            self.assertEqual(len(inits), 1, inits)
            site = os.path.dirname(os.path.dirname(inits[0]))
            env = {k: v for k, v in os.environ.items()
                   if k not in ("EOM_LIBRARY", "LD_LIBRARY_PATH", "PYTHONPATH")}
            env["PYTHONPATH"] = site
            code = ("import eom; print(eom.library_path); "
                    "print(eom.load(%r).linearise().analyse().eigenvalues.size)"
                    % eomtest.data("smd.json"))
            r = subprocess.run([sys.executable, "-c", code], env=env, check=True,
                               stdout=subprocess.PIPE, cwd=prefix)
            lib_path, count = r.stdout.decode().split()
            self.assertTrue(os.path.realpath(lib_path).startswith(os.path.realpath(prefix)), lib_path)
            self.assertEqual(count, "2")


if __name__ == "__main__":
    unittest.main()
