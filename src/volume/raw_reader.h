// Headerless ("raw") volume files: dims × voxel type, x fastest, optionally
// after a fixed-size header and optionally gzip-compressed. The layout is not in
// the file, so the caller states it (RawLayout) and the reader checks that the
// byte count agrees exactly: a wrong guess of dims or type is the usual mistake
// with raw data, and a size mismatch is the only evidence of it.
#pragma once

#include "volume/dense_volume.h"
#include "volume/geometry_check.h"
#include "volume/voxel_type.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace isocut {

struct RawLayout {
    std::array<long long, 3> dims{0, 0, 0};
    VoxelType type = VoxelType::U8;
    ByteOrder order = ByteOrder::Little;
    // Skipped before the samples; of the decompressed stream when gzipped.
    std::uint64_t headerBytes = 0;
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    std::array<double, 3> origin{0.0, 0.0, 0.0};
};

// Reads path as raw samples. It is inflated first when its name ends in .gz, or
// when it starts with the gzip magic (unless it is exactly the expected size and
// inflating it does not give that size: raw samples that begin with 1f 8b).
// Throws isocut::Error naming path: missing file, bad dims, size mismatch (with
// both byte counts), corrupt gzip, NaN/Inf samples unless replaceNonFinite.
DenseVolume readRaw(const std::filesystem::path& path, const RawLayout& layout,
                    std::optional<float> replaceNonFinite = std::nullopt);

// Only the voxels lo .. lo + dims - 1 (a brick of the volume, distrib/), with
// the whole volume's geometry (cropVolume). An uncompressed file of the
// expected size is read row by row, just those bytes; a compressed one is
// inflated whole and cropped. The same errors as readRaw, for the box.
// Whether readRawBox reads just a box's bytes from path: an uncompressed file
// of exactly the layout's size (no .gz name, no gzip magic).
bool isPlainRaw(const std::filesystem::path& path, const RawLayout& layout);

DenseVolume readRawBox(const std::filesystem::path& path, const RawLayout& layout,
                       const std::array<int, 3>& lo, const std::array<int, 3>& dims,
                       std::optional<float> replaceNonFinite = std::nullopt);

// Decodes bytes (already decompressed) laid out as layout says; size must be
// exactly headerBytes + voxels × type size. `what` names the source in messages
// and becomes the result's source. Does not look at NaN/Inf.
DenseVolume decodeRawBytes(const unsigned char* data, std::size_t size, const RawLayout& layout,
                           const std::string& what);

}  // namespace isocut
