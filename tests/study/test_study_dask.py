# eom.study on a Dask LocalCluster of two worker processes gives the same
# datasets as eom study --jobs 1 (into a file, and as arrays), each worker
# process parsing each study's model once.
#
# Robust under a parallel ctest run on a loaded machine (it failed once so,
# and passed on every rerun): the workers keep their scratch space in this
# test's own folder, not in /tmp/dask-worker-space, which every Dask
# process on the machine shares and purges; the connection timeouts are
# 120 s, not 30 s, so a slow start under load is not a failed connection;
# and both workers are registered before the first study, so that the
# spec eom.study broadcasts reaches both and the per-worker check below
# does not depend on how fast the second process started.
# SPDX-License-Identifier: GPL-2.0-or-later
import os

# before dask is imported, and inherited by the worker processes
os.environ.setdefault("DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT", "120s")
os.environ.setdefault("DASK_DISTRIBUTED__COMM__TIMEOUTS__TCP", "120s")
from studytest import *  # noqa: F401,F403,E402
import eom  # noqa: E402

try:
    from dask.distributed import Client, LocalCluster
except ImportError:
    print("skipped: no dask.distributed (Debian: python3-distributed)")
    sys.exit(SKIP)

if __name__ == "__main__":
    run_study(BICYCLE, *GRID3, "--out", path("grid3-1.h5"), "--quiet")
    run_study(BICYCLE, *RANDOM, "--out", path("random-1.h5"), "--quiet")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      host="127.0.0.1", local_directory=path("dask")) as cluster, \
            Client(cluster) as client:
        client.wait_for_workers(2, timeout=300)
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
