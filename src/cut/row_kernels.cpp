// Compiled once per Highway target: foreach_target.h includes this file again
// for each, with HWY_NAMESPACE naming that target's namespace; the exports and
// the dispatching entry points follow once (HWY_ONCE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "cut/row_kernels.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "cut/cut_view.h"
#include "cut/row_kernels.h"

#include <cstring>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace isocut::cutrow {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;

// The scalar maxf/minf of cut_view.cpp: a > b ? a : b, the second operand on
// ties (either zero) and NaN. On x86's SIMD targets hn::Max/Min are
// maxps/minps, which are exactly that by Intel's definition (and compilers
// keep their operand order: the tests' signed-zero ties would see a swap);
// EMU128's and SCALAR's treat NaN their own way, so there the select is
// spelled out. (Spelled out on x86 too it costs two compares and two blends
// per plane and vector: GCC does not turn it back into maxps.)
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_SSSE3
HWY_INLINE V maxOf(V a, V b)
{
    return hn::Max(a, b);
}
HWY_INLINE V minOf(V a, V b)
{
    return hn::Min(a, b);
}
#else
HWY_INLINE V maxOf(V a, V b)
{
    return hn::IfThenElse(hn::Gt(a, b), a, b);
}
HWY_INLINE V minOf(V a, V b)
{
    return hn::IfThenElse(hn::Lt(a, b), a, b);
}
#endif

// One plane's bounds on a vector of pixels (fx their x, l their ray lengths):
// keepBounds (kKeep) or carveBounds of cut_view.cpp, lane by lane, the same
// selects on the same comparisons. When no lane is parallel (almost every
// vector) the parallel selects would pass t through, so they are skipped; a
// parallel lane divides by 1 and its t is discarded.
template <bool kKeep> HWY_INLINE void planeBounds(D d, V fx, V l, const PlaneRow& p, V& lower, V& upper)
{
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const V zero = hn::Zero(d), inf = hn::Set(d, kInf), ninf = hn::Set(d, -kInf);
    const V num = hn::Add(hn::Set(d, p.rn), hn::Mul(hn::Set(d, p.bn), fx));
    const V den = hn::Add(hn::Set(d, p.rd), hn::Mul(hn::Set(d, p.bd), fx));
    const auto par = hn::Le(hn::Abs(den), hn::Mul(hn::Set(d, CutView::kParallelTolerance), l));
    const auto pos = hn::Gt(den, zero), neg = hn::Lt(den, zero);
    const auto lowerFrom = kKeep ? pos : neg, upperFrom = kKeep ? neg : pos;
    if (hn::AllFalse(d, par)) {
        const V t = hn::Div(hn::Mul(num, l), den);
        lower = hn::IfThenElse(lowerFrom, t, ninf);
        upper = hn::IfThenElse(upperFrom, t, inf);
        return;
    }
    const V t = hn::Div(hn::Mul(num, l), hn::IfThenElse(par, hn::Set(d, 1.0f), den));
    // Parallel, the origin on or above the plane (num <= 0): keep keeps the
    // whole ray, carve removes none of it; below it, the reverse.
    const auto below = hn::Gt(num, zero);
    const V aboveLower = kKeep ? ninf : inf, aboveUpper = kKeep ? inf : ninf;
    const V belowLower = kKeep ? inf : ninf, belowUpper = kKeep ? ninf : inf;
    lower = hn::IfThenElse(par, hn::IfThenElse(below, belowLower, aboveLower),
                           hn::IfThenElse(lowerFrom, t, ninf));
    upper =
        hn::IfThenElse(par, hn::IfThenElse(below, belowUpper, aboveUpper), hn::IfThenElse(upperFrom, t, inf));
}

// Every plane folded over one vector of pixels, the accumulators in
// registers, in plane order (the order CutView::ray() folds them in).
template <bool kKeep>
HWY_INLINE void foldVector(D d, V fx, V l, const PlaneRow* planes, int count, float lower0, float upper0,
                           V& lo, V& hi)
{
    lo = hn::Set(d, lower0);
    hi = hn::Set(d, upper0);
    for (int k = 0; k < count; ++k) {
        V lower, upper;
        planeBounds<kKeep>(d, fx, l, planes[k], lower, upper);
        lo = maxOf(lo, lower);
        hi = minOf(hi, upper);
    }
}

// The lanes' x: float(int(x)) + lane, exact (and equal to float(x + lane))
// for any row narrower than 2^24 pixels.
HWY_INLINE V laneX(D d, std::size_t x)
{
    return hn::Add(hn::Set(d, float(int(x))), hn::Iota(d, 0.0f));
}

// The last W - x < Lanes(d) pixels go through the same vector code on a
// padded copy (padding lanes: length 1, results dropped), so there is no
// scalar tail to keep in step with the lanes, and no load or store leaves the
// row.
constexpr std::size_t kMaxLanes = hn::MaxLanes(D());

template <bool kKeep>
void foldPlanesT(float* lowerAcc, float* upperAcc, const float* len, std::size_t W, const PlaneRow* planes,
                 int count, float lower0, float upper0)
{
    const D d;
    const std::size_t N = hn::Lanes(d);
    std::size_t x = 0;
    V lo, hi;
    for (; x + N <= W; x += N) {
        foldVector<kKeep>(d, laneX(d, x), hn::LoadU(d, len + x), planes, count, lower0, upper0, lo, hi);
        hn::StoreU(lo, d, lowerAcc + x);
        hn::StoreU(hi, d, upperAcc + x);
    }
    if (x == W) return;
    const std::size_t rest = W - x;
    HWY_ALIGN float l[kMaxLanes], outLo[kMaxLanes], outHi[kMaxLanes];
    for (std::size_t i = 0; i < N; ++i) l[i] = i < rest ? len[x + i] : 1.0f;
    foldVector<kKeep>(d, laneX(d, x), hn::Load(d, l), planes, count, lower0, upper0, lo, hi);
    hn::Store(lo, d, outLo);
    hn::Store(hi, d, outHi);
    std::memcpy(lowerAcc + x, outLo, rest * sizeof(float));
    std::memcpy(upperAcc + x, outHi, rest * sizeof(float));
}

void FoldKeep(float* lowerAcc, float* upperAcc, const float* len, std::size_t W, const PlaneRow* planes,
              int count, float lower0, float upper0)
{
    foldPlanesT<true>(lowerAcc, upperAcc, len, W, planes, count, lower0, upper0);
}

void FoldCarve(float* lowerAcc, float* upperAcc, const float* len, std::size_t W, const PlaneRow* planes,
               int count, float lower0, float upper0)
{
    foldPlanesT<false>(lowerAcc, upperAcc, len, W, planes, count, lower0, upper0);
}

// (cx*cx + cy*cy) + cz*cz, as CutView::lengthAt sums it.
HWY_INLINE V lengthVector(D d, V fx, float bx, float by, float bz, float ax, float ay, float az)
{
    const V cx = hn::Add(hn::Set(d, bx), hn::Mul(hn::Set(d, ax), fx));
    const V cy = hn::Add(hn::Set(d, by), hn::Mul(hn::Set(d, ay), fx));
    const V cz = hn::Add(hn::Set(d, bz), hn::Mul(hn::Set(d, az), fx));
    return hn::Sqrt(hn::Add(hn::Add(hn::Mul(cx, cx), hn::Mul(cy, cy)), hn::Mul(cz, cz)));
}

void RowLength(float* len, std::size_t W, float bx, float by, float bz, float ax, float ay, float az)
{
    const D d;
    const std::size_t N = hn::Lanes(d);
    std::size_t x = 0;
    for (; x + N <= W; x += N) hn::StoreU(lengthVector(d, laneX(d, x), bx, by, bz, ax, ay, az), d, len + x);
    if (x == W) return;
    HWY_ALIGN float out[kMaxLanes];
    hn::Store(lengthVector(d, laneX(d, x), bx, by, bz, ax, ay, az), d, out);
    std::memcpy(len + x, out, (W - x) * sizeof(float));
}

const char* TargetName()
{
    return hwy::TargetName(HWY_TARGET);
}

}  // namespace HWY_NAMESPACE
}  // namespace isocut::cutrow
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace isocut::cutrow {

HWY_EXPORT(FoldKeep);
HWY_EXPORT(FoldCarve);
HWY_EXPORT(RowLength);
HWY_EXPORT(TargetName);

void rowLength(float* len, std::size_t W, float bx, float by, float bz, float ax, float ay, float az)
{
    HWY_DYNAMIC_DISPATCH(RowLength)(len, W, bx, by, bz, ax, ay, az);
}

void foldPlanes(bool keep, float* lowerAcc, float* upperAcc, const float* len, std::size_t W,
                const PlaneRow* planes, int count, float lower0, float upper0)
{
    if (keep)
        HWY_DYNAMIC_DISPATCH(FoldKeep)(lowerAcc, upperAcc, len, W, planes, count, lower0, upper0);
    else
        HWY_DYNAMIC_DISPATCH(FoldCarve)(lowerAcc, upperAcc, len, W, planes, count, lower0, upper0);
}

const char* rowKernelTarget()
{
    return HWY_DYNAMIC_DISPATCH(TargetName)();
}

}  // namespace isocut::cutrow
#endif  // HWY_ONCE
