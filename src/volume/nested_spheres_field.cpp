#include "volume/nested_spheres_field.h"

#include <algorithm>
#include <cmath>

namespace isocut {

double NestedSpheresField::radial(double rho) const
{
    const double ball = inner - rho;
    const double shell = 0.5 * (outer - shellInner) - std::abs(rho - 0.5 * (shellInner + outer));
    return std::max(ball, shell);
}

Vec3d NestedSpheresField::gradient(Vec3d p) const
{
    const Vec3d q = p - centre;
    const double rho = q.length();
    if (!(rho > 0.0)) return Vec3d(0.0);
    // d(value)/d(rho) of whichever branch is the max: -1 in the ball and on
    // the shell's outer half, +1 on its inner half.
    const double ball = inner - rho;
    const double mid = 0.5 * (shellInner + outer);
    const double shell = 0.5 * (outer - shellInner) - std::abs(rho - mid);
    const double slope = ball >= shell ? -1.0 : (rho < mid ? 1.0 : -1.0);
    return q * (slope / rho);
}

std::vector<double> NestedSpheresField::surfaceRadii(double T) const
{
    // Each branch contributes its solution only strictly inside its own
    // piece: at the kink or a peak the profile touches T without crossing.
    std::vector<double> r;
    const double mid = 0.5 * (shellInner + outer);
    if (const double b = inner - T; b > 0.0 && b < kink()) r.push_back(b);
    if (const double b = shellInner + T; b > kink() && b < mid) r.push_back(b);
    if (const double b = outer - T; b > mid) r.push_back(b);
    return r;
}

double NestedSpheresField::exactCrossing(Vec3d o, Vec3d d, double tMin, double tMax, double T) const
{
    double best = kNoCrossing;
    for (double radius : surfaceRadii(T)) {
        const auto ts = raySphereCrossings(centre, radius, o, d, tMin, tMax);
        if (!ts.empty()) best = std::min(best, ts.front());
    }
    return best;
}

}  // namespace isocut
