// The least a first-hit cast through isocut's traversal can do: every pixel's
// ray set up as castImage sets it up (its bounds, clip, DDA start), walked to
// its first transverse cube, that cube's corners read, and the cube's entry
// depth written: no finder, no normal, no shading. A real first hit lies in
// that cube or beyond it, so any cast image over the same rays, finder and
// shading aside, takes at least this long. The mesh-route suite times it
// beside Embree's frames to show how much of the budget a target such as
// "cast ≤ 1.5× Embree" leaves for everything but the walk.
//
// walkToFirstHit goes on to the first hit a finder reports, with the same
// rays and writing only its depth: against it, the cast image's own work per
// pixel (its cut, its shader, its pixel writes) shows.
#pragma once

#include "image/float_image.h"
#include "render/render_settings.h"

namespace isocut {

struct Camera;
class RenderVolume;

// The depth of each pixel's first transverse cube (+inf where its ray meets
// none), through traversal (Auto: the cast image's choice, auto_traversal.h).
FloatImage walkToFirstCube(const RenderVolume& volume, const Camera& camera,
                           TraversalKind traversal = TraversalKind::Auto);

// The depth of each pixel's first hit through finder that is not a touch
// (the hit a cast image without cuts shows; +inf where none).
FloatImage walkToFirstHit(const RenderVolume& volume, const Camera& camera, const HitFinder& finder,
                          TraversalKind traversal = TraversalKind::Auto);

}  // namespace isocut
