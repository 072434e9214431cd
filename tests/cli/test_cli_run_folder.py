"""The run folder of a 1001-point sweep stays small (issue 17): the bicycle
v = 0:0.01:10 with its report writes at most 25 files and 30 MB, and
frequency_response.tsv holds its numbers with at most 7 significant digits
(docs/results-json.md).
Environment: EOM_CLI, EOM_TEST_DATA.  Exits 77 (skipped) without pdflatex.
SPDX-License-Identifier: GPL-2.0-or-later
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

EOM = os.environ["EOM_CLI"]
DATA = os.environ["EOM_TEST_DATA"]
failures = []

if not shutil.which("pdflatex"):
    sys.exit(77)


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)


def significant_digits(field):
    """Significant digits of a number as written ("-12.50e3" has 4)."""
    mantissa = re.split(r"[eE]", field)[0].lstrip("+-").replace(".", "")
    return len(mantissa.lstrip("0")) or 1


def main():
    work = tempfile.mkdtemp(prefix="eom-folder-")
    try:
        out = os.path.join(work, "run")
        p = subprocess.run([EOM, "run", os.path.join(DATA, "bicycle.json"), "--sweep",
                            "v=0:0.01:10", "--jobs", "2", "--out", out],
                           capture_output=True, text=True)
        check(p.returncode == 0, "eom run: %s" % p.stderr)
        folder = sorted(glob.glob(os.path.join(out, "*", "*")))[-1]
        files = [f for f in glob.glob(os.path.join(folder, "**"), recursive=True)
                 if os.path.isfile(f)]
        size = sum(os.path.getsize(f) for f in files)
        print("1001 points: %d files, %d bytes" % (len(files), size))
        check(len(files) <= 25, "1001-point sweep: %d files" % len(files))
        check(size <= 30000000, "1001-point sweep: %d bytes" % size)
        check(os.path.isfile(os.path.join(folder, "report.pdf")), "no report.pdf")
        rows = 0
        with open(os.path.join(folder, "frequency_response.tsv"), encoding="utf-8") as fp:
            for line in fp:
                if line.startswith("#") or not line[0].isdigit():
                    continue
                fields = line.split("\t")[1:]  # the parameter keeps its shortest form
                worst = max(significant_digits(f.strip()) for f in fields if f.strip())
                if worst > 7:
                    check(False, "frequency_response.tsv: %d digits in %r" % (worst, line))
                    break
                rows += 1
        check(rows > 1001, "frequency_response.tsv: %d rows" % rows)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("cli_run_folder: %d failed" % len(failures))
    sys.exit(1 if failures else 0)


main()
