#!/usr/bin/env bash
# Installs every Debian 12 package isocut needs, only when something is missing.
# Runs as root (CI and fresh machines) or through sudo when available.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config ccache
  libopenvdb-dev libnanovdb-dev libboost-iostreams-dev libtbb-dev zlib1g-dev
  libpng-dev libopenexr-dev libtiff-dev  # image files (image/) and TIFF volumes (volume/)
  openimageio-tools  # idiff, for scripts/compare-renders.sh only: nothing links OpenImageIO
  libglfw3-dev libglm-dev libgl-dev libopengl-dev libimgui-dev
  libcli11-dev nlohmann-json3-dev
  libnifti2-dev libgdcm-dev  # NIfTI through niftilib, DICOM through GDCM (volume/)
  libembree-dev  # the mesh-route peer in isocut-bench (Embree 3)
  libhwy-dev     # Highway: SIMD with runtime dispatch (cut/, render/)
  libopenmpi-dev openmpi-bin  # the distributed cast over bricks (distrib/, mpirun)
  libgtest-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri libglx-mesa0 mesa-utils
  clang libclang-rt-14-dev clang-format
  dpkg-dev  # apt-get source onetbb: scripts/tsan.sh builds it with ThreadSanitizer
  python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "isocut: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "isocut: need root (or sudo) to apt-get install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
