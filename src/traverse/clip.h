// Ray–box clipping against a box of cubes: the slab test, written for the
// inputs that break the textbook version. Both traversals start here, and a ray
// that misses costs three reciprocals and a few multiply-compares.
//
// - A zero direction component (+0 or -0) is decided explicitly, never by
//   dividing: the ray is inside that slab when the cell it rests in along that
//   axis (restingCell) lies in the box. Cells are half-open there, [c, c + 1),
//   except at the upper face of the domain, which belongs to the domain's last
//   cell: the domain is a closed box, so a ray lying in its plane x = hi + 1
//   sees the cubes below it just as one lying in x = lo sees the cubes above.
//   The domain, not the box, decides that (a traversal may clip to a smaller
//   box, the hierarchical one to the mask's active box), so the result of a
//   traversal never depends on how large a box it was clipped to.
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

// The cell, along an axis the ray does not move on, that holds the ray's
// coordinate o there: floor(o), except that the domain's upper face o =
// domainHi + 1 belongs to the last cell. A double, so that any finite o can be
// compared with a box before it is known to fit an int.
inline double restingCell(double o, int domainHi)
{
    return o == double(domainHi) + 1.0 ? double(domainHi) : std::floor(o);
}

// Clips to box, a box of cubes inside domain (the cubes whose corners all
// lie in the volume: the box whose upper faces are closed).
inline RaySegment clipRay(const IndexRay& ray, const CubeBox& box, const CubeBox& domain, double tMin = 0.0,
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
            const double c = restingCell(o, domain.hi[a]);
            if (!(double(box.lo[a]) <= c && c <= double(box.hi[a]))) return miss;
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

// A box that is its own domain (the flat traversal's CubeBits box).
inline RaySegment clipRay(const IndexRay& ray, const CubeBox& box, double tMin = 0.0,
                          double tMax = std::numeric_limits<double>::infinity())
{
    return clipRay(ray, box, box, tMin, tMax);
}

}  // namespace isocut
