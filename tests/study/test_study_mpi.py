# mpirun -n 2 eom study (two processes on loopback) gives the same datasets
# as --jobs 1, on the bicycle's 3-parameter grid and on 10^4 random designs.
# SPDX-License-Identifier: GPL-2.0-or-later
from studytest import *  # noqa: F401,F403

if os.environ.get("EOM_STUDY_MPI") != "1" or not shutil.which("mpirun"):
    print("skipped: eom is built without MPI, or no mpirun")
    sys.exit(SKIP)

for name, design in (("grid3", GRID3), ("random", RANDOM)):
    run_study(BICYCLE, *design, "--out", path(name + "-1.h5"), "--quiet")
    out = path(name + "-mpi.h5")
    r = subprocess.run(["mpirun", "-n", "2", CLI, "study", BICYCLE] + design + ["--out", out],
                       env=mpi_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("results:") == 1, r.stdout  # rank 0 alone reports
    same_datasets(path(name + "-1.h5"), out, name + ": mpirun -n 2")
done()
