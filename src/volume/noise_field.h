// Seeded value noise: a reproducible "organic" volume with many small closed
// surfaces, for stress tests and benchmarks where no other field has enough
// topology. Each octave k (k = 0..octaves-1) hashes the integer lattice of
// p * frequency * 2^k with (seed, k) into values in [0, 1) and blends the eight
// around p with the quintic fade 6u^5 - 15u^4 + 10u^3 (C2, so the closed-form
// gradient is continuous); octaves are weighted 2^-k and the sum is divided by
// the total weight.
//
// Range: [0, 1] (every octave is a convex blend of values in [0, 1)).
// Reproducible bit for bit: the hash is an explicit 64-bit mix (splitmix64),
// not a library distribution, and nothing depends on evaluation order.
#pragma once

#include "volume/field.h"

#include <cstdint>
#include <string_view>

namespace isocut {

struct NoiseField {
    std::uint64_t seed = 1;
    double frequency = 4.0;  // lattice cells per world unit in the first octave
    int octaves = 3;         // 1 to 16

    std::string_view name() const { return "noise"; }
    double value(Vec3d p) const;
    Vec3d gradient(Vec3d p) const;
    double defaultThreshold() const { return 0.5; }
    Bounds defaultBounds() const { return {}; }  // [-1, 1]^3
    // 1/16 of the finest octave's lattice cell.
    double crossingStep() const;

    // The lattice value of octave `octave` at integer point (i, j, k), in [0, 1).
    double latticeValue(int octave, std::int64_t i, std::int64_t j, std::int64_t k) const;
};

}  // namespace isocut
