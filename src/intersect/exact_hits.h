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
// Degenerate cases and what they give:
// - flat span (g constant to within rounding, e.g. the cube equal to T
//   everywhere, or a ray along a level line): no hits, unless rounding put
//   its two ends on different sides (a sliver past an edge where F = T): then
//   one crossing mid-span, so the sides stay consistent from cube to cube;
// - a near-zero leading coefficient: the derivative's roots come from the
//   stable quadratic formula, whose large root lands outside [0, 1] instead of
//   dividing by ~0, so the cubic degenerates to a quadratic or line smoothly;
// - values equal to T at the ends: sides are decided by "> T", so a span that
//   starts at T and rises reports an Enter at tIn, one that falls to T reports
//   an Exit at tOut, and a span that only touches T at an end reports nothing;
// - a local extremum whose value is within RayCubic::tolerance() of T, with
//   the ray on the same side before and after it: one Touch there (hit.h),
//   never an Enter/Exit pair split by rounding.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/cube_ray.h"
#include "intersect/hit.h"

namespace isocut {

CubeHits exactHits(const CubeCorners& c, const CubeRay& r, double T);

// The finder interface shared with LinearFinder and SampledFinder (see
// hit_finder.h); the exact finder keeps no state between cubes.
struct ExactFinder {
    void beginRay() {}
    CubeHits find(const CubeCorners& c, const CubeRay& r, double T) const { return exactHits(c, r, T); }
};

}  // namespace isocut
