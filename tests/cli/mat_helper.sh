#!/bin/sh
# eom without libmatio runs `eom linearise --format mat` in eom-hdf5, and
# decides so from the arguments as eom linearise itself parses them (one
# parser, cmd_linearise.c): a file beside eom; an eom copied away from its
# helper says it cannot run it for --format mat, and needs no helper for
# what the parser reads otherwise (the last --format counts; a usage error
# is eom's own).
#   mat_helper.sh EOM MODEL
set -u
eom=$1 model=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/eom-mathelper.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; [ -f "$tmp/err" ] && cat "$tmp/err" >&2; exit 1; }
"$eom" linearise "$model" --format mat --output "$tmp/ss.mat" 2> "$tmp/err" \
    || fail "--format mat through the helper: exit $?"
[ -s "$tmp/ss.mat" ] || fail "--format mat wrote no file"
# a level-5 header: mat_out.c's text, then the version and byte order
head -c 116 "$tmp/ss.mat" | grep -q 'libeom: eom linearise' || fail "not mat_out.c's header"
case $(head -c 128 "$tmp/ss.mat" | tail -c 2) in IM|MI) ;; *) fail "not a MAT-file (level 5)" ;; esac

mkdir "$tmp/alone" && cp "$eom" "$tmp/alone/eom" || fail "cannot copy eom"
alone=$tmp/alone/eom
"$alone" linearise "$model" --format=mat --output "$tmp/alone.mat" > /dev/null 2> "$tmp/err"
rc=$?
[ "$rc" -eq 1 ] && grep -q 'cannot run' "$tmp/err" || fail "--format=mat without a helper: exit $rc"
[ ! -e "$tmp/alone.mat" ] || fail "a file was written without the helper"
"$alone" linearise "$model" --format mat --format json > "$tmp/out.json" 2> "$tmp/err" \
    || fail "--format mat --format json (JSON, the last one counts): exit $?"
grep -q '"state_names"' "$tmp/out.json" || fail "--format mat --format json printed no JSON"
"$alone" linearise "$model" --format mat > /dev/null 2> "$tmp/err"
rc=$?
[ "$rc" -eq 2 ] && grep -q 'needs --output' "$tmp/err" || fail "--format mat without --output: exit $rc"
echo "mat helper CLI passed"
