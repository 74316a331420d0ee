#include "volume/value_stats.h"

#include <openvdb/tree/LeafManager.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <limits>

namespace isocut {

namespace {

struct Partial {
    float lo = std::numeric_limits<float>::infinity(), hi = -std::numeric_limits<float>::infinity();
    double sum = 0;
    std::uint64_t n = 0;
    std::vector<std::uint64_t> bins;

    void add(float v, std::uint64_t count, float mn, double width)
    {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        sum += double(v) * double(count);
        n += count;
        if (!bins.empty()) {
            int b = width > 0 ? int((double(v) - mn) / width * double(bins.size())) : 0;
            bins[std::size_t(std::clamp(b, 0, int(bins.size()) - 1))] += count;
        }
    }
    void join(const Partial& o)
    {
        lo = std::min(lo, o.lo);
        hi = std::max(hi, o.hi);
        sum += o.sum;
        n += o.n;
        for (std::size_t b = 0; b < bins.size(); ++b) bins[b] += o.bins[b];
    }
};

// One pass over active values: leaves in parallel, tiles serially (few).
// With binCount 0 only the range, sum and count are gathered.
Partial scan(const openvdb::FloatGrid& grid, std::size_t binCount, float mn, double width)
{
    const openvdb::tree::LeafManager<const openvdb::FloatTree> leaves(grid.tree());
    Partial init;
    init.bins.assign(binCount, 0);
    Partial total = tbb::parallel_reduce(
        leaves.leafRange(), init,
        [&](const auto& range, Partial p) {
            for (auto leaf = range.begin(); leaf; ++leaf)
                for (auto it = leaf->cbeginValueOn(); it; ++it) p.add(*it, 1, mn, width);
            return p;
        },
        [](Partial a, const Partial& b) {
            a.join(b);
            return a;
        });
    auto tiles = grid.tree().cbeginValueOn();
    tiles.setMaxDepth(openvdb::FloatTree::ValueOnCIter::LEAF_DEPTH - 1);
    for (; tiles; ++tiles) total.add(*tiles, tiles.getVoxelCount(), mn, width);
    return total;
}

}  // namespace

ValueStats valueStats(const openvdb::FloatGrid& grid, int binCount)
{
    ValueStats s;
    s.bins.assign(std::size_t(std::max(binCount, 1)), 0);
    const Partial range = scan(grid, 0, 0.f, 0.0);
    if (range.n == 0) return s;
    s.min = range.lo;
    s.max = range.hi;
    s.mean = range.sum / double(range.n);
    s.count = range.n;
    s.bins = scan(grid, s.bins.size(), s.min, double(s.max) - double(s.min)).bins;
    return s;
}

}  // namespace isocut
