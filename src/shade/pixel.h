// From intensity to pixel, one way for every path. The intersection buffer
// stores a hit's intensity as one byte (the paper's I(i,j)); extraction from the
// buffer and a direct cast must give bit-identical pixels, so both go through
// the byte: pixel = shadePixel(surfaceColour, quantizeIntensity(I)).
//
//   pixel channel = round(s × q / 255),   s = the surface colour channel as a byte, q = the intensity byte
//
// i.e. surfaceColour × I with both rounded to bytes. It is integer arithmetic,
// so no compiler flag or FMA contraction can make two paths disagree.
#pragma once

#include "shade/rgb.h"

#include <cstdint>

namespace isocut {

// Round to the nearest of the 256 levels 0/255 ... 255/255; below 0 (and NaN)
// gives 0, above 1 gives 255. |dequantize(quantize(I)) − I| <= 0.5/255 in [0, 1].
inline std::uint8_t quantizeIntensity(float intensity)
{
    return toByte(intensity);
}

inline float dequantizeIntensity(std::uint8_t q)
{
    return q / 255.0f;
}

inline std::uint8_t scaleByte(std::uint8_t s, std::uint8_t q)
{
    // (x + 127) / 255 rounds x / 255 to nearest; x = s q never sits on a half.
    return static_cast<std::uint8_t>((unsigned(s) * unsigned(q) + 127u) / 255u);
}

inline Rgb8 shadePixel(Rgb8 surface, std::uint8_t q)
{
    return {scaleByte(surface.r, q), scaleByte(surface.g, q), scaleByte(surface.b, q)};
}

inline Rgb8 shadePixel(Rgb surface, std::uint8_t q)
{
    return shadePixel(toRgb8(surface), q);
}

}  // namespace isocut
