// A dense volume shaped like a CT scan, for the tests of constant-block
// storage: a ball of varied values (tissue) in air (0), a leaf-aligned block of
// one value (metal, 1000) whose faces make transverse cubes against the air, a
// whole 128^3 node of air beside them, partial 8^3 blocks along the far faces
// (dims are not multiples of 8), and one -0 in the air, which must stay -0.
#pragma once

#include "volume/dense_volume.h"

#include <cmath>
#include <random>

namespace isocut::testing {

inline DenseVolume constantRegionsVolume()
{
    DenseVolume v;
    v.dims = {260, 140, 131};
    v.spacing = {1, 1, 2};
    v.values.assign(v.voxelCount(), 0.f);
    std::mt19937 rng(14);
    std::uniform_int_distribution<int> tissue(1, 1199);
    for (int z = 0; z < v.dims[2]; ++z)
        for (int y = 0; y < v.dims[1]; ++y)
            for (int x = 0; x < v.dims[0]; ++x) {
                float& f = v.values[v.index(x, y, z)];
                const double r = std::hypot(x - 60.0, y - 70.0, z - 65.0);
                if (r < 30) f = float(tissue(rng));
                if (x >= 8 && x < 40 && y >= 8 && y < 40 && z >= 8 && z < 40) f = 1000.f;
            }
    v.values[v.index(3, 3, 3)] = -0.f;
    return v;
}

}  // namespace isocut::testing
