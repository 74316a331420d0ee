// Hierarchical traversal over the transverse MaskGrid's tree: empty space is
// skipped a whole node at a time (an absent root entry or inactive root tile:
// 4096^3; an inactive tile of a 4096^3 internal node: 128^3; of a 128^3 node:
// 8^3, or the aligned 16^3 or 32^3 block of such tiles around it when the
// node's masks say the whole block is empty), and inside a leaf, or an active
// tile (every cube transverse), the voxel-level DDA of ray_cells.h steps cube
// by cube. It reports exactly the spans FlatDda reports, bit for bit.
//
// Why not OpenVDB's math::VolumeHDDA / tools::VolumeRayIntersector: they step
// with math::DDA, which accumulates tNext += tDelta (the times drift from the
// exact boundary times over long rays), breaks ties by stepping the highest
// axis first and visits zero-length edge cells, and whose node-level times come
// from a different formula than the voxel level's, so their spans cannot be
// made to agree bitwise with the flat DDA. They also need a finite ray clipped
// by math::Ray (which drops segments shorter than 1e-5) and can loop on a
// semi-infinite ray against an empty grid (OpenVDB #1710). Here the skipping
// is a few lines over the tree's node levels: the cell's 128^3 node comes from
// a ValueAccessor (its child and value masks answer leaf, active tile or empty
// tile; above that level getValueDepth and isValueOn), the time the ray leaves
// an empty region comes from plane_time.h, and the DDA re-enters at c(t)
// through RayCells::skipRegion, the same state the flat DDA is in at that time.
//
// Expensive header (openvdb.h): include it from .cpp files only. An object
// holds a ValueAccessor and so is per thread: build one per grid and copy it
// for each thread (copying is cheap, nothing of the tree is copied). The grid
// must outlive it and not change while it is used.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include <openvdb/openvdb.h>
#include <openvdb/tree/ValueAccessor.h>

#include "traverse/clip.h"
#include "traverse/cube_box.h"
#include "traverse/cube_span.h"
#include "traverse/ray.h"
#include "traverse/ray_cells.h"
#include "traverse/traversal_counters.h"

namespace isocut {

class HierarchicalDda {
  public:
    using TreeT = openvdb::MaskTree;
    using LeafT = TreeT::LeafNodeType;

    // Active cubes of mask are the transverse cubes (cube coordinate = voxel
    // coordinate). Works with leaves and active tiles at any level. domain is
    // the box of cubes the mask was classified over (the flat traversal's
    // CubeBits box): its upper faces are closed (clip.h), whatever the mask's
    // active box, so both traversals agree on rays lying in them.
    HierarchicalDda(const openvdb::MaskGrid& mask, const CubeBox& domain);

    // The active bounding box within the domain: rays are clipped to it, so a
    // ray that misses every transverse cube's neighbourhood costs one clip,
    // and no cube outside the domain is reported even where a mask (one read
    // from a file) has some.
    CubeBox box() const { return box_; }

    // Same contract as FlatDda::traverse.
    template <CubeVisitor V>
    TraversalCounters traverse(const IndexRay& ray, V&& visit, double tMin = 0.0,
                               double tMax = std::numeric_limits<double>::infinity());

  private:
    using RootT = TreeT::RootNodeType;
    using UpperT = RootT::ChildNodeType;   // 4096^3
    using LowerT = UpperT::ChildNodeType;  // 128^3
    // log2 of the edge of the region a value at getValueDepth() d stands for.
    static int regionLog2(int depth)
    {
        return depth == 2   ? int(LeafT::TOTAL)    // tile in a 128^3 node: 8^3
               : depth == 1 ? int(LowerT::TOTAL)   // tile in a 4096^3 node: 128^3
                            : int(UpperT::TOTAL);  // root tile or no root entry: 4096^3
    }

    // An empty 8^3 tile of a 128^3 node often lies in a larger empty block:
    // the edge (log2, in cubes) of the largest aligned block of 2x2x2 or 4x4x4
    // tiles around tile i that holds neither a leaf nor an active tile, read
    // from the node's masks (a few words), so a ray crosses empty space in
    // fewer, longer skips. The node's bit layout is x, y, z (4 bits each, z
    // lowest): a 64-bit word holds 4 y-rows of 16 z-bits.
    static int emptyBlockLog2(const LowerT& lower, openvdb::Index i)
    {
        const auto& child = lower.getChildMask();
        const auto& value = lower.getValueMask();
        const auto empty = [&](int k) {  // block of 2^k tiles per axis, k = 1, 2
            const int n = 1 << k;
            const openvdb::Index tx = (i >> 8) & ~openvdb::Index(n - 1);
            const openvdb::Index ty = ((i >> 4) & 15) & ~openvdb::Index(n - 1);
            const openvdb::Index tz = (i & 15) & ~openvdb::Index(n - 1);
            std::uint64_t rows = 0;
            for (int y = 0; y < n; ++y) rows |= ((std::uint64_t(1) << n) - 1) << (((ty + y) & 3) * 16 + tz);
            for (int x = 0; x < n; ++x) {
                const openvdb::Index w = ((tx + x) << 2) | (ty >> 2);
                if ((child.template getWord<std::uint64_t>(w) | value.template getWord<std::uint64_t>(w)) &
                    rows)
                    return false;
            }
            return true;
        };
        if (empty(2)) return int(LeafT::TOTAL) + 2;
        if (empty(1)) return int(LeafT::TOTAL) + 1;
        return int(LeafT::TOTAL);
    }

    const TreeT* tree_;
    openvdb::tree::ValueAccessor<const TreeT> acc_;
    CubeBox box_, domain_;
};

template <CubeVisitor V>
TraversalCounters HierarchicalDda::traverse(const IndexRay& ray, V&& visit, double tMin, double tMax)
{
    TraversalCounters n;
    const RaySegment seg = clipRay(ray, box_, domain_, tMin, tMax);
    if (!seg.hit()) return n;
    const RayCells rc(ray, domain_);
    DdaCursor cur = rc.start(seg.tEnter, box_);
    StepLimit limit(rc, seg, box_);
    std::uint64_t moves = 0;  // steps and skips: each moves an axis >= 1 cell

    for (;;) {
        const openvdb::Coord ijk(cur.cell[0], cur.cell[1], cur.cell[2]);
        // One accessor query per region in the common case: the 128^3 node
        // (cached) answers leaf, active tile or empty tile from its masks.
        const LeafT* leaf = nullptr;  // else a tile: active (all transverse) or empty
        int log2 = int(LeafT::TOTAL);
        bool active = true;
        if (const LowerT* lower = acc_.template probeConstNode<LowerT>(ijk)) {
            const openvdb::Index i = LowerT::coordToOffset(ijk);
            if (lower->isChildMaskOn(i))
                leaf = lower->probeConstLeaf(ijk);
            else if (!(active = lower->isValueMaskOn(i)))
                log2 = emptyBlockLog2(*lower, i);
        } else {
            log2 = regionLog2(acc_.getValueDepth(ijk));
            active = acc_.isValueOn(ijk);
        }
        if (!active) {
            // Empty region: leave it at the earliest of its far faces.
            ++n.nodesSkipped;
            if (limit.exceeded(++moves)) {
                ++n.overruns;
                return n;
            }
            if (!(rc.skipRegion(cur, log2, box_, seg.tExit) < seg.tExit)) return n;
            continue;
        }
        // A leaf, or an active tile (every cube in it is transverse): step
        // cube by cube until the ray leaves this region.
        const int keep = ~((1 << log2) - 1);
        const std::array<int, 3> region{cur.cell[0] & keep, cur.cell[1] & keep, cur.cell[2] & keep};
        for (;;) {
            const double tOut = cur.tOut();
            const double tEnd = tOut < seg.tExit ? tOut : seg.tExit;
            ++n.cubesStepped;
            if (cur.t < tEnd && (!leaf || leaf->getValueMask().isOn(LeafT::coordToOffset(
                                              openvdb::Coord(cur.cell[0], cur.cell[1], cur.cell[2]))))) {
                ++n.cubesVisited;
                if (!visit(CubeSpan{cur.cell, cur.t, tEnd})) return n;
            }
            if (tOut >= seg.tExit) return n;
            if (limit.exceeded(++moves)) {
                ++n.overruns;
                return n;
            }
            rc.advance(cur, tOut);
            if (((cur.cell[0] ^ region[0]) | (cur.cell[1] ^ region[1]) | (cur.cell[2] ^ region[2])) & keep)
                break;
        }
    }
}

}  // namespace isocut
