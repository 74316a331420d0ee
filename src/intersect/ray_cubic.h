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

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>

namespace isocut {

struct RayCubic {
    double c[4] = {0, 0, 0, 0};  // g(u) = c[0] + c[1] u + c[2] u^2 + c[3] u^3
    // g at u = 1 straight from the exit point's trilinear weights, not by
    // Horner: on a face whose values equal T it is exactly 0, as the next
    // cube's c[0] is, so the side at a shared face never depends on rounding.
    double atExit = 0;
    // max |corner - T|: the magnitude every rounding error below is relative to.
    double scale = 0;
    // The tolerances of c[0] and atExit (endTolerance): what makes an end's
    // value "at T", decided alike by the cubes that share the end point.
    // Given value bounds, an end whose side they decide keeps their wider
    // tolerance, which puts it on the same side (rayCubic).
    double tolIn = 0, tolOut = 0;

    double operator()(double u) const { return ((c[3] * u + c[2]) * u + c[1]) * u + c[0]; }
    double derivative(double u) const { return (3 * c[3] * u + 2 * c[2]) * u + c[1]; }

    // Below this, a value of g is indistinguishable from 0: a few ulps of the
    // corner magnitudes, from forming the coefficients and evaluating Horner.
    double tolerance() const;
    // The span is flat (g constant to within rounding) when the non-constant
    // coefficients are all below tolerance().
    bool flat() const;
};

// Which side of T a value of g lies on, for the finders' crossing rules
// (hit.h): values within tol of 0 are AtT, indistinguishable from T, which is
// outside.
enum class Side : std::uint8_t { Outside, AtT, Inside };

inline Side sideOf(double g, double tol)
{
    return g > tol ? Side::Inside : g < -tol ? Side::Outside : Side::AtT;
}

// The tolerance of g at a span end p: 64 ulps of the largest |corner - T|
// among the corners p reads (those of nonzero trilinear weight). p lies on a
// face, edge or corner, and those corners are that face's, edge's or
// corner's, which the neighbouring cube sharing p reads too: both cubes
// compute the same value of g at p (bitwise, see rayCubic) and the same
// tolerance, so they put p on the same side even when it rounds to within a
// few ulps of T (a lattice-corner ray through a face point where F = T).
double endTolerance(const CubeCorners& c, openvdb::math::Vec3d p, double T);

// The range of the corners an end point reads, for finders that ask one
// span about several thresholds: tolerance(T) is endTolerance's.
struct EndRange {
    double lo = 0, hi = 0;
    // The same magnitude RayCubic::tolerance() uses, over the corners read
    // (inline: the linear finder asks it twice per cube).
    double tolerance(double T) const
    {
        return 64 * DBL_EPSILON * std::max(std::abs(lo - T), std::abs(hi - T));
    }
};
EndRange endRange(const CubeCorners& c, openvdb::math::Vec3d p);

// Bounds on every corner value a finder will be given (the volume's values,
// RenderVolume::valueBounds), unknown until set: what the finders'
// setValueBounds keep.
struct CornerBounds {
    EndRange range;
    bool known = false;

    void set(double lo, double hi)
    {
        range = {lo, hi};
        known = lo <= hi;
    }
    const EndRange* get() const { return known ? &range : nullptr; }
};

// g along the segment from entry point P to exit point Q (cube-local).
// bounds: where given, bounds on every corner value (the volume's,
// RenderVolume::valueBounds), whose tolerance is a first guess at each end's
// that decides its side as the end's own would (tolerances grow with the
// range, rounding is monotone); only an end at T within it reads its own
// corners (endTolerance). Without, both ends read theirs.
RayCubic rayCubic(const CubeCorners& c, openvdb::math::Vec3d P, openvdb::math::Vec3d Q, double T,
                  const EndRange* bounds = nullptr);

// The span's segment: entry and exit points clamped into the cube, and
// coordinates within 1e-12 of a face (more for far-off origins: the rounding
// of o + t d) put on it (see the comments below for why). Returns
// false when the span is empty, reversed or not finite (no hits there).
inline bool spanSegment(const CubeRay& r, openvdb::math::Vec3d& P, openvdb::math::Vec3d& Q)
{
    if (!(r.tOut >= r.tIn) || !std::isfinite(r.tIn) || !std::isfinite(r.tOut)) return false;
    // The traversal's tIn and tOut are where the ray meets a face, but o + t d
    // rounds to a few ulps (times the distance travelled) off it. Put such
    // points on the face: a face whose values all equal T must read exactly T
    // (outside), in this cube and in its neighbour, or integer CT data would
    // gain or lose crossings at faces by rounding. 1e-12 of a cube is far
    // below anything visible and above the rounding of rays that travel
    // thousands of cubes. Rays from far away (origins 1e6 cubes off) round by
    // more, a few ulps of |o| + |t d|: the snap grows with that, or the two
    // cubes sharing a face read it on different sides (robustness suite).
    double reach = 0;
    for (int a = 0; a < 3; ++a)
        reach = std::max(reach, std::abs(r.origin[a]) +
                                    std::max(std::abs(r.tIn * r.dir[a]), std::abs(r.tOut * r.dir[a])));
    const double kSnap = std::max(1e-12, 16 * DBL_EPSILON * reach), kHigh = 1 - kSnap;
    // Clamped into the cube (rounding can put o + t d a few ulps outside,
    // where the interpolant would extrapolate), then snapped; selects, not
    // branches: this runs twice per cube on every finder's hot path.
    const auto snap = [&](double v) {
        v = std::clamp(v, 0.0, 1.0);
        v = v < kSnap ? 0.0 : v;
        return v > kHigh ? 1.0 : v;
    };
    double p[6];
    for (int a = 0; a < 3; ++a) {
        p[a] = snap(r.origin[a] + r.tIn * r.dir[a]);
        p[3 + a] = snap(r.origin[a] + r.tOut * r.dir[a]);
    }
    // A non-finite origin or direction leaves a NaN (the clamp and the snap
    // keep every other value in [0, 1]): reject it, as the sum shows.
    const double sum = ((p[0] + p[1]) + (p[2] + p[3])) + (p[4] + p[5]);
    if (!(sum == sum)) return false;
    P = {p[0], p[1], p[2]};
    Q = {p[3], p[4], p[5]};
    return true;
}

}  // namespace isocut
