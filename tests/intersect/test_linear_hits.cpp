// The paper's span test against its formula written out independently here,
// and the per-ray carry of F(exit).
#include "intersect/linear_hits.h"
#include "intersect_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <random>
#include <vector>

namespace isocut {
namespace {

using testing::V3;

// Bilinear interpolation on the face of the cube that p lies on: the axis
// whose coordinate is 0 or 1 (within rounding) picks the face.
double faceValue(const CubeCorners& c, V3 p, bool& onFace)
{
    int axis = -1;
    double best = 1e-9;
    for (int a = 0; a < 3; ++a) {
        const double d = std::min(std::abs(p[a]), std::abs(p[a] - 1));
        if (d <= best) {
            best = d;
            axis = a;
        }
    }
    onFace = axis >= 0;
    if (!onFace) return 0;
    const int side = p[axis] > 0.5 ? 1 : 0;
    const int b = (axis + 1) % 3, e = (axis + 2) % 3;
    const double s = std::clamp(p[b], 0.0, 1.0), t = std::clamp(p[e], 0.0, 1.0);
    auto v = [&](int sb, int se) {
        int idx = side << axis | sb << b | se << e;
        return double(c.v[idx]);
    };
    return (1 - s) * (1 - t) * v(0, 0) + s * (1 - t) * v(1, 0) + (1 - s) * t * v(0, 1) + s * t * v(1, 1);
}

TEST(LinearHits, MatchesThePapersFormula)
{
    std::mt19937_64 rng(31337);
    long checked = 0, transverse = 0;
    for (testing::Field f : testing::kAllFields) {
        for (int i = 0; i < 4000; ++i) {
            const testing::Case k = testing::randomCase(rng, f);
            bool inFace = false, outFace = false;
            const double fa = faceValue(k.c, k.r.at(k.r.tIn), inFace);
            const double fb = faceValue(k.c, k.r.at(k.r.tOut), outFace);
            if (!inFace || !outFace) continue;  // ray starts inside: not the paper's case
            ++checked;
            const CubeHits h = linearHits(linearSpan(k.c, k.r), k.r, k.T);
            if ((fa > k.T) == (fb > k.T)) {
                EXPECT_TRUE(h.empty()) << testing::describe(k);
                continue;
            }
            ++transverse;
            ASSERT_EQ(h.size(), 1) << testing::describe(k);
            const double gamma = k.r.tIn + (k.r.tOut - k.r.tIn) * (k.T - fa) / (fb - fa);
            // F's rounding (a few ulps of |F|, e.g. of 1000 for values that
            // differ in the 7th digit) over the span's value difference.
            const double rel = 1e-12 + 8 * DBL_EPSILON * (std::abs(fa) + std::abs(k.T)) / std::abs(fb - fa);
            EXPECT_NEAR(h[0].t, gamma, rel * (k.r.tOut - k.r.tIn)) << testing::describe(k);
            EXPECT_EQ(h[0].kind, fb > k.T ? HitKind::Enter : HitKind::Exit) << testing::describe(k);
            const V3 p = k.r.at(h[0].t);
            for (int a = 0; a < 3; ++a) EXPECT_NEAR(h[0].point[a], p[a], 1e-9) << testing::describe(k);
        }
    }
    EXPECT_GT(checked, 10000);
    EXPECT_GT(transverse, 1000);
}

TEST(LinearHits, EqualToTIsOutside)
{
    CubeCorners c{{2, 3, 2, 3, 2, 3, 2, 3}};  // F = 2 + x
    const CubeRay r{{0, 0.5, 0.5}, {1, 0, 0}, 0, 1};
    // F(α) = T, F(β) > T: the ray leaves the outside at α.
    CubeHits h = linearHits(linearSpan(c, r), r, 2.0);
    ASSERT_EQ(h.size(), 1);
    EXPECT_EQ(h[0].t, 0.0);
    EXPECT_EQ(h[0].kind, HitKind::Enter);
    // F(β) = T from above: the hit is β itself, an Exit.
    const CubeRay back{{1, 0.5, 0.5}, {-1, 0, 0}, 0, 1};
    h = linearHits(linearSpan(c, back), back, 2.0);
    ASSERT_EQ(h.size(), 1);
    EXPECT_EQ(h[0].t, 1.0);
    EXPECT_EQ(h[0].kind, HitKind::Exit);
    // Both ends at T: not transverse.
    CubeCorners flat{{2, 2, 2, 2, 2, 2, 2, 2}};
    EXPECT_TRUE(linearHits(linearSpan(flat, r), r, 2.0).empty());
}

TEST(LinearFinder, CarriesExitValueToAdjacentCube)
{
    // Two cubes along x whose shared face disagrees on purpose (B's entry
    // face is all 10, A's exit face all 0), so the test can tell which value
    // B's entry used.
    const CubeCorners a{{0, 0, 0, 0, 0, 0, 0, 0}};
    const CubeCorners b{{10, 5, 10, 5, 10, 5, 10, 5}};  // F = 10 − 5x
    const V3 dir(1, 0, 0);
    const CubeRay ra{{0, 0.5, 0.5}, dir, 0, 1};
    const CubeRay rb{{-1, 0.5, 0.5}, dir, 1, 2};  // origin in B's local coordinates
    const double T = 2.0;

    LinearFinder finder;
    finder.beginRay();
    EXPECT_TRUE(finder.find(a, ra, T).empty());
    // Carried: F(α) = 0 (A's exit), F(β) = 5: transverse, γ at 2/5 of the span.
    CubeHits h = finder.find(b, rb, T);
    EXPECT_EQ(finder.carried(), 1);
    ASSERT_EQ(h.size(), 1);
    EXPECT_NEAR(h[0].t, 1.4, 1e-12);
    EXPECT_EQ(h[0].kind, HitKind::Enter);
    // Another threshold on the same span reuses both values.
    h = finder.find(b, rb, 3.0);
    EXPECT_EQ(finder.carried(), 3);
    ASSERT_EQ(h.size(), 1);
    EXPECT_NEAR(h[0].t, 1.6, 1e-12);

    // A gap (the traversal skipped cubes): B's own entry value 10 is used and
    // 10 → 5 never reaches T = 2.
    LinearFinder gap;
    gap.beginRay();
    EXPECT_TRUE(gap.find(a, ra, T).empty());
    const CubeRay rbLater{{-1.5, 0.5, 0.5}, dir, 1.5, 2.5};
    EXPECT_TRUE(gap.find(b, rbLater, T).empty());
    EXPECT_EQ(gap.carried(), 0);

    // beginRay() forgets the previous ray even when its t matches.
    finder.beginRay();
    const long long before = finder.carried();
    EXPECT_TRUE(finder.find(b, rb, T).empty());
    EXPECT_EQ(finder.carried(), before);
}

TEST(LinearFinder, CarryAgreesWithRecomputingOnConsistentData)
{
    // A random field on 6x3x3 voxels; rays through the cubes x = 0..4 at
    // y, z in cube (0, 0): carried and fresh results must agree.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    long hits = 0;
    for (int trial = 0; trial < 500; ++trial) {
        float field[6][2][2];
        for (auto& a : field)
            for (auto& b : a)
                for (float& v : b) v = float(u(rng));
        const double T = 0.5;
        const V3 o(0, u(rng), u(rng));
        const V3 d(1, 0, 0);
        LinearFinder carry;
        carry.beginRay();
        for (int x = 0; x < 5; ++x) {
            CubeCorners c;
            for (int b = 0; b < 8; ++b) c.v[b] = field[x + (b & 1)][(b >> 1) & 1][(b >> 2) & 1];
            const CubeRay r{o - V3(x, 0, 0), d, double(x), double(x + 1)};
            const CubeHits a = carry.find(c, r, T);
            const CubeHits fresh = linearHits(linearSpan(c, r), r, T);
            ASSERT_EQ(a.size(), fresh.size()) << testing::describe(c, T, r);
            for (int i = 0; i < a.size(); ++i) {
                EXPECT_NEAR(a[i].t, fresh[i].t, 1e-12);
                ++hits;
            }
        }
        EXPECT_EQ(carry.carried(), 4);
    }
    EXPECT_GT(hits, 100);
}

// The carry as it was written before LinearFinder read corner ranges lazily:
// every end's own range read at once (linearSpan), the previous exit's value
// and range taken over when the spans meet.
class EagerFinder {
  public:
    void beginRay() { have_ = false; }
    CubeHits find(const CubeCorners& c, const CubeRay& r, double T)
    {
        if (!(have_ && r.tIn == tIn_ && r.tOut == tOut_)) {
            LinearSpan s = linearSpan(c, r);
            if (have_ && r.tIn == tOut_ && last_.valid && s.valid) {
                s.fIn = last_.fOut;
                s.rangeIn = last_.rangeOut;
            }
            last_ = s;
        }
        have_ = true;
        tIn_ = r.tIn;
        tOut_ = r.tOut;
        return linearHits(last_, r, T);
    }
    const LinearSpan& last() const { return last_; }

  private:
    bool have_ = false;
    double tIn_ = 0, tOut_ = 0;
    LinearSpan last_;
};

TEST(LinearFinder, LazyCornerRangesAndValueBoundsGiveTheEagerFindersHitsBitForBit)
{
    // Integer CT-like values with T on them (faces, edges and corners at T,
    // where an end's own range decides its side), and values an ulp or two
    // either side of T. Rays cross a 5^3 block of cubes; the spans are the
    // slab intervals, from one plane-time formula so adjacent cubes share
    // their t exactly (the carry), some cubes dropped (a gap) and some asked
    // again for a second threshold (the same span twice).
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(0, 1);
    constexpr int N = 5;
    long hits = 0, endsAtT = 0, carried = 0, wideRefined = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const double T = trial % 2 ? 2.0 : 1.0;
        const float nearT[4] = {float(T), std::nextafter(float(T), 0.0f), std::nextafter(float(T), 9.0f),
                                float(T) + 1};
        std::vector<float> field((N + 1) * (N + 1) * (N + 1));
        for (float& v : field) v = trial % 3 == 0 ? nearT[rng() % 4] : float(rng() % 4);
        const auto at = [&](int x, int y, int z) {
            return field[std::size_t((z * (N + 1) + y) * (N + 1) + x)];
        };
        // Axis-aligned and lattice-diagonal directions as well as random ones.
        V3 o(-1, u(rng) * N, u(rng) * N), d(1, 0, 0);
        if (trial % 4 == 1) d = V3(1, 1, 0), o = V3(-1, double(rng() % N) - 0.5, 2.0);
        if (trial % 4 == 2) d = V3(1, u(rng) - 0.5, u(rng) - 0.5);
        if (trial % 4 == 3) o = V3(-1, double(rng() % N), double(rng() % N));
        struct Span {
            int x, y, z;
            double tIn, tOut;
        };
        std::vector<Span> spans;
        const auto plane = [&](int a, int p) { return (double(p) - o[a]) / d[a]; };
        for (int z = 0; z < N; ++z)
            for (int y = 0; y < N; ++y)
                for (int x = 0; x < N; ++x) {
                    const int c[3] = {x, y, z};
                    double t0 = -INFINITY, t1 = INFINITY;
                    for (int a = 0; a < 3; ++a) {
                        if (d[a] == 0) {
                            if (!(o[a] >= c[a] && o[a] < c[a] + 1)) t1 = -INFINITY;
                            continue;
                        }
                        const double e = plane(a, d[a] > 0 ? c[a] : c[a] + 1);
                        const double l = plane(a, d[a] > 0 ? c[a] + 1 : c[a]);
                        t0 = std::max(t0, e);
                        t1 = std::min(t1, l);
                    }
                    if (t0 < t1) spans.push_back({x, y, z, t0, t1});
                }
        std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.tIn < b.tIn; });
        LinearFinder lazy;
        EagerFinder eager;
        // The same finder given bounds on the values (a volume's): the
        // field's own, and far wider ones, under whose tolerance (64 ulps of
        // 1e9, 1.4e-5) the ends a float ulp from T fall too, and read their
        // own corners.
        LinearFinder bounded, wide;
        const auto [lo, hi] = std::minmax_element(field.begin(), field.end());
        bounded.setValueBounds(*lo, *hi);
        wide.setValueBounds(-1e9, 1e9);
        lazy.beginRay();
        eager.beginRay();
        bounded.beginRay();
        wide.beginRay();
        for (const Span& s : spans) {
            if (rng() % 6 == 0) continue;  // a gap: the traversal skipped this cube
            CubeCorners c;
            for (int b = 0; b < 8; ++b)
                c.v[b] = at(s.x + (b & 1), s.y + ((b >> 1) & 1), s.z + ((b >> 2) & 1));
            const CubeRay r{o - V3(s.x, s.y, s.z), d, s.tIn, s.tOut};
            for (const double t : {T, rng() % 3 == 0 ? T + 1 : T}) {
                const CubeHits a = lazy.find(c, r, t), b = eager.find(c, r, t);
                for (LinearFinder* f : {&bounded, &wide}) {
                    const CubeHits h = f->find(c, r, t);
                    ASSERT_EQ(h.size(), b.size()) << "trial " << trial << " (bounds)";
                    for (int i = 0; i < h.size(); ++i) {
                        ASSERT_EQ(h[i].t, b[i].t) << "trial " << trial << " (bounds)";
                        ASSERT_EQ(h[i].kind, b[i].kind) << "trial " << trial << " (bounds)";
                        for (int k = 0; k < 3; ++k)
                            ASSERT_EQ(h[i].point[k], b[i].point[k]) << "trial " << trial;
                    }
                }
                const LinearSpan& e = eager.last();
                if (e.valid)
                    for (const double f : {e.fIn, e.fOut})
                        wideRefined += f != t && std::abs(f - t) <= EndRange{-1e9, 1e9}.tolerance(t);
                if (e.valid) {
                    endsAtT += sideOf(e.fIn - t, e.rangeIn.tolerance(t)) == Side::AtT;
                    endsAtT += sideOf(e.fOut - t, e.rangeOut.tolerance(t)) == Side::AtT;
                }
                ASSERT_EQ(a.size(), b.size()) << "trial " << trial << " " << testing::describe(c, t, r);
                for (int i = 0; i < a.size(); ++i) {
                    ASSERT_EQ(a[i].t, b[i].t) << "trial " << trial;
                    ASSERT_EQ(a[i].kind, b[i].kind) << "trial " << trial;
                    for (int k = 0; k < 3; ++k) ASSERT_EQ(a[i].point[k], b[i].point[k]) << "trial " << trial;
                    ++hits;
                }
            }
        }
        carried += lazy.carried();
    }
    EXPECT_GT(hits, 1000);
    EXPECT_GT(endsAtT, 1000);  // the lazy path's own-range reads were exercised
    EXPECT_GT(carried, 1000);
    EXPECT_GT(wideRefined, 1000);  // the wide bounds' own-range reads were exercised
}

}  // namespace
}  // namespace isocut
