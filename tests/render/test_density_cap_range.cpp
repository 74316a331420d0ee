// The density caps' range (render/density_cap_range.h) depends on the
// density's values at the lattice's positions alone: held to a brute-force
// count (an accessor's getValue at every lattice point, sorted, the 99th
// percentile by hand) on a tree with every kind of node — leaves, 8^3 and
// 128^3 tiles active and inactive, cut by the domain's faces, regions no
// node covers, a background above the threshold, -0 and +0 — at an odd
// origin with a lattice stride of 2; the same values held voxel by voxel, or
// pruned into tiles, give the same multiset and range; and boxes that
// partition the domain at odd offsets (through leaves and tiles) count,
// merged, exactly the whole domain's multiset, which is how the ranks of
// mpirun find one process's range.
#include "render/density_cap_range.h"
#include "render/render_volume.h"
#include "util/error.h"
#include "volume/density_grid.h"

#include <openvdb/tools/Prune.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>

using namespace isocut;

namespace {

// The domain: active voxels at two opposite corners fix it.
const openvdb::Coord kLo(-37, 5, -20), kHi(93, 121, 54);  // 131 x 117 x 75 voxels

// Every kind of node, with bg as the background.
openvdb::FloatGrid::Ptr mixedTree(float bg)
{
    initOpenVDB();
    auto grid = openvdb::FloatGrid::create(bg);
    auto& tree = grid->tree();
    // A 128^3 inactive tile cut by the domain's high faces, and 8^3 tiles in
    // it (its node split into tiles): one active, a -0 and a +0. Another 8^3
    // tile elsewhere in the domain.
    tree.addTile(2, openvdb::Coord(0, 0, 0), 7.f, false);
    tree.addTile(1, openvdb::Coord(16, 16, 8), 9.5f, true);
    tree.addTile(1, openvdb::Coord(24, 16, 8), -0.f, false);
    tree.addTile(1, openvdb::Coord(32, 16, 8), 0.f, false);
    tree.addTile(1, openvdb::Coord(-32, 64, -16), 3.f, false);
    // Leaves of varied values, some at or below any threshold, some through
    // the domain's low faces (inactive there, so the domain stays), some in
    // the 128^3 tile, cut by the domain's high faces.
    std::mt19937 rng(18);
    std::uniform_int_distribution<int> value(-40, 40);
    for (int x = -45; x < -10; ++x)
        for (int y = 0; y < 30; ++y)
            for (int z = -24; z < 10; ++z)
                tree.setValueOff(openvdb::Coord(x, y, z), float(value(rng)) * 0.25f);
    for (int x = 40; x < 60; ++x)
        for (int y = 100; y <= kHi.y(); ++y)
            for (int z = 30; z <= kHi.z(); ++z)
                tree.setValueOn(openvdb::Coord(x, y, z), float(value(rng)) + 0.5f);
    // Single voxels on the lattice, in leaves otherwise of the background.
    tree.setValueOn(openvdb::Coord(-1, 51, 4), -0.f);
    tree.setValueOn(openvdb::Coord(-3, 51, 4), 0.f);
    // The domain's corners. No node covers x >= 0, z < 0 (the root's
    // background) nor most of the rest of x < 0 (its internal nodes'
    // inactive tiles of the background).
    tree.setValueOn(kLo, 11.f);
    tree.setValueOn(kHi, 12.f);
    return grid;
}

// The same values, every voxel of the domain held in an active leaf voxel.
openvdb::FloatGrid::Ptr voxelByVoxel(const openvdb::FloatGrid& g)
{
    auto out = openvdb::FloatGrid::create(g.background());
    auto acc = g.getConstAccessor();
    auto w = out->getAccessor();
    for (int x = kLo.x(); x <= kHi.x(); ++x)
        for (int y = kLo.y(); y <= kHi.y(); ++y)
            for (int z = kLo.z(); z <= kHi.z(); ++z) {
                const openvdb::Coord c(x, y, z);
                w.setValueOn(c, acc.getValue(c));
            }
    return out;
}

VoxelBounds domainBounds()
{
    return VoxelBounds{{kLo.x(), kLo.y(), kLo.z()}, {kHi.x(), kHi.y(), kHi.z()}};
}

// The smallest stride whose lattice has at most kCapLatticePoints points,
// by trying each.
int bruteStride(const std::array<long long, 3>& d)
{
    for (long long s = 1;; ++s) {
        long long n = 1;
        for (long long x : d) n *= (x + s - 1) / s;
        if (n <= (long long)kCapLatticePoints) return int(s);
    }
}

// -0 before +0: the order mergeCapValues promises, written out here.
bool before(float a, float b)
{
    return a < b || (a == b && std::signbit(a) && !std::signbit(b));
}

// Every lattice point's getValue above lo, sorted.
std::vector<float> bruteAbove(const openvdb::FloatGrid& g, const VoxelBounds& box, int s, float lo)
{
    std::vector<float> out;
    auto acc = g.getConstAccessor();
    const auto first = [&](int a) {
        int v = domainBounds().lo[std::size_t(a)];
        while (v < box.lo[std::size_t(a)]) v += s;
        return v;
    };
    for (int x = first(0); x <= std::min(box.hi[0], kHi.x()); x += s)
        for (int y = first(1); y <= std::min(box.hi[1], kHi.y()); y += s)
            for (int z = first(2); z <= std::min(box.hi[2], kHi.z()); z += s) {
                const float v = acc.getValue(openvdb::Coord(x, y, z));
                if (v > lo) out.push_back(v);
            }
    std::sort(out.begin(), out.end(), before);
    return out;
}

// A canonical multiset written out value by value.
std::vector<float> expand(const std::vector<WeightedValue>& values)
{
    std::vector<float> out;
    for (const WeightedValue& v : values) out.insert(out.end(), std::size_t(v.weight), v.value);
    return out;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b)
{
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](float x, float y) {
               return std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y);
           });
}

}  // namespace

TEST(DensityCapRange, LatticeStrideFollowsTheDomainsSizeAlone)
{
    for (const std::array<long long, 3> d : std::vector<std::array<long long, 3>>{{1, 1, 1},
                                                                                  {64, 64, 64},
                                                                                  {128, 128, 64},
                                                                                  {128, 128, 65},
                                                                                  {131, 117, 75},
                                                                                  {256, 256, 113},
                                                                                  {1000, 2, 2},
                                                                                  {4096, 4096, 4096},
                                                                                  {1, 1, 2000000000},
                                                                                  {3, 1 << 20, 1}}) {
        const VoxelBounds box{{-5, 3, 7}, {int(-5 + d[0] - 1), int(3 + d[1] - 1), int(7 + d[2] - 1)}};
        const CapLattice l = capLattice(box);
        EXPECT_EQ(l.stride, bruteStride(d)) << d[0] << "x" << d[1] << "x" << d[2];
        EXPECT_LE(l.pointsIn(box), kCapLatticePoints);
        // The same dims anywhere: the same stride.
        const VoxelBounds moved{{box.lo[0] + 1001, box.lo[1] - 77, box.lo[2]},
                                {box.hi[0] + 1001, box.hi[1] - 77, box.hi[2]}};
        EXPECT_EQ(capLattice(moved).stride, l.stride);
    }
    EXPECT_EQ(capLattice(VoxelBounds{{0, 0, 0}, {255, 255, 112}}).stride, 2);  // CThead
    EXPECT_EQ(capLattice(VoxelBounds{{0, 0, 0}, {127, 127, 63}}).stride, 1);   // 2^20 voxels: all
}

TEST(DensityCapRange, LatticePointsInABoxAreCountedInClosedForm)
{
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> coord(-60, 60);
    for (int stride : {1, 2, 3, 7}) {
        const CapLattice l{VoxelBounds{{-13, 4, -29}, {30, 41, 17}}, stride};
        for (int trial = 0; trial < 300; ++trial) {
            VoxelBounds b;
            for (std::size_t a = 0; a < 3; ++a) {
                b.lo[a] = coord(rng);
                b.hi[a] = b.lo[a] + coord(rng) / 2;  // empty a quarter of the time
            }
            std::uint64_t n = 0;
            for (int x = l.domain.lo[0]; x <= l.domain.hi[0]; x += stride)
                for (int y = l.domain.lo[1]; y <= l.domain.hi[1]; y += stride)
                    for (int z = l.domain.lo[2]; z <= l.domain.hi[2]; z += stride)
                        n += b.lo[0] <= x && x <= b.hi[0] && b.lo[1] <= y && y <= b.hi[1] && b.lo[2] <= z &&
                             z <= b.hi[2];
            EXPECT_EQ(l.pointsIn(b), n) << "stride " << stride << " trial " << trial;
        }
    }
}

TEST(DensityCapRange, MatchesABruteForceCountOfEveryLatticePoint)
{
    // Background above lo (the points no node covers count) and below it.
    for (const auto& [bg, lo] : std::vector<std::pair<float, float>>{{5.f, 2.f}, {-50.f, 2.f}, {5.f, -1.f}}) {
        const auto grid = mixedTree(bg);
        const RenderVolume vol(grid, {lo});
        ASSERT_EQ(vol.density().evalActiveVoxelBoundingBox(), openvdb::CoordBBox(kLo, kHi));
        const int s = capLattice(domainBounds()).stride;
        ASSERT_EQ(s, 2);
        const std::vector<float> want = bruteAbove(*grid, domainBounds(), s, lo);
        ASSERT_GT(want.size(), 1000u);
        const std::vector<WeightedValue> got = densityCapValues(vol, domainBounds());
        EXPECT_TRUE(sameBits(expand(got), want)) << "bg " << bg << " lo " << lo;
        for (std::size_t i = 1; i < got.size(); ++i)
            EXPECT_TRUE(before(got[i - 1].value, got[i].value)) << "not canonical at " << i;
        const float hi = std::max(lo + 1, want[want.size() * 99 / 100]);
        EXPECT_EQ(vol.densityCapRange(), (ValueRange{lo, hi})) << "bg " << bg << " lo " << lo;
    }
    // -0 and +0 are two values (with lo = -1 both are above it).
    const auto got = densityCapValues(RenderVolume(mixedTree(5.f), {-1.f}), domainBounds());
    const auto zero = [&](bool negative) {
        return std::count_if(got.begin(), got.end(), [&](const WeightedValue& v) {
            return v.value == 0 && std::signbit(v.value) == negative;
        });
    };
    EXPECT_EQ(zero(true), 1);
    EXPECT_EQ(zero(false), 1);
}

TEST(DensityCapRange, TheSameValuesHeldAnotherWayGiveTheSameRange)
{
    const float lo = 2.f;
    const auto mixed = mixedTree(5.f);
    const auto dense = voxelByVoxel(*mixed);
    auto pruned = dense->deepCopy();
    openvdb::tools::prune(pruned->tree());
    auto voxelized = mixed->deepCopy();
    voxelized->tree().voxelizeActiveTiles();
    ASSERT_GT(mixed->tree().activeTileCount(), 0u);
    ASSERT_EQ(dense->tree().activeTileCount(), 0u);
    ASSERT_GT(pruned->tree().activeTileCount(), 0u);
    ASSERT_LT(pruned->tree().leafCount(), dense->tree().leafCount());

    const RenderVolume reference(mixed, {lo});
    const std::vector<WeightedValue> want = densityCapValues(reference, domainBounds());
    for (const auto& [name, grid] : std::vector<std::pair<const char*, openvdb::FloatGrid::Ptr>>{
             {"voxel by voxel", dense}, {"pruned", pruned}, {"tiles voxelized", voxelized}}) {
        const RenderVolume vol(grid, {lo});
        const std::vector<WeightedValue> got = densityCapValues(vol, domainBounds());
        EXPECT_TRUE(sameBits(expand(got), expand(want))) << name;
        EXPECT_EQ(vol.densityCapRange(), reference.densityCapRange()) << name;
    }
    // A dense volume and its grid with constant blocks as tiles (at a lattice
    // stride of 2: 136 x 128 x 72 voxels).
    DenseVolume v;
    v.dims = {136, 128, 72};
    v.values.assign(v.voxelCount(), 100.f);
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(0, 1000);
    for (int z = 0; z < 40; ++z)
        for (int y = 0; y < 128; ++y)
            for (int x = 0; x < 136; ++x) v.values[v.index(x, y, z)] = (x / 8 + y / 8) % 3 ? u(rng) : 700.f;
    const RenderVolume tiles(makeDensityGrid(v), {150.f});
    const RenderVolume leaves(makeDensityGrid(v, ConstantBlocks::Leaves), {150.f});
    ASSERT_GT(tiles.density().tree().activeTileCount(), 0u);
    ASSERT_EQ(leaves.density().tree().activeTileCount(), 0u);
    EXPECT_EQ(capLattice(VoxelBounds{{0, 0, 0}, {135, 127, 71}}).stride, 2);
    EXPECT_EQ(tiles.densityCapRange(), leaves.densityCapRange());
    std::vector<float> above;
    for (int z = 0; z < 72; z += 2)
        for (int y = 0; y < 128; y += 2)
            for (int x = 0; x < 136; x += 2)
                if (v.values[v.index(x, y, z)] > 150.f) above.push_back(v.values[v.index(x, y, z)]);
    std::sort(above.begin(), above.end());
    EXPECT_EQ(tiles.densityCapRange().hi, above[above.size() * 99 / 100]);
}

TEST(DensityCapRange, BoxesThatPartitionTheDomainCountItsMultiset)
{
    const float lo = 2.f;
    const auto grid = mixedTree(5.f);
    const RenderVolume vol(grid, {lo});
    const std::vector<WeightedValue> whole = densityCapValues(vol, domainBounds());
    // Cuts at odd offsets, through leaves, the 8^3 tiles and the 128^3 one;
    // the outer boxes reach past the domain, which clips them.
    const std::array<std::vector<int>, 3> cuts{std::vector<int>{-1000, -11, 17, 21, 61, 1000},
                                               std::vector<int>{-1000, 19, 44, 90, 1000},
                                               std::vector<int>{-1000, 3, 9, 1000}};
    std::vector<WeightedValue> parts;
    int boxes = 0;
    for (std::size_t i = 0; i + 1 < cuts[0].size(); ++i)
        for (std::size_t j = 0; j + 1 < cuts[1].size(); ++j)
            for (std::size_t k = 0; k + 1 < cuts[2].size(); ++k) {
                const VoxelBounds b{{cuts[0][i], cuts[1][j], cuts[2][k]},
                                    {cuts[0][i + 1] - 1, cuts[1][j + 1] - 1, cuts[2][k + 1] - 1}};
                const std::vector<WeightedValue> part = densityCapValues(vol, b);
                EXPECT_TRUE(sameBits(expand(part), bruteAbove(*grid, b, 2, lo)))
                    << "box " << i << "," << j << "," << k;
                parts.insert(parts.end(), part.begin(), part.end());
                ++boxes;
            }
    EXPECT_EQ(boxes, 5 * 4 * 3);
    const std::vector<WeightedValue> merged = mergeCapValues(parts);
    ASSERT_EQ(merged.size(), whole.size());
    for (std::size_t i = 0; i < whole.size(); ++i) {
        EXPECT_EQ(std::bit_cast<std::uint32_t>(merged[i].value),
                  std::bit_cast<std::uint32_t>(whole[i].value));
        EXPECT_EQ(merged[i].weight, whole[i].weight);
    }
    EXPECT_EQ(densityCapRangeOf(merged, lo), vol.densityCapRange());
    // A box outside the domain, or empty, counts nothing.
    EXPECT_TRUE(densityCapValues(vol, VoxelBounds{{200, 0, 0}, {300, 50, 50}}).empty());
    EXPECT_TRUE(densityCapValues(vol, VoxelBounds{}).empty());
}

TEST(DensityCapRange, PercentileOfACanonicalMultiset)
{
    // 101 points, 98 at 3, two at 8, one at 9: the cumulative weight first
    // passes 101 * 99 / 100 = 99 at 8. (One 8 fewer, and it passes at 9.)
    const std::vector<WeightedValue> v = mergeCapValues({{9.f, 1}, {3.f, 50}, {8.f, 2}, {3.f, 48}, {4.f, 0}});
    ASSERT_EQ(v.size(), 3u);
    EXPECT_EQ(densityCapRangeOf(mergeCapValues({{9.f, 1}, {3.f, 98}, {8.f, 1}}), 1.f),
              (ValueRange{1.f, 9.f}));
    EXPECT_EQ(densityCapRangeOf(v, 1.f), (ValueRange{1.f, 8.f}));
    // hi is at least lo + 1; an empty multiset gives lo + 1.
    EXPECT_EQ(densityCapRangeOf(mergeCapValues({{2.5f, 10}}), 2.f), (ValueRange{2.f, 3.f}));
    EXPECT_EQ(densityCapRangeOf({}, 2.f), (ValueRange{2.f, 3.f}));
}

TEST(DensityCapRange, ABrickLeavesItToTheRanks)
{
    const auto grid = mixedTree(5.f);
    const openvdb::CoordBBox domain(kLo, kHi);
    const CubeBox owned{{kLo.x(), kLo.y(), kLo.z()}, {10, 60, 30}};
    const RenderVolume brick(grid, {2.f}, BrickRegion{domain, owned});
    EXPECT_THROW((void)brick.densityCapRange(), Error);
    // Its own voxels it counts as the whole volume does.
    const VoxelBounds mine{{kLo.x(), kLo.y(), kLo.z()}, {10, 60, 30}};
    EXPECT_TRUE(sameBits(expand(densityCapValues(brick, mine)), bruteAbove(*grid, mine, 2, 2.f)));
}

// The cube trilinearCell names holds every voxel trilinear reads: a grid
// equal to the volume on that cube's eight corners alone gives the same float.
TEST(DensityCapRange, TrilinearReadsOnlyTheCellItNames)
{
    initOpenVDB();
    DenseVolume v;
    v.dims = {10, 9, 8};
    v.values.resize(v.voxelCount());
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-10, 10);
    for (float& x : v.values) x = u(rng);
    const auto grid = makeDensityGrid(v);
    const TreeSamples samples(grid);
    std::uniform_real_distribution<double> p(-2, 12);
    std::vector<std::array<double, 3>> points{
        {9, 8, 7}, {0, 0, 0}, {9.5, 3.25, 7}, {NAN, 2, 2}, {4, INFINITY, 3}};
    for (int i = 0; i < 200; ++i) points.push_back({p(rng), p(rng), p(rng)});
    for (const auto& q : points) {
        const std::array<int, 3> c = samples.trilinearCell(q[0], q[1], q[2]);
        for (int a = 0; a < 3; ++a) {
            EXPECT_GE(c[std::size_t(a)], 0);
            EXPECT_LE(c[std::size_t(a)], v.dims[std::size_t(a)] - 2);
        }
        auto only = openvdb::FloatGrid::create(-1000.f);
        only->setTransform(grid->transform().copy());
        for (int b = 0; b < 8; ++b) {
            const openvdb::Coord k(c[0] + (b & 1), c[1] + ((b >> 1) & 1), c[2] + ((b >> 2) & 1));
            only->tree().setValueOn(k, grid->tree().getValue(k));
        }
        const TreeSamples corners(only, grid->evalActiveVoxelBoundingBox());
        EXPECT_EQ(std::bit_cast<std::uint32_t>(corners.trilinear(q[0], q[1], q[2])),
                  std::bit_cast<std::uint32_t>(samples.trilinear(q[0], q[1], q[2])))
            << q[0] << "," << q[1] << "," << q[2];
    }
}
