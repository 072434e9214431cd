#!/bin/sh
# ThreadSanitizer build and run of the threads tests (reliability_json_threads:
# two threads loading models, cJSON's parse included; base_threads: the one
# thread helper; cli_point_text: eom run's formatting and writing pipeline;
# reliability_threads: the whole pipeline): configures its own build folder with
# -fsanitize=thread, builds libeom and the tests, and runs them.  Usage: tests/reliability/tsan.sh [BUILD_DIR] [ROUNDS]
# (default build-tsan, 2 rounds).  Exit status: the first failing test's (TSan reports
# make it fail: halt_on_error=1, exitcode=66).
# SPDX-License-Identifier: GPL-2.0-or-later
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=${1:-$src/build-tsan}
rounds=${2:-2}
flags="-fsanitize=thread -fno-omit-frame-pointer -g -O1"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DEOM_BUILD_BENCH=OFF \
  -DEOM_BUILD_EXAMPLES=OFF -DEOM_DISABLE_MODULES="report;vrml" \
  "-DCMAKE_C_FLAGS=$flags" "-DCMAKE_CXX_FLAGS=$flags" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread" "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread" >/dev/null
cmake --build "$build" -j"${EOM_JOBS:-2}" --target reliability_threads reliability_json_threads \
  base_threads cli_point_text
# OpenBLAS's own pool: one thread per call keeps TSan's view simple, and
# the suppressions cover what remains inside libopenblas.
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-2}
export TSAN_OPTIONS="suppressions=$here/tsan.supp halt_on_error=1 exitcode=66 second_deadlock_stack=1 ${TSAN_OPTIONS:-}"
export EOM_TEST_DATA="$src/tests/data"
"$build/bin/reliability_json_threads" "$rounds"
"$build/bin/base_threads"
"$build/bin/cli_point_text"
exec "$build/bin/reliability_threads" "$rounds"
