# Memory does not grow with the number of points: the peak RSS of a
# 16000-point quarter-car study is within 3 MB of a 1000-point one's
# (keeping ~250 bytes a point would add 3.7 MB), and under 100 MB.
# SPDX-License-Identifier: GPL-2.0-or-later
from studytest import *  # noqa: F401,F403

QCAR = os.path.join(DATA, "models", "quarter_car.json")


def peak_kb(n):
    r = subprocess.run([sys.executable, "-c",
                        "import resource,subprocess,sys;"
                        "subprocess.run(sys.argv[1:],check=True);"
                        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)",
                        CLI, "study", QCAR, "--random", "ks=10000:30000", "--random", "cs=500:3000",
                        "--count", str(n), "--chunk", "256", "--freq", "1,10", "--quiet",
                        "--force", "--out", path("m%d.h5" % n)],
                       stdout=subprocess.PIPE, check=True, universal_newlines=True)
    return int(r.stdout.split()[-1])


small, large = peak_kb(1000), peak_kb(16000)
print("peak RSS: 1000 points %d KB, 16000 points %d KB" % (small, large))
assert large - small < 3 * 1024 and large < 100 * 1024, (small, large)
done()
