#include "distrib/brick_plan.h"

#include "render/render_volume.h"
#include "util/error.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace isocut {

std::array<int, 3> BrickPlan::shape() const
{
    std::array<int, 3> n{};
    for (std::size_t a = 0; a < 3; ++a) n[a] = cuts[a].empty() ? 0 : int(cuts[a].size()) - 1;
    return n;
}

int BrickPlan::count() const
{
    const std::array<int, 3> n = shape();
    return n[0] * n[1] * n[2];
}

std::array<int, 3> BrickPlan::place(int b) const
{
    const std::array<int, 3> n = shape();
    return {b % n[0], (b / n[0]) % n[1], b / (n[0] * n[1])};
}

CubeBox BrickPlan::owned(int b, const CubeBox& cubes) const
{
    const std::array<int, 3> at = place(b);
    CubeBox box = cubes;
    for (std::size_t a = 0; a < 3; ++a) {
        const auto i = std::size_t(at[a]);
        box.lo[a] = std::max(cubes.lo[a], cuts[a][i]);
        box.hi[a] = std::min(cubes.hi[a], cuts[a][i + 1] - 1);
    }
    return box;
}

openvdb::CoordBBox BrickPlan::voxels(int b, const openvdb::CoordBBox& domain) const
{
    const std::array<int, 3> at = place(b);
    openvdb::CoordBBox box = domain;
    for (int a = 0; a < 3; ++a) {
        const auto i = std::size_t(at[std::size_t(a)]);
        const int lo = cuts[std::size_t(a)][i], hi = cuts[std::size_t(a)][i + 1] - 1;
        if (hi < lo) return openvdb::CoordBBox();
        box.min()[a] = std::max(domain.min()[a], lo - 1);
        box.max()[a] = std::min(domain.max()[a], hi + 2);
        if (box.min()[a] > box.max()[a]) return openvdb::CoordBBox();
    }
    return box;
}

openvdb::CoordBBox BrickPlan::ownedVoxels(int b, const openvdb::CoordBBox& domain) const
{
    const CubeBox cubes{{domain.min().x(), domain.min().y(), domain.min().z()},
                        {domain.max().x() - 1, domain.max().y() - 1, domain.max().z() - 1}};
    const CubeBox own = owned(b, cubes);
    if (domain.empty() || own.empty()) return openvdb::CoordBBox();
    openvdb::CoordBBox box;
    for (std::size_t a = 0; a < 3; ++a) {
        box.min()[int(a)] = own.lo[a];
        box.max()[int(a)] = own.hi[a] == cubes.hi[a] ? domain.max()[int(a)] : own.hi[a];
    }
    return box;
}

int BrickPlan::brickOf(const std::array<int, 3>& cube) const
{
    const std::array<int, 3> n = shape();
    std::array<int, 3> at{};
    for (std::size_t a = 0; a < 3; ++a) {
        // The last run whose first cut is at or below the cube: runs left
        // empty by equal cuts own nothing, so the run that holds it is that.
        const auto it = std::upper_bound(cuts[a].begin(), cuts[a].end(), cube[a]);
        at[a] = std::clamp(int(it - cuts[a].begin()) - 1, 0, n[a] - 1);
    }
    return at[0] + n[0] * (at[1] + n[1] * at[2]);
}

void checkPlan(const BrickPlan& plan, const CubeBox& cubes)
{
    for (std::size_t a = 0; a < 3; ++a) {
        const std::vector<int>& c = plan.cuts[a];
        const std::string axis(1, "xyz"[a]);
        if (c.size() < 2) throw Error("brick plan: no bricks along " + axis);
        if (!cubes.empty() && (c.front() > cubes.lo[a] || c.back() <= cubes.hi[a]))
            throw Error("brick plan: cuts " + std::to_string(c.front()) + ".." + std::to_string(c.back()) +
                        " along " + axis + " do not cover cubes " + std::to_string(cubes.lo[a]) + ".." +
                        std::to_string(cubes.hi[a]));
        if (!std::is_sorted(c.begin(), c.end()))
            throw Error("brick plan: cuts along " + axis + " are not in order");
    }
}

namespace {

std::vector<int> evenCuts(const CubeBox& cubes, int axis, int n)
{
    if (n < 1) throw Error("brick plan: " + std::to_string(n) + " bricks");
    const auto a = std::size_t(axis);
    const long long lo = cubes.lo[a], len = cubes.empty() ? 0 : cubes.hi[a] - cubes.lo[a] + 1;
    std::vector<int> cuts;
    for (int b = 0; b <= n; ++b) cuts.push_back(int(lo + len * b / n));
    if (cubes.empty()) cuts.back() = int(lo) + 1;
    return cuts;
}

}  // namespace

BrickPlan evenBricks(const CubeBox& cubes, std::array<int, 3> shape)
{
    BrickPlan p;
    for (int a = 0; a < 3; ++a) p.cuts[std::size_t(a)] = evenCuts(cubes, a, shape[std::size_t(a)]);
    return p;
}

BrickPlan evenBricks(const CubeBox& cubes, int axis, int n)
{
    std::array<int, 3> shape{1, 1, 1};
    shape.at(std::size_t(axis)) = n;
    return evenBricks(cubes, shape);
}

std::vector<int> cutPlaces(const CubeBox& cubes, int axis, int align)
{
    if (align < 1) throw Error("brick plan: alignment " + std::to_string(align));
    std::vector<int> places;
    if (cubes.empty()) return places;
    const auto a = std::size_t(axis);
    const int lo = cubes.lo[a], hi = cubes.hi[a];
    const auto floorDiv = [](int v, int d) { return v >= 0 ? v / d : -((-v + d - 1) / d); };
    for (int c = floorDiv(lo, align) * align + align / 2; c <= hi; c += align)
        if (c > lo) places.push_back(c);
    return places;
}

std::vector<int> balancedCuts(const CubeBox& cubes, int axis, std::span<const std::uint64_t> weights, int n,
                              int align)
{
    if (n < 1) throw Error("brick plan: " + std::to_string(n) + " bricks");
    if (align < 1) throw Error("brick plan: alignment " + std::to_string(align));
    const auto a = std::size_t(axis);
    const int lo = cubes.lo[a], hi = cubes.empty() ? lo : cubes.hi[a];
    if (!cubes.empty() && weights.size() != std::size_t(hi - lo + 1))
        throw Error("brick plan: " + std::to_string(weights.size()) + " layer weights for " +
                    std::to_string(hi - lo + 1) + " layers");
    const std::uint64_t total = std::accumulate(weights.begin(), weights.end(), std::uint64_t(0));
    if (total == 0 || cubes.empty()) return evenCuts(cubes, axis, n);
    std::vector<int> cuts{lo};
    // Each run ends at the place whose prefix weight is nearest its share.
    const std::vector<int> candidates = cutPlaces(cubes, axis, align);
    std::vector<std::uint64_t> prefix(weights.size() + 1, 0);
    for (std::size_t i = 0; i < weights.size(); ++i) prefix[i + 1] = prefix[i] + weights[i];
    const auto before = [&](int c) { return prefix[std::size_t(c - lo)]; };
    // Every run takes at least one candidate while they last (no rank idles
    // where the layers allow work for it), leaving one for each run after it.
    std::size_t next = 0;
    for (int b = 1; b < n; ++b) {
        const double want = double(total) * b / n;
        if (next >= candidates.size()) {
            cuts.push_back(hi + 1);  // out of places to cut: the rest stay empty
            continue;
        }
        const std::size_t avail = candidates.size() - next;
        const std::size_t end = candidates.size() - std::min(std::size_t(n - 1 - b), avail - 1);
        std::size_t best = next;
        for (std::size_t k = next + 1; k < end; ++k)
            if (std::abs(double(before(candidates[k])) - want) <
                std::abs(double(before(candidates[best])) - want))
                best = k;
        cuts.push_back(candidates[best]);
        next = best + 1;
    }
    cuts.push_back(hi + 1);
    return cuts;
}

BrickPlan balancedBricks(const CubeBox& cubes, int axis, std::span<const std::uint64_t> weights, int n,
                         int align)
{
    BrickPlan p = evenBricks(cubes, axis, 1);
    p.cuts.at(std::size_t(axis)) = balancedCuts(cubes, axis, weights, n, align);
    return p;
}

BrickPlan balancedBricks(const CubeBox& cubes, const std::array<std::vector<std::uint64_t>, 3>& weights,
                         std::array<int, 3> shape, int align)
{
    BrickPlan p;
    for (int a = 0; a < 3; ++a) {
        const auto i = std::size_t(a);
        p.cuts[i] =
            shape[i] == 1 ? evenCuts(cubes, a, 1) : balancedCuts(cubes, a, weights[i], shape[i], align);
    }
    return p;
}

std::array<int, 3> gridShape(const CubeBox& cubes, int n)
{
    if (n < 1) throw Error("brick plan: " + std::to_string(n) + " bricks");
    std::array<double, 3> e{};
    for (std::size_t a = 0; a < 3; ++a) e[a] = cubes.empty() ? 1.0 : double(cubes.hi[a] - cubes.lo[a] + 1);
    std::array<int, 3> best{1, 1, 1};
    best[std::size_t(longestAxis(cubes))] = n;
    double bestFaces = std::numeric_limits<double>::infinity();
    // z, then y, then x first on ties: the slab longestAxis picks where it is
    // as good.
    for (int z = n; z >= 1; --z)
        for (int y = n / z; y >= 1; --y) {
            if (n % (z * y)) continue;
            const int x = n / (z * y);
            const double faces = (x - 1) * e[1] * e[2] + (y - 1) * e[0] * e[2] + (z - 1) * e[0] * e[1];
            if (faces < bestFaces) {
                bestFaces = faces;
                best = {x, y, z};
            }
        }
    return best;
}

std::array<std::vector<int>, 8> brickOrders(const BrickPlan& plan)
{
    std::array<std::vector<int>, 8> orders;
    const int n = plan.count();
    for (int pattern = 0; pattern < 8; ++pattern) {
        std::vector<int>& o = orders[std::size_t(pattern)];
        o.resize(std::size_t(n));
        std::iota(o.begin(), o.end(), 0);
        const auto key = [&](int b) {
            const std::array<int, 3> at = plan.place(b);
            int k = 0;
            for (int a = 0; a < 3; ++a) k += (pattern >> a) & 1 ? -at[std::size_t(a)] : at[std::size_t(a)];
            return k;
        };
        std::stable_sort(o.begin(), o.end(), [&](int a, int b) { return key(a) < key(b); });
    }
    return orders;
}

BrickShape parseBrickShape(const std::string& name)
{
    if (name == "slab") return BrickShape::Slab;
    if (name == "grid") return BrickShape::Grid;
    throw Error("unknown brick shape '" + name + "': use grid (the smallest cut faces) or slab (one axis)");
}

const char* brickShapeName(BrickShape shape)
{
    return shape == BrickShape::Slab ? "slab" : "grid";
}

BrickBalance parseBrickBalance(const std::string& name)
{
    if (name == "work") return BrickBalance::Work;
    if (name == "memory") return BrickBalance::Memory;
    throw Error("unknown brick balance '" + name + "': use work (transverse cubes) or memory (leaves)");
}

const char* brickBalanceName(BrickBalance balance)
{
    return balance == BrickBalance::Memory ? "memory" : "work";
}

std::vector<std::uint64_t> layerWeights(const RenderVolume& v, const CubeBox& cubes, int axis,
                                        BrickBalance balance)
{
    const auto a = std::size_t(axis);
    std::vector<std::uint64_t> w(cubes.empty() ? 0 : std::size_t(cubes.hi[a] - cubes.lo[a] + 1), 0);
    const CubeBox& own = v.ownedCubes();
    if (cubes.empty()) return w;
    if (balance == BrickBalance::Memory) {
        const int lo = std::max(own.lo[a], cubes.lo[a]), hi = std::min(own.hi[a], cubes.hi[a]);
        // Across the other axes a leaf that two bricks of a grid hold (a cut
        // through it, a ghost) counts for the one owning the cubes at its
        // origin (clamped to the box), so the bricks' sums are the whole's.
        const auto ours = [&](const openvdb::Coord& o) {
            for (std::size_t b = 0; b < 3; ++b) {
                if (b == a) continue;
                const int c = std::clamp(o[int(b)], cubes.lo[b], cubes.hi[b]);
                if (c < own.lo[b] || c > own.hi[b]) return false;
            }
            return true;
        };
        for (auto leaf = v.density().tree().cbeginLeaf(); leaf; ++leaf) {
            if (!ours(leaf->origin())) continue;
            const int o = leaf->origin()[axis];
            constexpr int D = openvdb::FloatTree::LeafNodeType::DIM;
            for (int c = std::max(o, lo); c <= std::min(o + D - 1, hi); ++c)
                w[std::size_t(c - cubes.lo[a])] += std::uint64_t(D) * D;
        }
        return w;
    }
    for (auto it = v.unionMask().tree().cbeginValueOn(); it; ++it) {
        openvdb::CoordBBox b;
        it.getBoundingBox(b);
        // Only the cubes this brick owns across the other axes too (a grid
        // brick's ghost cubes are its neighbours').
        std::int64_t across = 1;
        for (int k = 0; k < 3; ++k)
            if (k != axis)
                across *=
                    std::max<std::int64_t>(0, std::int64_t(std::min(b.max()[k], own.hi[std::size_t(k)])) -
                                                  std::max(b.min()[k], own.lo[std::size_t(k)]) + 1);
        if (across == 0) continue;
        for (int c = std::max(b.min()[axis], own.lo[a]); c <= std::min(b.max()[axis], own.hi[a]); ++c)
            w[std::size_t(c - cubes.lo[a])] += std::uint64_t(across);
    }
    return w;
}

int longestAxis(const CubeBox& cubes)
{
    int best = 2;
    for (int a : {1, 0})
        if (cubes.hi[std::size_t(a)] - cubes.lo[std::size_t(a)] >
            cubes.hi[std::size_t(best)] - cubes.lo[std::size_t(best)])
            best = a;
    return best;
}

}  // namespace isocut
