#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/nifti_reader.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

// A NIfTI header written field by field at the offsets of the NIfTI-1 / -2
// specifications, in either byte order: the test's own writer, not niftilib's.
class Header {
  public:
    Header(std::size_t size, ByteOrder order) : b_(size, 0), order_(order) {}
    template <class T> Header& put(std::size_t at, T v)
    {
        unsigned char x[sizeof(T)];
        std::memcpy(x, &v, sizeof(T));
        if (order_ != nativeByteOrder()) std::reverse(x, x + sizeof(T));
        std::memcpy(b_.data() + at, x, sizeof(T));
        return *this;
    }
    Header& text(std::size_t at, const char* s, std::size_t n)
    {
        std::memcpy(b_.data() + at, s, n);
        return *this;
    }
    const ByteVec& bytes() const { return b_; }

  private:
    ByteVec b_;
    ByteOrder order_;
};

struct N1 {
    std::array<short, 8> dim{3, 4, 3, 2, 1, 1, 1, 1};
    short datatype = 4, bitpix = 16;                      // int16
    std::array<float, 8> pixdim{1, 2, 3, 4, 1, 1, 1, 1};  // pixdim[0] = qfac
    float voxOffset = 352, slope = 0, inter = 0;
    short qform = 0, sform = 0;
    std::array<float, 6> quatern{0, 0, 0, 0, 0, 0};  // b c d, offset x y z
    std::array<float, 12> srow{};
    const char* magic = "n+1\0";

    ByteVec header(ByteOrder order) const
    {
        Header h(352, order);
        h.put<std::int32_t>(0, 348);
        for (int i = 0; i < 8; ++i) h.put<std::int16_t>(40 + 2 * i, dim[i]);
        h.put<std::int16_t>(70, datatype).put<std::int16_t>(72, bitpix);
        for (int i = 0; i < 8; ++i) h.put<float>(76 + 4 * i, pixdim[i]);
        h.put<float>(108, voxOffset).put<float>(112, slope).put<float>(116, inter);
        h.put<std::int16_t>(252, qform).put<std::int16_t>(254, sform);
        for (int i = 0; i < 6; ++i) h.put<float>(256 + 4 * i, quatern[i]);
        for (int i = 0; i < 12; ++i) h.put<float>(280 + 4 * i, srow[i]);
        h.text(344, magic, 4);
        return h.bytes();
    }
};

std::vector<double> ramp(std::size_t n)
{
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = double(i) * 11 - 70;
    return v;
}

void expectAxis(const DenseVolume& v, int a, std::array<double, 3> dir)
{
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(v.axes[a][c], dir[c], 1e-6) << "axis " << a << " component " << c;
}

TEST(NiftiReader, Mni152MatchesItsHeaderAndAnIndependentDecode)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const fs::path file = dir / "nifti" / "MNI152_2009_template.nii.gz";
    const DenseVolume v = readNifti(file);
    EXPECT_EQ(v.dims, (std::array<int, 3>{193, 229, 193}));
    EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 1, 1}));
    EXPECT_EQ(v.origin, (std::array<double, 3>{-96, -132, -78}));
    EXPECT_EQ(v.axes, DenseVolume{}.axes);
    // Independent decode: zlib's gzread, int16 little-endian from vox_offset 3296.
    gzFile gz = gzopen(file.c_str(), "rb");
    ASSERT_NE(gz, nullptr);
    ByteVec all;
    unsigned char buf[65536];
    for (int n; (n = gzread(gz, buf, sizeof buf)) > 0;) all.insert(all.end(), buf, buf + n);
    gzclose(gz);
    ASSERT_EQ(all.size(), 3296u + 193u * 229u * 193u * 2u);
    ASSERT_EQ(std::memcmp(all.data() + 344, "n+1", 4), 0);
    for (std::size_t n = 0; n < v.values.size(); ++n) {
        const std::int16_t x = std::int16_t(all[3296 + 2 * n] | all[3296 + 2 * n + 1] << 8);
        ASSERT_EQ(v.values[n], float(x)) << n;
    }
    const MinMax r = valueRange(v);
    EXPECT_EQ(r.min, 0.f);
    EXPECT_EQ(r.max, 1570.f);
}

TEST(NiftiReader, BigEndianQformWithQfacAndScaling)
{
    const fs::path file = scratchDir() / "q.nii";
    N1 n;
    n.qform = 1;
    n.pixdim[0] = -1;  // qfac: the k axis flips
    const double s = std::sqrt(0.5);
    n.quatern = {0, 0, float(s), 10, 20, 30};  // 90 degrees about z
    n.slope = 2;
    n.inter = -10;
    const auto values = ramp(24);
    writeBytes(file, concat(n.header(ByteOrder::Big), encode<std::int16_t>(values, ByteOrder::Big)));
    const DenseVolume v = readNifti(file);
    ASSERT_EQ(v.dims, (std::array<int, 3>{4, 3, 2}));
    for (std::size_t i = 0; i < values.size(); ++i) ASSERT_EQ(v.values[i], float(values[i] * 2 - 10)) << i;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(v.spacing[a], a + 2, 1e-6);
    // R = rotation by 90 degrees about z: i → +y, j → -x; qfac -1: k → -z.
    expectAxis(v, 0, {0, 1, 0});
    expectAxis(v, 1, {-1, 0, 0});
    expectAxis(v, 2, {0, 0, -1});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(v.origin[c], 10.0 * (c + 1), 1e-6);
}

TEST(NiftiReader, SformWinsOverQform)
{
    const fs::path file = scratchDir() / "s.nii";
    N1 n;
    n.qform = 1;
    n.quatern = {0, 0, 0, 1, 1, 1};
    n.sform = 2;
    // An oblique sform: i → (0.6, 0.8, 0) * 2, j → (-0.8, 0.6, 0) * 3, k → (0, 0, 4).
    n.srow = {1.2f, -2.4f, 0, -5, 1.6f, 1.8f, 0, 6, 0, 0, 4, 7};
    n.datatype = 2;
    n.bitpix = 8;
    const auto values = ramp(24);
    writeBytes(file, concat(n.header(ByteOrder::Little), encode<std::uint8_t>(values, ByteOrder::Little)));
    const DenseVolume v = readNifti(file);
    EXPECT_NEAR(v.spacing[0], 2, 1e-6);
    EXPECT_NEAR(v.spacing[1], 3, 1e-6);
    EXPECT_NEAR(v.spacing[2], 4, 1e-6);
    expectAxis(v, 0, {0.6, 0.8, 0});
    expectAxis(v, 1, {-0.8, 0.6, 0});
    expectAxis(v, 2, {0, 0, 1});
    EXPECT_EQ(v.origin, (std::array<double, 3>{-5, 6, 7}));
    EXPECT_EQ(v.values[5], float(std::uint8_t(std::int64_t(values[5]))));
}

TEST(NiftiReader, FourDFramesAndHdrImgPairs)
{
    const fs::path dir = scratchDir();
    N1 n;
    n.dim = {4, 4, 3, 2, 3, 1, 1, 1};
    n.datatype = 16;
    n.bitpix = 32;
    const auto values = ramp(72);
    writeBytes(dir / "t.nii", concat(n.header(ByteOrder::Little), encode<float>(values, ByteOrder::Little)));
    expectError([&] { readNifti(dir / "t.nii"); }, {"t.nii", "3 volumes", "--frame"});
    const DenseVolume v = readNifti(dir / "t.nii", 2);
    ASSERT_EQ(v.values.size(), 24u);
    for (std::size_t i = 0; i < 24; ++i) ASSERT_EQ(v.values[i], float(values[48 + i])) << i;
    expectError([&] { readNifti(dir / "t.nii", 3); }, {"t.nii", "frame 3", "0 .. 2"});

    // 4-D with a single volume reads without --frame.
    N1 one;
    one.dim = {4, 4, 3, 2, 1, 1, 1, 1};
    writeBytes(dir / "one.nii",
               concat(one.header(ByteOrder::Little), encode<std::int16_t>(ramp(24), ByteOrder::Little)));
    EXPECT_EQ(readNifti(dir / "one.nii").values.size(), 24u);

    // A pair: magic ni1, vox_offset 0, the samples in the .img.
    N1 p;
    p.magic = "ni1\0";
    p.voxOffset = 0;
    const ByteVec ph = p.header(ByteOrder::Little);
    writeBytes(dir / "pair.hdr", ByteVec(ph.begin(), ph.begin() + 348));
    writeBytes(dir / "pair.img", encode<std::int16_t>(ramp(24), ByteOrder::Little));
    const DenseVolume w = readNifti(dir / "pair.hdr");
    for (std::size_t i = 0; i < 24; ++i) ASSERT_EQ(w.values[i], float(ramp(24)[i])) << i;
    EXPECT_EQ(w.spacing, (std::array<double, 3>{2, 3, 4}));  // no qform, no sform: pixdim
}

TEST(NiftiReader, NiftiTwo)
{
    const fs::path file = scratchDir() / "two.nii";
    Header h(544, ByteOrder::Little);
    h.put<std::int32_t>(0, 540).text(4, "n+2\0\r\n\032\n", 8);
    h.put<std::int16_t>(12, 512).put<std::int16_t>(14, 16);  // uint16
    const std::int64_t dim[8] = {3, 4, 3, 2, 1, 1, 1, 1};
    for (int i = 0; i < 8; ++i) h.put<std::int64_t>(16 + 8 * i, dim[i]);
    const double pixdim[8] = {1, 0.5, 0.5, 1.5, 1, 1, 1, 1};
    for (int i = 0; i < 8; ++i) h.put<double>(104 + 8 * i, pixdim[i]);
    h.put<std::int64_t>(168, 544).put<double>(176, 0.5).put<double>(184, 1);
    h.put<std::int32_t>(344, 1);  // qform: identity quaternion, offset
    h.put<double>(376, -1).put<double>(384, -2).put<double>(392, -3);
    const auto values = ramp(24);
    std::vector<double> positive(values);
    for (double& x : positive) x += 100;
    writeBytes(file, concat(h.bytes(), encode<std::uint16_t>(positive, ByteOrder::Little)));
    const DenseVolume v = readNifti(file);
    ASSERT_EQ(v.dims, (std::array<int, 3>{4, 3, 2}));
    for (std::size_t i = 0; i < 24; ++i) ASSERT_EQ(v.values[i], float(positive[i] * 0.5 + 1)) << i;
    EXPECT_EQ(v.origin, (std::array<double, 3>{-1, -2, -3}));
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(v.spacing[a], pixdim[a + 1], 1e-12);
}

TEST(NiftiReader, BadInputIsRefusedByName)
{
    const fs::path dir = scratchDir();
    N1 n;
    const ByteVec data = encode<std::int16_t>(ramp(24), ByteOrder::Little);
    // Truncated data.
    writeBytes(dir / "t.nii", concat(n.header(ByteOrder::Little), ByteVec(data.begin(), data.end() - 3)));
    expectError([&] { readNifti(dir / "t.nii"); }, {"t.nii", "holds 397 bytes", "needs 400", "cut short"});
    writeBytes(dir / "t.nii.gz",
               gzipBytes(concat(n.header(ByteOrder::Little), ByteVec(data.begin(), data.end() - 3))));
    expectError([&] { readNifti(dir / "t.nii.gz"); }, {"t.nii.gz", "cut short or unreadable"});
    // Zero dims.
    N1 z;
    z.dim = {3, 4, 0, 2, 1, 1, 1, 1};
    writeBytes(dir / "z.nii", concat(z.header(ByteOrder::Little), data));
    expectError([&] { readNifti(dir / "z.nii"); }, {"z.nii", "dim[2] is 0"});
    // Wrong type: complex64.
    N1 w;
    w.datatype = 32;
    w.bitpix = 64;
    writeBytes(dir / "w.nii", concat(w.header(ByteOrder::Little), ByteVec(24 * 8, 0)));
    expectError([&] { readNifti(dir / "w.nii"); }, {"w.nii", "datatype 32", "COMPLEX64", "not read"});
    // 2-D, not NIfTI at all, a truncated header, a missing file.
    N1 f;
    f.dim = {2, 4, 3, 1, 1, 1, 1, 1};
    writeBytes(dir / "f.nii", concat(f.header(ByteOrder::Little), data));
    expectError([&] { readNifti(dir / "f.nii"); }, {"f.nii", "2-D"});
    writeText(dir / "x.nii", std::string(400, 'x'));
    expectError([&] { readNifti(dir / "x.nii"); }, {"x.nii", "not a NIfTI-1 or NIfTI-2 header"});
    const ByteVec nh = n.header(ByteOrder::Little);
    writeBytes(dir / "h.nii", ByteVec(nh.begin(), nh.begin() + 100));
    expectError([&] { readNifti(dir / "h.nii"); }, {"h.nii", "not a NIfTI"});
    expectError([&] { readNifti(dir / "missing.nii"); }, {"missing.nii"});
}

}  // namespace
}  // namespace isocut
