// The scene's choice of hit finder, as a scene file spells it: "linear" (the
// paper's span interpolation), "exact" (roots of the cubic the trilinear
// interpolant makes along the ray) or "sampled:N" (1 ≤ N ≤ 64). Validated here
// so a bad value is reported with its place in the file; the renderer maps it
// onto intersect/hit_finder.h's HitFinder (which the scene module cannot see:
// it would pull OpenVDB into every scene reader). Both read the same strings.
#pragma once

#include <string>
#include <string_view>

namespace isocut {

struct HitFinderSpec {
    enum class Kind { Linear, Exact, Sampled };
    Kind kind = Kind::Exact;  // as intersect's HitFinder{}
    int samples = 0;          // Sampled only; 0 otherwise

    bool operator==(const HitFinderSpec&) const = default;
};

inline constexpr int kMaxHitFinderSamples = 64;

// Throws isocut::Error naming the accepted forms.
HitFinderSpec parseHitFinderSpec(std::string_view spec);
std::string toString(const HitFinderSpec& finder);

}  // namespace isocut
