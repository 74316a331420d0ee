// Issue 13's newcomer paths, end to end through the built apps: a raw file's
// type from its name, VDB grids not named "density", a threshold suggestion
// instead of a bare refusal, the surface limit. Every refusal checks the
// message names the problem, the exit code is non-zero and no file is written.
#include "support/test_support.h"

#include <openvdb/openvdb.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using isocut::testing::fileCount;
using isocut::testing::runApp;
using isocut::testing::scratchDir;

namespace {

void writeBytes(const fs::path& p, const std::vector<std::uint8_t>& bytes)
{
    std::ofstream out(p, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

void writeText(const fs::path& p, const std::string& text)
{
    std::ofstream(p, std::ios::binary) << text;
}

// value(x) = 1000 x: along x the interpolant is linear, so T = 4500 lies at x = 4.5
// whatever the hit finder.
constexpr int kX = 12, kY = 10, kZ = 8;
std::vector<std::uint8_t> rampU16LittleEndian()
{
    std::vector<std::uint8_t> b;
    for (int z = 0; z < kZ; ++z)
        for (int y = 0; y < kY; ++y)
            for (int x = 0; x < kX; ++x) {
                const std::uint16_t v = std::uint16_t(1000 * x);
                b.push_back(std::uint8_t(v & 0xff));
                b.push_back(std::uint8_t(v >> 8));
            }
    return b;
}

// The first t of each probed ray, from the CSV probe output.
std::vector<double> firstHits(const fs::path& csv)
{
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);  // header
    std::vector<double> t;
    long last = -1;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        long ray;
        char comma;
        double tt;
        s >> ray >> comma >> tt;
        if (ray != last) t.push_back(tt);
        last = ray;
    }
    return t;
}

void expectRefused(const std::string& app, const std::vector<std::string>& args, const fs::path& dir,
                   const std::string& needle)
{
    const std::size_t count = fileCount(dir);
    const auto r = runApp(app, args);
    EXPECT_NE(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in stderr: " << r.err;
    EXPECT_EQ(fileCount(dir), count) << "a file was left behind";
}

void writeFloatVdb(const fs::path& path, const std::string& gridName)
{
    openvdb::initialize();
    auto g = openvdb::FloatGrid::create(0.0f);
    g->setName(gridName);
    auto acc = g->getAccessor();
    for (int z = 0; z < kZ; ++z)
        for (int y = 0; y < kY; ++y)
            for (int x = 0; x < kX; ++x) acc.setValue(openvdb::Coord(x, y, z), float(1000 * x));
    openvdb::io::File file(path.string());
    file.write(openvdb::GridPtrVec{g});
    file.close();
}

}  // namespace

TEST(NewcomerPaths, RenderReadsTheRawTypeFromTheFileName)
{
    const fs::path dir = scratchDir();
    const fs::path raw = dir / ("ramp_" + std::to_string(kX) + "x" + std::to_string(kY) + "x" +
                                std::to_string(kZ) + "_uint16.raw");
    writeBytes(raw, rampU16LittleEndian());
    writeText(dir / "rays.txt", "-1 4.5 3.5 1 0 0\n-2 2.25 1.5 1 0 0\n");
    const auto r =
        runApp("isocut-render", {"--volume", raw.string(), "-T", "4500", "--rays",
                                 (dir / "rays.txt").string(), "--csv", (dir / "hits.csv").string()});
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    const auto t = firstHits(dir / "hits.csv");
    ASSERT_EQ(t.size(), 2u);
    EXPECT_NEAR(t[0], 5.5, 1e-9);  // from x = -1 to x = 4.5
    EXPECT_NEAR(t[1], 6.5, 1e-9);
    // An image too, and the viewer's path (a scene naming only the path) alike.
    writeText(dir / "scene.json", "{\"volume\": {\"path\": \"" + raw.filename().string() +
                                      "\"}, \"surfaces\": [{\"threshold\": 4500}],"
                                      " \"camera\": {\"width\": 8, \"height\": 8}}");
    const auto s = runApp("isocut-render", {(dir / "scene.json").string(), "-o", (dir / "a.png").string()});
    EXPECT_EQ(s.exitCode, 0) << s.out << s.err;
    EXPECT_TRUE(fs::exists(dir / "a.png"));
}

TEST(NewcomerPaths, AStatedTypeStillWinsOverTheName)
{
    // The same bytes named u16 but declared u8 by the scene: 2x the bytes u8 needs.
    const fs::path dir = scratchDir();
    const fs::path raw = dir / "ramp_12x10x8_uint16.raw";
    writeBytes(raw, rampU16LittleEndian());
    writeText(dir / "scene.json",
              "{\"volume\": {\"path\": \"" + raw.filename().string() +
                  "\", \"raw\": {\"type\": \"uint8\"}},"
                  " \"surfaces\": [{\"threshold\": 1}], \"camera\": {\"width\": 8, \"height\": 8}}");
    expectRefused("isocut-render", {(dir / "scene.json").string(), "-o", (dir / "b.png").string()}, dir,
                  "u8");
}

TEST(NewcomerPaths, RenderTakesTheFirstFloatGridAndNamedGrids)
{
    const fs::path dir = scratchDir();
    writeFloatVdb(dir / "phi.vdb", "phi");
    writeText(dir / "rays.txt", "-1 4.5 3.5 1 0 0\n");
    for (const auto& extra : std::vector<std::vector<std::string>>{{}, {"--grid", "phi"}}) {
        std::vector<std::string> args{
            "--volume", (dir / "phi.vdb").string(),  "-T",    "4500",
            "--rays",   (dir / "rays.txt").string(), "--csv", (dir / "hits.csv").string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = runApp("isocut-render", args);
        ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
        const auto t = firstHits(dir / "hits.csv");
        ASSERT_EQ(t.size(), 1u);
        EXPECT_NEAR(t[0], 5.5, 1e-9);
    }
    // A grid the file does not hold: named, with what the file does hold.
    expectRefused("isocut-render",
                  {"--volume", (dir / "phi.vdb").string(), "--grid", "density", "-T", "4500", "-o",
                   (dir / "c.png").string()},
                  dir, "no grid named 'density'");
    expectRefused("isocut-render",
                  {"--volume", (dir / "phi.vdb").string(), "--grid", "temperature", "-T", "4500", "-o",
                   (dir / "c.png").string()},
                  dir, "'phi'");
}

TEST(NewcomerPaths, ConvertWithoutThresholdShowsTheHistogramAndSuggestsOne)
{
    // Two populations, 10..20 and 200..210 (u8): the valley lies between them.
    const fs::path dir = scratchDir();
    std::vector<std::uint8_t> b;
    for (int i = 0; i < 16 * 16 * 16; ++i) b.push_back(std::uint8_t(i % 3 ? 10 + i % 11 : 200 + i % 11));
    const fs::path raw = dir / "two_16x16x16_uint8.raw";
    writeBytes(raw, b);
    const std::size_t count = fileCount(dir);
    const auto r = runApp("isocut-convert", {raw.string(), "-o", (dir / "out.vdb").string()});
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(fileCount(dir), count) << "a file was left behind";
    EXPECT_NE(r.out.find("histogram"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("min 10  max 210"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("no threshold"), std::string::npos) << r.err;
    const auto at = r.err.find("suggested: -T ");
    ASSERT_NE(at, std::string::npos) << r.err;
    const double T = std::stod(r.err.substr(at + 14));
    EXPECT_GT(T, 20.0);
    EXPECT_LT(T, 200.0);
}

TEST(NewcomerPaths, ConvertSuggestsZeroForALevelSet)
{
    const fs::path dir = scratchDir();
    openvdb::initialize();
    auto g = openvdb::FloatGrid::create(3.0f);
    g->setName("surface");
    g->setGridClass(openvdb::GRID_LEVEL_SET);
    auto acc = g->getAccessor();
    for (int z = -6; z <= 6; ++z)
        for (int y = -6; y <= 6; ++y)
            for (int x = -6; x <= 6; ++x)
                acc.setValue(openvdb::Coord(x, y, z), std::sqrt(float(x * x + y * y + z * z)) - 4.0f);
    openvdb::io::File file((dir / "ls.vdb").string());
    file.write(openvdb::GridPtrVec{g});
    file.close();
    const std::size_t count = fileCount(dir);
    const auto r = runApp("isocut-convert", {(dir / "ls.vdb").string(), "-o", (dir / "out.vdb").string()});
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(fileCount(dir), count);
    EXPECT_NE(r.out.find("histogram"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("suggested: -T 0, a level set"), std::string::npos) << r.err;
}

TEST(NewcomerPaths, MoreSurfacesThanTheLimitAreRefused)
{
    const fs::path dir = scratchDir();
    std::vector<std::string> ok{"-g", "sphere:res=12", "--size", "8x8", "-o", (dir / "ok.png").string()};
    for (int i = 0; i < 64; ++i) {
        ok.push_back("-T");
        ok.push_back(std::to_string(0.01 * (i + 1)));
    }
    const auto good = runApp("isocut-render", ok);
    ASSERT_EQ(good.exitCode, 0) << good.err;
    fs::remove(dir / "ok.png");
    std::vector<std::string> bad = ok;
    bad[5] = (dir / "bad.png").string();
    bad.push_back("-T");
    bad.push_back("0.9");
    expectRefused("isocut-render", bad, dir, "65 surfaces (thresholds), at most 64");
    std::vector<std::string> convert{"-g", "sphere:res=12", "-o", (dir / "bad.vdb").string()};
    convert.insert(convert.end(), bad.begin() + 6, bad.end());
    expectRefused("isocut-convert", convert, dir, "at most 64");
    // A scene with 65 surfaces is refused at loading, naming the key.
    std::string surfaces = "[";
    for (int i = 0; i < 65; ++i) surfaces += std::string(i ? "," : "") + "{\"threshold\": 0.5}";
    writeText(dir / "many.json", "{\"volume\": {\"generate\": \"sphere:res=12\"}, \"surfaces\": " + surfaces +
                                     "], \"camera\": {\"width\": 8, \"height\": 8}}");
    expectRefused("isocut-render", {(dir / "many.json").string(), "-o", (dir / "bad.png").string()}, dir,
                  "/surfaces: 65 surfaces, at most 64");
}
