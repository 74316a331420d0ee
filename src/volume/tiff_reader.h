// TIFF volumes through libtiff: a multi-page TIFF (page k is z = k), a
// stack of single-page TIFFs (one per slice, in name order), or both mixed: the
// pages of every file, file after file. Single-channel 8/16/32-bit integer and
// half/float/double pixels, stored in strips or tiles, with any compression
// libtiff decodes; integer samples keep their values (no [0,1]
// normalisation). Row r of a page is y = r.
#pragma once

#include "volume/dense_volume.h"

#include <array>
#include <filesystem>
#include <optional>
#include <vector>

namespace isocut {

// Reads the pages of files, in the given order, as consecutive z slices. Every
// page must have the first page's width and height. Throws isocut::Error naming
// the file: missing or unreadable, multi-channel, unsupported pixel type, a page
// of another size (both sizes), NaN/Inf unless replaceNonFinite.
DenseVolume readTiffStack(const std::vector<std::filesystem::path>& files,
                          const std::array<double, 3>& spacing = {1.0, 1.0, 1.0},
                          std::optional<float> replaceNonFinite = std::nullopt);

// The files a TIFF path stands for: the file itself; every *.tif / *.tiff in a
// directory; or the matches of a pattern with * ? [..] in its last component
// ("dir/slice_*.tif"). Directory and pattern matches are sorted by name with
// digit runs compared as numbers (slice2 before slice10). Throws isocut::Error
// when nothing matches.
std::vector<std::filesystem::path> tiffFiles(const std::filesystem::path& path);

// Natural name order used by tiffFiles: true when a sorts before b.
bool naturalLess(const std::string& a, const std::string& b);

}  // namespace isocut
