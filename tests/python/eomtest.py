# Shared set-up of the Python binding's tests: skip (exit 77) when numpy is
# missing or libeom was built with sanitizers; paths from the environment
# that tests/python/CMakeLists.txt sets.
# SPDX-License-Identifier: GPL-2.0-or-later
import json
import math
import os
import struct
import subprocess
import sys

SKIP = 77

if os.environ.get("EOM_SANITIZED"):
    print("skipped: libeom is built with sanitizers (EOM_SANITIZE=ON)")
    sys.exit(SKIP)
try:
    import numpy as np  # noqa: F401
except ImportError:
    print("skipped: numpy is not installed for %s" % sys.executable)
    sys.exit(SKIP)

import eom  # noqa: E402

DATA = os.environ.get("EOM_TEST_DATA",
                      os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data"))
CLI = os.environ.get("EOM_CLI")


def data(name):
    return os.path.join(DATA, name)


def cli_json(*args):
    """Runs the eom command and parses its JSON output, keeping every bit:
    integers become floats (-0 stays -0.0), null becomes None."""
    out = subprocess.run([CLI] + list(args), check=True, stdout=subprocess.PIPE).stdout
    return json.loads(out.decode(), parse_int=float, parse_float=float)


def bits(x):
    return struct.pack("<d", float(x))


def same_number(c, p):
    """c from JSON (%.17g; None for non-finite), p a Python double."""
    if c is None:
        return not math.isfinite(p)
    return bits(c) == bits(p)


def assert_same_numbers(tc, cvals, pvals, what):
    pvals = np.asarray(pvals, dtype=float).ravel()
    cvals = list(cvals)
    tc.assertEqual(len(cvals), pvals.size, what + ": length")
    for k, (c, p) in enumerate(zip(cvals, pvals)):
        if not same_number(c, p):
            tc.fail("%s[%d]: C %r, Python %r" % (what, k, c, p))


def assert_same_matrix(tc, rows, m, what):
    """rows: the CLI's array of rows; m: a numpy matrix."""
    m = np.asarray(m)
    if not rows:
        tc.assertEqual(m.size, 0, what)
        return
    tc.assertEqual(m.shape, (len(rows), len(rows[0])), what + ": shape")
    assert_same_numbers(tc, [x for r in rows for x in r], m, what)


def same_array_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
