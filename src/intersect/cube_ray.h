// One ray's span through one cube, as the traversal hands it over: the ray in
// cube-local coordinates (the caller subtracts the cube's index from the
// index-space origin) with its unnormalised index-space direction, and the
// parameter interval [tIn, tOut] where it is inside the cube.
//
// Hit finders report t on this same parameter, so hits from consecutive cubes
// sort by t along the whole ray.
#pragma once

#include <openvdb/math/Vec3.h>

#include <algorithm>

namespace isocut {

struct CubeRay {
    openvdb::math::Vec3d origin;  // cube-local: the cube is [0,1]^3
    openvdb::math::Vec3d dir;     // index space, not normalised
    double tIn = 0, tOut = 0;

    openvdb::math::Vec3d at(double t) const { return origin + t * dir; }

    // at(t) clamped into the cube: entry and exit points computed from t carry
    // rounding that can put them a few ulps outside, where the trilinear
    // interpolant would extrapolate.
    openvdb::math::Vec3d clampedAt(double t) const
    {
        const openvdb::math::Vec3d p = at(t);
        return {std::clamp(p.x(), 0.0, 1.0), std::clamp(p.y(), 0.0, 1.0), std::clamp(p.z(), 0.0, 1.0)};
    }
};

}  // namespace isocut
