#include "transverse/classify.h"
#include "transverse/cube_flag.h"
#include "volume/density_grid.h"

#include "support/constant_regions.h"
#include "support/test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <set>

using namespace isocut;
using openvdb::Coord;
using openvdb::CoordBBox;

namespace {

// The definition, cube by cube, with nothing shared with the implementation
// but the grid's getValue.
std::set<Coord> bruteForce(const openvdb::FloatGrid& g, float T)
{
    std::set<Coord> out;
    const CoordBBox dom = cubeDomain(g);
    if (dom.empty()) return out;
    auto acc = g.getConstAccessor();
    for (auto it = dom.begin(); it; ++it) {
        const Coord c = *it;
        bool anyIn = false, anyOut = false;
        for (int b = 0; b < 8; ++b) {
            const float v = acc.getValue(c + Coord(b & 1, (b >> 1) & 1, (b >> 2) & 1));
            (v > T ? anyIn : anyOut) = true;
        }
        if (anyIn && anyOut) out.insert(c);
    }
    return out;
}

std::set<Coord> activeSet(const openvdb::MaskGrid& m)
{
    std::set<Coord> out;
    for (auto it = m.tree().cbeginValueOn(); it; ++it) {
        CoordBBox b;
        it.getBoundingBox(b);
        for (auto c = b.begin(); c; ++c) out.insert(*c);
    }
    return out;
}

DenseVolume randomVolume(std::array<int, 3> dims, unsigned seed, int levels)
{
    DenseVolume v;
    v.dims = dims;
    v.values.resize(v.voxelCount());
    std::mt19937 rng(seed);
    // Few distinct integer levels, so many voxels equal T exactly.
    std::uniform_int_distribution<int> d(0, levels - 1);
    for (float& x : v.values) x = float(d(rng));
    return v;
}

}  // namespace

TEST(Classify, CubeFlagFollowsEqualIsOutside)
{
    float c[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    EXPECT_EQ(cubeFlag(c, 1.f), 0x00);
    EXPECT_FALSE(isTransverse(cubeFlag(c, 1.f)));
    c[5] = 1.5f;
    EXPECT_EQ(cubeFlag(c, 1.f), 1 << 5);
    EXPECT_TRUE(isTransverse(cubeFlag(c, 1.f)));
    EXPECT_EQ(cubeFlag(c, 0.5f), 0xFF);
}

TEST(Classify, RandomDenseVolumesMatchBruteForce)
{
    const std::array<std::array<int, 3>, 5> shapes = {
        {{17, 9, 23}, {8, 8, 8}, {1, 5, 5}, {2, 2, 2}, {33, 40, 7}}};
    unsigned seed = 1;
    for (const auto& dims : shapes) {
        for (int levels : {2, 3, 7}) {
            const DenseVolume v = randomVolume(dims, seed++, levels);
            const auto grid = makeDensityGrid(v);
            for (float T : {0.f, 1.f, 1.5f, float(levels - 1)}) {
                const auto mask = classifyTransverse(*grid, T);
                EXPECT_EQ(activeSet(*mask), bruteForce(*grid, T))
                    << "dims " << dims[0] << "x" << dims[1] << "x" << dims[2] << " T=" << T;
            }
        }
    }
}

TEST(Classify, DomainIsTheVolumeNotItsSurroundings)
{
    // A volume full of values above T: no cube inside straddles, and nothing
    // outside the volume is invented (the background is below T).
    DenseVolume v;
    v.dims = {10, 10, 10};
    v.values.assign(v.voxelCount(), 5.f);
    v.at(0, 0, 0) = 0.f;  // background becomes 0
    const auto grid = makeDensityGrid(v);
    const auto mask = classifyTransverse(*grid, 1.f);
    EXPECT_EQ(mask->activeVoxelCount(), 1u);  // only cube (0,0,0)
    EXPECT_TRUE(mask->tree().isValueOn(Coord(0, 0, 0)));
    EXPECT_EQ(cubeDomain(*grid), CoordBBox(Coord(0), Coord(8)));
}

TEST(Classify, SparseGridWithTilesAndBackground)
{
    openvdb::initialize();
    // Background 0 (outside for T=0.5); an active tile of value 1 (one 8^3 leaf
    // region), a bigger 128^3 tile of 1, scattered voxels, and inactive voxels
    // holding values of their own.
    auto grid = openvdb::FloatGrid::create(0.f);
    auto& tree = grid->tree();
    tree.addTile(1, Coord(16, 16, 16), 1.f, true);  // 8^3 tile
    tree.addTile(2, Coord(128, 0, 0), 1.f, true);   // 128^3 tile
    tree.setValueOn(Coord(3, 4, 5), 2.f);
    tree.setValueOn(Coord(4, 4, 5), 0.2f);
    tree.setValueOff(Coord(30, 30, 30), 3.f);  // inactive but above T
    tree.setValueOn(Coord(40, 40, 40), 0.f);
    tree.setValueOn(Coord(300, 5, 5), 1.f);  // widens the domain past the big tile
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> pos(0, 60), val(0, 2);
    for (int n = 0; n < 400; ++n)
        tree.setValueOn(Coord(pos(rng), pos(rng), pos(rng)), float(val(rng)) * 0.5f);

    for (float T : {0.f, 0.5f, 1.f}) {
        const auto mask = classifyTransverse(*grid, T);
        EXPECT_EQ(activeSet(*mask), bruteForce(*grid, T)) << "T=" << T;
    }
}

// Regions of 128^3 are skipped whole when every block in them reads constant
// values on one side: two touching 128^3 tiles on opposite sides (a face of
// transverse cubes with no leaf near it), tiles against the background, and
// empty regions in a domain widened by a far voxel.
TEST(Classify, WholeNodeTilesOnOppositeSidesMeetInTransverseCubes)
{
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(-1.f);
    auto& tree = grid->tree();
    tree.addTile(2, Coord(0, 0, 0), 1.f, true);    // inside for T = 0.5
    tree.addTile(2, Coord(128, 0, 0), 0.f, true);  // outside, but not the background
    tree.setValueOn(Coord(300, 140, 141), 2.f);
    for (float T : {-1.f, 0.f, 0.5f}) {
        const auto mask = classifyTransverse(*grid, T);
        const auto expected = bruteForce(*grid, T);
        EXPECT_EQ(activeSet(*mask), expected) << "T=" << T;
        if (T == 0.5f) {
            EXPECT_TRUE(expected.count(Coord(127, 5, 5)));  // the tile-tile face
        }
    }
}

// Constant blocks stored as tiles classify exactly as when they are leaves:
// cubes straddling a tile's face are found, cubes inside one never are.
TEST(Classify, PrunedGridGivesTheMasksOfTheUnprunedOne)
{
    const DenseVolume v = isocut::testing::constantRegionsVolume();
    const auto pruned = makeDensityGrid(v);
    const auto leaves = makeDensityGrid(v, ConstantBlocks::Leaves);
    ASSERT_LT(pruned->tree().leafCount(), leaves->tree().leafCount());
    ASSERT_EQ(cubeDomain(*pruned), cubeDomain(*leaves));
    // 0: the air's own value; 1000: the metal's; 500 between them.
    const std::vector<float> Ts = {0.f, 500.f, 1000.f, 999.5f, 1198.f};
    const auto a = classifyTransverse(*pruned, Ts);
    const auto b = classifyTransverse(*leaves, Ts);
    const CoordBBox dom = cubeDomain(*leaves);
    for (std::size_t s = 0; s < Ts.size(); ++s) {
        auto accA = a[s]->getConstAccessor();
        auto accB = b[s]->getConstAccessor();
        std::uint64_t differ = 0, on = 0;
        for (auto it = dom.begin(); it; ++it) {
            differ += accA.isValueOn(*it) != accB.isValueOn(*it);
            on += accB.isValueOn(*it);
        }
        EXPECT_EQ(differ, 0u) << "T=" << Ts[s];
        EXPECT_EQ(a[s]->activeVoxelCount(), on) << "T=" << Ts[s];  // nothing outside the domain
        EXPECT_GT(on, 0u) << "T=" << Ts[s];
    }
    EXPECT_EQ(activeSet(*a[1]), bruteForce(*leaves, 500.f));
    // The metal block [8,40)^3 against the air: its faces' cubes, not its inside.
    EXPECT_TRUE(a[1]->tree().isValueOn(Coord(7, 20, 20)));
    EXPECT_TRUE(a[1]->tree().isValueOn(Coord(39, 39, 39)));
    EXPECT_FALSE(a[1]->tree().isValueOn(Coord(20, 20, 20)));
    EXPECT_FALSE(a[1]->tree().isValueOn(Coord(6, 20, 20)));
}

TEST(Classify, SeveralThresholdsInOnePassEqualOneByOne)
{
    const DenseVolume v = randomVolume({30, 21, 12}, 99, 5);
    const auto grid = makeDensityGrid(v);
    const std::vector<float> Ts = {0.5f, 1.f, 3.f, 2.f};
    const auto masks = classifyTransverse(*grid, Ts);
    ASSERT_EQ(masks.size(), Ts.size());
    for (std::size_t s = 0; s < Ts.size(); ++s) {
        EXPECT_EQ(activeSet(*masks[s]), bruteForce(*grid, Ts[s]));
        EXPECT_EQ(masks[s]->getName(), "transverse");
        EXPECT_FLOAT_EQ(masks[s]->metaValue<float>("threshold"), Ts[s]);
    }
}

// The union in one mask: every cube that straddles some threshold, over the
// whole domain and over a box of it (a brick's), on a dense volume with many
// voxels equal to a threshold and on a sparse one with tiles.
TEST(Classify, UnionOfSeveralThresholdsIsTheUnionOfTheirBruteForceSets)
{
    const std::vector<float> Ts = {0.5f, 1.f, 3.f, 2.f};
    const auto dense = makeDensityGrid(randomVolume({30, 21, 12}, 5, 5));
    auto sparse = openvdb::FloatGrid::create(0.f);
    sparse->tree().addTile(1, Coord(16, 16, 16), 2.f, true);
    sparse->tree().addTile(2, Coord(128, 0, 0), 1.f, true);
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> pos(0, 150), val(0, 4);
    for (int n = 0; n < 600; ++n)
        sparse->tree().setValueOn(Coord(pos(rng), pos(rng) / 4, pos(rng) / 4), float(val(rng)));
    for (const openvdb::FloatGrid* g : {dense.get(), sparse.get()}) {
        std::set<Coord> want;
        for (float T : Ts) want.merge(bruteForce(*g, T));
        const auto all = classifyTransverseUnion(*g, Ts, cubeDomain(*g));
        EXPECT_EQ(activeSet(*all), want);
        EXPECT_EQ(all->getName(), "transverse");
        const CoordBBox box(Coord(3, 2, 1), Coord(19, 11, 9));
        std::set<Coord> inBox;
        for (const Coord& c : want)
            if (box.isInside(c)) inBox.insert(c);
        EXPECT_EQ(activeSet(*classifyTransverseUnion(*g, Ts, box)), inBox);
        EXPECT_FALSE(inBox.empty());
    }
}

TEST(Classify, CubeBitsEqualMask)
{
    const DenseVolume v = randomVolume({70, 9, 13}, 3, 3);
    const auto grid = makeDensityGrid(v);
    const auto mask = classifyTransverse(*grid, 1.f);
    const CoordBBox dom = cubeDomain(*grid);
    const CubeBits bits = toCubeBits(*mask, dom);
    EXPECT_EQ(bits.count(), mask->activeVoxelCount());
    auto acc = mask->getConstAccessor();
    for (auto it = dom.begin(); it; ++it)
        ASSERT_EQ(bits.test((*it).x(), (*it).y(), (*it).z()), acc.isValueOn(*it)) << *it;
}

TEST(Classify, OffsetOriginAndNegativeCoordinates)
{
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.f);
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> val(0, 2);
    for (int z = -13; z < 6; ++z)
        for (int y = -3; y < 10; ++y)
            for (int x = -20; x < -2; ++x) grid->tree().setValueOn(Coord(x, y, z), float(val(rng)));
    const auto mask = classifyTransverse(*grid, 1.f);
    EXPECT_EQ(activeSet(*mask), bruteForce(*grid, 1.f));
    const CubeBits bits = toCubeBits(*mask, cubeDomain(*grid));
    EXPECT_EQ(bits.origin(), (std::array<int, 3>{-20, -3, -13}));
    EXPECT_EQ(bits.count(), mask->activeVoxelCount());
}

TEST(Classify, EmptyGridHasNoCubes)
{
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.f);
    EXPECT_TRUE(cubeDomain(*grid).empty());
    EXPECT_EQ(classifyTransverse(*grid, 0.5f)->activeVoxelCount(), 0u);
}

TEST(Classify, CTheadMatchesBruteForce)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    // Read the slices here, independently of the project's readers.
    DenseVolume v;
    v.dims = {256, 256, 113};
    v.spacing = {1, 1, 2};
    v.values.resize(v.voxelCount());
    for (int z = 0; z < 113; ++z) {
        std::ifstream in(dir / "CThead" / ("CThead." + std::to_string(z + 1)), std::ios::binary);
        std::vector<unsigned char> bytes(256 * 256 * 2);
        in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
        ASSERT_TRUE(in) << "slice " << z + 1;
        for (int n = 0; n < 256 * 256; ++n)
            v.values[std::size_t(z) * 65536 + n] = float((bytes[2 * n] << 8) | bytes[2 * n + 1]);
    }
    const auto grid = makeDensityGrid(v);
    for (float T : {600.f, 1250.f}) {
        const auto mask = classifyTransverse(*grid, T);
        const auto expected = bruteForce(*grid, T);
        EXPECT_EQ(mask->activeVoxelCount(), expected.size()) << "T=" << T;
        EXPECT_EQ(activeSet(*mask), expected) << "T=" << T;
    }
}
