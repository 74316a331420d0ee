#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang and runs each for a bounded
# time over its committed seed corpus (fuzz/corpus/<target>/), as many at once
# as the machine has cores.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]    # default 60 s each, every target
#
# The targets build in build-fuzz/, or in the tree ISOCUT_FUZZ_BUILD names
# when that one was configured with -DISOCUT_BUILD_FUZZERS=ON (scripts/test.sh
# builds them in its clang ASan tree, build-asan/, instead of a tree of their own).
# New inputs go to <build>/corpus/<target>/ (the committed seeds are only
# read), crashes to <build>/artifacts/<target>/. Replay a crash with
#   build-fuzz/fuzz/fuzz_<target> build-fuzz/artifacts/<target>/crash-...
# and turn it into a unit test (docs/TESTING.md). Exits non-zero when any
# target found a crash. Prints each target's execution count at the end.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ISOCUT_FUZZ_BUILD:-$root/build-fuzz}"
seconds="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(raw nrrd stanford metaimage vti vtk scene ibuf hits); fi

if [ ! -f "$build/build.ninja" ]; then
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
        -DISOCUT_BUILD_FUZZERS=ON -DISOCUT_BUILD_TESTS=OFF -DISOCUT_BUILD_BENCH=OFF -DISOCUT_BUILD_VIEWER=OFF >/dev/null
fi
ninja -C "$build" -j"$(nproc)" $(printf 'fuzz_%s ' "${targets[@]}")

status=0
run_one() {
    local t=$1 work="$build/corpus/$1" artifacts="$build/artifacts/$1" log="$build/fuzz-$1.log"
    local rc=0
    mkdir -p "$work" "$artifacts"
    ASAN_OPTIONS=detect_leaks=1 "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 \
        -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=8192 -print_final_stats=1 \
        -artifact_prefix="$artifacts/" "$work" "$root/fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
    echo "$rc" >"$log.status"
}
# One fuzzer per core: each is single-threaded.
for t in "${targets[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do wait -n || true; done
    echo "== fuzz_$t for ${seconds} s"
    rm -f "$build/fuzz-$t.log.status"
    run_one "$t" &
done
wait
summary=""
for t in "${targets[@]}"; do
    log="$build/fuzz-$t.log"
    if [ "$(cat "$log.status" 2>/dev/null)" != 0 ]; then
        status=1
        echo "fuzz_$t FAILED: see $log and $build/artifacts/$t/"
        tail -n 30 "$log"
    fi
    runs="$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo '?')"
    summary+="$(printf '%-10s %12s executions in %s s\n' "$t" "$runs" "$seconds")"$'\n'
done
printf '\n%s' "$summary"
exit $status
