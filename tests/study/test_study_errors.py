# Bad input: each a clear message, exit 1 (2 for wrong arguments), and
# nothing overwritten.
# SPDX-License-Identifier: GPL-2.0-or-later
from studytest import *  # noqa: F401,F403


def fails(expect, *args, code=1):
    r = run_study(*args, check=False)
    assert r.returncode == code, "%s: exit %d, expected %d\n%s" % (args, r.returncode, code, r.stderr)
    assert expect in r.stderr, "%s: %r not in %r" % (args, expect, r.stderr)
    assert r.stdout == "", r.stdout


out = path("x.h5")
fails("unknown parameter 'kk'", SMD, "--grid", "kk=1,2", "--out", out)
fails("the grid is empty", SMD, "--grid", "k=", "--out", out)
fails("non-zero STEP", SMD, "--grid", "k=1:1:0", "--out", out)
fails("no design", SMD, "--out", out)
with open(path("bad-header.csv"), "w") as fp:
    fp.write("k,mass\n1,2\n")
fails("unknown parameter 'mass'", SMD, "--samples", path("bad-header.csv"), "--out", out)
with open(path("bad-number.csv"), "w") as fp:
    fp.write("k,c\n1,2\n3,abc\n")
fails("bad-number.csv:3: field 2 ('abc', parameter 'c') is not a finite number", SMD,
      "--samples", path("bad-number.csv"), "--out", out)
fails("cannot create", SMD, "--grid", "k=1,2", "--out", "/nonexistent-dir/x.h5")
fails("--out FILE.h5 is required", SMD, "--grid", "k=1,2", code=2)
fails("unknown option '--bogus'", SMD, "--grid", "k=1,2", "--out", out, "--bogus", code=2)
fails("--count goes with --random", SMD, "--grid", "k=1,2", "--count", "3", "--out", out, code=2)
# a --set that is not a number is refused before the model is read (the
# model here does not exist: its error must not come first)
r = run_study(path("no-such-model.json"), "--set", "k=2*m", "--grid", "c=1,2", "--out", out,
              check=False)
assert r.returncode == 2, r.stderr
assert r.stderr.startswith("eom study: --set k=2*m: a study takes a number"), r.stderr
assert "no-such-model" not in r.stderr, r.stderr
assert not os.path.exists(out) and not os.path.exists(out + ".part")

# an existing file is kept; a partial file of another study is not resumed
run_study(SMD, "--grid", "k=1,2", "--out", out, "--quiet")
before = open(out, "rb").read()
fails("exists (--force replaces it)", SMD, "--grid", "k=1,2", "--out", out)
fails("was made by another study", SMD, "--grid", "k=1,3", "--out", out, "--resume")
assert open(out, "rb").read() == before
os.remove(out)
# a partial file of another study (opened, never finished), and one that
# is not a study's journal at all
import eom  # noqa: E402
spec = eom._study._spec(SMD, {"k": [1, 3]}, None, None, None, 0, None, 1024, False, {})
eom._study._File(eom._study._Study(spec), out, 0, "").close()
assert os.path.exists(out + ".part")
fails("a partial study is there", SMD, "--grid", "k=1,2", "--out", out)
fails("was made by another study", SMD, "--grid", "k=1,2", "--out", out, "--resume")
with open(out + ".part", "wb") as fp:
    fp.write(b"x" * 200)
fails("not the partial file of a study", SMD, "--grid", "k=1,2", "--out", out, "--resume")
assert open(out + ".part", "rb").read() == b"x" * 200
os.remove(out + ".part")
# a symbolic link at the output is refused as every writer refuses it
# (base/file.h), in the same words: neither replaced nor written through
target = path("target.h5")
with open(target, "wb") as fp:
    fp.write(b"kept")
os.symlink(target, out)
fails("cannot write %s: it is a symbolic link" % out, SMD, "--grid", "k=1,2", "--out", out,
      "--force")
assert os.path.islink(out) and os.readlink(out) == target
assert open(target, "rb").read() == b"kept"
assert not [n for n in os.listdir(WORK) if n.startswith("x.h5.part-")], os.listdir(WORK)
# ... refused when the file is opened, before any point is computed: no
# journal was written for a file that could never be finished
assert not os.path.lexists(out + ".part"), "the points were computed before the refusal"
os.remove(out)
# a symbolic link at the journal is refused the same way and never written
# through: --force does not truncate what it names, --resume does not
# append to it (even a journal of this very study)
os.symlink(target, out + ".part")
fails("cannot write %s.part: it is a symbolic link" % out, SMD, "--grid", "k=1,2", "--out",
      out, "--force")
assert open(target, "rb").read() == b"kept"
os.remove(out + ".part")
same = eom._study._spec(SMD, {"k": [1, 3]}, None, None, None, 0, None, 1024, True, {})
study = eom._study._Study(same)
assert study.id in run_study(SMD, "--grid", "k=1,3", "--out", path("same.h5")).stdout
eom._study._File(study, out, 0, "").close()
os.rename(out + ".part", target)
journal = open(target, "rb").read()
os.symlink(target, out + ".part")
fails("cannot write %s.part: it is a symbolic link" % out, SMD, "--grid", "k=1,3", "--out",
      out, "--resume")
assert open(target, "rb").read() == journal
assert os.path.islink(out + ".part") and not os.path.lexists(out)
done()
