// Properties of whole images: camera rays carried from world to index space
// (far-off origins, anisotropic spacing, the eye inside the volume), the cast
// image's depth and hit-count buffers, and cuts.
//
//  - castImage agrees with a RayTracer run on the same index rays: depth is
//    the first crossing's t (as float) or +inf, hit counts are the crossings;
//    depth is finite or +inf, never NaN, for every finder and traversal.
//  - Cut depth buffers: near/far and the carved intervals are finite or ±inf,
//    never NaN, and CutDepthBuffers equals CutView::ray bitwise.
//  - A cut never shows a hit outside the kept region, and shows every hit
//    clearly inside it: with X the hit's world point, visible(t) holds when
//    every keep plane has (X-P)·N > tol and no carve region holds X with
//    margin tol, and fails when a keep plane has (X-P)·N < -tol or a carve
//    region holds X with margin tol; tol = 1e-5 (1 + t) world units (the
//    buffers are float).
#pragma once

#include "hard_fields.h"

#include "camera/camera.h"
#include "cut/cut_set.h"

#include <cstdint>
#include <string>
#include <vector>

namespace isocut::robustness {

struct ViewStats {
    std::uint64_t rays = 0;
    std::uint64_t hits = 0;
    std::uint64_t shown = 0;   // hits a cut kept
    std::uint64_t hidden = 0;  // hits a cut removed
};

// "" or what failed (with the camera and pixel).
std::string checkCastImage(const HardField& field, const Camera& camera, ViewStats& stats);
std::string checkCut(const HardField& field, const Camera& camera, const std::vector<CutPlane>& planes,
                     ViewStats& stats);

std::string describe(const Camera& camera);
std::string describe(const std::vector<CutPlane>& planes);

}  // namespace isocut::robustness
