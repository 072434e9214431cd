# Shared set-up of the study tests: skip (77) without h5py, numpy or with a
# sanitized libeom; running `eom study`, comparing files bit for bit.
# SPDX-License-Identifier: GPL-2.0-or-later
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
if os.environ.get("EOM_SANITIZED"):
    print("skipped: libeom is built with sanitizers")
    sys.exit(SKIP)
try:
    import h5py
    import numpy as np
except ImportError as e:
    print("skipped: %s for %s" % (e, sys.executable))
    sys.exit(SKIP)

CLI = os.environ["EOM_CLI"]
DATA = os.environ["EOM_TEST_DATA"]
BICYCLE = os.path.join(DATA, "bicycle.json")
SMD = os.path.join(DATA, "smd.json")
# the 3-parameter grid and the 10^4 random designs of the bicycle
GRID3 = ["--grid", "v=0:0.5:10", "--grid", "rake=0.28:0.01:0.34", "--grid", "g=-9.81,-9.6",
         "--freq", "1,10", "--chunk", "64"]
RANDOM = ["--random", "v=0:10", "--random", "rake=0.25:0.35", "--random", "g=-10:-9.6",
          "--count", "10000", "--seed", "7", "--freq", "3", "--chunk", "500"]
WORK = tempfile.mkdtemp(prefix="eom-study-test-")


def path(name):
    return os.path.join(WORK, name)


def run_study(*args, check=True, env=None):
    r = subprocess.run([CLI, "study"] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       env=env, universal_newlines=True)
    if check and r.returncode != 0:
        raise AssertionError("eom study %s: exit %d\n%s" % (" ".join(args), r.returncode, r.stderr))
    return r


def datasets(file):
    """Every dataset of a study file as name -> numpy array."""
    with h5py.File(file, "r") as f:
        return {k: f[k][()] for k in f.keys()}


def same_datasets(a, b, what):
    """a, b: files or dicts of arrays; every dataset bit-identical."""
    a = datasets(a) if isinstance(a, str) else a
    b = datasets(b) if isinstance(b, str) else b
    keys = set(a) & set(b)
    per_point = {"params", "status", "eig_re", "eig_im", "eig_count", "unstable", "max_real",
                 "min_damping", "structural_zeros", "failed_point", "failed_message"}
    assert per_point <= keys, "%s: missing %s" % (what, per_point - keys)
    assert {k for k in set(a) ^ set(b) if k in ("gain", "freq_re", "freq_im")} == set(), what
    for k in sorted(keys):
        x, y = a[k], b[k]
        if k == "failed_message":
            assert [str(s, "utf-8") if isinstance(s, bytes) else s for s in x] == list(y) or \
                list(x) == list(y), what + ": " + k
            continue
        x, y = np.asarray(x), np.asarray(y)
        assert x.shape == y.shape and x.dtype == y.dtype and x.tobytes() == y.tobytes(), \
            "%s: dataset %s differs" % (what, k)
    return len(keys)


def mpi_env():
    env = dict(os.environ)
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_btl="self,tcp",
               OMPI_MCA_btl_tcp_if_include="lo", OMPI_MCA_oob_tcp_if_include="lo",
               OMPI_MCA_plm="isolated", OMPI_MCA_btl_vader_single_copy_mechanism="none")
    return env


def done():
    shutil.rmtree(WORK, ignore_errors=True)
    print("ok")
