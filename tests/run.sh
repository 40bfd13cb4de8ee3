#!/usr/bin/env bash
# Install what is missing (Debian 12, as root), build Release with the tests, run them through
# ctest; then, unless ctest arguments narrow the run or VPMHD_SANITIZERS=0, the sanitizer builds:
# AddressSanitizer + UndefinedBehaviorSanitizer on every test but the validation and long ones, and
# ThreadSanitizer on the task-graph and thread-count tests with 2 threads.
# Usage: tests/run.sh [ctest arguments, e.g. -L unit]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/install_deps.sh"
build="${VPMHD_BUILD_DIR:-$here/build}"
jobs="$(nproc)"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DVPMHD_BUILD_TESTS=ON
cmake --build "$build" -j "$jobs"
(cd "$build" && ctest --output-on-failure -j "$jobs" "$@")

[ $# -eq 0 ] && [ "${VPMHD_SANITIZERS:-1}" != 0 ] || exit 0
# -O1: the sanitizers' checks cost far more than what -O3 would save, and it compiles faster.
sanitized() {  # build directory, CMake option
  cmake -S "$here" -B "$1" -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g" -DVPMHD_BUILD_TESTS=ON "-D$2=ON"
  cmake --build "$1" -j "$jobs" --target vpmhd_tests
}
sanitized "$build-asan" VPMHD_ASAN
(cd "$build-asan" &&
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --output-on-failure -j "$jobs" -LE "validation|long|mpi")
sanitized "$build-tsan" VPMHD_TSAN
(cd "$build-tsan" &&
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
    ctest --output-on-failure -j "$jobs" -L tasks)
