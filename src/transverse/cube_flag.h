// The paper's 8-bit cube flag (§3). Corner b of cube (i,j,k) is the voxel
// (i + (b&1), j + ((b>>1)&1), k + ((b>>2)&1)); its bit is set when its value is
// greater than T. A value equal to T is outside, everywhere in isocut.
#pragma once

#include <cstdint>

namespace isocut {

inline std::uint8_t cubeFlag(const float corner[8], float T)
{
    std::uint8_t f = 0;
    for (int b = 0; b < 8; ++b) f |= std::uint8_t(corner[b] > T) << b;
    return f;
}

inline bool isTransverse(std::uint8_t flag)
{
    return flag != 0x00 && flag != 0xFF;
}

}  // namespace isocut
