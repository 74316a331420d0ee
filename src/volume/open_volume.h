// The one way apps open a volume: a path (and, for formats that do not describe
// themselves, the layout) in, the "density" FloatGrid out. The format comes from
// the request or is inferred from the path; every dense format goes through its
// reader and then makeDensityGrid, so all sources meet the same conventions.
#pragma once

#include "volume/raw_reader.h"
#include "volume/stanford_reader.h"

#include <openvdb/openvdb.h>

#include <array>
#include <filesystem>
#include <optional>
#include <string>

namespace isocut {

struct VolumeRequest {
    std::filesystem::path path;
    // "raw", "stanford", "nrrd", "tiff", "vdb"; "" infers it (volumeFormatFor).
    std::string format;
    // Raw files: dims and type. When dims are all 0 they are taken from an
    // Open SciVis style name, "name_<X>x<Y>x<Z>_<type>.raw" (rawLayoutFromName).
    RawLayout raw;
    // Stanford slice sets: slice size, count (0 = count the files), spacing.
    StanfordLayout stanford;
    // VDB: the grid to read ("" = "density", else the first float grid).
    std::string gridName;
    // NaN/Inf voxels are refused unless this replaces them.
    std::optional<float> replaceNonFinite;
    // Replaces the spacing the file states or the layout gives (not for VDB).
    std::optional<std::array<double, 3>> spacing;
};

// The format a path is read as: .raw .raw.gz .bin .bin.gz → "raw"; .nrrd .nhdr →
// "nrrd"; .vdb → "vdb"; .tif .tiff, a directory of them or a pattern → "tiff";
// "dir/CThead", "dir/CThead.*" or "dir/CThead.7" with dir/CThead.1 present →
// "stanford". Throws isocut::Error naming the path when none fits.
std::string volumeFormatFor(const std::filesystem::path& path);

// "hydrogen_atom_128x128x128_uint8.raw" → dims 128³, type u8; nullopt when the
// name does not follow that pattern (little-endian, as that collection is).
std::optional<RawLayout> rawLayoutFromName(const std::filesystem::path& path);

// Reads the volume. Throws isocut::Error (naming the file) for every problem
// with the input, including raw files without dims.
openvdb::FloatGrid::Ptr openVolume(const VolumeRequest& request);

// A few lines for --help: the formats, how each is recognised, what it needs.
std::string volumeFormatsHelp();

}  // namespace isocut
