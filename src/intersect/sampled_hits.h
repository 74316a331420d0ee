// The step-and-refine hit finder of GPU ray casters and Open VKL: N + 1 evenly
// spaced samples of the trilinear interpolant over the span (both ends
// included), and each pair of neighbouring samples on different sides of T
// refined by a few regula falsi steps (Illinois variant, which cannot stall at
// one end of the bracket).
//
// Samples at T within rounding are outside, and a crossing next to one lies
// exactly on it (hit.h): a touch from inside on a sample or an end is an Exit
// and an Enter at one t. By design it misses a pair of crossings that falls
// between two samples, and it never reports Touches; as N grows it converges toward the exact finder
// (tests/intersect pin that). N is 1..64 (HitFinder parses it).
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/cube_ray.h"
#include "intersect/hit.h"
#include "intersect/ray_cubic.h"

namespace isocut {

// bounds: optional bounds on every corner value (rayCubic): the same hits.
CubeHits sampledHits(const CubeCorners& c, const CubeRay& r, double T, int samples,
                     const EndRange* bounds = nullptr);

struct SampledFinder {
    SampledFinder() = default;
    explicit SampledFinder(int n) : samples(n) {}

    int samples = 8;

    static constexpr bool kRayState = false;
    void beginRay() {}
    void setValueBounds(double lo, double hi) { bounds.set(lo, hi); }
    CubeHits find(const CubeCorners& c, const CubeRay& r, double T) const
    {
        return sampledHits(c, r, T, samples, bounds.get());
    }

    CornerBounds bounds;
};

}  // namespace isocut
