// The trilinear interpolant along a ray's span through a cube, minus the
// threshold: g(u) = F(P + u (Q - P)) - T, a cubic in u in [0, 1], where P and Q
// are the (clamped) entry and exit points. The exact and sampled finders work
// on it.
//
// Why u and not t: the direction is unnormalised and may have components of
// 1e-30 or 0, so t spans can be anything from 1e-30 to 1e30. On [0, 1] the
// coefficients are bounded by the corner values and the tolerances below mean
// the same thing in every cube. T is subtracted from every corner before any
// arithmetic, so values of 1000.0001 against T = 1000.00015 keep their
// difference exactly (Sterbenz) instead of losing it in 1000's rounding.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/cube_ray.h"

#include <openvdb/math/Vec3.h>

namespace isocut {

struct RayCubic {
    double c[4] = {0, 0, 0, 0};  // g(u) = c[0] + c[1] u + c[2] u^2 + c[3] u^3
    // g at u = 1 straight from the exit point's trilinear weights, not by
    // Horner: on a face whose values equal T it is exactly 0, as the next
    // cube's c[0] is, so the side at a shared face never depends on rounding.
    double atExit = 0;
    // max |corner - T|: the magnitude every rounding error below is relative to.
    double scale = 0;

    double operator()(double u) const { return ((c[3] * u + c[2]) * u + c[1]) * u + c[0]; }
    double derivative(double u) const { return (3 * c[3] * u + 2 * c[2]) * u + c[1]; }

    // Below this, a value of g is indistinguishable from 0: a few ulps of the
    // corner magnitudes, from forming the coefficients and evaluating Horner.
    double tolerance() const;
    // The span is flat (g constant to within rounding) when the non-constant
    // coefficients are all below tolerance().
    bool flat() const;
};

// g along the segment from entry point P to exit point Q (cube-local).
RayCubic rayCubic(const CubeCorners& c, openvdb::math::Vec3d P, openvdb::math::Vec3d Q, double T);

// The span's segment: entry and exit points clamped into the cube, and
// coordinates within 1e-12 of a face (more for far-off origins: the rounding
// of o + t d) put on it (see the .cpp for why). Returns
// false when the span is empty, reversed or not finite (no hits there).
bool spanSegment(const CubeRay& r, openvdb::math::Vec3d& P, openvdb::math::Vec3d& Q);

}  // namespace isocut
