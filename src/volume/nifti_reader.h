// NIfTI-1 and NIfTI-2 volumes (.nii, .nii.gz, .hdr/.img pairs), through
// niftilib (Debian libnifti2-dev: nifti2_io reads both versions, either byte
// order, gzipped or not). The grid transform is the file's own voxel → world
// map (NIfTI world: RAS+, millimetres): the sform when sform_code > 0, else the
// qform (its quaternion and qfac) when qform_code > 0, else pixdim alone.
// scl_slope / scl_inter are applied when the slope is set (≠ 0) and not the
// identity. A 4-D file with one volume reads as 3-D; with more, `frame` picks
// one (0-based) and is required.
#pragma once

#include "volume/dense_volume.h"

#include <filesystem>
#include <optional>

namespace isocut {

// Reads the volume. Throws isocut::Error naming the file: not a NIfTI-1/2
// header, zero or negative dims, a 2-D image, 5-D and up, an unsupported
// datatype (64-bit integers, complex, RGB), a 4-D file without `frame` or
// with one out of range, data cut short, NaN/Inf samples unless
// replaceNonFinite is given.
DenseVolume readNifti(const std::filesystem::path& path, std::optional<long long> frame = std::nullopt,
                      std::optional<float> replaceNonFinite = std::nullopt);

}  // namespace isocut
