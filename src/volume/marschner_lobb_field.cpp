#include "volume/marschner_lobb_field.h"

#include <cmath>
#include <numbers>

namespace isocut {

using std::numbers::pi;

double MarschnerLobbField::value(Vec3d p) const
{
    const double r = std::sqrt(p.x() * p.x() + p.y() * p.y());
    const double rhoR = std::cos(2.0 * pi * fM * std::cos(pi * r / 2.0));
    return (1.0 - std::sin(pi * p.z() / 2.0) + alpha * (1.0 + rhoR)) / (2.0 * (1.0 + alpha));
}

Vec3d MarschnerLobbField::gradient(Vec3d p) const
{
    const double r = std::sqrt(p.x() * p.x() + p.y() * p.y());
    const double k = 1.0 / (2.0 * (1.0 + alpha));
    // d rho_r / dr = sin(2 pi f_M cos(pi r/2)) * pi^2 f_M sin(pi r/2); the
    // x/r, y/r of dr/dx, dr/dy pair with sin(pi r/2) into the smooth
    // sin(pi r/2)/r, which tends to pi/2 on the axis.
    const double sinc = r > 1e-8 ? std::sin(pi * r / 2.0) / r : pi / 2.0;
    const double radial = alpha * std::sin(2.0 * pi * fM * std::cos(pi * r / 2.0)) * pi * pi * fM * sinc;
    return Vec3d(k * radial * p.x(), k * radial * p.y(), -k * (pi / 2.0) * std::cos(pi * p.z() / 2.0));
}

}  // namespace isocut
