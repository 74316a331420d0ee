// The converter's output: one .vdb file holding the "density" grid and one
// "transverse" MaskGrid per threshold, each with metadata saying where it came
// from. Renderers reopen it without re-classifying.
//
// Grid names: "density"; "transverse" for the first threshold, "transverse_1",
// "transverse_2", ... for the others. Metadata on every grid: isocut_version,
// source, spacing (Vec3d), value_min, value_max; on masks also threshold.
#pragma once

#include <openvdb/openvdb.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace isocut {

struct ConvertedVolume {
    openvdb::FloatGrid::Ptr density;
    std::vector<openvdb::MaskGrid::Ptr> masks;  // in threshold order as written
    std::vector<float> thresholds() const;
};

// Stamps the metadata and writes atomically (temporary file, then rename).
void writeConverted(const std::filesystem::path& path, ConvertedVolume& volume, const std::string& source,
                    const std::string& version);

// Reads a file written by writeConverted, or any other .vdb: the density is
// grid gridName, or with "" the grid "density", else the first float grid
// (volume/vdb_reader.h, the rule every app follows); masks come along only
// with the "density" grid they were classified from. Throws isocut::Error
// naming the file on failure.
ConvertedVolume readConverted(const std::filesystem::path& path, const std::string& gridName = "",
                              std::optional<float> replaceNonFinite = std::nullopt);

std::string maskGridName(std::size_t surfaceIndex);

// What a converted file says without reading any tree (a brick reads only its
// part of the density, distrib/): the thresholds of its masks, in order, when
// the density read is the file's "density" grid (the rule of readConverted),
// and whether that grid is held negated (isocut_inside "below").
struct ConvertedHeader {
    std::vector<float> thresholds;
    bool insideBelow = false;
};
ConvertedHeader readConvertedHeader(const std::filesystem::path& path, const std::string& gridName = "");

}  // namespace isocut
