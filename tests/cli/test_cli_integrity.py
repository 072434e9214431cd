"""eom's output is complete or visibly not, in any locale (issue 14):
- a failed write to standard output (/dev/full) is exit status 1 with a
  message, for --help, --version, linearise and run;
- under LC_ALL=de_DE.UTF-8 (checked to be in force: eom's own system
  messages come out in German) run and linearise write '.' numbers, the
  same bytes as in the C locale;
- names with tabs, newlines, '#' and backslashes leave every table
  readable by numpy.loadtxt, with the names escaped;
- items sharing a name get distinct preload keys (the Python binding's
  rule), so no preload is lost to a repeated JSON key;
- every JSON output is valid UTF-8;
- a failed build of the report's system fails the run (an LD_PRELOAD shim
  makes that one build fail);
- a failed analysis part (the frequency response, through the same shim
  failing LAPACKE_dgehrd_work) fails the run (exit 1, the part named) and
  its table holds no data (issue 13, item 5);
- linearise --output writes its file whole.
Environment: EOM_CLI (the eom program), EOM_TEST_DATA, EOM_FAIL_BUILD_SHIM.
Exits 77 (skipped) without numpy.
SPDX-License-Identifier: GPL-2.0-or-later
"""
import glob
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import numpy
except ImportError:
    sys.exit(77)

EOM = os.environ["EOM_CLI"]
DATA = os.environ["EOM_TEST_DATA"]
SMD = os.path.join(DATA, "smd.json")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(args, env=None, stdout=subprocess.PIPE, cwd=None):
    e = dict(os.environ)
    e.pop("LANGUAGE", None)
    e.update(env or {})
    return subprocess.run([EOM] + args, stdout=stdout, stderr=subprocess.PIPE, env=e, cwd=cwd)


def full_stdout():
    with open("/dev/full", "w") as full:
        for args in (["--help"], ["--version"], ["linearise", "--help"],
                     ["linearise", SMD], ["run", "--help"]):
            p = run(args, stdout=full)
            check(p.returncode == 1 and b"standard output" in p.stderr,
                  "eom %s > /dev/full: exit %d, stderr %r" % (" ".join(args), p.returncode, p.stderr))
        with tempfile.TemporaryDirectory() as out:
            p = run(["run", SMD, "--out", out, "--noreport", "--noanimate"], stdout=full)
            check(p.returncode == 1 and b"standard output" in p.stderr,
                  "eom run > /dev/full: exit %d, stderr %r" % (p.returncode, p.stderr))


def run_folder(out):
    dirs = glob.glob(os.path.join(out, "*", "*"))
    check(len(dirs) == 1, "one run folder in %s: %s" % (out, dirs))
    return dirs[0] if dirs else out


def files_of(folder):
    return {os.path.relpath(p, folder): open(p, "rb").read()
            for p in glob.glob(os.path.join(folder, "**", "*"), recursive=True) if os.path.isfile(p)}


def locale_proof():
    german = {"LC_ALL": "de_DE.UTF-8"}
    # The locale exists, and eom really runs in it: its system messages
    # (strerror, after setlocale(LC_ALL, "")) are German.
    p = run(["linearise", "/nonexistent/model.json"], env=german)
    check(b"Datei oder Verzeichnis nicht gefunden" in p.stderr,
          "de_DE.UTF-8 not in force in eom (generate it: tools/install-deps.sh): %r" % p.stderr)
    c_out = run(["linearise", SMD], env={"LC_ALL": "C"}).stdout
    de_out = run(["linearise", SMD], env=german).stdout
    check(c_out == de_out and b"0.1" in de_out, "linearise differs under de_DE.UTF-8")
    json.loads(de_out.decode("utf-8"))
    bike = os.path.join(DATA, "bicycle.json")
    runs = {}
    for name, env in (("C", {"LC_ALL": "C"}), ("de", german)):
        out = tempfile.mkdtemp()
        p = run(["run", bike, "--sweep", "v=3:0.5:7", "--out", out, "--noreport",
                 "--noanimate"], env=env)
        check(p.returncode == 0, "run under %s: %r" % (name, p.stderr))
        summary = p.stdout[:p.stdout.rindex(b"results: ")]  # less the folder's name
        runs[name] = (files_of(run_folder(out)), summary)
        shutil.rmtree(out)
    check(runs["C"] == runs["de"], "eom run writes other bytes under de_DE.UTF-8")
    files, summary = runs["de"]
    check(b"stability boundary: v = " in summary and b"," not in summary.split(b"= ")[1][:6],
          "summary numbers under de_DE: %r" % summary)
    json.loads(files["results.json"].decode("utf-8"))
    table = numpy.loadtxt(io.BytesIO(files["eigenvalues.tsv"]), delimiter="\t")
    check(table.shape[1] == 8 and table[0, 0] == 3.0, "eigenvalues.tsv under de_DE")


NAMES_MODEL = r"""{
  "name": "Names\twith\ntabs # and newlines \u00e4",
  "items": [
    {"type": "body", "name": "block\tB\n#1", "mass": 1, "location": [0, 0, 1]},
    {"type": "rigid_point", "name": "holder", "body1": "block\tB\n#1", "body2": "ground",
     "location": [0, 0, 1], "forces": 2, "moments": 3, "axis": [0, 0, 1]},
    {"type": "flex_point", "name": "holder", "body1": "block\tB\n#1", "body2": "ground",
     "location": [0, 0, 0.5], "forces": 1, "moments": 0, "axis": [0, 0, 1],
     "stiffness": [10, 0], "damping": [0.1, 0]},
    {"type": "flex_point", "name": "holder#2", "body1": "block\tB\n#1", "body2": "ground",
     "location": [0, 0, 0.5], "forces": 1, "moments": 0, "axis": [0, 0, 1],
     "stiffness": [1, 0]},
    {"type": "actuator", "name": "f\tin\nput", "body1": "block\tB\n#1", "body2": "ground",
     "location1": [0, 0, 1], "location2": [0, 0, 0]},
    {"type": "sensor", "name": "z\\out#", "body1": "block\tB\n#1", "body2": "ground",
     "location1": [0, 0, 1], "location2": [0, 0, 0]}
  ]
}"""


def unescape(field):
    """The inverse of the tables' escapes (docs/results-json.md)."""
    out, i = [], 0
    while i < len(field):
        if field[i] == "\\":
            c = field[i + 1]
            if c == "x":
                out.append(chr(int(field[i + 2:i + 4], 16)))
                i += 4
                continue
            out.append({"t": "\t", "n": "\n", "r": "\r", "\\": "\\"}[c])
            i += 2
            continue
        out.append(field[i])
        i += 1
    return "".join(out)


def names_and_keys(work):
    model = os.path.join(work, "names.json")
    with open(model, "w") as f:
        f.write(NAMES_MODEL)
    lin = run(["linearise", model])
    check(lin.returncode == 0, "linearise names.json: %r" % lin.stderr)
    text = lin.stdout.decode("utf-8")  # strict: valid UTF-8
    seen = []
    doc = json.loads(text, object_pairs_hook=lambda pairs: seen.append(pairs) or dict(pairs))
    keys = [k for k, _ in next(p for p in seen if any(k.startswith("holder") for k, _ in p))]
    check(len(keys) == len(set(keys)) == 3, "preload keys unique: %s" % keys)
    check(keys == ["holder", "holder#2", "holder#2#3"], "preload keys by the binding's rule: %s"
          % keys)
    check(doc["name"].startswith("Names\twith\n"), "name kept in JSON: %r" % doc["name"])
    out = os.path.join(work, "names-out")
    p = run(["run", model, "--out", out, "--noreport", "--noanimate"])
    check(p.returncode == 0, "run names.json: %r" % p.stderr)
    folder = run_folder(out)
    for path in glob.glob(os.path.join(folder, "*.json")):
        json.loads(open(path, "rb").read().decode("utf-8"))
    for path in glob.glob(os.path.join(folder, "*.tsv")):
        lines = open(path, encoding="utf-8").read().split("\n")
        ncols = len(lines[0][2:].split("\t"))
        if os.path.basename(path).startswith("modes"):
            rows = numpy.loadtxt(path, delimiter="\t", dtype=str, comments=None, skiprows=1)
            rows = numpy.atleast_2d(rows)
            check(all(unescape(r[4]) == "block\tB\n#1" for r in rows), "body names in %s" % path)
        else:
            rows = numpy.atleast_2d(numpy.loadtxt(path, delimiter="\t"))
        check(rows.shape[1] == ncols and rows.shape[0] == len(lines) - 2,
              "%s: %s rows x columns, header of %d" % (path, rows.shape, ncols))
        if os.path.basename(path).startswith("frequency_"):
            check(unescape(lines[0].split("\t")[2]) == "|z\\out#/f\tin\nput| dB",
                  "escaped header of %s: %r" % (path, lines[0]))


def report_build_fails(work):
    shim = os.environ.get("EOM_FAIL_BUILD_SHIM")
    if not shim:
        return
    out = os.path.join(work, "report-out")
    p = run(["run", SMD, "--out", out, "--noanimate"],
            env={"LD_PRELOAD": shim, "EOM_TEST_FAIL_BUILD_AT": "3"})
    check(p.returncode == 1 and b"report could not be written" in p.stderr,
          "report build failure: exit %d, %r" % (p.returncode, p.stderr))
    check(not glob.glob(os.path.join(out, "*", "[0-9][0-9]-[0-9][0-9]-[0-9][0-9]")),
          "a failed run left a finished-looking folder")


def analysis_part_fails(work):
    shim = os.environ.get("EOM_FAIL_BUILD_SHIM")
    if not shim:
        return
    out = os.path.join(work, "part-out")
    p = run(["run", SMD, "--out", out, "--no-animate", "--no-report"],
            env={"LD_PRELOAD": shim, "EOM_TEST_FAIL_HESSENBERG": "1"})
    check(p.returncode == 1 and b"the frequency response failed" in p.stderr,
          "failed frequency response: exit %d, %r" % (p.returncode, p.stderr))
    tables = glob.glob(os.path.join(out, "*", "*", "frequency_response.tsv"))
    rows = [l for t in tables for l in open(t) if not l.startswith("#")]
    check(rows == [], "a failed frequency response wrote %d rows of data" % len(rows))
    with_part = run(["run", SMD, "--out", out, "--no-animate", "--no-report"])
    check(with_part.returncode == 0, "the same run without the shim: exit %d" % with_part.returncode)


def linearise_output(work):
    target = os.path.join(work, "lin.json")
    p = run(["linearise", SMD, "--output", target])
    check(p.returncode == 0 and p.stdout == b"", "linearise --output: %r" % p.stderr)
    check(json.load(open(target))["states"] == 3, "linearise --output content")
    check(os.listdir(work).count("lin.json") == 1 and
          not [n for n in os.listdir(work) if ".part-" in n], "temporary file left")
    p = run(["linearise", SMD, "--output", "/nonexistent/dir/x.json"])
    check(p.returncode == 1 and b"cannot write /nonexistent/dir/x.json" in p.stderr,
          "linearise --output to a missing folder: %r" % p.stderr)


def main():
    full_stdout()
    locale_proof()
    work = tempfile.mkdtemp()
    try:
        names_and_keys(work)
        report_build_fails(work)
        analysis_part_fails(work)
        linearise_output(work)
    finally:
        shutil.rmtree(work)
    print("cli_integrity: %d failed" % len(failures))
    sys.exit(1 if failures else 0)


main()
