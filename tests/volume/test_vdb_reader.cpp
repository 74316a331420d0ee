#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/density_grid.h"
#include "volume/vdb_reader.h"

#include <gtest/gtest.h>

#include <limits>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;

// The 0.1 steps are not representable in half precision, so a half-float file
// cannot give these values back exactly.
float valueAt(const openvdb::Coord& c)
{
    return float(c.x() * 1.5 - c.y() * 0.25 + c.z() * 3 + 0.1 * (c.x() % 3));
}

template <typename GridT> typename GridT::Ptr makeGrid(const std::string& name)
{
    auto g = GridT::create(typename GridT::ValueType(-1));
    g->setName(name);
    g->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
    g->transform().postTranslate(openvdb::Vec3d(1, 2, 3));
    auto acc = g->getAccessor();
    for (int k = -3; k < 9; ++k)
        for (int j = 0; j < 5; ++j)
            for (int i = 2; i < 11; ++i) acc.setValue(openvdb::Coord(i, j, k), valueAt({i, j, k}));
    return g;
}

void write(const fs::path& path, const openvdb::GridPtrVec& grids)
{
    initOpenVDB();
    openvdb::io::File file(path.string());
    file.write(grids);
    file.close();
}

void expectSameValues(const openvdb::FloatGrid& g, float tolerance)
{
    EXPECT_EQ(g.getName(), "density");
    EXPECT_EQ(g.activeVoxelCount(), openvdb::Index64(9 * 5 * 12));
    EXPECT_NEAR(g.voxelSize()[0], 0.5, 1e-12);
    const openvdb::Vec3d w = g.transform().indexToWorld(openvdb::Coord(0, 0, 0));
    EXPECT_NEAR(w[0], 1, 1e-12);
    EXPECT_NEAR(w[2], 3, 1e-12);
    auto acc = g.getConstAccessor();
    for (int k = -3; k < 9; ++k)
        for (int j = 0; j < 5; ++j)
            for (int i = 2; i < 11; ++i) ASSERT_NEAR(acc.getValue({i, j, k}), valueAt({i, j, k}), tolerance);
    EXPECT_EQ(acc.getValue({100, 100, 100}), -1.0f);  // the background
}

TEST(VdbReader, FloatGridByDefaultNameAndTransformKept)
{
    const fs::path file = scratchDir() / "f.vdb";
    auto other = makeGrid<openvdb::FloatGrid>("other");
    other->tree().setValue(openvdb::Coord(0), 99.0f);
    write(file, {other, makeGrid<openvdb::FloatGrid>("density")});
    const auto g = readVdb(file);
    expectSameValues(*g, 0);
    EXPECT_NE(g->tree().getValue(openvdb::Coord(0)), 99.0f);  // "density" was chosen, not the first grid
}

TEST(VdbReader, DoubleGridBecomesFloat)
{
    const fs::path file = scratchDir() / "d.vdb";
    write(file, {makeGrid<openvdb::DoubleGrid>("rho")});
    expectSameValues(*readVdb(file), 1e-5f);
}

TEST(VdbReader, FirstFloatGridWhenNoDensity)
{
    const fs::path file = scratchDir() / "first.vdb";
    auto ints = openvdb::Int32Grid::create(0);
    ints->setName("labels");
    write(file, {ints, makeGrid<openvdb::FloatGrid>("temperature"), makeGrid<openvdb::FloatGrid>("x")});
    const auto g = readVdb(file);
    expectSameValues(*g, 0);
}

TEST(VdbReader, HalfFloatFile)
{
    const fs::path file = scratchDir() / "h.vdb";
    auto g = makeGrid<openvdb::FloatGrid>("density");
    g->setSaveFloatAsHalf(true);
    write(file, {g});
    const auto names = listVdbGrids(file);
    ASSERT_EQ(names.size(), 1u);
    const auto h = readVdb(file);
    expectSameValues(*h, 0.02f);  // |v| < 40: half's step there is 1/32
    // ... and it really went through half precision.
    EXPECT_NE(h->tree().getValue(openvdb::Coord(4, 0, 0)), valueAt({4, 0, 0}));
}

TEST(VdbReader, NamedGridAbsentListsTheGrids)
{
    const fs::path file = scratchDir() / "n.vdb";
    auto ints = openvdb::Int32Grid::create(0);
    ints->setName("labels");
    write(file, {makeGrid<openvdb::FloatGrid>("density"), ints});
    expectError([&] { readVdb(file, "pressure"); }, {"n.vdb", "pressure", "'density'", "'labels'"});
    expectError([&] { readVdb(file, "labels"); }, {"n.vdb", "labels", "only float and double"});
    const auto other = readVdb(file, "density");
    EXPECT_EQ(other->getName(), "density");
}

TEST(VdbReader, NoFloatGridAtAll)
{
    const fs::path file = scratchDir() / "i.vdb";
    auto ints = openvdb::Int32Grid::create(0);
    ints->setName("labels");
    write(file, {ints});
    expectError([&] { readVdb(file); }, {"i.vdb", "no float or double grid", "'labels'"});
}

TEST(VdbReader, NotAVdbTruncatedOrMissing)
{
    const fs::path dir = scratchDir();
    writeText(dir / "junk.vdb", "this is certainly not an OpenVDB file, it is text");
    expectError([&] { readVdb(dir / "junk.vdb"); }, {"junk.vdb", "not a readable VDB file"});
    write(dir / "good.vdb", {makeGrid<openvdb::FloatGrid>("density")});
    const ByteVec all = [&] {
        std::ifstream in(dir / "good.vdb", std::ios::binary);
        return ByteVec(std::istreambuf_iterator<char>(in), {});
    }();
    writeBytes(dir / "cut.vdb", ByteVec(all.begin(), all.begin() + all.size() * 2 / 3));
    expectError([&] { readVdb(dir / "cut.vdb"); },
                {"cut.vdb", "truncated", std::to_string(all.size() * 2 / 3)});
    expectError([&] { readVdb(dir / "gone.vdb"); }, {"gone.vdb", "no such file"});
}

TEST(VdbReader, NonFiniteValuesRefusedOrReplaced)
{
    const fs::path file = scratchDir() / "nan.vdb";
    auto g = makeGrid<openvdb::FloatGrid>("density");
    g->tree().setValue(openvdb::Coord(4, 2, 1), std::numeric_limits<float>::quiet_NaN());
    g->tree().setValue(openvdb::Coord(5, 2, 1), std::numeric_limits<float>::infinity());
    write(file, {g});
    expectError([&] { readVdb(file); }, {"nan.vdb", "2 NaN/Inf voxels", "(4,2,1)"});
    const auto fixed = readVdb(file, "", 8.0f);
    EXPECT_EQ(fixed->tree().getValue(openvdb::Coord(4, 2, 1)), 8.0f);
    EXPECT_EQ(fixed->tree().getValue(openvdb::Coord(5, 2, 1)), 8.0f);
    EXPECT_EQ(fixed->tree().getValue(openvdb::Coord(6, 2, 1)), valueAt({6, 2, 1}));
}

TEST(VdbReader, NonFiniteTileCountsItsVoxels)
{
    auto g = openvdb::FloatGrid::create(0.0f);
    g->tree().addTile(1, openvdb::Coord(0), std::numeric_limits<float>::quiet_NaN(),
                      true);  // one 8^3 leaf tile
    expectError([&] { handleNonFinite(*g, std::nullopt, "tiles"); },
                {"tiles", "512 NaN/Inf voxels", "(0,0,0)"});
    handleNonFinite(*g, 1.0f, "tiles");
    EXPECT_EQ(g->tree().getValue(openvdb::Coord(3, 3, 3)), 1.0f);
}

TEST(VdbReader, RealHalfFloatSphere)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const fs::path file = dir / "vdb" / "sphere.vdb";
    const auto grids = listVdbGrids(file);
    ASSERT_EQ(grids.size(), 1u);
    EXPECT_EQ(grids[0].name, "ls_sphere");
    const auto g = readVdb(file);
    EXPECT_EQ(g->getName(), "density");
    EXPECT_GT(g->activeVoxelCount(), 1000u);
    EXPECT_EQ(g->getGridClass(), openvdb::GRID_LEVEL_SET);
    // A level set: negative inside, positive outside, with the narrow band's
    // background outside.
    float lo = 0, hi = 0;
    for (auto it = g->cbeginValueOn(); it; ++it) {
        lo = std::min(lo, *it);
        hi = std::max(hi, *it);
    }
    EXPECT_LT(lo, 0.0f);
    EXPECT_GT(hi, 0.0f);
    EXPECT_GT(g->background(), 0.0f);
}

TEST(VdbReader, RealHoudiniDensity)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const auto g = readVdb(dir / "vdb" / "sphere-div1.vdb");
    EXPECT_EQ(g->getName(), "density");
    EXPECT_GT(g->activeVoxelCount(), 0u);
}

}  // namespace
}  // namespace isocut
