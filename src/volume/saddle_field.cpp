#include "volume/saddle_field.h"

#include <array>

namespace isocut {

double SaddleField::exactCrossing(Vec3d o, Vec3d d, double tMin, double tMax, double T) const
{
    // (ox + t dx)(oy + t dy) - c (oz + t dz) - T
    const std::array<double, 3> k{o.x() * o.y() - c * o.z() - T, o.x() * d.y() + o.y() * d.x() - c * d.z(),
                                  d.x() * d.y()};
    const auto ts = signChangeRoots(k, tMin, tMax);
    return ts.empty() ? kNoCrossing : ts.front();
}

}  // namespace isocut
