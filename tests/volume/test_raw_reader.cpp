#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/gzip.h"
#include "volume/raw_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

// Values that every type can hold, distinct per voxel, with negatives and
// fractions where the type has them.
std::vector<double> sampleValues(VoxelType t, std::size_t n)
{
    std::vector<double> v(n);
    const bool isSigned = t == VoxelType::I8 || t == VoxelType::I16 || t == VoxelType::I32 ||
                          t == VoxelType::F32 || t == VoxelType::F64;
    const bool isFloat = t == VoxelType::F32 || t == VoxelType::F64;
    const double big = t == VoxelType::U8    ? 250
                       : t == VoxelType::I8  ? 120
                       : t == VoxelType::U16 ? 65000
                       : t == VoxelType::I16 ? 32000
                                             : 1e6;
    for (std::size_t i = 0; i < n; ++i) {
        double x = double(i * 7 % 23) + (isFloat ? 0.25 : 0.0);
        if (isSigned && i % 3 == 1) x = -x;
        if (i == n - 1) x = big;  // the top of the range exercises every byte
        v[i] = x;
    }
    return v;
}

struct TypeOrder {
    VoxelType type;
    ByteOrder order;
};

class RawRoundTrip : public ::testing::TestWithParam<TypeOrder> {};

TEST_P(RawRoundTrip, EveryVoxelReadsBackAtItsIndex)
{
    const auto [type, order] = GetParam();
    const fs::path dir = scratchDir();
    const std::array<long long, 3> dims{5, 4, 3};
    const std::vector<double> values = sampleValues(type, 60);
    const fs::path file = dir / "v.raw";
    writeBytes(file, encodeAs(type, values, order));

    RawLayout layout;
    layout.dims = dims;
    layout.type = type;
    layout.order = order;
    layout.spacing = {0.5, 1.0, 2.0};
    layout.origin = {-1, 2, 3};
    const DenseVolume v = readRaw(file, layout);
    EXPECT_EQ(v.dims, (std::array<int, 3>{5, 4, 3}));
    EXPECT_EQ(v.spacing, layout.spacing);
    EXPECT_EQ(v.origin, layout.origin);
    EXPECT_EQ(v.source, file.string());
    ASSERT_EQ(v.values.size(), 60u);
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 5; ++i)
                ASSERT_EQ(v.at(i, j, k), float(values[(k * 4 + j) * 5 + i])) << i << "," << j << "," << k;
}

INSTANTIATE_TEST_SUITE_P(
    AllTypes, RawRoundTrip,
    ::testing::Values(TypeOrder{VoxelType::U8, ByteOrder::Little},
                      TypeOrder{VoxelType::I8, ByteOrder::Little},
                      TypeOrder{VoxelType::U16, ByteOrder::Little}, TypeOrder{VoxelType::U16, ByteOrder::Big},
                      TypeOrder{VoxelType::I16, ByteOrder::Little}, TypeOrder{VoxelType::I16, ByteOrder::Big},
                      TypeOrder{VoxelType::U32, ByteOrder::Little}, TypeOrder{VoxelType::U32, ByteOrder::Big},
                      TypeOrder{VoxelType::I32, ByteOrder::Little}, TypeOrder{VoxelType::I32, ByteOrder::Big},
                      TypeOrder{VoxelType::F32, ByteOrder::Little}, TypeOrder{VoxelType::F32, ByteOrder::Big},
                      TypeOrder{VoxelType::F64, ByteOrder::Little},
                      TypeOrder{VoxelType::F64, ByteOrder::Big}),
    [](const auto& info) {
        return std::string(voxelTypeName(info.param.type)) +
               (info.param.order == ByteOrder::Big ? "_big" : "_little");
    });

// A box of an uncompressed file is read from its own bytes: whole-width
// boxes a slice at a time, narrower ones row by row; either way each voxel is
// the one the file's bytes put at that index (header skipped, big-endian).
TEST(RawReader, BoxesReadTheirVoxelsWholeRowsOrNot)
{
    const fs::path file = scratchDir() / "box.raw";
    const std::array<long long, 3> dims{7, 5, 6};
    const std::size_t n = 7 * 5 * 6;
    std::vector<double> values(n);
    for (std::size_t i = 0; i < n; ++i) values[i] = double(i * 37 % 1000) - 300;
    writeBytes(file, concat(ByteVec(11, 0xAB), encode<std::int16_t>(values, ByteOrder::Big)));
    RawLayout layout;
    layout.dims = dims;
    layout.type = VoxelType::I16;
    layout.order = ByteOrder::Big;
    layout.headerBytes = 11;
    ASSERT_TRUE(isPlainRaw(file, layout));
    const std::array<std::array<int, 6>, 5> boxes{{
        {0, 0, 0, 7, 5, 6},  // the whole volume
        {0, 0, 2, 7, 5, 3},  // whole slices
        {0, 1, 1, 7, 3, 4},  // whole rows, part of each slice
        {2, 1, 0, 4, 4, 6},  // part of each row
        {6, 4, 5, 1, 1, 1},  // the last voxel
    }};
    for (const auto& b : boxes) {
        const DenseVolume v = readRawBox(file, layout, {b[0], b[1], b[2]}, {b[3], b[4], b[5]});
        ASSERT_EQ(v.dims, (std::array<int, 3>{b[3], b[4], b[5]}));
        for (int k = 0; k < b[5]; ++k)
            for (int j = 0; j < b[4]; ++j)
                for (int i = 0; i < b[3]; ++i)
                    ASSERT_EQ(v.at(i, j, k),
                              float(values[std::size_t(((b[2] + k) * 5 + b[1] + j) * 7 + b[0] + i)]))
                        << "box at " << b[0] << "," << b[1] << "," << b[2] << " voxel " << i << "," << j
                        << "," << k;
    }
}

TEST(RawReader, ByteOrderMatters)
{
    // 0x0102 big-endian is 258, read as little-endian it is 513.
    const fs::path file = scratchDir() / "o.raw";
    writeBytes(file, {0x01, 0x02});
    RawLayout layout;
    layout.dims = {1, 1, 1};
    layout.type = VoxelType::U16;
    layout.order = ByteOrder::Big;
    EXPECT_EQ(readRaw(file, layout).values[0], 258.0f);
    layout.order = ByteOrder::Little;
    EXPECT_EQ(readRaw(file, layout).values[0], 513.0f);
}

TEST(RawReader, SkipsHeaderBytes)
{
    const fs::path file = scratchDir() / "h.raw";
    const std::vector<double> values{1, 2, 3, 4, 5, 6, 7, 8};
    writeBytes(file, concat(ByteVec(13, 0xEE), encode<std::int16_t>(values, ByteOrder::Big)));
    RawLayout layout;
    layout.dims = {2, 2, 2};
    layout.type = VoxelType::I16;
    layout.order = ByteOrder::Big;
    layout.headerBytes = 13;
    const DenseVolume v = readRaw(file, layout);
    for (std::size_t n = 0; n < values.size(); ++n) EXPECT_EQ(v.values[n], float(values[n]));
}

TEST(RawReader, GzipByExtensionAndByMagic)
{
    const fs::path dir = scratchDir();
    const std::vector<double> values = sampleValues(VoxelType::F32, 24);
    const ByteVec packed = gzipBytes(encode<float>(values, ByteOrder::Little));
    RawLayout layout;
    layout.dims = {2, 3, 4};
    layout.type = VoxelType::F32;
    for (const char* name : {"a.raw.gz", "b.raw"}) {
        writeBytes(dir / name, packed);
        const DenseVolume v = readRaw(dir / name, layout);
        ASSERT_EQ(v.values.size(), 24u) << name;
        for (std::size_t n = 0; n < values.size(); ++n) EXPECT_EQ(v.values[n], float(values[n])) << name;
    }
}

TEST(RawReader, GzipWithHeaderSkipsDecompressedBytes)
{
    const fs::path file = scratchDir() / "h.raw.gz";
    writeBytes(file, gzipBytes(concat(ByteVec(5, 9), ByteVec{10, 20, 30, 40})));
    RawLayout layout;
    layout.dims = {4, 1, 1};
    layout.headerBytes = 5;
    const DenseVolume v = readRaw(file, layout);
    EXPECT_EQ(v.values, (std::vector<float>{10, 20, 30, 40}));
}

TEST(RawReader, ConcatenatedGzipMembersAreJoined)
{
    // What `cat a.gz b.gz > v.raw.gz` makes; gzip -d gives the joined bytes.
    const fs::path file = scratchDir() / "cat.raw.gz";
    writeBytes(file, concat(gzipBytes(ByteVec{1, 2, 3}), gzipBytes(ByteVec{4, 5, 6, 7, 8})));
    RawLayout layout;
    layout.dims = {2, 2, 2};
    EXPECT_EQ(readRaw(file, layout).values, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(RawReader, UncompressedFileThatStartsWithGzipMagicIsReadAsIs)
{
    // Exactly the expected size: the magic is a coincidence, not compression.
    const fs::path file = scratchDir() / "m.raw";
    writeBytes(file, {0x1f, 0x8b, 7, 8});
    RawLayout layout;
    layout.dims = {2, 2, 1};
    EXPECT_EQ(readRaw(file, layout).values, (std::vector<float>{31, 139, 7, 8}));
}

TEST(RawReader, SizeMismatchNamesFileAndBothByteCounts)
{
    const fs::path dir = scratchDir();
    RawLayout layout;
    layout.dims = {10, 10, 10};
    layout.type = VoxelType::U16;
    writeBytes(dir / "short.raw", ByteVec(1999, 0));
    expectError([&] { readRaw(dir / "short.raw", layout); }, {"short.raw", "1999", "2000"});
    writeBytes(dir / "long.raw", ByteVec(2001, 0));
    expectError([&] { readRaw(dir / "long.raw", layout); }, {"long.raw", "2001", "2000"});
    layout.headerBytes = 100;
    writeBytes(dir / "head.raw", ByteVec(2000, 0));
    expectError([&] { readRaw(dir / "head.raw", layout); }, {"head.raw", "2000 bytes", "2100"});
    layout.headerBytes = 0;
    writeBytes(dir / "gz.raw.gz", gzipBytes(ByteVec(1500, 3)));
    expectError([&] { readRaw(dir / "gz.raw.gz", layout); }, {"gz.raw.gz", "1500", "2000"});
}

TEST(RawReader, MissingFileIsNamed)
{
    RawLayout layout;
    layout.dims = {1, 1, 1};
    const fs::path file = scratchDir() / "nothere.raw";
    expectError([&] { readRaw(file, layout); }, {file.string(), "no such file"});
}

TEST(RawReader, ZeroAndOverflowingDims)
{
    const fs::path file = scratchDir() / "z.raw";
    writeBytes(file, ByteVec(8, 0));
    RawLayout layout;
    layout.dims = {2, 0, 4};
    expectError([&] { readRaw(file, layout); }, {"z.raw", "dimension y is 0"});
    layout.dims = {-3, 2, 2};
    expectError([&] { readRaw(file, layout); }, {"z.raw", "-3"});
    layout.dims = {1 << 20, 1 << 20, 1 << 20};
    expectError([&] { readRaw(file, layout); }, {"z.raw", "overflow"});
}

TEST(RawReader, CorruptGzipIsAnError)
{
    const fs::path dir = scratchDir();
    ByteVec packed = gzipBytes(ByteVec(4000, 1));
    RawLayout layout;
    layout.dims = {4000, 1, 1};
    writeBytes(dir / "trunc.raw.gz", ByteVec(packed.begin(), packed.begin() + packed.size() / 2));
    expectError([&] { readRaw(dir / "trunc.raw.gz", layout); }, {"trunc.raw.gz", "truncated"});
    ByteVec broken = packed;
    for (std::size_t n = 10; n < broken.size(); ++n) broken[n] ^= 0x5a;
    writeBytes(dir / "bad.raw.gz", broken);
    expectError([&] { readRaw(dir / "bad.raw.gz", layout); }, {"bad.raw.gz"});
}

TEST(RawReader, BadSpacingIsRefused)
{
    const fs::path file = scratchDir() / "s.raw";
    writeBytes(file, ByteVec(1, 0));
    RawLayout layout;
    layout.dims = {1, 1, 1};
    layout.spacing = {1, 0, 1};
    expectError([&] { readRaw(file, layout); }, {"s.raw", "spacing y"});
}

TEST(RawReader, NonFiniteRefusedWithCountAndFirstCoordinateOrReplaced)
{
    const fs::path file = scratchDir() / "nan.raw";
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    // 3x2x2; non-finite at index 7 = (1,0,1) first, then index 10 and 11.
    std::vector<double> values(12, 1.0);
    values[7] = nan;
    values[10] = inf;
    values[11] = -inf;
    writeBytes(file, encode<float>(values, ByteOrder::Little));
    RawLayout layout;
    layout.dims = {3, 2, 2};
    layout.type = VoxelType::F32;
    expectError([&] { readRaw(file, layout); }, {"nan.raw", "3 NaN/Inf", "(1,0,1)"});
    const DenseVolume v = readRaw(file, layout, -5.0f);
    EXPECT_EQ(v.at(1, 0, 1), -5.0f);
    EXPECT_EQ(v.values[10], -5.0f);
    EXPECT_EQ(v.values[11], -5.0f);
    EXPECT_EQ(v.values[0], 1.0f);
}

TEST(VoxelType, ParsesNamesAndAliases)
{
    EXPECT_EQ(parseVoxelType("u8"), VoxelType::U8);
    EXPECT_EQ(parseVoxelType("UCHAR"), VoxelType::U8);
    EXPECT_EQ(parseVoxelType("unsigned char"), VoxelType::U8);
    EXPECT_EQ(parseVoxelType("int8"), VoxelType::I8);
    EXPECT_EQ(parseVoxelType("ushort"), VoxelType::U16);
    EXPECT_EQ(parseVoxelType("short"), VoxelType::I16);
    EXPECT_EQ(parseVoxelType("uint32"), VoxelType::U32);
    EXPECT_EQ(parseVoxelType("int"), VoxelType::I32);
    EXPECT_EQ(parseVoxelType("float"), VoxelType::F32);
    EXPECT_EQ(parseVoxelType("f32"), VoxelType::F32);
    EXPECT_EQ(parseVoxelType("double"), VoxelType::F64);
    for (VoxelType t : {VoxelType::U8, VoxelType::I8, VoxelType::U16, VoxelType::I16, VoxelType::U32,
                        VoxelType::I32, VoxelType::F32, VoxelType::F64})
        EXPECT_EQ(parseVoxelType(voxelTypeName(t)), t);
    EXPECT_EQ(bytesPerVoxel(VoxelType::I16), 2u);
    EXPECT_EQ(bytesPerVoxel(VoxelType::F64), 8u);
}

TEST(VoxelType, UnknownNameListsTheValidOnes)
{
    expectError([] { parseVoxelType("uint12"); }, {"uint12", "u8", "i16", "f32", "double"});
    expectError([] { parseByteOrder("middle"); }, {"middle", "little", "big"});
    EXPECT_EQ(parseByteOrder("BE"), ByteOrder::Big);
}

TEST(RawReader, RealHydrogenAtom)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    RawLayout layout;
    layout.dims = {128, 128, 128};
    const DenseVolume v = readRaw(dir / "hydrogenAtom" / "hydrogen_atom_128x128x128_uint8.raw", layout);
    EXPECT_EQ(v.dims, (std::array<int, 3>{128, 128, 128}));
    const auto r = valueRange(v);
    EXPECT_EQ(r.min, 0.0f);
    EXPECT_EQ(r.max, 250.0f);
}

TEST(RawReader, RealHydrogen64Float)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    RawLayout layout;
    layout.dims = {64, 64, 64};
    layout.type = VoxelType::F32;
    const DenseVolume v = readRaw(dir / "hydrogen64" / "hydrogen_64x64x64_float32.raw", layout);
    const auto r = valueRange(v);
    EXPECT_EQ(r.min, 0.0f);
    EXPECT_EQ(r.max, 1.0f);
    // The README: mirror-symmetric about the mid-planes.
    EXPECT_EQ(v.at(10, 20, 30), v.at(63 - 10, 20, 30));
}

}  // namespace
}  // namespace isocut
