// Sampling an analytic field into a DenseVolume: the lattice of world points
// origin + spacing * (i, j, k), origin = bounds.min, and
// spacing = (max - min) / (n - 1) per axis (so the first and last voxels sit on
// the bounds) unless a spacing is given, in which case the lattice starts at
// min and may stop short of (or pass) max. Voxel (i,j,k) is
// float(field.value(origin + spacing * (i,j,k))), the world point computed
// exactly as written there, so tests can recompute any voxel bit for bit.
#pragma once

#include "volume/any_field.h"
#include "volume/dense_volume.h"

#include <array>
#include <optional>
#include <string>

namespace isocut {

struct GridSpec {
    std::array<int, 3> res{64, 64, 64};
    Bounds bounds;
    std::optional<std::array<double, 3>> spacing;  // overrides the bounds' max
};

// The spacing a GridSpec gives. Throws isocut::Error naming the problem when a
// resolution is below 2 without an explicit spacing, a spacing is not
// positive, or bounds are empty (max <= min) or not finite.
std::array<double, 3> gridSpacing(const GridSpec& grid);

// Samples field over grid, in parallel over z slices (TBB). `source` becomes
// the volume's source (the spec string, e.g. "generate:torus:res=128").
DenseVolume generate(const Field& field, const GridSpec& grid, const std::string& source);

}  // namespace isocut
