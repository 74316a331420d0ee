// The flat DDA against an independent brute-force reference: clip the ray
// against every transverse cube's box in long double. Every cube the segment
// crosses with positive length is visited, every visited cube is touched, with
// times matching the reference within rounding. Plus what a reference cannot
// see: spans abut bitwise over a solid set, steps go to face/edge/corner
// neighbours, 4096-cube rays end in the right cube, far origins. (The
// hierarchical DDA is held bitwise to the flat one in
// test_traversal_agreement.cpp, so this covers it too.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "traverse/flat_dda.h"
#include "traverse_testing.h"

namespace isocut {
namespace {

using namespace traverse_testing;
using openvdb::math::Vec3d;

struct RefSpan {
    long double t0, t1;  // the ray's [t0, t1] inside the cube box grown by grow, clamped to [tMin, tMax]
    bool hit;
};

// halfOpen: along an axis the ray does not move on, the cube is [c, c+1), the
// traversal's convention (a ray lying in the face between two cubes belongs to
// the upper one only), except for the domain's last cube, which is closed
// above (the domain is a closed box); otherwise the closed box.
RefSpan refClip(const RayCase& rc, const Cube& c, long double grow, bool halfOpen, const CubeBox& domain)
{
    long double t0 = rc.tMin, t1 = rc.tMax;
    for (int a = 0; a < 3; ++a) {
        const long double o = rc.ray.origin[a], d = rc.ray.dir[a];
        const long double lo = c[a] - grow, hi = c[a] + 1.0L + grow;
        if (d == 0) {
            if (o < lo || o > hi || (halfOpen && o == hi && c[a] != domain.hi[a])) return {0, 0, false};
            continue;
        }
        long double a0 = (lo - o) / d, a1 = (hi - o) / d;
        if (a0 > a1) std::swap(a0, a1);
        t0 = std::max(t0, a0);
        t1 = std::min(t1, a1);
    }
    return {t0, t1, t0 <= t1};
}

// Checks one ray against the reference; returns the problems found.
std::string referenceProblems(const FlatDda& flat, const CubeSet& set, const RayCase& rc)
{
    std::vector<CubeSpan> spans;
    const TraversalCounters n = flat.traverse(rc.ray, Recorder{&spans}, rc.tMin, rc.tMax);
    std::string p = sequenceProblems(rc, spans, n);
    const long double speed = std::sqrt((long double)rc.ray.dir.lengthSqr());
    const long double far =
        std::max({std::fabs(rc.ray.origin[0]), std::fabs(rc.ray.origin[1]), std::fabs(rc.ray.origin[2])});
    const long double tol = 1e-9L + 1e-15L * far;  // in index-space distance
    std::map<Cube, CubeSpan> visited;
    for (const CubeSpan& s : spans) visited[s.cube] = s;
    for (const Cube& c : set.cubes) {
        const RefSpan r = refClip(rc, c, 0.0L, true, set.box);
        if (!r.hit || (r.t1 - r.t0) * speed <= tol) continue;
        const auto it = visited.find(c);
        if (it == visited.end()) {
            p += "missed " + describe(CubeSpan{c, double(r.t0), double(r.t1)}) + "; ";
            continue;
        }
        // Both ends within rounding of the reference.
        if (std::fabs(it->second.tIn - r.t0) * speed > tol || std::fabs(it->second.tOut - r.t1) * speed > tol)
            p += "times of " + describe(it->second) + " differ from reference [" +
                 std::to_string(double(r.t0)) + ", " + std::to_string(double(r.t1)) + "]; ";
    }
    for (const CubeSpan& s : spans) {
        const RefSpan r = refClip(rc, s.cube, tol, false, set.box);
        if (!r.hit || s.tIn < r.t0 - tol / speed || s.tOut > r.t1 + tol / speed)
            p += "visited " + describe(s) + " is not where the ray touches it; ";
    }
    return p;
}

TEST(FlatReference, RandomRaysOverRandomSets)
{
    std::mt19937_64 rng(424242);
    const CubeSet sets[] = {
        bernoulliSet(rng, "5%", CubeBox{{-9, 3, -20}, {14, 20, 1}}, 0.05),
        bernoulliSet(rng, "50%", CubeBox{{0, 0, 0}, {15, 15, 15}}, 0.5),
        bernoulliSet(rng, "all", CubeBox{{-7, -7, -7}, {6, 12, 4}}, 1.0),
        blockDensitySet(rng, "blocks", CubeBox{{-13, -5, 2}, {10, 18, 19}}),
        bernoulliSet(rng, "at 1e6", CubeBox{{999990, -1000010, 5}, {1000006, -999995, 20}}, 0.3),
    };
    for (const CubeSet& set : sets) {
        SCOPED_TRACE(set.name);
        const CubeBits bits = toCubeBits(set);
        const FlatDda flat(bits);
        int failures = 0, hitting = 0;
        for (int i = 0; i < 2500 && failures < 5; ++i) {
            const RayCase rc = randomRay(rng, set.box);
            const std::string p = referenceProblems(flat, set, rc);
            if (!p.empty()) ++failures;
            EXPECT_TRUE(p.empty()) << describe(rc) << "\n" << p;
            hitting += clipRay(rc.ray, set.box, rc.tMin, rc.tMax).hit();
        }
        EXPECT_GT(hitting, 500);
        const std::vector<RayCase> hard = structuredRays(set.box);
        for (std::size_t k = 0; k < hard.size() && failures < 5; k += 3) {  // a third keeps it quick
            const RayCase& rc = hard[k];
            const std::string p = referenceProblems(flat, set, rc);
            if (!p.empty()) ++failures;
            EXPECT_TRUE(p.empty()) << describe(rc) << "\n" << p;
        }
    }
}

// Over a solid set every cube is reported: the spans tile the clipped segment
// exactly (bitwise abutting), and each step goes to a neighbour in the ray's
// direction (face, or edge/corner where planes tie: never a zero-length cell).
TEST(FlatReference, SolidSetSpansTileTheSegment)
{
    std::mt19937_64 rng(8);
    CubeSet set{"solid", CubeBox{{-5, -6, -7}, {20, 9, 3}}, {}, {}};
    addSolid(set, set.box);
    const CubeBits bits = toCubeBits(set);
    const FlatDda flat(bits);
    int diagonal = 0;
    for (int i = 0; i < 20000; ++i) {
        const RayCase rc = randomRay(rng, set.box);
        std::vector<CubeSpan> spans;
        const TraversalCounters n = flat.traverse(rc.ray, Recorder{&spans}, rc.tMin, rc.tMax);
        const RaySegment seg = clipRay(rc.ray, set.box, rc.tMin, rc.tMax);
        ASSERT_EQ(spans.empty(), !seg.hit()) << describe(rc);
        if (spans.empty()) continue;
        ASSERT_EQ(spans.front().tIn, seg.tEnter) << describe(rc);
        ASSERT_EQ(spans.back().tOut, seg.tExit) << describe(rc);
        ASSERT_EQ(n.cubesStepped, spans.size())
            << "no zero-length cells at these distances: " << describe(rc);
        for (std::size_t k = 1; k < spans.size(); ++k) {
            ASSERT_EQ(spans[k - 1].tOut, spans[k].tIn) << describe(rc) << " at " << k;
            int moved = 0;
            for (int a = 0; a < 3; ++a) {
                const int dc = spans[k].cube[a] - spans[k - 1].cube[a];
                const int s = rc.ray.dir[a] > 0 ? 1 : rc.ray.dir[a] < 0 ? -1 : 0;
                ASSERT_TRUE(dc == 0 || dc == s) << describe(rc) << " at " << k;
                moved += dc != 0;
            }
            ASSERT_GE(moved, 1);
            diagonal += moved > 1;
        }
    }
    EXPECT_GT(diagonal, 0) << "the random rays include exact edge/corner crossings";
}

// A 4096-cube ray with exact ties: crossing count known exactly.
TEST(FlatReference, LongRayWithTiesEndsInTheRightCube)
{
    CubeSet set{"long", CubeBox{{0, 0, 0}, {4095, 3, 3}}, {}, {}};
    addSolid(set, set.box);
    const CubeBits bits = toCubeBits(set);
    const FlatDda flat(bits);
    // From (0, 1/8, 1/16) to (4096, 3 + 1/8, 2 + 1/16) over t in [0, 1]. Planes
    // x = k at k/4096; y = j at (j - 1/8)/3, z = m at (m - 1/16)/2, all exact in
    // double; y = 2, z = 1 and z = 2 coincide with x = 2560, 1920, 3968.
    const IndexRay ray{{0.0, 0.125, 0.0625}, {4096.0, 3.0, 2.0}};
    std::vector<CubeSpan> spans;
    flat.traverse(ray, Recorder{&spans});
    ASSERT_EQ(spans.size(), 1u + 4095 + 3 + 2 - 3);
    EXPECT_EQ(spans.front().cube, (Cube{0, 0, 0}));
    EXPECT_EQ(spans.back().cube, (Cube{4095, 3, 2}));
    EXPECT_EQ(spans.back().tOut, 1.0);
    for (const CubeSpan& s : spans) {
        if (s.cube[0] == 2560) {
            EXPECT_EQ(s.cube[1], 2) << "diagonal step at the tie";
        }
        if (s.cube[0] == 2559) {
            EXPECT_EQ(s.cube[1], 1);
        }
    }
}

// 4096 cubes along x with inexact slopes, in both directions and from far
// away: no drift, the last cube is the one containing the exit point.
TEST(FlatReference, LongRaysDoNotDrift)
{
    CubeSet set{"long", CubeBox{{-2048, -1, 0}, {2047, 2, 3}}, {}, {}};
    addSolid(set, set.box);
    const CubeBits bits = toCubeBits(set);
    const FlatDda flat(bits);
    std::mt19937_64 rng(4096);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int i = 0; i < 200; ++i) {
        const double sign = i % 2 ? -1.0 : 1.0;
        const double away = i % 4 < 2 ? 0.0 : 1e6;
        const Vec3d p(-2048.0 * sign, -1.0 + 3.0 * u(rng), 4.0 * u(rng));  // on the entry face
        const Vec3d q(2048.0 * sign, -1.0 + 3.0 * u(rng), 4.0 * u(rng));   // on the exit face
        const Vec3d d = (q - p) / 3.0;                                     // inexact
        const IndexRay ray{p - d * away, d};
        std::vector<CubeSpan> spans;
        const TraversalCounters n = flat.traverse(ray, Recorder{&spans});
        ASSERT_EQ(n.overruns, 0u);
        ASSERT_FALSE(spans.empty());
        // The reference end cube: the exit point in long double.
        const long double tEnd = (long double)(q[0] - ray.origin[0]) / d[0];
        Cube expect;
        for (int a = 0; a < 3; ++a) {
            const long double x = (long double)ray.origin[a] + tEnd * (long double)d[a];
            expect[a] = a == 0 ? (sign > 0 ? 2047 : -2048) : int(std::floor(x));
        }
        EXPECT_EQ(spans.back().cube, expect) << describe(RayCase{ray, 0.0, kInf});
        EXPECT_EQ(spans.front().cube[0], sign > 0 ? -2048 : 2047);
        int expectCount = 1;
        for (int a = 0; a < 3; ++a) expectCount += std::abs(spans.back().cube[a] - spans.front().cube[a]);
        EXPECT_EQ(int(spans.size()), expectCount) << "one cube per plane crossed";
    }
}

// The domain is a closed box: a ray lying in its upper face x = hi + 1
// (axis-parallel or slanted in that plane) sees the last layer of cubes, with
// the same spans as the mirrored ray in the lower face x = lo sees the first
// layer; a ray lying in an upper edge sees the cubes along it. Only the
// domain's faces are closed: a ray in the plane just above a smaller box of
// cubes inside a larger domain belongs to the cubes above that plane.
TEST(FlatReference, RaysInTheDomainsUpperFacesSeeItsLastCubes)
{
    CubeSet set{"solid", CubeBox{{0, 0, 0}, {5, 4, 3}}, {}, {}};
    addSolid(set, set.box);
    const CubeBits bits = toCubeBits(set);
    const FlatDda flat(bits);
    for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        for (const double slope : {0.0, 0.37}) {
            IndexRay lower{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}, upper = lower;
            lower.origin[a] = set.box.lo[a];
            upper.origin[a] = set.box.hi[a] + 1.0;
            for (IndexRay* r : {&lower, &upper}) {
                r->origin[b] = -1.0;
                r->origin[c] = 0.25;
                r->dir[b] = 1.0;
                r->dir[c] = slope;
            }
            std::vector<CubeSpan> lo, hi;
            flat.traverse(lower, Recorder{&lo});
            flat.traverse(upper, Recorder{&hi});
            SCOPED_TRACE(describe(RayCase{upper}));
            ASSERT_FALSE(lo.empty());
            ASSERT_EQ(hi.size(), lo.size());
            for (std::size_t k = 0; k < lo.size(); ++k) {
                EXPECT_EQ(lo[k].cube[a], set.box.lo[a]);
                EXPECT_EQ(hi[k].cube[a], set.box.hi[a]);
                EXPECT_EQ(hi[k].cube[b], lo[k].cube[b]);
                EXPECT_EQ(hi[k].cube[c], lo[k].cube[c]);
                EXPECT_EQ(hi[k].tIn, lo[k].tIn);
                EXPECT_EQ(hi[k].tOut, lo[k].tOut);
            }
        }
        // Along the upper edge where the faces a and b meet.
        IndexRay edge{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
        edge.origin[a] = set.box.hi[a] + 1.0;
        edge.origin[b] = set.box.hi[b] + 1.0;
        edge.origin[c] = -2.0;
        edge.dir[c] = 1.0;
        std::vector<CubeSpan> spans;
        flat.traverse(edge, Recorder{&spans});
        ASSERT_EQ(int(spans.size()), set.box.hi[c] - set.box.lo[c] + 1) << describe(RayCase{edge});
        EXPECT_EQ(spans.front().cube[a], set.box.hi[a]);
        EXPECT_EQ(spans.front().cube[b], set.box.hi[b]);
    }
    // Beyond the upper face: nothing.
    EXPECT_FALSE(clipRay(IndexRay{{6.0 + 1e-15, -1.0, 0.5}, {0.0, 1.0, 0.0}}, set.box).hit());
    // The plane above a smaller box inside the domain is not a face of the domain.
    const CubeBox inner{{0, 0, 0}, {2, 4, 3}};
    EXPECT_FALSE(clipRay(IndexRay{{3.0, -1.0, 0.5}, {0.0, 1.0, 0.0}}, inner, set.box).hit());
    EXPECT_TRUE(clipRay(IndexRay{{3.0, -1.0, 0.5}, {0.0, 1.0, 0.0}}, inner, inner).hit());
}

TEST(FlatReference, CountersAndEarlyStop)
{
    CubeSet set{"sparse", CubeBox{{0, 0, 0}, {63, 0, 0}}, {{5, 0, 0}, {9, 0, 0}, {40, 0, 0}}, {}};
    const CubeBits bits = toCubeBits(set);
    const FlatDda flat(bits);
    const IndexRay ray{{-10.0, 0.5, 0.5}, {1.0, 0.0, 0.0}};
    std::vector<CubeSpan> spans;
    const TraversalCounters all = flat.traverse(ray, Recorder{&spans});
    ASSERT_EQ(spans.size(), 3u);
    EXPECT_EQ(all.cubesVisited, 3u);
    EXPECT_EQ(all.cubesStepped, 64u);
    EXPECT_EQ(spans[1].tIn, 19.0);
    EXPECT_EQ(spans[1].tOut, 20.0);
    int seen = 0;
    const TraversalCounters first = flat.traverse(ray, [&](CubeSpan) { return ++seen < 1; });
    EXPECT_EQ(seen, 1);
    EXPECT_EQ(first.cubesVisited, 1u);
    EXPECT_EQ(first.cubesStepped, 6u) << "stops in cube 5";
    const TraversalCounters sum = all + first;
    EXPECT_EQ(sum.cubesStepped, 70u);
}

}  // namespace
}  // namespace isocut
