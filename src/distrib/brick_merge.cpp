#include "distrib/brick_merge.h"

#include "camera/camera.h"
#include "render/index_ray.h"
#include "render/render_volume.h"
#include "util/error.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>

namespace isocut {

namespace {

// The channels a layout has, as one list so every function walks them alike.
template <class F> void forEachChannel(HitChannels& c, F&& f)
{
    f(c.depth);
    f(c.intensity);
    f(c.normal);
    f(c.surfaceKind);
    f(c.texture);
}
template <class F> void forEachChannel(const HitChannels& c, F&& f)
{
    f(c.depth);
    f(c.intensity);
    f(c.normal);
    f(c.surfaceKind);
    f(c.texture);
}

// Sizes every channel the layout has for n hits (the others stay empty).
void sizeChannels(HitChannels& out, HitLayout layout, std::size_t n)
{
    out.depth.resize(n);
    out.intensity.resize(layout.has(Channel::Intensity) ? n : 0);
    out.normal.resize(layout.has(Channel::Normal) ? n : 0);
    out.surfaceKind.resize(layout.has(Channel::SurfaceKind) ? n : 0);
    out.texture.resize(layout.has(Channel::Texture) ? n : 0);
}

void copyHit(HitChannels& to, std::size_t i, const HitChannels& from, std::size_t j)
{
    to.depth[i] = from.depth[j];
    if (!to.intensity.empty()) to.intensity[i] = from.intensity[j];
    if (!to.normal.empty()) to.normal[i] = from.normal[j];
    if (!to.surfaceKind.empty()) to.surfaceKind[i] = from.surfaceKind[j];
    if (!to.texture.empty()) to.texture[i] = from.texture[j];
}

}  // namespace

std::vector<std::uint8_t> raySigns(const RenderVolume& volume, const Camera& camera, int y0, int y1)
{
    const RayGenerator gen(camera);
    const int w = camera.width;
    std::vector<std::uint8_t> signs(std::size_t(w) * std::size_t(std::max(0, y1 - y0)));
    tbb::parallel_for(y0, y1, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const IndexRay r = indexRay(gen.pixelRay(x, y), volume.worldToIndex());
            signs[std::size_t(y - y0) * std::size_t(w) + std::size_t(x)] =
                std::uint8_t((r.dir[0] < 0 ? 1 : 0) | (r.dir[1] < 0 ? 2 : 0) | (r.dir[2] < 0 ? 4 : 0));
        }
    });
    return signs;
}

HitBuffer mergeBricks(std::span<const HitBuffer> parts, std::span<const std::uint8_t> signs,
                      const std::array<std::vector<int>, 8>& orders, int maxHitsPerRay)
{
    if (parts.empty()) throw Error("brick merge: no parts");
    const HitBuffer& first = parts.front();
    for (const HitBuffer& p : parts)
        if (p.width() != first.width() || p.height() != first.height() || !(p.layout() == first.layout()))
            throw Error("brick merge: the bricks' buffers differ in size or channels");
    const std::size_t pixels = first.pixelCount();
    if (signs.size() != pixels)
        throw Error("brick merge: " + std::to_string(signs.size()) + " ray directions for " +
                    std::to_string(pixels) + " pixels");
    const int n = int(parts.size());
    for (const std::vector<int>& o : orders)
        if (o.size() != parts.size())
            throw Error("brick merge: " + std::to_string(parts.size()) + " parts for a plan of " +
                        std::to_string(o.size()) + " bricks");
    const std::uint32_t cap = maxHitsPerRay > 0 ? std::uint32_t(maxHitsPerRay) : 0;
    if (n == 1) {  // one brick (one rank): its buffer is the merge, unless the cap cuts it
        bool fits = true;
        for (std::size_t p = 0; fits && cap && p < pixels; ++p) fits = first.count(p) <= cap;
        if (fits)
            return HitBuffer(first.width(), first.height(), first.layout(), first.channels(),
                             first.droppedHits(), maxHitsPerRay);
    }

    // Counts, then offsets, then every pixel's hits in place (in parallel).
    // at[p]: pixel p's first hit (64-bit); the buffer's offsets are it mod 2^32.
    HitChannels out;
    out.offsets.assign(pixels + 1, 0);
    std::vector<HitOffset> at(pixels + 1, 0);
    std::uint64_t total = 0, dropped = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
        std::uint64_t c = 0;
        for (const HitBuffer& b : parts) c += b.count(p);
        const std::uint64_t kept = cap ? std::min<std::uint64_t>(c, cap) : c;
        if (kept > std::numeric_limits<std::uint32_t>::max())
            throw Error("hit buffer: pixel " + std::to_string(p) + " would hold " + std::to_string(kept) +
                        " hits, more than 2^32; cap the hits per ray (effects.maxHitsPerRay)");
        dropped += c - kept;
        total += kept;
        at[p + 1] = total;
        out.offsets[p + 1] = std::uint32_t(total);
    }
    sizeChannels(out, first.layout(), std::size_t(total));

    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pixels, 256), [&](const auto& r) {
        struct Ref {
            float depth;
            int part;
            HitOffset index;
        };
        std::vector<Ref> refs;
        for (std::size_t p = r.begin(); p != r.end(); ++p) {
            const std::uint32_t want = out.offsets[p + 1] - out.offsets[p];
            if (want == 0) continue;
            // Most pixels meet one brick's cubes only: theirs is the merge.
            int only = -1;
            for (int b = 0; b < n && only != -2; ++b)
                if (parts[std::size_t(b)].count(p)) only = only == -1 ? b : -2;
            if (only >= 0) {
                const HitBuffer& part = parts[std::size_t(only)];
                const HitOffset from = part.begin(p);
                for (std::uint32_t k = 0; k < want; ++k) copyHit(out, at[p] + k, part.channels(), from + k);
                continue;
            }
            refs.clear();
            for (int b : orders[signs[p] & 7u]) {  // in the order the ray meets the bricks
                const HitBuffer& part = parts[std::size_t(b)];
                for (HitOffset i = part.begin(p), e = part.end(p); i != e; ++i)
                    refs.push_back({part.depth()[i], b, i});
            }
            // Each part is sorted; a stable sort keeps equal depths in the
            // order the ray met them (the file comment).
            std::stable_sort(refs.begin(), refs.end(),
                             [](const Ref& a, const Ref& b) { return a.depth < b.depth; });
            for (std::uint32_t k = 0; k < want; ++k)
                copyHit(out, at[p] + k, parts[std::size_t(refs[k].part)].channels(), refs[k].index);
        }
    });
    std::uint64_t before = 0;
    for (const HitBuffer& b : parts) before += b.droppedHits();
    return HitBuffer(first.width(), first.height(), first.layout(), std::move(out), before + dropped,
                     maxHitsPerRay);
}

HitBuffer bufferRows(const HitBuffer& b, int y0, int y1)
{
    if (y0 < 0 || y1 < y0 || y1 > b.height())
        throw Error("hit buffer: rows " + std::to_string(y0) + ".." + std::to_string(y1) + " of " +
                    std::to_string(b.height()));
    const std::size_t p0 = std::size_t(y0) * std::size_t(b.width()),
                      p1 = std::size_t(y1) * std::size_t(b.width());
    const HitOffset h0 = b.rowStart(y0), h1 = b.rowStart(y1);
    HitChannels c;
    c.offsets.resize(p1 - p0 + 1);
    // Differences mod 2^32 are the band's own offsets mod 2^32 (hit_buffer.h).
    for (std::size_t p = p0; p <= p1; ++p) c.offsets[p - p0] = b.offsets()[p] - b.offsets()[p0];
    const HitChannels& s = b.channels();
    const auto slice = [&](const auto& from, auto& to) {
        if (!from.empty()) to.assign(from.begin() + h0, from.begin() + h1);
    };
    slice(s.depth, c.depth);
    slice(s.intensity, c.intensity);
    slice(s.normal, c.normal);
    slice(s.surfaceKind, c.surfaceKind);
    slice(s.texture, c.texture);
    return HitBuffer(b.width(), y1 - y0, b.layout(), std::move(c), 0, b.maxHitsPerRay());
}

HitBuffer stackRows(std::span<const HitBuffer> bands)
{
    if (bands.empty()) throw Error("hit buffer: no bands to stack");
    const HitBuffer& first = bands.front();
    int height = 0;
    std::uint64_t hits = 0, dropped = 0;
    for (const HitBuffer& b : bands) {
        if (b.width() != first.width() || !(b.layout() == first.layout()))
            throw Error("hit buffer: bands differ in width or channels");
        height += b.height();
        hits += b.hitCount();
        dropped += b.droppedHits();
    }
    HitChannels c;
    c.offsets.reserve(std::size_t(height) * std::size_t(first.width()) + 1);
    c.offsets.push_back(0);
    HitOffset base = 0;
    for (const HitBuffer& b : bands) {
        for (std::size_t p = 0; p < b.pixelCount(); ++p)
            c.offsets.push_back(std::uint32_t(base) + (b.offsets()[p + 1] - b.offsets()[0]));  // mod 2^32
        base += b.hitCount();
        const HitChannels& s = b.channels();
        c.depth.insert(c.depth.end(), s.depth.begin(), s.depth.end());
        c.intensity.insert(c.intensity.end(), s.intensity.begin(), s.intensity.end());
        c.normal.insert(c.normal.end(), s.normal.begin(), s.normal.end());
        c.surfaceKind.insert(c.surfaceKind.end(), s.surfaceKind.begin(), s.surfaceKind.end());
        c.texture.insert(c.texture.end(), s.texture.begin(), s.texture.end());
    }
    return HitBuffer(first.width(), height, first.layout(), std::move(c), dropped, first.maxHitsPerRay());
}

namespace {

struct PackHeader {
    std::int32_t width, height;
    std::uint32_t channels;
    std::int32_t maxHitsPerRay;
    std::uint64_t hits, dropped;
};

}  // namespace

std::vector<std::uint8_t> packBuffer(const HitBuffer& b)
{
    const PackHeader h{b.width(),         b.height(),   b.layout().channels,
                       b.maxHitsPerRay(), b.hitCount(), b.droppedHits()};
    std::size_t size = sizeof h + b.offsets().size_bytes();
    forEachChannel(b.channels(), [&](const auto& v) { size += v.size() * sizeof(v[0]); });
    std::vector<std::uint8_t> out(size);
    std::uint8_t* at = out.data();
    const auto put = [&](const void* p, std::size_t n) {
        if (n) std::memcpy(at, p, n);
        at += n;
    };
    put(&h, sizeof h);
    put(b.offsets().data(), b.offsets().size_bytes());
    forEachChannel(b.channels(), [&](const auto& v) { put(v.data(), v.size() * sizeof(v[0])); });
    return out;
}

HitBuffer unpackBuffer(std::span<const std::uint8_t> bytes)
{
    PackHeader h;
    if (bytes.size() < sizeof h) throw Error("packed hit buffer: " + std::to_string(bytes.size()) + " bytes");
    std::memcpy(&h, bytes.data(), sizeof h);
    if (h.width < 0 || h.height < 0) throw Error("packed hit buffer: negative size");
    const HitLayout layout{h.channels};
    HitChannels c;
    c.offsets.resize(std::size_t(h.width) * std::size_t(h.height) + 1);
    sizeChannels(c, layout, std::size_t(h.hits));
    std::size_t need = sizeof h + c.offsets.size() * 4;
    forEachChannel(c, [&](auto& v) { need += v.size() * sizeof(v[0]); });
    if (need != bytes.size())
        throw Error("packed hit buffer: " + std::to_string(bytes.size()) + " bytes, expected " +
                    std::to_string(need));
    const std::uint8_t* at = bytes.data() + sizeof h;
    const auto get = [&](void* p, std::size_t n) {
        if (n) std::memcpy(p, at, n);
        at += n;
    };
    get(c.offsets.data(), c.offsets.size() * 4);
    forEachChannel(c, [&](auto& v) { get(v.data(), v.size() * sizeof(v[0])); });
    return HitBuffer(h.width, h.height, layout, std::move(c), h.dropped, h.maxHitsPerRay);
}

}  // namespace isocut
