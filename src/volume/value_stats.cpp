#include "volume/value_stats.h"

#include <algorithm>
#include <limits>

namespace isocut {

ValueStats valueStats(const openvdb::FloatGrid& grid, int binCount)
{
    ValueStats s;
    s.bins.assign(std::max(binCount, 1), 0);
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    double sum = 0;
    std::uint64_t n = 0;
    // Two passes (range, then bins); tiles contribute their voxel count.
    for (auto it = grid.cbeginValueOn(); it; ++it) {
        const float v = *it;
        const std::uint64_t c = it.getVoxelCount();
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        sum += double(v) * double(c);
        n += c;
    }
    if (n == 0) return s;
    s.min = lo;
    s.max = hi;
    s.mean = sum / double(n);
    s.count = n;
    const double width = double(hi) - double(lo);
    for (auto it = grid.cbeginValueOn(); it; ++it) {
        int b = width > 0 ? int((double(*it) - lo) / width * double(s.bins.size())) : 0;
        b = std::clamp(b, 0, int(s.bins.size()) - 1);
        s.bins[b] += it.getVoxelCount();
    }
    return s;
}

}  // namespace isocut
