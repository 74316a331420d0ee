// Colours as shade/ hands them to the image: Rgb is linear-in-the-file float
// colour in [0, 1] (surface colours, colour-map entries), Rgb8 the byte triple a
// PNG pixel stores. Values are stored as given: no gamma is applied anywhere, so
// a colour written as 0.5 reaches the file as 128.
#pragma once

#include <cstdint>

namespace isocut {

struct Rgb {
    float r = 0.0f, g = 0.0f, b = 0.0f;

    bool operator==(const Rgb&) const = default;
};

struct Rgb8 {
    std::uint8_t r = 0, g = 0, b = 0;

    bool operator==(const Rgb8&) const = default;
};

// Rec. 709 luminance weights (they sum to 1, so white has luminance 1). Light
// colours are folded into the scalar intensity through this.
inline float luminance(Rgb c)
{
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// One channel in [0, 1] to a byte, rounding to nearest; out-of-range values
// clamp and NaN becomes 0, so no input makes an undefined byte.
inline std::uint8_t toByte(float v)
{
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return static_cast<std::uint8_t>(v * 255.0f + 0.5f);
}

inline Rgb8 toRgb8(Rgb c)
{
    return {toByte(c.r), toByte(c.g), toByte(c.b)};
}

inline Rgb toRgb(Rgb8 c)
{
    return {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f};
}

}  // namespace isocut
