// The span test in lanes (linear_lanes.h) against LinearFinder on the same
// spans, bit for bit: random cubes and rays, integer data with corners at T,
// rays along faces and edges, from far away, empty and non-finite spans.
#include "intersect/linear_hits.h"
#include "intersect/linear_lanes.h"
#include "intersect/ray_cubic.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace isocut {
namespace {

struct Span {
    CubeCorners c;
    CubeRay r;
};

// Compares every span the lanes decided with the finder's hits on it, reset
// per span (the carry changes no bit), the volume's bounds [lo, hi] given.
// Returns how many spans the lanes left to the finder.
std::size_t expectSameHits(const std::vector<Span>& spans, double T, double lo, double hi)
{
    LinearSpanBatch batch;
    for (const Span& s : spans) batch.push(s.c, s.r);
    batch.test(T, EndRange{lo, hi}.tolerance(T));
    LinearFinder finder;
    finder.setValueBounds(lo, hi);
    std::size_t fallbacks = 0;
    for (std::size_t i = 0; i < spans.size(); ++i) {
        finder.beginRay();
        const CubeHits h = finder.find(spans[i].c, spans[i].r, T);
        const LinearSpanBatch::Result res = batch.result(i);
        if (res == LinearSpanBatch::Result::Fallback) {
            ++fallbacks;
            continue;
        }
        const int expected = res == LinearSpanBatch::Result::Hit ? 1 : 0;
        EXPECT_EQ(h.size(), expected) << "span " << i;
        if (h.size() != 1 || expected != 1) continue;
        const Hit a = h[0], b = batch.hit(i);
        EXPECT_EQ(std::bit_cast<std::uint64_t>(a.t), std::bit_cast<std::uint64_t>(b.t)) << "span " << i;
        EXPECT_EQ(a.kind, b.kind) << "span " << i;
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(std::bit_cast<std::uint64_t>(a.point[k]), std::bit_cast<std::uint64_t>(b.point[k]))
                << "span " << i << " axis " << k;
    }
    return fallbacks;
}

// A ray through the cube from a point on one face to a point on another.
CubeRay faceToFace(std::mt19937_64& rng, double scale, double offset)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int fa = int(rng() % 3), fb = int(rng() % 3);
    openvdb::math::Vec3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    a[fa] = double(rng() % 2);
    b[fb] = double(rng() % 2);
    // As a traversal hands it over: origin off in the ray's past, times along it.
    const openvdb::math::Vec3d dir = (b - a) * scale;
    const openvdb::math::Vec3d origin = a - dir * offset;
    return CubeRay{origin, dir, offset, offset + 1.0};
}

TEST(LinearLanes, RandomCubesGiveTheFindersHits)
{
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Span> spans;
    for (int i = 0; i < 20000; ++i) {
        Span s;
        for (float& v : s.c.v) v = float(u(rng));
        s.r = faceToFace(rng, 0.5 + 3 * u(rng), 10 * u(rng));
        spans.push_back(s);
    }
    const std::size_t fallbacks = expectSameHits(spans, 0.5, 0.0, 1.0);
    // Only ends within 64 ulps of T.
    EXPECT_LT(fallbacks, 20u);
}

TEST(LinearLanes, IntegerDataWithCornersAtTAlongFacesAndEdges)
{
    std::mt19937_64 rng(11);
    std::vector<Span> spans;
    for (int i = 0; i < 20000; ++i) {
        Span s;
        for (float& v : s.c.v) v = float(598 + int(rng() % 5));  // around T = 600, often at it
        CubeRay r = faceToFace(rng, 1.0, double(rng() % 1000));
        // A quarter run along a face or an edge: coordinates held at 0 or 1.
        if (i % 4 == 0) {
            const int a = int(rng() % 3);
            r.origin[a] = double(rng() % 2);
            r.dir[a] = 0.0;
        }
        if (i % 8 == 0) {
            const int a = int(rng() % 3), b = (a + 1) % 3;
            r.origin[a] = double(rng() % 2);
            r.origin[b] = double(rng() % 2);
            r.dir[a] = r.dir[b] = 0.0;
        }
        s.r = r;
        spans.push_back(s);
    }
    const std::size_t fallbacks = expectSameHits(spans, 600.0, 0.0, 4095.0);
    // Corners at T put many ends on T: those are the finder's to refine.
    EXPECT_GT(fallbacks, 0u);
    EXPECT_LT(fallbacks, spans.size());
}

TEST(LinearLanes, FarOriginsEmptyReversedAndNonFiniteSpans)
{
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<Span> spans;
    for (int i = 0; i < 4000; ++i) {
        Span s;
        for (float& v : s.c.v) v = float(u(rng) * 2 - 1);
        s.r = faceToFace(rng, 1e-3 + u(rng), i % 2 ? 1e6 * u(rng) : 1e-9);
        switch (i % 10) {
        case 1:
            s.r.tOut = s.r.tIn;
            break;  // empty
        case 2:
            std::swap(s.r.tIn, s.r.tOut);
            break;  // reversed
        case 3:
            s.r.tOut = kInf;
            break;  // unbounded
        case 4:
            s.r.origin[int(rng() % 3)] = nan;
            break;  // a NaN origin
        case 5:
            s.r.dir[int(rng() % 3)] = kInf;
            break;  // an infinite direction
        default:
            break;
        }
        spans.push_back(s);
    }
    expectSameHits(spans, 0.0, -1.0, 1.0);
}

// A batch shorter than a vector (one ray's few spans) runs in lanes too: its
// padding is tested and dropped, and its spans keep their results.
TEST(LinearLanes, ABatchShorterThanAVectorIsTestedInLanes)
{
    LinearSpanBatch batch;
    CubeCorners c{};
    for (int b = 0; b < 8; ++b) c.v[b] = b & 1 ? 1.0f : 0.0f;             // F = x
    batch.push(c, CubeRay{{0.0, 0.5, 0.5}, {1.0, 0.0, 0.0}, 0.0, 1.0});   // crosses x = 0.25 entering
    batch.push(c, CubeRay{{0.0, 0.5, 0.5}, {0.0, 1.0, 0.0}, 0.0, 0.5});   // along x = 0: outside
    batch.push(c, CubeRay{{1.0, 0.2, 0.5}, {-1.0, 0.0, 0.0}, 0.0, 1.0});  // crosses leaving
    batch.test(0.25, EndRange{0.0, 1.0}.tolerance(0.25));
    ASSERT_EQ(batch.size(), 3u) << LinearSpanBatch::target();
    EXPECT_EQ(batch.result(0), LinearSpanBatch::Result::Hit);
    EXPECT_EQ(batch.hit(0).kind, HitKind::Enter);
    EXPECT_DOUBLE_EQ(batch.hit(0).t, 0.25);
    EXPECT_EQ(batch.result(1), LinearSpanBatch::Result::None);
    EXPECT_EQ(batch.result(2), LinearSpanBatch::Result::Hit);
    EXPECT_EQ(batch.hit(2).kind, HitKind::Exit);
    EXPECT_DOUBLE_EQ(batch.hit(2).t, 0.75);
    // Pushed again after the test, the batch goes on from its own spans.
    batch.push(c, CubeRay{{0.0, 0.5, 0.5}, {1.0, 0.0, 0.0}, 0.0, 1.0});
    EXPECT_EQ(batch.size(), 4u);
}

}  // namespace
}  // namespace isocut
