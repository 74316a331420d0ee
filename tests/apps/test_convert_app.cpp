// isocut-convert end to end, as a user runs it: outputs, summaries, and every
// class of bad input (message names the problem, exit non-zero, no output file
// left behind, an existing output untouched).
#include "transverse/classify.h"
#include "transverse/converted_file.h"
#include "util/format.h"
#include "volume/density_grid.h"
#include "volume/generate_spec.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <fstream>

namespace fs = std::filesystem;
using isocut::testing::fileCount;
using isocut::testing::runApp;
using isocut::testing::scratchDir;

namespace {

void writeBytes(const fs::path& p, std::size_t n, unsigned char value = 7)
{
    std::ofstream out(p, std::ios::binary);
    std::string bytes(n, char(value));
    out.write(bytes.data(), std::streamsize(n));
}

// Runs the converter expecting failure; checks the message and that nothing
// new is left in dir.
void expectRefused(const std::vector<std::string>& args, const fs::path& dir, const std::string& needle)
{
    const std::size_t before = fileCount(dir);
    const auto r = runApp("isocut-convert", args);
    EXPECT_NE(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(fileCount(dir), before) << "a file was left behind";
}

}  // namespace

TEST(ConvertApp, GeneratedVolumeEndToEnd)
{
    const fs::path dir = scratchDir();
    const auto out = dir / "torus.vdb";
    const auto r =
        runApp("isocut-convert", {"-g", "torus:res=40", "-T", "0", "-T", "0.1", "-o", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("dims       40 x 40 x 40"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("histogram"), std::string::npos);
    EXPECT_NE(r.out.find("T=0.1"), std::string::npos);
    EXPECT_NE(r.out.find("leaf nodes"), std::string::npos);

    // The file holds what converting in-process gives.
    const auto cv = isocut::readConverted(out);
    ASSERT_EQ(cv.masks.size(), 2u);
    const auto spec = isocut::parseGeneratorSpec("torus:res=40");
    const auto grid = isocut::makeDensityGrid(isocut::generate(spec));
    for (int s = 0; s < 2; ++s) {
        const auto mask = isocut::classifyTransverse(*grid, s == 0 ? 0.f : 0.1f);
        EXPECT_GT(mask->activeVoxelCount(), 0u);
        EXPECT_TRUE(cv.masks[s]->tree().hasSameTopology(mask->tree()));
        const std::string count = isocut::withCommas(mask->activeVoxelCount());
        EXPECT_NE(r.out.find((s == 0 ? "T=0: " : "T=0.1: ") + count + " transverse cubes"), std::string::npos)
            << r.out;
        EXPECT_NE(r.out.find(isocut::withCommas(mask->tree().leafCount()) + " leaf nodes, " +
                             isocut::megabytes(mask->memUsage()) + "  [grid"),
                  std::string::npos)
            << r.out;
    }
    EXPECT_NE(r.out.find("memory     density grid " + isocut::megabytes(grid->memUsage()) + " (" +
                         isocut::withCommas(grid->tree().leafCount()) + " leaf nodes, " +
                         isocut::withCommas(grid->tree().activeTileCount()) + " active tiles)"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(fileCount(dir), 1u);  // no temporary left beside it
}

TEST(ConvertApp, DefaultVolumeNeedsNoArguments)
{
    const fs::path dir = scratchDir();
    const auto out = dir / "default.vdb";
    const auto r = runApp("isocut-convert", {"-o", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("nested"), std::string::npos) << r.out;
    EXPECT_GT(isocut::readConverted(out).masks.at(0)->activeVoxelCount(), 1000u);
}

TEST(ConvertApp, CThead)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    const fs::path dir = scratchDir();
    const auto out = dir / "cthead.vdb";
    const auto r = runApp("isocut-convert", {(vols / "CThead" / "CThead").string(), "--spacing", "1,1,2",
                                             "-T", "600", "-T", "1250", "-o", out.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("256 x 256 x 113"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("min 0  max 3272"), std::string::npos) << r.out;
    const auto cv = isocut::readConverted(out);
    ASSERT_EQ(cv.masks.size(), 2u);
    EXPECT_EQ(cv.density->voxelSize(), openvdb::Vec3d(1, 1, 2));
    const auto mask = isocut::classifyTransverse(*cv.density, 600.f);
    EXPECT_TRUE(cv.masks[0]->tree().hasSameTopology(mask->tree()));
    // The air is tiles: fewer leaves than the 32 x 32 x 15 blocks of the volume.
    const auto leaves = cv.density->tree().leafCount();
    EXPECT_LT(leaves, 32u * 32u * 15u);
    EXPECT_NE(r.out.find("memory     density grid "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(" + isocut::withCommas(leaves) + " leaf nodes, " +
                         isocut::withCommas(cv.density->tree().activeTileCount()) + " active tiles)"),
              std::string::npos)
        << r.out;
}

TEST(ConvertApp, BadInputIsRefusedCleanly)
{
    const fs::path dir = scratchDir();
    const std::string out = (dir / "out.vdb").string();
    expectRefused({(dir / "missing.raw").string(), "--dims", "4,4,4", "-T", "1", "-o", out}, dir,
                  "missing.raw");

    writeBytes(dir / "short.raw", 60);
    expectRefused({(dir / "short.raw").string(), "--dims", "4,4,4", "-T", "1", "-o", out}, dir, "64");
    expectRefused({(dir / "short.raw").string(), "--dims", "4,4,4", "-T", "1", "-o", out}, dir, "60");
    expectRefused({(dir / "short.raw").string(), "--dims", "0,4,4", "-T", "1", "-o", out}, dir,
                  "dimension x is 0");
    expectRefused({(dir / "short.raw").string(), "--dims", "3,4,5", "--type", "u12", "-T", "1", "-o", out},
                  dir, "u12");

    std::ofstream(dir / "broken.nrrd")
        << "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2\nencoding: raw\n\n";
    expectRefused({(dir / "broken.nrrd").string(), "-T", "1", "-o", out}, dir, "sizes");
    std::ofstream(dir / "nomagic.nrrd") << "type: float\ndimension: 3\n\n";
    expectRefused({(dir / "nomagic.nrrd").string(), "-T", "1", "-o", out}, dir, "nomagic.nrrd");

    // NaN voxels: refused with count and first coordinate; replaced when asked.
    {
        std::ofstream f(dir / "nan.raw", std::ios::binary);
        for (int n = 0; n < 8; ++n) {
            const float v = (n == 5 || n == 6) ? std::numeric_limits<float>::quiet_NaN() : float(n);
            f.write(reinterpret_cast<const char*>(&v), 4);
        }
    }
    expectRefused({(dir / "nan.raw").string(), "--dims", "2,2,2", "--type", "f32", "-T", "1", "-o", out}, dir,
                  "(1,0,1)");
    expectRefused({(dir / "nan.raw").string(), "--dims", "2,2,2", "--type", "f32", "-T", "1", "-o", out}, dir,
                  "2 NaN");
    const auto ok = runApp("isocut-convert", {(dir / "nan.raw").string(), "--dims", "2,2,2", "--type", "f32",
                                              "--replace-nonfinite", "0", "-T", "1", "-o", out});
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
    fs::remove(out);

    expectRefused({"-g", "sphere:res=8,wobble=3", "-o", out}, dir, "wobble");
    expectRefused({"-g", "cube", "-o", out}, dir, "cube");
    writeBytes(dir / "right.raw", 64);
    expectRefused({(dir / "right.raw").string(), "--dims", "4,4,4", "-o", out}, dir, "threshold");
    expectRefused({"-g", "sphere:res=8", "-o", (dir / "no-such-dir" / "x.vdb").string()}, dir, "no-such-dir");
}

TEST(ConvertApp, FailureKeepsAnExistingOutput)
{
    const fs::path dir = scratchDir();
    const auto out = dir / "keep.vdb";
    std::ofstream(out) << "precious";
    const auto r = runApp("isocut-convert",
                          {(dir / "nope.raw").string(), "--dims", "2,2,2", "-T", "1", "-o", out.string()});
    EXPECT_NE(r.exitCode, 0);
    std::ifstream in(out);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "precious");
}

TEST(ConvertApp, ThresholdOutsideRangeWarns)
{
    const fs::path dir = scratchDir();
    const auto r =
        runApp("isocut-convert", {"-g", "sphere:res=16", "-T", "1e6", "-o", (dir / "s.vdb").string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("no surface"), std::string::npos) << r.err;
}

TEST(ConvertApp, HelpExplainsItself)
{
    const auto r = runApp("isocut-convert", {"--help"});
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.out.find("transverse"), std::string::npos);
    EXPECT_NE(r.out.find("CThead"), std::string::npos);
    const auto g = runApp("isocut-convert", {"--help-generators"});
    EXPECT_NE(g.out.find("torus"), std::string::npos);
}

TEST(ConvertApp, ShippedVolumesConvert)
{
    const fs::path vols = isocut::testing::sourceDir() / "volumes";
    const fs::path dir = scratchDir();
    // Dims and type from the Open SciVis-style name, gzip from the extension.
    const auto torus = runApp("isocut-convert", {(vols / "torus_64x64x32_uint8.raw.gz").string(), "--spacing",
                                                 "1,1,2", "-T", "128", "-o", (dir / "torus.vdb").string()});
    ASSERT_EQ(torus.exitCode, 0) << torus.err;
    EXPECT_NE(torus.out.find("64 x 64 x 32"), std::string::npos) << torus.out;
    EXPECT_GT(isocut::readConverted(dir / "torus.vdb").masks.at(0)->activeVoxelCount(), 1000u);
    // A detached NRRD header.
    const auto nested = runApp("isocut-convert", {(vols / "nested_48.nhdr").string(), "-T", "0", "-o",
                                                  (dir / "nested.vdb").string()});
    ASSERT_EQ(nested.exitCode, 0) << nested.err;
    EXPECT_NE(nested.out.find("48 x 48 x 48"), std::string::npos) << nested.out;
}
