// A ray in a grid's index space: origin + t * dir, dir NOT normalised (the
// camera's world→index map keeps t the world distance, see camera/ray.h). This
// is what both traversals and the clipper take.
//
// Why not openvdb::math::Ray: its valid() drops segments shorter than 1e-5
// (corner grazes) and setTimes asserts t0 > 0. Why not camera's isocut::Ray:
// that one is GLM (camera/viewer side); the traversal uses OpenVDB's cheap
// math::Vec3 and must not see GLM. The renderer converts once per ray.
#pragma once

#include <openvdb/math/Vec3.h>

namespace isocut {

struct IndexRay {
    openvdb::math::Vec3d origin{0.0, 0.0, 0.0};
    openvdb::math::Vec3d dir{0.0, 0.0, 1.0};

    openvdb::math::Vec3d at(double t) const { return origin + dir * t; }
};

}  // namespace isocut
