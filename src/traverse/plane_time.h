// The one formula for when a ray crosses an axis-aligned plane: the clipper,
// both traversals and every re-entry after a skipped node call this and nothing
// else, so each boundary time is bitwise the same wherever it is computed.
//
// t = (p - o) · (1/d): the exact integer plane coordinate's offset, rounded,
// times the axis's reciprocal, rounded. A product rather than the quotient
// (p - o) / d because a DDA step needs a new boundary time at once (the next
// step's minimum waits for it): a division's latency was most of a step,
// a multiplication is a few cycles. What the traversal's correctness argument
// needs still holds: t is a pure function of p (nothing is accumulated, so
// long rays do not drift) and monotone in p (non-decreasing for d > 0,
// non-increasing for d < 0), because rounding is monotone and so are the
// subtraction and the product with a fixed factor. It is never NaN: where
// 1/d overflows (|d| below about 5.6e-309, denormal) the product could be
// 0 · inf for an origin on the plane, so that axis divides instead (0 / d =
// 0); t may be ±inf, which the comparisons handle.
#pragma once

#include <cmath>
#include <limits>

namespace isocut {

// One axis of a ray: the time it crosses the plane x_a = p. Precondition:
// d != 0.
class AxisTimes {
  public:
    AxisTimes() = default;
    AxisTimes(double o, double d)
        : o_(o), d_(d), inv_(1.0 / d), divide_(!(std::fabs(inv_) <= std::numeric_limits<double>::max()))
    {
    }

    double at(int p) const
    {
        const double s = double(p) - o_;
        return divide_ ? s / d_ : s * inv_;
    }

  private:
    double o_ = 0.0, d_ = 1.0, inv_ = 1.0;
    bool divide_ = false;
};

// The same time for a single plane (tests, one-off queries).
inline double planeTime(int p, double o, double d)
{
    return AxisTimes(o, d).at(p);
}

}  // namespace isocut
