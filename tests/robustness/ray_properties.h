// The properties every ray must keep, whatever the field and however hard
// the ray, checked through the render-level code (RenderVolume, RayTracer,
// probeRays) with both traversals and all three hit finders:
//
//  1. Traversal: both traversals report bitwise the same cube sequence (and
//     the RayTracers the same hits); spans finite, non-empty, in order,
//     inside [tMin, tMax) and in the domain; overruns == 0 and cubes stepped
//     within the box's bound (no endless or runaway loop).
//  2. Hits: finite t and point, sorted by t, each inside its cube's span
//     [tIn, tOut] with the cube-local point in [0,1]^3; Enter/Exit alternate
//     per surface (so no crossing is reported by two cubes); normals (both
//     methods) finite. An Enter at tOut or an Exit at tIn (hit.h wants them
//     half-open) is counted in endAttributions, not failed: see docs/TESTING.md.
//  3. On the surface (exact finder): |F(p) - T| <= kValueTolerance * s, s the
//     cube's max |corner - T|, F evaluated in long double with T subtracted
//     first, plus the rounding of p = o + t d (4 ulps of |o| + |t d|, times
//     the corner spread).
//  4. No missed root (exact finder): a long-double reference evaluates the
//     ray's cubic in every transverse cube at its ends and its extrema; between
//     two consecutive points whose values are clear of T (|g| > 10 x the
//     tolerance of 3.), the exact finder's crossings are odd exactly when the
//     sides differ. Points near T (tangent touches) impose nothing.
//  5. Parity (closed fields, rays entering from outside the domain and
//     leaving it): every finder's crossings per surface are even, starting
//     with an Enter.
//  6. Crossing parity against brute force (exact finder): long-double samples
//     of F along the ray's whole segment in the closed domain, independent of
//     the traversal; between two clear samples the crossings are odd exactly
//     when the sides differ, and on rays from outside a closed field the
//     crossings up to a depth are odd exactly where the sample is inside. A
//     point well inside a cube whose corners all equal T (a plateau at T) is
//     clearly outside. Catches rays that see nothing (upper faces) and lone crossings.
//  7. Touches (every finder): an Exit and the next Enter within 1e-6 cube
//     units are at one t unless the reference reaches T between them; an
//     Enter and an Exit that close need the reference to reach T between
//     them. Pairs within 1e-11 (the rounding of the points) are counted, not
//     failed, and cubes whose corners differ from T by more than 12 orders of
//     magnitude (beyond double's resolution) are exempt.
// 10. Lanes (linear finder, one surface; docs/TESTING.md numbers the view
//     properties 8 and 9): RayTracer::traceAll, which tests a
//     ray's spans together in SIMD lanes (as the buffer cast and probes run
//     it), gives trace()'s hits bit for bit, both traversals.
//
// A failure returns a description followed by the replay text (replay.h).
#pragma once

#include "hard_fields.h"
#include "hard_rays.h"

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace isocut::robustness {

inline constexpr double kValueTolerance = 1e-9;

struct PropertyStats {
    std::uint64_t rays = 0;
    std::uint64_t cubes = 0;            // transverse cubes visited (flat traversal)
    std::uint64_t hits[3] = {0, 0, 0};  // exact, linear, sampled:4
    std::uint64_t touches = 0;          // exact finder
    std::uint64_t referencePairs = 0;   // clear point pairs the reference compared
    std::uint64_t parityRays = 0;       // rays the parity property applied to
    std::uint64_t endAttributions = 0;  // Enter at tOut or Exit at tIn (rounded onto the span's other end)
    std::uint64_t bruteSamples = 0;     // clear long-double samples property 6 compared
    std::uint64_t touchPairs = 0;       // Exit and Enter at one t (touches from inside)
    std::uint64_t ulpPairs = 0;         // crossing pairs within 1e-11 cube units (rounding)
    std::uint64_t laneHits = 0;         // linear hits property 10 compared (lanes against trace)
    std::uint64_t packetRays[3] = {0, 0, 0};  // rays property 11 swept in packets: exact, linear, sampled:4
    std::uint64_t packetHits[3] = {0, 0, 0};  // their hits compared with trace's
    std::uint64_t laterSurfaceHits = 0;  // of properties 10 and 11's hits, those of surfaces past the first
    std::uint64_t kinds[int(RayKind::Count)] = {};
};

class RayChecker {
  public:
    explicit RayChecker(const HardField& field);
    ~RayChecker();
    RayChecker(const RayChecker&) = delete;
    RayChecker& operator=(const RayChecker&) = delete;

    // "" when every property holds on this ray, else what failed + replay text.
    std::string check(const HardRay& ray);
    // probeRays over a batch, flat vs hierarchical: identical hits, all
    // outputs (t, point, normal) finite. "" or what failed.
    std::string checkProbe(std::span<const HardRay> rays);

    const PropertyStats& stats() const;
    const HardField& field() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Parses a replay text and checks every property on it: "" when all hold.
std::string checkReplay(std::string_view replay);

}  // namespace isocut::robustness
