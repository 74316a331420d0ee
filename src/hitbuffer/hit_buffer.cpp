#include "hitbuffer/hit_buffer.h"

#include "util/error.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

namespace isocut {

namespace {

void requireLength(std::size_t actual, bool present, std::size_t hits, const char* name)
{
    const std::size_t want = present ? hits : 0;
    if (actual != want)
        throw Error(std::string("hit buffer: channel ") + name + " has " + std::to_string(actual) +
                    " entries, expected " + std::to_string(want));
}

}  // namespace

HitBuffer::HitBuffer(int width, int height, HitLayout layout, HitChannels channels, std::uint64_t droppedHits,
                     int maxHitsPerRay)
    : width_(width), height_(height), layout_(layout), c_(std::move(channels)), dropped_(droppedHits),
      maxHitsPerRay_(maxHitsPerRay)
{
    if (width < 0 || height < 0)
        throw Error("hit buffer: size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is negative");
    if ((layout.channels & ~kAllChannels) != 0)
        throw Error("hit buffer: unknown channel bits " + std::to_string(layout.channels & ~kAllChannels));
    if (maxHitsPerRay < 0) throw Error("hit buffer: negative per-ray hit cap");
    const std::size_t pixels = pixelCount();
    if (c_.offsets.size() != pixels + 1)
        throw Error("hit buffer: " + std::to_string(c_.offsets.size()) + " offsets for " +
                    std::to_string(pixels) + " pixels, expected " + std::to_string(pixels + 1));
    const std::size_t hits = c_.depth.size();
    requireLength(c_.intensity.size(), layout.has(Channel::Intensity), hits, "intensity");
    requireLength(c_.normal.size(), layout.has(Channel::Normal), hits, "normal");
    requireLength(c_.surfaceKind.size(), layout.has(Channel::SurfaceKind), hits, "surfaceKind");
    requireLength(c_.texture.size(), layout.has(Channel::Texture), hits, "texture");
    // Row starts from the counts (each mod 2^32; see the header), and each
    // pixel's depths checked on the way; a row of 2^32 hits or more, or
    // counts that do not add up to the hits, is refused.
    const std::size_t w = std::size_t(width);
    rows_.assign(std::size_t(height) + 1, 0);
    HitOffset at = 0;
    for (std::size_t y = 0; y < std::size_t(height); ++y) {
        for (std::size_t p = y * w; p < (y + 1) * w; ++p) {
            const std::uint32_t n = c_.offsets[p + 1] - c_.offsets[p];
            if (n > hits - at)
                throw Error("hit buffer: the offsets reach past the " + std::to_string(hits) +
                            " hits at pixel " + std::to_string(p) + " (or decrease)");
            for (HitOffset i = at; i < at + n; ++i) {
                if (std::isnan(c_.depth[i]))
                    throw Error("hit buffer: hit " + std::to_string(i) + " has a NaN depth");
                if (i > at && c_.depth[i] < c_.depth[i - 1])
                    throw Error("hit buffer: hits of pixel " + std::to_string(p) + " are not in depth order");
            }
            at += n;
        }
        if (at - rows_[y] > std::numeric_limits<std::uint32_t>::max())
            throw Error("hit buffer: row " + std::to_string(y) + " holds " + std::to_string(at - rows_[y]) +
                        " hits, more than a row's 2^32");
        rows_[y + 1] = at;
    }
    if (at != hits)
        throw Error("hit buffer: the offsets count " + std::to_string(at) + " hits, expected " +
                    std::to_string(hits));
    wide_ = c_.offsets[0] != 0 || hits > std::numeric_limits<std::uint32_t>::max();
    for (std::size_t i = 0; i < c_.surfaceKind.size(); ++i)
        if (unsigned(crossingOf(c_.surfaceKind[i])) > unsigned(Crossing::Touch))
            throw Error("hit buffer: hit " + std::to_string(i) + " has an invalid crossing");
}

HitSample HitBuffer::hit(std::size_t i) const
{
    HitSample h;
    h.depth = c_.depth[i];
    if (!c_.intensity.empty()) h.intensity = c_.intensity[i];
    if (!c_.normal.empty()) h.normal = c_.normal[i];
    if (!c_.surfaceKind.empty()) {
        h.surface = surfaceOf(c_.surfaceKind[i]);
        h.crossing = crossingOf(c_.surfaceKind[i]);
    }
    if (!c_.texture.empty()) h.texture = c_.texture[i];
    return h;
}

bool bitwiseEqual(const HitBuffer& a, const HitBuffer& b)
{
    const auto same = [](const auto& x, const auto& y) {
        return x.size() == y.size() &&
               (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
    };
    const HitChannels &x = a.channels(), &y = b.channels();
    return a.width() == b.width() && a.height() == b.height() && a.layout() == b.layout() &&
           a.droppedHits() == b.droppedHits() && a.maxHitsPerRay() == b.maxHitsPerRay() &&
           same(x.offsets, y.offsets) && same(x.depth, y.depth) && same(x.intensity, y.intensity) &&
           same(x.normal, y.normal) && same(x.surfaceKind, y.surfaceKind) && same(x.texture, y.texture);
}

}  // namespace isocut
