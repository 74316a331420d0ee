// Stanford Volume Data Archive slice sets (CThead, MRbrain, ...): one headerless
// file per slice, named prefix.1 .. prefix.N, each width × height 16-bit
// big-endian samples. Slice number k+1 is z = k. The slice count is not written
// anywhere, so it is found by counting the files, and a gap in the numbering is
// an error rather than a silently shorter volume.
#pragma once

#include "volume/dense_volume.h"
#include "volume/voxel_type.h"

#include <array>
#include <filesystem>
#include <optional>

namespace isocut {

struct StanfordLayout {
    int width = 256;
    int height = 256;
    int slices = 0;  // 0: as many as there are consecutive files prefix.1, prefix.2, ...
    VoxelType type = VoxelType::U16;
    ByteOrder order = ByteOrder::Big;  // "Mac byte ordering"
    // The archive's CThead and MRbrain voxels are 1:1:2 (slices twice as far
    // apart as the pixels); other sets must say theirs.
    std::array<double, 3> spacing{1.0, 1.0, 2.0};
};

// Reads prefix.1 .. prefix.N. Throws isocut::Error naming the file: no
// prefix.1, a missing slice (the first missing file), a slice of the wrong size
// (both byte counts), NaN/Inf (only possible for float types) unless replaced.
DenseVolume readStanford(const std::filesystem::path& prefix, const StanfordLayout& layout = {},
                         std::optional<float> replaceNonFinite = std::nullopt);

// The slice-set prefix that path names, when it names one: "dir/CThead",
// "dir/CThead.*" and "dir/CThead.7" all give "dir/CThead" if dir/CThead.1 exists.
std::optional<std::filesystem::path> stanfordPrefix(const std::filesystem::path& path);

// prefix + "." + n
std::filesystem::path stanfordSlicePath(const std::filesystem::path& prefix, int n);

}  // namespace isocut
