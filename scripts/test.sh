#!/usr/bin/env bash
# Builds isocut and runs every test:
#   1. the Release build and its whole suite (ctest), the long robustness runs
#      and the bench and app tests included;
#   2. the suite again under AddressSanitizer + UndefinedBehaviorSanitizer
#      (build-asan/, clang; the robustness properties on fewer rays), and the
#      libFuzzer targets built in the same tree, each for a bounded time over
#      its seed corpus (scripts/fuzz.sh);
#   3. the renderer's TBB-parallel tests and the viewer's cast worker under
#      ThreadSanitizer, against a oneTBB built with TSan from Debian's source
#      (scripts/tsan.sh, build-tsan/).
# ccache, installed by install-deps.sh, keeps a rebuild cheap (cmake/BuildSpeed.cmake).
# Every stage prints its time; the last lines are a table of them.
# Environment:
#   ISOCUT_QUICK=1         Release suite only (a quick local loop)
#   ISOCUT_FUZZ_SECONDS=N  seconds per fuzz target (default 30)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
jobs=$(nproc)
export ISOCUT_NO_PROGRESS=1

start=$(date +%s)
stage_name=""
stage_start=$start
times=""
stage() {
    local now
    now=$(date +%s)
    if [ -n "$stage_name" ]; then
        times+="$(printf '%-44s %5d s' "$stage_name" $((now - stage_start)))"$'\n'
        echo "== $stage_name: $((now - stage_start)) s"
    fi
    stage_name="$1"
    stage_start=$now
    [ -n "$1" ] && echo "== $1 ($((now - start)) s so far)"
    return 0
}
summary() {
    stage ""
    printf '\n%s%-44s %5d s\n' "$times" "total" $(($(date +%s) - start))
    command -v ccache >/dev/null && ccache --show-stats 2>/dev/null | grep -E 'Hits|Misses' | head -3 || true
}
trap summary EXIT

stage "install missing Debian packages"
bash scripts/install-deps.sh

stage "Release build"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"

stage "Release tests"
ctest --test-dir build --output-on-failure -j "$jobs"

if [ "${ISOCUT_QUICK:-0}" = "1" ]; then exit 0; fi

# -O1 -g1: line tables are all a sanitizer report needs to name every frame,
# and full debug info at -O2 made this build take twice as long as Release.
# clang, so the fuzzers (which need -fsanitize=fuzzer) build in the same tree
# and share its objects' configuration.
stage "AddressSanitizer + UBSan build (with the fuzzers)"
cmake -S . -B build-asan -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DISOCUT_SANITIZE=address,undefined \
    -DISOCUT_BUILD_BENCH=OFF -DISOCUT_BUILD_FUZZERS=ON >/dev/null
cmake --build build-asan -j "$jobs"

stage "AddressSanitizer + UBSan tests"
# The robustness properties run here on a twentieth of the rays (ray_budget.h):
# their long runs are the Release stage's.
asan() {
    ASAN_OPTIONS=detect_leaks=$1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
        ctest --test-dir build-asan --output-on-failure -j "$jobs" "${@:2}"
}
asan 1 -E "ViewSession|MpiRender"
# The viewer's GL sessions and the mpirun runs: memory errors and UB are
# checked, leaks are not — Mesa's llvmpipe, like Open MPI's plugins, is
# dlopen'ed and unloaded at exit, and LeakSanitizer reports their allocations
# from modules it can no longer name (so no suppression can target them).
# The viewer's own code is leak-checked in test_viewer above, the bricks'
# merge in test_distrib.
asan 0 -R "ViewSession|MpiRender"

stage "libFuzzer targets, ${ISOCUT_FUZZ_SECONDS:-30} s each"
ISOCUT_FUZZ_BUILD="$root/build-asan" bash scripts/fuzz.sh "${ISOCUT_FUZZ_SECONDS:-30}"

stage "ThreadSanitizer on the threaded code (instrumented oneTBB)"
TSAN_JOBS="$jobs" bash scripts/tsan.sh

stage ""
echo "== all passed"
