// The flat traversal for a packet of rays at once, slab by slab: a coherent
// grid traversal (Wald et al. 2006) over the dense bit volume of transverse
// cubes. The packet's rays (a few neighbouring pixels) sweep the
// box one slab of cubes at a time along an axis they all move along in the
// same sense; in each slab the rectangle of cubes any of them can pass
// through is tested once for transverse bits, and each transverse cube there
// is given to the rays that pass through it with their spans. A slab's
// spans are computed for every ray of a vector at once (packet_sweep.cpp,
// Highway, its target chosen at run time).
//
// Why: one ray at a time, each ray pays its own set-up (its start cell, three
// exact boundary searches), every step's compares and branches, and every
// cube's corners; neighbouring rays walk nearly the same cubes. Here the
// bit tests and a cube's corners are shared by the packet, and no ray steps.
//
// Bit for bit the single ray's spans (ray_cells.h's contract). A ray is in
// cube c during the intersection of [enter_a(c), leave_a(c)) over the axes
// and its clipped segment [tEnter, tExit), so its span in c is computed
// directly, from the cube's integer faces with AxisTimes::at's expression:
//   tIn  = max_a enter_a(c) where that is later than tEnter, else tEnter
//          (the DDA's state time: the step's time, or the segment's start),
//   tOut = min(leave_0, min(leave_1, leave_2)) as std::min takes it,
//   tEnd = tOut < tExit ? tOut : tExit (FlatDda's),
// and the ray visits c, over [tIn, tEnd), when tIn < tEnd. The slabs and rectangles only choose
// which cubes to compute; they are widened by a margin far above the rounding
// of the positions they come from, so no visited cube is missed. A ray's
// cubes come slab by slab in its order (its coordinate along the sweep axis
// moves monotonically), and within a slab in order of tIn.
//
// A ray that does not move along an axis rests in one cell there
// (clip.h's restingCell), as in the single-ray DDA. Rays the sweep cannot
// take — a non-finite origin or direction, a reciprocal that overflows
// (AxisTimes divides there), an origin beyond kFarthest — are returned to the
// caller for the single-ray traversal, and so is a packet whose rays share no
// axis they all move along in the same sense. Light header (no openvdb.h beyond
// Vec3), like flat_dda.h.
#pragma once

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "transverse/cube_bits.h"
#include "traverse/clip.h"
#include "traverse/cube_box.h"
#include "traverse/cube_span.h"
#include "traverse/plane_time.h"
#include "traverse/ray.h"

namespace isocut {

// One ray's visit of one cube in a slab.
struct LaneSpan {
    int lane = 0;
    CubeSpan span;
};

// The packet's rays as lanes, structure of arrays (packet_sweep.cpp's
// kernel reads them a vector at a time). Per axis: origin, direction, its
// reciprocal (0 where the ray rests), 1 where the direction is positive, the
// resting cell where it is zero and 1 where it moves; per lane the clipped
// segment and the margin of its rounded positions.
struct PacketLanes {
    static constexpr int kMax = 16;
    alignas(64) double o[3][kMax], d[3][kMax], inv[3][kMax], up[3][kMax], rest[3][kMax], moves[3][kMax];
    alignas(64) double tEnter[kMax], tExit[kMax], eps[kMax];
};

// floor(x) clamped to [lo - 1, hi + 1], by truncation: std::floor is a
// library call on baseline x86-64. The slabs' and rectangles' cells.
inline int floorWithin(double x, int lo, int hi)
{
    x = std::clamp(x, double(lo) - 1.0, double(hi) + 1.0);
    const int i = int(x);
    return double(i) > x ? i - 1 : i;
}

// One slab's visits (packet_sweep.cpp): for the lanes of active, every
// transverse cube of slab s along axis m they pass through, with its span,
// appended to out cube by cube. cubesTested counts the bits it read.
void sweepSlab(const PacketLanes& lanes, std::uint32_t active, int m, int s, const CubeBits& bits,
               const CubeBox& box, std::vector<LaneSpan>& out, std::uint64_t& cubesTested);

class PacketSweep {
  public:
    static constexpr int kMaxLanes = PacketLanes::kMax;
    // Rays reaching farther from the index origin than this (in cubes) are
    // rejected.
    static constexpr double kFarthest = 1e12;
    using LaneMask = std::uint32_t;

    // bits over domain (or part of it): the flat traversal's (flat_dda.h).
    PacketSweep(const CubeBits& bits, const CubeBox& box, const CubeBox& domain)
        : bits_(&bits), box_(box), domain_(domain)
    {
    }

    // Sweeps rays[0 .. n) (n <= kMaxLanes), ray i within [tMin[i], tMax[i]).
    // For each slab holding visits, calls onSlab(spans, count), the slab's
    // visits grouped by cube (every lane's visits of one cube together),
    // which returns the lanes that need no more cubes (a first-hit ray that
    // hit). Returns the lanes it did not take (see above): trace those one
    // at a time.
    template <class OnSlab>
    LaneMask sweep(const IndexRay* rays, const double* tMin, const double* tMax, int n, OnSlab&& onSlab);

    // Since construction: the cubes whose bits were tested (once a packet,
    // not once a ray) and the visits handed over.
    std::uint64_t cubesTested() const { return tested_; }
    std::uint64_t cubesVisited() const { return visited_; }

  private:
    const CubeBits* bits_;
    CubeBox box_, domain_;
    // Zeroed once: the kernel loads whole vectors and masks the lanes that
    // are not swept, which then hold finite values from an earlier packet.
    PacketLanes lanes_{};
    std::vector<LaneSpan> spans_;  // one slab's, reused
    std::uint64_t tested_ = 0, visited_ = 0;
};

template <class OnSlab>
PacketSweep::LaneMask PacketSweep::sweep(const IndexRay* rays, const double* tMin, const double* tMax, int n,
                                         OnSlab&& onSlab)
{
    LaneMask rejected = 0, active = 0;
    int sign[3] = {0, 0, 0};
    bool mixed[3] = {false, false, false}, seen = false;
    PacketLanes& L = lanes_;
    for (int i = 0; i < n; ++i) {
        const IndexRay& r = rays[i];
        bool ok = true;
        for (int a = 0; a < 3; ++a) {
            const double d = r.dir[a];
            const bool moves = d != 0.0;
            L.o[a][i] = r.origin[a];
            L.d[a][i] = d;
            L.up[a][i] = d > 0.0 ? 1.0 : 0.0;
            L.moves[a][i] = moves ? 1.0 : 0.0;
            L.inv[a][i] = moves ? 1.0 / d : 0.0;
            L.rest[a][i] = 0.0;
            if (!std::isfinite(d) || !std::isfinite(r.origin[a]) ||
                (moves && !(std::fabs(L.inv[a][i]) <= std::numeric_limits<double>::max())))
                ok = false;
        }
        if (!ok) {
            rejected |= LaneMask(1) << i;
            continue;
        }
        const RaySegment seg = clipRay(r, box_, domain_, tMin[i], tMax[i]);
        L.tEnter[i] = seg.tEnter;
        L.tExit[i] = seg.tExit;
        if (!seg.hit()) continue;  // nothing to visit: done
        double reach = 0.0;
        for (int a = 0; a < 3; ++a)
            reach = std::max(reach, std::fabs(r.origin[a]) + std::max(std::fabs(seg.tEnter * r.dir[a]),
                                                                      std::fabs(seg.tExit * r.dir[a])));
        // Beyond this the positions' rounding nears the slabs' margin.
        if (!(reach < kFarthest)) {
            rejected |= LaneMask(1) << i;
            continue;
        }
        L.eps[i] = 1e-6 + 1e-12 * reach;
        for (int a = 0; a < 3; ++a) {
            // An axis the ray does not move along: the cell it rests in
            // (clip.h; clipRay has checked it lies in the box).
            if (r.dir[a] == 0.0) L.rest[a][i] = restingCell(r.origin[a], domain_.hi[a]);
            const int s = r.dir[a] > 0.0 ? 1 : r.dir[a] < 0.0 ? -1 : 0;
            if (!seen) sign[a] = s;
            if (sign[a] != s) mixed[a] = true;
        }
        seen = true;
        active |= LaneMask(1) << i;
    }
    if (!active) return rejected;

    // The sweep axis: one every active ray moves along in the same sense,
    // the one they move along fastest (fewest slabs).
    int m = -1;
    double best = -1.0;
    for (int a = 0; a < 3; ++a) {
        if (mixed[a] || sign[a] == 0) continue;
        double least = std::numeric_limits<double>::infinity();
        for (int i = 0; i < n; ++i)
            if ((active >> i) & 1u) least = std::min(least, std::fabs(L.d[a][i]));
        if (least > best) {
            best = least;
            m = a;
        }
    }
    if (m < 0) return rejected | active;
    const int step = sign[m];

    // The slabs to sweep: from the first any ray starts in to the last any
    // ends in, one slab wider each way than the rounded positions say.
    int first = step > 0 ? box_.hi[m] : box_.lo[m], last = step > 0 ? box_.lo[m] : box_.hi[m];
    for (int i = 0; i < n; ++i) {
        if (!((active >> i) & 1u)) continue;
        const int a = floorWithin(L.o[m][i] + L.tEnter[i] * L.d[m][i], box_.lo[m], box_.hi[m]);
        const int b = floorWithin(L.o[m][i] + L.tExit[i] * L.d[m][i], box_.lo[m], box_.hi[m]);
        const int lo = std::clamp(std::min(a, b) - 1, box_.lo[m], box_.hi[m]);
        const int hi = std::clamp(std::max(a, b) + 1, box_.lo[m], box_.hi[m]);
        if (step > 0) {
            first = std::min(first, lo);
            last = std::max(last, hi);
        } else {
            first = std::max(first, hi);
            last = std::min(last, lo);
        }
    }

    for (int s = first;; s += step) {
        spans_.clear();
        sweepSlab(L, active, m, s, *bits_, box_, spans_, tested_);
        visited_ += spans_.size();
        if (!spans_.empty()) active &= ~onSlab(spans_.data(), int(spans_.size()));
        if (!active || s == last) break;
    }
    return rejected;
}

}  // namespace isocut
