#include "volume/torus_field.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace isocut {

double TorusField::value(Vec3d p) const
{
    const Vec3d q = p - centre;
    const double rho = std::sqrt(q.x() * q.x() + q.y() * q.y());
    return r - std::sqrt((rho - R) * (rho - R) + q.z() * q.z());
}

Vec3d TorusField::gradient(Vec3d p) const
{
    const Vec3d q = p - centre;
    const double rho = std::sqrt(q.x() * q.x() + q.y() * q.y());
    // Unit vector from the nearest core point to p, negated.
    const double ex = rho > 0.0 ? q.x() / rho : 1.0, ey = rho > 0.0 ? q.y() / rho : 0.0;
    const double dr = rho - R, dz = q.z();
    const double len = std::sqrt(dr * dr + dz * dz);
    if (!(len > 0.0)) return Vec3d(0.0);
    return Vec3d(ex * dr, ey * dr, dz) * (-1.0 / len);
}

double TorusField::exactCrossing(Vec3d o, Vec3d d, double tMin, double tMax, double T) const
{
    const double a = r - T;  // tube radius of the level set
    if (!(a > 0.0)) return kNoCrossing;
    // With q = o - centre + t d, inside is A < 2 R rho (A = |q|^2 + R^2 - a^2,
    // rho the distance from the axis); squaring gives the quartic
    // A^2 - 4 R^2 rho^2 = (A - 2 R rho)(A + 2 R rho). For a < R the second
    // factor is at least R^2 - a^2 > 0, so the quartic changes sign exactly
    // where the ray crosses. A spindle torus (a >= R) has a second factor that
    // vanishes on the axis, where the quartic only touches zero at real
    // crossings: those level sets are bracketed numerically instead.
    if (!(a < R)) return bracketedCrossing(*this, o, d, tMin, tMax, T);
    const Vec3d q = o - centre;
    const double dd = d.dot(d), qd = q.dot(d);
    const double K = q.dot(q) + R * R - a * a;
    const double e2 = d.x() * d.x() + d.y() * d.y();
    const double e1 = q.x() * d.x() + q.y() * d.y();
    const double e0 = q.x() * q.x() + q.y() * q.y();
    const double R4 = 4.0 * R * R;
    const std::array<double, 5> c{
        K * K - R4 * e0, 4.0 * qd * K - R4 * 2.0 * e1, 4.0 * qd * qd + 2.0 * dd * K - R4 * e2, 4.0 * dd * qd,
        dd * dd,
    };
    const auto ts = signChangeRoots(c, tMin, tMax);
    return ts.empty() ? kNoCrossing : ts.front();
}

}  // namespace isocut
