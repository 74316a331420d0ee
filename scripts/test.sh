#!/usr/bin/env bash
# Builds isocut and runs every test:
#   1. the Release build and its suite (ctest),
#   2. the same suite under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/),
#   3. each libFuzzer target for a bounded time over its seed corpus (scripts/fuzz.sh),
#   4. the threaded code under ThreadSanitizer (scripts/tsan.sh).
# Environment:
#   ISOCUT_QUICK=1         Release suite only (a quick local loop)
#   ISOCUT_FUZZ_SECONDS=N  seconds per fuzz target (default 30)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh

jobs=$(nproc)
export ISOCUT_NO_PROGRESS=1
start=$(date +%s)
stage() { echo "== $1 ($(($(date +%s) - start)) s so far)"; }

stage "Release build and tests"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

if [ "${ISOCUT_QUICK:-0}" = "1" ]; then exit 0; fi

stage "AddressSanitizer + UBSan build and tests"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DISOCUT_SANITIZE=address,undefined -DISOCUT_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j "$jobs"
# Mesa's llvmpipe and the X libraries keep allocations until exit: their leaks
# are suppressed (tests/asan-leaks.supp); isocut's own are not.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  LSAN_OPTIONS=suppressions=$(pwd)/tests/asan-leaks.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs"

stage "libFuzzer targets, ${ISOCUT_FUZZ_SECONDS:-30} s each"
bash scripts/fuzz.sh "${ISOCUT_FUZZ_SECONDS:-30}"

stage "ThreadSanitizer on the threaded code"
bash scripts/tsan.sh

stage "all passed"
