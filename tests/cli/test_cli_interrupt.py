"""An interrupted `eom run` never leaves output that looks complete (issue
14): the bicycle with a fine sweep is killed with SIGTERM at several
moments (while it computes, and at several delays after its run folder
appears, while it writes).  After each kill:
- eom died of SIGTERM (the handler re-raises it), unless it had finished;
- a folder with a finished run's name (HH-MM-SS[-k]) is complete: all
  points in results.json, the last point's files there (one killed after
  its rename, while eom frees its memory, may exist; any other may not);
- every results.json anywhere parses;
- no temporary file (NAME.part-PID-N) is left: the handler removed them.
At least three kills must land while the folder is being written, or the
test has not tested what it is for.  A run left alone finishes normally.
Environment: EOM_CLI, EOM_TEST_DATA.
SPDX-License-Identifier: GPL-2.0-or-later
"""
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

EOM = os.environ["EOM_CLI"]
BIKE = os.path.join(os.environ["EOM_TEST_DATA"], "bicycle.json")
NPOINTS = 501
ARGS = ["run", BIKE, "--sweep", "v=0:0.02:10", "--jobs", "2", "--noreport", "--noanimate",
        "--quiet"]
# The kill "while computing" needs a sweep that outlasts its 0.3 s wait on a
# quiet machine: 501 points take about 0.2 s since the sweep got faster
# (issue 20), 10001 points several seconds.
LONG_ARGS = [a if a != "v=0:0.02:10" else "v=0:0.001:10" for a in ARGS]
FINISHED = re.compile(r"^\d\d-\d\d-\d\d(-\d+)?$")
TEMP_FILE = re.compile(r"\.part-\d+-\d+$")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def folders(out):
    return [d for d in glob.glob(os.path.join(out, "*", "*")) if os.path.isdir(d)]


def start(out, args=ARGS):
    return subprocess.Popen([EOM] + args + ["--out", out], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)


def complete(folder):
    """Every file a finished run of ARGS has: results.json of all points,
    the tables, the state spaces and the index, which is written last."""
    try:
        with open(os.path.join(folder, "results.json"), "rb") as f:
            doc = json.loads(f.read().decode("utf-8"))
    except (OSError, ValueError):
        return False
    return len(doc["points"]) == NPOINTS and all(
        os.path.exists(os.path.join(folder, name))
        for name in ("statespaces.json", "modes.tsv", "frequency_response.tsv", "README.txt"))


def inspect(out, rc, what):
    finished = [d for d in folders(out) if FINISHED.match(os.path.basename(d))]
    if rc == 0:
        check(len(finished) == 1, "%s: finished, %d finished folders" % (what, len(finished)))
    else:
        check(rc == -signal.SIGTERM, "%s: exit %s, not killed by SIGTERM" % (what, rc))
        check(len(finished) <= 1, "%s: killed, %d finished folders" % (what, len(finished)))
    # A folder with a finished run's name is complete (a kill after the
    # rename, while eom frees its memory, may leave one).
    for d in finished:
        check(complete(d), "%s: %s looks finished and is not complete" % (what, d))
    for path in glob.glob(os.path.join(out, "**", "results.json"), recursive=True):
        try:
            with open(path, "rb") as f:
                json.loads(f.read().decode("utf-8"))
        except ValueError as e:
            check(False, "%s: %s does not parse: %s" % (what, path, e))
    left = [p for p in glob.glob(os.path.join(out, "**", "*"), recursive=True)
            if os.path.isfile(p) and TEMP_FILE.search(p)]
    check(not left, "%s: temporary files left: %s" % (what, left[:3]))


def kill_after_folder(delay, work):
    """SIGTERM delay seconds after the run folder appears; True when the
    kill came while eom was writing it."""
    out = tempfile.mkdtemp(dir=work)
    p = start(out)
    while p.poll() is None and not folders(out):
        time.sleep(0.002)
    time.sleep(delay)
    writing = p.poll() is None
    p.send_signal(signal.SIGTERM)
    p.communicate()
    inspect(out, p.returncode, "SIGTERM %.3f s after the folder" % delay)
    return writing and p.returncode != 0


def main():
    work = tempfile.mkdtemp()
    try:
        # While computing: no folder yet.
        out = tempfile.mkdtemp(dir=work)
        p = start(out, LONG_ARGS)
        time.sleep(0.3)
        p.send_signal(signal.SIGTERM)
        p.communicate()
        inspect(out, p.returncode, "SIGTERM while computing")
        check(p.returncode == 0 or not folders(out) or
              all(".part-" in os.path.basename(d) for d in folders(out)),
              "a folder before the sweep ended")
        while_writing = sum(kill_after_folder(d, work)
                            for d in (0.0, 0.01, 0.05, 0.1, 0.25, 0.5, 1.0, 2.0))
        check(while_writing >= 3, "only %d kills landed while the folder was written: the sweep "
              "writes too fast for this test" % while_writing)
        out = tempfile.mkdtemp(dir=work)
        p = start(out)
        err = p.communicate()[1]
        check(p.returncode == 0, "an uninterrupted run: exit %d, %r" % (p.returncode, err))
        inspect(out, p.returncode, "uninterrupted")
        print("cli_interrupt: %d kills while writing" % while_writing)
    finally:
        shutil.rmtree(work)
    print("cli_interrupt: %d failed" % len(failures))
    sys.exit(1 if failures else 0)


main()
