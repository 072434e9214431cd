# eom.study on a Dask LocalCluster of two worker processes gives the same
# datasets as eom study --jobs 1 (into a file, and as arrays).
# SPDX-License-Identifier: GPL-2.0-or-later
from studytest import *  # noqa: F401,F403
import eom

try:
    from dask.distributed import Client, LocalCluster
except ImportError:
    print("skipped: no dask.distributed (Debian: python3-distributed)")
    sys.exit(SKIP)

if __name__ == "__main__":
    run_study(BICYCLE, *GRID3, "--out", path("grid3-1.h5"), "--quiet")
    run_study(BICYCLE, *RANDOM, "--out", path("random-1.h5"), "--quiet")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      host="127.0.0.1") as cluster, Client(cluster) as client:
        grid = {"v": 0 + 0.5 * np.arange(21), "rake": 0.28 + 0.01 * np.arange(7),
                "g": [-9.81, -9.6]}
        arrays = eom.study(BICYCLE, grid=grid, freq=[1, 10], chunk=64, client=client)
        same_datasets(path("grid3-1.h5"), arrays, "grid3: Dask arrays")
        eom.study(BICYCLE, random={"v": (0, 10), "rake": (0.25, 0.35), "g": (-10, -9.6)},
                  count=10000, seed=7, freq=[3], chunk=500, client=client, batch=2,
                  out=path("random-dask.h5"))
        same_datasets(path("random-1.h5"), path("random-dask.h5"), "random: Dask file")
        workers = client.run(lambda: __import__("eom")._study._workers.__len__())
        # one model per study and process, however many tasks it ran
    assert len(workers) == 2 and all(1 <= n <= 2 for n in workers.values()), workers
    done()
