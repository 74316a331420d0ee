// Whether two renderers drew the same surface with the same camera, from
// their depth images (+inf where a ray hit nothing): the fraction of pixels
// where one hit and the other did not (silhouette pixels, where the mesh's
// edges and the trilinear surface part by a fraction of a voxel), and how far
// apart the first-hit depths are where both hit. The mesh-route suite prints
// it beside its timings, so a ratio is never read between different pictures.
#pragma once

#include "image/float_image.h"

namespace isocut {

struct FrameAgreement {
    double coverageMismatch = 0;  // fraction of all pixels
    double medianDepthDiff = 0;   // |a − b| over the pixels both hit, world units
    double p99DepthDiff = 0;
    long long bothHit = 0;
};

// a and b must have the same size.
FrameAgreement compareDepths(const FloatImage& a, const FloatImage& b);

}  // namespace isocut
