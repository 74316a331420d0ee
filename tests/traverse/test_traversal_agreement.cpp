// The flat DDA over CubeBits and the hierarchical DDA over the MaskGrid must
// report the same transverse cubes in the same order with bitwise identical
// tIn/tOut, for every ray: random cube sets of many densities (empty to nearly
// full, with leaves, tiles at every level), leaf-unaligned boxes at negative
// and 1e6 offsets, random rays and structured hard rays.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>

#include <openvdb/openvdb.h>

#include "traverse/flat_dda.h"
#include "traverse/hierarchical_dda.h"
#include "traverse_testing.h"

namespace isocut {
namespace {

using namespace traverse_testing;

openvdb::MaskGrid::Ptr toMaskGrid(const CubeSet& set, bool prune)
{
    openvdb::MaskGrid::Ptr grid = openvdb::MaskGrid::create();
    auto acc = grid->getAccessor();
    for (const Cube& c : set.cubes) acc.setValueOn(openvdb::Coord(c[0], c[1], c[2]));
    if (prune) grid->tree().prune();
    return grid;
}

// Compares both traversals on one ray; returns a message on disagreement.
std::string disagreement(const FlatDda& flat, HierarchicalDda& hier, const RayCase& rc,
                         TraversalCounters* flatSum = nullptr, TraversalCounters* hierSum = nullptr)
{
    std::vector<CubeSpan> a, b;
    const TraversalCounters na = flat.traverse(rc.ray, Recorder{&a}, rc.tMin, rc.tMax);
    const TraversalCounters nb = hier.traverse(rc.ray, Recorder{&b}, rc.tMin, rc.tMax);
    if (flatSum) *flatSum += na;
    if (hierSum) *hierSum += nb;
    std::string problems;
    if (const std::string p = sequenceProblems(rc, a, na); !p.empty()) problems += "flat: " + p + "\n";
    if (const std::string p = sequenceProblems(rc, b, nb); !p.empty())
        problems += "hierarchical: " + p + "\n";
    if (a.size() != b.size())
        problems += "flat visits " + std::to_string(a.size()) + " cubes, hierarchical " +
                    std::to_string(b.size()) + "\n";
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
        if (a[i].cube != b[i].cube ||
            std::bit_cast<std::uint64_t>(a[i].tIn) != std::bit_cast<std::uint64_t>(b[i].tIn) ||
            std::bit_cast<std::uint64_t>(a[i].tOut) != std::bit_cast<std::uint64_t>(b[i].tOut)) {
            problems += "first difference at visit " + std::to_string(i) + ": flat " + describe(a[i]) +
                        ", hierarchical " + describe(b[i]) + "\n";
            break;
        }
    }
    if (problems.empty()) return problems;
    return describe(rc) + "\n" + problems;
}

struct Scenario {
    CubeSet set;
    int randomRays;
};

std::vector<Scenario> scenarios()
{
    std::mt19937_64 rng(20261207);
    std::vector<Scenario> s;
    s.push_back({CubeSet{"empty", CubeBox{{-20, -20, -20}, {43, 43, 43}}, {}, {}}, 3000});
    s.push_back({sparseSet(rng, "sparse 256^3", CubeBox{{0, 0, 0}, {255, 255, 255}}, 6000), 15000});
    s.push_back({sparseSet(rng, "very sparse 256^3", CubeBox{{-128, -77, -255}, {127, 178, 0}}, 40), 8000});
    s.push_back(
        {blockDensitySet(rng, "block densities, unaligned", CubeBox{{-61, -37, 5}, {66, 90, 132}}), 15000});
    s.push_back({bernoulliSet(rng, "30% random", CubeBox{{-13, 7, -29}, {34, 54, 18}}, 0.3), 12000});
    s.push_back({bernoulliSet(rng, "99.5% random", CubeBox{{-30, -5, -50}, {9, 27, -1}}, 0.995), 10000});
    s.push_back({bernoulliSet(rng, "5% at 1e6",
                              CubeBox{{1000000, -1000040, 999990}, {1000063, -1000001, 1000050}}, 0.05),
                 10000});
    s.push_back({bernoulliSet(rng, "long thin 4096", CubeBox{{-2048, 0, -1}, {2047, 2, 1}}, 0.5), 6000});
    {
        // A 128^3-aligned solid block (one tile of a 4096^3 node after pruning),
        // a solid leaf-sized block (a tile of a 128^3 node) and random cubes.
        CubeSet t = sparseSet(rng, "solid blocks + sparse", CubeBox{{-20, -3, -9}, {147, 140, 130}}, 3000);
        addSolid(t, CubeBox{{0, 0, 0}, {127, 127, 127}});
        addSolid(t, CubeBox{{128, 8, 16}, {135, 15, 23}});
        addSolid(t, CubeBox{{-16, -3, 0}, {-9, 4, 7}});  // partly outside the 8-alignment, stays leaves
        s.push_back({std::move(t), 10000});
    }
    return s;
}

class Agreement : public ::testing::TestWithParam<bool> {};  // param: prune the MaskGrid (tiles)

TEST_P(Agreement, RandomAndStructuredRays)
{
    const bool prune = GetParam();
    std::mt19937_64 rng(prune ? 7 : 11);
    std::uint64_t rays = 0;
    for (const Scenario& sc : scenarios()) {
        SCOPED_TRACE(sc.set.name);
        const CubeBits bits = toCubeBits(sc.set);
        ASSERT_EQ(bits.count(), sc.set.cubes.size());
        const openvdb::MaskGrid::Ptr grid = toMaskGrid(sc.set, prune);
        ASSERT_EQ(grid->activeVoxelCount(), sc.set.cubes.size());
        const FlatDda flat(bits);
        HierarchicalDda hier(*grid, sc.set.box);
        int failures = 0;
        TraversalCounters nf, nh;
        // Random rays, half of them aimed around the transverse cubes' box
        // (what the hierarchical traversal clips to) rather than the CubeBits box.
        const int count = prune ? sc.randomRays / 2 : sc.randomRays;
        for (int i = 0; i < count && failures < 5; ++i) {
            const CubeBox aim = (i % 2 && !hier.box().empty()) ? hier.box() : sc.set.box;
            const RayCase rc = randomRay(rng, aim);
            const std::string d = disagreement(flat, hier, rc, &nf, &nh);
            if (!d.empty()) ++failures;
            EXPECT_TRUE(d.empty()) << d;
            ++rays;
        }
        for (const RayCase& rc : structuredRays(sc.set.box)) {
            if (failures >= 5) break;
            const std::string d = disagreement(flat, hier, rc, &nf, &nh);
            if (!d.empty()) ++failures;
            EXPECT_TRUE(d.empty()) << d;
            ++rays;
        }
        EXPECT_EQ(nf.cubesVisited, nh.cubesVisited);
        EXPECT_EQ(nf.overruns + nh.overruns, 0u);
        EXPECT_EQ(nf.nodesSkipped, 0u);
        if (sc.set.cubes.empty()) {
            EXPECT_EQ(nh.cubesStepped + nh.nodesSkipped, 0u) << "an empty grid must cost one clip per ray";
        }
        if (sc.set.name.find("sparse 256^3") != std::string::npos) {
            EXPECT_GT(nh.nodesSkipped, 0u);
            EXPECT_LT(nh.cubesStepped * 4, nf.cubesStepped) << "hierarchical should step far fewer cubes";
        }
    }
    RecordProperty("rays", std::to_string(rays));
    EXPECT_GE(rays, prune ? 50000u : 100000u);
}

INSTANTIATE_TEST_SUITE_P(Traverse, Agreement, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "PrunedTiles" : "Leaves"; });

// Both stop at the same cube when the visitor says stop (first-hit rendering).
TEST(Traverse, EarlyStopAgrees)
{
    std::mt19937_64 rng(3);
    const CubeSet set = bernoulliSet(rng, "20%", CubeBox{{-9, -9, -9}, {40, 40, 40}}, 0.2);
    const CubeBits bits = toCubeBits(set);
    const auto grid = toMaskGrid(set, false);
    const FlatDda flat(bits);
    HierarchicalDda hier(*grid, set.box);
    int stopped = 0;
    for (int i = 0; i < 3000; ++i) {
        const RayCase rc = randomRay(rng, set.box);
        std::vector<CubeSpan> all;
        flat.traverse(rc.ray, Recorder{&all}, rc.tMin, rc.tMax);
        const std::size_t k = all.size() / 2 + 1;
        std::vector<CubeSpan> a, b;
        const auto firstK = [k](std::vector<CubeSpan>& out) {
            return [k, &out](CubeSpan s) {
                out.push_back(s);
                return out.size() < k;
            };
        };
        const TraversalCounters na = flat.traverse(rc.ray, firstK(a), rc.tMin, rc.tMax);
        const TraversalCounters nb = hier.traverse(rc.ray, firstK(b), rc.tMin, rc.tMax);
        ASSERT_EQ(a.size(), std::min(k, all.size())) << describe(rc);
        ASSERT_EQ(b.size(), a.size()) << describe(rc);
        ASSERT_EQ(na.cubesVisited, a.size());
        ASSERT_EQ(nb.cubesVisited, b.size());
        if (!a.empty()) {
            EXPECT_EQ(a.back().cube, b.back().cube) << describe(rc);
            EXPECT_EQ(std::bit_cast<std::uint64_t>(a.back().tIn), std::bit_cast<std::uint64_t>(b.back().tIn));
        }
        if (a.size() < all.size()) ++stopped;
    }
    EXPECT_GT(stopped, 100);
}

// Flat bits over only the transverse cubes' box (what a volume and a brick
// build, render_volume.h: flatBox), walked in the whole domain, report the
// spans the domain's bits report, bit for bit: rays clip to the smaller box,
// and the domain still closes its upper faces (rays lying in them included:
// the structured rays).
TEST(Traverse, BitsOverTheActiveBoxMatchTheWholeDomain)
{
    std::mt19937_64 rng(23);
    std::uniform_int_distribution<int> margin(0, 13);
    std::uint64_t compared = 0;
    for (const Scenario& sc : scenarios()) {
        SCOPED_TRACE(sc.set.name);
        // The scenario's cubes inside a larger domain, by a different margin
        // on each side (none on some, so the active box touches the domain's
        // faces there too).
        CubeSet domain = sc.set;
        for (int a = 0; a < 3; ++a) {
            domain.box.lo[a] -= margin(rng);
            domain.box.hi[a] += margin(rng);
        }
        const auto grid = toMaskGrid(sc.set, false);
        HierarchicalDda hier(*grid, domain.box);  // for its active box
        CubeSet tight = sc.set;
        tight.box = hier.box();
        const CubeBits whole = toCubeBits(domain), part = toCubeBits(tight);
        ASSERT_EQ(part.count(), sc.set.cubes.size());
        const FlatDda reference(whole), flat(part, domain.box);
        EXPECT_EQ(flat.domain().hi, domain.box.hi);
        std::vector<RayCase> rays = structuredRays(domain.box);
        if (!tight.box.empty()) {
            const std::vector<RayCase> near = structuredRays(tight.box);
            rays.insert(rays.end(), near.begin(), near.end());
        }
        for (int i = 0; i < 2000; ++i)
            rays.push_back(randomRay(rng, i % 2 && !tight.box.empty() ? tight.box : domain.box));
        int failures = 0;
        for (const RayCase& rc : rays) {
            std::vector<CubeSpan> a, b;
            const TraversalCounters na = reference.traverse(rc.ray, Recorder{&a}, rc.tMin, rc.tMax);
            const TraversalCounters nb = flat.traverse(rc.ray, Recorder{&b}, rc.tMin, rc.tMax);
            EXPECT_EQ(na.overruns + nb.overruns, 0u) << describe(rc);
            bool same = a.size() == b.size();
            for (std::size_t i = 0; same && i < a.size(); ++i)
                same = a[i].cube == b[i].cube &&
                       std::bit_cast<std::uint64_t>(a[i].tIn) == std::bit_cast<std::uint64_t>(b[i].tIn) &&
                       std::bit_cast<std::uint64_t>(a[i].tOut) == std::bit_cast<std::uint64_t>(b[i].tOut);
            EXPECT_TRUE(same) << describe(rc) << "\nwhole domain: " << a.size()
                              << " cubes, active box: " << b.size();
            if (!same && ++failures >= 5) break;
            ++compared;
        }
    }
    EXPECT_GT(compared, 20000u);
}

// A mask may hold cubes outside the domain it is walked in (one read from a
// converted file need not have been classified there): neither traversal
// reports them, the hierarchical one's box lies in the domain, and both agree
// with flat bits of the domain alone.
TEST(Traverse, CubesOutsideTheDomainAreNotReported)
{
    std::mt19937_64 rng(29);
    const CubeBox domain{{-10, 0, 5}, {21, 30, 40}};
    const CubeSet inside = bernoulliSet(rng, "inside", domain, 0.1);
    CubeSet all = inside;
    all.box = CubeBox{{-30, -9, 0}, {40, 45, 52}};
    for (const Cube& c : bernoulliSet(rng, "around", all.box, 0.05).cubes)
        if (!domain.contains(c) && std::find(all.cubes.begin(), all.cubes.end(), c) == all.cubes.end())
            all.cubes.push_back(c);
    ASSERT_GT(all.cubes.size(), inside.cubes.size());
    const auto grid = toMaskGrid(all, false);
    HierarchicalDda hier(*grid, domain);
    for (int a = 0; a < 3; ++a) {
        EXPECT_GE(hier.box().lo[std::size_t(a)], domain.lo[std::size_t(a)]);
        EXPECT_LE(hier.box().hi[std::size_t(a)], domain.hi[std::size_t(a)]);
    }
    const CubeBits bits = toCubeBits(inside);
    const FlatDda flat(bits);
    int failures = 0;
    std::vector<RayCase> rays = structuredRays(all.box);
    for (int i = 0; i < 4000; ++i) rays.push_back(randomRay(rng, i % 2 ? domain : all.box));
    for (const RayCase& rc : rays) {
        const std::string d = disagreement(flat, hier, rc);
        EXPECT_TRUE(d.empty()) << d;
        if (!d.empty() && ++failures >= 5) break;
    }
}

// A root-level active tile (4096^3, every cube transverse) has no CubeBits
// equivalent; rays confined by [tMin, tMax) to a region inside it must give
// what the flat DDA gives over that region filled solid.
TEST(Traverse, RootTileMatchesSolidRegion)
{
    openvdb::MaskGrid grid;
    grid.tree().addTile(3, openvdb::Coord(-4096, 0, 0), true, true);
    ASSERT_EQ(grid.tree().getValueDepth(openvdb::Coord(-100, 5, 5)), 0);
    const CubeBox region{{-70, 10, 20}, {-7, 73, 83}};
    CubeSet solid{"solid", region, {}, {}};
    addSolid(solid, region);
    const CubeBits bits = toCubeBits(solid);
    const FlatDda flat(bits);
    HierarchicalDda hier(grid, region);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 2000; ++i) {
        // A segment between two points inside the region.
        RayCase rc;
        openvdb::math::Vec3d p, q;
        for (int a = 0; a < 3; ++a) {
            p[a] = region.lo[a] + 0.5 + u(rng) * (region.hi[a] - region.lo[a]);
            q[a] = region.lo[a] + 0.5 + u(rng) * (region.hi[a] - region.lo[a]);
            if (i % 7 == a) q[a] = p[a] = std::floor(p[a]);
        }
        rc.ray = IndexRay{p - (q - p), q - p};
        rc.tMin = 1.0;
        rc.tMax = 2.0;
        const std::string d = disagreement(flat, hier, rc);
        ASSERT_TRUE(d.empty()) << d;
    }
}

// Empty grid and a grid with one cube: no infinite loops for semi-infinite rays
// (OpenVDB's VolumeHDDA #1710), sensible counters.
TEST(Traverse, EmptyAndSingleCubeGrids)
{
    openvdb::MaskGrid empty;
    HierarchicalDda h0(empty, CubeBox{});
    EXPECT_TRUE(h0.box().empty());
    std::vector<CubeSpan> spans;
    const TraversalCounters n0 = h0.traverse(IndexRay{{0.5, 0.5, -1e9}, {0.0, 0.0, 1.0}}, Recorder{&spans});
    EXPECT_TRUE(spans.empty());
    EXPECT_EQ(n0.cubesStepped + n0.nodesSkipped, 0u);

    openvdb::MaskGrid one;
    one.tree().setValueOn(openvdb::Coord(10, -3, 7));
    HierarchicalDda h1(one, CubeBox{{-100, -100, -100}, {100, 100, 100}});
    HierarchicalDda copy = h1;  // one per thread
    const IndexRay ray{{-1e6, -2.5, 7.5}, {1.0, 0.0, 0.0}};
    const TraversalCounters n1 = copy.traverse(ray, Recorder{&spans});
    ASSERT_EQ(spans.size(), 1u);
    EXPECT_EQ(spans[0].cube, (Cube{10, -3, 7}));
    EXPECT_EQ(spans[0].tIn, 1e6 + 10.0);
    EXPECT_EQ(spans[0].tOut, 1e6 + 11.0);
    EXPECT_EQ(n1.cubesVisited, 1u);
    const TraversalCounters sum = n1 + n1;
    EXPECT_EQ(sum.cubesVisited, 2u);
    EXPECT_EQ(sum.cubesStepped, 2 * n1.cubesStepped);
}

}  // namespace
}  // namespace isocut

namespace isocut {
namespace {

using namespace traverse_testing;

// Empty space inside a 128³ node is crossed in aligned blocks of up to 32³
// cubes, not one 8³ tile at a time: between leaves at x = 0..7 and
// x = 120..127 a ray along x skips [8, 16) as a tile (the 16³ block holds the
// first leaf), [16, 32) as a 16³ block, [32, 64) and [64, 96) as 32³ blocks,
// then [96, 112) and [112, 120): six skips where tiles alone take fourteen.
// The spans are the flat DDA's either way.
TEST(Traverse, EmptyBlocksOfANodeAreSkippedWhole)
{
    openvdb::MaskGrid grid;
    grid.tree().setValueOn(openvdb::Coord(3, 4, 4));
    grid.tree().setValueOn(openvdb::Coord(121, 4, 4));
    CubeSet set{"two leaves", CubeBox{{0, 0, 0}, {127, 7, 7}}, {{3, 4, 4}, {121, 4, 4}}, {}};
    HierarchicalDda hier(grid, set.box);
    const CubeBits bits = toCubeBits(set);
    const FlatDda flat(bits);
    const IndexRay ray{{-0.5, 4.5, 4.5}, {1.0, 0.0, 0.0}};
    const std::string d = disagreement(flat, hier, RayCase{ray});
    EXPECT_TRUE(d.empty()) << d;
    std::vector<CubeSpan> hs;
    const TraversalCounters n = hier.traverse(ray, Recorder{&hs});
    ASSERT_EQ(hs.size(), 2u);
    EXPECT_EQ(n.nodesSkipped, 6u);
    // Clipped to the active box, x in [3, 122): cubes 3..7 and 120..121.
    EXPECT_EQ(n.cubesStepped, 7u);
}

}  // namespace
}  // namespace isocut
