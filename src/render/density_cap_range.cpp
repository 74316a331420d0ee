#include "render/density_cap_range.h"

#include "render/render_volume.h"

#include <openvdb/tree/LeafManager.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cmath>

namespace isocut {

namespace {

// A float's bits mapped to an unsigned key whose order is the values' order
// (negative values reversed below the positive ones), with -0 just below +0:
// a total order on the bit patterns, so that equal multisets sort alike.
std::uint32_t orderKey(float v)
{
    const std::uint32_t b = std::bit_cast<std::uint32_t>(v);
    return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}

float fromOrderKey(std::uint32_t k)
{
    return std::bit_cast<float>((k & 0x80000000u) ? (k & 0x7fffffffu) : ~k);
}

std::int64_t floorDiv(std::int64_t a, std::int64_t b)
{
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

VoxelBounds intersect(const VoxelBounds& a, const VoxelBounds& b)
{
    VoxelBounds r;
    for (std::size_t i = 0; i < 3; ++i) {
        r.lo[i] = std::max(a.lo[i], b.lo[i]);
        r.hi[i] = std::min(a.hi[i], b.hi[i]);
    }
    return r;
}

VoxelBounds boxOf(const openvdb::CoordBBox& b)
{
    return VoxelBounds{{b.min().x(), b.min().y(), b.min().z()}, {b.max().x(), b.max().y(), b.max().z()}};
}

}  // namespace

CapLattice::Run CapLattice::run(int axis, int lo, int hi) const
{
    const auto a = std::size_t(axis);
    const std::int64_t o = domain.lo[a], s = stride;
    const std::int64_t l = std::max<std::int64_t>(lo, o), h = std::min<std::int64_t>(hi, domain.hi[a]);
    if (l > h) return Run{};
    // The least lattice coordinate >= l and the greatest <= h.
    const std::int64_t first = o + s * floorDiv(l - o + s - 1, s);
    const std::int64_t last = o + s * floorDiv(h - o, s);
    if (first > last) return Run{};
    return Run{int(first), int(last)};
}

std::uint64_t CapLattice::pointsIn(const VoxelBounds& box) const
{
    std::uint64_t n = 1;
    for (int a = 0; a < 3; ++a) {
        const Run r = run(a, box.lo[std::size_t(a)], box.hi[std::size_t(a)]);
        if (r.first > r.last) return 0;
        n *= std::uint64_t((std::int64_t(r.last) - r.first) / stride + 1);
    }
    return n;
}

CapLattice capLattice(const VoxelBounds& domain)
{
    CapLattice l{domain, 1};
    if (domain.empty()) return l;
    std::array<std::uint64_t, 3> d{};
    for (std::size_t a = 0; a < 3; ++a) d[a] = std::uint64_t(std::int64_t(domain.hi[a]) - domain.lo[a] + 1);
    const auto points = [&](std::uint64_t s) {
        std::uint64_t n = 1;
        for (std::uint64_t x : d) {
            n *= (x + s - 1) / s;
            if (n > kCapLatticePoints) return n;  // no overflow: each factor < 2^32
        }
        return n;
    };
    // No stride below the cube root of volume / bound can do (its lattice has
    // at least volume / s^3 points): start just under it.
    const double volume = double(d[0]) * double(d[1]) * double(d[2]);
    std::uint64_t s =
        std::uint64_t(std::max(1.0, std::floor(std::cbrt(volume / double(kCapLatticePoints))) - 1));
    while (points(s) > kCapLatticePoints) ++s;
    l.stride = int(s);
    return l;
}

std::vector<WeightedValue> mergeCapValues(std::vector<WeightedValue> values)
{
    std::sort(values.begin(), values.end(), [](const WeightedValue& a, const WeightedValue& b) {
        return orderKey(a.value) < orderKey(b.value);
    });
    std::vector<WeightedValue> out;
    for (const WeightedValue& v : values) {
        if (v.weight == 0) continue;
        if (!out.empty() && orderKey(out.back().value) == orderKey(v.value))
            out.back().weight += v.weight;
        else
            out.push_back(v);
    }
    return out;
}

ValueRange densityCapRangeOf(std::span<const WeightedValue> canonical, float lo)
{
    float hi = lo + 1;
    std::uint64_t total = 0, run = 0;
    for (const WeightedValue& v : canonical) total += v.weight;
    const std::uint64_t want = total * 99 / 100;
    for (const WeightedValue& v : canonical) {
        run += v.weight;
        if (run > want) {
            hi = std::max(hi, v.value);
            break;
        }
    }
    return ValueRange{lo, hi};
}

std::vector<WeightedValue> densityCapValues(const RenderVolume& volume, const VoxelBounds& box)
{
    const TreeSamples& samples = volume.samples();
    if (samples.empty()) return {};
    const auto& o = samples.origin();
    const auto& d = samples.dims();
    const CapLattice lattice =
        capLattice(VoxelBounds{{o[0], o[1], o[2]}, {o[0] + d[0] - 1, o[1] + d[1] - 1, o[2] + d[2] - 1}});
    const VoxelBounds region = intersect(box, lattice.domain);
    if (region.empty()) return {};
    const float lo = volume.surfaces().front().threshold;
    const openvdb::FloatTree& tree = volume.density().tree();
    const int s = lattice.stride;

    // The leaves' lattice points, one by one: the keys of the values above lo,
    // and how many points the leaves cover (the background's are what is left).
    struct Leaves {
        std::vector<std::uint32_t> keys;
        std::uint64_t covered = 0;
    };
    const openvdb::tree::LeafManager<const openvdb::FloatTree> leaves(tree);
    // Isolated: the first caller may be inside a parallel cast (as for
    // RenderVolume::valueBounds), and a thread waiting here must not take
    // another tile's work that asks again.
    Leaves fromLeaves = tbb::this_task_arena::isolate([&] {
        Leaves all = tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, leaves.leafCount(), 64), Leaves{},
            [&](const tbb::blocked_range<std::size_t>& r, Leaves acc) {
                for (std::size_t i = r.begin(); i != r.end(); ++i) {
                    const auto& leaf = leaves.leaf(i);
                    const openvdb::Coord org = leaf.origin();
                    CapLattice::Run run[3];
                    bool none = false;
                    for (int a = 0; a < 3; ++a) {
                        const int l = std::max(org[a], region.lo[std::size_t(a)]);
                        const int h = std::min(org[a] + 7, region.hi[std::size_t(a)]);
                        run[a] = lattice.run(a, l, h);
                        none = none || run[a].first > run[a].last;
                    }
                    if (none) continue;
                    const float* v = leaf.buffer().data();
                    for (int x = run[0].first; x <= run[0].last; x += s)
                        for (int y = run[1].first; y <= run[1].last; y += s)
                            for (int z = run[2].first; z <= run[2].last; z += s) {
                                const float value = v[((x & 7) << 6) | ((y & 7) << 3) | (z & 7)];
                                ++acc.covered;
                                if (value > lo) acc.keys.push_back(orderKey(value));
                            }
                }
                return acc;
            },
            [](Leaves a, Leaves b) {
                if (a.keys.size() < b.keys.size()) std::swap(a.keys, b.keys);
                a.keys.insert(a.keys.end(), b.keys.begin(), b.keys.end());
                a.covered += b.covered;
                return a;
            });
        tbb::parallel_sort(all.keys.begin(), all.keys.end());
        return all;
    });

    std::vector<WeightedValue> out;
    for (std::size_t i = 0; i < fromLeaves.keys.size();) {
        std::size_t j = i;
        while (j < fromLeaves.keys.size() && fromLeaves.keys[j] == fromLeaves.keys[i]) ++j;
        out.push_back({fromOrderKey(fromLeaves.keys[i]), std::uint64_t(j - i)});
        i = j;
    }
    fromLeaves.keys = {};

    // The tiles (active or not; the iterator stops above the leaf level), by
    // the count of lattice points in their box within the region.
    std::uint64_t covered = fromLeaves.covered;
    auto it = tree.cbeginValueAll();
    it.setMaxDepth(openvdb::FloatTree::ValueAllCIter::LEAF_DEPTH - 1);
    for (; it; ++it) {
        openvdb::CoordBBox b;
        it.getBoundingBox(b);
        const std::uint64_t n = lattice.pointsIn(intersect(boxOf(b), region));
        if (n == 0) continue;
        covered += n;
        if (*it > lo) out.push_back({*it, n});
    }
    // No node covers the rest: the background.
    const float bg = tree.background();
    const std::uint64_t all = lattice.pointsIn(region);
    if (bg > lo && all > covered) out.push_back({bg, all - covered});
    return mergeCapValues(std::move(out));
}

}  // namespace isocut
