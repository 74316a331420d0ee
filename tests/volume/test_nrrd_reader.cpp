#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/nrrd_reader.h"

#include <gtest/gtest.h>

#include <limits>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

std::vector<double> ramp(std::size_t n, double scale)
{
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = double(i % 97) * scale - 20;
    return v;
}

std::string header(const std::string& type, const std::string& encoding, const std::string& extra)
{
    return "NRRD0004\n# a comment\ntype: " + type +
           "\ndimension: 3\nsizes: 4 3 2\nendian: big\nencoding: " + encoding + "\n" + extra;
}

void expectValues(const DenseVolume& v, const std::vector<double>& values)
{
    ASSERT_EQ(v.dims, (std::array<int, 3>{4, 3, 2}));
    ASSERT_EQ(v.values.size(), values.size());
    for (std::size_t n = 0; n < values.size(); ++n) ASSERT_EQ(v.values[n], float(values[n])) << n;
}

TEST(NrrdReader, AttachedRaw)
{
    const fs::path file = scratchDir() / "a.nrrd";
    const auto values = ramp(24, 3);
    const std::string h = header("short", "raw", "spacings: 0.5 1 2.5\nkey:=value\n\n");
    writeBytes(file, concat(ByteVec(h.begin(), h.end()), encode<std::int16_t>(values, ByteOrder::Big)));
    const DenseVolume v = readNrrd(file);
    expectValues(v, values);
    EXPECT_EQ(v.spacing, (std::array<double, 3>{0.5, 1, 2.5}));
    EXPECT_EQ(v.source, file.string());
}

TEST(NrrdReader, AttachedGzip)
{
    const fs::path file = scratchDir() / "g.nrrd";
    const auto values = ramp(24, 0.25);
    const std::string h = header("float", "gzip", "\n");
    writeBytes(file, concat(ByteVec(h.begin(), h.end()), gzipBytes(encode<float>(values, ByteOrder::Big))));
    expectValues(readNrrd(file), values);
}

TEST(NrrdReader, DetachedRawAndGzipRelativeToTheHeader)
{
    const fs::path dir = scratchDir();
    fs::create_directories(dir / "hdr" / "data");
    const auto values = ramp(24, 100);
    writeBytes(dir / "hdr" / "data" / "v.raw", encode<std::uint16_t>(values, ByteOrder::Little));
    writeText(dir / "hdr" / "v.nhdr",
              "NRRD0005\ntype: unsigned short\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: raw\n"
              "data file: data/v.raw\n");
    // ramp(…, 100) goes below 0; as u16 those wrap, so compare with the wrapped values.
    std::vector<double> wrapped;
    for (double x : values) wrapped.push_back(double(std::uint16_t(std::int64_t(x))));
    expectValues(readNrrd(dir / "hdr" / "v.nhdr"), wrapped);

    writeBytes(dir / "hdr" / "d.raw.gz", gzipBytes(encode<double>(values, ByteOrder::Big)));
    writeText(dir / "hdr" / "d.nrrd",
              "NRRD0004\ntype: double\ndimension: 3\nsizes: 4 3 2\nendian: big\nencoding: gz\n"
              "datafile: ./d.raw.gz\n");
    expectValues(readNrrd(dir / "hdr" / "d.nrrd"), values);
}

TEST(NrrdReader, TypeAliases)
{
    const fs::path dir = scratchDir();
    const auto values = ramp(24, 1);
    struct Case {
        const char* name;
        VoxelType type;
    };
    for (const Case c :
         {Case{"signed char", VoxelType::I8}, Case{"int8_t", VoxelType::I8}, Case{"uchar", VoxelType::U8},
          Case{"uint8", VoxelType::U8}, Case{"short int", VoxelType::I16}, Case{"int16", VoxelType::I16},
          Case{"ushort", VoxelType::U16}, Case{"uint16_t", VoxelType::U16}, Case{"int", VoxelType::I32},
          Case{"signed int", VoxelType::I32}, Case{"uint", VoxelType::U32},
          Case{"unsigned int", VoxelType::U32}, Case{"float", VoxelType::F32},
          Case{"double", VoxelType::F64}}) {
        std::vector<double> expect = values;
        const bool isUnsigned =
            c.type == VoxelType::U8 || c.type == VoxelType::U16 || c.type == VoxelType::U32;
        if (isUnsigned)
            for (double& x : expect) x = std::abs(x);
        const std::string h = header(c.name, "raw", "\n");
        writeBytes(dir / "t.nrrd",
                   concat(ByteVec(h.begin(), h.end()), encodeAs(c.type, expect, ByteOrder::Big)));
        SCOPED_TRACE(c.name);
        EXPECT_EQ(readNrrdHeader(dir / "t.nrrd").type, c.type);
        expectValues(readNrrd(dir / "t.nrrd"), expect);
    }
}

TEST(NrrdReader, SpaceDirectionsOriginByteSkipLineSkipAscii)
{
    const fs::path dir = scratchDir();
    const auto values = ramp(24, 1);
    writeBytes(dir / "skip.raw", concat(ByteVec{'l', '1', '\n', 'l', '2', '\n', 0, 0, 0},
                                        encode<std::int32_t>(values, ByteOrder::Little)));
    writeText(dir / "skip.nhdr",
              "NRRD0004\ntype: int32\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: raw\n"
              "space: right-anterior-superior\nspace directions: (0.5,0,0) (0, 2,0) (0,0,3)\n"
              "space origin: (10,-20.5,30)\nline skip: 2\nbyte skip: 3\ndata file: skip.raw\n");
    DenseVolume v = readNrrd(dir / "skip.nhdr");
    expectValues(v, values);
    EXPECT_EQ(v.spacing, (std::array<double, 3>{0.5, 2, 3}));
    EXPECT_EQ(v.origin, (std::array<double, 3>{10, -20.5, 30}));

    // byte skip -1: the data is the last bytes of the file.
    writeBytes(dir / "tail.raw", concat(ByteVec(17, 0xAB), encode<std::int32_t>(values, ByteOrder::Little)));
    writeText(dir / "tail.nhdr",
              "NRRD0004\ntype: int\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: raw\nbyteskip: -1\n"
              "data file: tail.raw\n");
    expectValues(readNrrd(dir / "tail.nhdr"), values);

    std::string text = "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: ascii\n\n";
    for (double x : values) text += std::to_string(x) + (int(x) % 3 ? " " : "\n");
    writeText(dir / "t.nrrd", text);
    expectValues(readNrrd(dir / "t.nrrd"), values);
}

TEST(NrrdReader, BrokenHeadersNameTheFieldAndLine)
{
    const fs::path dir = scratchDir();
    const auto check = [&](const std::string& text, std::initializer_list<std::string> pieces) {
        writeText(dir / "b.nrrd", text);
        SCOPED_TRACE(text);
        expectError([&] { readNrrd(dir / "b.nrrd"); }, pieces);
    };
    check("NRRX0004\ntype: float\n", {"b.nrrd:1", "NRRD000", "NRRX0004"});
    check("", {"b.nrrd", "NRRD000"});
    check("NRRD0004\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n", {"b.nrrd", "'type'"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nencoding: raw\n\n", {"b.nrrd", "'sizes'"});
    check("NRRD0004\ntype: uchar\nsizes: 2 2 2\nencoding: raw\n\n", {"b.nrrd", "'dimension'"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n\n", {"b.nrrd", "'encoding'"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 x 2\nencoding: raw\n\n",
          {"b.nrrd:4", "'sizes'", "'x'"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2\nencoding: raw\n\n",
          {"b.nrrd:4", "'sizes'", "3", "2"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 0 2\nencoding: raw\n\n",
          {"b.nrrd:4", "'sizes'", "0"});
    check("NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\n\n",
          {"b.nrrd:3", "'dimension'", "2", "3-dimensional"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspacings: 1 one 1\nencoding: raw\n\n",
          {"b.nrrd:5", "'spacings'", "'one'"});
    check("NRRD0004\ntype: quad\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n",
          {"b.nrrd:2", "'type'", "quad"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n\n",
          {"b.nrrd:5", "'encoding'", "bzip2"});
    check("NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n", {"b.nrrd", "'endian'"});
    check(
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace directions: (1,1,0) (0,1,0) "
        "(0,0,1)\n\n",
        {"b.nrrd:6", "'space directions'", "diagonal"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nthis line has no colon\n\n",
          {"b.nrrd:6", "this line has no colon"});
    check("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n", {"b.nrrd", "data file"});
}

TEST(NrrdReader, DataSizeMismatchAndMissingDataFile)
{
    const fs::path dir = scratchDir();
    const std::string h = header("short", "raw", "\n");
    writeBytes(dir / "s.nrrd", concat(ByteVec(h.begin(), h.end()), ByteVec(47, 0)));
    expectError([&] { readNrrd(dir / "s.nrrd"); }, {"s.nrrd", "47", "48"});
    writeText(dir / "m.nhdr",
              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: gone.raw\n");
    expectError([&] { readNrrd(dir / "m.nhdr"); }, {"gone.raw", "no such file", "m.nhdr"});
    writeBytes(dir / "long.raw", ByteVec(9, 0));
    writeText(dir / "l.nhdr",
              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: long.raw\n");
    expectError([&] { readNrrd(dir / "l.nhdr"); }, {"long.raw", "9 bytes", "8 bytes"});
}

TEST(NrrdReader, NonFiniteRefusedOrReplaced)
{
    const fs::path file = scratchDir() / "n.nrrd";
    std::vector<double> values(24, 2.0);
    values[5] = std::numeric_limits<double>::quiet_NaN();  // (1,1,0)
    const std::string h = header("float", "raw", "\n");
    writeBytes(file, concat(ByteVec(h.begin(), h.end()), encode<float>(values, ByteOrder::Big)));
    expectError([&] { readNrrd(file); }, {"n.nrrd", "1 NaN/Inf voxel", "(1,1,0)"});
    EXPECT_EQ(readNrrd(file, 0.0f).at(1, 1, 0), 0.0f);
}

TEST(NrrdReader, RealNucleonDetachedHeader)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const DenseVolume v = readNrrd(dir / "nucleon" / "nucleon.nrrd");
    EXPECT_EQ(v.dims, (std::array<int, 3>{41, 41, 41}));
    EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 1, 1}));
    const auto r = valueRange(v);
    EXPECT_EQ(r.min, 0.0f);
    EXPECT_EQ(r.max, 249.0f);
}

// A brick's voxels (distrib/): the same floats as a crop of the whole read,
// whether read row by row (raw, attached or detached, byte skip) or read
// whole (gzip), with the volume's geometry.
TEST(NrrdReader, ABoxIsTheCropOfTheWholeVolume)
{
    const fs::path dir = scratchDir();
    const auto values = ramp(24, 3);
    const std::string h = header("short", "raw", "spacings: 0.5 1 2.5\n\n");
    writeBytes(dir / "a.nrrd",
               concat(ByteVec(h.begin(), h.end()), encode<std::int16_t>(values, ByteOrder::Big)));
    const std::string g = header("float", "gzip", "\n");
    writeBytes(dir / "g.nrrd",
               concat(ByteVec(g.begin(), g.end()), gzipBytes(encode<float>(values, ByteOrder::Big))));
    writeBytes(dir / "tail.raw", concat(ByteVec(17, 0xAB), encode<std::int32_t>(values, ByteOrder::Little)));
    writeText(dir / "tail.nhdr",
              "NRRD0004\ntype: int\ndimension: 3\nsizes: 4 3 2\nendian: little\nencoding: raw\nbyteskip: -1\n"
              "data file: tail.raw\n");
    for (const char* name : {"a.nrrd", "g.nrrd", "tail.nhdr"}) {
        const DenseVolume whole = readNrrd(dir / name);
        for (const auto& [lo, dims] : {std::pair{std::array<int, 3>{1, 0, 1}, std::array<int, 3>{3, 2, 1}},
                                       std::pair{std::array<int, 3>{0, 2, 0}, std::array<int, 3>{4, 1, 2}}}) {
            const DenseVolume box = readNrrdBox(dir / name, lo, dims);
            const DenseVolume want = cropVolume(whole, lo, dims);
            EXPECT_EQ(box.dims, want.dims) << name;
            EXPECT_EQ(box.values, want.values) << name;
            EXPECT_EQ(box.spacing, whole.spacing) << name;
            EXPECT_EQ(box.origin, whole.origin) << name;
        }
    }
    EXPECT_EQ(readNrrdHeader(dir / "a.nrrd").sizes, (std::array<long long, 3>{4, 3, 2}));
    EXPECT_THROW(readNrrdBox(dir / "a.nrrd", {2, 0, 0}, {3, 1, 1}), Error);  // passes the volume
}

}  // namespace
}  // namespace isocut
