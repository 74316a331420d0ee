#include "hitbuffer/hit_buffer.h"
#include "hitbuffer/hit_buffer_builder.h"
#include "hitbuffer_testing.h"

#include "util/error.h"

#include <cmath>
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace isocut {
namespace {

using testing::PixelHits;
using testing::randomHits;

constexpr std::uint32_t kI = std::uint32_t(Channel::Intensity), kN = std::uint32_t(Channel::Normal),
                        kS = std::uint32_t(Channel::SurfaceKind), kT = std::uint32_t(Channel::Texture);

// Submits the pixels in the given order, cut into chunks of chunkSize pixels,
// from parallel tasks.
HitBuffer build(int w, int h, HitLayout layout, const PixelHits& px, const std::vector<std::uint32_t>& order,
                std::size_t chunkSize, int cap = 0)
{
    HitBufferBuilder builder(w, h, layout, cap);
    const std::size_t chunks = (order.size() + chunkSize - 1) / chunkSize;
    tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
        auto chunk = builder.chunk();
        for (std::size_t i = c * chunkSize; i < std::min(order.size(), (c + 1) * chunkSize); ++i) {
            const std::uint32_t p = order[i];
            chunk.beginPixel(int(p % std::uint32_t(w)), int(p / std::uint32_t(w)));
            for (const HitSample& s : px[p]) chunk.add(s);
        }
        builder.submit(std::move(chunk));
    });
    return builder.assemble();
}

void expectSame(const HitBuffer& b, const PixelHits& px)
{
    ASSERT_EQ(b.pixelCount(), px.size());
    std::size_t total = 0;
    for (std::size_t p = 0; p < px.size(); ++p) {
        ASSERT_EQ(b.count(p), px[p].size()) << "pixel " << p;
        for (std::size_t j = 0; j < px[p].size(); ++j)
            ASSERT_EQ(b.hit(b.begin(p) + j), px[p][j]) << "pixel " << p;
        total += px[p].size();
    }
    EXPECT_EQ(b.hitCount(), total);
}

TEST(HitLayout, BytesPerHitMeetTheTargets)
{
    // The paper's buffer: one surface, shaded intensity.
    EXPECT_EQ(HitLayout::forScene(1, true, false, false, false).bytesPerHit(), 5);
    // Relighting stores normals instead of intensity (I is recomputed from them).
    EXPECT_EQ(HitLayout::forScene(1, true, true, false, false).bytesPerHit(), 8);
    EXPECT_FALSE(HitLayout::forScene(1, true, true, false, false).has(Channel::Intensity));
    // Several surfaces or caps add the surface/crossing byte; a texture two.
    EXPECT_EQ(HitLayout::forScene(3, true, false, false, false).bytesPerHit(), 6);
    EXPECT_EQ(HitLayout::forScene(1, true, false, true, false).bytesPerHit(), 6);
    EXPECT_EQ(HitLayout::forScene(1, true, false, false, true).bytesPerHit(), 7);
    EXPECT_EQ(HitLayout::forScene(1, false, false, false, false).bytesPerHit(), 4);
    EXPECT_EQ(HitLayout{kAllChannels}.bytesPerHit(), 12);
}

TEST(HitLayout, SurfaceKindPacksBothFields)
{
    for (int s = 0; s < kMaxSurfaces; ++s)
        for (Crossing c : {Crossing::Enter, Crossing::Exit, Crossing::Touch}) {
            const std::uint8_t b = packSurfaceKind(s, c);
            EXPECT_EQ(surfaceOf(b), s);
            EXPECT_EQ(crossingOf(b), c);
        }
    EXPECT_EQ(quantizeUnit16(0.0f), 0);
    EXPECT_EQ(quantizeUnit16(1.0f), 65535);
    EXPECT_EQ(quantizeUnit16(-3.0f), 0);
    EXPECT_EQ(quantizeUnit16(std::numeric_limits<float>::quiet_NaN()), 0);
    for (int q = 0; q < 65536; q += 257) EXPECT_EQ(quantizeUnit16(dequantizeUnit16(std::uint16_t(q))), q);
}

TEST(HitBufferBuilder, ReadsBackExactlyForEveryLayoutAndChunking)
{
    std::mt19937 rng(7);
    const int w = 37, h = 23;
    for (std::uint32_t channels : {0u, kI, kI | kS, kN, kN | kS, kI | kT, kAllChannels}) {
        const HitLayout layout{channels};
        const PixelHits px = randomHits(w, h, layout, rng);
        std::vector<std::uint32_t> order(px.size());
        std::iota(order.begin(), order.end(), 0u);
        for (std::size_t chunkSize : {std::size_t(1), std::size_t(w), std::size_t(100), order.size()}) {
            SCOPED_TRACE("channels " + std::to_string(channels) + " chunk " + std::to_string(chunkSize));
            std::shuffle(order.begin(), order.end(), rng);
            const HitBuffer b = build(w, h, layout, px, order, chunkSize);
            expectSame(b, px);
            EXPECT_EQ(b.layout(), layout);
            EXPECT_EQ(b.droppedHits(), 0u);
            EXPECT_EQ(b.size(), b.hitCount() * std::size_t(layout.bytesPerHit()) + (px.size() + 1) * 4);
            // Absent channels take no memory.
            EXPECT_EQ(b.intensity().size(), layout.has(Channel::Intensity) ? b.hitCount() : 0u);
            EXPECT_EQ(b.normal().size(), layout.has(Channel::Normal) ? b.hitCount() : 0u);
            EXPECT_EQ(b.surfaceKind().size(), layout.has(Channel::SurfaceKind) ? b.hitCount() : 0u);
            EXPECT_EQ(b.texture().size(), layout.has(Channel::Texture) ? b.hitCount() : 0u);
        }
    }
}

TEST(HitBufferBuilder, PixelsNeverBegunAreEmpty)
{
    HitBufferBuilder builder(4, 3, HitLayout{kI});
    auto chunk = builder.chunk();
    chunk.beginPixel(2, 1);
    chunk.add({5.0f, 9});
    chunk.add({6.0f, 10});
    builder.submit(std::move(chunk));
    const HitBuffer b = builder.assemble();
    for (std::size_t p = 0; p < 12; ++p) EXPECT_EQ(b.count(p), p == 6 ? 2u : 0u);
    EXPECT_EQ(b.hit(b.begin(6) + 1).intensity, 10);
}

TEST(HitBufferBuilder, SortsHitsAddedOutOfOrderStably)
{
    HitBufferBuilder builder(1, 1, HitLayout{kI | kS});
    auto chunk = builder.chunk();
    chunk.beginPixel(0, 0);
    const float depths[] = {3, 1, 2, 1, 0.5f};
    for (int i = 0; i < 5; ++i) chunk.add({depths[i], std::uint8_t(i), 0, i, Crossing::Exit});
    builder.submit(std::move(chunk));
    const HitBuffer b = builder.assemble();
    const int expected[] = {4, 1, 3, 2, 0};  // equal depths 1 keep their order (1 before 3)
    for (int j = 0; j < 5; ++j) {
        EXPECT_EQ(b.hit(std::size_t(j)).intensity, expected[j]);
        EXPECT_EQ(b.hit(std::size_t(j)).surface, expected[j]);
    }
}

TEST(HitBufferBuilder, PerRayCapKeepsTheNearestAndCountsTheRest)
{
    std::mt19937 rng(11);
    const int w = 20, h = 10, cap = 3;
    const PixelHits px = randomHits(w, h, HitLayout{kI | kS}, rng, 8);
    std::vector<std::uint32_t> order(px.size());
    std::iota(order.begin(), order.end(), 0u);
    const HitBuffer b = build(w, h, HitLayout{kI | kS}, px, order, 17, cap);
    PixelHits kept = px;
    std::uint64_t dropped = 0;
    for (auto& hits : kept)
        if (hits.size() > std::size_t(cap)) {
            dropped += hits.size() - std::size_t(cap);
            hits.resize(std::size_t(cap));
        }
    ASSERT_GT(dropped, 0u);
    expectSame(b, kept);
    EXPECT_EQ(b.droppedHits(), dropped);
    EXPECT_EQ(b.maxHitsPerRay(), cap);
}

TEST(HitBufferBuilder, RefusesMisuse)
{
    EXPECT_THROW(HitBufferBuilder(0, 5, HitLayout{}), Error);
    EXPECT_THROW(HitBufferBuilder(5, 5, HitLayout{}, -1), Error);
    EXPECT_THROW(HitBufferBuilder(5, 5, HitLayout{1u << 9}), Error);
    HitBufferBuilder builder(2, 2, HitLayout{});
    auto a = builder.chunk();
    EXPECT_THROW(a.add({1.0f}), std::logic_error);
    EXPECT_THROW(a.beginPixel(2, 0), std::logic_error);
    a.beginPixel(1, 1);
    EXPECT_THROW(a.add({std::numeric_limits<float>::quiet_NaN()}), std::logic_error);
    auto b = builder.chunk();
    b.beginPixel(1, 1);
    builder.submit(std::move(a));
    builder.submit(std::move(b));
    EXPECT_THROW(builder.assemble(), std::logic_error);
}

TEST(HitBuffer, BitwiseEqualSeesEveryBitOfEveryChannel)
{
    HitChannels c;
    c.offsets = {0, 1, 3};
    c.depth = {1.0f, 2.0f, 3.0f};
    c.intensity = {1, 2, 3};
    const HitBuffer a(2, 1, HitLayout{kI}, c);
    EXPECT_TRUE(bitwiseEqual(a, HitBuffer(2, 1, HitLayout{kI}, c)));
    HitChannels d = c;
    d.depth[2] = std::nextafter(3.0f, 4.0f);
    EXPECT_FALSE(bitwiseEqual(a, HitBuffer(2, 1, HitLayout{kI}, d)));
    d = c;
    d.intensity[0] = 9;
    EXPECT_FALSE(bitwiseEqual(a, HitBuffer(2, 1, HitLayout{kI}, d)));
    d = c;
    d.offsets = {0, 2, 3};
    EXPECT_FALSE(bitwiseEqual(a, HitBuffer(2, 1, HitLayout{kI}, d)));
    EXPECT_FALSE(bitwiseEqual(a, HitBuffer(1, 2, HitLayout{kI}, c)));
    EXPECT_FALSE(bitwiseEqual(a, HitBuffer(2, 1, HitLayout{kI}, c, 1)));     // dropped hits
    EXPECT_FALSE(bitwiseEqual(a, HitBuffer(2, 1, HitLayout{kI}, c, 0, 4)));  // the cap
}

// Offsets are hit indices mod 2^32 from an origin (hit_buffer.h): here they
// wrap between the two pixels, as in a buffer past 2^32 hits.
TEST(HitBuffer, OffsetsAreIndicesModTwoToThe32FromAnyOrigin)
{
    HitChannels c;
    c.offsets = {0xFFFFFFFEu, 0xFFFFFFFFu, 1u, 1u};
    c.depth = {1.0f, 2.0f, 3.0f};
    c.intensity = {1, 2, 3};
    const HitBuffer b(3, 1, HitLayout{kI}, c);
    EXPECT_TRUE(b.wide());
    EXPECT_EQ(b.begin(0), 0u);
    EXPECT_EQ(b.count(0), 1u);
    EXPECT_EQ(b.begin(1), 1u);
    EXPECT_EQ(b.count(1), 2u);
    EXPECT_EQ(b.end(1), 3u);
    EXPECT_EQ(b.count(2), 0u);
    EXPECT_EQ(b.rowStart(1), 3u);
    EXPECT_EQ(b.hit(b.begin(1) + 1).intensity, 3);
    c.offsets = {0, 1, 3, 3};
    EXPECT_FALSE(HitBuffer(3, 1, HitLayout{kI}, c).wide());
    c.offsets = {5, 6, 8, 9};  // four hits counted, three held
    EXPECT_THROW(HitBuffer(3, 1, HitLayout{kI}, c), Error);
}

TEST(HitBuffer, ConstructorRefusesArraysThatAreNotABuffer)
{
    auto channels = [] {
        HitChannels c;
        c.offsets = {0, 1, 3};
        c.depth = {1.0f, 2.0f, 3.0f};
        c.intensity = {1, 2, 3};
        return c;
    };
    EXPECT_NO_THROW(HitBuffer(2, 1, HitLayout{kI}, channels()));
    EXPECT_THROW(HitBuffer(3, 1, HitLayout{kI}, channels()), Error);       // offsets count
    EXPECT_THROW(HitBuffer(2, 1, HitLayout{kI | kN}, channels()), Error);  // missing channel
    EXPECT_THROW(HitBuffer(2, 1, HitLayout{0}, channels()), Error);        // extra channel
    auto c = channels();
    c.offsets = {0, 2, 1};
    EXPECT_THROW(HitBuffer(2, 1, HitLayout{kI}, std::move(c)), Error);  // end != count
    c = channels();
    c.depth = {1.0f, 3.0f, 2.0f};
    EXPECT_THROW(HitBuffer(2, 1, HitLayout{kI}, std::move(c)), Error);  // unsorted pixel
    c = channels();
    c.depth[0] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(HitBuffer(2, 1, HitLayout{kI}, std::move(c)), Error);
    c = channels();
    c.surfaceKind = {0, 0, 0xC0};  // crossing 3 does not exist
    EXPECT_THROW(HitBuffer(2, 1, HitLayout{kI | kS}, std::move(c)), Error);
}

}  // namespace
}  // namespace isocut
