// Small helpers the suites share: cast options for the common settings and
// a timed cast. Internal to src/bench.
#pragma once

#include "bench/timing.h"
#include "render/cast_image.h"

#include <functional>

namespace isocut {

// The paper's settings: its linear span test, its normals, one light at the
// eye's side, shading on.
CastOptions paperCast(const std::string& finder = "linear", TraversalKind t = TraversalKind::Auto);

// A function that casts once (for timeSideBySide); the result of the last
// call is kept in *last when given.
std::function<void()> caster(const RenderVolume& volume, const Camera& camera, CastOptions options,
                             CastStats* last = nullptr);

}  // namespace isocut
