#!/bin/sh
# Fuzz the JSON loader + build + linearise (+ analyse) with libFuzzer.
# Usage: fuzz/run.sh [SECONDS] [JOBS]   (default 180 s, 1 job)
# Builds build-fuzz/fuzz_model with clang -fsanitize=fuzzer,address,undefined
# from the libeom sources that each layer's CMakeLists.txt lists, seeds a
# working corpus (build-fuzz/corpus) with the example models and the
# bad-input corpus, and runs for SECONDS.  Exit status non-zero on any
# crash, leak, timeout or sanitizer report (the reproducer is left in
# build-fuzz/, e.g. crash-<sha1>).  EOM_FUZZ_DIR overrides build-fuzz.
# Reproduce: build-fuzz/fuzz_model build-fuzz/crash-<sha1>
# SPDX-License-Identifier: GPL-2.0-or-later
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/.." && pwd)
seconds=${1:-180}
jobs=${2:-1}
out=${EOM_FUZZ_DIR:-$src/build-fuzz}
mkdir -p "$out/corpus" "$out/obj"
CC=${CC:-clang}

# The library's sources, exactly as CMake compiles them into libeom.
sources=""
for layer in base linalg core analysis json; do
  files=$(sed -n 's/.*target_sources(eom_objects PRIVATE \([^)]*\)).*/\1/p' \
          "$src/src/$layer/CMakeLists.txt")
  for f in $files; do sources="$sources $src/src/$layer/$f"; done
done

flags="-g -O1 -std=c11 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
-fno-omit-frame-pointer -I$src/include -I$src/src -I/usr/include/suitesparse \
$(pkg-config --cflags libcjson lapacke)"
libs="$(pkg-config --libs libcjson lapacke) -lslicot -lspqr -lcholmod -lsuitesparseconfig \
-llapack -lblas -lpthread -lm"
# Objects first (without the fuzzer's main), then the target.
objs=""
for s in $sources; do
  o="$out/obj/$(basename "$(dirname "$s")")_$(basename "$s" .c).o"
  if [ ! -f "$o" ] || [ "$s" -nt "$o" ] || [ "$0" -nt "$o" ]; then
    # shellcheck disable=SC2086
    $CC $(echo "$flags" | sed 's/-fsanitize=fuzzer,/-fsanitize=fuzzer-no-link,/') \
      -D_POSIX_C_SOURCE=200809L -c "$s" -o "$o"
  fi
  objs="$objs $o"
done
# shellcheck disable=SC2086
$CC $flags "$here/fuzz_model.c" $objs $libs -o "$out/fuzz_model"

# Seeds: the example models and the bad-input corpus.
for f in "$src"/tests/data/models/*.json "$src"/tests/data/*.json \
         "$src"/tests/reliability/corpus/*.json; do
  cp -f "$f" "$out/corpus/seed_$(basename "$f")"
done

export OPENBLAS_NUM_THREADS=1
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
cd "$out"
# -max_len 16k: the example models are below 10 kB.  -rss_limit_mb and
# -malloc_limit_mb: a model may ask for much memory (NOMEM is an answer);
# it may not take the machine.
set -- -max_len=16384 -timeout=20 -rss_limit_mb=2560 -malloc_limit_mb=2048 \
  -max_total_time="$seconds" -print_final_stats=1 -dict="$here/eom.dict" \
  -artifact_prefix="$out/" corpus
if [ "$jobs" -gt 1 ]; then
  exec ./fuzz_model -fork="$jobs" -ignore_crashes=0 "$@"
fi
exec ./fuzz_model "$@"
