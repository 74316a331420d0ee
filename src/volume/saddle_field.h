// The saddle value = x*y - c*z, threshold 0: a hyperbolic paraboloid, the hard
// case for cube-based surface finding. With lattice points at integers (the
// default bounds [-16, 16]^3 at res 33 give spacing 1) and c = 0.5, every
// lattice point with 2xy = z lies exactly on the surface, so many cube corners
// equal T and the "equal is outside" convention decides them, and the surface
// passes through cube edges and faces rather than only interiors.
//
// Along a ray the value is a quadratic in t, so crossings are exact.
#pragma once

#include "volume/field.h"

#include <string_view>

namespace isocut {

struct SaddleField {
    double c = 0.5;

    std::string_view name() const { return "saddle"; }
    double value(Vec3d p) const { return p.x() * p.y() - c * p.z(); }
    Vec3d gradient(Vec3d p) const { return Vec3d(p.y(), p.x(), -c); }
    double defaultThreshold() const { return 0.0; }
    Bounds defaultBounds() const { return {Vec3d(-16.0), Vec3d(16.0)}; }
    double crossingStep() const { return 1.0 / 16.0; }

    double exactCrossing(Vec3d o, Vec3d d, double tMin, double tMax, double T) const;
};

}  // namespace isocut
