// What isocut-view opens with no volume given: the embedded nested spheres
// (the paper's Fig. 4, generated in memory) set up to show what the viewer is
// for. Two surfaces in the palette's first two colours: T = 0, the paper's
// spheres (the shell's two faces and the inner ball), and T = 0.05, a thinner
// layer inside each of those solids, so the caps show the shell and the ball
// in two colours. A box corner is carved away at the centre (three carve
// planes, one region, the octant facing the default eye) with caps on, so the
// first image already shows a cut and what lies under it. Two directional
// lights (a headlight and a fill), seen from above a front corner, z up.
#pragma once

#include "scene/scene.h"

namespace isocut {

// The scene; width x height is the image size (the viewer's default 512).
Scene defaultViewerScene(int width = 512, int height = 512);

}  // namespace isocut
