#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/tiff_reader.h"

#include <gtest/gtest.h>
#include <tiffio.h>

#include <algorithm>
#include <cstring>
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

// How a test TIFF stores its samples.
struct Layout {
    VoxelType type = VoxelType::U16;
    bool half = false;  // 16-bit IEEE floats (type ignored)
    int channels = 1;
    std::uint32_t tile = 0;  // tiles of tile x tile pixels (a multiple of 16), or strips
    std::uint32_t rowsPerStrip = 1;
    std::uint16_t compression = COMPRESSION_NONE;
};

std::uint16_t halfOf(float f)  // exact for the test's values (small integers times 1/8)
{
    std::uint32_t b;
    std::memcpy(&b, &f, 4);
    if ((b & 0x7fffffffu) == 0) return std::uint16_t(b >> 16);
    if ((b & 0x7f800000u) == 0x7f800000u) return std::uint16_t(((b >> 16) & 0x8000u) | 0x7c00u);
    const int e = int((b >> 23) & 0xffu) - 127 + 15;
    return std::uint16_t(((b >> 16) & 0x8000u) | std::uint32_t(e << 10) | ((b >> 13) & 0x3ffu));
}

// One TIFF holding the given pages as directories, written with libtiff
// itself (the reader under test decodes them with the same library, so the
// reference is the plain sample values, not another reader).
void writeTiff(const fs::path& path, const std::vector<std::vector<double>>& pages, Layout l, int width = W,
               int height = H)
{
    TIFF* tif = TIFFOpen(path.c_str(), "w");
    ASSERT_TRUE(tif) << path;
    const bool floating = l.half || l.type == VoxelType::F32 || l.type == VoxelType::F64;
    const bool isSigned = l.type == VoxelType::I8 || l.type == VoxelType::I16 || l.type == VoxelType::I32;
    const std::uint16_t bits = std::uint16_t(l.half ? 16 : 8 * bytesPerVoxel(l.type));
    for (const auto& values : pages) {
        TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, std::uint32_t(width));
        TIFFSetField(tif, TIFFTAG_IMAGELENGTH, std::uint32_t(height));
        TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, std::uint16_t(l.channels));
        TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, bits);
        TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT,
                     floating   ? SAMPLEFORMAT_IEEEFP
                     : isSigned ? SAMPLEFORMAT_INT
                                : SAMPLEFORMAT_UINT);
        TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, l.channels == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
        TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
        TIFFSetField(tif, TIFFTAG_COMPRESSION, l.compression);
        std::vector<double> v = values;
        v.resize(std::size_t(width) * height * l.channels, 0.0);
        ByteVec bytes;
        if (l.half) {
            for (double x : v) {
                const std::uint16_t h = halfOf(float(x));
                bytes.push_back(std::uint8_t(h & 0xff));  // little-endian file, little-endian host
                bytes.push_back(std::uint8_t(h >> 8));
            }
        } else {
            bytes = encodeAs(l.type, v, nativeByteOrder());
        }
        const std::size_t px = bits / 8 * std::size_t(l.channels), row = px * width;
        if (l.tile) {
            TIFFSetField(tif, TIFFTAG_TILEWIDTH, l.tile);
            TIFFSetField(tif, TIFFTAG_TILELENGTH, l.tile);
            std::vector<unsigned char> tile(px * l.tile * l.tile);
            for (std::uint32_t y = 0; y < std::uint32_t(height); y += l.tile)
                for (std::uint32_t x = 0; x < std::uint32_t(width); x += l.tile) {
                    std::fill(tile.begin(), tile.end(), 0xee);  // padding the reader must not read
                    for (std::uint32_t r = 0; r < l.tile && y + r < std::uint32_t(height); ++r)
                        std::memcpy(tile.data() + r * l.tile * px, bytes.data() + (y + r) * row + x * px,
                                    std::min<std::size_t>(l.tile, width - x) * px);
                    ASSERT_GE(TIFFWriteTile(tif, tile.data(), x, y, 0, 0), 0);
                }
        } else {
            TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, l.rowsPerStrip);
            for (int y = 0; y < height; ++y)
                ASSERT_EQ(TIFFWriteScanline(tif, bytes.data() + y * row, y, 0), 1);
        }
        ASSERT_TRUE(TIFFWriteDirectory(tif));
    }
    TIFFClose(tif);
}

void writeTiff(const fs::path& path, const std::vector<std::vector<double>>& pages, VoxelType type,
               int width = W, int height = H, int channels = 1)
{
    Layout l;
    l.type = type;
    l.channels = channels;
    writeTiff(path, pages, l, width, height);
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
    writeTiff(file, {page(0, 100), page(1, 100), page(2, 100)}, VoxelType::U16);
    const DenseVolume v = readTiffStack(tiffFiles(file), {1, 1, 3});
    expectPages(v, 3, 100);  // values up to ~11000: not normalised to [0,1]
    EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 1, 3}));
}

TEST(TiffReader, StackOfSinglePagesInNaturalNameOrder)
{
    const fs::path dir = scratchDir();
    // Written out of order; slice10 must come after slice9, not after slice1.
    for (int k : {10, 1, 9, 2, 3, 4, 5, 6, 7, 8, 0})
        writeTiff(dir / ("slice" + std::to_string(k) + ".tif"), {page(k, 1)}, VoxelType::U16);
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
    writeTiff(dir / "f.tiff", {page(0, 0.125), page(1, 0.125)}, VoxelType::F32);
    expectPages(readTiffStack({dir / "f.tiff"}), 2, 0.125);
    writeTiff(dir / "b.tif", {page(0, 1), page(1, 1), page(2, 1), page(3, 1)}, VoxelType::U8);
    expectPages(readTiffStack({dir / "b.tif"}), 4, 1);
}

TEST(TiffReader, TilesCompressedStripsSignedHalfAndDouble)
{
    // The test pages' values (i + 7j + 31k) at a size that spans several tiles
    // and strips, each layout against the same values.
    const int w = 37, h = 21;
    auto big = [&](int k, double scale) {
        std::vector<double> v;
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) v.push_back((i + 7 * j + 31 * k) * scale);
        return v;
    };
    auto expectBig = [&](const DenseVolume& v, int pages, double scale, double offset = 0) {
        ASSERT_EQ(v.dims, (std::array<int, 3>{w, h, pages}));
        for (int k = 0; k < pages; ++k) {
            const auto p = big(k, scale);
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i)
                    ASSERT_EQ(v.at(i, j, k), float(p[std::size_t(j * w + i)] + offset))
                        << i << "," << j << "," << k;
        }
    };
    const fs::path dir = scratchDir();
    Layout tiled;
    tiled.tile = 16;
    writeTiff(dir / "tiled.tif", {big(0, 1), big(1, 1)}, tiled, w, h);
    expectBig(readTiffStack({dir / "tiled.tif"}), 2, 1);

    Layout strips;
    strips.rowsPerStrip = 4;  // 21 rows: five strips of 4 and one of 1
    strips.compression = COMPRESSION_ADOBE_DEFLATE;
    writeTiff(dir / "deflate.tif", {big(0, 1), big(1, 1), big(2, 1)}, strips, w, h);
    expectBig(readTiffStack({dir / "deflate.tif"}), 3, 1);

    Layout half;
    half.half = true;
    half.tile = 16;
    writeTiff(dir / "half.tif", {big(0, 0.125)}, half, w, h);
    expectBig(readTiffStack({dir / "half.tif"}), 1, 0.125);

    Layout f64;
    f64.type = VoxelType::F64;
    f64.compression = COMPRESSION_LZW;
    f64.rowsPerStrip = 8;
    writeTiff(dir / "double.tif", {big(0, 0.001)}, f64, w, h);
    expectBig(readTiffStack({dir / "double.tif"}), 1, 0.001);

    Layout i16;
    i16.type = VoxelType::I16;
    std::vector<double> negative = big(0, 1);
    for (double& x : negative) x -= 1000;  // CT's Hounsfield units go below zero
    writeTiff(dir / "signed.tif", {negative}, i16, w, h);
    expectBig(readTiffStack({dir / "signed.tif"}), 1, 1, -1000);
}

TEST(TiffReader, UnsupportedPixelsAreNamed)
{
    const fs::path file = scratchDir() / "bits.tif";
    TIFF* tif = TIFFOpen(file.c_str(), "w");
    ASSERT_TRUE(tif);
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, 8u);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, 2u);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, std::uint16_t(1));
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, std::uint16_t(1));
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    const unsigned char row[1] = {0xa5};
    for (std::uint32_t y = 0; y < 2; ++y) ASSERT_EQ(TIFFWriteScanline(tif, (void*)row, y, 0), 1);
    TIFFClose(tif);
    expectError([&] { readTiffStack({file}); }, {"bits.tif", "1-bit unsigned integer", "not supported"});
}

TEST(TiffReader, PageOfAnotherSizeIsNamed)
{
    const fs::path dir = scratchDir();
    writeTiff(dir / "a.tif", {page(0, 1)}, VoxelType::U8);
    writeTiff(dir / "b.tif", {page(1, 1)}, VoxelType::U8, 4, 3);
    expectError([&] { readTiffStack({dir / "a.tif", dir / "b.tif"}); }, {"b.tif", "4x3", "5x3"});
}

TEST(TiffReader, MultiChannelMissingAndNotAnImage)
{
    const fs::path dir = scratchDir();
    writeTiff(dir / "rgb.tif", {page(0, 1)}, VoxelType::U8, W, H, 3);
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
    writeTiff(file, {page(0, 1), p1}, VoxelType::F32);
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
