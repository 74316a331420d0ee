#include "distrib/brick_plan.h"

#include "render/render_volume.h"
#include "util/error.h"

#include <algorithm>
#include <numeric>

namespace isocut {

CubeBox BrickPlan::owned(int b, const CubeBox& cubes) const
{
    CubeBox box = cubes;
    box.lo[std::size_t(axis)] = std::max(cubes.lo[std::size_t(axis)], cuts[std::size_t(b)]);
    box.hi[std::size_t(axis)] = std::min(cubes.hi[std::size_t(axis)], cuts[std::size_t(b) + 1] - 1);
    return box;
}

openvdb::CoordBBox BrickPlan::voxels(int b, const openvdb::CoordBBox& domain) const
{
    const int lo = cuts[std::size_t(b)], hi = cuts[std::size_t(b) + 1] - 1;
    if (hi < lo) return openvdb::CoordBBox();
    openvdb::CoordBBox box = domain;
    box.min()[axis] = std::max(domain.min()[axis], lo - 1);
    box.max()[axis] = std::min(domain.max()[axis], hi + 2);
    if (box.min()[axis] > box.max()[axis]) return openvdb::CoordBBox();
    return box;
}

void checkPlan(const BrickPlan& plan, const CubeBox& cubes)
{
    if (plan.axis < 0 || plan.axis > 2) throw Error("brick plan: axis " + std::to_string(plan.axis));
    if (plan.count() < 1) throw Error("brick plan: no bricks");
    const auto a = std::size_t(plan.axis);
    if (!cubes.empty() && (plan.cuts.front() > cubes.lo[a] || plan.cuts.back() <= cubes.hi[a]))
        throw Error("brick plan: cuts " + std::to_string(plan.cuts.front()) + ".." +
                    std::to_string(plan.cuts.back()) + " do not cover cubes " + std::to_string(cubes.lo[a]) +
                    ".." + std::to_string(cubes.hi[a]));
    if (!std::is_sorted(plan.cuts.begin(), plan.cuts.end())) throw Error("brick plan: cuts are not in order");
}

BrickPlan evenBricks(const CubeBox& cubes, int axis, int n)
{
    if (n < 1) throw Error("brick plan: " + std::to_string(n) + " bricks");
    BrickPlan p;
    p.axis = axis;
    const auto a = std::size_t(axis);
    const long long lo = cubes.lo[a], len = cubes.empty() ? 0 : cubes.hi[a] - cubes.lo[a] + 1;
    for (int b = 0; b <= n; ++b) p.cuts.push_back(int(lo + len * b / n));
    if (cubes.empty()) p.cuts.back() = int(lo) + 1;
    return p;
}

BrickPlan balancedBricks(const CubeBox& cubes, int axis, std::span<const std::uint64_t> weights, int n,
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
    if (total == 0 || cubes.empty()) return evenBricks(cubes, axis, n);
    BrickPlan p;
    p.axis = axis;
    p.cuts.push_back(lo);
    // Candidate cuts: the places inside (lo, hi]; each brick ends
    // at the candidate whose prefix weight is nearest its share.
    std::vector<int> candidates;
    const auto floorDiv = [](int v, int d) { return v >= 0 ? v / d : -((-v + d - 1) / d); };
    for (int c = floorDiv(lo, align) * align + align / 2; c <= hi; c += align)
        if (c > lo) candidates.push_back(c);
    std::vector<std::uint64_t> prefix(weights.size() + 1, 0);
    for (std::size_t i = 0; i < weights.size(); ++i) prefix[i + 1] = prefix[i] + weights[i];
    const auto before = [&](int c) { return prefix[std::size_t(c - lo)]; };
    // Every brick takes at least one candidate while they last (no rank idles
    // where the layers allow work for it), leaving one for each brick after it.
    std::size_t next = 0;
    for (int b = 1; b < n; ++b) {
        const double want = double(total) * b / n;
        if (next >= candidates.size()) {
            p.cuts.push_back(hi + 1);  // out of places to cut: the rest stay empty
            continue;
        }
        const std::size_t avail = candidates.size() - next;
        const std::size_t end = candidates.size() - std::min(std::size_t(n - 1 - b), avail - 1);
        std::size_t best = next;
        for (std::size_t k = next + 1; k < end; ++k)
            if (std::abs(double(before(candidates[k])) - want) <
                std::abs(double(before(candidates[best])) - want))
                best = k;
        p.cuts.push_back(candidates[best]);
        next = best + 1;
    }
    p.cuts.push_back(hi + 1);
    return p;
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
        for (auto leaf = v.density().tree().cbeginLeaf(); leaf; ++leaf) {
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
        std::uint64_t across = 1;
        for (int k = 0; k < 3; ++k)
            if (k != axis) across *= std::uint64_t(b.dim()[k]);
        for (int c = std::max(b.min()[axis], own.lo[a]); c <= std::min(b.max()[axis], own.hi[a]); ++c)
            w[std::size_t(c - cubes.lo[a])] += across;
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
