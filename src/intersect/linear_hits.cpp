#include "intersect/linear_hits.h"

#include "intersect/ray_cubic.h"

#include <algorithm>

namespace isocut {
namespace {

// trilinear() with each interpolation step exact at 1 as well as at 0
// (a + 1 * (b - a) can round off b). Entry and exit points lie on faces
// (spanSegment snaps them there), so the cube on either side of a face then
// computes the same bilinear formula from the same four corners and reads the
// face bitwise the same: the sides F > T that the next cube starts from agree
// with the ones this cube ended on, even for values at T (robustness suite).
[[gnu::always_inline]] inline double faceExactTrilinear(const CubeCorners& c, const openvdb::math::Vec3d& p)
{
    const auto lerp = [](double a, double b, double x) { return x == 1.0 ? b : a + x * (b - a); };
    const double x = p.x(), y = p.y(), z = p.z();
    const double e00 = lerp(c.v[0], c.v[1], x), e10 = lerp(c.v[2], c.v[3], x);
    const double e01 = lerp(c.v[4], c.v[5], x), e11 = lerp(c.v[6], c.v[7], x);
    return lerp(lerp(e00, e10, y), lerp(e01, e11, y), z);
}

// The crossing between two ends whose sides are known.
CubeHits crossing(Side in, Side outSide, double fIn, double fOut, const openvdb::math::Vec3d& pIn,
                  const openvdb::math::Vec3d& pOut, const CubeRay& r, double T)
{
    CubeHits out;
    if ((in == Side::Inside) == (outSide == Side::Inside)) return out;
    // The sides differ, so fOut != fIn, and |T − fIn| <= |fOut − fIn| holds for
    // the rounded differences too (rounding is monotone): the ratio is in [0, 1].
    const double w = in == Side::AtT        ? 0.0
                     : outSide == Side::AtT ? 1.0
                                            : std::clamp((T - fIn) / (fOut - fIn), 0.0, 1.0);
    const double t = std::clamp(r.tIn + w * (r.tOut - r.tIn), r.tIn, r.tOut);
    out.push({t, pIn + w * (pOut - pIn), outSide == Side::Inside ? HitKind::Enter : HitKind::Exit});
    return out;
}

// All eight corners' range: a superset of any end's (endRange).
[[gnu::always_inline]] inline EndRange cubeRange(const CubeCorners& c)
{
    return {double(c.min()), double(c.max())};
}

}  // namespace

LinearSpan linearSpan(const CubeCorners& c, const CubeRay& r)
{
    LinearSpan s;
    if (!spanSegment(r, s.in, s.out)) return s;
    s.fIn = faceExactTrilinear(c, s.in);
    s.fOut = faceExactTrilinear(c, s.out);
    s.rangeIn = endRange(c, s.in);
    s.rangeOut = endRange(c, s.out);
    s.valid = true;
    return s;
}

CubeHits linearHits(const LinearSpan& s, const CubeRay& r, double T)
{
    if (!s.valid) return {};
    // Sides as the exact finder reads the ends (hit.h): an end at T within
    // rounding is outside, and a crossing next to it lies exactly on it.
    const Side in = sideOf(s.fIn - T, s.rangeIn.tolerance(T));
    const Side outSide = sideOf(s.fOut - T, s.rangeOut.tolerance(T));
    return crossing(in, outSide, s.fIn, s.fOut, s.in, s.out, r, T);
}

Side LinearFinder::refinedSide(End& e, double g, double T)
{
    // The tolerance grows with the range (it is 64 ulps of its larger
    // distance from T, and rounding is monotone), so a value beyond the
    // wider range's tolerance (the cube's, or the volume's bounds) is beyond
    // the end's own: only a value within it reads the end's own corners.
    e.range = endRange(corners_[e.slot], e.point);
    e.exact = true;
    return sideOf(g, e.range.tolerance(T));
}

CubeHits LinearFinder::find(const CubeCorners& c, const CubeRay& r, double T)
{
    if (have_ && r.tIn == tIn_ && r.tOut == tOut_) {
        carried_ += 2;  // same span again, another threshold
    } else {
        const bool carry = have_ && r.tIn == tOut_ && valid_;
        valid_ = spanSegment(r, in_, out_);
        if (valid_) {
            const EndRange range = bounds_.known ? bounds_.range : cubeRange(c);
            int slot = 0;
            if (carry) {
                entry_ = exit_;
                ++carried_;
                slot = entry_.slot ^ 1;  // keep the entry's corners
            } else {
                entry_.f = faceExactTrilinear(c, in_);
                entry_.point = in_;
                entry_.range = range;
                entry_.slot = slot;
                entry_.exact = false;
            }
            corners_[slot] = c;
            exit_.f = faceExactTrilinear(c, out_);
            exit_.point = out_;
            exit_.range = range;
            exit_.slot = slot;
            exit_.exact = false;
        }
    }
    have_ = true;
    tIn_ = r.tIn;
    tOut_ = r.tOut;
    if (!valid_) return {};
    const Side in = side(entry_, T);
    const Side out = side(exit_, T);
    return crossing(in, out, entry_.f, exit_.f, in_, out_, r, T);
}

}  // namespace isocut
