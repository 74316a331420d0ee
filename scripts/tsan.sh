#!/usr/bin/env bash
# ThreadSanitizer run of the threaded code (issue 7): builds build-tsan with
# -DISOCUT_SANITIZE=thread and runs the tests that exercise the renderer's
# threads — probeRays and castImage (TBB parallel_for over rays and tiles),
# the cast buffer and extraction — plus the viewer's background cast worker
# once it exists (the VIEWER hook below picks its tests up by name).
#
# Known limitation (docs/TESTING.md): Debian's libtbb is not instrumented, so
# TSan reports the hand-over to TBB workers in test_render/test_cut/robustness
# as races until build-tsan uses a TSan-built oneTBB (TBB_DIR=...).
#
#   scripts/tsan.sh            # build (first time: long) and run
#   TSAN_JOBS=1 scripts/tsan.sh  # fewer build jobs on a busy machine
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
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
