#include "same_tree.h"
#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/density_grid.h"
#include "volume/tile_keeping_clip.h"
#include "volume/vdb_box_read.h"
#include "volume/vdb_reader.h"

#include <openvdb/io/File.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace isocut {
namespace {

using namespace isocut::testing;
namespace fs = std::filesystem;
using openvdb::Coord;
using openvdb::CoordBBox;

// A level-set sphere about the origin (so it spans eight of the trees' 4096^3
// nodes, with interior tiles from its flood fill) and, beside it, a tile at
// each level: a root tile, a 128^3 tile, an 8^3 tile, active and not, and a
// ramp of leaves away from the sphere.
template <class GridT> typename GridT::Ptr makeTestGrid(const std::string& name)
{
    using V = typename GridT::ValueType;
    auto sphere =
        openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(45.0f, openvdb::Vec3f(3, -2, 5), 1.0f, 3.0f);
    typename GridT::Ptr g;
    if constexpr (std::is_same_v<GridT, openvdb::FloatGrid>) {
        g = sphere;
    } else {
        g = GridT::create(std::make_shared<typename GridT::TreeType>(sphere->tree(), V(sphere->background()),
                                                                     openvdb::TopologyCopy()));
        auto acc = g->getAccessor();
        for (auto it = sphere->cbeginValueAll(); it; ++it)
            if (it.isVoxelValue()) acc.setValueOnly(it.getCoord(), V(*it) + V(1e-9));
    }
    g->setName(name);
    g->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
    auto& tree = g->tree();
    tree.addTile(3, Coord(8192, 0, 0), V(2.5), true);
    tree.addTile(3, Coord(-8192, 4096, 0), V(-1.5), false);
    tree.addTile(2, Coord(256, 0, 0), V(7), true);
    tree.addTile(2, Coord(256, 128, 0), V(-7), false);
    tree.addTile(1, Coord(200, 8, 16), V(4), true);
    auto acc = g->getAccessor();
    for (int z = -40; z < 40; ++z)
        for (int y = 150; y < 170; ++y)
            for (int x = -20; x < 300; x += 3) acc.setValue(Coord(x, y, z), V(0.25 * x - 0.5 * y + z));
    return g;
}

template <class GridT>
typename GridT::Ptr clippedWhole(const fs::path& file, const std::string& name, const CoordBBox& box)
{
    openvdb::io::File f(file.string());
    f.open(false);
    auto g = openvdb::gridPtrCast<GridT>(f.readGrid(name));
    f.close();
    clipKeepingTiles(*g, box);
    return g;
}

// Boxes inside, through, at the corner of and outside the tree: the octant
// about the origin, one ending inside leaves, a slab through the 128^3
// tiles, one holding only the root tile, one meeting nothing, one around all.
std::vector<CoordBBox> testBoxes()
{
    return {
        CoordBBox(Coord(-50, -50, -50), Coord(3, 3, 3)),
        CoordBBox(Coord(-13, -77, 5), Coord(41, 9, 30)),
        CoordBBox(Coord(0, 0, -8), Coord(511, 255, 7)),
        CoordBBox(Coord(8192 + 100, 10, 10), Coord(8192 + 200, 20, 4000)),
        CoordBBox(Coord(20000, 20000, 20000), Coord(20100, 20100, 20100)),
        CoordBBox(Coord(-9000, -9000, -9000), Coord(13000, 9000, 9000)),
    };
}

template <class GridT> void expectBoxesMatch(const fs::path& file, const std::string& name)
{
    for (const CoordBBox& box : testBoxes()) {
        SCOPED_TRACE(::testing::Message() << file.filename() << " box " << box);
        const openvdb::GridBase::Ptr read = readVdbBox(file, name, box);
        ASSERT_TRUE(read);
        const auto mine = openvdb::gridPtrCast<GridT>(read);
        ASSERT_TRUE(mine);
        EXPECT_EQ(mine->getName(), name);
        expectSameTree(*mine, *clippedWhole<GridT>(file, name, box));
    }
}

void writeWith(const fs::path& path, const openvdb::GridPtrVec& grids, std::uint32_t compression)
{
    openvdb::io::File f(path.string());
    f.setCompression(compression);
    f.write(grids);
    f.close();
}

// The box read is OpenVDB's whole read clipped to the box (keeping tiles), for every
// compression the library writes, half floats and a double grid.
TEST(VdbBoxRead, EqualsTheWholeGridClippedForEveryCompression)
{
    initOpenVDB();
    const fs::path dir = scratchDir();
    const auto f = makeTestGrid<openvdb::FloatGrid>("level");
    const auto d = makeTestGrid<openvdb::DoubleGrid>("rho");
    std::vector<std::uint32_t> compressions = {openvdb::io::COMPRESS_NONE, openvdb::io::COMPRESS_ACTIVE_MASK,
                                               openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK};
    if (openvdb::io::Archive::hasBloscCompression())
        compressions.push_back(openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
    for (std::uint32_t c : compressions) {
        const fs::path file = dir / ("box_" + std::to_string(c) + ".vdb");
        writeWith(file, {f, d}, c);
        expectBoxesMatch<openvdb::FloatGrid>(file, "level");
        expectBoxesMatch<openvdb::DoubleGrid>(file, "rho");
    }
    const auto half = f->deepCopy();
    half->setName("half");
    half->setSaveFloatAsHalf(true);
    const fs::path file = dir / "box_half.vdb";
    writeWith(file, {f, half}, openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
    expectBoxesMatch<openvdb::FloatGrid>(file, "half");
}

// What the box read builds is what the box needs: the 128^3 nodes outside it
// are dropped as the topology streams by, and the leaves whose values it
// reads are those meeting the box, counted before any is allocated.
TEST(VdbBoxRead, KeepsOnlyTheNodesMeetingTheBox)
{
    initOpenVDB();
    const fs::path file = scratchDir() / "box_nodes.vdb";
    auto sphere =
        openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(300.0f, openvdb::Vec3f(0), 1.0f, 3.0f);
    sphere->setName("ls");
    writeWith(file, {sphere}, openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
    const CoordBBox octant(Coord(0), Coord(303));
    std::size_t reported = 0;
    const auto g = openvdb::gridPtrCast<openvdb::FloatGrid>(
        readVdbBox(file, "ls", octant, [&](std::size_t leaves) { reported = leaves; }));
    std::size_t expected = 0;
    for (auto leaf = sphere->tree().cbeginLeaf(); leaf; ++leaf)
        expected += octant.hasOverlap(leaf->getNodeBoundingBox());
    EXPECT_EQ(reported, expected);
    EXPECT_LT(reported, sphere->tree().leafCount() / 6);  // an eighth of the sphere, and a margin
    EXPECT_EQ(g->tree().leafCount(),
              clippedWhole<openvdb::FloatGrid>(file, "ls", octant)->tree().leafCount());
}

TEST(VdbBoxRead, LeavesOldLayoutsToOpenVDBAndNamesAnAbsentGrid)
{
    initOpenVDB();
    const fs::path file = scratchDir() / "box_names.vdb";
    writeWith(file, {makeTestGrid<openvdb::FloatGrid>("a")}, openvdb::io::COMPRESS_ZIP);
    expectError([&] { readVdbBox(file, "b", CoordBBox(Coord(0), Coord(7))); }, {"box_names.vdb", "'b'"});
    // An instanced grid shares another's tree in the file: OpenVDB's read.
    auto a = makeTestGrid<openvdb::FloatGrid>("a");
    auto b = a->copyGrid();  // the same tree
    b->setName("b");
    openvdb::io::File f(file.string());
    f.setInstancingEnabled(true);
    f.write({a, b});
    f.close();
    EXPECT_FALSE(readVdbBox(file, "b", CoordBBox(Coord(0), Coord(7))));
    EXPECT_TRUE(readVdbBox(file, "a", CoordBBox(Coord(0), Coord(7))));
    // readVdb with a clip: the box read for "a", OpenVDB's delayed read and
    // clip for the instance "b"; both the whole grid clipped.
    const CoordBBox box(Coord(-24, -40, 0), Coord(47, 15, 31));
    for (const char* name : {"a", "b"}) {
        SCOPED_TRACE(name);
        expectSameTree(*readVdb(file, name, std::nullopt, &box),
                       *clippedWhole<openvdb::FloatGrid>(file, name, box));
    }
}

// A file cut short in its leaves' values (readVdb checks the grid table
// first; this is the reader alone): an OpenVDB exception, never a grid.
TEST(VdbBoxRead, AFileCutShortThrows)
{
    initOpenVDB();
    const fs::path dir = scratchDir();
    writeWith(dir / "whole.vdb", {makeTestGrid<openvdb::FloatGrid>("a")},
              openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK);
    const std::string bytes = [&] {
        std::ifstream in(dir / "whole.vdb", std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }();
    for (double keep : {0.9, 0.5}) {
        {
            std::ofstream out(dir / "cut.vdb", std::ios::binary);
            out.write(bytes.data(), std::streamsize(double(bytes.size()) * keep));
        }
        EXPECT_THROW(readVdbBox(dir / "cut.vdb", "a", CoordBBox(Coord(-50), Coord(50))), openvdb::Exception)
            << keep;
    }
}

// The datasets' own files: a half-float level set and Houdini's density.
TEST(VdbBoxRead, RealFilesEqualTheirWholeReadClipped)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    initOpenVDB();
    for (const auto& [name, grid] : {std::pair<std::string, std::string>{"sphere.vdb", "ls_sphere"},
                                     std::pair<std::string, std::string>{"sphere-div1.vdb", "density"}}) {
        const fs::path file = dir / "vdb" / name;
        openvdb::io::File f(file.string());
        f.open(false);
        const CoordBBox all = f.readGrid(grid)->evalActiveVoxelBoundingBox();
        f.close();
        const Coord mid = (all.min() + all.max()) >> 1;
        for (const CoordBBox& box :
             {CoordBBox(all.min(), mid), CoordBBox(mid.offsetBy(-3), all.max()), all}) {
            SCOPED_TRACE(::testing::Message() << name << " box " << box);
            const auto mine = openvdb::gridPtrCast<openvdb::FloatGrid>(readVdbBox(file, grid, box));
            ASSERT_TRUE(mine);
            expectSameTree(*mine, *clippedWhole<openvdb::FloatGrid>(file, grid, box));
        }
    }
}

}  // namespace
}  // namespace isocut
