// Properties every finder keeps on every input: finite, sorted hits inside
// their span and their cube, crossings alternating Enter/Exit from the side
// the ray starts on; exact hits lie on the surface.
#include "intersect/hit_finder.h"
#include "intersect_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace isocut {
namespace {

void checkProperties(const HitFinder& f, const testing::Case& k)
{
    const CubeHits hits = findHits(f, k.c, k.r, k.T);
    const double scale = testing::valueScale(k.c, k.T);
    const std::string where = f.name() + " " + testing::describe(k);
    ASSERT_LE(hits.size(), CubeHits::kMax);
    const long double start = testing::refDifference(k.c, k.r, k.r.tIn, true, k.T);
    bool inside = start > 0;
    const bool sideKnown = std::abs(double(start)) > 1e-9 * scale;
    bool first = true;
    double lastT = k.r.tIn;
    for (const Hit& h : hits) {
        ASSERT_TRUE(std::isfinite(h.t)) << where;
        ASSERT_GE(h.t, lastT) << "unsorted; " << where;
        ASSERT_LE(h.t, k.r.tOut) << where;
        lastT = h.t;
        for (int a = 0; a < 3; ++a) {
            ASSERT_TRUE(std::isfinite(h.point[a])) << where;
            ASSERT_GE(h.point[a], 0.0) << where;
            ASSERT_LE(h.point[a], 1.0) << where;
            // The point is the ray at t (clamped into the cube).
            ASSERT_NEAR(h.point[a], k.r.clampedAt(h.t)[a], 1e-9) << where;
        }
        if (f.method == HitMethod::Exact) {
            ASSERT_LE(std::abs(double(testing::refValueAt(k.c, h.point) - k.T)), 1e-9 * scale)
                << "off the surface; " << where;
        }
        if (h.kind == HitKind::Touch) continue;
        if (!first || sideKnown) {
            ASSERT_EQ(h.kind == HitKind::Enter, !inside)
                << "Enter/Exit do not alternate with the side; " << where;
        }
        inside = h.kind == HitKind::Enter;
        first = false;
    }
}

TEST(HitProperties, AllFindersOnAllFields)
{
    std::mt19937_64 rng(777);
    for (const char* name : {"linear", "exact", "sampled:1", "sampled:5", "sampled:64"}) {
        const HitFinder f = HitFinder::parse(name);
        for (testing::Field field : testing::kAllFields) {
            for (int i = 0; i < 3000; ++i) {
                checkProperties(f, testing::randomCase(rng, field));
                if (HasFatalFailure()) return;
            }
        }
    }
}

// Given bounds on the corner values (a volume's, RenderVolume::valueBounds),
// a finder reads an end's own corners only when the bounds' tolerance puts
// it at T; its hits are the unbounded finder's bit for bit, with the cube's
// own range as bounds and with bounds so wide (64 ulps of 1e9) that ends
// well clear of T fall within them.
TEST(HitProperties, ValueBoundsGiveEveryFindersHitsBitForBit)
{
    std::mt19937_64 rng(779);
    long compared = 0, hits = 0;
    for (testing::Field field : testing::kAllFields)
        for (int i = 0; i < 3000; ++i) {
            const testing::Case k = testing::randomCase(rng, field);
            const double lo = std::min(double(k.c.min()), k.T - 1), hi = std::max(double(k.c.max()), k.T + 1);
            for (const EndRange bounds : {EndRange{lo, hi}, EndRange{-1e9, 1e9}}) {
                const auto same = [&](const CubeHits& a, const CubeHits& b, const char* what) {
                    ASSERT_EQ(a.size(), b.size()) << what << " " << testing::describe(k);
                    for (int n = 0; n < a.size(); ++n) {
                        ASSERT_EQ(a[n].t, b[n].t) << what << " " << testing::describe(k);
                        ASSERT_EQ(a[n].kind, b[n].kind) << what;
                        for (int c = 0; c < 3; ++c) ASSERT_EQ(a[n].point[c], b[n].point[c]) << what;
                    }
                    hits += a.size();
                };
                same(exactHits(k.c, k.r, k.T, &bounds), exactHits(k.c, k.r, k.T), "exact");
                for (int samples : {1, 5})
                    same(sampledHits(k.c, k.r, k.T, samples, &bounds), sampledHits(k.c, k.r, k.T, samples),
                         "sampled");
                LinearFinder bounded, plain;
                bounded.setValueBounds(bounds.lo, bounds.hi);
                same(bounded.find(k.c, k.r, k.T), plain.find(k.c, k.r, k.T), "linear");
                if (HasFatalFailure()) return;
                ++compared;
            }
        }
    EXPECT_GT(hits, 10000);
    EXPECT_GT(compared, 10000);
}

TEST(HitProperties, NoHitsFromEmptyOrNonFiniteSpans)
{
    const CubeCorners c{{0, 1, 1, 0, 0, 1, 1, 0}};
    const double nan = std::nan(""), inf = INFINITY;
    const CubeRay bad[] = {
        {{0, 0, 0}, {1, 1, 0}, 0.5, 0.5},  // zero length
        {{0, 0, 0}, {1, 1, 0}, 0.8, 0.2},  // reversed
        {{0, 0, 0}, {1, 1, 0}, nan, 1},   {{0, 0, 0}, {1, 1, 0}, 0, inf},
        {{nan, 0, 0}, {1, 1, 0}, 0, 1},   {{0, 0, 0}, {inf, 1, 0}, 0, 1},
    };
    for (const char* name : {"linear", "exact", "sampled:4"})
        for (const CubeRay& r : bad)
            EXPECT_TRUE(findHits(HitFinder::parse(name), c, r, 0.25).empty())
                << name << " " << testing::describe(c, 0.25, r);
}

}  // namespace
}  // namespace isocut
