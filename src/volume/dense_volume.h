// A dense block of float samples: what every file reader and generator produces
// before the volume becomes an OpenVDB grid (volume/density_grid.h). Kept free of
// OpenVDB so readers and generators compile fast and test without it.
//
// Conventions (docs/ARCHITECTURE.md): voxel (i,j,k) sits at index-space point
// (i,j,k); x varies fastest in `values`; world = origin + sum over a of
// index[a] * spacing[a] * axes[a]: axes[a] is the unit world direction of index
// axis a (the direction cosines of DICOM, NIfTI, MetaImage, VTK). The identity
// (the default) is the plain origin + spacing * index of headerless formats.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace isocut {

struct DenseVolume {
    std::array<int, 3> dims{0, 0, 0};
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    std::array<double, 3> origin{0.0, 0.0, 0.0};
    std::array<std::array<double, 3>, 3> axes{{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
    std::vector<float> values;  // dims[0] * dims[1] * dims[2], x fastest
    std::string source;         // where it came from, for metadata and messages

    std::size_t voxelCount() const { return std::size_t(dims[0]) * dims[1] * dims[2]; }
    std::size_t index(int i, int j, int k) const { return (std::size_t(k) * dims[1] + j) * dims[0] + i; }
    float at(int i, int j, int k) const { return values[index(i, j, k)]; }
    float& at(int i, int j, int k) { return values[index(i, j, k)]; }
};

// Throws isocut::Error unless every dim is ≥ 1 and the voxel count (times
// bytesPerVoxel) fits in memory-addressable sizes. `what` names the input.
std::size_t checkedVoxelCount(const std::array<long long, 3>& dims, std::size_t bytesPerVoxel,
                              const std::string& what);

// The voxels lo .. lo + dims - 1 of v (inside it), with v's geometry: voxel
// (i, j, k) of the result is voxel lo + (i, j, k) of v, so a caller placing it
// at index lo (makeDensityGrid's offset) keeps every voxel's world position.
DenseVolume cropVolume(const DenseVolume& v, const std::array<int, 3>& lo, const std::array<int, 3>& dims);

// The voxels min .. max (inclusive) of a volume of `extent` voxels, widened
// down to leaf boundaries (multiples of 8) and cut at the volume's end: the
// box a brick reads of a dense file, so its blocks are leaves at their own
// index (makeDensityGrid's offset).
struct VoxelBox {
    std::array<int, 3> lo{0, 0, 0}, dims{0, 0, 0};
};
VoxelBox leafAlignedBox(const std::array<int, 3>& min, const std::array<int, 3>& max,
                        const std::array<long long, 3>& extent);

// Non-finite voxels: a count and the first one's coordinate.
struct NonFiniteReport {
    std::size_t count = 0;
    std::array<int, 3> first{-1, -1, -1};
};
NonFiniteReport findNonFinite(const DenseVolume& v);

// The refusal of a volume holding NaN or Inf: source, the count, the first.
std::string nonFiniteMessage(const std::string& source, const NonFiniteReport& r);

// Throws isocut::Error naming the count and first coordinate when v holds NaN or
// Inf, unless replacement is given, in which case those voxels take that value.
void handleNonFinite(DenseVolume& v, const float* replacement);

// Value range of the finite voxels.
struct MinMax {
    float min = 0, max = 0;
};
MinMax valueRange(const DenseVolume& v);

}  // namespace isocut
