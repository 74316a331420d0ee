// Colour maps for texturing a surface by a second field (the scene's
// effects.texture): a value is mapped to t in [0, 1] through a [lo, hi] range,
// and t to a colour through a 256-entry table, interpolating linearly between
// neighbouring entries (t = k/255 gives entry k exactly).
//
//   viridis   matplotlib's published 256-entry table (van der Walt & Smith, CC0)
//   gray      black to white, linear: entry k = k/255
//   hot       matplotlib's "hot" segments: black-red to red, yellow, white
//   coolwarm  Moreland's diverging map (CoolWarmFloat33, as matplotlib uses it)
//
// Every input gives a colour: t and values are clamped, NaN maps to the low end.
#pragma once

#include "shade/rgb.h"

#include <array>
#include <string_view>

namespace isocut {

enum class ColourMapId { Viridis, Gray, Hot, Coolwarm };

inline constexpr std::array<ColourMapId, 4> kColourMaps{ColourMapId::Viridis, ColourMapId::Gray,
                                                        ColourMapId::Hot, ColourMapId::Coolwarm};

// The scene file's names (TextureSpec::colormap): viridis gray hot coolwarm.
// Throws isocut::Error naming the unknown name and listing the valid ones.
ColourMapId parseColourMap(std::string_view name);
std::string_view colourMapName(ColourMapId id);

using ColourTable = std::array<Rgb, 256>;
const ColourTable& colourTable(ColourMapId id);

// t outside [0, 1] clamps; NaN gives the t = 0 colour.
Rgb colourMap(ColourMapId id, float t01);

// Maps a field value to t: lo → 0, hi → 1, linear between, clamped. lo > hi
// reverses the map; lo == hi is a step (values above lo → 1). NaN → 0.
struct ValueRange {
    float lo = 0.0f;
    float hi = 1.0f;

    float toUnit(float value) const
    {
        float t;
        if (hi == lo)
            t = value > lo ? 1.0f : 0.0f;
        else
            t = (value - lo) / (hi - lo);
        if (!(t > 0.0f)) return 0.0f;
        return t < 1.0f ? t : 1.0f;
    }

    bool operator==(const ValueRange&) const = default;
};

inline Rgb colourMap(ColourMapId id, ValueRange range, float value)
{
    return colourMap(id, range.toUnit(value));
}

}  // namespace isocut
