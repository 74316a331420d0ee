// An independent reference for what the renderer reads of a density grid: the
// active voxels' bounding box copied densely by OpenVDB's own
// tools::copyToDense (x fastest), with the corner, neighbourhood and
// trilinear rules written out plainly over that array. The renderer reads
// the tree directly (render/tree_samples.h); its tests compare it with this.
#pragma once

#include "intersect/cube_corners.h"
#include "intersect/normals.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace isocut::testing {

struct DenseCopy {
    std::array<int, 3> origin{0, 0, 0};
    std::array<int, 3> dims{0, 0, 0};
    std::vector<float> values;  // x fastest

    explicit DenseCopy(const openvdb::FloatGrid& grid)
    {
        const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
        if (box.empty()) return;
        origin = {box.min().x(), box.min().y(), box.min().z()};
        dims = {box.dim().x(), box.dim().y(), box.dim().z()};
        values.resize(std::size_t(box.volume()));
        openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box, values.data());
        openvdb::tools::copyToDense(grid, dense);
    }

    bool contains(int x, int y, int z) const
    {
        return unsigned(x - origin[0]) < unsigned(dims[0]) && unsigned(y - origin[1]) < unsigned(dims[1]) &&
               unsigned(z - origin[2]) < unsigned(dims[2]);
    }
    float at(int x, int y, int z) const
    {
        return values[(std::size_t(z - origin[2]) * std::size_t(dims[1]) + std::size_t(y - origin[1])) *
                          std::size_t(dims[0]) +
                      std::size_t(x - origin[0])];
    }
    CubeCorners corners(const std::array<int, 3>& c) const
    {
        CubeCorners out;
        for (int b = 0; b < 8; ++b)
            out.v[b] = at(c[0] + (b & 1), c[1] + ((b >> 1) & 1), c[2] + ((b >> 2) & 1));
        return out;
    }
    CubeNeighbourhood neighbourhood(const std::array<int, 3>& c) const
    {
        CubeNeighbourhood n;
        if (c[0] - 1 < origin[0]) n.border |= BorderLowX;
        if (c[0] + 2 > origin[0] + dims[0] - 1) n.border |= BorderHighX;
        if (c[1] - 1 < origin[1]) n.border |= BorderLowY;
        if (c[1] + 2 > origin[1] + dims[1] - 1) n.border |= BorderHighY;
        if (c[2] - 1 < origin[2]) n.border |= BorderLowZ;
        if (c[2] + 2 > origin[2] + dims[2] - 1) n.border |= BorderHighZ;
        for (int k = -1; k <= 2; ++k)
            for (int j = -1; j <= 2; ++j)
                for (int i = -1; i <= 2; ++i) {
                    const int x = c[0] + i, y = c[1] + j, z = c[2] + k;
                    n.at(i, j, k) = contains(x, y, z) ? at(x, y, z) : 0.f;
                }
        return n;
    }
    // Clamped to the box, interpolated x, then y, then z, in double.
    float trilinear(double x, double y, double z) const
    {
        if (values.empty()) return 0.f;
        const double p[3] = {x, y, z};
        int i0[3];
        double f[3];
        for (int a = 0; a < 3; ++a) {
            const double lo = origin[a], hi = origin[a] + dims[a] - 1;
            const double q = std::isfinite(p[a]) ? std::clamp(p[a], lo, hi) : lo;
            int i = int(std::floor(q));
            if (i >= origin[a] + dims[a] - 1) i = std::max(origin[a], origin[a] + dims[a] - 2);
            i0[a] = i;
            f[a] = dims[a] > 1 ? q - i : 0.0;
        }
        auto v = [&](int dx, int dy, int dz) {
            return double(at(std::min(i0[0] + dx, origin[0] + dims[0] - 1),
                             std::min(i0[1] + dy, origin[1] + dims[1] - 1),
                             std::min(i0[2] + dz, origin[2] + dims[2] - 1)));
        };
        const double c00 = v(0, 0, 0) * (1 - f[0]) + v(1, 0, 0) * f[0];
        const double c10 = v(0, 1, 0) * (1 - f[0]) + v(1, 1, 0) * f[0];
        const double c01 = v(0, 0, 1) * (1 - f[0]) + v(1, 0, 1) * f[0];
        const double c11 = v(0, 1, 1) * (1 - f[0]) + v(1, 1, 1) * f[0];
        const double c0 = c00 * (1 - f[1]) + c10 * f[1];
        const double c1 = c01 * (1 - f[1]) + c11 * f[1];
        return float(c0 * (1 - f[2]) + c1 * f[2]);
    }
};

}  // namespace isocut::testing
