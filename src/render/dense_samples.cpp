#include "render/dense_samples.h"

#include <algorithm>
#include <cmath>

namespace isocut {

CubeNeighbourhood DenseSamples::neighbourhood(const std::array<int, 3>& c) const
{
    CubeNeighbourhood n;
    const int lo[3] = {origin[0], origin[1], origin[2]};
    const int hi[3] = {origin[0] + dims[0] - 1, origin[1] + dims[1] - 1, origin[2] + dims[2] - 1};
    if (c[0] - 1 < lo[0]) n.border |= BorderLowX;
    if (c[0] + 2 > hi[0]) n.border |= BorderHighX;
    if (c[1] - 1 < lo[1]) n.border |= BorderLowY;
    if (c[1] + 2 > hi[1]) n.border |= BorderHighY;
    if (c[2] - 1 < lo[2]) n.border |= BorderLowZ;
    if (c[2] + 2 > hi[2]) n.border |= BorderHighZ;
    if (n.border == 0) {
        // Inside the domain (almost every hit): sixteen rows of four, no bounds tests.
        const std::size_t sy = std::size_t(dims[0]), sz = sy * std::size_t(dims[1]);
        const float* p = values.data() + offset(c[0] - 1, c[1] - 1, c[2] - 1);
        for (int k = 0; k < 4; ++k)
            for (int j = 0; j < 4; ++j)
                std::copy_n(p + std::size_t(k) * sz + std::size_t(j) * sy, 4, n.v[k][j]);
        return n;
    }
    for (int k = -1; k <= 2; ++k)
        for (int j = -1; j <= 2; ++j)
            for (int i = -1; i <= 2; ++i) {
                const int x = c[0] + i, y = c[1] + j, z = c[2] + k;
                n.at(i, j, k) = contains(x, y, z) ? at(x, y, z) : 0.f;
            }
    return n;
}

float DenseSamples::trilinear(double x, double y, double z) const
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

}  // namespace isocut
