// The renderer reads the density straight from the tree: every corner,
// neighbourhood and trilinear value must be the float a dense copy of the
// domain holds (OpenVDB's own copyToDense, tests/support/dense_copy.h), on
// grids with tiles, inactive voxels of other values inside leaves, negative
// index coordinates and leaves straddling the domain, in any visiting order
// (the reader's leaf cache must never answer for the wrong leaf).
#include "render/tree_samples.h"

#include "support/constant_regions.h"
#include "support/dense_copy.h"
#include "support/test_support.h"
#include "volume/density_grid.h"
#include "volume/open_volume.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <random>

namespace isocut {
namespace {

using testing::DenseCopy;

bool same(float a, float b)
{
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

// A grid that has every case: a domain from negative to positive index
// coordinates not aligned to leaves (leaves straddle every face), values that
// differ per voxel, inactive voxels of other values inside the domain's
// leaves, an active constant tile of a whole 8^3 block, an inactive tile of
// another value, and a background that is not 0.
openvdb::FloatGrid::Ptr awkwardGrid()
{
    initOpenVDB();
    auto grid = openvdb::FloatGrid::create(-7.5f);
    auto acc = grid->getAccessor();
    std::mt19937 rng(141);
    std::uniform_real_distribution<float> u(-100.f, 100.f);
    for (int z = -13; z <= 21; ++z)
        for (int y = -20; y <= -3; ++y)
            for (int x = -5; x <= 26; ++x) acc.setValue(openvdb::Coord(x, y, z), u(rng));
    // Inactive voxels, of other values, inside the domain.
    for (int i = 0; i < 300; ++i) {
        const openvdb::Coord c(-5 + int(rng() % 32), -20 + int(rng() % 18), -13 + int(rng() % 35));
        acc.setValueOff(c, u(rng) * 3.f);
    }
    // Voxels just past the far faces, inactive, in the same leaves (outside the domain).
    for (int y = -20; y <= -3; ++y) acc.setValueOff(openvdb::Coord(27, y, 0), 999.f);
    // An active tile (8^3 block, aligned) and an inactive tile.
    grid->tree().addTile(1, openvdb::Coord(8, -16, 0), 42.f, true);
    grid->tree().addTile(1, openvdb::Coord(16, -16, 8), -3.25f, false);
    return grid;
}

template <class F> void forEachCube(const DenseCopy& d, F&& f)
{
    for (int z = d.origin[2]; z < d.origin[2] + d.dims[2] - 1; ++z)
        for (int y = d.origin[1]; y < d.origin[1] + d.dims[1] - 1; ++y)
            for (int x = d.origin[0]; x < d.origin[0] + d.dims[0] - 1; ++x) f(std::array<int, 3>{x, y, z});
}

std::vector<std::array<int, 3>> cubesIn(const DenseCopy& d)
{
    std::vector<std::array<int, 3>> c;
    forEachCube(d, [&](const std::array<int, 3>& cube) { c.push_back(cube); });
    return c;
}

// Corners and neighbourhoods of the given cubes, in the given order, through
// one reader: each value the dense copy's, bit for bit.
void expectSameSamples(const openvdb::FloatGrid::Ptr& grid, std::vector<std::array<int, 3>> cubes,
                       bool neighbourhoods = true, SampleStorage storage = SampleStorage::Tree)
{
    const DenseCopy d(*grid);
    const TreeSamples s(grid, storage);
    ASSERT_EQ(s.storage(), storage);
    ASSERT_EQ(s.origin(), d.origin);
    ASSERT_EQ(s.dims(), d.dims);
    std::mt19937 rng(7);
    for (int order = 0; order < 3; ++order) {
        if (order == 1) std::reverse(cubes.begin(), cubes.end());
        if (order == 2) std::shuffle(cubes.begin(), cubes.end(), rng);
        SampleReader r(s);
        std::size_t bad = 0;
        for (const auto& c : cubes) {
            const CubeCorners a = r.corners(c), b = d.corners(c);
            for (int i = 0; i < 8; ++i) bad += !same(a.v[i], b.v[i]);
            if (!neighbourhoods) continue;
            const CubeNeighbourhood na = r.neighbourhood(c), nb = d.neighbourhood(c);
            bad += na.border != nb.border;
            for (int k = -1; k <= 2; ++k)
                for (int j = -1; j <= 2; ++j)
                    for (int i = -1; i <= 2; ++i) bad += !same(na.at(i, j, k), nb.at(i, j, k));
            if (bad) {
                ADD_FAILURE() << "cube " << c[0] << "," << c[1] << "," << c[2] << " order " << order;
                return;
            }
        }
        EXPECT_EQ(bad, 0u) << "order " << order;
    }
}

void expectSameTrilinear(const openvdb::FloatGrid::Ptr& grid, int n,
                         SampleStorage storage = SampleStorage::Tree)
{
    const DenseCopy d(*grid);
    const TreeSamples s(grid, storage);
    SampleReader r(s);
    std::mt19937 rng(3);
    std::size_t bad = 0;
    for (int i = 0; i < n; ++i) {
        double p[3];
        for (int a = 0; a < 3; ++a) {
            // Inside, on the faces and outside the domain (clamped), and a few non-finite.
            std::uniform_real_distribution<double> u(d.origin[a] - 3.0, d.origin[a] + d.dims[a] + 2.0);
            p[a] = i % 97 == 0 ? std::numeric_limits<double>::quiet_NaN() : u(rng);
            if (i % 13 == 0) p[a] = std::round(p[a]);
        }
        bad += !same(r.trilinear(p[0], p[1], p[2]), d.trilinear(p[0], p[1], p[2]));
        if (i % 5 == 0) bad += !same(s.trilinear(p[0], p[1], p[2]), d.trilinear(p[0], p[1], p[2]));
    }
    EXPECT_EQ(bad, 0u);
}

TEST(TreeSamples, EveryCubeOfAnAwkwardGridReadsTheDenseCopysFloats)
{
    const auto grid = awkwardGrid();
    // The domain really is as described: negative, unaligned, with tiles.
    const DenseCopy d(*grid);
    ASSERT_EQ(d.origin, (std::array<int, 3>{-5, -20, -13}));
    ASSERT_GT(grid->tree().activeTileCount(), 0u);
    expectSameSamples(grid, cubesIn(d));
    expectSameTrilinear(grid, 20000);
    // The dense yardstick (SampleStorage::DenseCopy) reads the same floats.
    expectSameSamples(grid, cubesIn(d), true, SampleStorage::DenseCopy);
    expectSameTrilinear(grid, 20000, SampleStorage::DenseCopy);
}

// The paper's corner gradients a reader keeps for recent cubes are those of
// the dense copy's neighbourhood, in any order of asking (repeats, cubes that
// share a cache slot, evictions), and their blend is paperGradient's.
TEST(TreeSamples, CachedCornerGradientsAreTheDenseNeighbourhoodsBitForBit)
{
    const auto grid = awkwardGrid();
    const DenseCopy d(*grid);
    const TreeSamples s(grid);
    std::vector<std::array<int, 3>> cubes = cubesIn(d);
    std::mt19937 rng(11);
    std::vector<std::array<int, 3>> asked;
    for (int i = 0; i < 20000; ++i) {
        // Runs of the same cube (neighbouring pixels' hits) between random jumps.
        const auto& c = cubes[rng() % cubes.size()];
        for (int k = int(rng() % 4); k >= 0; --k) asked.push_back(c);
    }
    SampleReader r(s);
    std::size_t bad = 0;
    for (const auto& c : asked) {
        const CornerGradients& got = r.cornerGradients(c);
        const CornerGradients want = cornerGradients(d.neighbourhood(c));
        for (int b = 0; b < 8; ++b)
            for (int a = 0; a < 3; ++a)
                bad +=
                    std::bit_cast<std::uint64_t>(got.g[b][a]) != std::bit_cast<std::uint64_t>(want.g[b][a]);
        const openvdb::math::Vec3d p(0.25, 0.5, 0.875);
        const openvdb::math::Vec3d x = blendCornerGradients(got, p), y = paperGradient(d.neighbourhood(c), p);
        for (int a = 0; a < 3; ++a)
            bad += std::bit_cast<std::uint64_t>(x[a]) != std::bit_cast<std::uint64_t>(y[a]);
    }
    EXPECT_EQ(bad, 0u);
}

TEST(TreeSamples, PrunedConstantBlocksReadAsTheirVoxels)
{
    const auto grid = makeDensityGrid(testing::constantRegionsVolume());
    ASSERT_GT(grid->tree().activeTileCount(), 0u);
    const DenseCopy d(*grid);
    // Every cube's corners; neighbourhoods on a sparse subset (where normals are asked).
    expectSameSamples(grid, cubesIn(d), false);
    std::vector<std::array<int, 3>> some;
    std::size_t i = 0;
    forEachCube(d, [&](const std::array<int, 3>& c) {
        if (i++ % 11 == 0) some.push_back(c);
    });
    expectSameSamples(grid, some);
    expectSameTrilinear(grid, 20000);
}

// Far more distinct leaves than the reader's cache holds, visited at random:
// every eviction must refill from the right leaf.
TEST(TreeSamples, ACacheFarSmallerThanTheLeavesNeverAnswersForAnotherLeaf)
{
    initOpenVDB();
    auto grid = openvdb::FloatGrid::create(0.f);
    auto acc = grid->getAccessor();
    for (int z = 0; z < 96; ++z)
        for (int y = 0; y < 96; ++y)
            for (int x = 0; x < 96; x += 1)
                acc.setValue(openvdb::Coord(x, y, z), float(x + 1000 * y + 1000000 * z));
    ASSERT_GT(grid->tree().leafCount(), 1000u);
    const DenseCopy d(*grid);
    std::vector<std::array<int, 3>> cubes;
    std::mt19937 rng(5);
    for (int i = 0; i < 200000; ++i) cubes.push_back({int(rng() % 95), int(rng() % 95), int(rng() % 95)});
    expectSameSamples(grid, cubes);
}

TEST(TreeSamples, CTheadReadsTheDenseCopysFloats)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(vols);
    VolumeRequest req;
    req.path = vols / "CThead" / "CThead";
    req.format = "stanford";
    req.stanford.width = req.stanford.height = 256;
    req.stanford.spacing = {1, 1, 2};
    const auto grid = openVolume(req);
    const DenseCopy d(*grid);
    // Every cube's corners, and the neighbourhood of every transverse cube of
    // the skin (where normals are evaluated).
    std::vector<std::array<int, 3>> skin;
    forEachCube(d, [&](const std::array<int, 3>& c) {
        const CubeCorners k = d.corners(c);
        const auto [lo, hi] = std::minmax_element(k.v, k.v + 8);
        if (*lo <= 600.f && *hi > 600.f) skin.push_back(c);
    });
    ASSERT_GT(skin.size(), 100000u);
    expectSameSamples(grid, cubesIn(d), false);
    expectSameSamples(grid, skin);
    expectSameTrilinear(grid, 100000);
}

// One voxel thick along z: the trilinear clamps the upper corner onto the
// same voxel (no cube exists; a texture or cap colour may still ask).
TEST(TreeSamples, AOneVoxelThickSlabInterpolatesLikeTheDenseCopy)
{
    initOpenVDB();
    auto grid = openvdb::FloatGrid::create(2.f);
    auto acc = grid->getAccessor();
    for (int y = -9; y < 12; ++y)
        for (int x = 3; x < 30; ++x) acc.setValue(openvdb::Coord(x, y, 5), float(x * 7 - y * 3));
    expectSameTrilinear(grid, 20000);
}

TEST(TreeSamples, AnEmptyGridHasAnEmptyDomain)
{
    initOpenVDB();
    const TreeSamples s(openvdb::FloatGrid::create(3.f));
    EXPECT_TRUE(s.empty());
    EXPECT_EQ(s.trilinear(1, 2, 3), 0.f);
    const TreeSamples none(nullptr);
    EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace isocut
