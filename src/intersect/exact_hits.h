// The exact hit finder: every point in a cube where the ray crosses the
// trilinear interpolant's isosurface, found as the roots of the cubic g(u)
// along the span (intersect/ray_cubic.h) — the hits the paper's linear span
// test misses when the ray crosses the surface twice inside one cube.
//
// Root isolation follows Marmitt et al. 2004: the roots of g' split [0, 1]
// into intervals where g is monotone, so each interval holds at most one
// crossing, present exactly when the interval's ends lie on different sides.
// Each crossing is then refined by Newton steps safeguarded by bisection
// inside its bracket, which cannot leave the bracket or stall.
//
// Each break (an end or an extremum) gets a side, with values within rounding
// of T at T (hit.h). A run of consecutive breaks at T is one point at T: g is
// monotone between breaks, so it stays within rounding of T across the run;
// a double root that rounding moved an ulp inside the span, or split into two
// extrema, is one point, and an end in the run stands for it. A crossing next
// to a point at T lies exactly on it, so a touch from inside at a face is the
// previous cube's Exit at tOut and this cube's Enter at tIn (one double), not
// a root of rounding noise refined to ~1e-9 away.
//
// Degenerate cases and what they give:
// - flat span (g constant to within rounding, e.g. the cube equal to T
//   everywhere, or a ray along a level line): no hits, unless its two ends
//   are clear of T on different sides (a sliver past an edge): then one
//   crossing mid-span, so the sides stay consistent from cube to cube;
// - a near-zero leading coefficient: the derivative's roots come from the
//   stable quadratic formula, whose large root lands outside [0, 1] instead of
//   dividing by ~0, so the cubic degenerates to a quadratic or line smoothly;
// - values at T at the ends: a span that starts at T and rises reports an
//   Enter at tIn, one that falls to T an Exit at tOut, and a span that only
//   touches T at an end reports nothing;
// - a local extremum at T with no inside neighbour: one Touch there; with
//   inside on both sides: an Exit and an Enter at its t (hit.h), never a pair
//   split by rounding.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/cube_ray.h"
#include "intersect/hit.h"
#include "intersect/ray_cubic.h"

namespace isocut {

// bounds: optional bounds on every corner value (rayCubic): the same hits,
// fewer corners read.
CubeHits exactHits(const CubeCorners& c, const CubeRay& r, double T, const EndRange* bounds = nullptr);

// The finder interface shared with LinearFinder and SampledFinder (see
// hit_finder.h); the exact finder keeps no state between cubes but the
// volume's value bounds (LinearFinder::setValueBounds).
struct ExactFinder {
    static constexpr bool kRayState = false;
    void beginRay() {}
    void setValueBounds(double lo, double hi) { bounds.set(lo, hi); }
    CubeHits find(const CubeCorners& c, const CubeRay& r, double T) const
    {
        return exactHits(c, r, T, bounds.get());
    }

    CornerBounds bounds;
};

}  // namespace isocut
