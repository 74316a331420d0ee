#!/usr/bin/env bash
# ThreadSanitizer run of the threaded code (issue 7), what scripts/test.sh and
# CI run: the renderer's TBB-parallel tests (probeRays, castImage, the cast
# buffer, extraction) and the viewer's background cast worker, in one build
# (build-tsan/, -DISOCUT_SANITIZE=thread).
#
# Debian's libtbb is not built with TSan, so TSan cannot see TBB's own
# hand-off to its workers and reports it as races. This script therefore
# builds oneTBB from Debian's own source package (`apt-get source onetbb`, the
# version of the installed libtbb12) with -fsanitize=thread into a cache
# outside the clone (~/.cache/isocut/tbb-tsan-<version>: built once per
# machine, so a fresh clone, as CI's is, reuses it), builds the tests against
# it and runs them with only that libtbb loaded (checked). Nothing is
# suppressed: any report fails the run.
# Environment:
#   TSAN_JOBS=N          parallel build jobs (default 2)
#   ISOCUT_TBB_TSAN=DIR  where the instrumented oneTBB is (or is built)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-tsan"
jobs="${TSAN_JOBS:-2}"
start=$(date +%s)
elapsed() { echo "$(($(date +%s) - start)) s"; }

# --- oneTBB with -fsanitize=thread, from Debian's source package -------------
tbb_version="$(dpkg-query -W -f='${source:Version}' libtbb12)"
tbb="${ISOCUT_TBB_TSAN:-${XDG_CACHE_HOME:-$HOME/.cache}/isocut/tbb-tsan-$tbb_version}"
if [ "$(cat "$tbb/VERSION" 2>/dev/null || true)" != "$tbb_version" ]; then
    echo "== oneTBB $tbb_version from Debian's source, built with -fsanitize=thread into $tbb"
    work="$build/tbb-tsan-work"
    mkdir -p "$(dirname "$tbb")"
    rm -rf "$work" "$tbb"
    mkdir -p "$work/apt/lists/partial" "$work/apt/cache/archives/partial"
    # A private deb-src list, so the machine's apt configuration is left as it
    # is; apt checks the signed Release files against Debian's keyring.
    codename="$(. /etc/os-release && echo "$VERSION_CODENAME")"
    keyring=/usr/share/keyrings/debian-archive-keyring.gpg
    cat >"$work/apt/sources.list" <<EOF
deb-src [signed-by=$keyring] http://deb.debian.org/debian $codename main
deb-src [signed-by=$keyring] http://deb.debian.org/debian $codename-updates main
deb-src [signed-by=$keyring] http://deb.debian.org/debian-security $codename-security main
EOF
    apt=(-o Dir::Etc::SourceList="$work/apt/sources.list" -o Dir::Etc::SourceParts=/nonexistent
        -o Dir::State::Lists="$work/apt/lists" -o Dir::Cache="$work/apt/cache")
    if [ "$(id -u)" -eq 0 ]; then apt+=(-o APT::Sandbox::User=root); fi
    apt-get "${apt[@]}" update -qq
    # dpkg-source (dpkg-dev) unpacks it and applies Debian's patches.
    if ! (cd "$work" && apt-get "${apt[@]}" source -qq "onetbb=$tbb_version"); then
        # The archive keeps only the current version: a machine with an older
        # libtbb12 gets today's onetbb (same libtbb.so.12 ABI).
        echo "tsan.sh: onetbb $tbb_version is no longer in the archive; using its current version" >&2
        (cd "$work" && apt-get "${apt[@]}" source -qq onetbb)
    fi
    src=("$work"/onetbb-*/)
    # Only libtbb: no tests, examples, tbbmalloc (TBB then allocates through
    # malloc, which TSan intercepts) or hwloc binding.
    cmake -S "${src[0]}" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF \
        -DTBBMALLOC_BUILD=OFF -DTBB_DISABLE_HWLOC_AUTOMATIC_SEARCH=ON \
        -DCMAKE_INSTALL_PREFIX="$tbb" -DCMAKE_INSTALL_LIBDIR=lib >/dev/null
    ninja -C "$work/build" -j"$jobs" install >/dev/null
    echo "$tbb_version" >"$tbb/VERSION"
    rm -rf "$work"
    echo "   oneTBB built in $(elapsed)"
fi

# --- the tests, built against it ---------------------------------------------
# Test executables and the gtest filters that run threads.
declare -A filters=(
    # TreeSamples.*: one thread by construction (the reader comparisons
    # over every cube of CThead), minutes under TSan for nothing it checks.
    [test_render]='*:-TreeSamples.*'
    [test_robustness]='RayProperties.ProbeRays*:ViewProperties.CastImage*'
    [test_cut]='*'
    # The cast worker's thread and passes; the linked slice samples its rows in parallel (TBB).
    [test_viewer]='CastWorker.*:Slice.*'
    # The bricks' merge and ray orders run in parallel (TBB) over pixels.
    [test_distrib]='BrickMerge.*'
)

# The instrumented libtbb is found through the executables' RUNPATH (CMake's
# build RPATH) and LD_LIBRARY_PATH; libopenvdb's own
# dependency on libtbb.so.12 then resolves to the same, already loaded, copy.
export LD_LIBRARY_PATH="$tbb/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
# Exported before building: gtest test discovery runs the executables at build
# time.
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}"
export ISOCUT_NO_PROGRESS=1

# -O1 -g1 (line tables, inlined frames included): TSan's reports name every
# frame's line, and the build, most of this stage's time, is a third quicker
# than at -O2 -g.
echo "== build-tsan: ${!filters[*]} with -fsanitize=thread against $tbb"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DISOCUT_SANITIZE=thread \
    -DISOCUT_BUILD_BENCH=OFF -DISOCUT_BUILD_VIEWER=OFF -DTBB_DIR="$tbb/lib/cmake/TBB" >/dev/null
ninja -C "$build" -j"$jobs" "${!filters[@]}"
echo "   built in $(elapsed)"

status=0
for t in "${!filters[@]}"; do
    exe="$build/tests/$t"
    # Only the instrumented libtbb may be loaded: what the loader resolves
    # (ldd) and what the process really loads (LD_DEBUG=libs names every
    # object it initialises, dlopen'ed ones included).
    resolved="$(ldd "$exe" | grep -E 'libtbb' || true)"
    if grep -qv "=> $tbb/lib/" <<<"$resolved" || ! grep -q "$tbb/lib/libtbb.so.12" <<<"$resolved"; then
        echo "tsan.sh: $t does not resolve libtbb to $tbb/lib:" >&2
        echo "$resolved" >&2
        exit 1
    fi
    echo "== $t --gtest_filter='${filters[$t]}' under ThreadSanitizer"
    t0=$(date +%s)
    trace="$build/ld-debug-$t"
    rm -f "$trace".*
    if ! LD_DEBUG=libs LD_DEBUG_OUTPUT="$trace" "$exe" --gtest_filter="${filters[$t]}" --gtest_brief=1; then
        status=1
    fi
    loaded="$(sed -n 's/.*calling init: \(.*libtbb.*\)/\1/p' "$trace".* | sort -u)"
    rm -f "$trace".*
    if grep -qv "^$tbb/lib/" <<<"$loaded"; then
        echo "tsan.sh: $t loaded a libtbb from outside $tbb/lib:" >&2
        echo "$loaded" >&2
        status=1
    fi
    echo "   $t: $(($(date +%s) - t0)) s; libtbb loaded: $(tr '\n' ' ' <<<"$loaded")"
done
echo "== ThreadSanitizer stage: $(elapsed)"
exit $status
