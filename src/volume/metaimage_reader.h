// MetaImage files (ITK's .mha with the samples attached, .mhd with them in a
// detached .raw / .zraw): a "Key = Value" text header, then the samples. Read
// here: NDims 3, DimSize, ElementType MET_UCHAR .. MET_DOUBLE (one channel),
// ElementSpacing (else the old ElementSize), Offset / Position / Origin,
// TransformMatrix / Rotation / Orientation (the row a of the 3x3 is index axis
// a's direction, as ITK reads it), ElementByteOrderMSB / BinaryDataByteOrderMSB,
// HeaderSize (-1: the data is at the end), CompressedData (zlib), and
// ElementDataFile LOCAL or one file name relative to the header. Everything
// else the format can say (other NDims, several channels, LIST or %d file
// patterns) is refused by name rather than read wrongly. Written here, not
// through a library: see docs/ARCHITECTURE.md ("Readers of our own").
#pragma once

#include "volume/dense_volume.h"
#include "volume/voxel_type.h"

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>

namespace isocut {

struct MetaImageHeader {
    std::array<long long, 3> dims{0, 0, 0};
    VoxelType type = VoxelType::U8;
    ByteOrder order = ByteOrder::Little;
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    std::array<double, 3> origin{0.0, 0.0, 0.0};
    std::array<std::array<double, 3>, 3> axes{{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
    bool compressed = false;
    long long headerSize = 0;        // bytes skipped before the samples; -1: samples at the end
    std::filesystem::path dataFile;  // resolved against the header's directory; empty when LOCAL
    std::size_t dataOffset = 0;      // LOCAL: where the data starts in the header's file
};

// Parses the header at the start of the bytes of path. Throws isocut::Error
// naming the file, the line and the key: a missing required key (NDims,
// DimSize, ElementType, ElementDataFile), a number that does not parse, an
// unsupported NDims, type, channel count or data file form.
MetaImageHeader parseMetaImageHeader(const std::filesystem::path& path, const unsigned char* data,
                                     std::size_t size);

// Reads the volume (header and data). Errors as parseMetaImageHeader, plus a
// data file that is missing or of the wrong size (both byte counts), corrupt
// zlib data, and NaN/Inf samples unless replaceNonFinite is given.
DenseVolume readMetaImage(const std::filesystem::path& path,
                          std::optional<float> replaceNonFinite = std::nullopt);

}  // namespace isocut
