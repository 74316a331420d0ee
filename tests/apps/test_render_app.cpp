// isocut-render end to end, one test per class of bad input, as a user meets
// it: the message names the problem, the exit code is non-zero, no output file
// is left behind, and an output that already exists is not clobbered. A good
// run of the same command line comes first, so a refusal cannot pass by the
// app failing for some unrelated reason.
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using isocut::testing::fileCount;
using isocut::testing::runApp;
using isocut::testing::scratchDir;

namespace {

const std::string kSmallVolume = "sphere:res=12";

void writeText(const fs::path& p, const std::string& text)
{
    std::ofstream out(p, std::ios::binary);
    out << text;
}

std::string readText(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// A scene that renders fast: a generated 12^3 sphere into an 8x6 image.
std::string smallScene(const std::string& extraTopLevel = "", const std::string& cuts = "[]")
{
    return "{\n  \"volume\": { \"generate\": \"" + kSmallVolume +
           "\" },\n"
           "  \"camera\": { \"width\": 8, \"height\": 6 },\n"
           "  \"cuts\": " +
           cuts + extraTopLevel + "\n}\n";
}

// Runs isocut-render expecting a refusal: non-zero exit, needle in stderr, no
// new file in dir, and every file listed keeps its bytes.
void expectRefused(const std::vector<std::string>& args, const fs::path& dir, const std::string& needle,
                   const std::vector<fs::path>& untouched = {})
{
    std::vector<std::string> before;
    for (const auto& p : untouched) before.push_back(readText(p));
    const std::size_t count = fileCount(dir);
    const auto r = runApp("isocut-render", args);
    EXPECT_NE(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in stderr: " << r.err;
    EXPECT_EQ(fileCount(dir), count) << "a file was left behind";
    for (std::size_t i = 0; i < untouched.size(); ++i)
        EXPECT_EQ(readText(untouched[i]), before[i]) << untouched[i] << " was clobbered";
}

// An existing output with known bytes, for the no-clobber checks.
fs::path existingOutput(const fs::path& dir, const std::string& name)
{
    const fs::path p = dir / name;
    writeText(p, "previous contents of " + name);
    return p;
}

}  // namespace

TEST(RenderApp, SmallSceneRenders)
{
    // The baseline every refusal below is a variation of.
    const fs::path dir = scratchDir();
    writeText(dir / "scene.json", smallScene());
    const auto r = runApp("isocut-render", {(dir / "scene.json").string(), "-o", (dir / "out.png").string(),
                                            "--depth", (dir / "d.exr").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_GT(fs::file_size(dir / "out.png"), 0u);
    EXPECT_GT(fs::file_size(dir / "d.exr"), 0u);
    for (const char* part : {"memory     ", "grid ", "masks ", "flat bits "})
        EXPECT_NE(r.out.find(part), std::string::npos) << part << " in " << r.out;

    writeText(dir / "rays.txt", "# a ray along x through the centre\n-5 5.5 5.5 1 0 0\n");
    const auto p = runApp("isocut-render", {"-g", kSmallVolume, "--rays", (dir / "rays.txt").string(),
                                            "--csv", (dir / "hits.csv").string()});
    ASSERT_EQ(p.exitCode, 0) << p.err;
    EXPECT_EQ(readText(dir / "hits.csv").rfind("ray,t,x,y,z,nx,ny,nz,surface\n", 0), 0u);
}

// The scene's own relative outputs land beside the image -o names, not in
// the directory the command runs in.
TEST(RenderApp, TheScenesOtherOutputsGoBesideTheImageGiven)
{
    const fs::path dir = scratchDir();
    const fs::path out = dir / "elsewhere";
    fs::create_directories(out);
    writeText(dir / "scene.json", smallScene(",\n  \"output\": { \"image\": \"scene-image.png\", "
                                             "\"depth\": \"beside-depth-9f3.exr\" }"));
    const auto r = runApp("isocut-render", {(dir / "scene.json").string(), "-o", (out / "x.png").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_GT(fs::file_size(out / "x.png"), 0u);
    EXPECT_GT(fs::file_size(out / "beside-depth-9f3.exr"), 0u);
    EXPECT_FALSE(fs::exists(fs::current_path() / "beside-depth-9f3.exr"));
    EXPECT_FALSE(fs::exists(dir / "beside-depth-9f3.exr"));
    EXPECT_FALSE(fs::exists(out / "scene-image.png"));  // -o replaces the scene's image
}

// --samples dense (the yardstick of measurements) renders the same PNG, says
// what its copy holds, and refuses a name it does not know.
TEST(RenderApp, DenseSamplesRenderTheSameImageAndSaySo)
{
    const fs::path dir = scratchDir();
    writeText(dir / "scene.json", smallScene());
    const auto a =
        runApp("isocut-render", {(dir / "scene.json").string(), "-o", (dir / "tree.png").string()});
    const auto b = runApp("isocut-render", {(dir / "scene.json").string(), "-o", (dir / "dense.png").string(),
                                            "--samples", "dense"});
    ASSERT_EQ(a.exitCode, 0) << a.err;
    ASSERT_EQ(b.exitCode, 0) << b.err;
    EXPECT_EQ(readText(dir / "tree.png"), readText(dir / "dense.png"));
    EXPECT_EQ(a.out.find("dense copy"), std::string::npos) << a.out;
    EXPECT_NE(b.out.find("dense copy"), std::string::npos) << b.out;
    expectRefused({(dir / "scene.json").string(), "-o", (dir / "x.png").string(), "--samples", "sparse"}, dir,
                  "--samples");
}

// --no-packets (one ray at a time, for measurement) renders the same PNG, on
// two surfaces with the linear finder, and the cast line says how many rays
// went in packets.
TEST(RenderApp, NoPacketsRendersTheSameImage)
{
    const fs::path dir = scratchDir();
    writeText(dir / "scene.json", smallScene(",\n  \"hit_finder\": \"linear\""));
    const std::vector<std::string> common = {
        (dir / "scene.json").string(), "-T", "-0.1", "-T", "0.1", "--size", "64x48", "--traversal", "flat"};
    auto args = common;
    args.insert(args.end(), {"-o", (dir / "packets.png").string()});
    const auto a = runApp("isocut-render", args);
    args = common;
    args.insert(args.end(), {"-o", (dir / "single.png").string(), "--no-packets"});
    const auto b = runApp("isocut-render", args);
    ASSERT_EQ(a.exitCode, 0) << a.err;
    ASSERT_EQ(b.exitCode, 0) << b.err;
    EXPECT_EQ(readText(dir / "packets.png"), readText(dir / "single.png"));
    EXPECT_NE(b.out.find(" 0% of the rays in packets"), std::string::npos) << b.out;
    EXPECT_EQ(a.out.find(" 0% of the rays in packets"), std::string::npos) << a.out;
}

TEST(RenderApp, MissingSceneFile)
{
    const fs::path dir = scratchDir();
    const fs::path out = existingOutput(dir, "out.png");
    expectRefused({(dir / "no-such-scene.json").string(), "-o", out.string()}, dir, "cannot open scene file",
                  {out});
    expectRefused({(dir / "no-such-scene.json").string(), "-o", out.string()}, dir, "no-such-scene.json");
}

// Running out of memory is bad input too (a volume too big for the machine):
// a message that says so and what needs less, not "std::bad_alloc", and no
// output file. Under a 1 GB address-space cap a 700^3 generated volume
// (1.4 GB of dense floats) cannot be made.
TEST(RenderApp, OutOfMemorySaysSoAndWhatNeedsLess)
{
    if (isocut::testing::kUnderSanitizer)
        GTEST_SKIP() << "a sanitizer reserves terabytes of address space, so ulimit -v cannot cap this build";
    const fs::path dir = scratchDir();
    const fs::path out = dir / "big.png";
    const auto r =
        isocut::testing::runProgram("bash", {"-c", "ulimit -v 1000000 && exec \"$0\" \"$@\"",
                                             (isocut::testing::binDir() / "isocut-render").string(), "-g",
                                             "sphere:res=700", "--size", "32x32", "-o", out.string()});
    EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("out of memory"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("mpirun -np N"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    fs::remove_all(dir);
}

TEST(RenderApp, BrokenJson)
{
    const fs::path dir = scratchDir();
    const fs::path out = existingOutput(dir, "out.png");
    std::string text = smallScene();
    text.erase(text.rfind('}'));  // unterminated object
    writeText(dir / "broken.json", text);
    expectRefused({(dir / "broken.json").string(), "-o", out.string()}, dir, "JSON syntax error", {out});
    writeText(dir / "garbage.json", "\x01\xff not json at all");
    expectRefused({(dir / "garbage.json").string(), "-o", out.string()}, dir, "garbage.json", {out});
    // A number beyond double (found by fuzz_scene): named with the file.
    writeText(dir / "overflow.json", "{ \"camera\": { \"fov\": 1e400 } }");
    expectRefused({(dir / "overflow.json").string(), "-o", out.string()}, dir, "overflow.json: invalid JSON",
                  {out});
}

TEST(RenderApp, UnknownKey)
{
    const fs::path dir = scratchDir();
    const fs::path out = existingOutput(dir, "out.png");
    writeText(dir / "scene.json", smallScene(",\n  \"camara\": { \"width\": 8 }"));
    expectRefused({(dir / "scene.json").string(), "-o", out.string()}, dir, "unknown key", {out});
    expectRefused({(dir / "scene.json").string(), "-o", out.string()}, dir, "/camara", {out});
}

TEST(RenderApp, ZeroNormalCutPlane)
{
    const fs::path dir = scratchDir();
    const fs::path out = existingOutput(dir, "out.png");
    const fs::path depth = existingOutput(dir, "depth.exr");
    writeText(dir / "scene.json", smallScene("", "[ { \"point\": [0, 0, 0], \"normal\": [0, 0, 0] } ]"));
    expectRefused({(dir / "scene.json").string(), "-o", out.string(), "--depth", depth.string()}, dir,
                  "zero-length normal", {out, depth});
    expectRefused({(dir / "scene.json").string(), "-o", out.string()}, dir, "/cuts/0", {out});
}

TEST(RenderApp, BadSize)
{
    const fs::path dir = scratchDir();
    const fs::path out = existingOutput(dir, "out.png");
    for (const char* size : {"0x10", "10", "10x", "axb", "-4x4", "20000x20", "10*10"})
        expectRefused({"-g", kSmallVolume, "--size", size, "-o", out.string()}, dir,
                      std::string("--size '") + size + "'", {out});
}

TEST(RenderApp, MissingVolume)
{
    const fs::path dir = scratchDir();
    const fs::path out = existingOutput(dir, "out.png");
    const fs::path missing = dir / "no-such-volume.vdb";
    expectRefused({"--volume", missing.string(), "-o", out.string()}, dir, "no-such-volume.vdb", {out});
    // The same through a scene file that names it.
    writeText(dir / "scene.json", "{ \"volume\": { \"path\": \"no-such-volume.raw\" } }\n");
    expectRefused({(dir / "scene.json").string(), "-o", out.string()}, dir, "no-such-volume.raw", {out});
    // A file that exists but is not a volume.
    writeText(dir / "junk.vdb", "this is not a VDB file");
    expectRefused({"--volume", (dir / "junk.vdb").string(), "-o", out.string()}, dir, "junk.vdb", {out});
}

TEST(RenderApp, BadRayFile)
{
    const fs::path dir = scratchDir();
    const fs::path csv = existingOutput(dir, "hits.csv");
    const auto probe = [&](const std::string& name) {
        return std::vector<std::string>{"-g",    kSmallVolume, "--rays", (dir / name).string(),
                                        "--csv", csv.string()};
    };
    expectRefused(probe("no-such-rays.txt"), dir, "cannot open ray file", {csv});

    writeText(dir / "short.txt", "0 0 0 1 0 0\n1 2 3 4 5\n");
    expectRefused(probe("short.txt"), dir, "short.txt:2: expected six numbers", {csv});
    writeText(dir / "extra.txt", "0 0 0 1 0 0 7\n");
    expectRefused(probe("extra.txt"), dir, "extra.txt:1: expected six numbers", {csv});
    writeText(dir / "words.txt", "# header\n\n0 0 zero 1 0 0\n");
    expectRefused(probe("words.txt"), dir, "words.txt:3:", {csv});
    writeText(dir / "zero.txt", "1 2 3 0 0 -0\n");
    expectRefused(probe("zero.txt"), dir, "zero.txt:1: the direction is zero", {csv});
    writeText(dir / "inf.txt", "1 2 3 1e999 0 0\n");
    expectRefused(probe("inf.txt"), dir, "inf.txt:1:", {csv});
}

namespace {

// Width and height from a PNG's IHDR chunk.
std::pair<int, int> pngSize(const fs::path& p)
{
    const std::string b = readText(p);
    if (b.size() < 24) return {0, 0};
    auto be = [&](std::size_t o) {
        return int((unsigned char)b[o]) << 24 | int((unsigned char)b[o + 1]) << 16 |
               int((unsigned char)b[o + 2]) << 8 | int((unsigned char)b[o + 3]);
    };
    return {be(16), be(20)};
}

}  // namespace

TEST(RenderApp, ScaleRendersKTimesTheImageSize)
{
    const fs::path dir = scratchDir();
    writeText(dir / "scene.json", smallScene());
    const auto r = runApp("isocut-render", {(dir / "scene.json").string(), "--scale", "3", "-o",
                                            (dir / "big.png").string(), "-q"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(pngSize(dir / "big.png"), std::make_pair(24, 18));
    expectRefused({(dir / "scene.json").string(), "--scale", "0", "-o", (dir / "x.png").string()}, dir,
                  "--scale 0: expected 1..16");
    expectRefused({(dir / "scene.json").string(), "--scale", "17", "-o", (dir / "x.png").string()}, dir,
                  "--scale 17: expected 1..16");
}

TEST(RenderApp, TurntableWritesNumberedFramesStartingAtTheSceneView)
{
    const fs::path dir = scratchDir();
    // A sphere is the same from every side: a cut keeping x >= 0.2 makes the turn show.
    // (The second "camera" key wins, as in any scene file.)
    writeText(dir / "scene.json",
              smallScene(",\n  \"camera\": { \"width\": 16, \"height\": 12, \"eye\": [2, -3, 1], "
                         "\"target\": [0, 0, 0], \"up\": [0, 0, 1] }",
                         "[{ \"point\": [0.2, 0, 0], \"normal\": [1, 0, 0] }]"));
    const auto plain =
        runApp("isocut-render", {(dir / "scene.json").string(), "-o", (dir / "plain.png").string(), "-q"});
    ASSERT_EQ(plain.exitCode, 0) << plain.err;
    const auto r = runApp("isocut-render", {(dir / "scene.json").string(), "--turntable", "4", "--axis", "z",
                                            "-o", (dir / "spin.png").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* n : {"spin-0000.png", "spin-0001.png", "spin-0002.png", "spin-0003.png"})
        EXPECT_EQ(pngSize(dir / n), std::make_pair(16, 12)) << n;
    EXPECT_FALSE(fs::exists(dir / "spin-0004.png"));
    EXPECT_EQ(readText(dir / "spin-0000.png"), readText(dir / "plain.png"));  // frame 0 is the scene's view
    EXPECT_NE(readText(dir / "spin-0001.png"), readText(dir / "spin-0000.png"));
    // An MP4 only where ffmpeg is installed; either way the output says which.
    const bool mp4 = fs::exists(dir / "spin.mp4");
    EXPECT_NE(r.out.find(mp4 ? "(ffmpeg)" : "no ffmpeg on the PATH"), std::string::npos) << r.out;
    expectRefused(
        {(dir / "scene.json").string(), "--turntable", "3", "--axis", "w", "-o", (dir / "x.png").string()},
        dir, "turntable axis 'w': expected x, y, z or up");
}

TEST(RenderApp, CameraPathRendersOneFramePerCamera)
{
    const fs::path dir = scratchDir();
    writeText(dir / "scene.json", smallScene());
    writeText(dir / "path.txt", "# eye target up fov\n0 0 3  0 0 0  0 1 0  30\n3 0 0  0 0 0  0 0 1  40\n");
    const auto r = runApp("isocut-render", {(dir / "scene.json").string(), "--camera-path",
                                            (dir / "path.txt").string(), "-o", (dir / "f.png").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(pngSize(dir / "f-0000.png"), std::make_pair(8, 6));
    EXPECT_EQ(pngSize(dir / "f-0001.png"), std::make_pair(8, 6));
    EXPECT_FALSE(fs::exists(dir / "f-0002.png"));
    writeText(dir / "bad.txt", "0 0 3  0 0 0  0 1 0\n");
    expectRefused({(dir / "scene.json").string(), "--camera-path", (dir / "bad.txt").string(), "-o",
                   (dir / "x.png").string()},
                  dir, "bad.txt:1: expected 10 numbers (eye, target, up, fov), got 9");
    expectRefused({(dir / "scene.json").string(), "--camera-path", (dir / "path.txt").string(), "--turntable",
                   "3", "-o", (dir / "x.png").string()},
                  dir, "--turntable or --camera-path, not both");
}
