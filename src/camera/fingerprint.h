// A 64-bit fingerprint of every camera parameter, for naming and validating
// cache files (a hit buffer is only valid for the camera that cast it). It is
// FNV-1a over a fixed little-endian serialisation, so it is the same across
// runs, builds and machines; std::hash promises none of that.
#pragma once

#include "camera/camera.h"

#include <cstdint>

namespace isocut {

std::uint64_t fingerprint(const Camera& camera);

}  // namespace isocut
