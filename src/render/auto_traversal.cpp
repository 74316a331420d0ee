#include "render/auto_traversal.h"

#include "render/render_volume.h"
#include "traverse/flat_dda.h"
#include "traverse/hierarchical_dda.h"

#include <algorithm>
#include <array>
#include <optional>
#include <vector>

namespace isocut {

namespace {

// Probe rays for the `auto` traversal: 3 directions x 6 x 6 rays, each
// slanted off one axis, from outside the domain across it. View-independent,
// and cheap (about a hundred rays, no hit finding: ~0.1-0.2 ms).
std::vector<IndexRay> probeRays(const CubeBox& box)
{
    const auto o = box.lo;
    const std::array<int, 3> n{box.hi[0] - box.lo[0] + 1, box.hi[1] - box.lo[1] + 1,
                               box.hi[2] - box.lo[2] + 1};
    std::vector<IndexRay> rays;
    for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j) {
                IndexRay r;
                r.origin[a] = o[a] - 0.5;
                r.origin[b] = o[b] + n[b] * (i + 0.5) / 6.0;
                r.origin[c] = o[c] + n[c] * (j + 0.5) / 6.0;
                r.dir[a] = 1.0;
                r.dir[b] = (i < 3 ? 0.25 : -0.25) * n[b] / std::max(1, n[a]);
                r.dir[c] = (j < 3 ? 0.2 : -0.2) * n[c] / std::max(1, n[a]);
                rays.push_back(r);
            }
    }
    return rays;
}

// Where a camera ray that meets `cube` first starts walking: its depth bounds
// begin at the nearest occupied box over its pixel, which for the view a
// leaf splits at is the active box of one of the leaf's octants
// (ray_bounds.h). The octant holding the cube stands for it; an active tile
// (no leaf) for its whole leaf-sized region.
CubeBox startBox(const RenderVolume& volume, const std::array<int, 3>& cube)
{
    const openvdb::Coord c(cube[0], cube[1], cube[2]);
    constexpr int kDim = int(openvdb::MaskTree::LeafNodeType::DIM);
    const std::array<int, 3> lo{cube[0] & ~(kDim - 1), cube[1] & ~(kDim - 1), cube[2] & ~(kDim - 1)};
    const auto* leaf = volume.unionMask().tree().probeConstLeaf(c);
    if (!leaf) return CubeBox{lo, {lo[0] + kDim - 1, lo[1] + kDim - 1, lo[2] + kDim - 1}};
    const int o = ((cube[0] >> 2) & 1) | ((cube[1] >> 2) & 1) << 1 | ((cube[2] >> 2) & 1) << 2;
    return LeafOctants::fromLeaf(*leaf).box(o, lo);
}

}  // namespace

TraversalChoice chooseTraversal(const RenderVolume& volume)
{
    // Chosen from what isocut-bench measured (BENCHMARKS.md, "traversal"):
    // per ray, a frame costs about 20 flat-DDA steps of fixed work (ray set-up,
    // clipping, shading), plus 1 per flat step; the hierarchical DDA costs
    // 1.15 per step (its leaf lookups) and 10 per empty node it skips (the
    // node query and the DDA restart). Camera rays start where their depth
    // bounds say the first occupied box can begin (render/ray_bounds.h), so
    // the empty space in front of the surface costs neither traversal: each
    // probe ray is counted from the entry of the box its bounds would start
    // at (startBox), up to its first transverse cube for images and up to
    // the exit of its last for every-hit casts, whose rays cross the empty
    // space between surfaces too. (Counted from the whole leaf's entry, as
    // before the bounds split leaves into octants, the flat DDA was charged
    // for steps camera rays never take, and hydrogen's images went to the
    // slower traversal.) The counts come from probe rays through the mask, so
    // the rule sees the mask's layout rather than a proxy such as its
    // occupancy. The flat traversal needs a dense bit volume over the
    // surfaces' whole box (flatBox): worth weighing only while it stays small
    // beside the data (half the grid's memory, and within its budget), or
    // memory would follow the box.
    const std::size_t bits = volume.flatBitsBytes();
    if (volume.cubeBox().empty() || bits > volume.flatBitsBudget() ||
        bits > std::size_t(volume.density().memUsage()) / 2)
        return {TraversalKind::Hierarchical, TraversalKind::Hierarchical, false};
    const FlatDda flat = volume.flatTraversal();
    HierarchicalDda hdda(volume.hierarchical());
    TraversalCounters f1, h1, fAll, hAll;
    const auto first = [](const CubeSpan&) { return false; };
    const auto every = [](const CubeSpan&) { return true; };
    const std::vector<IndexRay> probes = probeRays(volume.cubeBox());
    for (const IndexRay& r : probes) {
        std::optional<CubeSpan> found, last;
        hdda.traverse(r, [&](const CubeSpan& s) {
            if (!found) found = s;
            last = s;
            return true;
        });
        if (!found) continue;  // culled before tracing: fixed cost only
        const double start =
            std::min(clipRay(r, startBox(volume, found->cube), volume.cubeBox()).tEnter, found->tIn);
        f1 += flat.traverse(r, first, start);
        h1 += hdda.traverse(r, first, start);
        fAll += flat.traverse(r, every, start, last->tOut);
        hAll += hdda.traverse(r, every, start, last->tOut);
    }
    const double rays = double(probes.size());
    const auto choose = [&](const TraversalCounters& f, const TraversalCounters& h) {
        const double flatCost = 20.0 * rays + double(f.cubesStepped);
        const double hddaCost = 20.0 * rays + 1.15 * double(h.cubesStepped) + 10.0 * double(h.nodesSkipped);
        return hddaCost < flatCost ? TraversalKind::Hierarchical : TraversalKind::Flat;
    };
    return {choose(f1, h1), choose(fAll, hAll), true};
}

}  // namespace isocut
