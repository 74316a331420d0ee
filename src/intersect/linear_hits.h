// The paper's hit test (Jones & Chen §3): F at the ray's entry point α and
// exit point β, each the bilinear interpolation of the face the ray crosses
// there (the trilinear interpolant on a face is that face's bilinear one). The
// span is transverse when α and β lie on different sides of T, and the single
// hit is γ = α + (β − α)(T − F(α)) / (F(β) − F(α)); sides as the exact finder
// reads the ends (hit.h: within rounding of T is at T, outside), and a hit
// next to an end at T lies exactly on it, so a touch from inside at a face is
// an Exit and an Enter at one t.
//
// Its flaw, kept on purpose because it is the paper's: a ray that enters and
// leaves the surface inside one cube has F(α) and F(β) on the same side and
// gets no hit; a transverse span gets one hit even when the cubic crosses
// three times. The exact finder (exact_hits.h) is the fix.
//
// The paper's fast traversal carries F(β) of one cube over as F(α) of the
// next, halving the face interpolations. LinearFinder does that per ray: when
// a cube's tIn equals the previous cube's tOut the two are the same point on
// the ray (adjacent cubes) and the carried value is used; any other tIn (the
// traversal skipped non-transverse cubes) recomputes. The same span asked
// again, for another threshold, reuses both values.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/cube_ray.h"
#include "intersect/hit.h"
#include "intersect/ray_cubic.h"

namespace isocut {

// F(α), F(β) for one span, and α, β themselves (cube-local, snapped onto
// the faces by spanSegment); valid is false for an empty or non-finite span.
struct LinearSpan {
    double fIn = 0, fOut = 0;
    EndRange rangeIn, rangeOut;  // the corners α and β read (ray_cubic.h)
    openvdb::math::Vec3d in{0.0}, out{0.0};
    bool valid = false;
};

LinearSpan linearSpan(const CubeCorners& c, const CubeRay& r);

// The paper's hit on a span whose entry and exit values are known.
CubeHits linearHits(const LinearSpan& s, const CubeRay& r, double T);

// One per ray (and per thread): beginRay() before the ray's first cube, then
// find() for its cubes in ray order. Its hits are linearHits(linearSpan(...))'s
// bit for bit, with F(α) and its corner range carried from the previous cube
// when the spans meet (as described above).
//
// The corner range of an end only matters for a value within 64 ulps of T
// (EndRange::tolerance), so find() first tries a superset whose tolerance is
// at least as large — the volume's value bounds when given, else the whole
// cube's range: a value outside that decides the side the same way, and only
// a value inside it reads the end's own range.
class LinearFinder {
  public:
    // It carries F(exit) from cube to cube of one ray (hit_finder.h).
    static constexpr bool kRayState = true;
    void beginRay() { have_ = false; }
    // Bounds on every corner value the finder will be given (the volume's
    // values: RenderVolume::valueBounds). They stand in for the cube's range
    // as the first, wider, guess: a value beyond their tolerance is beyond
    // any cube's, so only a value within it reads the end's own corners, and
    // the cube's eight corners need not be scanned per cube. Without them
    // (the default) the finder scans each cube's corners as before.
    void setValueBounds(double lo, double hi) { bounds_.set(lo, hi); }
    CubeHits find(const CubeCorners& c, const CubeRay& r, double T);

    // How many face interpolations the carry saved on this finder so far
    // (tests and the benchmark read it).
    long long carried() const { return carried_; }

  private:
    // One end of the span: its value, and what its corner range comes from
    // (the cube and point it was interpolated in: corners_[slot], which for a
    // carried entry are the previous cube's), the range known so far and
    // whether it is the end's own or the whole cube's.
    struct End {
        double f = 0;
        openvdb::math::Vec3d point{0.0};
        EndRange range;
        int slot = 0;
        bool exact = false;
    };
    // Inline: every cube asks it twice, and the whole cube's range decides
    // all but values within its tolerance of T.
    Side side(End& e, double T)
    {
        const double g = e.f - T;
        const Side s = sideOf(g, e.range.tolerance(T));
        if (s != Side::AtT || e.exact) [[likely]]
            return s;
        return refinedSide(e, g, T);
    }
    Side refinedSide(End& e, double g, double T);
    bool have_ = false, valid_ = false;
    CornerBounds bounds_;
    double tIn_ = 0, tOut_ = 0;
    openvdb::math::Vec3d in_{0.0}, out_{0.0};
    End entry_, exit_;
    // The corners the two ends were read from: one slot when both are this
    // cube's, two when the entry is carried (a slot index changes hands, not
    // eight values).
    CubeCorners corners_[2]{};
    long long carried_ = 0;
};

}  // namespace isocut
