// The replay helper, and regression cases found by the properties or the
// fuzzers, each replayed from the text a failure printed.
#include "hard_fields.h"
#include "ray_properties.h"
#include "replay.h"

#include "util/error.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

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

}  // namespace
}  // namespace isocut::robustness
