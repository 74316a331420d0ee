// The eight values at the corners of one cube and the trilinear interpolant
// they define: the field every hit finder in this module intersects, and the
// field whose analytic gradient gives the exact normal.
//
// Cube-local coordinates: the cube is [0,1]^3 and corner b sits at
// (b&1, (b>>1)&1, (b>>2)&1), the same corner order as transverse/cube_flag.h.
// Evaluation is in double: corners are floats, but 16-bit CT values with a
// threshold between two of them, or values that differ in the 7th digit, need
// more than float to interpolate without losing the surface.
#pragma once

#include <openvdb/math/Vec3.h>

#include <algorithm>

namespace isocut {

struct CubeCorners {
    float v[8];

    float operator[](int b) const { return v[b]; }
    // As a tree, not a scan: independent comparisons (the tracer asks per
    // cube). The halves first, lane by lane, so that the compiler makes one
    // vector min (max) of the two; the value min_element and max_element give
    // (a zero's sign aside, which no caller reads: they compare or subtract).
    // Always inline: GCC otherwise calls them from the tracer's cube visit,
    // per cube of a several-surface cast (2% of CThead's skin-and-bone buffer).
    [[gnu::always_inline]] float min() const
    {
        float m[4];
        for (int i = 0; i < 4; ++i) m[i] = std::min(v[i], v[i + 4]);
        return std::min(std::min(m[0], m[1]), std::min(m[2], m[3]));
    }
    [[gnu::always_inline]] float max() const
    {
        float m[4];
        for (int i = 0; i < 4; ++i) m[i] = std::max(v[i], v[i + 4]);
        return std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
    }
};

// The trilinear interpolant at p. Points outside [0,1]^3 extrapolate; callers
// that want interpolation clamp first.
inline double trilinear(const CubeCorners& c, openvdb::math::Vec3d p)
{
    const double x = p.x(), y = p.y(), z = p.z();
    // Interpolate along x, then y, then z: each step is a convex combination
    // for points inside the cube, so the result never leaves the corner range.
    const double e00 = c.v[0] + x * (double(c.v[1]) - c.v[0]);
    const double e10 = c.v[2] + x * (double(c.v[3]) - c.v[2]);
    const double e01 = c.v[4] + x * (double(c.v[5]) - c.v[4]);
    const double e11 = c.v[6] + x * (double(c.v[7]) - c.v[6]);
    const double f0 = e00 + y * (e10 - e00);
    const double f1 = e01 + y * (e11 - e01);
    return f0 + z * (f1 - f0);
}

// The analytic gradient of the trilinear interpolant at p, in value units per
// index unit (index space; see normals.h for world space).
inline openvdb::math::Vec3d trilinearGradient(const CubeCorners& c, openvdb::math::Vec3d p)
{
    const double x = p.x(), y = p.y(), z = p.z();
    const double X = 1 - x, Y = 1 - y, Z = 1 - z;
    const double v0 = c.v[0], v1 = c.v[1], v2 = c.v[2], v3 = c.v[3];
    const double v4 = c.v[4], v5 = c.v[5], v6 = c.v[6], v7 = c.v[7];
    const double gx = ((v1 - v0) * Y + (v3 - v2) * y) * Z + ((v5 - v4) * Y + (v7 - v6) * y) * z;
    const double gy = ((v2 - v0) * X + (v3 - v1) * x) * Z + ((v6 - v4) * X + (v7 - v5) * x) * z;
    const double gz = ((v4 - v0) * X + (v5 - v1) * x) * Y + ((v6 - v2) * X + (v7 - v3) * x) * y;
    return {gx, gy, gz};
}

}  // namespace isocut
