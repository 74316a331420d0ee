// A leaf's octant boxes (render/leaf_octants.h) against the boxes of the
// active bits found one by one in the same 512-bit mask.
#include "render/leaf_octants.h"

#include <gtest/gtest.h>

#include <random>

namespace isocut {
namespace {

TEST(LeafOctants, AreTheActiveBoxesOfEachOctantOfTheMask)
{
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 2000; ++trial) {
        std::uint64_t words[8] = {};
        // From a single bit to nearly full, and whole octants empty.
        const int bits = trial % 7 == 0 ? 1 : int(rng() % 80);
        for (int i = 0; i < bits; ++i) {
            const unsigned b = unsigned(rng() % 512);
            words[b / 64] |= std::uint64_t(1) << (b % 64);
        }
        if (trial % 5 == 0) words[rng() % 8] = ~std::uint64_t(0);
        const std::array<int, 3> origin{8 * int(rng() % 9) - 32, 8 * int(rng() % 9) - 32,
                                        8 * int(rng() % 9) - 32};
        CubeBox expect[8];
        for (int x = 0; x < 8; ++x)
            for (int y = 0; y < 8; ++y)
                for (int z = 0; z < 8; ++z) {
                    if (!((words[x] >> (y * 8 + z)) & 1u)) continue;
                    CubeBox& b = expect[(x >> 2) | (y >> 2) << 1 | (z >> 2) << 2];
                    const std::array<int, 3> c{origin[0] + x, origin[1] + y, origin[2] + z};
                    if (b.empty()) {
                        b = CubeBox{c, c};
                        continue;
                    }
                    for (int a = 0; a < 3; ++a) {
                        b.lo[a] = std::min(b.lo[a], c[a]);
                        b.hi[a] = std::max(b.hi[a], c[a]);
                    }
                }
        const LeafOctants oct = LeafOctants::fromMask(words);
        for (int o = 0; o < LeafOctants::kCount; ++o) {
            ASSERT_EQ(oct.empty(o), expect[o].empty()) << "trial " << trial << " octant " << o;
            if (oct.empty(o)) continue;
            const CubeBox got = oct.box(o, origin);
            EXPECT_EQ(got.lo, expect[o].lo) << "trial " << trial << " octant " << o;
            EXPECT_EQ(got.hi, expect[o].hi) << "trial " << trial << " octant " << o;
        }
    }
}

}  // namespace
}  // namespace isocut
