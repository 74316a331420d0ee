#include "intersect/hit_finder.h"

#include "util/error.h"

namespace isocut {

HitFinder HitFinder::parse(std::string_view text)
{
    if (text == "linear") return {HitMethod::Linear, 0};
    if (text == "exact") return {HitMethod::Exact, 0};
    constexpr std::string_view prefix = "sampled:";
    if (text.starts_with(prefix)) {
        const std::string_view digits = text.substr(prefix.size());
        // Digits only (no sign, no spaces), and short enough not to overflow.
        bool ok = !digits.empty() && digits.size() <= 3;
        int n = 0;
        for (char ch : digits) {
            if (ch < '0' || ch > '9') ok = false;
            n = n * 10 + (ch - '0');
        }
        if (ok && n >= 1 && n <= kMaxSamples) return {HitMethod::Sampled, n};
    }
    throw Error("unknown hit finder \"" + std::string(text) +
                "\": valid forms are \"linear\", \"exact\" and \"sampled:N\" with N in 1.." +
                std::to_string(kMaxSamples));
}

std::string HitFinder::name() const
{
    switch (method) {
    case HitMethod::Linear:
        return "linear";
    case HitMethod::Sampled:
        return "sampled:" + std::to_string(samples);
    case HitMethod::Exact:
    default:
        return "exact";
    }
}

CubeHits findHits(const HitFinder& f, const CubeCorners& c, const CubeRay& r, double T)
{
    switch (f.method) {
    case HitMethod::Linear:
        return linearHits(linearSpan(c, r), r, T);
    case HitMethod::Sampled:
        return sampledHits(c, r, T, f.samples);
    case HitMethod::Exact:
    default:
        return exactHits(c, r, T);
    }
}

}  // namespace isocut
