#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build,
# and render the paper's figures into out/ — each dataset uncut and with three
# cuts, all from one cast into the intersection buffer:
#   Fig. 4  nested spheres (the embedded default volume, generated)
#   Fig. 6  CThead, Fig. 7 MRbrain, Fig. 8 hydrogen (from ../shared/volumes, when present)
# then print a Table 1-style table beside the paper's figures.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
targets=(isocut-convert isocut-render)
if cmake --build build --target help | grep -q '^isocut-bench:'; then targets+=(isocut-bench); fi
cmake --build build -j "$(nproc)" --target "${targets[@]}"
mkdir -p out
root=$(pwd)
shared=${ISOCUT_SHARED_VOLUMES:-$root/../shared/volumes}

echo "== the embedded default volume: nested spheres, converted"
./build/apps/isocut-convert -o out/default.vdb

render() {  # scene → out/<scene>.png and out/<scene>-<cut>.png
  echo "== $1"
  (cd out && "$root/build/apps/isocut-render" "$root/volumes/scenes/$1.json")
}
render nested
render torus
if [ -d "$shared/CThead" ]; then
  render cthead
  render mrbrain
  render hydrogen
else
  echo "(../shared/volumes not found: CThead, MRbrain and hydrogen skipped; see README, Data)"
fi

if [ -x build/apps/isocut-bench ]; then
  echo "== Table 1, measured beside the paper's"
  ./build/apps/isocut-bench --repeats 3 --results out/bench table1
fi
echo "== images in out/:"
ls out/*.png
