// `mpirun -np N isocut-render` end to end (issue 18): for N = 1..4 ranks the
// saved intersection buffer and every image written (the scene's cuts and
// each cut set, the depth EXR) are byte for byte those of one process — on a
// generated volume with caps and cut sets, on CThead (two surfaces, the
// paper's linear finder, slices read whole by each rank), on a detached NRRD
// (its brick's rows only), and on a level set read from a .vdb by clipping
// on read. A rank that cannot read its brick
// stops every rank with one message and a non-zero exit, writing nothing.
#include "image/image_file.h"
#include "support/test_support.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using isocut::testing::runApp;
using isocut::testing::scratchDir;

namespace {

std::string readBytes(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// isocut-render under mpirun with n ranks (test_support.h).
isocut::testing::RunResult runMpi(int n, const std::vector<std::string>& args)
{
    return isocut::testing::runMpi(n, "isocut-render", args);
}

// The same file content: EXRs by their pixels and channels (their headers may
// carry what a writer chooses to stamp), everything else byte for byte.
bool sameOutput(const fs::path& a, const fs::path& b)
{
    if (a.extension() != ".exr") return readBytes(a) == readBytes(b);
    const isocut::FloatImage x = isocut::readImage(a), y = isocut::readImage(b);
    return x.width == y.width && x.height == y.height && x.channelNames == y.channelNames &&
           x.data.size() == y.data.size() &&
           (x.data.empty() || std::memcmp(x.data.data(), y.data.data(), x.data.size() * sizeof(float)) == 0);
}

// Renders args into dir/<tag>.png (+ depth, buffer) with one process and with
// 1..4 ranks, and compares every file written. balance, bricks: --balance and
// --bricks for both (4 ranks make a grid of 2x2 bricks, fewer a slab).
void expectRanksMatchOneProcess(const std::vector<std::string>& args, int minFiles,
                                const std::string& balance = "work", const std::string& bricks = "grid",
                                bool saveBuffer = true)
{
    const fs::path dir = scratchDir();
    const auto withOut = [&](const std::string& tag) {
        std::vector<std::string> a = args;
        for (const std::string& x : {std::string("-o"), (dir / tag / "img.png").string(),
                                     std::string("--depth"), (dir / tag / "depth.exr").string(),
                                     std::string("--balance"), balance, std::string("--bricks"), bricks})
            a.push_back(x);
        if (saveBuffer)
            for (const std::string& x : {std::string("--buffer"), (dir / tag / "hits.ibuf").string()})
                a.push_back(x);
        fs::create_directories(dir / tag);
        return a;
    };
    const auto one = runApp("isocut-render", withOut("one"));
    ASSERT_EQ(one.exitCode, 0) << one.err;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir / "one")) files.push_back(e.path().filename());
    ASSERT_GE(int(files.size()), minFiles);
    for (int n = 1; n <= 4; ++n) {
        const std::string tag = "ranks" + std::to_string(n);
        const auto r = runMpi(n, withOut(tag));
        ASSERT_EQ(r.exitCode, 0) << "N = " << n << "\n" << r.out << r.err;
        EXPECT_NE(r.out.find("bricks     " + std::to_string(n)), std::string::npos) << r.out;
        // A line a rank, each with the bytes its brick holds.
        int rankLines = 0;
        std::istringstream lines(r.out);
        for (std::string line; std::getline(lines, line);)
            if (line.rfind("ranks      ", 0) == 0 && std::isdigit(static_cast<unsigned char>(line[11]))) {
                ++rankLines;
                EXPECT_NE(line.find(" MB "), std::string::npos) << line;
            }
        EXPECT_EQ(rankLines, n) << r.out;
        EXPECT_NE(r.out.find("by " + balance), std::string::npos) << r.out;
        const bool slab = r.out.find("as " + std::to_string(n) + "x1x1") != std::string::npos ||
                          r.out.find("as 1x" + std::to_string(n) + "x1") != std::string::npos ||
                          r.out.find("as 1x1x" + std::to_string(n)) != std::string::npos;
        EXPECT_EQ(slab, bricks == "slab" || n < 4) << r.out;
        for (const fs::path& f : files) {
            ASSERT_TRUE(fs::exists(dir / tag / f)) << "N = " << n << ": " << f;
            EXPECT_TRUE(sameOutput(dir / "one" / f, dir / tag / f))
                << "N = " << n << ": " << f << " differs from one process's";
        }
    }
    fs::remove_all(dir);
}

TEST(MpiRender, GeneratedVolumeWithCapsAndCutSets)
{
    expectRanksMatchOneProcess(
        {(isocut::testing::sourceDir() / "volumes/scenes/nested.json").string(), "--size", "120x100"}, 5);
}

// Without a buffer to save, rank 0 never gathers the merged buffer: every
// image (the scene's cuts with caps, three cut sets, their depths) is
// extracted band by band on the ranks and stacked on rank 0.
TEST(MpiRender, WithoutABufferToSaveTheRanksExtractTheirOwnRows)
{
    expectRanksMatchOneProcess(
        {(isocut::testing::sourceDir() / "volumes/scenes/nested.json").string(), "--size", "120x100"}, 8,
        "work", "grid", false);
}

// Bricks that share the leaves instead of the cubes: other cuts, the same
// files.
TEST(MpiRender, GeneratedVolumeBalancedByMemory)
{
    expectRanksMatchOneProcess(
        {(isocut::testing::sourceDir() / "volumes/scenes/nested.json").string(), "--size", "120x100"}, 5,
        "memory");
}

// Slabs along one axis (z for a generated volume), as before grids.
TEST(MpiRender, GeneratedVolumeAsSlabs)
{
    expectRanksMatchOneProcess(
        {(isocut::testing::sourceDir() / "volumes/scenes/nested.json").string(), "--size", "120x100"}, 5,
        "memory", "slab");
}

TEST(MpiRender, CTheadTwoSurfacesLinearFinder)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    (void)vols;
    expectRanksMatchOneProcess(
        {(isocut::testing::sourceDir() / "volumes/scenes/cthead.json").string(), "--size", "160x160"}, 5);
}

TEST(MpiRender, NrrdReadRowByRow)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    expectRanksMatchOneProcess({"--volume", (vols / "nucleon" / "nucleon.nrrd").string(), "-T", "100",
                                "--size", "80x80", "--finder", "linear"},
                               3);
}

TEST(MpiRender, LevelSetClippedOnRead)
{
    openvdb::initialize();
    const fs::path dir = scratchDir();
    auto ls = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(21.5f, openvdb::Vec3f(3, -2, 5), 1.0f);
    ls->setName("density");
    openvdb::io::File((dir / "sphere.vdb").string()).write({ls});
    for (const char* traversal : {"hdda", "flat"})
        expectRanksMatchOneProcess({"--volume", (dir / "sphere.vdb").string(), "-T", "0", "--traversal",
                                    traversal, "--size", "96x96"},
                                   3);
    fs::remove_all(dir);
}

TEST(MpiRender, AConvertedFileKeepsItsThreshold)
{
    // No -T: the surface comes from the converted file's first mask, which the
    // ranks read from its metadata only.
    const fs::path dir = scratchDir();
    const auto c = runApp("isocut-convert", {"-g", "torus:res=48", "-T", "0.05", "-T", "0", "-o",
                                             (dir / "torus.vdb").string()});
    ASSERT_EQ(c.exitCode, 0) << c.err;
    expectRanksMatchOneProcess({"--volume", (dir / "torus.vdb").string(), "--size", "72x64"}, 3);
    fs::remove_all(dir);
}

TEST(MpiRender, ARankThatCannotReadItsBrickStopsAll)
{
    const fs::path dir = scratchDir();
    // 64x64x64 u8 named, but short: every rank past the bytes present fails.
    {
        std::ofstream f(dir / "short_64x64x64_uint8.raw", std::ios::binary);
        f << std::string(64 * 64 * 20, '\x10');
    }
    const auto r = runMpi(2, {"--volume", (dir / "short_64x64x64_uint8.raw").string(), "-T", "8", "-o",
                              (dir / "out.png").string()});
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find("rank "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("short_64x64x64_uint8.raw"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png"));
    // What needs one process is refused by name.
    const auto hits = runMpi(3, {"-g", "sphere:res=12", "--hits", (dir / "h.exr").string()});
    EXPECT_NE(hits.exitCode, 0);
    EXPECT_NE(hits.err.find("--hits"), std::string::npos) << hits.err;
    // Said by every rank, it is said once, after the ranks that said it.
    EXPECT_NE(hits.err.find("ranks 0-2: "), std::string::npos) << hits.err;
    EXPECT_EQ(hits.err.find("--hits"), hits.err.rfind("--hits")) << hits.err;
    fs::remove_all(dir);
}

}  // namespace
