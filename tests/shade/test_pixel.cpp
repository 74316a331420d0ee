// Intensity bytes and pixels: the one path cast images and buffer extraction share.
#include "shade/pixel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace isocut {
namespace {

TEST(Pixel, QuantizeDequantizeRoundTripsEveryByte)
{
    for (int q = 0; q < 256; ++q) EXPECT_EQ(quantizeIntensity(dequantizeIntensity(std::uint8_t(q))), q);
}

TEST(Pixel, QuantizeRoundsToNearestLevel)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < 100000; ++k) {
        const float i = u(rng);
        const std::uint8_t q = quantizeIntensity(i);
        EXPECT_LE(std::abs(dequantizeIntensity(q) - i), 0.5f / 255.0f + 1e-7f);
        EXPECT_EQ(q, std::lround(i * 255.0));
    }
    EXPECT_EQ(quantizeIntensity(-0.5f), 0);
    EXPECT_EQ(quantizeIntensity(7.0f), 255);
    EXPECT_EQ(quantizeIntensity(std::numeric_limits<float>::quiet_NaN()), 0);
    EXPECT_EQ(quantizeIntensity(std::numeric_limits<float>::infinity()), 255);
    EXPECT_EQ(dequantizeIntensity(0), 0.0f);
    EXPECT_EQ(dequantizeIntensity(255), 1.0f);
}

TEST(Pixel, ShadePixelIsSurfaceTimesIntensityRounded)
{
    for (int s = 0; s < 256; s += 3)
        for (int q = 0; q < 256; ++q) {
            const Rgb8 px = shadePixel(Rgb8{std::uint8_t(s), 0, 255}, std::uint8_t(q));
            EXPECT_EQ(px.r, std::lround(s * q / 255.0)) << s << " " << q;
            EXPECT_EQ(px.g, 0);
            EXPECT_EQ(px.b, q);
        }
    // The float overload goes through the surface colour's bytes.
    const Rgb surface{0.9f, 0.85f, 0.75f};
    EXPECT_EQ(shadePixel(surface, 255), toRgb8(surface));
    EXPECT_EQ(shadePixel(surface, 0), (Rgb8{0, 0, 0}));
    EXPECT_EQ(shadePixel(surface, 200), shadePixel(toRgb8(surface), 200));
    EXPECT_EQ(toRgb8(surface), (Rgb8{230, 217, 191}));
    EXPECT_EQ(toRgb8({-1.0f, 2.0f, std::numeric_limits<float>::quiet_NaN()}), (Rgb8{0, 255, 0}));
}

}  // namespace
}  // namespace isocut
