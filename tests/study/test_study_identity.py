# Bit-identical datasets whatever the threads, and from eom.study (Python,
# in-process and into a file), on the bicycle's 3-parameter grid and on
# 10^4 random designs.
# SPDX-License-Identifier: GPL-2.0-or-later
from studytest import *  # noqa: F401,F403
import eom

for name, design in (("grid3", GRID3), ("random", RANDOM)):
    eom_args = [BICYCLE] + design
    run_study(*eom_args, "--jobs", "1", "--out", path(name + "-1.h5"), "--quiet")
    run_study(*eom_args, "--jobs", "2", "--out", path(name + "-2.h5"), "--quiet")
    n = same_datasets(path(name + "-1.h5"), path(name + "-2.h5"), name + ": --jobs 1 / 2")
    assert n >= 14, n

ref = datasets(path("grid3-1.h5"))
grid = {"v": 0 + 0.5 * np.arange(21), "rake": 0.28 + 0.01 * np.arange(7), "g": [-9.81, -9.6]}
arrays = eom.study(BICYCLE, grid=grid, freq=[1, 10], chunk=64)
same_datasets(ref, arrays, "grid3: eom.study arrays")
# the points are the product of the axes, the last fastest
assert ref["params"].shape == (21 * 7 * 2, 3)
assert np.array_equal(ref["params"][:, 0], np.repeat(grid["v"], 14))
assert np.array_equal(ref["params"][:, 2], np.tile(grid["g"], 147))
eom.study(BICYCLE, random={"v": (0, 10), "rake": (0.25, 0.35), "g": (-10, -9.6)}, count=10000,
          seed=7, freq=[3], chunk=500, jobs=2, out=path("random-py.h5"))
same_datasets(path("random-1.h5"), path("random-py.h5"), "random: eom.study file")
with h5py.File(path("random-1.h5"), "r") as f:
    assert list(f.attrs["parameter_names"]) == ["v", "rake", "g"]
    assert f.attrs["design"] == "random" and f.attrs["seed"] == 7
    assert f.attrs["points"] == 10000 and f["eig_re"].compression == "gzip"
    assert f["eig_re"].chunks == (500, f["eig_re"].shape[1])
done()
