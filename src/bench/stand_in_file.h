// A generated volume written to a raw file, so that a suite can time "the
// first image from the raw file" where the real dataset is absent (quick
// mode, CI): the samples as little-endian float32, read back through the same
// openVolume as any raw file, with the generator's origin and spacing in the
// request so the volume read is exactly the one generated.
#pragma once

#include "volume/dense_volume.h"
#include "volume/open_volume.h"

#include <filesystem>

namespace isocut {

// Writes volume to dir/<stem>_<X>x<Y>x<Z>_float32.raw and returns the request
// that reads it back. Throws isocut::Error when the file cannot be written.
VolumeRequest writeStandInFile(const DenseVolume& volume, const std::filesystem::path& dir,
                               const std::string& stem);

}  // namespace isocut
