// Ray–box clipping against a box of cubes: the slab test, written for the
// inputs that break the textbook version. Both traversals start here, and a ray
// that misses costs three reciprocals and a few multiply-compares.
//
// - A zero direction component (+0 or -0) is decided explicitly, never by
//   dividing: the ray is inside that slab when lo <= o < hi + 1 and misses
//   otherwise. The upper face is excluded on purpose: the traversal's cells are
//   half-open along an axis the ray does not move on (cell = floor(o)), so a ray
//   lying in the plane x = hi + 1 belongs to no cube of the box, and the result
//   of a traversal never depends on how large a box it was clipped to.
// - Every slab time comes from planeTime (plane_time.h), the same formula the
//   traversals use for cell boundaries, so tEnter is bitwise the entry time of
//   the first cube (see ray_cells.h).
// - A non-finite origin or direction, or a zero direction, is a miss.
// - The segment is half-open, [tEnter, tExit): a ray touching the box only at
//   an edge or corner (tEnter == tExit) misses. tEnter is clamped to tMin
//   (a ray starting inside the box starts at tMin), tExit to tMax; times beyond
//   the double range (denormal directions) are clamped to ±DBL_MAX so no
//   infinity reaches a visitor.
#pragma once

#include <cmath>
#include <limits>

#include "traverse/cube_box.h"
#include "traverse/plane_time.h"
#include "traverse/ray.h"

namespace isocut {

struct RaySegment {
    double tEnter = 0.0;
    double tExit = 0.0;

    bool hit() const { return tEnter < tExit; }
};

inline RaySegment clipRay(const IndexRay& ray, const CubeBox& box, double tMin = 0.0,
                          double tMax = std::numeric_limits<double>::infinity())
{
    constexpr RaySegment miss{0.0, 0.0};
    if (box.empty()) return miss;
    double t0 = tMin > -std::numeric_limits<double>::max() ? tMin : -std::numeric_limits<double>::max();
    double t1 = tMax < std::numeric_limits<double>::max() ? tMax : std::numeric_limits<double>::max();
    bool moving = false;
    for (int a = 0; a < 3; ++a) {
        const double o = ray.origin[a];
        const double d = ray.dir[a];
        if (!std::isfinite(o) || !std::isfinite(d)) return miss;
        if (d == 0.0) {
            if (!(double(box.lo[a]) <= o && o < double(box.hi[a]) + 1.0)) return miss;
            continue;
        }
        moving = true;
        const AxisTimes times(o, d);
        const double tLo = times.at(box.lo[a]);
        const double tHi = times.at(box.hi[a] + 1);
        const double tNear = d > 0.0 ? tLo : tHi;
        const double tFar = d > 0.0 ? tHi : tLo;
        if (tNear > t0) t0 = tNear;
        if (tFar < t1) t1 = tFar;
    }
    if (!moving || !(t0 < t1)) return miss;
    return RaySegment{t0, t1};
}

}  // namespace isocut
