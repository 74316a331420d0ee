// A hydrogen-like orbital density, |psi_320|^2 (the 3d_z^2 orbital), which has
// the look of the classic "hydrogen" dataset: two lobes along z and a ring in
// the xy plane, separated by nodal cones at cos^2(theta) = 1/3.
//
//   psi_320 ~ (r/a)^2 exp(-r / 3a) (3 cos^2 theta - 1), so
//   value   = (3 z^2 - r^2)^2 exp(-2r / 3a) / (4 (6a)^4 exp(-4))
//
// with a = `scale` (the Bohr radius in world units) and r, z measured from
// `centre`. Normalised so the lobes peak at exactly 1 (on the z axis at
// r = 6a); the ring peaks at 1/4 (in the plane z = 0, r = 6a). Range [0, 1].
// At the default T = 0.05 both lobes and the ring are closed surfaces, the
// lobes reaching r ~ 16.6a (0.83 with the default scale 0.05).
#pragma once

#include "volume/field.h"

#include <string_view>

namespace isocut {

struct HydrogenField {
    Vec3d centre{0.0, 0.0, 0.0};
    double scale = 0.05;  // Bohr radius a, in world units

    std::string_view name() const { return "hydrogen"; }
    double value(Vec3d p) const;
    Vec3d gradient(Vec3d p) const;
    double defaultThreshold() const { return 0.05; }
    Bounds defaultBounds() const { return {}; }  // [-1, 1]^3
    // The narrowest feature is the gap at a nodal cone, a few a wide at T.
    double crossingStep() const { return scale / 16.0; }
};

}  // namespace isocut
