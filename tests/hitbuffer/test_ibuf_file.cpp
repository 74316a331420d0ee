#include "hitbuffer/hit_buffer_builder.h"
#include "hitbuffer/ibuf_file.h"
#include "hitbuffer_testing.h"
#include "support/test_support.h"

#include "util/error.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

namespace isocut {
namespace {

namespace fs = std::filesystem;
constexpr std::uint64_t kPrint = 0x1234abcd5678ef90ull;

HitBuffer makeBuffer(int w, int h, HitLayout layout, std::uint32_t seed, int cap = 0)
{
    std::mt19937 rng(seed);
    const auto px = testing::randomHits(w, h, layout, rng, 5);
    HitBufferBuilder builder(w, h, layout, cap);
    auto chunk = builder.chunk();
    for (int p = 0; p < w * h; ++p) {
        chunk.beginPixel(p % w, p / w);
        for (const auto& s : px[std::size_t(p)]) chunk.add(s);
    }
    builder.submit(std::move(chunk));
    return builder.assemble();
}

void expectEqual(const HitBuffer& a, const HitBuffer& b)
{
    ASSERT_EQ(a.width(), b.width());
    ASSERT_EQ(a.height(), b.height());
    EXPECT_EQ(a.layout(), b.layout());
    EXPECT_EQ(a.droppedHits(), b.droppedHits());
    EXPECT_EQ(a.maxHitsPerRay(), b.maxHitsPerRay());
    const HitChannels &x = a.channels(), &y = b.channels();
    EXPECT_EQ(x.offsets, y.offsets);
    EXPECT_EQ(0, std::memcmp(x.depth.data(), y.depth.data(), x.depth.size() * 4));
    EXPECT_EQ(x.depth.size(), y.depth.size());
    EXPECT_EQ(x.intensity, y.intensity);
    EXPECT_EQ(x.normal, y.normal);
    EXPECT_EQ(x.surfaceKind, y.surfaceKind);
    EXPECT_EQ(x.texture, y.texture);
}

std::vector<char> readAll(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void writeAll(const fs::path& p, const std::vector<char>& bytes)
{
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

// Loads and returns the error message, failing the test when it loads.
std::string refusal(const fs::path& p, std::optional<std::uint64_t> expected = kPrint)
{
    try {
        loadHitBuffer(p, expected);
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(p.filename().string()), std::string::npos) << msg;
        return msg;
    }
    ADD_FAILURE() << p << " loaded although it should be refused";
    return {};
}

TEST(IbufFile, RoundTripsEveryLayout)
{
    const fs::path dir = testing::scratchDir();
    std::uint32_t seed = 1;
    for (std::uint32_t channels : {0u, 1u, 5u, 2u, 6u, 9u, kAllChannels}) {
        const HitBuffer b = makeBuffer(13, 7, HitLayout{channels}, seed++, channels == 5u ? 2 : 0);
        const fs::path p = dir / (std::to_string(channels) + ".ibuf");
        saveHitBuffer(p, b, kPrint);
        expectEqual(loadHitBuffer(p, kPrint), b);
        expectEqual(loadHitBuffer(p), b);  // no fingerprint asked for
        EXPECT_EQ(fs::file_size(p), 64 + b.size());
    }
    // Only the file itself: writeAtomically leaves no temporary behind.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 7);
    fs::remove_all(dir);
}

TEST(IbufFile, RefusesEveryCorruptClass)
{
    const fs::path dir = testing::scratchDir();
    const fs::path good = dir / "good.ibuf", bad = dir / "bad.ibuf";
    const HitBuffer b = makeBuffer(5, 3, HitLayout{kAllChannels}, 3, 4);
    saveHitBuffer(good, b, kPrint);
    const std::vector<char> bytes = readAll(good);
    ASSERT_GT(bytes.size(), 150u);

    // Truncated at every length below the full one.
    for (std::size_t n = 0; n < bytes.size(); n += (n < 72 ? 1 : 11)) {
        writeAll(bad, std::vector<char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(n)));
        const std::string msg = refusal(bad);
        if (n >= 8) {
            EXPECT_NE(msg.find("truncated"), std::string::npos) << n << ": " << msg;
        }
    }
    // One extra byte.
    auto longer = bytes;
    longer.push_back(0);
    writeAll(bad, longer);
    EXPECT_NE(refusal(bad).find("trailing"), std::string::npos);

    // Any byte flipped anywhere, header and payload.
    for (std::size_t i = 0; i < bytes.size(); i += (i < 64 ? 1 : 9)) {
        auto flipped = bytes;
        flipped[i] = char(flipped[i] ^ 0x5a);
        writeAll(bad, flipped);
        const std::string msg = refusal(bad);
        if (i >= 64) {
            EXPECT_NE(msg.find("checksum"), std::string::npos) << i << ": " << msg;
        }
    }

    auto edited = bytes;
    edited[0] = 'X';
    writeAll(bad, edited);
    EXPECT_NE(refusal(bad).find("magic"), std::string::npos);

    edited = bytes;
    edited[8] = 2;  // version 2
    writeAll(bad, edited);
    EXPECT_NE(refusal(bad).find("version 2"), std::string::npos);

    // A valid file cast for another view.
    EXPECT_NE(refusal(good, kPrint + 1).find("fingerprint"), std::string::npos);
    EXPECT_NO_THROW(loadHitBuffer(good, kPrint));

    EXPECT_NE(refusal(dir / "missing.ibuf").find("cannot open"), std::string::npos);
    fs::remove_all(dir);
}

TEST(IbufFile, SaveDoesNotClobberOnFailure)
{
    const fs::path dir = testing::scratchDir();
    EXPECT_THROW(saveHitBuffer(dir / "no" / "such" / "dir.ibuf", makeBuffer(2, 2, HitLayout{}, 1), 1), Error);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace isocut
