// The intersection buffer (paper §4, Fig. 5): every hit of every pixel's ray,
// in depth order, so that any cut becomes an image by comparisons alone.
//
// Structure of arrays: offsets[p] .. offsets[p + 1] are pixel p's hits (pixel
// p = y * width + x, y = 0 the top row) in flat per-channel arrays; channels
// the layout leaves out are empty. Build one with HitBufferBuilder (parallel,
// hitbuffer/hit_buffer_builder.h) or load one (hitbuffer/ibuf_file.h).
#pragma once

#include "hitbuffer/hit_layout.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace isocut {

// The raw arrays, as the builder and the loader produce them.
struct HitChannels {
    std::vector<std::uint32_t> offsets;  // pixelCount + 1 entries, offsets[0] = 0
    std::vector<float> depth;
    std::vector<std::uint8_t> intensity;
    std::vector<std::uint32_t> normal;
    std::vector<std::uint8_t> surfaceKind;
    std::vector<std::uint16_t> texture;
};

class HitBuffer {
  public:
    HitBuffer() = default;

    // Checks that the arrays form a buffer: offsets of width*height+1 entries,
    // non-decreasing from 0 to the hit count, every present channel that long,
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

    std::uint32_t begin(std::size_t pixel) const { return c_.offsets[pixel]; }
    std::uint32_t end(std::size_t pixel) const { return c_.offsets[pixel + 1]; }
    std::uint32_t count(std::size_t pixel) const { return end(pixel) - begin(pixel); }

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
    std::uint64_t dropped_ = 0;
    int maxHitsPerRay_ = 0;
};

// The same size, layout, offsets and every channel's bits, the dropped count
// and the cap: what one process and a merge over bricks must agree on.
bool bitwiseEqual(const HitBuffer& a, const HitBuffer& b);

}  // namespace isocut
