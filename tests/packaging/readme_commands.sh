#!/bin/sh
# The README's install-and-build lines, run as they stand: its C example is
# saved as app.c, the lines of the ```sh block after "Build it against an
# installed libeom" run in a shell with only the prefix line changed (to a
# temporary folder) and "build" meaning this build tree.  Both programs
# must run and print the example's line.
#   readme_commands.sh README.md BUILD_DIR
set -eu
readme=$1
build=$(cd "$2" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/eom-readme.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# the block of lines after a marker, between ```LANG and ```
block() { # marker lang
  awk -v m="$1" -v l="$2" '
    index($0, m) { seen = 1 }
    seen && !inside && $0 == "```" l { inside = 1; next }
    inside && $0 == "```" { exit }
    inside { print }' "$readme"
}
block "## A C example" c > "$tmp/app.c"
block "Build it against an installed libeom" sh > "$tmp/commands.sh"
[ -s "$tmp/app.c" ] || fail "no C example in $readme"
grep -q '^P=' "$tmp/commands.sh" || fail "no P=... line in the README's build block"
sed -i "s|^P=.*|P=\"$tmp/prefix\"|" "$tmp/commands.sh"
ln -s "$build" "$tmp/build"
echo "== the README's lines:"
cat "$tmp/commands.sh"
(cd "$tmp" && env -u LD_LIBRARY_PATH -u PKG_CONFIG_PATH sh -e commands.sh) > "$tmp/out.txt" 2>&1 \
  || { cat "$tmp/out.txt"; fail "the README's lines failed"; }
n=$(grep -c 'states, ' "$tmp/out.txt" || true)
[ "$n" = 2 ] || { cat "$tmp/out.txt"; fail "expected both programs to print their line, got $n"; }
ldd "$tmp/app_static" | grep -q 'libeom\.so' && fail "app_static loads libeom.so"
ldd "$tmp/app" | grep -q "$tmp/prefix" || { ldd "$tmp/app"; fail "app does not load the prefix's libeom"; }
echo "README commands passed"
