#include "bench/frame_agreement.h"

#include "util/error.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace isocut {

FrameAgreement compareDepths(const FloatImage& a, const FloatImage& b)
{
    if (a.width != b.width || a.height != b.height || a.channels != 1 || b.channels != 1)
        throw Error("compareDepths: the depth images differ in size");
    FrameAgreement r;
    std::vector<double> diffs;
    long long mismatched = 0;
    for (std::size_t i = 0; i < a.data.size(); ++i) {
        const bool ha = std::isfinite(a.data[i]), hb = std::isfinite(b.data[i]);
        if (ha != hb) ++mismatched;
        if (ha && hb) diffs.push_back(std::abs(double(a.data[i]) - double(b.data[i])));
    }
    r.coverageMismatch = a.data.empty() ? 0.0 : double(mismatched) / double(a.data.size());
    r.bothHit = (long long)diffs.size();
    if (!diffs.empty()) {
        auto at = [&](double q) {
            const auto k = std::size_t(q * double(diffs.size() - 1));
            std::nth_element(diffs.begin(), diffs.begin() + std::ptrdiff_t(k), diffs.end());
            return diffs[k];
        };
        r.medianDepthDiff = at(0.5);
        r.p99DepthDiff = at(0.99);
    }
    return r;
}

}  // namespace isocut
