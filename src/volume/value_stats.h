// Value range and histogram of a density grid's active values: what the
// converter prints so a user can pick a threshold, and what warns when a
// threshold lies outside the data (no surface).
#pragma once

#include <openvdb/openvdb.h>

#include <cstdint>
#include <vector>

namespace isocut {

struct ValueStats {
    float min = 0, max = 0;
    double mean = 0;
    std::uint64_t count = 0;          // active voxels (tiles count each voxel)
    std::vector<std::uint64_t> bins;  // equal-width bins over [min, max]
};

ValueStats valueStats(const openvdb::FloatGrid& grid, int binCount = 16);

}  // namespace isocut
