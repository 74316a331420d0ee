// The slabs' memory model (distrib/brick_memory.h): the cuts against every
// choice of cuts, the census against the trees' own memUsage, and each
// slab's predicted bytes against what a brick built from the clipped grid
// holds.
#include "distrib/brick_memory.h"
#include "distrib/brick_plan.h"
#include "render/render_volume.h"
#include "volume/density_grid.h"
#include "volume/tile_keeping_clip.h"

#include <openvdb/tools/LevelSetSphere.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

namespace isocut {
namespace {

// The least largest slab over every choice of n - 1 increasing places (each
// slab non-empty): the brute-force reference for memoryCuts.
std::uint64_t leastLargest(const NodeRows& rows, const CubeBox& cubes, int n, const std::vector<int>& places)
{
    const auto a = std::size_t(rows.axis());
    std::uint64_t best = std::numeric_limits<std::uint64_t>::max();
    std::vector<int> cuts{cubes.lo[a]};
    std::function<void(std::size_t)> choose = [&](std::size_t from) {
        if (int(cuts.size()) == n) {
            std::uint64_t worst = slabBytes(rows, cuts.back(), cubes.hi[a]);
            for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
                worst = std::max(worst, slabBytes(rows, cuts[i], cuts[i + 1] - 1));
            best = std::min(best, worst);
            return;
        }
        for (std::size_t k = from; k < places.size(); ++k) {
            cuts.push_back(places[k]);
            choose(k + 1);
            cuts.pop_back();
        }
    };
    choose(0);
    return best;
}

TEST(BrickMemory, CutsGiveTheLeastLargestSlabOfAnyCuts)
{
    std::mt19937 rng(11);
    for (int trial = 0; trial < 60; ++trial) {
        const int axis = trial % 3;
        CubeBox cubes{{0, 0, 0}, {9, 9, 9}};
        cubes.lo[std::size_t(axis)] = int(rng() % 300) - 150;
        cubes.hi[std::size_t(axis)] = cubes.lo[std::size_t(axis)] + 40 + int(rng() % 90);
        NodeRows rows(cubes, axis);
        // Leaves heavy in places, nodes of both levels, some rows empty.
        for (int level = 0; level < NodeRows::kLevels; ++level)
            for (std::size_t r = 0; r < rows.rows(level); ++r)
                if (rng() % 4) rows.add(level, r, rng() % (level == 0 ? 5000 : 20000));
        const int align = trial % 2 ? 8 : 4;
        const std::vector<int> places = cutPlaces(cubes, axis, align);
        for (int n = 1; n <= 4 && n <= int(places.size()) + 1; ++n) {
            const std::vector<int> cuts = memoryCuts(cubes, rows, n, align);
            ASSERT_EQ(cuts.size(), std::size_t(n + 1));
            EXPECT_EQ(cuts.front(), cubes.lo[std::size_t(axis)]);
            EXPECT_EQ(cuts.back(), cubes.hi[std::size_t(axis)] + 1);
            for (std::size_t i = 1; i + 1 < cuts.size(); ++i) {
                EXPECT_GT(cuts[i], cuts[i - 1]) << "every slab takes a place";
                EXPECT_TRUE(std::binary_search(places.begin(), places.end(), cuts[i])) << cuts[i];
            }
            EXPECT_EQ(largestSlab(rows, cuts), leastLargest(rows, cubes, n, places))
                << "trial " << trial << ", " << n << " slabs";
        }
    }
    // With more slabs than places the last stay empty.
    const CubeBox small{{0, 0, 0}, {3, 3, 20}};
    NodeRows rows(small, 2);
    rows.add(0, 0, 100);
    const std::vector<int> cuts = memoryCuts(small, rows, 5);
    ASSERT_EQ(cuts.size(), 6u);
    EXPECT_EQ(cuts[1], 4);
    EXPECT_EQ(cuts[2], 12);
    EXPECT_EQ(cuts[3], 20);
    EXPECT_EQ(cuts[4], 21);
    EXPECT_EQ(cuts[5], 21);
}

TEST(BrickMemory, SlabsHoldTheNodesTheirVoxelsMeet)
{
    const CubeBox cubes{{0, 0, -300}, {9, 9, 299}};
    NodeRows rows(cubes, 2);
    EXPECT_EQ(rows.lo(), -301);
    EXPECT_EQ(rows.hi(), 301);
    EXPECT_EQ(rows.rows(1), 6u);  // 128-voxel rows -384 .. 256
    EXPECT_EQ(rows.rows(2), 2u);  // 4096-voxel rows -4096, 0
    rows.add(2, 0, 1000);         // the top nodes below z = 0
    rows.add(2, 1, 2000);         // and above
    rows.add(1, rows.row(1, 0), 30);
    rows.add(0, rows.row(0, 5), 7);
    // Cubes 0..3 read voxels -1..5: both top rows, the 128 row at 0 and the
    // one below, the leaf row at 0.
    EXPECT_EQ(slabBytes(rows, 0, 3), 3037u);
    EXPECT_EQ(slabBytes(rows, 2, 3), 2037u);  // voxels 1..5
    EXPECT_EQ(slabBytes(rows, 10, 9), 0u);
    EXPECT_EQ(rows.total(), 3037u);
}

// A level set centred on the origin, as the rank-memory bench's: its nodes
// straddle z = 0 and the multiples of 128.
openvdb::FloatGrid::Ptr sphere()
{
    initOpenVDB();
    return openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(150.0f, openvdb::Vec3f(0), 1.0f, 3.0f);
}

openvdb::CoordBBox domainOf(const RenderVolume& v)
{
    const auto& o = v.samples().origin();
    const auto& d = v.samples().dims();
    return openvdb::CoordBBox(openvdb::Coord(o[0], o[1], o[2]),
                              openvdb::Coord(o[0] + d[0] - 1, o[1] + d[1] - 1, o[2] + d[2] - 1));
}

TEST(BrickMemory, TheCensusIsTheTreesMemoryOverEveryBrick)
{
    const openvdb::FloatGrid::Ptr grid = sphere();
    const RenderVolume whole(grid, {0.0f});
    const CubeBox& cubes = whole.cubeBox();
    const openvdb::CoordBBox domain = domainOf(whole);
    const NodeCensus c = nodeCensus(whole, cubes, 2);
    const NodeRows rows = nodeRows(cubes, 2, c.leafRows, c.internal);
    // The trees' memUsage less the root's (which every rank holds): what
    // the census counts, but for the nodes' few bytes of bookkeeping.
    const RenderMemory m = whole.memory();
    const double trees = double(m.grid + m.masks);
    EXPECT_NEAR(double(rows.total()), trees, 0.02 * trees);

    // Over slabs cut anywhere (mid-leaf, on a leaf face, across z = 0 and
    // z = 128), each brick counting its own: the leaves' rows are the whole's
    // to a few leaves (a mask's leaf is its brick's classification), the
    // nodes the same ones.
    const BrickPlan plan = [&] {
        BrickPlan p = evenBricks(cubes, 2, 1);
        p.cuts[2] = {cubes.lo[2], -100, -4, 0, 131, cubes.hi[2] + 1};
        return p;
    }();
    std::vector<std::uint64_t> leafRows(c.leafRows.size(), 0);
    std::vector<NodeKey> internal;
    for (int b = 0; b < plan.count(); ++b) {
        // Clipped as openVolume clips a .vdb: out to the leaves' faces,
        // keeping the tiles the faces cut.
        const openvdb::CoordBBox v = plan.voxels(b, domain);
        openvdb::FloatGrid::Ptr g = grid->deepCopy();
        clipKeepingTiles(
            *g, openvdb::CoordBBox(openvdb::Coord(v.min().x() & ~7, v.min().y() & ~7, v.min().z() & ~7),
                                   openvdb::Coord(v.max().x() | 7, v.max().y() | 7, v.max().z() | 7)));
        const RenderVolume brick(g, {0.0f}, BrickRegion{domain, plan.owned(b, cubes)});
        const NodeCensus part = nodeCensus(brick, cubes, 2);
        ASSERT_EQ(part.leafRows.size(), leafRows.size());
        for (std::size_t r = 0; r < leafRows.size(); ++r) leafRows[r] += part.leafRows[r];
        internal.insert(internal.end(), part.internal.begin(), part.internal.end());

        // What the brick holds, against what the model says its slab holds
        // (within a tenth: a node the slab meets where the node holds no
        // leaf or tile the brick keeps is counted, a node of tiles alone is
        // not).
        const RenderMemory held = brick.memory();
        const double predicted =
            double(slabBytes(rows, plan.cuts[2][std::size_t(b)], plan.cuts[2][std::size_t(b) + 1] - 1));
        EXPECT_NEAR(predicted, double(held.grid + held.masks), 0.10 * double(held.grid + held.masks))
            << "brick " << b;
    }
    std::vector<NodeKey> keys = c.internal;
    std::sort(internal.begin(), internal.end());
    internal.erase(std::unique(internal.begin(), internal.end()), internal.end());
    EXPECT_EQ(internal, keys);
    const NodeRows merged = nodeRows(cubes, 2, leafRows, internal);
    EXPECT_NEAR(double(merged.total()), double(rows.total()), 0.01 * double(rows.total()));
}

}  // namespace
}  // namespace isocut
