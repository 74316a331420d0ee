// Compiled once per Highway target, as cut/row_kernels.cpp is.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "cut/first_kept_row.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "cut/first_kept_row.h"

#include <cstdint>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace isocut::cutrow {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<D>;
using DU = hn::RebindToUnsigned<D>;
using V = hn::Vec<D>;

// kOrigin: offsets start elsewhere than 0 (a wide buffer's rows); without, o0
// is known to be 0 and the loops keep the register. kIntervals: the number of
// removed intervals, or -1 for the count given.
template <bool kOrigin, int kIntervals> struct FirstKept {
    RowHits r;
    const float* nearT;
    const float* farT;
    int intervals;
    const float* const* t0;
    const float* const* t1;

    int count() const { return kIntervals >= 0 ? kIntervals : intervals; }
    std::uint32_t o0() const { return kOrigin ? r.o0 : 0u; }

    // One vector of pixels from x. Step k reads each pixel's k-th depth
    // (lanes past their last hit read hit 0, which exists: some lane has a
    // hit) and ends the pixels whose hit there is past far or kept. The
    // gather's index depends on k alone, not on the last step's decisions,
    // so the steps' gathers overlap.
    HWY_INLINE void block(std::size_t x, std::uint32_t* shown) const
    {
        const D d;
        const DI di;
        const DU du;
        const auto origin = hn::Set(du, o0());
        const auto end = hn::BitCast(di, hn::Sub(hn::LoadU(du, r.off + x + 1), origin));
        auto at = hn::BitCast(di, hn::Sub(hn::LoadU(du, r.off + x), origin));
        const V n = hn::LoadU(d, nearT + x), f = hn::LoadU(d, farT + x);
        auto out = hn::Set(di, -1);                      // kNoHit
        auto open = hn::RebindMask(d, hn::Lt(at, end));  // undecided, with a hit at `at`
        while (!hn::AllFalse(d, open)) {
            const V t = hn::GatherIndex(d, r.depth, hn::IfThenElseZero(hn::Lt(at, end), at));
            auto kept = hn::Ge(t, n);
            for (int k = 0; k < count(); ++k)
                kept = hn::AndNot(
                    hn::And(hn::Lt(hn::LoadU(d, t0[k] + x), t), hn::Lt(t, hn::LoadU(d, t1[k] + x))), kept);
            const auto past = hn::Gt(t, f);
            out = hn::IfThenElse(hn::RebindMask(di, hn::And(open, hn::AndNot(past, kept))), at, out);
            at = hn::Add(at, hn::Set(di, 1));
            open = hn::And(hn::AndNot(hn::Or(past, kept), open), hn::RebindMask(d, hn::Lt(at, end)));
        }
        hn::StoreU(hn::BitCast(du, out), du, shown + x);
    }

    // The scalar loop itself.
    std::uint32_t pixel(std::size_t x) const
    {
        for (std::uint32_t h = r.off[x] - o0(), e = r.off[x + 1] - o0(); h != e; ++h) {
            const float t = r.depth[h];
            if (t > farT[x]) break;
            bool removed = false;
            for (int k = 0; k < count(); ++k) removed = removed || (t0[k][x] < t && t < t1[k][x]);
            if (t >= nearT[x] && !removed) return h;
        }
        return kNoHit;
    }

    void row(std::size_t width, std::uint32_t* shown) const
    {
        const std::size_t N = hn::Lanes(D());
        std::size_t x = 0;
        if (width > 0 && r.off[width] - o0() <= std::uint32_t(std::numeric_limits<std::int32_t>::max()))
            for (; x + N <= width; x += N) block(x, shown);
        for (; x < width; ++x) shown[x] = pixel(x);
    }
};

template <bool kOrigin>
void byIntervals(const RowHits& r, const float* nearT, const float* farT, int count, const float* const* t0,
                 const float* const* t1, std::size_t width, std::uint32_t* shown)
{
    if (count == 0)
        FirstKept<kOrigin, 0>{r, nearT, farT, count, t0, t1}.row(width, shown);
    else if (count == 1)
        FirstKept<kOrigin, 1>{r, nearT, farT, count, t0, t1}.row(width, shown);
    else
        FirstKept<kOrigin, -1>{r, nearT, farT, count, t0, t1}.row(width, shown);
}

void FirstKeptRow(RowHits r, const float* nearT, const float* farT, int count, const float* const* t0,
                  const float* const* t1, std::size_t width, std::uint32_t* shown)
{
    if (r.o0 == 0)
        byIntervals<false>(r, nearT, farT, count, t0, t1, width, shown);
    else
        byIntervals<true>(r, nearT, farT, count, t0, t1, width, shown);
}

const char* FirstKeptTargetName()
{
    return hwy::TargetName(HWY_TARGET);
}

}  // namespace HWY_NAMESPACE
}  // namespace isocut::cutrow
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace isocut::cutrow {

HWY_EXPORT(FirstKeptRow);
HWY_EXPORT(FirstKeptTargetName);

void firstKeptRow(RowHits hits, const float* nearT, const float* farT, int intervals, const float* const* t0,
                  const float* const* t1, std::size_t width, std::uint32_t* shown)
{
    HWY_DYNAMIC_DISPATCH(FirstKeptRow)(hits, nearT, farT, intervals, t0, t1, width, shown);
}

const char* firstKeptTarget()
{
    return HWY_DYNAMIC_DISPATCH(FirstKeptTargetName)();
}

}  // namespace isocut::cutrow
#endif  // HWY_ONCE
