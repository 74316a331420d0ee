// The one formula for when a ray crosses an axis-aligned plane: the clipper,
// both traversals and every re-entry after a skipped node call this and nothing
// else, so each boundary time is bitwise the same wherever it is computed.
//
// t = (p - o) / d, a correctly rounded division of the exact integer plane
// coordinate's offset. It is monotone in p (non-decreasing for d > 0,
// non-increasing for d < 0), which is all the traversal's correctness argument
// needs (see ray_cells.h). It is never NaN for d != 0 (0 / d = 0), and may be
// ±inf for denormal d, which the comparisons handle. No 1/d is precomputed:
// 1/denormal is inf and 0 * inf would be NaN for an origin on the plane, and
// accumulating t += 1/|d| per step drifts over long rays.
#pragma once

namespace isocut {

// Precondition: d != 0.
inline double planeTime(int p, double o, double d)
{
    return (double(p) - o) / d;
}

}  // namespace isocut
