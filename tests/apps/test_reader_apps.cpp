// The new formats (DICOM, NIfTI, MetaImage, VTK) through the apps: the
// summary prints the transform, an oblique volume renders exactly as the same
// samples axis-aligned, and the library-backed readers' bad input (truncated,
// zero dims, wrong type) is refused by the apps with a message and no output.
#include "image/image_compare.h"
#include "image/image_file.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using isocut::testing::fileCount;
using isocut::testing::runApp;
using isocut::testing::scratchDir;

namespace {

void writeBytes(const fs::path& p, const std::string& bytes)
{
    std::ofstream out(p, std::ios::binary);
    out << bytes;
}

std::string fileBytes(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A MetaImage of float samples F(world) at its voxels' world positions.
template <class F>
void writeMha(const fs::path& p, std::array<int, 3> dims, std::array<double, 3> spacing,
              std::array<double, 3> origin, const std::string& matrix,
              std::array<std::array<double, 3>, 3> axes, F field)
{
    std::ostringstream h;
    h << "NDims = 3\nDimSize = " << dims[0] << " " << dims[1] << " " << dims[2]
      << "\nElementType = MET_FLOAT\n"
      << "ElementSpacing = " << spacing[0] << " " << spacing[1] << " " << spacing[2]
      << "\nOffset = " << origin[0] << " " << origin[1] << " " << origin[2]
      << "\nTransformMatrix = " << matrix << "\nElementDataFile = LOCAL\n";
    std::string data;
    for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; ++j)
            for (int i = 0; i < dims[0]; ++i) {
                std::array<double, 3> w = origin;
                const int idx[3] = {i, j, k};
                for (int a = 0; a < 3; ++a)
                    for (int c = 0; c < 3; ++c) w[c] += idx[a] * spacing[a] * axes[a][c];
                const float v = float(field(w[0], w[1], w[2]));
                data.append(reinterpret_cast<const char*>(&v), 4);
            }
    writeBytes(p, h.str() + data);
}

double blob(double x, double y, double z)
{
    const double a = (x + 6) / 5, b = (y - 14) / 9, c = (z - 11) / 8;
    return 1 - a * a - b * b - c * c;
}

TEST(ReaderApps, AnObliqueVolumeRendersAsItsAxisAlignedTwin)
{
    const fs::path dir = scratchDir();
    // A: rotated 90 degrees about z, i → +y, j → -x; B: the same world samples, axis-aligned.
    const int nx = 20, ny = 14, nz = 12;
    writeMha(dir / "a.mha", {nx, ny, nz}, {1.5, 1, 2}, {0, 0, 0}, "0 1 0 -1 0 0 0 0 1",
             {{{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}}}, blob);
    writeMha(dir / "b.mha", {ny, nx, nz}, {1, 1.5, 2}, {-(ny - 1.0), 0, 0}, "1 0 0 0 1 0 0 0 1",
             {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, blob);
    const auto ca =
        runApp("isocut-convert", {(dir / "a.mha").string(), "-T", "0", "-o", (dir / "a.vdb").string()});
    ASSERT_EQ(ca.exitCode, 0) << ca.err;
    EXPECT_NE(
        ca.out.find("transform  origin (0, 0, 0); i step (0, 1.5, 0); j step (-1, 0, 0); k step (0, 0, 2)"),
        std::string::npos)
        << ca.out;
    for (const char* n : {"a", "b"}) {
        const auto r =
            runApp("isocut-render", {"--volume", (dir / (std::string(n) + ".mha")).string(), "-T", "0",
                                     "--size", "64x48", "-o", (dir / (std::string(n) + ".png")).string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    const isocut::Rgb8Image a = isocut::readRgb8(dir / "a.png"), b = isocut::readRgb8(dir / "b.png");
    std::set<std::array<unsigned char, 3>> colours;
    for (std::size_t n = 0; n + 2 < a.rgb.size(); n += 3)
        colours.insert({a.rgb[n], a.rgb[n + 1], a.rgb[n + 2]});
    EXPECT_GT(colours.size(), 20u) << "the blob is not in the image";
    // Index-space rays differ (other axes, other rounding): allow a shading step.
    const isocut::ImageDifference d = isocut::compareImages(a, b, 2);
    std::printf("[ oblique ] rotated vs axis-aligned: %zu of %zu pixels differ by more than 2, max %g\n",
                d.pixelsOverTolerance, d.pixels, d.maxAbsAll());
    EXPECT_LE(d.pixelsOverTolerance, d.pixels / 200) << "max " << d.maxAbsAll();
}

TEST(ReaderApps, EverySharedSampleConvertsWithItsTransform)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(shared);
    const fs::path dir = scratchDir();
    struct Case {
        fs::path input;
        std::string dims, transform;
    };
    const std::vector<Case> cases = {
        {shared / "dicom_ct", "512 x 512 x 28",
         "origin (-115.5, -1.85, 696.21); i step (0.451172, 0, 0); j step (0, 0.451172, 0); k step (0, 0, "
         "5)"},
        {shared / "nifti" / "MNI152_2009_template.nii.gz", "193 x 229 x 193", "origin (-96, -132, -78)"},
        {shared / "mha" / "HeadMRVolume.mhd", "48 x 62 x 42", "i step (4, 0, 0)"},
        {shared / "vti" / "headsq.vti", "128 x 128 x 93", "origin (0, 0, 1)"}};
    for (const Case& c : cases) {
        const auto r =
            runApp("isocut-convert", {c.input.string(), "-T", "100", "-q", "-o", (dir / "o.vdb").string()});
        ASSERT_EQ(r.exitCode, 0) << c.input << r.err;
        const auto s = runApp("isocut-convert", {c.input.string()});  // the summary, then the refusal
        EXPECT_NE(s.out.find(c.dims), std::string::npos) << c.input << s.out;
        EXPECT_NE(s.out.find(c.transform), std::string::npos) << c.input << s.out;
    }
}

// A NIfTI-1 header at the specification's offsets (int16 4x3x2 unless changed).
std::string niftiHeader(std::array<short, 4> dim, short datatype, short bitpix)
{
    std::string h(352, '\0');
    const auto put = [&](std::size_t at, auto v) { std::memcpy(h.data() + at, &v, sizeof v); };
    put(0, std::int32_t(348));
    put(40, std::int16_t(dim[0]));
    for (int a = 1; a < 4; ++a) put(40 + 2 * a, std::int16_t(dim[a]));
    for (int a = 4; a < 8; ++a) put(40 + 2 * a, std::int16_t(1));
    put(70, datatype);
    put(72, bitpix);
    for (int a = 0; a < 8; ++a) put(76 + 4 * a, 1.0f);
    put(108, 352.0f);
    std::memcpy(h.data() + 344, "n+1\0", 4);
    return h;
}

void expectRefused(const std::vector<std::string>& args, const fs::path& outDir, const std::string& piece)
{
    const auto r = runApp("isocut-convert", args);
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find(piece), std::string::npos) << r.err;
    EXPECT_EQ(fileCount(outDir), 0u) << "a refusal wrote something";
}

TEST(ReaderApps, LibraryReadersRefuseBadInputThroughTheApps)
{
    const fs::path in = scratchDir(), out = scratchDir();
    const std::string o = (out / "x.vdb").string();
    // NIfTI: a good one first, then truncated, zero dims, wrong type.
    writeBytes(in / "good.nii", niftiHeader({3, 4, 3, 2}, 4, 16) + std::string(48, '\x01'));
    ASSERT_EQ(
        runApp("isocut-convert", {(in / "good.nii").string(), "-T", "0", "-q", "-o", (in / "g.vdb").string()})
            .exitCode,
        0);
    writeBytes(in / "t.nii", niftiHeader({3, 4, 3, 2}, 4, 16) + std::string(40, '\x01'));
    expectRefused({(in / "t.nii").string(), "-T", "0", "-o", o}, out, "cut short");
    writeBytes(in / "z.nii", niftiHeader({3, 4, 0, 2}, 4, 16) + std::string(48, '\x01'));
    expectRefused({(in / "z.nii").string(), "-T", "0", "-o", o}, out, "dim[2] is 0");
    writeBytes(in / "w.nii", niftiHeader({3, 4, 3, 2}, 1792, 128) + std::string(24 * 16, '\x01'));
    expectRefused({(in / "w.nii").string(), "-T", "0", "-o", o}, out, "is not read");
    expectRefused({(in / "good.nii").string(), "--frame", "1", "-T", "0", "-o", o}, out,
                  "frame 1 is out of range");
    // A .mha forced to be read as NIfTI, and --series on a non-DICOM file.
    writeBytes(in / "m.mha",
               "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                   std::string(8, '\x02'));
    expectRefused({(in / "m.mha").string(), "--format", "nifti", "-T", "0", "-o", o}, out, "not a NIfTI");
    expectRefused({(in / "m.mha").string(), "--series", "0", "-T", "0", "-o", o}, out,
                  "--series picks a DICOM");
    // DICOM: a folder without DICOM files, forced.
    fs::create_directories(in / "empty");
    writeBytes(in / "empty" / "notes.txt", "not dicom");
    expectRefused({(in / "empty").string(), "--format", "dicom", "-T", "0", "-o", o}, out,
                  "no DICOM image files");
}

TEST(ReaderApps, DicomSeriesAndTruncationThroughTheApps)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(shared);
    const fs::path in = scratchDir(), out = scratchDir();
    const std::string o = (out / "x.vdb").string();
    for (const char* f : {"I10", "I20", "I30"}) fs::copy_file(shared / "dicom_ct" / f, in / f);
    ASSERT_EQ(
        runApp("isocut-convert", {in.string(), "-T", "0", "-q", "-o", (in / "g.vdb").string()}).exitCode, 0);
    fs::remove(in / "g.vdb");
    expectRefused({in.string(), "--series", "5", "-T", "0", "-o", o}, out, "no series '5'");
    const std::string b = fileBytes(in / "I20");
    writeBytes(in / "I20", b.substr(0, b.size() - 1000));
    expectRefused({in.string(), "-T", "0", "-o", o}, out, "cut short");
    const auto r = runApp("isocut-render", {"--volume", in.string(), "-T", "0", "--size", "8x8", "-o",
                                            (out / "x.png").string()});
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find("cut short"), std::string::npos) << r.err;
    EXPECT_EQ(fileCount(out), 0u);
}

}  // namespace
