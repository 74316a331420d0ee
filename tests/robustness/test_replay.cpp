// The replay helper, and regression cases found by the properties or the
// fuzzers, each replayed from the text a failure printed.
#include "hard_fields.h"
#include "ray_properties.h"
#include "replay.h"

#include "util/error.h"

#include "support/test_support.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace isocut::robustness {
namespace {

TEST(Replay, TextRoundTripsBitExactly)
{
    HardField f = randomSmallField(5, 4);
    f.volume.values[3] = 0x1p-149f;  // a denormal
    f.volume.values[7] = -0.0f;
    const HardRay r{
        IndexRay{{-0.0, 1e-310, 1e6 + 0.1}, {0x1.fffffffffffffp-1, -4.9406564584124654e-324, 1e-30}},
        -INFINITY, 0.1, RayKind::TinyComponents};
    const ReplayCase c = parseReplay(replayText(f, r));
    EXPECT_EQ(c.field.name, f.name);
    EXPECT_EQ(c.field.volume.dims, f.volume.dims);
    EXPECT_EQ(c.field.thresholds, f.thresholds);
    ASSERT_EQ(c.field.volume.values.size(), f.volume.values.size());
    EXPECT_EQ(std::memcmp(c.field.volume.values.data(), f.volume.values.data(), f.volume.values.size() * 4),
              0);
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(c.ray.ray.origin[a]),
                  std::bit_cast<std::uint64_t>(r.ray.origin[a]))
            << a;
        EXPECT_EQ(std::bit_cast<std::uint64_t>(c.ray.ray.dir[a]), std::bit_cast<std::uint64_t>(r.ray.dir[a]))
            << a;
    }
    EXPECT_EQ(c.ray.tMin, r.tMin);
    EXPECT_EQ(c.ray.tMax, r.tMax);
    EXPECT_EQ(c.ray.kind, r.kind);
    // And the replayed case runs every property.
    EXPECT_EQ(checkReplay(replayText(f, r)), "");
}

TEST(Replay, RejectsTextItDidNotWrite)
{
    EXPECT_THROW(parseReplay(""), Error);
    EXPECT_THROW(parseReplay("isocut-replay 1\nfield x dims 2 2"), Error);
    const HardField f = randomSmallField(1, 3);
    std::string text = replayText(f, HardRay{});
    EXPECT_THROW(parseReplay(text.substr(0, text.size() - 10)), Error);  // truncated values
    text.replace(text.find("dims"), 4, "dimz");
    EXPECT_THROW(parseReplay(text), Error);
}

// Every file in tests/robustness/regressions/ is a replay text a property
// failure printed (replay.h): each must now pass every property. To add one,
// save the text from the failure output as regressions/<what-it-is>.replay.
TEST(Regression, EveryReplayFilePasses)
{
    const auto dir = isocut::testing::sourceDir() / "tests" / "robustness" / "regressions";
    ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() != ".replay") continue;
        std::ifstream in(e.path());
        std::stringstream text;
        text << in.rdbuf();
        EXPECT_EQ(checkReplay(text.str()), "") << e.path().filename();
        ++n;
    }
    EXPECT_GE(n, 3);
}

// Rays 1e6 cubes away: o + t d rounds by ~1e-10 of a cube, more than the
// old fixed 1e-12 snap onto faces, so the two cubes sharing a face read its
// value (exactly T on this field) on different sides: a lone Enter. The field
// is hardFields()'s corners-at-T (printed by name: it is regenerated here).
TEST(Regression, FarOriginRaysReadSharedFacesAlike)
{
    const HardRay rays[] = {
        {IndexRay{{0x1.f1893ceb1b627p+18, 0x1.18c3653ed1866p+2, 0x1.a4298b7d00f51p+19},
                  {-0x1.df229d335bb68p-2, -0x0p+0, -0x1.94a05c025bcabp-1}},
         0.0, INFINITY, RayKind::FarOrigin},
        {IndexRay{{-0x1.621e365c01e5cp+9, 0x1.e8488d875233p+19, 0x1.b0eda2a11c6e6p-5},
                  {0x1.baa145cb92p-13, -0x1.2e60271f97a28p-2, -0x0p+0}},
         0.0, INFINITY, RayKind::FarOrigin},
    };
    for (const HardField& f : hardFields(20240607)) {
        if (f.name != "corners-at-T") continue;
        RayChecker checker(f);
        for (const HardRay& r : rays) EXPECT_EQ(checker.check(r), "");
        EXPECT_GT(checker.stats().hits[0], 0u);
        return;
    }
    FAIL() << "no corners-at-T field";
}

}  // namespace
}  // namespace isocut::robustness
