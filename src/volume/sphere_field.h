// A solid sphere as a signed distance: value = radius - |p - centre|, positive
// inside, so threshold T gives the sphere of radius (radius - T) and the value
// itself is the exact distance to every level set. The simplest surface with a
// known answer: hits, normals and depths can all be checked in closed form.
#pragma once

#include "volume/field.h"

#include <string_view>

namespace isocut {

struct SphereField {
    Vec3d centre{0.0, 0.0, 0.0};
    double radius = 0.75;

    std::string_view name() const { return "sphere"; }
    double value(Vec3d p) const { return radius - (p - centre).length(); }
    // -(p - c)/|p - c|; zero at the centre, where the distance has a cone point.
    Vec3d gradient(Vec3d p) const;
    double defaultThreshold() const { return 0.0; }
    Bounds defaultBounds() const { return {}; }  // [-1, 1]^3
    double crossingStep() const { return radius / 16.0; }

    double exactCrossing(Vec3d o, Vec3d d, double tMin, double tMax, double T) const;
    double signedDistance(Vec3d p, double T) const { return value(p) - T; }
};

}  // namespace isocut
