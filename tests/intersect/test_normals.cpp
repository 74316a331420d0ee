// Gradients and normals: the analytic trilinear gradient against numerical
// differences, the paper's gradient on fields where it is exact, border
// handling, and the fallbacks that keep normals finite.
#include "intersect/normals.h"
#include "intersect_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace isocut {
namespace {

using testing::V3;

TEST(TrilinearGradient, MatchesCentralDifferencesOfTheInterpolant)
{
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (testing::Field f : testing::kAllFields) {
        for (int i = 0; i < 2000; ++i) {
            CubeCorners c;
            double T = 0;
            testing::randomCorners(rng, f, c, T);
            const V3 p(u(rng), u(rng), u(rng));
            const V3 g = trilinearGradient(c, p);
            // The interpolant is linear along each axis, so a central
            // difference of any width is exact up to rounding.
            const double h = 0.25, scale = std::max(1.0, testing::valueScale(c, T) + std::abs(T));
            for (int a = 0; a < 3; ++a) {
                V3 lo = p, hi = p;
                lo[a] -= h;
                hi[a] += h;
                const double numeric = (trilinear(c, hi) - trilinear(c, lo)) / (2 * h);
                ASSERT_NEAR(g[a], numeric, 1e-12 * scale)
                    << "axis " << a << " " << testing::describe(c, T, CubeRay{p, {}, 0, 0});
            }
        }
    }
}

// F = a + b·x on the 4x4x4 neighbourhood of cube (5, 6, 7) of a volume.
CubeNeighbourhood linearField(double a, V3 b)
{
    CubeNeighbourhood n;
    for (int k = -1; k <= 2; ++k)
        for (int j = -1; j <= 2; ++j)
            for (int i = -1; i <= 2; ++i) n.at(i, j, k) = float(a + b.dot(V3(5 + i, 6 + j, 7 + k)));
    return n;
}

TEST(PaperGradient, ExactOnLinearFieldsWithAnyBorders)
{
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<int> coef(-8, 8), borders(0, 63);
    for (int i = 0; i < 5000; ++i) {
        // Small integer coefficients keep every voxel value exact in float.
        const V3 b(coef(rng), coef(rng), coef(rng));
        CubeNeighbourhood n = linearField(coef(rng), b);
        n.border = std::uint8_t(borders(rng));
        const V3 p(u(rng), u(rng), u(rng));
        const V3 g = paperGradient(n, p);
        for (int a = 0; a < 3; ++a) ASSERT_NEAR(g[a], b[a], 1e-12) << "border " << int(n.border);
        const V3 normal = surfaceNormal(g, V3(0, 0, 1));
        if (b.length() > 0) {
            const V3 expected = -b / b.length();
            for (int a = 0; a < 3; ++a) ASSERT_NEAR(normal[a], expected[a], 1e-12);
        }
        // The analytic gradient of the cube's interpolant agrees on this field.
        const V3 t = trilinearGradient(n.corners(), p);
        for (int a = 0; a < 3; ++a) ASSERT_NEAR(t[a], b[a], 1e-12);
    }
}

TEST(PaperGradient, CentralInsideOneSidedAtBorders)
{
    // F = x² along x: central (F(x+1) − F(x−1)) / 2 = 2x exactly; at a low
    // border corner x = 0 the forward difference F(1) − F(0) = 1; at a high
    // border corner x = 1 the backward one F(1) − F(0) = 1 too.
    CubeNeighbourhood n;
    for (int k = -1; k <= 2; ++k)
        for (int j = -1; j <= 2; ++j)
            for (int i = -1; i <= 2; ++i) n.at(i, j, k) = float(i * i);
    EXPECT_NEAR(paperGradient(n, V3(0, 0.3, 0.7)).x(), 0.0, 1e-12);  // 2·0
    EXPECT_NEAR(paperGradient(n, V3(1, 0.3, 0.7)).x(), 2.0, 1e-12);  // 2·1
    EXPECT_NEAR(paperGradient(n, V3(0.5, 0.3, 0.7)).x(), 1.0, 1e-12);

    // Values beyond a border side are never read: make them NaN.
    for (int k = -1; k <= 2; ++k)
        for (int j = -1; j <= 2; ++j) n.at(-1, j, k) = n.at(2, j, k) = NAN;
    n.border = BorderLowX | BorderHighX;
    const V3 g0 = paperGradient(n, V3(0, 0.3, 0.7));
    const V3 g1 = paperGradient(n, V3(1, 0.3, 0.7));
    EXPECT_EQ(g0.x(), 1.0);
    EXPECT_EQ(g1.x(), 1.0);
    for (int a = 0; a < 3; ++a) EXPECT_TRUE(std::isfinite(g0[a]) && std::isfinite(g1[a]));
    EXPECT_EQ(g0.y(), 0.0);
    EXPECT_EQ(g0.z(), 0.0);
}

TEST(SurfaceNormal, FiniteUnitNormalsWhenTheGradientVanishes)
{
    // A constant cube: both gradients are zero; the normal faces the ray back.
    CubeNeighbourhood flat = linearField(42, V3(0, 0, 0));
    const V3 dir(0.2, -3, 1e-30);
    for (const V3 g :
         {paperGradient(flat, V3(0.5, 0.5, 0.5)), trilinearGradient(flat.corners(), V3(0.1, 0.2, 0.3))}) {
        EXPECT_EQ(g, V3(0, 0, 0));
        const V3 n = surfaceNormal(g, dir);
        EXPECT_NEAR(n.length(), 1.0, 1e-15);
        const V3 back = -dir / dir.length();
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(n[a], back[a], 1e-15);
    }
    // Degenerate everything: still a unit vector.
    EXPECT_EQ(surfaceNormal(V3(0, 0, 0), V3(0, 0, 0)), V3(0, 0, 1));
    EXPECT_EQ(surfaceNormal(V3(NAN, 0, 0), V3(INFINITY, 0, 0)), V3(0, 0, 1));
    // Extreme scales normalise without under- or overflow.
    for (double s : {4.9406564584124654e-324, 1e-310, 1e-200, 1e200, 1e308}) {
        const V3 n = surfaceNormal(V3(s, -s, 0), V3(1, 0, 0));
        EXPECT_NEAR(n.x(), -std::sqrt(0.5), 1e-15) << s;
        EXPECT_NEAR(n.y(), std::sqrt(0.5), 1e-15) << s;
        EXPECT_EQ(n.z(), 0.0);
    }
}

TEST(WorldNormal, DividesBySpacing)
{
    // A world-space field F = w·x_world with x_world = spacing * index has
    // index gradient w * spacing; the world normal must be w's direction.
    const V3 spacing(1, 1, 2);  // CThead-like
    const V3 w(0.3, -1, 0.5);
    const V3 indexGrad(w.x() * spacing.x(), w.y() * spacing.y(), w.z() * spacing.z());
    const V3 n = worldNormal(surfaceNormal(indexGrad, V3(0, 0, 1)), spacing);
    const V3 expected = -w / w.length();
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(n[a], expected[a], 1e-12);
    EXPECT_NEAR(worldNormal(V3(0, 0, 0), spacing).length(), 1.0, 1e-15);
}

}  // namespace
}  // namespace isocut
