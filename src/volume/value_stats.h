// Value range and histogram of a density grid's active values: what the
// converter prints so a user can pick a threshold, and what warns when a
// threshold lies outside the data (no surface). Read from the tree, active
// leaf voxels and active tiles of every level (a tile counts for its voxel
// count), never from a dense copy of the domain.
#pragma once

#include <openvdb/openvdb.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace isocut {

struct ValueStats {
    float min = 0, max = 0;
    double mean = 0;
    std::uint64_t count = 0;          // active voxels (tiles count each voxel)
    std::vector<std::uint64_t> bins;  // equal-width bins over [min, max]
};

ValueStats valueStats(const openvdb::FloatGrid& grid, int binCount = 16);

// A threshold to suggest to a user who gave none: printed, never applied.
struct ThresholdSuggestion {
    float value = 0;
    std::string why;
};

// A level set (class "level set", or held negated: open_volume.h) suggests 0,
// its zero crossing. Otherwise, as for CT-like data, the valley between the
// two largest modes of a fine (64-bin) histogram: the middle of the widest run
// of least-filled bins between them. Nothing when the histogram has fewer
// than two modes.
std::optional<ThresholdSuggestion> suggestThreshold(const openvdb::FloatGrid& grid);

}  // namespace isocut
