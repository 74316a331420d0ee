// The scans a reader makes over every voxel it decodes, as Highway kernels
// chosen for the machine at run time (SSE4, AVX2, AVX-512 on x86-64): a
// 512x512x2000 CT is 500 M floats, and a branch per voxel shows in the time
// to the first image.
#pragma once

#include <cstddef>

namespace isocut {

// The smallest and largest finite values among p[0 .. n) (+inf and -inf when
// there are none). Which zero a range with an extreme at zero gives (+0 or
// -0) is not specified: valueRange (dense_volume.h) settles it.
struct FiniteExtremes {
    float lo, hi;
};
FiniteExtremes finiteExtremes(const float* p, std::size_t n);

// How many of p[0 .. n) are NaN or infinite.
std::size_t countNonFinite(const float* p, std::size_t n);

}  // namespace isocut
