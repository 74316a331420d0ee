// The paper's span test (linear_hits.h) for many spans at once, in SIMD
// lanes: a caster that needs every hit of its rays (the intersection buffer)
// records the spans of their transverse cubes, tests them together, and
// reads the hits back in ray order.
//
// Bit for bit LinearFinder's hits: the same snapped span ends (ray_cubic.h's
// spanSegment), the same face values, the same crossing, each lane doing the
// scalar code's IEEE operations in its order (this file builds with
// -ffp-contract=off; clamps and max as the scalar selects). Ends are read
// against the volume's value bounds' tolerance, as the finder reads them
// first (setValueBounds); a span with an end within that tolerance of T, which
// the finder would refine from the end's own corners, is left to the caller
// (Fallback), as is any span the lanes did not cover. Written once with
// Highway and chosen at run time, like the cut row kernels.
//
// The finder's carry of F(exit) into the next cube (linear_hits.h) changes no
// bit, so spans may be tested in any grouping: those of one ray, or a tile's.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/cube_ray.h"
#include "intersect/hit.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace isocut {

// Spans as structures of arrays, appended in any order.
class LinearSpanBatch {
  public:
    void clear();
    void push(const CubeCorners& c, const CubeRay& r);
    std::size_t size() const { return tIn_.size(); }

    enum class Result : std::uint8_t { None, Hit, Fallback };
    // Tests every span against T, with tolerance the finder's first one
    // (EndRange{lo, hi}.tolerance(T) of the volume's bounds).
    void test(double T, double tolerance);
    // After test(): span i's result, and its hit where Hit.
    Result result(std::size_t i) const { return Result(result_[i]); }
    Hit hit(std::size_t i) const;

    // The Highway target the lanes run on ("AVX3", "AVX2", ...).
    static const char* target();

  private:
    std::vector<float> c_[8];
    std::vector<double> o_[3], d_[3], tIn_, tOut_;
    std::vector<std::uint8_t> result_, enter_;
    std::vector<double> t_, p_[3];
};

}  // namespace isocut
