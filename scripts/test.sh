#!/usr/bin/env bash
# Builds isocut and runs every test:
#   1. the Release build and its suite (ctest),
#   2. the same suite under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/),
#   3. each libFuzzer target for a bounded time over its seed corpus (scripts/fuzz.sh),
#   4. the renderer's TBB-parallel tests and the viewer's cast worker under
#      ThreadSanitizer, against a oneTBB built with TSan from Debian's source
#      (scripts/tsan.sh, build-tsan/).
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
asan() {
  ASAN_OPTIONS=detect_leaks=$1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j "$jobs" "${@:2}"
}
asan 1 -E ViewSession
# The viewer's GL sessions: memory errors and UB are checked, leaks are not —
# Mesa's llvmpipe is dlopen'ed and unloaded at exit, and LeakSanitizer reports
# its allocations from modules it can no longer name (so no suppression can
# target them). The viewer's own code is leak-checked in test_viewer above.
asan 0 -R ViewSession

stage "libFuzzer targets, ${ISOCUT_FUZZ_SECONDS:-30} s each"
bash scripts/fuzz.sh "${ISOCUT_FUZZ_SECONDS:-30}"

stage "ThreadSanitizer on the threaded code (instrumented oneTBB)"
TSAN_JOBS="$jobs" bash scripts/tsan.sh

stage "all passed"
