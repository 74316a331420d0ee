// PNG and EXR files: round trips, and what a failed write leaves behind (nothing).
#include "image/image_file.h"

#include "support/test_support.h"
#include "util/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>

namespace isocut {
namespace {

namespace fs = std::filesystem;

Rgb8Image randomImage(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    Rgb8Image img(w, h);
    for (auto& b : img.rgb) b = std::uint8_t(rng());
    return img;
}

std::string contents(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::size_t entries(const fs::path& dir)
{
    return std::size_t(std::distance(fs::directory_iterator(dir), {}));
}

std::string errorOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(ImageFile, PngRoundTripIsExact)
{
    const fs::path dir = testing::scratchDir();
    // Odd, non-square size: catches row/column mix-ups and stride errors.
    const Rgb8Image img = randomImage(37, 21, 1);
    writePng(dir / "a.png", img);
    const Rgb8Image back = readRgb8(dir / "a.png");
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 21);
    EXPECT_EQ(back.rgb, img.rgb);
    // Row 0 is the top row in the file too: readImage agrees pixel by pixel.
    const FloatImage f = readImage(dir / "a.png");
    ASSERT_EQ(f.channels, 3);
    EXPECT_FLOAT_EQ(f.at(5, 0, 1), img.pixel(5, 0)[1] / 255.0f);
    EXPECT_FLOAT_EQ(f.at(36, 20, 2), img.pixel(36, 20)[2] / 255.0f);
    // The file really is a PNG (signature), and only it is in the directory.
    EXPECT_EQ(contents(dir / "a.png").substr(1, 3), "PNG");
    EXPECT_EQ(entries(dir), 1u);
}

TEST(ImageFile, PngIsWrittenAsPngWhateverTheExtension)
{
    const fs::path dir = testing::scratchDir();
    writePng(dir / "a.img", randomImage(4, 3, 2));
    EXPECT_EQ(contents(dir / "a.img").substr(1, 3), "PNG");
}

TEST(ImageFile, ExrRoundTripKeepsValuesNamesAndInfinity)
{
    const fs::path dir = testing::scratchDir();
    FloatImage depth = FloatImage::depth(19, 11);
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(0.0f, 1000.0f);
    for (int y = 0; y < depth.height; ++y)
        for (int x = 0; x < depth.width; ++x)
            if ((x + y) % 3 != 0) depth.at(x, y) = u(rng);
    depth.at(0, 0) = std::numeric_limits<float>::infinity();
    depth.at(1, 0) = 1.0e-30f;
    writeExr(dir / "depth.exr", depth);
    const FloatImage back = readImage(dir / "depth.exr");
    ASSERT_EQ(back.width, 19);
    ASSERT_EQ(back.height, 11);
    ASSERT_EQ(back.channels, 1);
    EXPECT_EQ(back.channelNames, std::vector<std::string>{"Z"});
    EXPECT_EQ(back.data, depth.data);  // bit-exact float32, +inf included
    EXPECT_TRUE(std::isinf(back.at(0, 0)) && back.at(0, 0) > 0.0f);
    EXPECT_TRUE(std::isinf(back.at(0, 3)));
}

TEST(ImageFile, ExrKeepsSeveralNamedChannels)
{
    const fs::path dir = testing::scratchDir();
    FloatImage img(5, 4, {"Z", "Y"});
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 5; ++x) {
            img.at(x, y, 0) = float(x + 10 * y) + 0.25f;
            img.at(x, y, 1) = float(x * y);
        }
    writeExr(dir / "two.exr", img);
    const FloatImage back = readImage(dir / "two.exr");
    ASSERT_EQ(back.channels, 2);
    const int z = back.channelIndex("Z"), count = back.channelIndex("Y");
    ASSERT_GE(z, 0);
    ASSERT_GE(count, 0);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 5; ++x) {
            EXPECT_EQ(back.at(x, y, z), img.at(x, y, 0));
            EXPECT_EQ(back.at(x, y, count), img.at(x, y, 1));
        }
}

TEST(ImageFile, WritingIntoAMissingDirectoryNamesItAndLeavesNothing)
{
    const fs::path dir = testing::scratchDir();
    const fs::path missing = dir / "no" / "such";
    for (auto write :
         {std::function<void()>([&] { writePng(missing / "a.png", randomImage(2, 2, 3)); }),
          std::function<void()>([&] { writeExr(missing / "d.exr", FloatImage::depth(2, 2)); })}) {
        const std::string m = errorOf(write);
        EXPECT_NE(m.find(missing.string()), std::string::npos) << m;
    }
    EXPECT_FALSE(fs::exists(dir / "no"));
    EXPECT_EQ(entries(dir), 0u);
}

TEST(ImageFile, AFailedWriteDoesNotClobberAnExistingFile)
{
    const fs::path dir = testing::scratchDir();
    const Rgb8Image good = randomImage(8, 8, 5);
    writePng(dir / "keep.png", good);
    const std::string before = contents(dir / "keep.png");

    Rgb8Image bad(8, 8);
    bad.rgb.resize(10);  // size does not match 8x8
    std::string m = errorOf([&] { writePng(dir / "keep.png", bad); });
    EXPECT_NE(m.find("keep.png"), std::string::npos) << m;
    EXPECT_NE(m.find("needs 192"), std::string::npos) << m;

    FloatImage names(2, 2, {"Z"});
    names.channelNames.clear();
    writeExr(dir / "keep.exr", FloatImage::depth(3, 3));
    const std::string exrBefore = contents(dir / "keep.exr");
    m = errorOf([&] { writeExr(dir / "keep.exr", names); });
    EXPECT_NE(m.find("keep.exr"), std::string::npos) << m;
    m = errorOf([&] { writeExr(dir / "keep.exr", FloatImage()); });
    EXPECT_NE(m.find("empty"), std::string::npos) << m;

    // The destination is a directory: the rename fails after a complete write.
    fs::create_directory(dir / "taken.png");
    fs::create_directory(dir / "taken.png" / "inside");
    m = errorOf([&] { writePng(dir / "taken.png", good); });
    EXPECT_NE(m.find("taken.png"), std::string::npos) << m;
    EXPECT_TRUE(fs::is_directory(dir / "taken.png" / "inside"));

    EXPECT_EQ(contents(dir / "keep.png"), before);
    EXPECT_EQ(contents(dir / "keep.exr"), exrBefore);
    EXPECT_EQ(readRgb8(dir / "keep.png").rgb, good.rgb);
    // No temporary files left: keep.png, keep.exr, taken.png.
    EXPECT_EQ(entries(dir), 3u);
}

TEST(ImageFile, ReadingBadFilesThrowsNamingThem)
{
    const fs::path dir = testing::scratchDir();
    std::string m = errorOf([&] { readImage(dir / "absent.png"); });
    EXPECT_NE(m.find("absent.png"), std::string::npos) << m;
    {
        std::ofstream(dir / "junk.png") << "this is not a png";
    }
    m = errorOf([&] { readRgb8(dir / "junk.png"); });
    EXPECT_NE(m.find("junk.png"), std::string::npos) << m;
    m = errorOf([&] { readImage(dir / "junk.png"); });
    EXPECT_NE(m.find("junk.png"), std::string::npos) << m;
    EXPECT_NE(m.find("neither a PNG nor an OpenEXR"), std::string::npos) << m;

    // A PNG cut short after its header: libpng's complaint, with the name.
    Rgb8Image img(16, 16);
    for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = std::uint8_t(i * 37);
    writePng(dir / "whole.png", img);
    const std::string bytes = contents(dir / "whole.png");
    {
        std::ofstream(dir / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    }
    m = errorOf([&] { readRgb8(dir / "cut.png"); });
    EXPECT_NE(m.find("cut.png"), std::string::npos) << m;

    // Two channels of one name cannot both be in an OpenEXR file.
    FloatImage twice(2, 2, {"Z", "Z"});
    m = errorOf([&] { writeExr(dir / "twice.exr", twice); });
    EXPECT_NE(m.find("two channels are named 'Z'"), std::string::npos) << m;
    EXPECT_FALSE(fs::exists(dir / "twice.exr"));
}

TEST(ImageFile, PngChannelsKeepTheirCountAndNames)
{
    // An RGB PNG reads back as float channels "R", "G", "B", each byte / 255.
    const fs::path dir = testing::scratchDir();
    Rgb8Image img(3, 2);
    for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = std::uint8_t(255 - 13 * i);
    writePng(dir / "c.png", img);
    const FloatImage f = readImage(dir / "c.png");
    ASSERT_EQ(f.channels, 3);
    EXPECT_EQ(f.channelNames, (std::vector<std::string>{"R", "G", "B"}));
    for (std::size_t i = 0; i < img.rgb.size(); ++i) EXPECT_EQ(f.data[i], float(img.rgb[i]) / 255.0f) << i;
}

TEST(ImageFile, GreyFilesReadAsRgb)
{
    const fs::path dir = testing::scratchDir();
    FloatImage grey(3, 2, {"Y"});
    for (std::size_t i = 0; i < grey.data.size(); ++i) grey.data[i] = float(i) / 5.0f;
    writeExr(dir / "g.exr", grey);
    const Rgb8Image rgb = readRgb8(dir / "g.exr");
    ASSERT_EQ(rgb.width, 3);
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(rgb.pixel(0, 0)[c], 0);
        EXPECT_EQ(rgb.pixel(2, 1)[c], 255);
        EXPECT_EQ(rgb.pixel(1, 0)[c], rgb.pixel(1, 0)[0]);
    }
}

}  // namespace
}  // namespace isocut
