#include "intersect/normals.h"

#include <algorithm>
#include <cmath>

namespace isocut {
namespace {

// v / |v|, or false when v is zero or not finite. Divides by the largest
// component first so that squaring neither underflows nor overflows.
bool normalizeSafe(openvdb::math::Vec3d v, openvdb::math::Vec3d& out)
{
    const double m = std::max({std::abs(v.x()), std::abs(v.y()), std::abs(v.z())});
    if (!(m > 0) || !std::isfinite(m)) return false;
    const openvdb::math::Vec3d s(v.x() / m, v.y() / m, v.z() / m);
    const double len = std::sqrt(s.x() * s.x() + s.y() * s.y() + s.z() * s.z());
    out = s / len;
    return true;
}

// One component of the paper's gradient at corner coordinate c (0 or 1) along
// an axis: central where both neighbours exist, one-sided at the border.
double difference(float below, float here, float other, float beyond, int c, bool lowBorder, bool highBorder)
{
    // here = F(c), other = F(1 − c); below = F(−1), beyond = F(2).
    if (c == 0) return lowBorder ? double(other) - here : 0.5 * (double(other) - below);
    return highBorder ? double(here) - other : 0.5 * (double(beyond) - other);
}

}  // namespace

CubeCorners CubeNeighbourhood::corners() const
{
    CubeCorners c;
    for (int b = 0; b < 8; ++b) c.v[b] = at(b & 1, (b >> 1) & 1, (b >> 2) & 1);
    return c;
}

CornerGradients cornerGradients(const CubeNeighbourhood& n)
{
    CornerGradients c;
    for (int b = 0; b < 8; ++b) {
        const int i = b & 1, j = (b >> 1) & 1, k = (b >> 2) & 1;
        const float here = n.at(i, j, k);
        const double gx = difference(n.at(-1, j, k), here, n.at(1 - i, j, k), n.at(2, j, k), i,
                                     n.border & BorderLowX, n.border & BorderHighX);
        const double gy = difference(n.at(i, -1, k), here, n.at(i, 1 - j, k), n.at(i, 2, k), j,
                                     n.border & BorderLowY, n.border & BorderHighY);
        const double gz = difference(n.at(i, j, -1), here, n.at(i, j, 1 - k), n.at(i, j, 2), k,
                                     n.border & BorderLowZ, n.border & BorderHighZ);
        c.g[b] = openvdb::math::Vec3d(gx, gy, gz);
    }
    return c;
}

openvdb::math::Vec3d blendCornerGradients(const CornerGradients& c, openvdb::math::Vec3d p)
{
    openvdb::math::Vec3d g(0, 0, 0);
    for (int b = 0; b < 8; ++b) {
        const int i = b & 1, j = (b >> 1) & 1, k = (b >> 2) & 1;
        const double w = (i ? p.x() : 1 - p.x()) * (j ? p.y() : 1 - p.y()) * (k ? p.z() : 1 - p.z());
        g += w * c.g[b];
    }
    return g;
}

openvdb::math::Vec3d paperGradient(const CubeNeighbourhood& n, openvdb::math::Vec3d p)
{
    return blendCornerGradients(cornerGradients(n), p);
}

openvdb::math::Vec3d surfaceNormal(openvdb::math::Vec3d gradient, openvdb::math::Vec3d rayDir)
{
    openvdb::math::Vec3d n;
    if (normalizeSafe(-gradient, n)) return n;
    if (normalizeSafe(-rayDir, n)) return n;
    return {0, 0, 1};
}

openvdb::math::Vec3d worldNormal(openvdb::math::Vec3d indexNormal, openvdb::math::Vec3d spacing)
{
    openvdb::math::Vec3d n;
    const openvdb::math::Vec3d w(indexNormal.x() / spacing.x(), indexNormal.y() / spacing.y(),
                                 indexNormal.z() / spacing.z());
    if (normalizeSafe(w, n)) return n;
    if (normalizeSafe(indexNormal, n)) return n;
    return {0, 0, 1};
}

}  // namespace isocut
