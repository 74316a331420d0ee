#include "volume/value_stats.h"

#include "volume/open_volume.h"

#include <openvdb/tree/LeafManager.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>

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

// One pass over active values and active tiles, each tile counting for its
// voxels: a pruned grid (air as tiles) costs its leaves, not its domain.
// Leaves and the 8^3 tiles of the lowest internal nodes (the many) in
// parallel; the larger tiles serially (few). With binCount 0 only the range,
// sum and count are gathered.
Partial scan(const openvdb::FloatGrid& grid, std::size_t binCount, float mn, double width)
{
    using Root = openvdb::FloatTree::RootNodeType;
    using Node2 = Root::ChildNodeType;
    using Node1 = Node2::ChildNodeType;
    Partial init;
    init.bins.assign(binCount, 0);
    auto join = [](Partial a, const Partial& b) {
        a.join(b);
        return a;
    };
    const openvdb::tree::LeafManager<const openvdb::FloatTree> leaves(grid.tree());
    Partial total = tbb::parallel_reduce(
        leaves.leafRange(), init,
        [&](const auto& range, Partial p) {
            for (auto leaf = range.begin(); leaf; ++leaf)
                for (auto it = leaf->cbeginValueOn(); it; ++it) p.add(*it, 1, mn, width);
            return p;
        },
        join);

    std::vector<const Node1*> nodes1;
    grid.tree().getNodes(nodes1);
    total.join(tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, nodes1.size()), init,
        [&](const tbb::blocked_range<std::size_t>& r, Partial p) {
            for (std::size_t i = r.begin(); i != r.end(); ++i)
                for (auto it = nodes1[i]->cbeginValueOn(); it; ++it)
                    p.add(*it, Node1::ChildNodeType::NUM_VOXELS, mn, width);
            return p;
        },
        join));

    std::vector<const Node2*> nodes2;
    grid.tree().getNodes(nodes2);
    for (const Node2* node : nodes2)
        for (auto it = node->cbeginValueOn(); it; ++it) total.add(*it, Node1::NUM_VOXELS, mn, width);
    for (auto it = grid.tree().root().cbeginValueOn(); it; ++it) total.add(*it, Node2::NUM_VOXELS, mn, width);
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

std::optional<ThresholdSuggestion> suggestThreshold(const openvdb::FloatGrid& grid)
{
    if (insideBelow(grid) || grid.getGridClass() == openvdb::GRID_LEVEL_SET)
        return ThresholdSuggestion{0.0f, "a level set: its zero crossing"};
    const ValueStats st = valueStats(grid, 64);
    const std::vector<std::uint64_t>& h = st.bins;
    const int n = int(h.size());
    if (st.count == 0 || !(st.max > st.min)) return std::nullopt;
    // Modes: bins above their left neighbour and not below their right one.
    std::vector<int> modes;
    for (int b = 0; b < n; ++b)
        if (h[std::size_t(b)] > 0 && (b == 0 || h[std::size_t(b)] > h[std::size_t(b - 1)]) &&
            (b + 1 == n || h[std::size_t(b)] >= h[std::size_t(b + 1)]))
            modes.push_back(b);
    if (modes.size() < 2) return std::nullopt;
    std::sort(modes.begin(), modes.end(),
              [&](int a, int b) { return h[std::size_t(a)] > h[std::size_t(b)]; });
    const int a = std::min(modes[0], modes[1]), b = std::max(modes[0], modes[1]);
    if (b - a < 2) return std::nullopt;
    std::uint64_t least = h[std::size_t(a + 1)];
    for (int i = a + 1; i < b; ++i) least = std::min(least, h[std::size_t(i)]);
    int bestStart = a + 1, bestLen = 0;
    for (int i = a + 1; i < b;) {
        if (h[std::size_t(i)] != least) {
            ++i;
            continue;
        }
        int j = i;
        while (j < b && h[std::size_t(j)] == least) ++j;
        if (j - i > bestLen) {
            bestStart = i;
            bestLen = j - i;
        }
        i = j;
    }
    const double w = (double(st.max) - st.min) / double(n);
    const double mid = st.min + w * (double(bestStart) + double(bestLen) / 2.0);
    auto centre = [&](int bin) { return st.min + w * (bin + 0.5); };
    char why[160];
    std::snprintf(why, sizeof why, "the valley between the two largest histogram modes (near %g and %g)",
                  centre(a), centre(b));
    return ThresholdSuggestion{float(mid), why};
}

}  // namespace isocut
