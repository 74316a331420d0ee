#!/usr/bin/env bash
# ThreadSanitizer run of the threaded code (issue 7).
#
# By default (what CI runs): the viewer's background cast worker — std::thread,
# generations, cancel and progress hand-off — built with -fsanitize=thread
# straight from its sources (no TBB involved), in seconds.
#
# ISOCUT_TSAN_TBB=1 also builds build-tsan with -DISOCUT_SANITIZE=thread and
# runs the renderer's TBB-parallel tests (probeRays, castImage, the cast
# buffer, extraction). That needs a oneTBB built with TSan: Debian's libtbb is
# not instrumented, so TSan reports TBB's own hand-off to its workers as races
# (docs/TESTING.md).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/build-tsan-worker"
mkdir -p "$out"
echo "== viewer cast worker under ThreadSanitizer"
g++ -std=c++20 -O1 -g -fsanitize=thread -I "$root/src" -I "$root/tests" \
    "$root/tests/viewer/test_cast_worker.cpp" "$root"/src/camera/*.cpp "$root"/src/util/*.cpp \
    -lgtest -lgtest_main -pthread -o "$out/test_cast_worker"
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}" "$out/test_cast_worker" --gtest_brief=1
if [ "${ISOCUT_TSAN_TBB:-0}" != "1" ]; then exit 0; fi

build="$root/build-tsan"
jobs="${TSAN_JOBS:-2}"

if [ ! -f "$build/build.ninja" ]; then
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISOCUT_SANITIZE=thread \
        -DISOCUT_BUILD_BENCH=OFF -DISOCUT_BUILD_VIEWER=OFF >/dev/null
fi

# Test executables and the gtest filters that run threads.
declare -A filters=(
    [test_render]='*'
    [test_robustness]='RayProperties.ProbeRays*:ViewProperties.CastImage*'
    [test_cut]='*'
)
# Hook for the viewer (tests/viewer): its background cast worker's tests run
# here as soon as the target exists; name them *Worker* or *Background*.
if grep -q 'isocut_test(viewer' "$root/tests/CMakeLists.txt" && [ -d "$root/tests/viewer" ]; then
    filters[test_viewer]='*Worker*:*Background*:*Thread*'
fi

# TBB's scheduler is not built with TSan; its own synchronisation is invisible
# to it, so reports inside TBB's range splitting and pools are suppressed (a
# race in isocut code is reported). Exported before building: gtest test
# discovery runs the test executables at build time.
supp="$root/tests/robustness/tsan.supp"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$supp ${TSAN_OPTIONS:-}"
export ISOCUT_NO_PROGRESS=1

targets=()
for t in "${!filters[@]}"; do
    if ninja -C "$build" -t targets all 2>/dev/null | grep -q "^$t:"; then targets+=("$t"); fi
done
ninja -C "$build" -j"$jobs" "${targets[@]}"

status=0
for t in "${targets[@]}"; do
    echo "== $t --gtest_filter='${filters[$t]}' under ThreadSanitizer"
    start=$(date +%s)
    if ! "$build/tests/$t" --gtest_filter="${filters[$t]}" --gtest_brief=1; then status=1; fi
    echo "   $t: $(($(date +%s) - start)) s"
done
exit $status
