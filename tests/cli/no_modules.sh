#!/bin/sh
# An eom built with EOM_DISABLE_MODULES="report;vrml": `eom run` still runs
# the analysis, says in one line that the report and the animations were
# not built, and fails when --pdf asks for the report.
#   no_modules.sh EOM MODEL
set -u
eom=$1 model=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/eom-nomod.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$eom" run "$model" --out "$tmp/a" > "$tmp/out" 2> "$tmp/err" || { cat "$tmp/err"; fail "eom run failed"; }
grep -q 'built without libeom-report' "$tmp/err" || { cat "$tmp/err"; fail "no word about the report"; }
grep -q 'built without libeom-vrml' "$tmp/err" || { cat "$tmp/err"; fail "no word about the animations"; }
find "$tmp/a" -name results.json | grep -q . || fail "no results.json"
if "$eom" run "$model" --pdf --out "$tmp/b" > /dev/null 2> "$tmp/err2"; then
  fail "--pdf succeeded without libeom-report"
fi
grep -q 'error: no report' "$tmp/err2" || { cat "$tmp/err2"; fail "--pdf: no error message"; }
echo "no-modules CLI passed"
