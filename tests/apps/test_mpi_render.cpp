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
#include <functional>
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
// check: called with each mpirun's N and output, for what a test expects it to say.
void expectRanksMatchOneProcess(const std::vector<std::string>& args, int minFiles,
                                const std::string& balance = "work", const std::string& bricks = "grid",
                                bool saveBuffer = true,
                                const std::function<void(int, const std::string&)>& check = {})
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
        if (check) check(n, r.out);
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

// A shipped scene with caps coloured by density (and replacements in its
// text), written to dir.
fs::path densityCapScene(const fs::path& dir, const std::string& name,
                         const std::vector<std::pair<std::string, std::string>>& replace)
{
    std::string text = readBytes(isocut::testing::sourceDir() / "volumes/scenes" / (name + ".json"));
    const std::string caps = "\"effects\": { \"caps\": true }";
    EXPECT_NE(text.find(caps), std::string::npos) << name;
    text.replace(text.find(caps), caps.size(), "\"effects\": { \"caps\": true, \"cap_color\": \"density\" }");
    for (const auto& [from, to] : replace) {
        EXPECT_NE(text.find(from), std::string::npos) << from;
        text.replace(text.find(from), from.size(), to);
    }
    const fs::path out = dir / (name + "-density-" + std::to_string(replace.size()) + ".json");
    std::ofstream(out) << text;
    return out;
}

// Each image's caps are coloured through the cap exchange, and with several
// ranks some cap points lie in another rank's brick.
void expectCapExchange(int n, const std::string& out)
{
    EXPECT_NE(out.find("caps       by density, range "), std::string::npos) << out;
    std::uint64_t remote = 0;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) {
        const std::size_t at = line.find(" remote)");
        if (line.rfind("extract    ", 0) != 0 || at == std::string::npos) continue;
        std::size_t from = line.rfind('(', at);
        std::string digits;
        for (char c : line.substr(from + 1, at - from - 1))
            if (std::isdigit(static_cast<unsigned char>(c))) digits += c;
        remote += std::stoull(digits);
    }
    if (n > 1) {
        EXPECT_GT(remote, 0u) << "N = " << n << ": no cap point crossed a brick\n" << out;
    }
}

// Caps coloured by density (issue 18's last refusal): the range is the whole
// volume's, counted by the ranks over the voxels each owns, and every cap
// point's density comes from the rank owning the cube it lies in; the
// scene's cut sets (a half, a carved corner, an oblique plane) all pass
// through the centre, where the bricks meet. The nested spheres' distances
// stay below 1, so their range is the threshold's T..T + 1 whatever the
// count; scaled ten times (radii 3, 6, 8 in a box of 20) the 99th
// percentile decides it (0..1.516), and a range one rank found alone
// would show.
TEST(MpiRender, DensityCapsOnAGeneratedVolume)
{
    const fs::path dir = scratchDir();
    const fs::path scene = densityCapScene(dir, "nested", {});
    expectRanksMatchOneProcess({scene.string(), "--size", "120x100"}, 9, "work", "grid", true,
                               expectCapExchange);
    // Without a buffer to gather, and balanced by memory (other cuts).
    const fs::path scaled =
        densityCapScene(dir, "nested",
                        {{"\"nested:res=128\"", "\"nested:res=128,bounds=-10,10,inner=3,shell=6,outer=8\""},
                         {"\"eye\": [2.2, -2.6, 1.8]", "\"eye\": [22, -26, 18]"}});
    expectRanksMatchOneProcess({scaled.string(), "--size", "96x80"}, 8, "memory", "grid", false,
                               [](int n, const std::string& out) {
                                   expectCapExchange(n, out);
                                   EXPECT_NE(out.find("range 0..1.516"), std::string::npos) << out;
                               });
    fs::remove_all(dir);
}

// CThead (two surfaces, CT values, a lattice of stride 2) with cut sets whose
// caps cross the bricks' cuts: a plane through the middle of the head, a
// corner carved out of the skin alone, and an oblique cut seen from the eye.
TEST(MpiRender, DensityCapsOnCThead)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    const fs::path dir = scratchDir();
    const std::string sets = "\"cut_sets\": [\n"
                             "    { \"name\": \"middle\", \"cuts\": [ { \"point\": [128, 128, 112], "
                             "\"normal\": [0.2, 1, 0.3], \"mode\": "
                             "\"keep\" } ] },\n"
                             "    { \"name\": \"corner\", \"cuts\": [ { \"point\": [120, 135, 100], "
                             "\"normal\": [-1, 0, 0], \"mode\": "
                             "\"carve\", \"region\": 0 }, { \"point\": [120, 135, 100], \"normal\": [0, 1, "
                             "0], \"mode\": \"carve\", "
                             "\"region\": 0 } ] },\n";
    const fs::path scene =
        densityCapScene(dir, "cthead",
                        {{"../../../shared/volumes/CThead/CThead", (vols / "CThead" / "CThead").string()},
                         {"\"cut_sets\": [", sets}});
    expectRanksMatchOneProcess({scene.string(), "--size", "160x160"}, 13, "work", "grid", true,
                               expectCapExchange);
    fs::remove_all(dir);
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
