#include "shade/oct_normal.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace isocut {
namespace {

double angleDegrees(glm::dvec3 a, glm::dvec3 b)
{
    // atan2 of |cross| and dot keeps precision at tiny angles, where acos does not.
    return glm::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

TEST(OctNormal, MaxAngularErrorOverAMillionRandomVectorsIsBelowTheBound)
{
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g;
    double worst = 0.0;
    for (int k = 0; k < 1000000; ++k) {
        glm::dvec3 v(g(rng), g(rng), g(rng));
        if (glm::length(v) < 1e-9) continue;
        const glm::vec3 n(glm::normalize(v));
        const glm::vec3 d = decodeOctNormal(encodeOctNormal(n));
        worst = std::max(worst, angleDegrees(glm::dvec3(n), glm::dvec3(d)));
    }
    std::printf("octahedral 2x16 bit: max angular error %.6f degrees (bound %.4f)\n", worst,
                kOctNormalMaxErrorDegrees);
    EXPECT_LT(worst, kOctNormalMaxErrorDegrees);
    EXPECT_LT(kOctNormalMaxErrorDegrees, 0.01);
    // The bound is not vacuous: quantization does move vectors.
    EXPECT_GT(worst, kOctNormalMaxErrorDegrees / 4.0);
}

TEST(OctNormal, AxesAreExact)
{
    const glm::vec3 axes[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (glm::vec3 a : axes) {
        EXPECT_EQ(decodeOctNormal(encodeOctNormal(a)), a) << a.x << " " << a.y << " " << a.z;
        EXPECT_EQ(decodeOctNormal(encodeOctNormal(a * 7.5f)), a);
    }
    EXPECT_NE(encodeOctNormal({0, 0, 1}), encodeOctNormal({0, 0, -1}));
}

TEST(OctNormal, DegenerateInputGivesPlusZ)
{
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const glm::vec3 plusZ(0, 0, 1);
    for (glm::vec3 bad :
         {glm::vec3(0.0f), glm::vec3(nan, 0, 0), glm::vec3(0, inf, 0), glm::vec3(-0.0f), glm::vec3(nan)})
        EXPECT_EQ(decodeOctNormal(encodeOctNormal(bad)), plusZ);
    // Tiny but non-zero vectors keep their direction.
    EXPECT_EQ(decodeOctNormal(encodeOctNormal({1e-30f, 0, 0})), glm::vec3(1, 0, 0));
}

TEST(OctNormal, EveryCodeDecodesToAUnitVectorAndReencodesStably)
{
    std::mt19937 rng(5);
    for (int k = 0; k < 200000; ++k) {
        const std::uint32_t code = rng();
        const glm::vec3 d = decodeOctNormal(code);
        EXPECT_NEAR(glm::length(d), 1.0f, 1e-6f);
        // Re-encoding an encoded normal returns the same code (relighting
        // repeatedly does not drift).
        const std::uint32_t once = encodeOctNormal(d);
        EXPECT_EQ(encodeOctNormal(decodeOctNormal(once)), once);
    }
    for (std::uint32_t code : {0x80008000u, 0x7FFF7FFFu, 0x80007FFFu, 0xFFFFFFFFu})
        EXPECT_NEAR(glm::length(decodeOctNormal(code)), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace isocut
