// What a hit finder reports for one cube: up to three ray-surface hits, sorted
// by t, each inside the span [tIn, tOut] it was given.
//
// Sides follow the isocut convention: a point is inside when its value is
// greater than T; a value equal to T is outside. A crossing is where the ray
// changes side, and it is attributed to exactly one cube: an Enter at t means
// the ray is outside at t and inside just after it, so t lies in [tIn, tOut);
// an Exit at t means inside just before t and outside at t, so t lies in
// (tIn, tOut]. Adjacent cubes therefore never report the same crossing twice.
//
// A Touch is a graze: the field reaches T at a local extremum along the ray
// without the ray changing side (from below it stays outside; from above it
// is outside only at that one point). Only the exact finder sees touches.
// Touches do not change side, so parity counts (cut caps) skip them; a
// renderer may draw them as silhouette points or ignore them.
#pragma once

#include <openvdb/math/Vec3.h>

#include <array>
#include <cstdint>

namespace isocut {

enum class HitKind : std::uint8_t { Enter, Exit, Touch };

struct Hit {
    double t = 0;                // ray parameter, in [tIn, tOut]
    openvdb::math::Vec3d point;  // cube-local position, inside [0,1]^3
    HitKind kind = HitKind::Enter;
};

// A cubic along a ray has at most three roots, and a touch is a double root,
// so three entries always suffice for the exact finder. The sampled finder can
// only exceed three when rounding flips signs along a span that is flat to
// within rounding; the extra ones are dropped.
struct CubeHits {
    static constexpr int kMax = 3;
    std::array<Hit, kMax> hits;
    int count = 0;

    void push(const Hit& h)
    {
        if (count < kMax) hits[count++] = h;
    }
    bool empty() const { return count == 0; }
    int size() const { return count; }
    const Hit& operator[](int i) const { return hits[i]; }
    const Hit* begin() const { return hits.data(); }
    const Hit* end() const { return hits.data() + count; }
};

}  // namespace isocut
