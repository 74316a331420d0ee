#include "scene/hit_finder_spec.h"

#include "util/error.h"

#include <charconv>

namespace isocut {

HitFinderSpec parseHitFinderSpec(std::string_view spec)
{
    if (spec == "linear") return {HitFinderSpec::Kind::Linear, 0};
    if (spec == "exact") return {HitFinderSpec::Kind::Exact, 0};
    constexpr std::string_view prefix = "sampled:";
    if (spec.substr(0, prefix.size()) == prefix) {
        const std::string_view digits = spec.substr(prefix.size());
        int n = 0;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
        if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size())
            throw Error("hit finder '" + std::string(spec) + "': sampled:N needs a whole number N");
        if (n < 1 || n > kMaxHitFinderSamples)
            throw Error("hit finder '" + std::string(spec) + "': sampled:N needs N in 1.." +
                        std::to_string(kMaxHitFinderSamples) + ", got " + std::to_string(n));
        return {HitFinderSpec::Kind::Sampled, n};
    }
    throw Error("unknown hit finder '" + std::string(spec) + "' (expected linear, exact or sampled:N)");
}

std::string toString(const HitFinderSpec& f)
{
    switch (f.kind) {
    case HitFinderSpec::Kind::Linear:
        return "linear";
    case HitFinderSpec::Kind::Exact:
        return "exact";
    case HitFinderSpec::Kind::Sampled:
        return "sampled:" + std::to_string(f.samples);
    }
    return "linear";
}

}  // namespace isocut
