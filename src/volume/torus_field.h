// A torus about the z axis as a signed distance: value = r - dist(p, core
// circle), where the core circle has radius R in the plane z = centre.z.
// Positive inside; threshold T gives the torus of tube radius r - T and the
// value is the exact distance to every level set. Its ray crossings are the
// roots of a quartic (solved by signChangeRoots; level sets whose tube radius
// reaches R, self-intersecting spindles, are bracketed numerically), and rays
// see up to four hits, so it exercises pairs of crossings and silhouettes a
// sphere cannot.
#pragma once

#include "volume/field.h"

#include <string_view>

namespace isocut {

struct TorusField {
    Vec3d centre{0.0, 0.0, 0.0};
    double R = 0.6;   // core circle radius
    double r = 0.25;  // tube radius

    std::string_view name() const { return "torus"; }
    double value(Vec3d p) const;
    // Undefined on the core circle (returned as zero) and on the z axis,
    // where every core point is nearest (the one on +x is taken).
    Vec3d gradient(Vec3d p) const;
    double defaultThreshold() const { return 0.0; }
    Bounds defaultBounds() const { return {}; }  // [-1, 1]^3
    double crossingStep() const { return r / 16.0; }

    double exactCrossing(Vec3d o, Vec3d d, double tMin, double tMax, double T) const;
    double signedDistance(Vec3d p, double T) const { return value(p) - T; }
};

}  // namespace isocut
