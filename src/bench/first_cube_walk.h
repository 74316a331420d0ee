// The least a first-hit cast through isocut's traversal can do: every pixel's
// ray set up as castImage sets it up (its bounds, clip, DDA start), walked to
// its first transverse cube, that cube's corners read, and the cube's entry
// depth written: no finder, no normal, no shading. A real first hit lies in
// that cube or beyond it, so any cast image over the same rays, finder and
// shading aside, takes at least this long. The mesh-route suite times it
// beside Embree's frames to show how much of the budget a target such as
// "cast ≤ 1.5× Embree" leaves for everything but the walk.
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

}  // namespace isocut
