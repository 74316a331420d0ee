#include "support/constant_regions.h"
#include "support/test_support.h"
#include "test_reader_files.h"
#include "volume/density_grid.h"
#include "volume/open_volume.h"
#include "volume/stanford_reader.h"

#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdio>

namespace isocut {
namespace {

using namespace isocut::testing;
using openvdb::Coord;
using openvdb::CoordBBox;

std::uint32_t bits(float f)
{
    return std::bit_cast<std::uint32_t>(f);
}

// Every voxel of the volume and of a margin around it: the same bits and the
// same active state in both grids.
// Independently of any other grid: each voxel of g holds v's bits.
void expectHoldsVolume(const openvdb::FloatGrid& g, const DenseVolume& v)
{
    auto acc = g.getConstAccessor();
    std::uint64_t differ = 0;
    for (int z = 0; z < v.dims[2]; ++z)
        for (int y = 0; y < v.dims[1]; ++y)
            for (int x = 0; x < v.dims[0]; ++x)
                differ += bits(acc.getValue(Coord(x, y, z))) != bits(v.at(x, y, z));
    EXPECT_EQ(differ, 0u);
}

void expectSameVoxels(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b, const CoordBBox& box)
{
    auto accA = a.getConstAccessor();
    auto accB = b.getConstAccessor();
    std::uint64_t differ = 0;
    for (auto it = box.begin(); it; ++it) {
        const Coord c = *it;
        if (bits(accA.getValue(c)) != bits(accB.getValue(c)) || accA.isValueOn(c) != accB.isValueOn(c)) {
            if (differ++ == 0) ADD_FAILURE() << "first difference at " << c;
        }
    }
    EXPECT_EQ(differ, 0u);
}

}  // namespace

TEST(DensityGrid, ConstantBlocksBecomeTilesThatCostLessAndReadTheSameBits)
{
    const DenseVolume v = constantRegionsVolume();
    const auto pruned = makeDensityGrid(v);
    const auto leaves = makeDensityGrid(v, ConstantBlocks::Leaves);

    const Coord hi(v.dims[0] - 1, v.dims[1] - 1, v.dims[2] - 1);
    std::uint64_t blocks = 1;
    for (int a = 0; a < 3; ++a) blocks *= std::uint64_t((v.dims[a] + 7) / 8);
    EXPECT_EQ(leaves->tree().leafCount(), blocks);
    EXPECT_LT(pruned->tree().leafCount() * 2, leaves->tree().leafCount());
    EXPECT_LT(pruned->memUsage() * 2, leaves->memUsage());
    std::printf("[ memory ] %s: %zu leaves, %llu bytes unpruned; %zu leaves, %llu bytes pruned\n",
                "constant regions", std::size_t(leaves->tree().leafCount()),
                static_cast<unsigned long long>(leaves->memUsage()), std::size_t(pruned->tree().leafCount()),
                static_cast<unsigned long long>(pruned->memUsage()));

    // The domain: every voxel active, nothing else.
    EXPECT_EQ(pruned->evalActiveVoxelBoundingBox(), CoordBBox(Coord(0), hi));
    EXPECT_EQ(pruned->activeVoxelCount(), v.voxelCount());
    EXPECT_EQ(bits(pruned->background()), bits(leaves->background()));

    // Independently of the unpruned grid: each voxel holds the volume's bits.
    expectHoldsVolume(*pruned, v);
    expectSameVoxels(*pruned, *leaves, CoordBBox(Coord(-9), hi + Coord(9)));

    const auto acc = pruned->getConstAccessor();
    // Where the tiles are: the metal block and the air are 8^3 tiles, the air
    // node beside the ball one 128^3 tile (depth 1 = a tile of the 4096^3
    // node), the block with the -0 a leaf.
    EXPECT_EQ(pruned->tree().getValueDepth(Coord(20, 20, 20)), 2);
    EXPECT_EQ(pruned->tree().getValueDepth(Coord(130, 5, 5)), 1);
    ASSERT_NE(pruned->tree().probeConstLeaf(Coord(3, 3, 3)), nullptr);
    EXPECT_TRUE(std::signbit(acc.getValue(Coord(3, 3, 3))));
    // Blocks cut by the volume's far faces stay leaves with inactive outsides.
    ASSERT_NE(pruned->tree().probeConstLeaf(hi), nullptr);
    EXPECT_FALSE(acc.isValueOn(hi + Coord(1, 0, 0)));
}

TEST(DensityGrid, AConstantVolumeIsAllTilesAndKeepsItsDomain)
{
    DenseVolume v;
    v.dims = {16, 24, 8};
    v.values.assign(v.voxelCount(), 7.f);
    const auto g = makeDensityGrid(v);
    EXPECT_EQ(g->tree().leafCount(), 0u);
    EXPECT_EQ(g->activeVoxelCount(), v.voxelCount());
    EXPECT_EQ(g->evalActiveVoxelBoundingBox(), CoordBBox(Coord(0), Coord(15, 23, 7)));
    EXPECT_EQ(cubeDomain(*g), CoordBBox(Coord(0), Coord(14, 22, 6)));
    EXPECT_EQ(g->tree().getValue(Coord(15, 23, 7)), 7.f);

    // 12^3: one whole block (a tile), seven cut by the faces (leaves).
    v.dims = {12, 12, 12};
    v.values.assign(v.voxelCount(), 7.f);
    const auto cut = makeDensityGrid(v);
    EXPECT_EQ(cut->tree().leafCount(), 7u);
    EXPECT_EQ(cut->activeVoxelCount(), v.voxelCount());
    EXPECT_EQ(cut->evalActiveVoxelBoundingBox(), CoordBBox(Coord(0), Coord(11)));
}

// Through the one entry point the apps use: a raw file's decoded values.
TEST(DensityGrid, ARawFileWithAirOpensPrunedWithItsOwnValues)
{
    const DenseVolume v = constantRegionsVolume();
    std::vector<double> values(v.values.begin(), v.values.end());
    const auto file = scratchDir() / "air_260x140x131_uint16.raw";
    writeBytes(file, encode<std::uint16_t>(values, ByteOrder::Little));
    VolumeRequest req;
    req.path = file;
    const auto g = openVolume(req);
    EXPECT_LT(g->tree().leafCount(), makeDensityGrid(v, ConstantBlocks::Leaves)->tree().leafCount() / 2);
    EXPECT_EQ(g->activeVoxelCount(), v.voxelCount());
    auto acc = g->getConstAccessor();
    std::uint64_t differ = 0;
    for (int z = 0; z < v.dims[2]; ++z)
        for (int y = 0; y < v.dims[1]; ++y)
            for (int x = 0; x < v.dims[0]; ++x)
                differ += acc.getValue(Coord(x, y, z)) != float(std::uint16_t(values[v.index(x, y, z)]));
    EXPECT_EQ(differ, 0u);
}

// CThead's air as tiles, measured beside the unpruned layout in one run: the
// grid's memUsage and leaves (asserted) and the build time (printed only).
TEST(DensityGrid, CTheadAirBecomesTiles)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    StanfordLayout layout;
    layout.spacing = {1, 1, 2};
    const DenseVolume v = readStanford(dir / "CThead" / "CThead", layout);
    auto timed = [&](ConstantBlocks c, double& ms) {
        const auto t0 = std::chrono::steady_clock::now();
        auto g = makeDensityGrid(v, c);
        ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return g;
    };
    double msLeaves = 0, msTiles = 0;
    const auto leaves = timed(ConstantBlocks::Leaves, msLeaves);
    const auto pruned = timed(ConstantBlocks::Tiles, msTiles);
    std::printf("[ memory ] CThead density grid: unpruned %zu leaves, %llu bytes, built in %.1f ms; "
                "pruned %zu leaves, %llu active tiles, %llu bytes, built in %.1f ms\n",
                std::size_t(leaves->tree().leafCount()), static_cast<unsigned long long>(leaves->memUsage()),
                msLeaves, std::size_t(pruned->tree().leafCount()),
                static_cast<unsigned long long>(pruned->tree().activeTileCount()),
                static_cast<unsigned long long>(pruned->memUsage()), msTiles);
    EXPECT_EQ(leaves->tree().leafCount(), 32u * 32u * 15u);
    EXPECT_LT(pruned->tree().leafCount(), leaves->tree().leafCount());
    EXPECT_LT(pruned->memUsage(), leaves->memUsage());
    EXPECT_EQ(pruned->activeVoxelCount(), v.voxelCount());
    expectHoldsVolume(*pruned, v);
}

}  // namespace isocut

namespace isocut {
namespace {

TEST(LeafAlignedBox, WidensDownToLeavesAndStopsAtTheVolumesEnd)
{
    const VoxelBox b = leafAlignedBox({9, -3, 16}, {20, 5, 40}, {30, 30, 33});
    EXPECT_EQ(b.lo, (std::array<int, 3>{8, 0, 16}));
    EXPECT_EQ(b.dims, (std::array<int, 3>{13, 6, 17}));  // z: 16 .. 32, the volume's last voxel
}

}  // namespace
}  // namespace isocut
