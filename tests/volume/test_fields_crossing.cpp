// firstCrossing / bracketedCrossing / signChangeRoots: where a ray first
// crosses a field's level set.
#include "volume/any_field.h"
#include "volume/generate_spec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace isocut {
namespace {

struct Rng {
    std::mt19937_64 e;
    explicit Rng(std::uint64_t seed) : e(seed) {}
    double uniform(double lo, double hi) { return lo + (hi - lo) * double(e() >> 11) * 0x1.0p-53; }
    Vec3d unit()
    {
        while (true) {
            const Vec3d v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
            const double l = v.length();
            if (l > 0.1 && l <= 1.0) return v * (1.0 / l);
        }
    }
};

TEST(SignChangeRoots, FindsSimpleRootsAndSkipsTouches)
{
    // (t-1)(t-2)(t-3) = t^3 - 6t^2 + 11t - 6
    const std::vector<double> cubic{-6, 11, -6, 1};
    auto r = signChangeRoots(cubic, 0.0, 10.0);
    ASSERT_EQ(r.size(), 3u);
    EXPECT_NEAR(r[0], 1.0, 1e-14);
    EXPECT_NEAR(r[1], 2.0, 1e-14);
    EXPECT_NEAR(r[2], 3.0, 1e-14);
    r = signChangeRoots(cubic, 1.5, 2.5);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_NEAR(r[0], 2.0, 1e-14);
    // (t-1)^2 (t-2) = t^3 - 4t^2 + 5t - 2: the double root is a touch.
    r = signChangeRoots(std::vector<double>{-2, 5, -4, 1}, -5.0, 5.0);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_NEAR(r[0], 2.0, 1e-14);
    // Zero leading coefficients reduce the degree: 2t - 1.
    r = signChangeRoots(std::vector<double>{-1, 2, 0, 0, 0}, -5.0, 5.0);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_NEAR(r[0], 0.5, 1e-15);
    EXPECT_TRUE(signChangeRoots(std::vector<double>{1, 0, 1}, -5.0, 5.0).empty());  // t^2 + 1
    // A quartic with four roots 0.01 apart, (t-a)(t-b)(t-c)(t-d): coefficient
    // rounding moves them by ~1e-17 / |p'| ~ 1e-11.
    const double q[4] = {0.3, 0.31, 0.32, 0.33};
    std::vector<double> c{1.0};
    for (double root : q) {
        std::vector<double> next(c.size() + 1, 0.0);
        for (std::size_t i = 0; i < c.size(); ++i) {
            next[i + 1] += c[i];
            next[i] -= root * c[i];
        }
        c = next;
    }
    r = signChangeRoots(c, 0.0, 1.0);
    ASSERT_EQ(r.size(), 4u);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(r[i], q[i], 1e-9);
}

TEST(FirstCrossing, ClosedFormCasesOnAxisRays)
{
    const Vec3d x(1, 0, 0);
    const SphereField s;
    EXPECT_NEAR(firstCrossing(s, Vec3d(-2, 0, 0), x, 0, 10, 0.0), 2.0 - s.radius, 1e-14);
    EXPECT_NEAR(firstCrossing(s, Vec3d(-2, 0, 0), x, 0, 10, 0.25), 2.0 - (s.radius - 0.25), 1e-14);
    EXPECT_NEAR(firstCrossing(s, Vec3d(0, 0, 0), x, 0, 10, 0.0), s.radius, 1e-14);  // from inside
    EXPECT_EQ(firstCrossing(s, Vec3d(-2, 0, 0), x, 0, 1.0, 0.0), kNoCrossing);      // stops short
    EXPECT_EQ(firstCrossing(s, Vec3d(-2, 0, 0), x, 0, 10, s.radius), kNoCrossing);  // empty level set
    // A non-unit direction: t is the ray parameter, not a length.
    EXPECT_NEAR(firstCrossing(s, Vec3d(-2, 0, 0), x * 2.0, 0, 10, 0.0), (2.0 - s.radius) / 2.0, 1e-14);

    const TorusField t;
    EXPECT_NEAR(firstCrossing(t, Vec3d(-2, 0, 0), x, 0, 10, 0.0), 2.0 - t.R - t.r, 1e-12);
    EXPECT_NEAR(firstCrossing(t, Vec3d(0, 0, 0), x, 0, 10, 0.0), t.R - t.r, 1e-12);         // from the hole
    EXPECT_EQ(firstCrossing(t, Vec3d(0, 0, -2), Vec3d(0, 0, 1), 0, 10, 0.0), kNoCrossing);  // down the axis
    EXPECT_NEAR(firstCrossing(t, Vec3d(t.R, 0, -2), Vec3d(0, 0, 1), 0, 10, 0.0), 2.0 - t.r, 1e-12);
    // A spindle level set (tube radius above R), including the ray down the
    // axis where the squared equation only touches zero.
    const double Tspindle = t.r - 0.8;  // tube radius 0.8 > R = 0.6
    EXPECT_NEAR(firstCrossing(t, Vec3d(-3, 0, 0), x, 0, 10, Tspindle), 3.0 - (t.R + 0.8), 1e-12);
    EXPECT_NEAR(firstCrossing(t, Vec3d(0, 0, -3), Vec3d(0, 0, 1), 0, 10, Tspindle),
                3.0 - std::sqrt(0.8 * 0.8 - t.R * t.R), 1e-12);

    const NestedSpheresField n;
    EXPECT_NEAR(firstCrossing(n, Vec3d(-2, 0, 0), x, 0, 10, 0.0), 2.0 - n.outer, 1e-14);
    EXPECT_NEAR(firstCrossing(n, Vec3d(0, 0, 0), x, 0, 10, 0.0), n.inner, 1e-14);
    EXPECT_NEAR(firstCrossing(n, Vec3d(0.5, 0, 0), x, 0, 10, 0.0), n.shellInner - 0.5, 1e-14);

    const SaddleField sd;  // x*y - c z along z at (1, 2): 2 - c z = 0
    EXPECT_NEAR(firstCrossing(sd, Vec3d(1, 2, -10), Vec3d(0, 0, 1), 0, 30, 0.0), 10.0 + 2.0 / sd.c, 1e-12);
}

// A fine scan of [tMin, t) finds no change of inside-ness: t is the first.
void expectNoEarlierChange(const Field& f, Vec3d o, Vec3d d, double tMin, double t, double T, double step)
{
    const bool in0 = fieldValue(f, o + d * tMin) > T;
    const int n = int(std::ceil((t - tMin) / step));
    for (int i = 1; i < n; ++i) {
        const double s = tMin + (t - tMin) * i / n;
        ASSERT_EQ(fieldValue(f, o + d * s) > T, in0)
            << fieldName(f) << ": side changes at " << s << " < " << t;
    }
}

TEST(FirstCrossing, RandomRaysForEveryField)
{
    Rng rng(2024);
    for (const auto& name : generatorNames()) {
        const GeneratorSpec spec = parseGeneratorSpec(name);
        const Field& f = spec.field;
        const Bounds b = spec.grid.bounds;
        const Vec3d size = b.max - b.min;
        const double step = std::visit([](const auto& g) { return g.crossingStep(); }, f);
        int hits = 0, grazes = 0;
        const int rays = 300;
        for (int r = 0; r < rays; ++r) {
            // Origins in the bounds grown by half, directions of length 0.5 to 2.
            const Vec3d o(b.min[0] - 0.25 * size[0] + 1.5 * size[0] * rng.uniform(0, 1),
                          b.min[1] - 0.25 * size[1] + 1.5 * size[1] * rng.uniform(0, 1),
                          b.min[2] - 0.25 * size[2] + 1.5 * size[2] * rng.uniform(0, 1));
            const Vec3d d = rng.unit() * rng.uniform(0.5, 2.0);
            const double tMin = rng.uniform(0.0, 0.1), tMax = 2.0 * size.length() / d.length();
            const double T = spec.threshold;
            const double t = firstCrossing(f, o, d, tMin, tMax, T);
            const double tb = bracketedCrossing(f, o, d, tMin, tMax, T);
            if (hasExactCrossing(f)) {
                // Two independent methods: closed form / polynomial roots against
                // marching + bisection. They may differ only where the exact
                // crossing starts a chord shorter than the marching step.
                if (t != tb && !(std::abs(tb - t) <= 1e-9)) {
                    ASSERT_LT(t, tb) << name << ": bracketing found " << tb << " before exact " << t;
                    const double t2 = firstCrossing(f, o, d, t + 1e-9, tMax, T);
                    ASSERT_LT((t2 - t) * d.length(), step) << name << ": missed a long chord at " << t;
                    ++grazes;
                }
            }
            if (t == kNoCrossing) {
                expectNoEarlierChange(f, o, d, tMin, tMax, T, step / 8 / d.length());
                continue;
            }
            ++hits;
            ASSERT_GE(t, tMin);
            ASSERT_LE(t, tMax);
            const Vec3d p = o + d * t;
            EXPECT_NEAR(fieldValue(f, p), T, 1e-7) << name << " at t=" << t;
            // The side changes within 1e-9 of t (so t is accurate to 1e-9)...
            const bool in0 = fieldValue(f, o + d * tMin) > T;
            EXPECT_NE(fieldValue(f, o + d * (t + 1e-9)) > T, in0) << name << " at t=" << t;
            if (t - 1e-9 > tMin) {
                EXPECT_EQ(fieldValue(f, o + d * (t - 1e-9)) > T, in0) << name << " at t=" << t;
            }
            // ...and not anywhere before it.
            expectNoEarlierChange(f, o, d, tMin, t, T, step / 8 / d.length());
        }
        EXPECT_GT(hits, rays / 10) << name;
        EXPECT_LE(grazes, rays / 100) << name;
    }
}

}  // namespace
}  // namespace isocut
