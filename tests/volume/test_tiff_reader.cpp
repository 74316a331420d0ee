#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/tiff_reader.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <limits>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

constexpr int W = 5, H = 3;

std::vector<double> page(int k, double scale)
{
    std::vector<double> v;
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) v.push_back((i + 7 * j + 31 * k) * scale);
    return v;
}

ByteVec pixels(OIIO::TypeDesc fmt, const std::vector<double>& values)
{
    switch (fmt.basetype) {
    case OIIO::TypeDesc::UINT8:
        return encode<std::uint8_t>(values, nativeByteOrder());
    case OIIO::TypeDesc::UINT16:
        return encode<std::uint16_t>(values, nativeByteOrder());
    case OIIO::TypeDesc::INT16:
        return encode<std::int16_t>(values, nativeByteOrder());
    default:
        return encode<float>(values, nativeByteOrder());
    }
}

// One TIFF holding the given pages as subimages, written with OpenImageIO.
void writeTiff(const fs::path& path, const std::vector<std::vector<double>>& pages, OIIO::TypeDesc fmt,
               int width = W, int height = H, int channels = 1)
{
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out) << OIIO::geterror();
    const OIIO::ImageSpec spec(width, height, channels, fmt);
    std::vector<OIIO::ImageSpec> specs(pages.size(), spec);
    ASSERT_TRUE(out->open(path.string(), int(specs.size()), specs.data())) << out->geterror();
    for (std::size_t p = 0; p < pages.size(); ++p) {
        if (p) {
            ASSERT_TRUE(out->open(path.string(), spec, OIIO::ImageOutput::AppendSubimage)) << out->geterror();
        }
        std::vector<double> values = pages[p];
        values.resize(std::size_t(width) * height * channels, 0.0);
        const ByteVec buf = pixels(fmt, values);
        ASSERT_TRUE(out->write_image(fmt, buf.data())) << out->geterror();
    }
    ASSERT_TRUE(out->close());
}

void expectPages(const DenseVolume& v, int pages, double scale)
{
    ASSERT_EQ(v.dims, (std::array<int, 3>{W, H, pages}));
    for (int k = 0; k < pages; ++k) {
        const auto p = page(k, scale);
        for (int j = 0; j < H; ++j)
            for (int i = 0; i < W; ++i)
                ASSERT_EQ(v.at(i, j, k), float(p[j * W + i])) << i << "," << j << "," << k;
    }
}

TEST(TiffReader, MultiPage16BitKeepsIntegerValues)
{
    const fs::path file = scratchDir() / "m.tif";
    writeTiff(file, {page(0, 100), page(1, 100), page(2, 100)}, OIIO::TypeDesc::UINT16);
    const DenseVolume v = readTiffStack(tiffFiles(file), {1, 1, 3});
    expectPages(v, 3, 100);  // values up to ~11000: not normalised to [0,1]
    EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 1, 3}));
}

TEST(TiffReader, StackOfSinglePagesInNaturalNameOrder)
{
    const fs::path dir = scratchDir();
    // Written out of order; slice10 must come after slice9, not after slice1.
    for (int k : {10, 1, 9, 2, 3, 4, 5, 6, 7, 8, 0})
        writeTiff(dir / ("slice" + std::to_string(k) + ".tif"), {page(k, 1)}, OIIO::TypeDesc::UINT16);
    writeText(dir / "notes.txt", "not a slice");
    const auto files = tiffFiles(dir / "slice*.tif");
    ASSERT_EQ(files.size(), 11u);
    EXPECT_EQ(files[10].filename(), "slice10.tif");
    expectPages(readTiffStack(files), 11, 1);
    expectPages(readTiffStack(tiffFiles(dir)), 11, 1);  // the directory: its .tif files
}

TEST(TiffReader, FloatAnd8Bit)
{
    const fs::path dir = scratchDir();
    writeTiff(dir / "f.tiff", {page(0, 0.125), page(1, 0.125)}, OIIO::TypeDesc::FLOAT);
    expectPages(readTiffStack({dir / "f.tiff"}), 2, 0.125);
    writeTiff(dir / "b.tif", {page(0, 1), page(1, 1), page(2, 1), page(3, 1)}, OIIO::TypeDesc::UINT8);
    expectPages(readTiffStack({dir / "b.tif"}), 4, 1);
}

TEST(TiffReader, PageOfAnotherSizeIsNamed)
{
    const fs::path dir = scratchDir();
    writeTiff(dir / "a.tif", {page(0, 1)}, OIIO::TypeDesc::UINT8);
    writeTiff(dir / "b.tif", {page(1, 1)}, OIIO::TypeDesc::UINT8, 4, 3);
    expectError([&] { readTiffStack({dir / "a.tif", dir / "b.tif"}); }, {"b.tif", "4x3", "5x3"});
}

TEST(TiffReader, MultiChannelMissingAndNotAnImage)
{
    const fs::path dir = scratchDir();
    writeTiff(dir / "rgb.tif", {page(0, 1)}, OIIO::TypeDesc::UINT8, W, H, 3);
    expectError([&] { readTiffStack({dir / "rgb.tif"}); }, {"rgb.tif", "3 channels"});
    expectError([&] { readTiffStack({dir / "gone.tif"}); }, {"gone.tif", "no such file"});
    writeText(dir / "junk.tif", "this is not a TIFF file at all");
    expectError([&] { readTiffStack({dir / "junk.tif"}); }, {"junk.tif"});
    expectError([&] { tiffFiles(dir / "nothing*.tif"); }, {"nothing*.tif", "no file matches"});
}

TEST(TiffReader, NonFiniteRefusedOrReplaced)
{
    const fs::path file = scratchDir() / "nan.tif";
    auto p1 = page(1, 1);
    p1[W + 2] = std::numeric_limits<double>::infinity();  // (2,1,1)
    writeTiff(file, {page(0, 1), p1}, OIIO::TypeDesc::FLOAT);
    expectError([&] { readTiffStack({file}); }, {"nan.tif", "1 NaN/Inf voxel", "(2,1,1)"});
    EXPECT_EQ(readTiffStack({file}, {1, 1, 1}, 7.0f).at(2, 1, 1), 7.0f);
}

TEST(TiffReader, NaturalOrder)
{
    EXPECT_TRUE(naturalLess("s2.tif", "s10.tif"));
    EXPECT_FALSE(naturalLess("s10.tif", "s2.tif"));
    EXPECT_TRUE(naturalLess("a.tif", "b.tif"));
    EXPECT_TRUE(naturalLess("s009.tif", "s10.tif"));
    EXPECT_FALSE(naturalLess("s1.tif", "s1.tif"));
}

}  // namespace
}  // namespace isocut
