#include "measure/measurement.h"

#include "util/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace isocut;

namespace {

Camera front64()
{
    Camera c;  // eye (0, 0, 5) looking at the origin, up +y, fov 30
    c.width = c.height = 64;
    return c;
}

bool isMeasure(const Rgb8Image& im, int x, int y)
{
    const std::uint8_t* p = im.pixel(x, y);
    return p[0] == kMeasureColour[0] && p[1] == kMeasureColour[1] && p[2] == kMeasureColour[2];
}

std::size_t changed(const Rgb8Image& im)
{
    std::size_t n = 0;
    for (std::uint8_t v : im.rgb) n += v != 0;
    return n;
}

}  // namespace

TEST(Measurement, LengthIsTheWorldDistance)
{
    MeasurementSpec m;
    m.a = glm::dvec3(1, 2, 3);
    m.b = glm::dvec3(4, 6, 15);
    EXPECT_DOUBLE_EQ(measuredLength(m), 13.0);
}

TEST(Measurement, DrawsTheSegmentAndItsEndsWhereThePerspectiveImagesThem)
{
    const Camera c = front64();
    Rgb8Image im(64, 64);
    MeasurementSpec m;
    m.a = glm::dvec3(-0.5, 0, 0);
    m.b = glm::dvec3(0.5, 0, 0);
    drawMeasurements(im, c, {m});
    // Written out: at distance 5 the half height is 5 tan 15 deg world units
    // over 32 pixels, so x = +-0.5 lands 0.5 * 32 / (5 tan 15) pixels from the centre.
    const double px = 0.5 * 32.0 / (5.0 * std::tan(15.0 * std::numbers::pi / 180.0));
    const int xa = int(std::floor(32.0 - px)), xb = int(std::floor(32.0 + px));
    for (int x = xa + 4; x <= xb - 4; ++x) EXPECT_TRUE(isMeasure(im, x, 32)) << x;  // between the ends
    for (int d = -2; d <= 2; ++d) {
        EXPECT_TRUE(isMeasure(im, xa + d, 32 + d));  // the end squares
        EXPECT_TRUE(isMeasure(im, xb + d, 32 - d));
    }
    EXPECT_FALSE(isMeasure(im, xa - 3, 32));  // their dark border
    EXPECT_NE(im.pixel(xa - 3, 32)[0], 0);
    EXPECT_EQ(im.pixel(32, 20)[0], 0);  // nothing off the segment
    EXPECT_EQ(im.pixel(xa - 4, 32)[0], 0);
    // One row of line plus two 7x7 squares.
    EXPECT_EQ(changed(im) / 3, std::size_t(xb - xa + 1 - 2 * 4 + 2 * 49));
}

TEST(Measurement, AnEndBehindTheEyeIsLeftOut)
{
    const Camera c = front64();
    Rgb8Image im(64, 64);
    MeasurementSpec m;
    m.a = glm::dvec3(0, 0, 0);
    m.b = glm::dvec3(0, 0, 9);  // behind the eye at z = 5
    drawMeasurements(im, c, {m});
    EXPECT_TRUE(isMeasure(im, 32, 32));
    EXPECT_EQ(changed(im) / 3, 49u);  // only a's square
}

TEST(Measurement, TheImageMustBeTheCamerasSize)
{
    Rgb8Image im(32, 64);
    EXPECT_THROW(drawMeasurements(im, front64(), {MeasurementSpec{}}), Error);
    drawMeasurements(im, front64(), {});  // nothing to draw: nothing checked
}
