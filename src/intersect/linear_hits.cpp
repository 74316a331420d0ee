#include "intersect/linear_hits.h"

#include "intersect/ray_cubic.h"

#include <algorithm>

namespace isocut {

LinearSpan linearSpan(const CubeCorners& c, const CubeRay& r)
{
    LinearSpan s;
    openvdb::math::Vec3d P, Q;
    if (!spanSegment(r, P, Q)) return s;
    s.fIn = trilinear(c, P);
    s.fOut = trilinear(c, Q);
    s.valid = true;
    return s;
}

CubeHits linearHits(const LinearSpan& s, const CubeRay& r, double T)
{
    CubeHits out;
    if (!s.valid) return out;
    const bool inIn = s.fIn > T, inOut = s.fOut > T;
    if (inIn == inOut) return out;
    // The sides differ, so fOut != fIn, and |T − fIn| <= |fOut − fIn| holds for
    // the rounded differences too (rounding is monotone): the ratio is in [0, 1].
    const double w = std::clamp((T - s.fIn) / (s.fOut - s.fIn), 0.0, 1.0);
    const double t = std::clamp(r.tIn + w * (r.tOut - r.tIn), r.tIn, r.tOut);
    openvdb::math::Vec3d P, Q;
    spanSegment(r, P, Q);
    out.push({t, P + w * (Q - P), inOut ? HitKind::Enter : HitKind::Exit});
    return out;
}

CubeHits LinearFinder::find(const CubeCorners& c, const CubeRay& r, double T)
{
    if (have_ && r.tIn == tIn_ && r.tOut == tOut_) {
        carried_ += 2;  // same span again, another threshold
    } else if (have_ && r.tIn == tOut_ && last_.valid) {
        openvdb::math::Vec3d P, Q;
        LinearSpan s;
        if (spanSegment(r, P, Q)) {
            s.fIn = last_.fOut;
            s.fOut = trilinear(c, Q);
            s.valid = true;
            ++carried_;
        }
        last_ = s;
    } else {
        last_ = linearSpan(c, r);
    }
    have_ = true;
    tIn_ = r.tIn;
    tOut_ = r.tOut;
    return linearHits(last_, r, T);
}

}  // namespace isocut
