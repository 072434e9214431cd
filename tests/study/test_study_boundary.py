# The bicycle's stability map on a (v, rake) grid against the 1-D
# boundaries of eom run --sweep at each rake (to the grid resolution), and
# the weave and capsize speeds at the nominal parameters, refined by a grid
# of step 1e-9, against the published values (to 1e-8).
# SPDX-License-Identifier: GPL-2.0-or-later
import json

from studytest import *  # noqa: F401,F403

RAKES = ["0.28", "0.3141592653589793", "0.34"]
V = 0.2 * np.arange(51)
run_study(BICYCLE, "--grid", "v=0:0.2:10", "--grid", "rake=" + ",".join(RAKES), "--out", path("map.h5"),
    "--quiet")
with h5py.File(path("map.h5"), "r") as f:
    unstable = f["unstable"][()].reshape(len(V), len(RAKES))
    assert np.array_equal(f["params"][:, 0].reshape(len(V), len(RAKES))[:, 0], V)

for j, rake in enumerate(RAKES):
    run = path("run-%d" % j)
    subprocess.run([CLI, "run", BICYCLE, "--sweep", "v=0:0.2:10", "--set", "rake=" + rake,
                    "--out", run, "--quiet"], check=True)
    found = [os.path.join(d, "results.json") for d, _, files in os.walk(run) if "results.json" in files]
    bounds = json.load(open(found[0]))["stability_boundaries"]
    assert bounds, "rake %s: no boundaries" % rake
    # the change of the unstable count over each grid interval, from the sweep
    expect = np.zeros(len(V) - 1, dtype=int)
    for b in bounds:
        i = int(np.searchsorted(V, b["value"]) - 1)
        expect[i] += b["direction"] * (1 if b["kind"] == "real" else 2)
    got = np.diff(unstable[:, j])
    assert np.array_equal(got, expect), "rake %s:\nstudy %s\nsweep %s" % (rake, got, expect)

# refined at the nominal parameters: published (Meijaard et al. 2007)
for name, published in (("weave", 4.29238253634111), ("capsize", 6.02426201538837)):
    first = round(published - 5e-9, 9)
    out = path(name + ".h5")
    run_study(BICYCLE, "--grid", "v=%.9f:1e-9:%.9f" % (first, first + 1e-8), "--out", out, "--quiet")
    with h5py.File(out, "r") as f:
        v, n = f["params"][:, 0], f["unstable"][()]
    change = np.nonzero(np.diff(n))[0]
    assert len(change) == 1, (name, n)
    lo, hi = v[change[0]], v[change[0] + 1]
    assert lo <= published <= hi and hi - lo <= 1e-8 * 1.01, (name, lo, hi, published)
done()
