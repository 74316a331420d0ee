#include "shade/shade_table.h"

#include <gtest/gtest.h>

#include <array>

namespace isocut {
namespace {

TEST(ShadeTable, EqualsShadePixelForEveryIntensityAndSurface)
{
    const std::array<Rgb8, 3> colours{Rgb8{255, 255, 255}, Rgb8{0, 1, 2}, Rgb8{200, 127, 128}};
    const Rgb8 other{17, 99, 254};
    const ShadeTable table(colours, other);
    for (int q = 0; q < 256; ++q) {
        for (int s = 0; s < 3; ++s)
            EXPECT_EQ(table(s, std::uint8_t(q)), shadePixel(colours[std::size_t(s)], std::uint8_t(q)))
                << "surface " << s << " q " << q;
        // Surface ids beyond the list read the fallback colour.
        EXPECT_EQ(table(3, std::uint8_t(q)), shadePixel(other, std::uint8_t(q)));
        EXPECT_EQ(table(63, std::uint8_t(q)), shadePixel(other, std::uint8_t(q)));
    }
}

TEST(ShadeTable, NoColoursMeansEverySurfaceIsTheFallback)
{
    const ShadeTable table({}, Rgb8{10, 20, 30});
    EXPECT_EQ(table(0, 255), (Rgb8{10, 20, 30}));
    EXPECT_EQ(table(5, 0), (Rgb8{0, 0, 0}));
}

}  // namespace
}  // namespace isocut
