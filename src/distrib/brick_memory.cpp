#include "distrib/brick_memory.h"

#include "distrib/brick_plan.h"
#include "render/leaf_octants.h"
#include "render/render_volume.h"
#include "util/error.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <numeric>
#include <set>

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
            std::uint64_t extra, const NodeRows& shape, NodeCensus& out, std::set<NodeKey>& keys)
{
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
            keys.insert(NodeKey{index, level, o.x() & mask, o.y() & mask, o.z() & mask});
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
    std::set<NodeKey> keys;
    census(v.density().tree(), 0, v, cubes, axis, 0, shape, out, keys);
    // The masks a volume holds (one per surface where it keeps them, and
    // their union, which for one surface is that surface's), each leaf of
    // the union with its box and octants (RenderVolume::memory).
    std::vector<const openvdb::MaskGrid*> masks;
    for (const RenderSurface& s : v.surfaces())
        if (s.mask) masks.push_back(s.mask.get());
    if (std::find(masks.begin(), masks.end(), &v.unionMask()) == masks.end()) masks.push_back(&v.unionMask());
    for (std::size_t m = 0; m < masks.size(); ++m) {
        const std::uint64_t extra = masks[m] == &v.unionMask() ? sizeof(CubeBox) + sizeof(LeafOctants) : 0;
        census(masks[m]->tree(), int(m) + 1, v, cubes, axis, extra, shape, out, keys);
    }
    out.internal.assign(keys.begin(), keys.end());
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

std::vector<int> memoryCuts(const CubeBox& cubes, const NodeRows& rows, int n, int align)
{
    if (n < 1) throw Error("brick plan: " + std::to_string(n) + " bricks");
    const auto a = std::size_t(rows.axis());
    if (cubes.empty()) return evenBricks(cubes, rows.axis(), n).cuts[a];
    const int lo = cubes.lo[a], hi = cubes.hi[a];
    const std::vector<int> places = cutPlaces(cubes, rows.axis(), align);
    // The cuts the greedy makes under a bound on every slab: each slab as
    // long as the bound allows, leaving a place for each slab after it while
    // places last. A slab's bytes grow with its extent, so a bound the
    // greedy cannot meet no cuts meet.
    const auto greedy = [&](std::uint64_t bound, std::vector<int>& cuts) {
        cuts.assign(1, lo);
        std::size_t next = 0;
        for (int b = 1; b < n; ++b) {
            if (next >= places.size()) {
                cuts.push_back(hi + 1);  // out of places to cut: the rest stay empty
                continue;
            }
            const std::size_t avail = places.size() - next;
            const std::size_t end = places.size() - std::min(std::size_t(n - 1 - b), avail - 1);
            std::size_t k = next;
            while (k + 1 < end && slabBytes(rows, cuts.back(), places[k + 1] - 1) <= bound) ++k;
            cuts.push_back(places[k]);
            next = k + 1;
        }
        cuts.push_back(hi + 1);
        std::uint64_t worst = 0;
        for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
            worst = std::max(worst, slabBytes(rows, cuts[i], cuts[i + 1] - 1));
        return worst;
    };
    // The least bound the greedy meets: at most the whole's bytes.
    std::vector<int> cuts, best;
    std::uint64_t low = 0, high = slabBytes(rows, lo, hi);
    std::uint64_t bestWorst = greedy(high, best);
    high = bestWorst;
    while (low < high) {
        const std::uint64_t mid = low + (high - low) / 2;
        const std::uint64_t worst = greedy(mid, cuts);
        if (worst <= mid) {
            high = mid;
            if (worst < bestWorst || (worst == bestWorst && cuts < best)) {
                best = cuts;
                bestWorst = worst;
            }
        } else {
            low = mid + 1;
        }
    }
    if (greedy(high, cuts) <= bestWorst) best = cuts;
    return best;
}

}  // namespace isocut
