#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build,
# and run isocut on the embedded default volume (nested spheres, the paper's
# Fig. 4), writing into out/. Where ../shared/volumes is present, the paper's
# datasets are converted too.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target isocut-convert
mkdir -p out

echo "== default volume (embedded: nested spheres)"
./build/apps/isocut-convert -o out/default.vdb

shared=${ISOCUT_SHARED_VOLUMES:-../shared/volumes}
if [ -d "$shared/CThead" ]; then
  echo "== CThead (skin 600, bone 1250)"
  ./build/apps/isocut-convert "$shared/CThead/CThead" --spacing 1,1,2 -T 600 -T 1250 -o out/cthead.vdb
  echo "== MRbrain (skin 1400)"
  ./build/apps/isocut-convert "$shared/MRbrain/MRbrain" --spacing 1,1,2 -T 1400 -o out/mrbrain.vdb
  echo "== hydrogenAtom (lobes 20)"
  ./build/apps/isocut-convert "$shared/hydrogenAtom/hydrogen_atom_128x128x128_uint8.raw" \
    --dims 128,128,128 --type u8 -T 20 -o out/hydrogen.vdb
else
  echo "(../shared/volumes not found: skipping CThead, MRbrain, hydrogen; see README)"
fi
