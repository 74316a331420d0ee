// The intersection buffer (paper §4, Fig. 5): every hit of every pixel's ray,
// in depth order, so that any cut becomes an image by comparisons alone.
//
// Structure of arrays: pixel p's hits (p = y * width + x, y = 0 the top row)
// lie at begin(p) .. end(p) in flat per-channel arrays; channels the layout
// leaves out are empty. Build one with HitBufferBuilder (parallel,
// hitbuffer/hit_buffer_builder.h) or load one (hitbuffer/ibuf_file.h).
//
// Offsets. A buffer may hold more than 2^32 hits (a 4K image of a dense scan,
// a merge over many bricks), so hit indices are 64-bit (HitOffset). The
// per-pixel offsets stay 32-bit, as the hit index mod 2^32, so the extraction's
// row loops read 4 bytes a pixel, not 8 (measured: 8-byte offsets made the
// uncut 1024² extraction 15-25% slower). Within a row the wrap-around difference of
// two of them is exact as long as a row holds fewer than 2^32 hits, which the
// constructor checks. rowStart(y) is the 64-bit index of row y's first hit.
// Offsets may start at any origin (offsets[0]; the builder's is 0), which lets
// tests run the wrapping paths on a few hits. With origin 0 and fewer than
// 2^32 hits the offsets are the hit indices themselves (!wide()), and the
// extraction's tightest loop uses them as such.
#pragma once

#include "hitbuffer/hit_layout.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace isocut {

// The raw arrays, as the builder and the loader produce them.
using HitOffset = std::uint64_t;

struct HitChannels {
    std::vector<std::uint32_t> offsets;  // pixelCount + 1 entries: origin + hit index, mod 2^32
    std::vector<float> depth;
    std::vector<std::uint8_t> intensity;
    std::vector<std::uint32_t> normal;
    std::vector<std::uint8_t> surfaceKind;
    std::vector<std::uint16_t> texture;
};

class HitBuffer {
  public:
    HitBuffer() = default;

    // Checks that the arrays form a buffer: offsets of width*height+1 entries
    // whose differences (mod 2^32, fewer than 2^32 hits a row) add up to the
    // hit count, every present channel that long,
    // absent ones empty, depths non-NaN and sorted per pixel, surface kinds
    // valid. Throws isocut::Error naming what is wrong.
    HitBuffer(int width, int height, HitLayout layout, HitChannels channels, std::uint64_t droppedHits = 0,
              int maxHitsPerRay = 0);

    int width() const { return width_; }
    int height() const { return height_; }
    std::size_t pixelCount() const { return std::size_t(width_) * std::size_t(height_); }
    std::size_t hitCount() const { return c_.depth.size(); }
    HitLayout layout() const { return layout_; }

    // Hits the per-ray cap (maxHitsPerRay, 0 = none) kept out while building.
    std::uint64_t droppedHits() const { return dropped_; }
    int maxHitsPerRay() const { return maxHitsPerRay_; }

    // The 64-bit index of pixel p's first hit, and one past its last.
    HitOffset begin(std::size_t pixel) const
    {
        const std::size_t y = pixel / std::size_t(width_), first = y * std::size_t(width_);
        return rows_[y] + std::uint32_t(c_.offsets[pixel] - c_.offsets[first]);
    }
    HitOffset end(std::size_t pixel) const { return begin(pixel) + count(pixel); }
    std::uint32_t count(std::size_t pixel) const { return c_.offsets[pixel + 1] - c_.offsets[pixel]; }
    // Row y's first hit (rowStart(height()) = hitCount()).
    HitOffset rowStart(int y) const { return rows_[std::size_t(y)]; }
    // The offsets are not the hit indices: an origin other than 0, or 2^32 hits or more.
    bool wide() const { return wide_; }

    // Hit indices mod 2^32: within row y, pixel x's hits are rowStart(y) +
    // (offsets[p] - offsets[y * width]) in 32-bit arithmetic, and its count
    // offsets[p + 1] - offsets[p].
    std::span<const std::uint32_t> offsets() const { return c_.offsets; }
    std::span<const float> depth() const { return c_.depth; }
    std::span<const std::uint8_t> intensity() const { return c_.intensity; }
    std::span<const std::uint32_t> normal() const { return c_.normal; }
    std::span<const std::uint8_t> surfaceKind() const { return c_.surfaceKind; }
    std::span<const std::uint16_t> texture() const { return c_.texture; }

    // Hit i with every channel; absent channels read as HitSample's defaults.
    HitSample hit(std::size_t i) const;

    // Bytes held: channels plus offsets (the paper's "buffer size").
    std::size_t size() const { return hitCount() * std::size_t(bytesPerHit()) + c_.offsets.size() * 4; }
    // Channel bytes per hit, offsets excluded.
    int bytesPerHit() const { return layout_.bytesPerHit(); }

    const HitChannels& channels() const { return c_; }

  private:
    int width_ = 0;
    int height_ = 0;
    HitLayout layout_;
    HitChannels c_{{0}, {}, {}, {}, {}, {}};
    std::vector<HitOffset> rows_{0};  // height + 1 entries
    bool wide_ = false;
    std::uint64_t dropped_ = 0;
    int maxHitsPerRay_ = 0;
};

// The same size, layout, offsets and every channel's bits, the dropped count
// and the cap: what one process and a merge over bricks must agree on.
bool bitwiseEqual(const HitBuffer& a, const HitBuffer& b);

}  // namespace isocut
