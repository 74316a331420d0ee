#include "shade/colour_map.h"

#include "util/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace isocut {
namespace {

TEST(ColourMap, ViridisEndpointsArePublishedValues)
{
    EXPECT_EQ(toRgb8(colourMap(ColourMapId::Viridis, 0.0f)), (Rgb8{0x44, 0x01, 0x54}));
    EXPECT_EQ(toRgb8(colourMap(ColourMapId::Viridis, 1.0f)), (Rgb8{0xfd, 0xe7, 0x25}));
    // The classic five-class viridis (#3b528b #21918c #5ec962 between the ends)
    // sits at matplotlib's lookup indices for 0.25, 0.5, 0.75 (int(t * 256)).
    const ColourTable& t = colourTable(ColourMapId::Viridis);
    EXPECT_EQ(toRgb8(t[64]), (Rgb8{0x3b, 0x52, 0x8b}));
    EXPECT_EQ(toRgb8(t[128]), (Rgb8{0x21, 0x91, 0x8c}));
    EXPECT_EQ(toRgb8(t[192]), (Rgb8{0x5e, 0xc9, 0x62}));
}

TEST(ColourMap, ViridisLuminanceIncreasesMonotonically)
{
    const ColourTable& t = colourTable(ColourMapId::Viridis);
    for (int k = 1; k < 256; ++k) EXPECT_GT(luminance(t[k]), luminance(t[k - 1])) << k;
    for (int k = 1; k <= 1000; ++k)
        EXPECT_GE(luminance(colourMap(ColourMapId::Viridis, k / 1000.0f)),
                  luminance(colourMap(ColourMapId::Viridis, (k - 1) / 1000.0f)));
}

TEST(ColourMap, GrayIsLinear)
{
    for (int k = 0; k < 256; ++k)
        EXPECT_EQ(toRgb8(colourMap(ColourMapId::Gray, k / 255.0f)),
                  (Rgb8{std::uint8_t(k), std::uint8_t(k), std::uint8_t(k)}));
    for (int k = 0; k <= 997; ++k) {
        const float t = k / 997.0f;
        const Rgb c = colourMap(ColourMapId::Gray, t);
        EXPECT_NEAR(c.r, t, 1e-6f);
        EXPECT_EQ(c.r, c.g);
        EXPECT_EQ(c.g, c.b);
    }
}

TEST(ColourMap, HotAndCoolwarmEndpoints)
{
    EXPECT_EQ(toRgb8(colourMap(ColourMapId::Hot, 0.0f)), (Rgb8{11, 0, 0}));
    EXPECT_EQ(toRgb8(colourMap(ColourMapId::Hot, 1.0f)), (Rgb8{255, 255, 255}));
    // Red saturates before green, green before blue.
    EXPECT_EQ(toRgb8(colourMap(ColourMapId::Hot, 0.5f)).r, 255);
    EXPECT_EQ(toRgb8(colourMap(ColourMapId::Hot, 0.5f)).b, 0);
    // Moreland's endpoints (59, 76, 192) and (180, 4, 38) and grey centre.
    EXPECT_EQ(toRgb8(colourMap(ColourMapId::Coolwarm, 0.0f)), (Rgb8{59, 76, 192}));
    EXPECT_EQ(toRgb8(colourMap(ColourMapId::Coolwarm, 1.0f)), (Rgb8{180, 4, 38}));
    const Rgb mid = colourMap(ColourMapId::Coolwarm, 0.5f);
    EXPECT_NEAR(mid.r, 0.8654f, 0.01f);
    EXPECT_NEAR(mid.g, 0.8654f, 0.01f);
    EXPECT_NEAR(mid.b, 0.8654f, 0.01f);
}

TEST(ColourMap, InterpolatesBetweenEntriesAndClamps)
{
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (ColourMapId id : kColourMaps) {
        const ColourTable& t = colourTable(id);
        EXPECT_EQ(colourMap(id, 10.0f / 255.0f), t[10]);
        const Rgb half = colourMap(id, 10.5f / 255.0f);
        EXPECT_NEAR(half.g, 0.5f * (t[10].g + t[11].g), 1e-6f);
        EXPECT_EQ(colourMap(id, -3.0f), t[0]);
        EXPECT_EQ(colourMap(id, 3.0f), t[255]);
        EXPECT_EQ(colourMap(id, nan), t[0]);
        for (const Rgb& c : t) {
            EXPECT_TRUE(c.r >= 0.0f && c.r <= 1.0f && c.g >= 0.0f && c.g <= 1.0f && c.b >= 0.0f &&
                        c.b <= 1.0f);
        }
    }
}

TEST(ColourMap, ValueRangeMapsClampsAndNeverGivesNaN)
{
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const ValueRange r{100.0f, 300.0f};
    EXPECT_EQ(r.toUnit(100.0f), 0.0f);
    EXPECT_EQ(r.toUnit(300.0f), 1.0f);
    EXPECT_FLOAT_EQ(r.toUnit(150.0f), 0.25f);
    EXPECT_EQ(r.toUnit(-5.0f), 0.0f);
    EXPECT_EQ(r.toUnit(1e9f), 1.0f);
    EXPECT_EQ(r.toUnit(nan), 0.0f);
    EXPECT_EQ(r.toUnit(inf), 1.0f);
    EXPECT_EQ(r.toUnit(-inf), 0.0f);
    const ValueRange reversed{1.0f, 0.0f};
    EXPECT_FLOAT_EQ(reversed.toUnit(0.25f), 0.75f);
    const ValueRange step{2.0f, 2.0f};
    EXPECT_EQ(step.toUnit(2.0f), 0.0f);
    EXPECT_EQ(step.toUnit(2.5f), 1.0f);
    EXPECT_EQ(colourMap(ColourMapId::Viridis, r, nan), colourTable(ColourMapId::Viridis)[0]);
}

TEST(ColourMap, NamesParseAndUnknownNamesListTheValidOnes)
{
    for (ColourMapId id : kColourMaps) EXPECT_EQ(parseColourMap(colourMapName(id)), id);
    try {
        parseColourMap("jet");
        FAIL() << "jet parsed";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'jet'"), std::string::npos) << m;
        for (const char* name : {"viridis", "gray", "hot", "coolwarm"})
            EXPECT_NE(m.find(name), std::string::npos) << m;
    }
    EXPECT_THROW(parseColourMap("Viridis"), Error);
    EXPECT_THROW(parseColourMap(""), Error);
}

}  // namespace
}  // namespace isocut
