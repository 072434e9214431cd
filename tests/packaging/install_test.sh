#!/bin/sh
# Install libeom into a temporary prefix and build and run every example
# against that prefix only: with pkg-config, with the static library, and
# with find_package(eom) (the examples' own CMake project, as installed).
#
#   install_test.sh BUILD_DIR                 install from an existing build
#   install_test.sh --from-checkout SOURCE    clone SOURCE (a git repository)
#                                             into a temporary directory,
#                                             configure, build, then as above
#
# Nothing outside the temporary prefix is used: the compile commands come
# from pkg-config and find_package alone, the package registry is off, the
# programs are checked to load libeom from the prefix, and the installed
# text files must not mention the build or source tree.
# EOM_INSTALL_TEST_KEEP=1 keeps the temporary directory.
# SPDX-License-Identifier: GPL-2.0-or-later
set -eu

CC=${CC:-cc}
CXX=${CXX:-c++}
JOBS=${JOBS:-2}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/eom-install-test.XXXXXX")
cleanup() { [ "${EOM_INSTALL_TEST_KEEP:-0}" = 1 ] && echo "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
step() { echo "== $*"; }

if [ "${1:-}" = "--from-checkout" ]; then
  src=$(cd "$2" && pwd)
  step "clean checkout of $src (HEAD $(git -C "$src" rev-parse --short HEAD))"
  git clone -q --no-hardlinks "$src" "$tmp/checkout"
  cmake -S "$tmp/checkout" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release -DEOM_BUILD_TESTS=OFF \
        -DEOM_BUILD_BENCH=OFF -DEOM_BUILD_EXAMPLES=OFF > "$tmp/configure.log" 2>&1 \
    || { cat "$tmp/configure.log"; fail "configure"; }
  cmake --build "$tmp/build" -j"$JOBS" > "$tmp/build.log" 2>&1 \
    || { tail -50 "$tmp/build.log"; fail "build"; }
  build=$tmp/build
  srcdir=$tmp/checkout
else
  [ $# -ge 1 ] || { echo "usage: $0 BUILD_DIR | --from-checkout SOURCE" >&2; exit 2; }
  build=$(cd "$1" && pwd)
  srcdir=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt")
fi

prefix=$tmp/prefix
step "cmake --install $build --prefix $prefix"
cmake --install "$build" --prefix "$prefix" > "$tmp/install.log" 2>&1 \
  || { cat "$tmp/install.log"; fail "cmake --install"; }

# ---- what is installed where -----------------------------------------------
pc=$(find "$prefix" -name eom.pc | head -n 1)
[ -n "$pc" ] || fail "no eom.pc installed"
pcdir=$(dirname "$pc")
libdir=$(cd "$pcdir/.." && pwd)
docdir=$prefix/share/doc/libeom
version=$(sed -n 's/^#define EOM_VERSION_STRING "\(.*\)"/\1/p' "$prefix/include/eom/eom.h")
major=${version%%.*}
for f in include/eom/eom.h include/eom/eom_items.h include/eom/eom_analysis.h \
         include/eom/eom_json.h bin/eom; do
  [ -f "$prefix/$f" ] || fail "$f not installed"
done
[ -f "$libdir/libeom.so.$version" ] || fail "libeom.so.$version not in $libdir"
[ -L "$libdir/libeom.so.$major" ] || fail "libeom.so.$major (soname link) missing"
[ -L "$libdir/libeom.so" ] || fail "libeom.so (development link) missing"
[ -f "$libdir/libeom.a" ] || fail "libeom.a missing"
for f in eomConfig.cmake eomConfigVersion.cmake eomTargets.cmake eomStaticTargets.cmake; do
  [ -f "$libdir/cmake/eom/$f" ] || fail "lib/cmake/eom/$f missing"
done
for f in README.md manual.md api.md model-format.md cli.md examples/CMakeLists.txt \
         examples/smd.c examples/models/smd.json; do
  [ -f "$docdir/$f" ] || fail "share/doc/libeom/$f missing"
done
modules=""
for m in report vrml; do
  if ls "$libdir"/libeom-$m.so* > /dev/null 2>&1; then
    modules="$modules $m"
    [ -f "$pcdir/eom-$m.pc" ] || fail "eom-$m.pc missing"
    [ -f "$prefix/include/eom/eom_$m.h" ] || fail "eom_$m.h missing"
  fi
done
echo "installed: libeom $version in ${libdir#$prefix/}, modules:${modules:- none}"

# The installed text files know nothing of the build or source tree.
for d in "$build" "$srcdir"; do
  [ -n "$d" ] || continue
  if grep -rl --include='*.pc' --include='*.cmake' --include='*.h' -F "$d" "$prefix" > "$tmp/refs"; then
    cat "$tmp/refs"; fail "installed files refer to $d"
  fi
done

# ---- the eom command ----------------------------------------------------------
step "bin/eom from the prefix"
out=$(env -u LD_LIBRARY_PATH "$prefix/bin/eom" --version) || fail "eom --version"
# the first line names libeom; the lines after it the dependencies (docs/cli.md)
[ "$(printf '%s\n' "$out" | head -n 1)" = "eom $version" ] || fail "eom --version printed '$out'"
printf '%s\n' "$out" | grep -q '^  cJSON ' || fail "eom --version names no cJSON: '$out'"
env -u LD_LIBRARY_PATH "$prefix/bin/eom" linearise "$docdir/examples/models/smd.json" > "$tmp/smd.out" \
  || fail "eom linearise smd.json"
# eom study and --format mat run in the installed helper (src/cli/CMakeLists.txt)
helper=$(find "$prefix" -path '*/eom/eom-hdf5' | head -n 1)
if [ -n "$helper" ]; then
  env -u LD_LIBRARY_PATH "$prefix/bin/eom" linearise "$docdir/examples/models/smd.json" \
    --format mat --output "$tmp/smd.mat" && [ -s "$tmp/smd.mat" ] \
    || fail "eom linearise --format mat through $helper"
fi
# The libeom.so a program loads (symbolic links and .. resolved).
loaded_libeom() { f=$(ldd "$1" | awk '$1 ~ /^libeom\.so/ { print $3; exit }'); [ -n "$f" ] && readlink -f "$f"; }
want=$(readlink -f "$libdir/libeom.so.$major")
[ "$(loaded_libeom "$prefix/bin/eom")" = "$want" ] || { ldd "$prefix/bin/eom"; fail "bin/eom does not load the installed libeom"; }

# The examples are built from a copy of the installed sources.
cp -R "$docdir/examples" "$tmp/src"
cd "$tmp"

# Runs program $1 and checks that it loads libeom from the prefix ($2 = static:
# that it does not load libeom at all).
run() {
  if [ "${2:-}" = static ]; then
    ! ldd "$1" | grep -q 'libeom\.so' || fail "$1 loads libeom.so although linked statically"
  else
    [ "$(loaded_libeom "$1")" = "$want" ] || { ldd "$1"; fail "$1 does not load $libdir/libeom.so.$major"; }
  fi
  "$1" > "$1.out" 2>&1 || { cat "$1.out"; fail "$1 exited with status $?"; }
  echo "ok: $1"
}

# ---- pkg-config ----------------------------------------------------------------
step "pkg-config (PKG_CONFIG_PATH=$pcdir)"
PKG_CONFIG_PATH=$pcdir
export PKG_CONFIG_PATH
[ "$(pkg-config --modversion eom)" = "$version" ] || fail "pkg-config --modversion eom"
pkg-config --exists "eom >= $major.0" || fail "pkg-config --exists 'eom >= $major.0'"
[ "$(cd "$(pkg-config --variable=libdir eom)" && pwd)" = "$libdir" ] || fail "eom.pc libdir"
cflags=$(pkg-config --cflags eom)
libs=$(pkg-config --libs eom)
echo "cflags: $cflags"
echo "libs:   $libs"
echo "static: $(pkg-config --static --libs eom)"
mkdir -p pc
for f in src/*.c; do
  n=$(basename "$f" .c)
  # shellcheck disable=SC2086
  $CC -std=c11 -Wall -Wextra -pedantic -Werror "$f" $cflags $libs -lm -Wl,-rpath,"$libdir" -o "pc/$n" \
    || fail "cc $f \$(pkg-config --cflags --libs eom)"
  run "pc/$n"
done
for f in src/*.cpp; do
  n=$(basename "$f" .cpp)_cpp
  # shellcheck disable=SC2086
  $CXX -std=c++11 -Wall -Wextra -pedantic -Werror "$f" $cflags $libs -Wl,-rpath,"$libdir" -o "pc/$n" \
    || fail "c++ $f \$(pkg-config --cflags --libs eom)"
  run "pc/$n"
done
# The static library, as docs/manual.md says: pkg-config's eom-static.
[ -f "$pcdir/eom-static.pc" ] || fail "eom-static.pc missing"
# shellcheck disable=SC2046
$CC -std=c11 "src/smd.c" $(pkg-config --cflags --libs eom-static) -lm -o pc/smd_static \
  || fail "cc smd.c \$(pkg-config --cflags --libs eom-static)"
run pc/smd_static static
for m in $modules; do
  printf '#include <eom/eom_%s.h>\nint main(void) { return eom_version_number() > 0 ? 0 : 1; }\n' "$m" > "mod_$m.c"
  # shellcheck disable=SC2046
  $CC -std=c11 -Wall -Wextra -pedantic -Werror "mod_$m.c" $(pkg-config --cflags --libs "eom-$m") \
      -Wl,-rpath,"$libdir" -o "pc/mod_$m" || fail "cc \$(pkg-config --cflags --libs eom-$m)"
  run "pc/mod_$m"
done

# ---- find_package ----------------------------------------------------------------
unset PKG_CONFIG_PATH
cmake_consumer() { # build dir, "static" or "shared", extra arguments
  d=$1
  kind=$2
  shift 2
  cmake -S src -B "$d" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
        -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF -DCMAKE_BUILD_TYPE=Release "$@" \
        > "$d.configure.log" 2>&1 || { cat "$d.configure.log"; fail "configure the examples ($*)"; }
  grep -q "^eom_DIR:PATH=$libdir/cmake/eom\$" "$d/CMakeCache.txt" \
    || { grep eom_DIR "$d/CMakeCache.txt"; fail "find_package found eom outside the prefix"; }
  cmake --build "$d" -j"$JOBS" > "$d.build.log" 2>&1 || { cat "$d.build.log"; fail "build the examples ($*)"; }
  grep -q "warning" "$d.build.log" && { cat "$d.build.log"; fail "warnings building the examples ($*)"; }
  for exe in "$d"/*; do
    [ -f "$exe" ] && [ -x "$exe" ] || continue
    run "$exe" "$kind"
  done
}
step "find_package(eom), shared"
cmake_consumer cmake-shared shared
step "find_package(eom COMPONENTS static)"
cmake_consumer cmake-static static -DEOM_EXAMPLES_STATIC=ON

step "find_package versions and components"
mkdir -p vcheck
cat > vcheck/CMakeLists.txt <<'EOC'
cmake_minimum_required(VERSION 3.16)
project(vcheck C)
find_package(eom ${REQ} ${COMPONENTS} REQUIRED)
foreach(m IN LISTS EOM_MODULES)
  if(NOT TARGET eom::${m})
    message(FATAL_ERROR "module ${m} installed but no eom::${m}")
  endif()
endforeach()
if(NOT TARGET eom::eom)
  message(FATAL_ERROR "no eom::eom")
endif()
get_target_property(inc eom::eom INTERFACE_INCLUDE_DIRECTORIES)
message(STATUS "eom ${eom_VERSION}: ${inc}")
EOC
vcheck() { # expected (ok|fail), version, components
  rm -rf vcheck/b
  if cmake -S vcheck -B vcheck/b -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
       -DREQ="$2" -DCOMPONENTS="${3:-}" > vcheck/log 2>&1; then got=ok; else got=fail; fi
  [ "$got" = "$1" ] || { cat vcheck/log; fail "find_package(eom $2 ${3:-}): $got, expected $1"; }
  echo "ok: find_package(eom $2 ${3:-}) -> $got"
}
vcheck ok "$version"
vcheck ok "$major.0"
vcheck fail "$((major + 1)).0"
if [ "$major" -gt 0 ]; then vcheck fail "$((major - 1)).0"; fi
minor=$(echo "$version" | cut -d. -f2)
vcheck fail "$major.$((minor + 1))"
vcheck ok "$version" "COMPONENTS;static"
vcheck fail "$version" "COMPONENTS;no_such_module"
for m in $modules; do vcheck ok "$version" "COMPONENTS;$m"; done

echo "install test passed: libeom $version, prefix layout, pkg-config, static, find_package"
