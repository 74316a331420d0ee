// The paper's traversal: Amanatides–Woo 3D DDA over the dense bit volume of
// transverse cubes (CubeBits), one bit test per cube the ray steps through.
// Cheap to set up, no tree; its cost grows with the number of cubes along the
// ray, transverse or not. The hierarchical traversal (hierarchical_dda.h)
// reports exactly the same spans; ray_cells.h is the contract both follow.
//
// The CubeBits' box need only hold the transverse cubes (a volume's are its
// union mask's active box, a brick's its own part of the domain): rays are
// clipped to it, and the domain, the box of cubes the masks were classified
// over, decides which faces are closed (clip.h: rays lying in the domain's
// upper faces see its last cubes), so a smaller box reports the spans the
// domain's whole box would (ray_cells.h) while its bits cost only its size.
//
// Light header (no openvdb.h). Holds a pointer to the CubeBits, which must
// outlive it; const and shareable between threads.
#pragma once

#include <cassert>
#include <cstdint>
#include <limits>

#include "transverse/cube_bits.h"
#include "traverse/clip.h"
#include "traverse/cube_box.h"
#include "traverse/cube_span.h"
#include "traverse/ray.h"
#include "traverse/ray_cells.h"
#include "traverse/traversal_counters.h"

namespace isocut {

class FlatDda {
  public:
    // bits over the whole domain: their box is the domain.
    explicit FlatDda(const CubeBits& bits) : FlatDda(bits, boxOf(bits)) {}
    // bits over part of domain (every transverse cube inside the bits' box).
    FlatDda(const CubeBits& bits, const CubeBox& domain) : bits_(&bits), box_(boxOf(bits)), domain_(domain) {}

    CubeBox box() const { return box_; }
    CubeBox domain() const { return domain_; }
    const CubeBits& bits() const { return *bits_; }

    // Calls visit(CubeSpan) for each transverse cube along ray within
    // [tMin, tMax), in ray order, until visit returns false.
    template <CubeVisitor V>
    TraversalCounters traverse(const IndexRay& ray, V&& visit, double tMin = 0.0,
                               double tMax = std::numeric_limits<double>::infinity()) const;

  private:
    static CubeBox boxOf(const CubeBits& bits)
    {
        const auto o = bits.origin();
        const auto n = bits.dims();
        return CubeBox{o, {o[0] + n[0] - 1, o[1] + n[1] - 1, o[2] + n[2] - 1}};
    }

    const CubeBits* bits_;
    CubeBox box_, domain_;
};

template <CubeVisitor V>
TraversalCounters FlatDda::traverse(const IndexRay& ray, V&& visit, double tMin, double tMax) const
{
    TraversalCounters n;
    const RaySegment seg = clipRay(ray, box_, domain_, tMin, tMax);
    if (!seg.hit()) return n;
    const RayCells rc(ray, domain_);
    DdaCursor cur = rc.start(seg.tEnter, box_);
    StepLimit limit(rc, seg, box_);

    // The bit index follows the cell incrementally (unsigned wrap-around makes
    // the negative strides work).
    const auto dims = bits_->dims();
    const std::uint64_t stride[3] = {
        std::uint64_t(std::int64_t(rc.step(0))),
        std::uint64_t(std::int64_t(rc.step(1)) * dims[0]),
        std::uint64_t(std::int64_t(rc.step(2)) * dims[0] * dims[1]),
    };
    const std::uint64_t* words = bits_->words().data();
    std::uint64_t bit = bits_->bitIndex(cur.cell[0], cur.cell[1], cur.cell[2]);

    // The axes step by branches: a branch-free version (three selects and
    // three boundary times per step) measured twice as slow on CThead.
    for (std::uint64_t steps = 0;; ++steps) {
        assert(box_.contains(cur.cell));
        const double tOut = cur.tOut();
        const double tEnd = tOut < seg.tExit ? tOut : seg.tExit;
        ++n.cubesStepped;
        if (cur.t < tEnd && ((words[bit >> 6] >> (bit & 63)) & 1u)) {
            ++n.cubesVisited;
            if (!visit(CubeSpan{cur.cell, cur.t, tEnd})) return n;
        }
        if (tOut >= seg.tExit) return n;
        if (limit.exceeded(steps + 1)) {
            ++n.overruns;
            return n;
        }
        for (int a = 0; a < 3; ++a) {
            if (cur.tNext[a] == tOut) {
                cur.cell[a] += rc.step(a);
                cur.tNext[a] = rc.leave(a, cur.cell[a]);
                bit += stride[a];
            }
        }
        cur.t = tOut;
    }
}

}  // namespace isocut
