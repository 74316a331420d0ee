// The paper's "cast image": one ray per pixel, stopped at the first visible
// hit, shaded there. Cut planes given here are applied while casting (the
// first hit that the cut keeps is shown), which is what extraction from the
// intersection buffer must reproduce exactly.
//
// Only the effects asked for are computed: without shading no normal is ever
// evaluated; without a texture no texture sample is taken; without a hit-count
// output the ray stops at its first visible hit.
#pragma once

#include "camera/camera.h"
#include "image/float_image.h"
#include "image/rgb8_image.h"
#include "render/render_settings.h"
#include "shade/blinn_phong.h"
#include "shade/colour_map.h"
#include "shade/light.h"
#include "shade/rgb.h"
#include "traverse/traversal_counters.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace isocut {

class RenderVolume;
struct DenseSamples;

struct SurfaceLook {
    Rgb colour{0.9f, 0.85f, 0.8f};
    float opacity = 1.0f;
};

// A second field mapped onto the surfaces through a colour map (the paper's
// temperature on a pressure surface): sampled trilinearly at the hit's world
// point. The samples' index space is the density's unless worldToIndex says.
struct TextureMap {
    const DenseSamples* samples = nullptr;
    glm::dmat4 worldToIndex{1.0};
    ColourMapId map{};
    float lo = 0, hi = 1;
};

struct CastOptions {
    HitFinder finder;
    TraversalKind traversal = TraversalKind::Auto;
    NormalMethod normals = NormalMethod::Paper;
    bool shading = true;
    Lighting lighting;
    Material material;
    std::vector<SurfaceLook> looks;  // per surface; missing entries use the default look
    Rgb8 background{0, 0, 0};
    std::optional<TextureMap> texture;
    bool depth = false;     // fill CastImage::depth
    bool hitCount = false;  // fill CastImage::hitCount (traces every hit)
};

struct CastStats {
    std::uint64_t rays = 0;
    std::uint64_t hits = 0;  // hits found (all of them when counting, else the shown ones)
    // Work done for effects, so a test can see that an effect not asked for
    // costs nothing: normals evaluated, texture samples taken.
    std::uint64_t normals = 0;
    std::uint64_t textureLookups = 0;
    TraversalCounters traversal;
    TraversalKind traversalUsed = TraversalKind::Flat;
    double seconds = 0;
};

struct CastImage {
    Rgb8Image colour;     // y = 0 the top row
    FloatImage depth;     // t of the shown hit, +inf for none (empty unless asked)
    FloatImage hitCount;  // hits along each ray, before cuts (empty unless asked)
    CastStats stats;
};

// Auto → Flat or Hierarchical from statistics of the union mask.
TraversalKind resolveTraversal(const RenderVolume& volume, TraversalKind requested);

CastImage castImage(const RenderVolume& volume, const Camera& camera, const CastOptions& options);

}  // namespace isocut
