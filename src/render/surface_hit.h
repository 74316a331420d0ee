// One ray–surface hit as the renderer sees it: where along the ray, which
// surface, whether the ray enters or leaves that surface's solid there, and
// the cube and cube-local point (so normals and texture can be computed later,
// only for the hits that need them).
#pragma once

#include "intersect/hit.h"

#include <openvdb/math/Vec3.h>

#include <algorithm>
#include <array>
#include <vector>

namespace isocut {

struct SurfaceHit {
    double t = 0;  // along the ray's own parameter (world distance for camera rays)
    int surface = 0;
    HitKind kind = HitKind::Enter;
    std::array<int, 3> cube{0, 0, 0};
    openvdb::math::Vec3d local;  // cube-local point in [0,1]^3

    openvdb::math::Vec3d indexPoint() const
    {
        return local + openvdb::math::Vec3d(cube[0], cube[1], cube[2]);
    }
};

// The order of one cube's hits of several surfaces, gathered surface by
// surface: by t, then by surface. RayTracer::trace() and the lanes
// (render/visit_lanes.h) both sort with this, so their hits agree bit for bit.
inline void sortCubeHits(std::vector<SurfaceHit>& hits)
{
    std::sort(hits.begin(), hits.end(), [](const SurfaceHit& a, const SurfaceHit& b) {
        return a.t < b.t || (a.t == b.t && a.surface < b.surface);
    });
}

}  // namespace isocut
