#!/usr/bin/env bash
# Renders every scene of volumes/scenes with two builds of isocut-render and
# compares every output: images (PNG) and depths (EXR) pixel for pixel, hit
# buffers (.ibuf) and probe hits (CSV) byte for byte, for both traversals and the three
# finders, direct casts and buffer extractions. For refactors that must not
# change a pixel (issue 14's tree sampler, issue 15's faster cast).
#
#   scripts/compare-renders.sh OLD/isocut-render NEW/isocut-render [WORKDIR]
#
# Exit 0 when everything is identical (PNGs and EXRs: every pixel, by
# OpenImageIO's idiff with zero tolerance); lists each difference otherwise.
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
root=$(cd "$(dirname "$0")/.." && pwd)
work=${3:-$(mktemp -d)}
mkdir -p "$work"
shared=${ISOCUT_SHARED_VOLUMES:-$root/../shared/volumes}

scenes=(nested torus)
if [ -d "$shared/CThead" ]; then scenes+=(cthead mrbrain hydrogen); else echo "(no ../shared/volumes: generated scenes only)"; fi

# Probe rays through the middle of any scene's domain, in index space.
printf '%s\n' "-5 60.5 56.25 1 0.013 0.007" "128.25 -10 56.5 0.002 1 0.01" "64 64 -5 0.1 0.05 1" \
  "-3 -3 -3 1 1 0.5" >"$work/rays.txt"

differ=0
run() {  # name, then isocut-render arguments (run in $work/{old,new}/name)
  local name=$1
  shift
  for side in old new; do
    local bin=$old
    [ $side = new ] && bin=$new
    mkdir -p "$work/$side/$name"
    (cd "$work/$side/$name" && "$bin" "$@" -q >/dev/null)
  done
  local a b
  for a in "$work/old/$name"/*; do
    b="$work/new/$name/$(basename "$a")"
    # Images by their pixels: headers may hold a write time (OpenImageIO's
    # capDate) and two PNG writers may compress the same pixels differently.
    if [[ $a == *.exr || $a == *.png ]]; then
      idiff -q -fail 0 -failpercent 0 "$a" "$b" >/dev/null 2>&1 && continue
    elif cmp -s "$a" "$b"; then
      continue
    fi
    echo "DIFFERS: $name/$(basename "$a")"
    differ=1
  done
  echo "compared $name: $(ls "$work/old/$name" | wc -l) files"
}

for s in "${scenes[@]}"; do
  scene=$root/volumes/scenes/$s.json
  for trav in flat hdda; do
    for finder in linear exact sampled:4; do
      run "$s-$trav-${finder%%:*}" "$scene" --traversal $trav --finder $finder --buffer "$s.ibuf"
    done
    run "$s-$trav-direct" "$scene" --traversal $trav --direct --hits hits.exr --depth depth.exr
  done
  run "$s-probe" "$scene" --rays "$work/rays.txt" --csv hits.csv
  run "$s-probe-analytic" "$scene" --rays "$work/rays.txt" --csv hits.csv --normals analytic
done
if [ $differ = 0 ]; then echo "all outputs identical"; fi
exit $differ
