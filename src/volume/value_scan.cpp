// Compiled once per Highway target (foreach_target.h includes this file again
// for each); the exports and the dispatching entry points follow once.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "volume/value_scan.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "volume/value_scan.h"

#include <algorithm>
#include <cmath>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace isocut::valuescan {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Selects on explicit compares rather than hn::Min/Max, whose NaN rule
// differs between targets: a lane takes x only when x is finite and beyond it.
void Extremes(const float* p, std::size_t n, float* lo, float* hi)
{
    const hn::ScalableTag<float> d;
    const std::size_t lanes = hn::Lanes(d);
    const auto largest = hn::Set(d, std::numeric_limits<float>::max());
    auto vlo = hn::Set(d, std::numeric_limits<float>::infinity());
    auto vhi = hn::Set(d, -std::numeric_limits<float>::infinity());
    std::size_t i = 0;
    for (; i + lanes <= n; i += lanes) {
        const auto x = hn::LoadU(d, p + i);
        const auto finite = hn::Le(hn::Abs(x), largest);  // false for NaN and the infinities
        vlo = hn::IfThenElse(hn::And(finite, hn::Lt(x, vlo)), x, vlo);
        vhi = hn::IfThenElse(hn::And(finite, hn::Gt(x, vhi)), x, vhi);
    }
    *lo = hn::GetLane(hn::MinOfLanes(d, vlo));
    *hi = hn::GetLane(hn::MaxOfLanes(d, vhi));
    for (; i < n; ++i)
        if (std::isfinite(p[i])) {
            *lo = std::min(*lo, p[i]);
            *hi = std::max(*hi, p[i]);
        }
}

std::size_t CountNonFinite(const float* p, std::size_t n)
{
    const hn::ScalableTag<float> d;
    const std::size_t lanes = hn::Lanes(d);
    const auto largest = hn::Set(d, std::numeric_limits<float>::max());
    std::size_t count = 0, i = 0;
    for (; i + lanes <= n; i += lanes)
        count += hn::CountTrue(d, hn::Not(hn::Le(hn::Abs(hn::LoadU(d, p + i)), largest)));
    for (; i < n; ++i) count += !std::isfinite(p[i]);
    return count;
}

}  // namespace HWY_NAMESPACE
}  // namespace isocut::valuescan
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace isocut {
namespace valuescan {
HWY_EXPORT(Extremes);
HWY_EXPORT(CountNonFinite);
}  // namespace valuescan

FiniteExtremes finiteExtremes(const float* p, std::size_t n)
{
    FiniteExtremes r{};
    HWY_DYNAMIC_DISPATCH(valuescan::Extremes)(p, n, &r.lo, &r.hi);
    return r;
}

std::size_t countNonFinite(const float* p, std::size_t n)
{
    return HWY_DYNAMIC_DISPATCH(valuescan::CountNonFinite)(p, n);
}

}  // namespace isocut
#endif
