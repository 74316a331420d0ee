#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/metaimage_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

ByteVec fileBytes(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return ByteVec(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<double> ramp(std::size_t n)
{
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = double(i % 53) * 7 - 100;
    return v;
}

TEST(MetaImageReader, HeadMRVolumeMatchesItsHeaderAndItsRawBytes)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const fs::path mhd = dir / "mha" / "HeadMRVolume.mhd";
    const DenseVolume v = readMetaImage(mhd);
    EXPECT_EQ(v.dims, (std::array<int, 3>{48, 62, 42}));
    EXPECT_EQ(v.spacing, (std::array<double, 3>{4, 4, 4}));
    EXPECT_EQ(v.origin, (std::array<double, 3>{0, 0, 0}));
    EXPECT_EQ(v.axes, DenseVolume{}.axes);
    // Independent decode: MET_UCHAR, no header, X fastest: byte n is voxel n.
    const ByteVec raw = fileBytes(dir / "mha" / "HeadMRVolume.raw");
    ASSERT_EQ(raw.size(), 48u * 62u * 42u);
    ASSERT_EQ(v.values.size(), raw.size());
    for (std::size_t n = 0; n < raw.size(); ++n) ASSERT_EQ(v.values[n], float(raw[n])) << n;
    const MinMax r = valueRange(v);
    EXPECT_EQ(r.min, 0.f);
    EXPECT_EQ(r.max, 255.f);
    // A few voxels by coordinate, against the byte at (k*62 + j)*48 + i.
    for (auto [i, j, k] : {std::array<int, 3>{0, 0, 0}, {24, 31, 21}, {47, 61, 41}, {10, 40, 30}})
        EXPECT_EQ(v.at(i, j, k), float(raw[(std::size_t(k) * 62 + j) * 48 + i]));
}

TEST(MetaImageReader, LocalBigEndianObliqueWithOffset)
{
    const fs::path file = scratchDir() / "a.mha";
    const auto values = ramp(24);
    const double c = std::sqrt(0.5);
    const std::string h = "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = True\n"
                          "CompressedData = False\nTransformMatrix = " +
                          std::to_string(c) + " " + std::to_string(c) + " 0 " + std::to_string(-c) + " " +
                          std::to_string(c) +
                          " 0 0 0 1\nOffset = -10 20.5 3\nCenterOfRotation = 0 0 0\n"
                          "AnatomicalOrientation = RAI\nElementSpacing = 0.5 0.75 2\nDimSize = 4 3 2\n"
                          "ElementType = MET_SHORT\nElementDataFile = LOCAL\n";
    writeBytes(file, concat(ByteVec(h.begin(), h.end()), encode<std::int16_t>(values, ByteOrder::Big)));
    const DenseVolume v = readMetaImage(file);
    ASSERT_EQ(v.dims, (std::array<int, 3>{4, 3, 2}));
    for (std::size_t n = 0; n < values.size(); ++n) ASSERT_EQ(v.values[n], float(values[n])) << n;
    EXPECT_EQ(v.spacing, (std::array<double, 3>{0.5, 0.75, 2}));
    EXPECT_EQ(v.origin, (std::array<double, 3>{-10, 20.5, 3}));
    EXPECT_NEAR(v.axes[0][0], c, 1e-6);
    EXPECT_NEAR(v.axes[0][1], c, 1e-6);
    EXPECT_NEAR(v.axes[1][0], -c, 1e-6);
    EXPECT_NEAR(v.axes[1][1], c, 1e-6);
    EXPECT_EQ(v.axes[2], (std::array<double, 3>{0, 0, 1}));
}

TEST(MetaImageReader, DetachedZrawAndHeaderSizeMinusOne)
{
    const fs::path dir = scratchDir();
    const auto values = ramp(24);
    const ByteVec samples = encode<float>(values, ByteOrder::Little);
    writeBytes(dir / "d.zraw", gzipBytes(samples));
    writeText(dir / "d.mhd", "NDims = 3\nDimSize = 4 3 2\nElementType = MET_FLOAT\nCompressedData = True\n"
                             "ElementDataFile = d.zraw\n");
    const DenseVolume z = readMetaImage(dir / "d.mhd");
    for (std::size_t n = 0; n < values.size(); ++n) ASSERT_EQ(z.values[n], float(values[n])) << n;

    writeBytes(dir / "e.raw", concat(ByteVec(13, 0xab), samples));
    writeText(dir / "e.mhd", "NDims = 3\nDimSize = 4 3 2\nElementType = MET_FLOAT\nHeaderSize = -1\n"
                             "ElementDataFile = e.raw\n");
    const DenseVolume e = readMetaImage(dir / "e.mhd");
    for (std::size_t n = 0; n < values.size(); ++n) ASSERT_EQ(e.values[n], float(values[n])) << n;
}

TEST(MetaImageReader, BadInputIsRefusedByName)
{
    const fs::path dir = scratchDir();
    const std::string base = "NDims = 3\nElementType = MET_UCHAR\n";
    // Truncated data: both byte counts.
    writeBytes(dir / "t.raw", ByteVec(23, 1));
    writeText(dir / "t.mhd", base + "DimSize = 4 3 2\nElementDataFile = t.raw\n");
    expectError([&] { readMetaImage(dir / "t.mhd"); }, {"t.raw", "23", "24"});
    // Zero dims.
    writeText(dir / "z.mhd", base + "DimSize = 4 0 2\nElementDataFile = t.raw\n");
    expectError([&] { readMetaImage(dir / "z.mhd"); }, {"z.mhd:3", "DimSize", "at least 1"});
    // Wrong type.
    writeText(dir / "w.mhd",
              "NDims = 3\nElementType = MET_LONG_LONG\nDimSize = 4 3 2\nElementDataFile = t.raw\n");
    expectError([&] { readMetaImage(dir / "w.mhd"); }, {"w.mhd:2", "MET_LONG_LONG", "not read"});
    // Not 3-D, several channels, a file list, no data file, a missing data file.
    writeText(dir / "n.mhd", "NDims = 2\n");
    expectError([&] { readMetaImage(dir / "n.mhd"); }, {"n.mhd:1", "only 3-D"});
    writeText(dir / "c.mhd", base + "ElementNumberOfChannels = 3\n");
    expectError([&] { readMetaImage(dir / "c.mhd"); }, {"c.mhd:3", "channels"});
    writeText(dir / "l.mhd", base + "DimSize = 4 3 2\nElementDataFile = LIST\n");
    expectError([&] { readMetaImage(dir / "l.mhd"); }, {"l.mhd:4", "LIST"});
    writeText(dir / "e.mhd", base + "DimSize = 4 3 2\n");
    expectError([&] { readMetaImage(dir / "e.mhd"); }, {"e.mhd", "ElementDataFile"});
    writeText(dir / "m.mhd", base + "DimSize = 4 3 2\nElementDataFile = missing.raw\n");
    expectError([&] { readMetaImage(dir / "m.mhd"); }, {"missing.raw", "m.mhd"});
    // Broken numbers and geometry.
    writeText(dir / "s.mhd", base + "DimSize = 4 3 2\nElementSpacing = 1 -1 1\nElementDataFile = t.raw\n");
    expectError([&] { readMetaImage(dir / "s.mhd"); }, {"s.mhd:4", "spacing y"});
    writeText(dir / "r.mhd",
              base + "DimSize = 4 3 2\nTransformMatrix = 1 0 0 1 0 0 0 0 1\nElementDataFile = t.raw\n");
    expectError([&] { readMetaImage(dir / "r.mhd"); }, {"r.mhd:4", "coplanar"});
    writeText(dir / "x.mhd", base + "DimSize = 4 three 2\n");
    expectError([&] { readMetaImage(dir / "x.mhd"); }, {"x.mhd:3", "'three' is not an integer"});
    // Corrupt zlib.
    writeBytes(dir / "b.zraw", ByteVec{0x78, 0x9c, 1, 2, 3, 4});
    writeText(dir / "b.mhd", base + "DimSize = 4 3 2\nCompressedData = True\nElementDataFile = b.zraw\n");
    expectError([&] { readMetaImage(dir / "b.mhd"); }, {"b.zraw"});
}

}  // namespace
}  // namespace isocut
