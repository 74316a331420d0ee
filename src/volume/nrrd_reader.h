// NRRD files (teem's "nearly raw raster data"): a text header, then the samples
// in the same file (attached, .nrrd) or in the file its "data file:" field names
// relative to the header (detached, .nhdr — or a .nrrd holding only a header, as
// nucleon.nrrd does). Read here: 3-D volumes of the scalar types, raw / gzip /
// ascii encodings, endian, byte skip, line skip, spacings or a diagonal "space
// directions", "space origin". Everything else the format can say (other
// dimensions, oblique or flipped axes, multi-file data) is refused by name rather
// than read wrongly.
#pragma once

#include "volume/dense_volume.h"
#include "volume/raw_reader.h"
#include "volume/voxel_type.h"

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>

namespace isocut {

struct NrrdHeader {
    enum class Encoding { Raw, Gzip, Ascii };

    std::array<long long, 3> sizes{0, 0, 0};
    VoxelType type = VoxelType::U8;
    ByteOrder order = ByteOrder::Little;
    Encoding encoding = Encoding::Raw;
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    std::array<double, 3> origin{0.0, 0.0, 0.0};
    std::filesystem::path dataFile;  // resolved against the header's directory; empty when attached
    std::size_t dataOffset = 0;      // attached: where the data starts in the header's file
    long long lineSkip = 0;          // lines skipped in the data file, before decompression
    long long byteSkip = 0;  // bytes skipped (of the decompressed stream for gzip); -1: data at the end
};

// Parses the header at the start of path (reading the file only as far as
// the header goes). Throws isocut::Error naming the file,
// the line and the field: no NRRD magic, a missing required field (dimension,
// type, sizes, encoding, endian for multi-byte raw data), a number that does not
// parse, an unsupported dimension, type or encoding.
NrrdHeader readNrrdHeader(const std::filesystem::path& path);

// Reads the volume (header and data). Errors as readNrrdHeader, plus a data file
// that is missing or of the wrong size (both byte counts), corrupt gzip, and
// NaN/Inf samples unless replaceNonFinite is given.
DenseVolume readNrrd(const std::filesystem::path& path, std::optional<float> replaceNonFinite = std::nullopt);

// Where the samples of raw-encoded data without a line skip lie: the file
// holding them and their layout within it (header bytes, type, order, the
// geometry). nullopt for gzip, ascii or line-skipped data, which are read
// whole.
struct NrrdRawData {
    std::filesystem::path file;
    RawLayout layout;
};
std::optional<NrrdRawData> nrrdRawData(const std::filesystem::path& path);

// Only the voxels lo .. lo + dims - 1 (a brick, distrib/), with the volume's
// geometry (cropVolume). Raw-encoded data without a line skip is read row by
// row (readRawBox), just those bytes; gzip, ascii and line-skipped data are
// read whole and cropped. The same errors as readNrrd.
DenseVolume readNrrdBox(const std::filesystem::path& path, const std::array<int, 3>& lo,
                        const std::array<int, 3>& dims, std::optional<float> replaceNonFinite = std::nullopt);

}  // namespace isocut
