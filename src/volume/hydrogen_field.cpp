#include "volume/hydrogen_field.h"

#include <cmath>

namespace isocut {

namespace {

// 1 / (4 (6a)^4 e^-4) without the a^4, which cancels against (3z^2 - r^2)^2.
const double kNorm = std::exp(4.0) / (4.0 * 1296.0);

}  // namespace

double HydrogenField::value(Vec3d p) const
{
    const Vec3d q = (p - centre) * (1.0 / scale);  // in Bohr radii
    const double r = q.length();
    const double g = 2.0 * q.z() * q.z() - q.x() * q.x() - q.y() * q.y();  // 3z^2 - r^2
    return kNorm * g * g * std::exp(-2.0 * r / 3.0);
}

Vec3d HydrogenField::gradient(Vec3d p) const
{
    const double inv = 1.0 / scale;
    const Vec3d q = (p - centre) * inv;
    const double r = q.length();
    const double g = 2.0 * q.z() * q.z() - q.x() * q.x() - q.y() * q.y();
    const double h = std::exp(-2.0 * r / 3.0);
    const Vec3d dg(-2.0 * q.x(), -2.0 * q.y(), 4.0 * q.z());
    // d(g^2 h)/dq = 2 g h dg + g^2 dh, dh = -(2/3) h q / r (which vanishes with
    // g^2 ~ r^4 at the centre); the chain rule through q = p/a adds 1/a.
    Vec3d grad = dg * (2.0 * g * h);
    if (r > 0.0) grad += q * (-g * g * h * (2.0 / 3.0) / r);
    return grad * (kNorm * inv);
}

}  // namespace isocut
