// Which hit finder a render uses, as a scene or command line names it:
// "linear" (the paper's span test, linear_hits.h), "exact" (the cubic's roots,
// exact_hits.h) or "sampled:N" (N + 1 samples per span, N in 1..64,
// sampled_hits.h).
//
// The per-cube call sits in the innermost loop, so there is no virtual
// dispatch: withFinder() switches on the method once, outside the loop, and
// hands the loop a concrete finder. Every finder has the same two calls:
//
//     withFinder(selection, [&](auto& finder) {
//         for (each ray) {
//             finder.beginRay();
//             for (each transverse cube along it, in ray order)
//                 for (const Hit& h : finder.find(corners, cubeRay, T)) ...
//         }
//     });
//
// A finder may hold per-ray state (LinearFinder's carried F(exit)), so give
// each thread its own, i.e. call withFinder inside the per-thread work.
// Finder::kRayState says whether it does: one that keeps none (exact,
// sampled) gives a cube the same hits whichever cubes it was given before,
// so the cubes of several rays may be handed to it interleaved (packets,
// render/ray_tracer.h).
#pragma once

#include "intersect/exact_hits.h"
#include "intersect/linear_hits.h"
#include "intersect/sampled_hits.h"

#include <cstdint>
#include <string>
#include <string_view>

namespace isocut {

enum class HitMethod : std::uint8_t { Linear, Exact, Sampled };

struct HitFinder {
    static constexpr int kMaxSamples = 64;

    HitMethod method = HitMethod::Exact;
    int samples = 0;  // Sampled only: 1..kMaxSamples

    // Throws isocut::Error naming the string and listing the valid forms.
    static HitFinder parse(std::string_view text);
    // The form parse() reads back: "linear", "exact", "sampled:8".
    std::string name() const;

    friend bool operator==(const HitFinder&, const HitFinder&) = default;
};

template <class Fn> decltype(auto) withFinder(const HitFinder& f, Fn&& fn)
{
    switch (f.method) {
    case HitMethod::Linear: {
        LinearFinder finder;
        return fn(finder);
    }
    case HitMethod::Sampled: {
        SampledFinder finder(f.samples);
        return fn(finder);
    }
    case HitMethod::Exact:
    default: {
        ExactFinder finder;
        return fn(finder);
    }
    }
}

// One cube, no per-ray state (the linear finder does not carry): for probes,
// tests and anything outside a hot loop.
CubeHits findHits(const HitFinder& f, const CubeCorners& c, const CubeRay& r, double T);

}  // namespace isocut
