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
// "Equal to T" is decided within rounding: a value of g = F - T within a few
// ulps of the corner magnitudes (ray_cubic.h: RayCubic::tolerance inside a
// span, endTolerance at its ends) is at T, so outside. At a span end the
// tolerance comes from the corners of the face, edge or corner the end lies
// on, which the neighbouring cube reads too, so both put the shared point on
// the same side. A crossing next to a point at T lies exactly on it.
//
// Touches, the same in every finder and so in the hit buffer:
// - from outside (f <= T around a point where f = T: a graze): no crossing.
//   The exact finder reports a Touch there when the point is inside the span
//   (a double root of the cubic); parity counts (cut caps) skip Touches, and
//   a renderer may draw them as silhouette points or ignore them.
// - from inside (f >= T around it: the ray leaves the solid at one point and
//   comes back): an Exit and an Enter at bitwise the same t, Exit first. On a
//   face, edge or corner that is the previous cube's Exit at its tOut and the
//   next cube's Enter at its tIn, the same double; inside a span, both at the
//   extremum. Rounding of o + t d can make a ray pass within ulps of a touch
//   point through sliver cubes whose ends all read T; the pair then brackets
//   those few ulps of t.
//
// Faces: the domain is a closed box (traverse/clip.h). A ray lying in a face
// between two cubes belongs to the cube above it, one lying in the domain's
// upper face to the last cube, so the crossings of the trilinear surface on a
// face are reported once, on every face, the upper ones included.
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
