// Volumes that break naive isosurface code, for the robustness properties:
// values equal to the threshold at corners and over whole cubes, several
// crossings inside one cube, tangent touches, the saddle generator, 16-bit
// data with huge ranges, ranges in the 7th digit, denormal and negative
// values, a 4096-cube long volume, and closed variants (every boundary voxel
// outside, some exactly equal to T) for the parity property.
//
// Light header (no OpenVDB): a field is a DenseVolume plus its thresholds.
#pragma once

#include "volume/dense_volume.h"

#include <cstdint>
#include <string>
#include <vector>

namespace isocut::robustness {

struct HardField {
    std::string name;
    DenseVolume volume;
    std::vector<float> thresholds;

    // Every boundary voxel is outside (<= T) for every threshold: each
    // surface is closed inside the domain, so a ray that enters and leaves
    // the volume crosses it an even number of times.
    bool closed() const;
};

// The fields the property tests run over; deterministic for a seed. Small
// (at most ~14^3, plus the long 4098x3x3 one) so rays are cheap and a failing
// field can be printed whole.
std::vector<HardField> hardFields(std::uint64_t seed);
// Their names, in the same order, without generating them (test registration).
std::vector<std::string> hardFieldNames();

// A small random field of the given kind (name as in hardFields, without any
// "-closed" suffix) for the reference-root test over many random volumes.
HardField randomSmallField(std::uint64_t seed, int n);

// Sets every boundary voxel to min(value, T) (T = the smallest threshold),
// half of them exactly T, so the surfaces close inside the domain.
void closeBoundary(HardField& f);

}  // namespace isocut::robustness
