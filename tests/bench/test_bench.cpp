// The benchmark's own arithmetic and bookkeeping (no timings are asserted):
// the statistics every figure is summarised by, the fitted exponent, the
// table formats, the Table 1 cuts, and the stand-in when a dataset is absent.
#include "bench/datasets.h"
#include "bench/mask_stats.h"
#include "bench/paper_cuts.h"
#include "bench/table.h"
#include "bench/timing.h"
#include "camera/framing.h"
#include "render/cast_image.h"
#include "render/render_volume.h"
#include "support/test_support.h"
#include "util/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace isocut {
namespace {

TEST(Timing, MedianQuartilesAndSpreadOfUnsortedRuns)
{
    const Timing t = Timing::of({5, 1, 4, 2, 3});
    EXPECT_DOUBLE_EQ(t.median, 3);
    EXPECT_DOUBLE_EQ(t.min, 1);
    EXPECT_DOUBLE_EQ(t.max, 5);
    EXPECT_DOUBLE_EQ(t.q1, 2);
    EXPECT_DOUBLE_EQ(t.q3, 4);
    ASSERT_EQ(t.seconds.size(), 5u);
    EXPECT_DOUBLE_EQ(t.seconds[0], 5);  // kept in the order taken
    EXPECT_DOUBLE_EQ(Timing::of({1, 2, 3, 10}).median, 2.5);
}

TEST(Timing, MedianRatioIsPerRound)
{
    // Round 2 is slow for both sides: the per-round ratio stays 2.
    const Timing a = Timing::of({2, 20, 2}), b = Timing::of({1, 10, 1});
    EXPECT_DOUBLE_EQ(medianRatio(a, b), 2.0);
}

TEST(Timing, SideBySideRunsEveryFunctionOnceForWarmupAndRepeatsTimes)
{
    int a = 0, b = 0;
    const auto t = timeSideBySide(4, {[&] { ++a; }, [&] { ++b; }});
    EXPECT_EQ(a, 5);
    EXPECT_EQ(b, 5);
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[0].seconds.size(), 4u);
}

TEST(Timing, FittedExponentRecoversAPowerLaw)
{
    std::vector<double> x, y;
    for (double v : {64.0, 128.0, 256.0, 512.0}) {
        x.push_back(v);
        y.push_back(3.0 * std::pow(v, 1.7));
    }
    EXPECT_NEAR(fittedExponent(x, y), 1.7, 1e-12);
    EXPECT_EQ(fittedExponent({1.0}, {1.0}), 0.0);  // too few points
}

TEST(Table, MarkdownCsvAndJsonCarryTheSameCells)
{
    Table t;
    t.name = "demo";
    t.title = "Demo";
    t.columns = {"what", "ms", "n"};
    t.add({"a, quoted \"x\"", Cell::ms(Timing::of({0.001, 0.003, 0.002})), Cell::integer(7)});
    const std::string md = t.markdown();
    EXPECT_NE(md.find("### Demo"), std::string::npos);
    EXPECT_NE(md.find("| what | ms | n |"), std::string::npos);
    EXPECT_NE(md.find("2 (1–3)"), std::string::npos);
    const std::string csv = t.csv();
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "what,ms,ms_min,ms_max,n");
    EXPECT_NE(csv.find("\"a, quoted \"\"x\"\"\",2,1,3,7"), std::string::npos);
    const nlohmann::json j = t.json();
    EXPECT_DOUBLE_EQ(j["rows"][0]["ms"]["median"].get<double>(), 2.0);
    EXPECT_EQ(j["rows"][0]["ms"]["runs"].size(), 3u);
    EXPECT_DOUBLE_EQ(j["rows"][0]["n"].get<double>(), 7.0);
}

TEST(Table, WriteResultsWritesCsvPerTableAndJsonPerSuite)
{
    const auto dir = testing::scratchDir();
    Table t;
    t.name = "one";
    t.columns = {"x"};
    t.add({Cell::number(1.5)});
    writeResults(dir / "out", "suite", "isocut-bench suite", {t});
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "one.csv"));
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "suite.json"));
}

TEST(Datasets, AbsentFilesGiveALabelledGeneratedStandIn)
{
    const auto dir = testing::scratchDir();  // empty: no CThead here
    const BenchDataset d = paperDataset("CThead", dir);
    EXPECT_FALSE(d.real);
    EXPECT_NE(d.source.find("stand-in"), std::string::npos);
    ASSERT_TRUE(d.volume);
    EXPECT_GT(d.volume->flatBits().count(), 0u);
    EXPECT_THROW(paperDataset("teapot", dir), Error);
}

TEST(Datasets, RealCTheadHasTheReadmeThresholdAndSpacing)
{
    ISOCUT_REQUIRE_SHARED_VOLUMES(dir);
    const BenchDataset d = paperDataset("CThead", dir, true);
    EXPECT_TRUE(d.real);
    ASSERT_EQ(d.thresholds.size(), 2u);
    EXPECT_EQ(d.thresholds[0], 600.f);
    EXPECT_EQ(d.thresholds[1], 1250.f);
    const auto dims = d.volume->samples().dims();
    EXPECT_EQ(dims[0], 256);
    EXPECT_EQ(dims[2], 113);
    EXPECT_DOUBLE_EQ(d.volume->indexToWorld()[2][2], 2.0);  // slices twice as far apart
}

TEST(PaperCuts, RemoveTheNearSideKeepTheFarSide)
{
    const BenchDataset d = generatedDataset("sphere:res=16");
    const auto cuts = paperCuts(d);
    ASSERT_EQ(cuts.size(), 3u);
    const glm::dvec3 c = d.volume->worldBox().centre();
    const glm::dvec3 towardsEye = glm::normalize(d.viewFrom);
    // Near half: a single keep plane whose kept side is away from the eye.
    const CutPlane& p = cuts[0].cuts.planes().at(0);
    EXPECT_EQ(p.mode, CutMode::Keep);
    EXPECT_LT(glm::dot(c + towardsEye - p.point, p.normal), 0.0);
    EXPECT_GT(glm::dot(c - towardsEye - p.point, p.normal), 0.0);
    // Corner: three carve planes; the octant towards the eye is inside all their negative sides.
    ASSERT_EQ(cuts[1].cuts.planes().size(), 3u);
    for (const CutPlane& q : cuts[1].cuts.planes()) {
        EXPECT_EQ(q.mode, CutMode::Carve);
        EXPECT_LT(glm::dot(c + towardsEye - q.point, q.normal), 0.0);
    }
    // Band: the centre is kept by both planes, a point far along up by one only.
    ASSERT_EQ(cuts[2].cuts.planes().size(), 2u);
    const glm::dvec3 far = c + 10.0 * glm::normalize(d.up);
    int keptFar = 0;
    for (const CutPlane& q : cuts[2].cuts.planes()) {
        EXPECT_GE(glm::dot(c - q.point, q.normal), 0.0);
        keptFar += glm::dot(far - q.point, q.normal) >= 0.0;
    }
    EXPECT_EQ(keptFar, 1);
}

TEST(MaskStats, CountsMatchTheVolume)
{
    const BenchDataset d = generatedDataset("sphere:res=32,r=0.3");
    const MaskStats m = maskStats(*d.volume);
    EXPECT_EQ(m.cubes, 31u * 31u * 31u);
    EXPECT_EQ(m.transverse, d.volume->flatBits().count());
    EXPECT_EQ(m.blocks, 4u * 4u * 4u);
    EXPECT_GT(m.leaves, 0u);
    EXPECT_LE(m.leaves, m.blocks);
    // The sphere of radius 0.3 in [-1,1]^3 fills well under half the box's edge.
    EXPECT_LT(m.boxFraction(), 0.1);
    EXPECT_GT(m.boxOccupancy(), m.leafOccupancy());
}

// The `auto` rule (render/auto_traversal.cpp) decides from counts, not
// timings. Camera rays start at their depth bounds, so for images the flat
// DDA's cheap steps win (the traversal suite measured flat faster on every
// dataset and sweep volume's first hits); a cast of every hit crosses a
// hollow sphere's empty interior, which the hierarchical DDA skips by nodes
// (sphere r = 0.9 at 256³, 512² buffer: 49–79 ms against flat's 59–95 ms).
TEST(AutoTraversal, ImagesGoFlatEveryHitCastsSkipAHollowInterior)
{
    const BenchDataset hollow = generatedDataset("sphere:res=256,r=0.9");
    EXPECT_EQ(resolveTraversal(*hollow.volume, TraversalKind::Auto), TraversalKind::Flat);
    EXPECT_EQ(resolveTraversal(*hollow.volume, TraversalKind::Auto, RayHits::First), TraversalKind::Flat);
    EXPECT_EQ(resolveTraversal(*hollow.volume, TraversalKind::Auto, RayHits::All),
              TraversalKind::Hierarchical);
    const BenchDataset dense = generatedDataset("noise:seed=3,octaves=1,freq=16,res=64");
    EXPECT_EQ(resolveTraversal(*dense.volume, TraversalKind::Auto, RayHits::First), TraversalKind::Flat);
    EXPECT_EQ(resolveTraversal(*dense.volume, TraversalKind::Auto, RayHits::All), TraversalKind::Flat);
    EXPECT_EQ(resolveTraversal(*dense.volume, TraversalKind::Hierarchical, RayHits::All),
              TraversalKind::Hierarchical);
    EXPECT_EQ(resolveTraversal(*hollow.volume, TraversalKind::Flat, RayHits::All), TraversalKind::Flat);
}

}  // namespace
}  // namespace isocut
