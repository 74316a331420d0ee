#include "volume/sphere_field.h"

namespace isocut {

Vec3d SphereField::gradient(Vec3d p) const
{
    const Vec3d q = p - centre;
    const double len = q.length();
    return len > 0.0 ? q * (-1.0 / len) : Vec3d(0.0);
}

double SphereField::exactCrossing(Vec3d o, Vec3d d, double tMin, double tMax, double T) const
{
    if (!(radius - T > 0.0)) return kNoCrossing;  // the level set is empty or a point
    const auto ts = raySphereCrossings(centre, radius - T, o, d, tMin, tMax);
    return ts.empty() ? kNoCrossing : ts.front();
}

}  // namespace isocut
