// The exact finder against the long-double reference on random cubes and
// rays, and on the hard fields one by one.
#include "intersect/exact_hits.h"
#include "intersect/linear_hits.h"
#include "intersect_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace isocut {
namespace {

using testing::V3;

// A ray from point a to point b of the cube, t = 0 at a and 1 at b.
CubeRay segment(V3 a, V3 b)
{
    return {a, b - a, 0.0, 1.0};
}

CubeCorners corners(std::initializer_list<float> v)
{
    CubeCorners c;
    std::copy(v.begin(), v.end(), c.v);
    return c;
}

struct Tally {
    long cases = 0, crossings = 0, multi = 0, touches = 0, hiddenPairs = 0;
    long linearMissed = 0;  // rays crossing twice here where the paper's test sees nothing
    double maxError = 0;    // index-space distance to the reference crossing
};

void checkAgainstReference(const testing::Case& k, Tally& tally)
{
    const CubeHits hits = exactHits(k.c, k.r, k.T);
    const auto ref = testing::referenceCrossings(k.c, k.T, k.r);
    const double len = testing::dirLength(k.r);
    const double tolT = 1e-5 / len;
    const double tolValue = 1e-9 * testing::valueScale(k.c, k.T);
    const double step = (k.r.tOut - k.r.tIn) / 128;  // the reference's
    ++tally.cases;
    tally.crossings += long(ref.size());
    if (ref.size() >= 2) ++tally.multi;
    if (ref.size() == 2 && hits.size() == 2 && linearHits(linearSpan(k.c, k.r), k.r, k.T).empty())
        ++tally.linearMissed;

    for (const auto& rc : ref) {
        bool found = false;
        for (const Hit& h : hits) {
            if ((h.kind == rc.kind || h.kind == HitKind::Touch) && std::abs(h.t - rc.t) <= tolT) {
                found = true;
                tally.maxError = std::max(tally.maxError, std::abs(h.t - rc.t) * len);
            }
        }
        ASSERT_TRUE(found) << "reference crossing at t=" << std::hexfloat << rc.t << " ("
                           << (rc.kind == HitKind::Enter ? "enter" : "exit") << ") not found; " << hits.size()
                           << " hits; " << testing::describe(k);
    }
    // Hits the reference did not see must be pairs closer than one of its
    // steps (both crossings between two samples), each at T.
    std::vector<const Hit*> unmatched;
    for (const Hit& h : hits) {
        const long double v = testing::refValue(k.c, k.r, h.t);
        ASSERT_LE(std::abs(double(v - k.T)), tolValue)
            << "hit at t=" << std::hexfloat << h.t << " is not on the surface; " << testing::describe(k);
        if (h.kind == HitKind::Touch) {
            ++tally.touches;
            continue;
        }
        bool matched = false;
        for (const auto& rc : ref) matched |= rc.kind == h.kind && std::abs(h.t - rc.t) <= tolT;
        if (!matched) unmatched.push_back(&h);
    }
    ASSERT_EQ(unmatched.size() % 2, 0u) << "spurious crossing; " << testing::describe(k);
    for (std::size_t i = 0; i < unmatched.size(); i += 2) {
        ASSERT_NE(unmatched[i]->kind, unmatched[i + 1]->kind) << testing::describe(k);
        ASSERT_LE(unmatched[i + 1]->t - unmatched[i]->t, step) << "spurious pair; " << testing::describe(k);
        ++tally.hiddenPairs;
    }
}

TEST(ExactHits, MatchesReferenceOnRandomCubes)
{
    std::mt19937_64 rng(20240611);
    Tally total;
    for (testing::Field f : testing::kAllFields) {
        Tally tally;
        for (int i = 0; i < 20000; ++i) {
            checkAgainstReference(testing::randomCase(rng, f), tally);
            if (::testing::Test::HasFatalFailure()) return;
        }
        std::cout << testing::fieldName(f) << ": " << tally.cases << " rays, " << tally.crossings
                  << " reference crossings, " << tally.multi << " rays with 2+ in one cube, " << tally.touches
                  << " touches, " << tally.linearMissed << " double crossings linear misses, "
                  << tally.hiddenPairs << " close pairs below the reference's step, max error "
                  << tally.maxError << " index units\n";
        // Each family must exercise crossings, and several per cube.
        EXPECT_GT(tally.crossings, tally.cases / 10) << testing::fieldName(f);
        EXPECT_GT(tally.multi, 0) << testing::fieldName(f);
        EXPECT_GT(tally.linearMissed, 0) << testing::fieldName(f);
        EXPECT_LE(tally.hiddenPairs, tally.cases / 1000) << testing::fieldName(f);
        total.cases += tally.cases;
        total.maxError = std::max(total.maxError, tally.maxError);
    }
    EXPECT_GE(total.cases, 100000);
    EXPECT_LE(total.maxError, 1e-5);
}

// The paper's flaw: a ray that enters and leaves the surface in one cube.
TEST(ExactHits, FindsDoubleCrossingThatLinearMisses)
{
    // Face z = 0 has the bilinear 2u(1 − u) along its diagonal; at T = 1/4 the
    // crossings are at u = (1 ± √½) / 2.
    const CubeCorners c = corners({0, 1, 1, 0, 0, 1, 1, 0});
    const CubeRay r = segment({0, 0, 0}, {1, 1, 0});
    const double T = 0.25;
    const CubeHits exact = exactHits(c, r, T);
    ASSERT_EQ(exact.size(), 2) << testing::describe(c, T, r);
    EXPECT_EQ(exact[0].kind, HitKind::Enter);
    EXPECT_EQ(exact[1].kind, HitKind::Exit);
    EXPECT_NEAR(exact[0].t, (1 - std::sqrt(0.5)) / 2, 1e-14);
    EXPECT_NEAR(exact[1].t, (1 + std::sqrt(0.5)) / 2, 1e-14);
    EXPECT_TRUE(linearHits(linearSpan(c, r), r, T).empty()) << "the paper's span test should miss both";

    // The body diagonal of a cube whose two diagonal corners are low.
    const CubeCorners d = corners({0, 1, 1, 1, 1, 1, 1, 0});
    const CubeRay diag = segment({0, 0, 0}, {1, 1, 1});
    EXPECT_EQ(exactHits(d, diag, 0.5).size(), 2);
    EXPECT_TRUE(linearHits(linearSpan(d, diag), diag, 0.5).empty());
}

TEST(ExactHits, TangentTouchFromOutsideIsATouchFromInsideAPairAtOneT)
{
    // 2u(1 − u) reaches T = 1/2 at u = 1/2 from below: outside throughout.
    const CubeCorners below = corners({0, 1, 1, 0, 0, 1, 1, 0});
    const CubeRay r = segment({0, 0, 0.25}, {1, 1, 0.25});
    CubeHits h = exactHits(below, r, 0.5);
    ASSERT_EQ(h.size(), 1) << testing::describe(below, 0.5, r);
    EXPECT_EQ(h[0].kind, HitKind::Touch);
    EXPECT_NEAR(h[0].t, 0.5, 1e-12);

    // −2u(1 − u) reaches T = −1/2 from above: inside, outside at one point
    // (equal is outside), inside: an Exit and an Enter at bitwise the same t,
    // as the linear and sampled finders give where the point lies on a face.
    const CubeCorners above = corners({0, -1, -1, 0, 0, -1, -1, 0});
    h = exactHits(above, r, -0.5);
    ASSERT_EQ(h.size(), 2) << testing::describe(above, -0.5, r);
    EXPECT_EQ(h[0].kind, HitKind::Exit);
    EXPECT_EQ(h[1].kind, HitKind::Enter);
    EXPECT_EQ(h[0].t, h[1].t);
    EXPECT_NEAR(h[0].t, 0.5, 1e-12);
}

TEST(ExactHits, SaddleCrossingsAndTouches)
{
    // (x − ½)(y − ½): the level set at 0 is the planes x = ½ and y = ½.
    const CubeCorners s = corners({0.25f, -0.25f, -0.25f, 0.25f, 0.25f, -0.25f, -0.25f, 0.25f});
    // Through the saddle point along the diagonal: (u − ½)² touches 0 from
    // inside: an Exit and an Enter at the saddle, at one t.
    CubeHits h = exactHits(s, segment({0, 0, 0.5}, {1, 1, 0.5}), 0.0);
    ASSERT_EQ(h.size(), 2);
    EXPECT_EQ(h[0].kind, HitKind::Exit);
    EXPECT_EQ(h[1].kind, HitKind::Enter);
    EXPECT_EQ(h[0].t, h[1].t);
    EXPECT_NEAR(h[0].point.x(), 0.5, 1e-12);
    // Across it, along the other diagonal, −(u − ½)² touches 0 from outside.
    h = exactHits(s, segment({1, 0, 0.5}, {0, 1, 0.5}), 0.0);
    ASSERT_EQ(h.size(), 1);
    EXPECT_EQ(h[0].kind, HitKind::Touch);
    // Off the saddle point the ray crosses both planes.
    h = exactHits(s, segment({0, 0.1, 0.5}, {1, 0.7, 0.5}), 0.0);
    ASSERT_EQ(h.size(), 2);
    EXPECT_EQ(h[0].kind, HitKind::Exit);  // starts inside: (−½)(−0.4) > 0
    EXPECT_NEAR(h[0].t, 0.5, 1e-12);
    EXPECT_NEAR(h[1].point.y(), 0.5, 1e-12);
    EXPECT_EQ(h[1].kind, HitKind::Enter);
}

TEST(ExactHits, ValuesEqualToTAtTheEnds)
{
    // Linear along x from T at x = 0 upward: Enter exactly at tIn.
    const CubeCorners up = corners({2, 3, 2, 3, 2, 3, 2, 3});
    CubeHits h = exactHits(up, segment({0, 0.3, 0.6}, {1, 0.3, 0.6}), 2.0);
    ASSERT_EQ(h.size(), 1);
    EXPECT_EQ(h[0].kind, HitKind::Enter);
    EXPECT_EQ(h[0].t, 0.0);
    // The same ray backwards falls to T at its end: Exit exactly at tOut.
    h = exactHits(up, segment({1, 0.3, 0.6}, {0, 0.3, 0.6}), 2.0);
    ASSERT_EQ(h.size(), 1);
    EXPECT_EQ(h[0].kind, HitKind::Exit);
    EXPECT_EQ(h[0].t, 1.0);
    // Starting at T and falling, or rising to T: outside throughout, nothing.
    const CubeCorners down = corners({2, 1, 2, 1, 2, 1, 2, 1});
    EXPECT_TRUE(exactHits(down, segment({0, 0.3, 0.6}, {1, 0.3, 0.6}), 2.0).empty());
    EXPECT_TRUE(exactHits(down, segment({1, 0.3, 0.6}, {0, 0.3, 0.6}), 2.0).empty());
    // Through corner 0 (value T) of an otherwise inside cube: Enter at tIn.
    const CubeCorners corner = corners({5, 6, 6, 6, 6, 6, 6, 6});
    h = exactHits(corner, segment({0, 0, 0}, {1, 1, 1}), 5.0);
    ASSERT_EQ(h.size(), 1);
    EXPECT_EQ(h[0].kind, HitKind::Enter);
    EXPECT_EQ(h[0].t, 0.0);
}

TEST(ExactHits, FlatSpansGiveNoHits)
{
    // The whole cube at T: outside everywhere, from every direction.
    const CubeCorners flat = corners({7, 7, 7, 7, 7, 7, 7, 7});
    std::mt19937_64 rng(7);
    for (int i = 0; i < 1000; ++i) {
        const CubeRay r = testing::randomRay(rng);
        EXPECT_TRUE(exactHits(flat, r, 7.0).empty()) << testing::describe(flat, 7.0, r);
        EXPECT_TRUE(exactHits(flat, r, 6.5).empty()) << testing::describe(flat, 6.5, r);
        EXPECT_TRUE(linearHits(linearSpan(flat, r), r, 7.0).empty());
    }
    // A ray along the level line x = ½ of F = x, T = ½: constant T along it.
    const CubeCorners ramp = corners({0, 1, 0, 1, 0, 1, 0, 1});
    EXPECT_TRUE(exactHits(ramp, segment({0.5, 0, 0.2}, {0.5, 1, 0.9}), 0.5).empty());
}

TEST(ExactHits, NearZeroLeadingCoefficient)
{
    // Rays almost parallel to an axis: the cubic's u² and u³ terms are tiny,
    // and the roots must match the reference anyway.
    std::mt19937_64 rng(99);
    Tally tally;
    for (int i = 0; i < 2000; ++i) {
        testing::Case k;
        testing::randomCorners(rng, testing::Field::Uniform, k.c, k.T);
        const double eps = std::pow(10.0, -double(i % 16) - 1);
        const int axis = i % 3;
        V3 d(eps, -eps, eps * 0.5);
        d[axis] = 1;
        k.r.origin = V3(0.3, 0.6, 0.45);
        k.r.origin[axis] = -0.5;
        k.r.dir = d;
        ASSERT_TRUE(testing::clipToCube(k.r.origin, k.r.dir, k.r.tIn, k.r.tOut, false));
        checkAgainstReference(k, tally);
        if (HasFatalFailure()) return;
    }
    EXPECT_GT(tally.crossings, 100);
}

TEST(ExactHits, DegenerateDirections)
{
    const CubeCorners c = corners({0, 1, 1, 0, 0, 1, 1, 0});
    for (double tiny : {0.0, 1e-30, 1e-310, 4.9406564584124654e-324}) {
        // Along the face diagonal, with a degenerate z component.
        CubeRay r{{0, 0, 0.5}, {1, 1, tiny}, 0, 0};
        ASSERT_TRUE(testing::clipToCube(r.origin, r.dir, r.tIn, r.tOut, false));
        const CubeHits h = exactHits(c, r, 0.25);
        ASSERT_EQ(h.size(), 2) << testing::describe(c, 0.25, r);
        for (const Hit& hit : h) {
            EXPECT_TRUE(std::isfinite(hit.t));
            EXPECT_NEAR(hit.point.x(), hit.point.y(), 1e-12);
        }
    }
}

}  // namespace
}  // namespace isocut
