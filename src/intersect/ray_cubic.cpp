#include "intersect/ray_cubic.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace isocut {

double RayCubic::tolerance() const
{
    return 64 * DBL_EPSILON * scale;
}

bool RayCubic::flat() const
{
    const double tol = tolerance();
    return std::abs(c[1]) <= tol && std::abs(c[2]) <= tol && std::abs(c[3]) <= tol;
}

EndRange endRange(const CubeCorners& c, openvdb::math::Vec3d p)
{
    // Corner b has zero weight at p when p lies on the face opposite it along
    // some axis: on u_a = 0 the corners with bit a set, on u_a = 1 those
    // without. A mask rather than a test per corner and axis: this runs twice
    // per cube on every finder's hot path.
    constexpr unsigned kWithBit[3] = {0xAA, 0xCC, 0xF0};  // corners b with bit a set
    unsigned reads = 0xFF;
    for (int a = 0; a < 3; ++a) {
        if (p[a] == 0) reads &= ~kWithBit[a];
        if (p[a] == 1) reads &= kWithBit[a];
    }
    EndRange r{INFINITY, -INFINITY};
    for (int b = 0; b < 8; ++b) {
        const double v = c.v[b];
        const bool read = (reads >> b) & 1u;
        r.lo = read ? std::min(r.lo, v) : r.lo;
        r.hi = read ? std::max(r.hi, v) : r.hi;
    }
    return r;
}

double endTolerance(const CubeCorners& c, openvdb::math::Vec3d p, double T)
{
    return endRange(c, p).tolerance(T);
}

RayCubic rayCubic(const CubeCorners& corners, openvdb::math::Vec3d P, openvdb::math::Vec3d Q, double T,
                  const EndRange* bounds)
{
    // Each corner's trilinear weight is a product of three factors linear in u
    // (x or 1 - x along the segment, and so on); expanding the products gives
    // the cubic's coefficients corner by corner (Marmitt et al. 2004). For
    // points in the cube every factor lies in [0, 1], so no term is larger
    // than the corner value it multiplies.
    const openvdb::math::Vec3d D = Q - P;
    double w0[3][2], w1[3][2];  // [axis][bit]: factor = w0 + u * w1
    for (int a = 0; a < 3; ++a) {
        w0[a][0] = 1 - P[a];
        w1[a][0] = -D[a];
        w0[a][1] = P[a];
        w1[a][1] = D[a];
    }
    RayCubic g;
    // Unrolled, each corner's factors are registers rather than loads indexed
    // by its bits; the operations and their order are the loop's, so the
    // coefficients are bitwise the same.
#pragma GCC unroll 8
    for (int b = 0; b < 8; ++b) {
        const int bx = b & 1, by = (b >> 1) & 1, bz = (b >> 2) & 1;
        const double v = double(corners.v[b]) - T;
        const double a0 = w0[0][bx], a1 = w1[0][bx];
        const double b0 = w0[1][by], b1 = w1[1][by];
        const double c0 = w0[2][bz], c1 = w1[2][bz];
        g.c[0] += v * (a0 * b0 * c0);
        g.c[1] += v * (a1 * b0 * c0 + a0 * b1 * c0 + a0 * b0 * c1);
        g.c[2] += v * (a1 * b1 * c0 + a1 * b0 * c1 + a0 * b1 * c1);
        g.c[3] += v * (a1 * b1 * c1);
        g.atExit += v * ((bx ? Q.x() : 1 - Q.x()) * (by ? Q.y() : 1 - Q.y()) * (bz ? Q.z() : 1 - Q.z()));
        g.scale = std::max(g.scale, std::abs(v));
    }
    if (bounds) {
        const double wide = bounds->tolerance(T);
        g.tolIn = sideOf(g.c[0], wide) == Side::AtT ? endTolerance(corners, P, T) : wide;
        g.tolOut = sideOf(g.atExit, wide) == Side::AtT ? endTolerance(corners, Q, T) : wide;
        return g;
    }
    g.tolIn = endTolerance(corners, P, T);
    g.tolOut = endTolerance(corners, Q, T);
    return g;
}

}  // namespace isocut
