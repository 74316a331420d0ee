// A float image with named channels, for what is not a colour: the depth buffer
// (channel "Z": t along the unit world ray, +infinity where the ray hit
// nothing, DESIGN.md's MAX_DEPTH) and hit counts (channel "Y", so EXR viewers
// show it as a grey image). Rows top first, channels interleaved.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace isocut {

inline constexpr const char* kDepthChannel = "Z";
inline constexpr const char* kHitCountChannel = "Y";

struct FloatImage {
    int width = 0;
    int height = 0;
    int channels = 0;
    std::vector<std::string> channelNames;  // one per channel
    std::vector<float> data;                // width * height * channels

    FloatImage() = default;
    FloatImage(int w, int h, std::vector<std::string> names, float fill = 0.0f)
        : width(w), height(h), channels(int(names.size())), channelNames(std::move(names)),
          data(std::size_t(w) * std::size_t(h) * std::size_t(channels), fill)
    {
    }

    // An all-miss depth buffer and an all-zero hit-count image.
    static FloatImage depth(int w, int h)
    {
        return FloatImage(w, h, {kDepthChannel}, std::numeric_limits<float>::infinity());
    }
    static FloatImage hitCounts(int w, int h) { return FloatImage(w, h, {kHitCountChannel}, 0.0f); }

    std::size_t index(int x, int y, int c = 0) const
    {
        return (std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels) +
               std::size_t(c);
    }
    float& at(int x, int y, int c = 0) { return data[index(x, y, c)]; }
    float at(int x, int y, int c = 0) const { return data[index(x, y, c)]; }

    // The index of the named channel, or -1.
    int channelIndex(const std::string& name) const
    {
        for (int c = 0; c < channels; ++c)
            if (channelNames[std::size_t(c)] == name) return c;
        return -1;
    }
};

}  // namespace isocut
