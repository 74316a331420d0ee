#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/vti_reader.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

std::string fileText(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The test's own base64 codec (not the reader's).
ByteVec unbase64(const std::string& s)
{
    const std::string a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    ByteVec out;
    int bits = 0;
    unsigned acc = 0;
    for (char c : s) {
        if (c == '=') break;
        const std::size_t v = a.find(c);
        if (v == std::string::npos) continue;
        acc = (acc << 6) | unsigned(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back((unsigned char)(acc >> bits));
        }
    }
    return out;
}

std::string base64(const ByteVec& b)
{
    const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < b.size(); i += 3) {
        unsigned g = unsigned(b[i]) << 16;
        if (i + 1 < b.size()) g |= unsigned(b[i + 1]) << 8;
        if (i + 2 < b.size()) g |= b[i + 2];
        out += a[(g >> 18) & 63];
        out += a[(g >> 12) & 63];
        out += i + 1 < b.size() ? a[(g >> 6) & 63] : '=';
        out += i + 2 < b.size() ? a[g & 63] : '=';
    }
    return out;
}

std::uint32_t le32(const ByteVec& b, std::size_t i)
{
    return std::uint32_t(b[i]) | std::uint32_t(b[i + 1]) << 8 | std::uint32_t(b[i + 2]) << 16 |
           std::uint32_t(b[i + 3]) << 24;
}

// VTK's zlib layout decoded with zlib's uncompress: header (UInt32 LE) in its
// own base64 run, then the blocks as another.
ByteVec decodeVtkZlibBase64(const std::string& text)
{
    const ByteVec first = unbase64(text.substr(0, 16));
    const std::uint32_t blocks = le32(first, 0), blockSize = le32(first, 4), last = le32(first, 8);
    const std::size_t headChars = (std::size_t(3 + blocks) * 4 + 2) / 3 * 4;
    const ByteVec head = unbase64(text.substr(0, headChars));
    std::size_t total = 0;
    for (std::uint32_t i = 0; i < blocks; ++i) total += le32(head, 12 + 4 * i);
    const ByteVec packed = unbase64(text.substr(headChars, (total + 2) / 3 * 4));
    ByteVec out;
    std::size_t at = 0;
    for (std::uint32_t i = 0; i < blocks; ++i) {
        uLongf n = (i + 1 == blocks && last) ? last : blockSize;
        ByteVec block(n);
        EXPECT_EQ(uncompress(block.data(), &n, packed.data() + at, le32(head, 12 + 4 * i)), Z_OK);
        block.resize(n);
        out.insert(out.end(), block.begin(), block.end());
        at += le32(head, 12 + 4 * i);
    }
    return out;
}

TEST(VtiReader, HeadsqMatchesItsHeaderAndAnIndependentDecode)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const fs::path file = dir / "vti" / "headsq.vti";
    const DenseVolume v = readVti(file);
    EXPECT_EQ(v.dims, (std::array<int, 3>{128, 128, 93}));
    EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 1, 1}));
    EXPECT_EQ(v.origin, (std::array<double, 3>{0, 0, 1}));
    EXPECT_EQ(v.axes, DenseVolume{}.axes);
    const std::string text = fileText(file);
    const std::size_t tag = text.find("<AppendedData");
    ASSERT_NE(tag, std::string::npos);
    const std::size_t start = text.find('_', tag) + 1;
    const ByteVec raw = decodeVtkZlibBase64(text.substr(start, text.find('<', start) - start));
    ASSERT_EQ(raw.size(), 128u * 128u * 93u * 2u);
    ASSERT_EQ(v.values.size(), raw.size() / 2);
    for (std::size_t n = 0; n < v.values.size(); ++n)
        ASSERT_EQ(v.values[n], float(raw[2 * n] | raw[2 * n + 1] << 8)) << n;
    const MinMax r = valueRange(v);
    EXPECT_EQ(r.min, 0.f);
    EXPECT_EQ(r.max, 4095.f);
    // A few voxels by coordinate.
    for (auto [i, j, k] : {std::array<int, 3>{0, 0, 0}, {64, 64, 46}, {127, 127, 92}, {30, 90, 10}}) {
        const std::size_t n = (std::size_t(k) * 128 + j) * 128 + i;
        EXPECT_EQ(v.at(i, j, k), float(raw[2 * n] | raw[2 * n + 1] << 8));
    }
}

TEST(VtiReader, Hydrogen64EqualsTheRawFileDecodedFromIt)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const DenseVolume v = readVti(dir / "hydrogen64" / "hydrogen.vti");  // inline base64, zlib
    ASSERT_EQ(v.dims, (std::array<int, 3>{64, 64, 64}));
    const std::string raw = fileText(dir / "hydrogen64" / "hydrogen_64x64x64_float32.raw");
    ASSERT_EQ(raw.size(), v.values.size() * 4);
    for (std::size_t n = 0; n < v.values.size(); ++n) {
        float f;
        std::memcpy(&f, raw.data() + 4 * n, 4);
        ASSERT_EQ(v.values[n], f) << n;
    }
}

std::string vti(const std::string& fileAttrs, const std::string& imageAttrs, const std::string& array,
                const std::string& appended = "")
{
    return "<?xml version=\"1.0\"?>\n<!-- a comment <Piece> -->\n<VTKFile type=\"ImageData\" "
           "version=\"1.0\" " +
           fileAttrs + ">\n  <ImageData " + imageAttrs +
           ">\n    <Piece Extent=\"1 4 0 2 5 6\">\n      <PointData Scalars=\"s\">\n" +
           "        <DataArray type=\"Float32\" Name=\"other\" format=\"ascii\">" + std::string(24 * 2, ' ') +
           "</DataArray>\n" + array +
           "\n      </PointData>\n      <CellData/>\n    </Piece>\n  </ImageData>\n" + appended +
           "</VTKFile>\n";
}

const std::string kImage = "WholeExtent=\"1 4 0 2 5 6\" Origin=\"1 2 3\" Spacing=\"0.5 1 2\" "
                           "Direction=\"0 -1 0 1 0 0 0 0 1\"";

std::vector<double> ramp()
{
    std::vector<double> v(24);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = double(i) * 3 - 30;
    return v;
}

void expectRamp(const DenseVolume& v)
{
    ASSERT_EQ(v.dims, (std::array<int, 3>{4, 3, 2}));
    const auto r = ramp();
    for (std::size_t n = 0; n < r.size(); ++n) ASSERT_EQ(v.values[n], float(r[n])) << n;
}

TEST(VtiReader, GeometryFromExtentOriginSpacingAndDirection)
{
    const fs::path file = scratchDir() / "a.vti";
    std::string values;
    for (double x : ramp()) values += std::to_string(x) + " ";
    writeText(file,
              vti("byte_order=\"LittleEndian\"", kImage,
                  "<DataArray type=\"Int16\" Name=\"s\" format=\"ascii\">\n" + values + "\n</DataArray>"));
    const DenseVolume v = readVti(file);
    expectRamp(v);
    EXPECT_EQ(v.spacing, (std::array<double, 3>{0.5, 1, 2}));
    // Direction is row-major: axis i is its first column (0, 1, 0), axis j (-1, 0, 0).
    EXPECT_EQ(v.axes[0], (std::array<double, 3>{0, 1, 0}));
    EXPECT_EQ(v.axes[1], (std::array<double, 3>{-1, 0, 0}));
    EXPECT_EQ(v.axes[2], (std::array<double, 3>{0, 0, 1}));
    // The first point is extent (1, 0, 5): Origin + 1 * 0.5 * (0,1,0) + 5 * 2 * (0,0,1).
    EXPECT_EQ(v.origin, (std::array<double, 3>{1, 2.5, 13}));
}

TEST(VtiReader, InlineBinaryUncompressedBigEndian)
{
    const fs::path file = scratchDir() / "b.vti";
    const ByteVec data = encode<std::int32_t>(ramp(), ByteOrder::Big);
    const ByteVec head = encode<std::uint32_t>({double(data.size())}, ByteOrder::Big);
    writeText(file, vti("byte_order=\"BigEndian\"", kImage,
                        "<DataArray type=\"Int32\" Name=\"s\" format=\"binary\">\n  " +
                            base64(concat(head, data)) + "\n</DataArray>"));
    expectRamp(readVti(file));
}

TEST(VtiReader, AppendedRawZlibWithUInt64Headers)
{
    const fs::path file = scratchDir() / "c.vti";
    const ByteVec data = encode<double>(ramp(), ByteOrder::Little);
    // Two blocks of 128 bytes and a last one of 192 - 128 = 64.
    ByteVec packed, sizes;
    for (std::size_t at = 0; at < data.size(); at += 128) {
        const ByteVec part(data.begin() + std::ptrdiff_t(at),
                           data.begin() + std::ptrdiff_t(std::min<std::size_t>(at + 128, data.size())));
        uLongf n = compressBound(uLong(part.size()));
        ByteVec z(n);
        ASSERT_EQ(compress(z.data(), &n, part.data(), uLong(part.size())), Z_OK);
        z.resize(n);
        sizes = concat(sizes, encode<std::uint64_t>({double(n)}, ByteOrder::Little));
        packed = concat(packed, z);
    }
    const ByteVec head = concat(encode<std::uint64_t>({2, 128, 64}, ByteOrder::Little), sizes);
    const ByteVec junk(7, 'x');  // another array's bytes before this one's offset
    const ByteVec appended = concat(concat(junk, head), packed);
    const std::string before =
        vti("byte_order=\"LittleEndian\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\"", kImage,
            "<DataArray type=\"Float64\" Name=\"s\" format=\"appended\" offset=\"7\"/>",
            "  <AppendedData encoding=\"raw\">\n   _");
    const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
    const std::string head0 = before.substr(0, before.rfind("</VTKFile>"));
    writeBytes(file, concat(concat(ByteVec(head0.begin(), head0.end()), appended),
                            ByteVec(tail.begin(), tail.end())));
    expectRamp(readVti(file));
}

TEST(VtiReader, BadInputIsRefusedByName)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(shared);
    const fs::path dir = scratchDir();
    // Truncated: headsq cut in the middle of its appended data.
    const std::string whole = fileText(shared / "vti" / "headsq.vti");
    writeText(dir / "t.vti", whole.substr(0, whole.size() / 2));
    expectError([&] { readVti(dir / "t.vti"); }, {"t.vti", "array 'MetaImage'", "the data is cut short"});
    // A flipped byte in the compressed data: zlib refuses the block.
    std::string bad = whole;
    bad[whole.size() / 2] = bad[whole.size() / 2] == 'A' ? 'B' : 'A';
    writeText(dir / "z.vti", bad);
    expectError([&] { readVti(dir / "z.vti"); }, {"z.vti", "block"});
    // Zero dims (an empty extent).
    const std::string arr = "<DataArray type=\"Int16\" Name=\"s\" format=\"ascii\">1</DataArray>";
    writeText(dir / "e.vti", vti("", "WholeExtent=\"1 4 0 -1 5 6\"", arr));
    expectError([&] { readVti(dir / "e.vti"); }, {"e.vti", "axis y runs from 0 to -1"});
    // Wrong type.
    std::string values;
    for (int i = 0; i < 24; ++i) values += "1 ";
    writeText(
        dir / "w.vti",
        vti("", kImage, "<DataArray type=\"Int64\" Name=\"s\" format=\"ascii\">" + values + "</DataArray>"));
    expectError([&] { readVti(dir / "w.vti"); }, {"w.vti", "'Int64' is not read"});
    // Too few ascii values, vectors, another dataset type, a missing attribute, bad base64.
    writeText(dir / "f.vti", vti("", kImage, arr));
    expectError([&] { readVti(dir / "f.vti"); }, {"f.vti", "1 ascii values", "24"});
    writeText(
        dir / "v.vti",
        vti("", kImage, "<DataArray type=\"Int16\" Name=\"s\" NumberOfComponents=\"3\" format=\"ascii\"/>"));
    expectError([&] { readVti(dir / "v.vti"); }, {"v.vti", "3 components"});
    writeText(dir / "p.vti", "<VTKFile type=\"PolyData\"><PolyData/></VTKFile>");
    expectError([&] { readVti(dir / "p.vti"); }, {"p.vti", "PolyData", "only ImageData"});
    writeText(dir / "m.vti", vti("", "Origin=\"0 0 0\"", arr));
    expectError([&] { readVti(dir / "m.vti"); }, {"m.vti", "WholeExtent"});
    writeText(dir / "b.vti",
              vti("", kImage, "<DataArray type=\"Int16\" Name=\"s\" format=\"binary\">AAA*AAAA</DataArray>"));
    expectError([&] { readVti(dir / "b.vti"); }, {"b.vti", "not base64"});
    writeText(dir / "x.vti", "not xml at all");
    expectError([&] { readVti(dir / "x.vti"); }, {"x.vti", "VTKFile"});
}

}  // namespace
}  // namespace isocut
