// The paper's span test (linear_hits.h) for many spans at once, in SIMD
// lanes: a caster that needs every hit of a ray (the intersection buffer,
// probes: RayTracer::traceAll) records the spans of its transverse cubes,
// tests them together, and reads the hits back in ray order.
//
// Bit for bit LinearFinder's hits: the same snapped span ends (ray_cubic.h's
// spanSegment), the same face values, the same crossing, each lane doing the
// scalar code's IEEE operations in its order (this file builds with
// -ffp-contract=off; clamps and max as the scalar selects). Ends are read
// against the volume's value bounds' tolerance, as the finder reads them
// first (setValueBounds); a span with an end within that tolerance of T, which
// the finder would refine from the end's own corners, is left to the caller
// (Fallback). A batch is padded to whole vectors with empty spans, so a
// ray's few spans run in lanes too. Written once with Highway and chosen at
// run time, like the cut row kernels.
//
// The finder's carry of F(exit) into the next cube (linear_hits.h) changes no
// bit, so spans may be tested in any grouping. One ray's at a time measured
// faster than a tile's (BENCHMARKS.md, twenty-first session): the hits' normals then
// read the neighbourhoods the walk has just read.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/cube_ray.h"
#include "intersect/hit.h"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace isocut {

// Spans as structures of arrays, appended in any order.
class LinearSpanBatch {
  public:
    void clear() { n_ = 0; }
    // Inline, into the traversal's visit: one store per field, the arrays
    // grown by doubling and reused from ray to ray.
    void push(const CubeCorners& c, const CubeRay& r)
    {
        if (n_ + 8 > tIn_.size()) grow();
        for (int b = 0; b < 8; ++b) c_[b][n_] = c.v[b];
        for (int a = 0; a < 3; ++a) {
            o_[a][n_] = r.origin[a];
            d_[a][n_] = r.dir[a];
        }
        tIn_[n_] = r.tIn;
        tOut_[n_] = r.tOut;
        ++n_;
    }
    std::size_t size() const { return n_; }

    enum class Result : std::uint8_t { None, Hit, Fallback };
    // Tests every span against T, with tolerance the finder's first one
    // (EndRange{lo, hi}.tolerance(T) of the volume's bounds).
    void test(double T, double tolerance);
    // After test(): span i's result, and its hit where Hit.
    Result result(std::size_t i) const { return Result(result_[i]); }
    Hit hit(std::size_t i) const;
    // Span i as it was pushed (for the finder, where the lanes leave it).
    std::pair<CubeCorners, CubeRay> span(std::size_t i) const;

    // The Highway target the lanes run on ("AVX3", "AVX2", ...).
    static const char* target();

  private:
    void grow();
    std::size_t n_ = 0;
    std::vector<float> c_[8];
    std::vector<double> o_[3], d_[3], tIn_, tOut_;
    std::vector<std::uint8_t> result_, enter_;
    std::vector<double> t_, p_[3];
};

}  // namespace isocut
