#include "distrib/brick_memory.h"

#include "distrib/brick_plan.h"
#include "render/leaf_octants.h"
#include "render/render_volume.h"
#include "util/error.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <limits>
#include <numeric>

namespace isocut {

namespace {

int floorDiv(int v, int d)
{
    return v >= 0 ? v / d : -((-v + d - 1) / d);
}

// The voxels along the axis a plan of these cubes can read.
std::array<int, 2> voxelSpan(const CubeBox& cubes, int axis)
{
    const auto a = std::size_t(axis);
    return {cubes.lo[a] - 1, cubes.hi[a] + 2};
}

// The bytes a node of each level takes on its own (OpenVDB's memUsage of an
// internal node without its children: its table of child pointers or tile
// values and its two masks).
template <class TreeT> std::array<std::uint64_t, 3> internalBytes()
{
    using Root = typename TreeT::RootNodeType;
    using Upper = typename Root::ChildNodeType;
    using Lower = typename Upper::ChildNodeType;
    return {0, sizeof(Lower), sizeof(Upper)};
}

// One tree's leaves that this brick owns (layerWeights' rule), into the
// census; extra: bytes a volume keeps per leaf of this tree besides the leaf.
template <class TreeT>
void census(const TreeT& tree, int index, const RenderVolume& v, const CubeBox& cubes, int axis,
            std::uint64_t extra, const NodeRows& shape, NodeCensus& out)
{
    // Leaves come in their nodes' order, so a node's key repeats in a run:
    // one key a run, sorted and made unique by the caller.
    NodeKey last[2] = {{-1, 0, 0, 0, 0}, {-1, 0, 0, 0, 0}};
    const CubeBox& own = v.ownedCubes();
    const auto [vlo, vhi] = voxelSpan(cubes, axis);
    for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) {
        const openvdb::Coord o = leaf->origin();
        bool ours = true;
        for (std::size_t b = 0; b < 3 && ours; ++b) {
            const int c = std::clamp(o[int(b)], cubes.lo[b], cubes.hi[b]);
            ours = c >= own.lo[b] && c <= own.hi[b];
        }
        // A leaf no plan's voxels meet along the axis (beyond the domain) is held by none.
        if (!ours || o[axis] + 7 < vlo || o[axis] > vhi) continue;
        out.leafRows[shape.row(0, std::clamp(o[axis], vlo, vhi))] += leaf->memUsage() + extra;
        for (int level = 1; level <= 2; ++level) {
            const int mask = ~(NodeRows::size(level) - 1);
            const NodeKey k{index, level, o.x() & mask, o.y() & mask, o.z() & mask};
            if (k != last[level - 1]) out.internal.push_back(last[level - 1] = k);
        }
    }
}

}  // namespace

NodeRows::NodeRows(const CubeBox& cubes, int axis) : axis_(axis)
{
    if (axis < 0 || axis > 2) throw Error("node rows: axis " + std::to_string(axis));
    if (cubes.empty()) return;
    const auto [lo, hi] = voxelSpan(cubes, axis);
    lo_ = lo;
    hi_ = hi;
    for (int level = 0; level < kLevels; ++level)
        bytes_[std::size_t(level)].assign(
            std::size_t(floorDiv(hi, size(level)) - floorDiv(lo, size(level)) + 1), 0);
}

std::size_t NodeRows::row(int level, int v) const
{
    return std::size_t(floorDiv(v, size(level)) - floorDiv(lo_, size(level)));
}

std::uint64_t NodeRows::total() const
{
    std::uint64_t t = 0;
    for (const auto& b : bytes_) t = std::accumulate(b.begin(), b.end(), t);
    return t;
}

std::uint64_t NodeRows::meeting(int v0, int v1) const
{
    v0 = std::max(v0, lo_);
    v1 = std::min(v1, hi_);
    if (v0 > v1) return 0;
    if (!summed_) {
        for (std::size_t l = 0; l < bytes_.size(); ++l) {
            sums_[l].assign(bytes_[l].size() + 1, 0);
            std::partial_sum(bytes_[l].begin(), bytes_[l].end(), sums_[l].begin() + 1);
        }
        summed_ = true;
    }
    std::uint64_t t = 0;
    for (int level = 0; level < kLevels; ++level) {
        const auto& s = sums_[std::size_t(level)];
        t += s[row(level, v1) + 1] - s[row(level, v0)];
    }
    return t;
}

NodeCensus nodeCensus(const RenderVolume& v, const CubeBox& cubes, int axis)
{
    const NodeRows shape(cubes, axis);
    NodeCensus out;
    out.leafRows.assign(shape.rows(0), 0);
    if (cubes.empty()) return out;
    census(v.density().tree(), 0, v, cubes, axis, 0, shape, out);
    // The masks a volume holds (one per surface where it keeps them, and
    // their union, which for one surface is that surface's), each leaf of
    // the union with its box and octants (RenderVolume::memory).
    std::vector<const openvdb::MaskGrid*> masks;
    for (const RenderSurface& s : v.surfaces())
        if (s.mask) masks.push_back(s.mask.get());
    if (std::find(masks.begin(), masks.end(), &v.unionMask()) == masks.end()) masks.push_back(&v.unionMask());
    for (std::size_t m = 0; m < masks.size(); ++m) {
        const std::uint64_t extra = masks[m] == &v.unionMask() ? sizeof(CubeBox) + sizeof(LeafOctants) : 0;
        census(masks[m]->tree(), int(m) + 1, v, cubes, axis, extra, shape, out);
    }
    std::sort(out.internal.begin(), out.internal.end());
    out.internal.erase(std::unique(out.internal.begin(), out.internal.end()), out.internal.end());

    return out;
}

NodeRows nodeRows(const CubeBox& cubes, int axis, std::span<const std::uint64_t> leafRows,
                  std::span<const NodeKey> internal)
{
    NodeRows rows(cubes, axis);
    if (leafRows.size() != rows.rows(0))
        throw Error("node rows: " + std::to_string(leafRows.size()) + " rows of leaves for " +
                    std::to_string(rows.rows(0)));
    for (std::size_t r = 0; r < leafRows.size(); ++r) rows.add(0, r, leafRows[r]);
    const std::array<std::uint64_t, 3> density = internalBytes<openvdb::FloatTree>();
    const std::array<std::uint64_t, 3> mask = internalBytes<openvdb::MaskTree>();
    std::vector<NodeKey> keys(internal.begin(), internal.end());
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (const NodeKey& k : keys) {
        if (k.level < 1 || k.level > 2) throw Error("node rows: a node of level " + std::to_string(k.level));
        const int o = axis == 0 ? k.x : axis == 1 ? k.y : k.z;
        // Its row holds its origin, or the first voxel it covers of [lo, hi].
        const int first = std::max(o, rows.lo());
        if (first > rows.hi() || o + NodeRows::size(k.level) - 1 < rows.lo()) continue;
        rows.add(k.level, rows.row(k.level, first), (k.tree == 0 ? density : mask)[std::size_t(k.level)]);
    }
    return rows;
}

std::uint64_t slabBytes(const NodeRows& rows, int c0, int c1)
{
    if (c1 < c0) return 0;
    return rows.meeting(c0 - 1, c1 + 2);
}

std::uint64_t largestSlab(const NodeRows& rows, std::span<const int> cuts)
{
    std::uint64_t worst = 0;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
        worst = std::max(worst, slabBytes(rows, cuts[i], cuts[i + 1] - 1));
    return worst;
}

std::vector<int> memoryCuts(const CubeBox& cubes, const NodeRows& rows, int n, int align)
{
    if (n < 1) throw Error("brick plan: " + std::to_string(n) + " bricks");
    const auto a = std::size_t(rows.axis());
    if (cubes.empty()) return evenBricks(cubes, rows.axis(), n).cuts[a];
    const int lo = cubes.lo[a], hi = cubes.hi[a];
    // Coarser places where the programme would pass about 50 M slab sums
    // (a second or so): 64 slabs of 4,096 layers cut every 8.
    std::vector<int> places = cutPlaces(cubes, rows.axis(), align);
    while (double(places.size()) * double(places.size()) * n > 5e7) {
        align *= 2;
        places = cutPlaces(cubes, rows.axis(), align);
    }
    if (places.size() + 1 < std::size_t(n)) {
        // Fewer places than cuts: every place is a cut, the last slabs stay empty.
        std::vector<int> cuts{lo};
        cuts.insert(cuts.end(), places.begin(), places.end());
        cuts.resize(std::size_t(n), hi + 1);
        cuts.push_back(hi + 1);
        return cuts;
    }
    // The least largest slab by dynamic programming over the places: exact
    // whatever the rows hold, and simpler than a search over bounds. points: lo, the
    // places, hi + 1; worst[i][j] the least largest of i slabs over
    // [lo, points[j]), from[i][j] where the last of them starts.
    std::vector<int> points{lo};
    points.insert(points.end(), places.begin(), places.end());
    points.push_back(hi + 1);
    const std::size_t P = points.size();
    constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
    std::vector<std::vector<std::uint64_t>> worst(std::size_t(n) + 1, std::vector<std::uint64_t>(P, kNone));
    std::vector<std::vector<std::size_t>> from(std::size_t(n) + 1, std::vector<std::size_t>(P, 0));
    worst[0][0] = 0;
    for (std::size_t i = 1; i <= std::size_t(n); ++i)
        for (std::size_t j = i; j < P; ++j) {
            if (i == std::size_t(n) && j != P - 1) continue;  // the last slab ends at hi
            for (std::size_t k = i - 1; k < j; ++k) {
                if (worst[i - 1][k] == kNone) continue;
                const std::uint64_t w = std::max(worst[i - 1][k], slabBytes(rows, points[k], points[j] - 1));
                if (w < worst[i][j]) {
                    worst[i][j] = w;
                    from[i][j] = k;
                }
            }
        }
    std::vector<int> cuts(std::size_t(n) + 1);
    for (std::size_t i = std::size_t(n), j = P - 1; i > 0; j = from[i][j], --i) cuts[i] = points[j];
    cuts[0] = lo;
    return cuts;
}

}  // namespace isocut
