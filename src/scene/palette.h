// The default surface colours: surface i of a scene or of -T flags that names
// no colour gets surfaceColour(i). The one definition the scene parser,
// isocut-render's and isocut-view's flags and saved scenes all read, so a skin
// and a bone surface differ the same way wherever they are shown.
#pragma once

#include "util/limits.h"

#include <glm/vec3.hpp>

#include <array>
#include <cstddef>

namespace isocut {

// Ivory first (the colour a single surface always had), then hues far apart.
inline const std::array<glm::dvec3, 8> kSurfacePalette{{
    {0.90, 0.85, 0.75},
    {0.85, 0.35, 0.30},
    {0.35, 0.60, 0.90},
    {0.45, 0.80, 0.40},
    {0.95, 0.75, 0.25},
    {0.70, 0.45, 0.85},
    {0.30, 0.80, 0.80},
    {0.90, 0.50, 0.70},
}};

// Past the table the hues repeat, each round darker, so all kMaxSurfaces
// colours stay distinct.
inline glm::dvec3 surfaceColour(std::size_t surface)
{
    const std::size_t round = (surface / kSurfacePalette.size()) % (std::size_t(kMaxSurfaces) / 8);
    return kSurfacePalette[surface % kSurfacePalette.size()] * (1.0 - 0.1 * double(round));
}

}  // namespace isocut
