#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/density_grid.h"
#include "volume/dicom_reader.h"

#include <gdcmAnonymizer.h>
#include <gdcmAttribute.h>
#include <gdcmImageChangeTransferSyntax.h>
#include <gdcmImageReader.h>
#include <gdcmImageWriter.h>
#include <gdcmReader.h>
#include <gdcmTag.h>
#include <gdcmWriter.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

ByteVec fileBytes(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return ByteVec(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The test's own look at an Explicit VR Little Endian file: the value of a
// short-VR element (DS, IS, ...) found by its tag bytes, and the pixel data.
std::string elementText(const ByteVec& b, std::uint16_t group, std::uint16_t element)
{
    const unsigned char key[4] = {std::uint8_t(group), std::uint8_t(group >> 8), std::uint8_t(element),
                                  std::uint8_t(element >> 8)};
    for (std::size_t i = 132; i + 8 < b.size(); ++i) {
        if (std::memcmp(b.data() + i, key, 4) != 0 || !std::isupper(b[i + 4]) || !std::isupper(b[i + 5]))
            continue;
        const std::size_t len = b[i + 6] | b[i + 7] << 8;
        return std::string(b.begin() + std::ptrdiff_t(i + 8), b.begin() + std::ptrdiff_t(i + 8 + len));
    }
    return {};
}

std::vector<double> backslashNumbers(const std::string& s)
{
    std::vector<double> out;
    std::stringstream is(s);
    for (std::string part; std::getline(is, part, '\\');) out.push_back(std::stod(part));
    return out;
}

// Pixel data (7FE0,0010) OW: the last such element; 16-bit samples.
std::vector<std::uint16_t> pixels(const ByteVec& b)
{
    const unsigned char key[6] = {0xe0, 0x7f, 0x10, 0x00, 'O', 'W'};
    std::size_t at = 0;
    for (std::size_t i = 0; i + 12 < b.size(); ++i)
        if (std::memcmp(b.data() + i, key, 6) == 0) at = i;
    const std::size_t len = std::size_t(b[at + 8]) | std::size_t(b[at + 9]) << 8 |
                            std::size_t(b[at + 10]) << 16 | std::size_t(b[at + 11]) << 24;
    std::vector<std::uint16_t> out(len / 2);
    for (std::size_t n = 0; n < out.size(); ++n)
        out[n] = std::uint16_t(b[at + 12 + 2 * n] | b[at + 13 + 2 * n] << 8);
    return out;
}

struct SampleSlice {
    fs::path file;
    std::array<double, 3> position;
};

// The sample's files ordered by their own ImagePositionPatient z (axial, IOP 1\0\0\0\1\0).
std::vector<SampleSlice> sampleSlices(const fs::path& dir)
{
    std::vector<SampleSlice> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().filename() == "README.md") continue;
        const auto p = backslashNumbers(elementText(fileBytes(e.path()), 0x0020, 0x0032));
        out.push_back({e.path(), {p.at(0), p.at(1), p.at(2)}});
    }
    std::sort(out.begin(), out.end(),
              [](const auto& a, const auto& b) { return a.position[2] < b.position[2]; });
    return out;
}

// Copies a DICOM file through GDCM with some elements replaced.
void copyWith(const fs::path& from, const fs::path& to,
              const std::vector<std::pair<gdcm::Tag, std::string>>& edits)
{
    gdcm::Reader r;
    r.SetFileName(from.c_str());
    ASSERT_TRUE(r.Read()) << from;
    gdcm::Anonymizer a;
    a.SetFile(r.GetFile());
    for (const auto& [tag, value] : edits) {
        if (tag == gdcm::Tag(0x0028, 0x0010)) {  // Rows is binary (US)
            gdcm::Attribute<0x0028, 0x0010> rows;
            rows.SetValue(std::uint16_t(std::stoi(value)));
            r.GetFile().GetDataSet().Replace(rows.GetAsDataElement());
        } else {
            ASSERT_TRUE(a.Replace(tag, value.c_str())) << tag;
        }
    }
    gdcm::Writer w;
    w.SetFile(a.GetFile());
    w.SetFileName(to.c_str());
    ASSERT_TRUE(w.Write()) << to;
}

const gdcm::Tag kPosition(0x0020, 0x0032), kOrientation(0x0020, 0x0037), kSeries(0x0020, 0x000e),
    kSlope(0x0028, 0x1053), kBetween(0x0018, 0x0088), kThickness(0x0018, 0x0050), kRows(0x0028, 0x0010);

// prefix + k (a helper, as GCC 12 warns falsely on "literal" + std::to_string).
fs::path named(const fs::path& dir, const std::string& prefix, std::size_t k)
{
    std::string name = prefix;
    name += std::to_string(k);
    return dir / name;
}

std::string position(double x, double y, double z)
{
    std::ostringstream os;
    os.precision(10);
    os << x << "\\" << y << "\\" << z;
    return os.str();
}

class DicomReader : public ::testing::Test {
  protected:
    void SetUp() override
    {
        shared_ = sharedVolumes();
        if (shared_.empty()) {
            if (inCI()) FAIL() << "../shared/volumes is missing (required in CI)";
            GTEST_SKIP() << "../shared/volumes not found; set ISOCUT_SHARED_VOLUMES";
        }
        slices_ = sampleSlices(shared_ / "dicom_ct");
        ASSERT_EQ(slices_.size(), 28u);
    }
    // The first n slices (by position), each through copyWith with edits(k).
    fs::path series(std::size_t n,
                    const std::function<std::vector<std::pair<gdcm::Tag, std::string>>(std::size_t)>& edits,
                    const std::string& name = "s")
    {
        const fs::path dir = scratchDir() / name;
        fs::create_directories(dir);
        for (std::size_t k = 0; k < n; ++k) copyWith(slices_[k].file, named(dir, "f", (k * 7) % n), edits(k));
        return dir;
    }
    fs::path shared_;
    std::vector<SampleSlice> slices_;
};

TEST_F(DicomReader, TheSampleSeriesMatchesItsTagsAndAnIndependentDecode)
{
    const DenseVolume v = readDicom(shared_ / "dicom_ct");
    ASSERT_EQ(v.dims, (std::array<int, 3>{512, 512, 28}));
    EXPECT_DOUBLE_EQ(v.spacing[0], 0.451171875);
    EXPECT_DOUBLE_EQ(v.spacing[1], 0.451171875);
    EXPECT_NEAR(v.spacing[2], 5, 1e-9);
    EXPECT_EQ(v.origin, slices_[0].position);
    EXPECT_NEAR(v.origin[2], 696.21, 1e-9);
    EXPECT_EQ(v.axes, DenseVolume{}.axes);
    // Slices in position order, each: 12 stored bits, unsigned, intercept -1024.
    for (int k : {0, 1, 13, 27}) {
        const ByteVec bytes = fileBytes(slices_[std::size_t(k)].file);
        EXPECT_EQ(elementText(bytes, 0x0028, 0x1052).substr(0, 5), "-1024");
        const std::vector<std::uint16_t> raw = pixels(bytes);
        ASSERT_EQ(raw.size(), 512u * 512u);
        for (int j = 0; j < 512; ++j)
            for (int i = 0; i < 512; ++i)
                ASSERT_EQ(v.at(i, j, k), float(int(raw[std::size_t(j) * 512 + i] & 0x0fff) - 1024))
                    << i << " " << j << " " << k;
    }
    const MinMax r = valueRange(v);
    EXPECT_EQ(r.min, -1024.f);
    EXPECT_EQ(r.max, 782.f);
    // Any file of the series reads the same series.
    const DenseVolume w = readDicom(slices_[5].file);
    EXPECT_EQ(w.values, v.values);
}

TEST_F(DicomReader, ShuffledNamesGiveTheSameVolume)
{
    const fs::path dir =
        series(6, [](std::size_t) { return std::vector<std::pair<gdcm::Tag, std::string>>{}; });
    const DenseVolume v = readDicom(dir);
    ASSERT_EQ(v.dims, (std::array<int, 3>{512, 512, 6}));
    for (std::size_t k = 0; k < 6; ++k) {
        const std::vector<std::uint16_t> raw = pixels(fileBytes(slices_[k].file));
        for (std::size_t n = 0; n < raw.size(); n += 997)
            ASSERT_EQ(v.values[k * raw.size() + n], float(int(raw[n] & 0x0fff) - 1024)) << k << " " << n;
    }
}

TEST_F(DicomReader, SpacingComesFromPositionsNotTheTags)
{
    const fs::path dir = series(4, [](std::size_t) {
        return std::vector<std::pair<gdcm::Tag, std::string>>{{kBetween, "2.5"}, {kThickness, "1"}};
    });
    EXPECT_NEAR(readDicom(dir).spacing[2], 5, 1e-9);
}

TEST_F(DicomReader, RescaleSlopeAppliesPerFile)
{
    const fs::path dir = series(3, [](std::size_t k) {
        return k == 1 ? std::vector<std::pair<gdcm::Tag, std::string>>{{kSlope, "2"}}
                      : std::vector<std::pair<gdcm::Tag, std::string>>{};
    });
    const DenseVolume v = readDicom(dir);
    for (std::size_t k = 0; k < 3; ++k) {
        const std::vector<std::uint16_t> raw = pixels(fileBytes(slices_[k].file));
        const double slope = k == 1 ? 2 : 1;
        for (std::size_t n = 0; n < raw.size(); n += 1009)
            ASSERT_EQ(v.values[k * raw.size() + n], float(slope * (raw[n] & 0x0fff) - 1024)) << k << " " << n;
    }
}

TEST_F(DicomReader, AnObliqueSeriesBecomesItsTransform)
{
    // Rotated 30 degrees about the patient's y axis: row (c, 0, -s), column (0, 1, 0),
    // normal row x column = (s, 0, c); positions step 5 mm along it.
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    const std::array<double, 3> o{-100, -50, 700};
    const fs::path dir = series(4, [&](std::size_t k) {
        std::ostringstream iop;
        iop.precision(12);
        iop << c << "\\0\\" << -s << "\\0\\1\\0";
        return std::vector<std::pair<gdcm::Tag, std::string>>{
            {kOrientation, iop.str()}, {kPosition, position(o[0] + 5.0 * k * s, o[1], o[2] + 5.0 * k * c)}};
    });
    const DenseVolume v = readDicom(dir);
    EXPECT_NEAR(v.spacing[2], 5, 1e-6);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(v.origin[a], o[a], 1e-6);
    const std::array<std::array<double, 3>, 3> want{{{c, 0, -s}, {0, 1, 0}, {s, 0, c}}};
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(v.axes[a][k], want[a][k], 1e-9) << a << " " << k;
}

// A series scanned with the gantry tilted 11.3 degrees: each slice's position
// moves 1 mm in y (within the axial slice plane) for every 5 mm in z. Kept
// as a shear, every voxel of the grid must sit where its file's
// ImagePositionPatient and PixelSpacing put it; the positions are the ones
// the test wrote, the spacing read from the sample's bytes.
TEST_F(DicomReader, AGantryTiltIsKeptAsAShearOnRequest)
{
    const fs::path dir = series(5, [&](std::size_t k) {
        return std::vector<std::pair<gdcm::Tag, std::string>>{
            {kPosition, position(-20, -10.0 + k, 30 + 5.0 * k)}};
    });
    const DenseVolume v = readDicom(dir, "", std::nullopt, true);
    ASSERT_EQ(v.dims[2], 5);
    const auto ps = backslashNumbers(elementText(fileBytes(slices_[0].file), 0x0028, 0x0030));
    ASSERT_EQ(ps.size(), 2u);
    // Through the grid's transform, as the renderer sees the volume.
    const openvdb::FloatGrid::Ptr grid = makeDensityGrid(v);
    const auto world = [&](int i, int j, int k) {
        const openvdb::Vec3d w = grid->transform().indexToWorld(openvdb::Coord(i, j, k));
        return std::array<double, 3>{w.x(), w.y(), w.z()};
    };
    for (int k = 0; k < 5; ++k)
        for (const auto& [i, j] :
             {std::pair{0, 0}, std::pair{511, 0}, std::pair{37, 300}, std::pair{511, 511}}) {
            // Axial slices (IOP 1\0\0\0\1\0): column i along x, row j along y.
            const std::array<double, 3> want{-20 + i * ps[1], -10.0 + k + j * ps[0], 30 + 5.0 * k};
            const auto got = world(i, j, k);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(got[c], want[c], 1e-6) << "voxel " << i << " " << j << " " << k;
        }
    // The slice step is sqrt(1 + 25) mm along (0, 1, 5) / sqrt(26); the pixels are the files'.
    EXPECT_NEAR(v.spacing[2], std::sqrt(26.0), 1e-9);
    const DenseVolume straight = readDicom(series(
        5,
        [](std::size_t k) {
            return std::vector<std::pair<gdcm::Tag, std::string>>{
                {kPosition, position(-20, -10, 30 + 5.0 * k)}};
        },
        "straight"));
    EXPECT_EQ(v.values, straight.values);
}

TEST_F(DicomReader, CompressedTransferSyntaxesDecodeThroughGdcm)
{
    // The first 3 slices rewritten RLE Lossless and JPEG Lossless by GDCM read as the originals do.
    for (const gdcm::TransferSyntax::TSType ts :
         {gdcm::TransferSyntax::RLELossless, gdcm::TransferSyntax::JPEGLosslessProcess14_1}) {
        const fs::path dir = scratchDir() / "compressed";
        fs::create_directories(dir);
        for (std::size_t k = 0; k < 3; ++k) {
            gdcm::ImageReader r;
            r.SetFileName(slices_[k].file.c_str());
            ASSERT_TRUE(r.Read());
            gdcm::ImageChangeTransferSyntax change;
            change.SetTransferSyntax(ts);
            change.SetInput(r.GetImage());
            ASSERT_TRUE(change.Change());
            gdcm::ImageWriter w;
            w.SetFile(r.GetFile());
            w.SetImage(change.GetOutput());
            w.SetFileName(named(dir, "c", k).c_str());
            ASSERT_TRUE(w.Write());
            // Really compressed (encapsulated), not written back natively.
            EXPECT_LT(fs::file_size(named(dir, "c", k)), fs::file_size(slices_[k].file) * 9 / 10) << ts;
        }
        const DenseVolume v = readDicom(dir);
        ASSERT_EQ(v.dims, (std::array<int, 3>{512, 512, 3}));
        for (std::size_t k = 0; k < 3; ++k) {
            const std::vector<std::uint16_t> raw = pixels(fileBytes(slices_[k].file));
            for (std::size_t n = 0; n < raw.size(); ++n)
                ASSERT_EQ(v.values[k * raw.size() + n], float(int(raw[n] & 0x0fff) - 1024))
                    << ts << " " << k << " " << n;
        }
        fs::remove_all(dir);
    }
}

TEST_F(DicomReader, TwoSeriesInOneFolder)
{
    const fs::path dir = scratchDir() / "two";
    fs::create_directories(dir);
    for (std::size_t k = 0; k < 5; ++k) copyWith(slices_[k].file, named(dir, "a", k), {});
    for (std::size_t k = 0; k < 3; ++k)
        copyWith(slices_[k].file, named(dir, "b", k), {{kSeries, "1.2.3.4.5"}});
    const auto list = listDicomSeries(dir);
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[0].files, 5u);
    EXPECT_EQ(list[1].uid, "1.2.3.4.5");
    EXPECT_EQ(list[1].files, 3u);
    EXPECT_EQ(readDicom(dir).dims[2], 5);               // the largest
    EXPECT_EQ(readDicom(dir, "1").dims[2], 3);          // by index
    EXPECT_EQ(readDicom(dir, "1.2.3.4.5").dims[2], 3);  // by UID
    EXPECT_EQ(readDicom(dir / "b2").dims[2], 3);        // the named file's series
    expectError([&] { readDicom(dir, "9.9"); }, {"no series '9.9'", "0: ", "1: 1.2.3.4.5", "3 files"});
}

TEST_F(DicomReader, BadSeriesAreRefusedWithTheReason)
{
    // A missing slice: 0, 1, 3, 4.
    const fs::path missing = scratchDir() / "missing";
    fs::create_directories(missing);
    for (std::size_t k : {0, 1, 3, 4}) copyWith(slices_[k].file, named(missing, "m", k), {});
    expectError([&] { readDicom(missing); }, {"1 slice(s) missing", "m1", "m3"});
    // Unequal gaps.
    const double z[4] = {0, 5, 10, 17};
    const fs::path unequal = series(
        4,
        [&](std::size_t k) {
            return std::vector<std::pair<gdcm::Tag, std::string>>{{kPosition, position(0, 0, z[k])}};
        },
        "unequal");
    expectError([&] { readDicom(unequal); }, {"unequal slice spacing", "5", "7"});
    // Gantry tilt: positions drift 1 mm in y per slice.
    const fs::path tilt = series(
        4,
        [&](std::size_t k) {
            return std::vector<std::pair<gdcm::Tag, std::string>>{
                {kPosition, position(0, double(k), 5.0 * k)}};
        },
        "tilt");
    expectError([&] { readDicom(tilt); }, {"gantry tilt", "1 mm within the slice plane", "--keep-tilt"});
    // A tilt that changes from slice to slice cannot be one shear.
    const double drift[4] = {0, 1, 2, 4};
    const fs::path varying = series(
        4,
        [&](std::size_t k) {
            return std::vector<std::pair<gdcm::Tag, std::string>>{
                {kPosition, position(0, drift[k], 5.0 * k)}};
        },
        "varying");
    expectError([&] { readDicom(varying, "", std::nullopt, true); }, {"tilt changes from slice to slice"});
    // 0.2 mm a slice over 27 slices but one step straight: every tilted step is
    // within the tolerance of the mean step, the straight one is not.
    const fs::path oneStraight = series(
        27,
        [&](std::size_t k) {
            return std::vector<std::pair<gdcm::Tag, std::string>>{
                {kPosition, position(0, 0.2 * double(k <= 10 ? k : k - 1), 5.0 * k)}};
        },
        "onestraight");
    expectError([&] { readDicom(oneStraight, "", std::nullopt, true); },
                {"tilt changes from slice to slice"});
    // Mixed sizes.
    const fs::path mixed = series(
        3,
        [](std::size_t k) {
            return k == 2 ? std::vector<std::pair<gdcm::Tag, std::string>>{{kRows, "256"}}
                          : std::vector<std::pair<gdcm::Tag, std::string>>{};
        },
        "mixed");
    expectError([&] { readDicom(mixed); }, {"mixed sizes", "512 x 256"});
    // A truncated file.
    const fs::path cut = series(
        3, [](std::size_t) { return std::vector<std::pair<gdcm::Tag, std::string>>{}; }, "cut");
    const fs::path victim = cut / "f1";
    const ByteVec b = fileBytes(victim);
    writeBytes(victim, ByteVec(b.begin(), b.begin() + std::ptrdiff_t(b.size() / 2)));
    expectError([&] { readDicom(cut); }, {"f1", "cut short"});
    // No DICOM at all; one slice.
    const fs::path none = scratchDir() / "none";
    fs::create_directories(none);
    writeText(none / "x.txt", "hello");
    expectError([&] { readDicom(none); }, {"no DICOM image files"});
    const fs::path one = series(
        1, [](std::size_t) { return std::vector<std::pair<gdcm::Tag, std::string>>{}; }, "one");
    expectError([&] { readDicom(one); }, {"a single slice"});
}

}  // namespace
}  // namespace isocut
