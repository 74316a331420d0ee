// The first-kept kernel (cut/first_kept_row.h) on every SIMD target Highway
// compiled it for and this CPU runs, against the scalar loop it replaces,
// written here from ray_cut.h's visible(): random rows, and the hard ones —
// depths equal to near, far and an interval's ends, signed zeros,
// infinities, everything cut (near +inf, far -inf), unsorted depths, pixels
// with 0 to several vectors' worth of hits, blocks of pixels and their tails,
// offsets that wrap past 2^32.
#include "cut/first_kept_row.h"
#include "hwy_targets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace isocut {
namespace {

using cutrow::kNoHit;
constexpr float kInf = std::numeric_limits<float>::infinity();

struct Interval {
    std::vector<float> t0, t1;
};

struct Row {
    std::vector<std::uint32_t> off;  // width + 1, from origin
    std::uint32_t origin = 0;
    std::vector<float> depth;  // exactly the row's hits
    std::vector<float> nearT, farT;
    std::vector<Interval> intervals;
};

// The scalar loop: the first hit in order that is past far (none) or inside
// [near, far] and no removed interval (shown).
std::vector<std::uint32_t> reference(const Row& r)
{
    const std::size_t w = r.nearT.size();
    std::vector<std::uint32_t> shown(w, kNoHit);
    for (std::size_t x = 0; x < w; ++x)
        for (std::uint32_t h = r.off[x] - r.origin; h != r.off[x + 1] - r.origin; ++h) {
            const float t = r.depth[h];
            if (t > r.farT[x]) break;
            bool removed = false;
            for (const Interval& i : r.intervals) removed = removed || (i.t0[x] < t && t < i.t1[x]);
            if (t >= r.nearT[x] && !removed) {
                shown[x] = h;
                break;
            }
        }
    return shown;
}

std::vector<std::uint32_t> kernel(const Row& r)
{
    std::vector<const float*> t0, t1;
    for (const Interval& i : r.intervals) {
        t0.push_back(i.t0.data());
        t1.push_back(i.t1.data());
    }
    std::vector<std::uint32_t> shown(r.nearT.size(), 12345u);
    cutrow::firstKeptRow({r.off.data(), r.origin, r.depth.data()}, r.nearT.data(), r.farT.data(),
                         int(r.intervals.size()), t0.data(), t1.data(), r.nearT.size(), shown.data());
    return shown;
}

// Depths drawn from a few values the bounds also take, so ties are common.
float pickDepth(std::mt19937& rng)
{
    static const float odd[] = {0.0f, -0.0f, 1.0f, 2.0f, 2.5f, 3.0f, kInf, -kInf, 1e-30f};
    std::uniform_int_distribution<int> pick(0, 8), coin(0, 2);
    return coin(rng) ? std::uniform_real_distribution<float>(-1.0f, 5.0f)(rng) : odd[pick(rng)];
}

Row randomRow(std::mt19937& rng, std::size_t width, int intervals, std::uint32_t origin, int maxHits)
{
    Row r;
    r.origin = origin;
    std::uniform_int_distribution<int> hits(0, maxHits), coin(0, 3), kind(0, 5);
    r.off.push_back(origin);
    for (std::size_t x = 0; x < width; ++x) {
        const int n = coin(rng) ? hits(rng) : 0;
        std::vector<float> d;
        for (int i = 0; i < n; ++i) d.push_back(pickDepth(rng));
        if (coin(rng)) std::sort(d.begin(), d.end());  // as buffers hold them; else any order
        r.depth.insert(r.depth.end(), d.begin(), d.end());
        r.off.push_back(origin + std::uint32_t(r.depth.size()));
        float n0 = pickDepth(rng), f0 = pickDepth(rng);
        if (kind(rng) == 0) n0 = kInf, f0 = -kInf;  // everything cut
        if (kind(rng) == 0) n0 = 0.0f, f0 = kInf;   // nothing cut
        r.nearT.push_back(n0);
        r.farT.push_back(f0);
    }
    for (int i = 0; i < intervals; ++i) {
        Interval v;
        for (std::size_t x = 0; x < width; ++x) {
            float a = pickDepth(rng), b = pickDepth(rng);
            if (coin(rng)) std::swap(a, b);  // sometimes empty (a >= b)
            v.t0.push_back(std::min(a, b));
            v.t1.push_back(std::max(a, b));
        }
        r.intervals.push_back(v);
    }
    return r;
}

TEST(FirstKeptRow, EqualsTheScalarLoopOnEveryTarget)
{
    const std::vector<std::string> targets = testing::forEachTarget(cutrow::firstKeptTarget, [] {
        std::mt19937 rng(2026);
        for (int trial = 0; trial < 900; ++trial) {
            const std::size_t width = std::size_t(trial % 71);  // blocks of 4, 8 and 16 lanes and their tails
            const int intervals = trial % 4;                    // 0, 1 and the general count
            // Offsets from 0 (a narrow buffer) and just below 2^32, so a
            // row's indices wrap (hit_buffer.h keeps them mod 2^32).
            const std::uint32_t origin = trial % 3 == 0 ? 0u : 0xffffffffu - std::uint32_t(trial % 50);
            const int maxHits = trial % 5 == 0 ? 40 : 9;  // past 16 lanes, or around 4 and 8
            const Row r = randomRow(rng, width, intervals, origin, maxHits);
            ASSERT_EQ(kernel(r), reference(r)) << "trial " << trial;
        }
    });
    std::string list;
    for (const std::string& t : targets) list += " " + t;
    std::printf("first-kept kernel tested on:%s; dispatch picks %s\n", list.c_str(),
                cutrow::firstKeptTarget());
}

// The first hit is shown when it is kept; a pixel's hits past far are never
// read as shown, even when the vector's next lanes (the next pixel's hits)
// would be kept.
TEST(FirstKeptRow, APixelNeverShowsItsNeighboursHits)
{
    testing::forEachTarget(cutrow::firstKeptTarget, [] {
        Row r;
        // Pixel 0: one hit, cut away (before near); pixel 1: 20 kept hits.
        r.off = {0, 1, 21};
        r.depth = {0.5f};
        for (int i = 0; i < 20; ++i) r.depth.push_back(2.0f + float(i));
        r.nearT = {1.0f, 0.0f};
        r.farT = {kInf, kInf};
        EXPECT_EQ(kernel(r), (std::vector<std::uint32_t>{kNoHit, 1u}));
        // Kept only past 17 lanes of pixel 1's hits: the loop goes on to the
        // next vector, and stops at far within it.
        r.nearT = {1.0f, 19.5f};
        r.farT = {kInf, 19.7f};
        EXPECT_EQ(kernel(r), (std::vector<std::uint32_t>{kNoHit, kNoHit}));
        r.farT = {kInf, 20.0f};
        EXPECT_EQ(kernel(r), (std::vector<std::uint32_t>{kNoHit, 19u}));
    });
}

}  // namespace
}  // namespace isocut
