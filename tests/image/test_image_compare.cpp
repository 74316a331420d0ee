#include "image/image_compare.h"

#include "image/image_file.h"
#include "support/test_support.h"
#include "util/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace isocut {
namespace {

Rgb8Image ramp(int w, int h)
{
    Rgb8Image img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = img.pixel(x, y);
            p[0] = std::uint8_t(x * 7);
            p[1] = std::uint8_t(y * 11);
            p[2] = std::uint8_t(x + y);
        }
    return img;
}

TEST(ImageCompare, IdenticalImagesHaveNoDifference)
{
    const Rgb8Image a = ramp(10, 6);
    const ImageDifference d = compareImages(a, a);
    EXPECT_TRUE(d.identical());
    EXPECT_EQ(d.pixels, 60u);
    EXPECT_EQ(d.pixelsOverTolerance, 0u);
    EXPECT_EQ(d.meanAbsAll, 0.0);
}

TEST(ImageCompare, ReportsPerChannelMaxMeanAndCountOverTolerance)
{
    const Rgb8Image a = ramp(10, 6);
    Rgb8Image b = a;
    b.pixel(3, 2)[0] += 5;  // red off by 5
    b.pixel(7, 5)[2] -= 2;  // blue off by 2
    b.pixel(0, 0)[1] += 1;  // green off by 1
    const ImageDifference d = compareImages(a, b, 1);
    EXPECT_EQ(d.maxAbs, (std::vector<double>{5.0, 1.0, 2.0}));
    EXPECT_DOUBLE_EQ(d.meanAbs[0], 5.0 / 60.0);
    EXPECT_DOUBLE_EQ(d.meanAbs[2], 2.0 / 60.0);
    EXPECT_DOUBLE_EQ(d.meanAbsAll, 8.0 / 180.0);
    EXPECT_EQ(d.maxAbsAll(), 5.0);
    EXPECT_EQ(d.pixelsOverTolerance, 2u);  // differing by 1 is within tolerance 1
    EXPECT_EQ(compareImages(a, b, 0).pixelsOverTolerance, 3u);
    EXPECT_EQ(compareImages(a, b, 5).pixelsOverTolerance, 0u);
    // Symmetric.
    EXPECT_EQ(compareImages(b, a, 1).maxAbs, d.maxAbs);
}

TEST(ImageCompare, DifferentSizesAreAnError)
{
    try {
        compareImages(ramp(10, 6), ramp(6, 10));
        FAIL();
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("10x6x3"), std::string::npos) << m;
        EXPECT_NE(m.find("6x10x3"), std::string::npos) << m;
    }
    EXPECT_THROW(compareImages(FloatImage::depth(2, 2), FloatImage(2, 2, {"Z", "Y"})), Error);
}

TEST(ImageCompare, FloatImagesTreatMatchingInfinitiesAsEqual)
{
    const float inf = std::numeric_limits<float>::infinity();
    FloatImage a = FloatImage::depth(4, 4);
    FloatImage b = a;
    EXPECT_TRUE(compareImages(a, b).identical());
    a.at(1, 1) = 3.0f;
    b.at(1, 1) = 3.5f;
    ImageDifference d = compareImages(a, b, 0.25);
    EXPECT_DOUBLE_EQ(d.maxAbs[0], 0.5);
    EXPECT_EQ(d.pixelsOverTolerance, 1u);
    EXPECT_EQ(compareImages(a, b, 0.5).pixelsOverTolerance, 0u);
    b.at(2, 2) = 1.0f;  // a hit where a has none
    d = compareImages(a, b, 0.5);
    EXPECT_EQ(d.maxAbs[0], inf);
    EXPECT_EQ(d.pixelsOverTolerance, 1u);
    a.at(3, 3) = b.at(3, 3) = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(compareImages(a, b, 0.5).pixelsOverTolerance, 1u);
}

TEST(ImageCompare, DifferenceImageShowsScaledAbsoluteDifference)
{
    const Rgb8Image a = ramp(5, 4);
    Rgb8Image b = a;
    b.pixel(1, 2)[0] = std::uint8_t(a.pixel(1, 2)[0] + 3);
    b.pixel(4, 3)[1] = std::uint8_t(a.pixel(4, 3)[1] - 100);
    const Rgb8Image d = differenceImage(a, b, 10);
    EXPECT_EQ(d.pixel(1, 2)[0], 30);
    EXPECT_EQ(d.pixel(4, 3)[1], 255);  // 1000 clamps
    std::size_t nonzero = 0;
    for (std::uint8_t v : d.rgb) nonzero += v != 0;
    EXPECT_EQ(nonzero, 2u);

    const auto dir = testing::scratchDir();
    writeDifferencePng(dir / "diff.png", a, b, 10);
    EXPECT_EQ(readRgb8(dir / "diff.png").rgb, d.rgb);
}

}  // namespace
}  // namespace isocut
