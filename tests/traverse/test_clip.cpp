// Ray–box clipping (clip.h) and the cell-at-time contract (ray_cells.h):
// zero and tiny direction components, origins on slab planes, edge and corner
// touches, rays starting inside, and agreement with a long-double slab test.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "traverse/clip.h"
#include "traverse/ray_cells.h"
#include "traverse_testing.h"

namespace isocut {
namespace {

using namespace traverse_testing;
using openvdb::math::Vec3d;

const CubeBox kBox{{-3, 2, 5}, {6, 9, 5}};  // the region [-3,7] x [2,10] x [5,6]

TEST(Clip, ZeroComponentsDecidedWithoutDividing)
{
    for (const double zero : {0.0, -0.0}) {
        // Inside the z slab, moving along x.
        RaySegment s = clipRay(IndexRay{{-10.0, 4.5, 5.5}, {1.0, zero, zero}}, kBox);
        ASSERT_TRUE(s.hit());
        EXPECT_EQ(s.tEnter, 7.0);
        EXPECT_EQ(s.tExit, 17.0);
        // On the lower face plane: inside (cells are half-open, [5, 6) holds 5).
        s = clipRay(IndexRay{{-10.0, 4.5, 5.0}, {1.0, zero, zero}}, kBox);
        EXPECT_TRUE(s.hit());
        EXPECT_FALSE(std::isnan(s.tEnter) || std::isnan(s.tExit));
        // On the upper face plane of the domain: inside (the domain is a closed
        // box), in the last cells.
        s = clipRay(IndexRay{{-10.0, 4.5, 6.0}, {1.0, zero, zero}}, kBox);
        EXPECT_TRUE(s.hit());
        s = clipRay(IndexRay{{-10.0, 10.0, 6.0}, {1.0, zero, zero}}, kBox);  // along an upper edge line
        EXPECT_TRUE(s.hit());
        // On the upper face of a box inside a larger domain: outside, so no
        // box size changes a traversal.
        const CubeBox domain{{-3, 2, 5}, {6, 9, 8}};
        s = clipRay(IndexRay{{-10.0, 4.5, 6.0}, {1.0, zero, zero}}, kBox, domain);
        EXPECT_FALSE(s.hit());
        s = clipRay(IndexRay{{-10.0, 2.0, 6.0}, {1.0, zero, zero}}, kBox, domain);
        EXPECT_FALSE(s.hit());
        // Outside the slab.
        EXPECT_FALSE(clipRay(IndexRay{{-10.0, 4.5, 4.999}, {1.0, zero, zero}}, kBox).hit());
    }
    EXPECT_FALSE(clipRay(IndexRay{{0.5, 4.5, 5.5}, {0.0, -0.0, 0.0}}, kBox).hit()) << "zero direction";
}

TEST(Clip, OriginOnSlabPlanesAndTinyComponents)
{
    const double denorm = std::numeric_limits<double>::denorm_min();
    for (const double tiny : {1e-30, -1e-30, 1e-12, -1e-12, denorm, -denorm, 1e-310}) {
        // Origin exactly on the x = -3 plane, tiny x component: no 0 * inf.
        const RaySegment s = clipRay(IndexRay{{-3.0, 4.5, 5.5}, {tiny, 1.0, 0.0}}, kBox);
        SCOPED_TRACE(tiny);
        if (tiny > 0) {
            ASSERT_TRUE(s.hit());
            EXPECT_EQ(s.tEnter, 0.0);
            EXPECT_EQ(s.tExit, 5.5);
        } else {
            EXPECT_FALSE(s.hit()) << "moving out of the box through the plane it starts on";
        }
        // Along x only, tiny: times beyond the double range are clamped, finite.
        const RaySegment t = clipRay(IndexRay{{0.5, 4.5, 5.5}, {tiny, 0.0, 0.0}}, kBox);
        ASSERT_TRUE(t.hit());
        EXPECT_TRUE(std::isfinite(t.tEnter) && std::isfinite(t.tExit));
        EXPECT_EQ(t.tEnter, 0.0);
    }
}

TEST(Clip, StartInsideClampsToTMinAndTMaxLimits)
{
    const IndexRay ray{{0.25, 3.0, 5.5}, {2.0, 1.0, 0.0}};
    RaySegment s = clipRay(ray, kBox, 0.5);
    ASSERT_TRUE(s.hit());
    EXPECT_EQ(s.tEnter, 0.5);
    EXPECT_EQ(s.tExit, planeTime(7, 0.25, 2.0));
    s = clipRay(ray, kBox, -100.0);
    EXPECT_EQ(s.tEnter, planeTime(2, 3.0, 1.0)) << "entering through y = 2, after x = -3";
    s = clipRay(ray, kBox, 0.0, 1.0);
    EXPECT_EQ(s.tExit, 1.0);
    EXPECT_FALSE(clipRay(ray, kBox, 3.0, 2.0).hit());
    EXPECT_FALSE(clipRay(ray, kBox, 10.0).hit()) << "starting beyond the exit";
}

TEST(Clip, EdgeAndCornerTouchesMiss)
{
    // Touches the region [-3,7]x[2,10] only at the corner (7, 10).
    EXPECT_FALSE(clipRay(IndexRay{{2.0, 15.0, 5.5}, {1.0, -1.0, 0.0}}, kBox).hit());
    EXPECT_FALSE(clipRay(IndexRay{{-8.0, 7.0, 5.5}, {1.0, -1.0, 0.0}}, kBox).hit());
    // 3D corner (7, 10, 6).
    EXPECT_FALSE(clipRay(IndexRay{{2.0, 15.0, 11.0}, {1.0, -1.0, -1.0}}, kBox).hit());
    // Enters at the corner (-3, 2, 5) and crosses: hits, from t = 0.
    const RaySegment s = clipRay(IndexRay{{-3.0, 2.0, 5.0}, {1.0, 1.0, 1.0}}, kBox);
    ASSERT_TRUE(s.hit());
    EXPECT_EQ(s.tEnter, 0.0);
    EXPECT_EQ(s.tExit, 1.0);
}

TEST(Clip, NonFiniteRaysMiss)
{
    const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
    EXPECT_FALSE(clipRay(IndexRay{{nan, 4.5, 5.5}, {1.0, 0.0, 0.0}}, kBox).hit());
    EXPECT_FALSE(clipRay(IndexRay{{0.0, 4.5, 5.5}, {1.0, nan, 0.0}}, kBox).hit());
    EXPECT_FALSE(clipRay(IndexRay{{-inf, 4.5, 5.5}, {1.0, 0.0, 0.0}}, kBox).hit());
    EXPECT_FALSE(clipRay(IndexRay{{0.0, 4.5, 5.5}, {inf, 0.0, 0.0}}, kBox).hit());
    EXPECT_FALSE(clipRay(IndexRay{{0.0, 4.5, 5.5}, {1.0, 0.0, 0.0}}, CubeBox{}).hit()) << "empty box";
}

// The slab test against one in long double on random rays: same hit decision
// wherever the segment is not degenerate, times within rounding.
TEST(Clip, MatchesLongDoubleSlabTest)
{
    std::mt19937_64 rng(99);
    int hits = 0;
    for (int i = 0; i < 20000; ++i) {
        const RayCase rc = randomRay(rng, kBox);
        long double t0 = rc.tMin, t1 = rc.tMax;
        bool in = true;
        for (int a = 0; a < 3; ++a) {
            const long double o = rc.ray.origin[a], d = rc.ray.dir[a];
            const long double lo = kBox.lo[a], hi = kBox.hi[a] + 1.0L;
            if (d == 0) {
                in = in && lo <= o && o <= hi;  // the box is its own domain: closed
                continue;
            }
            long double a0 = (lo - o) / d, a1 = (hi - o) / d;
            if (a0 > a1) std::swap(a0, a1);
            t0 = std::max(t0, a0);
            t1 = std::min(t1, a1);
        }
        const RaySegment s = clipRay(rc.ray, kBox, rc.tMin, rc.tMax);
        const long double scale = 1e-12L * (1.0L + std::fabs(t0) + std::fabs(t1));
        if (!in || t1 - t0 < -scale) {
            EXPECT_FALSE(s.hit()) << describe(rc);
        } else if (t1 - t0 > scale && std::isfinite(double(t1))) {
            ASSERT_TRUE(s.hit()) << describe(rc);
            EXPECT_NEAR(double(s.tEnter), double(t0), double(scale)) << describe(rc);
            EXPECT_NEAR(double(s.tExit), double(t1), double(scale)) << describe(rc);
            ++hits;
        }
    }
    EXPECT_GT(hits, 5000);
}

// RayCells::start(t) is the contract's c(t): along each moving axis
// enter(c) <= t < leave(c), along a fixed axis c = floor(o), or the last cell
// on the domain's upper face.
TEST(RayCells, StartIsTheCellAtTime)
{
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
        const RayCase rc = randomRay(rng, kBox);
        const RaySegment s = clipRay(rc.ray, kBox, rc.tMin, rc.tMax);
        if (!s.hit()) continue;
        const RayCells cells(rc.ray, kBox);
        for (const double t : {s.tEnter, s.tEnter + u(rng) * (s.tExit - s.tEnter)}) {
            if (!(t < s.tExit)) continue;
            const DdaCursor cur = cells.start(t, kBox);
            ASSERT_TRUE(kBox.contains(cur.cell)) << describe(rc) << " t " << t;
            EXPECT_EQ(cur.t, t);
            for (int a = 0; a < 3; ++a) {
                if (cells.step(a) == 0) {
                    const double o = rc.ray.origin[a];
                    EXPECT_EQ(cur.cell[a], o == kBox.hi[a] + 1.0 ? kBox.hi[a] : int(std::floor(o)));
                    EXPECT_EQ(cur.tNext[a], std::numeric_limits<double>::infinity());
                } else {
                    EXPECT_LE(cells.enter(a, cur.cell[a]), t) << describe(rc);
                    EXPECT_GT(cells.leave(a, cur.cell[a]), t) << describe(rc);
                    EXPECT_EQ(std::bit_cast<std::uint64_t>(cur.tNext[a]),
                              std::bit_cast<std::uint64_t>(cells.leave(a, cur.cell[a])));
                }
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 10000);
}

// The lazy step limit says exceeded exactly when the moves pass stepBound:
// its cheap lower bound never cuts a ray short, in boxes thin and thick.
TEST(StepLimit, IsExceededExactlyPastTheStepBound)
{
    std::mt19937_64 rng(29);
    int checked = 0, lazy = 0;
    for (const CubeBox box : {kBox, CubeBox{{0, 0, 0}, {0, 5, 0}}, CubeBox{{-3, 2, 7}, {-2, 2, 40}}}) {
        for (int i = 0; i < 5000; ++i) {
            const RayCase rc = randomRay(rng, box);
            const RaySegment s = clipRay(rc.ray, box, rc.tMin, rc.tMax);
            if (!s.hit()) continue;
            const RayCells cells(rc.ray, box);
            const std::uint64_t bound = cells.stepBound(s, box);
            ASSERT_LE(cells.leastStepBound(box), bound) << describe(rc);
            lazy += cells.leastStepBound(box) < bound;
            StepLimit limit(cells, s, box);
            for (std::uint64_t moves = 0; moves <= bound + 2; ++moves)
                ASSERT_EQ(limit.exceeded(moves), moves > bound) << describe(rc) << " moves " << moves;
            ++checked;
        }
    }
    EXPECT_GT(checked, 5000);
    EXPECT_GT(lazy, checked / 2);
}

}  // namespace
}  // namespace isocut
