// Compiled once per Highway target, as cut/row_kernels.cpp is.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "intersect/linear_lanes.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "intersect/linear_lanes.h"

#include <algorithm>
#include <cfloat>
#include <limits>

#ifndef ISOCUT_LINEAR_LANES_ARRAYS
#define ISOCUT_LINEAR_LANES_ARRAYS
namespace isocut::lanes {
// The batch's arrays, for the kernel of each target.
struct Arrays {
    const float* c[8];
    const double *o[3], *d[3], *tIn, *tOut;
    std::uint8_t *result, *enter;
    double *t, *p[3];
    std::size_t n;
};
}  // namespace isocut::lanes
#endif

HWY_BEFORE_NAMESPACE();
namespace isocut::lanes {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// faceExactTrilinear's step (linear_hits.cpp): exact at 1 as well as at 0.
HWY_INLINE V lerp(D d, V a, V b, V x)
{
    return hn::IfThenElse(hn::Eq(x, hn::Set(d, 1.0)), b, hn::Add(a, hn::Mul(x, hn::Sub(b, a))));
}

// std::clamp(v, 0, 1): v < 0 ? 0 : 1 < v ? 1 : v.
HWY_INLINE V clamp01(D d, V v)
{
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
    return hn::IfThenElse(hn::Lt(v, zero), zero, hn::IfThenElse(hn::Lt(one, v), one, v));
}

// std::max(a, b) as the scalar code has it: a < b ? b : a.
HWY_INLINE V maxOf(V a, V b)
{
    return hn::IfThenElse(hn::Lt(a, b), b, a);
}

void TestSpans(const Arrays& k, double T, double tolerance)
{
    const D d;
    const hn::Rebind<float, D> df;
    const std::size_t N = hn::Lanes(d);
    const V vT = hn::Set(d, T), tol = hn::Set(d, tolerance), negTol = hn::Set(d, -tolerance);
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
    const V minSnap = hn::Set(d, 1e-12), epsilon16 = hn::Set(d, 16 * DBL_EPSILON);
    std::size_t i = 0;
    for (; i + N <= k.n; i += N) {
        const V tIn = hn::LoadU(d, k.tIn + i), tOut = hn::LoadU(d, k.tOut + i);
        // spanSegment (ray_cubic.h): the span's ends, clamped into the cube
        // and snapped onto its faces.
        M valid = hn::And(hn::Ge(tOut, tIn), hn::And(hn::IsFinite(tIn), hn::IsFinite(tOut)));
        V o[3], dir[3];
        V reach = zero;
        for (int a = 0; a < 3; ++a) {
            o[a] = hn::LoadU(d, k.o[a] + i);
            dir[a] = hn::LoadU(d, k.d[a] + i);
            reach = maxOf(reach, hn::Add(hn::Abs(o[a]), maxOf(hn::Abs(hn::Mul(tIn, dir[a])),
                                                              hn::Abs(hn::Mul(tOut, dir[a])))));
        }
        const V snapBelow = maxOf(minSnap, hn::Mul(epsilon16, reach));
        const V snapAbove = hn::Sub(one, snapBelow);
        const auto snap = [&](V v) {
            v = clamp01(d, v);
            v = hn::IfThenElse(hn::Lt(v, snapBelow), zero, v);
            return hn::IfThenElse(hn::Gt(v, snapAbove), one, v);
        };
        V p[3], q[3];
        for (int a = 0; a < 3; ++a) {
            p[a] = snap(hn::Add(o[a], hn::Mul(tIn, dir[a])));
            q[a] = snap(hn::Add(o[a], hn::Mul(tOut, dir[a])));
        }
        const V sum = hn::Add(hn::Add(hn::Add(p[0], p[1]), hn::Add(p[2], q[0])), hn::Add(q[1], q[2]));
        valid = hn::And(valid, hn::Eq(sum, sum));
        // The face values at both ends.
        V c[8];
        for (int b = 0; b < 8; ++b) c[b] = hn::PromoteTo(d, hn::LoadU(df, k.c[b] + i));
        const auto face = [&](const V* x) {
            const V e00 = lerp(d, c[0], c[1], x[0]), e10 = lerp(d, c[2], c[3], x[0]);
            const V e01 = lerp(d, c[4], c[5], x[0]), e11 = lerp(d, c[6], c[7], x[0]);
            return lerp(d, lerp(d, e00, e10, x[1]), lerp(d, e01, e11, x[1]), x[2]);
        };
        const V fIn = face(p), fOut = face(q);
        // Sides (sideOf): inside beyond the tolerance, outside below minus it.
        const V gIn = hn::Sub(fIn, vT), gOut = hn::Sub(fOut, vT);
        const M inInside = hn::Gt(gIn, tol), outInside = hn::Gt(gOut, tol);
        const M inAtT = hn::Not(hn::Or(inInside, hn::Lt(gIn, negTol)));
        const M outAtT = hn::Not(hn::Or(outInside, hn::Lt(gOut, negTol)));
        const M fallback = hn::And(valid, hn::Or(inAtT, outAtT));
        const M cross = hn::AndNot(fallback, hn::And(valid, hn::Xor(inInside, outInside)));
        // crossing (linear_hits.cpp), both ends clear of T.
        const V w = clamp01(d, hn::Div(hn::Sub(vT, fIn), hn::Sub(fOut, fIn)));
        V t = hn::Add(tIn, hn::Mul(w, hn::Sub(tOut, tIn)));
        t = hn::IfThenElse(hn::Lt(t, tIn), tIn, hn::IfThenElse(hn::Lt(tOut, t), tOut, t));
        hn::StoreU(t, d, k.t + i);
        for (int a = 0; a < 3; ++a) hn::StoreU(hn::Add(p[a], hn::Mul(hn::Sub(q[a], p[a]), w)), d, k.p[a] + i);
        alignas(8) std::uint8_t crossBits[8], fallbackBits[8], enterBits[8];
        hn::StoreMaskBits(d, cross, crossBits);
        hn::StoreMaskBits(d, fallback, fallbackBits);
        hn::StoreMaskBits(d, outInside, enterBits);
        for (std::size_t j = 0; j < N; ++j) {
            const unsigned bit = 1u << (j % 8);
            k.result[i + j] = (fallbackBits[j / 8] & bit) ? 2 : (crossBits[j / 8] & bit) ? 1 : 0;
            k.enter[i + j] = (enterBits[j / 8] & bit) ? 1 : 0;
        }
    }
    // test() pads to whole vectors of 8, which every target's width divides;
    // a wider one would leave a partial vector here, for the caller's finder.
    for (; i < k.n; ++i) k.result[i] = 2;
}

const char* TargetName()
{
    return hwy::TargetName(HWY_TARGET);
}

}  // namespace HWY_NAMESPACE
}  // namespace isocut::lanes
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace isocut {
namespace lanes {
HWY_EXPORT(TestSpans);
HWY_EXPORT(TargetName);
}  // namespace lanes

void LinearSpanBatch::grow()
{
    // Room for the padding test() adds too: sizes stay whole vectors of 8.
    const std::size_t cap = std::max<std::size_t>(1024, 2 * tIn_.size());
    for (auto& v : c_) v.resize(cap);
    for (int a = 0; a < 3; ++a) {
        o_[a].resize(cap);
        d_[a].resize(cap);
        p_[a].resize(cap);
    }
    tIn_.resize(cap);
    tOut_.resize(cap);
    result_.resize(cap);
    enter_.resize(cap);
    t_.resize(cap);
}

void LinearSpanBatch::test(double T, double tolerance)
{
    // Padded to whole vectors of any target (8 doubles at most) with spans
    // whose tIn is NaN, which no lane counts (the other fields are left as
    // they are): a short batch, one ray's, runs in lanes too.
    std::size_t n = n_;
    for (; n % 8 != 0; ++n) tIn_[n] = std::numeric_limits<double>::quiet_NaN();
    if (n == 0) return;
    lanes::Arrays k{};
    for (int b = 0; b < 8; ++b) k.c[b] = c_[b].data();
    for (int a = 0; a < 3; ++a) {
        k.o[a] = o_[a].data();
        k.d[a] = d_[a].data();
        k.p[a] = p_[a].data();
    }
    k.tIn = tIn_.data();
    k.tOut = tOut_.data();
    k.result = result_.data();
    k.enter = enter_.data();
    k.t = t_.data();
    k.n = n;
    HWY_DYNAMIC_DISPATCH(lanes::TestSpans)(k, T, tolerance);
}

Hit LinearSpanBatch::hit(std::size_t i) const
{
    return {t_[i], openvdb::math::Vec3d(p_[0][i], p_[1][i], p_[2][i]),
            enter_[i] ? HitKind::Enter : HitKind::Exit};
}

std::pair<CubeCorners, CubeRay> LinearSpanBatch::span(std::size_t i) const
{
    CubeCorners c;
    for (int b = 0; b < 8; ++b) c.v[b] = c_[b][i];
    return {c, CubeRay{{o_[0][i], o_[1][i], o_[2][i]}, {d_[0][i], d_[1][i], d_[2][i]}, tIn_[i], tOut_[i]}};
}

const char* LinearSpanBatch::target()
{
    return HWY_DYNAMIC_DISPATCH(lanes::TargetName)();
}

}  // namespace isocut
#endif  // HWY_ONCE
