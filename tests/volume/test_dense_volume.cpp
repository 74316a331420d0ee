#include "volume/dense_volume.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace isocut {
namespace {

// The definitions, one voxel after the other in order: the extremes of the
// finite values as std::min and std::max keep them (the earlier of equals),
// and the count and first index of the others.
MinMax scanRange(const std::vector<float>& v)
{
    MinMax r{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
    for (float x : v)
        if (std::isfinite(x)) {
            r.min = std::min(r.min, x);
            r.max = std::max(r.max, x);
        }
    if (r.min > r.max) r = {0, 0};
    return r;
}

DenseVolume volumeOf(std::vector<float> values)
{
    DenseVolume v;
    v.dims = {int(values.size()), 1, 1};
    v.values = std::move(values);
    return v;
}

// Every length around the eight lanes, values that put the extremes in any
// lane or the tail, signed zeros in either order, NaN and infinities.
TEST(DenseVolume, ValueRangeAndNonFiniteCountAreTheScansBitForBit)
{
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    std::mt19937 rng(11);
    const float pool[] = {0.0f, -0.0f, 1.5f, -2.25f, 7.0f, nan, inf, -inf, 1e30f, -1e-30f, 3.0f};
    int cases = 0;
    for (int n = 0; n <= 40; ++n)
        for (int trial = 0; trial < 60; ++trial) {
            std::vector<float> values(static_cast<std::size_t>(n));
            const int kinds = 1 + int(rng() % 11);
            for (float& x : values) x = pool[rng() % std::size_t(kinds)];
            const DenseVolume v = volumeOf(values);
            const MinMax want = scanRange(values), got = valueRange(v);
            ASSERT_EQ(std::bit_cast<std::uint32_t>(got.min), std::bit_cast<std::uint32_t>(want.min)) << n;
            ASSERT_EQ(std::bit_cast<std::uint32_t>(got.max), std::bit_cast<std::uint32_t>(want.max)) << n;
            std::size_t count = 0, first = values.size();
            for (std::size_t i = 0; i < values.size(); ++i)
                if (!std::isfinite(values[i])) {
                    if (!count) first = i;
                    ++count;
                }
            const NonFiniteReport r = findNonFinite(v);
            ASSERT_EQ(r.count, count) << n;
            if (count) EXPECT_EQ(r.first[0], int(first)) << n;
            ++cases;
        }
    EXPECT_EQ(cases, 41 * 60);
}

}  // namespace
}  // namespace isocut
