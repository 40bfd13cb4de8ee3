#!/usr/bin/env bash
# Install what is missing (Debian 12, as root), build Release with the tests, run them through ctest.
# Usage: tests/run.sh [ctest arguments, e.g. -L unit]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/install_deps.sh"
build="${VPMHD_BUILD_DIR:-$here/build}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DVPMHD_BUILD_TESTS=ON
cmake --build "$build" -j "$(nproc)"
cd "$build"
ctest --output-on-failure -j "$(nproc)" "$@"
