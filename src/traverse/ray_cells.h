// Where a ray is, cell by cell: the voxel-level DDA both traversals share.
//
// The contract (both traversals implement exactly this, and the tests hold them
// to it bit for bit). Along an axis a with d_a != 0 the ray is in cell c during
// [enter_a(c), leave_a(c)), the planeTime()s of the cell's two faces in the
// order the ray crosses them; along an axis with d_a == 0 it is in cell
// floor(o_a) all the time (cells are half-open, like OpenVDB's), except on the
// domain's upper face o_a = hi_a + 1, which belongs to cell hi_a (the domain
// is a closed box: clip.h, restingCell). The ray's cell
// at time t, c(t), is the triple of those: piecewise constant and
// right-continuous in t. A traversal reports each transverse cube that c(t)
// takes for t in the clipped segment [tEnter, tExit), in order, with tIn the
// first such t and tOut = min(the last one's end, tExit). Consequences:
//
// - The DDA state is a pure function of the ray and the current cell: each
//   boundary time is computed from the integer cell index (planeTime), never
//   accumulated, so a 4096-cube ray ends in the right cube and a traversal that
//   skips empty space can re-enter at c(t) and agree bitwise with one that
//   stepped through it (start() is that re-entry).
// - Ties: when several axes cross a plane at the same t they all step at once.
//   The ray goes diagonally through an edge or corner and never visits the
//   zero-length cells beside it (OpenVDB's math::DDA visits them, stepping z,
//   then y, then x). Reported spans therefore have tIn < tOut.
// - Cells of zero duration can still occur when rounding gives two successive
//   planes the same time (origins ~1e17 from the box); they are stepped
//   through but never reported, so the reported sequence stays c(t)'s.
// - A reported span's times do not depend on the box the ray was clipped to,
//   as long as the box holds the cube: tIn = max(tMin, max_a enter_a(c)) and
//   tOut = min(tMax, min_a leave_a(c)) (monotonicity of planeTime). That is
//   why the flat traversal (its CubeBits box) and the hierarchical one (the
//   mask's active bounding box) agree.
// - For t in [tEnter, tExit) c(t) lies in the box, again by monotonicity, so
//   the stepping loop needs no bounds check.
// - Step bound: each step or skip moves at least one axis at least one cell,
//   monotonically, from c(tEnter) towards c(tExit); stepBound() bounds the
//   total from the clipped endpoints' positions (plus rounding slack, and never
//   more than the box's size), so exceeding it is a bug, not a long ray.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "traverse/clip.h"
#include "traverse/cube_box.h"
#include "traverse/plane_time.h"
#include "traverse/ray.h"

namespace isocut {

// The step bound of one traversal, computed only if the ray gets that far:
// most rays, started at their ray bounds, end within a few steps, below the
// least the bound can be, and never pay its floors and clamps.
class StepLimit {
  public:
    StepLimit(const class RayCells& rc, const RaySegment& seg, const CubeBox& box);
    // Whether moves steps or skips are more than the bound allows (moves > bound).
    bool exceeded(std::uint64_t moves);

  private:
    const RayCells* rc_;
    const RaySegment* seg_;
    const CubeBox* box_;
    std::uint64_t bound_;
    bool exact_ = false;
};

// The DDA's state: the current cell, the time each axis leaves it, and the
// time the ray entered this state.
struct DdaCursor {
    std::array<int, 3> cell{0, 0, 0};
    std::array<double, 3> tNext{0.0, 0.0, 0.0};
    double t = 0.0;

    double tOut() const { return std::min(tNext[0], std::min(tNext[1], tNext[2])); }
};

class RayCells {
  public:
    // Precondition: the ray is finite and clipRay found a hit in a box of
    // this domain.
    RayCells(const IndexRay& ray, const CubeBox& domain)
    {
        for (int a = 0; a < 3; ++a) {
            o_[a] = ray.origin[a];
            d_[a] = ray.dir[a];
            step_[a] = d_[a] > 0.0 ? 1 : d_[a] < 0.0 ? -1 : 0;
            up_[a] = d_[a] > 0.0 ? 1 : 0;
            if (step_[a] != 0)
                times_[a] = AxisTimes(o_[a], d_[a]);
            else
                rest_[a] = int(restingCell(o_[a], domain.hi[a]));
        }
    }

    int step(int a) const { return step_[a]; }
    double origin(int a) const { return o_[a]; }
    double dir(int a) const { return d_[a]; }

    // The time the ray crosses the plane x_a = p, and the time it leaves /
    // enters cell c along axis a. Precondition: d_a != 0.
    double time(int a, int p) const { return times_[a].at(p); }
    double leave(int a, int c) const { return times_[a].at(c + up_[a]); }
    double enter(int a, int c) const { return times_[a].at(c + 1 - up_[a]); }

    // c_a(t), and the time the ray leaves that cell along a (+inf when d_a =
    // 0, where the cell is restingCell's). Precondition: t in the segment
    // clipRay gave for this box. The position is only a guess (it is
    // rounded); the exact boundary times decide. Each boundary time is computed once: a cell's entry time is
    // its predecessor's leave time.
    int cellAt(int a, double t, const CubeBox& box, double& leaveTime) const
    {
        if (step_[a] == 0) {
            leaveTime = std::numeric_limits<double>::infinity();
            return rest_[a];
        }
        const double lo = double(box.lo[a]) - 1.0;
        const double hi = double(box.hi[a]) + 1.0;
        int c = int(std::clamp(std::floor(o_[a] + t * d_[a]), lo, hi));
        // The guards stop at the box's neighbours, should the precondition fail.
        const int last = step_[a] > 0 ? box.hi[a] + 1 : box.lo[a] - 1;
        const int first = step_[a] > 0 ? box.lo[a] - 1 : box.hi[a] + 1;
        double l = leave(a, c);
        while (c != last && l <= t) {
            c += step_[a];
            l = leave(a, c);
        }
        for (;;) {
            if (c == first) break;
            const double e = enter(a, c);  // = leave(a, c - step)
            if (!(e > t)) break;
            c -= step_[a];
            l = e;
        }
        leaveTime = l;
        return c;
    }

    // The state at time t: c(t) and its leave times (re-entry after a skip too).
    DdaCursor start(double t, const CubeBox& box) const
    {
        DdaCursor cur;
        cur.t = t;
        for (int a = 0; a < 3; ++a) cur.cell[a] = cellAt(a, t, box, cur.tNext[a]);
        return cur;
    }

    // Leaves the region of edge 2^log2 cells (aligned to its size) that holds
    // cur.cell, at the earliest of its far faces: returns that time t, and
    // when t < tExit moves cur to it (start(t, box)'s state). The hierarchical
    // traversal's skip over an empty node. Only the axes whose cell changes
    // (cur.tNext[a] <= t) move: an axis leaving through its far face goes
    // straight to the cell beyond; another walks on from its cell, one
    // boundary time per cell, across a small region, and is looked up with
    // cellAt across a large one.
    double skipRegion(DdaCursor& cur, int log2, const CubeBox& box, double tExit) const
    {
        constexpr int kWalkLog2 = 5;  // 32 cells
        const int size = 1 << log2, keep = ~(size - 1);
        std::array<int, 3> face{};
        std::array<double, 3> tf{};
        double t = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
            if (step_[a] == 0) continue;
            const int lo = cur.cell[a] & keep;
            face[a] = step_[a] > 0 ? lo + size : lo;
            tf[a] = time(a, face[a]);
            if (tf[a] < t) t = tf[a];
        }
        if (!(t < tExit)) return t;
        for (int a = 0; a < 3; ++a) {
            if (!(cur.tNext[a] <= t)) continue;
            int c;
            if (tf[a] == t) {
                c = step_[a] > 0 ? face[a] : face[a] - 1;
            } else if (log2 > kWalkLog2) {
                cur.cell[a] = cellAt(a, t, box, cur.tNext[a]);
                continue;
            } else {
                c = cur.cell[a] + step_[a];
            }
            // Successive planes can round to the same time far from the origin.
            const int last = step_[a] > 0 ? box.hi[a] + 1 : box.lo[a] - 1;
            double l = leave(a, c);
            while (l <= t && c != last) {
                c += step_[a];
                l = leave(a, c);
            }
            cur.cell[a] = c;
            cur.tNext[a] = l;
        }
        cur.t = t;
        return t;
    }

    // Leaves the current state at tOut = cur.tOut(): every axis leaving at
    // tOut steps (ties step together).
    void advance(DdaCursor& cur, double tOut) const
    {
        for (int a = 0; a < 3; ++a) {
            if (cur.tNext[a] == tOut) {
                cur.cell[a] += step_[a];
                cur.tNext[a] = leave(a, cur.cell[a]);
            }
        }
        cur.t = tOut;
    }

    // An upper bound on the steps (and skips) a traversal of seg takes.
    std::uint64_t stepBound(const RaySegment& seg, const CubeBox& box) const
    {
        std::uint64_t bound = 3;
        for (int a = 0; a < 3; ++a) {
            if (step_[a] == 0) continue;
            const double lo = double(box.lo[a]);
            const double hi = double(box.hi[a]) + 1.0;
            const double pe = std::clamp(o_[a] + seg.tEnter * d_[a], lo, hi);
            const double px = std::clamp(o_[a] + seg.tExit * d_[a], lo, hi);
            const double slack = 2.0 + 4e-16 * (std::fabs(o_[a]) + std::fabs(pe) + std::fabs(px));
            const double cells = std::fabs(std::floor(px) - std::floor(pe)) + slack;
            bound += std::uint64_t(std::min(cells, hi - lo));
        }
        return bound;
    }

    // A lower bound of stepBound(seg, box) for any seg, from the axes alone:
    // each moving axis adds at least min(2, its cells) (the slack).
    std::uint64_t leastStepBound(const CubeBox& box) const
    {
        std::uint64_t bound = 3;
        for (int a = 0; a < 3; ++a)
            if (step_[a] != 0) bound += std::uint64_t(std::min(2, box.hi[a] + 1 - box.lo[a]));
        return bound;
    }

  private:
    std::array<double, 3> o_{}, d_{};
    std::array<int, 3> step_{}, up_{}, rest_{};
    std::array<AxisTimes, 3> times_{};
};

inline StepLimit::StepLimit(const RayCells& rc, const RaySegment& seg, const CubeBox& box)
    : rc_(&rc), seg_(&seg), box_(&box), bound_(rc.leastStepBound(box))
{
}

inline bool StepLimit::exceeded(std::uint64_t moves)
{
    if (moves <= bound_) return false;
    if (exact_) return true;
    bound_ = rc_->stepBound(*seg_, *box_);
    exact_ = true;
    return moves > bound_;
}

}  // namespace isocut
