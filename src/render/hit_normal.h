// The gradient at a hit, by the method the scene asks for, in index space:
// the paper's (central differences at the eight corners, interpolated) or the
// analytic gradient of the trilinear interpolant. Computed only for hits that
// are shaded or whose normals are stored.
#pragma once

#include "intersect/normals.h"
#include "render/render_settings.h"
#include "render/surface_hit.h"
#include "render/tree_samples.h"

namespace isocut {

inline openvdb::math::Vec3d indexGradient(SampleReader& samples, NormalMethod method, const SurfaceHit& hit)
{
    if (method == NormalMethod::Paper)
        return blendCornerGradients(samples.cornerGradients(hit.cube), hit.local);
    return trilinearGradient(samples.corners(hit.cube), hit.local);
}

}  // namespace isocut
