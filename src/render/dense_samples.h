// The density as a dense float block over the volume's domain: what the hit
// finders read their corner values from. Eight loads per transverse cube, no
// tree walk: a ValueAccessor lookup costs more than the hit test itself.
// Light header (no OpenVDB); render_volume.cpp fills it from the grid.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/normals.h"

#include <array>
#include <cstddef>
#include <vector>

namespace isocut {

struct DenseSamples {
    std::array<int, 3> origin{0, 0, 0};  // index of the first voxel
    std::array<int, 3> dims{0, 0, 0};
    std::vector<float> values;  // x fastest

    std::size_t offset(int x, int y, int z) const
    {
        return (std::size_t(z - origin[2]) * std::size_t(dims[1]) + std::size_t(y - origin[1])) *
                   std::size_t(dims[0]) +
               std::size_t(x - origin[0]);
    }
    float at(int x, int y, int z) const { return values[offset(x, y, z)]; }
    bool contains(int x, int y, int z) const
    {
        return unsigned(x - origin[0]) < unsigned(dims[0]) && unsigned(y - origin[1]) < unsigned(dims[1]) &&
               unsigned(z - origin[2]) < unsigned(dims[2]);
    }

    // Corner b of cube c is voxel c + (b&1, (b>>1)&1, (b>>2)&1). Precondition:
    // the cube lies in the domain (every cube a traversal reports does).
    CubeCorners corners(const std::array<int, 3>& c) const
    {
        const std::size_t o = offset(c[0], c[1], c[2]);
        const std::size_t sy = std::size_t(dims[0]), sz = std::size_t(dims[0]) * std::size_t(dims[1]);
        const float* p = values.data() + o;
        return CubeCorners{{p[0], p[1], p[sy], p[sy + 1], p[sz], p[sz + 1], p[sz + sy], p[sz + sy + 1]}};
    }

    // The cube's 4x4x4 neighbourhood for the paper's normals, with the sides
    // where the domain ends marked (the differences become one-sided there).
    CubeNeighbourhood neighbourhood(const std::array<int, 3>& c) const;

    // Trilinear value at an index-space point, clamped to the domain.
    float trilinear(double x, double y, double z) const;
};

}  // namespace isocut
