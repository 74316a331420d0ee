#include "support/constant_regions.h"
#include "volume/density_grid.h"
#include "volume/value_stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

namespace isocut {
namespace {

using openvdb::Coord;
using openvdb::CoordBBox;

// The definition: every voxel of the active box, read one by one, counted
// when active; the bins by the header's rule (equal width over [min, max],
// the maximum in the last bin).
ValueStats bruteForce(const openvdb::FloatGrid& g, int binCount)
{
    ValueStats s;
    const CoordBBox box = g.evalActiveVoxelBoundingBox();
    auto acc = g.getConstAccessor();
    std::vector<float> values;
    for (auto it = box.begin(); it; ++it)
        if (acc.isValueOn(*it)) values.push_back(acc.getValue(*it));
    s.bins.assign(std::size_t(binCount), 0);
    if (values.empty()) return s;
    s.min = *std::min_element(values.begin(), values.end());
    s.max = *std::max_element(values.begin(), values.end());
    s.count = values.size();
    double sum = 0;
    const double width = double(s.max) - double(s.min);
    for (float v : values) {
        sum += v;
        int b = width > 0 ? int((double(v) - s.min) / width * binCount) : 0;
        s.bins[std::size_t(std::clamp(b, 0, binCount - 1))] += 1;
    }
    s.mean = sum / double(values.size());
    return s;
}

void expectSame(const ValueStats& got, const ValueStats& want)
{
    EXPECT_EQ(got.count, want.count);
    EXPECT_EQ(got.min, want.min);
    EXPECT_EQ(got.max, want.max);
    EXPECT_NEAR(got.mean, want.mean, 1e-9 * std::max(1.0, std::abs(want.mean)));
    EXPECT_EQ(got.bins, want.bins);
}

}  // namespace

// Tiles of every size below the root's, active and inactive, beside leaves
// with inactive voxels of other values, at negative coordinates too.
TEST(ValueStats, TilesCountForTheirVoxelsAsABruteForceCountSays)
{
    initOpenVDB();
    auto g = openvdb::FloatGrid::create(-5.f);
    auto& t = g->tree();
    t.addTile(2, Coord(-128, 0, 0), 3.f, true);    // 128^3
    t.addTile(2, Coord(0, -128, 0), 99.f, false);  // inactive: not counted
    t.addTile(1, Coord(0, 0, 0), 10.f, true);      // 8^3
    t.addTile(1, Coord(8, 0, 0), 10.f, true);
    t.addTile(1, Coord(-16, -8, -8), -2.5f, true);
    t.addTile(1, Coord(16, 0, 0), 1e6f, false);  // inactive
    for (int i = 0; i < 40; ++i) t.setValueOn(Coord(30 + i, 3, -4 - i), float(i) * 0.75f);
    t.setValueOff(Coord(31, 3, -5), 5e5f);  // inactive voxel inside a leaf
    t.setValueOn(Coord(-200, 7, 9), 250.f);
    ASSERT_GT(t.leafCount(), 0u);
    for (int bins : {1, 16, 64}) expectSame(valueStats(*g, bins), bruteForce(*g, bins));
}

TEST(ValueStats, APrunedGridHasTheStatisticsOfItsVolume)
{
    const DenseVolume v = isocut::testing::constantRegionsVolume();
    const auto pruned = makeDensityGrid(v);
    const auto leaves = makeDensityGrid(v, ConstantBlocks::Leaves);
    ASSERT_LT(pruned->tree().leafCount(), leaves->tree().leafCount());
    const ValueStats want = bruteForce(*leaves, 64);
    expectSame(valueStats(*pruned, 64), want);
    expectSame(valueStats(*leaves, 64), want);
    EXPECT_EQ(want.count, v.voxelCount());
}

TEST(ValueStats, AnEmptyGridHasNoValues)
{
    initOpenVDB();
    const auto g = openvdb::FloatGrid::create(1.f);
    const ValueStats s = valueStats(*g, 8);
    EXPECT_EQ(s.count, 0u);
    EXPECT_EQ(s.bins, std::vector<std::uint64_t>(8, 0));
}

}  // namespace isocut
