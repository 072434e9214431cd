"""The report, the animations and the run folder an engineer reads at a
glance (issue 17):
- one mode numbering: the report's "Mode N", the VRML files mode_NN.wrl
  and their titles, and eigenvalue N of results.json (full car, bicycle);
- a sweep animates the point nearest the first stability boundary (or
  --animate-at's), with the parameter value and units in every VRML title
  and in the report;
- parameter units from the object form {"value", "units", "description"}
  on the sweep axes (pdftotext) and in results.json;
- the bicycle's stable window in words;
- a 51-point sweep writes at most 25 files and 2 MB;
- numbers in the shortest round-trip form: sweep values (0.6, not
  0.6000000000000001), the terminal's eigenvalues read back exactly, no
  "-0".
Environment: EOM_CLI, EOM_TEST_DATA.  Exits 77 (skipped) without pdflatex
or pdftotext.
SPDX-License-Identifier: GPL-2.0-or-later
"""
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

EOM = os.environ["EOM_CLI"]
DATA = os.environ["EOM_TEST_DATA"]
failures = []

if not shutil.which("pdflatex") or not shutil.which("pdftotext"):
    sys.exit(77)


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)


def run(args, out):
    p = subprocess.run([EOM, "run"] + args + ["--out", out], capture_output=True, text=True)
    check(p.returncode == 0, "eom run %s: %s" % (args, p.stderr))
    folders = sorted(glob.glob(os.path.join(out, "*", "*")))
    return p.stdout, folders[-1] if folders else out


def pdf_text(folder):
    return subprocess.run(["pdftotext", os.path.join(folder, "report.pdf"), "-"],
                          capture_output=True, text=True).stdout


def vrml_modes(folder):
    return sorted(int(m) for m in re.findall(r"mode_(\d+)\.wrl",
                                             " ".join(os.listdir(os.path.join(folder, "vrml")))))


def vrml_titles(folder):
    titles = []
    for path in glob.glob(os.path.join(folder, "vrml", "*.wrl")):
        titles += re.findall(r'title "([^"]*)"', open(path, encoding="utf-8").read())
    return titles


def check_numbering(folder, text, point, what):
    """Report "Mode N" labels, mode_NN.wrl and eigenvalue N agree."""
    doc = json.load(open(os.path.join(folder, "results.json")))
    p = doc["points"][point]
    ev = p["eigenvalues"]
    drawn = [k + 1 for k in range(p["structural_zeros"], len(ev)) if ev[k][1] >= 0]
    files = vrml_modes(folder)
    check(files and set(files) <= set(drawn), "%s: files %s, not eigenvalues %s" % (what, files,
                                                                                    drawn))
    if text is not None:  # a sweep's report has no mode paragraphs
        labels = sorted(set(int(m) for m in re.findall(r"^Mode (\d+)", text, re.M)))
        check(labels and set(labels) <= set(drawn) and set(files) <= set(labels),
              "%s: report modes %s, files %s" % (what, labels, files))
    for n in files:
        title = open(os.path.join(folder, "vrml", "mode_%02d.wrl" % n), encoding="utf-8").read()
        check(": mode %d," % n in title, "%s: mode_%02d.wrl's title is another mode" % (what, n))
    return doc


def bicycle_model(work):
    src = open(os.path.join(DATA, "bicycle.json"), encoding="utf-8").read()
    model = src.replace('"v": 5.0', '"v": {"value": 5.0, "units": "m/s", '
                        '"description": "forward speed"}')
    check(model != src, "bicycle model: the parameter v not found")
    path = os.path.join(work, "bicycle.json")
    open(path, "w", encoding="utf-8").write(model)
    return path


def test_bicycle_sweep(work):
    out, folder = run([bicycle_model(work), "--sweep", "v=0:0.2:10"], os.path.join(work, "b"))
    files = [f for f in glob.glob(os.path.join(folder, "**"), recursive=True) if os.path.isfile(f)]
    size = sum(os.path.getsize(f) for f in files)
    check(len(files) <= 25, "51-point sweep: %d files" % len(files))
    check(size <= 2000000, "51-point sweep: %d bytes" % size)
    text = pdf_text(folder)
    check("stable for 4.29238 < v < 6.02426 m/s" in re.sub(r"\s+", " ", text),
          "the stable window sentence is missing")
    check(text.count("v (m/s)") >= 4, "units on the sweep axes: %d" % text.count("v (m/s)"))
    check("v = 4.2 m/s" in text, "the report does not name the animated point")
    raw = open(os.path.join(folder, "results.json"), encoding="utf-8").read()
    doc = json.loads(raw)
    check(doc["animated_point"] == 21, "animated point %s, not v = 4.2" % doc["animated_point"])
    check(doc["parameter_info"]["v"] == {"units": "m/s", "description": "forward speed"},
          "parameter_info: %s" % doc["parameter_info"])
    check("0.6000000000000001" not in raw and doc["sweep"]["values"][3] == 0.6,
          "sweep values not in decimal form")
    titles = vrml_titles(folder)
    check(titles and all("(v = 4.2 m/s)" in t for t in titles), "VRML titles: %s" % titles)
    check_numbering(folder, None, 21, "bicycle")
    check("animations: v = 4.2 m/s" in out, "summary: %s" % out)
    _, folder = run([bicycle_model(work), "--sweep", "v=0:0.2:10", "--animate-at", "v=7.05",
                     "--noreport"], os.path.join(work, "b7"))
    titles = vrml_titles(folder)
    check(titles and all("(v = 7 m/s)" in t for t in titles), "--animate-at: %s" % titles)


def test_full_car(work):
    out, folder = run([os.path.join(DATA, "models", "full_car.json")], os.path.join(work, "f"))
    check_numbering(folder, pdf_text(folder), 0, "full car")
    doc = json.load(open(os.path.join(folder, "results.json")))
    ev = doc["points"][0]["eigenvalues"]
    rows = [l.split() for l in out.splitlines() if re.match(r"^\s+\d+\s", l)]
    check(len(rows) == len(ev), "summary rows %d, eigenvalues %d" % (len(rows), len(ev)))
    for row in rows:
        k = int(row[0]) - 1
        check(float(row[1]) == ev[k][0] and float(row[2]) == ev[k][1],
              "summary eigenvalue %d is not the shortest round-trip form" % (k + 1))
    check(not re.search(r"(^|\s)-0(\s|$)", out), "summary prints -0")


def main():
    work = tempfile.mkdtemp(prefix="eom-report-")
    try:
        test_bicycle_sweep(work)
        test_full_car(work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("cli_report: %d failed" % len(failures))
    sys.exit(1 if failures else 0)


main()
