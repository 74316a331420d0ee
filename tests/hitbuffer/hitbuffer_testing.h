// Random per-pixel hit lists for the hit buffer tests: what a renderer would
// hand the builder, kept beside the buffer as the reference to read back.
#pragma once

#include "hitbuffer/hit_buffer.h"

#include <algorithm>
#include <random>
#include <vector>

namespace isocut::testing {

using PixelHits = std::vector<std::vector<HitSample>>;  // [pixel] → hits in depth order

inline PixelHits randomHits(int width, int height, HitLayout layout, std::mt19937& rng, int maxPerPixel = 6)
{
    std::uniform_int_distribution<int> count(0, maxPerPixel), byte(0, 255), surface(0, 63), crossing(0, 2);
    std::uniform_real_distribution<float> depth(0.0f, 100.0f);
    std::uniform_int_distribution<std::uint32_t> word;
    PixelHits px(std::size_t(width) * std::size_t(height));
    for (auto& hits : px) {
        hits.resize(std::size_t(count(rng)));
        for (auto& h : hits) {
            h.depth = depth(rng);
            if (layout.has(Channel::Intensity)) h.intensity = std::uint8_t(byte(rng));
            if (layout.has(Channel::Normal)) h.normal = word(rng);
            if (layout.has(Channel::SurfaceKind)) {
                h.surface = surface(rng);
                h.crossing = Crossing(crossing(rng));
            }
            if (layout.has(Channel::Texture)) h.texture = std::uint16_t(word(rng));
        }
        std::stable_sort(hits.begin(), hits.end(),
                         [](const HitSample& a, const HitSample& b) { return a.depth < b.depth; });
    }
    return px;
}

}  // namespace isocut::testing
