// The Marschner–Lobb test signal (S. R. Marschner and R. J. Lobb, "An
// evaluation of reconstruction filters for volume rendering", Proc. IEEE
// Visualization '94, pp. 100–107), the standard probe of how a renderer's
// reconstruction handles frequencies near the sampling limit:
//
//   rho(x,y,z) = (1 - sin(pi z / 2) + alpha (1 + rho_r(sqrt(x^2 + y^2)))) / (2 (1 + alpha))
//   rho_r(r)   = cos(2 pi f_M cos(pi r / 2))
//
// with alpha = 0.25 and f_M = 6, over [-1, 1]^3 (the paper samples it on a
// 40^3 lattice; 41^3 puts a voxel at each end), rendered at T = 0.5. Values lie
// in [0, 1].
#pragma once

#include "volume/field.h"

#include <numbers>
#include <string_view>

namespace isocut {

struct MarschnerLobbField {
    double alpha = 0.25;
    double fM = 6.0;

    std::string_view name() const { return "ml"; }
    double value(Vec3d p) const;
    Vec3d gradient(Vec3d p) const;
    double defaultThreshold() const { return 0.5; }
    Bounds defaultBounds() const { return {}; }  // [-1, 1]^3
    // The radial phase 2 pi f_M cos(pi r / 2) turns at most pi^2 f_M per unit
    // length: a period of 2 / (pi f_M); march 1/64 of it.
    double crossingStep() const { return 2.0 / (std::numbers::pi * fM) / 64.0; }
};

}  // namespace isocut
