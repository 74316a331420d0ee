// The paper's Fig. 4 scene: a solid inner sphere inside a spherical shell, so
// one threshold gives both surfaces and a cut through the shell reveals the
// sphere. As a function of rho = |p - centre|:
//
//   value = max(inner - rho,                                  (the inner ball)
//               (outer - shellInner)/2 - |rho - (shellInner + outer)/2|)  (the shell)
//
// i.e. the signed distance (positive inside) to the union of the ball
// rho < inner and the shell shellInner < rho < outer. At the default T = 0
// the surfaces are the spheres rho = inner, shellInner and outer. Along rho
// the value falls from the ball to a kink at (inner + shellInner)/2, rises to
// the shell's middle and falls again: at threshold T the surfaces are
// rho = inner - T, shellInner + T and outer - T, each present while it stays
// on its own branch.
#pragma once

#include "volume/field.h"

#include <string_view>
#include <vector>

namespace isocut {

struct NestedSpheresField {
    Vec3d centre{0.0, 0.0, 0.0};
    double inner = 0.3;       // radius of the solid inner sphere
    double shellInner = 0.6;  // the shell's inner radius
    double outer = 0.8;       // the shell's outer radius

    std::string_view name() const { return "nested"; }
    double value(Vec3d p) const { return radial((p - centre).length()); }
    Vec3d gradient(Vec3d p) const;
    double defaultThreshold() const { return 0.0; }
    Bounds defaultBounds() const { return {}; }  // [-1, 1]^3
    double crossingStep() const { return (outer - shellInner) / 16.0; }

    double exactCrossing(Vec3d o, Vec3d d, double tMin, double tMax, double T) const;
    // value - T: exact while the three surfaces of T are disjoint spheres
    // (kinkValue() < T < min(inner, (outer - shellInner)/2)).
    double signedDistance(Vec3d p, double T) const { return value(p) - T; }

    double radial(double rho) const;
    double kink() const { return 0.5 * (inner + shellInner); }
    double kinkValue() const { return inner - kink(); }
    // The radii where the radial profile crosses T (ascending).
    std::vector<double> surfaceRadii(double T) const;
};

}  // namespace isocut
