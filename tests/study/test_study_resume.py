# --resume after SIGKILL at three moments (and after a torn last record)
# ends with datasets equal to an uninterrupted run's; a finished file is
# left alone by --resume.
# SPDX-License-Identifier: GPL-2.0-or-later
import signal
import time

from studytest import *  # noqa: F401,F403

ARGS = [BICYCLE, "--grid", "v=0:0.01:9.99", "--grid", "rake=0.29,0.31,0.33", "--chunk", "50",
        "--freq", "2", "--quiet"]
ref = path("ref.h5")
run_study(*ARGS, "--out", ref)

out = path("killed.h5")
part = out + ".part"
# the journal's final size: a 64-byte header, then per chunk 24 bytes of
# record framing, a 48-byte chunk header and the points' fields
with h5py.File(ref, "r") as f:
    per_point = 8 * sum(int(np.prod(f[k].shape[1:])) for k in
                        ("params", "max_real", "min_damping", "eig_re", "eig_im", "gain",
                         "freq_re", "freq_im")) + 4 * 4
    points = f["params"].shape[0]
journal = 64 + (points // 50) * (24 + 48) + points * per_point
sizes = []
for k, fraction in enumerate((0.0, 0.3, 0.7)):
    p = subprocess.Popen([CLI, "study"] + ARGS + ["--out", out] + (["--resume"] if k else []),
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    while p.poll() is None and not (os.path.exists(part) and
                                    os.path.getsize(part) >= fraction * journal):
        time.sleep(0.001)
    p.send_signal(signal.SIGKILL)
    p.wait()
    assert not os.path.exists(out), "killed at %.2f: the file exists already" % fraction
    sizes.append(os.path.getsize(part) if os.path.exists(part) else 0)
print("journal sizes after the kills:", sizes, "of", journal)
assert sizes[1] < sizes[2] < journal, sizes
# a kill in the middle of a record: the torn tail is dropped on resume
with open(part, "r+b") as fp:
    fp.truncate(max(64, os.path.getsize(part) - 101))
run_study(*ARGS, "--out", out, "--resume")
assert not os.path.exists(part)
same_datasets(ref, out, "resumed after three kills")
# resuming a finished file of the same study changes nothing
before = os.stat(out).st_mtime_ns
run_study(*ARGS, "--out", out, "--resume")
assert os.stat(out).st_mtime_ns == before
done()
