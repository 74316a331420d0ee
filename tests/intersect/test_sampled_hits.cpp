// The sampled finder: what it misses by design, and convergence toward the
// exact finder as the sample count grows.
#include "intersect/exact_hits.h"
#include "intersect/sampled_hits.h"
#include "intersect_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace isocut {
namespace {

TEST(SampledHits, MissesDoubleCrossingBetweenSamplesByDesign)
{
    // 2u(1 − u) = 1/4 at u = (1 ± √½)/2 ≈ 0.146, 0.854.
    const CubeCorners c{{0, 1, 1, 0, 0, 1, 1, 0}};
    const CubeRay r{{0, 0, 0}, {1, 1, 0}, 0, 1};
    EXPECT_TRUE(sampledHits(c, r, 0.25, 1).empty());
    const CubeHits h = sampledHits(c, r, 0.25, 2);
    ASSERT_EQ(h.size(), 2);
    EXPECT_EQ(h[0].kind, HitKind::Enter);
    EXPECT_EQ(h[1].kind, HitKind::Exit);
    // A few refinement steps on a 1/2-wide bracket: close, not exact.
    EXPECT_NEAR(h[0].t, (1 - std::sqrt(0.5)) / 2, 1e-4);
    EXPECT_NEAR(h[1].t, (1 + std::sqrt(0.5)) / 2, 1e-4);
}

TEST(SampledHits, ConvergesTowardExact)
{
    // Doubling N nests the sample sets, so a crossing seen at N is seen at 2N:
    // misses and the mean error (a missed crossing costs one index unit) must
    // not grow, and must shrink overall.
    const int counts[] = {1, 2, 4, 8, 16, 32, 64};
    constexpr int kN = 7;
    double error[kN] = {};
    long missed[kN] = {};
    long crossings = 0;
    std::mt19937_64 rng(1234);
    for (testing::Field f : testing::kAllFields) {
        for (int i = 0; i < 2000; ++i) {
            const testing::Case k = testing::randomCase(rng, f);
            const CubeHits exact = exactHits(k.c, k.r, k.T);
            const double len = testing::dirLength(k.r);
            for (int n = 0; n < kN; ++n) {
                const CubeHits s = sampledHits(k.c, k.r, k.T, counts[n]);
                for (const Hit& e : exact) {
                    if (e.kind == HitKind::Touch) continue;
                    if (n == 0) ++crossings;
                    double best = 1.0;
                    for (const Hit& h : s)
                        if (h.kind == e.kind) best = std::min(best, std::abs(h.t - e.t) * len);
                    if (best >= 1.0) ++missed[n];
                    error[n] += std::min(best, 1.0);
                }
            }
        }
    }
    ASSERT_GT(crossings, 1000);
    for (int n = 0; n < kN; ++n) {
        error[n] /= double(crossings);
        std::cout << "sampled:" << counts[n] << " mean error " << error[n] << " index units, missed "
                  << missed[n] << " of " << crossings << "\n";
    }
    for (int n = 1; n < kN; ++n) {
        EXPECT_LE(missed[n], missed[n - 1]) << "sampled:" << counts[n];
        EXPECT_LE(error[n], error[n - 1] * (1 + 1e-9)) << "sampled:" << counts[n];
    }
    EXPECT_GT(missed[0], 0) << "sampled:1 should miss some double crossings";
    EXPECT_LT(error[kN - 1], 1e-3 * error[0]);
}

}  // namespace
}  // namespace isocut
