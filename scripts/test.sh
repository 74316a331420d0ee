#!/usr/bin/env bash
# Builds isocut and runs every test: the Release build, then the same suite
# under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/).
#   scripts/test.sh            both builds
#   ISOCUT_SKIP_ASAN=1 scripts/test.sh   Release only (quick local loop)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh

jobs=$(nproc)
export ISOCUT_NO_PROGRESS=1

echo "== Release build and tests"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

if [ "${ISOCUT_SKIP_ASAN:-0}" != "1" ]; then
  echo "== AddressSanitizer + UBSan build and tests"
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DISOCUT_SANITIZE=address,undefined -DISOCUT_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j "$jobs" -E '_Slow'
fi
