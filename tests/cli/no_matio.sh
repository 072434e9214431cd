#!/bin/sh
# An eom built without libmatio: `eom linearise --format mat` says in one
# line that it was not built, exits 1 and leaves no file.
#   no_matio.sh EOM MODEL
set -u
eom=$1 model=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/eom-nomatio.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$eom" linearise "$model" --format mat --output "$tmp/ss.mat" > /dev/null 2> "$tmp/err"
rc=$?
[ "$rc" -eq 1 ] || { cat "$tmp/err"; fail "exit status $rc, not 1"; }
grep -q 'built without libmatio' "$tmp/err" || { cat "$tmp/err"; fail "no word about libmatio"; }
[ -z "$(ls -A "$tmp" | grep -v '^err$')" ] || fail "a file was left: $(ls "$tmp")"
echo "no-matio CLI passed"
