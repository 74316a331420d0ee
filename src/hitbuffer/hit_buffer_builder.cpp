#include "hitbuffer/hit_buffer_builder.h"

#include "util/error.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace isocut {

namespace {

template <class T> void permute(std::vector<T>& v, std::size_t begin, const std::vector<std::uint32_t>& order)
{
    if (v.empty()) return;
    std::vector<T> tmp(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) tmp[i] = v[begin + order[i]];
    std::copy(tmp.begin(), tmp.end(), v.begin() + std::ptrdiff_t(begin));
}

template <class T>
void place(std::vector<T>& dst, std::size_t at, const std::vector<T>& src, std::size_t from, std::size_t n)
{
    if (n != 0 && !src.empty())
        std::copy_n(src.begin() + std::ptrdiff_t(from), n, dst.begin() + std::ptrdiff_t(at));
}

}  // namespace

HitBufferBuilder::Chunk::Chunk(int width, int height, HitLayout layout, int cap)
    : width_(width), height_(height), layout_(layout),
      cap_(cap > 0 ? std::uint32_t(cap) : std::numeric_limits<std::uint32_t>::max())
{
    c_.offsets.clear();
}

void HitBufferBuilder::Chunk::beginPixel(int x, int y)
{
    if (x < 0 || y < 0 || x >= width_ || y >= height_)
        throw std::logic_error("HitBufferBuilder: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                               ") is outside the image");
    closePixel();
    pixels_.push_back(std::uint32_t(y) * std::uint32_t(width_) + std::uint32_t(x));
    starts_.push_back(std::uint32_t(c_.depth.size()));
    open_ = true;
}

void HitBufferBuilder::Chunk::add(const HitSample& h)
{
    if (!open_) throw std::logic_error("HitBufferBuilder: add() before beginPixel()");
    if (std::isnan(h.depth)) throw std::logic_error("HitBufferBuilder: NaN hit depth");
    if (c_.depth.size() - starts_.back() >= cap_) {
        ++dropped_;
        return;
    }
    c_.depth.push_back(h.depth);
    if (layout_.has(Channel::Intensity)) c_.intensity.push_back(h.intensity);
    if (layout_.has(Channel::Normal)) c_.normal.push_back(h.normal);
    if (layout_.has(Channel::SurfaceKind)) c_.surfaceKind.push_back(packSurfaceKind(h.surface, h.crossing));
    if (layout_.has(Channel::Texture)) c_.texture.push_back(h.texture);
}

void HitBufferBuilder::Chunk::closePixel()
{
    if (!open_) return;
    open_ = false;
    const std::size_t b = starts_.back(), e = c_.depth.size();
    if (std::is_sorted(c_.depth.begin() + std::ptrdiff_t(b), c_.depth.end())) return;
    // Rare: a caller that gathers hits per cube out of order. Stable, so equal
    // depths keep the order they were added in.
    std::vector<std::uint32_t> order(e - b);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t i, std::uint32_t j) { return c_.depth[b + i] < c_.depth[b + j]; });
    permute(c_.depth, b, order);
    permute(c_.intensity, b, order);
    permute(c_.normal, b, order);
    permute(c_.surfaceKind, b, order);
    permute(c_.texture, b, order);
}

HitBufferBuilder::HitBufferBuilder(int width, int height, HitLayout layout, int maxHitsPerRay)
    : width_(width), height_(height), layout_(layout), maxHitsPerRay_(maxHitsPerRay)
{
    if (width < 1 || height < 1 || std::int64_t(width) * height >= (std::int64_t(1) << 31))
        throw Error("hit buffer: image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is not supported");
    if ((layout.channels & ~kAllChannels) != 0) throw Error("hit buffer: unknown channel bits in the layout");
    if (maxHitsPerRay < 0)
        throw Error("hit buffer: per-ray hit cap " + std::to_string(maxHitsPerRay) + " < 0");
}

void HitBufferBuilder::submit(Chunk&& chunk)
{
    chunk.closePixel();
    chunk.starts_.push_back(std::uint32_t(chunk.c_.depth.size()));
    std::lock_guard<std::mutex> lock(mutex_);
    chunks_.push_back(std::move(chunk));
}

HitBuffer HitBufferBuilder::assemble()
{
    std::vector<Chunk> chunks;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        chunks.swap(chunks_);
    }
    const std::size_t pixels = std::size_t(width_) * std::size_t(height_);
    // counts[p + 1] = hits of pixel p, then a prefix sum makes the offsets.
    std::vector<HitOffset> offsets(pixels + 1, 0);
    std::vector<bool> seen(pixels, false);
    std::uint64_t total = 0, dropped = 0;
    for (const Chunk& c : chunks) {
        for (std::size_t r = 0; r < c.pixels_.size(); ++r) {
            const std::uint32_t p = c.pixels_[r];
            if (seen[p])
                throw std::logic_error("HitBufferBuilder: pixel " + std::to_string(p) +
                                       " was submitted twice");
            seen[p] = true;
            offsets[p + 1] = c.starts_[r + 1] - c.starts_[r];
        }
        total += c.c_.depth.size();
        dropped += c.dropped_;
    }
    for (std::size_t p = 0; p < pixels; ++p) offsets[p + 1] += offsets[p];

    HitChannels out;
    out.depth.resize(total);
    if (layout_.has(Channel::Intensity)) out.intensity.resize(total);
    if (layout_.has(Channel::Normal)) out.normal.resize(total);
    if (layout_.has(Channel::SurfaceKind)) out.surfaceKind.resize(total);
    if (layout_.has(Channel::Texture)) out.texture.resize(total);
    tbb::parallel_for(std::size_t(0), chunks.size(), [&](std::size_t ci) {
        const Chunk& c = chunks[ci];
        for (std::size_t r = 0; r < c.pixels_.size(); ++r) {
            const std::size_t at = offsets[c.pixels_[r]], from = c.starts_[r], n = c.starts_[r + 1] - from;
            place(out.depth, at, c.c_.depth, from, n);
            place(out.intensity, at, c.c_.intensity, from, n);
            place(out.normal, at, c.c_.normal, from, n);
            place(out.surfaceKind, at, c.c_.surfaceKind, from, n);
            place(out.texture, at, c.c_.texture, from, n);
        }
    });
    out.offsets.resize(pixels + 1);
    for (std::size_t p = 0; p <= pixels; ++p) out.offsets[p] = std::uint32_t(offsets[p]);  // mod 2^32
    return HitBuffer(width_, height_, layout_, std::move(out), dropped, maxHitsPerRay_);
}

}  // namespace isocut
