// What isocut-view opens with no volume given: the paper's Fig. 4, "a cut
// revealing an inner sphere", generated in memory and set up to show what the
// viewer is for. The nested spheres with a larger inner ball
// (kDefaultViewerVolume): the shell and the ball are one iso-surface of that
// field at T = 0, so the ball gets a surface of its own, T = 0.15, above
// every value of the shell (the shell's peak is 0.1). Two surfaces in the
// palette's first two colours: "shell" (T = 0) and "ball". A box corner that
// holds the whole ball is carved out of the shell's surface alone, with caps
// on: the first image shows a cut shell and, inside it, a ball in another
// colour. Two directional lights (a headlight and a fill), seen from above a
// front corner, z up.
#pragma once

#include "scene/scene.h"

namespace isocut {

// The generated volume of the default view (volume/generate_spec.h).
inline constexpr const char* kDefaultViewerVolume = "nested:res=128,inner=0.35";

// The scene; width x height is the image size (the viewer's default 512).
Scene defaultViewerScene(int width = 512, int height = 512);

}  // namespace isocut
